// SPDX-License-Identifier: Apache-2.0
// Bounded queries (budget.hpp, docs/bounded_queries.md), for every registered variant: with
// random budgets a query either completes, with status ok and the unbounded answer bit for
// bit, or reports budget_exhausted having tested at most budget.tests primitives and entered
// at most budget.steps + budget_step_slack(tree) nodes, and its hit is then a genuine hit of
// the float test (or a miss). A budget that covers the unbounded query's work never runs
// out. Rays: the firmware target scene's (firmware/target_cases.hpp), closest and any hit.
// Also: the unbounded work stays within max_steps and max_tests.
#include <gtest/gtest.h>

#include <vector>

#include "kdtrav/build.hpp"
#include "kdtrav/observer.hpp"
#include "kdtrav/registry.hpp"
#include "kdtrav/trace.hpp"
#include "target_cases.hpp"
#include "testkit/describe.hpp"
#include "testkit/reference.hpp"
#include "testkit/rng.hpp"
#include "testkit/variant_types.hpp"

namespace kdtrav {
namespace {

struct TargetScene {
    std::vector<Triangle> triangles;
    std::vector<std::byte> memory;
    BuildResult built;
    std::vector<Ray> rays;

    TargetScene() : triangles(fw::kMaxTriangles) {
        triangles.resize(fw::make_scene(triangles));
        memory.resize(required_bytes(triangles.size()));
        built = build(std::span<const Triangle>(triangles), memory);
        rays.resize(fw::kMaxRays);
        rays.resize(fw::make_rays(built.tree, rays));
    }
};

const TargetScene& target_scene() {
    static const TargetScene scene;
    return scene;
}

// A budget drawn around the unbounded work: often short of it, sometimes above.
std::uint32_t around(testkit::Rng& rng, std::uint64_t used) {
    if (rng.chance(10)) return UINT32_MAX;
    return static_cast<std::uint32_t>(rng.between(0, static_cast<int>(2 * used + 2)));
}

template <class V>
class BoundedQuery : public ::testing::Test {};
TYPED_TEST_SUITE(BoundedQuery, testkit::GTestTypes<Variants>::type, testkit::VariantTestName);

template <class V, Query Q>
void check_bounded(const TargetScene& scene, std::uint32_t seed, int& exhausted, int& completed) {
    const TreeView& tree = scene.built.tree;
    const auto p = testkit::prepared<V>(tree);
    const std::span<const Triangle> tris(scene.triangles);
    testkit::Rng rng(seed);
    for (const Ray& r : scene.rays) {
        TraversalStats free_stats;
        const Hit unbounded = trace<V, Q>(p.data, tris, r, free_stats);
        ASSERT_LE(free_stats.steps(), V::max_steps(p.data)) << testkit::describe(r);
        ASSERT_LE(free_stats.primitive_tests, V::max_tests(p.data)) << testkit::describe(r);
        for (int k = 0; k < 4; ++k) {
            const Budget budget{around(rng, free_stats.steps()), around(rng, free_stats.primitive_tests)};
            TraversalStats stats;
            const BoundedHit b = trace<V, Q>(p.data, tris, r, budget, stats);
            const std::string what = testkit::describe(r) + " budget " + std::to_string(budget.steps) + " steps, " +
                                     std::to_string(budget.tests) + " tests; used " + std::to_string(stats.steps()) +
                                     ", " + std::to_string(stats.primitive_tests);
            if (b.status == Status::ok) {
                ++completed;
                EXPECT_TRUE(testkit::same_hit(b.hit, unbounded)) << what;
                continue;
            }
            ASSERT_EQ(b.status, Status::budget_exhausted) << what;
            ++exhausted;
            EXPECT_TRUE(budget.steps < free_stats.steps() || budget.tests < free_stats.primitive_tests)
                << "ran out although the budget covers the unbounded work: " << what;
            EXPECT_LE(stats.primitive_tests, budget.tests) << what;
            EXPECT_LE(stats.steps(), std::uint64_t{budget.steps} + budget_step_slack(tree)) << what;
            if (b.hit.found()) {
                EXPECT_TRUE(testkit::same_hit(b.hit, testkit::triangle_hit(tris, b.hit.prim, r))) << what;
            } else {
                EXPECT_EQ(testkit::bits(b.hit.t), testkit::bits(r.tmax)) << what;
            }
        }
    }
}

TYPED_TEST(BoundedQuery, CompletesExactlyOrSaysItRanOut) {
    const TargetScene& scene = target_scene();
    ASSERT_EQ(scene.built.status, Status::ok);
    int exhausted = 0, completed = 0;
    check_bounded<TypeParam, Query::closest_hit>(scene, 3, exhausted, completed);
    check_bounded<TypeParam, Query::any_hit>(scene, 4, exhausted, completed);
    // Both outcomes occur, or the test would not test them.
    EXPECT_GT(exhausted, 100);
    EXPECT_GT(completed, 100);
}

// The one-call forms: the default variant with a budget, trace and occluded.
TEST(BoundedQueryApi, OneCallForms) {
    const TargetScene& scene = target_scene();
    const std::span<const Triangle> tris(scene.triangles);
    const Ray& r = scene.rays.front();  // a camera ray into the scene: it hits
    const Hit free = trace(scene.built.tree, tris, r);
    ASSERT_TRUE(free.found());
    const BoundedHit ok = trace(scene.built.tree, tris, r, Budget{});
    EXPECT_EQ(ok.status, Status::ok);
    EXPECT_TRUE(testkit::same_hit(ok.hit, free));
    const BoundedHit none = trace(scene.built.tree, tris, r, Budget{.steps = 0, .tests = 0});
    EXPECT_EQ(none.status, Status::budget_exhausted);
    EXPECT_FALSE(none.hit.found());
    EXPECT_EQ(occluded(scene.built.tree, tris, r, Budget{}).status, Status::ok);
    EXPECT_TRUE(occluded(scene.built.tree, tris, r, Budget{}).hit.found());
    EXPECT_EQ(occluded(scene.built.tree, tris, r, Budget{.steps = UINT32_MAX, .tests = 0}).status,
              Status::budget_exhausted);
}

}  // namespace
}  // namespace kdtrav
