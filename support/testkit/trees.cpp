// SPDX-License-Identifier: Apache-2.0
#include "testkit/trees.hpp"

#include <algorithm>
#include <cstdlib>
#include <stdexcept>

#include "mesh.hpp"  // support::bounds_of, support::load_mesh

namespace kdtrav::testkit {

TestTree build_test_tree(std::vector<Triangle> triangles, const BuildConfig& config) {
    TestTree t;
    t.triangles = std::move(triangles);
    t.arena.assign(required_bytes(t.triangles.size(), config), std::byte{0});
    t.result = build(t.triangles, t.arena, config);
    return t;
}

std::vector<NodeCell> node_cells(const TreeView& tree) {
    std::vector<NodeCell> out(tree.nodes.size());
    if (tree.nodes.empty()) return out;
    std::vector<NodeCell> pending{{0, 0, tree.bounds}};
    while (!pending.empty()) {
        const NodeCell item = pending.back();
        pending.pop_back();
        out[item.index] = item;
        const Node& n = tree.nodes[item.index];
        if (n.is_leaf()) continue;
        const int a = n.axis();
        Box left = item.cell, right = item.cell;
        left.hi[a] = std::min(left.hi[a], n.split());
        right.lo[a] = std::max(right.lo[a], n.split());
        pending.push_back({n.right_child(), item.depth + 1, right});
        pending.push_back({item.index + 1, item.depth + 1, left});
    }
    return out;
}

std::vector<NodeCell> inner_cells(const TreeView& tree) {
    std::vector<NodeCell> cells = node_cells(tree);
    std::erase_if(cells, [&](const NodeCell& c) { return tree.nodes[c.index].is_leaf(); });
    return cells;
}

bool bbox_touches(const Triangle& triangle, const Box& box) {
    const Box b = support::bounds_of(triangle);
    for (int a = 0; a < 3; ++a)
        if (b.hi[a] < box.lo[a] || b.lo[a] > box.hi[a]) return false;
    return true;
}

namespace {

// Emits the subtree at preorder[pos] for `cell`: the node, its left subtree right after
// it, then its right subtree.
struct HandMaker {
    std::span<const HandNode> preorder;
    HandTree& out;
    std::size_t pos = 0;

    void make(const Box& cell) {
        if (pos >= preorder.size()) throw std::invalid_argument("make_hand_tree: the preorder ends inside a subtree");
        const HandNode h = preorder[pos++];
        const auto index = static_cast<std::uint32_t>(out.nodes.size());
        out.nodes.emplace_back();
        if (h.leaf) {
            const auto first = static_cast<std::uint32_t>(out.references.size());
            for (std::uint32_t t = 0; t < out.triangles.size(); ++t)
                if (bbox_touches(out.triangles[t], cell)) out.references.push_back(t);
            out.nodes[index] = Node::leaf(first, static_cast<std::uint32_t>(out.references.size()) - first);
            return;
        }
        Box left = cell, right = cell;
        left.hi[h.axis] = h.split;
        right.lo[h.axis] = h.split;
        make(left);
        const auto right_index = static_cast<std::uint32_t>(out.nodes.size());
        make(right);
        out.nodes[index] = Node::inner(h.axis, h.split, right_index);
    }
};

}  // namespace

HandTree make_hand_tree(std::vector<Triangle> triangles, const Box& bounds, std::span<const HandNode> preorder) {
    HandTree t;
    t.triangles = std::move(triangles);
    HandMaker maker{preorder, t};
    maker.make(bounds);
    if (maker.pos != preorder.size())
        throw std::invalid_argument("make_hand_tree: nodes left over after the tree is complete");
    t.view = {t.nodes, t.references, bounds, measure_depth(t.nodes), static_cast<std::uint32_t>(t.triangles.size())};
    return t;
}

bool have_test_meshes() { return std::getenv("KDTRAV_TEST_MESHES") != nullptr; }

std::vector<MeshTree> test_mesh_trees() {
    std::vector<MeshTree> meshes;
    const char* dir = std::getenv("KDTRAV_TEST_MESHES");
    if (!dir) return meshes;
    for (const char* file : {"bunny.obj", "dragon_res2.ply"}) {
        MeshTree m{file, "", {}};
        support::MeshLoadResult loaded = support::load_mesh(std::string(dir) + "/" + file);
        if (!loaded.ok) {
            m.error = loaded.error.message;
        } else {
            m.built = build_test_tree(std::move(loaded.mesh.triangles));
            if (!m.built.ok()) m.error = std::string(file) + ": the build failed";
        }
        meshes.push_back(std::move(m));
    }
    return meshes;
}

}  // namespace kdtrav::testkit
