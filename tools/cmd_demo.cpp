// SPDX-License-Identifier: Apache-2.0
// kdtrav (no arguments) and kdtrav demo: build the built-in default scene with a progress
// bar, print the tree statistics, render it to kdtrav.png, draw the heat map of the
// traversal work per pixel to kdtrav-cost.png, and report rays per second.
#include <iostream>

#include "args.hpp"
#include "camera.hpp"
#include "commands.hpp"
#include "json_output.hpp"
#include "mesh_input.hpp"
#include "render.hpp"
#include "report.hpp"
#include "table.hpp"
#include "tracing.hpp"

namespace kdtrav::tool {
namespace {

// "out/kdtrav.png" -> "out/kdtrav-cost.png": the heat map sits beside the image.
std::string cost_path_beside(const std::string& image_path) {
    const std::size_t slash = image_path.find_last_of('/');
    const std::size_t dot = image_path.find_last_of('.');
    const bool has_extension = dot != std::string::npos && (slash == std::string::npos || dot > slash + 1);
    return has_extension ? image_path.substr(0, dot) + "-cost" + image_path.substr(dot) : image_path + "-cost.png";
}

}  // namespace

int cmd_demo(const std::vector<std::string>& args) {
    const CommandSpec spec{
        "demo",
        {"MESH"},
        0,
        "Build a kd-tree over the built-in scene (or MESH), render it, draw its traversal cost heat map and time the "
        "primary rays.",
        {{"--out", "-o", "FILE.png", "image file (default kdtrav.png in the current directory)"},
         {"--cost-out", "", "FILE.png", "cost heat map file (default: the image's name with -cost, kdtrav-cost.png)"},
         {"--size", "", "WxH", "image size (default 800x600)"},
         cost_option(),
         variant_option(),
         method_option(),
         json_option()},
        "The heat map colors every pixel by its ray's traversal work (viridis: dark blue low, yellow high)\n"
        "with a legend bar; it comes from a second, untimed pass with TraversalStats."};
    const ParsedArgs parsed = parse_args(spec, args);
    if (parsed.help) {
        print_help(spec, std::cout);
        return kExitOk;
    }
    const std::string out_path = parsed.string_or("--out", "kdtrav.png");
    const std::string cost_path = parsed.string_or("--cost-out", cost_path_beside(out_path));
    const ImageSize size = parse_size(parsed.string_or("--size", "800x600"), "--size");
    const std::string variant = variant_from(parsed);
    const CostMetric metric = cost_metric_from(parsed, Shade::cost);
    const BuildConfig config = build_config_from(parsed);

    std::ostream& out = text_stream(parsed);
    const support::Mesh mesh = load_input_mesh(parsed.positionals.empty() ? "" : parsed.positionals[0]);
    out << "kdtrav: " << mesh.name << "\nbuild\n";
    const support::BuiltScene scene = build_or_fail(mesh, config, true);
    const TreeSummary tree = summarize(scene, config);
    print_tree_summary(out, tree, true);

    const View view =
        trace_view(scene, variant, support::frame_box(support::bounds_of(scene.triangles), size.width, size.height));
    const std::vector<WrittenImage> images{
        write_image(shade_view(scene, variant, view, Shade::normal), out_path, Shade::normal, metric),
        write_image(shade_view(scene, variant, view, Shade::cost, metric), cost_path, Shade::cost, metric)};
    out << "render\n";
    Table t;
    add_render_rows(t, variant, view, images);
    t.print(out, 2);
    if (wants_json(parsed)) {
        JsonWriter j(std::cout);
        begin_document(j, "demo").field("mesh", mesh.name);
        write_tree_summary(j, tree);
        write_render(j, variant, view, images);
        j.end_object();
    }
    return kExitOk;
}

}  // namespace kdtrav::tool
