// SPDX-License-Identifier: Apache-2.0
// The packet traversal's classification at an inner node (cross_split_lanes,
// detail/packet_traversal.hpp) on SIMD lanes: one algorithm over the lane types of the
// leaf test (lanes_sse2.hpp: 4 lanes, lanes_avx2.hpp: 8, lanes_avx512.hpp: 16), each with
// the same operations. The registry's packet variants run the baseline lanes (SSE2 on
// x86-64); the tool also compiles the packet walks for AVX2 and AVX-512 and picks one at
// run time (tools/isa.hpp); where there are no lanes (NoLanes: the Cortex-M4F build) the
// portable loop of packet_traversal.hpp runs, and the firmware digests, which include the
// packet variants, check that it gives the same bits.
//
// Each operation is the scalar one, lane by lane, in the same order: sub and mul (one
// rounding each, as in RayPrecomputed::distance_to_plane), the division only where the
// product is NaN, widen_split_distance's integer step of +-inf and its two float sums;
// min_of(a, b) is exactly `a < b ? a : b` and max_of(a, b) `a > b ? a : b`, NaN and
// signed zeros included.
#pragma once
#include <cstdint>

#include "kdtrav/detail/float_bounds.hpp"
#include "kdtrav/detail/inline.hpp"
#include "kdtrav/detail/leaf_block_test.hpp"

namespace kdtrav::detail {

// The next narrower lanes of an instruction set (a translation unit compiled for AVX-512
// has AVX2 and SSE2 too), down to NoLanes.
template <class L>
struct NarrowerLanes {
    using type = NoLanes;
};
#if defined(KDTRAV_LANES_AVX2)
template <>
struct NarrowerLanes<avx2::Lanes> {
    using type = sse2::Lanes;
};
#endif
#if defined(KDTRAV_LANES_AVX512)
template <>
struct NarrowerLanes<avx512::Lanes> {
    using type = avx2::Lanes;
};
#endif

// The widest lanes of L's instruction set whose width divides a packet of Lanes rays
// (NoLanes when none does: the portable loop).
template <class L, std::uint32_t Lanes>
struct CrossingLanesOf {
    using type = typename CrossingLanesOf<typename NarrowerLanes<L>::type, Lanes>::type;
};
template <class L, std::uint32_t Lanes>
requires SimdLanes<L> &&(Lanes % L::kWidth == 0) struct CrossingLanesOf<L, Lanes> {
    using type = L;
};
template <std::uint32_t Lanes>
struct CrossingLanesOf<NoLanes, Lanes> {
    using type = NoLanes;
};
template <class L, std::uint32_t Lanes>
using CrossingLanes = typename CrossingLanesOf<L, Lanes>::type;

struct CrossingBits {
    std::uint32_t near, far;  // L::kWidth bits each: lanes whose child interval is not empty
};

// Lanes [0, L::kWidth) of the arrays: the ray's origin, reciprocal and divisor on the
// split axis, its interval [t0, t1]; writes the near child's exit and the far child's entry.
template <class L>
KDTRAV_INLINE CrossingBits cross_split_simd(float split, const float* org, const float* inv_dir, const float* divisor,
                                            const float* t0, const float* t1, float* near_t1, float* far_t0) {
    using F = typename L::Float;
    const F x = F(split) - L::load(org);
    F t = x * L::load(inv_dir);
    const auto nan = is_nan(t);
    if (bits(nan) != 0) [[unlikely]]
        t = select(nan, x / L::load(divisor), t);
    // widen_split_distance: +-inf one below, then c -+ |c| * rel -+ abs.
    const F c = finite_or_max(t);
    const F m = abs(c) * F(kSplitDistance.rel);
    const F lo = (c - m) - F(kSplitDistance.abs);
    const F hi = (c + m) + F(kSplitDistance.abs);
    const F a0 = L::load(t0), a1 = L::load(t1);
    const F n1 = min_of(hi, a1);  // hi < t1 ? hi : t1
    const F f0 = max_of(lo, a0);  // lo > t0 ? lo : t0
    store(near_t1, n1);
    store(far_t0, f0);
    return {bits(at_most(a0, n1)), bits(at_most(f0, a1))};
}

// The lanes [0, L::kWidth) whose value a is beyond b (a > b; a NaN compares false, as the
// scalar > does): the popped entries a lane drops (its entry beyond its best hit).
template <class L>
KDTRAV_INLINE std::uint32_t beyond_simd(const float* a, const float* b) {
    return bits(exceeds(L::load(a), L::load(b)));
}

// clip_to_box's step on one axis (detail/split_crossing.hpp) for lanes [0, L::kWidth):
// the distances to the plane each lane enters the box by and to the one it leaves by
// (distance_to_plane's product, its division where that is NaN), widened as split
// distances, clip each lane's [lo, hi] (a NaN bound constrains nothing).
template <class L>
KDTRAV_INLINE void clip_axis_simd(const float* entry_plane, const float* exit_plane, const float* org,
                                  const float* inv_dir, const float* divisor, float* lo, float* hi) {
    using F = typename L::Float;
    const F o = L::load(org), r = L::load(inv_dir);
    const auto distance = [&](const float* plane) {
        const F x = L::load(plane) - o;
        F t = x * r;
        const auto nan = is_nan(t);
        if (bits(nan) != 0) [[unlikely]]
            t = select(nan, x / L::load(divisor), t);
        return finite_or_max(t);
    };
    const F c0 = distance(entry_plane), c1 = distance(exit_plane);
    const F entry = (c0 - abs(c0) * F(kSplitDistance.rel)) - F(kSplitDistance.abs);
    const F exit = (c1 + abs(c1) * F(kSplitDistance.rel)) + F(kSplitDistance.abs);
    store(lo, max_of(entry, L::load(lo)));  // entry > lo ? entry : lo
    store(hi, min_of(exit, L::load(hi)));   // exit < hi ? exit : hi
}

}  // namespace kdtrav::detail
