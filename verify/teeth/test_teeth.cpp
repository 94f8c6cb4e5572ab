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
#include "testkit/rays.hpp"
#include "testkit/scenes.hpp"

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

// The judgement is shared across variants (check_run reuses the clean verdict of a run
// recorded with the same answers, leaves and tests): a broken variant among correct ones
// must still be caught, and each variant's tally must be what it is when checked alone.
template <class V>
std::vector<Tally> alone(const std::vector<Triangle>& triangles, std::span<const Ray> rays) {
    const Checker<VariantList<V>> checker(triangles);
    std::vector<Tally> tallies(rays.size());
    for (std::size_t i = 0; i < rays.size(); ++i) checker.check_ray(rays[i], tallies[i]);
    return tallies;
}

TEST(TeethShared, BrokenVariantsAmongCorrectOnesAreCaught) {
    // The broken ones: a wrong answer (early exit: D), and right answers from leaves that
    // do not cover the segment (unwidened split distances: SC, PC).
    using testkit::teeth::EarlyExit, testkit::teeth::UnwidenedSplit;
    using List = VariantList<RecursiveDirection, EarlyExit, Sequential, UnwidenedSplit, RecursiveDirection2v>;
    const std::vector<Triangle> triangles = testkit::random_soup(11, 400);
    const Checker<List> checker(triangles);
    ASSERT_TRUE(checker.built());
    const std::vector<Ray> rays = testkit::mixed_rays(5, checker.scene().tree(), triangles, 3000);
    std::vector<std::vector<Tally>> shared(List::size, std::vector<Tally>(rays.size()));
    for (std::size_t i = 0; i < rays.size(); ++i) {
        std::vector<Tally> each(List::size);
        checker.check_ray_each(rays[i], each);
        for (std::size_t v = 0; v < List::size; ++v) shared[v][i] = each[v];
    }
    const std::vector<Tally> by_itself[] = {alone<RecursiveDirection>(triangles, rays),
                                            alone<EarlyExit>(triangles, rays), alone<Sequential>(triangles, rays),
                                            alone<UnwidenedSplit>(triangles, rays),
                                            alone<RecursiveDirection2v>(triangles, rays)};
    std::uint64_t violations[List::size] = {};
    for (std::size_t v = 0; v < List::size; ++v)
        for (std::size_t i = 0; i < rays.size(); ++i) {
            const Tally &a = shared[v][i], &b = by_itself[v][i];
            ASSERT_EQ(a.checked, b.checked) << "variant " << v << " ray " << i;
            ASSERT_EQ(a.violated, b.violated) << "variant " << v << " ray " << i;
            ASSERT_EQ(a.d_exemptions, b.d_exemptions) << "variant " << v << " ray " << i;
            violations[v] += a.total_violations();
        }
    EXPECT_EQ(violations[0] + violations[2] + violations[4], 0u);
    EXPECT_GT(violations[1], 0u) << "broken-early-exit was not caught among correct variants";
    EXPECT_GT(violations[3], 0u) << "broken-unwidened-split was not caught among correct variants";
    std::printf(
        "among three correct variants on %zu rays: broken-early-exit %llu violations, "
        "broken-unwidened-split %llu\n",
        rays.size(), static_cast<unsigned long long>(violations[1]), static_cast<unsigned long long>(violations[3]));
}

}  // namespace
}  // namespace kdtrav::verify
