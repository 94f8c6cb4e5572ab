// SPDX-License-Identifier: Apache-2.0
// What the builders of auxiliary data (ropes.cpp, rope_trees.cpp, augmented_nodes.cpp)
// share: a walk over every node with its cell, rank directories, rope targets, and the
// aligned start of caller memory. Internal to the library.
#pragma once
#include <cstddef>
#include <cstdint>
#include <span>

#include "arena.hpp"
#include "kdtrav/detail/leaf_walk.hpp"
#include "kdtrav/detail/node_rank.hpp"

namespace kdtrav::detail {

// Auxiliary arrays hold 4-byte words only; the span's start is aligned up to 4 bytes
// (aux_bytes() is exact for memory that already is).
inline std::span<std::byte> align4(std::span<std::byte> aux) {
    const auto address = reinterpret_cast<std::uintptr_t>(aux.data());
    const std::size_t skip = (4 - address % 4) % 4;
    return skip <= aux.size() ? aux.subspan(skip) : std::span<std::byte>{};
}

inline std::size_t to_size(std::uint64_t bytes) {
    return bytes > static_cast<std::uint64_t>(SIZE_MAX) ? SIZE_MAX : static_cast<std::size_t>(bytes);
}

// Where a node sits: its closed cell (child_cell(), the traversal's own definition), its
// depth, its parent, and its nearest proper ancestor at a depth that is a multiple of k.
struct NodePlace {
    Box cell;
    std::uint32_t depth = 0;
    std::uint32_t parent = kNoLink;
    std::uint32_t augmented_parent = kNoLink;
};

// The place of node `index` of a validated tree, found by descending from the root: the
// depth-first layout turns each step into one index comparison (the target is in the right
// subtree iff index >= right_child), so no stack is needed. O(depth).
inline NodePlace place_of(const TreeView& tree, std::uint32_t index, std::uint32_t k = 1) {
    NodePlace p{tree.bounds};
    std::uint32_t node = 0;
    while (node != index) {
        const Node n = tree.nodes[node];
        if (p.depth % k == 0) p.augmented_parent = node;
        p.parent = node;
        const bool right = index >= n.right_child();
        p.cell = child_cell(p.cell, n, right);
        node = right ? n.right_child() : node + 1;
        ++p.depth;
    }
    return p;
}

// Visits the nodes of a validated tree in index (depth-first) order with their places:
// visit(index, node, place). O(nodes * depth) time, O(1) memory: builders may run on a
// small target stack.
template <class Visit>
void for_each_place(const TreeView& tree, std::uint32_t k, Visit&& visit) {
    const std::uint32_t count = static_cast<std::uint32_t>(tree.nodes.size());
    for (std::uint32_t i = 0; i < count; ++i) visit(i, tree.nodes[i], place_of(tree, i, k));
}

inline std::uint32_t count_leaves(const TreeView& tree) {
    std::uint32_t leaves = 0;
    for (const Node& n : tree.nodes) leaves += n.is_leaf() ? 1u : 0u;
    return leaves;
}

// Fills a rank directory: member(i) says whether node i has a record.
template <class Member>
void fill_rank(RankWord* words, std::size_t node_count, Member&& member) {
    std::uint32_t total = 0;
    for (std::size_t w = 0; w * 32 < node_count; ++w) {
        RankWord word{0, total};
        for (std::size_t j = 0; j < 32 && w * 32 + j < node_count; ++j)
            if (member(static_cast<std::uint32_t>(w * 32 + j))) {
                word.members |= 1u << j;
                ++total;
            }
        words[w] = word;
    }
}

// How a face link is pushed down at an inner node (ropes.hpp): the child to continue
// in, or kNoLink when the split cuts the face's extent strictly inside (the link stops).
// The face is the `hi_face` face of `cell` on `axis`.
inline std::uint32_t face_child(const Node& node, std::uint32_t index, const Box& cell, int axis, bool hi_face) {
    const int b = node.axis();
    const float p = node.split();
    const float c = hi_face ? cell.hi[axis] : cell.lo[axis];
    bool right;
    if (b == axis) {
        // The space just beyond the face: [c, c + eps] for a hi face, [c - eps, c] for a lo face.
        right = hi_face ? c >= p : c > p;
    } else {
        if (cell.lo[b] < p && p < cell.hi[b]) return kNoLink;
        right = cell.hi[b] > p;  // else the face's extent lies in the left closed half-space
    }
    return right ? node.right_child() : index + 1;
}

// The pushed-down link of a face: the deepest node containing it (see ropes.hpp), or
// kNoLink for a face on the scene box.
inline std::uint32_t rope_target(const TreeView& tree, const Box& cell, int axis, bool hi_face) {
    const float c = hi_face ? cell.hi[axis] : cell.lo[axis];
    if (c == (hi_face ? tree.bounds.hi[axis] : tree.bounds.lo[axis])) return kNoLink;
    std::uint32_t index = 0;
    while (true) {
        const Node node = tree.nodes[index];
        if (node.is_leaf()) return index;
        const std::uint32_t child = face_child(node, index, cell, axis, hi_face);
        if (child == kNoLink) return index;
        index = child;
    }
}

}  // namespace kdtrav::detail
