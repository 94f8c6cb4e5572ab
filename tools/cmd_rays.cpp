// SPDX-License-Identifier: Apache-2.0
// kdtrav rays MESH --kind primary|random -o RAYS.bin: ray files for `trace` and `bench`.
#include <cmath>
#include <iostream>

#include "args.hpp"
#include "commands.hpp"
#include "mesh_input.hpp"
#include "ray_file.hpp"
#include "ray_order.hpp"
#include "testkit/rays.hpp"

namespace kdtrav::tool {
namespace {

constexpr std::uint64_t kMaxRays = std::uint64_t{1} << 27;  // a 4 GiB ray file

std::vector<Ray> primary_rays(const Box& box, ImageSize size, RayOrder order) {
    return in_order(testkit::primary_rays(support::frame_box(box, size.width, size.height)), size.width, size.height,
                    order);
}

// Primary rays for `count` pixels: the smallest near-square image holding them, cut
// after `count` rays (in tile order, the last tiles' rays are the ones cut).
std::vector<Ray> primary_rays_for_count(const Box& box, std::uint64_t count, RayOrder order) {
    const int width = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(count))));
    const int height = static_cast<int>((count + width - 1) / width);
    std::vector<Ray> rays = primary_rays(box, {width, height}, order);
    rays.resize(count);
    return rays;
}

}  // namespace

int cmd_rays(const std::vector<std::string>& args) {
    const CommandSpec spec{
        "rays",
        {"MESH"},
        1,
        "Write a ray file for MESH: primary rays of a camera framing the model, or random rays.",
        {{"--kind", "", "primary|random",
          "primary: pinhole camera, rows top to bottom (or tiles, --order); random: origins uniform in "
          "the bounding box, directions uniform on the sphere",
          true},
         {"--count", "", "N", "number of rays (default 1048576; primary: a near-square image cut to N)"},
         {"--size", "", "WxH", "primary rays: image size instead of --count"},
         {"--seed", "", "S", "random rays: generator seed (default 1)"},
         order_option(),
         {"--out", "-o", "RAYS.bin", "ray file to write: 32-byte records ox oy oz dx dy dz tmin tmax", true}},
        ""};
    const ParsedArgs parsed = parse_args(spec, args);
    if (parsed.help) {
        print_help(spec, std::cout);
        return kExitOk;
    }
    const std::string kind = parsed.choice("--kind", {"primary", "random"}, "");
    const std::string out_path = parsed.required("--out");
    const std::uint64_t n = parsed.integer("--count", std::uint64_t{1} << 20, 1, kMaxRays);
    const std::uint64_t seed = parsed.integer("--seed", 1, 0, UINT64_MAX);
    if (kind == "random" && parsed.find("--size")) throw UsageError("--size applies to --kind primary only");
    if (kind == "primary" && parsed.find("--seed")) throw UsageError("--seed applies to --kind random only");
    if (kind == "random" && parsed.find("--order")) throw UsageError("--order applies to --kind primary only");
    const RayOrder order = order_from(parsed);
    if (parsed.find("--size") && parsed.find("--count")) throw UsageError("give --count or --size, not both");

    const support::Mesh mesh = load_input_mesh(parsed.positionals[0]);
    const Box box = support::bounds_of(mesh.triangles);
    std::vector<Ray> rays;
    if (kind == "random") {
        rays = testkit::uniform_rays(box, n, seed);
    } else if (const std::string* size_text = parsed.find("--size")) {
        rays = primary_rays(box, parse_size(*size_text, "--size"), order);
    } else {
        rays = primary_rays_for_count(box, n, order);
    }
    std::string error;
    if (!support::write_rays(out_path, rays, error)) throw Failure(error);
    std::cout << "wrote " << rays.size() << " " << kind << " rays to " << out_path << "\n";
    return kExitOk;
}

}  // namespace kdtrav::tool
