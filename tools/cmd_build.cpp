// SPDX-License-Identifier: Apache-2.0
// kdtrav build MESH: build a kd-tree and print the build time and tree statistics.
#include <iostream>

#include "args.hpp"
#include "commands.hpp"
#include "json_output.hpp"
#include "mesh_input.hpp"
#include "report.hpp"

namespace kdtrav::tool {

int cmd_build(const std::vector<std::string>& args) {
    const CommandSpec spec{"build",
                           {"MESH"},
                           1,
                           "Build a kd-tree over MESH; print the build time and statistics.",
                           {method_option(), json_option()},
                           ""};
    const ParsedArgs parsed = parse_args(spec, args);
    if (parsed.help) {
        print_help(spec, std::cout);
        return kExitOk;
    }
    const BuildConfig config = build_config_from(parsed);
    const support::Mesh mesh = load_input_mesh(parsed.positionals[0]);
    const support::BuiltScene scene = build_or_fail(mesh, config, true);
    const TreeSummary tree = summarize(scene, config);
    std::ostream& out = text_stream(parsed);
    out << mesh.name << "\n";
    print_tree_summary(out, tree, true);
    if (wants_json(parsed)) {
        JsonWriter j(std::cout);
        begin_document(j, "build").field("mesh", mesh.name);
        write_tree_summary(j, tree);
        j.end_object();
    }
    return kExitOk;
}

}  // namespace kdtrav::tool
