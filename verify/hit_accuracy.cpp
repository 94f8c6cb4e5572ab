// SPDX-License-Identifier: Apache-2.0
#include "hit_accuracy.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>

#include "oracle/oracle.hpp"

namespace kdtrav::verify {
namespace {

using oracle::cross;
using oracle::dot;
using oracle::exact;
using oracle::Rational;
using oracle::sub;
using Point = oracle::RVec;

constexpr double kU = 0x1p-24;  // binary32 unit roundoff

// A double no smaller than the nonnegative rational q (conversion rounds to nearest).
double upper(const Rational& q) { return q.convert_to<double>() * (1.0 + 0x1p-50); }

double length(const Point& p) { return std::sqrt(upper(dot(p, p))) * (1.0 + 0x1p-50); }

double max_abs_offset(const std::array<Point, 3>& v, const Point& o) {
    double m = 0.0;
    for (const Point& p : v)
        for (int a = 0; a < 3; ++a) m = std::max(m, upper(abs(p[a] - o[a])));
    return m;
}

}  // namespace

// The bounds, with M the largest |v_i[a] - o[a]| over the vertices and axes, L = t·|d|
// and E the longest edge (verification.md, "Hit accuracy"): the test's shear perturbs
// each vertex by at most 8.6·u·M (Euclidean) and the direction by 2u·|d|, so the point
// o + t·d lies within 10uM + 4uL of the plane, and the barycentric point within
// 10uM + 3uE + 4uL of o + t·d. A tiny absolute term covers products near underflow.
HitAccuracy check_hit_accuracy(const Ray& ray, const Triangle& tri, const Hit& hit) {
    const std::array<Point, 3> v{oracle::rvec(tri.v0), oracle::rvec(tri.v1), oracle::rvec(tri.v2)};
    const Point o = oracle::rvec(ray.org), d = oracle::rvec(ray.dir);
    const Rational t = exact(hit.t), bu = exact(hit.u), bv = exact(hit.v);
    const Point p = oracle::point_at(ray.org, ray.dir, hit.t);

    const double m = max_abs_offset(v, o);
    const double l = upper(abs(t)) * length(d);
    const double e = std::max({length(sub(v[1], v[0])), length(sub(v[2], v[1])), length(sub(v[0], v[2]))});
    const double tiny = 0x1p-120;
    const double plane_bound = 10 * kU * m + 4 * kU * l + tiny;
    const double bary_bound = 10 * kU * m + 3 * kU * e + 4 * kU * l + tiny;

    HitAccuracy r;
    std::ostringstream why;
    const Point n = cross(sub(v[1], v[0]), sub(v[2], v[0]));
    const Rational n2 = dot(n, n);
    const Rational off = dot(n, sub(p, v[0]));
    if (n2 != 0) {
        const double distance = std::sqrt(upper(off * off / n2));
        r.worst = distance / plane_bound;
        if (off * off > Rational(plane_bound) * Rational(plane_bound) * n2) {
            r.ok = false;
            why << "o + t*d lies " << distance << " from the triangle's plane (bound " << plane_bound << "); ";
        }
    }
    const Rational w0 = Rational(1) - bu - bv;
    Point q;
    for (int a = 0; a < 3; ++a) q[a] = w0 * v[0][a] + bu * v[1][a] + bv * v[2][a];
    const Point gap = sub(q, p);
    r.worst = std::max(r.worst, length(gap) / bary_bound);
    if (dot(gap, gap) > Rational(bary_bound) * Rational(bary_bound)) {
        r.ok = false;
        why << "the barycentric point (u, v) = (" << hit.u << ", " << hit.v << ") lies " << length(gap)
            << " from o + t*d (bound " << bary_bound << ")";
    }
    r.detail = why.str();
    return r;
}

}  // namespace kdtrav::verify
