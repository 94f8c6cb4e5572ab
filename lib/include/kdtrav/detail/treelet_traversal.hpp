// SPDX-License-Identifier: Apache-2.0
// The stack traversal of detail/stack_traversal.hpp over the cache-line treelets of
// detail/treelets.hpp: the same classification (cross_widened, cross_split's, on the
// slot's split and axis), the same near/far order, the same pushes and pops, so every decision, every
// leaf interval and every hit is bit-identical to recursive-direction's; only where a
// node is read from differs. A position (treelets.hpp) takes the place of a node index.
//
// Step bound: a slot or leaf link stands for exactly one canonical node, and the
// traversal enters canonical nodes exactly as recursive-direction does (each at most once
// per query, detail/stack_traversal.hpp), so a query takes at most nodes.size() steps and
// makes at most references.size() tests. Stack bound: the pending entries are far
// children of distinct canonical ancestors, at most tree.depth <= kMaxTreeDepth.
#pragma once
#include <cstdint>

#include "kdtrav/detail/query_context.hpp"
#include "kdtrav/detail/split_crossing.hpp"
#include "kdtrav/detail/stacks.hpp"
#include "kdtrav/detail/treelet_distances_sse2.hpp"
#include "kdtrav/detail/treelets.hpp"

namespace kdtrav::detail {

// How a block's widened split distances are found: all seven at once when the descent
// enters the block, with SSE2 (detail/treelet_distances_sse2.hpp), or each when the descent
// reaches its slot (the portable path, which the Cortex-M build takes). The same bits.
#if defined(KDTRAV_TREELET_SSE2)
class SlotDistances {
public:
    explicit SlotDistances(const RayPrecomputed& pre) : lanes_(pre) {}
    KDTRAV_INLINE void enter(const RayPrecomputed& pre, const TreeletBlock& b) {
        block_distances(pre, lanes_, b, block_);
    }
    KDTRAV_INLINE TInterval of(const RayPrecomputed&, const TreeletBlock&, std::uint32_t slot) const {
        return block_.of(slot);
    }

private:
    RayLanes lanes_;
    BlockDistances block_;
};
#else
struct SlotDistances {
    explicit constexpr SlotDistances(const RayPrecomputed&) {}
    constexpr void enter(const RayPrecomputed&, const TreeletBlock&) {}
    KDTRAV_INLINE constexpr TInterval of(const RayPrecomputed& pre, const TreeletBlock& b, std::uint32_t slot) const {
        return split_distance(pre, static_cast<int>(b.code(slot)), b.split[slot]);
    }
};
#endif

// Where slot `slot` (0..14) of the block at position `base` (slot bits clear) leads: the
// slot itself when it holds an inner node, else its link.
KDTRAV_INLINE constexpr std::uint32_t resolve_slot(const TreeletBlock& b, std::uint32_t base, std::uint32_t slot) {
    return b.inner(slot) ? base | slot : b.link[kFirstLink[slot]];
}

struct TreeletTraversal {
    // Descends from `position` (an inner slot) through its block, pushing far children,
    // and returns the position the descent leaves the block for: another block's root or
    // a leaf.
    // The slots 2s + 1 and 2s + 2 are slot s's children, in the place of the canonical
    // node's index + 1 and right_child.
    template <class Context, class Stack>
    KDTRAV_INLINE static std::uint32_t descend_block(Context& q, const TreeletLayout& layout, const RayPrecomputed& pre,
                                                     SlotDistances& distances, std::uint32_t position, float& t0,
                                                     float& t1, Stack& stack) {
        const std::uint32_t block = position >> 3, base = position & ~7u;
        const TreeletBlock& b = layout.blocks[block];
        distances.enter(pre, b);
        std::uint32_t slot = position & 7u;
        while (true) {
            q.observer.inner_node(layout.canonical(q.tree, block, slot));
            const SplitCrossing c = cross_widened(pre, static_cast<int>(b.code(slot)), distances.of(pre, b, slot),
                                                  2 * slot + 1, 2 * slot + 2, t0, t1);
            if (!c.visit_near) {
                slot = c.far_child;
                t0 = c.far_t0;
            } else {
                if (c.visit_far) {
                    const std::uint32_t far = resolve_slot(b, base, c.far_child);
                    // A far child in another block or a leaf is usually far away; fetching
                    // it now hides the miss its pop would take.
                    if (far >> 3 != block) prefetch_position(q.tree, layout, far);
                    stack.push(NodeInterval{far, c.far_t0, t1}, q.observer);
                }
                slot = c.near_child;
                t1 = c.near_t1;
            }
            if (!b.inner(slot)) return b.link[kFirstLink[slot]];
        }
    }

    KDTRAV_INLINE static void prefetch_position(const TreeView& tree, const TreeletLayout& layout,
                                                std::uint32_t position) {
        if (position & kTreeletLeaf) {
            if (!(position & kTreeletEmpty)) prefetch(tree.nodes.data() + (position & kTreeletIndex));
        } else
            prefetch(layout.blocks.data() + (position >> 3));
    }

    template <class Context>
    KDTRAV_INLINE static void walk(Context& q, const TreeletLayout& layout, const RayPrecomputed& pre,
                                   TInterval interval) {
        FixedStack<NodeInterval, kMaxTreeDepth> stack;
        SlotDistances distances(pre);
        std::uint32_t position = layout.root_position();
        float t0 = interval.lo, t1 = interval.hi;
        while (true) {
            while (!(position & kTreeletLeaf))
                position = descend_block(q, layout, pre, distances, position, t0, t1, stack);
            const std::uint32_t leaf = position & kTreeletIndex;
            q.visit_leaf(leaf, (position & kTreeletEmpty) ? Node::leaf(0, 0) : q.tree.nodes[leaf], t0, t1);
            if (q.done()) return;
            // The next cell that may still hold a hit no farther than the best one.
            NodeInterval next;
            do {
                if (stack.empty()) return;
                next = stack.pop();
            } while (next.t0 > q.best.t);
            position = next.node;
            t0 = next.t0;
            t1 = next.t1;
        }
    }
};

}  // namespace kdtrav::detail
