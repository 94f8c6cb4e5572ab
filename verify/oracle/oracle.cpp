// SPDX-License-Identifier: Apache-2.0
// The exact oracle (oracle.hpp). This is the only translation unit that includes CGAL:
// each CGAL TU costs 10-20 s to compile on the project's machines (TOOLCHAIN.md 2).
#include "oracle.hpp"

#include "filter.hpp"

#include <cmath>
#include <cstdio>
#include <variant>

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/intersections.h>

namespace kdtrav::oracle {
namespace {

using K = CGAL::Exact_predicates_exact_constructions_kernel;
using FT = K::FT;
using P3 = K::Point_3;
using V3 = K::Vector_3;
using S3 = K::Segment_3;
using R3 = K::Ray_3;
using T3 = K::Triangle_3;
using C3 = K::Iso_cuboid_3;

// Floats convert to double exactly, and EPECK points built from doubles are exact.
P3 point(Vec3 v) { return P3(v[0], v[1], v[2]); }
V3 vector(Vec3 v) { return V3(v[0], v[1], v[2]); }

Rational to_rational(const FT& x) {
    Rational r;
    mpq_set(r.backend().data(), x.exact().get_mpq_t());
    return r;
}

// The part of the ray's line the query covers: a point (tmin == t_stop), a segment, or
// a ray (t_stop == +inf).
using Piece = std::variant<P3, S3, R3>;

Piece piece_of(const Segment& s) {
    const P3 o = point(s.o);
    const V3 d = vector(s.d);
    const P3 start = o + FT(static_cast<double>(s.tmin)) * d;
    if (s.unbounded()) return R3(start, d);
    if (s.tmin == s.t_stop) return start;
    return S3(start, o + FT(static_cast<double>(s.t_stop)) * d);
}

// A triangle as the point set it is: a proper triangle, or, when its vertices are
// collinear, the segment between its two extreme vertices, or a single point.
struct Shape {
    enum Kind { triangle, segment, point } kind = triangle;
    T3 tri;
    S3 seg;
    P3 pt;
};

Shape shape_of(const Triangle& t) {
    const P3 a = point(t.v0), b = point(t.v1), c = point(t.v2);
    Shape s;
    if (!CGAL::collinear(a, b, c)) {
        s.tri = T3(a, b, c);
        return s;
    }
    // Collinear points: the lexicographic extremes are the ends of their hull.
    P3 lo = a, hi = a;
    for (const P3& p : {b, c}) {
        if (CGAL::compare_xyz(p, lo) == CGAL::SMALLER) lo = p;
        if (CGAL::compare_xyz(p, hi) == CGAL::LARGER) hi = p;
    }
    if (lo == hi) {
        s.kind = Shape::point;
        s.pt = lo;
    } else {
        s.kind = Shape::segment;
        s.seg = S3(lo, hi);
    }
    return s;
}

// has_on for the point piece; do_intersect for the others (all non-degenerate here).
bool piece_touches(const P3& p, const Shape& s) {
    switch (s.kind) {
        case Shape::triangle: return s.tri.has_on(p);
        case Shape::segment: return s.seg.has_on(p);
        case Shape::point: return p == s.pt;
    }
    return false;
}
template <class Linear>
bool piece_touches(const Linear& l, const Shape& s) {
    switch (s.kind) {
        case Shape::triangle: return CGAL::do_intersect(l, s.tri);
        case Shape::segment: return CGAL::do_intersect(l, s.seg);
        case Shape::point: return l.has_on(s.pt);
    }
    return false;
}

// The exact parameter of a point on the ray's line: t = ((p - o) . d) / (d . d).
Rational parameter(const P3& p, const Segment& s) {
    const V3 d = vector(s.d);
    return to_rational(((p - point(s.o)) * d) / (d * d));
}

// The smallest parameter of an intersection result (a point or a segment).
template <class Result>
std::optional<Rational> smallest_parameter(const Result& result, const Segment& s) {
    if (!result) return std::nullopt;
    if (const P3* p = boost::get<P3>(&*result)) return parameter(*p, s);
    if (const S3* seg = boost::get<S3>(&*result)) {
        const Rational a = parameter(seg->source(), s), b = parameter(seg->target(), s);
        return a < b ? a : b;
    }
    return std::nullopt;
}

std::optional<Rational> piece_contact(const P3& p, const Shape& shape, const Segment& s) {
    if (!piece_touches(p, shape)) return std::nullopt;
    return exact(s.tmin);
}
template <class Linear>
std::optional<Rational> piece_contact(const Linear& l, const Shape& shape, const Segment& s) {
    switch (shape.kind) {
        case Shape::triangle: return smallest_parameter(CGAL::intersection(l, shape.tri), s);
        case Shape::segment: return smallest_parameter(CGAL::intersection(l, shape.seg), s);
        case Shape::point:
            if (!l.has_on(shape.pt)) return std::nullopt;
            return parameter(shape.pt, s);
    }
    return std::nullopt;
}

C3 cuboid(const Box& b) { return C3(point(b.lo), point(b.hi)); }

}  // namespace

RVec rvec(Vec3 v) { return {exact(v[0]), exact(v[1]), exact(v[2])}; }
RVec sub(const RVec& a, const RVec& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
RVec cross(const RVec& a, const RVec& b) {
    return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
Rational dot(const RVec& a, const RVec& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

Rational exact(float x) { return Rational(static_cast<double>(x)); }

Interval intersect(const Interval& a, const Interval& b) {
    if (a.empty || b.empty) return {};
    Interval r{false, a.lo > b.lo ? a.lo : b.lo, a.hi < b.hi ? a.hi : b.hi};
    r.empty = r.lo > r.hi;
    return r;
}

bool Segment::unbounded() const { return t_stop == std::numeric_limits<float>::infinity(); }

bool well_formed(const Segment& s) {
    for (int a = 0; a < 3; ++a)
        if (!std::isfinite(s.o[a]) || !std::isfinite(s.d[a])) return false;
    if (s.d[0] == 0.0f && s.d[1] == 0.0f && s.d[2] == 0.0f) return false;
    if (!std::isfinite(s.tmin) || !(s.tmin >= 0.0f) || !(s.tmin <= s.t_stop)) return false;
    return std::isfinite(s.t_stop) || s.unbounded();
}

RVec point_at(Vec3 o, Vec3 d, float t) {
    const Rational q = exact(t);
    return {exact(o[0]) + q * exact(d[0]), exact(o[1]) + q * exact(d[1]), exact(o[2]) + q * exact(d[2])};
}

// Slabs: on an axis with d == 0 the whole line is inside the slab or none of it; else
// the slab is entered and left at (lo - o) / d and (hi - o) / d, in the order of d's
// sign. A bounded interval results because d != 0 on some axis.
Interval box_parameters(const Segment& s, const Box& box) {
    if (box.empty()) return {};
    Interval r{false, exact(s.tmin), Rational(0)};
    bool bounded = !s.unbounded();
    if (bounded) r.hi = exact(s.t_stop);
    for (int a = 0; a < 3; ++a) {
        if (s.d[a] == 0.0f) {
            if (s.o[a] < box.lo[a] || s.o[a] > box.hi[a]) return {};
            continue;
        }
        const Rational o = exact(s.o[a]), d = exact(s.d[a]);
        Rational enter = (exact(box.lo[a]) - o) / d, leave = (exact(box.hi[a]) - o) / d;
        if (s.d[a] < 0.0f) std::swap(enter, leave);
        if (enter > r.lo) r.lo = enter;
        if (!bounded || leave < r.hi) r.hi = leave;
        bounded = true;
    }
    r.empty = r.lo > r.hi;
    return r;
}

bool touches(const Segment& s, const Box& box, Arithmetic arithmetic) {
    if (arithmetic == Arithmetic::filtered)
        if (const std::optional<bool> quick = filter::touches(s, box)) return *quick;
    return !box_parameters(s, box).empty;
}

bool touches(const Segment& s, const Triangle& tri, Arithmetic arithmetic) {
    if (arithmetic == Arithmetic::filtered)
        if (const std::optional<bool> quick = filter::touches(s, tri)) return *quick;
    const Shape shape = shape_of(tri);
    return std::visit([&](const auto& piece) { return piece_touches(piece, shape); }, piece_of(s));
}

std::vector<std::uint32_t> touching(const Segment& s, std::span<const Triangle> triangles,
                                    std::span<const std::uint32_t> candidates, Arithmetic arithmetic) {
    std::vector<std::uint32_t> out;
    std::optional<Piece> piece;  // built for the first triangle the filter leaves
    for (const std::uint32_t i : candidates) {
        if (arithmetic == Arithmetic::filtered)
            if (const std::optional<bool> quick = filter::touches(s, triangles[i])) {
                if (*quick) out.push_back(i);
                continue;
            }
        if (!piece) piece = piece_of(s);
        const Shape shape = shape_of(triangles[i]);
        if (std::visit([&](const auto& p) { return piece_touches(p, shape); }, *piece)) out.push_back(i);
    }
    return out;
}

std::optional<Rational> first_contact(const Segment& s, const Triangle& tri) {
    const Shape shape = shape_of(tri);
    return std::visit([&](const auto& piece) { return piece_contact(piece, shape, s); }, piece_of(s));
}

bool touches(const Triangle& tri, const Box& box) {
    if (box.empty()) return false;
    const Shape shape = shape_of(tri);
    const C3 c = cuboid(box);
    switch (shape.kind) {
        case Shape::triangle: return CGAL::do_intersect(shape.tri, c);
        case Shape::segment: return CGAL::do_intersect(shape.seg, c);
        case Shape::point: return !c.has_on_unbounded_side(shape.pt);
    }
    return false;
}

// Two closed convex polytopes are disjoint iff their projections on some axis are
// disjoint, with the axes taken among the face normals of each and the cross products
// of an edge of each (Gottschalk, Lin, Manocha 1996; Akenine-Moeller 2001 for
// triangle/box). For a flat box or a degenerate triangle the same 13 axes suffice: the
// missing face normals are among the box axes and edge cross products, and a zero axis
// separates nothing, so it is skipped.
bool touches_sat(const Triangle& tri, const Box& box) {
    if (box.empty()) return false;
    const RVec v[3] = {rvec(tri.v0), rvec(tri.v1), rvec(tri.v2)};
    const RVec lo = rvec(box.lo), hi = rvec(box.hi);
    const RVec edges[3] = {sub(v[1], v[0]), sub(v[2], v[1]), sub(v[0], v[2])};
    const RVec units[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    std::vector<RVec> axes(units, units + 3);
    axes.push_back(cross(edges[0], edges[1]));
    for (const RVec& e : edges)
        for (const RVec& u : units) axes.push_back(cross(e, u));
    for (const RVec& axis : axes) {
        if (axis[0] == 0 && axis[1] == 0 && axis[2] == 0) continue;
        Rational tri_lo = dot(axis, v[0]), tri_hi = tri_lo;
        for (int i = 1; i < 3; ++i) {
            const Rational p = dot(axis, v[i]);
            if (p < tri_lo) tri_lo = p;
            if (p > tri_hi) tri_hi = p;
        }
        Rational box_lo = 0, box_hi = 0;
        for (int k = 0; k < 3; ++k) {
            const Rational a = axis[k] * lo[k], b = axis[k] * hi[k];
            box_lo += a < b ? a : b;
            box_hi += a < b ? b : a;
        }
        if (tri_hi < box_lo || box_hi < tri_lo) return false;
    }
    return true;
}

int orientation(Vec3 a, Vec3 b, Vec3 c, Vec3 p, Arithmetic arithmetic) {
    if (arithmetic == Arithmetic::filtered)
        if (const std::optional<int> quick = filter::orientation(a, b, c, p)) return *quick;
    const RVec ra = rvec(a);
    const Rational s = dot(cross(sub(rvec(b), ra), sub(rvec(c), ra)), sub(rvec(p), ra));
    return s > 0 ? 1 : (s < 0 ? -1 : 0);
}

namespace {
Rational triple(const RVec& o, const RVec& d, Vec3 a, Vec3 b) {
    return dot(d, cross(sub(rvec(a), o), sub(rvec(b), o)));
}
int sign(const Rational& q) { return q > 0 ? 1 : (q < 0 ? -1 : 0); }
}  // namespace

int edge_side(Vec3 o, Vec3 d, Vec3 a, Vec3 b, Arithmetic arithmetic) {
    if (arithmetic == Arithmetic::filtered)
        if (const std::optional<int> quick = filter::edge_side(o, d, a, b)) return *quick;
    return sign(triple(rvec(o), rvec(d), a, b));
}

// The crossing point is P = (w0·v0 + w1·v1 + w2·v2) / (w0 + w1 + w2) (the w are its
// scaled barycentrics), and t = (P − o)_k / d_k on any axis with d_k != 0.
std::optional<Rational> line_crossing(Vec3 o, Vec3 d, const Triangle& tri) {
    const RVec ro = rvec(o), rd = rvec(d);
    const Rational w[3] = {triple(ro, rd, tri.v1, tri.v2), triple(ro, rd, tri.v2, tri.v0),
                           triple(ro, rd, tri.v0, tri.v1)};
    bool positive = false, negative = false;
    for (const Rational& x : w) {
        positive |= x > 0;
        negative |= x < 0;
    }
    if (positive == negative) return std::nullopt;  // mixed signs, or all zero
    int k = 0;
    while (rd[k] == 0) ++k;
    const Vec3 v[3] = {tri.v0, tri.v1, tri.v2};
    Rational num = 0;
    for (int i = 0; i < 3; ++i) num += w[i] * (exact(v[i][k]) - ro[k]);
    return num / ((w[0] + w[1] + w[2]) * rd[k]);
}

bool line_crosses(Vec3 o, Vec3 d, const Triangle& tri, Arithmetic arithmetic) {
    if (arithmetic == Arithmetic::filtered)
        if (const std::optional<bool> quick = filter::line_crosses(o, d, tri)) return *quick;
    return line_crossing(o, d, tri).has_value();
}

bool line_crosses_cgal(Vec3 o, Vec3 d, const Triangle& tri) {
    const P3 a = point(tri.v0), b = point(tri.v1), c = point(tri.v2);
    if (CGAL::collinear(a, b, c)) return false;
    const P3 p = point(o), q = p + vector(d);
    if (CGAL::orientation(a, b, c, p) == CGAL::COPLANAR && CGAL::orientation(a, b, c, q) == CGAL::COPLANAR)
        return false;
    return CGAL::do_intersect(K::Line_3(p, q), T3(a, b, c));
}

bool degenerate(const Triangle& tri) { return CGAL::collinear(point(tri.v0), point(tri.v1), point(tri.v2)); }

std::string to_string(const Rational& q) {
    char approx[64];
    std::snprintf(approx, sizeof approx, "%.17g", q.convert_to<double>());
    const std::string text = q.str();
    if (text.size() > 80) return std::string("~") + approx + " (" + std::to_string(text.size()) + " digits)";
    return text + " (~" + approx + ")";
}

std::string to_string(float x) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%.9g (%a)", static_cast<double>(x), static_cast<double>(x));
    return buffer;
}

}  // namespace kdtrav::oracle
