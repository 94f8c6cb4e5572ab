// SPDX-License-Identifier: Apache-2.0
// Validation and statistics of tree views. A hostile view (a fuzzer's, a corrupt image's)
// can neither overflow memory nor loop: the walk reads the nodes once, front to back.
#include "kdtrav/tree.hpp"

#include <bit>

#include "kdtrav/detail/float_bounds.hpp"
#include "tree_check.hpp"

namespace kdtrav {
namespace {

// Visits the nodes of a tree in index order, checking the depth-first layout as it goes:
// node i roots the index range [i, end); an inner node's left subtree is [i + 1, right)
// and its right subtree [right, end), both non-empty; a leaf's range is itself. Because
// the layout is depth-first, node i + 1 is always either the left child of an inner node i
// or, after a leaf, the root of the nearest pending right subtree. So the walk keeps no
// cells and no node stack, only each pending right subtree's end, and one bit per level
// of the current path saying which levels went left (their right subtree is pending):
// the deepest such level is the depth to resume at. 264 bytes at kMaxTreeDepth (the old
// walk kept a cell per level, 2.6 KB of stack), which is what lets validate_tree() and
// open_image() run at boot within 512 bytes of stack. O(nodes).
//
// visit(node, index, depth) is called for each node before its layout is checked and
// returns false to stop. Returns kWholeTree when the whole array is one valid tree
// (every node visited, depth <= kMaxTreeDepth), otherwise the index of the node at fault
// (0 for an empty or oversized array).
constexpr std::uint32_t kWholeTree = 0xFFFFFFFFu;  // no node index: nodes.size() <= kMaxNodes

template <class Visit>
std::uint32_t walk(std::span<const Node> nodes, Visit&& visit) {
    if (nodes.empty() || nodes.size() > kMaxNodes) return 0;
    static_assert(kMaxTreeDepth <= 64, "one bit of went_left per level");
    // Pending right subtrees belong to distinct ancestors of the current node, so there are
    // at most `depth` of them, and depth < kMaxTreeDepth whenever one is pushed.
    std::uint32_t pending_end[kMaxTreeDepth];
    std::uint64_t went_left = 0;  // bit d: the ancestor at depth d has its right subtree pending
    std::uint32_t pending = 0, end = static_cast<std::uint32_t>(nodes.size()), depth = 0;
    for (std::uint32_t i = 0;; ++i) {
        const Node node = nodes[i];
        if (!visit(node, i, depth)) return i;
        if (node.is_leaf()) {
            if (end != i + 1) return i;
            if (pending == 0) return kWholeTree;  // end == nodes.size(): the root's range is complete
            // The next node, i + 1, roots the right subtree of the deepest ancestor that
            // went left (its end > i + 1).
            const auto level = static_cast<std::uint32_t>(std::bit_width(went_left)) - 1;
            went_left &= ~(std::uint64_t{1} << level);
            depth = level + 1;
            end = pending_end[--pending];
            continue;
        }
        const std::uint32_t right = node.right_child();
        if (right <= i + 1 || right >= end || depth >= kMaxTreeDepth) return i;
        pending_end[pending++] = end;
        went_left |= std::uint64_t{1} << depth;
        end = right;
        ++depth;
    }
}

bool bounds_ok(const Box& b) {
    for (int a = 0; a < 3; ++a)
        if (!(abs(b.lo[a]) <= kMaxCoordinate) || !(abs(b.hi[a]) <= kMaxCoordinate) || !(b.lo[a] <= b.hi[a]))
            return false;  // also rejects NaN and infinities
    return true;
}

// The cell of node `target` of a tree whose layout is valid down to `target`: the root
// cell cut by the splits on the path to it, found by descending from the root
// (O(depth), no stack).
Box cell_of(std::span<const Node> nodes, Box cell, std::uint32_t target) {
    for (std::uint32_t i = 0; i != target;) {
        const Node& n = nodes[i];
        if (target < n.right_child()) {
            cell.hi[n.axis()] = n.split();
            i = i + 1;
        } else {
            cell.lo[n.axis()] = n.split();
            i = n.right_child();
        }
    }
    return cell;
}

}  // namespace

namespace detail {

TreeFault check_tree(const TreeView& tree) {
    using At = TreeFault::At;
    if (!bounds_ok(tree.bounds)) return {At::bounds, 0};
    // Every reference, used by a leaf or not, so this is O(references) even when hostile
    // leaves overlap.
    for (std::size_t i = 0; i < tree.references.size(); ++i)
        if (tree.references[i] >= tree.primitive_count) return {At::reference, static_cast<std::uint32_t>(i)};
    std::uint32_t depth = 0;
    const std::uint64_t ref_count = tree.references.size();
    const std::uint32_t bad = walk(tree.nodes, [&](const Node& n, std::uint32_t, std::uint32_t d) {
        depth = d > depth ? d : depth;
        if (n.is_leaf()) return std::uint64_t{n.first_reference()} + n.reference_count() <= ref_count;
        // Split distances are only bounded for |split| <= 2^100 (detail/float_bounds.hpp).
        return is_finite(n.split()) && abs(n.split()) <= kMaxCoordinate;
    });
    if (bad != kWholeTree) return {At::node, bad};
    if (depth != tree.depth) return {At::depth, 0};
    return {};
}

}  // namespace detail

Status validate_tree(const TreeView& tree) { return detail::check_tree(tree).ok() ? Status::ok : Status::invalid_tree; }

std::uint32_t measure_depth(std::span<const Node> nodes) {
    std::uint32_t depth = 0;
    const std::uint32_t bad = walk(nodes, [&](const Node&, std::uint32_t, std::uint32_t d) {
        depth = d > depth ? d : depth;
        return true;
    });
    return bad == kWholeTree ? depth : kMaxTreeDepth + 1;
}

// O(nodes * depth): each node's cell is re-derived from the root (cell_of) rather than kept
// on a stack of cells.
TreeStatistics tree_statistics(const TreeView& tree, float traversal_cost, float intersection_cost) {
    TreeStatistics s;
    const double root_area = tree.bounds.surface_area();
    walk(tree.nodes, [&](const Node& n, std::uint32_t index, std::uint32_t) {
        // The probability that a ray hitting the root also hits a cell is SA(cell) /
        // SA(root) (MacDonald & Booth 1990); a zero-area root makes every ratio 1.
        const double area = cell_of(tree.nodes, tree.bounds, index).surface_area();
        const double p = root_area > 0.0 ? area / root_area : 1.0;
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
