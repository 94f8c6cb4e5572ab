// SPDX-License-Identifier: Apache-2.0
// The user-facing calls (trace.hpp, mesh.hpp, build.hpp): the one-call forms answer what
// the spelled-out forms answer, an indexed mesh builds the same tree as its soup and
// traces the same hits, preparation reports its memory and its failures, check_ray
// names the rays every variant misses, and the generated variant names are right.
#include <gtest/gtest.h>

#include <cstring>
#include <type_traits>
#include <vector>

#include "kdtrav/kdtrav.hpp"
#include "testkit/describe.hpp"
#include "testkit/rays.hpp"
#include "testkit/reference.hpp"
#include "testkit/scenes.hpp"
#include "testkit/trees.hpp"
#include "tree_image.hpp"

namespace kdtrav {
namespace {

using testkit::same_hit;

TEST(Api, IndexedMeshBuildsTheSameTreeAndTracesTheSameHits) {
    const testkit::TestTree soup = testkit::build_test_tree(testkit::dyadic_grid_scene(7, 300));
    ASSERT_TRUE(soup.ok());
    const support::IndexedSoup indexed = support::index_soup(soup.triangles);
    ASSERT_LT(indexed.vertices.size(), 3 * soup.triangles.size()) << "the grid scene shares vertices";
    for (const SplitMethod method : {SplitMethod::sweep, SplitMethod::binned}) {
        BuildConfig config;
        config.method = method;
        std::vector<std::byte> a(required_bytes(soup.triangles.size(), config));
        std::vector<std::byte> b(a.size());
        const BuildResult from_soup = build(soup.triangles, a, config);
        const BuildResult from_mesh = build(indexed.mesh(), b, config);
        ASSERT_EQ(from_soup.status, Status::ok);
        ASSERT_EQ(from_mesh.status, Status::ok);
        ASSERT_EQ(from_soup.bytes_used, from_mesh.bytes_used);
        EXPECT_EQ(std::memcmp(a.data(), b.data(), from_soup.bytes_used), 0) << "the same nodes and references";
        for (const Ray& ray : testkit::mixed_rays(3, from_mesh.tree, soup.triangles, 400)) {
            const Hit want = trace(from_soup.tree, soup.triangles, ray);
            EXPECT_TRUE(same_hit(trace(from_mesh.tree, indexed.mesh(), ray), want)) << testkit::describe(ray);
            EXPECT_EQ(occluded(from_mesh.tree, indexed.mesh(), ray), want.found()) << testkit::describe(ray);
        }
    }
}

TEST(Api, IndexOutOfRangeIsRefusedWithItsTriangle) {
    const std::vector<Vec3> vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    const std::vector<IndexTriple> triangles = {{0, 1, 2}, {0, 1, 2}, {2, 3, 0}};
    std::vector<std::byte> memory(required_bytes(triangles.size()));
    const BuildResult r = build(IndexedMesh{vertices, triangles}, memory);
    EXPECT_EQ(r.status, Status::invalid_triangle);
    EXPECT_EQ(r.bad_triangle, 2u);
    EXPECT_EQ(r.reason, InvalidTriangle::index_out_of_range);
    EXPECT_TRUE(r.tree.empty());
}

// The one-call form is DefaultVariant with a NullObserver; every spelled-out form of the
// same query gives the same bits, and the observer sees the work.
TEST(Api, OneCallFormsAgreeWithEverySpelling) {
    const testkit::TestTree t = testkit::build_test_tree(testkit::random_soup(5, 400));
    ASSERT_TRUE(t.ok());
    const Prepared<DefaultVariant> p = prepare<DefaultVariant>(t.tree());
    ASSERT_TRUE(p.ok());
    const TriangleIntersector intersector{std::span<const Triangle>(t.triangles)};
    for (const Ray& ray : testkit::mixed_rays(9, t.tree(), t.triangles, 300)) {
        const Hit want = trace<DefaultVariant>(p.data, t.triangles, ray);
        TraversalStats stats;
        EXPECT_TRUE(same_hit(trace(t.tree(), t.triangles, ray), want));
        EXPECT_TRUE(same_hit(trace(t.tree(), t.triangles, ray, stats), want));
        EXPECT_TRUE(same_hit(trace<DefaultVariant>(p.data, intersector, ray), want));
        EXPECT_TRUE(same_hit(trace<DefaultVariant, Query::closest_hit>(p.data, t.triangles, ray, stats), want));
        if (want.found()) {
            EXPECT_GE(stats.steps(), 2u) << "the observer saw the work of both calls";
        }
        const Hit any = trace<Query::any_hit>(t.tree(), t.triangles, ray);
        EXPECT_EQ(any.found(), want.found());
        EXPECT_EQ(occluded(t.tree(), t.triangles, ray), want.found());
        EXPECT_EQ(occluded<DefaultVariant>(p.data, intersector, ray), want.found());
    }
}

TEST(Api, PrepareReportsMemoryAndShortfalls) {
    const testkit::TestTree t = testkit::build_test_tree(testkit::box_scene(2, 20));
    ASSERT_TRUE(t.ok());
    const std::size_t bytes = aux_bytes<Ropes>(t.tree());
    ASSERT_GT(bytes, 0u);
    EXPECT_EQ(aux_bytes<RecursiveDirection>(t.tree()), 0u);
    alignas(8) static std::byte memory[1 << 20];
    ASSERT_LE(bytes, sizeof(memory));
    EXPECT_EQ(prepare<Ropes>(t.tree(), std::span(memory, bytes - 1)).status, Status::arena_too_small);
    EXPECT_EQ(prepare<Ropes>(t.tree()).status, Status::arena_too_small) << "no memory given";
    const Prepared<Ropes> ropes = prepare<Ropes>(t.tree(), std::span(memory, bytes));
    ASSERT_TRUE(ropes.ok());
    for (const Ray& ray : testkit::mixed_rays(4, t.tree(), t.triangles, 200))
        EXPECT_TRUE(same_hit(trace<Ropes>(ropes.data, t.triangles, ray), trace(t.tree(), t.triangles, ray)))
            << testkit::describe(ray);
}

// A tree deeper than the default variant's stack, which build() never makes: the
// preparation refuses it and the one-call form answers a miss instead of overflowing.
TEST(Api, TooDeepATreeIsRefusedNotOverflowed) {
    const testkit::TestTree t = testkit::build_test_tree(testkit::random_soup(6, 50));
    ASSERT_TRUE(t.ok());
    TreeView deep = t.tree();
    deep.depth = kMaxTreeDepth + 1;
    EXPECT_EQ(prepare<DefaultVariant>(deep).status, Status::stack_too_small);
    const Ray ray{{0, 0, -100}, {0, 0, 1}};
    const Hit h = trace(deep, t.triangles, ray);
    EXPECT_FALSE(h.found());
    EXPECT_EQ(h.t, ray.tmax);
}

TEST(Api, CheckRayNamesExactlyTheMalformedRays) {
    for (const Ray& ray : testkit::malformed_rays())
        EXPECT_EQ(check_ray(ray), Status::invalid_ray) << testkit::describe(ray);
    testkit::Rng rng(3);
    for (const Ray& ray : testkit::random_rays(rng, Box{{-1, -1, -1}, {1, 1, 1}}, 200))
        EXPECT_EQ(check_ray(ray), Status::ok) << testkit::describe(ray);
    EXPECT_STREQ(status_name(Status::invalid_ray), "invalid ray");
}

// A user's own primitives: the intersector sees the ray the traversal traces, whatever
// the caller does with its own copy.
TEST(Api, UserIntersectorGetsTheTracedRay) {
    const testkit::TestTree t = testkit::build_test_tree(testkit::random_soup(8, 100));
    ASSERT_TRUE(t.ok());
    struct Witness {
        Ray* seen;
        auto for_ray(const Ray& ray) const {
            *seen = ray;
            return [](std::uint32_t, float, Hit&) { return false; };
        }
    };
    Ray seen{};
    const Ray ray{{0.5f, 0.25f, -20}, {0.01f, 0.02f, 1}, 0.5f, 90.0f};
    EXPECT_FALSE(trace(t.tree(), Witness{&seen}, ray).found());
    EXPECT_EQ(std::memcmp(&seen, &ray, sizeof(Ray)), 0);
}

// The per-ray test skips a primitive it has just tested (leaf_intersector.hpp) and
// nothing else: every new primitive is tested, primitive 0 included, whatever the order.
TEST(Api, TriangleIntersectorSkipsOnlyRepeats) {
    constexpr std::uint32_t n = TriangleIntersector<std::span<const Triangle>>::kRecentTests + 2;
    std::vector<Triangle> stack;  // triangle i crosses the z axis at z = i + 1
    for (std::uint32_t i = 0; i < n; ++i) {
        const float z = static_cast<float>(i + 1);
        stack.push_back({{-1, -1, z}, {1, -1, z}, {0, 1, z}});
    }
    const Ray ray{{0, 0, 0}, {0, 0, 1}, 0.0f, 100.0f};
    auto first = TriangleIntersector(std::span<const Triangle>(stack)).for_ray(ray);
    Hit best = detail::initial_hit(ray);
    ASSERT_TRUE(first(0, ray.tmin, best));
    EXPECT_EQ(best.prim, 0u);
    EXPECT_FALSE(first(0, ray.tmin, best));  // the repeat
    EXPECT_EQ(best.prim, 0u);
    auto far_to_near = TriangleIntersector(std::span<const Triangle>(stack)).for_ray(ray);
    best = detail::initial_hit(ray);
    for (std::uint32_t i = n; i-- > 0;) {
        EXPECT_TRUE(far_to_near(i, ray.tmin, best)) << "primitive " << i;
        EXPECT_EQ(best.prim, i);
        EXPECT_EQ(best.t, static_cast<float>(i + 1));
    }
}

// An owning container is read through the soup's view, never copied into the
// intersector (or into every per-ray test).
static_assert(!TriangleMesh<std::vector<Triangle>>);
static_assert(std::is_same_v<decltype(TriangleIntersector(std::vector<Triangle>{})),
                             TriangleIntersector<std::span<const Triangle>>>);

TEST(Api, GeneratedVariantNames) {
    EXPECT_STREQ(ShortStackRestart::name, "short-stack-restart");
    EXPECT_STREQ(ShortStackRestartT<1>::name, "short-stack-restart-1");
    EXPECT_STREQ(ShortStackPushdownT<8>::name, "short-stack-pushdown-8");
    EXPECT_STREQ(StackSpillingT<12>::name, "stack-spilling-12");
    EXPECT_STREQ(StackSpillingT<100>::name, "stack-spilling-100");
    EXPECT_STREQ(StackSpilling::name, "stack-spilling");
}

}  // namespace
}  // namespace kdtrav
