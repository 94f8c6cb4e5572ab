// SPDX-License-Identifier: Apache-2.0
// The cache-line treelet layout (detail/treelets.hpp) and treelet-direction
// (variants/treelet_direction.hpp): the layout's structure (every canonical node exactly
// once, in its slot or as a leaf link, with its split and axis; links in range; blocks on
// cache lines; aux_bytes at every alignment), and the traversal's answers, node visits and
// leaf intervals bit-identical to recursive-direction's on the standard scenes, larger
// built trees and hand-written ones, with the hazard rays of the test kit. The registry
// gives the variant every property, the exhaustive check and the fuzzers besides.
//
// The meshes (bunny, dragon_res2) are read from $KDTRAV_TEST_MESHES when it is set
// (scripts/fetch_meshes.sh puts them there); those cases are skipped otherwise.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

#include "kdtrav/kdtrav.hpp"
#include "kdtrav/variants/treelet_direction.hpp"
#include "scene.hpp"  // support::PreparedVariant
#include "testkit/describe.hpp"
#include "testkit/rays.hpp"
#include "testkit/reference.hpp"  // testkit::same_hit
#include "testkit/rng.hpp"
#include "testkit/scenes.hpp"
#include "testkit/trees.hpp"
#include "testkit/visit_log.hpp"

namespace kdtrav {
namespace {

using namespace kdtrav::detail;
using support::PreparedVariant;
using testkit::describe;
using testkit::same_hit;
using testkit::VisitLog;

// ---------------------------------------------------------------------------------
// The structure check: the layout rebuilt into the canonical tree, node by node.

struct LayoutCheck {
    const TreeView& tree;
    const TreeletLayout& layout;
    std::vector<int> seen;        // per canonical node: how often the layout holds it
    std::vector<int> links_used;  // per block * 8 + link: how often a descent reads it
    std::string error;

    void fail(const std::string& what) {
        if (error.empty()) error = what;
    }

    // Position `position` must stand for canonical node `index`, and so must its subtree.
    // Recursion depth: the tree's depth (<= 64).
    void check(std::uint32_t position, std::uint32_t index) {
        if (!error.empty()) return;
        const Node node = tree.nodes[index];
        ++seen[index];
        if (position & kTreeletLeaf) {
            const bool empty = (position & kTreeletEmpty) != 0;
            if (!node.is_leaf() || (position & kTreeletIndex) != index || empty != (node.reference_count() == 0))
                fail("node " + std::to_string(index) + ": leaf link " + std::to_string(position & ~kTreeletLeaf));
            return;
        }
        const std::uint32_t block = position >> 3, slot = position & 7u;
        if (block >= layout.blocks.size() || slot >= kTreeletSlots)
            return fail("node " + std::to_string(index) + ": position out of range");
        const TreeletBlock& b = layout.blocks[block];
        if (node.is_leaf() || !b.inner(slot) || static_cast<int>(b.code(slot)) != node.axis() ||
            std::bit_cast<std::uint32_t>(b.split[slot]) != node.word0())
            return fail("node " + std::to_string(index) + ": block " + std::to_string(block) + " slot " +
                        std::to_string(slot) + " holds another node");
        if (slot == 0 && layout.roots[block] != index) fail("block " + std::to_string(block) + ": wrong root");
        if (layout.canonical(tree, block, slot) != index) fail("canonical() of node " + std::to_string(index));
        const std::uint32_t children[2] = {index + 1, node.right_child()};
        for (std::uint32_t side = 0; side < 2; ++side) {
            const std::uint32_t child_slot = 2 * slot + 1 + side;
            if (!b.inner(child_slot)) {
                const std::uint32_t link = b.link[kFirstLink[child_slot]];
                ++links_used[block * kTreeletLinks + kFirstLink[child_slot]];
                if (!(link & kTreeletLeaf) && (link & 7u) != 0) fail("a link into the middle of a block");
                if (!(link & kTreeletLeaf) && (link >> 3) <= block) fail("a link to an earlier block");
            }
            check(resolve_slot(b, position & ~7u, child_slot), children[side]);
        }
    }

    void run() {
        seen.assign(tree.nodes.size(), 0);
        links_used.assign(layout.blocks.size() * kTreeletLinks, 0);
        for (const TreeletBlock& b : layout.blocks)
            if (reinterpret_cast<std::uintptr_t>(&b) % 64 != 0) return fail("a block off its cache line");
        for (std::size_t i = 1; i < layout.roots.size(); ++i)
            if (layout.roots[i - 1] >= layout.roots[i]) return fail("roots not ascending");
        for (const TreeletBlock& b : layout.blocks)
            if (b.codes >> (2 * kTreeletSlots) != 0xFFFFFFFFu >> (2 * kTreeletSlots))
                return fail("a virtual slot claims an inner node");
        check(layout.root_position(), 0);
        for (std::size_t i = 0; i < seen.size() && error.empty(); ++i)
            if (seen[i] != 1) fail("node " + std::to_string(i) + " appears " + std::to_string(seen[i]) + " times");
        // A descent reads each used link once; every other link word is kUnusedLink.
        for (std::size_t i = 0; i < links_used.size() && error.empty(); ++i) {
            const std::uint32_t link = layout.blocks[i / kTreeletLinks].link[i % kTreeletLinks];
            if (links_used[i] > 1 || (links_used[i] == 0 && link != kUnusedLink))
                fail("link " + std::to_string(i % kTreeletLinks) + " of block " + std::to_string(i / kTreeletLinks) +
                     " is read " + std::to_string(links_used[i]) + " times");
        }
    }
};

std::string check_layout(const TreeView& tree, const TreeletLayout& layout) {
    LayoutCheck c{tree, layout, {}, {}, {}};
    c.run();
    return c.error;
}

std::uint32_t depth3_inner_nodes(const TreeView& tree) {
    std::uint32_t count = 0;
    for (const testkit::NodeCell& c : testkit::node_cells(tree))
        count += !tree.nodes[c.index].is_leaf() && c.depth % 3 == 0;
    return count;
}

// ---------------------------------------------------------------------------------
// Trees and rays.

struct Case {
    std::string name;
    testkit::TestTree built;
};

std::vector<Case> built_cases() {
    std::vector<Case> cases;
    for (testkit::NamedScene& s : testkit::standard_scenes())
        cases.push_back({s.name, testkit::build_test_tree(std::move(s.triangles))});
    cases.push_back({"sphere_64", testkit::build_test_tree(testkit::closed_sphere(64, 3.0f, {0.5f, -0.25f, 1.0f}))});
    cases.push_back({"soup_4000", testkit::build_test_tree(testkit::random_soup(31, 4000))});
    cases.push_back({"dyadic_2000", testkit::build_test_tree(testkit::dyadic_grid_scene(32, 2000))});
    BuildConfig cheap;
    cheap.traversal_cost = 1.0f;  // deep trees with many small leaves
    cases.push_back({"soup_1500_deep", testkit::build_test_tree(testkit::random_soup(33, 1500), cheap)});
    return cases;
}

// Hand-written trees: a leaf root (no blocks), a chain as deep as any stack, and a tree
// with leaves at every level of its first block.
std::vector<testkit::HandTree> hand_trees() {
    using testkit::HandNode;
    const std::vector<Triangle> tris = testkit::random_soup(41, 60, 4.0f, 1.0f);
    const Box box{{-5, -5, -5}, {5, 5, 5}};
    std::vector<testkit::HandTree> trees;
    const HandNode leaf = HandNode::make_leaf();
    trees.push_back(testkit::make_hand_tree(tris, box, std::vector<HandNode>{leaf}));
    std::vector<HandNode> chain;
    for (int i = 0; i < 63; ++i) chain.push_back(HandNode::inner(i % 3, -4.0f + 8.0f * static_cast<float>(i) / 64.0f));
    for (int i = 0; i < 64; ++i) chain.push_back(leaf);
    trees.push_back(testkit::make_hand_tree(tris, box, chain));
    const std::vector<HandNode> mixed = {HandNode::inner(0, 0.0f),
                                         HandNode::inner(1, 1.0f),
                                         leaf,
                                         HandNode::inner(2, -1.0f),
                                         leaf,
                                         leaf,
                                         HandNode::inner(2, 2.0f),
                                         HandNode::inner(0, 2.0f),
                                         leaf,
                                         HandNode::inner(1, -2.0f),
                                         leaf,
                                         leaf,
                                         HandNode::inner(0, 3.0f),
                                         leaf,
                                         HandNode::inner(1, 3.0f),
                                         leaf,
                                         leaf};
    trees.push_back(testkit::make_hand_tree(tris, box, mixed));
    return trees;
}

std::vector<Ray> test_rays(std::uint32_t seed, const TreeView& tree, std::span<const Triangle> triangles,
                           std::size_t count) {
    std::vector<Ray> rays = testkit::mixed_rays(seed, tree, triangles, count);
    testkit::Rng rng(seed + 1000);
    for (const Ray& r : testkit::random_rays(rng, tree.bounds, count / 4)) rays.push_back(r);
    // Untrusted direction components (below 2^-100, subnormal): their split distances are
    // divisions, which the SSE2 planes redo lane by lane.
    for (std::size_t i = 0; i < count / 8; ++i) {
        Ray r = rays[i];
        r.dir[i % 3] = i % 2 ? 0x1p-110f : -1e-40f;
        rays.push_back(r);
    }
    for (const Ray& r : testkit::malformed_rays()) rays.push_back(r);
    return rays;
}

// Every answer, every node entered (by canonical index) and every leaf interval equal
// recursive-direction's, with and without hits pruning the walk.
void expect_like_recursive_direction(const std::string& name, const TreeView& tree, std::span<const Triangle> triangles,
                                     std::span<const Ray> rays) {
    const PreparedVariant<RecursiveDirection> ref(tree);
    const PreparedVariant<TreeletDirection> treelets(tree);
    ASSERT_EQ(treelets.status, Status::ok) << name;
    ASSERT_EQ(check_layout(tree, treelets.data.layout), "") << name;
    int mismatches = 0;
    for (const Ray& ray : rays) {
        VisitLog a, b, c, d;
        const Hit ha = kdtrav::trace<RecursiveDirection>(ref.data, triangles, ray, a);
        const Hit hb = kdtrav::trace<TreeletDirection>(treelets.data, triangles, ray, b);
        const Hit any_a = kdtrav::trace<RecursiveDirection, Query::any_hit>(ref.data, triangles, ray);
        const Hit any_b = kdtrav::trace<TreeletDirection, Query::any_hit>(treelets.data, triangles, ray);
        testkit::NeverHit never;
        kdtrav::trace<RecursiveDirection>(ref.data, never, ray, c);
        kdtrav::trace<TreeletDirection>(treelets.data, never, ray, d);
        const bool same = same_hit(ha, hb) && same_hit(any_a, any_b) && a.entered == b.entered &&
                          a.visited == b.visited && c.entered == d.entered && c.visited == d.visited;
        if (!same && ++mismatches <= 3)
            ADD_FAILURE() << name << ": treelet-direction differs from recursive-direction on " << describe(ray)
                          << "\n  closest " << describe(ha) << " vs " << describe(hb) << ", any " << describe(any_a)
                          << " vs " << describe(any_b) << ", nodes entered " << a.entered.size() << " vs "
                          << b.entered.size() << " (unpruned " << c.entered.size() << " vs " << d.entered.size() << ")";
    }
    EXPECT_EQ(mismatches, 0) << name << ", " << rays.size() << " rays";
}

// ---------------------------------------------------------------------------------
// The layout.

TEST(TreeletLayout, EveryNodeOnceInItsSlot) {
    std::uint32_t cases = 0;
    for (const Case& c : built_cases()) {
        ASSERT_TRUE(c.built.ok()) << c.name;
        const PreparedVariant<TreeletDirection> p(c.built.tree());
        ASSERT_EQ(p.status, Status::ok) << c.name;
        EXPECT_EQ(check_layout(c.built.tree(), p.data.layout), "") << c.name;
        EXPECT_EQ(p.data.layout.blocks.size(), depth3_inner_nodes(c.built.tree())) << c.name;
        cases += p.data.layout.blocks.size() > 1;
    }
    EXPECT_GE(cases, 10u) << "most scenes have trees of several blocks";
    for (const testkit::HandTree& h : hand_trees()) {
        const PreparedVariant<TreeletDirection> p(h.view);
        ASSERT_EQ(p.status, Status::ok);
        EXPECT_EQ(check_layout(h.view, p.data.layout), "") << h.nodes.size() << " nodes";
        EXPECT_EQ(p.data.layout.blocks.size(), depth3_inner_nodes(h.view));
    }
}

// The checker has teeth: a wrong axis, a wrong link, a swapped pair of children.
TEST(TreeletLayout, CheckCatchesDamagedLayouts) {
    const testkit::TestTree t = testkit::build_test_tree(testkit::random_soup(5, 500));
    ASSERT_TRUE(t.ok());
    const PreparedVariant<TreeletDirection> p(t.tree());
    ASSERT_EQ(p.status, Status::ok);
    ASSERT_GT(p.data.layout.blocks.size(), 2u);
    std::vector<TreeletBlock> blocks(p.data.layout.blocks.begin(), p.data.layout.blocks.end());
    const auto damaged = [&](auto&& damage) {
        std::vector<TreeletBlock> copy = blocks;
        damage(copy[0]);
        const TreeletLayout layout{copy, p.data.layout.roots};
        return check_layout(t.tree(), layout);
    };
    EXPECT_NE(damaged([](TreeletBlock& b) { b.codes ^= 1u; }), "");
    EXPECT_NE(damaged([](TreeletBlock& b) { b.split[0] = std::nextafter(b.split[0], 1e30f); }), "");
    EXPECT_NE(damaged([](TreeletBlock& b) {
                  for (std::uint32_t& link : b.link)
                      if (link != kUnusedLink) {
                          link = kUnusedLink;
                          break;
                      }
              }),
              "");
    EXPECT_NE(damaged([](TreeletBlock& b) { std::swap(b.link[0], b.link[1]); }), "");
    const std::string printed = damaged([](TreeletBlock& b) { b.codes ^= 1u; });
    std::printf("a flipped axis bit: %s\n", printed.c_str());
}

TEST(TreeletLayout, BytesAtEveryAlignment) {
    const testkit::TestTree t = testkit::build_test_tree(testkit::random_soup(2, 200));
    ASSERT_TRUE(t.ok());
    const TreeView& tree = t.tree();
    const std::size_t need = TreeletDirection::aux_bytes(tree);
    const std::size_t blocks = depth3_inner_nodes(tree);
    EXPECT_EQ(need, 68 * blocks + 63);
    std::vector<std::byte> memory(need + 256);
    const std::uintptr_t address = reinterpret_cast<std::uintptr_t>(memory.data());
    const std::size_t to_line = (64 - address % 64) % 64;
    for (std::size_t offset = 0; offset < 64; ++offset) {
        std::fill(memory.begin(), memory.end(), std::byte{0xAB});
        const std::span<std::byte> aux(memory.data() + to_line + offset, need);
        TreeletDirection::Data data{};
        ASSERT_EQ(TreeletDirection::prepare(tree, aux, data), Status::ok) << "offset " << offset;
        EXPECT_EQ(check_layout(tree, data.layout), "");
        for (std::size_t i = to_line + offset + need; i < memory.size(); ++i)
            ASSERT_EQ(memory[i], std::byte{0xAB}) << "wrote past aux_bytes at offset " << offset;
    }
    // One byte short at the worst alignment (63 bytes to skip) is too little.
    TreeletDirection::Data data{};
    EXPECT_EQ(TreeletDirection::prepare(tree, {memory.data() + to_line + 1, need - 1}, data), Status::arena_too_small);
    EXPECT_TRUE(data.layout.blocks.empty());
    EXPECT_EQ(TreeletDirection::prepare(tree, {}, data), Status::arena_too_small);
}

TEST(TreeletLayout, EmptyLeafRootAndInvalidTrees) {
    TreeletDirection::Data data{};
    EXPECT_EQ(TreeletDirection::aux_bytes(TreeView{}), 0u);
    EXPECT_EQ(TreeletDirection::prepare(TreeView{}, {}, data), Status::ok);
    const std::vector<testkit::HandTree> hands = hand_trees();
    EXPECT_EQ(TreeletDirection::aux_bytes(hands[0].view), 0u) << "a leaf root needs no block";
    EXPECT_EQ(TreeletDirection::prepare(hands[0].view, {}, data), Status::ok);
    TreeView bad = hands[1].view;
    bad.depth += 1;  // fails validate_tree
    EXPECT_EQ(TreeletDirection::aux_bytes(bad), 0u);
    std::vector<std::byte> aux(1 << 16);
    EXPECT_EQ(TreeletDirection::prepare(bad, aux, data), Status::invalid_tree);
}

// ---------------------------------------------------------------------------------
// The traversal.

TEST(TreeletDirection, LikeRecursiveDirectionOnBuiltTrees) {
    std::uint32_t seed = 1;
    for (const Case& c : built_cases()) {
        const std::vector<Ray> rays = test_rays(seed++, c.built.tree(), c.built.triangles, 800);
        expect_like_recursive_direction(c.name, c.built.tree(), c.built.triangles, rays);
    }
}

TEST(TreeletDirection, LikeRecursiveDirectionOnHandTrees) {
    std::uint32_t seed = 100;
    for (const testkit::HandTree& h : hand_trees()) {
        const std::vector<Ray> rays = test_rays(seed++, h.view, h.triangles, 1500);
        expect_like_recursive_direction(std::to_string(h.nodes.size()) + "-node hand tree", h.view, h.triangles, rays);
    }
}

TEST(TreeletDirection, LikeRecursiveDirectionOnMeshes) {
    if (!testkit::have_test_meshes()) GTEST_SKIP() << "KDTRAV_TEST_MESHES is not set";
    for (const testkit::MeshTree& m : testkit::test_mesh_trees()) {
        ASSERT_EQ(m.error, "");
        const testkit::TestTree& t = m.built;
        std::vector<Ray> rays = test_rays(7, t.tree(), t.triangles, 6000);
        for (const Ray& r : testkit::uniform_rays(t.tree().bounds, 4000, 8)) rays.push_back(r);
        expect_like_recursive_direction(m.name, t.tree(), t.triangles, rays);
    }
}

}  // namespace
}  // namespace kdtrav
