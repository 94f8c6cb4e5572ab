// SPDX-License-Identifier: Apache-2.0
// Floating-point error bounds used by every traversal (docs/robustness.md derives them).
//
// All kd-tree decisions compare ray parameters t = (plane - org) * inv_dir computed in
// IEEE single precision. Instead of an epsilon, each computed t is turned into an
// interval [t_lo, t_hi] that provably contains the exact value, by stepping the float
// a fixed number of units in the last place (ulps) down and up.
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

// How far the computed split distance t = fl(fl(plane - org) * fl(1/d)) may lie from the
// exact (plane - org) / d. Three roundings, each relative error <= u, give
// |t - t*| <= gamma(3) |t*| with gamma(3) = 3u / (1 - 3u) (Higham; pbrt's gamma(n)).
// One ulp of t is at least u|t|/2 when stepping crosses a binade downwards, so
// 2 * 3.0000003 < 7 ulps cover the relative error; a product that underflows adds at
// most half a subnormal ulp. Eight ulps cover both, with margin.
inline constexpr std::uint32_t kSplitDistanceUlps = 8;

// Maps a float to an integer whose order is the order of the floats (-0 == +0), so
// that stepping by k ulps is integer addition.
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

// The float k ulps above x; +inf stays +inf and NaN stays NaN, so that a NaN split
// distance keeps meaning "unknown: visit both sides" (see detail/split_crossing.hpp).
KDTRAV_INLINE constexpr float step_up(float x, std::uint32_t ulps) {
    if (x != x) return x;
    return from_ordered_bits(ordered_bits(x) + ulps);
}

// The float k ulps below x; -inf stays -inf, +inf becomes a finite value below it.
KDTRAV_INLINE constexpr float step_down(float x, std::uint32_t ulps) {
    if (x != x) return x;
    return from_ordered_bits(ordered_bits(x) - ulps);
}

// An interval of ray parameters that contains an exact value computed with rounding.
struct TInterval {
    float lo;
    float hi;
};

// Widens a computed split distance to an interval containing the exact one.
KDTRAV_INLINE constexpr TInterval widen_split_distance(float t) {
    return {step_down(t, kSplitDistanceUlps), step_up(t, kSplitDistanceUlps)};
}

}  // namespace kdtrav::detail
