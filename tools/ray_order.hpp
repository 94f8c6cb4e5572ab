// SPDX-License-Identifier: Apache-2.0
// The order of primary rays. Packet variants (and Embree's rtcIntersectN) trace
// consecutive rays together, so the order decides how coherent a packet is: in row order
// a packet of 16 is a 16x1 strip of pixels, in tile order a 4x4 block.
#pragma once
#include <span>
#include <vector>

#include "args.hpp"
#include "kdtrav/ray.hpp"

namespace kdtrav::tool {

enum class RayOrder {
    rows,      // row-major, top row first (testkit::primary_rays)
    tiles,     // 8x8 pixel tiles in row-major order, the pixels of a tile in Z (Morton) order
    shuffled,  // a fixed random permutation: the same rays with no coherence between neighbours
};

// In tile order, every 4 consecutive rays starting at a multiple of 4 are a 2x2 pixel
// block, 8 a 4x2 block, 16 a 4x4 block and 64 the whole tile. The tiles cut by the right
// and bottom edges keep the Z order of the pixels they have, so packets there straddle.
inline constexpr int kTileSide = 8;

// The rays of a width x height image, given row-major, in `order`.
std::vector<Ray> in_order(std::span<const Ray> rows, int width, int height, RayOrder order);

// --order rows|tiles|shuffled, for the commands that make primary rays.
OptionSpec order_option();
RayOrder order_from(const ParsedArgs& args);
const char* order_name(RayOrder order);

}  // namespace kdtrav::tool
