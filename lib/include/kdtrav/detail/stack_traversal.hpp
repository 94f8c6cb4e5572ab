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

// One query's walk, resumable between two node fetches: the node to enter next, its ray
// interval, and the pending far children. StackTraversal::walk runs it to the end at once;
// a stream (detail/stream_traversal.hpp) advances several of them in turn, one node each,
// so that the fetch of one ray's next node overlaps the others' work.
template <class Classifier, StackEntries Entries, std::uint32_t StackCapacity>
class StackWalk {
public:
    using Entry = typename Entries::Entry;

    KDTRAV_INLINE StackWalk(const Ray& ray, TInterval interval)
        : classify_(ray), entries_(interval.lo), t0_(interval.lo), t1_(interval.hi) {}

    // The node the walk enters next.
    constexpr std::uint32_t node() const { return index_; }

    // Enters the inner node node() (which is `node`): moves to the child the segment
    // crosses first, pushing the other one if the segment crosses it too.
    template <class Context>
    KDTRAV_INLINE void descend(Context& q, const RayPrecomputed& pre, const Node& node) {
        q.observer.inner_node(index_);
        const SplitCrossing c = classify_(pre, node, index_, t0_, t1_);
        if (!c.visit_near) {
            index_ = c.far_child;
            t0_ = c.far_t0;
            return;
        }
        if (c.visit_far) {
            // The far child is usually far away in the depth-first layout; fetching it
            // now hides the cache miss its pop would take.
            prefetch(q.tree.nodes.data() + c.far_child);
            stack_.push(entries_.far_entry(c, t0_, t1_), q.observer);
        }
        index_ = c.near_child;
        t1_ = c.near_t1;
    }

    // Visits the leaf node() (which is `leaf`), then pops the next cell that may still
    // hold a hit no farther than the best one. False when the query is complete.
    template <class Context>
    KDTRAV_INLINE bool leave(Context& q, const Node& leaf) {
        q.visit_leaf(index_, leaf, t0_, t1_);
        if (q.done()) return false;
        entries_.leaf_exit(t1_);
        Entry next;
        float next_t0;
        do {
            if (stack_.empty()) return false;
            next = stack_.pop();
            next_t0 = entries_.entry_distance(next);
        } while (next_t0 > q.best.t);
        index_ = Entries::node(next);
        t0_ = next_t0;
        t1_ = Entries::exit_distance(next);
        return true;
    }

    // Enters node() whichever kind it is; false when the query is complete.
    template <class Context>
    KDTRAV_INLINE bool step(Context& q, const RayPrecomputed& pre) {
        const Node node = q.tree.nodes[index_];
        if (node.is_leaf()) return leave(q, node);
        descend(q, pre, node);
        return true;
    }

private:
    Classifier classify_;
    Entries entries_;
    FixedStack<Entry, StackCapacity> stack_;
    std::uint32_t index_ = 0;
    float t0_, t1_;
};

template <class Classifier, StackEntries Entries, std::uint32_t StackCapacity>
struct StackTraversal : StackPreparation<StackCapacity> {
    using typename StackPreparation<StackCapacity>::Data;
    using Walk = StackWalk<Classifier, Entries, StackCapacity>;
    using Entry = typename Entries::Entry;
    static constexpr std::size_t stack_bytes = sizeof(Entry) * StackCapacity;

    template <Query Q, class Intersector, class Observer>
    static Hit trace(const Data& d, const Ray& ray, const Intersector& intersector, Observer& observer) {
        return run_query<Q, StackTraversal>(d.tree, ray, intersector, observer);
    }

    template <class Context>
    KDTRAV_INLINE static void walk(Context& q, const RayPrecomputed& pre, TInterval interval) {
        const TreeView& tree = q.tree;
        Walk w(q.ray, interval);
        while (true) {
            Node node = tree.nodes[w.node()];
            while (!node.is_leaf()) {
                w.descend(q, pre, node);
                node = tree.nodes[w.node()];
            }
            if (!w.leave(q, node)) return;
        }
    }
};

}  // namespace kdtrav::detail
