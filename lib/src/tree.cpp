// SPDX-License-Identifier: Apache-2.0
// Validation and statistics of tree views. Both walk the tree depth-first with an
// explicit stack of bounded size, so a hostile view (a fuzzer's, a corrupt image's)
// can neither overflow memory nor loop: each step moves to a strictly larger index.
#include "kdtrav/tree.hpp"

#include "kdtrav/detail/float_bounds.hpp"

namespace kdtrav {
namespace {

// A subtree occupies the index range [first, end) in depth-first order.
struct Subtree {
    std::uint32_t first, end, depth;
    Box cell;
};

// Visits every node of a structurally valid tree; returns false at the first node that
// breaks the depth-first layout or the depth limit. visit(node, index, depth, cell).
template <class Visit>
bool walk(std::span<const Node> nodes, const Box& bounds, Visit&& visit) {
    if (nodes.empty() || nodes.size() > kMaxNodes) return false;
    Subtree stack[kMaxTreeDepth + 1];
    std::uint32_t size = 0;
    Subtree current{0, static_cast<std::uint32_t>(nodes.size()), 0, bounds};
    while (true) {
        const Node& node = nodes[current.first];
        if (!visit(node, current.first, current.depth, current.cell)) return false;
        if (node.is_leaf()) {
            if (current.end != current.first + 1) return false;  // a leaf's range is itself
            if (size == 0) return true;
            current = stack[--size];
            continue;
        }
        // Left subtree [first + 1, right), right subtree [right, end), both non-empty.
        const std::uint32_t right = node.right_child();
        if (right <= current.first + 1 || right >= current.end) return false;
        if (current.depth + 1 > kMaxTreeDepth) return false;
        Box left_cell = current.cell, right_cell = current.cell;
        left_cell.hi[node.axis()] = node.split();
        right_cell.lo[node.axis()] = node.split();
        stack[size++] = {right, current.end, current.depth + 1, right_cell};
        current = {current.first + 1, right, current.depth + 1, left_cell};
    }
}

bool bounds_ok(const Box& b) {
    for (int a = 0; a < 3; ++a)
        if (!(abs(b.lo[a]) <= kMaxCoordinate) || !(abs(b.hi[a]) <= kMaxCoordinate) || !(b.lo[a] <= b.hi[a]))
            return false;  // also rejects NaN and infinities
    return true;
}

}  // namespace

std::uint32_t measure_depth(std::span<const Node> nodes) {
    std::uint32_t depth = 0;
    const bool ok = walk(nodes, Box{Vec3{}, Vec3{}}, [&](const Node&, std::uint32_t, std::uint32_t d, const Box&) {
        depth = d > depth ? d : depth;
        return true;
    });
    return ok ? depth : kMaxTreeDepth + 1;
}

Status validate_tree(const TreeView& tree) {
    if (!bounds_ok(tree.bounds)) return Status::invalid_tree;
    std::uint32_t depth = 0;
    const std::uint64_t ref_count = tree.references.size();
    const bool ok = walk(tree.nodes, tree.bounds, [&](const Node& n, std::uint32_t, std::uint32_t d, const Box&) {
        depth = d > depth ? d : depth;
        if (n.is_leaf()) {
            const std::uint64_t first = n.first_reference(), count = n.reference_count();
            if (first + count > ref_count) return false;
            for (std::uint64_t i = first; i < first + count; ++i)
                // i < ref_count == references.size(), so the index fits in size_t.
                if (tree.references[static_cast<std::size_t>(i)] >= tree.primitive_count) return false;
            return true;
        }
        // Split distances are only bounded for |split| <= 2^100 (detail/float_bounds.hpp).
        return is_finite(n.split()) && abs(n.split()) <= kMaxCoordinate;
    });
    if (!ok || depth != tree.depth) return Status::invalid_tree;
    return Status::ok;
}

TreeStatistics tree_statistics(const TreeView& tree, float traversal_cost, float intersection_cost) {
    TreeStatistics s;
    const double root_area = tree.bounds.surface_area();
    walk(tree.nodes, tree.bounds, [&](const Node& n, std::uint32_t, std::uint32_t, const Box& cell) {
        // The probability that a ray hitting the root also hits a cell is SA(cell) /
        // SA(root) (MacDonald & Booth 1990); a zero-area root makes every ratio 1.
        const double p = root_area > 0.0 ? cell.surface_area() / root_area : 1.0;
        if (n.is_leaf()) {
            ++s.leaves;
            s.empty_leaves += n.reference_count() == 0;
            s.references += n.reference_count();
            s.max_leaf_size = n.reference_count() > s.max_leaf_size ? n.reference_count() : s.max_leaf_size;
            s.sah_cost += p * intersection_cost * n.reference_count();
        } else {
            ++s.inner_nodes;
            s.sah_cost += p * traversal_cost;
        }
        return true;
    });
    return s;
}

}  // namespace kdtrav
