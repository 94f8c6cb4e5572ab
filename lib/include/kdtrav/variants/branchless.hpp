// SPDX-License-Identifier: Apache-2.0
// branchless: the direction-based stack traversal without a branch on the near/far
// decision (Hapala 2009, after Benthin 2006; survey section 5.5, Algorithm 5 and Table 2).
// At each inner node both children are written to the stack and the stack pointer moves by
// the comparison bits:
//     c = "the far child is touched"      (cross_split's visit_far)
//     d = "the near child is not touched" (!visit_near)
//     stack[sp] = far;  sp += c;  stack[sp] = near;  sp -= d;   // the next node is stack[sp]
// which leaves on top: near (c = 0, d = 0), near above far (c = 1, d = 0), or far
// (c = 1, d = 1), exactly the three cases of Table 2. c = 0 with d = 1 cannot happen: the
// interval satisfies t0 <= t1 (root_interval checks it, and every child interval cross_split
// makes keeps it), and t0 > t_hi >= t_lo > t1 would contradict it; a NaN split distance gives
// c = 1, d = 0 (both children, unclipped), as in recursive-direction.
//
// The decisions are cross_split's and the pops skip the same entries, so this variant
// visits exactly the nodes recursive-direction visits, in the same order
// (tests/test_variants_stack.cpp checks it with a recording observer). The entry distance of
// the node on top never changes in a step (near only and both keep t0; far only means
// t0 > t_hi >= t_lo, so far_t0 = max(t0, t_lo) = t0), so it stays in a register; the stack
// supplies the node and t1, and t0 only when an entry is popped after a leaf.
//
// Memory per ray: tree.depth + 1 entries (the node on top is stored too, and a step writes
// one slot above the pending ones), 12 bytes each, or 8 with TwoValueEntries
// (branchless-2v). Step bound: nodes.size(), as for every stack traversal
// (detail/stack_traversal.hpp): the same nodes as recursive-direction.
#pragma once
#include <cstddef>
#include <span>

#include "kdtrav/detail/query_context.hpp"
#include "kdtrav/detail/stack_entries.hpp"
#include "kdtrav/detail/stack_preparation.hpp"

namespace kdtrav {

template <std::uint32_t StackCapacity = kMaxTreeDepth, class Entries = detail::ThreeValueEntries>
struct BranchlessT : detail::StackPreparation<StackCapacity> {
    static constexpr const char* name = Entries::two_values ? "branchless-2v" : "branchless";
    using typename detail::StackPreparation<StackCapacity>::Data;
    using Entry = typename Entries::Entry;
    static constexpr std::size_t stack_bytes = sizeof(Entry) * (StackCapacity + 1);

    template <Query Q, class Intersector, class Observer>
    static Hit trace(const Data& d, const Ray& ray, const Intersector& intersector, Observer& observer) {
        return detail::run_query<Q, BranchlessT>(d.tree, ray, intersector, observer);
    }

    template <class Context>
    KDTRAV_INLINE static void walk(Context& q, const RayPrecomputed& pre, detail::TInterval interval) {
        const TreeView& tree = q.tree;
        Entries entries(interval.lo);
        // slots[0, sp) are pending far children, slots[sp] the node being traversed. At an
        // inner node of depth k at most k entries are pending, so sp <= k and the write at
        // sp + c stays <= k + 1 <= tree.depth: tree.depth + 1 slots suffice. A raw array,
        // not detail/stacks.hpp's FixedStack: each step writes the slot above the top
        // whether or not it is kept, which is the point of the branch-free update.
        Entry slots[StackCapacity + 1];
        std::uint32_t sp = 0;
        std::uint32_t index = 0;
        float t0 = interval.lo, t1 = interval.hi;
        while (true) {
            Node node = tree.nodes[index];
            while (!node.is_leaf()) {
                q.observer.inner_node(index);
                const detail::SplitCrossing c = detail::cross_split(pre, node, index, t0, t1);
                slots[sp] = entries.far_entry(c, t0, t1);
                sp += static_cast<std::uint32_t>(c.visit_far);
                slots[sp] = entries.near_entry(c, t0);
                sp -= static_cast<std::uint32_t>(!c.visit_near);
                q.observer.stack_depth(sp);
                index = Entries::node(slots[sp]);
                t1 = Entries::exit_distance(slots[sp]);
                node = tree.nodes[index];
            }
            q.visit_leaf(index, node, t0, t1);
            if (q.done()) return;
            entries.leaf_exit(t1);
            // Pop to the next pending entry that may still hold a hit no farther than the
            // best one (the same rule as recursive-direction).
            do {
                if (sp == 0) return;
                --sp;
                t0 = entries.entry_distance(slots[sp]);
            } while (t0 > q.best.t);
            index = Entries::node(slots[sp]);
            t1 = Entries::exit_distance(slots[sp]);
        }
    }
};

using Branchless = BranchlessT<>;
using Branchless2v = BranchlessT<kMaxTreeDepth, detail::TwoValueEntries>;

}  // namespace kdtrav
