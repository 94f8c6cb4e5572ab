// SPDX-License-Identifier: Apache-2.0
// Floating-point error bounds used by every traversal (docs/robustness.md section 2 derives
// them).
//
// All kd-tree decisions compare ray parameters t = (plane - org) * inv_dir computed in
// IEEE single precision. Instead of an epsilon, each computed t is turned into an
// interval [t_lo, t_hi] that provably contains the exact value: t moved by a relative
// part rel * |t| and an absolute part abs, in five float operations and a few integer ones,
// with no branch and no select (GCC turns a float ?: into a branch here).
#pragma once
#include <bit>
#include <cstdint>
#include <limits>
#include "kdtrav/detail/inline.hpp"

#include "kdtrav/limits.hpp"

namespace kdtrav::detail {

// Unit roundoff of binary32: |fl(x op y) - (x op y)| <= kUnitRoundoff * |x op y| for
// results in the normal range.
inline constexpr float kUnitRoundoff = 0x1p-24f;

// A relative and an absolute widening: widen_down(t, w) and widen_up(t, w) are
//   fl(fl(c - fl(|c| * rel)) - abs) and fl(fl(c + fl(|c| * rel)) + abs),
// c = t with +-inf replaced by +-FLT_MAX. Both are nondecreasing in t and odd
// (widen_up(-t) == -widen_down(t)), never NaN for a number t, and NaN for NaN.
struct Widening {
    float rel;  // a power of two, so that |c| * rel is exact unless it underflows
    float abs;
};

// How far the computed split distance t = fl(fl(plane - org) * fl(1/d)) (or fl(fl(plane -
// org) / d)) may lie from the exact (plane - org) / d: |t - t*| <= (gamma(3)|t| + 2^-150) /
// (1 - gamma(3)), gamma(3) ~ 3u, which the widening covers with its own roundings: the
// relative part 2^-21 = 8u leaves a factor 2 of margin, 2^-126 is far above 2^-149
// (robustness.md section 2 has the inequalities, and the overflow and infinite cases).
// 2^-21 |t| is at most the 8 ulps the traversal used before, so no interval got wider
// (but within 2^-126 of 0).
inline constexpr Widening kSplitDistance{0x1p-21f, 0x1p-126f};

// The widening that recovers an entry distance from an exit distance (TwoValueEntries):
// widen_down(widen_up(t, kSplitDistance), kRecoverEntry) <= widen_down(t, kSplitDistance)
// for every number t (robustness.md section 2).
inline constexpr Widening kRecoverEntry{0x1p-19f, 0x1p-124f};

// +-inf becomes +-FLT_MAX (the bit pattern one below), so that the lower end of a
// parameter that overflowed is finite (its exact value may be just below FLT_MAX); NaN and
// every finite value pass unchanged.
KDTRAV_INLINE constexpr float finite_or_max(float t) {
    const std::uint32_t b = std::bit_cast<std::uint32_t>(t);
    return std::bit_cast<float>(b - static_cast<std::uint32_t>((b & 0x7FFFFFFFu) == 0x7F800000u));
}

KDTRAV_INLINE constexpr float magnitude(float t) {
    return std::bit_cast<float>(std::bit_cast<std::uint32_t>(t) & 0x7FFFFFFFu);
}

KDTRAV_INLINE constexpr float widen_down(float t, Widening w) {
    const float c = finite_or_max(t);
    return (c - magnitude(c) * w.rel) - w.abs;
}

KDTRAV_INLINE constexpr float widen_up(float t, Widening w) {
    const float c = finite_or_max(t);
    return (c + magnitude(c) * w.rel) + w.abs;
}

// An interval of ray parameters that contains an exact value computed with rounding.
struct TInterval {
    float lo;
    float hi;
};

// widen_down(t, w) and widen_up(t, w) of a finite t whose magnitude |t| the caller has:
// finite_or_max is the identity there, so these are the same operations, bit for bit.
KDTRAV_INLINE constexpr TInterval widen_finite(float t, float mag, Widening w) {
    const float m = mag * w.rel;
    return {(t - m) - w.abs, (t + m) + w.abs};
}

// Widens a computed split distance to an interval containing the exact one. NaN (a ray
// in the plane, an axis that cannot be bounded) stays NaN at both ends, which the
// classification reads as "visit both sides" (detail/split_crossing.hpp).
KDTRAV_INLINE constexpr TInterval widen_split_distance(float t) {
    const float c = finite_or_max(t);
    return widen_finite(c, magnitude(c), kSplitDistance);
}

// Maps a float to an integer whose order is the order of the floats (-0 == +0), so
// that stepping by k ulps is integer addition. The builder steps split candidates by
// one ulp (lib/src/event_sweep.cpp, clip.cpp); traversal does not use these.
KDTRAV_INLINE constexpr std::int64_t ordered_bits(float x) {
    const std::uint32_t b = std::bit_cast<std::uint32_t>(x);
    return (b & 0x80000000u) ? -static_cast<std::int64_t>(b & 0x7FFFFFFFu) : static_cast<std::int64_t>(b);
}

KDTRAV_INLINE constexpr float from_ordered_bits(std::int64_t i) {
    constexpr std::int64_t kInfBits = 0x7F800000;
    if (i > kInfBits) i = kInfBits;
    if (i < -kInfBits) i = -kInfBits;
    return i >= 0 ? std::bit_cast<float>(static_cast<std::uint32_t>(i))
                  : std::bit_cast<float>(static_cast<std::uint32_t>(-i) | 0x80000000u);
}

// The float k ulps above x; +inf stays +inf and NaN stays NaN.
KDTRAV_INLINE constexpr float step_up(float x, std::uint32_t ulps) {
    if (x != x) return x;
    return from_ordered_bits(ordered_bits(x) + ulps);
}

// The float k ulps below x; -inf stays -inf, +inf becomes a finite value below it.
KDTRAV_INLINE constexpr float step_down(float x, std::uint32_t ulps) {
    if (x != x) return x;
    return from_ordered_bits(ordered_bits(x) - ulps);
}

}  // namespace kdtrav::detail
