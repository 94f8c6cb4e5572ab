// SPDX-License-Identifier: Apache-2.0
// Triangles and the ray/triangle test: a float-first test whose hit/miss decision is
// exact for the float inputs as given (docs/robustness.md section 7).
//
// The ray o + t·d crosses the closed triangle (v0, v1, v2) iff the three edge signs
//     w0 = E(v1, v2),  w1 = E(v2, v0),  w2 = E(v0, v1),   E(a, b) = d · ((a − o) × (b − o))
// are all >= 0 or all <= 0 and not all zero (detail/edge_side.hpp decides each sign
// exactly, in float when its filter can, else exactly in double expansions). They are
// the scaled barycentrics of the crossing point, and w0 + w1 + w2 = d · n. Since
// E(b, a) = −E(a, b) exactly, a ray through a shared edge or vertex of a closed mesh
// hits at least one of the triangles sharing it (watertight), and contacts on an edge or
// a vertex are hits. All three zero means the ray lies in the triangle's plane or the
// triangle has zero area: a miss (the contact, if any, is a segment of the triangle's
// edges or inside it, and the neighbours that are not coplanar report it).
#pragma once
#include <cstdint>
#include <limits>

#include "kdtrav/detail/edge_side.hpp"
#include "kdtrav/detail/inline.hpp"
#include "kdtrav/hit.hpp"
#include "kdtrav/ray.hpp"

namespace kdtrav {

struct Triangle {
    Vec3 v0, v1, v2;
};

// Per-ray constants of the test.
struct TrianglePrecomputed {
    Vec3 org, dir;
    float dir_l1 = 0.0f;  // |d_x| + |d_y| + |d_z|, rounded: the filter's scale
    int k = 0;            // the dominant axis of d: t is read on it

    explicit constexpr TrianglePrecomputed(const Ray& r)
        : org(r.org), dir(r.dir), dir_l1(abs(r.dir[0]) + abs(r.dir[1]) + abs(r.dir[2])) {
        const float ax = abs(r.dir[0]), ay = abs(r.dir[1]), az = abs(r.dir[2]);
        k = (ax >= ay && ax >= az) ? 0 : (ay >= az ? 1 : 2);
    }
};

struct TriangleHit {
    bool hit = false;
    float t = 0.0f, u = 0.0f, v = 0.0f;
    bool exact_path = false;  // the exact fallback ran, hit or miss (for instrumentation)
};

namespace detail {

// The hit from the three edge values (all of one sign, not all zero): barycentrics
// w_i / (w0 + w1 + w2), and t on the dominant axis k from the crossing point,
// t = (b0·(v0 − o)_k + b1·(v1 − o)_k + b2·(v2 − o)_k) / d_k, in Real (float on the
// filtered path, double on the exact one). A hit when t is finite and in [tmin, tmax].
template <class Real>
KDTRAV_INLINE constexpr TriangleHit barycentric_hit(const Real (&w)[3], const Real (&rel_k)[3], Real d_k, float tmin,
                                                    float tmax, bool exact_path) {
    const Real inv_det = Real(1) / (w[0] + w[1] + w[2]);
    const Real b0 = w[0] * inv_det, b1 = w[1] * inv_det, b2 = w[2] * inv_det;
    const float t = static_cast<float>((b0 * rel_k[0] + b1 * rel_k[1] + b2 * rel_k[2]) / d_k);
    // Rejects a NaN t, and t = +inf: a hit too far for a float is no point of the ray.
    if (!(t >= tmin && t <= tmax) || t == std::numeric_limits<float>::infinity()) return {false, 0, 0, 0, exact_path};
    return {true, t, static_cast<float>(b1), static_cast<float>(b2), exact_path};
}

constexpr bool opposite(const FilteredSide& a, const FilteredSide& b) {
    return a.certain && b.certain && ((a.value > 0.0f) != (b.value > 0.0f));
}

// The exact path: every edge sign exactly, the hit in double. Out of line and cold.
KDTRAV_COLD constexpr TriangleHit intersect_exact(const TrianglePrecomputed& p, const Triangle& tri, float tmin,
                                                  float tmax) {
    const Vec3 v[3] = {tri.v0, tri.v1, tri.v2};
    double w[3] = {};
    int positive = 0, negative = 0;
    for (int i = 0; i < 3; ++i) {
        const ExactSide s = exact_side(p.org, p.dir, v[i == 2 ? 0 : i + 1], v[i == 0 ? 2 : i - 1]);
        positive += s.sign > 0;
        negative += s.sign < 0;
        w[i] = s.estimate;
    }
    if ((positive > 0 && negative > 0) || positive + negative == 0) return {false, 0, 0, 0, true};
    const int k = p.k;
    const double rel_k[3] = {static_cast<double>(tri.v0[k]) - static_cast<double>(p.org[k]),
                             static_cast<double>(tri.v1[k]) - static_cast<double>(p.org[k]),
                             static_cast<double>(tri.v2[k]) - static_cast<double>(p.org[k])};
    return barycentric_hit<double>(w, rel_k, static_cast<double>(p.dir[k]), tmin, tmax, true);
}

// Some edge sign is uncertain after the filter. Edges that are certainly zero
// (certainly_zero) join the certain ones, and when that decides all three the hit is
// computed in float as on the filtered path; otherwise intersect_exact. Out of line.
KDTRAV_COLD constexpr TriangleHit intersect_uncertain(const TrianglePrecomputed& p, const Triangle& tri,
                                                      const RelativeVertex (&r)[3], FilteredSide (&s)[3], float tmin,
                                                      float tmax) {
    int positive = 0, negative = 0;
    for (int i = 0; i < 3; ++i) {
        if (!s[i].certain && certainly_zero(p.dir, r[i == 2 ? 0 : i + 1].p, r[i == 0 ? 2 : i - 1].p))
            s[i] = {0.0f, true};
        if (!s[i].certain) return intersect_exact(p, tri, tmin, tmax);
        positive += s[i].value > 0.0f;
        negative += s[i].value < 0.0f;
    }
    if ((positive > 0 && negative > 0) || positive + negative == 0) return {};
    // A certificate needs no range, the float hit does: a difference beyond FLT_MAX (an
    // origin beyond kMaxCoordinate) would make 0 * inf = NaN of a zero weight.
    if (!is_finite(r[0].max_abs) || !is_finite(r[1].max_abs) || !is_finite(r[2].max_abs))
        return intersect_exact(p, tri, tmin, tmax);
    const float w[3] = {s[0].value, s[1].value, s[2].value};
    const float rel_k[3] = {r[0].p[p.k], r[1].p[p.k], r[2].p[p.k]};
    return barycentric_hit<float>(w, rel_k, p.dir[p.k], tmin, tmax, false);
}

}  // namespace detail

// The filter's bound factor (detail/edge_side.hpp), as a type so that the verifier's
// teeth can plant a smaller one; every user gets the proven one.
struct ProvenEdgeFilter {
    static constexpr float factor = detail::kEdgeFilterFactor;
};

// The test. Deterministic: the same bits on every target (no FMA contraction, built with
// -ffp-contract=off). The float path computes the edge values, t, u and v in float; an
// edge the filter cannot decide is decided by the zero certificate (still float) or by
// the exact path (edge_side.hpp), which then computes t, u, v in double.
template <class Filter = ProvenEdgeFilter>
KDTRAV_INLINE constexpr TriangleHit intersect(const TrianglePrecomputed& p, const Triangle& tri, float tmin,
                                              float tmax) {
    const auto filtered_side = [&p](const detail::RelativeVertex& a, const detail::RelativeVertex& b) {
        return detail::filtered_side(p.dir, p.dir_l1, a, b, Filter::factor);
    };
    const detail::RelativeVertex a = detail::relative_vertex(tri.v0, p.org), b = detail::relative_vertex(tri.v1, p.org),
                                 c = detail::relative_vertex(tri.v2, p.org);
    const detail::FilteredSide s2 = filtered_side(a, b);
    const detail::FilteredSide s0 = filtered_side(b, c);
    if (detail::opposite(s0, s2)) return {};  // most misses end here, after two edges
    const detail::FilteredSide s1 = filtered_side(c, a);
    if (detail::opposite(s1, s0) || detail::opposite(s1, s2)) return {};
    if (!(s0.certain && s1.certain && s2.certain)) {
        const detail::RelativeVertex r[3] = {a, b, c};
        detail::FilteredSide s[3] = {s0, s1, s2};
        return detail::intersect_uncertain(p, tri, r, s, tmin, tmax);
    }
    const float w[3] = {s0.value, s1.value, s2.value};
    const float rel_k[3] = {a.p[p.k], b.p[p.k], c.p[p.k]};
    return detail::barycentric_hit<float>(w, rel_k, p.dir[p.k], tmin, tmax, false);
}

}  // namespace kdtrav
