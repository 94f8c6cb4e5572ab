// SPDX-License-Identifier: Apache-2.0
// The oracle's filters (docs/verification.md, section 2.1): each exact decision is first
// tried in double arithmetic with a proven error bound, as CGAL's filtered kernels do,
// and goes to exact rationals or CGAL only when the bound cannot decide. A filter
// answers std::nullopt for "cannot decide"; whenever it answers, the answer is the exact
// one. All inputs are floats, so every difference of two inputs is exact or rounded
// once in double, and no intermediate can overflow or underflow double (section 2.1).
//
// `bound_scale` multiplies each proven error bound. It is 1 everywhere but in the teeth
// of the cross-check (verify/oracle/test_filter.cpp), which cuts it and must see wrong
// decisions.
#pragma once
#include <optional>

#include "kdtrav/box.hpp"
#include "kdtrav/triangle.hpp"

namespace kdtrav::oracle {

struct Segment;

namespace filter {

// The sign of d · ((a − o) × (b − o)) (oracle::edge_side).
std::optional<int> edge_side(Vec3 o, Vec3 d, Vec3 a, Vec3 b, double bound_scale = 1.0);

// The sign of ((b − a) × (c − a)) · (p − a) (oracle::orientation).
std::optional<int> orientation(Vec3 a, Vec3 b, Vec3 c, Vec3 p, double bound_scale = 1.0);

// Whether the closed segment touches the closed box (oracle::touches(Segment, Box)).
std::optional<bool> touches(const Segment& s, const Box& box, double bound_scale = 1.0);

// False when the closed segment certainly misses the closed triangle (degenerate ones
// included): the boxes of the two are apart, or two edge sides have certain opposite
// signs. With certain edge sides of one sign (a transversal crossing, through an edge or
// a vertex too), the exact side of the triangle's plane at tmin and t_stop decides,
// hits at t_stop and point segments included. With three zero edge sides (coplanar, or a
// degenerate triangle), vertices strictly on one side of the line miss, a vertex on the
// segment touches, a one-point triangle is decided. True also when the line crosses
// the triangle transversally at a parameter that an interval evaluation puts inside
// [tmin, t_stop]. Other contacts (a coplanar segment across an edge, undecided edge
// sides) are left to CGAL.
std::optional<bool> touches(const Segment& s, const Triangle& tri, double bound_scale = 1.0);

// Whether the line o + t·d crosses the closed triangle transversally (oracle::line_crosses):
// decided when two edge sides are certainly opposite (false), or when all three are
// certain (the sign rule of oracle::line_crossing).
std::optional<bool> line_crosses(Vec3 o, Vec3 d, const Triangle& tri, double bound_scale = 1.0);

}  // namespace filter
}  // namespace kdtrav::oracle
