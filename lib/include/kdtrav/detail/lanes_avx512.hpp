// SPDX-License-Identifier: Apache-2.0
// Sixteen float lanes in AVX-512F: lanes_sse2.hpp's operations (the same names, the same
// IEEE single operations lane by lane, the same argument for abs) on __m512, with the
// comparisons' results in mask registers, for the leaf test of detail/leaf_block_test.hpp.
// Only AVX-512F instructions (no DQ, BW or VL), so -mavx512f is all a translation unit
// needs; only the ones compiled for it see this header (tools/isa.hpp picks them at run
// time). No FMA: -ffp-contract=off keeps every product and sum rounded on its own.
//
// The comparisons are the ordered, quiet ones (_CMP_GT_OQ, _CMP_LE_OQ): a NaN compares
// false, as the scalar > does.
#pragma once
#if defined(__AVX512F__)
#include <immintrin.h>

#include "kdtrav/detail/edge_side.hpp"
#include "kdtrav/detail/inline.hpp"
#include "kdtrav/detail/leaf_blocks.hpp"

#define KDTRAV_LANES_AVX512 1

namespace kdtrav::detail::avx512 {

struct Mask16 {
    __mmask16 m;
};

struct Float16 {
    __m512 v;

    KDTRAV_INLINE Float16() : v(_mm512_setzero_ps()) {}
    KDTRAV_INLINE explicit Float16(__m512 x) : v(x) {}
    KDTRAV_INLINE Float16(float f) : v(_mm512_set1_ps(f)) {}  // broadcast, as the formulas' constants
};

KDTRAV_INLINE Float16 operator+(Float16 a, Float16 b) { return Float16(_mm512_add_ps(a.v, b.v)); }
KDTRAV_INLINE Float16 operator-(Float16 a, Float16 b) { return Float16(_mm512_sub_ps(a.v, b.v)); }
KDTRAV_INLINE Float16 operator*(Float16 a, Float16 b) { return Float16(_mm512_mul_ps(a.v, b.v)); }
KDTRAV_INLINE Float16 abs(Float16 a) { return Float16(_mm512_abs_ps(a.v)); }

KDTRAV_INLINE Float16 within_max_scale(Float16 scale) {
    const __mmask16 ok = _mm512_cmp_ps_mask(scale.v, _mm512_set1_ps(kShearMaxScale), _CMP_LE_OQ);
    return Float16(_mm512_mask_blend_ps(ok, _mm512_set1_ps(std::numeric_limits<float>::infinity()), scale.v));
}
KDTRAV_INLINE Mask16 exceeds(Float16 value, Float16 bound) {
    return {_mm512_cmp_ps_mask(value.v, bound.v, _CMP_GT_OQ)};
}

KDTRAV_INLINE Mask16 operator&(Mask16 a, Mask16 b) { return {static_cast<__mmask16>(a.m & b.m)}; }
KDTRAV_INLINE Mask16 operator|(Mask16 a, Mask16 b) { return {static_cast<__mmask16>(a.m | b.m)}; }
KDTRAV_INLINE Mask16 operator^(Mask16 a, Mask16 b) { return {static_cast<__mmask16>(a.m ^ b.m)}; }
KDTRAV_INLINE Mask16 positive(Float16 a) { return {_mm512_cmp_ps_mask(a.v, _mm512_setzero_ps(), _CMP_GT_OQ)}; }
// Bit i: lane i is set.
KDTRAV_INLINE unsigned bits(Mask16 a) { return a.m; }

// The packet classification's operations (lanes_sse2.hpp): vminps/vmaxps return the
// second operand when the comparison is false, as minps/maxps do.
KDTRAV_INLINE void store(float* p, Float16 a) { _mm512_storeu_ps(p, a.v); }
KDTRAV_INLINE Float16 operator/(Float16 a, Float16 b) { return Float16(_mm512_div_ps(a.v, b.v)); }
// The zero-masking forms with every lane kept are vminps/vmaxps themselves; the unmasked
// intrinsics pass GCC 12 an undefined source that -Wmaybe-uninitialized flags.
KDTRAV_INLINE Float16 min_of(Float16 a, Float16 b) { return Float16(_mm512_maskz_min_ps(0xFFFF, a.v, b.v)); }
KDTRAV_INLINE Float16 max_of(Float16 a, Float16 b) { return Float16(_mm512_maskz_max_ps(0xFFFF, a.v, b.v)); }
KDTRAV_INLINE Mask16 at_most(Float16 a, Float16 b) { return {_mm512_cmp_ps_mask(a.v, b.v, _CMP_LE_OQ)}; }
KDTRAV_INLINE Mask16 is_nan(Float16 a) { return {_mm512_cmp_ps_mask(a.v, a.v, _CMP_UNORD_Q)}; }
KDTRAV_INLINE Float16 select(Mask16 m, Float16 yes, Float16 no) {
    return Float16(_mm512_mask_blend_ps(m.m, no.v, yes.v));
}
KDTRAV_INLINE Float16 finite_or_max(Float16 a) {  // one below where the lane is +-inf
    const __m512i b = _mm512_castps_si512(a.v);
    const __mmask16 inf =
        _mm512_cmpeq_epi32_mask(_mm512_and_si512(b, _mm512_set1_epi32(0x7FFFFFFF)), _mm512_set1_epi32(0x7F800000));
    return Float16(_mm512_castsi512_ps(_mm512_mask_sub_epi32(b, inf, b, _mm512_set1_epi32(1))));
}

// Sixteen consecutive lanes of the leaf blocks: the same row of four blocks.
struct Lanes {
    using Float = Float16;
    static constexpr std::uint32_t kWidth = 16;
    // Lanes::kWidth floats from p (any alignment), for the packet classification.
    KDTRAV_INLINE static Float16 load(const float* p) { return Float16(_mm512_loadu_ps(p)); }
    KDTRAV_INLINE static Float16 row(const TriangleBlock* blocks, int row) {
        __m512 v = _mm512_castps128_ps512(_mm_load_ps(blocks[0].rows[row]));
        v = _mm512_insertf32x4(v, _mm_load_ps(blocks[1].rows[row]), 1);
        v = _mm512_insertf32x4(v, _mm_load_ps(blocks[2].rows[row]), 2);
        return Float16(_mm512_insertf32x4(v, _mm_load_ps(blocks[3].rows[row]), 3));
    }
};

}  // namespace kdtrav::detail::avx512
#endif
