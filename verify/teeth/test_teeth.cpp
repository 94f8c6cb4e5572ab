// SPDX-License-Identifier: Apache-2.0
// The teeth: the properties must catch every deliberately broken variant of the test kit
// (testkit/broken_variants.hpp). Each test runs the same RapidCheck property the real
// variants pass and expects a failure; it prints the shrunk counterexample (which
// verify/regressions/ keeps as a named case).
#include <gtest/gtest.h>
#include <rapidcheck.h>

#include <cstdio>
#include <random>

#include "generators.hpp"
#include "properties.hpp"
#include "rc_support.hpp"
#include "testkit/broken_variants.hpp"

namespace kdtrav::verify {
namespace {

using Broken = GTestTypes<testkit::teeth::BrokenVariants>::type;

template <class V>
class Teeth : public ::testing::Test {};
TYPED_TEST_SUITE(Teeth, Broken, VariantTestName);

// The query properties together (SC, PC, D): a broken variant must fail at least one.
TYPED_TEST(Teeth, CaughtByTheRayProperties) {
    using V = TypeParam;
    const PropertyMask mask{(1u << static_cast<int>(Property::SC)) | (1u << static_cast<int>(Property::PC)) |
                            (1u << static_cast<int>(Property::D))};
    // More cases than the real variants get: a bug must be found, not just not found.
    const auto result = run_property(
        [&] {
            const auto triangles = *gen::scene();
            const Checker<VariantList<V>> checker(triangles);
            RC_ASSERT(checker.built());
            const auto rays = *gen::vector_of<Ray>(1, 9, gen::ray(triangles));
            Tally tally;
            for (const Ray& r : rays) checker.check_ray(r, tally, mask);
            assert_clean(tally);
        },
        10.0);
    ASSERT_TRUE(failed(result)) << V::name << " was not caught";
    std::printf("%s caught; shrunk counterexample:\n%s\n", V::name, result_message(result).c_str());
}

// EX's teeth: a triangle test whose filter bound is 16 times too small decides some rays
// aimed at points of edges (rounded, so within an ulp or so of the edge) wrongly, and EX
// reports it; the proven bound passes the same rays. The constants themselves are checked
// against their proof by EdgeSide.FilterConstantsCoverTheProof
// (tests/test_exact_predicates.cpp): the bound is not tight, so no input shows a one-ulp
// change.
struct SixteenthEdgeFilter {
    static constexpr float first_order = ProvenEdgeFilter::first_order / 16;
    static constexpr float second_order = ProvenEdgeFilter::second_order / 16;
};

TEST(TeethExact, TooSmallFilterBoundIsCaughtByEX) {
    std::mt19937 g(7);
    std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
    const auto point = [&] { return Vec3{unit(g), unit(g), unit(g)}; };
    int broken = 0, proven = 0, cases = 0;
    std::string first;
    for (int i = 0; i < 200000 && broken < 3; ++i) {
        const Triangle tri{point(), point(), point()};
        const float s = 0.5f + 0.5f * unit(g);
        const Vec3 target = tri.v0 + (tri.v1 - tri.v0) * s;
        const Vec3 o = point() * 4.0f;
        const Ray ray{o, target - o, 0.0f, gen::kInf};
        ++cases;
        const std::string problem = decision_problem(tri, ray, line_hit<SixteenthEdgeFilter>(tri, ray));
        if (!problem.empty() && broken++ == 0) first = problem;
        proven += !decision_problem(tri, ray, line_hit(tri, ray)).empty();
    }
    EXPECT_GT(broken, 0) << "a 16x too small filter bound was not caught in " << cases << " edge rays";
    EXPECT_EQ(proven, 0);
    std::printf("K/16 filter caught after %d edge rays; first:\n%s\n", cases, first.c_str());
}

}  // namespace
}  // namespace kdtrav::verify
