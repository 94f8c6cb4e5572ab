// SPDX-License-Identifier: Apache-2.0
// The side of a ray on which a triangle edge passes: the sign of the triple product
//     E(a, b) = d · ((a − o) × (b − o))
// for the float inputs as given (origin o, direction d, edge vertices a and b), decided
// exactly. E(b, a) = −E(a, b) exactly, so two triangles sharing an edge always get
// opposite signs for it: the test built on it is watertight by construction.
//
// Filtered (docs/robustness.md section 7): E is evaluated in float, with a static error
// bound that holds whenever the magnitudes are in a window where no intermediate
// overflows and underflow cannot matter; the filter decides when |E_float| exceeds the
// bound. Otherwise exact_side() computes E exactly with expansions of doubles. The
// exact path is rare (rays within a few ulps of an edge, or magnitudes outside the
// window), and it is kept out of line, so that its code and stack stay out of the hot
// loop.
#pragma once
#include "kdtrav/detail/expansion.hpp"
#include "kdtrav/detail/inline.hpp"
#include "kdtrav/limits.hpp"
#include "kdtrav/vec3.hpp"

#if defined(__GNUC__) || defined(__clang__)
#define KDTRAV_COLD [[gnu::noinline, gnu::cold]]
#else
#define KDTRAV_COLD
#endif

namespace kdtrav::detail {

// A triangle vertex relative to the ray origin, rounded to float, and the largest
// magnitude of its components (the filter's bound is in terms of it).
struct RelativeVertex {
    Vec3 p;
    float max_abs = 0.0f;
};

KDTRAV_INLINE constexpr RelativeVertex relative_vertex(const Vec3& v, const Vec3& org) {
    const Vec3 p = v - org;
    const float mx = abs(p[0]), my = abs(p[1]), mz = abs(p[2]);
    const float m = mx > my ? mx : my;
    return {p, m > mz ? m : mz};
}

// The filter's constants (the proof is docs/robustness.md section 7). With u = 2^-24,
// γ(n) = n·u/(1 − n·u), and mA, mB the largest magnitudes of the rounded a − o, b − o:
//   |E_float − E| <= (2·(γ(5) + 2u + u²) + σ)·‖d‖₁·mA·mB
// inside the window below, σ < 2^-58 covering underflowing products; the computed scale
// p = fl(fl(mA·mB)·fl(‖d‖₁)) and the bound fl(K·p) lose five roundings, (1 − u)^5. The
// factor K is the smallest float with K·(1 − u)^5 >= 2·(γ(5) + 2u + u²) + σ:
// (14 + 2^-17)·u (tests/test_exact_predicates.cpp checks both the inequality and that
// one ulp less breaks it).
inline constexpr float kEdgeFilterFactor = 0x1.c0001p-21f;
// The window: mA·mB >= 2^-60 and 2^-90 <= p <= 2^100. Below, an underflowing product
// (absolute error 2^-150) could exceed 2^-35 of the bound; above, a partial sum could
// overflow.
inline constexpr float kEdgeFilterMinProduct = 0x1p-60f;
inline constexpr float kEdgeFilterMinScale = 0x1p-90f;
inline constexpr float kEdgeFilterMaxScale = 0x1p100f;

// E(a, b) in float, and whether its sign is certainly that of the exact E. A NaN or
// infinite intermediate leaves the scale outside the window (or NaN), so it is never
// certain. The factor is a parameter only so that tests can plant a too-small bound.
struct FilteredSide {
    float value = 0.0f;
    bool certain = false;
};

KDTRAV_INLINE constexpr FilteredSide filtered_side(const Vec3& d, float d_l1, const RelativeVertex& a,
                                                   const RelativeVertex& b, float factor = kEdgeFilterFactor) {
    const Vec3& A = a.p;
    const Vec3& B = b.p;
    const float cx = A[1] * B[2] - A[2] * B[1];
    const float cy = A[2] * B[0] - A[0] * B[2];
    const float cz = A[0] * B[1] - A[1] * B[0];
    const float value = d[0] * cx + d[1] * cy + d[2] * cz;
    const float product = a.max_abs * b.max_abs;
    const float scale = product * d_l1;
    const bool in_window =
        product >= kEdgeFilterMinProduct && scale >= kEdgeFilterMinScale && scale <= kEdgeFilterMaxScale;
    return {value, in_window && abs(value) > factor * scale};
}

// A certificate of E(a, b) = 0 that needs no arithmetic: each of the six terms
// ±d_x·A_y·B_z of the expansion has a factor that is exactly zero. A = fl(a − o) is zero
// exactly when a = o (a difference of finite floats rounds to zero only when it is zero),
// so the exact term is zero too. It covers the degenerate rays of axis-aligned geometry
// (a ray lying in a floor plane, a ray along an axis onto a vertex) in float; the filter
// cannot (its bound is positive), and the expansions would cost thousands of instructions
// in software double on a Cortex-M4F.
KDTRAV_INLINE constexpr bool certainly_zero(const Vec3& d, const Vec3& A, const Vec3& B) {
    const auto zero = [](float f, float g, float h) { return f == 0.0f || g == 0.0f || h == 0.0f; };
    return zero(d[0], A[1], B[2]) && zero(d[0], A[2], B[1]) && zero(d[1], A[2], B[0]) && zero(d[1], A[0], B[2]) &&
           zero(d[2], A[0], B[1]) && zero(d[2], A[1], B[0]);
}

// The exact E(a, b): its sign, and a double approximation (relative error a few 2^-53)
// for the barycentrics. Expanded as E = Σ_x d_x·(a×b + b×o + o×a)_x: 18 products of two
// floats, each exact in double (48 bits), times a float by two_product: 36 doubles whose
// exact sum is E. Magnitudes stay in [2^-447, 2^384], where every step is exact.
struct ExactSide {
    int sign = 0;
    double estimate = 0.0;
};

KDTRAV_COLD constexpr ExactSide exact_side(const Vec3& o, const Vec3& d, const Vec3& a, const Vec3& b) {
    Expansion<36> e;
    const auto add_term = [&e](float f, float g, float dx) {
        const ExactPair p = two_product(static_cast<double>(f) * static_cast<double>(g), static_cast<double>(dx));
        e.add(p.lo);
        e.add(p.hi);
    };
    for (int x = 0; x < 3; ++x) {
        const int y = x == 2 ? 0 : x + 1, z = y == 2 ? 0 : y + 1;
        if (d[x] == 0.0f) continue;
        add_term(a[y], b[z], d[x]);
        add_term(-a[z], b[y], d[x]);
        add_term(b[y], o[z], d[x]);
        add_term(-b[z], o[y], d[x]);
        add_term(o[y], a[z], d[x]);
        add_term(-o[z], a[y], d[x]);
    }
    return {e.sign(), e.estimate()};
}

}  // namespace kdtrav::detail
