// SPDX-License-Identifier: Apache-2.0
// The widened split distances of all seven slots of a treelet block at once, with SSE2,
// the x86-64 baseline (detail/treelet_traversal.hpp uses them where __SSE2__ is defined;
// every other target, the Cortex-M4F among them, computes each slot's distance when the
// descent reaches it, and the firmware digests check that both give the same bits).
//
// Each lane is the scalar computation of RayPrecomputed::distance_to_plane and
// widen_split_distance, in the same order: sub and mul (one rounding each), the division
// only where the product is NaN (done lane by lane by the scalar code itself), the integer
// step of +-inf and the two float sums. A lane's origin and reciprocal are picked by its
// slot's axis code with compare masks; slots without an inner node get garbage, which no
// descent reads.
#pragma once
#if defined(__SSE2__)
#include <emmintrin.h>

#include <cstdint>

#include "kdtrav/detail/float_bounds.hpp"
#include "kdtrav/detail/inline.hpp"
#include "kdtrav/detail/treelets.hpp"
#include "kdtrav/ray.hpp"

#define KDTRAV_TREELET_SSE2 1

namespace kdtrav::detail {

// The ray's origin and reciprocal direction, each axis broadcast to four lanes.
struct RayLanes {
    __m128 org[3], inv[3];

    explicit RayLanes(const RayPrecomputed& pre) {
        for (int a = 0; a < 3; ++a) {
            org[a] = _mm_set1_ps(pre.org[a]);
            inv[a] = _mm_set1_ps(pre.inv_dir[a]);
        }
    }
};

// The distances of one block's slots, lo and hi ends, slot s at index s (index 7 unused).
struct BlockDistances {
    alignas(16) float lo[8];
    alignas(16) float hi[8];

    KDTRAV_INLINE TInterval of(std::uint32_t slot) const { return {lo[slot], hi[slot]}; }
};

// Four slots from `first` (0 or 4): their axis codes are bits 2s..2s+1 of `codes`.
KDTRAV_INLINE void slot_distances_4(const RayPrecomputed& pre, const RayLanes& r, const TreeletBlock& b,
                                    std::uint32_t first, BlockDistances& out) {
    const __m128i lane_code = _mm_set_epi32(3 << 6, 3 << 4, 3 << 2, 3);
    const __m128i code = _mm_and_si128(_mm_set1_epi32(static_cast<int>(b.codes >> (2 * first))), lane_code);
    const __m128 is_x = _mm_castsi128_ps(_mm_cmpeq_epi32(code, _mm_setzero_si128()));
    const __m128 is_y = _mm_castsi128_ps(_mm_cmpeq_epi32(code, _mm_set_epi32(1 << 6, 1 << 4, 1 << 2, 1)));
    const __m128 is_z = _mm_castsi128_ps(_mm_cmpeq_epi32(code, _mm_set_epi32(2 << 6, 2 << 4, 2 << 2, 2)));
    const auto pick = [&](const __m128* v) {
        return _mm_or_ps(_mm_or_ps(_mm_and_ps(is_x, v[0]), _mm_and_ps(is_y, v[1])), _mm_and_ps(is_z, v[2]));
    };
    // Slots 4..6 and the codes word: one aligned load of the block's second 16 bytes.
    const __m128 split = _mm_load_ps(reinterpret_cast<const float*>(&b) + first);
    const __m128 x = _mm_sub_ps(split, pick(r.org));
    __m128 t = _mm_mul_ps(x, pick(r.inv));
    // widen_split_distance: +-inf one below (the comparison is -1 where true), then
    // c -+ |c| * rel -+ abs.
    const __m128i bits = _mm_castps_si128(t);
    const __m128i inf = _mm_cmpeq_epi32(_mm_and_si128(bits, _mm_set1_epi32(0x7FFFFFFF)), _mm_set1_epi32(0x7F800000));
    const __m128 c = _mm_castsi128_ps(_mm_add_epi32(bits, inf));
    const __m128 m =
        _mm_mul_ps(_mm_and_ps(c, _mm_castsi128_ps(_mm_set1_epi32(0x7FFFFFFF))), _mm_set1_ps(kSplitDistance.rel));
    _mm_store_ps(out.lo + first, _mm_sub_ps(_mm_sub_ps(c, m), _mm_set1_ps(kSplitDistance.abs)));
    _mm_store_ps(out.hi + first, _mm_add_ps(_mm_add_ps(c, m), _mm_set1_ps(kSplitDistance.abs)));
    // A NaN product of an inner slot: the division of distance_to_plane, lane by lane.
    const int inner = _mm_movemask_ps(_mm_or_ps(_mm_or_ps(is_x, is_y), is_z));
    int nan = _mm_movemask_ps(_mm_cmpunord_ps(t, t)) & inner;
    while (nan != 0) [[unlikely]] {
            const std::uint32_t s = first + static_cast<std::uint32_t>(__builtin_ctz(static_cast<unsigned>(nan)));
            const TInterval w = widen_split_distance(pre.distance_to_plane(static_cast<int>(b.code(s)), b.split[s]));
            out.lo[s] = w.lo;
            out.hi[s] = w.hi;
            nan &= nan - 1;
        }
}

KDTRAV_INLINE void block_distances(const RayPrecomputed& pre, const RayLanes& r, const TreeletBlock& b,
                                   BlockDistances& out) {
    slot_distances_4(pre, r, b, 0, out);
    slot_distances_4(pre, r, b, 4, out);
}

}  // namespace kdtrav::detail
#endif
