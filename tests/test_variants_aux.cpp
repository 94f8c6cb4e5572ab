// SPDX-License-Identifier: Apache-2.0
// The auxiliary-data variants (ropes, rope-trees, backtrack, sparse-boxes) at their weak
// spots, against brute force: rays through cell edges and vertices of a grid kd-tree split at
// every integer, origins on faces and split planes, zero and -0 direction components, rays
// inside split planes and flat cells, splits outside their cells, untrusted directions,
// tmax = +inf; the step bounds; aux_bytes and arena_too_small; the order of ray parameters.
//
// Agreement is exact (same t bits, primitive and barycentrics for closest hits; any-hit
// found iff brute force found). The segment-coverage property SC is checked directly on
// every ray, in exact arithmetic independent of the library: the visited leaves' closed
// cells must cover the segment up to the returned hit. AuxTeeth shows these checks catch a
// naive rope traversal. docs/variants/auxiliary.md maps each edge case to its test.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "kdtrav/detail/ray_param.hpp"
#include "kdtrav/kdtrav.hpp"
#include "kdtrav/variants/backtrack.hpp"
#include "kdtrav/variants/rope_trees.hpp"
#include "kdtrav/variants/ropes.hpp"
#include "kdtrav/variants/sparse_boxes.hpp"
#include "scene.hpp"  // support::PreparedVariant
#include "testkit/broken_variants.hpp"
#include "testkit/describe.hpp"
#include "testkit/rays.hpp"
#include "testkit/reference.hpp"
#include "testkit/scenes.hpp"
#include "testkit/trees.hpp"
#include "testkit/variant_types.hpp"
#include "testkit/visit_log.hpp"

namespace kdtrav {

using namespace kdtrav::detail;
namespace {

using support::PreparedVariant;
using testkit::bits;
using testkit::brute_force;
using testkit::describe;
using testkit::HandNode;
using testkit::hex;
using testkit::NodeCell;
using testkit::VisitLog;

constexpr float kInf = std::numeric_limits<float>::infinity();

// ---------------------------------------------------------------------------------
// An exact SC check, independent of the library: ray parameters compared in exact
// arithmetic. A parameter is a float t or a plane crossing (plane - o[axis]) / d[axis];
// for finite floats each product of two of them is exact in double, so the sign of
// (pa - oa) db - (pb - ob) da is the sign of an exact sum of four doubles, which
// Shewchuk's Grow-Expansion computes without error.

struct Param {
    int axis = -1;  // -1: the float t = value
    float value = 0.0f;
};

void two_sum(double a, double b, double& s, double& e) {
    s = a + b;
    const double bv = s - a, av = s - bv;
    e = (a - av) + (b - bv);
}

int sign_of_sum(const double (&q)[4]) {
    double h[4] = {q[0], 0, 0, 0};
    int n = 1;
    for (int k = 1; k < 4; ++k) {
        double acc = q[k];
        for (int i = 0; i < n; ++i) {
            double sum = 0, err = 0;
            two_sum(acc, h[i], sum, err);
            h[i] = err;
            acc = sum;
        }
        h[n++] = acc;
    }
    for (int i = n - 1; i >= 0; --i)
        if (h[i] != 0.0) return h[i] > 0 ? 1 : -1;
    return 0;
}

// The sign of a - b, exactly.
int compare_exact(const Ray& r, const Param& a, const Param& b) {
    if (a.axis < 0 && !std::isfinite(a.value)) return b.axis < 0 && a.value == b.value ? 0 : (a.value > 0 ? 1 : -1);
    if (b.axis < 0 && !std::isfinite(b.value)) return b.value > 0 ? -1 : 1;
    const double pa = a.value, oa = a.axis < 0 ? 0.0 : r.org[a.axis], da = a.axis < 0 ? 1.0 : r.dir[a.axis];
    const double pb = b.value, ob = b.axis < 0 ? 0.0 : r.org[b.axis], db = b.axis < 0 ? 1.0 : r.dir[b.axis];
    int sign = sign_of_sum({pa * db, -(oa * db), -(pb * da), ob * da});
    if (da < 0) sign = -sign;
    if (db < 0) sign = -sign;
    return sign;
}

// The exact parameter interval of the line o + t d inside a closed box. false: empty.
bool line_interval(const Ray& r, const Box& b, Param& lo, Param& hi) {
    lo = {-1, -kInf};
    hi = {-1, kInf};
    if (b.empty()) return false;
    for (int a = 0; a < 3; ++a) {
        if (r.dir[a] == 0.0f) {
            if (r.org[a] < b.lo[a] || r.org[a] > b.hi[a]) return false;
            continue;
        }
        const bool neg = r.dir[a] < 0.0f;
        const Param entry{a, neg ? b.hi[a] : b.lo[a]}, exit{a, neg ? b.lo[a] : b.hi[a]};
        if (compare_exact(r, entry, lo) > 0) lo = entry;
        if (compare_exact(r, exit, hi) < 0) hi = exit;
    }
    return compare_exact(r, lo, hi) <= 0;
}

// SC: the visited leaves' closed cells (testkit::node_cells, the traversal's own
// definition: a child is its parent's cell intersected with the child's half-space)
// cover {o + t d : tmin <= t <= t_stop} inside the scene box, decided exactly.
bool covers_segment(const std::vector<NodeCell>& cells, const std::vector<testkit::LeafVisit>& visited,
                    const TreeView& tree, const Ray& ray, float t_stop, std::string& why) {
    Param lo, hi;
    if (!line_interval(ray, tree.bounds, lo, hi)) return true;
    if (compare_exact(ray, {-1, ray.tmin}, lo) > 0) lo = {-1, ray.tmin};
    if (compare_exact(ray, {-1, t_stop}, hi) < 0) hi = {-1, t_stop};
    if (compare_exact(ray, lo, hi) > 0) return true;
    std::vector<std::pair<Param, Param>> pieces;
    for (const testkit::LeafVisit& leaf : visited) {
        Param a, b;
        if (line_interval(ray, cells[leaf.index].cell, a, b)) pieces.emplace_back(a, b);
    }
    std::sort(pieces.begin(), pieces.end(),
              [&](const auto& x, const auto& y) { return compare_exact(ray, x.first, y.first) < 0; });
    Param covered = lo;
    bool reached = false;  // some piece contains lo
    for (const auto& [a, b] : pieces) {
        if (compare_exact(ray, a, covered) > 0) break;  // a gap before a
        if (compare_exact(ray, b, covered) >= 0) {
            reached = true;
            covered = b;
        }
    }
    if (reached && compare_exact(ray, covered, hi) >= 0) return true;
    why = "the segment is not covered by the " + std::to_string(visited.size()) + " leaves visited";
    return false;
}

struct RayCheck {
    bool check_coverage = false;
    std::vector<NodeCell> cells;  // node_cells(tree), when check_coverage
};

// Compares one ray with brute force (both queries), checks the step bound, and SC.
template <class V>
::testing::AssertionResult check_ray(const typename V::Data& data, const TreeView& tree, std::span<const Triangle> tris,
                                     const Ray& ray, const RayCheck& rc, TraversalStats* total = nullptr) {
    const Hit expect = brute_force(tris, ray);
    const Hit expect_any = brute_force(tris, ray, Query::any_hit);
    VisitLog closest_rec, any_rec;
    const Hit got = kdtrav::trace<V>(data, tris, ray, closest_rec);
    const Hit any = kdtrav::trace<V, Query::any_hit>(data, tris, ray, any_rec);
    if (total) total->add(closest_rec);
    auto fail = [&](const std::string& what) {
        return ::testing::AssertionFailure() << V::name << ": " << what << " for " << describe(ray);
    };
    if (got.prim != expect.prim || bits(got.t) != bits(expect.t) ||
        (got.found() && (bits(got.u) != bits(expect.u) || bits(got.v) != bits(expect.v))))
        return fail("closest hit " + describe(got) + ", brute force " + describe(expect));
    if (any.found() != expect_any.found())
        return fail(std::string("any-hit found=") + (any.found() ? "yes" : "no") + ", brute force " +
                    (expect_any.found() ? "yes" : "no"));
    if (any.found() && !testkit::triangle_hit(tris, any.prim, ray).found())
        return fail("any-hit reported a primitive that is not hit");
    const std::uint64_t bound = V::max_steps(data);
    for (const VisitLog* r : {&closest_rec, &any_rec}) {
        if (r->steps() > bound)
            return fail("took " + std::to_string(r->steps()) + " steps, bound " + std::to_string(bound));
        // A query the walk answered alone stays within the walk's own part of the bound.
        if (r->restarts == 0 && r->steps() > bound - hand_over_max_steps(tree))
            return fail("the walk took " + std::to_string(r->steps()) + " steps");
        if (r->backtracks > tree.nodes.size()) return fail("too many backtracks");
        if (r->rope_follows > (tree.nodes.size() + 1) / 2) return fail("too many rope follows");
    }
    if (rc.check_coverage) {
        std::string why;
        if (!covers_segment(rc.cells, closest_rec.visited, tree, ray, got.t, why)) return fail("SC: " + why);
    }
    return ::testing::AssertionSuccess();
}

// Runs a set of rays on every variant under test.
template <class V>
void check_rays(const TreeView& tree, std::span<const Triangle> tris, const std::vector<Ray>& rays, bool check_coverage,
                const std::string& what) {
    PreparedVariant<V> prepared(tree);
    ASSERT_EQ(prepared.status, Status::ok) << what;
    RayCheck rc;
    rc.check_coverage = check_coverage;
    if (check_coverage) rc.cells = testkit::node_cells(tree);
    std::size_t failures = 0, handed = 0;
    for (const Ray& r : rays) {
        TraversalStats stats;
        const auto result = check_ray<V>(prepared.data, tree, tris, r, rc, &stats);
        handed += stats.restarts > 0;
        if (!result) {
            ADD_FAILURE() << what << ": " << result.message();
            if (++failures >= 10) return;
        }
    }
    // How much of the set the walk answered itself (the rest was handed over at a
    // coincidence): printed so that a set that no longer exercises the walk is noticed.
    std::printf("  %-12s %-32s %5zu rays, %5.1f%% handed over\n", V::name, what.c_str(), rays.size(),
                100.0 * static_cast<double>(handed) / static_cast<double>(rays.size() ? rays.size() : 1));
}

template <class T>
class AuxVariant : public ::testing::Test {};
using AuxVariants = ::testing::Types<Ropes, RopeTrees, Backtrack, SparseBoxes>;
TYPED_TEST_SUITE(AuxVariant, AuxVariants, testkit::VariantTestName);

// ---------------------------------------------------------------------------------
// Scenes with exact coincidences.

// A complete kd-tree over [0, size]^3 splitting every axis at every integer: unit cells
// whose edges and vertices the rays below pass exactly.
void grid_preorder(const Box& cell, std::vector<HandNode>& out) {
    int axis = 0;
    for (int a = 1; a < 3; ++a)
        if (cell.extent(a) > cell.extent(axis)) axis = a;
    const float e = cell.extent(axis);
    if (e <= 1.0f) {
        out.push_back(HandNode::make_leaf());
        return;
    }
    const float mid = cell.lo[axis] + e / 2;
    out.push_back(HandNode::inner(axis, mid));
    Box left = cell, right = cell;
    left.hi[axis] = mid;
    right.lo[axis] = mid;
    grid_preorder(left, out);
    grid_preorder(right, out);
}

// Small triangles with vertices on the 1/2 grid of [0, 4]^3: many of them lie in cell
// faces or meet cell edges.
std::vector<Triangle> half_grid_triangles(std::uint32_t seed, std::size_t count) {
    testkit::Rng rng(seed);
    std::vector<Triangle> out;
    for (std::size_t i = 0; i < count; ++i) {
        const Vec3 c{rng.grid(0, 4, 2), rng.grid(0, 4, 2), rng.grid(0, 4, 2)};
        auto near = [&](Vec3 p) {
            for (int a = 0; a < 3; ++a) p[a] = std::clamp(p[a] + rng.grid(-1, 1, 2), 0.0f, 4.0f);
            return p;
        };
        Triangle t{c, near(c), near(c)};
        if (rng.chance(30)) t.v1[rng.below(3)] = c[0];  // some axis-aligned ones
        out.push_back(t);
    }
    return out;
}

// Directions whose components are 0, -0 or +-2^k: every crossing parameter is dyadic.
std::vector<Vec3> dyadic_directions() {
    std::vector<Vec3> base = {{1, 1, 1}, {1, 1, 0},    {1, -1, 0.5f}, {2, 1, 0.5f},  {1, 0, 0},
                              {0, 0, 1}, {0.5f, 1, 2}, {1, 1, -0.0f}, {-0.0f, 1, 1}, {0.25f, 1, 1}};
    std::vector<Vec3> out;
    for (const Vec3& b : base)
        for (int signs = 0; signs < 8; ++signs) {
            Vec3 d = b;
            for (int a = 0; a < 3; ++a)
                if ((signs >> a) & 1) d[a] = -d[a];  // also turns 0 into -0
            out.push_back(d);
        }
    return out;
}

// Rays from points of the 1/2 grid of [-1, 5]^3 (on cell faces, edges, vertices, and
// outside the scene box) in dyadic directions, with assorted intervals.
std::vector<Ray> grid_rays(std::uint32_t seed, std::size_t count, float lo = -1.0f, float hi = 5.0f) {
    testkit::Rng rng(seed);
    const std::vector<Vec3> dirs = dyadic_directions();
    std::vector<Ray> out;
    for (std::size_t i = 0; i < count; ++i) {
        Ray r;
        for (int a = 0; a < 3; ++a) r.org[a] = rng.grid(static_cast<int>(lo), static_cast<int>(hi), 2);
        r.dir = dirs[rng.below(static_cast<std::uint32_t>(dirs.size()))];
        switch (rng.below(5)) {
            case 0: r.tmax = rng.grid(0, 4, 4); break;           // ends on a grid parameter
            case 1: r.tmin = rng.grid(0, 2, 4); break;           // starts later
            case 2: r.tmin = r.tmax = rng.grid(0, 3, 2); break;  // a single point
            default: break;                                      // [0, +inf)
        }
        out.push_back(r);
    }
    return out;
}

testkit::HandTree grid_tree(std::uint32_t seed, std::size_t triangles) {
    const Box bounds{{0, 0, 0}, {4, 4, 4}};
    std::vector<HandNode> pre;
    grid_preorder(bounds, pre);
    return testkit::make_hand_tree(half_grid_triangles(seed, triangles), bounds, pre);
}

// Flat cells: x = 2 is split twice at the same position on both sides (cells [2, 2]),
// y = 2 and z = 1 too, deeper down; the triangles of half_grid_triangles lie in them.
testkit::HandTree flat_cell_tree(std::uint32_t seed) {
    const HandNode I = HandNode::make_leaf();
    auto X = [](float s) { return HandNode::inner(0, s); };
    auto Y = [](float s) { return HandNode::inner(1, s); };
    auto Z = [](float s) { return HandNode::inner(2, s); };
    const std::vector<HandNode> pre = {
        X(2),                                      // [0,2] | [2,4]
        X(2),                                      //   [0,2] | [2,2]
        Y(2), Y(2), I,    I, Z(1), Z(1), I, I, I,  // [0,2]: y=2 doubled, then z=1 doubled
        I,                                         //   [2,2] flat
        X(2),                                      // [2,4]: [2,2] | [2,4]
        I,                                         //   [2,2] flat again
        Y(2),                                      //   [2,4]: y
        Z(1), I,    Z(1), I, I,                    //     y<=2: z=1 doubled
        Y(2), I,    X(3), I, I,                    //     y>=2: [2,2] flat, then x=3
    };
    return testkit::make_hand_tree(half_grid_triangles(seed, 60), Box{{0, 0, 0}, {4, 4, 4}}, pre);
}

// Split planes outside their node's cell (validate_tree accepts them): the child beyond
// such a split has an empty cell.
testkit::HandTree outside_split_tree(std::uint32_t seed) {
    const HandNode I = HandNode::make_leaf();
    const std::vector<HandNode> pre = {
        HandNode::inner(0, 6),   // beyond the box: right child empty
        HandNode::inner(1, -1),  //   below the box: left child empty
        I,
        HandNode::inner(2, 2),
        HandNode::inner(0, 4),
        I,
        I,
        I,  // x = 4 on the box face
        I,
    };
    return testkit::make_hand_tree(half_grid_triangles(seed, 40), Box{{0, 0, 0}, {4, 4, 4}}, pre);
}

// Rays lying in the planes x = 2, y = 2, z = 1 (the flat cells), from grid points.
std::vector<Ray> in_plane_rays(std::uint32_t seed, std::size_t count) {
    testkit::Rng rng(seed);
    const std::vector<Vec3> dirs = dyadic_directions();
    std::vector<Ray> out;
    for (std::size_t i = 0; i < count; ++i) {
        Ray r;
        for (int a = 0; a < 3; ++a) r.org[a] = rng.grid(-1, 5, 2);
        const int axis = static_cast<int>(rng.below(3));
        r.org[axis] = axis == 2 ? 1.0f : 2.0f;
        r.dir = dirs[rng.below(static_cast<std::uint32_t>(dirs.size()))];
        r.dir[axis] = rng.chance(50) ? 0.0f : -0.0f;
        if (r.dir == Vec3{}) r.dir[(axis + 1) % 3] = rng.chance(50) ? 1.0f : -1.0f;
        out.push_back(r);
    }
    return out;
}

std::vector<Ray> generic_grid_rays(std::uint32_t seed, std::size_t count) {
    testkit::Rng rng(seed);
    std::vector<Ray> rays;
    for (std::size_t i = 0; i < count; ++i) {
        Ray r;
        for (int a = 0; a < 3; ++a) {
            r.org[a] = static_cast<float>(rng.between(-16, 80)) / 16.0f;
            r.dir[a] = static_cast<float>(rng.between(-32, 32)) / 16.0f;
        }
        if (r.dir == Vec3{}) r.dir[0] = 1.0f;
        if (rng.chance(20)) r.tmax = static_cast<float>(rng.between(0, 64)) / 16.0f;
        rays.push_back(r);
    }
    return rays;
}

TEST(AuxHandTrees, AreValid) {
    EXPECT_EQ(validate_tree(grid_tree(1, 10).view), Status::ok);
    EXPECT_EQ(validate_tree(flat_cell_tree(2).view), Status::ok);
    EXPECT_EQ(validate_tree(outside_split_tree(3).view), Status::ok);
}

TYPED_TEST(AuxVariant, GridThroughEdgesAndVertices) {
    for (std::uint32_t seed = 1; seed <= 3; ++seed) {
        const testkit::HandTree t = grid_tree(seed, 40 * seed);
        check_rays<TypeParam>(t.view, t.triangles, grid_rays(100 + seed, 1500), true,
                              "grid seed " + std::to_string(seed));
    }
}

// Directions k/16 that are not powers of two: most crossings are not floats, so the walk
// decides almost everything itself, and the ties that remain are exact ones.
TYPED_TEST(AuxVariant, GridGenericDirections) {
    const testkit::HandTree t = grid_tree(4, 100);
    check_rays<TypeParam>(t.view, t.triangles, generic_grid_rays(44, 3000), true, "grid, generic directions");
}

TYPED_TEST(AuxVariant, FlatCellsAndRaysInSplitPlanes) {
    const testkit::HandTree t = flat_cell_tree(7);
    ASSERT_EQ(validate_tree(t.view), Status::ok);
    check_rays<TypeParam>(t.view, t.triangles, grid_rays(8, 1500), true, "flat cells, grid rays");
    check_rays<TypeParam>(t.view, t.triangles, in_plane_rays(9, 1500), true, "flat cells, in-plane rays");
}

TYPED_TEST(AuxVariant, SplitsOutsideTheirCells) {
    const testkit::HandTree t = outside_split_tree(11);
    ASSERT_EQ(validate_tree(t.view), Status::ok);
    check_rays<TypeParam>(t.view, t.triangles, grid_rays(12, 1000), true, "outside splits");
}

// Built trees over dyadic grid scenes: split planes at vertex coordinates.
TYPED_TEST(AuxVariant, BuiltDyadicScenes) {
    for (std::uint32_t seed = 1; seed <= 3; ++seed) {
        BuildConfig config;
        if (seed != 2) config.traversal_cost = 1.0f;  // deep: many small, thin and flat cells
        std::vector<Triangle> tris = testkit::dyadic_grid_scene(20 + seed, 150, 2, 4);
        const testkit::TestTree t = testkit::build_test_tree(std::move(tris), config);
        ASSERT_TRUE(t.ok());
        std::vector<Ray> rays = grid_rays(30 + seed, 1500, -3.0f, 3.0f);
        check_rays<TypeParam>(t.tree(), t.triangles, rays, true, "dyadic scene " + std::to_string(seed));
        // The shared generators too.
        check_rays<TypeParam>(t.tree(), t.triangles, testkit::mixed_rays(40 + seed, t.tree(), t.triangles, 1500), true,
                              "dyadic scene, mixed rays " + std::to_string(seed));
    }
}

// Origins exactly on split planes and cell faces, half of them lying in the plane.
TYPED_TEST(AuxVariant, OriginsOnSplitPlanes) {
    const testkit::TestTree t = testkit::build_test_tree(testkit::box_scene(5, 20));
    ASSERT_TRUE(t.ok());
    testkit::Rng rng(6);
    check_rays<TypeParam>(t.tree(), t.triangles, testkit::split_plane_rays(rng, t.tree(), 2000), true, "split planes");
    check_rays<TypeParam>(t.tree(), t.triangles, testkit::cell_boundary_rays(rng, t.tree(), 1000), true,
                          "cell boundaries");
    check_rays<TypeParam>(t.tree(), t.triangles, testkit::axis_aligned_rays(rng, t.tree().bounds, t.triangles, 1000),
                          true, "axis-aligned");
}

// Random scenes: std::mt19937 through testkit::Rng's integer-to-float conversion.
TYPED_TEST(AuxVariant, RandomScenes) {
    for (std::uint32_t seed = 1; seed <= 4; ++seed) {
        const testkit::TestTree t = testkit::build_test_tree(testkit::random_soup(seed * 7, 100 * seed));
        ASSERT_TRUE(t.ok());
        check_rays<TypeParam>(t.tree(), t.triangles, testkit::mixed_rays(seed, t.tree(), t.triangles, 2000), true,
                              "soup " + std::to_string(seed));
    }
}

// Scenes at extreme magnitudes and the flat scene (a scene box of zero thickness).
TYPED_TEST(AuxVariant, ExtremeAndFlatScenes) {
    std::vector<std::pair<std::string, std::vector<Triangle>>> scenes;
    scenes.emplace_back("huge", testkit::scaled_to(testkit::random_soup(3, 100), 1e30f));
    scenes.emplace_back("tiny", testkit::scaled_to(testkit::dyadic_grid_scene(4, 100), 1e-30f));
    scenes.emplace_back("flat", testkit::flat_scene(5, 100));
    scenes.emplace_back("coplanar", testkit::coplanar_stack(6, 5, 20));
    scenes.emplace_back("degenerate", testkit::degenerate_scene(7, 100));
    for (auto& [name, tris] : scenes) {
        const testkit::TestTree t = testkit::build_test_tree(tris);
        ASSERT_TRUE(t.ok()) << name;
        check_rays<TypeParam>(t.tree(), t.triangles, testkit::mixed_rays(8, t.tree(), t.triangles, 1500), true, name);
    }
}

// Direction components the float filter cannot bound (subnormal, below 2^-100, above
// 2^100) and origins beyond kMaxCoordinate: every decision goes exact.
TYPED_TEST(AuxVariant, UntrustedDirectionsAndOrigins) {
    const testkit::HandTree t = grid_tree(5, 60);
    testkit::Rng rng(13);
    std::vector<Ray> rays;
    const float odd[] = {1e-40f, -1e-40f, 0x1p-120f, -0x1p-110f, 0x1p110f, -0x1p120f, 0x1p-100f};
    for (int i = 0; i < 1500; ++i) {
        Ray r;
        for (int a = 0; a < 3; ++a) r.org[a] = rng.grid(-1, 5, 2);
        r.dir = dyadic_directions()[rng.below(80)];
        const int axis = static_cast<int>(rng.below(3));
        r.dir[axis] = odd[rng.below(7)];
        if (rng.chance(20)) r.org[(axis + 1) % 3] = rng.chance(50) ? 0x1p110f : -0x1p110f;
        rays.push_back(r);
    }
    check_rays<TypeParam>(t.view, t.triangles, rays, true, "untrusted");
}

TYPED_TEST(AuxVariant, MalformedRaysMiss) {
    const testkit::HandTree t = grid_tree(6, 30);
    PreparedVariant<TypeParam> p(t.view);
    ASSERT_EQ(p.status, Status::ok);
    for (const Ray& r : testkit::malformed_rays()) {
        TraversalStats stats;
        const Hit h = kdtrav::trace<TypeParam, Query::closest_hit>(p.data, t.triangles, r, stats);
        EXPECT_FALSE(h.found()) << describe(r);
        EXPECT_EQ(stats.steps(), 0u) << describe(r);
    }
}

// A ray through the vertex shared by eight unit cells of the grid, along the diagonal, and
// one along an edge shared by four: the walk leaves through several faces at once.
TYPED_TEST(AuxVariant, ExitThroughVertexAndEdge) {
    const Box bounds{{0, 0, 0}, {4, 4, 4}};
    std::vector<HandNode> pre;
    grid_preorder(bounds, pre);
    // One triangle beyond the vertex (2, 2, 2), touching it; one in a cell the diagonal
    // only touches at the vertex (it must not be needed, but may be tested).
    const std::vector<Triangle> tris = {{{2, 2, 2}, {3, 2, 2}, {2, 3, 2}}, {{3, 3, 3}, {4, 3, 3}, {3, 4, 3}}};
    const testkit::HandTree t = testkit::make_hand_tree(tris, bounds, pre);
    std::vector<Ray> rays;
    for (float s : {1.0f, -1.0f}) {
        rays.push_back({{0.5f, 0.5f, 0.5f}, {s, s, s}});
        rays.push_back({{2 - s * 1.5f, 2 - s * 1.5f, 2 - s * 1.5f}, {s, s, s}});
        rays.push_back({{2 - s * 1.5f, 2 - s * 1.5f, 0.5f}, {s, s, 0.0f}});  // along z-edges
        rays.push_back({{2 - s * 1.5f, 2 - s * 1.5f, 0.5f}, {s, s, -0.0f}});
        rays.push_back({{2, 2, 2}, {s, s, s}});                          // starting at the vertex
        rays.push_back({{2 - s, 2 - s, 2 - s}, {s, s, s}, 0.0f, 1.0f});  // ending at it
        rays.push_back({{0, 0, 0}, {s, s, s}});                          // from a box corner
    }
    check_rays<TypeParam>(t.view, t.triangles, rays, true, "vertex/edge exits");
}

// tmax = +inf, tmin > 0, tmin == tmax, including the point segment at a cell vertex.
TYPED_TEST(AuxVariant, IntervalEdgeCases) {
    const testkit::HandTree t = grid_tree(9, 80);
    std::vector<Ray> rays;
    for (const Vec3& d : dyadic_directions()) {
        rays.push_back({{2, 2, 2}, d, 0.0f, kInf});
        rays.push_back({{2, 2, 2}, d, 1.0f, 1.0f});
        rays.push_back({{2, 2, 2}, d, 0.0f, 0.0f});
        rays.push_back({{-1, 2, 2}, d, 0.5f, kInf});
        rays.push_back({{2, 2, 2}, d, kInf, kInf});
        rays.push_back({{4, 4, 4}, d, 0.0f, kInf});  // on the box's corner, many leaving at once
    }
    check_rays<TypeParam>(t.view, t.triangles, rays, true, "intervals");
}

// The checks have teeth: a rope traversal as it is usually written (the test kit's
// broken-naive-ropes: the exit face by the smallest computed distance, the next leaf by
// locating the computed exit point, ties to the right) fails them on the grid.
void count_naive_failures(const TreeView& view, std::span<const Triangle> tris, const std::vector<Ray>& rays,
                          std::size_t& wrong, std::size_t& uncovered) {
    using NaiveRopes = testkit::teeth::NaiveRopes;
    PreparedVariant<NaiveRopes> p(view);
    ASSERT_EQ(p.status, Status::ok);
    const std::vector<NodeCell> cells = testkit::node_cells(view);
    for (const Ray& r : rays) {
        VisitLog log;
        const Hit got = kdtrav::trace<NaiveRopes>(p.data, tris, r, log);
        const Hit expect = brute_force(tris, r);
        wrong += got.prim != expect.prim || bits(got.t) != bits(expect.t);
        std::string why;
        uncovered += !covers_segment(cells, log.visited, view, r, got.t, why);
    }
}

TEST(AuxTeeth, NaiveRopesAreCaught) {
    std::size_t wrong = 0, uncovered = 0;
    const testkit::HandTree grid = grid_tree(3, 120);
    count_naive_failures(grid.view, grid.triangles, generic_grid_rays(5, 3000), wrong, uncovered);
    BuildConfig deep;
    deep.traversal_cost = 1.0f;
    const testkit::TestTree built = testkit::build_test_tree(testkit::dyadic_grid_scene(21, 150, 2, 4), deep);
    ASSERT_TRUE(built.ok());
    count_naive_failures(built.tree(), built.triangles, testkit::mixed_rays(41, built.tree(), built.triangles, 3000),
                         wrong, uncovered);
    std::printf("naive ropes: %zu of 6000 rays answer unlike brute force, %zu leave the segment uncovered\n", wrong,
                uncovered);
    EXPECT_GT(wrong, 0u);
    EXPECT_GT(uncovered, 0u);
}

// ---------------------------------------------------------------------------------
// Auxiliary memory.

TYPED_TEST(AuxVariant, AuxBytesAreExact) {
    using V = TypeParam;
    const testkit::TestTree t = testkit::build_test_tree(testkit::random_soup(2, 200));
    ASSERT_TRUE(t.ok());
    const TreeView& tree = t.tree();
    const std::size_t need = V::aux_bytes(tree);
    ASSERT_GT(need, 0u);
    // An aligned buffer with guard bytes after what prepare may use.
    std::vector<std::uint32_t> words((need + 64) / 4 + 1, 0xABABABABu);
    std::span<std::byte> all(reinterpret_cast<std::byte*>(words.data()), words.size() * 4);
    typename V::Data data{};
    EXPECT_EQ(V::prepare(tree, all.first(need - 1), data), Status::arena_too_small);
    EXPECT_EQ(V::prepare(tree, all.first(0), data), Status::arena_too_small);
    EXPECT_EQ(V::prepare(tree, all.first(need), data), Status::ok);
    for (std::size_t i = need; i < all.size(); ++i) ASSERT_EQ(all[i], std::byte{0xAB}) << "wrote past aux_bytes";
    EXPECT_EQ(V::prepare(tree, all, data), Status::ok);
    // A misaligned start costs at most 3 bytes.
    EXPECT_EQ(V::prepare(tree, all.subspan(1, need + 3), data), Status::ok);
    // The prepared data answers like brute force.
    const std::vector<Ray> rays = testkit::mixed_rays(3, tree, t.triangles, 300);
    for (const Ray& r : rays) EXPECT_TRUE(check_ray<V>(data, tree, t.triangles, r, RayCheck{}));
}

TYPED_TEST(AuxVariant, EmptyAndInvalidTrees) {
    using V = TypeParam;
    const TreeView empty{};
    EXPECT_EQ(V::aux_bytes(empty), 0u);
    typename V::Data data{};
    EXPECT_EQ(V::prepare(empty, {}, data), Status::ok);
    const Ray r{{0, 0, 0}, {1, 1, 1}};
    std::vector<Triangle> none;
    NullObserver obs;
    EXPECT_FALSE((kdtrav::trace<V, Query::closest_hit>(data, none, r, obs).found()));

    testkit::HandTree bad = grid_tree(1, 5);
    bad.view.depth += 1;  // fails validate_tree
    EXPECT_EQ(V::aux_bytes(bad.view), 0u);
    std::vector<std::byte> aux(1 << 16);
    EXPECT_EQ(V::prepare(bad.view, aux, data), Status::invalid_tree);
}

// The byte counts the documentation states.
TEST(AuxMemory, BytesPerNodeAndLeaf) {
    const testkit::TestTree t = testkit::build_test_tree(testkit::random_soup(4, 300));
    ASSERT_TRUE(t.ok());
    const TreeView& tree = t.tree();
    const std::size_t nodes = tree.nodes.size(), leaves = (nodes + 1) / 2, rank = (nodes + 31) / 32 * 8;
    EXPECT_EQ(Ropes::aux_bytes(tree), rank + 48 * leaves);
    EXPECT_EQ(Backtrack::aux_bytes(tree), 28 * nodes);
    std::size_t augmented = 0;
    for (const NodeCell& c : testkit::node_cells(tree)) augmented += c.depth % kSparseBoxLevels == 0;
    EXPECT_EQ(SparseBoxes::aux_bytes(tree), rank + 28 * augmented);
    PreparedVariant<RopeTrees> rt(tree);
    ASSERT_EQ(rt.status, Status::ok);
    EXPECT_EQ(RopeTrees::aux_bytes(tree), rank + 48 * leaves + 8 * rt.data.links.face_nodes.size());
}

// ---------------------------------------------------------------------------------
// The order of ray parameters: proven, or unknown.

TEST(RayParamCompare, SamePlaneAndSameAxis) {
    const WalkRay ray(Ray{{0, 0, 0}, {3, -5, 7}});
    EXPECT_EQ(ray.compare(ray.crossing(0, 3), ray.crossing(0, 3)), Comparison::equal);
    EXPECT_EQ(ray.compare(ray.crossing(0, 3), ray.crossing(0, std::nextafter(3.0f, 9.0f))), Comparison::less);
    // dir[1] < 0: the plane further down is crossed later.
    EXPECT_EQ(ray.compare(ray.crossing(1, -5), ray.crossing(1, std::nextafter(-5.0f, -9.0f))), Comparison::less);
    EXPECT_EQ(ray.compare(RayParam::plain(1.0f), RayParam::plain(1.0f)), Comparison::equal);
    EXPECT_EQ(ray.compare(RayParam::plain(kInf), RayParam::plain(1.0f)), Comparison::greater);
}

// Crossings of different axes equal in exact arithmetic (t = 1 for all three): no
// rounded value can order them, so order() must say unknown, never less or greater.
TEST(RayParamCompare, CoincidencesAreUnknown) {
    const WalkRay ray(Ray{{0, 0, 0}, {3, 5, 7}});
    EXPECT_EQ(ray.compare(ray.crossing(0, 3), ray.crossing(1, 5)), Comparison::unknown);
    EXPECT_EQ(ray.compare(ray.crossing(1, 5), ray.crossing(2, 7)), Comparison::unknown);
    EXPECT_EQ(ray.compare(ray.crossing(0, 3), RayParam::plain(1.0f)), Comparison::unknown);
    EXPECT_EQ(ray.compare(ray.crossing(0, 3), ray.crossing(1, 6)), Comparison::less);
    EXPECT_EQ(ray.compare(ray.crossing(0, 3), RayParam::plain(kInf)), Comparison::less);
    // Tiny and subnormal direction components have enclosures too (a division,
    // docs/robustness.md section 10): crossings at exact t = 2^20 are ordered
    // against t = 2^30 and unknown against another crossing at t = 2^20.
    for (const float d : {0x1p-120f, 0x1p-140f, -0x1p-149f}) {
        const WalkRay tiny(Ray{{0, 0, 0}, {d, 1, 0}});
        const float plane = d * 0x1p20f;
        EXPECT_EQ(tiny.compare(tiny.crossing(0, plane), tiny.crossing(1, 0x1p30f)), Comparison::less) << d;
        EXPECT_EQ(tiny.compare(tiny.crossing(0, plane), tiny.crossing(1, 0x1p20f)), Comparison::unknown) << d;
    }
    // An origin beyond kMaxCoordinate (no enclosure): nothing is ordered across axes.
    const WalkRay far(Ray{{0x1p110f, 0, 0}, {-1, 1, 0}});
    EXPECT_EQ(far.compare(far.crossing(0, 0), far.crossing(1, 1)), Comparison::unknown);
    EXPECT_EQ(far.compare(far.crossing(0, 0), far.crossing(0, 1)), Comparison::greater);
}

// Whatever order() proves holds in exact arithmetic: against integers on dyadic values
// k / 256 (|k| < 2^12), with ties and near-ties common.
TEST(RayParamCompare, NeverWrongAgainstIntegerArithmetic) {
    testkit::Rng rng(77);
    auto value = [&](bool nonzero) {
        int k = 0;
        do k = rng.between(-4095, 4095);
        while (nonzero && k == 0);
        return k;
    };
    std::size_t decided = 0;
    for (int i = 0; i < 200000; ++i) {
        const int o[3] = {value(false), value(false), value(false)};
        const int d[3] = {value(true), value(true), value(true)};
        Ray r;
        for (int a = 0; a < 3; ++a) {
            r.org[a] = static_cast<float>(o[a]) / 256.0f;
            r.dir[a] = static_cast<float>(d[a]) / 256.0f;
        }
        const WalkRay ray(r);
        const int a = static_cast<int>(rng.below(3)), b = static_cast<int>(rng.below(3));
        const int pa = rng.chance(50) ? o[a] + d[a] : value(false);
        const int pb = rng.chance(50) ? o[b] + d[b] + (rng.chance(50) ? 0 : rng.between(-1, 1)) : value(false);
        const RayParam A = ray.crossing(a, static_cast<float>(pa) / 256.0f);
        const RayParam B = ray.crossing(b, static_cast<float>(pb) / 256.0f);
        // sign of (pa - oa) / da - (pb - ob) / db = sign((pa-oa) db - (pb-ob) da) * sign(da db)
        const long long n = static_cast<long long>(pa - o[a]) * d[b] - static_cast<long long>(pb - o[b]) * d[a];
        int expect = n > 0 ? 1 : (n < 0 ? -1 : 0);
        if ((d[a] < 0) != (d[b] < 0)) expect = -expect;
        const Comparison got = ray.compare(A, B);
        if (got != Comparison::unknown) {
            ++decided;
            const int g = got == Comparison::less ? -1 : (got == Comparison::greater ? 1 : 0);
            ASSERT_EQ(g, expect) << i;
        }
        const int t = value(false);
        // (pa - oa) / da against t / 256: the sign of 256 (pa - oa) - t da, times sign(da).
        const long long m = 256LL * (pa - o[a]) - static_cast<long long>(t) * d[a];
        int expect_t = m > 0 ? 1 : (m < 0 ? -1 : 0);
        if (d[a] < 0) expect_t = -expect_t;
        const Comparison got_t = ray.compare(A, RayParam::plain(static_cast<float>(t) / 256.0f));
        if (got_t != Comparison::unknown) {
            ASSERT_EQ(got_t == Comparison::less ? -1 : 1, expect_t)
                << i << " o=" << o[a] << " d=" << d[a] << " p=" << pa << " t=" << t << " bounds " << hex(A.bounds.lo)
                << " " << hex(A.bounds.hi);
        }
    }
    EXPECT_GT(decided, 100000u);  // the filter decides the clear cases
}

// ---------------------------------------------------------------------------------
// Measurements for the report: per-ray work against recursive-direction.

TEST(AuxMeasure, PerRayWorkAgainstRecursiveDirection) {
    const testkit::TestTree t = testkit::build_test_tree(testkit::random_soup(2024, 3000));
    ASSERT_TRUE(t.ok());
    const TreeView& tree = t.tree();
    const TreeStatistics ts = tree_statistics(tree, 15.0f, 20.0f);
    std::printf("scene random_soup(2024, 3000): %zu nodes (%u inner, %u leaves), depth %u\n", tree.nodes.size(),
                ts.inner_nodes, ts.leaves, tree.depth);
    testkit::Rng rng(5);
    struct RaySet {
        const char* name;
        std::vector<Ray> rays;
    };
    RaySet sets[] = {{"random", testkit::random_rays(rng, tree.bounds, 20000)},
                     {"aimed", testkit::aimed_rays(rng, tree.bounds, t.triangles, 20000)}};
    for (const RaySet& set : sets) {
        std::printf("%s rays (%zu), closest hit, per ray:\n", set.name, set.rays.size());
        std::printf("  %-20s %8s %8s %8s %8s %8s %8s %9s %10s\n", "variant", "inner", "leaves", "steps", "prims",
                    "ropes", "backtr", "handed%", "aux bytes");
        auto run = [&]<class V>() {
            PreparedVariant<V> p(tree);
            ASSERT_EQ(p.status, Status::ok);
            TraversalStats total;
            std::size_t handed = 0;
            for (const Ray& r : set.rays) {
                TraversalStats s;
                kdtrav::trace<V, Query::closest_hit>(p.data, t.triangles, r, s);
                handed += s.restarts > 0;
                total.add(s);
            }
            const double n = static_cast<double>(set.rays.size());
            std::printf("  %-20s %8.2f %8.2f %8.2f %8.2f %8.2f %8.2f %9.3f %10zu\n", V::name, total.inner_nodes / n,
                        total.leaves / n, total.steps() / n, total.primitive_tests / n, total.rope_follows / n,
                        total.backtracks / n, 100.0 * static_cast<double>(handed) / n, V::aux_bytes(tree));
            // The walk, not the hand-over, answers ordinary rays.
            if (V::aux_bytes(tree) > 0) {
                EXPECT_LT(static_cast<double>(handed), 0.02 * n) << V::name;
            }
        };
        run.template operator()<RecursiveDirection>();
        run.template operator()<Ropes>();
        run.template operator()<RopeTrees>();
        run.template operator()<Backtrack>();
        run.template operator()<SparseBoxes>();
    }
}

}  // namespace
}  // namespace kdtrav
