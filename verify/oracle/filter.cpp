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

// Whether s = fl(a + b) is exact: Knuth's TwoSum error term is 0 (no overflow: step 1).
bool sum_is_exact(double a, double b, double s) {
    const double bb = s - a;
    return (a - (s - bb)) + (b - bb) == 0.0;
}

// Whether p = fl(x·y) is exact: fma(x, y, −p) is 0 (no product here underflows: step 1).
bool product_is_exact(double x, double y, double p) { return std::fma(x, y, -p) == 0.0; }

// a − b in double, and whether every component is exact.
struct Difference {
    D3 v;
    bool exact = true;
};
Difference diff(Vec3 a, Vec3 b) {
    Difference r;
    for (int i = 0; i < 3; ++i) {
        r.v[i] = static_cast<double>(a[i]) - b[i];
        r.exact = r.exact && sum_is_exact(a[i], -static_cast<double>(b[i]), r.v[i]);
    }
    return r;
}

// z · (x × y) evaluated in double when every product and sum of the evaluation is exact,
// else nothing. This decides the exact zeros of grid and dyadic geometry (a line through
// a vertex, in a face plane), where the value is 0 and no error bound can be.
std::optional<double> exact_evaluation(const D3& x, const D3& y, const D3& z) {
    bool exact = true;
    const auto mul = [&](double a, double b) {
        const double p = a * b;
        exact = exact && product_is_exact(a, b, p);
        return p;
    };
    const auto add = [&](double a, double b) {
        const double r = a + b;
        exact = exact && sum_is_exact(a, b, r);
        return r;
    };
    const double c[3] = {add(mul(x[1], y[2]), -mul(x[2], y[1])), add(mul(x[2], y[0]), -mul(x[0], y[2])),
                         add(mul(x[0], y[1]), -mul(x[1], y[0]))};
    const double value = add(add(mul(z[0], c[0]), mul(z[1], c[1])), mul(z[2], c[2]));
    if (!exact) return std::nullopt;
    return value;
}

int sign_of(double x) { return (x > 0.0) - (x < 0.0); }

// z · (x × y) in plain double, and P, the computed sum of the monomials' magnitudes.
struct Triple {
    double value, magnitude;
};
Triple triple(const D3& x, const D3& y, const D3& z) {
    const double c[3] = {x[1] * y[2] - x[2] * y[1], x[2] * y[0] - x[0] * y[2], x[0] * y[1] - x[1] * y[0]};
    return {z[0] * c[0] + z[1] * c[1] + z[2] * c[2],
            std::abs(z[0]) * (std::abs(x[1] * y[2]) + std::abs(x[2] * y[1])) +
                std::abs(z[1]) * (std::abs(x[2] * y[0]) + std::abs(x[0] * y[2])) +
                std::abs(z[2]) * (std::abs(x[0] * y[1]) + std::abs(x[1] * y[0]))};
}

// The sign of z · (x × y) when |computed - exact| <= ulps·eps·P decides it. P == 0 means
// every monomial has a zero factor (no product of float differences underflows double),
// so the value is exactly 0. Inside the bound, an evaluation with exact inputs and
// operations still decides (above).
std::optional<int> triple_sign(const Difference& dx, const Difference& dy, const Difference& dz, double ulps,
                               double scale) {
    const Triple t = triple(dx.v, dy.v, dz.v);
    if (t.magnitude == 0.0) return 0;
    const double bound = scale * ulps * kEps * t.magnitude;
    if (t.value > bound) return 1;
    if (t.value < -bound) return -1;
    if (dx.exact && dy.exact && dz.exact)
        if (const std::optional<double> value = exact_evaluation(dx.v, dy.v, dz.v)) return sign_of(*value);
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

// Interval arithmetic on enclosures: each operation rounds its ends outward by one ulp,
// which covers round to nearest's half ulp, subnormal results included; a caller rejects
// non-finite ends (an overflow).
double below(double x) { return std::nextafter(x, -kInf); }
double above(double x) { return std::nextafter(x, kInf); }
Enclosure operator+(Enclosure a, Enclosure b) { return {below(a.lo + b.lo), above(a.hi + b.hi)}; }
Enclosure operator*(Enclosure a, Enclosure b) {
    const double p[4] = {a.lo * b.lo, a.lo * b.hi, a.hi * b.lo, a.hi * b.hi};
    return {below(std::min({p[0], p[1], p[2], p[3]})), above(std::max({p[0], p[1], p[2], p[3]}))};
}
Enclosure operator/(Enclosure a, Enclosure b) {  // 0 not in b
    const double q[4] = {a.lo / b.lo, a.lo / b.hi, a.hi / b.lo, a.hi / b.hi};
    return {below(std::min({q[0], q[1], q[2], q[3]})), above(std::max({q[0], q[1], q[2], q[3]}))};
}
Enclosure point(double x) { return {x, x}; }
Enclosure difference(float a, float b) {
    const double r = static_cast<double>(a) - b;
    return sum_is_exact(a, -static_cast<double>(b), r) ? point(r) : Enclosure{below(r), above(r)};
}

// d · ((a − o) × (b − o)) enclosed.
Enclosure edge_side_enclosure(Vec3 o, Vec3 d, Vec3 a, Vec3 b) {
    Enclosure x[3], y[3];
    for (int i = 0; i < 3; ++i) {
        x[i] = difference(a[i], o[i]);
        y[i] = difference(b[i], o[i]);
    }
    const auto minus = [](Enclosure p, Enclosure q) { return p + Enclosure{-q.hi, -q.lo}; };
    return point(d[0]) * minus(x[1] * y[2], x[2] * y[1]) + point(d[1]) * minus(x[2] * y[0], x[0] * y[2]) +
           point(d[2]) * minus(x[0] * y[1], x[1] * y[0]);
}

// True when the line crosses the triangle transversally at a parameter certainly within
// [tmin, t_stop]: the edge sides w_i (the scaled barycentrics of vertex i) certainly of
// one sign with a sum certainly not 0, and t = Σ w_i (v_i[k] − o[k]) / (Σ w_i · d[k])
// enclosed inside the segment's interval (section 2.1, step 4). That point of the line
// lies on the segment and in the closed triangle.
bool crosses_within(const Segment& s, const Triangle& tri) {
    const Vec3 v[3] = {tri.v0, tri.v1, tri.v2};
    Enclosure w[3];
    for (int i = 0; i < 3; ++i) w[i] = edge_side_enclosure(s.o, s.d, v[(i + 1) % 3], v[(i + 2) % 3]);
    const Enclosure sum = w[0] + w[1] + w[2];
    const bool positive = w[0].lo >= 0.0 && w[1].lo >= 0.0 && w[2].lo >= 0.0 && sum.lo > 0.0;
    const bool negative = w[0].hi <= 0.0 && w[1].hi <= 0.0 && w[2].hi <= 0.0 && sum.hi < 0.0;
    if (!positive && !negative) return false;
    int k = 0;
    for (int a = 1; a < 3; ++a)
        if (std::abs(s.d[a]) > std::abs(s.d[k])) k = a;
    Enclosure num = point(0.0);
    for (int i = 0; i < 3; ++i) num = num + w[i] * difference(v[i][k], s.o[k]);
    const Enclosure t = num / (sum * point(s.d[k]));
    if (!std::isfinite(t.lo) || !std::isfinite(t.hi)) return false;
    return t.lo >= s.tmin && (s.unbounded() || t.hi <= s.t_stop);
}

// The side of the triangle's plane on which the line's point at tau lies: the sign of
// f(tau) = A + tau·B, A = n · (o − v0), B = n · d, n = (v1 − v0) × (v2 − v0) (section 2.1,
// step 4). A is an orientation (9·eps·P_A), B an edge-side-like product with d exact
// (8·eps·P_B); the product with tau and the sum add a rounding each, so the computed f is
// within 10·eps·(1 + O(eps))·(P_A + |tau|·P_B) of the exact one; 12·eps also covers the
// rounding of the bound itself. Inside the bound, an evaluation checked exact decides.
std::optional<int> plane_side(const Segment& s, const Triangle& tri, float tau, double scale) {
    const Difference e1 = diff(tri.v1, tri.v0), e2 = diff(tri.v2, tri.v0), g = diff(s.o, tri.v0);
    const D3 d = {s.d[0], s.d[1], s.d[2]};
    const Triple a = triple(e1.v, e2.v, g.v), b = triple(e1.v, e2.v, d);
    const double t = tau;
    const double value = a.value + t * b.value;
    const double bound = scale * 12.0 * kEps * (a.magnitude + std::abs(t) * b.magnitude);
    if (value > bound) return 1;
    if (value < -bound) return -1;
    if (!(e1.exact && e2.exact && g.exact)) return std::nullopt;
    const std::optional<double> ea = exact_evaluation(e1.v, e2.v, g.v);
    if (!ea) return std::nullopt;
    if (t == 0.0) return sign_of(*ea);  // f(0) = A
    const std::optional<double> eb = exact_evaluation(e1.v, e2.v, d);
    if (!eb) return std::nullopt;
    const double product = t * *eb, sum = *ea + product;
    if (!product_is_exact(t, *eb, product) || !sum_is_exact(*ea, product, sum)) return std::nullopt;
    return sign_of(sum);
}

// The sign of (d × (v − o))[k], v − o rounded once, d exact: two products and their
// difference round once each, |computed − exact| <= 3·eps·(1 + O(eps))·P < 4·eps·P (P the
// computed sum of the two monomials' magnitudes). Inside the bound, an evaluation checked
// exact decides (a vertex on the line on a grid scene).
std::optional<int> beside_sign(Vec3 o, Vec3 d, Vec3 v, int k, double scale) {
    const int i = k == 2 ? 0 : k + 1, j = i == 2 ? 0 : i + 1;
    const Difference g = diff(v, o);
    const double p = d[i] * g.v[j], q = d[j] * g.v[i];
    const double value = p - q, magnitude = std::abs(p) + std::abs(q);
    if (magnitude == 0.0) return 0;
    const double bound = scale * 4.0 * kEps * magnitude;
    if (value > bound) return 1;
    if (value < -bound) return -1;
    if (g.exact && product_is_exact(d[i], g.v[j], p) && product_is_exact(d[j], g.v[i], q) && sum_is_exact(p, -q, value))
        return sign_of(value);
    return std::nullopt;
}

// All three edge sides 0: the line and the triangle's vertices lie in one plane (the
// triangle's, or for a degenerate triangle one holding its line or point). Then the
// vectors c_v = d × (v − o) are all normal to that plane (or 0), so parallel, and their
// sign along it tells on which side of the line, within the plane, vertex v lies. When
// some component k of the three is certainly of one strict sign, the vertices lie
// strictly on one side: the line misses their convex hull, the closed triangle.
bool beside_line(const Segment& s, const Triangle& tri, double scale) {
    for (int k = 0; k < 3; ++k) {
        int common = 0;
        bool one_side = true;
        for (const Vec3& v : {tri.v0, tri.v1, tri.v2}) {
            const std::optional<int> side = beside_sign(s.o, s.d, v, k, scale);
            one_side = side && *side != 0 && (common == 0 || *side == common);
            if (!one_side) break;
            common = *side;
        }
        if (one_side) return true;
    }
    return false;
}

// Whether vertex v lies on the segment: false when it is certainly off the line (some
// component of d × (v − o) certainly not 0) or on the line at a parameter t_v certainly
// outside [tmin, t_stop], true when it is on the line within it, else nothing. On the
// line, t_v − tau has the sign of ((v − o)[k] − tau·d[k])·d[k] for any axis k with d[k] != 0:
// tau·d[k] is exact in double (two floats), the difference v − o and the subtraction round
// once each, so |computed − exact| <= 2·eps·(1 + eps)·(|v − o|_k + |tau·d[k]|) < 3·eps·(...).
std::optional<bool> vertex_on_segment(const Segment& s, Vec3 v, double scale) {
    bool on_line = true;
    for (int k = 0; k < 3; ++k) {
        const std::optional<int> side = beside_sign(s.o, s.d, v, k, scale);
        if (side && *side != 0) return false;
        on_line = on_line && side;
    }
    if (!on_line) return std::nullopt;
    int k = 0;
    for (int a = 1; a < 3; ++a)
        if (std::abs(s.d[a]) > std::abs(s.d[k])) k = a;
    const double dk = s.d[k], g = static_cast<double>(v[k]) - s.o[k];
    const bool g_exact = sum_is_exact(v[k], -static_cast<double>(s.o[k]), g);
    // The sign of t_v − tau, or nothing.
    const auto after = [&](float tau) -> std::optional<int> {
        const double td = static_cast<double>(tau) * dk, value = g - td;
        const double bound = scale * 3.0 * kEps * (std::abs(g) + std::abs(td));
        if (value > bound || value < -bound || (g_exact && sum_is_exact(g, -td, value)))
            return sign_of(value) * (dk > 0.0 ? 1 : -1);
        return std::nullopt;
    };
    const std::optional<int> from_tmin = after(s.tmin);
    if (!from_tmin) return std::nullopt;
    if (*from_tmin < 0) return false;
    if (s.unbounded()) return true;
    const std::optional<int> to_stop = after(s.t_stop);
    if (!to_stop) return std::nullopt;
    return *to_stop <= 0;
}

// All three edge sides 0 (beside_line): a vertex on the segment touches; a triangle that
// is a single point touches exactly when that point is on the segment.
std::optional<bool> coplanar_contact(const Segment& s, const Triangle& tri, double scale) {
    if (beside_line(s, tri, scale)) return false;
    bool decided = true;
    for (const Vec3& v : {tri.v0, tri.v1, tri.v2}) {
        const std::optional<bool> on = vertex_on_segment(s, v, scale);
        if (on && *on) return true;
        decided = decided && on;
    }
    const bool point = tri.v0 == tri.v1 && tri.v1 == tri.v2;
    if (point && decided) return false;
    return std::nullopt;
}

// A transversal crossing (the edge sides certain, of one sign `side`, not all 0): the line
// meets the closed triangle in one point, its crossing t* of the plane, and the segment
// touches the triangle iff tmin <= t* <= t_stop. f(t) = B·(t − t*) with sign(B) = side
// (B = n · d is the sum of the edge sides), so t* >= tau iff side·f(tau) <= 0 and
// t* <= tau iff side·f(tau) >= 0: exact signs of f decide, at each end of the segment.
std::optional<bool> crossing_within(const Segment& s, const Triangle& tri, int side, double scale) {
    const std::optional<int> at_tmin = plane_side(s, tri, s.tmin, scale);
    if (!at_tmin) return std::nullopt;
    if (side * *at_tmin > 0) return false;
    if (s.unbounded()) return true;
    const std::optional<int> at_stop = plane_side(s, tri, s.t_stop, scale);
    if (!at_stop) return std::nullopt;
    return side * *at_stop >= 0;
}

}  // namespace

// d exact; a − o and b − o rounded once each: 5 roundings of the evaluation and 2 of the
// inputs per monomial, 7·eps·(1 + O(eps)) < 8·eps (section 2.1, step 2).
std::optional<int> edge_side(Vec3 o, Vec3 d, Vec3 a, Vec3 b, double bound_scale) {
    const Difference dd = {{d[0], d[1], d[2]}, true};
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

namespace {

// The three edge sides of a triangle seen from the line o + t·d, as far as the filter knows them.
struct EdgeSides {
    bool positive = false, negative = false, undecided = false;
};

EdgeSides edge_sides(Vec3 o, Vec3 d, const Triangle& tri, double bound_scale) {
    EdgeSides w;
    for (const std::optional<int> x :
         {edge_side(o, d, tri.v1, tri.v2, bound_scale), edge_side(o, d, tri.v2, tri.v0, bound_scale),
          edge_side(o, d, tri.v0, tri.v1, bound_scale)}) {
        w.positive |= x && *x > 0;
        w.negative |= x && *x < 0;
        w.undecided |= !x;
    }
    return w;
}

}  // namespace

// Two edge sides of certain opposite signs: the line misses the closed triangle, even a
// degenerate one; certain edge sides of one sign decide a transversal crossing at the
// segment's ends, three zeros the coplanar cases above; a transversal crossing enclosed
// inside [tmin, t_stop] touches it (section 2.1, step 4).
std::optional<bool> touches(const Segment& s, const Triangle& tri, double bound_scale) {
    if (boxes_apart(s, tri, bound_scale)) return false;
    const EdgeSides w = edge_sides(s.o, s.d, tri, bound_scale);
    if (w.positive && w.negative) return false;
    if (!w.undecided && w.positive != w.negative)
        if (const std::optional<bool> crossing = crossing_within(s, tri, w.positive ? 1 : -1, bound_scale))
            return crossing;
    if (!w.undecided && !w.positive)
        if (const std::optional<bool> contact = coplanar_contact(s, tri, bound_scale)) return contact;
    if (crosses_within(s, tri)) return true;
    return std::nullopt;
}

// oracle::line_crossing's sign rule on certain signs: mixed signs miss, so do three
// zeros (a line in the plane of the triangle, or a degenerate triangle).
std::optional<bool> line_crosses(Vec3 o, Vec3 d, const Triangle& tri, double bound_scale) {
    const EdgeSides w = edge_sides(o, d, tri, bound_scale);
    if (w.positive && w.negative) return false;
    if (w.undecided) return std::nullopt;
    return w.positive != w.negative;
}

}  // namespace kdtrav::oracle::filter
