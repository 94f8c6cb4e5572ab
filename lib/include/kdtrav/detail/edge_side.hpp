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

// Whether fl(x − y) is the exact difference: the error term of Knuth's two-sum in float
// is zero (an overflow gives inf − inf = NaN there, which is not zero).
constexpr bool difference_is_exact(float x, float y) {
    const float s = x - y;
    const float y_virtual = x - s;
    const float x_virtual = s + y_virtual;
    return (x - x_virtual) + (y_virtual - y) == 0.0f;
}

// The exact E(a, b): its sign, and a double approximation (relative error a few 2^-53)
// for the barycentrics. Each of its terms d_x·f·g is a product of three floats: f·g is
// exact in double (48 bits), and two_product by the third gives an exact pair, so a sum
// of such terms is an expansion whose exact value is E. Magnitudes stay in
// [2^-447, 2^384], where every step is exact.
//   - When the six differences a − o, b − o are exact in float (the common case), E is
//     Σ_x d_x·(A_y·B_z − A_z·B_y) directly: 12 doubles.
//   - Otherwise E = Σ_x d_x·(a×b + b×o + o×a)_x, which needs no difference: 36 doubles.
struct ExactSide {
    int sign = 0;
    double estimate = 0.0;
};

template <int N>
constexpr void add_triple_product(Expansion<N>& e, float f, float g, float d) {
    const ExactPair p = two_product(static_cast<double>(f) * static_cast<double>(g), static_cast<double>(d));
    e.add(p.lo);
    e.add(p.hi);
}

template <int N, class Terms>
constexpr ExactSide expand(const Vec3& d, Terms terms) {
    Expansion<N> e;
    for (int x = 0; x < 3; ++x) {
        const int y = x == 2 ? 0 : x + 1, z = y == 2 ? 0 : y + 1;
        if (d[x] != 0.0f) terms(e, x, y, z);
    }
    return {e.sign(), e.estimate()};
}

// A second filter, in double, for exact differences A = a − o, B = b − o: every product
// A_y·B_z is exact in double, so E_double = Σ_x fl(d_x·fl(A_y·B_z − A_z·B_y)) has at most four
// roundings per term (u = 2^-53; no underflow or overflow between 2^-447 and 2^384):
// |E_double − E| <= γ(4)·P with the permanent P = Σ_x |d_x|·(|A_y·B_z| + |A_z·B_y|), and the
// computed P and bound lose five roundings, so K = 4u·(1 + 2^-40) covers γ(4)/(1 − u)^5.
// P = 0 means every term is zero: E = 0. Sign 2: undecided. About 30 double operations,
// against a few hundred for the expansion (software double on a Cortex-M4F).
inline constexpr double kDoubleFilterFactor = 0x1.0000000001p-51;

constexpr ExactSide double_filter(const Vec3& d, const Vec3& A, const Vec3& B) {
    double value = 0.0, permanent = 0.0;
    for (int x = 0; x < 3; ++x) {
        const int y = x == 2 ? 0 : x + 1, z = y == 2 ? 0 : y + 1;
        const double p = static_cast<double>(A[y]) * static_cast<double>(B[z]);
        const double q = static_cast<double>(A[z]) * static_cast<double>(B[y]);
        const double dx = static_cast<double>(d[x]);
        value += dx * (p - q);
        permanent += (dx < 0.0 ? -dx : dx) * ((p < 0.0 ? -p : p) + (q < 0.0 ? -q : q));
    }
    if (permanent == 0.0) return {0, 0.0};
    const double bound = kDoubleFilterFactor * permanent;
    if (value > bound) return {1, value};
    if (value < -bound) return {-1, value};
    return {2, 0.0};
}

KDTRAV_COLD constexpr ExactSide exact_side(const Vec3& o, const Vec3& d, const Vec3& a, const Vec3& b) {
    bool exact_differences = true;
    for (int i = 0; i < 3; ++i)
        exact_differences = exact_differences && difference_is_exact(a[i], o[i]) && difference_is_exact(b[i], o[i]);
    if (exact_differences) {
        const Vec3 A = a - o, B = b - o;
        if (const ExactSide s = double_filter(d, A, B); s.sign != 2) return s;
        return expand<12>(d, [&](Expansion<12>& e, int x, int y, int z) {
            add_triple_product(e, A[y], B[z], d[x]);
            add_triple_product(e, -A[z], B[y], d[x]);
        });
    }
    return expand<36>(d, [&](Expansion<36>& e, int x, int y, int z) {
        add_triple_product(e, a[y], b[z], d[x]);
        add_triple_product(e, -a[z], b[y], d[x]);
        add_triple_product(e, b[y], o[z], d[x]);
        add_triple_product(e, -b[z], o[y], d[x]);
        add_triple_product(e, o[y], a[z], d[x]);
        add_triple_product(e, -o[z], a[y], d[x]);
    });
}

}  // namespace kdtrav::detail
