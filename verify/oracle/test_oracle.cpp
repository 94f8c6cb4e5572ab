// SPDX-License-Identifier: Apache-2.0
// Self-tests of the exact oracle on hand-computed cases, and cross-checks of its CGAL
// answers against independent rational computations on random dyadic inputs.
#include "oracle/oracle.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <random>

namespace kdtrav::oracle {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

Segment seg(Vec3 o, Vec3 d, float tmin, float t_stop) { return {o, d, tmin, t_stop}; }
Rational q(long p, long r = 1) { return Rational(p) / Rational(r); }

const Triangle kUnit{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};  // in the plane z = 0

TEST(Oracle, FloatsAreExactRationals) {
    EXPECT_EQ(exact(0.1f), q(13421773, 134217728));
    EXPECT_EQ(exact(16777217.0f), q(16777216));  // the float literal itself rounds
    EXPECT_EQ(exact(0x1p-149f) * Rational(std::pow(2.0, 149)), q(1));
    const auto p = point_at({1, 0, 0}, {0.1f, 0, 0}, 3.0f);
    EXPECT_EQ(p[0], q(1) + 3 * exact(0.1f));
}

TEST(Oracle, WellFormedSegments) {
    EXPECT_TRUE(well_formed(seg({0, 0, 0}, {1, 0, 0}, 0, kInf)));
    EXPECT_TRUE(well_formed(seg({0, 0, 0}, {-0.0f, 0, 1}, 2, 2)));
    EXPECT_FALSE(well_formed(seg({0, 0, 0}, {0, -0.0f, 0}, 0, 1)));
    EXPECT_FALSE(well_formed(seg({0, 0, 0}, {1, 0, 0}, 2, 1)));
    EXPECT_FALSE(well_formed(seg({kInf, 0, 0}, {1, 0, 0}, 0, 1)));
}

TEST(Oracle, BoxParametersSlabs) {
    const Box box{{1, 1, 1}, {2, 3, 4}};
    const Interval i = box_parameters(seg({0, 0, 0}, {1, 1, 1}, 0, kInf), box);
    ASSERT_FALSE(i.empty);
    EXPECT_EQ(i.lo, q(1));
    EXPECT_EQ(i.hi, q(2));
    // Negative direction: entered through hi.
    const Interval n = box_parameters(seg({5, 5, 5}, {-1, -1, -1}, 0, kInf), box);
    EXPECT_EQ(n.lo, q(3));
    EXPECT_EQ(n.hi, q(4));
    // Clipped by t_stop, and empty when t_stop ends before the box.
    EXPECT_EQ(box_parameters(seg({0, 0, 0}, {1, 1, 1}, 0, 1.5f), box).hi, q(3, 2));
    EXPECT_TRUE(box_parameters(seg({0, 0, 0}, {1, 1, 1}, 0, 0.5f), box).empty);
    // A segment that ends exactly on the face touches it (closed box, closed segment).
    const Interval touch = box_parameters(seg({0, 0, 0}, {1, 1, 1}, 0, 1.0f), box);
    ASSERT_FALSE(touch.empty);
    EXPECT_EQ(touch.lo, touch.hi);
}

TEST(Oracle, GrazingABoxCorner) {
    // The line through (1, 1, z) meets the box [1,2] x [-1,1] x [-1,1] only on its
    // edge x = 1, y = 1: a single parameter.
    const Box box{{1, -1, -1}, {2, 1, 1}};
    const Interval i = box_parameters(seg({0, 0, 0}, {1, 1, 0}, 0, kInf), box);
    ASSERT_FALSE(i.empty);
    EXPECT_EQ(i.lo, q(1));
    EXPECT_EQ(i.hi, q(1));
    // Shifting the box by one float ulp away loses the contact.
    const Box shifted{{std::nextafter(1.0f, 2.0f), -1, -1}, {2, 1, 1}};
    EXPECT_TRUE(box_parameters(seg({0, 0, 0}, {1, 1, 0}, 0, kInf), shifted).empty);
    // Grazing the exact corner point (1, 1, 1) of [1,2]^3.
    EXPECT_TRUE(touches(seg({0, 0, 0}, {1, 1, 1}, 0, kInf), Box{{1, 1, 1}, {2, 2, 2}}));
    EXPECT_FALSE(touches(seg({0, 0, 0}, {1, 1, 1}, 0, std::nextafter(1.0f, 0.0f)), Box{{1, 1, 1}, {2, 2, 2}}));
}

TEST(Oracle, InsideAFlatBox) {
    const Box flat{{0, 0, 0.5f}, {1, 1, 0.5f}};
    const Interval in = box_parameters(seg({0.25f, 0.25f, 0.5f}, {1, 0, 0}, 0, kInf), flat);
    ASSERT_FALSE(in.empty);
    EXPECT_EQ(in.lo, q(0));
    EXPECT_EQ(in.hi, q(3, 4));
    // -0 direction components behave like +0.
    const Interval neg = box_parameters(seg({0.25f, 0.25f, 0.5f}, {1, -0.0f, -0.0f}, 0, kInf), flat);
    EXPECT_EQ(neg.hi, q(3, 4));
    // Just off the plane: nothing.
    EXPECT_TRUE(box_parameters(seg({0.25f, 0.25f, std::nextafter(0.5f, 1.0f)}, {1, 0, 0}, 0, kInf), flat).empty);
    // Crossing the flat box: a single parameter.
    const Interval cross = box_parameters(seg({0.5f, 0.5f, 0}, {0, 0, 1}, 0, kInf), flat);
    EXPECT_EQ(cross.lo, q(1, 2));
    EXPECT_EQ(cross.hi, q(1, 2));
    // A point box.
    EXPECT_TRUE(touches(seg({0, 0, 0}, {1, 2, 3}, 0, kInf), Box{{1, 2, 3}, {1, 2, 3}}));
    EXPECT_FALSE(touches(seg({0, 0, 0}, {1, 2, 3}, 0, kInf), Box{{1, 2, 3.5f}, {1, 2, 3.5f}}));
}

TEST(Oracle, SegmentThroughATriangleVertex) {
    const Segment s = seg({0, 0, -1}, {0, 0, 1}, 0, kInf);
    EXPECT_TRUE(touches(s, kUnit));
    EXPECT_EQ(first_contact(s, kUnit), q(1));
    EXPECT_FALSE(touches(seg({0, 0, -1}, {0, 0, 1}, 0, std::nextafter(1.0f, 0.0f)), kUnit));
    EXPECT_TRUE(touches(seg({0, 0, -1}, {0, 0, 1}, 0, 1.0f), kUnit));     // ends on the vertex
    EXPECT_TRUE(touches(seg({0, 0, -1}, {0, 0, 1}, 1.0f, 1.0f), kUnit));  // a point segment
    // Just outside the vertex.
    EXPECT_FALSE(touches(seg({-0x1p-30f, 0, -1}, {0, 0, 1}, 0, kInf), kUnit));
}

TEST(Oracle, SegmentAlongAnEdge) {
    const Segment s = seg({-1, 0, 0}, {1, 0, 0}, 0, kInf);  // along the edge y = 0
    EXPECT_TRUE(touches(s, kUnit));
    EXPECT_EQ(first_contact(s, kUnit), q(1));
    // Along the hypotenuse x + y = 1 from outside.
    const Segment h = seg({2, -1, 0}, {-1, 1, 0}, 0, kInf);
    EXPECT_EQ(first_contact(h, kUnit), q(1));
    // Parallel to the edge, one tiny step outside.
    EXPECT_FALSE(touches(seg({-1, -0x1p-40f, 0}, {1, 0, 0}, 0, kInf), kUnit));
}

TEST(Oracle, SegmentInTheTrianglePlane) {
    const Segment s = seg({-1, 0.25f, 0}, {1, 0, 0}, 0, kInf);
    EXPECT_TRUE(touches(s, kUnit));
    EXPECT_EQ(first_contact(s, kUnit), q(1));
    // Starting inside: the contact starts at tmin.
    EXPECT_EQ(first_contact(seg({-1, 0.25f, 0}, {1, 0, 0}, 1.5f, 2.0f), kUnit), q(3, 2));
    EXPECT_FALSE(touches(seg({-1, 2, 0}, {1, 0, 0}, 0, kInf), kUnit));
    // The in-plane segment stops before the triangle.
    EXPECT_FALSE(touches(seg({-1, 0.25f, 0}, {1, 0, 0}, 0, 0.5f), kUnit));
}

TEST(Oracle, DegenerateTriangles) {
    const Triangle line{{0, 0, 0}, {2, 2, 2}, {1, 1, 1}};  // collinear, middle vertex last
    EXPECT_TRUE(degenerate(line));
    EXPECT_FALSE(degenerate(kUnit));
    EXPECT_FALSE(touches(seg({2, 0, 0}, {-1, 1, 0}, 0, kInf), line));            // crosses z = 0 at (1, 1, 0)
    EXPECT_EQ(first_contact(seg({0, 2, 2}, {1, -1, -1}, 0, kInf), line), q(1));  // at (1,1,1)
    EXPECT_FALSE(touches(seg({0, 2, 2}, {1, -1, -1}, 0, 0.75f), line));
    EXPECT_FALSE(touches(seg({3, 3, 3.5f}, {1, 0, 0}, 0, kInf), line));  // beyond the hull
    const Triangle dot{{1, 2, 3}, {1, 2, 3}, {1, 2, 3}};
    EXPECT_TRUE(degenerate(dot));
    EXPECT_EQ(first_contact(seg({0, 0, 0}, {0.5f, 1, 1.5f}, 0, kInf), dot), q(2));
    EXPECT_FALSE(touches(seg({0, 0, 0}, {0.5f, 1, 1.5f}, 0, 1.5f), dot));
    // Triangle/box with degenerate triangles.
    EXPECT_TRUE(touches(line, Box{{1, 1, 1}, {1, 1, 1}}));
    EXPECT_FALSE(touches(line, Box{{2.5f, 2.5f, 2.5f}, {3, 3, 3}}));
    EXPECT_TRUE(touches(dot, Box{{0, 0, 3}, {1, 2, 3}}));
    EXPECT_FALSE(touches(dot, Box{{0, 0, 0}, {1, 2, 2.5f}}));
}

TEST(Oracle, TriangleTouchingABox) {
    const Box unit{{0, 0, 0}, {1, 1, 1}};
    EXPECT_TRUE(touches(Triangle{{1, 1, 1}, {2, 1, 1}, {1, 2, 1}}, unit));  // a corner point
    EXPECT_FALSE(touches(Triangle{{1, 1, 1.0000001f}, {2, 1, 1}, {1, 2, 1}}, unit));
    // The triangle x + y + z = 3.5 misses the unit cube although the bounding boxes overlap.
    EXPECT_FALSE(touches(Triangle{{3.5f, 0, 0}, {0, 3.5f, 0}, {0, 0, 3.5f}}, unit));
    EXPECT_TRUE(touches(Triangle{{3, 0, 0}, {0, 3, 0}, {0, 0, 3}}, unit));  // through (1,1,1)
    // A flat box crossed by a triangle, and one only touched by its edge.
    const Box flat{{0, 0, 0}, {1, 1, 0}};
    EXPECT_TRUE(touches(Triangle{{0.5f, 0.5f, -1}, {0.5f, 0.5f, 1}, {3, 3, 0}}, flat));
    EXPECT_TRUE(touches(Triangle{{1, 1, 0}, {2, 1, 5}, {1, 2, 5}}, flat));
    EXPECT_FALSE(touches(Triangle{{1.5f, 1, 0}, {2, 1, 5}, {1, 2, 5}}, flat));
}

// ---------------------------------------------------------------------------------
// Cross-checks on random dyadic inputs, biased to coincidences.

float grid(std::mt19937& g, int half) {
    return static_cast<float>(static_cast<int>(g() % (2 * half + 1)) - half) * 0.5f;
}
Vec3 grid_vec(std::mt19937& g, int half) { return {grid(g, half), grid(g, half), grid(g, half)}; }

TEST(Oracle, TriangleBoxAgreesWithSeparatingAxes) {
    std::mt19937 g(1);
    int touching = 0;
    for (int i = 0; i < 20000; ++i) {
        Triangle t{grid_vec(g, 3), grid_vec(g, 3), grid_vec(g, 3)};
        if (g() % 4 == 0) t.v2 = t.v1;  // degenerate
        Vec3 a = grid_vec(g, 2), b = grid_vec(g, 2);
        Box box{min(a, b), max(a, b)};
        if (g() % 3 == 0) box.hi[static_cast<int>(g() % 3)] = box.lo[static_cast<int>(g() % 3)];  // flat
        if (box.empty()) continue;
        const bool cgal = touches(t, box), sat = touches_sat(t, box);
        touching += cgal;
        ASSERT_EQ(cgal, sat) << "case " << i;
    }
    EXPECT_GT(touching, 1000);
}

// For a proper triangle not parallel to the line, the contact parameter is the plane
// parameter t* = n.(v0 - o) / n.d, and the line point is inside iff its three edge
// orientations agree.
TEST(Oracle, SegmentTriangleAgreesWithPlaneFormula) {
    std::mt19937 g(2);
    int hits = 0;
    for (int i = 0; i < 20000; ++i) {
        const Triangle t{grid_vec(g, 3), grid_vec(g, 3), grid_vec(g, 3)};
        const Vec3 o = grid_vec(g, 4), d = grid_vec(g, 2);
        if (d == Vec3{}) continue;
        const float t_stop = g() % 3 == 0 ? kInf : static_cast<float>(g() % 5);
        const Segment s = seg(o, d, 0, t_stop);
        const Vec3 e1 = t.v1 - t.v0, e2 = t.v2 - t.v0;  // exact: small dyadics
        const Vec3 n = cross(e1, e2);
        const float nd = dot(n, d);
        if (nd == 0.0f) continue;  // parallel or degenerate: covered by the hand cases
        const Rational tp = (exact(dot(n, t.v0)) - exact(dot(n, o))) / exact(nd);
        // The line meets the triangle iff it passes on one side of every edge:
        // orient3d(v_i, v_j, o, o + d) all >= 0 or all <= 0.
        const Vec3 od = o + d;
        const int s0 = orientation(t.v0, t.v1, o, od), s1 = orientation(t.v1, t.v2, o, od),
                  s2 = orientation(t.v2, t.v0, o, od);
        const bool inside = (s0 >= 0 && s1 >= 0 && s2 >= 0) || (s0 <= 0 && s1 <= 0 && s2 <= 0);
        const bool in_range = tp >= 0 && (s.unbounded() || tp <= exact(t_stop));
        const bool expected = inside && in_range;
        ASSERT_EQ(touches(s, t), expected) << "case " << i;
        if (expected) {
            ++hits;
            ASSERT_EQ(first_contact(s, t), tp) << "case " << i;
        }
    }
    EXPECT_GT(hits, 500);
}

// The triangle test's exact predicate (edge_side, line_crossing) against CGAL's
// line/triangle intersection, on grid inputs (many rays through vertices, along edges,
// in planes, with zero components) and on random floats of widely spread magnitudes,
// where the line crosses; the crossing parameter against CGAL's segment contact.
TEST(Oracle, LineCrossingAgreesWithCgal) {
    std::mt19937 g(3);
    int crossings = 0, coplanar_touching = 0;
    for (int i = 0; i < 20000; ++i) {
        const bool grid = i % 2 == 0;
        const auto vec = [&](int range) {
            if (grid) return grid_vec(g, range);
            const auto f = [&] {
                return std::ldexp(std::uniform_real_distribution<float>(-1, 1)(g),
                                  std::uniform_int_distribution<int>(-60, 60)(g));
            };
            return Vec3{f(), f(), f()};
        };
        const Triangle t{vec(2), vec(2), vec(2)};
        const Vec3 o = vec(3), d = vec(2);
        if (d == Vec3{}) continue;
        const auto crossing = line_crossing(o, d, t);
        ASSERT_EQ(crossing.has_value(), line_crosses_cgal(o, d, t)) << "case " << i;
        EXPECT_EQ(edge_side(o, d, t.v0, t.v1), -edge_side(o, d, t.v1, t.v0));
        if (!crossing) {
            // A line in the plane that touches the triangle is no crossing (all sides 0).
            coplanar_touching += edge_side(o, d, t.v0, t.v1) == 0 && edge_side(o, d, t.v1, t.v2) == 0 &&
                                 edge_side(o, d, t.v2, t.v0) == 0 && !degenerate(t) && touches(seg(o, d, 0, kInf), t);
            continue;
        }
        ++crossings;
        // The contact of the whole line, from CGAL: the ray from o or the one from o backwards.
        const Segment forward = seg(o, d, 0, kInf), backward = seg(o, {-d[0], -d[1], -d[2]}, 0, kInf);
        const auto f = first_contact(forward, t), b = first_contact(backward, t);
        ASSERT_TRUE(f || b) << "case " << i;
        ASSERT_EQ(*crossing, f ? *f : -*b) << "case " << i;
    }
    EXPECT_GT(crossings, 2000);
    EXPECT_GT(coplanar_touching, 10);
}

}  // namespace
}  // namespace kdtrav::oracle
