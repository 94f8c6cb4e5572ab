// SPDX-License-Identifier: Apache-2.0
// The side of a ray on which a triangle edge passes: the sign of the triple product
//     E(a, b) = d · ((a − o) × (b − o))
// for the float inputs as given (origin o, direction d, edge vertices a and b), decided
// exactly. E(b, a) = −E(a, b) exactly, so two triangles sharing an edge always get
// opposite signs for it: the test built on it is watertight by construction.
//
// Filtered (docs/robustness.md section 7): E is evaluated in float in a ray-aligned sheared
// frame, with an error bound computed alongside from the magnitudes involved; the filter
// decides when the float value exceeds it. Otherwise exact_side() computes E exactly,
// in float when every step is exact, else in fixed-point integers (fixed_sum.hpp). The
// exact path is rare (rays within
// a small multiple of the rounding of an edge, or magnitudes beyond 2^60), and it is kept
// out of line, so that its code and stack stay out of the hot loop.
#pragma once
#include <bit>
#include <cstdint>
#include <limits>

#include "kdtrav/detail/fixed_sum.hpp"
#include "kdtrav/detail/inline.hpp"
#include "kdtrav/limits.hpp"
#include "kdtrav/vec3.hpp"

#if defined(__GNUC__) || defined(__clang__)
#define KDTRAV_COLD [[gnu::noinline, gnu::cold]]
#else
#define KDTRAV_COLD
#endif

namespace kdtrav::detail {

// The frame of the float filter: Woop, Benthin and Wald's ray-aligned shear (JCGT 2(1),
// 2013). kz is the dominant axis of d; with s_x = d_kx / d_kz and s_y = d_ky / d_kz, a
// vertex v, A = v − o, has the sheared coordinates x = A_kx − s_x·A_kz, y = A_ky − s_y·A_kz,
// and for an edge a -> b
//     U(a, b) = x_a·y_b − y_a·x_b = E(a, b) / d_kz   (exactly, with exact A, s_x, s_y),
// with kx and ky swapped when d_kz < 0 so that U has the sign of E on every ray. The
// shear is what makes the float evaluation accurate: the coordinates are of the size of
// the triangle seen from the ray, not of its distance, so far and small triangles keep a
// small relative error (the unsheared triple product of the same floats cancels by the
// square of distance / size).
//
// A sheared vertex: its rounded coordinates, and the magnitudes the proof of the bound is
// written in (docs/robustness.md section 7): size = |x| + |y|, and scale, which bounds the
// rounding of x and y (|x − x*| <= 4u·(1 + 3u)·(|A_kx| + |s_x·A_kz|), the same for y) plus a term
// 2^-100·(|A_kz| + 1) that covers underflowing products; +inf outside the range where no
// intermediate can overflow, which makes the filter uncertain.
//
// The shear and the filter are written once over a lane type F: float here (the
// triangle test), or four SSE2 lanes (detail/lanes_sse2.hpp: the leaf blocks' early
// reject), which must reach the scalar test's decision for each lane with the same
// operations in the same order. F provides + - * and abs, and these two:
template <class F>
struct ShearedLanes {
    F x{}, y{}, z{};  // z = A_kz, rounded: t is computed from it
    F size{}, scale{};
};
using ShearedVertex = ShearedLanes<float>;

inline constexpr float kShearMaxScale = 0x1p60f;

// The scale, or +inf where it exceeds kShearMaxScale (or is NaN).
constexpr float within_max_scale(float scale) {
    return scale <= kShearMaxScale ? scale : std::numeric_limits<float>::infinity();
}
constexpr bool exceeds(float value, float bound) { return value > bound; }

// V3 is Vec3 for F = float; a vertex and the origin, as three lanes of F each, otherwise.
template <class V3, class F>
KDTRAV_INLINE constexpr ShearedLanes<F> shear(const V3& v, const V3& org, int kx, int ky, int kz, F sx, F sy) {
    const V3 a = v - org;
    const F px = sx * a[kz], py = sy * a[kz];
    const F x = a[kx] - px, y = a[ky] - py;
    const F scale = ((abs(a[kx]) + abs(px)) + (abs(a[ky]) + abs(py))) + F(0x1p-100f) * (abs(a[kz]) + F(1.0f));
    return {x, y, a[kz], abs(x) + abs(y), within_max_scale(scale)};
}

// The filter's constants. With u = 2^-24 the float U(a, b) is within
//     5u·(1 + 2^-16)·(size_a·scale_b + size_b·scale_a) + 32u²·(1 + 2^-16)·scale_a·scale_b + 2^-126
// of the exact U, and so is the bound computed in float below (the proof is
// robustness.md section 7; the (1 + 2^-16) covers the terms of order u² and the
// roundings of the bound's own computation, 2^-126 the products that underflow).
inline constexpr float kShearFirstOrder = 0x1.40014p-22f;
inline constexpr float kShearSecondOrder = 0x1.0001p-43f;
inline constexpr float kShearAbsolute = 0x1p-126f;

// U(a, b) in float and whether its sign is certainly that of the exact E(a, b). NaN or
// infinite bounds (a vertex out of range) are never exceeded. The constants come from
// `Filter` only so that tests can plant a too-small bound.
template <class F>
struct FilteredLanes {
    F value{};
    decltype(exceeds(F{}, F{})) certain{};  // bool for float, a lane mask for SIMD lanes
};
using FilteredSide = FilteredLanes<float>;

template <class Filter, class F>
KDTRAV_INLINE constexpr FilteredLanes<F> filtered_side(const ShearedLanes<F>& a, const ShearedLanes<F>& b) {
    const F value = a.x * b.y - a.y * b.x;
    const F bound = F(Filter::first_order) * (a.size * b.scale + b.size * a.scale) +
                    (F(Filter::second_order) * (a.scale * b.scale) + F(kShearAbsolute));
    return {value, exceeds(abs(value), bound)};
}

// A certificate of E(a, b) = 0 that needs no arithmetic: each of the six terms
// ±d_x·A_y·B_z of E has a factor that is exactly zero. A = fl(a − o) is zero
// exactly when a = o (a difference of finite floats rounds to zero only when it is zero),
// so the exact term is zero too. It covers the degenerate rays of axis-aligned geometry
// (a ray lying in a floor plane, a ray along an axis onto a vertex) in float; the filter
// cannot (its bound is positive), and the exact sum would cost hundreds of instructions
// for each edge.
KDTRAV_INLINE constexpr bool certainly_zero(const Vec3& d, const Vec3& A, const Vec3& B) {
    const auto zero = [](float f, float g, float h) { return f == 0.0f || g == 0.0f || h == 0.0f; };
    return zero(d[0], A[1], B[2]) && zero(d[0], A[2], B[1]) && zero(d[1], A[2], B[0]) && zero(d[1], A[0], B[2]) &&
           zero(d[2], A[0], B[1]) && zero(d[2], A[1], B[0]);
}

// Whether fl(x − y) is the exact difference: the error term of Knuth's two-sum in float
// is zero (an overflow gives inf − inf = NaN there, which is not zero).
KDTRAV_INLINE constexpr bool difference_is_exact(float x, float y) {
    const float s = x - y;
    const float y_virtual = x - s;
    const float x_virtual = s + y_virtual;
    return (x - x_virtual) + (y_virtual - y) == 0.0f;
}

// E in float when every operation of its evaluation is exact, which is checked as it
// goes: a product of two normal floats (or with a zero) is exact when the significant bits
// of the two significands add up to at most 24 (the product of an m-bit and an n-bit odd
// integer has at most m + n bits), and a sum by the error term of Knuth's two-sum.
// Inside the window (every nonzero |A_i|, |B_i|, |d_i| in [2^-20, 2^40]) the products
// A_y·B_z are normal, an exact difference of two of them is zero or at least 2^-63 (a
// multiple of their ulps), and nothing overflows, so every factor checked is normal or
// zero and the checks are themselves exact. Grid and dyadic geometry (rays aimed at the
// vertices and edges of axis-aligned meshes, the cases that put E at exactly zero)
// evaluates exactly, so its signs, zero included, cost a few dozen float and integer
// operations, a fraction of the fixed-point sum's. (A product with m + n = 25 that still
// fits is sent on to the fixed-point sum: the check is sufficient, not necessary.)
// (0 for a zero, whose products are exact whatever the other factor.)
KDTRAV_INLINE constexpr int significant_bits(float x) {
    if (x == 0.0f) return 0;
    const std::uint32_t significand = (std::bit_cast<std::uint32_t>(x) & 0x7FFFFFu) | 0x800000u;
    return 24 - std::countr_zero(significand);
}

KDTRAV_INLINE constexpr bool in_exact_window(float x) {
    const float m = abs(x);
    return m == 0.0f || (m >= 0x1p-20f && m <= 0x1p40f);
}

struct FloatExactSide {
    bool exact = false;
    float value = 0.0f;
};

// Component i of A and B enters E only through the terms of the two other axes, so it
// matters only when one of their direction components is nonzero: along an axis ray
// (two zero components) the along-axis differences may be anything, inexact or huge.
KDTRAV_INLINE constexpr bool component_used(const Vec3& d, int i) {
    return d[i == 2 ? 0 : i + 1] != 0.0f || d[i == 0 ? 2 : i - 1] != 0.0f;
}

constexpr FloatExactSide float_exact_side(const Vec3& d, const Vec3& A, const Vec3& B) {
    int bits_a[3] = {}, bits_b[3] = {};
    for (int i = 0; i < 3; ++i) {
        if (!in_exact_window(d[i])) return {};
        if (!component_used(d, i)) continue;
        if (!in_exact_window(A[i]) || !in_exact_window(B[i])) return {};
        bits_a[i] = significant_bits(A[i]);
        bits_b[i] = significant_bits(B[i]);
    }
    float value = 0.0f;
    for (int x = 0; x < 3; ++x) {
        if (d[x] == 0.0f) continue;  // an exactly zero term
        const int y = x == 2 ? 0 : x + 1, z = y == 2 ? 0 : y + 1;
        if (bits_a[y] + bits_b[z] > 24 || bits_a[z] + bits_b[y] > 24) return {};
        const float p = A[y] * B[z], q = A[z] * B[y];
        if (!difference_is_exact(p, q)) return {};
        const float c = p - q;
        if (significant_bits(d[x]) + significant_bits(c) > 24) return {};
        const float r = d[x] * c;
        if (!difference_is_exact(value, -r)) return {};
        value = value + r;
    }
    return {true, value};
}

// Whether the vertex v lies exactly on the ray's line: A = fl(v − o) is exact and
// A × d = 0, so E(v, b) = d · (A × B) = 0 for every b and both edges at v have the exact
// value 0. Each component A_y·d_z − A_z·d_y is checked as an equality of two products that
// significant_bits shows exact (inside the window, as above). Rays aimed exactly at a
// vertex (scans and tests of meshes whose vertices and sensor lie on a grid) would
// otherwise take float_exact_side for each of the two edges, about seven times as long.
// Sufficient, not necessary: false means "not shown".
KDTRAV_INLINE constexpr bool on_line(const Vec3& d, const Vec3& v, const Vec3& o) {
    int bits_a[3] = {}, bits_d[3] = {};
    Vec3 A{0.0f, 0.0f, 0.0f};  // an unused component meets only zero direction components: as if 0
    for (int i = 0; i < 3; ++i) {
        if (!in_exact_window(d[i])) return false;
        bits_d[i] = significant_bits(d[i]);
        if (!component_used(d, i)) continue;
        if (!difference_is_exact(v[i], o[i])) return false;
        A[i] = v[i] - o[i];
        if (!in_exact_window(A[i])) return false;
        bits_a[i] = significant_bits(A[i]);
    }
    for (int y = 0; y < 3; ++y) {
        const int z = y == 2 ? 0 : y + 1;
        if (bits_a[y] + bits_d[z] > 24 || bits_a[z] + bits_d[y] > 24) return false;
        if (A[y] * d[z] != A[z] * d[y]) return false;
    }
    return true;
}

// The exact E(a, b): its sign, and a double approximation (relative error below 2^-51)
// for the barycentrics. E is a sum of products of three floats, added up exactly in a
// FixedSum (fixed_sum.hpp):
//   - When the differences a − o, b − o are exact in float (the common case; only the
//     components E uses count, component_used), E = Σ_x d_x·(A_y·B_z − A_z·B_y): in float
//     when that is exact (float_exact_side), else as 6 terms. A ray along an axis from a
//     far origin (its along-axis differences absorb the vertices) stays on this path.
//   - Otherwise E = Σ_x d_x·(a×b + b×o + o×a)_x, which needs no difference: 18 terms.
struct ExactSide {
    int sign = 0;
    double estimate = 0.0;  // 0 with Want::sign
};

// What the caller needs: the sign alone (enough for a miss, the common outcome on the exact
// path), or the estimate too, which costs as much again on a Cortex-M4F (software double).
enum class Want { sign, estimate };

template <class Terms>
constexpr ExactSide fixed_sum_side(const Vec3& d, Want want, Terms terms) {
    FixedSum sum;
    for (int x = 0; x < 3; ++x) {
        const int y = x == 2 ? 0 : x + 1, z = y == 2 ? 0 : y + 1;
        if (d[x] != 0.0f) terms(sum, d[x], y, z);  // a zero component: its terms are zero
    }
    return {sum.sign(), want == Want::estimate ? sum.estimate() : 0.0};
}

KDTRAV_COLD constexpr ExactSide exact_side(const Vec3& o, const Vec3& d, const Vec3& a, const Vec3& b,
                                           Want want = Want::estimate) {
    bool exact_differences = true;
    for (int i = 0; i < 3; ++i)
        exact_differences = exact_differences && (!component_used(d, i) ||
                                                  (difference_is_exact(a[i], o[i]) && difference_is_exact(b[i], o[i])));
    if (exact_differences) {
        const Vec3 A = a - o, B = b - o;
        if (const FloatExactSide f = float_exact_side(d, A, B); f.exact)
            return {f.value > 0.0f ? 1 : (f.value < 0.0f ? -1 : 0), static_cast<double>(f.value)};
        return fixed_sum_side(d, want, [&](FixedSum& sum, float dx, int y, int z) {
            sum.add(dx, A[y], B[z]);
            sum.add(-dx, A[z], B[y]);
        });
    }
    return fixed_sum_side(d, want, [&](FixedSum& sum, float dx, int y, int z) {
        sum.add(dx, a[y], b[z]);
        sum.add(-dx, a[z], b[y]);
        sum.add(dx, b[y], o[z]);
        sum.add(-dx, b[z], o[y]);
        sum.add(dx, o[y], a[z]);
        sum.add(-dx, o[z], a[y]);
    });
}

// The exact volume det(a − o, b − o, c − o) = (a − o) · ((b − o) × (c − o)), rounded to
// double (relative error below 2^-51): the numerator of a crossing's t when the double
// formula from the edge values cancels (estimated_hit). By multilinearity it is
// det(a, b, c) − det(o, b, c) − det(a, o, c) − det(a, b, o), 24 products of three floats
// that need no difference. (Only far origins and huge triangles get here, where the
// differences are rarely exact: one form keeps the code small on a Cortex-M4F.)
KDTRAV_COLD constexpr double exact_volume(const Vec3& o, const Vec3& a, const Vec3& b, const Vec3& c) {
    FixedSum sum;
    const auto add_det = [&](const Vec3& p, const Vec3& q, const Vec3& r, float sign) {
        for (int x = 0; x < 3; ++x) {
            const int y = x == 2 ? 0 : x + 1, z = y == 2 ? 0 : y + 1;
            sum.add(sign * p[x], q[y], r[z]);
            sum.add(-sign * p[x], q[z], r[y]);
        }
    };
    add_det(a, b, c, 1.0f);
    add_det(o, b, c, -1.0f);
    add_det(a, o, c, -1.0f);
    add_det(a, b, o, -1.0f);
    return sum.estimate();
}

}  // namespace kdtrav::detail
