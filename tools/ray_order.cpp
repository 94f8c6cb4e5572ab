// SPDX-License-Identifier: Apache-2.0
#include "ray_order.hpp"

#include <utility>

#include "testkit/rng.hpp"

namespace kdtrav::tool {
namespace {

// The x (even bits) and y (odd bits) of a Z-order index within a tile.
int z_x(int z) { return (z & 1) | ((z >> 1) & 2) | ((z >> 2) & 4); }
int z_y(int z) { return ((z >> 1) & 1) | ((z >> 2) & 2) | ((z >> 3) & 4); }

}  // namespace

std::vector<Ray> in_order(std::span<const Ray> rows, int width, int height, RayOrder order) {
    if (order == RayOrder::rows) return {rows.begin(), rows.end()};
    if (order == RayOrder::shuffled) {
        // Fisher-Yates with the test kit's generator and a fixed seed: the same permutation
        // on every run and machine, so shuffled figures compare across runs.
        std::vector<Ray> out(rows.begin(), rows.end());
        testkit::Rng rng(1);
        for (std::size_t i = out.size(); i > 1; --i)
            std::swap(out[i - 1], out[rng.below(static_cast<std::uint32_t>(i))]);
        return out;
    }
    static_assert(kTileSide == 8, "z_x and z_y decode 3 bits per axis");
    std::vector<Ray> out;
    out.reserve(rows.size());
    for (int ty = 0; ty < height; ty += kTileSide)
        for (int tx = 0; tx < width; tx += kTileSide)
            for (int z = 0; z < kTileSide * kTileSide; ++z) {
                const int x = tx + z_x(z), y = ty + z_y(z);
                if (x < width && y < height) out.push_back(rows[static_cast<std::size_t>(y) * width + x]);
            }
    return out;
}

OptionSpec order_option() {
    return {"--order", "", "rows|tiles|shuffled",
            "primary rays: rows (row-major, the default), tiles (8x8 tiles, Z order inside, so consecutive 4, 8 "
            "and 16 rays are 2x2, 4x2 and 4x4 pixel blocks: coherent packets) or shuffled (a fixed random "
            "permutation: no coherence, the node walk's memory latency)"};
}

RayOrder order_from(const ParsedArgs& args) {
    const std::string order = args.choice("--order", {"rows", "tiles", "shuffled"}, "rows");
    return order == "tiles" ? RayOrder::tiles : order == "shuffled" ? RayOrder::shuffled : RayOrder::rows;
}

const char* order_name(RayOrder order) {
    return order == RayOrder::tiles ? "tiles" : order == RayOrder::shuffled ? "shuffled" : "rows";
}

}  // namespace kdtrav::tool
