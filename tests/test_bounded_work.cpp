// SPDX-License-Identifier: Apache-2.0
// Bounded work per ray (docs/robustness.md, section 10): on the firmware target scene
// (firmware/target_cases.hpp) no valid ray makes any tree-walking variant enter more than 10
// times the mean number of nodes of the scene's own rays. The rays checked are the target
// scene's and a generated set of adversarial ones: direction components that are subnormal,
// tiny normal or huge, one, two or three of them, origins on split planes with such a
// component along the split axis, tmax finite or infinite.
//
// Not covered, and reported instead (printed, docs/robustness.md section 10 says why): rays
// whose every nonzero direction component lies outside the fast range [2^-100, 2^100]. Their
// split distances are proven but, for a scene of ordinary size, mostly beyond FLT_MAX, where
// float ray parameters cannot order cells.
//
// Node counts, not times: the bound is a property of the code. Agreement of the answers is
// the other suites' (test_variants_*: brute force, verify/: the exact oracle).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "kdtrav/build.hpp"
#include "kdtrav/observer.hpp"
#include "kdtrav/registry.hpp"
#include "kdtrav/trace.hpp"
#include "target_cases.hpp"
#include "testkit/describe.hpp"
#include "testkit/rng.hpp"
#include "testkit/variant_types.hpp"

namespace kdtrav {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr double kWorstOverMean = 10.0;

struct TargetScene {
    std::vector<Triangle> triangles;
    std::vector<std::byte> memory;
    BuildResult built;
    std::vector<Ray> rays;  // the target scene's valid rays

    TargetScene() : triangles(fw::kMaxTriangles) {
        triangles.resize(fw::make_scene(triangles));
        memory.resize(required_bytes(triangles.size()));
        built = build(std::span<const Triangle>(triangles), memory);
        std::vector<Ray> all(fw::kMaxRays);
        all.resize(fw::make_rays(built.tree, all));
        for (const Ray& r : all)
            if (is_well_formed(r)) rays.push_back(r);
    }
};

const TargetScene& target_scene() {
    static const TargetScene scene;
    return scene;
}

// A direction component of an extreme magnitude: subnormal (down to the smallest, 2^-149),
// normal but below 2^-100, or above 2^100, with either sign.
float extreme_component(testkit::Rng& rng) {
    const float sign = rng.chance(50) ? 1.0f : -1.0f;
    switch (rng.between(0, 3)) {
        case 0: return sign * std::ldexp(1.0f, -rng.between(127, 149));
        case 1: return sign * std::ldexp(static_cast<float>(rng.between(1, 1 << 20)), -rng.between(127, 149));
        case 2: return sign * std::ldexp(1.0f, -rng.between(101, 126));
        default: return sign * std::ldexp(1.0f + rng.uniform(0.0f, 1.0f), rng.between(101, 127));
    }
}

// Adversarial rays: origins in and around the scene box (a quarter of them on a split
// plane of the tree), one, two or three extreme components, the others ordinary or +-0.
std::vector<Ray> adversarial_rays(const TreeView& tree, int count) {
    testkit::Rng rng(9);
    std::vector<Ray> rays;
    const Box& b = tree.bounds;
    while (static_cast<int>(rays.size()) < count) {
        Ray r;
        for (int a = 0; a < 3; ++a) {
            const float extent = b.hi[a] - b.lo[a];
            r.org[a] = rng.uniform(b.lo[a] - 0.25f * extent, b.hi[a] + 0.25f * extent);
            r.dir[a] = rng.chance(20) ? rng.signed_zero() : rng.uniform(-1.0f, 1.0f);
        }
        const int extreme = rng.between(1, 3);
        const int first = rng.between(0, 2);
        for (int k = 0; k < extreme; ++k) r.dir[(first + k) % 3] = extreme_component(rng);
        if (rng.chance(25)) {  // the origin on a split plane, an extreme component along it
            const Node node =
                tree.nodes[static_cast<std::uint32_t>(rng.between(0, static_cast<int>(tree.nodes.size()) - 1))];
            if (!node.is_leaf()) {
                r.org[node.axis()] = node.split();
                r.dir[node.axis()] = extreme_component(rng);
            }
        }
        r.tmax = rng.chance(50) ? kInf : rng.uniform(0.0f, 20.0f);
        if (is_well_formed(r)) rays.push_back(r);
    }
    return rays;
}

// Whether some nonzero direction component lies in the fast range (limits.hpp).
bool has_fast_component(const Ray& r) {
    for (int a = 0; a < 3; ++a) {
        const float m = std::fabs(r.dir[a]);
        if (m >= kMinTrustedDirection && m <= kMaxTrustedDirection) return true;
    }
    return false;
}

template <class V>
class BoundedWork : public ::testing::Test {};
TYPED_TEST_SUITE(BoundedWork, testkit::GTestTypes<Variants>::type, testkit::VariantTestName);

TYPED_TEST(BoundedWork, NoRayEntersMoreThanTenTimesTheMeanNodes) {
    using V = TypeParam;
    if constexpr (std::is_same_v<V, BruteForce>) {
        GTEST_SKIP() << "brute-force enters no node";
    } else {
        const TargetScene& scene = target_scene();
        ASSERT_EQ(scene.built.status, Status::ok);
        const TreeView& tree = scene.built.tree;
        const auto p = testkit::prepared<V>(tree);
        const std::span<const Triangle> tris(scene.triangles);
        auto steps = [&](const Ray& r) {
            TraversalStats stats;
            trace<V>(p.data, tris, r, stats);
            return stats.steps();
        };
        double total = 0;
        for (const Ray& r : scene.rays) total += static_cast<double>(steps(r));
        const double mean = total / static_cast<double>(scene.rays.size());
        struct Worst {
            std::uint64_t steps = 0;
            Ray ray;
            std::size_t rays = 0;
        } bounded, outside;
        auto measure = [&](const Ray& r) {
            Worst& w = has_fast_component(r) ? bounded : outside;
            const std::uint64_t s = steps(r);
            ++w.rays;
            if (s > w.steps) w.steps = s, w.ray = r;
        };
        for (const Ray& r : scene.rays) measure(r);
        for (const Ray& r : adversarial_rays(tree, 3000)) measure(r);
        std::printf(
            "%s: %zu target rays, mean %.2f nodes (tree: %zu); worst of %zu rays %llu (%.1fx the mean); "
            "worst of %zu rays with no component in the fast range %llu (%.1fx)\n",
            V::name, scene.rays.size(), mean, tree.nodes.size(), bounded.rays,
            static_cast<unsigned long long>(bounded.steps), static_cast<double>(bounded.steps) / mean, outside.rays,
            static_cast<unsigned long long>(outside.steps), static_cast<double>(outside.steps) / mean);
        EXPECT_LE(static_cast<double>(bounded.steps), kWorstOverMean * mean) << testkit::describe(bounded.ray);
    }
}

}  // namespace
}  // namespace kdtrav
