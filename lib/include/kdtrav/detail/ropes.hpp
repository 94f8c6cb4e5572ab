// SPDX-License-Identifier: Apache-2.0
// Neighbor links ("ropes") of a kd-tree: six links per leaf, one per face of its cell,
// and the leaf's cell (MacDonald & Booth 1990; Havran, Bittner, Zara, "Ray tracing with
// rope trees", SCCG 1998; Popov, Guenther, Seidel, Slusallek, "Stackless kd-tree
// traversal for high performance GPU ray tracing", EG 2007; survey section 3.3).
//
// A link is pushed down as far as it goes (Popov et al.'s optimized ropes; the survey's
// construction, 3.3.1): it is the deepest node whose cell contains the whole face and
// the space just beyond it. From the root, at a split on the face's own axis take the
// child beyond the face; at a split on another axis take the child containing the
// face's extent on that axis; stop at a leaf or where the split plane cuts the face's
// extent strictly inside. A face on the scene box has no link (kNoLink).
//
// Built into caller memory (no allocation): rope_bytes(tree) bytes, 4-byte aligned,
// holding a NodeRank (0.25 bytes per node) and one LeafLinks (48 bytes) per leaf.
#pragma once
#include <cstddef>
#include <cstdint>
#include <span>

#include "kdtrav/detail/leaf_walk.hpp"
#include "kdtrav/detail/node_rank.hpp"

namespace kdtrav::detail {

struct LeafLinks {
    Box cell;               // the leaf's closed cell
    std::uint32_t link[6];  // link[face_slot(axis, hi_face)]
};
static_assert(sizeof(LeafLinks) == 48);

struct RopeData {
    NodeRank leaf_rank;  // leaf node index -> index into leaves
    std::span<const LeafLinks> leaves;

    constexpr const LeafLinks& of(std::uint32_t leaf) const { return leaves[leaf_rank.rank(leaf)]; }
};

// Exact bytes of caller memory build_ropes() needs when `aux` starts 4-byte aligned
// (else up to 3 more). 0 for an empty or invalid tree.
std::size_t rope_bytes(const TreeView& tree);

// Builds the links of a tree into `aux`. Status::invalid_tree if validate_tree() fails,
// Status::arena_too_small if `aux` is short; an empty tree gives empty data and ok.
Status build_ropes(const TreeView& tree, std::span<std::byte> aux, RopeData& out);

}  // namespace kdtrav::detail
