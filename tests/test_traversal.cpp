// SPDX-License-Identifier: Apache-2.0
// Every registered variant against brute force (docs/contract.md, property D, and
// T: step and stack bounds). The suites are typed tests over kdtrav::Variants, so a
// variant added to the registry is tested here without touching this file.
//
// Agreement is exact: same t bits, same primitive, same barycentrics for closest hits;
// for any-hit queries, found iff brute force found, and the reported hit a real hit of
// that primitive inside [tmin, tmax]. No tolerance: a mismatch is either a bug or the
// property-D exception (the float triangle test reporting a hit whose exact point lies
// outside the segment), and each one must be investigated, not absorbed.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "kdtrav/kdtrav.hpp"
#include "mesh.hpp"   // support::bounds_of
#include "scene.hpp"  // support::PreparedVariant
#include "testkit/broken_variants.hpp"
#include "testkit/describe.hpp"
#include "testkit/rays.hpp"
#include "testkit/reference.hpp"
#include "testkit/scenes.hpp"
#include "testkit/trees.hpp"
#include "testkit/variant_types.hpp"

namespace kdtrav {

using namespace kdtrav::detail;
namespace {

using support::PreparedVariant;
using testkit::bits;
using testkit::brute_force;
using testkit::describe;
using testkit::HandNode;
using testkit::hex;
using testkit::same_bits;
using testkit::same_hit;

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr std::size_t kRaysPerScene = 3000;

// A tree to test on, with its rays and the brute-force answers. The owner keeps the
// triangles and the memory the view points into.
struct Case {
    std::string name;
    std::shared_ptr<const void> owner;
    std::span<const Triangle> triangles;
    TreeView tree;
    std::vector<Ray> rays;
    std::vector<Hit> expected;  // brute-force closest hits
};

Case make_case(std::string name, std::shared_ptr<const void> owner, std::span<const Triangle> tris,
               const TreeView& tree, std::vector<Ray> rays) {
    Case c{std::move(name), std::move(owner), tris, tree, std::move(rays), {}};
    c.expected.reserve(c.rays.size());
    for (const Ray& r : c.rays) c.expected.push_back(brute_force(tris, r));
    return c;
}

Case built_case(const std::string& name, std::vector<Triangle> tris, const BuildConfig& config, std::uint32_t seed,
                std::size_t ray_count) {
    auto t = std::make_shared<testkit::TestTree>(testkit::build_test_tree(std::move(tris), config));
    EXPECT_TRUE(t->ok()) << name;
    std::vector<Ray> rays = testkit::mixed_rays(seed, t->tree(), t->triangles, ray_count);
    const TreeView view = t->tree();
    const std::span<const Triangle> span = t->triangles;
    return make_case(name, t, span, view, std::move(rays));
}

// The standard scenes with the default build, a few with a deep build (cheap traversal
// steps: many small, empty and thin cells), and a few with the binned builder.
const std::vector<Case>& standard_cases() {
    static const std::vector<Case> cases = [] {
        std::vector<Case> out;
        std::uint32_t seed = 1000;
        for (testkit::NamedScene& s : testkit::standard_scenes()) {
            const bool deep = s.name.rfind("dyadic", 0) == 0 || s.name == "boxes_25" || s.name == "coplanar_stack" ||
                              s.name == "flat_z0" || s.name == "degenerate";
            if (deep) {
                BuildConfig config;
                config.traversal_cost = 1.0f;
                out.push_back(built_case(s.name + "/deep", s.triangles, config, seed++, kRaysPerScene / 2));
            }
            if (s.name == "soup_250" || s.name == "boxes_25" || s.name == "dyadic_coarse" || s.name == "flat_z0") {
                BuildConfig config;
                config.method = SplitMethod::binned;
                config.bins = s.name == "dyadic_coarse" ? 4 : 32;
                config.traversal_cost = 4.0f;
                out.push_back(built_case(s.name + "/binned", s.triangles, config, seed++, kRaysPerScene / 2));
            }
            out.push_back(built_case(s.name, std::move(s.triangles), BuildConfig{}, seed++, kRaysPerScene));
        }
        return out;
    }();
    return cases;
}

// Hand-built trees (testkit::make_hand_tree references every triangle whose bounding box
// touches a leaf's closed cell). The scene lives in [0, 4]^3; the interesting planes
// are x = 2 (a flat cell [2, 2] is made there twice over) and the scene box faces.
std::vector<Triangle> hand_scene() {
    std::vector<Triangle> t = {
        {{2, 0, 0}, {2, 4, 0}, {2, 0, 4}},                 // in the plane x = 2
        {{2, 4, 4}, {2, 0, 4}, {2, 4, 0}},                 // in the plane x = 2
        {{1, 1, 1}, {3, 1, 1}, {2, 3, 3}},                 // crossing x = 2
        {{0, 2, 0}, {2, 2, 2}, {0, 2, 4}},                 // touching x = 2 along an edge, from the left
        {{2, 1, 3}, {4, 1, 3}, {4, 3, 3}},                 // touching x = 2 in a vertex, from the right
        {{0, 0, 0}, {0, 4, 0}, {0, 0, 4}},                 // on the face x = 0
        {{4, 4, 4}, {4, 0, 4}, {4, 4, 0}},                 // on the face x = 4
        {{0, 0, 0}, {4, 0, 0}, {4, 0, 4}},                 // on the face y = 0
        {{0, 4, 4}, {4, 4, 0}, {4, 4, 4}},                 // on the face y = 4
        {{0.5f, 0.5f, 4}, {3.5f, 0.5f, 4}, {2, 3.5f, 4}},  // on the face z = 4
        {{1, 2, 2}, {3, 2, 2}, {2, 2, 1}},                 // in the plane y = 2
        {{2, 2, 2}, {2, 2, 2}, {2, 2, 2}},                 // a point on x = 2
    };
    for (const Triangle& x : testkit::dyadic_grid_scene(55, 40, 2, 2))
        t.push_back({x.v0 + Vec3{2, 2, 2}, x.v1 + Vec3{2, 2, 2}, x.v2 + Vec3{2, 2, 2}});
    return t;
}

struct HandShape {
    const char* name;
    std::vector<HandNode> preorder;
};

std::vector<HandShape> hand_shapes() {
    using H = HandNode;
    const H leaf = H::make_leaf();
    return {
        // x = 2, then x = 2 again in the right child: a flat right-left cell [2, 2].
        {"flat_cell_right", {H::inner(0, 2), leaf, H::inner(0, 2), leaf, leaf}},
        // x = 2, then x = 2 again in the left child: a flat left-right cell [2, 2].
        {"flat_cell_left", {H::inner(0, 2), H::inner(0, 2), leaf, leaf, leaf}},
        // Both: flat cells on both sides of the root plane, further split in y and z.
        {"flat_cells_both",
         {H::inner(0, 2), H::inner(0, 2), leaf, H::inner(1, 2), leaf, leaf, H::inner(0, 2), H::inner(2, 2), leaf, leaf,
          leaf}},
        // Splits on the scene box faces: flat cells at x = 0 and x = 4, y = 0 and z = 4.
        {"splits_on_faces",
         {H::inner(0, 0), leaf, H::inner(0, 4), H::inner(1, 0), leaf, H::inner(2, 4), leaf, leaf, leaf}},
        // The same face split repeated down a chain, and a flat cell inside a flat cell.
        {"repeated_face_and_nested_flat",
         {H::inner(0, 4), H::inner(0, 4), H::inner(1, 2), H::inner(1, 2), leaf, leaf, leaf, leaf, leaf}},
        // Every axis split at 2, a flat cell in each.
        {"flat_in_every_axis",
         {H::inner(0, 2), H::inner(1, 2), H::inner(2, 2), leaf, H::inner(2, 2), leaf, leaf, leaf, H::inner(1, 2), leaf,
          H::inner(1, 2), leaf, leaf}},
        // A single leaf, and a tree deeper than it is wide.
        {"single_leaf", {leaf}},
        {"chain",
         {H::inner(0, 1), leaf, H::inner(1, 1), leaf, H::inner(2, 1), leaf, H::inner(0, 3), H::inner(1, 3), leaf, leaf,
          leaf}},
    };
}

// Rays for the hand-built trees: random ones, and many running inside the flat cells
// and the special planes, along axes and not.
std::vector<Ray> hand_rays(const testkit::HandTree& t, std::uint32_t seed) {
    testkit::Rng rng(seed);
    std::vector<Ray> rays = testkit::mixed_rays(seed, t.view, t.triangles, 1500);
    const float planes[] = {0.0f, 1.0f, 2.0f, 3.0f, 4.0f};
    for (int i = 0; i < 1500; ++i) {
        Ray r;
        const int axis = rng.between(0, 2);
        r.org = {rng.uniform(-1, 5), rng.uniform(-1, 5), rng.uniform(-1, 5)};
        if (rng.chance(50)) r.org = {rng.grid(-1, 5, 2), rng.grid(-1, 5, 2), rng.grid(-1, 5, 2)};
        r.org[axis] = planes[rng.below(5)];
        r.dir = {rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)};
        if (rng.chance(40))
            r.dir = {static_cast<float>(rng.between(-2, 2)), static_cast<float>(rng.between(-2, 2)),
                     static_cast<float>(rng.between(-2, 2))};
        r.dir[axis] = rng.chance(50) ? 0.0f : -0.0f;  // inside the plane (and the flat cell)
        if (rng.chance(30)) r.dir[(axis + 1 + rng.below(2)) % 3] = rng.chance(50) ? 0.0f : -0.0f;
        if (r.dir == Vec3{}) r.dir[(axis + 1) % 3] = rng.chance(50) ? 1.0f : -1.0f;
        if (rng.chance(25)) r.tmin = rng.uniform(0, 2);
        if (rng.chance(25)) r.tmax = r.tmin + rng.uniform(0, 4);
        rays.push_back(r);
    }
    return rays;
}

const std::vector<Case>& hand_cases() {
    static const std::vector<Case> cases = [] {
        std::vector<Case> out;
        std::uint32_t seed = 5000;
        for (const HandShape& shape : hand_shapes()) {
            std::vector<Triangle> tris = hand_scene();
            const Box bounds = support::bounds_of(tris);
            auto t =
                std::make_shared<testkit::HandTree>(testkit::make_hand_tree(std::move(tris), bounds, shape.preorder));
            std::vector<Ray> rays = hand_rays(*t, seed++);
            const TreeView view = t->view;
            const std::span<const Triangle> span = t->triangles;
            out.push_back(make_case(shape.name, t, span, view, std::move(rays)));
        }
        return out;
    }();
    return cases;
}

// What comparing a variant with brute force on one case found.
struct Disagreements {
    std::uint64_t mismatches = 0;        // property D (exact agreement)
    std::uint64_t bound_violations = 0;  // property T (steps, stack)
    std::uint64_t hits = 0;              // brute-force hits among the rays
    std::vector<std::string> messages;   // the first few, with reproducers
};

// Runs both queries of variant V on every ray of a case and compares with brute force.
template <class V>
Disagreements find_disagreements(const Case& c, std::size_t max_messages = 8) {
    Disagreements d;
    PreparedVariant<V> prepared(c.tree);
    if (prepared.status != Status::ok) {
        ++d.mismatches;
        d.messages.push_back(std::string("prepare failed: ") + status_name(prepared.status));
        return d;
    }
    const std::uint64_t step_bound = V::max_steps(prepared.data);
    const std::uint64_t test_bound = V::max_tests(prepared.data);
    auto report = [&](std::uint64_t& counter, std::size_t i, const std::string& what) {
        ++counter;
        if (d.messages.size() < max_messages)
            d.messages.push_back(std::string(V::name) + " on " + c.name + ", ray " + std::to_string(i) + ": " + what +
                                 "\n  ray: " + describe(c.rays[i]));
    };
    for (std::size_t i = 0; i < c.rays.size(); ++i) {
        const Ray& ray = c.rays[i];
        const Hit& expected = c.expected[i];
        d.hits += expected.found();

        TraversalStats closest_stats;
        const Hit closest = kdtrav::trace<V, Query::closest_hit>(prepared.data, c.triangles, ray, closest_stats);
        if (!same_hit(closest, expected))
            report(d.mismatches, i, "closest hit " + describe(closest) + ", brute force " + describe(expected));

        TraversalStats any_stats;
        const Hit any = kdtrav::trace<V, Query::any_hit>(prepared.data, c.triangles, ray, any_stats);
        if (any.found() != expected.found()) {
            report(d.mismatches, i, "any hit " + describe(any) + ", brute force closest " + describe(expected));
        } else if (any.found()) {
            // A real hit of that primitive inside [tmin, tmax], with its own t and barycentrics.
            const bool real =
                any.prim < c.triangles.size() && same_hit(testkit::triangle_hit(c.triangles, any.prim, ray), any);
            if (!real) report(d.mismatches, i, "any hit " + describe(any) + " is not a hit of that primitive");
        } else if (!same_bits(any.t, ray.tmax)) {
            report(d.mismatches, i, "any-hit miss with t " + hex(any.t) + " instead of tmax");
        }

        for (const TraversalStats* s : {&closest_stats, &any_stats}) {
            if (s->steps() > step_bound)
                report(d.bound_violations, i,
                       "took " + std::to_string(s->steps()) + " steps, bound " + std::to_string(step_bound));
            if (s->primitive_tests > test_bound)
                report(d.bound_violations, i,
                       "made " + std::to_string(s->primitive_tests) + " tests, bound " + std::to_string(test_bound));
            if (s->stack_high_water > c.tree.depth)
                report(d.bound_violations, i,
                       "stack high water " + std::to_string(s->stack_high_water) + " > tree depth " +
                           std::to_string(c.tree.depth));
        }
    }
    return d;
}

template <class V>
void expect_agreement(const Case& c) {
    ASSERT_EQ(validate_tree(c.tree), Status::ok) << c.name;
    const Disagreements d = find_disagreements<V>(c);
    for (const std::string& m : d.messages) ADD_FAILURE() << m;
    EXPECT_EQ(d.mismatches, 0u) << V::name << " on " << c.name << " (" << c.rays.size() << " rays, " << d.hits
                                << " brute-force hits)";
    EXPECT_EQ(d.bound_violations, 0u) << V::name << " on " << c.name;
}

// ---------------------------------------------------------------------------------
// Typed suites over the registry.

template <class V>
class Traversal : public ::testing::Test {};
TYPED_TEST_SUITE(Traversal, testkit::GTestTypes<Variants>::type, testkit::VariantTestName);

TYPED_TEST(Traversal, AgreesWithBruteForceOnStandardScenes) {
    for (const Case& c : standard_cases()) expect_agreement<TypeParam>(c);
}

TYPED_TEST(Traversal, AgreesWithBruteForceOnHandBuiltTreesWithFlatCells) {
    for (const Case& c : hand_cases()) expect_agreement<TypeParam>(c);
}

TYPED_TEST(Traversal, MalformedRaysMiss) {
    using V = TypeParam;
    const Case soup = built_case("soup", testkit::random_soup(4, 250), BuildConfig{}, 1, 10);
    for (const Case* c : {&soup, &hand_cases()[0]}) {
        PreparedVariant<V> prepared(c->tree);
        ASSERT_EQ(prepared.status, Status::ok);
        for (const Ray& ray : testkit::malformed_rays()) {
            ASSERT_FALSE(is_well_formed(ray)) << describe(ray);
            for (int query = 0; query < 2; ++query) {
                TraversalStats stats;
                const Hit h = query == 0 ? kdtrav::trace<V, Query::closest_hit>(prepared.data, c->triangles, ray, stats)
                                         : kdtrav::trace<V, Query::any_hit>(prepared.data, c->triangles, ray, stats);
                EXPECT_EQ(h.prim, kNoHit) << V::name << " query " << query << ": " << describe(ray);
                EXPECT_EQ(bits(h.t), bits(ray.tmax)) << V::name << ": a miss reports tmax";
                EXPECT_LE(stats.steps(), V::max_steps(prepared.data));
            }
        }
    }
}

TYPED_TEST(Traversal, EmptySceneAlwaysMisses) {
    using V = TypeParam;
    const testkit::TestTree t = testkit::build_test_tree({});
    ASSERT_TRUE(t.ok());
    PreparedVariant<V> prepared(t.tree());
    ASSERT_EQ(prepared.status, Status::ok);
    testkit::Rng rng(3);
    std::vector<Ray> rays = testkit::random_rays(rng, Box{{-1, -1, -1}, {1, 1, 1}}, 200);
    rays.push_back({{0, 0, 0}, {1, 0, 0}, 0.0f, kInf});  // through the point the empty tree's box is
    rays.push_back({{0, 0, 0}, {-0.0f, 0.0f, 1.0f}, 0.0f, 0.0f});
    for (const Ray& ray : rays) {
        NullObserver observer;
        const Hit h = kdtrav::trace<V, Query::closest_hit>(prepared.data, t.triangles, ray, observer);
        EXPECT_FALSE(h.found()) << V::name << ": " << describe(ray);
        EXPECT_EQ(bits(h.t), bits(ray.tmax));
    }
}

// Rays with a single parameter: tmin == tmax, at and beside exact hits.
TYPED_TEST(Traversal, DegenerateIntervalsAgreeWithBruteForce) {
    using V = TypeParam;
    std::vector<Triangle> tris = testkit::dyadic_grid_scene(61, 100, 2, 4);
    auto t = std::make_shared<testkit::TestTree>(testkit::build_test_tree(tris));
    ASSERT_TRUE(t->ok());
    testkit::Rng rng(62);
    std::vector<Ray> rays;
    for (const Ray& r : testkit::vertex_rays(rng, t->tree().bounds, t->triangles, 1500)) {
        const Hit h = brute_force(t->triangles, r);
        if (!h.found()) continue;
        for (int k = -1; k <= 1; ++k) {
            Ray p = r;
            p.tmin = p.tmax = k == 0 ? h.t : std::nextafter(h.t, k < 0 ? 0.0f : kInf);
            rays.push_back(p);
            Ray q = r;  // the interval ends or starts exactly at the hit
            (k < 0 ? q.tmax : q.tmin) = h.t;
            rays.push_back(q);
        }
    }
    ASSERT_GT(rays.size(), 100u);
    const TreeView view = t->tree();
    const std::span<const Triangle> span = t->triangles;
    expect_agreement<V>(make_case("point_intervals", t, span, view, std::move(rays)));
}

// ---------------------------------------------------------------------------------
// W (docs/contract.md): a ray from inside a closed mesh never misses it.

Case sphere_case(const std::string& name, int n, float radius, Vec3 center, std::uint32_t seed) {
    std::vector<Triangle> mesh = testkit::closed_sphere(n, radius, center);
    auto t = std::make_shared<testkit::TestTree>(testkit::build_test_tree(std::move(mesh)));
    EXPECT_TRUE(t->ok()) << name;
    testkit::Rng rng(seed);
    std::vector<Ray> rays;
    const float inner = 0.4f * radius;
    for (int i = 0; i < 800; ++i) {
        Ray r;
        r.org = center + Vec3{rng.uniform(-inner, inner), rng.uniform(-inner, inner), rng.uniform(-inner, inner)};
        r.dir = {rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)};
        if (rng.chance(30)) r.dir[rng.between(0, 2)] = rng.chance(50) ? 0.0f : -0.0f;
        if (rng.chance(10)) r.dir[rng.between(0, 2)] = rng.chance(50) ? 0.0f : -0.0f;
        if (r.dir == Vec3{}) r.dir = {1, 0, 0};
        if (rng.chance(20)) r.tmin = rng.uniform(0, 0.1f) * radius;
        rays.push_back(r);
    }
    // From the centre exactly through vertices (every vertex is a lattice point's
    // projection; along the axes and the diagonals these are exact) and edge midpoints.
    for (const Triangle& tri : t->triangles) {
        rays.push_back({center, tri.v0 - center, 0.0f, kInf});
        rays.push_back({center, (tri.v0 + tri.v1) * 0.5f - center, 0.0f, kInf});
    }
    for (int a = 0; a < 3; ++a)
        for (float sign : {1.0f, -1.0f}) {
            Ray r{center, {0.0f, -0.0f, 0.0f}, 0.0f, kInf};
            r.dir[a] = sign;
            rays.push_back(r);
        }
    const TreeView view = t->tree();
    const std::span<const Triangle> span = t->triangles;
    return make_case(name, t, span, view, std::move(rays));
}

template <class V>
void expect_watertight(float radius, Vec3 center) {
    for (int n : {2, 4, 7}) {
        const Case c = sphere_case("sphere n=" + std::to_string(n) + " r=" + hex(radius), n, radius, center,
                                   static_cast<std::uint32_t>(n));
        std::uint64_t escapes = 0;
        for (std::size_t i = 0; i < c.rays.size(); ++i) {
            // A hit at t = +inf (accepted because tmax = +inf) is no hit on a mesh of
            // finite size either.
            const bool hit = c.expected[i].found() && std::isfinite(c.expected[i].t);
            if (!hit && escapes++ < 3)
                ADD_FAILURE() << c.name << ": brute force lets a ray escape the closed mesh: " << describe(c.rays[i])
                              << " -> " << describe(c.expected[i]);
        }
        EXPECT_EQ(escapes, 0u) << c.name;
        expect_agreement<V>(c);  // so the variant finds a hit for every one of them too
    }
}

TYPED_TEST(Traversal, WatertightClosedMeshes) {
    expect_watertight<TypeParam>(1.0f, {0, 0, 0});
    expect_watertight<TypeParam>(1.0f, {0.5f, -0.25f, 3.0f});
    expect_watertight<TypeParam>(0x1p20f, {0x1p21f, 0, -0x1p19f});
    expect_watertight<TypeParam>(0x1p-20f, {0, 0x1p-19f, 0});
    expect_watertight<TypeParam>(0x1p40f, {0, 0, 0});
    expect_watertight<TypeParam>(0x1p-40f, {0, 0, 0});
}

// Found failing, fixed in the library: intersect() in triangle.hpp used to compute the
// edge functions (products of two coordinate differences) and scaled_t (products of
// three) in float. Beyond about 2^42.7 scaled_t overflowed to +inf (the ray missed);
// beyond about 2^64 the edge functions overflowed too; below about 2^-50 t underflowed
// to 0, and below about 2^-63 the edge functions did, so every ray missed. It now
// evaluates them in double after the float shear. The contract (docs/contract.md)
// covers triangles 1e-30 and 1e30 in size; the builder accepts coordinates up to 2^100.
TYPED_TEST(Traversal, Regression_WatertightAtExtremeScales) {
    expect_watertight<TypeParam>(1e30f, {0, 0, 0});
    expect_watertight<TypeParam>(1e-30f, {0, 0, 0});
    expect_watertight<TypeParam>(0x1p45f, {0, 0, 0});
    expect_watertight<TypeParam>(0x1p-55f, {0, 0, 0});
}

// The documented answer for a hit no float can report (docs/robustness.md section 9): a
// square at z = 2^100 seen along +z with direction 2^-40 is hit at exactly t = 2^140 >
// FLT_MAX, and every variant answers a miss at tmax, for both queries. With direction
// 2^-27 the hit is at t = 2^127, below FLT_MAX, and must be found: the boundary case.
TYPED_TEST(Traversal, HitBeyondFloatMaxIsAMiss) {
    using V = TypeParam;
    const float z = 0x1p100f, s = 0x1p99f;
    const testkit::TestTree t = testkit::build_test_tree(
        {Triangle{{-s, -s, z}, {s, -s, z}, {s, s, z}}, Triangle{{-s, -s, z}, {s, s, z}, {-s, s, z}}});
    ASSERT_TRUE(t.ok());
    PreparedVariant<V> prepared(t.tree());
    ASSERT_EQ(prepared.status, Status::ok);
    for (const float dz : {0x1p-40f, 0x1p-27f}) {
        const Ray ray{{0x1p-3f, 0x1p-4f, 0}, {0, 0, dz}, 0.0f, kInf};
        const bool reportable = dz == 0x1p-27f;
        for (int query = 0; query < 2; ++query) {
            NullObserver observer;
            const Hit h = query == 0 ? kdtrav::trace<V, Query::closest_hit>(prepared.data, t.triangles, ray, observer)
                                     : kdtrav::trace<V, Query::any_hit>(prepared.data, t.triangles, ray, observer);
            EXPECT_EQ(h.found(), reportable) << V::name << " query " << query << ": " << describe(ray);
            EXPECT_EQ(bits(h.t), bits(reportable ? 0x1p127f : kInf)) << V::name << " query " << query;
        }
    }
}

// Found by AgreesWithBruteForceOnStandardScenes (scene boxes_25/deep, ray 1233): the
// builder's gap-end candidates put a split plane at x = 2^-149, next to a box face in
// x = 0, and a ray lying in that split plane runs parallel to the face at distance
// 2^-149. In intersect() the edge functions round to (-0, -0, 2^-149), which passes the
// sign test; det = 2^-149, 1 / det = +inf, and a "hit" is reported at t = +inf with
// u = NaN (accepted because tmax = +inf). Brute force returns it; the tree variants,
// which never reach the triangle's cells, return a miss. Fixed in a6f03d9: intersect()
// now rejects t = +inf.
const Triangle kFaceAtZero{{0.0f, -0x1.3p+2f, 0x1.3p+2f}, {0.0f, -0x1.3p+2f, 0x1.6p+2f}, {0.0f, -0x1.1p+2f, 0x1.6p+2f}};
const Ray kParallelAtSubnormalDistance{
    {0x1p-149f, -0x1.300002p+2f, 0x1.49431p+2f}, {0.0f, 0x1.90281p-2f, 0x1.619f98p-2f}, 0x1.55a9d4p+5f, kInf};

TEST(TriangleTest, Regression_NoHitAtInfinityFromASubnormalDeterminant) {
    for (const float tmin : {kParallelAtSubnormalDistance.tmin, 0.0f}) {
        Ray ray = kParallelAtSubnormalDistance;
        ray.tmin = tmin;
        const TriangleHit h = intersect(TrianglePrecomputed(ray), kFaceAtZero, ray.tmin, ray.tmax);
        // The ray is parallel to the triangle's plane and off it: no hit. (Any reported
        // hit must at least have a finite t and barycentrics.)
        EXPECT_FALSE(h.hit) << "t=" << hex(h.t) << " u=" << hex(h.u) << " v=" << hex(h.v);
        if (h.hit) {
            EXPECT_TRUE(std::isfinite(h.t));
            EXPECT_TRUE(std::isfinite(h.u) && std::isfinite(h.v));
        }
    }
}

TYPED_TEST(Traversal, Regression_ParallelRayAtSubnormalDistanceFromAFace) {
    auto t = std::make_shared<testkit::TestTree>(testkit::build_test_tree(testkit::box_scene(6, 25)));
    ASSERT_TRUE(t->ok());
    std::vector<Ray> rays{kParallelAtSubnormalDistance};
    rays.push_back(kParallelAtSubnormalDistance);
    rays.back().tmin = 0.0f;
    const TreeView view = t->tree();
    const std::span<const Triangle> span = t->triangles;
    expect_agreement<TypeParam>(make_case("boxes_25, ray in x = 2^-149", t, span, view, std::move(rays)));
}

TEST(TriangleTest, Regression_HitDistanceOverflowsAt2To43) {
    // A wall at x = 1e13 in front of a ray from the origin: the exact hit is at t = 1e13
    // (x = t); scaled_t overflows, intersect() computes t = +inf and rejects it (before
    // commit a6f03d9 it reported a hit at t = +inf).
    const float m = 1e13f;
    const Triangle wall{{m, -m, -m}, {m, m, -m}, {m, 0, m}};
    const Ray ray{{0, 0, 0}, {1.0f, 0.1f, 0.05f}, 0.0f, kInf};
    const TriangleHit h = intersect(TrianglePrecomputed(ray), wall, ray.tmin, ray.tmax);
    ASSERT_TRUE(h.hit);
    EXPECT_TRUE(std::isfinite(h.t)) << hex(h.t);
    EXPECT_LE(std::abs(h.t - m), m * 1e-5f) << hex(h.t);
}

TEST(TriangleTest, Regression_HitDistanceUnderflowsAt1e_19) {
    // The same wall at x = 1e-19: intersect() reports a hit at t = 0 (exact t = 1e-19),
    // so with tmin = 1e-20 the ray misses the wall.
    const float m = 1e-19f;
    const Triangle wall{{m, -m, -m}, {m, m, -m}, {m, 0, m}};
    const Ray ray{{0, 0, 0}, {1.0f, 0.1f, 0.05f}, 1e-20f, kInf};
    const TriangleHit h = intersect(TrianglePrecomputed(ray), wall, ray.tmin, ray.tmax);
    ASSERT_TRUE(h.hit);
    EXPECT_LE(std::abs(h.t - m), m * 1e-5f) << hex(h.t);
}

// Found by fuzz_differential (EX, a false miss), fixed in the library: a direction whose
// dominant component is subnormal (2^-133) makes sz = fl(1 / d_kz) infinite, so the
// sheared formula gave t = inf (or NaN) and rejected a crossing at t = 1.36e28, a finite
// float. The reciprocal is now taken in double there. The fuzzer's input is kept as
// fuzz/corpus/fuzz_differential/subnormal-dominant-direction.
TEST(TriangleTest, Regression_SubnormalDominantDirectionComponent) {
    const Triangle tri{{-0x1.8p-40f, -0x1.cp-40f, 0x1p-41f}, {0x1.8p-40f, 0x1p-39f, 0x1.393ecep+44f},
                       {0x1p-40f, -0x1p-42f, -0x1.cp-40f}};
    const Ray ray{{-0x1.4p-40f, -0x1p-40f, 0x1.8p-41f}, {0x1.750cp-134f, 0.0f, 0.0f}, 0.0f, kInf};
    const TriangleHit h = intersect(TrianglePrecomputed(ray), tri, ray.tmin, ray.tmax);
    ASSERT_TRUE(h.hit);
    EXPECT_LE(std::abs(h.t / 1.3592400153232532e+28f - 1.0f), 1e-5f) << hex(h.t);
}

// A float sign * m * 2^e with a random 24-bit mantissa m in [1, 2) and e in [lo, hi]; for
// e < -126 the value is a subnormal (the mantissa rounded to its grid by ldexp).
float random_float(testkit::Rng& rng, int lo, int hi) {
    const float m = 1.0f + static_cast<float>(rng.below(1u << 23)) * 0x1p-23f;
    const float x = std::ldexp(m, rng.between(lo, hi));
    return rng.chance(50) ? -x : x;
}

// The widened split distance (detail/float_bounds.hpp, docs/robustness.md section 2)
// contains the exact (plane - org) / dir. Exact reference in x87 long double (64-bit
// mantissa): plane and org are drawn within 2^38 of each other's magnitude, so plane - org
// is exact there, and t_lo * dir is a product of two floats, exact too. The draws cover
// the fast reciprocal and the division (tiny, subnormal, huge components), split distances
// that underflow to subnormals (plane - org tiny, dir huge) and that overflow to infinity
// (dir tiny), and planes through the origin. Cutting the relative widening to 2^-24 (k/8), or dropping the
// absolute part (the planted bugs of the commit that added this test), fails here.
TEST(SplitDistance, WideningContainsTheExactDistance) {
    static_assert(std::numeric_limits<long double>::digits >= 64, "needs x87 extended precision");
    testkit::Rng rng(11);
    const int n = 2000000;
    int underflows = 0, overflows = 0;
    for (int i = 0; i < n; ++i) {
        const int e_org = rng.between(-149, 99);
        const float org = rng.chance(5) ? 0.0f : random_float(rng, e_org, e_org);
        const int e_plane = std::clamp(e_org + rng.between(-38, 38), -126, 99);
        const float plane = rng.chance(3) ? org : random_float(rng, e_plane, e_plane);
        const int regime = rng.between(0, 3);  // fast, tiny, subnormal, huge component
        const float dir = regime == 0   ? random_float(rng, -100, 99)
                          : regime == 1 ? random_float(rng, -126, -101)
                          : regime == 2 ? random_float(rng, -149, -127)
                                        : random_float(rng, 100, 127);
        const RayPrecomputed pre(Ray{{org, 0.0f, 0.0f}, {dir, 1.0f, 1.0f}});
        const float t = pre.distance_to_plane(0, plane);
        const TInterval w = widen_split_distance(t);
        const long double x = static_cast<long double>(plane) - static_cast<long double>(org);  // exact
        const long double lo = static_cast<long double>(w.lo) * dir, hi = static_cast<long double>(w.hi) * dir;
        underflows += t != 0.0f && std::abs(t) < std::numeric_limits<float>::min();
        overflows += std::abs(t) == kInf;
        ASSERT_TRUE(dir > 0 ? (lo <= x && x <= hi) : (hi <= x && x <= lo))
            << "org=" << hex(org) << " plane=" << hex(plane) << " dir=" << hex(dir) << ": t=" << hex(t) << " in ["
            << hex(w.lo) << ", " << hex(w.hi) << "]";
    }
    EXPECT_GT(underflows, n / 100) << "draws should reach subnormal split distances";
    EXPECT_GT(overflows, n / 100) << "draws should reach overflowing split distances";
}

// The special values keep the classification of detail/split_crossing.hpp: NaN at both
// ends; +inf (dir == 0 with the plane ahead, or an overflow) a finite lower end within
// 2^-20 of FLT_MAX (8 ulps below it), so that only a segment reaching that far visits the far side; -inf the
// mirror image; no NaN from a number however large.
TEST(SplitDistance, SpecialValues) {
    constexpr float nan = std::numeric_limits<float>::quiet_NaN(), max = std::numeric_limits<float>::max();
    const TInterval n = widen_split_distance(nan);
    EXPECT_TRUE(n.lo != n.lo && n.hi != n.hi);
    const TInterval p = widen_split_distance(kInf), m = widen_split_distance(-kInf);
    EXPECT_TRUE(p.lo < max && p.lo >= max * (1.0f - 0x1p-20f) && p.hi == kInf) << hex(p.lo);
    EXPECT_TRUE(m.lo == -kInf && m.hi == -p.lo) << hex(m.hi);
    for (const float t : {max, -max, 0.0f, -0.0f, 0x1p-149f, -0x1p-149f}) {
        const TInterval w = widen_split_distance(t);
        EXPECT_TRUE(w.lo <= t && t <= w.hi && w.lo == w.lo && w.hi == w.hi) << hex(t);
    }
    EXPECT_EQ(widen_split_distance(max).hi, kInf);
    EXPECT_EQ(widen_split_distance(-max).lo, -kInf);
    EXPECT_TRUE(widen_split_distance(0.0f).lo < 0.0f && widen_split_distance(0.0f).hi > 0.0f);
}

// TwoValueEntries recovers an entry distance from an exit: widen_down(t_hi, kRecoverEntry)
// must not exceed t_lo for any number t, and widen_down must be nondecreasing
// (detail/stack_entries.hpp). Every float of many binades near the ends of the range,
// subnormals, zeros and infinities included, and random ones in between.
TEST(SplitDistance, RecoveredEntryIsNoLaterThanTheLowerEnd) {
    std::vector<float> ts{0.0f, -0.0f, kInf, -kInf};
    for (std::uint32_t b = 0; b < 1u << 16; ++b) {  // the smallest subnormals and the largest floats
        ts.push_back(std::bit_cast<float>(b));
        ts.push_back(std::bit_cast<float>(0x7F7FFFFFu - b));
    }
    testkit::Rng rng(12);
    for (int i = 0; i < 1000000; ++i) ts.push_back(std::bit_cast<float>(rng.bits() & 0x7FFFFFFFu));
    const std::size_t positives = ts.size();
    for (std::size_t i = 0; i < positives; ++i) ts.push_back(-ts[i]);
    for (const float t : ts) {
        if (t != t) continue;
        const TInterval w = widen_split_distance(t);
        ASSERT_LE(widen_down(w.hi, kRecoverEntry), w.lo) << "t=" << hex(t);
        const float next = std::nextafter(t, kInf);
        ASSERT_LE(widen_down(t, kRecoverEntry), widen_down(next, kRecoverEntry)) << "t=" << hex(t);
    }
}

// The float filter of the triangle test (detail/edge_side.hpp) must make exactly the
// exact path's decisions: a filter that is never certain sends every test through
// exact_side, and the hits must be the same, on the hazards that put exact edge values at
// zero or near it (rays through vertices and along edges, grid scenes, degenerate
// triangles), at scales spanning the filter's range. (tests/test_exact_predicates.cpp
// checks the filter against rationals near its bound, which bites harder.)
struct NeverCertainFilter {
    static constexpr float first_order = std::numeric_limits<float>::infinity();
    static constexpr float second_order = std::numeric_limits<float>::infinity();
};

TEST(TriangleTest, FloatFilterMakesTheExactPathsDecisions) {
    constexpr float kMaxFloat = std::numeric_limits<float>::max();
    const std::vector<Triangle> scenes[] = {testkit::dyadic_grid_scene(3, 60), testkit::box_scene(4, 6),
                                            testkit::degenerate_scene(5, 40), testkit::random_soup(6, 60),
                                            testkit::flat_scene(7, 40)};
    std::uint64_t compared = 0, hits = 0, uncertain = 0;
    for (const std::vector<Triangle>& base : scenes) {
        for (const float scale : {0x1p-60f, 1.0f, 0x1p+40f}) {
            std::vector<Triangle> tris = base;
            for (Triangle& t : tris) t = {t.v0 * scale, t.v1 * scale, t.v2 * scale};
            const Box box = support::bounds_of(tris);
            testkit::Rng rng(11);
            std::vector<Ray> rays = testkit::vertex_rays(rng, box, tris, 150);
            for (const Ray& r : testkit::edge_rays(rng, tris, 150)) rays.push_back(r);
            for (const Ray& r : testkit::aimed_rays(rng, box, tris, 100)) rays.push_back(r);
            for (const Ray& r : testkit::axis_aligned_rays(rng, box, tris, 100)) rays.push_back(r);
            for (const Ray& ray : rays) {
                const TrianglePrecomputed pre(ray);
                for (const Triangle& tri : tris) {
                    // The decision for the whole line: t differs in its last bits between
                    // the two paths' formulas, so a segment's ends could tell them apart.
                    const TriangleHit f = intersect(pre, tri, -kInf, kMaxFloat);
                    const TriangleHit e = intersect<NeverCertainFilter>(pre, tri, -kInf, kMaxFloat);
                    ++compared;
                    hits += e.hit;
                    uncertain += f.exact_path;
                    ASSERT_EQ(f.hit, e.hit) << describe(ray) << " scale " << hex(scale) << ": filtered " << f.hit
                                            << " t=" << hex(f.t) << ", exact " << e.hit << " t=" << hex(e.t);
                }
            }
        }
    }
    std::printf("%llu tests, %llu hits, %llu left the float path\n", static_cast<unsigned long long>(compared),
                static_cast<unsigned long long>(hits), static_cast<unsigned long long>(uncertain));
    EXPECT_GT(hits, compared / 100) << "the rays should hit often enough to test the hit path too";
}

// ---------------------------------------------------------------------------------
// Named hazard rays: the classic failure cases written out by hand, on every hand-built
// tree shape, so that a regression in one of them is reported by name. (No traversal
// counterexample has been found in the registered variants; a future one belongs here,
// with its scene and its ray in hex floats.)

struct NamedRay {
    const char* name;
    Ray ray;
};

const NamedRay kHazardRays[] = {
    // Inside the plane x = 2, which holds two scene triangles and the flat cells.
    {"in_plane_x2_along_y", {{2.0f, -1.0f, 2.0f}, {0.0f, 1.0f, 0.0f}, 0.0f, kInf}},
    {"in_plane_x2_negative_zero", {{2.0f, 5.0f, 1.5f}, {-0.0f, -1.0f, 0.5f}, 0.0f, kInf}},
    {"in_plane_x2_finite_interval", {{2.0f, 0.5f, -1.0f}, {-0.0f, 0.0f, 1.0f}, 1.0f, 4.0f}},
    // Origin on the plane x = 2, leaving it to either side.
    {"origin_on_plane_leaving_right", {{2.0f, 1.5f, 1.5f}, {1.0f, 0.25f, 0.0f}, 0.0f, kInf}},
    {"origin_on_plane_leaving_left", {{2.0f, 1.5f, 1.5f}, {-1.0f, 0.25f, -0.0f}, 0.0f, kInf}},
    // Along the x axis through the vertex (2, 2, 2) shared by three triangles, and
    // through the edge x = 2 of the triangle touching the plane from the left.
    {"through_shared_vertex", {{-1.0f, 2.0f, 2.0f}, {3.0f, 0.0f, 0.0f}, 0.0f, kInf}},
    {"along_touching_edge", {{-1.0f, 2.0f, 1.0f}, {1.0f, 0.0f, 1.0f}, 0.0f, kInf}},
    // In the scene box faces x = 0 and z = 4, and along the box edge x = 0, y = 0.
    {"in_face_x0", {{0.0f, -1.0f, 1.0f}, {0.0f, 1.0f, 0.5f}, 0.0f, kInf}},
    {"in_face_z4", {{1.0f, 1.0f, 4.0f}, {1.0f, 0.5f, -0.0f}, 0.0f, kInf}},
    {"along_box_edge", {{0.0f, 0.0f, -1.0f}, {0.0f, -0.0f, 1.0f}, 0.0f, kInf}},
    // Intervals ending or starting exactly at the plane x = 2 (t = 1).
    {"tmax_at_plane", {{1.0f, 1.5f, 2.5f}, {1.0f, 0.0f, 0.0f}, 0.0f, 1.0f}},
    {"tmin_at_plane", {{1.0f, 1.5f, 2.5f}, {1.0f, 0.0f, 0.0f}, 1.0f, kInf}},
    {"point_interval_at_plane", {{1.0f, 1.5f, 2.5f}, {1.0f, 0.0f, 0.0f}, 1.0f, 1.0f}},
};

TYPED_TEST(Traversal, NamedHazardRays) {
    using V = TypeParam;
    for (const HandShape& shape : hand_shapes()) {
        std::vector<Triangle> tris = hand_scene();
        const Box bounds = support::bounds_of(tris);
        auto t = std::make_shared<testkit::HandTree>(testkit::make_hand_tree(std::move(tris), bounds, shape.preorder));
        for (const NamedRay& named : kHazardRays) {
            const TreeView view = t->view;
            const std::span<const Triangle> span = t->triangles;
            expect_agreement<V>(make_case(std::string(named.name) + " on " + shape.name, t, span, view, {named.ray}));
        }
    }
}

// The generators really produce the hazards they promise (so the suites above test
// what they claim to).
TEST(TraversalGenerators, ProduceTheAdvertisedCoincidences) {
    std::size_t zero = 0, negzero = 0, tmin_positive = 0, finite_tmax = 0, on_split = 0, in_split = 0, total = 0,
                hits = 0;
    for (const Case& k : standard_cases()) {
        std::vector<std::pair<int, float>> splits;
        for (const Node& n : k.tree.nodes)
            if (!n.is_leaf()) splits.push_back({n.axis(), n.split()});
        for (std::size_t i = 0; i < k.rays.size(); ++i) {
            const Ray& r = k.rays[i];
            ++total;
            hits += k.expected[i].found();
            bool has_zero = false, has_negzero = false;
            for (int a = 0; a < 3; ++a) {
                has_zero |= bits(r.dir[a]) == 0u;
                has_negzero |= bits(r.dir[a]) == 0x80000000u;
            }
            zero += has_zero;
            negzero += has_negzero;
            tmin_positive += r.tmin > 0.0f;
            finite_tmax += r.tmax < kInf;
            bool on = false, in = false;
            for (const auto& [axis, split] : splits)
                if (r.org[axis] == split) {
                    on = true;
                    in |= r.dir[axis] == 0.0f;
                }
            on_split += on;
            in_split += in;
            ASSERT_TRUE(is_well_formed(r)) << k.name << " ray " << i << ": " << describe(r);
        }
    }
    EXPECT_GT(zero, total / 20);
    EXPECT_GT(negzero, total / 20);
    EXPECT_GT(tmin_positive, total / 10);
    EXPECT_GT(finite_tmax, total / 10);
    EXPECT_GT(on_split, total / 10);
    EXPECT_GT(in_split, total / 40);
    EXPECT_GT(hits, total / 4);
    std::printf(
        "generated %zu rays: %zu with a +0 and %zu with a -0 component, %zu tmin > 0, %zu finite tmax, "
        "%zu origins on a split plane (%zu in it), %zu brute-force hits\n",
        total, zero, negzero, tmin_positive, finite_tmax, on_split, in_split, hits);
}

// ---------------------------------------------------------------------------------
// Teeth (docs/verification.md): the deliberately broken variants of the test kit
// (testkit/broken_variants.hpp) must be caught by the suites above, and the control,
// the teeth's harness with every policy correct, must agree everywhere.

template <class V>
std::uint64_t count_caught(std::string& summary) {
    std::uint64_t total = 0;
    summary += V::name;
    summary += ":";
    for (const std::vector<Case>* cases : {&standard_cases(), &hand_cases()})
        for (const Case& c : *cases) {
            const std::uint64_t n = find_disagreements<V>(c, 0).mismatches;
            if (n > 0) summary += " " + c.name + "=" + std::to_string(n);
            total += n;
        }
    summary += "\n";
    return total;
}

template <class Broken>
void expect_caught(std::string& summary) {
    EXPECT_GT(count_caught<Broken>(summary), 0u) << Broken::name << " was not caught";
}

TEST(TraversalTeeth, BrokenVariantsAreCaught) {
    std::string summary;
    EXPECT_EQ(count_caught<testkit::teeth::CorrectThroughHarness>(summary), 0u) << summary;
    [&]<class... Broken>(VariantList<Broken...>) {
        (expect_caught<Broken>(summary), ...);
    }(testkit::teeth::BrokenVariants{});
    std::printf("%s", summary.c_str());
}

}  // namespace
}  // namespace kdtrav
