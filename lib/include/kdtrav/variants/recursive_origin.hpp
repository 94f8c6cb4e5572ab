// SPDX-License-Identifier: Apache-2.0
// recursive-origin: the stack-based traversal with near/far children chosen by the side of
// the split plane the ray origin lies on (Jansen 1986, Arvo 1988; survey section 3.2,
// Algorithm 2 and Table 1).
//
// Algorithm 2 computes t and then tests "t >= exit or t < 0 -> near only". The t < 0 case is
// exactly "the ray moves away from the plane or parallel to it", which the signs decide with
// no rounding at all: an origin strictly left of the plane with dir[a] <= 0 (+0 and -0
// included) stays strictly left for every t >= 0, and every interval of a query has t0 >= tmin
// >= 0. So that case visits the origin's child only, with the interval unchanged.
//
// Every other case goes to the shared, proven classification cross_split
// (detail/split_crossing.hpp), which agrees with the origin-based one there:
// - the origin strictly on one side, moving toward the plane: the origin's child is the
//   child the direction enters first, i.e. cross_split's near child, and its widened
//   comparisons decide "near only / far only / both";
// - the origin exactly on the plane (embedded origin, the case Havran et al. 1997 showed
//   breaks naive origin classification because the origin belongs to both closed cells):
//   with dir[a] != 0 the exact split distance is 0 and cross_split computes t = +-0, so the
//   child behind the ray (near) is visited iff t0 <= t_hi (2^-126 above 0, i.e.
//   when the segment starts on the plane) and the child in front always; with dir[a] == +-0
//   the ray lies in the plane, t = 0 * inf = NaN, and both children get the whole interval.
// No interval logic is repeated here. The sign test only removes visits that cross_split
// cannot exclude: on an axis that cannot be bounded (an origin beyond 2^100, split distances
// NaN) it decides exactly where cross_split must visit both children of every split on that
// axis, and it excludes the child behind an origin when an underflowing split distance lands
// next to t0.
// Otherwise the two visit the same nodes in the same order.
//
// Memory per ray: tree.depth stack entries of 12 bytes (8 with TwoValueEntries). Step bound:
// nodes.size(), see detail/stack_traversal.hpp.
#pragma once
#include "kdtrav/detail/stack_traversal.hpp"

namespace kdtrav {

namespace detail {

class OriginClassifier {
public:
    explicit constexpr OriginClassifier(const Ray& ray) : org_(ray.org), dir_(ray.dir) {}

    constexpr SplitCrossing operator()(const RayPrecomputed& pre, const Node& node, std::uint32_t index, float t0,
                                       float t1) const {
        const int axis = node.axis();
        const float split = node.split(), o = org_[axis], d = dir_[axis];
        const std::uint32_t left = index + 1, right = node.right_child();
        if (o < split && !(d > 0.0f)) return origin_side_only(left, right, t0, t1);
        if (split < o && !(d < 0.0f)) return origin_side_only(right, left, t0, t1);
        return cross_split(pre, node, index, t0, t1);
    }

private:
    static constexpr SplitCrossing origin_side_only(std::uint32_t near, std::uint32_t far, float t0, float t1) {
        return {near, far, true, false, t1, t0};
    }

    Vec3 org_, dir_;
};

}  // namespace detail

template <std::uint32_t StackCapacity = kMaxTreeDepth, class Entries = detail::ThreeValueEntries>
struct RecursiveOriginT : detail::StackTraversal<detail::OriginClassifier, Entries, StackCapacity> {
    static constexpr const char* name = Entries::two_values ? "recursive-origin-2v" : "recursive-origin";
};

using RecursiveOrigin = RecursiveOriginT<>;

}  // namespace kdtrav
