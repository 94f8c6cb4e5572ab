// SPDX-License-Identifier: Apache-2.0
// The near/far classification at an inner node, shared by every variant that descends
// a kd-tree. This is the one place that decides which children a ray segment touches.
//
// The ray is at parameter interval [t0, t1] inside the node's closed cell. The exact
// distance t* to the split plane lies in widen_split_distance(t) (detail/float_bounds.hpp), so
//   near child: [t0, min(t1, t_hi)], visited iff t0 <= t_hi,
//   far child:  [max(t0, t_lo), t1], visited iff t_lo <= t1,
// which visits every child the exact segment touches, including a point contact on the
// plane (closed cells). "Near" is the child on the side the direction's sign bit leaves
// first: left for +d (and +0), right for -d (and -0), as in Keller's and Wald's
// direction-based classification (survey section 3.2).
//
// Special values fall out of IEEE arithmetic, with no branch of their own:
// - d == 0, origin off the plane: t = +-inf, and exactly one child is visited: the one
//   holding the origin's side (1/+0 = +inf and 1/-0 = -inf keep the sign consistent);
// - d == 0, origin on the plane (the ray lies in it): t = 0 * inf = NaN; every
//   comparison with NaN is false, so both children are visited with the whole interval;
// - an axis that cannot be bounded (an origin beyond kMaxCoordinate, RayPrecomputed) has
//   NaN split distances: both children, whole interval. Tiny, subnormal and huge direction
//   components are bounded like any other (RayPrecomputed divides for them).
#pragma once
#include <cstdint>
#include <limits>
#include "kdtrav/detail/inline.hpp"

#include "kdtrav/box.hpp"
#include "kdtrav/detail/float_bounds.hpp"
#include "kdtrav/node.hpp"
#include "kdtrav/ray.hpp"

namespace kdtrav::detail {

struct SplitCrossing {
    std::uint32_t near_child, far_child;
    bool visit_near, visit_far;
    float near_t1;  // the near child's interval is [t0, near_t1]
    float far_t0;   // the far child's interval is [far_t0, t1]
};

// The classification once the widened split distance t of the plane on `axis` is known
// (cross_split computes it; the treelet walk computes a block's distances together).
KDTRAV_INLINE constexpr SplitCrossing cross_widened(const RayPrecomputed& ray, int axis, TInterval t,
                                                    std::uint32_t left, std::uint32_t right, float t0, float t1) {
    const bool negative = ray.dir_negative[axis];
    SplitCrossing c{negative ? right : left, negative ? left : right, false, false, t1, t0};
    c.visit_near = !(t0 > t.hi);
    c.visit_far = !(t.lo > t1);
    if (t.hi < t1) c.near_t1 = t.hi;
    if (t.lo > t0) c.far_t0 = t.lo;
    return c;
}

// widen_split_distance(ray.distance_to_plane(axis, plane)), bit for bit, in fewer steps: a
// finite product (x - o) * (1/d), which is nearly every one, is widened as it is (finite_or_max
// is the identity on it) with the magnitude the test for finiteness computed; only +-inf
// (d = 0, an overflow) and NaN (the division's axes, a ray in the plane) take the general
// path. The traversal's most frequent steps: every inner node, and the scene box.
KDTRAV_INLINE constexpr TInterval split_distance(const RayPrecomputed& ray, int axis, float plane) {
    const float t = (plane - ray.org[axis]) * ray.inv_dir[axis];
    const float mag = abs(t);
    if (mag <= std::numeric_limits<float>::max()) [[likely]]  // false for +-inf and NaN
        return widen_finite(t, mag, kSplitDistance);
    return widen_split_distance(ray.distance_to_plane(axis, plane));
}

KDTRAV_INLINE constexpr SplitCrossing cross_split(const RayPrecomputed& ray, const Node& node, std::uint32_t index,
                                                  float t0, float t1) {
    const int axis = node.axis();
    const TInterval t = split_distance(ray, axis, node.split());
    return cross_widened(ray, axis, t, index + 1, node.right_child(), t0, t1);
}

// The part of [tmin, tmax] inside a closed box, widened like split distances; t0 > t1
// means the segment misses the box. Used for the scene box and for leaf cells.
KDTRAV_INLINE constexpr TInterval clip_to_box(const RayPrecomputed& ray, const Box& box, float tmin, float tmax) {
    TInterval r{tmin, tmax};
    for (int a = 0; a < 3; ++a) {
        const bool negative = ray.dir_negative[a];
        const float entry = split_distance(ray, a, negative ? box.hi[a] : box.lo[a]).lo;
        const float exit = split_distance(ray, a, negative ? box.lo[a] : box.hi[a]).hi;
        if (entry > r.lo) r.lo = entry;  // a NaN bound constrains nothing
        if (exit < r.hi) r.hi = exit;
    }
    return r;
}

}  // namespace kdtrav::detail
