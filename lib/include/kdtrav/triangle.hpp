// SPDX-License-Identifier: Apache-2.0
// Triangles and the watertight ray/triangle test of Woop, Benthin and Wald,
// "Watertight Ray/Triangle Intersection", JCGT 2(1), 2013.
//
// Watertight means a ray through a shared edge or vertex of a closed mesh hits at least
// one of the triangles sharing it: the edge functions are evaluated in a ray-aligned
// sheared frame where they depend only on the edge's two vertices, with exact signs.
#pragma once
#include <cstdint>
#include <limits>
#include "kdtrav/detail/inline.hpp"

#include "kdtrav/hit.hpp"
#include "kdtrav/ray.hpp"

namespace kdtrav {

struct Triangle {
    Vec3 v0, v1, v2;
};

// Per-ray shear constants of the watertight test (paper section 3).
struct TrianglePrecomputed {
    Vec3 org;
    int kx = 0, ky = 1, kz = 2;  // permutation: kz is the dominant direction axis
    float sx = 0.0f, sy = 0.0f, sz = 0.0f;

    explicit constexpr TrianglePrecomputed(const Ray& r) : org(r.org) {
        const float ax = abs(r.dir[0]), ay = abs(r.dir[1]), az = abs(r.dir[2]);
        kz = (ax >= ay && ax >= az) ? 0 : (ay >= az ? 1 : 2);
        kx = kz == 2 ? 0 : kz + 1;
        ky = kx == 2 ? 0 : kx + 1;
        // Swapping kx and ky when dir[kz] < 0 keeps the winding, so the sign test below
        // does not depend on the direction's orientation.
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

struct TriangleHit {
    bool hit = false;
    float t = 0.0f, u = 0.0f, v = 0.0f;
};

// The watertight test. A hit is reported when the computed t is finite and satisfies
// tmin <= t <= tmax; rays lying in the triangle's plane and degenerate (zero-area)
// triangles never hit (det == 0). Deterministic: no FMA contraction (-ffp-contract=off).
//
namespace detail {

// The sign of x*y - z*w, decided in float when it can be: +1 or -1 when certain, 0 when
// the float difference is zero (then the caller asks double). Rounding is monotone
// (round to nearest, gradual underflow and overflow to infinity included), so x*y > z*w
// implies fl(x*y) >= fl(z*w): a nonzero difference of the rounded products has the exact
// sign, and the subtraction of two floats is zero only when they are equal. A NaN
// (infinity minus infinity) compares false both ways: 0. This needs the products rounded
// on their own, which -ffp-contract=off guarantees (a fused x*y - fl(z*w) may have the
// wrong sign; self_check() detects a contracting translation unit).
KDTRAV_INLINE constexpr int certain_sign(float x, float y, float z, float w) {
    const float r = x * y - z * w;
    return r > 0.0f ? 1 : (r < 0.0f ? -1 : 0);
}

// Whether two certain signs disagree, which makes the ray miss (below).
constexpr bool opposite_signs(int a, int b) { return a * b < 0; }

}  // namespace detail

// The sheared 2D coordinates are floats, as in the paper, so that two triangles sharing
// an edge compute bit-identical inputs for it. The edge functions' signs are exact: a
// product of two floats is exact in double, so the double difference is zero only if
// the exact one is, and double's range holds the products of coordinates up to 2^102 and
// down to 2^-100 that float would overflow or flush (the contract covers triangles from
// 1e-30 to 1e30 in size). Most tests are misses, and most misses show two edges of
// opposite sign: those are decided first in float (detail::certain_sign, exact by
// monotone rounding), the same decision the double path makes, so the answers are the
// same bits. Double, software on a Cortex-M4F, then runs only for hits and for the misses
// float cannot decide: there recursive-direction went from 9,322 to 6,597 instructions
// per ray on the firmware scene, brute force 5.4x fewer; on x86-64 +1.2% (bunny, random
// rays, callgrind). FloatFilter = false is the double path alone, which tests compare with.
template <bool FloatFilter = true>
KDTRAV_INLINE constexpr TriangleHit intersect(const TrianglePrecomputed& p, const Triangle& tri, float tmin,
                                              float tmax) {
    const Vec3 a = tri.v0 - p.org, b = tri.v1 - p.org, c = tri.v2 - p.org;
    const float fax = a[p.kx] - p.sx * a[p.kz], fay = a[p.ky] - p.sy * a[p.kz];
    const float fbx = b[p.kx] - p.sx * b[p.kz], fby = b[p.ky] - p.sy * b[p.kz];
    const float fcx = c[p.kx] - p.sx * c[p.kz], fcy = c[p.ky] - p.sy * c[p.kz];

    // Scaled barycentrics: 2D edge functions in the sheared frame, u = cx·by - cy·bx,
    // v = ax·cy - ay·cx, w = bx·ay - by·ax. A certain sign of each opposite to another
    // is a miss whatever double would compute.
    if constexpr (FloatFilter) {
        const int su = detail::certain_sign(fcx, fby, fcy, fbx);
        const int sw = detail::certain_sign(fbx, fay, fby, fax);
        if (detail::opposite_signs(su, sw)) return {};
        const int sv = detail::certain_sign(fax, fcy, fay, fcx);
        if (detail::opposite_signs(sv, su) || detail::opposite_signs(sv, sw)) return {};
    }

    const double ax = static_cast<double>(fax), ay = static_cast<double>(fay);
    const double bx = static_cast<double>(fbx), by = static_cast<double>(fby);
    const double cx = static_cast<double>(fcx), cy = static_cast<double>(fcy);
    const double u = cx * by - cy * bx;
    const double v = ax * cy - ay * cx;
    const double w = bx * ay - by * ax;
    if ((u < 0.0 || v < 0.0 || w < 0.0) && (u > 0.0 || v > 0.0 || w > 0.0)) return {};
    const double det = u + v + w;
    if (det == 0.0) return {};

    // The sheared z coordinates: a product of two floats, exact in double.
    const double az = static_cast<double>(p.sz) * static_cast<double>(a[p.kz]);
    const double bz = static_cast<double>(p.sz) * static_cast<double>(b[p.kz]);
    const double cz = static_cast<double>(p.sz) * static_cast<double>(c[p.kz]);
    const double inv_det = 1.0 / det;
    const float t = static_cast<float>((u * az + v * bz + w * cz) * inv_det);
    // Rejects a NaN t, and t = +inf: a hit too far for a float is no point of the ray.
    if (!(t >= tmin && t <= tmax) || t == std::numeric_limits<float>::infinity()) return {};
    return {true, t, static_cast<float>(v * inv_det), static_cast<float>(w * inv_det)};
}

}  // namespace kdtrav
