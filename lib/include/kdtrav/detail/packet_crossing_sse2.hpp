// SPDX-License-Identifier: Apache-2.0
// The packet traversal's classification at an inner node (cross_split_lanes,
// detail/packet_traversal.hpp) for four lanes at once with SSE2, the x86-64 baseline.
// Host-only: it is compiled where __SSE2__ is defined; every other target (the Cortex-M4F
// among them) runs the portable loop, and the firmware digests, which include the packet
// variants, check that both give the same bits.
//
// Each operation is the scalar one, lane by lane, in the same order: sub and mul (one
// rounding each, as in RayPrecomputed::distance_to_plane), the division only where the
// product is NaN, widen_split_distance's integer step of +-inf and its two float sums;
// minps(a, b) is exactly `a < b ? a : b` and maxps(a, b) `a > b ? a : b`, NaN and signed
// zeros included (Intel's definition returns b when the comparison is false).
#pragma once
#if defined(__SSE2__)
#include <emmintrin.h>

#include <cstdint>

#include "kdtrav/detail/float_bounds.hpp"
#include "kdtrav/detail/inline.hpp"

#define KDTRAV_PACKET_SSE2 1

namespace kdtrav::detail {

struct Crossing4 {
    std::uint32_t near, far;  // 4 bits each: lanes whose child interval is not empty
};

// Lanes [0, 4) of the arrays: the ray's origin, reciprocal and divisor on the split axis,
// its interval [t0, t1]; writes the near child's exit and the far child's entry.
KDTRAV_INLINE Crossing4 cross_split_4(float split, const float* org, const float* inv_dir, const float* divisor,
                                      const float* t0, const float* t1, float* near_t1, float* far_t0) {
    const __m128 x = _mm_sub_ps(_mm_set1_ps(split), _mm_loadu_ps(org));
    __m128 t = _mm_mul_ps(x, _mm_loadu_ps(inv_dir));
    const __m128 nan = _mm_cmpunord_ps(t, t);
    if (_mm_movemask_ps(nan) != 0) [[unlikely]]
        t = _mm_or_ps(_mm_andnot_ps(nan, t), _mm_and_ps(nan, _mm_div_ps(x, _mm_loadu_ps(divisor))));
    // widen_split_distance: +-inf one below (the comparison is -1 where true), then
    // c -+ |c| * rel -+ abs.
    const __m128i bits = _mm_castps_si128(t);
    const __m128i inf = _mm_cmpeq_epi32(_mm_and_si128(bits, _mm_set1_epi32(0x7FFFFFFF)), _mm_set1_epi32(0x7F800000));
    const __m128 c = _mm_castsi128_ps(_mm_add_epi32(bits, inf));
    const __m128 m =
        _mm_mul_ps(_mm_and_ps(c, _mm_castsi128_ps(_mm_set1_epi32(0x7FFFFFFF))), _mm_set1_ps(kSplitDistance.rel));
    const __m128 lo = _mm_sub_ps(_mm_sub_ps(c, m), _mm_set1_ps(kSplitDistance.abs));
    const __m128 hi = _mm_add_ps(_mm_add_ps(c, m), _mm_set1_ps(kSplitDistance.abs));
    const __m128 a0 = _mm_loadu_ps(t0), a1 = _mm_loadu_ps(t1);
    const __m128 n1 = _mm_min_ps(hi, a1);  // hi < t1 ? hi : t1
    const __m128 f0 = _mm_max_ps(lo, a0);  // lo > t0 ? lo : t0
    _mm_storeu_ps(near_t1, n1);
    _mm_storeu_ps(far_t0, f0);
    return {static_cast<std::uint32_t>(_mm_movemask_ps(_mm_cmple_ps(a0, n1))),
            static_cast<std::uint32_t>(_mm_movemask_ps(_mm_cmple_ps(f0, a1)))};
}

}  // namespace kdtrav::detail
#endif
