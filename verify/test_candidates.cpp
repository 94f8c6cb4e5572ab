// SPDX-License-Identifier: Apache-2.0
// D's reference from the candidate set (verify/candidates.hpp, docs/verification.md 2.2)
// against the pass over every triangle, on random and adversarial rays, and its teeth:
// a widening below the proven bound must be caught by the same rays.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "candidates.hpp"
#include "scene.hpp"
#include "testkit/describe.hpp"
#include "testkit/rays.hpp"
#include "testkit/reference.hpp"
#include "testkit/scenes.hpp"

namespace kdtrav::verify {
namespace {

struct Outcome {
    std::size_t rays = 0, mismatches = 0;
    std::string first;
};

// Rays that stress the bound: the test kit's mix (random, aimed, through vertices, on
// split planes, at cell boundaries), rays along edges (in the planes of the triangles
// sharing them), and rays from far away aimed at vertices (the largest m for the scene).
std::vector<Ray> hard_rays(const support::BuiltScene& scene, std::uint32_t seed, std::size_t count) {
    std::vector<Ray> rays = testkit::mixed_rays(seed, scene.tree(), scene.triangles, count);
    testkit::Rng rng(seed + 1);
    for (const Ray& r : testkit::edge_rays(rng, scene.triangles, count / 4)) rays.push_back(r);
    for (const Ray& r : testkit::vertex_rays(rng, scene.tree().bounds, scene.triangles, count / 4)) rays.push_back(r);
    Box far = scene.tree().bounds;
    const Vec3 size = far.hi - far.lo;
    far.lo = far.lo - size * 64.0f;
    far.hi = far.hi + size * 64.0f;
    for (const Ray& r : testkit::vertex_rays(rng, far, scene.triangles, count / 4)) rays.push_back(r);
    for (const Ray& r : testkit::malformed_rays()) rays.push_back(r);
    return rays;
}

Outcome compare_on_standard_scenes(double bound_scale, std::size_t rays_per_scene) {
    Outcome out;
    std::uint32_t seed = 100;
    for (const testkit::NamedScene& named : testkit::standard_scenes()) {
        support::BuiltScene scene;
        std::string error;
        if (!support::build_scene(named.triangles, {}, scene, error)) {
            ADD_FAILURE() << named.name << ": " << error;
            continue;
        }
        const CandidateSet set(scene.triangles, bound_scale);
        for (const Ray& ray : hard_rays(scene, ++seed, rays_per_scene)) {
            ++out.rays;
            const Hit all = testkit::brute_force(scene.triangles, ray);
            const Hit some = set.closest(ray);
            if (testkit::same_hit(all, some)) continue;
            if (out.mismatches++ == 0)
                out.first = named.name + ": " + testkit::describe(ray) + ": all triangles " + testkit::describe(all) +
                            ", candidates " + testkit::describe(some);
        }
    }
    return out;
}

TEST(CandidateSet, AnswersAsEveryTriangle) {
    const Outcome o = compare_on_standard_scenes(1.0, 4000);
    std::printf("%zu rays on %zu scenes, %zu mismatches\n", o.rays, testkit::standard_scenes().size(), o.mismatches);
    EXPECT_GE(o.rays, 100000u);
    EXPECT_EQ(o.mismatches, 0u) << o.first;
}

// Teeth. Since the triangle test decides exactly (EX), a triangle it accepts is crossed by
// the exact line, whose boxes the line meets exactly: the widening is a margin for the
// float test the set was first proven for, and cutting it no longer loses an answer. Boxes
// shrunk by 1/16 of the bound do: rays through vertices and along edges touch the boxes
// of the triangles they hit on their boundary.
TEST(CandidateSet, ShrunkBoxesAreCaught) {
    const Outcome o = compare_on_standard_scenes(-1.0 / 16, 4000);
    std::printf("boxes shrunk by 1/16 of the bound: %zu of %zu rays differ; first: %s\n", o.mismatches, o.rays,
                o.first.c_str());
    EXPECT_GT(o.mismatches, 0u);
}

TEST(CandidateSet, FallsBackWhereTheBoundDoesNotApply) {
    // A ray from 2^127 away: m exceeds kMaxBoundedDistance, every triangle is tested.
    const std::vector<Triangle> tris = testkit::random_soup(3, 40);
    const CandidateSet set(tris);
    std::vector<std::uint32_t> out;
    const Ray far{{0x1p127f, 0, 0}, {-1, 0, 0}, 0, std::numeric_limits<float>::infinity()};
    EXPECT_FALSE(set.candidates(far, out));
    EXPECT_TRUE(testkit::same_hit(set.closest(far), testkit::brute_force(tris, far)));
    // An ordinary ray prunes: fewer candidates than triangles.
    const Ray near{{-20, 0.25f, 0.5f}, {1, 0.01f, 0.02f}, 0, std::numeric_limits<float>::infinity()};
    ASSERT_TRUE(set.candidates(near, out));
    EXPECT_LT(out.size(), tris.size());
}

TEST(CandidateSet, ErrorBoundIsAboveTheOperationCount) {
    // Six roundings of relative size 2^-24 at most (section 2.2): the bound must exceed
    // 6·2^-24·m for any m, and must not be absurdly loose.
    for (const double m : {0x1p-140, 1.0, 3.0, 0x1p60, 0x1p126}) {
        EXPECT_GT(float_test_error_bound(m), 6.0 * 0x1p-24 * m);
        EXPECT_LT(float_test_error_bound(m), 8.0 * 0x1p-24 * m + 0x1p-140);
    }
}

}  // namespace
}  // namespace kdtrav::verify
