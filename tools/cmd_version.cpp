// SPDX-License-Identifier: Apache-2.0
// kdtrav version (and kdtrav --version): the version of the tool and the library it
// was built with, which is also every JSON document's "tool_version".
#include <iostream>

#include "args.hpp"
#include "commands.hpp"
#include "json_output.hpp"

namespace kdtrav::tool {

int cmd_version(const std::vector<std::string>& args) {
    const CommandSpec spec{"version", {}, 0, "Print the version of kdtrav.", {json_option()}, ""};
    const ParsedArgs parsed = parse_args(spec, args);
    if (parsed.help) {
        print_help(spec, std::cout);
        return kExitOk;
    }
    if (wants_json(parsed)) {
        JsonWriter j(std::cout);
        begin_document(j, "version").end_object();
    } else {
        std::cout << "kdtrav " << kToolVersion << "\n";
    }
    return kExitOk;
}

}  // namespace kdtrav::tool
