// SPDX-License-Identifier: Apache-2.0
// kdtrav variants: the registry's variant names, one a line.
#include <iostream>

#include "args.hpp"
#include "commands.hpp"
#include "tracing.hpp"

namespace kdtrav::tool {

int cmd_variants(const std::vector<std::string>& args) {
    const CommandSpec spec{
        "variants", {}, 0, "List the registered traversal variants, one a line (the first is the default).", {}, ""};
    const ParsedArgs parsed = parse_args(spec, args);
    if (parsed.help) {
        print_help(spec, std::cout);
        return kExitOk;
    }
    for (const std::string& name : variant_names()) std::cout << name << "\n";
    return kExitOk;
}

}  // namespace kdtrav::tool
