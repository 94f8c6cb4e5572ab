// SPDX-License-Identifier: Apache-2.0
// Neighbor-link trees ("rope trees"; Havran, Bittner, Zara, "Ray tracing with rope
// trees", SCCG 1998; survey sections 3.3 and 3.4): the links of ropes.hpp, but where a
// link would point to an inner node (an "indirect" link) it points to a 2D tree over the
// face instead, whose leaves are exactly the leaves adjacent to the face.
//
// What is implemented (the survey allows "the kd-subtree restricted to a face"): the
// face tree of a face F with indirect link target R is R's subtree with every node whose
// split does not cut F removed: a split on F's own axis keeps only the child beyond F, a
// split on another axis whose plane does not pass strictly inside F's extent keeps only
// the child containing F (that is exactly the choice ropes.hpp makes while pushing a link
// down). What remains is a binary tree of the splits that cut F, 2D splits of the face,
// with the kd leaves that touch F as its leaves: the constrained depth-first search of
// the survey's construction. A face tree is not shared between faces, and its leaves
// are kd leaves, entered directly, with no descent below.
//
// A face tree node is 8 bytes: the kd node it stands for (its split and axis are read
// there, so a traversal can report the kd node it classifies) and its right child's
// index (the left child follows it); a leaf holds the kd leaf and kFaceTreeLeaf.
#pragma once
#include <cstddef>
#include <cstdint>
#include <span>

#include "kdtrav/detail/ropes.hpp"

namespace kdtrav::detail {

struct FaceTreeNode {
    std::uint32_t kd_node;  // inner: the kd node whose split this is; leaf: the kd leaf
    std::uint32_t right;    // inner: index of the right child; leaf: kFaceTreeLeaf
};
inline constexpr std::uint32_t kFaceTreeLeaf = 0xFFFFFFFFu;

// A rope-tree link is kNoLink, a kd leaf index (a direct link, bit 31 clear), or
// kFaceTreeLink | index of a face tree's root in face_nodes.
inline constexpr std::uint32_t kFaceTreeLink = 0x80000000u;

struct RopeTreeData {
    NodeRank leaf_rank;
    std::span<const LeafLinks> leaves;  // links as above
    std::span<const FaceTreeNode> face_nodes;

    constexpr const LeafLinks& of(std::uint32_t leaf) const { return leaves[leaf_rank.rank(leaf)]; }
};

// Exact bytes of caller memory when `aux` starts 4-byte aligned (else up to 3 more):
// a NodeRank, 48 bytes per leaf and 8 bytes per face tree node. 0 for an empty or
// invalid tree, SIZE_MAX when the face trees would need 2^31 nodes or more.
std::size_t rope_tree_bytes(const TreeView& tree);

// Status::invalid_tree if validate_tree() fails, Status::arena_too_small if `aux` is
// short; an empty tree gives empty data and ok.
Status build_rope_trees(const TreeView& tree, std::span<std::byte> aux, RopeTreeData& out);

}  // namespace kdtrav::detail
