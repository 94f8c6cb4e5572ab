// SPDX-License-Identifier: Apache-2.0
// Eight float lanes in AVX2: lanes_sse2.hpp's operations (the same names, the same
// IEEE single operations lane by lane, the same argument for abs) on __m256, for the
// leaf test of detail/leaf_block_test.hpp. Only translation units compiled for AVX2
// (-mavx2) see it; the tool compiles its leaf loop once per instruction set and picks
// one at run time (tools/isa.hpp). Nothing here uses FMA: the repo builds with
// -ffp-contract=off, so a*b + c stays a rounded product and a rounded sum.
//
// The comparisons are the ordered, quiet ones (_CMP_GT_OQ, _CMP_LE_OQ): a NaN compares
// false, as cmpgtps and the scalar > do.
#pragma once
#if defined(__AVX2__)
#include <immintrin.h>

#include "kdtrav/detail/edge_side.hpp"
#include "kdtrav/detail/inline.hpp"
#include "kdtrav/detail/leaf_blocks.hpp"

#define KDTRAV_LANES_AVX2 1

namespace kdtrav::detail::avx2 {

struct Mask8 {
    __m256 m;
};

struct Float8 {
    __m256 v;

    KDTRAV_INLINE Float8() : v(_mm256_setzero_ps()) {}
    KDTRAV_INLINE explicit Float8(__m256 x) : v(x) {}
    KDTRAV_INLINE Float8(float f) : v(_mm256_set1_ps(f)) {}  // broadcast, as the formulas' constants
};

KDTRAV_INLINE Float8 operator+(Float8 a, Float8 b) { return Float8(_mm256_add_ps(a.v, b.v)); }
KDTRAV_INLINE Float8 operator-(Float8 a, Float8 b) { return Float8(_mm256_sub_ps(a.v, b.v)); }
KDTRAV_INLINE Float8 operator*(Float8 a, Float8 b) { return Float8(_mm256_mul_ps(a.v, b.v)); }
KDTRAV_INLINE Float8 abs(Float8 a) { return Float8(_mm256_andnot_ps(_mm256_set1_ps(-0.0f), a.v)); }

KDTRAV_INLINE Float8 within_max_scale(Float8 scale) {
    const __m256 ok = _mm256_cmp_ps(scale.v, _mm256_set1_ps(kShearMaxScale), _CMP_LE_OQ);
    return Float8(_mm256_blendv_ps(_mm256_set1_ps(std::numeric_limits<float>::infinity()), scale.v, ok));
}
KDTRAV_INLINE Mask8 exceeds(Float8 value, Float8 bound) { return {_mm256_cmp_ps(value.v, bound.v, _CMP_GT_OQ)}; }

KDTRAV_INLINE Mask8 operator&(Mask8 a, Mask8 b) { return {_mm256_and_ps(a.m, b.m)}; }
KDTRAV_INLINE Mask8 operator|(Mask8 a, Mask8 b) { return {_mm256_or_ps(a.m, b.m)}; }
KDTRAV_INLINE Mask8 operator^(Mask8 a, Mask8 b) { return {_mm256_xor_ps(a.m, b.m)}; }
KDTRAV_INLINE Mask8 positive(Float8 a) { return {_mm256_cmp_ps(a.v, _mm256_setzero_ps(), _CMP_GT_OQ)}; }
// Bit i: lane i is set.
KDTRAV_INLINE unsigned bits(Mask8 a) { return static_cast<unsigned>(_mm256_movemask_ps(a.m)); }

// The packet classification's operations (lanes_sse2.hpp): vminps/vmaxps return the
// second operand when the comparison is false, as minps/maxps do.
KDTRAV_INLINE void store(float* p, Float8 a) { _mm256_storeu_ps(p, a.v); }
KDTRAV_INLINE Float8 operator/(Float8 a, Float8 b) { return Float8(_mm256_div_ps(a.v, b.v)); }
KDTRAV_INLINE Float8 min_of(Float8 a, Float8 b) { return Float8(_mm256_min_ps(a.v, b.v)); }
KDTRAV_INLINE Float8 max_of(Float8 a, Float8 b) { return Float8(_mm256_max_ps(a.v, b.v)); }
KDTRAV_INLINE Mask8 at_most(Float8 a, Float8 b) { return {_mm256_cmp_ps(a.v, b.v, _CMP_LE_OQ)}; }
KDTRAV_INLINE Mask8 is_nan(Float8 a) { return {_mm256_cmp_ps(a.v, a.v, _CMP_UNORD_Q)}; }
KDTRAV_INLINE Float8 select(Mask8 m, Float8 yes, Float8 no) { return Float8(_mm256_blendv_ps(no.v, yes.v, m.m)); }
KDTRAV_INLINE Float8 finite_or_max(Float8 a) {
    const __m256i b = _mm256_castps_si256(a.v);
    const __m256i inf =
        _mm256_cmpeq_epi32(_mm256_and_si256(b, _mm256_set1_epi32(0x7FFFFFFF)), _mm256_set1_epi32(0x7F800000));
    return Float8(_mm256_castsi256_ps(_mm256_add_epi32(b, inf)));
}

// Eight consecutive lanes of the leaf blocks: the same row of two blocks (the layout stays
// the four-lane one, so every instruction set reads the same prepared data).
struct Lanes {
    using Float = Float8;
    static constexpr std::uint32_t kWidth = 8;
    // Lanes::kWidth floats from p (any alignment), for the packet classification.
    KDTRAV_INLINE static Float8 load(const float* p) { return Float8(_mm256_loadu_ps(p)); }
    KDTRAV_INLINE static Float8 row(const TriangleBlock* blocks, int row) {
        return Float8(_mm256_insertf128_ps(_mm256_castps128_ps256(_mm_load_ps(blocks[0].rows[row])),
                                           _mm_load_ps(blocks[1].rows[row]), 1));
    }
};

}  // namespace kdtrav::detail::avx2
#endif
