// SPDX-License-Identifier: Apache-2.0
// Builder invariants (docs/contract.md): valid trees, reference completeness
// under the closed-cell rule decided exactly, exact arena accounting, input validation
// with the primitive's index and reason, determinism, and graceful budget limits.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "kdtrav/kdtrav.hpp"
#include "mesh.hpp"  // support::bounds_of
#include "testkit/describe.hpp"
#include "testkit/scenes.hpp"
#include "testkit/trees.hpp"

#ifdef KDTRAV_TEST_HAVE_CGAL
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Intersections_3/Iso_cuboid_3_Segment_3.h>
#include <CGAL/Intersections_3/Iso_cuboid_3_Triangle_3.h>
#endif

namespace kdtrav {
namespace {

using testkit::NamedScene;
using testkit::TestTree;

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// ---------------------------------------------------------------------------------
// The exact oracle: does a float triangle touch a closed (possibly flat) float box?

#ifdef KDTRAV_TEST_HAVE_CGAL
using K = CGAL::Exact_predicates_exact_constructions_kernel;

K::Point_3 exact_point(Vec3 v) {
    // float -> double is exact, and EPECK keeps the double exactly.
    return {static_cast<double>(v[0]), static_cast<double>(v[1]), static_cast<double>(v[2])};
}

bool exact_touches(const Triangle& t, const Box& box) {
    const K::Iso_cuboid_3 cuboid(exact_point(box.lo), exact_point(box.hi));
    const K::Point_3 a = exact_point(t.v0), b = exact_point(t.v1), c = exact_point(t.v2);
    const K::Triangle_3 tri(a, b, c);
    if (!tri.is_degenerate()) return CGAL::do_intersect(tri, cuboid);
    // Zero-area triangles: CGAL's triangle test needs a supporting plane, so decide the
    // point or the segment the triangle is.
    if (a == b && b == c) return !cuboid.has_on_unbounded_side(a);
    const auto ab = CGAL::squared_distance(a, b), bc = CGAL::squared_distance(b, c), ca = CGAL::squared_distance(c, a);
    if (ab >= bc && ab >= ca) return CGAL::do_intersect(K::Segment_3(a, b), cuboid);
    if (bc >= ca) return CGAL::do_intersect(K::Segment_3(b, c), cuboid);
    return CGAL::do_intersect(K::Segment_3(c, a), cuboid);
}
#endif

// Checks RC (docs/contract.md): every leaf references every triangle that touches
// its closed cell, decided exactly; and, what the builder's clipping guarantees for the
// extra references it may keep, every referenced triangle's bounding box touches the
// closed cell.
void expect_reference_completeness(const std::vector<Triangle>& tris, const TreeView& tree, const std::string& name) {
#ifndef KDTRAV_TEST_HAVE_CGAL
    GTEST_SKIP() << "built without CGAL: the exact reference-completeness check is skipped";
#else
    std::vector<char> referenced(tris.size(), 0);
    int reported = 0;
    std::uint64_t missing = 0, implausible = 0;
    for (const testkit::NodeCell& c : testkit::node_cells(tree)) {
        const Node& n = tree.nodes[c.index];
        if (!n.is_leaf()) continue;
        std::fill(referenced.begin(), referenced.end(), 0);
        for (std::uint32_t k = 0; k < n.reference_count(); ++k) {
            const std::uint32_t prim = tree.references[n.first_reference() + k];
            referenced[prim] = 1;
            if (!testkit::bbox_touches(tris[prim], c.cell)) {
                ++implausible;
                if (reported++ < 5)
                    ADD_FAILURE() << name << ": leaf " << c.index << " references triangle " << prim
                                  << " whose bounding box does not touch the cell";
            }
        }
        for (std::uint32_t prim = 0; prim < tris.size(); ++prim) {
            // A triangle whose bounding box misses the closed cell cannot touch it;
            // only the rest needs the exact test.
            if (referenced[prim] || !testkit::bbox_touches(tris[prim], c.cell)) continue;
            if (exact_touches(tris[prim], c.cell)) {
                ++missing;
                if (reported++ < 5)
                    ADD_FAILURE() << name << ": leaf " << c.index << " (depth " << c.depth << ", cell lo "
                                  << testkit::describe(c.cell.lo) << " hi " << testkit::describe(c.cell.hi)
                                  << ") misses triangle " << prim << " " << testkit::describe(tris[prim])
                                  << ", which touches the closed cell";
            }
        }
    }
    EXPECT_EQ(missing, 0u) << name << ": references missing";
    EXPECT_EQ(implausible, 0u) << name << ": implausible references";
#endif
}

// Every invariant of a successful build.
void expect_valid_build(const std::vector<Triangle>& tris, const BuildResult& r, const BuildConfig& config,
                        const std::string& name) {
    ASSERT_EQ(r.status, Status::ok) << name << ": " << status_name(r.status);
    const TreeView& tree = r.tree;
    ASSERT_EQ(validate_tree(tree), Status::ok) << name;
    EXPECT_LE(tree.depth, resolved_max_depth(tris.size(), config)) << name;
    EXPECT_LE(tree.depth, kMaxTreeDepth) << name;
    EXPECT_EQ(tree.primitive_count, tris.size()) << name;
    EXPECT_EQ(r.bytes_used, tree.nodes.size() * sizeof(Node) + tree.references.size() * sizeof(std::uint32_t)) << name;
    EXPECT_LE(tree.references.size(), max_references(tris.size(), config)) << name;
    EXPECT_LE(tree.nodes.size(), 2 * max_references(tris.size(), config) + 1) << name;
    // One contiguous block: the references follow the nodes.
    EXPECT_EQ(reinterpret_cast<const std::byte*>(tree.references.data()),
              reinterpret_cast<const std::byte*>(tree.nodes.data() + tree.nodes.size()))
        << name;
    if (tris.empty()) {
        EXPECT_TRUE(tree.bounds.lo == Vec3{} && tree.bounds.hi == Vec3{}) << name;
    } else {
        const Box b = support::bounds_of(tris);
        EXPECT_TRUE(tree.bounds.lo == b.lo && tree.bounds.hi == b.hi) << name << ": bounds are not the scene box";
    }
    // The leaves' reference ranges add up to the reference array.
    const TreeStatistics s = tree_statistics(tree, config.traversal_cost, config.intersection_cost);
    EXPECT_EQ(s.inner_nodes + s.leaves, tree.nodes.size()) << name;
    EXPECT_EQ(s.references, tree.references.size()) << name;
    expect_reference_completeness(tris, tree, name);
}

std::vector<BuildConfig> configs() {
    std::vector<BuildConfig> c(8);
    c[1].traversal_cost = 1.0f;    // cheap steps: deep trees with many small and empty cells
    c[2].max_depth = 3;            // shallow: big leaves
    c[3].reference_budget = 1.0f;  // tight: splits refused
    for (int i = 4; i < 8; ++i) c[i].method = SplitMethod::binned;
    c[5].bins = 2;
    c[6].bins = 256;
    c[6].traversal_cost = 1.0f;
    c[7].reference_budget = 1.0f;
    return c;
}
const char* const kConfigNames[] = {"default",   "deep",          "max_depth_3",     "budget_1",
                                    "binned_32", "binned_2_bins", "binned_256_deep", "binned_budget_1"};

TEST(Builder, StandardScenesGiveValidCompleteTrees) {
    const std::vector<BuildConfig> cs = configs();
    for (const NamedScene& s : testkit::standard_scenes())
        for (std::size_t i = 0; i < cs.size(); ++i) {
            const TestTree t = testkit::build_test_tree(s.triangles, cs[i]);
            expect_valid_build(t.triangles, t.result, cs[i], s.name + "/" + kConfigNames[i]);
        }
}

TEST(Builder, MoreRandomScenesGiveValidCompleteTrees) {
    for (std::uint32_t seed = 100; seed < 130; ++seed) {
        std::vector<Triangle> tris;
        switch (seed % 4) {
            case 0: tris = testkit::random_soup(seed, 20 + seed % 7 * 30); break;
            case 1: tris = testkit::dyadic_grid_scene(seed, 40 + seed % 5 * 20, 2, 4); break;
            case 2: tris = testkit::box_scene(seed, 3 + seed % 6); break;
            default: tris = testkit::degenerate_scene(seed, 30 + seed % 3 * 25); break;
        }
        BuildConfig config;
        config.traversal_cost = (seed % 3 == 0) ? 2.0f : 15.0f;
        const TestTree t = testkit::build_test_tree(tris, config);
        expect_valid_build(t.triangles, t.result, config, "seed " + std::to_string(seed));
    }
}

#ifdef KDTRAV_TEST_HAVE_CGAL
TEST(Builder, ExactOracleDecidesContacts) {
    const Box cube{{0, 0, 0}, {1, 1, 1}};
    const Box flat{{0, 0, 1}, {1, 1, 1}};     // zero thickness in z
    const Box segment{{0, 0, 0}, {1, 0, 0}};  // zero thickness in y and z
    const Box point{{1, 1, 1}, {1, 1, 1}};
    const float above = std::nextafter(1.0f, 2.0f);
    // Touching the cube in one vertex, from outside.
    EXPECT_TRUE(exact_touches({{1, 1, 1}, {2, 1, 1}, {1, 2, 2}}, cube));
    EXPECT_FALSE(exact_touches({{above, 1, 1}, {2, 1, 1}, {1, 2, 2}}, cube));
    // A triangle whose bounding box overlaps the cube but which passes beside its corner:
    // x + y = 2.5 never reaches the cube (x + y <= 2 there).
    EXPECT_FALSE(exact_touches({{2.5f, 0, 0.5f}, {0, 2.5f, 0.5f}, {1.25f, 1.25f, -3}}, cube));
    EXPECT_TRUE(exact_touches({{2, 0, 0.5f}, {0, 2, 0.5f}, {1, 1, -3}}, cube));  // x + y = 2: the edge
    // Flat and lower-dimensional boxes.
    EXPECT_TRUE(exact_touches({{0.5f, 0.5f, 1}, {3, 0.5f, 5}, {0.5f, 3, 5}}, flat));
    EXPECT_FALSE(exact_touches({{0.5f, 0.5f, above}, {3, 0.5f, 5}, {0.5f, 3, 5}}, flat));
    EXPECT_TRUE(exact_touches({{0.5f, -1, -1}, {0.5f, 1, -1}, {0.5f, 0, 1}}, segment));
    EXPECT_TRUE(exact_touches({{0, 0, 0}, {2, 2, 2}, {2, 2, 3}}, point));  // through the point (1,1,1)
    EXPECT_FALSE(exact_touches({{0, 0, 0}, {2, 2, above * 2}, {2, 2, 3}}, point));
    // Degenerate triangles: a point and a segment.
    EXPECT_TRUE(exact_touches({{1, 0.5f, 0.5f}, {1, 0.5f, 0.5f}, {1, 0.5f, 0.5f}}, cube));
    EXPECT_FALSE(exact_touches({{above, 0.5f, 0.5f}, {above, 0.5f, 0.5f}, {above, 0.5f, 0.5f}}, cube));
    EXPECT_TRUE(exact_touches({{2, 0.5f, 0.5f}, {-1, 0.5f, 0.5f}, {0.5f, 0.5f, 0.5f}}, cube));
    EXPECT_TRUE(exact_touches({{2, 0, 1}, {0, 2, 1}, {1, 1, 1}}, flat));  // collinear, on the flat box's face
    EXPECT_FALSE(exact_touches({{2, 0.1f, 1}, {0.1f, 2, 1}, {1.05f, 1.05f, 1}}, point));
}
#endif

TEST(Builder, PlanarTrianglesOnSplitPlanesAreReferencedOnBothSides) {
    // Walls in the planes x = 0, 1, 2 and boxes sharing those planes: the sweep puts
    // splits on them, and the closed-cell rule puts the walls into both children.
    std::vector<Triangle> tris;
    for (int k = 0; k <= 2; ++k) {
        const auto x = static_cast<float>(k);
        tris.push_back({{x, 0, 0}, {x, 2, 0}, {x, 0, 2}});
        tris.push_back({{x, 2, 2}, {x, 0, 2}, {x, 2, 0}});
    }
    for (const Triangle& t : testkit::box_scene(3, 10, 2)) tris.push_back(t);
    for (const BuildConfig& config : configs()) {
        const TestTree t = testkit::build_test_tree(tris, config);
        expect_valid_build(t.triangles, t.result, config, "walls");
    }
}

// ---------------------------------------------------------------------------------
// Memory.

TEST(Builder, RequiredBytesIsExactlyEnoughAtEveryAlignment) {
    for (const NamedScene& s : testkit::standard_scenes())
        for (const SplitMethod method : {SplitMethod::sweep, SplitMethod::binned}) {
            BuildConfig config;
            config.method = method;
            const std::size_t need = required_bytes(s.triangles.size(), config);
            ASSERT_GT(need, 0u);
            // 8-aligned storage with room for every offset and a guard band.
            constexpr std::size_t kGuard = 64;
            std::vector<std::uint64_t> storage((need + 8 + kGuard) / 8 + 1);
            auto* base = reinterpret_cast<std::byte*>(storage.data());
            for (std::size_t offset = 0; offset < 8; ++offset) {
                std::memset(base, 0xA5, storage.size() * 8);
                const std::span<std::byte> arena(base + offset, need);
                const BuildResult r = build(s.triangles, arena, config);
                ASSERT_EQ(r.status, Status::ok) << s.name << " offset " << offset;
                ASSERT_EQ(validate_tree(r.tree), Status::ok) << s.name;
                // The tree lies at the arena's (aligned) start, and nothing beyond it is written.
                const auto* first = reinterpret_cast<const std::byte*>(r.tree.nodes.data());
                EXPECT_GE(first, arena.data());
                EXPECT_LT(first, arena.data() + 8);
                EXPECT_LE(first + r.bytes_used, arena.data() + arena.size());
                bool guard_intact = true;
                for (std::byte* p = arena.data() + arena.size(); p < base + storage.size() * 8; ++p)
                    guard_intact &= *p == std::byte{0xA5};
                for (std::byte* p = base; p < arena.data(); ++p) guard_intact &= *p == std::byte{0xA5};
                EXPECT_TRUE(guard_intact) << s.name << ": the build wrote outside its arena (offset " << offset << ")";
            }
        }
}

TEST(Builder, TooSmallArenaIsReportedWithTheBytesNeeded) {
    for (const NamedScene& s : testkit::standard_scenes())
        for (const SplitMethod method : {SplitMethod::sweep, SplitMethod::binned}) {
            BuildConfig config;
            config.method = method;
            const std::size_t need = required_bytes(s.triangles.size(), config);
            std::vector<std::uint64_t> storage(need / 8 + 2);
            auto* base = reinterpret_cast<std::byte*>(storage.data());
            auto expect_too_small = [&](std::span<std::byte> arena, const char* what) {
                const BuildResult r = build(s.triangles, arena, config);
                EXPECT_EQ(r.status, Status::arena_too_small) << s.name << ": " << what;
                EXPECT_EQ(r.bytes_needed, need) << s.name << ": " << what;
                EXPECT_TRUE(r.tree.empty()) << s.name << ": " << what;
                EXPECT_TRUE(r.tree.references.empty()) << s.name << ": " << what;
                EXPECT_EQ(r.bytes_used, 0u) << s.name << ": " << what;
            };
            // At the worst alignment (7 bytes to skip), one byte short fails.
            expect_too_small({base + 1, need - 1}, "worst alignment, required_bytes - 1");
            // 8-aligned, the 7 bytes of alignment slack are not needed, but one more is.
            expect_too_small({base, need - 8}, "8-aligned, required_bytes - 8");
            expect_too_small({base, need / 2}, "half");
            expect_too_small({}, "empty arena");
        }
}

// compact() copies a finished tree into memory of exactly compact_bytes() (the build's
// bytes_used): the same nodes and references bit for bit, a view that validates and points
// only into the new memory, nothing written beyond it; one byte short, or a misaligned start
// without the 7 bytes of slack, is arena_too_small with nothing written.
TEST(Builder, CompactMovesATreeIntoExactlyItsSize) {
    for (const NamedScene& s : testkit::standard_scenes())
        for (const SplitMethod method : {SplitMethod::sweep, SplitMethod::binned}) {
            BuildConfig config;
            config.method = method;
            const TestTree t = testkit::build_test_tree(s.triangles, config);
            ASSERT_EQ(t.result.status, Status::ok) << s.name;
            const TreeView& tree = t.result.tree;
            const std::size_t need = compact_bytes(tree);
            ASSERT_EQ(need, t.result.bytes_used) << s.name;
            constexpr std::size_t kGuard = 64;
            std::vector<std::uint64_t> storage((need + 8 + kGuard) / 8 + 1);
            auto* base = reinterpret_cast<std::byte*>(storage.data());
            const auto untouched = [&](const std::byte* from) {
                return std::all_of(from, static_cast<const std::byte*>(base + storage.size() * 8),
                                   [](std::byte b) { return b == std::byte{0xA5}; });
            };
            std::memset(base, 0xA5, storage.size() * 8);
            EXPECT_EQ(compact(tree, {base, need - 1}).status, Status::arena_too_small) << s.name;
            EXPECT_EQ(compact(tree, {base + 1, need + 6}).status, Status::arena_too_small) << s.name;
            EXPECT_EQ(compact(tree, {base, need - 1}).bytes_needed, need) << s.name;
            EXPECT_TRUE(untouched(base)) << s.name << ": a refused compact wrote";
            for (const std::size_t offset : {std::size_t{0}, std::size_t{1}}) {
                std::memset(base, 0xA5, storage.size() * 8);
                const CompactResult c = compact(tree, {base + offset, need + 7 * offset});
                ASSERT_EQ(c.status, Status::ok) << s.name;
                ASSERT_EQ(validate_tree(c.tree), Status::ok) << s.name;
                const auto* first = reinterpret_cast<const std::byte*>(c.tree.nodes.data());
                const auto* last =
                    reinterpret_cast<const std::byte*>(c.tree.references.data() + c.tree.references.size());
                EXPECT_GE(first, base + offset) << s.name;
                EXPECT_EQ(last - first, static_cast<std::ptrdiff_t>(need)) << s.name;
                EXPECT_TRUE(untouched(base + offset + need + 7 * offset))
                    << s.name << ": compact wrote beyond its memory";
                ASSERT_EQ(c.tree.nodes.size(), tree.nodes.size());
                ASSERT_EQ(c.tree.references.size(), tree.references.size());
                EXPECT_EQ(std::memcmp(c.tree.nodes.data(), tree.nodes.data(), sizeof(Node) * tree.nodes.size()), 0);
                EXPECT_TRUE(std::equal(tree.references.begin(), tree.references.end(), c.tree.references.begin()));
                EXPECT_EQ(c.tree.depth, tree.depth);
                EXPECT_EQ(c.tree.primitive_count, tree.primitive_count);
                EXPECT_TRUE(c.tree.bounds.lo == tree.bounds.lo && c.tree.bounds.hi == tree.bounds.hi);
            }
        }
}

TEST(Builder, RequiredBytesGrowsWithTheReferenceBudget) {
    BuildConfig small, large;
    small.reference_budget = 1.0f;
    large.reference_budget = 8.0f;
    EXPECT_LT(required_bytes(1000, small), required_bytes(1000, large));
    EXPECT_LT(required_bytes(10, BuildConfig{}), required_bytes(1000, BuildConfig{}));
    // Budgets below 1 are treated as 1.
    BuildConfig tiny;
    tiny.reference_budget = 0.0f;
    EXPECT_EQ(required_bytes(1000, tiny), required_bytes(1000, small));
}

// Issue 11's bound for the default config: at most 150 bytes per triangle (the sweep's
// pool is 120, the references 16, the side marks 1, plus 24 KiB of radix histograms).
TEST(Builder, RequiredBytesOfTheDefaultConfigIsAtMost150PerTriangle) {
    for (const std::size_t n : {std::size_t{10000}, std::size_t{871414}, std::size_t{1} << 24, std::size_t{1} << 28})
        EXPECT_LE(required_bytes(n), 150 * n) << n << " triangles";
}

// ---------------------------------------------------------------------------------
// Input validation.

TEST(Builder, RejectsInvalidVerticesWithIndexAndReason) {
    const std::vector<Triangle> good = testkit::random_soup(31, 12);
    const float too_large = std::nextafter(kMaxCoordinate, kInf);
    struct Bad {
        float value;
        InvalidTriangle reason;
        const char* name;
    };
    const Bad bads[] = {
        {kNaN, InvalidTriangle::non_finite_vertex, "NaN"},
        {-kNaN, InvalidTriangle::non_finite_vertex, "-NaN"},
        {kInf, InvalidTriangle::non_finite_vertex, "+inf"},
        {-kInf, InvalidTriangle::non_finite_vertex, "-inf"},
        {too_large, InvalidTriangle::vertex_too_large, "2^100 + 1 ulp"},
        {-too_large, InvalidTriangle::vertex_too_large, "-(2^100 + 1 ulp)"},
        {1e31f, InvalidTriangle::vertex_too_large, "1e31"},
        {std::numeric_limits<float>::max(), InvalidTriangle::vertex_too_large, "FLT_MAX"},
        {-std::numeric_limits<float>::max(), InvalidTriangle::vertex_too_large, "-FLT_MAX"},
    };
    const std::size_t arena_size = required_bytes(good.size(), BuildConfig{});
    std::vector<std::byte> arena(arena_size);
    for (const Bad& bad : bads)
        for (std::uint32_t index : {0u, 5u, 11u})
            for (int vertex = 0; vertex < 3; ++vertex)
                for (int axis = 0; axis < 3; ++axis) {
                    std::vector<Triangle> tris = good;
                    Vec3* v[3] = {&tris[index].v0, &tris[index].v1, &tris[index].v2};
                    (*v[vertex])[axis] = bad.value;
                    const BuildResult r = build(tris, arena);
                    const std::string what = std::string(bad.name) + " at triangle " + std::to_string(index) +
                                             " vertex " + std::to_string(vertex) + " axis " + std::to_string(axis);
                    EXPECT_EQ(r.status, Status::invalid_triangle) << what;
                    EXPECT_EQ(r.bad_triangle, index) << what;
                    EXPECT_EQ(r.reason, bad.reason) << what;
                    EXPECT_TRUE(r.tree.empty()) << what;
                }
    // With several bad triangles the first is reported.
    std::vector<Triangle> tris = good;
    tris[9].v2[1] = kInf;
    tris[4].v1[0] = too_large;
    tris[7].v0[2] = kNaN;
    const BuildResult r = build(tris, arena);
    EXPECT_EQ(r.status, Status::invalid_triangle);
    EXPECT_EQ(r.bad_triangle, 4u);
    EXPECT_EQ(r.reason, InvalidTriangle::vertex_too_large);
}

TEST(Builder, AcceptsCoordinatesUpToTheLimit) {
    // Exactly +-2^100, the largest accepted magnitude, and subnormal coordinates.
    const float m = kMaxCoordinate;
    const float sub = std::numeric_limits<float>::denorm_min();
    std::vector<Triangle> tris = {
        {{-m, -m, -m}, {m, -m, -m}, {-m, m, m}}, {{m, m, m}, {m, m - 0x1p80f, m}, {m, m, m - 0x1p80f}},
        {{0, 0, 0}, {sub, 0, 0}, {0, sub, sub}}, {{-sub, -sub, 0}, {0x1p-140f, 0, 0}, {0, 0x1p-140f, 0}},
        {{1, 1, 1}, {2, 1, 1}, {1, 2, 1}},
    };
    for (const Triangle& t : testkit::scaled_to(testkit::random_soup(3, 40), m)) tris.push_back(t);
    for (const BuildConfig& config : configs()) {
        const TestTree t = testkit::build_test_tree(tris, config);
        expect_valid_build(t.triangles, t.result, config, "limits");
    }
}

TEST(Builder, HugeAndTinyMagnitudes) {
    for (float magnitude : {1e30f, 1e-30f, 0x1p-120f, 1e20f, 1e-20f}) {
        for (std::uint32_t seed = 0; seed < 3; ++seed) {
            const std::vector<Triangle> base = seed == 0 ? testkit::random_soup(40 + seed, 150)
                                                         : (seed == 1 ? testkit::dyadic_grid_scene(40 + seed, 150)
                                                                      : testkit::box_scene(40 + seed, 10));
            const std::vector<Triangle> tris = testkit::scaled_to(base, magnitude);
            const BuildConfig config;
            const TestTree t = testkit::build_test_tree(tris, config);
            expect_valid_build(t.triangles, t.result, config,
                               "magnitude " + testkit::hex(magnitude) + " seed " + std::to_string(seed));
            // The shape of the tree does not depend on a power-of-two scale, apart from
            // subnormal underflow.
            if (magnitude >= 1e-30f && seed == 1) {
                const TestTree unscaled = testkit::build_test_tree(testkit::scaled_to(base, 1.0f), config);
                ASSERT_TRUE(unscaled.ok());
                EXPECT_EQ(unscaled.tree().nodes.size(), t.tree().nodes.size());
                EXPECT_EQ(unscaled.tree().references.size(), t.tree().references.size());
            }
        }
    }
}

// ---------------------------------------------------------------------------------
// Small inputs.

TEST(Builder, ZeroTriangles) {
    const BuildConfig config;
    const TestTree t = testkit::build_test_tree({}, config);
    ASSERT_TRUE(t.ok());
    ASSERT_EQ(t.tree().nodes.size(), 1u);
    EXPECT_TRUE(t.tree().nodes[0].is_leaf());
    EXPECT_EQ(t.tree().nodes[0].reference_count(), 0u);
    EXPECT_TRUE(t.tree().references.empty());
    EXPECT_EQ(t.tree().depth, 0u);
    EXPECT_EQ(t.result.bytes_used, sizeof(Node));
    expect_valid_build(t.triangles, t.result, config, "empty");
}

TEST(Builder, OneTriangle) {
    const std::vector<Triangle> singles = {
        {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}},
        {{-3, 2, 7}, {5, -1, 0.5f}, {0.25f, 4, -2}},
        {{1, 1, 1}, {1, 1, 1}, {1, 1, 1}},  // a point
        {{0, 0, 0}, {1, 1, 1}, {2, 2, 2}},  // a segment
        {{0, 0, 0}, {0, 0, 1}, {0, 1, 0}},  // axis-aligned
        {{1e30f, 1e30f, 1e30f}, {-1e30f, 1e30f, 1e30f}, {1e30f, -1e30f, -1e30f}},
        {{1e-30f, 0, 0}, {0, 1e-30f, 0}, {0, 0, 1e-30f}},
    };
    for (std::size_t i = 0; i < singles.size(); ++i)
        for (const BuildConfig& config : configs()) {
            const TestTree t = testkit::build_test_tree({singles[i]}, config);
            expect_valid_build(t.triangles, t.result, config, "single " + std::to_string(i));
            ASSERT_TRUE(t.ok());
            EXPECT_GE(t.tree().references.size(), 1u);
        }
}

TEST(Builder, DuplicatedTriangles) {
    std::vector<Triangle> tris(50, Triangle{{0, 0, 0}, {1, 0, 0}, {0, 1, 1}});
    for (const Triangle& t : testkit::random_soup(8, 30)) {
        tris.push_back(t);
        tris.push_back(t);
    }
    for (const BuildConfig& config : configs()) {
        const TestTree t = testkit::build_test_tree(tris, config);
        expect_valid_build(t.triangles, t.result, config, "duplicates");
    }
}

// ---------------------------------------------------------------------------------
// Determinism, budgets, limits, reporting.

TEST(Builder, IsDeterministic) {
    for (const NamedScene& s : testkit::standard_scenes())
        for (const SplitMethod method : {SplitMethod::sweep, SplitMethod::binned}) {
            BuildConfig config;
            config.method = method;
            const std::size_t need = required_bytes(s.triangles.size(), config);
            std::vector<std::byte> a(need, std::byte{0x00}), b(need + 3, std::byte{0xFF});
            const BuildResult ra = build(s.triangles, a, config);
            const BuildResult rb = build(s.triangles, std::span<std::byte>(b).subspan(3), config);
            ASSERT_EQ(ra.status, Status::ok) << s.name;
            ASSERT_EQ(rb.status, Status::ok) << s.name;
            ASSERT_EQ(ra.bytes_used, rb.bytes_used) << s.name;
            EXPECT_EQ(ra.tree.depth, rb.tree.depth) << s.name;
            EXPECT_EQ(ra.budget_exhausted, rb.budget_exhausted) << s.name;
            EXPECT_EQ(std::memcmp(ra.tree.nodes.data(), rb.tree.nodes.data(), ra.bytes_used), 0)
                << s.name << ": two builds differ";
        }
}

TEST(Builder, ReferenceBudgetExhaustionStillGivesACompleteTree) {
    // Large, overlapping triangles: nearly every split duplicates references.
    const std::vector<Triangle> tris = testkit::random_soup(77, 300, 2.0f, 6.0f);
    bool exhausted = false;
    for (float budget : {1.0f, 1.05f, 1.5f}) {
        BuildConfig config;
        config.reference_budget = budget;
        config.traversal_cost = 2.0f;
        const TestTree t = testkit::build_test_tree(tris, config);
        expect_valid_build(t.triangles, t.result, config, "budget " + std::to_string(budget));
        exhausted |= t.result.budget_exhausted;
    }
    EXPECT_TRUE(exhausted) << "the scene no longer exhausts the budget: pick a harder one";
    // A generous budget on a scene of small disjoint triangles is not exhausted.
    const TestTree easy = testkit::build_test_tree(testkit::random_soup(78, 50, 50.0f, 0.1f));
    ASSERT_TRUE(easy.ok());
    EXPECT_FALSE(easy.result.budget_exhausted);
}

// The sweep keeps its nodes and events in one pool of required_bytes() and refuses a
// search or a split that would not fit (event_sweep.hpp). Where that binds, the tree is
// still complete and valid, and nothing is written outside the arena: this is what an
// underestimate in the room checks would break. Large overlapping triangles straddle
// nearly every plane; with a reference budget that never binds, a refused split can only
// be the pool's.
TEST(Builder, PoolShortageStillGivesACompleteTree) {
    int refused = 0;
    for (std::uint32_t seed = 0; seed < 12; ++seed)
        for (const std::size_t n : {40u, 150u, 300u}) {
            const std::vector<Triangle> tris = testkit::random_soup(300 + seed, n, 2.0f, 4.0f + seed);
            BuildConfig config;
            config.reference_budget = 64.0f;
            config.traversal_cost = 1.0f;
            const std::size_t need = required_bytes(tris.size(), config);
            constexpr std::size_t kGuard = 1024;  // before and after the arena
            std::vector<std::uint64_t> storage((need + 2 * kGuard) / 8 + 1, 0xA5A5A5A5A5A5A5A5ull);
            auto* const first = reinterpret_cast<std::byte*>(storage.data());
            auto* const last = first + storage.size() * 8;
            const BuildResult r = build(tris, {first + kGuard, need}, config);
            const std::string name = (testing::Message() << "soup " << seed << "/" << n).GetString();
            expect_valid_build(tris, r, config, name);
            const auto intact = [](std::byte b) { return b == std::byte{0xA5}; };
            EXPECT_TRUE(std::all_of(first, first + kGuard, intact) && std::all_of(first + kGuard + need, last, intact))
                << name << ": the build wrote outside its arena";
            EXPECT_LT(r.tree.references.size(), max_references(tris.size(), config)) << name;
            refused += r.budget_exhausted;
        }
    EXPECT_GT(refused, 0) << "no scene is short of pool: pick harder ones";
}

TEST(Builder, RespectsMaxDepth) {
    const std::vector<Triangle> tris = testkit::random_soup(90, 400);
    for (std::uint32_t max_depth : {1u, 2u, 5u, 9u, 64u, 65u, 1000u}) {
        BuildConfig config;
        config.max_depth = max_depth;
        config.traversal_cost = 1.0f;
        const TestTree t = testkit::build_test_tree(tris, config);
        expect_valid_build(t.triangles, t.result, config, "max_depth " + std::to_string(max_depth));
        EXPECT_LE(t.tree().depth, std::min(max_depth, kMaxTreeDepth));
    }
    EXPECT_EQ(resolved_max_depth(400, BuildConfig{}), 19u);  // round(8 + 1.3 log2 400)
    BuildConfig deep;
    deep.max_depth = 1000;
    EXPECT_EQ(resolved_max_depth(400, deep), kMaxTreeDepth);
}

struct ProgressLog {
    std::vector<float> fractions;
    static void record(void* context, float f) { static_cast<ProgressLog*>(context)->fractions.push_back(f); }
};

TEST(Builder, ProgressIsMonotonicAndEndsAtOne) {
    ProgressLog log;
    log.fractions.reserve(1000);
    BuildConfig config;
    config.progress = &ProgressLog::record;
    config.progress_context = &log;
    const TestTree t = testkit::build_test_tree(testkit::random_soup(91, 500), config);
    ASSERT_TRUE(t.ok());
    ASSERT_FALSE(log.fractions.empty());
    EXPECT_EQ(log.fractions.back(), 1.0f);
    for (std::size_t i = 1; i < log.fractions.size(); ++i) EXPECT_LE(log.fractions[i - 1], log.fractions[i]);
    for (float f : log.fractions) {
        EXPECT_GE(f, 0.0f);
        EXPECT_LE(f, 1.0f);
    }
}

}  // namespace
}  // namespace kdtrav
