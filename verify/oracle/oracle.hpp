// SPDX-License-Identifier: Apache-2.0
// The exact oracle: geometry on the float inputs of a query, evaluated without rounding.
//
// Every float is a dyadic rational, so a ray parameter, a point o + t·d, a box face or a
// triangle vertex has an exact rational value, and every question the robustness
// contract asks (docs/contract.md) has an exact answer:
//   - which parameters t put o + t·d inside a closed (possibly flat) box: Boost
//     rationals (GMP's mpq), because only differences, quotients and comparisons of
//     parameters are involved and no point has to be built;
//   - whether a closed segment {o + t·d : tmin <= t <= t_stop} touches a triangle or a
//     triangle touches a closed box, and where a contact starts: CGAL's
//     Exact_predicates_exact_constructions_kernel, because the segment's end points are
//     constructed points and the contact may be a point or a segment (coplanar case).
// Degenerate triangles (collinear or coincident vertices) are their point sets: a segment
// or a point. CGAL's segment/triangle code requires non-degenerate inputs, so those cases
// are routed to segment/segment and point tests here (oracle.cpp).
//
// The predicates below are filtered (filter.hpp, docs/verification.md 2.1): a double
// evaluation with a proven error bound decides first, and the exact arithmetic runs only
// when it cannot. Arithmetic::exact skips the filter, for the cross-check.
//
// The interface holds no CGAL type, so that only oracle.cpp pays CGAL's compile time.
#pragma once
#include <array>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <boost/multiprecision/gmp.hpp>

#include "kdtrav/box.hpp"
#include "kdtrav/triangle.hpp"

namespace kdtrav::oracle {

using Rational = boost::multiprecision::mpq_rational;

enum class Arithmetic { filtered, exact };

// The exact value of a finite float (inf and NaN have none: callers reject them first).
Rational exact(float x);

// A closed, bounded interval of ray parameters; empty when lo > hi would be meaningless.
struct Interval {
    bool empty = true;
    Rational lo, hi;
};

Interval intersect(const Interval& a, const Interval& b);

// The query segment {o + t·d : tmin <= t <= t_stop} for finite o, d != 0 and
// 0 <= tmin <= t_stop; t_stop may be +inf (then the segment is a ray from o + tmin·d).
struct Segment {
    Vec3 o, d;
    float tmin = 0.0f;
    float t_stop = 0.0f;

    bool unbounded() const;
};

// True when the segment's inputs are ones the oracle can evaluate (finite origin and
// direction, d != 0, finite tmin, 0 <= tmin <= t_stop, t_stop finite or +inf).
bool well_formed(const Segment& s);

// Exact vectors: a float vector's value, and the operations the predicates below use.
using RVec = std::array<Rational, 3>;
RVec rvec(Vec3 v);
RVec sub(const RVec& a, const RVec& b);
RVec cross(const RVec& a, const RVec& b);
Rational dot(const RVec& a, const RVec& b);

// The exact point o + t·d (t finite).
RVec point_at(Vec3 o, Vec3 d, float t);

// All parameters t in [tmin, t_stop] with o + t·d in the closed box. Flat boxes
// (lo[a] == hi[a]) are boxes; an empty box (lo > hi) gives an empty interval.
Interval box_parameters(const Segment& s, const Box& box);

// Whether the closed segment touches the closed box (box_parameters is not empty).
bool touches(const Segment& s, const Box& box, Arithmetic arithmetic = Arithmetic::filtered);

// Whether the closed segment and the closed triangle (degenerate ones included) share a
// point. CGAL EPECK.
bool touches(const Segment& s, const Triangle& tri, Arithmetic arithmetic = Arithmetic::filtered);

// The triangles among `candidates` that the segment touches (the segment is built once).
std::vector<std::uint32_t> touching(const Segment& s, std::span<const Triangle> triangles,
                                    std::span<const std::uint32_t> candidates,
                                    Arithmetic arithmetic = Arithmetic::filtered);

// The smallest t in [tmin, t_stop] with o + t·d in the triangle, if any. CGAL EPECK.
std::optional<Rational> first_contact(const Segment& s, const Triangle& tri);

// Whether the closed triangle (degenerate ones included) touches the closed box.
// CGAL EPECK.
bool touches(const Triangle& tri, const Box& box);

// The same question by an independent method, a separating-axis test in Boost
// rationals (13 axes; zero axes skipped, which covers flat boxes and degenerate
// triangles). The self-tests cross-check it against the CGAL answer.
bool touches_sat(const Triangle& tri, const Box& box);

// Exact sign of ((b - a) x (c - a)) . (p - a): +1 when p lies on the side the normal of
// the counter-clockwise triangle a, b, c points to, -1 on the other side, 0 on its plane
// (or when a, b, c are collinear). Boost rationals.
int orientation(Vec3 a, Vec3 b, Vec3 c, Vec3 p, Arithmetic arithmetic = Arithmetic::filtered);

// The triangle test's predicate (triangle.hpp), exactly: the sign of the triple product
// d · ((a − o) × (b − o)), the side of the line o + t·d on which the edge a -> b passes.
// Boost rationals.
int edge_side(Vec3 o, Vec3 d, Vec3 a, Vec3 b, Arithmetic arithmetic = Arithmetic::filtered);

// Whether the line o + t·d crosses the closed triangle transversally: the three edge
// sides all >= 0 or all <= 0 and not all zero. A line in the triangle's plane, and any
// line and a degenerate triangle, do not cross. When it crosses, the exact parameter of
// the crossing point. Boost rationals.
std::optional<Rational> line_crossing(Vec3 o, Vec3 d, const Triangle& tri);

// Whether line_crossing has a value, filtered (EX asks it of every triangle tested).
bool line_crosses(Vec3 o, Vec3 d, const Triangle& tri, Arithmetic arithmetic = Arithmetic::filtered);

// The same question by CGAL, independently: the triangle is not degenerate, the line
// does not lie in its plane, and CGAL's do_intersect(Line_3, Triangle_3) holds.
bool line_crosses_cgal(Vec3 o, Vec3 d, const Triangle& tri);

// Whether the three points are collinear (the triangle is degenerate). CGAL EPECK.
bool degenerate(const Triangle& tri);

// Printing: a rational as "p/q (~decimal)", a float as "%.9g (hexfloat)".
std::string to_string(const Rational& q);
std::string to_string(float x);

}  // namespace kdtrav::oracle
