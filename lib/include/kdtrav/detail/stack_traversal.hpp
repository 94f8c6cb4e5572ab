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
#include <cstdint>

#include "kdtrav/detail/query_context.hpp"
#include "kdtrav/detail/stack_entries.hpp"
#include "kdtrav/detail/stack_preparation.hpp"
#include "kdtrav/detail/stacks.hpp"

namespace kdtrav::detail {

// c ? a : b by a mask: GCC compiles an integer ?: into a branch where it guesses a branch is
// cheaper, and this one would be mispredicted as often as the crossing.
KDTRAV_INLINE constexpr std::uint32_t pick(bool c, std::uint32_t a, std::uint32_t b) {
    return b ^ ((a ^ b) & (0u - static_cast<std::uint32_t>(c)));
}

// Near/far by the sign of the direction (Keller 1998, Wald 2004): cross_split itself.
struct DirectionClassifier {
    explicit constexpr DirectionClassifier(const Ray&) {}
    constexpr SplitCrossing operator()(const RayPrecomputed& pre, const Node& node, std::uint32_t index, float t0,
                                       float t1) const {
        return cross_split(pre, node, index, t0, t1);
    }
};

// One query's walk, resumable between two node fetches: where it is (a Cursor: the node to
// enter next, its ray interval and the number of pending far children) and the pending far
// children. StackTraversal::walk runs it to the end at once; a stream
// (detail/stream_traversal.hpp) runs several of them in turns, so that the fetch of one ray's
// next node overlaps the others' work. descend and leave move a cursor the caller holds in a
// local, which the compiler keeps in registers (the stack height too: as a member next to the
// entries it would be stored and reloaded at every push, since an entry's store might alias it).
//
// The push comes in two forms (Push). branch: the branches of survey Algorithm 2. branch_free:
// the far entry is written above the top whether or not it is kept, and kept (the height
// grows) iff both children are crossed; the slot exists, since at an inner node of depth k at
// most k entries are pending (far children of distinct ancestors) and k < tree.depth <=
// StackCapacity (prepare() refuses deeper trees). Which children a segment crosses is close to
// a coin toss per node on incoherent rays (callgrind's branch simulation, bunny random rays:
// the branch on "both" mispredicted 47% of the time), and there branch_free is faster
// (harness, bunny random 1.10x); on coherent rays the branches are predicted and the
// unconditional store costs more than they do (bunny primary 0.83x). So recursive-direction
// keeps the branches and the streams, which are for incoherent batches, take branch_free.
// The move to the next node keeps its branch in both: made branch-free too, it put the
// compare on the node fetch's dependent chain and was slower.
enum class Push : std::uint8_t { branch, branch_free };

template <class Classifier, StackEntries Entries, std::uint32_t StackCapacity, Push kPush = Push::branch>
class StackWalk {
public:
    using Entry = typename Entries::Entry;
    struct Cursor {
        std::uint32_t node;
        float t0, t1;
        std::uint32_t pending;  // entries of stack_ in use
    };

    KDTRAV_INLINE StackWalk(const Ray& ray, TInterval interval)
        : classify_(ray), entries_(interval.lo), at_{0, interval.lo, interval.hi, 0} {}

    // Where the walk stopped: the node it enters next.
    constexpr const Cursor& cursor() const { return at_; }

    // Enters the inner node c.node (which is `node`): moves c to the child the segment
    // crosses first, pushing the other one if the segment crosses it too.
    template <class Context>
    KDTRAV_INLINE void descend(Context& q, const RayPrecomputed& pre, const Node& node, Cursor& at) {
        q.observer.inner_node(at.node);
        const SplitCrossing c = classify_(pre, node, at.node, at.t0, at.t1);
        if constexpr (kPush == Push::branch) {
            if (!c.visit_near) {
                at.node = c.far_child;
                at.t0 = c.far_t0;
                return;
            }
            if (c.visit_far) {
                // The far child is usually far away in the depth-first layout; fetching it
                // now hides the cache miss its pop would take.
                prefetch(q.tree.nodes.data() + c.far_child);
                stack_[at.pending++] = entries_.far_entry(c, at.t0, at.t1);
                q.observer.stack_depth(at.pending);
            }
            at.node = c.near_child;
            at.t1 = c.near_t1;
        } else {
            const bool both = c.visit_near & c.visit_far;
            stack_[at.pending] = entries_.far_entry(c, at.t0, at.t1);
            at.pending += both;
            if (both) q.observer.stack_depth(at.pending);
            at.node = c.visit_near ? c.near_child : c.far_child;
            // The far child's prefetch as above; without a push the address is the next
            // node's, which is fetched next anyway.
            prefetch(q.tree.nodes.data() + pick(both, c.far_child, at.node));
            at.t0 = c.visit_near ? at.t0 : c.far_t0;
            at.t1 = c.visit_near ? c.near_t1 : at.t1;
        }
    }

    // Visits the leaf c.node (which is `leaf`), then moves c to the next cell that may
    // still hold a hit no farther than the best one. False when the query is complete.
    template <class Context>
    KDTRAV_INLINE bool leave(Context& q, const Node& leaf, Cursor& at) {
        q.visit_leaf(at.node, leaf, at.t0, at.t1);
        if (q.done()) return false;
        entries_.leaf_exit(at.t1);
        Entry next;
        float next_t0;
        do {
            if (at.pending == 0) return false;
            next = stack_[--at.pending];
            next_t0 = entries_.entry_distance(next);
        } while (next_t0 > q.best.t);
        at.node = Entries::node(next);
        at.t0 = next_t0;
        at.t1 = Entries::exit_distance(next);
        return true;
    }

    // Enters nodes from where the walk stopped while more(from, to) says so for each move
    // from node `from` to node `to`; then stops before `to`. False when the query is
    // complete.
    template <class Context, class More>
    KDTRAV_INLINE bool run(Context& q, const RayPrecomputed& pre, More more) {
        Cursor at = at_;
        while (true) {
            const std::uint32_t from = at.node;
            const Node node = q.tree.nodes[from];
            if (!node.is_leaf())
                descend(q, pre, node, at);
            else if (!leave(q, node, at))
                return false;
            if (!more(from, at.node)) break;
        }
        at_ = at;
        return true;
    }

private:
    Classifier classify_;
    Entries entries_;
    Entry stack_[StackCapacity];
    Cursor at_;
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
        typename Walk::Cursor at = w.cursor();
        while (true) {
            Node node = tree.nodes[at.node];
            while (!node.is_leaf()) {
                w.descend(q, pre, node, at);
                node = tree.nodes[at.node];
            }
            if (!w.leave(q, node, at)) return;
        }
    }
};

}  // namespace kdtrav::detail
