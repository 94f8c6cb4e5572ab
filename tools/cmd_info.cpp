// SPDX-License-Identifier: Apache-2.0
// kdtrav info MESH: the tree's shape and memory, and what each variant adds to it.
#include <iostream>

#include "args.hpp"
#include "commands.hpp"
#include "json_output.hpp"
#include "mesh_input.hpp"
#include "report.hpp"

namespace kdtrav::tool {

int cmd_info(const std::vector<std::string>& args) {
    const CommandSpec spec{"info",
                           {"MESH"},
                           1,
                           "Tree statistics of MESH's kd-tree: nodes, leaves, depth, references, SAH cost, bytes, "
                           "and each variant's auxiliary bytes.",
                           {method_option(), json_option()},
                           ""};
    const ParsedArgs parsed = parse_args(spec, args);
    if (parsed.help) {
        print_help(spec, std::cout);
        return kExitOk;
    }
    const Input input = load_input(parsed.positionals[0], build_config_from(parsed), true);
    const support::Mesh& mesh = input.mesh;
    const support::BuiltScene& scene = input.scene;
    const TreeSummary tree = summarize(scene, input.config);
    std::ostream& out = text_stream(parsed);
    out << mesh.name << (input.from_image() ? " (tree image)" : "") << "\n";
    print_tree_summary(out, tree, false);
    out << "\nauxiliary memory per variant (beyond nodes and references)\n";
    print_variant_memory(out, scene);
    if (wants_json(parsed)) {
        JsonWriter j(std::cout);
        begin_document(j, "info").field("mesh", mesh.name);
        write_tree_summary(j, tree);
        write_variant_memory(j, scene);
        j.end_object();
    }
    return kExitOk;
}

}  // namespace kdtrav::tool
