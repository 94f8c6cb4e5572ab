// SPDX-License-Identifier: Apache-2.0
// The stack-based ("recursive") traversal loop of survey section 3.2, Algorithm 2, written
// once and parameterized by
//   Classifier: how the near and far child of an inner node are chosen and which of them
//               the segment touches (a callable returning a SplitCrossing), and
//   Entries:    what a stack entry holds (detail/stack_entries.hpp: three values or two).
// The named variants (recursive-origin, recursive-direction-2v, ...) are instances.
//
// Step bound: each node has exactly one parent and is entered at most once per query: the
// root once; a child only from its parent, which enters it directly or pushes it once, and
// each pushed entry is popped at most once. So a query takes at most nodes.size() steps.
// Stack bound: the pending entries are far children of distinct ancestors of the current
// node, so at most tree.depth of them; prepare() refuses deeper trees.
#pragma once
#include <cstddef>

#include "kdtrav/detail/query_context.hpp"
#include "kdtrav/detail/stack_entries.hpp"
#include "kdtrav/detail/stack_preparation.hpp"
#include "kdtrav/detail/stacks.hpp"

namespace kdtrav::detail {

// Near/far by the sign of the direction (Keller 1998, Wald 2004): cross_split itself.
struct DirectionClassifier {
    explicit constexpr DirectionClassifier(const Ray&) {}
    constexpr SplitCrossing operator()(const RayPrecomputed& pre, const Node& node, std::uint32_t index, float t0,
                                       float t1) const {
        return cross_split(pre, node, index, t0, t1);
    }
};

template <class Classifier, StackEntries Entries, std::uint32_t StackCapacity>
struct StackTraversal : StackPreparation<StackCapacity> {
    using typename StackPreparation<StackCapacity>::Data;
    using Entry = typename Entries::Entry;
    static constexpr std::size_t stack_bytes = sizeof(Entry) * StackCapacity;

    template <Query Q, class Intersector, class Observer>
    static Hit trace(const Data& d, const Ray& ray, const Intersector& intersector, Observer& observer) {
        return run_query<Q, StackTraversal>(d.tree, ray, intersector, observer);
    }

    template <class Context>
    KDTRAV_INLINE static void walk(Context& q, const RayPrecomputed& pre, TInterval interval) {
        const TreeView& tree = q.tree;
        const Classifier classify(q.ray);
        Entries entries(interval.lo);
        FixedStack<Entry, StackCapacity> stack;
        std::uint32_t index = 0;
        float t0 = interval.lo, t1 = interval.hi;
        while (true) {
            Node node = tree.nodes[index];
            while (!node.is_leaf()) {
                q.observer.inner_node(index);
                const SplitCrossing c = classify(pre, node, index, t0, t1);
                if (!c.visit_near) {
                    index = c.far_child;
                    t0 = c.far_t0;
                } else {
                    if (c.visit_far) {
                        // The far child is usually far away in the depth-first layout;
                        // fetching it now hides the cache miss its pop would take.
                        prefetch(tree.nodes.data() + c.far_child);
                        stack.push(entries.far_entry(c, t0, t1), q.observer);
                    }
                    index = c.near_child;
                    t1 = c.near_t1;
                }
                node = tree.nodes[index];
            }
            q.visit_leaf(index, node, t0, t1);
            if (q.done()) return;
            entries.leaf_exit(t1);
            // The next cell that may still hold a hit no farther than the best one.
            Entry next;
            float next_t0;
            do {
                if (stack.empty()) return;
                next = stack.pop();
                next_t0 = entries.entry_distance(next);
            } while (next_t0 > q.best.t);
            index = Entries::node(next);
            t0 = next_t0;
            t1 = Entries::exit_distance(next);
        }
    }
};

}  // namespace kdtrav::detail
