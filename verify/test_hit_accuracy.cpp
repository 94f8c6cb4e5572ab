// SPDX-License-Identifier: Apache-2.0
// The hits the library reports lie where the triangle test's error bound says
// (hit_accuracy.hpp): t within its bound of the triangle's plane, the barycentrics
// naming the point o + t·d. D cannot see a wrong t or swapped barycentrics (its
// reference calls the same test); this can, and verify/mutants.tsv plants both.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <iostream>
#include <vector>

#include "hit_accuracy.hpp"
#include "kdtrav/trace.hpp"
#include "testkit/rays.hpp"
#include "testkit/scenes.hpp"
#include "testkit/trees.hpp"

namespace kdtrav::verify {
namespace {

// Moves a scene far from the origin, where M (the vertices' distance from the ray
// origin) dominates the bound and the shear's roundings are largest.
std::vector<Triangle> shifted(std::vector<Triangle> triangles, Vec3 by) {
    for (Triangle& t : triangles) t = {t.v0 + by, t.v1 + by, t.v2 + by};
    return triangles;
}

struct Tallies {
    std::uint64_t hits = 0, violations = 0;
    double worst = 0.0;  // of distance / bound over all hits
};

// Every hit of closest-hit and any-hit queries on the rays, through the one-call API.
void check_scene(const std::vector<Triangle>& triangles, std::uint32_t seed, Tallies& tally) {
    const testkit::TestTree t = testkit::build_test_tree(triangles);
    ASSERT_TRUE(t.ok());
    testkit::Rng rng(seed);
    std::vector<Ray> rays = testkit::aimed_rays(rng, t.tree().bounds, t.triangles, 1500);
    for (const Ray& r : testkit::vertex_rays(rng, t.tree().bounds, t.triangles, 300)) rays.push_back(r);
    for (const Ray& r : testkit::random_rays(rng, t.tree().bounds, 300)) rays.push_back(r);
    for (const Ray& ray : rays) {
        for (const Hit& hit : {trace(t.tree(), t.triangles, ray), trace<Query::any_hit>(t.tree(), t.triangles, ray)}) {
            if (!hit.found()) continue;
            ++tally.hits;
            const HitAccuracy a = check_hit_accuracy(ray, t.triangles[hit.prim], hit);
            tally.worst = std::max(tally.worst, a.worst);
            if (!a.ok && ++tally.violations <= 3)
                ADD_FAILURE() << "seed " << seed << ", prim " << hit.prim << ": " << a.detail;
        }
    }
}

TEST(HitAccuracy, HitsLieWithinTheTriangleTestsBound) {
    Tallies tally;
    for (std::uint32_t seed = 1; seed <= 3; ++seed) {
        check_scene(testkit::random_soup(seed, 300), seed, tally);
        check_scene(shifted(testkit::random_soup(seed, 300), {3000.0f, -7000.0f, 12000.0f}), seed, tally);
        check_scene(testkit::closed_sphere(12, 2.0f, {0.5f, -0.25f, 1.0f}), seed, tally);
        check_scene(testkit::box_scene(seed, 20), seed, tally);
    }
    EXPECT_EQ(tally.violations, 0u) << "of " << tally.hits << " hits";
    std::cout << tally.hits << " hits, the worst at " << tally.worst << " of its bound\n";
    EXPECT_GT(tally.hits, 10000u);  // the check ran on real hits
}

}  // namespace
}  // namespace kdtrav::verify
