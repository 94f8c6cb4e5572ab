// SPDX-License-Identifier: Apache-2.0
// sparse-boxes: kd-backtrack with cells and parent links only on the nodes at depths
// 0, K, 2K, ... ("augmented" nodes; Havran & Bittner, "Ray tracing with sparse boxes",
// SCCG 2007; survey section 5.1.2, Figure 6). The last augmented node passed on the way
// down is cached; after a leaf the walk starts there, climbs augmented parent links
// until a box holds the germ at the leaf's exit, and descends from that node, carrying
// the cell down (the leaf's own cell is not stored unless the leaf is augmented).
//
// The code is kd-backtrack's (variants/backtrack.hpp), which is the K = 1 case; so is
// the proof. Step bound: steps <= 2 * inner + K * leaves; backtracks <= augmented nodes.
// K = 4 is this library's choice (the paper places boxes by other criteria too).
#pragma once
#include "kdtrav/variants/backtrack.hpp"

namespace kdtrav {

inline constexpr std::uint32_t kSparseBoxLevels = 4;

using SparseBoxes = BoxBacktrackT<kSparseBoxLevels>;

}  // namespace kdtrav
