// SPDX-License-Identifier: Apache-2.0
// Streams of rays (survey section 6.4: prefetching and "software hyperthreading"): a
// batch of independent rays traced K at a time by one thread. The node walk is a chain of
// dependent loads (each node's address comes from its parent), so a single ray waits for
// every cache miss. Here each of K slots holds one ray's walk, resumable between two node
// fetches (detail/stack_traversal.hpp's StackWalk); the slots are advanced in turn, one
// node each, and after a slot's step has chosen its next node that node is prefetched, so
// its fetch overlaps the steps of the K - 1 other slots. A slot whose ray is complete
// takes the next ray of the batch.
//
// Each ray's walk is the one StackTraversal::walk runs to the end at once, from the same
// start as run_query (query_context.hpp): the same nodes, leaves and primitive tests in
// the same order, so the same hit, bit for bit, and the same events for its observer.
// Interleaving changes only when each ray's steps run, never what they compute.
//
// Memory: K slots on the caller's stack, each one ray's context, precomputation and walk
// (its stack of StackCapacity entries); nothing per batch, whatever its length.
#pragma once
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <type_traits>
#include <utility>

#include "kdtrav/detail/packet_traversal.hpp"
#include "kdtrav/detail/query_context.hpp"

namespace kdtrav::detail {

// One ray of the batch in flight: everything run_query keeps for it, and its walk. The
// observer is the ray's own (LaneObserver: the caller's, or none when null), so that a
// bounded query's meter sees exactly its own ray's events.
template <Query Q, class Walk, class Intersector, class Observer>
struct StreamSlot {
    using Test = decltype(std::declval<const Intersector&>().for_ray(std::declval<const Ray&>()));

    std::size_t ray;  // its index in the batch
    LaneObserver<Observer> observer;
    QueryContext<Q, Test, LaneObserver<Observer>> query;
    RayPrecomputed pre;
    TInterval interval;  // in the scene box; empty: nothing to walk
    Walk walk;

    StreamSlot(const TreeView& tree, const Ray& r, std::size_t index, const Intersector& intersector, Observer* o)
        : ray(index),
          observer{o},
          query(make_query<Q>(tree, r, intersector, observer)),
          pre(r),
          interval(root_interval(tree, pre, r)),
          walk(r, interval) {}

    constexpr bool walking() const { return interval.lo <= interval.hi; }
};

// Whether nodes a and b lie in one 64-byte cache line: the fetch of b then costs nothing
// after that of a.
KDTRAV_INLINE bool same_line(const Node* a, const Node* b) {
    return (reinterpret_cast<std::uintptr_t>(a) >> 6) == (reinterpret_cast<std::uintptr_t>(b) >> 6);
}

// One slot's turn: its walk enters nodes while the next one lies in the cache line of the
// last (a near child is the next node in the depth-first layout, often in the same line),
// and stops before the first that does not, which it prefetches for the slot's next turn.
// False when the slot's ray is complete.
template <class Slot>
KDTRAV_INLINE bool take_turn(const Node* nodes, Slot& s) {
    return s.walk.run(s.query, s.pre, [nodes](std::uint32_t from, std::uint32_t to) {
        if (same_line(nodes + from, nodes + to)) return true;
        prefetch(nodes + to);
        return false;
    });
}

// Traces rays[i] into hits[i] for every i, K rays in flight; ray i reports its events to
// *observer_of(i) (none when null). hits.size() >= rays.size().
template <Query Q, class Walk, std::uint32_t K, class Intersector, class ObserverOf>
void trace_stream(const TreeView& tree, std::span<const Ray> rays, const Intersector& intersector,
                  ObserverOf observer_of, std::span<Hit> hits) {
    static_assert(K >= 1, "a stream has at least one ray in flight");
    using Observer = std::remove_pointer_t<decltype(observer_of(std::size_t{0}))>;
    using Slot = StreamSlot<Q, Walk, Intersector, Observer>;
    // A finished slot is reused by emplacing the next ray's state in it (StreamSlot holds
    // references, so it is built in place, never assigned).
    std::optional<Slot> slots[K];
    std::uint32_t order[K];  // order[0, live): the live slots, in turn order
    std::size_t next = 0;
    // Starts the next ray of the batch that has a walk in slots[k], answering on the way
    // those that have none (malformed rays, rays that miss the scene box); false at the
    // batch's end.
    const auto start = [&](std::uint32_t k) {
        while (next < rays.size()) {
            const std::size_t i = next++;
            const Slot& s = slots[k].emplace(tree, rays[i], i, intersector, observer_of(i));
            if (s.walking()) return true;
            hits[i] = s.query.best;
        }
        return false;
    };
    std::uint32_t live = 0;
    while (live < K && start(live)) {
        order[live] = live;
        ++live;
    }
    while (live > 0) {
        for (std::uint32_t k = 0; k < live;) {
            Slot& s = *slots[order[k]];
            if (take_turn(tree.nodes.data(), s)) {
                ++k;
                continue;
            }
            hits[s.ray] = s.query.best;
            if (start(order[k])) {
                ++k;
                continue;
            }
            // The batch has no ray left: the last live slot moves here and runs this round.
            order[k] = order[--live];
        }
    }
}

}  // namespace kdtrav::detail
