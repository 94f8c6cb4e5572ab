// SPDX-License-Identifier: Apache-2.0
// Four float lanes in SSE2 (the x86-64 baseline), with the operations the shear and the
// edge filter of detail/edge_side.hpp are written in, so that the leaf blocks'
// early reject (detail/leaf_block_test.hpp) runs the scalar test's formulas on four
// triangles at once. Each operation is the IEEE single operation of the scalar code,
// lane by lane (addps, subps, mulps round as addss, subss, mulss; nothing is contracted).
//
// abs clears the sign bit, where kdtrav::abs returns -0 for -0 and keeps a NaN's sign:
// the filter uses abs only in sums of nonnegative terms with a positive constant and in
// comparisons, where the sign of a zero or of a NaN changes no result, so the certain
// masks are the scalar test's bools, lane by lane.
//
// One header per instruction set, each with the same names in its own namespace
// (lanes_avx2.hpp: eight lanes, lanes_avx512.hpp: sixteen), and one algorithm over them
// (leaf_block_test.hpp, templated on the `Lanes` struct at the end).
#pragma once
#if defined(__SSE2__)
#include <emmintrin.h>

#include "kdtrav/detail/edge_side.hpp"
#include "kdtrav/detail/inline.hpp"
#include "kdtrav/detail/leaf_blocks.hpp"

#define KDTRAV_LANES_SSE2 1

namespace kdtrav::detail::sse2 {

struct Mask4 {
    __m128 m;
};

struct Float4 {
    __m128 v;

    KDTRAV_INLINE Float4() : v(_mm_setzero_ps()) {}
    KDTRAV_INLINE explicit Float4(__m128 x) : v(x) {}
    KDTRAV_INLINE Float4(float f) : v(_mm_set1_ps(f)) {}  // broadcast, as the formulas' constants
};

KDTRAV_INLINE Float4 operator+(Float4 a, Float4 b) { return Float4(_mm_add_ps(a.v, b.v)); }
KDTRAV_INLINE Float4 operator-(Float4 a, Float4 b) { return Float4(_mm_sub_ps(a.v, b.v)); }
KDTRAV_INLINE Float4 operator*(Float4 a, Float4 b) { return Float4(_mm_mul_ps(a.v, b.v)); }
KDTRAV_INLINE Float4 abs(Float4 a) { return Float4(_mm_andnot_ps(_mm_set1_ps(-0.0f), a.v)); }

// within_max_scale and exceeds of edge_side.hpp: a NaN compares false, as in the scalar code.
KDTRAV_INLINE Float4 within_max_scale(Float4 scale) {
    const __m128 ok = _mm_cmple_ps(scale.v, _mm_set1_ps(kShearMaxScale));
    const __m128 inf = _mm_set1_ps(std::numeric_limits<float>::infinity());
    return Float4(_mm_or_ps(_mm_and_ps(ok, scale.v), _mm_andnot_ps(ok, inf)));
}
KDTRAV_INLINE Mask4 exceeds(Float4 value, Float4 bound) { return {_mm_cmpgt_ps(value.v, bound.v)}; }

KDTRAV_INLINE Mask4 operator&(Mask4 a, Mask4 b) { return {_mm_and_ps(a.m, b.m)}; }
KDTRAV_INLINE Mask4 operator|(Mask4 a, Mask4 b) { return {_mm_or_ps(a.m, b.m)}; }
KDTRAV_INLINE Mask4 operator^(Mask4 a, Mask4 b) { return {_mm_xor_ps(a.m, b.m)}; }
KDTRAV_INLINE Mask4 positive(Float4 a) { return {_mm_cmpgt_ps(a.v, _mm_setzero_ps())}; }
// Bit i: lane i is set.
KDTRAV_INLINE unsigned bits(Mask4 a) { return static_cast<unsigned>(_mm_movemask_ps(a.m)); }

// The packet classification's operations (detail/packet_crossing.hpp): unaligned stores
// (loads: Lanes::load), the division, minps/maxps (exactly `a < b ? a : b` and `a > b ? a : b`, NaN
// and signed zeros included: Intel's definition returns the second operand when the
// comparison is false), the ordered a <= b, a NaN test, a select, and finite_or_max's
// integer step of +-inf (float_bounds.hpp).
KDTRAV_INLINE void store(float* p, Float4 a) { _mm_storeu_ps(p, a.v); }
KDTRAV_INLINE Float4 operator/(Float4 a, Float4 b) { return Float4(_mm_div_ps(a.v, b.v)); }
KDTRAV_INLINE Float4 min_of(Float4 a, Float4 b) { return Float4(_mm_min_ps(a.v, b.v)); }
KDTRAV_INLINE Float4 max_of(Float4 a, Float4 b) { return Float4(_mm_max_ps(a.v, b.v)); }
KDTRAV_INLINE Mask4 at_most(Float4 a, Float4 b) { return {_mm_cmple_ps(a.v, b.v)}; }
KDTRAV_INLINE Mask4 is_nan(Float4 a) { return {_mm_cmpunord_ps(a.v, a.v)}; }
KDTRAV_INLINE Float4 select(Mask4 m, Float4 yes, Float4 no) {
    return Float4(_mm_or_ps(_mm_and_ps(m.m, yes.v), _mm_andnot_ps(m.m, no.v)));
}
KDTRAV_INLINE Float4 finite_or_max(Float4 a) {  // the comparison is -1 where the lane is +-inf
    const __m128i b = _mm_castps_si128(a.v);
    const __m128i inf = _mm_cmpeq_epi32(_mm_and_si128(b, _mm_set1_epi32(0x7FFFFFFF)), _mm_set1_epi32(0x7F800000));
    return Float4(_mm_castsi128_ps(_mm_add_epi32(b, inf)));
}

// What the leaf test is instantiated with: the lane type, its width, and a row of that
// many consecutive lanes of the leaf blocks (here one block's row: one aligned load).
struct Lanes {
    using Float = Float4;
    static constexpr std::uint32_t kWidth = 4;
    // Lanes::kWidth floats from p (any alignment), for the packet classification.
    KDTRAV_INLINE static Float4 load(const float* p) { return Float4(_mm_loadu_ps(p)); }
    KDTRAV_INLINE static Float4 row(const TriangleBlock* blocks, int row) {
        return Float4(_mm_load_ps(blocks->rows[row]));
    }
};

}  // namespace kdtrav::detail::sse2
#endif
