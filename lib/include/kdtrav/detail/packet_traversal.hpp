// SPDX-License-Identifier: Apache-2.0
// Packet traversal (Wald, Slusallek, Benthin and Wagner, "Interactive Rendering with
// Coherent Ray Tracing", 2001; survey section 4.2): the rays of a packet descend the tree
// together, each with its own parameter interval, and the packet enters a node when any
// of its rays needs it. One node fetch and one stack entry serve every ray of the packet.
//
// ONE CONTRACT PER RAY. Each lane makes, at every node, exactly the decision the
// single-ray stack traversal (detail/stack_traversal.hpp, recursive-direction) makes for
// that ray alone, from the same floats:
// - the split distance and its widening are cross_split's (RayPrecomputed's two formulas,
//   split_distances below);
// - a lane needs a child exactly when its interval there is not empty. For a lane whose
//   own interval [t0, t1] is not empty, near = [t0, min(t1, t_hi)] is not empty iff
//   cross_split's visit_near (!(t0 > t_hi)), and far = [max(t0, t_lo), t1] iff its
//   visit_far (NaN bounds leave the interval whole, as there);
// - the near child is the same for every lane, because a packet only ever holds rays
//   whose direction components have the same sign bits (trace_packet splits a packet by
//   octant), so every lane sees its leaves in its own single-ray order;
// - the single-ray loop drops a popped entry when its entry distance lies beyond the
//   best hit, and so does each lane here. A lane that needed only the far child of a node
//   (which the single-ray loop enters at once, with no such test) passes the test anyway:
//   its near interval [t0, min(t1, t_hi)] is empty, so t_lo <= t_hi < t0 and its far
//   interval starts at its own t0, which is no later than its best hit (every interval a
//   lane holds starts no later than its best: popped ones by the test, children by
//   inheriting t0 or this argument), and its best hit cannot change while the packet
//   walks the near subtree, where the lane is idle.
// Every lane therefore hands the same primitives, in the same order, to the same
// intersector as the single-ray traversal, and gets the same hit, bit for bit, with
// the same tie-break; its observer sees the same inner nodes, leaves and tests.
//
// Step bound: the packet enters each node at most once per octant group (each node has
// one parent; an entry is pushed once and popped once), and each lane at most the nodes
// its single-ray traversal enters. Stack bound: pending entries are far children of
// distinct ancestors, so at most tree.depth of them.
//
// The classification at inner nodes runs on the SIMD lanes of an instruction set (Simd:
// detail::BaselineLanes, SSE2 on x86-64, for the registry's variants; the tool compiles the
// walks for AVX2 and AVX-512 too, tools/isa.hpp) through detail/packet_crossing.hpp; the
// portable loops (Simd = NoLanes) are what the Cortex-M build runs. Every function here
// that is not inlined has Simd among its template arguments, so code compiled for a wider
// instruction set never shares a symbol with the baseline's.
#pragma once
#include <bit>
#include <cstdint>
#include <span>
#include <type_traits>
#include <utility>

#include "kdtrav/detail/packet_crossing.hpp"
#include "kdtrav/detail/packet_leaf.hpp"
#include "kdtrav/detail/query_context.hpp"
#include "kdtrav/detail/stacks.hpp"

// The functions kept out of line (walk_packet, shaft_reaches_primitives) inline everything
// they call but what the library itself keeps out of line: so a translation unit compiled
// for a wider instruction set (tools/trace_isa.cpp) emits no out-of-line copy of a shared
// inline function that the baseline code could be linked to.
#if defined(__GNUC__) || defined(__clang__)
#define KDTRAV_PACKET_FLATTEN [[gnu::flatten]]
#else
#define KDTRAV_PACKET_FLATTEN
#endif

namespace kdtrav::detail {

// The per-lane values of RayPrecomputed, one array per axis, so that the lane loops read
// consecutive floats.
template <std::uint32_t Lanes>
struct PacketRays {
    float org[3][Lanes];
    float inv_dir[3][Lanes];
    float divisor[3][Lanes];
    std::int32_t negative[3][Lanes];  // the direction's sign bit: cross_split's near child is the right one

    constexpr void set(std::uint32_t lane, const RayPrecomputed& pre) {
        for (int a = 0; a < 3; ++a) {
            org[a][lane] = pre.org[a];
            inv_dir[a][lane] = pre.inv_dir[a];
            divisor[a][lane] = pre.divisor[a];
            negative[a][lane] = pre.dir_negative[a] ? 1 : 0;
        }
    }
};

// An observer that also wants the packet's own work: packet_inner_node(index, lanes,
// skipped) once per inner node the packet enters, with the lanes that enter it; skipped
// when the entry search stepped over it without classifying the lanes. The lanes' own
// inner_node events are the single-ray ones either way (packet-shaft-N: some of them).
template <class O>
concept PacketNodeObserver = requires(O& o, std::uint32_t index, LaneMask lanes, bool skipped) {
    o.packet_inner_node(index, lanes, skipped);
};

// And the nodes a shaft's search probed (packet-shaft-N), once per search.
template <class O>
concept ShaftProbeObserver = requires(O& o, std::uint32_t nodes) {
    o.shaft_probes(nodes);
};

// And the empty leaves a shaft left out for a lane (packet-shaft-N): leaves the lane's
// single-ray traversal may enter in a side the shaft skips, because no lane of it can
// reach a reference there. They are not steps (the lane does not enter them), so they
// reach only the observers that ask; the verifier counts their cells toward segment
// coverage (SC), so that what the shaft skips is checked against the exact segment too.
template <class O>
concept LeftOutLeafObserver = requires(O& o, std::uint32_t index, const Node& node) {
    o.left_out_leaf(index, node);
};

// An observer for one lane: it forwards the lane's events to the caller's observer, or
// drops them (inner == nullptr). A bounded query's meter (budget.hpp) is forwarded too, so
// a lane traced with one sees its budget exactly as a single-ray query does.
template <class Observer>
struct LaneObserver {
    Observer* inner = nullptr;

    constexpr void inner_node(std::uint32_t i) {
        if (inner) inner->inner_node(i);
    }
    constexpr void leaf(std::uint32_t i, const Node& n, float t0, float t1) {
        if (inner) inner->leaf(i, n, t0, t1);
    }
    constexpr void primitive_test(std::uint32_t i) {
        if (inner) inner->primitive_test(i);
    }
    constexpr void stack_depth(std::uint32_t d) {
        if (inner) inner->stack_depth(d);
    }
    constexpr void restart() {}
    constexpr void backtrack() {}
    constexpr void rope_follow() {}
    constexpr void spill() {}

    // The packet-level event (PacketNodeObserver), for the observers that count it.
    constexpr void packet_inner_node(std::uint32_t i, LaneMask lanes, bool skipped) {
        if constexpr (PacketNodeObserver<Observer>)
            if (inner) inner->packet_inner_node(i, lanes, skipped);
    }
    constexpr void shaft_probes(std::uint32_t nodes) {
        if constexpr (ShaftProbeObserver<Observer>)
            if (inner) inner->shaft_probes(nodes);
    }
    // Whether left_out_leaf reaches anyone: the shaft finds the leaves again only then.
    static constexpr bool reports_left_out = LeftOutLeafObserver<Observer>;
    constexpr void left_out_leaf(std::uint32_t i, const Node& n) {
        if constexpr (reports_left_out)
            if (inner) inner->left_out_leaf(i, n);
    }

    constexpr bool leaf_allowed() { return !inner || inner->leaf_allowed(); }
    constexpr bool take_test() { return !inner || inner->take_test(); }
    constexpr bool exhausted() const { return inner && inner->exhausted(); }
};

template <class O>
inline constexpr bool is_budget_meter<LaneObserver<O>> = is_budget_meter<O>;

// How a packet walks: split by octant (packet-N), the same from each octant group's entry
// node (packet-entry-N) or from its shaft's (packet-shaft-N), or all lanes together
// whatever their directions (packet-omni-N).
enum class PacketWalk { octant_groups, entry_search, shaft, omnidirectional };

// What an omnidirectional entry owes its reversed lanes (omni_step): they need the entry's
// sibling after it, with the intervals their parent's classification gives them there.
struct Deferral {
    std::uint32_t parent;  // the node whose two children the reversed lanes visit
    LaneMask reversed;     // the entry's interval of these lanes is their interval at parent
};
struct NoDeferral {};

// A pending child: its node, the lanes whose interval in it is not empty, and the
// intervals.
template <std::uint32_t Lanes, PacketWalk Walk>
struct PacketEntry {
    std::uint32_t node;
    LaneMask lanes;
    LaneIntervals<Lanes> t;
    [[no_unique_address]] std::conditional_t<Walk == PacketWalk::omnidirectional, Deferral, NoDeferral> deferral;
};

// The near and far children of an inner node for every lane (cross_split per lane).
template <std::uint32_t Lanes>
struct PacketCrossing {
    LaneMask near = 0, far = 0;  // lanes whose child interval is not empty
    float near_t1[Lanes];        // near child: [t0, near_t1]
    float far_t0[Lanes];         // far child: [far_t0, t1]
};

// RayPrecomputed::distance_to_plane for every lane: the product first, for all lanes at
// once; the division only where the product is NaN (a tiny or huge direction component,
// a ray in the plane), which is rare, so the common case has no division and no branch
// per lane. The same formulas give the same bits as the scalar traversal.
template <std::uint32_t Lanes>
KDTRAV_INLINE constexpr void split_distances(const PacketRays<Lanes>& rays, int axis, float split, float (&t)[Lanes]) {
    bool any_nan = false;
    for (std::uint32_t i = 0; i < Lanes; ++i) {
        t[i] = (split - rays.org[axis][i]) * rays.inv_dir[axis][i];
        any_nan |= t[i] != t[i];
    }
    if (any_nan) [[unlikely]]
        for (std::uint32_t i = 0; i < Lanes; ++i)
            if (t[i] != t[i]) t[i] = (split - rays.org[axis][i]) / rays.divisor[axis][i];
}

// The lanes whose flag is set, as a LaneMask.
template <std::uint32_t Lanes>
KDTRAV_INLINE constexpr LaneMask lane_bits(const std::int32_t (&flags)[Lanes]) {
    LaneMask m = 0;
    for (std::uint32_t i = 0; i < Lanes; ++i) m |= static_cast<LaneMask>(flags[i] & 1) << i;
    return m;
}

// The lanes whose a[i] > b[i]: on the widest lanes of Simd's instruction set whose width
// divides the packet, the portable loop where there are none; the same comparison either way.
template <class Simd, std::uint32_t Lanes>
KDTRAV_INLINE constexpr LaneMask lanes_beyond(const float (&a)[Lanes], const float (&b)[Lanes]) {
    using L = CrossingLanes<Simd, Lanes>;
    LaneMask m = 0;
    if constexpr (SimdLanes<L>) {
        for (std::uint32_t k = 0; k < Lanes; k += L::kWidth) m |= LaneMask{beyond_simd<L>(a + k, b + k)} << k;
    } else {
        std::int32_t flags[Lanes];
        for (std::uint32_t i = 0; i < Lanes; ++i) flags[i] = a[i] > b[i];
        m = lane_bits(flags);
    }
    return m;
}

// dst = src, lane by lane: on Simd's lanes as the classification loads them, so that a
// wide load of the copy forwards from stores of its own width.
template <class Simd, std::uint32_t Lanes>
KDTRAV_INLINE constexpr void copy_lanes(float (&dst)[Lanes], const float (&src)[Lanes]) {
    using L = CrossingLanes<Simd, Lanes>;
    if constexpr (SimdLanes<L>) {
        for (std::uint32_t k = 0; k < Lanes; k += L::kWidth) store(dst + k, L::load(src + k));
    } else {
        for (std::uint32_t i = 0; i < Lanes; ++i) dst[i] = src[i];
    }
}

// The portable classification, any number of lanes.
template <std::uint32_t Lanes>
KDTRAV_INLINE constexpr PacketCrossing<Lanes> cross_split_portable(const PacketRays<Lanes>& rays, const Node& node,
                                                                   const LaneIntervals<Lanes>& t, LaneMask active) {
    float d[Lanes];
    split_distances(rays, node.axis(), node.split(), d);
    PacketCrossing<Lanes> c;
    // Flags in int arrays rather than bits shifted into a mask inside the loop, so that
    // the loop vectorizes (GCC 12 gives up on the shifts).
    std::int32_t near[Lanes], far[Lanes];
    for (std::uint32_t i = 0; i < Lanes; ++i) {
        const TInterval w = widen_split_distance(d[i]);
        c.near_t1[i] = w.hi < t.t1[i] ? w.hi : t.t1[i];
        c.far_t0[i] = w.lo > t.t0[i] ? w.lo : t.t0[i];
        near[i] = t.t0[i] <= c.near_t1[i];
        far[i] = c.far_t0[i] <= t.t1[i];
    }
    c.near = lane_bits(near) & active;
    c.far = lane_bits(far) & active;
    return c;
}

// cross_split for every lane: on the widest lanes of Simd's instruction set whose width
// divides the packet (detail/packet_crossing.hpp; SSE2, AVX2 or AVX-512), the portable loop
// where there are none (NoLanes: the Cortex-M4F build); the same bits either way.
template <class Simd, std::uint32_t Lanes>
KDTRAV_INLINE PacketCrossing<Lanes> cross_split_lanes(const PacketRays<Lanes>& rays, const Node& node,
                                                      const LaneIntervals<Lanes>& t, LaneMask active) {
    using L = CrossingLanes<Simd, Lanes>;
    if constexpr (SimdLanes<L>) {
        const int a = node.axis();
        PacketCrossing<Lanes> c;
        for (std::uint32_t k = 0; k < Lanes; k += L::kWidth) {
            const CrossingBits q =
                cross_split_simd<L>(node.split(), rays.org[a] + k, rays.inv_dir[a] + k, rays.divisor[a] + k, t.t0 + k,
                                    t.t1 + k, c.near_t1 + k, c.far_t0 + k);
            c.near |= q.near << k;
            c.far |= q.far << k;
        }
        c.near &= active;
        c.far &= active;
        return c;
    } else {
        return cross_split_portable(rays, node, t, active);
    }
}

// OMNIDIRECTIONAL PACKETS (survey section 4.7). Reshetov ("Omnidirectional ray tracing
// traversal algorithm for kd-trees", 2006) and Tsakok, Bishop and Kaufman ("Fast
// traversal of kd-trees for incoherent packets", 2008) walk packets of rays of any
// direction without splitting them: a ray's near child is the side of the plane its
// origin lies on, and a ray moving away from the plane (a negative distance, which Tsakok
// et al. map to +inf) needs that side only. Here every lane's decision is still
// cross_split's (cross_split_lanes, unchanged): a lane needs a child exactly when its
// interval there is not empty, with the same floats. What the origin classification
// says falls out of it: a lane moving away from the plane has t_hi < 0 <= t0, so its
// interval on the side its direction enters first is empty and it needs only its
// origin's side, wherever the packet goes first (the +inf mapping); a lane that needs
// both children enters first the one on its origin's side (cross_split's near child,
// t >= 0). Within 2^-126 of the plane (t_hi >= t0 although t < 0, or an origin in the
// plane) cross_split visits both children, the one away from the origin first, where the
// pure +inf mapping would drop a cell recursive-direction visits.
//
// The packet enters first the child that most of its lanes needing both children enter
// first (their origins' side); omni_step says which lanes go with it:
// - every lane that needs only one child goes to it (the order is no matter to it);
// - a lane needing both whose own near child is the packet's first enters it now and the
//   second from the pushed entry, as in the octant walk;
// - a *reversed* lane, needing both with the second child as its own near child, waits:
//   it is in the pushed entry of the second child, with its whole interval at the node;
//   when that entry is popped (walk_packet, defer_sibling) its parent is classified again
//   for the reversed lanes (the same floats, the same bits), they enter the second child
//   with their near interval and the first child is pushed for them with their far one.
// So every lane sees its children in its own single-ray order, hands the intersector the
// same primitives in the same order and ends with the same hit, closest or any; its
// events (inner nodes, leaves, tests) are the single-ray ones. The pop test against the
// best hit passes for a reversed lane's near child: it starts at the lane's t0, and the
// lane was idle since (see above for far-only lanes). Stack bound: every pending entry
// is a child of an ancestor of the current node, at most one per ancestor (a reversed
// lane's first child is pushed when its sibling is popped), so tree.depth entries, as
// in the octant walk. Step bound: each lane enters its single-ray nodes; the packet
// enters a node once per disjoint set of lanes, so at most Lanes times.

// The children an omnidirectional packet enters at an inner node, in its order.
template <std::uint32_t Lanes>
struct OmniStep {
    std::uint32_t first, second;  // the children, in the order the packet takes them
    LaneMask enter;               // lanes that enter `first` now
    LaneMask later;               // lanes that need `second`, the reversed ones among them
    LaneMask reversed;            // lanes of `later` that need `first` after it
    LaneIntervals<Lanes> first_t;
    LaneIntervals<Lanes> second_t;  // a reversed lane's: its interval at the node
};

// negative: the lanes whose direction has the sign bit on the node's axis, i.e. whose
// near child (cross_split's) is the right one.
template <class Simd, std::uint32_t Lanes>
KDTRAV_INLINE OmniStep<Lanes> omni_step(const PacketRays<Lanes>& rays, LaneMask negative, const Node& node,
                                        std::uint32_t index, const LaneIntervals<Lanes>& t, LaneMask active) {
    const PacketCrossing<Lanes> c = cross_split_lanes<Simd>(rays, node, t, active);
    const LaneMask both = c.near & c.far;
    const bool right_first = std::popcount(both & negative) > std::popcount(both & ~negative);
    const LaneMask near_first = right_first ? negative : ~negative;  // lanes whose near child is `first`
    OmniStep<Lanes> s;
    s.first = right_first ? node.right_child() : index + 1;
    s.second = right_first ? index + 1 : node.right_child();
    s.reversed = both & ~near_first;
    s.enter = ((c.near & near_first) | (c.far & ~near_first)) & ~s.reversed;
    s.later = (c.far & near_first) | (c.near & ~near_first);
    const std::int32_t* const neg = rays.negative[node.axis()];
    const std::int32_t flip = right_first ? 1 : 0;
    for (std::uint32_t i = 0; i < Lanes; ++i) {
        const bool n = neg[i] == flip;  // `first` is this lane's near child
        s.first_t.t0[i] = n ? t.t0[i] : c.far_t0[i];
        s.first_t.t1[i] = n ? c.near_t1[i] : t.t1[i];
        s.second_t.t0[i] = n ? c.far_t0[i] : t.t0[i];
        s.second_t.t1[i] = n ? t.t1[i] : c.near_t1[i];
    }
    for_each_lane(s.reversed, [&](std::uint32_t i) { s.second_t.t1[i] = t.t1[i]; });
    return s;
}

// ENTRY-POINT SEARCH (Reshetov, Soupikov and Hurley, "Multi-Level Ray Tracing Algorithm",
// 2005; survey section 4.4). Coherent rays descend the top of the tree together, every
// lane to the same one child; entry_node finds, once per octant group and from a handful
// of floats, the deepest node down to which that is certain, and the walk starts there.
// docs/variants/packets.md ("Entry-point search") has the proof that this changes nothing
// for any lane; in short:
// - at a node where a lane needs one child only, the walk passes it the lane's interval
//   unchanged (near only: t_lo > t1, so min(t1, t_hi) = t1; far only: t0 > t_hi, so
//   max(t0, t_lo) = t0), pushes nothing and reports only the lane's inner_node, so the
//   lanes reach the entry node with their root intervals and the same events;
// - a lane's split distance is fl(fl(s - o) * r), o its origin and r its reciprocal on
//   the axis, when r is finite (then the product is never NaN and the division is not
//   taken). fl(s - o) is monotone in o, and fl(x * r) is monotone in x and in r, so the
//   lane's distance lies between the least and the greatest of the four products of the
//   ends of the lanes' ranges of s - o and of r; widen_split_distance is nondecreasing at
//   both ends. So every lane needs only the near child if the widened lower end of the
//   least product exceeds the latest t1 of the lanes, and only the far child if the
//   earliest t0 exceeds the widened upper end of the greatest (strictly: equality means
//   the lane needs both).
// A packet sharing an origin (pinhole primary rays) has x_lo == x_hi: two distinct
// products. The search stops at a node on an axis where some lane's reciprocal is not
// finite (a zero, tiny or huge component, an unbounded origin).

// What the active lanes of a packet have in common: per axis, the range of their
// origins and of their reciprocal directions; the earliest start and latest end of their
// intervals.
struct PacketHull {
    float org_lo[3], org_hi[3], inv_lo[3], inv_hi[3];
    bool bounded[3];  // every lane's reciprocal on the axis is finite
    float t0_min, t1_max;
};

template <std::uint32_t Lanes>
constexpr PacketHull packet_hull(const PacketRays<Lanes>& rays, const LaneIntervals<Lanes>& t, LaneMask active) {
    const auto first = static_cast<std::uint32_t>(std::countr_zero(active));
    PacketHull h{};
    for (int a = 0; a < 3; ++a) {
        h.org_lo[a] = h.org_hi[a] = rays.org[a][first];
        h.inv_lo[a] = h.inv_hi[a] = rays.inv_dir[a][first];
        h.bounded[a] = true;
    }
    h.t0_min = t.t0[first];
    h.t1_max = t.t1[first];
    for_each_lane(active, [&](std::uint32_t i) {
        for (int a = 0; a < 3; ++a) {
            const float o = rays.org[a][i], r = rays.inv_dir[a][i];
            h.org_lo[a] = o < h.org_lo[a] ? o : h.org_lo[a];
            h.org_hi[a] = o > h.org_hi[a] ? o : h.org_hi[a];
            h.inv_lo[a] = r < h.inv_lo[a] ? r : h.inv_lo[a];
            h.inv_hi[a] = r > h.inv_hi[a] ? r : h.inv_hi[a];
            h.bounded[a] = h.bounded[a] && is_finite(r);
        }
        h.t0_min = t.t0[i] < h.t0_min ? t.t0[i] : h.t0_min;
        h.t1_max = t.t1[i] > h.t1_max ? t.t1[i] : h.t1_max;
    });
    return h;
}

// The least and the greatest of the active lanes' split distances at an inner node on an
// axis where every lane's reciprocal is finite (h.bounded): the extremes of the four
// products of the ends of s - o and of r (the bound above).
struct DistanceRange {
    float least, greatest;
};

KDTRAV_INLINE constexpr DistanceRange hull_distances(const PacketHull& h, const Node& node) {
    const int a = node.axis();
    const float x_lo = node.split() - h.org_hi[a], x_hi = node.split() - h.org_lo[a];
    const float p[4] = {x_lo * h.inv_lo[a], x_lo * h.inv_hi[a], x_hi * h.inv_lo[a], x_hi * h.inv_hi[a]};
    DistanceRange d{p[0], p[0]};
    for (int k = 1; k < 4; ++k) {
        d.least = p[k] < d.least ? p[k] : d.least;
        d.greatest = p[k] > d.greatest ? p[k] : d.greatest;
    }
    return d;
}

// The entry node of an octant group whose active lanes have the root intervals t:
// descends from the root while every lane certainly needs the same one child, calling
// step_over(index) for each node it descends through.
template <std::uint32_t Lanes, class StepOver>
KDTRAV_INLINE std::uint32_t entry_node(const TreeView& tree, const PacketRays<Lanes>& rays,
                                       const LaneIntervals<Lanes>& t, LaneMask active, const bool negative[3],
                                       StepOver&& step_over) {
    const PacketHull h = packet_hull(rays, t, active);
    std::uint32_t index = 0;
    while (true) {
        const Node node = tree.nodes[index];
        if (node.is_leaf()) return index;
        const int a = node.axis();
        if (!h.bounded[a]) return index;
        const auto [least, greatest] = hull_distances(h, node);
        const bool near_only = widen_split_distance(least).lo > h.t1_max;
        const bool far_only = h.t0_min > widen_split_distance(greatest).hi;
        if (!near_only && !far_only) return index;
        step_over(index);
        // The near child is the left one for a positive direction (cross_split).
        index = near_only != negative[a] ? index + 1 : node.right_child();
    }
}

// SHAFTS (Reshetov, Soupikov and Hurley's MLRTA, 2005: deeper entry points; survey sections
// 4.4 and 4.5). entry_node stops at the first node where some lane may need both children.
// A shaft goes on below it when one of the two holds nothing any lane of it may reach but
// empty leaves: then no lane tests a primitive there, and the packet walks the other side
// only. docs/variants/packets.md ("Shafts") has the proof; in short:
// - ShaftBounds bound the intervals of every active lane at a node (t0 no later than any
//   lane's t0, t1 no earlier than any lane's t1). With the bounds of Lemma 2 on the lanes'
//   widened split distances (lo <= lo_i, hi_i <= hi), a lane needing the near child has
//   b.t0 <= t0_i <= hi_i <= hi, one needing the far child lo <= lo_i <= t1_i <= b.t1, and
//   the lanes' child intervals lie in [b.t0, min(b.t1, hi)] and [max(b.t0, lo), b.t1]. On
//   an axis with a non-finite reciprocal both children stay possible with the same bounds.
//   So the nodes the shaft may need contain every node some lane visits.
// - shaft_reaches_primitives walks the nodes the shaft may need in a subtree; when it finds
//   no leaf with a reference there, every leaf a lane visits in that subtree is empty.
// - Where the shaft needs one side only, the lanes' intervals in it are computed as the
//   walk computes them (cross_split_lanes, the same floats); lanes whose interval there
//   is empty needed only the other side, hold nothing to test and are done (a miss).
// So every lane hands the intersector the same primitives in the same order as alone,
// and gets the same hit, closest or any; it skips only empty leaves and the inner nodes
// above them, so its events are a subset of the single-ray ones, with the same tests.

// A leaf with no reference.
constexpr bool is_empty_leaf(const Node& n) { return n.is_leaf() && n.reference_count() == 0; }

// The children of inner node `index` in the order of an octant group with direction
// signs `negative`: near (the side the rays leave first) and far.
struct OrderedChildren {
    std::uint32_t near, far;
};

KDTRAV_INLINE constexpr OrderedChildren ordered_children(const Node& node, std::uint32_t index,
                                                         const bool negative[3]) {
    const std::uint32_t left = index + 1, right = node.right_child();
    return negative[node.axis()] ? OrderedChildren{right, left} : OrderedChildren{left, right};
}

// Bounds on the intervals of every active lane of a packet at one node.
struct ShaftBounds {
    float t0, t1;
};

// The children the shaft may need at an inner node (some lane may need them), with its
// bounds in each.
struct ShaftStep {
    bool near, far;
    ShaftBounds near_b, far_b;
};

KDTRAV_INLINE constexpr ShaftStep shaft_step(const PacketHull& h, const Node& node, const ShaftBounds& b) {
    if (!h.bounded[node.axis()]) return {true, true, b, b};
    const DistanceRange d = hull_distances(h, node);
    const float lo = widen_split_distance(d.least).lo, hi = widen_split_distance(d.greatest).hi;
    return {!(b.t0 > hi), !(lo > b.t1), {b.t0, hi < b.t1 ? hi : b.t1}, {lo > b.t0 ? lo : b.t0, b.t1}};
}

// The nodes a shaft's search may visit while probing subtrees (shaft_reaches_primitives),
// per search: a bound on its cost; once spent, a probe answers yes (conservatively).
inline constexpr std::uint32_t kShaftProbeBudget = 32;

// What a probe does with the empty leaves it reaches: nothing (a search), or report them
// (the walk again of a side the search left out, for observers that ask).
struct IgnoreEmptyLeaves {
    constexpr void operator()(std::uint32_t, const Node&) const {}
};

// Whether some lane of the shaft may visit a leaf with a reference in the subtree at
// `index` (bounds b there): a depth-first walk of the nodes the shaft may need, near
// child first, that stops at the first such leaf or when `budget` runs out (both: yes),
// calling on_empty(leaf, node) for each empty leaf on the way.
// Pending nodes are far children of distinct ancestors: at most StackCapacity of them
// (12 bytes each; not inlined, so that the four calls of a search share one such array).
template <std::uint32_t StackCapacity, class Simd, class OnEmpty = IgnoreEmptyLeaves>
KDTRAV_NOINLINE KDTRAV_PACKET_FLATTEN bool shaft_reaches_primitives(const TreeView& tree, const PacketHull& h,
                                                                    const bool negative[3], std::uint32_t index,
                                                                    ShaftBounds b, std::uint32_t& budget,
                                                                    OnEmpty on_empty = {}) {
    struct Pending {
        std::uint32_t node;
        ShaftBounds b;
    };
    Pending pending[StackCapacity];
    std::uint32_t size = 0;
    while (true) {
        if (budget == 0) return true;
        --budget;
        const Node node = tree.nodes[index];
        if (node.is_leaf()) {
            if (!is_empty_leaf(node)) return true;
            on_empty(index, node);
            if (size == 0) return false;
            --size;
            index = pending[size].node;
            b = pending[size].b;
            continue;
        }
        const ShaftStep s = shaft_step(h, node, b);
        const auto [near_child, far_child] = ordered_children(node, index, negative);
        if (s.near && s.far) pending[size++] = {far_child, s.far_b};
        index = s.near ? near_child : far_child;
        b = s.near ? s.near_b : s.far_b;
    }
}

// No entry: no lane of the shaft can reach a leaf with a reference.
inline constexpr std::uint32_t kNoEntry = ~std::uint32_t{0};

// The shaft's entry node below `index`, where the active lanes have intervals t: descends
// while the shaft certainly needs one child only (entry_node's test, the lanes' intervals
// unchanged) or one side holds nothing but empty leaves for it (the lanes' intervals
// clipped to the other, lanes left with none dropped from `active`), and stops at a node
// where both sides may hold primitives for it, at a leaf with a reference, or with
// kNoEntry. pass(index, lanes, clipped) for each node it descends through; probed(n) with
// the nodes its probes visited; with Report, left_out(leaf, node, lanes) for each empty
// leaf of a side it leaves out, with the lanes whose interval there is not empty (a
// superset of the leaves each of them would enter: Lemma 3), and for an empty entry leaf.
template <std::uint32_t Lanes, std::uint32_t StackCapacity, class Simd, bool Report, class Pass, class Probed,
          class LeftOut>
KDTRAV_INLINE std::uint32_t shaft_entry(const TreeView& tree, const PacketRays<Lanes>& rays, LaneIntervals<Lanes>& t,
                                        LaneMask& active, const bool negative[3], std::uint32_t index, Pass&& pass,
                                        Probed&& probed, LeftOut&& left_out) {
    const PacketHull h = packet_hull(rays, t, active);
    ShaftBounds b{h.t0_min, h.t1_max};
    std::uint32_t budget = kShaftProbeBudget;
    const auto done = [&](std::uint32_t entry) {
        probed(kShaftProbeBudget - budget);
        return entry;
    };
    // The probe found only empty leaves below `side`: the same walk again finds them (within
    // a whole budget, as the probe had at most that).
    const auto leave_out = [&](std::uint32_t side, const ShaftBounds& sb, LaneMask lanes) {
        if constexpr (Report) {
            std::uint32_t again = kShaftProbeBudget;
            shaft_reaches_primitives<StackCapacity, Simd>(
                tree, h, negative, side, sb, again,
                [&](std::uint32_t leaf, const Node& n) { left_out(leaf, n, lanes); });
        }
    };
    while (true) {
        const Node node = tree.nodes[index];
        if (node.is_leaf()) {
            if (!is_empty_leaf(node)) return done(index);
            if constexpr (Report) left_out(index, node, active);
            return done(kNoEntry);
        }
        const ShaftStep s = shaft_step(h, node, b);
        const auto [near_child, far_child] = ordered_children(node, index, negative);
        const bool clip = s.near && s.far;
        bool near = s.near, far = s.far;
        if (clip) {
            near = shaft_reaches_primitives<StackCapacity, Simd>(tree, h, negative, near_child, s.near_b, budget);
            far = shaft_reaches_primitives<StackCapacity, Simd>(tree, h, negative, far_child, s.far_b, budget);
        }
        if (near && far) return done(index);
        if (!clip) {
            if (!near && !far) return done(kNoEntry);
            pass(index, active, false);
        } else {
            const PacketCrossing<Lanes> c = cross_split_lanes<Simd>(rays, node, t, active);
            if (!near) leave_out(near_child, s.near_b, c.near);
            if (!far) leave_out(far_child, s.far_b, c.far);
            if (!near && !far) return done(kNoEntry);
            pass(index, active, true);
            if (near)
                for (std::uint32_t i = 0; i < Lanes; ++i) t.t1[i] = c.near_t1[i];
            else
                for (std::uint32_t i = 0; i < Lanes; ++i) t.t0[i] = c.far_t0[i];
            active = near ? c.near : c.far;
            if (active == 0) return done(kNoEntry);
        }
        index = near ? near_child : far_child;
        b = near ? s.near_b : s.far_b;
    }
}

// A popped omnidirectional entry e with reversed lanes among the lanes m that take it:
// their parent's classification again, from the same intervals (so the same bits), gives
// them their near interval in e's node (t) and their far one in its sibling, which is
// pushed for them.
template <class Simd, std::uint32_t Lanes, class Entry, class Push>
KDTRAV_INLINE void defer_sibling(const TreeView& tree, const PacketRays<Lanes>& rays, const Entry& e, LaneMask m,
                                 LaneIntervals<Lanes>& t, Push&& push) {
    const LaneMask reversed = e.deferral.reversed & m;
    const std::uint32_t parent = e.deferral.parent;
    const Node node = tree.nodes[parent];
    const PacketCrossing<Lanes> c = cross_split_lanes<Simd>(rays, node, e.t, reversed);
    Entry sibling{e.node == parent + 1 ? node.right_child() : parent + 1, reversed, {}, {parent, 0}};
    for (std::uint32_t i = 0; i < Lanes; ++i) {
        sibling.t.t0[i] = c.far_t0[i];
        sibling.t.t1[i] = e.t.t1[i];
    }
    for_each_lane(reversed, [&](std::uint32_t i) { t.t1[i] = c.near_t1[i]; });
    push(sibling);
}

// The walk of one group of lanes: an octant group (all lanes' direction signs equal), or,
// omnidirectional, every lane. lanes[i] is the QueryContext of lane i (query_context.hpp),
// `active` the lanes of the group whose root interval is not empty; the walk returns once
// no lane of `needed` has work left (every lane, or the one lane a single-ray query asks
// about), with each lane's best hit in its context. With entry search the walk starts at
// entry_node's node instead of the root. The packet-level events go to the observer of
// the lowest lane of `needed`. `negative` is the octant group's direction signs (unused
// by the omnidirectional walk, whose lanes have their own). The walk starts at `start`
// (a shaft's entry node, with the lanes' intervals t there) or at entry_node's node.
template <std::uint32_t Lanes, std::uint32_t StackCapacity, PacketWalk Walk, class Simd, class Context>
KDTRAV_NOINLINE KDTRAV_PACKET_FLATTEN void walk_packet(const TreeView& tree, const PacketRays<Lanes>& rays,
                                                       const bool negative[3], Context* const* lanes,
                                                       LaneIntervals<Lanes> t, LaneMask active, LaneMask needed,
                                                       std::uint32_t start = 0) {
    using Entry = PacketEntry<Lanes, Walk>;
    constexpr bool omni = Walk == PacketWalk::omnidirectional;
    FixedStack<Entry, StackCapacity> stack;
    NullObserver no_events;  // stack depths are reported per lane below
    LaneMask live = active;  // lanes not yet finished (any-hit found, budget spent)
    // Each active lane's best hit distance (lanes[i]->best.t), side by side, so that a popped
    // entry is tested for all lanes at once; refreshed after each leaf with references.
    float best_t[Lanes] = {};
    const auto refresh_best = [&](LaneMask m) {
        for_each_lane(m, [&](std::uint32_t i) { best_t[i] = lanes[i]->best.t; });
    };
    refresh_best(active);
    // The leaves tested across lanes (detail/packet_leaf.hpp) where the lanes have SIMD and
    // the intersector is the triangle one; each lane on its own otherwise.
    constexpr bool across = SimdLanes<CrossingLanes<Simd, Lanes>> && TriangleLaneContext<Context>;
    std::conditional_t<across, PacketShear<Lanes>, NoShear> shear{};
    if constexpr (across) for_each_lane(active, [&](std::uint32_t i) { shear.set(i, lanes[i]->test.precomputed()); });
    auto& packet = lanes[std::countr_zero(needed)]->observer;
    const auto push = [&](const Entry& e) {
        prefetch(tree.nodes.data() + e.node);
        stack.push(e, no_events);
        for_each_lane(e.lanes, [&](std::uint32_t i) { lanes[i]->observer.stack_depth(stack.size()); });
    };
    LaneMask lane_negative[3] = {};  // omnidirectional: the lanes with the sign bit, per axis
    if constexpr (omni)
        for (int a = 0; a < 3; ++a) lane_negative[a] = lane_bits(rays.negative[a]);
    std::uint32_t index = start;
    if constexpr (Walk == PacketWalk::entry_search)
        index = entry_node(tree, rays, t, active, negative, [&](std::uint32_t skipped) {
            for_each_lane(active, [&](std::uint32_t i) { lanes[i]->observer.inner_node(skipped); });
            packet.packet_inner_node(skipped, active, true);
        });
    while (true) {
        Node node = tree.nodes[index];
        while (!node.is_leaf()) {
            for_each_lane(active, [&](std::uint32_t i) { lanes[i]->observer.inner_node(index); });
            packet.packet_inner_node(index, active, false);
            if constexpr (omni) {
                const OmniStep<Lanes> s = omni_step<Simd>(rays, lane_negative[node.axis()], node, index, t, active);
                if (s.enter == 0) {  // then no lane needs both children (omni_step's majority)
                    index = s.second;
                    t = s.second_t;
                    active = s.later;
                } else {
                    if (s.later != 0) push(Entry{s.second, s.later, s.second_t, {index, s.reversed}});
                    index = s.first;
                    t = s.first_t;
                    active = s.enter;
                }
            } else {
                const PacketCrossing<Lanes> c = cross_split_lanes<Simd>(rays, node, t, active);
                const auto [near_child, far_child] = ordered_children(node, index, negative);
                LaneMask near = c.near, far = c.far;
                if constexpr (Walk == PacketWalk::shaft)
                    if (near != 0 && far != 0) {
                        // An empty leaf holds nothing to test: the lanes needing the other
                        // side go there alone (the argument of shaft_entry), those needing
                        // both after the test the single-ray loop makes on popping the far
                        // child (a best hit before its start drops it). The lanes that
                        // needed the leaf hear of it (left_out_leaf).
                        const auto leave_out = [&](std::uint32_t leaf, LaneMask needing) {
                            for_each_lane(needing, [&](std::uint32_t i) {
                                lanes[i]->observer.left_out_leaf(leaf, tree.nodes[leaf]);
                            });
                        };
                        if (is_empty_leaf(tree.nodes[near_child])) {
                            for_each_lane(near & far, [&](std::uint32_t i) {
                                if (c.far_t0[i] > lanes[i]->best.t) far &= ~(LaneMask{1} << i);
                            });
                            if (far != 0) {
                                leave_out(near_child, near);
                                near = 0;
                            }
                        } else if (is_empty_leaf(tree.nodes[far_child])) {
                            leave_out(far_child, far);
                            far = 0;
                        }
                    }
                if (near == 0) {
                    index = far_child;
                    copy_lanes<Simd>(t.t0, c.far_t0);
                    active = far;
                } else {
                    if (far != 0) {
                        Entry e{far_child, far, {}, {}};
                        copy_lanes<Simd>(e.t.t0, c.far_t0);
                        copy_lanes<Simd>(e.t.t1, t.t1);
                        push(e);
                    }
                    index = near_child;
                    copy_lanes<Simd>(t.t1, c.near_t1);
                    active = near;
                }
            }
            node = tree.nodes[index];
        }
        if constexpr (across) {
            live &= ~visit_leaf_across<Simd>(lanes, shear, index, node, t, active);
        } else {
            for_each_lane(active, [&](std::uint32_t i) {
                lanes[i]->visit_leaf(index, node, t.t0[i], t.t1[i]);
                if (lanes[i]->done()) live &= ~(LaneMask{1} << i);
            });
        }
        if ((live & needed) == 0) return;
        if (node.reference_count() != 0) refresh_best(active);
        // The next entry some lane still needs: one whose cell may hold a hit no farther
        // than that lane's best.
        while (true) {
            if (stack.empty()) return;
            const Entry e = stack.pop();
            const LaneMask m = e.lanes & live & ~lanes_beyond<Simd>(e.t.t0, best_t);
            if ((m & needed) != 0) {
                index = e.node;
                copy_lanes<Simd>(t.t0, e.t.t0);
                copy_lanes<Simd>(t.t1, e.t.t1);
                active = m;
                if constexpr (omni)
                    if ((e.deferral.reversed & m) != 0) defer_sibling<Simd>(tree, rays, e, m, t, push);
                break;
            }
        }
    }
}

// root_interval for every lane on lanes L (root_interval, clip_to_box: clip_axis_simd gives
// the same floats): each lane's [tmin, tmax] clipped to the tree's box; {1, 0} (empty)
// for a malformed ray or an empty tree.
template <class L, std::uint32_t Lanes>
KDTRAV_INLINE void root_intervals(const TreeView& tree, std::span<const Ray, Lanes> rays, const PacketRays<Lanes>& soa,
                                  LaneIntervals<Lanes>& root) {
    float entry_plane[3][Lanes], exit_plane[3][Lanes];
    for (std::uint32_t i = 0; i < Lanes; ++i) {
        root.t0[i] = rays[i].tmin;
        root.t1[i] = rays[i].tmax;
        for (int a = 0; a < 3; ++a) {
            const bool negative = soa.negative[a][i] != 0;
            entry_plane[a][i] = negative ? tree.bounds.hi[a] : tree.bounds.lo[a];
            exit_plane[a][i] = negative ? tree.bounds.lo[a] : tree.bounds.hi[a];
        }
    }
    for (int a = 0; a < 3; ++a)
        for (std::uint32_t k = 0; k < Lanes; k += L::kWidth)
            clip_axis_simd<L>(entry_plane[a] + k, exit_plane[a] + k, soa.org[a] + k, soa.inv_dir[a] + k,
                              soa.divisor[a] + k, root.t0 + k, root.t1 + k);
    for (std::uint32_t i = 0; i < Lanes; ++i)
        if (tree.empty() || !is_well_formed(rays[i])) {
            root.t0[i] = 1.0f;
            root.t1[i] = 0.0f;
        }
}

// The sign bits of a direction, as an octant number 0..7.
constexpr std::uint32_t octant(const RayPrecomputed& pre) {
    return std::uint32_t{pre.dir_negative[0]} | std::uint32_t{pre.dir_negative[1]} << 1 |
           std::uint32_t{pre.dir_negative[2]} << 2;
}

// The per-lane contexts of a packet: the query state of each lane (its ray, its
// intersector test, its best hit, its observer).
template <Query Q, std::uint32_t Lanes, class Intersector, class Observer>
struct PacketQuery {
    using Test = decltype(std::declval<const Intersector&>().for_ray(std::declval<const Ray&>()));
    using Context = QueryContext<Q, Test, LaneObserver<Observer>>;

    LaneObserver<Observer> observers[Lanes];
    Context contexts[Lanes];

    PacketQuery(const TreeView& tree, std::span<const Ray, Lanes> rays, const Intersector& intersector,
                Observer* const (&lane_observers)[Lanes])
        : PacketQuery(tree, rays, intersector, lane_observers, std::make_integer_sequence<std::uint32_t, Lanes>{}) {}

private:
    template <std::uint32_t... I>
    PacketQuery(const TreeView& tree, std::span<const Ray, Lanes> rays, const Intersector& intersector,
                Observer* const (&lane_observers)[Lanes], std::integer_sequence<std::uint32_t, I...>)
        : observers{LaneObserver<Observer>{lane_observers[I]}...},
          contexts{make_query<Q>(tree, rays[I], intersector, observers[I])...} {}
};

// Walks the lanes `group` of a packet from node `start`, where their intervals are t; map[i]
// is lane i's context. An octant group of at most four lanes of a wider packet (the common
// case for incoherent rays, which fall into up to eight octants, and for a shaft's blocks)
// is gathered into a four-lane walk, so that its classification costs four lanes instead
// of all of them; each lane's arithmetic is the same at any width, so its answer and its
// events are too. An omnidirectional group is every lane with a non-empty root interval,
// which is rarely four or fewer; not compiling the gather for it keeps the wide walk's
// stack alone on the call chain (the firmware's 16 KiB budget, docs/firmware.md).
template <std::uint32_t Lanes, std::uint32_t StackCapacity, PacketWalk Walk, class Simd, class Context>
void walk_lanes(const TreeView& tree, const PacketRays<Lanes>& rays, const LaneIntervals<Lanes>& t,
                const bool negative[3], Context* const* map, LaneMask group, LaneMask needed, std::uint32_t start) {
    if constexpr (Lanes > 4 && Walk != PacketWalk::omnidirectional) {
        if (std::popcount(group) <= 4) {
            PacketRays<4> narrow{};
            LaneIntervals<4> nt{{1.0f, 1.0f, 1.0f, 1.0f}, {0.0f, 0.0f, 0.0f, 0.0f}};  // unused lanes: empty
            Context* narrow_map[4] = {};
            LaneMask narrow_group = 0, narrow_needed = 0;
            std::uint32_t k = 0;
            for_each_lane(group, [&](std::uint32_t i) {
                for (int a = 0; a < 3; ++a) {
                    narrow.org[a][k] = rays.org[a][i];
                    narrow.inv_dir[a][k] = rays.inv_dir[a][i];
                    narrow.divisor[a][k] = rays.divisor[a][i];
                    narrow.negative[a][k] = rays.negative[a][i];
                }
                nt.t0[k] = t.t0[i];
                nt.t1[k] = t.t1[i];
                narrow_map[k] = map[i];
                narrow_group |= LaneMask{1} << k;
                narrow_needed |= ((needed >> i) & 1u) << k;
                ++k;
            });
            walk_packet<4, StackCapacity, Walk, Simd>(tree, narrow, negative, narrow_map, nt, narrow_group,
                                                      narrow_needed, start);
            return;
        }
    }
    walk_packet<Lanes, StackCapacity, Walk, Simd>(tree, rays, negative, map, t, group, needed, start);
}

// ADAPTIVE TILING (survey section 4.5). A shaft of many rays stops high in the tree where
// the geometry is complex: there both sides hold primitives for some of its rays. A
// packet of more than four lanes is then split into blocks of four consecutive lanes (the
// 2x2 pixel blocks of a tile in Z order, as `kdtrav bench --order tiles` makes them), and
// each block's narrower shaft searches on from that node: a block that gets deeper walks
// from its own entry, four lanes wide, or is done when it reaches no primitive; the
// blocks that get no deeper walk on together. The blocks' searches change no lane's
// decisions (shaft_entry), so neither does the split.
template <std::uint32_t Lanes, std::uint32_t StackCapacity, class Simd, class Context>
void walk_shaft(const TreeView& tree, const PacketRays<Lanes>& rays, const LaneIntervals<Lanes>& root,
                const bool negative[3], Context* const* map, LaneMask group, LaneMask needed) {
    auto& packet = map[std::countr_zero(needed)]->observer;
    const auto pass = [&](std::uint32_t index, LaneMask lanes, bool clipped) {
        for_each_lane(lanes, [&](std::uint32_t i) { map[i]->observer.inner_node(index); });
        packet.packet_inner_node(index, lanes, !clipped);
    };
    const auto probed = [&](std::uint32_t nodes) { packet.shaft_probes(nodes); };
    constexpr bool report = std::remove_reference_t<decltype(map[0]->observer)>::reports_left_out;
    const auto left_out = [&](std::uint32_t leaf, const Node& node, LaneMask lanes) {
        for_each_lane(lanes, [&](std::uint32_t i) { map[i]->observer.left_out_leaf(leaf, node); });
    };
    LaneIntervals<Lanes> t = root;
    LaneMask whole = group;
    const std::uint32_t entry =
        shaft_entry<Lanes, StackCapacity, Simd, report>(tree, rays, t, whole, negative, 0, pass, probed, left_out);
    if (entry == kNoEntry) return;
    if constexpr (Lanes > 4) {
        if (!tree.nodes[entry].is_leaf()) {
            for (std::uint32_t k = 0; k < Lanes; k += 4) {
                const LaneMask block = whole & (LaneMask{0xF} << k);
                if ((block & needed) == 0) {  // no lane of it is asked for
                    whole &= ~block;
                    continue;
                }
                LaneIntervals<Lanes> bt = t;
                LaneMask lanes = block;
                const std::uint32_t e = shaft_entry<Lanes, StackCapacity, Simd, report>(tree, rays, bt, lanes, negative,
                                                                                        entry, pass, probed, left_out);
                if (e == entry) continue;
                whole &= ~block;
                if (e != kNoEntry && (lanes & needed) != 0)
                    walk_lanes<Lanes, StackCapacity, PacketWalk::shaft, Simd>(tree, rays, bt, negative, map, lanes,
                                                                              lanes & needed, e);
            }
        }
    }
    if ((whole & needed) != 0)
        walk_lanes<Lanes, StackCapacity, PacketWalk::shaft, Simd>(tree, rays, t, negative, map, whole, whole & needed,
                                                                  entry);
}

// Walks one group of a packet: an octant group, or every lane of an omnidirectional one.
template <std::uint32_t Lanes, std::uint32_t StackCapacity, PacketWalk Walk, class Simd, class Context>
void walk_group(const TreeView& tree, const PacketRays<Lanes>& rays, const LaneIntervals<Lanes>& root,
                const bool negative[3], Context* contexts, LaneMask group, LaneMask needed) {
    Context* map[Lanes];
    for (std::uint32_t i = 0; i < Lanes; ++i) map[i] = contexts + i;
    if constexpr (Walk == PacketWalk::shaft)
        walk_shaft<Lanes, StackCapacity, Simd>(tree, rays, root, negative, map, group, needed);
    else
        walk_lanes<Lanes, StackCapacity, Walk, Simd>(tree, rays, root, negative, map, group, needed, 0);
}

// Traces the lanes of `wanted` (and whatever shares their octant groups) of a packet: each
// lane's root interval, then one walk per octant group that holds a wanted lane, or one
// walk of every lane (omnidirectional). Lane i reports its events to *lane_observers[i]
// (none when null); hits[i] is its answer for every lane of `wanted` (other lanes keep a
// miss or a partial answer). Entry search: each walk starts at its octant group's entry
// node; shafts: at its shaft's (walk_shaft).
template <Query Q, std::uint32_t Lanes, std::uint32_t StackCapacity, PacketWalk Walk, class Simd = BaselineLanes,
          class Intersector, class Observer>
void trace_lanes(const TreeView& tree, std::span<const Ray, Lanes> rays, const Intersector& intersector,
                 Observer* const (&lane_observers)[Lanes], LaneMask wanted, std::span<Hit, Lanes> hits) {
    PacketQuery<Q, Lanes, Intersector, Observer> query(tree, rays, intersector, lane_observers);
    PacketRays<Lanes> soa;
    LaneIntervals<Lanes> root;
    std::uint32_t octants[Lanes];
    constexpr bool simd_root = SimdLanes<CrossingLanes<Simd, Lanes>>;
    for (std::uint32_t i = 0; i < Lanes; ++i) {
        const RayPrecomputed pre(rays[i]);
        soa.set(i, pre);
        octants[i] = Walk == PacketWalk::omnidirectional ? 0u : octant(pre);  // omnidirectional: one group
        if constexpr (!simd_root) {
            const TInterval r = root_interval(tree, pre, rays[i]);
            root.t0[i] = r.lo;
            root.t1[i] = r.hi;
        }
    }
    if constexpr (simd_root) root_intervals<CrossingLanes<Simd, Lanes>, Lanes>(tree, rays, soa, root);
    LaneMask pending = 0;
    for (std::uint32_t i = 0; i < Lanes; ++i)
        if (root.t0[i] <= root.t1[i]) pending |= LaneMask{1} << i;
    while ((pending & wanted) != 0) {
        const std::uint32_t first = static_cast<std::uint32_t>(std::countr_zero(pending & wanted));
        LaneMask group = 0;
        for_each_lane(pending, [&](std::uint32_t i) {
            if (octants[i] == octants[first]) group |= LaneMask{1} << i;
        });
        const bool negative[3] = {(octants[first] & 1u) != 0, (octants[first] & 2u) != 0, (octants[first] & 4u) != 0};
        walk_group<Lanes, StackCapacity, Walk, Simd>(tree, soa, root, negative, query.contexts, group, group & wanted);
        pending &= ~group;
    }
    for (std::uint32_t i = 0; i < Lanes; ++i) hits[i] = query.contexts[i].best;
}

}  // namespace kdtrav::detail
