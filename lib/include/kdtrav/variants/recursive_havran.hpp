// SPDX-License-Identifier: Apache-2.0
// recursive-havran: Havran's TA_B^rec (V. Havran, "Heuristic Ray Shooting Algorithms", PhD
// thesis, Czech Technical University, 2000, appendix C; survey section 3.2). The stack holds
// the ray's entry and exit *points* along with their distances, and an inner node is
// classified by where its entry point a and exit point b lie relative to the split plane s
// (case labels as in Mitsuba 0.6's gkdtree.h, which implements TA_B^rec):
//
//   a <= s and b <= s:  left child only        (N1, N2, N3, P5, Z2, Z3)
//   a >= s and b >= s:  right child only       (P1, P2, P3, N5)
//   a <  s <  b:        left, then right       (N4)
//   b <  s <  a:        right, then left       (P4)
//   a on the plane, b beyond it: right only    (Z1)
//
// The common cases cost two comparisons of stored coordinates with s and no division; the
// split distance is computed only when both children are visited.
//
// Robustness. The stored points are computed from t with rounding, so a point is here a
// PointBox (detail/point_bounds.hpp) that provably contains the exact point o + t d for the
// record's ts. "a <= s" becomes "the whole box of a is <= s", "a >= s" likewise, and these
// comparisons are exact. They give "left only" or "right only" only when the exact segment
// provably stays in that closed half-space; it may touch the plane (closed cells: a point on
// the plane belongs to both children, so either one covers it). Every other case, i.e. N4, P4,
// and any node where an endpoint's box reaches across the plane (the Z cases: endpoints
// within their rounding error of the plane, rays lying in it, non-finite points), goes to the
// shared proven classification cross_split with the record distances [t0, t1]. For N4 and P4
// it necessarily returns "both" (the exact crossing lies strictly inside the segment) and
// supplies the widened intervals; for the Z cases it decides by ray parameters, which is
// conservative where the points cannot be.
//
// Havran's Z1 (entry exactly on the plane, exit beyond it: right only) needs to know that a
// computed point is exactly on the plane, which a rounded point never proves; here it falls to
// cross_split, which also visits the left child for the [t0, t_hi] sliver. Note the typo in
// the thesis's Z1 test: it compares the exit point (stack[exPt]) with the split value where the
// entry point (stack[enPt]) is meant, as Mitsuba's implementation (gkdtree.h) records.
//
// The stack. Record 0 is the query's exit point. A record pushed at an inner node is the
// crossing of its split plane: exit point of the near child and entry point of the far child,
// which it names. So the exit point of the current node is always the top record, and the
// entry point a local copy of the record popped last: Havran's linked en/ex indices reduce to
// a plain stack once the entry point lives outside it.
//
// Decisions agree with recursive-direction wherever cross_split decides, and where the boxes
// decide they are exact (a subset of cross_split's children, with the same intervals: a
// segment provably left of s has t1 <= t_hi when the near side is left and t0 >= t_lo when it
// is the far side). So this variant visits a subsequence of recursive-direction's nodes.
// The boxes do not depend on 1/d, so on an axis that cannot be bounded (an origin beyond
// 2^100: split distances NaN, where cross_split visits both children) they still decide most
// nodes exactly.
//
// Memory per ray: tree.depth + 1 records of 36 bytes (node, two distances, a 24-byte box),
// plus the entry record. Step bound: nodes.size(), as every stack traversal
// (detail/stack_traversal.hpp: each node is entered at most once).
#pragma once
#include <cstddef>
#include <span>

#include "kdtrav/detail/point_bounds.hpp"
#include "kdtrav/detail/query_context.hpp"
#include "kdtrav/detail/stack_preparation.hpp"

namespace kdtrav {

template <std::uint32_t StackCapacity = kMaxTreeDepth>
struct RecursiveHavranT : detail::StackPreparation<StackCapacity> {
    static constexpr const char* name = "recursive-havran";
    using typename detail::StackPreparation<StackCapacity>::Data;

    // A point of the ray at a split plane (or the query's entry or exit point).
    struct Record {
        std::uint32_t node;    // the far child entered from this point (unused in record 0)
        float t_lo;            // entry distance of the far child
        float t_hi;            // exit distance of the near child
        detail::PointBox box;  // contains the exact o + t d for every t in [t_lo, t_hi]
    };
    static_assert(sizeof(Record) == 36, "node, two distances, two corners");
    static constexpr std::size_t stack_bytes = sizeof(Record) * (StackCapacity + 2);

    template <Query Q, class Intersector, class Observer>
    static Hit trace(const Data& d, const Ray& ray, const Intersector& intersector, Observer& observer) {
        return detail::run_query<Q, RecursiveHavranT>(d.tree, ray, intersector, observer);
    }

    template <class Context>
    KDTRAV_INLINE static void walk(Context& q, const RayPrecomputed& pre, detail::TInterval interval) {
        const TreeView& tree = q.tree;
        const Ray& ray = q.ray;
        // At most tree.depth crossings are pending (one per ancestor), above record 0. A
        // raw array, not detail/stacks.hpp's FixedStack: record 0 is the query's exit
        // point, which the inner loop reads through the same top index as every pushed
        // record, so it needs no branch for "nothing pending".
        Record records[StackCapacity + 1];
        std::uint32_t top = 0;
        records[0] = {0, interval.hi, interval.hi, detail::ray_point_box(ray.org, ray.dir, interval.hi)};
        Record entry{0, interval.lo, interval.lo, detail::ray_point_box(ray.org, ray.dir, interval.lo)};
        std::uint32_t index = 0;
        while (true) {
            Node node = tree.nodes[index];
            while (!node.is_leaf()) {
                q.observer.inner_node(index);
                const Record& exit = records[top];
                const int axis = node.axis();
                const float split = node.split();
                if (entry.box.hi[axis] <= split) {
                    if (exit.box.hi[axis] <= split) {  // N1, N2, N3, P5, Z2, Z3
                        index = index + 1;
                        node = tree.nodes[index];
                        continue;
                    }
                } else if (split <= entry.box.lo[axis]) {
                    if (split <= exit.box.lo[axis]) {  // P1, P2, P3, N5
                        index = node.right_child();
                        node = tree.nodes[index];
                        continue;
                    }
                }
                // N4, P4, or an endpoint within its error of the plane (Z1 among them).
                const detail::SplitCrossing c = detail::cross_split(pre, node, index, entry.t_lo, exit.t_hi);
                if (c.visit_near && c.visit_far) {
                    records[top + 1] = {c.far_child, c.far_t0, c.near_t1,
                                        detail::ray_segment_box(ray.org, ray.dir, c.far_t0, c.near_t1)};
                    ++top;
                    q.observer.stack_depth(top);
                }
                // cross_split clips no interval when it keeps one child only, so entry and
                // exit records stay as they are.
                index = c.visit_near ? c.near_child : c.far_child;
                node = tree.nodes[index];
            }
            q.visit_leaf(index, node, entry.t_lo, records[top].t_hi);
            if (q.done()) return;
            // The far child of the crossing on top is next; its exit is the record below.
            // Skip cells that start beyond the best hit (recursive-direction's rule).
            do {
                if (top == 0) return;
                entry = records[top--];
            } while (entry.t_lo > q.best.t);
            index = entry.node;
        }
    }
};

using RecursiveHavran = RecursiveHavranT<>;

}  // namespace kdtrav
