// The stack-based ("recursive") traversal loop of survey section 3.2, Algorithm 2, written
// once and parameterized by
//   Order:   how the near and far child of an inner node are chosen and which of them the
//            segment touches (a callable returning a SplitCrossing), and
//   Entries: what a stack entry holds (stack_entry.hpp: three values or two).
// The named variants (recursive-origin, recursive-direction-2v, ...) are instances.
//
// Step bound: each node has exactly one parent and is entered at most once per query: the
// root once; a child only from its parent, which enters it directly or pushes it once, and
// each pushed entry is popped at most once. So a query takes at most nodes.size() steps.
// Stack bound: the pending entries are far children of distinct ancestors of the current
// node, so at most tree.depth of them; prepare() refuses deeper trees.
#pragma once
#include <cstddef>
#include <span>

#include "kdtrav/fixed_stack.hpp"
#include "kdtrav/stack_preparation.hpp"
#include "kdtrav/stack_entry.hpp"
#include "kdtrav/traversal_common.hpp"

namespace kdtrav {

// Near/far by the sign of the direction (Keller 1998, Wald 2004): cross_split itself.
struct DirectionOrder {
    explicit constexpr DirectionOrder(const Ray&) {}
    constexpr SplitCrossing operator()(const RayPrecomputed& pre, const Node& node, std::uint32_t index, float t0,
                                       float t1) const {
        return cross_split(pre, node, index, t0, t1);
    }
};

template <class Order, class Entries, std::uint32_t StackCapacity>
struct StackTraversal : StackPreparation<StackCapacity> {
    using typename StackPreparation<StackCapacity>::Data;
    using Entry = typename Entries::Entry;
    static constexpr std::size_t stack_bytes = sizeof(Entry) * StackCapacity;

    template <Query Q, class Intersector, class Observer>
    static Hit trace(const Data& d, const Ray& ray, Intersector& intersector, Observer& observer) {
        const TreeView& tree = d.tree;
        Hit best = initial_hit(ray);
        const RayPrecomputed pre(ray);
        const TInterval interval = root_interval(tree, pre, ray);
        if (!(interval.lo <= interval.hi)) return best;

        const Order order(ray);
        Entries entries(interval.lo);
        FixedStack<Entry, StackCapacity> stack;
        std::uint32_t index = 0;
        float t0 = interval.lo, t1 = interval.hi;
        while (true) {
            Node node = tree.nodes[index];
            while (!node.is_leaf()) {
                observer.inner_node(index);
                const SplitCrossing c = order(pre, node, index, t0, t1);
                if (!c.visit_near) {
                    index = c.far_child;
                    t0 = c.far_t0;
                } else {
                    if (c.visit_far) {
                        // The far child is usually far away in the depth-first layout;
                        // fetching it now hides the cache miss its pop would take.
                        prefetch(tree.nodes.data() + c.far_child);
                        stack.push(entries.far_entry(c, t0, t1));
                        observer.stack_depth(stack.size());
                    }
                    index = c.near_child;
                    t1 = c.near_t1;
                }
                node = tree.nodes[index];
            }
            intersect_leaf<Q>(tree, index, node, t0, t1, ray.tmin, intersector, best, observer);
            if (done_after_leaf<Q>(best)) return best;
            entries.leaf_exit(t1);
            // The next cell that may still hold a hit no farther than the best one.
            Entry next;
            float next_t0;
            do {
                if (stack.empty()) return best;
                next = stack.pop();
                next_t0 = entries.entry_distance(next);
            } while (next_t0 > best.t);
            index = Entries::node(next);
            t0 = next_t0;
            t1 = Entries::exit_distance(next);
        }
    }
};

}  // namespace kdtrav
