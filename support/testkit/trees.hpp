// SPDX-License-Identifier: Apache-2.0
// Trees to test on: built by the library into memory they own, or written by hand to
// put splits exactly where a test needs them (flat cells, splits on box faces or outside
// their cells, chains deeper than any stack); and the closed cell of every node, which
// the ray generators, the builder's checks and the oracle all start from.
#pragma once
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "kdtrav/build.hpp"
#include "kdtrav/tree.hpp"

namespace kdtrav::testkit {

// A built tree owning its triangles and arena. Movable (the vectors' buffers move with
// it), not copyable (the view points into the arena).
struct TestTree {
    std::vector<Triangle> triangles;
    std::vector<std::byte> arena;
    BuildResult result;

    TestTree() = default;
    TestTree(TestTree&&) = default;
    TestTree& operator=(TestTree&&) = default;
    TestTree(const TestTree&) = delete;
    TestTree& operator=(const TestTree&) = delete;

    const TreeView& tree() const { return result.tree; }
    bool ok() const { return result.status == Status::ok; }
};

// Builds into an arena of exactly required_bytes().
TestTree build_test_tree(std::vector<Triangle> triangles, const BuildConfig& config = {});

// The meshes of the tests' mesh cases (bunny.obj, dragon_res2.ply), read from the
// directory $KDTRAV_TEST_MESHES and built; none when it is not set. A mesh that cannot
// be read or built keeps its error (what, where) and an empty tree.
struct MeshTree {
    std::string name, error;
    TestTree built;
};
bool have_test_meshes();
std::vector<MeshTree> test_mesh_trees();

// A node of a structurally valid tree with its closed cell (the parent's cell
// intersected with the child's closed half-space, as every traversal sees it, so a
// split outside its node's cell leaves the other child the whole cell) and its depth.
struct NodeCell {
    std::uint32_t index = 0;
    std::uint32_t depth = 0;
    Box cell;
};
// Every node, in index order (node_cells(tree)[i].index == i).
std::vector<NodeCell> node_cells(const TreeView& tree);
// The inner nodes only, in index order.
std::vector<NodeCell> inner_cells(const TreeView& tree);

// Whether a triangle's bounding box touches a closed box (float comparisons, exact).
bool bbox_touches(const Triangle& triangle, const Box& box);

// A tree written by hand: nodes in depth-first order from a preorder description, leaves
// referencing every triangle whose bounding box touches the leaf's closed cell (a
// superset of the triangles touching it, so reference completeness holds).
struct HandNode {
    bool leaf = true;
    int axis = 0;
    float split = 0.0f;

    static HandNode inner(int axis, float split) { return {false, axis, split}; }
    static HandNode make_leaf() { return {}; }
};
struct HandTree {
    std::vector<Triangle> triangles;
    std::vector<Node> nodes;
    std::vector<std::uint32_t> references;
    TreeView view;  // depth from measure_depth(); points into the vectors above

    HandTree() = default;
    HandTree(HandTree&&) = default;
    HandTree& operator=(HandTree&&) = default;
    HandTree(const HandTree&) = delete;
    HandTree& operator=(const HandTree&) = delete;
};
// Throws std::invalid_argument unless `preorder` describes exactly one tree.
HandTree make_hand_tree(std::vector<Triangle> triangles, const Box& bounds, std::span<const HandNode> preorder);

}  // namespace kdtrav::testkit
