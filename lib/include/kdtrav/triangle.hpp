// SPDX-License-Identifier: Apache-2.0
// Triangles and the ray/triangle test: a float-first test whose hit/miss decision is
// exact for the float inputs as given (docs/robustness.md section 7).
//
// The ray o + t·d crosses the closed triangle (v0, v1, v2) iff the three edge values
//     E(v2, v1),  E(v0, v2),  E(v1, v0),   E(a, b) = d · ((a − o) × (b − o))
// are all >= 0 or all <= 0 and not all zero; they are the scaled barycentrics of v0, v1,
// v2 at the crossing point. detail/edge_side.hpp decides each sign exactly: in float in
// Woop, Benthin and Wald's sheared frame with a proven error bound when it can, else with
// fixed-point integers. Since E(b, a) = −E(a, b) exactly, a ray through a shared edge or vertex
// of a closed mesh hits at least one of the triangles sharing it (watertight), and
// contacts on an edge or a vertex are hits. All three zero means the ray lies in the
// triangle's plane or the triangle has zero area: a miss (the neighbours that are not
// coplanar with the ray report the contact).
#pragma once
#include <bit>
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

// Per-ray constants of the test: the shear (detail/edge_side.hpp) and the ray itself,
// which the exact fallback needs.
struct TrianglePrecomputed {
    Vec3 org, dir;
    int kx = 0, ky = 1, kz = 2;  // permutation: kz is the dominant direction axis
    float sx = 0.0f, sy = 0.0f, sz = 0.0f;

    explicit constexpr TrianglePrecomputed(const Ray& r) : org(r.org), dir(r.dir) {
        const float ax = abs(r.dir[0]), ay = abs(r.dir[1]), az = abs(r.dir[2]);
        kz = (ax >= ay && ax >= az) ? 0 : (ay >= az ? 1 : 2);
        kx = kz == 2 ? 0 : kz + 1;
        ky = kx == 2 ? 0 : kx + 1;
        // Swapping kx and ky when dir[kz] < 0 gives the sheared edge values the sign of E
        // on every ray.
        if (r.dir[kz] < 0.0f) {
            const int k = kx;
            kx = ky;
            ky = k;
        }
        sx = r.dir[kx] / r.dir[kz];
        sy = r.dir[ky] / r.dir[kz];
        sz = 1.0f / r.dir[kz];
    }
};

// A miss has hit = false and t = +inf, which no hit has (hit_at). (Being not all zero bytes
// also keeps GCC at -Os from clearing the struct with a call to memset for every miss: on
// a Cortex-M4F that was 6% of a ray's instructions.)
struct TriangleHit {
    bool hit = false;
    float t = std::numeric_limits<float>::infinity(), u = 0.0f, v = 0.0f;
    bool exact_path = false;  // exact_side ran, hit or miss (for instrumentation; not the certificates alone)
};

// The filter's bound constants (detail/edge_side.hpp), as a type so that tests and the
// verifier's teeth can plant a smaller bound; every user gets the proven one.
struct ProvenEdgeFilter {
    static constexpr float first_order = detail::kShearFirstOrder;
    static constexpr float second_order = detail::kShearSecondOrder;
};

namespace detail {

KDTRAV_INLINE constexpr bool opposite(const FilteredSide& a, const FilteredSide& b) {
    return a.certain && b.certain && ((a.value > 0.0f) != (b.value > 0.0f));
}

// A hit with t in [tmin, tmax], finite; otherwise a miss.
constexpr TriangleHit hit_at(float t, float u, float v, float tmin, float tmax, bool exact_path) {
    // Rejects a NaN t, and t = +inf: a hit too far for a float is no point of the ray.
    if (!(t >= tmin && t <= tmax) || t == std::numeric_limits<float>::infinity()) return {.exact_path = exact_path};
    return {true, t, u, v, exact_path};
}

// The scaled barycentrics of a, b, c in double: the exact values of the sheared
// products (a product of two floats is exact in double), and their sum.
struct ShearedValues {
    double u = 0.0, v = 0.0, w = 0.0, sum = 0.0;
};

KDTRAV_INLINE constexpr ShearedValues sheared_values(const ShearedVertex& a, const ShearedVertex& b,
                                                     const ShearedVertex& c) {
    const double ax = static_cast<double>(a.x), ay = static_cast<double>(a.y);
    const double bx = static_cast<double>(b.x), by = static_cast<double>(b.y);
    const double cx = static_cast<double>(c.x), cy = static_cast<double>(c.y);
    const double u = cx * by - cy * bx, v = ax * cy - ay * cx, w = bx * ay - by * ax;
    return {u, v, w, u + v + w};
}

// The biased binary exponent of a double (0 for zero and subnormals): integer work,
// where comparing magnitudes in double would be soft-float calls on a Cortex-M4F.
KDTRAV_INLINE constexpr int binary_exponent(double x) {
    return static_cast<int>((std::bit_cast<std::uint64_t>(x) >> 52) & 0x7FFu);
}

// An edge on the exact path: its sign and, once known, a double estimate of its exact
// value E (relative error below 2^-51; exactly 0 when the value is 0).
struct EdgeValue {
    double estimate;
    int sign;
    bool estimated;
};

// t, u, v of a crossing from its three edge values E_i (all of one sign or zero, not all
// zero; E_i is the scaled barycentric of v[i]).
//   - Two of them zero: the ray passes through the vertex of the third, whose parameter
//     is t = (v_j − o)_kz / d_kz, computed in double (the difference of two floats, one
//     division, each rounded once to 53 bits), barycentrics exactly 0 and 1. Rays aimed
//     at vertices are common in tests and scans of axis-aligned scenes; this spares them
//     the third edge's estimate and most of the software double on a Cortex-M4F.
//   - Otherwise t = Σ E_i·(v_i − o)_kz / (Σ E_i · d_kz), with no cancellation in Σ E_i, from
//     the estimates (the edges without one get theirs from exact_side here). The
//     numerator can cancel: a triangle reaching far beyond the crossing along kz, seen
//     from a far origin, has terms 2^100 times its value, and its t came out garbage or
//     infinite (a false miss). When more than 22 bits cancel, the numerator is the exact
//     volume det(v0 − o, v1 − o, v2 − o) = (v0 − o) · n = −t · Σ E_i instead (with these
//     orientations Σ E_i = −d · n, n = (v1 − v0) × (v2 − v0)).
KDTRAV_COLD constexpr TriangleHit estimated_hit(const TrianglePrecomputed& p, const Vec3 (&v)[3], EdgeValue (&e)[3],
                                                float tmin, float tmax, bool exact_path) {
    const int zeros = (e[0].sign == 0) + (e[1].sign == 0) + (e[2].sign == 0);
    const double org_k = static_cast<double>(p.org[p.kz]), dir_k = static_cast<double>(p.dir[p.kz]);
    if (zeros == 2) {
        const int j = e[0].sign != 0 ? 0 : (e[1].sign != 0 ? 1 : 2);
        const double t = (static_cast<double>(v[j][p.kz]) - org_k) / dir_k;
        return hit_at(static_cast<float>(t), j == 1 ? 1.0f : 0.0f, j == 2 ? 1.0f : 0.0f, tmin, tmax, exact_path);
    }
    double num = 0.0, det = 0.0;
    int top = 0;  // the largest binary exponent of a term of num
    for (int i = 0; i < 3; ++i) {
        if (!e[i].estimated) {
            e[i].estimate = exact_side(p.org, p.dir, v[i == 0 ? 2 : i - 1], v[i == 2 ? 0 : i + 1]).estimate;
            exact_path = true;
        }
        const double term = e[i].estimate * (static_cast<double>(v[i][p.kz]) - org_k);
        num += term;
        if (const int e = binary_exponent(term); e > top) top = e;
        det += e[i].estimate;
    }
    const double inv_det = 1.0 / det;
    // num is within 3·2^-49 of its largest term: 22 bits cancelled leave t within 2^-24.
    const double t =
        top - binary_exponent(num) <= 22 ? num * inv_det / dir_k : -exact_volume(p.org, v[0], v[1], v[2]) * inv_det;
    return hit_at(static_cast<float>(t), static_cast<float>(e[1].estimate * inv_det),
                  static_cast<float>(e[2].estimate * inv_det), tmin, tmax, exact_path);
}

KDTRAV_INLINE constexpr bool all_beyond(double a, double b, double c, double m) {
    return (a >= m && b >= m && c >= m) || (a <= -m && b <= -m && c <= -m);
}

// A certified crossing whose sheared t came out beyond 2^126 (sheared_hit): t, u, v from
// the exact values of its edges, all nonzero and of one sign.
KDTRAV_COLD constexpr TriangleHit far_crossing(const TrianglePrecomputed& p, const Triangle& tri, float tmin,
                                               float tmax) {
    const Vec3 v[3] = {tri.v0, tri.v1, tri.v2};
    EdgeValue e[3] = {{0.0, 1, false}, {0.0, 1, false}, {0.0, 1, false}};
    return estimated_hit(p, v, e, tmin, tmax, true);
}

// t, u, v of a crossing from its sheared values: the watertight test's formulas, in
// double, with the sheared z coordinates sz·A_kz (exact in double too). When the filter
// certified all three values they are nonzero and of one sign (robustness.md section 7).
// Their t is a mean of the z coordinates with weights of one sign, but weights only as
// good as the filter's bound allows: a triangle that reaches from near the origin to far
// along the ray can give a t beyond 2^126 (infinite: a false miss) for a crossing near
// the origin. Such a t is computed again from the exact values (far_crossing), unless
// every z is beyond 2^127 on one side, which puts the exact t there too.
KDTRAV_INLINE constexpr TriangleHit sheared_hit(const TrianglePrecomputed& p, const Triangle& tri,
                                                const ShearedVertex& a, const ShearedVertex& b, const ShearedVertex& c,
                                                const ShearedValues& x, float tmin, float tmax) {
    // sz = fl(1 / d_kz) is infinite for |d_kz| < 2^-128, where the crossing can still be
    // at a float t: the reciprocal in double then (1/d is below 2^150 there).
    const double sz = abs(p.sz) != std::numeric_limits<float>::infinity() ? static_cast<double>(p.sz)
                                                                          : 1.0 / static_cast<double>(p.dir[p.kz]);
    const double az = sz * static_cast<double>(a.z), bz = sz * static_cast<double>(b.z),
                 cz = sz * static_cast<double>(c.z);
    const double inv_det = 1.0 / x.sum;
    const float t = static_cast<float>((x.u * az + x.v * bz + x.w * cz) * inv_det);
    if (!(abs(t) < 0x1p126f) && !all_beyond(az, bz, cz, 0x1p127)) return far_crossing(p, tri, tmin, tmax);
    return hit_at(t, static_cast<float>(x.v * inv_det), static_cast<float>(x.w * inv_det), tmin, tmax, false);
}

// Some edge is uncertain after the float filter. Its sign comes from the zero
// certificate (float, exact) or else from exact_side; the certain edges keep theirs. A
// crossing takes t, u, v from exact estimates (estimated_hit): the sheared values of an
// uncertain edge may have either sign, and with subnormal or far coordinates their t is
// not to be trusted. Out of line and cold: rays within the filter's bound of an edge.
KDTRAV_COLD constexpr TriangleHit intersect_uncertain(const TrianglePrecomputed& p, const Triangle& tri,
                                                      const FilteredSide (&side)[3], float tmin, float tmax) {
    // The three values sum to d · ((v1 − v0) × (v2 − v0)) = d · n: when the zero certificate
    // shows d · n = 0 (a ray parallel to an axis-aligned triangle, or a degenerate one), they
    // cannot all be of one sign unless all are zero: a miss either way.
    if (certainly_zero(p.dir, tri.v1 - tri.v0, tri.v2 - tri.v0)) return {};
    const Vec3 v[3] = {tri.v0, tri.v1, tri.v2};
    // Every e[i] is written whole below, certain edges first: clearing the array made GCC
    // at -Os call memset on every uncertain test, more than the rest of this function on
    // a Cortex-M4F. An exact sign that contradicts one already known ends the test: a miss.
    EdgeValue e[3];
    int positive = 0, negative = 0;
    const auto contradicts = [&](int sign) {  // counts the sign; true once two signs disagree
        positive += sign > 0;
        negative += sign < 0;
        return positive > 0 && negative > 0;
    };
    for (int i = 0; i < 3; ++i)
        if (side[i].certain && contradicts((e[i] = {0.0, side[i].value > 0.0f ? 1 : -1, false}).sign)) return {};
    bool exact = false;
    int on_ray[3] = {-1, -1, -1};  // on_line() of each vertex, once asked
    const auto vertex_on_ray = [&](int k) {
        if (on_ray[k] < 0) on_ray[k] = on_line(p.dir, v[k], p.org) ? 1 : 0;
        return on_ray[k] == 1;
    };
    for (int i = 0; i < 3; ++i) {
        if (side[i].certain) continue;
        // Edge i is (v[i + 2], v[i + 1]) mod 3, the one opposite v[i].
        const int f = i == 0 ? 2 : i - 1, g = i == 2 ? 0 : i + 1;
        const Vec3& first = v[f];
        const Vec3& second = v[g];
        if (certainly_zero(p.dir, first - p.org, second - p.org) || vertex_on_ray(f) || vertex_on_ray(g)) {
            e[i] = {0.0, 0, true};
            continue;
        }
        // The sign alone: most such triangles are missed; a hit asks for the estimate
        // (estimated_hit), which an exact zero does not need.
        exact = true;
        const int sign = exact_side(p.org, p.dir, first, second, Want::sign).sign;
        e[i] = {0.0, sign, sign == 0};
        if (contradicts(sign)) return {.exact_path = true};
    }
    if (positive + negative == 0) return {.exact_path = exact};
    return estimated_hit(p, v, e, tmin, tmax, exact);
}

}  // namespace detail

// The test. Deterministic: the same bits on every target (no FMA contraction, built with
// -ffp-contract=off). Misses and the decision are in float unless an edge is uncertain;
// a certified hit computes t, u, v in double (the watertight test's formulas).
template <class Filter = ProvenEdgeFilter>
KDTRAV_INLINE constexpr TriangleHit intersect(const TrianglePrecomputed& p, const Triangle& tri, float tmin,
                                              float tmax) {
    const detail::ShearedVertex a = detail::shear(tri.v0, p.org, p.kx, p.ky, p.kz, p.sx, p.sy),
                                b = detail::shear(tri.v1, p.org, p.kx, p.ky, p.kz, p.sx, p.sy),
                                c = detail::shear(tri.v2, p.org, p.kx, p.ky, p.kz, p.sx, p.sy);
    // The scaled barycentrics of a, b, c: U(c, b), U(a, c), U(b, a). Most misses show a
    // certain sign of each opposite to another, after two edges.
    const detail::FilteredSide su = detail::filtered_side<Filter>(c, b);
    const detail::FilteredSide sw = detail::filtered_side<Filter>(b, a);
    if (detail::opposite(su, sw)) return {};
    const detail::FilteredSide sv = detail::filtered_side<Filter>(a, c);
    if (detail::opposite(sv, su) || detail::opposite(sv, sw)) return {};
    if (!(su.certain && sv.certain && sw.certain)) {
        const detail::FilteredSide side[3] = {su, sv, sw};
        return detail::intersect_uncertain(p, tri, side, tmin, tmax);
    }
    return detail::sheared_hit(p, tri, a, b, c, detail::sheared_values(a, b, c), tmin, tmax);
}

// One primitive's test for a closest- or any-hit query: tri (primitive prim) on
// [tmin, best.t]; a hit closer() than best is stored there. True when it was. Every leaf
// loop (the intersector's, the leaf blocks', a packet's lanes) records hits through here,
// so all of them share the tie-break.
KDTRAV_INLINE constexpr bool test_into(const TrianglePrecomputed& p, const Triangle& tri, std::uint32_t prim,
                                       float tmin, Hit& best) {
    const TriangleHit h = intersect(p, tri, tmin, best.t);
    if (!h.hit || !closer(h.t, prim, best)) return false;
    best = {h.t, h.u, h.v, prim};
    return true;
}

}  // namespace kdtrav
