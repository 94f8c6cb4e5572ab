// SPDX-License-Identifier: Apache-2.0
// Leaf blocks (detail/leaf_blocks.hpp) and leafblock-direction
// (variants/leafblock_direction.hpp): the layout (every reference's triangle bit for bit in
// its lane, zero lanes and blocks after the last, the bytes at every alignment, the
// refusals), and the traversal's answers, node visits, leaf intervals and test counts
// bit-identical to recursive-direction's, with the blocks laid out and gathered, over a
// soup and an indexed mesh. The registry gives the variant every property, the
// exhaustive check and the fuzzers besides (prepared from the tree alone: gathered). The
// lanes of every instruction set against the scalar formulas (shear, filtered sides with
// ties, the miss rule) are tests/test_leaf_lanes_isa.cpp's.
//
// The meshes (bunny, dragon_res2) are read from $KDTRAV_TEST_MESHES when it is set
// (scripts/fetch_meshes.sh puts them there); those cases are skipped otherwise.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

#include "kdtrav/kdtrav.hpp"
#include "kdtrav/variants/leafblock_direction.hpp"
#include "scene.hpp"  // support::PreparedVariant
#include "testkit/describe.hpp"
#include "testkit/rays.hpp"
#include "testkit/reference.hpp"
#include "testkit/rng.hpp"
#include "testkit/scenes.hpp"
#include "testkit/trees.hpp"
#include "testkit/visit_log.hpp"

namespace kdtrav {
namespace {

using namespace kdtrav::detail;
using support::PreparedVariant;
using testkit::describe;
using testkit::same_bits;
using testkit::same_hit;
using testkit::VisitLog;

struct Case {
    std::string name;
    testkit::TestTree built;
};

std::vector<Case> built_cases() {
    std::vector<Case> cases;
    for (testkit::NamedScene& s : testkit::standard_scenes())
        cases.push_back({s.name, testkit::build_test_tree(std::move(s.triangles))});
    cases.push_back({"sphere_64", testkit::build_test_tree(testkit::closed_sphere(64, 3.0f, {0.5f, -0.25f, 1.0f}))});
    cases.push_back({"soup_3001", testkit::build_test_tree(testkit::random_soup(31, 3001))});
    cases.push_back({"dyadic_2000", testkit::build_test_tree(testkit::dyadic_grid_scene(32, 2000))});
    BuildConfig big_leaves;
    big_leaves.traversal_cost = 40.0f;  // few, large leaves: blocks shared by many lanes of one leaf
    cases.push_back({"soup_1500_big_leaves", testkit::build_test_tree(testkit::random_soup(33, 1500), big_leaves)});
    return cases;
}

std::vector<Ray> test_rays(std::uint32_t seed, const TreeView& tree, std::span<const Triangle> triangles,
                           std::size_t count) {
    std::vector<Ray> rays = testkit::with_odd_direction_components(testkit::mixed_rays(seed, tree, triangles, count));
    testkit::Rng rng(seed + 1000);
    for (const Ray& r : testkit::edge_rays(rng, triangles, count / 4)) rays.push_back(r);
    for (const Ray& r : testkit::malformed_rays()) rays.push_back(r);
    return rays;
}

// The soup as an indexed mesh, three vertices per triangle.
struct Indexed {
    std::vector<Vec3> vertices;
    std::vector<IndexTriple> triangles;
    IndexedMesh view() const { return {vertices, triangles}; }
};

Indexed indexed(std::span<const Triangle> soup) {
    Indexed m;
    for (const Triangle& t : soup) {
        const auto i = static_cast<std::uint32_t>(m.vertices.size());
        m.vertices.insert(m.vertices.end(), {t.v0, t.v1, t.v2});
        m.triangles.push_back({i, i + 1, i + 2});
    }
    return m;
}

bool same_triangle(const Triangle& a, const Triangle& b) {
    for (int axis = 0; axis < 3; ++axis)
        if (!same_bits(a.v0[axis], b.v0[axis]) || !same_bits(a.v1[axis], b.v1[axis]) ||
            !same_bits(a.v2[axis], b.v2[axis]))
            return false;
    return true;
}

// Every reference's triangle in its lane, zero lanes after the last, and the
// kMaxBlockGroup - 1 zero blocks after those that a wide group may read.
std::string check_blocks(const TreeView& tree, std::span<const Triangle> soup, const LeafBlocks& blocks) {
    const std::size_t refs = tree.references.size();
    if (blocks.blocks.size() != (refs + 3) / 4 + kMaxBlockGroup - 1)
        return "block count " + std::to_string(blocks.blocks.size());
    for (const TriangleBlock& b : blocks.blocks)
        if (reinterpret_cast<std::uintptr_t>(&b) % 16 != 0) return "a block off its 16-byte alignment";
    for (std::size_t k = 0; k < 4 * blocks.blocks.size(); ++k) {
        const Triangle got = blocks.blocks[k / 4].triangle(static_cast<std::uint32_t>(k % 4));
        const Triangle want = k < refs ? soup[tree.references[k]] : Triangle{};
        if (!same_triangle(got, want)) return "lane " + std::to_string(k) + " holds another triangle";
    }
    return "";
}

// ---------------------------------------------------------------------------------
// The layout.

TEST(LeafBlocks, EveryReferenceInItsLane) {
    for (const Case& c : built_cases()) {
        ASSERT_TRUE(c.built.ok()) << c.name;
        const PreparedVariant<LeafblockDirection> p(c.built.tree(), c.built.triangles);
        ASSERT_EQ(p.status, Status::ok) << c.name;
        EXPECT_EQ(check_blocks(c.built.tree(), c.built.triangles, p.data.blocks), "") << c.name;
        const Indexed m = indexed(c.built.triangles);
        std::vector<std::byte> aux(LeafblockDirection::block_bytes(c.built.tree()));
        LeafblockDirection::Data data{};
        ASSERT_EQ(LeafblockDirection::prepare(c.built.tree(), m.view(), aux, data), Status::ok) << c.name;
        EXPECT_EQ(check_blocks(c.built.tree(), c.built.triangles, data.blocks), "") << c.name << ", indexed";
    }
}

// The checker has teeth: a lane moved, a padding lane not zero.
TEST(LeafBlocks, CheckCatchesDamagedBlocks) {
    const testkit::TestTree t = testkit::build_test_tree(testkit::random_soup(5, 301));
    ASSERT_TRUE(t.ok());
    const PreparedVariant<LeafblockDirection> p(t.tree(), t.triangles);
    ASSERT_EQ(p.status, Status::ok);
    std::vector<TriangleBlock> blocks(p.data.blocks.blocks.begin(), p.data.blocks.blocks.end());
    ASSERT_NE(t.tree().references.size() % 4, 0u) << "the last block has padding lanes";
    std::vector<TriangleBlock> moved = blocks;
    std::swap(moved[0].rows[4][0], moved[0].rows[4][1]);
    EXPECT_NE(check_blocks(t.tree(), t.triangles, {moved}), "");
    std::vector<TriangleBlock> padded = blocks;
    padded.back().rows[0][3] = 1.0f;
    EXPECT_NE(check_blocks(t.tree(), t.triangles, {padded}), "");
}

TEST(LeafBlocks, BytesAtEveryAlignment) {
    const testkit::TestTree t = testkit::build_test_tree(testkit::random_soup(2, 200));
    ASSERT_TRUE(t.ok());
    const TreeView& tree = t.tree();
    const std::size_t need = LeafblockDirection::block_bytes(tree);
    EXPECT_EQ(need, 144 * ((tree.references.size() + 3) / 4 + kMaxBlockGroup - 1) + 15);
    EXPECT_EQ(LeafblockDirection::aux_bytes(tree), 0u) << "prepared from the tree alone it needs no memory";
    std::vector<std::byte> memory(need + 64);
    const std::uintptr_t address = reinterpret_cast<std::uintptr_t>(memory.data());
    const std::size_t to_16 = (16 - address % 16) % 16;
    for (std::size_t offset = 0; offset < 16; ++offset) {
        std::fill(memory.begin(), memory.end(), std::byte{0xAB});
        const std::span<std::byte> aux(memory.data() + to_16 + offset, need);
        LeafblockDirection::Data data{};
        ASSERT_EQ(LeafblockDirection::prepare(tree, std::span<const Triangle>(t.triangles), aux, data), Status::ok)
            << "offset " << offset;
        EXPECT_EQ(check_blocks(tree, t.triangles, data.blocks), "");
        for (std::size_t i = to_16 + offset + need; i < memory.size(); ++i)
            ASSERT_EQ(memory[i], std::byte{0xAB}) << "wrote past block_bytes at offset " << offset;
    }
    // One byte short at the worst alignment (15 bytes to skip) is too little.
    LeafblockDirection::Data data{};
    const std::span<const Triangle> soup(t.triangles);
    EXPECT_EQ(LeafblockDirection::prepare(tree, soup, {memory.data() + to_16 + 1, need - 1}, data),
              Status::arena_too_small);
    EXPECT_TRUE(data.blocks.empty());
    EXPECT_TRUE(data.tree.empty()) << "a failed preparation leaves no half-made data";
    EXPECT_EQ(LeafblockDirection::prepare(tree, soup, {}, data), Status::arena_too_small);
}

TEST(LeafBlocks, RefusesWhatItCannotRead) {
    LeafblockDirection::Data data{};
    const testkit::TestTree t = testkit::build_test_tree(testkit::random_soup(3, 100));
    ASSERT_TRUE(t.ok());
    std::vector<std::byte> aux(LeafblockDirection::block_bytes(t.tree()));
    const std::span<const Triangle> soup(t.triangles);
    EXPECT_EQ(LeafblockDirection::block_bytes(TreeView{}), 0u);
    EXPECT_EQ(LeafblockDirection::prepare(TreeView{}, soup, {}, data), Status::ok);
    TreeView bad = t.tree();
    bad.depth += 1;  // fails validate_tree
    EXPECT_EQ(LeafblockDirection::block_bytes(bad), 0u);
    EXPECT_EQ(LeafblockDirection::prepare(bad, soup, aux, data), Status::invalid_tree);
    EXPECT_EQ(LeafblockDirection::prepare(t.tree(), soup.first(soup.size() - 1), aux, data), Status::invalid_tree)
        << "a mesh without the tree's last primitive";
    Indexed m = indexed(t.triangles);
    m.triangles[t.tree().references[0]][1] = static_cast<std::uint32_t>(m.vertices.size());
    EXPECT_EQ(LeafblockDirection::prepare(t.tree(), m.view(), aux, data), Status::invalid_triangle);
    EXPECT_TRUE(data.blocks.empty());
}

// ---------------------------------------------------------------------------------
// The traversal.

// Every answer, node entered, leaf interval and test count equals recursive-direction's,
// closest and any hit, with the blocks laid out, gathered from the soup and from the
// indexed mesh.
void expect_like_recursive_direction(const std::string& name, const TreeView& tree, std::span<const Triangle> triangles,
                                     std::span<const Ray> rays) {
    const PreparedVariant<RecursiveDirection> ref(tree);
    const PreparedVariant<LeafblockDirection> laid_out(tree, triangles);
    const PreparedVariant<LeafblockDirection> gathered(tree);
    ASSERT_EQ(laid_out.status, Status::ok) << name;
    ASSERT_EQ(gathered.status, Status::ok) << name;
    ASSERT_EQ(laid_out.data.blocks.empty(), tree.references.empty()) << name;
    ASSERT_TRUE(gathered.data.blocks.empty()) << name;
    const Indexed m = indexed(triangles);
    int mismatches = 0;
    for (const Ray& ray : rays) {
        VisitLog want;
        const Hit closest = kdtrav::trace<RecursiveDirection>(ref.data, triangles, ray, want);
        const Hit any = kdtrav::trace<RecursiveDirection, Query::any_hit>(ref.data, triangles, ray);
        const auto check = [&](const char* how, const LeafblockDirection::Data& data, const auto& mesh) {
            VisitLog got;
            TraversalStats any_stats, want_any_stats;
            const Hit c = kdtrav::trace<LeafblockDirection>(data, mesh, ray, got);
            const Hit a = kdtrav::trace<LeafblockDirection, Query::any_hit>(data, mesh, ray, any_stats);
            kdtrav::trace<RecursiveDirection, Query::any_hit>(ref.data, triangles, ray, want_any_stats);
            const bool same = same_hit(c, closest) && same_hit(a, any) && got.entered == want.entered &&
                              got.visited == want.visited && got.primitive_tests == want.primitive_tests &&
                              any_stats.primitive_tests == want_any_stats.primitive_tests;
            if (!same && ++mismatches <= 3)
                ADD_FAILURE() << name << ": leafblock-direction (" << how << ") differs on " << describe(ray)
                              << "\n  closest " << describe(closest) << " vs " << describe(c) << ", any "
                              << describe(any) << " vs " << describe(a) << ", tests " << want.primitive_tests << " vs "
                              << got.primitive_tests;
        };
        check("laid out", laid_out.data, triangles);
        check("gathered", gathered.data, triangles);
        check("gathered, indexed", gathered.data, m.view());
        // A NullObserver takes the path that skips rejected lanes' references.
        if (!same_hit(kdtrav::trace<LeafblockDirection>(laid_out.data, triangles, ray), closest) && ++mismatches <= 3)
            ADD_FAILURE() << name << ": leafblock-direction without an observer differs on " << describe(ray);
        // A budget, and an intersector that is not the triangle test: the per-primitive loop.
        const BoundedHit bounded = kdtrav::trace<LeafblockDirection>(laid_out.data, triangles, ray, Budget{});
        testkit::NeverHit never;
        VisitLog unpruned, want_unpruned;
        kdtrav::trace<LeafblockDirection>(laid_out.data, never, ray, unpruned);
        kdtrav::trace<RecursiveDirection>(ref.data, never, ray, want_unpruned);
        if ((!same_hit(bounded.hit, closest) || unpruned.visited != want_unpruned.visited) && ++mismatches <= 3)
            ADD_FAILURE() << name << ": leafblock-direction's per-primitive loop differs on " << describe(ray);
    }
    EXPECT_EQ(mismatches, 0) << name << ", " << rays.size() << " rays";
}

TEST(LeafblockDirection, LikeRecursiveDirectionOnBuiltTrees) {
    std::uint32_t seed = 1;
    for (const Case& c : built_cases()) {
        const std::vector<Ray> rays = test_rays(seed++, c.built.tree(), c.built.triangles, 800);
        expect_like_recursive_direction(c.name, c.built.tree(), c.built.triangles, rays);
    }
}

// Hand-written trees: a leaf root holding everything (one leaf of many blocks), and leaves
// whose reference ranges start and end inside blocks.
TEST(LeafblockDirection, LikeRecursiveDirectionOnHandTrees) {
    using testkit::HandNode;
    const std::vector<Triangle> tris = testkit::random_soup(41, 61, 4.0f, 1.0f);
    const Box box{{-5, -5, -5}, {5, 5, 5}};
    const HandNode leaf = HandNode::make_leaf();
    const std::vector<HandNode> root_leaf = {leaf};
    const std::vector<HandNode> mixed = {HandNode::inner(0, 0.0f),
                                         HandNode::inner(1, 1.0f),
                                         leaf,
                                         leaf,
                                         HandNode::inner(2, 2.0f),
                                         HandNode::inner(0, 2.5f),
                                         leaf,
                                         leaf,
                                         HandNode::inner(1, -2.0f),
                                         leaf,
                                         leaf};
    std::uint32_t seed = 100;
    for (const auto& preorder : {root_leaf, mixed}) {
        const testkit::HandTree h = testkit::make_hand_tree(tris, box, preorder);
        const std::vector<Ray> rays = test_rays(seed++, h.view, h.triangles, 1500);
        expect_like_recursive_direction(std::to_string(h.nodes.size()) + "-node hand tree", h.view, h.triangles, rays);
    }
}

TEST(LeafblockDirection, LikeRecursiveDirectionOnMeshes) {
    if (!testkit::have_test_meshes()) GTEST_SKIP() << "KDTRAV_TEST_MESHES is not set";
    for (const testkit::MeshTree& m : testkit::test_mesh_trees()) {
        ASSERT_EQ(m.error, "");
        const testkit::TestTree& t = m.built;
        std::vector<Ray> rays = test_rays(7, t.tree(), t.triangles, 4000);
        for (const Ray& r : testkit::uniform_rays(t.tree().bounds, 4000, 8)) rays.push_back(r);
        expect_like_recursive_direction(m.name, t.tree(), t.triangles, rays);
    }
}

}  // namespace
}  // namespace kdtrav
