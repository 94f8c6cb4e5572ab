// SPDX-License-Identifier: Apache-2.0
// Named regression cases: every counterexample the properties ever found, as data.
//
// Each case is checked two ways: every variant of the registry must pass every
// property on it, and the broken variant that produced it (testkit/broken_variants.hpp)
// must still be caught by it.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "oracle/oracle.hpp"
#include "properties.hpp"
#include "scenes.hpp"
#include "testkit/broken_variants.hpp"

namespace kdtrav::verify {
namespace {

namespace teeth = testkit::teeth;
using testkit::closed_box;

struct Case {
    std::vector<Triangle> triangles;
    std::vector<Ray> rays;
};

template <class List>
Tally check(const Case& c) {
    const Checker<List> checker(c.triangles);
    EXPECT_TRUE(checker.built()) << checker.build_error();
    Tally tally;
    checker.check_tree(tally);
    for (const Ray& r : c.rays) checker.check_ray(r, tally);
    return tally;
}

void expect_clean(const Case& c) {
    const Tally t = check<Variants>(c);
    EXPECT_TRUE(t.ok()) << t.summary();
}

template <class Broken>
void expect_caught(const Case& c) {
    const Tally t = check<VariantList<Broken>>(c);
    EXPECT_FALSE(t.ok()) << Broken::name << " is no longer caught by this case";
}

// Found by Teeth/NudgedSequential (RapidCheck, shrunk). The nudged point location jumps over the part of the
// segment that lies in a thin cell next to a corner of the degenerate triangles' cells.
const Case nudged_sequential_skips_thin_corner_cell{
    {Triangle{{-0x1p-2f, -0x1p+1f, 0x0p+0f}, {-0x1p-2f, -0x1p+1f, -0x1p+1f}, {-0x1p-2f, -0x1p+1f, -0x1p+1f}},
     Triangle{{-0x1p-2f, -0x1p+1f, -0x1p+1f}, {-0x1p-2f, -0x1p+1f, -0x1p+1f}, {-0x1p-2f, -0x1p+1f, -0x1p+1f}},
     Triangle{{-0x1p+1f, 0x1p-2f, -0x1p+1f}, {-0x1p+1f, 0x1p-2f, -0x1p+1f}, {-0x1p+1f, 0x1p-2f, -0x1p+1f}}},
    {Ray{{-0x1p+0f, -0x1p+0f, -0x1p+0f}, {0x1.8p-1f, 0x1.4p+0f, 0x0p+0f}, 0x0p+0f, INFINITY}}};

TEST(Regression, NudgedSequentialSkipsThinCornerCell) {
    expect_clean(nudged_sequential_skips_thin_corner_cell);
    expect_caught<teeth::NudgedSequential>(nudged_sequential_skips_thin_corner_cell);
}

// Found by Teeth/UnwidenedDirection (RapidCheck, shrunk). A scene whose box is a single point: a ray aimed at
// it crosses the box in one parameter, which the unwidened slab test rounds away.
const Case unwidened_clip_loses_point_scene_box{
    {Triangle{{-0x1p+1f, -0x1p+1f, -0x1p+0f}, {-0x1p+1f, -0x1p+1f, -0x1p+0f}, {-0x1p+1f, -0x1p+1f, -0x1p+0f}}},
    {Ray{{-0x1.1f4p+0f, -0x1.7dp+0f, -0x1.01f4p+0f}, {-0x1.c18p-1f, 0x1.f4p-2f, 0x1.f4p-8f}, 0x0p+0f, INFINITY},
     Ray{{-0x1.1f4p+0f, -0x1.7dp+0f, -0x1.01f4p+0f}, {-0x1.c18p-1f, -0x1.06p-1f, 0x1.f4p-8f}, 0x0p+0f, INFINITY}}};

TEST(Regression, UnwidenedClipLosesPointSceneBox) {
    expect_clean(unwidened_clip_loses_point_scene_box);
    expect_caught<teeth::UnwidenedDirection>(unwidened_clip_loses_point_scene_box);
}

// Found by Teeth/OriginNoEmbedded (RapidCheck, shrunk). A flat closed box (y = -2) and point triangles; the
// second ray starts on the split plane x = 0 and leaves it to the right, which the origin-side rule without
// the embedded case gives only [t0, t0].
const Case origin_on_split_plane_leaving_right{
    {Triangle{{-0x1p+1f, -0x1p+1f, -0x1p+1f}, {-0x1p+1f, -0x1p+1f, -0x1p+1f}, {-0x1p+1f, -0x1p+1f, -0x1p+1f}},
     Triangle{{-0x1p+1f, -0x1p+1f, -0x1p+1f}, {-0x1p+1f, -0x1p+1f, -0x1p+1f}, {-0x1p+1f, -0x1p+1f, -0x1p+1f}},
     Triangle{{0x0p+0f, -0x1p+1f, -0x1p+1f}, {0x0p+0f, -0x1p+1f, -0x1.cp+0f}, {0x0p+0f, -0x1p+1f, -0x1.cp+0f}},
     Triangle{{0x0p+0f, -0x1p+1f, -0x1p+1f}, {0x0p+0f, -0x1p+1f, -0x1.cp+0f}, {0x0p+0f, -0x1p+1f, -0x1p+1f}},
     Triangle{{0x1p-2f, -0x1p+1f, -0x1p+1f}, {0x1p-2f, -0x1p+1f, -0x1p+1f}, {0x1p-2f, -0x1p+1f, -0x1.cp+0f}},
     Triangle{{0x1p-2f, -0x1p+1f, -0x1p+1f}, {0x1p-2f, -0x1p+1f, -0x1.cp+0f}, {0x1p-2f, -0x1p+1f, -0x1.cp+0f}},
     Triangle{{0x0p+0f, -0x1p+1f, -0x1p+1f}, {0x1p-2f, -0x1p+1f, -0x1p+1f}, {0x1p-2f, -0x1p+1f, -0x1.cp+0f}},
     Triangle{{0x0p+0f, -0x1p+1f, -0x1p+1f}, {0x1p-2f, -0x1p+1f, -0x1.cp+0f}, {0x0p+0f, -0x1p+1f, -0x1.cp+0f}},
     Triangle{{0x0p+0f, -0x1p+1f, -0x1p+1f}, {0x0p+0f, -0x1p+1f, -0x1.cp+0f}, {0x1p-2f, -0x1p+1f, -0x1.cp+0f}},
     Triangle{{0x0p+0f, -0x1p+1f, -0x1p+1f}, {0x1p-2f, -0x1p+1f, -0x1.cp+0f}, {0x1p-2f, -0x1p+1f, -0x1p+1f}},
     Triangle{{0x0p+0f, -0x1p+1f, -0x1p+1f}, {0x0p+0f, -0x1p+1f, -0x1p+1f}, {0x1p-2f, -0x1p+1f, -0x1p+1f}},
     Triangle{{0x0p+0f, -0x1p+1f, -0x1p+1f}, {0x1p-2f, -0x1p+1f, -0x1p+1f}, {0x1p-2f, -0x1p+1f, -0x1p+1f}},
     Triangle{{0x0p+0f, -0x1p+1f, -0x1.cp+0f}, {0x1p-2f, -0x1p+1f, -0x1.cp+0f}, {0x1p-2f, -0x1p+1f, -0x1.cp+0f}},
     Triangle{{0x0p+0f, -0x1p+1f, -0x1.cp+0f}, {0x1p-2f, -0x1p+1f, -0x1.cp+0f}, {0x0p+0f, -0x1p+1f, -0x1.cp+0f}},
     Triangle{{-0x1p+1f, -0x1p+1f, -0x1p+1f}, {-0x1p+1f, -0x1p+1f, -0x1p+1f}, {-0x1p+1f, -0x1p+1f, -0x1p+1f}},
     Triangle{{-0x1p+1f, -0x1p+1f, -0x1p+1f}, {-0x1p+1f, -0x1p+1f, -0x1p+1f}, {-0x1p+1f, -0x1p+1f, -0x1p+1f}}},
    {Ray{{-0x1p+0f, -0x1p+0f, -0x1p+0f}, {-0x1p+0f, -0x1p+0f, -0x1p+0f}, 0x0p+0f, INFINITY},
     Ray{{0x0p+0f, -0x1p+1f, -0x1p+1f}, {0x1p+0f, 0x0p+0f, 0x0p+0f}, 0x0p+0f, INFINITY}}};

TEST(Regression, OriginOnSplitPlaneLeavingRight) {
    expect_clean(origin_on_split_plane_leaving_right);
    expect_caught<teeth::OriginNoEmbedded>(origin_on_split_plane_leaving_right);
}

// W at extreme magnitudes (found by Contract/*.Watertight, RapidCheck, on library code;
// fixed in the library by evaluating the triangle test in double after the float
// shear). The float test formed products of two coordinate differences (edge functions)
// and of three (scaled t): beyond about 2^62 relative to the ray origin they overflowed
// and every variant, brute force included, missed a closed box from inside; below about
// 2^-64 they underflowed to det == 0; a direction component of 2^-110 overflowed
// sz = 1/d; and coordinates 2^31 with a direction component 2^-40 overflowed together.
void expect_watertight(const std::vector<Triangle>& mesh, const Ray& ray) {
    ASSERT_TRUE(strictly_inside(mesh, ray.org));
    const Checker<> checker(mesh);
    ASSERT_TRUE(checker.built());
    Tally tally;
    checker.check_ray(ray, tally, {}, true);
    EXPECT_TRUE(tally.ok()) << tally.summary();
}

constexpr float kInf = std::numeric_limits<float>::infinity();

TEST(Regression, WatertightHugeBox) {  // coordinates 2^64
    const float s = 0x1p64f;
    expect_watertight(closed_box({-s, -s, -s}, {s, s, s}), Ray{{0, 0, 0}, {0.5f, 0.25f, 1.0f}, 0.0f, kInf});
}

TEST(Regression, WatertightTinyBox) {  // coordinates 2^-70
    const float s = 0x1p-70f;
    expect_watertight(closed_box({-s, -s, -s}, {s, s, s}), Ray{{0, 0, 0}, {0.5f, 0.25f, 1.0f}, 0.0f, kInf});
}

TEST(Regression, WatertightTinyDirection) {  // unit box, direction 2^-110 along x
    expect_watertight(closed_box({-1, -1, -1}, {1, 1, 1}), Ray{{0, 0, 0}, {0x1p-110f, 0, 0}, 0.0f, kInf});
}

TEST(Regression, WatertightLargeBoxSmallDirection) {  // coordinates 2^31, direction 2^-40
    const float s = 0x1p31f;
    expect_watertight(closed_box({-s, -s, -s}, {s, s, s}), Ray{{0, 0, 0}, {0x1p-40f, 0, 0x1p-40f}, 0.0f, kInf});
}

// Found by fuzz_differential (EX: a false miss on the exact path). The origin is 2^85.9
// out along x, the direction 2^-110 on every axis, and the triangle reaches x = 2^100: the
// line crosses it at t = 2^110.8, 1.77 along x from the origin. The exact path's
// t = Σ E_i·(v_i − o)_kz / (Σ E_i·d_kz) cancelled by about 2^99 in its numerator and came
// out infinite. Its numerator is now the exact volume when that many bits cancel.
TEST(Regression, CancellingNumeratorOfExactT) {
    const Triangle tri{{0x1p+100f, -0x1.4p+0f, 0x1p-2f}, {1.0f, -0x1p-2f, -0x1.8p+0f}, {0x1.cp+0f, 1.0f, 0x1.4p+0f}};
    const Ray ray{{0x1.d4d4d4p+85f, -1.0f, -1.0f}, {0x1p-110f, 0x1p-110f, 0x1p-110f}, 0.0f, kInf};
    EXPECT_EQ(decision_problem(tri, ray, line_hit(tri, ray)), "");
    const TriangleHit h = intersect(TrianglePrecomputed(ray), tri, ray.tmin, ray.tmax);
    ASSERT_TRUE(h.hit);
    const oracle::Rational t = *oracle::line_crossing(ray.org, ray.dir, tri);
    EXPECT_LE(abs(oracle::exact(h.t) - t), t * oracle::Rational(0x1p-24)) << oracle::to_string(h.t);
}

// Found by mutation testing (verify/mutants.tsv: sweep-at-plane). The sweep splits one ulp
// off an event wherever a float lies between neighbouring events, so no other scene here
// makes it split exactly at an event, where triangles touching the plane must go to both
// children. Here the events x = 1 and x = next_up(1) are adjacent floats: every left
// triangle ends at 1 and only two right ones start at next_up(1), so the cheapest plane is
// next_up(1) itself, and the two triangles starting on it touch the left child's cell.
TEST(Regression, SweepSplitExactlyAtAnEvent) {
    const float p = std::nextafter(1.0f, 2.0f);
    std::vector<Triangle> triangles;
    for (int i = 0; i < 24; ++i) {
        const float y = 0.125f * static_cast<float>(i % 6), z = 0.125f * static_cast<float>(i / 6);
        triangles.push_back({{0.0f, y, z}, {1.0f, y + 0.0625f, z}, {0.5f, y, z + 0.0625f}});  // ends at x = 1
        const float x0 = i < 2 ? p : 1.5f;  // two start exactly at next_up(1)
        triangles.push_back({{x0, y, z}, {2.0f, y + 0.0625f, z}, {1.75f, y, z + 0.0625f}});
    }
    const Checker<Variants> checker(triangles);
    ASSERT_TRUE(checker.built()) << checker.build_error();
    const Node root = checker.scene().tree().nodes[0];
    ASSERT_FALSE(root.is_leaf());
    EXPECT_EQ(root.axis(), 0);
    EXPECT_EQ(root.split(), p) << "the scene no longer makes the sweep split at the event x = next_up(1)";
    Tally tally;
    checker.check_tree(tally);
    EXPECT_TRUE(tally.ok()) << tally.summary();
}

}  // namespace
}  // namespace kdtrav::verify
