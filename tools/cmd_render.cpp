// SPDX-License-Identifier: Apache-2.0
// kdtrav render MESH -o FILE.png: an image of the mesh through the framing camera, shaded
// as a surface or as a heat map of the traversal work per pixel.
#include <iostream>

#include "args.hpp"
#include "commands.hpp"
#include "json_output.hpp"
#include "mesh_input.hpp"
#include "render.hpp"
#include "report.hpp"
#include "table.hpp"
#include "tracing.hpp"

namespace kdtrav::tool {

int cmd_render(const std::vector<std::string>& args) {
    const CommandSpec spec{
        "render",
        {"MESH"},
        1,
        "Render MESH to a PNG image with primary rays from a camera framing the model.",
        {{"--out", "-o", "FILE.png", "image file to write", true},
         {"--size", "", "WxH", "image size (default 800x600)"},
         variant_option(),
         packets_option("trace in packets of W rays: the same as --variant packet-W (not with --variant)"),
         shade_option(),
         cost_option(),
         method_option(),
         json_option()},
        "--shade cost colors every pixel by its ray's traversal work with the chosen variant, from\n"
        "the image's minimum to its 99th percentile (viridis: dark blue low, yellow high; higher\n"
        "counts share the top color and the legend's top label reads N+), with a legend bar in the\n"
        "bottom-left corner. Steps are inner nodes plus leaves entered (what the step bounds limit);\n"
        "tests are ray/triangle intersection tests. --cost applies to --shade cost only.\n"
        "--packets W traces W consecutive pixels of a row as one packet (the image is the same as\n"
        "recursive-direction's); with --shade cost each pixel's work is its ray's alone, traced as a\n"
        "packet of one."};
    const ParsedArgs parsed = parse_args(spec, args);
    if (parsed.help) {
        print_help(spec, std::cout);
        return kExitOk;
    }
    const std::string out_path = parsed.required("--out");
    const ImageSize size = parse_size(parsed.string_or("--size", "800x600"), "--size");
    const std::vector<int> widths = packet_widths_from(parsed, false);
    if (!widths.empty() && parsed.find("--variant")) throw UsageError("give --variant or --packets, not both");
    const std::string variant = widths.empty() ? variant_from(parsed) : packet_variant_name(widths.front());
    const Shade shade = shade_from(parsed, Shade::normal);
    const CostMetric metric = cost_metric_from(parsed, shade);

    const Input input = load_input(parsed.positionals[0], build_config_from(parsed), true);
    const support::Mesh& mesh = input.mesh;
    const support::BuiltScene& scene = input.scene;
    const View view =
        trace_view(scene, variant, support::frame_box(support::bounds_of(scene.triangles), size.width, size.height));
    const std::vector<WrittenImage> images{
        write_image(shade_view(scene, variant, view, shade, metric), out_path, shade, metric)};

    Table t;
    t.add_row({"triangles", count(scene.triangles.size())});
    t.add_row({"build time", input.from_image() ? "none (tree image)" : fixed(scene.build_seconds, 3) + " s wall"});
    add_render_rows(t, variant, view, images);
    t.print(text_stream(parsed));
    if (wants_json(parsed)) {
        JsonWriter j(std::cout);
        begin_document(j, "render").field("mesh", mesh.name);
        write_tree_summary(j, summarize(scene, input.config));
        write_render(j, variant, view, images);
        j.end_object();
    }
    return kExitOk;
}

}  // namespace kdtrav::tool
