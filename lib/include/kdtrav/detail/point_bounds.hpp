// SPDX-License-Identifier: Apache-2.0
// Boxes that provably contain points of a ray, o + t * d, evaluated exactly for float t, o
// and d, computed from the float evaluation fl(o + fl(t * d)). Variants that classify by
// points (recursive-havran) compare these boxes with split planes, so every comparison is
// exact and a point within its rounding error of a plane is recognized as such.
#pragma once
#include "kdtrav/detail/float_bounds.hpp"
#include "kdtrav/ray.hpp"

namespace kdtrav::detail {

// Error bound of p = fl(o + q), q = fl(t * d), against the exact P = o + t * d.
// With u = 2^-24 and round to nearest:
//   q = t d (1 + e1) + n1,  |e1| <= u, |n1| <= 2^-150 (half a subnormal ulp, on underflow);
//   p = (o + q)(1 + e2),    |e2| <= u (a sum that underflows is exact).
// So |p - P| <= u |t d| + 2^-150 + u (|o| + |q|), and |t d| <= (|q| + 2^-150) / (1 - u), hence
//   |p - P| <= 2.0001 u (|o| + |q|) + 2^-149.
// The box ends are computed too: fl(p -+ e) is off by at most u (|p| + e) + 2^-150, with
// |p| <= (1 + u)(|o| + |q|). All together the box [fl(p - e), fl(p + e)] contains P when
//   e >= 3.0003 u (|o| + |q|) + 2^-148 (plus u e, absorbed below).
// We take e = fl(fl(|o| + |q|) * 8u) + 2^-140: each of its two roundings loses at most a
// factor (1 - u) and the product may underflow by 2^-150, so e >= 7.99 u (|o| + |q|) +
// 0.99 * 2^-140, more than twice what is needed. A non-finite o + q makes e infinite and the
// box [NaN or -inf, NaN or +inf]: every comparison with a plane then says "unknown".
inline constexpr float kPointErrorScale = 8.0f * kUnitRoundoff;
inline constexpr float kPointErrorFloor = 0x1p-140f;

constexpr float ray_point_error(float org, float step) {
    return (abs(org) + abs(step)) * kPointErrorScale + kPointErrorFloor;
}

struct PointBox {
    Vec3 lo, hi;
};

// A box containing o + t * d (exact) for one float t.
constexpr PointBox ray_point_box(const Vec3& org, const Vec3& dir, float t) {
    PointBox b;
    for (int a = 0; a < 3; ++a) {
        const float step = t * dir[a];
        const float p = org[a] + step;
        const float e = ray_point_error(org[a], step);
        b.lo[a] = p - e;
        b.hi[a] = p + e;
    }
    return b;
}

// min and max that return NaN when either argument is NaN (Vec3's min/max would drop it,
// and a dropped NaN would turn "unknown" into a wrong box).
constexpr float min_keep_nan(float x, float y) { return (x != x || y != y) ? x + y : (x < y ? x : y); }
constexpr float max_keep_nan(float x, float y) { return (x != x || y != y) ? x + y : (x > y ? x : y); }

// A box containing o + t * d (exact) for every t in [t_lo, t_hi]: the point depends linearly
// on t, so the two end boxes bound it.
constexpr PointBox ray_segment_box(const Vec3& org, const Vec3& dir, float t_lo, float t_hi) {
    PointBox b = ray_point_box(org, dir, t_lo);
    if (t_hi == t_lo) return b;
    const PointBox e = ray_point_box(org, dir, t_hi);
    for (int a = 0; a < 3; ++a) {
        b.lo[a] = min_keep_nan(b.lo[a], e.lo[a]);
        b.hi[a] = max_keep_nan(b.hi[a], e.hi[a]);
    }
    return b;
}

}  // namespace kdtrav::detail
