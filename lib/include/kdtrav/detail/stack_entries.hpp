// SPDX-License-Identifier: Apache-2.0
// What a stack-based traversal keeps per pending far child: a policy, chosen by template
// parameter, so the traversal loops are written once for both layouts.
//
// ThreeValueEntries: the node and its ray interval [t0, t1] (12 bytes). This is the classic
//   entry of the recursive traversals (survey section 3.2, Algorithm 2).
// TwoValueEntries: the node and its exit distance t1 only (8 bytes), after Zlatuska and
//   Havran, "Ray Tracing on a GPU with CUDA -- Comparative Study of Three Algorithms",
//   WSCG 2010 (survey section 5.4): "the entry distance can be taken as exit distance of
//   the traversed node". Memory per ray drops from 12 to 8 bytes per stack level.
//
// The interface every policy offers (the StackEntries concept of contracts.hpp; the
// traversal holds one per query):
//   struct Entry;                                         // what the stack stores
//   explicit Policy(float root_t0);                       // the query's root entry distance
//   Entry far_entry(const SplitCrossing&, float t0, float t1) const;
//   Entry near_entry(const SplitCrossing&, float t0) const;
//   void leaf_exit(float t1);                             // after each leaf, its exit distance
//   float entry_distance(const Entry&) const;             // t0 when the entry is popped
//   static float exit_distance(const Entry&);             // t1
//   static std::uint32_t node(const Entry&);
#pragma once
#include <concepts>
#include <cstdint>

#include "kdtrav/detail/float_bounds.hpp"
#include "kdtrav/detail/split_crossing.hpp"
#include "kdtrav/detail/stacks.hpp"
#include "kdtrav/node.hpp"

namespace kdtrav::detail {

// What a stack-based traversal keeps per pending far child (stack_entries.hpp).
template <class E>
concept StackEntries = requires(E& entries, const E& read, const SplitCrossing& c, float t,
                                const typename E::Entry& entry) {
    E(t);                                                            // from the root entry distance
    { read.far_entry(c, t, t) } -> std::same_as<typename E::Entry>;  // the far child of a crossing
    { read.near_entry(c, t) } -> std::same_as<typename E::Entry>;
    entries.leaf_exit(t);                                   // after each leaf, its exit distance
    { read.entry_distance(entry) } -> std::same_as<float>;  // t0 when popped
    { E::exit_distance(entry) } -> std::same_as<float>;     // t1
    { E::node(entry) } -> std::same_as<std::uint32_t>;
};

class ThreeValueEntries {
public:
    static constexpr bool two_values = false;

    using Entry = NodeInterval;

    explicit constexpr ThreeValueEntries(float /*root_t0*/) {}

    constexpr Entry far_entry(const SplitCrossing& c, float /*t0*/, float t1) const {
        return {c.far_child, c.far_t0, t1};
    }
    constexpr Entry near_entry(const SplitCrossing& c, float t0) const { return {c.near_child, t0, c.near_t1}; }
    constexpr void leaf_exit(float /*t1*/) {}
    constexpr float entry_distance(const Entry& e) const { return e.t0; }
    static constexpr float exit_distance(const Entry& e) { return e.t1; }
    static constexpr std::uint32_t node(const Entry& e) { return e.node; }
};

// Two values per entry, kept exactly as conservative as three.
//
// A far entry pushed at node N waits while N's near subtree is traversed; when it is
// popped, the last leaf L visited lies in that near subtree. Exit distances only shrink on
// the way down (near child: min(t1, t_hi); far child and popped entries: the pusher's t1),
// so L's exit <= N's near_t1 = min(t1, t_hi), where [t_lo, t_hi] is the widened split
// distance (detail/split_crossing.hpp). The recovery widening kRecoverEntry (four times the
// split distance's, detail/float_bounds.hpp) is nondecreasing and satisfies
// widen_down(t_hi, kRecoverEntry) <= t_lo for every number t (docs/robustness.md section 2), so
//     widen_down(exit of L, kRecoverEntry) <= widen_down(t_hi, kRecoverEntry) <= t_lo <= far_t0,
// i.e. the recovered entry distance is never later than the three-value one: the far
// child's interval can only grow (by about 2^-20 |t|), and segment coverage (SC,
// docs/contract.md) holds.
//
// The argument needs the split distance to be a number. When it is NaN (a ray lying in the
// plane, an origin beyond kMaxCoordinate) cross_split leaves both children with the parent's whole
// interval, so the far child's entry is the parent's t0, which the near side's exit does not
// bound. Such an entry is flagged in bit 31 of the node word (node indices are < 2^30) and
// restarts from the root entry distance, a lower bound of every t0 of the query. The flag is
// set whenever the crossing clipped neither interval (far_t0 == t0 and near_t1 == t1), which
// covers every NaN and, rarely, a crossing whose widened interval contains [t0, t1]; then
// the restart costs a few extra steps and nothing else.
//
// Every recovered t0 is also raised to the root entry distance: still a lower bound, and it
// keeps t0 >= tmin >= 0, which the origin-based classification relies on.
class TwoValueEntries {
public:
    static constexpr bool two_values = true;
    static constexpr std::uint32_t kRestartFromRoot = 1u << 31;
    static_assert(kMaxNodes <= kRestartFromRoot, "node indices leave bit 31 free");

    struct Entry {
        std::uint32_t word;  // node index | kRestartFromRoot
        float t1;
    };
    static_assert(sizeof(Entry) == 8, "two 4-byte values");

    explicit constexpr TwoValueEntries(float root_t0) : root_t0_(root_t0), last_exit_(root_t0) {}

    constexpr Entry far_entry(const SplitCrossing& c, float t0, float t1) const {
        const bool unclipped = !(c.far_t0 > t0) && !(c.near_t1 < t1);
        return {c.far_child | (unclipped ? kRestartFromRoot : 0u), t1};
    }
    constexpr Entry near_entry(const SplitCrossing& c, float /*t0*/) const { return {c.near_child, c.near_t1}; }
    constexpr void leaf_exit(float t1) { last_exit_ = t1; }
    constexpr float entry_distance(const Entry& e) const {
        if (e.word & kRestartFromRoot) return root_t0_;
        const float t = widen_down(last_exit_, kRecoverEntry);
        return t > root_t0_ ? t : root_t0_;
    }
    static constexpr float exit_distance(const Entry& e) { return e.t1; }
    static constexpr std::uint32_t node(const Entry& e) { return e.word & ~kRestartFromRoot; }

private:
    float root_t0_;
    float last_exit_;
};

static_assert(StackEntries<ThreeValueEntries> && StackEntries<TwoValueEntries>);

}  // namespace kdtrav::detail
