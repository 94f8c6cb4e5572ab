// SPDX-License-Identifier: Apache-2.0
// The oracle's filters (filter.hpp). The error bounds are proven in docs/verification.md,
// section 2.1; eps = 2^-53 is the unit roundoff of double.
#include "filter.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "oracle.hpp"

namespace kdtrav::oracle::filter {
namespace {

constexpr double kEps = 0x1p-53;
constexpr double kInf = std::numeric_limits<double>::infinity();

struct Enclosure {
    double lo, hi;
};

// [x - r, x + r] with r = ulps·eps·|x|: contains the exact value of a finite quantity
// computed with a relative error of at most (ulps - 2)·eps; the two spare eps cover the
// rounding of x ± r itself (section 2.1, step 3).
Enclosure around(double x, double ulps, double scale) {
    const double r = scale * ulps * kEps * std::abs(x);
    return {x - r, x + r};
}

using D3 = std::array<double, 3>;
D3 diff(Vec3 a, Vec3 b) {
    return {static_cast<double>(a[0]) - b[0], static_cast<double>(a[1]) - b[1], static_cast<double>(a[2]) - b[2]};
}

// The sign of z · (x × y) when |computed - exact| <= ulps·eps·P (P the computed sum of
// the monomials' magnitudes) decides it. P == 0 means every monomial has a zero factor
// (no product of float differences underflows double), so the value is exactly 0.
std::optional<int> triple_sign(const D3& x, const D3& y, const D3& z, double ulps, double scale) {
    const double c[3] = {x[1] * y[2] - x[2] * y[1], x[2] * y[0] - x[0] * y[2], x[0] * y[1] - x[1] * y[0]};
    const double value = z[0] * c[0] + z[1] * c[1] + z[2] * c[2];
    const double magnitude = std::abs(z[0]) * (std::abs(x[1] * y[2]) + std::abs(x[2] * y[1])) +
                             std::abs(z[1]) * (std::abs(x[2] * y[0]) + std::abs(x[0] * y[2])) +
                             std::abs(z[2]) * (std::abs(x[0] * y[1]) + std::abs(x[1] * y[0]));
    if (magnitude == 0.0) return 0;
    const double bound = scale * ulps * kEps * magnitude;
    if (value > bound) return 1;
    if (value < -bound) return -1;
    return std::nullopt;
}

// The point o + t·d on one axis: t·d is exact in double (two floats), the sum rounds once.
Enclosure point_on_axis(const Segment& s, float t, int a, double scale) {
    return around(static_cast<double>(s.o[a]) + static_cast<double>(t) * s.d[a], 4.0, scale);
}

bool boxes_apart(const Segment& s, const Triangle& tri, double scale) {
    for (int a = 0; a < 3; ++a) {
        const Enclosure p = point_on_axis(s, s.tmin, a, scale);
        Enclosure lo = p, hi = p;  // the segment's extent on this axis
        if (s.unbounded()) {
            if (s.d[a] > 0.0f) hi = {kInf, kInf};
            if (s.d[a] < 0.0f) lo = {-kInf, -kInf};
        } else {
            const Enclosure q = point_on_axis(s, s.t_stop, a, scale);
            lo = q.lo < p.lo ? q : p;
            hi = q.hi > p.hi ? q : p;
        }
        const float tlo = std::min({tri.v0[a], tri.v1[a], tri.v2[a]});
        const float thi = std::max({tri.v0[a], tri.v1[a], tri.v2[a]});
        if (hi.hi < tlo || lo.lo > thi) return true;
    }
    return false;
}

}  // namespace

// d exact; a − o and b − o rounded once each: 5 roundings of the evaluation and 2 of the
// inputs per monomial, 7·eps·(1 + O(eps)) < 8·eps (section 2.1, step 2).
std::optional<int> edge_side(Vec3 o, Vec3 d, Vec3 a, Vec3 b, double bound_scale) {
    const D3 dd = {d[0], d[1], d[2]};
    return triple_sign(diff(a, o), diff(b, o), dd, 8.0, bound_scale);
}

// Three rounded inputs per monomial: 8·eps·(1 + O(eps)) < 9·eps.
std::optional<int> orientation(Vec3 a, Vec3 b, Vec3 c, Vec3 p, double bound_scale) {
    return triple_sign(diff(b, a), diff(c, a), diff(p, a), 9.0, bound_scale);
}

// Slabs as in oracle::box_parameters, each end (plane − o) / d rounded twice: relative
// error <= 2·eps·(1 + eps), enclosed with 4 + 2 spare ulps.
std::optional<bool> touches(const Segment& s, const Box& box, double bound_scale) {
    if (box.empty()) return false;
    Enclosure enter{s.tmin, s.tmin};
    Enclosure leave = s.unbounded() ? Enclosure{kInf, kInf} : Enclosure{s.t_stop, s.t_stop};
    for (int a = 0; a < 3; ++a) {
        if (s.d[a] == 0.0f) {
            if (s.o[a] < box.lo[a] || s.o[a] > box.hi[a]) return false;
            continue;
        }
        Enclosure e = around((static_cast<double>(box.lo[a]) - s.o[a]) / s.d[a], 6.0, bound_scale);
        Enclosure l = around((static_cast<double>(box.hi[a]) - s.o[a]) / s.d[a], 6.0, bound_scale);
        if (s.d[a] < 0.0f) std::swap(e, l);
        enter = {std::max(enter.lo, e.lo), std::max(enter.hi, e.hi)};
        leave = {std::min(leave.lo, l.lo), std::min(leave.hi, l.hi)};
    }
    if (enter.hi <= leave.lo) return true;
    if (enter.lo > leave.hi) return false;
    return std::nullopt;
}

// Two edge sides of certain opposite signs: the line misses the closed triangle, even a
// degenerate one (section 2.1, step 4).
std::optional<bool> touches(const Segment& s, const Triangle& tri, double bound_scale) {
    if (boxes_apart(s, tri, bound_scale)) return false;
    const std::optional<int> w[3] = {edge_side(s.o, s.d, tri.v1, tri.v2, bound_scale),
                                     edge_side(s.o, s.d, tri.v2, tri.v0, bound_scale),
                                     edge_side(s.o, s.d, tri.v0, tri.v1, bound_scale)};
    bool positive = false, negative = false;
    for (const auto& x : w) {
        positive |= x && *x > 0;
        negative |= x && *x < 0;
    }
    if (positive && negative) return false;
    return std::nullopt;
}

}  // namespace kdtrav::oracle::filter
