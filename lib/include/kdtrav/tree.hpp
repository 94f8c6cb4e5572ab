// SPDX-License-Identifier: Apache-2.0
// A read-only view of a kd-tree: the 8-byte nodes (root at index 0, depth-first order),
// the primitive references the leaves point into, and the scene bounds the root cell
// covers. Views point into memory owned by the caller (a build arena, an image in flash).
#pragma once
#include <cstdint>
#include <span>

#include "kdtrav/box.hpp"
#include "kdtrav/node.hpp"
#include "kdtrav/status.hpp"

namespace kdtrav {

// Deepest tree any builder makes or validate_tree() accepts. Depth counts the inner
// nodes on the longest root-to-leaf path, so a full traversal stack of kMaxTreeDepth
// entries never overflows on a validated tree.
inline constexpr std::uint32_t kMaxTreeDepth = 64;

struct TreeView {
    std::span<const Node> nodes;
    std::span<const std::uint32_t> references;
    Box bounds;                         // root cell (closed)
    std::uint32_t depth = 0;            // as measured by validate_tree()
    std::uint32_t primitive_count = 0;  // every reference is < primitive_count

    constexpr bool empty() const { return nodes.empty(); }
};

// Checks that a view is a well-formed tree that every variant can traverse safely:
// axis codes valid, split positions and bounds within +-2^100 (where split distances
// have proven error bounds), children laid out depth-first (left child
// at i + 1, right child inside the parent's subtree range, so each node has exactly one
// parent and every descent moves forward), leaf ranges inside `references`, every
// reference (used by a leaf or not) < primitive_count, bounds finite and not empty,
// depth <= kMaxTreeDepth and equal to tree.depth. O(nodes + references), no allocation,
// 360 bytes of stack on a Cortex-M4 (it reads the nodes front to back).
Status validate_tree(const TreeView& tree);

// Measures the depth of a structurally valid tree (as validate_tree defines it).
// Returns kMaxTreeDepth + 1 when the tree is deeper than any stack may hold.
std::uint32_t measure_depth(std::span<const Node> nodes);

struct TreeStatistics {
    std::uint32_t inner_nodes = 0;
    std::uint32_t leaves = 0;
    std::uint32_t empty_leaves = 0;
    std::uint32_t references = 0;
    std::uint32_t max_leaf_size = 0;
    double sah_cost = 0.0;  // expected cost per ray: sum over nodes of cost * SA(cell) / SA(root)
};

// Statistics of a valid tree; the SAH cost uses the builder's cost constants.
// O(nodes * depth): each node's cell is re-derived from the root, not kept on a stack.
TreeStatistics tree_statistics(const TreeView& tree, float traversal_cost, float intersection_cost);

}  // namespace kdtrav
