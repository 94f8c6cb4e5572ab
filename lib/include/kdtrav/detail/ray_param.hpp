// SPDX-License-Identifier: Apache-2.0
// Ray parameters the leaf walk (detail/leaf_walk.hpp) compares: a float t (tmin, tmax, a hit
// distance) or the crossing of the ray with an axis-aligned plane, kept as (axis, plane)
// so that two crossings of one plane are recognized as the same parameter.
//
// compare() answers only what it can prove:
// - two crossings of the same axis: by their plane coordinates (exact; the sign of dir
//   orders them), equal when the planes are;
// - two floats: by value;
// - otherwise by enclosures: each crossing carries the widened split distance of
//   detail/float_bounds.hpp (the interval cross_split relies on), and disjoint enclosures order
//   the exact values. Overlapping enclosures give Comparison::unknown: the two parameters are
//   within rounding of each other (an edge or vertex of the cells, an interval end or an
//   origin on a face), and the caller must not guess.
#pragma once
#include <cstdint>
#include <limits>

#include "kdtrav/detail/float_bounds.hpp"
#include "kdtrav/ray.hpp"

namespace kdtrav::detail {

struct RayParam {
    static constexpr std::int8_t kPlain = -1;

    float plane = 0.0f;            // the plane coordinate; for a plain parameter, its value
    std::int8_t axis = kPlain;     // 0..2: the crossing of x[axis] == plane; kPlain: a float t
    TInterval bounds{0.0f, 0.0f};  // contains the exact value; never NaN

    static constexpr RayParam plain(float t) { return {t, kPlain, {t, t}}; }
};

enum class Comparison : std::int8_t { less, equal, greater, unknown };

// A well-formed ray (is_well_formed) with its crossings.
class WalkRay {
public:
    explicit constexpr WalkRay(const Ray& ray) : pre_(ray), org_(ray.org), dir_(ray.dir) {}

    constexpr const RayPrecomputed& pre() const { return pre_; }
    constexpr const Vec3& org() const { return org_; }
    constexpr const Vec3& dir() const { return dir_; }
    constexpr bool negative(int axis) const { return pre_.dir_negative[axis]; }

    // The crossing with x[axis] == plane; requires dir[axis] != 0. Its bounds are
    // widen_split_distance(distance_to_plane(axis, plane)), a proven enclosure whenever that
    // distance is a number (every direction component has one, docs/robustness.md section
    // 10; NaN means an origin beyond kMaxCoordinate) and |plane| <= kMaxCoordinate, the
    // range detail/float_bounds.hpp derives its bound for. Otherwise the bounds are
    // (-inf, +inf), and every comparison with another axis is unknown. A plane through the
    // origin keeps its widened enclosure around t = 0 on purpose: the ray starts in the
    // closed cells on both sides of it, as the recursive traversal sees it, so such a start
    // is not decided here (docs/variants/auxiliary.md).
    constexpr RayParam crossing(int axis, float plane) const {
        constexpr float inf = std::numeric_limits<float>::infinity();
        RayParam p{plane, static_cast<std::int8_t>(axis), {-inf, inf}};
        const float t = pre_.distance_to_plane(axis, plane);
        if (t == t && abs(plane) <= kMaxCoordinate) p.bounds = widen_split_distance(t);
        return p;
    }

    constexpr Comparison compare(const RayParam& a, const RayParam& b) const {
        if (a.axis == b.axis) {  // both floats, or two crossings of one axis
            const bool flip = a.axis != RayParam::kPlain && dir_[a.axis] < 0.0f;
            if (a.plane == b.plane) return Comparison::equal;
            return (a.plane < b.plane) != flip ? Comparison::less : Comparison::greater;
        }
        if (a.bounds.hi < b.bounds.lo) return Comparison::less;
        if (a.bounds.lo > b.bounds.hi) return Comparison::greater;
        return Comparison::unknown;
    }

private:
    RayPrecomputed pre_;
    Vec3 org_;
    Vec3 dir_;
};

}  // namespace kdtrav::detail
