// SPDX-License-Identifier: Apache-2.0
// The stack-based variants at their weak spots (docs/variants/stack-based.md):
// recursive-origin (embedded origins), recursive-havran (points within rounding error of
// a plane), branchless (same visits as recursive-direction), and the two-value stack
// entries (recovered entry distances). Every result is compared with the test kit's brute
// force: the same primitive, t, u and v bits for closest hit, "found" iff found for any hit.
//
// The generic checks over the whole registry live in test_traversal.cpp; this file adds
// scenes and rays of its own on a 1/8 grid (from the test kit's Rng, so they are the
// same on every platform) and the weak-spot rays of these variants.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "kdtrav/build.hpp"
#include "kdtrav/leaf_intersector.hpp"
#include "kdtrav/observer.hpp"
#include "kdtrav/registry.hpp"
#include "kdtrav/trace.hpp"
#include "kdtrav/variants/branchless.hpp"
#include "kdtrav/variants/brute_force.hpp"
#include "kdtrav/variants/recursive_direction.hpp"
#include "kdtrav/variants/recursive_direction_2v.hpp"
#include "kdtrav/variants/recursive_havran.hpp"
#include "kdtrav/variants/recursive_origin.hpp"
#include "testkit/describe.hpp"
#include "testkit/rays.hpp"
#include "testkit/reference.hpp"
#include "testkit/rng.hpp"
#include "testkit/scenes.hpp"
#include "testkit/trees.hpp"
#include "testkit/variant_types.hpp"
#include "testkit/visit_log.hpp"

namespace kdtrav {

using namespace kdtrav::detail;
namespace {

using testkit::describe;
using testkit::HandNode;
using testkit::hex;
using testkit::NodeCell;
using testkit::prepared;
using testkit::Rng;
using testkit::TestTree;
using testkit::VisitLog;

constexpr float kInf = std::numeric_limits<float>::infinity();

// ---------------------------------------------------------------------------------------
// Scenes and trees. This file's scenes sit on a 1/8 grid, and its rays (below) on the same
// grid, so that split planes, vertices, origins and dyadic directions coincide: its own
// distributions, on which the step counts of WorkComparedWithRecursiveDirection are
// measured (the kit's random_rays and aimed_rays draw uniform values).

// Triangles with vertices on a 1/8 grid (split planes then pass through vertices and
// coincide across triangles), a quarter of them axis-aligned (flat cells), some long ones
// straddling many splits, some with fine-grained coordinates.
std::vector<Triangle> random_scene(std::uint32_t seed, int count, int extent = 8) {
    Rng rng(seed);
    std::vector<Triangle> tris;
    for (int i = 0; i < count; ++i) {
        const Vec3 c{rng.grid(-extent, extent, 8), rng.grid(-extent, extent, 8), rng.grid(-extent, extent, 8)};
        const int size = rng.chance(10) ? 8 * extent : 16;
        auto corner = [&] {
            if (rng.chance(20))
                return Vec3{c[0] + rng.uniform(-2.0f, 2.0f), c[1] + rng.uniform(-2.0f, 2.0f),
                            c[2] + rng.uniform(-2.0f, 2.0f)};
            return Vec3{c[0] + static_cast<float>(rng.between(-size, size)) / 8.0f,
                        c[1] + static_cast<float>(rng.between(-size, size)) / 8.0f,
                        c[2] + static_cast<float>(rng.between(-size, size)) / 8.0f};
        };
        Triangle t{corner(), corner(), corner()};
        if (rng.chance(25)) {  // lying in an axis plane
            const int a = rng.between(0, 2);
            t.v1[a] = t.v0[a];
            t.v2[a] = t.v0[a];
        }
        tris.push_back(t);
    }
    return tris;
}

TestTree build_tree(std::vector<Triangle> tris) {
    TestTree t = testkit::build_test_tree(std::move(tris));
    EXPECT_TRUE(t.ok());
    return t;
}

// A hand-written tree (testkit::make_hand_tree: leaves reference every triangle whose
// bounding box touches their closed cell), checked by validate_tree.
testkit::HandTree hand_tree(std::vector<Triangle> tris, const Box& bounds, const std::vector<HandNode>& preorder) {
    testkit::HandTree h = testkit::make_hand_tree(std::move(tris), bounds, preorder);
    EXPECT_EQ(validate_tree(h.view), Status::ok);
    return h;
}

// Preorder shorthands for the hand-written trees below.
constexpr auto inner = &HandNode::inner;
constexpr auto leaf = &HandNode::make_leaf;

// ---------------------------------------------------------------------------------------
// Rays.

// A direction component: dyadic, fine-grained, or a signed zero.
float direction_component(Rng& rng, std::uint32_t zero_percent) {
    if (rng.chance(zero_percent)) return rng.signed_zero();
    return rng.chance(50) ? rng.grid(-4, 4, 8) : rng.uniform(-1.0f, 1.0f);
}

Vec3 random_direction(Rng& rng, std::uint32_t zero_percent) {
    Vec3 d;
    do {
        d = {direction_component(rng, zero_percent), direction_component(rng, zero_percent),
             direction_component(rng, zero_percent)};
    } while (d[0] == 0.0f && d[1] == 0.0f && d[2] == 0.0f);
    return d;
}

// Per axis uniform in the box, or on one of its two faces.
Vec3 point_in(Rng& rng, const Box& b) {
    Vec3 p;
    for (int a = 0; a < 3; ++a)
        p[a] = rng.chance(50) ? rng.uniform(b.lo[a], b.hi[a]) : (rng.chance(50) ? b.lo[a] : b.hi[a]);
    return p;
}

Box enlarged(const Box& b, float factor) {
    Box e = b;
    for (int a = 0; a < 3; ++a) {
        const float m = (b.hi[a] - b.lo[a]) * factor + 1.0f;
        e.lo[a] -= m;
        e.hi[a] += m;
    }
    return e;
}

void randomize_interval(Rng& rng, Ray& r) {
    if (rng.chance(30)) r.tmin = rng.grid(0, 4, 8);
    if (rng.chance(40)) r.tmax = r.tmin + rng.grid(0, 16, 8);
}

// Origins in and around the scene, half of them on the 1/8 grid, random and grid
// directions, some with signed zeros.
std::vector<Ray> grid_rays(std::uint32_t seed, const Box& bounds, int count) {
    Rng rng(seed);
    const Box around = enlarged(bounds, 0.5f);
    std::vector<Ray> rays;
    for (int i = 0; i < count; ++i) {
        Ray r;
        for (int a = 0; a < 3; ++a)
            r.org[a] = rng.chance(50) ? rng.uniform(around.lo[a], around.hi[a]) : rng.grid(-8, 8, 8);
        r.dir = random_direction(rng, 15);
        randomize_interval(rng, r);
        rays.push_back(r);
    }
    return rays;
}

// Rays aimed at 1/8-grid barycentric points of triangles (most of them hit).
std::vector<Ray> grid_aimed_rays(std::uint32_t seed, const std::vector<Triangle>& tris, const Box& bounds, int count) {
    Rng rng(seed);
    const Box around = enlarged(bounds, 0.5f);
    std::vector<Ray> rays;
    for (int i = 0; i < count; ++i) {
        const Triangle& t = tris[rng.below(static_cast<std::uint32_t>(tris.size()))];
        const float u = rng.grid(0, 1, 8), v = rng.grid(0, 1, 8) * (1.0f - u);
        const Vec3 target = t.v0 + (t.v1 - t.v0) * u + (t.v2 - t.v0) * v;
        Ray r;
        r.org = point_in(rng, around);
        if (rng.chance(30)) r.org[rng.between(0, 2)] = target[rng.between(0, 2)];
        r.dir = target - r.org;
        if (r.dir[0] == 0.0f && r.dir[1] == 0.0f && r.dir[2] == 0.0f) continue;
        rays.push_back(r);
    }
    return rays;
}

// Origins exactly on the split plane of inner nodes, inside the node's cell; a quarter of
// them with dir[axis] = +0 or -0 (the ray lies in the plane), a quarter with a tiny nonzero
// dir[axis] (leaving the plane, on an axis whose split distances cannot be bounded), the
// others with zero or -0 components elsewhere too.
std::vector<Ray> origin_on_plane_rays(std::uint32_t seed, const TreeView& tree, int per_node, int max_nodes) {
    Rng rng(seed);
    std::vector<Ray> rays;
    const std::vector<NodeCell> cells = testkit::inner_cells(tree);
    const int nodes = static_cast<int>(cells.size()) < max_nodes ? static_cast<int>(cells.size()) : max_nodes;
    for (int n = 0; n < nodes; ++n) {
        const NodeCell& ic = cells[rng.below(static_cast<std::uint32_t>(cells.size()))];
        const Node node = tree.nodes[ic.index];
        for (int k = 0; k < per_node; ++k) {
            Ray r;
            r.org = point_in(rng, ic.cell);
            r.org[node.axis()] = node.split();
            r.dir = random_direction(rng, 20);
            const int choice = rng.between(0, 3);
            if (choice == 0) r.dir[node.axis()] = rng.signed_zero();
            // A nonzero component too small to invert (untrusted axis: split distances NaN).
            if (choice == 1)
                r.dir[node.axis()] = (rng.chance(50) ? 1.0f : -1.0f) * std::ldexp(1.0f, -rng.between(101, 149));
            if (r.dir[0] == 0.0f && r.dir[1] == 0.0f && r.dir[2] == 0.0f) r.dir[(node.axis() + 1) % 3] = 1.0f;
            if (rng.chance(30)) r.tmax = rng.grid(0, 8, 8);
            rays.push_back(r);
        }
    }
    return rays;
}

// Segments that start (tmin) or end (tmax) exactly on a split plane, or both (exit ==
// entry): P on the plane inside the cell, origin P - k d with k a power of two, so that
// o + k d == P exactly (checked in double, where every value involved is exact).
std::vector<Ray> endpoint_on_plane_rays(std::uint32_t seed, const TreeView& tree, int count) {
    Rng rng(seed);
    std::vector<Ray> rays;
    const std::vector<NodeCell> cells = testkit::inner_cells(tree);
    if (cells.empty()) return rays;
    while (static_cast<int>(rays.size()) < count) {
        const NodeCell& ic = cells[rng.below(static_cast<std::uint32_t>(cells.size()))];
        const Node node = tree.nodes[ic.index];
        Vec3 p = point_in(rng, ic.cell);
        p[node.axis()] = node.split();
        Vec3 d = random_direction(rng, 20);
        for (int a = 0; a < 3; ++a)
            if (d[a] != 0.0f) d[a] = rng.grid(-4, 4, 8);
        if (d[0] == 0.0f && d[1] == 0.0f && d[2] == 0.0f) d[node.axis()] = 0.5f;
        const float k = std::ldexp(1.0f, rng.between(-2, 3));
        Ray r;
        r.dir = d;
        bool exact = true;
        for (int a = 0; a < 3; ++a) {
            r.org[a] = p[a] - k * d[a];
            exact = exact && static_cast<double>(r.org[a]) + static_cast<double>(k) * d[a] == static_cast<double>(p[a]);
        }
        if (!exact) continue;
        switch (rng.between(0, 3)) {
            case 0: r.tmin = k; break;               // entry point on the plane
            case 1: r.tmax = k; break;               // exit point on the plane
            case 2: r.tmin = r.tmax = k; break;      // exit == entry, on the plane
            default: r.tmin = k; r.tmax = k + 1.0f;  // short segment from the plane
        }
        rays.push_back(r);
    }
    return rays;
}

// ---------------------------------------------------------------------------------------
// Running variants.

// Compares V with brute force on every ray; counts and reports disagreements. Also checks
// the step bound and the stack bound on the way.
template <class V>
void expect_agrees(const TreeView& tree, std::span<const Triangle> tris, const std::vector<Ray>& rays,
                   const char* what) {
    const auto p = prepared<V>(tree);
    int failures = 0;
    std::uint64_t hits = 0;
    for (const Ray& ray : rays) {
        NullObserver none;
        TraversalStats stats;
        const Hit expected = testkit::brute_force(tris, ray);
        const Hit got = trace<V, Query::closest_hit>(p.data, tris, ray, stats);
        const bool any_expected = testkit::brute_force(tris, ray, Query::any_hit).found();
        const bool any_got = trace<V, Query::any_hit>(p.data, tris, ray, none).found();
        hits += expected.found();
        const bool bounded = stats.steps() <= V::max_steps(p.data) && stats.stack_high_water <= tree.depth;
        if (!testkit::same_hit(expected, got) || any_expected != any_got || !bounded) {
            if (++failures <= 5)
                ADD_FAILURE() << V::name << " on " << what << ": " << describe(ray) << "\n  brute force "
                              << describe(expected) << ", variant " << describe(got) << "; any-hit " << any_expected
                              << " vs " << any_got << "; steps " << stats.steps() << " of " << V::max_steps(p.data);
        }
    }
    EXPECT_EQ(failures, 0) << V::name << " on " << what << " (" << rays.size() << " rays)";
    if (std::string(what).find("aimed") != std::string::npos) {
        EXPECT_GT(hits, rays.size() / 4) << what;
    }
}

// ---------------------------------------------------------------------------------------
// Typed tests: every stack-based variant of this file.

using RecursiveOrigin2v = RecursiveOriginT<kMaxTreeDepth, TwoValueEntries>;

template <class V>
class StackVariant : public ::testing::Test {};

using StackVariants = ::testing::Types<RecursiveOrigin, RecursiveOrigin2v, RecursiveHavran, Branchless, Branchless2v,
                                       RecursiveDirection2v>;
TYPED_TEST_SUITE(StackVariant, StackVariants, testkit::VariantTestName);

TYPED_TEST(StackVariant, RandomScenesAgreeWithBruteForce) {
    for (std::uint32_t seed = 1; seed <= 4; ++seed) {
        const TestTree t = build_tree(random_scene(seed, 150 * static_cast<int>(seed)));
        expect_agrees<TypeParam>(t.tree(), t.triangles, grid_rays(seed * 7, t.tree().bounds, 800), "random rays");
        expect_agrees<TypeParam>(t.tree(), t.triangles, grid_aimed_rays(seed * 11, t.triangles, t.tree().bounds, 800),
                                 "aimed rays");
    }
}

TYPED_TEST(StackVariant, OriginsOnSplitPlanes) {
    for (std::uint32_t seed = 1; seed <= 3; ++seed) {
        const TestTree t = build_tree(random_scene(seed + 20, 300));
        expect_agrees<TypeParam>(t.tree(), t.triangles, origin_on_plane_rays(seed, t.tree(), 6, 300),
                                 "origins on planes");
    }
}

TYPED_TEST(StackVariant, EndpointsOnSplitPlanes) {
    for (std::uint32_t seed = 1; seed <= 3; ++seed) {
        const TestTree t = build_tree(random_scene(seed + 40, 300));
        expect_agrees<TypeParam>(t.tree(), t.triangles, endpoint_on_plane_rays(seed, t.tree(), 1500),
                                 "segment ends on planes");
    }
}

// Axis-aligned rays with +0 and -0 in the other components, from grid origins: they run
// along split planes and through vertices and edges.
TYPED_TEST(StackVariant, ZeroAndNegativeZeroComponents) {
    const TestTree t = build_tree(random_scene(61, 400));
    Rng rng(5);
    std::vector<Ray> rays;
    for (int i = 0; i < 2000; ++i) {
        Ray r;
        r.org = {rng.grid(-9, 9, 8), rng.grid(-9, 9, 8), rng.grid(-9, 9, 8)};
        const int a = rng.between(0, 2);
        r.dir = {rng.signed_zero(), rng.signed_zero(), rng.signed_zero()};
        r.dir[a] = rng.chance(50) ? 1.0f : -1.0f;
        if (rng.chance(30)) r.dir[(a + 1) % 3] = rng.grid(-2, 2, 4);  // one zero component left
        randomize_interval(rng, r);
        rays.push_back(r);
    }
    expect_agrees<TypeParam>(t.tree(), t.triangles, rays, "signed-zero directions");
}

// Direction components outside [2^-100, 2^100] and origins beyond 2^100: the axis gets no
// culling (RayPrecomputed makes its split distances NaN), so both children are visited with
// the whole interval, and two-value entries must restart such far children from the root
// entry distance.
TYPED_TEST(StackVariant, UntrustedAxes) {
    const TestTree t = build_tree(random_scene(51, 300));
    Rng rng(8);
    std::vector<Ray> rays = origin_on_plane_rays(9, t.tree(), 4, 300);
    for (int i = 0; i < 1500; ++i) {
        Ray r;
        r.org = {rng.grid(-9, 9, 8), rng.grid(-9, 9, 8), rng.grid(-9, 9, 8)};
        r.dir = random_direction(rng, 10);
        const int a = rng.between(0, 2);
        const float sign = rng.chance(50) ? 1.0f : -1.0f;
        switch (rng.between(0, 2)) {
            case 0: r.dir[a] = sign * std::ldexp(1.0f, -rng.between(101, 149)); break;
            case 1: r.dir[a] = sign * std::ldexp(1.0f, rng.between(101, 120)); break;
            default:
                r.org[a] = sign * std::ldexp(1.0f, rng.between(101, 110));
                r.dir[a] = -sign * std::ldexp(1.0f, rng.between(95, 105));
        }
        randomize_interval(rng, r);
        if (rng.chance(50)) r.tmax = kInf;
        rays.push_back(r);
    }
    expect_agrees<TypeParam>(t.tree(), t.triangles, rays, "untrusted axes");
}

// Coordinates near 2^20, where an ulp is 1/8, the grid spacing: split distances and
// Havran's points are at their least precise, and computed points fall within their error of
// the planes everywhere.
TYPED_TEST(StackVariant, LargeOffsetScene) {
    const Vec3 offset{0x1p20f, -0x1p20f, 0x1p19f};
    const TestTree t = build_tree(testkit::translated(random_scene(71, 300), offset));
    std::vector<Ray> rays = grid_aimed_rays(3, t.triangles, t.tree().bounds, 1000);
    const std::vector<Ray> on_planes = origin_on_plane_rays(4, t.tree(), 4, 200);
    rays.insert(rays.end(), on_planes.begin(), on_planes.end());
    expect_agrees<TypeParam>(t.tree(), t.triangles, rays, "large offset (aimed and on planes)");
}

// Hand-built trees with flat cells: two (or three) splits at the same position, so a
// zero-thickness cell lies between them, holding the triangles lying in that plane.
std::vector<Triangle> flat_cell_triangles(std::uint32_t seed) {
    Rng rng(seed);
    std::vector<Triangle> tris;
    for (int i = 0; i < 60; ++i) {
        auto v = [&] { return Vec3{rng.grid(-4, 4, 4), rng.grid(-4, 4, 4), rng.grid(-4, 4, 4)}; };
        Triangle t{v(), v(), v()};
        const int kind = rng.between(0, 3);
        if (kind == 0) t.v0[0] = t.v1[0] = t.v2[0] = 0.0f;  // lying in x = 0
        if (kind == 1) t.v0[1] = t.v1[1] = t.v2[1] = 1.0f;  // lying in y = 1
        if (kind == 2) t.v0[0] = 0.0f;                      // touching x = 0 with a vertex
        tris.push_back(t);
    }
    return tris;
}

std::vector<std::vector<HandNode>> flat_cell_layouts() {
    return {
        // x = 0 twice on the left: left-right is the flat cell [0, 0].
        {inner(0, 0.0f), inner(0, 0.0f), leaf(), leaf(), inner(1, 1.0f), leaf(), leaf()},
        // x = 0 twice on the right: right-left is the flat cell.
        {inner(0, 0.0f), leaf(), inner(0, 0.0f), leaf(), inner(1, 1.0f), leaf(), leaf()},
        // three times, with y = 1 twice below: flat cells inside flat cells.
        {inner(0, 0.0f), inner(0, 0.0f), leaf(), inner(0, 0.0f), leaf(), inner(1, 1.0f), inner(1, 1.0f), leaf(), leaf(),
         leaf(), inner(1, 1.0f), leaf(), inner(1, 1.0f), leaf(), leaf()},
        // a split on the scene face: the left cell is flat at x = -4.
        {inner(0, -4.0f), leaf(), inner(2, 0.5f), inner(0, 0.0f), leaf(), leaf(), leaf()},
    };
}

std::vector<Ray> flat_cell_rays(std::uint32_t seed) {
    Rng rng(seed);
    std::vector<Ray> rays;
    for (int i = 0; i < 1500; ++i) {
        Ray r;
        r.org = {rng.grid(-6, 6, 4), rng.grid(-6, 6, 4), rng.grid(-6, 6, 4)};
        r.dir = random_direction(rng, 25);
        switch (rng.between(0, 4)) {
            case 0:  // in the flat cell's plane
                r.org[0] = 0.0f;
                r.dir[0] = rng.signed_zero();
                break;
            case 1:  // in y = 1
                r.org[1] = 1.0f;
                r.dir[1] = rng.signed_zero();
                break;
            case 2:  // crossing x = 0 at t = 1 exactly, the segment starting or ending there
                r.org[0] = rng.chance(50) ? -1.0f : 1.0f;
                r.dir[0] = -r.org[0];
                if (rng.chance(50))
                    r.tmin = 1.0f;
                else
                    r.tmax = 1.0f;
                break;
            case 3:  // starting on x = 0
                r.org[0] = 0.0f;
                break;
            default: randomize_interval(rng, r);
        }
        if (r.dir[0] == 0.0f && r.dir[1] == 0.0f && r.dir[2] == 0.0f) r.dir[2] = 1.0f;
        rays.push_back(r);
    }
    return rays;
}

TYPED_TEST(StackVariant, FlatCells) {
    const Box bounds{{-4.0f, -4.0f, -4.0f}, {4.0f, 4.0f, 4.0f}};
    std::uint32_t seed = 1;
    for (const std::vector<HandNode>& layout : flat_cell_layouts()) {
        const testkit::HandTree h = hand_tree(flat_cell_triangles(seed), bounds, layout);
        expect_agrees<TypeParam>(h.view, h.triangles, flat_cell_rays(seed + 100), "flat cells");
        ++seed;
    }
}

// Square walls lying in planes x = c, for c on and within a few ulps of the split planes
// x = 0 and x = +-2^-22, and short segments that begin and end within a few ulps of a wall
// (tmin and tmax from the computed distance to it): whether a wall is hit is decided in the
// last bits, where rounded split distances and rounded entry/exit points misclassify.
std::vector<float> sliver_planes() {
    std::vector<float> planes{0.0f, 0x1p-22f, -0x1p-22f};
    for (int k = 18; k <= 40; k += 2) {
        planes.push_back(std::ldexp(1.0f, -k));
        planes.push_back(-std::ldexp(1.0f, -k));
        planes.push_back(0x1p-22f + std::ldexp(1.0f, -k - 10));
        planes.push_back(0x1p-22f - std::ldexp(1.0f, -k - 10));
    }
    return planes;
}

testkit::HandTree sliver_tree() {
    std::vector<Triangle> tris;
    for (const float c : sliver_planes()) {
        tris.push_back({{c, -2.0f, -2.0f}, {c, 2.0f, -2.0f}, {c, 2.0f, 2.0f}});
        tris.push_back({{c, -2.0f, -2.0f}, {c, 2.0f, 2.0f}, {c, -2.0f, 2.0f}});
    }
    const Box bounds{{-2.0f, -2.0f, -2.0f}, {2.0f, 2.0f, 2.0f}};
    return hand_tree(tris, bounds,
                     {inner(0, 0.0f), inner(0, -0x1p-22f), leaf(), leaf(), inner(0, 0x1p-22f), leaf(), leaf()});
}

std::vector<Ray> sliver_rays(std::uint32_t seed, int count) {
    Rng rng(seed);
    const std::vector<float> planes = sliver_planes();
    std::vector<Ray> rays;
    while (static_cast<int>(rays.size()) < count) {
        Ray r;
        const float side = rng.chance(50) ? 1.0f : -1.0f;
        r.org = {side * rng.uniform(0.25f, 3.0f), rng.uniform(-1.0f, 1.0f), rng.uniform(-1.0f, 1.0f)};
        if (rng.chance(10)) r.org[0] = side * std::ldexp(1.0f, -rng.between(20, 40));
        r.dir = {-side * rng.uniform(0.01f, 1.0f), rng.uniform(-1.0f, 1.0f), rng.uniform(-1.0f, 1.0f)};
        if (rng.chance(15)) r.dir[1] = -0.0f;
        const float c = planes[rng.below(static_cast<std::uint32_t>(planes.size()))];
        // The library's formula and the correctly rounded quotient.
        const float t = rng.chance(50) ? (c - r.org[0]) * (1.0f / r.dir[0])
                                       : static_cast<float>((static_cast<double>(c) - r.org[0]) / r.dir[0]);
        if (!(t > 0.0f)) continue;
        const std::int64_t before = rng.between(0, 4), after = rng.between(0, 4);
        r.tmin = rng.chance(20) ? 0.0f : from_ordered_bits(ordered_bits(t) - before);
        r.tmax = rng.chance(20) ? kInf : from_ordered_bits(ordered_bits(t) + after);
        if (r.tmin < 0.0f) r.tmin = 0.0f;
        rays.push_back(r);
    }
    return rays;
}

TYPED_TEST(StackVariant, SegmentsEndingWithinUlpsOfPlanes) {
    const testkit::HandTree h = sliver_tree();
    expect_agrees<TypeParam>(h.view, h.triangles, sliver_rays(17, 20000), "sliver segments");
}

TYPED_TEST(StackVariant, MalformedRaysMiss) {
    const TestTree t = build_tree(random_scene(3, 50));
    const auto p = prepared<TypeParam>(t.tree());
    for (const Ray& ray : testkit::malformed_rays()) {
        NullObserver none;
        const Hit h = trace<TypeParam, Query::closest_hit>(p.data, t.triangles, ray, none);
        EXPECT_FALSE(h.found()) << describe(ray);
        EXPECT_FALSE((trace<TypeParam, Query::any_hit>(p.data, t.triangles, ray, none).found())) << describe(ray);
    }
}

TYPED_TEST(StackVariant, EmptyAndSingleLeafTrees) {
    const Box bounds{{-1.0f, -1.0f, -1.0f}, {1.0f, 1.0f, 1.0f}};
    const std::vector<Triangle> tris{{{-1, -1, 0}, {1, -1, 0}, {0, 1, 0}}};
    const testkit::HandTree h = hand_tree(tris, bounds, {leaf()});
    Ray r;
    r.org = {0.0f, 0.0f, -2.0f};
    r.dir = {0.0f, -0.0f, 1.0f};
    expect_agrees<TypeParam>(h.view, h.triangles, {r}, "single leaf");
    const TreeView empty;
    typename TypeParam::Data data{};
    ASSERT_EQ(TypeParam::prepare(empty, {}, data), Status::ok);
    NullObserver none;
    EXPECT_FALSE((trace<TypeParam, Query::closest_hit>(data, tris, r, none).found()));
}

// ---------------------------------------------------------------------------------------
// The stack capacity is checked against the tree's depth.

template <class V>
void expect_stack_check(const TreeView& deep, std::uint32_t capacity) {
    typename V::Data data{};
    EXPECT_EQ(V::prepare(deep, {}, data), deep.depth > capacity ? Status::stack_too_small : Status::ok) << V::name;
}

TEST(StackVariants, PrepareRefusesTreesDeeperThanTheStack) {
    const TestTree t = build_tree(random_scene(9, 400));
    ASSERT_GT(t.tree().depth, 3u);
    expect_stack_check<RecursiveOriginT<3>>(t.tree(), 3);
    expect_stack_check<RecursiveOriginT<3, TwoValueEntries>>(t.tree(), 3);
    expect_stack_check<RecursiveHavranT<3>>(t.tree(), 3);
    expect_stack_check<BranchlessT<3>>(t.tree(), 3);
    expect_stack_check<BranchlessT<3, TwoValueEntries>>(t.tree(), 3);
    expect_stack_check<RecursiveDirection2vT<3>>(t.tree(), 3);
    // A larger capacity than the depth works as well.
    const std::uint32_t depth = t.tree().depth;
    ASSERT_LE(depth, 40u);
    const std::vector<Ray> rays = grid_rays(4, t.tree().bounds, 500);
    expect_agrees<RecursiveHavranT<40>>(t.tree(), t.triangles, rays, "capacity 40");
    expect_agrees<BranchlessT<40>>(t.tree(), t.triangles, rays, "capacity 40");
}

// Trees as deep as the stack allows, walked by rays that push at every level.
TEST(StackVariants, FullDepthStacks) {
    // A chain of splits x = 1/2, 1/4, ... each with the left child going deeper: a ray along
    // -x from the right pushes at every node.
    std::vector<HandNode> spec;
    float split = 2.0f;
    for (std::uint32_t i = 0; i < kMaxTreeDepth; ++i) {
        split *= 0.5f;
        spec.push_back(inner(0, split));
    }
    spec.push_back(leaf());
    for (std::uint32_t i = 0; i < kMaxTreeDepth; ++i) spec.push_back(leaf());
    // Preorder: inner, inner, ..., leaf, then the right leaves from the deepest up.
    const Box bounds{{0.0f, -1.0f, -1.0f}, {4.0f, 1.0f, 1.0f}};
    const std::vector<Triangle> tris{{{0.0f, -1.0f, -1.0f}, {0.0f, 1.0f, -1.0f}, {0.0f, 0.0f, 1.0f}}};
    const testkit::HandTree h = hand_tree(tris, bounds, spec);
    ASSERT_EQ(h.view.depth, kMaxTreeDepth);
    std::vector<Ray> rays;
    for (const float x : {5.0f, 3.0f, 0.25f}) {
        Ray r;
        r.org = {x, 0.0f, 0.0f};
        r.dir = {-1.0f, 0.0f, -0.0f};
        rays.push_back(r);
        r.dir = {1.0f, 0.0f, 0.0f};
        r.org[0] = -1.0f;
        rays.push_back(r);
    }
    expect_agrees<RecursiveOrigin>(h.view, h.triangles, rays, "full depth");
    expect_agrees<RecursiveOrigin2v>(h.view, h.triangles, rays, "full depth");
    expect_agrees<RecursiveHavran>(h.view, h.triangles, rays, "full depth");
    expect_agrees<Branchless>(h.view, h.triangles, rays, "full depth");
    expect_agrees<Branchless2v>(h.view, h.triangles, rays, "full depth");
    expect_agrees<RecursiveDirection2v>(h.view, h.triangles, rays, "full depth");
}

// ---------------------------------------------------------------------------------------
// Visit order.

std::vector<Ray> visit_order_rays(const TestTree& t, std::uint32_t seed) {
    std::vector<Ray> rays = grid_rays(seed, t.tree().bounds, 600);
    for (const std::vector<Ray>& more :
         {grid_aimed_rays(seed + 1, t.triangles, t.tree().bounds, 600),
          origin_on_plane_rays(seed + 2, t.tree(), 3, 200), endpoint_on_plane_rays(seed + 3, t.tree(), 600)})
        rays.insert(rays.end(), more.begin(), more.end());
    return rays;
}

template <class V, class Scene>
VisitLog record(const typename V::Data& data, const Ray& ray, const Scene& scene, Hit* hit = nullptr) {
    VisitLog log;
    const Hit h = kdtrav::trace<V>(data, scene, ray, log);
    if (hit) *hit = h;
    return log;
}

// Whether a is a subsequence of b.
bool subsequence(const std::vector<std::uint32_t>& a, const std::vector<std::uint32_t>& b) {
    std::size_t j = 0;
    for (std::uint32_t x : b)
        if (j < a.size() && a[j] == x) ++j;
    return j == a.size();
}

// Branchless makes recursive-direction's decisions without branching on them: the same
// nodes, in the same order, with the same leaf intervals, with or without hits pruning.
template <class V>
void expect_same_visits_as_recursive_direction() {
    for (std::uint32_t seed = 1; seed <= 3; ++seed) {
        const TestTree t = build_tree(random_scene(seed + 80, 400));
        const auto ref = prepared<RecursiveDirection>(t.tree());
        const auto variant = prepared<V>(t.tree());
        int mismatches = 0;
        for (const Ray& ray : visit_order_rays(t, seed)) {
            testkit::NeverHit never;
            const VisitLog a = record<RecursiveDirection>(ref.data, ray, never);
            const VisitLog b = record<V>(variant.data, ray, never);
            Hit ha, hb;
            const VisitLog c = record<RecursiveDirection>(ref.data, ray, std::span<const Triangle>(t.triangles), &ha);
            const VisitLog e = record<V>(variant.data, ray, std::span<const Triangle>(t.triangles), &hb);
            if (a.entered != b.entered || a.visited != b.visited || c.entered != e.entered || c.visited != e.visited ||
                ha.prim != hb.prim)
                if (++mismatches <= 3) ADD_FAILURE() << V::name << " visits differ: " << describe(ray);
        }
        EXPECT_EQ(mismatches, 0) << V::name;
    }
}

TEST(StackVariants, BranchlessVisitsWhatRecursiveDirectionVisits) {
    expect_same_visits_as_recursive_direction<Branchless>();
}

// The generic loop with direction order and three values is recursive-direction itself.
struct GenericDirection : StackTraversal<DirectionClassifier, ThreeValueEntries, kMaxTreeDepth> {
    static constexpr const char* name = "generic stack loop, direction order";
};
TEST(StackVariants, GenericLoopIsRecursiveDirection) { expect_same_visits_as_recursive_direction<GenericDirection>(); }

// recursive-origin and recursive-havran make exact decisions where recursive-direction's are
// widened, and otherwise the same ones with the same intervals: without hits (no pruning) they
// visit a subsequence of its nodes. The two-value variants visit a supersequence.
TEST(StackVariants, VisitSubsetsOfRecursiveDirection) {
    for (std::uint32_t seed = 1; seed <= 3; ++seed) {
        const TestTree t = build_tree(random_scene(seed + 90, 400));
        const auto ref = prepared<RecursiveDirection>(t.tree());
        const auto origin = prepared<RecursiveOrigin>(t.tree());
        const auto havran = prepared<RecursiveHavran>(t.tree());
        const auto two = prepared<RecursiveDirection2v>(t.tree());
        const auto branchless_two = prepared<Branchless2v>(t.tree());
        int bad = 0;
        for (const Ray& ray : visit_order_rays(t, seed + 10)) {
            testkit::NeverHit never;
            const VisitLog r = record<RecursiveDirection>(ref.data, ray, never);
            const VisitLog o = record<RecursiveOrigin>(origin.data, ray, never);
            const VisitLog h = record<RecursiveHavran>(havran.data, ray, never);
            const VisitLog w = record<RecursiveDirection2v>(two.data, ray, never);
            const VisitLog b = record<Branchless2v>(branchless_two.data, ray, never);
            if (!subsequence(o.entered, r.entered) || !subsequence(h.entered, r.entered) ||
                !subsequence(r.entered, w.entered) || w.entered != b.entered)
                if (++bad <= 3) ADD_FAILURE() << "visit sets: " << describe(ray);
        }
        EXPECT_EQ(bad, 0);
    }
}

// ---------------------------------------------------------------------------------------
// Measured work against recursive-direction (printed; see docs/variants/stack-based.md).

template <class V>
TraversalStats total_stats(const TestTree& t, const std::vector<Ray>& rays) {
    const auto p = prepared<V>(t.tree());
    TraversalStats total;
    for (const Ray& ray : rays) {
        TraversalStats s;
        trace<V, Query::closest_hit>(p.data, t.triangles, ray, s);
        total.add(s);
    }
    return total;
}

void print_work(const TestTree& t, const std::vector<Ray>& rays, const char* what) {
    const TraversalStats ref = total_stats<RecursiveDirection>(t, rays);
    std::printf("%s: %zu triangles, %zu nodes, depth %u, %zu rays\n", what, t.triangles.size(), t.tree().nodes.size(),
                t.tree().depth, rays.size());
    auto row = [&](const char* name, const TraversalStats& s) {
        std::printf("  %-24s inner %9llu  leaves %8llu  prim tests %9llu  steps %+.3f%%  stack high water %u\n", name,
                    static_cast<unsigned long long>(s.inner_nodes), static_cast<unsigned long long>(s.leaves),
                    static_cast<unsigned long long>(s.primitive_tests),
                    100.0 * (static_cast<double>(s.steps()) - static_cast<double>(ref.steps())) /
                        static_cast<double>(ref.steps()),
                    s.stack_high_water);
    };
    row(RecursiveDirection::name, ref);
    const TraversalStats o = total_stats<RecursiveOrigin>(t, rays);
    const TraversalStats h = total_stats<RecursiveHavran>(t, rays);
    const TraversalStats b = total_stats<Branchless>(t, rays);
    const TraversalStats d2 = total_stats<RecursiveDirection2v>(t, rays);
    row(RecursiveOrigin::name, o);
    row(RecursiveOrigin2v::name, total_stats<RecursiveOrigin2v>(t, rays));
    row(RecursiveHavran::name, h);
    row(Branchless::name, b);
    row(Branchless2v::name, total_stats<Branchless2v>(t, rays));
    row(RecursiveDirection2v::name, d2);
    EXPECT_EQ(b.steps(), ref.steps()) << what;
    EXPECT_LE(o.steps(), ref.steps()) << what;
    // Pruning by hits makes the subset argument approximate here; a 1% margin is generous.
    EXPECT_LE(h.steps(), ref.steps() + ref.steps() / 100) << what;
    // Two-value entries pay for recovered entry distances, most where split distances are
    // NaN (untrusted axes restart far children from the root entry): measured +1.7% on the
    // weak-spot rays, +0.03% without the untrusted axes, 0 on random rays.
    EXPECT_LE(d2.steps(), ref.steps() + ref.steps() / 20) << what;
}

TEST(StackVariants, WorkComparedWithRecursiveDirection) {
    const TestTree t = build_tree(random_scene(2024, 2000));
    std::vector<Ray> rays = grid_rays(1, t.tree().bounds, 5000);
    const std::vector<Ray> aimed = grid_aimed_rays(2, t.triangles, t.tree().bounds, 5000);
    rays.insert(rays.end(), aimed.begin(), aimed.end());
    print_work(t, rays, "random and aimed rays");
    std::vector<Ray> weak = origin_on_plane_rays(3, t.tree(), 4, 1000);
    const std::vector<Ray> ends = endpoint_on_plane_rays(4, t.tree(), 4000);
    weak.insert(weak.end(), ends.begin(), ends.end());
    print_work(t, weak, "origins and segment ends on split planes");
}

// The registry lists the variants of this file under their names.
TEST(StackVariants, Registered) {
    for (const char* name :
         {"recursive-origin", "recursive-havran", "branchless", "branchless-2v", "recursive-direction-2v"}) {
        EXPECT_TRUE(with_variant(name, []<class V>() {})) << name;
    }
}

}  // namespace
}  // namespace kdtrav
