// SPDX-License-Identifier: Apache-2.0
#include "ray_order.hpp"

namespace kdtrav::tool {
namespace {

// The x (even bits) and y (odd bits) of a Z-order index within a tile.
int z_x(int z) { return (z & 1) | ((z >> 1) & 2) | ((z >> 2) & 4); }
int z_y(int z) { return ((z >> 1) & 1) | ((z >> 2) & 2) | ((z >> 3) & 4); }

}  // namespace

std::vector<Ray> in_order(std::span<const Ray> rows, int width, int height, RayOrder order) {
    if (order == RayOrder::rows) return {rows.begin(), rows.end()};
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
    return {"--order", "", "rows|tiles",
            "primary rays: rows (row-major, the default) or tiles (8x8 tiles, Z order inside, so consecutive 4, 8 "
            "and 16 rays are 2x2, 4x2 and 4x4 pixel blocks: coherent packets)"};
}

RayOrder order_from(const ParsedArgs& args) {
    return args.choice("--order", {"rows", "tiles"}, "rows") == "tiles" ? RayOrder::tiles : RayOrder::rows;
}

const char* order_name(RayOrder order) { return order == RayOrder::tiles ? "tiles" : "rows"; }

}  // namespace kdtrav::tool
