// SPDX-License-Identifier: Apache-2.0
// Builds the neighbor-link trees of rope_trees.hpp into caller memory: the links of
// ropes.cpp, with each indirect link replaced by the face tree below its target.
#include "kdtrav/detail/rope_trees.hpp"

#include "aux_cells.hpp"

namespace kdtrav::detail {
namespace {

struct RopeTreeLayout {
    RankWord* words;
    LeafLinks* leaves;
    FaceTreeNode* face_nodes;
};

RopeTreeLayout carve(detail::Carver& carver, const TreeView& tree, std::uint32_t leaves, std::uint64_t face_nodes) {
    RopeTreeLayout l;
    l.words = carver.take<RankWord>(static_cast<std::size_t>(NodeRank::words_for(tree.nodes.size())));
    l.leaves = carver.take<LeafLinks>(leaves);
    l.face_nodes = carver.take<FaceTreeNode>(static_cast<std::size_t>(face_nodes));
    return l;
}

// The face tree of a face below `root`, a node whose split cuts the face: its nodes in
// preorder (left child right after its parent), written to out[0..) when out is not
// null, with right-child indices offset by `base`. Returns the node count (below 2^31:
// at most the subtree's nodes). The pending right children are those of cutting
// ancestors of the current node: at most depth.
std::uint64_t face_tree(const TreeView& tree, const Box& cell, int axis, bool hi_face, std::uint32_t root,
                        FaceTreeNode* out, std::uint64_t base) {
    struct Pending {
        std::uint32_t kd;
        std::uint32_t parent;  // local index of the face node whose right child this is
    };
    Pending stack[kMaxTreeDepth + 1];
    std::uint32_t size = 0;
    std::uint64_t count = 0;
    std::uint32_t index = root;
    while (true) {
        while (true) {
            const Node node = tree.nodes[index];
            if (node.is_leaf()) {
                if (out) out[count] = {index, kFaceTreeLeaf};
                ++count;
                break;
            }
            const std::uint32_t child = detail::face_child(node, index, cell, axis, hi_face);
            if (child != kNoLink) {  // a split that does not cut the face: not in the face tree
                index = child;
                continue;
            }
            if (out) out[count] = {index, 0};
            stack[size++] = {node.right_child(), static_cast<std::uint32_t>(count)};
            ++count;
            index = index + 1;
        }
        if (size == 0) return count;
        const Pending p = stack[--size];
        if (out) out[p.parent].right = static_cast<std::uint32_t>(base + count);
        index = p.kd;
    }
}

// Calls f(link_slot, cell, axis, hi_face, target) for every face of every leaf in
// index order (link_slot counts faces: 6 per leaf), and g(leaf_ordinal, cell) per leaf.
template <class Leaf, class Face>
void for_each_face(const TreeView& tree, Leaf&& leaf, Face&& face) {
    std::uint32_t ordinal = 0;
    detail::for_each_place(tree, 1, [&](std::uint32_t, const Node& node, const detail::NodePlace& place) {
        if (!node.is_leaf()) return;
        const Box& cell = place.cell;
        leaf(ordinal, cell);
        for (int a = 0; a < 3; ++a)
            for (int hi = 0; hi < 2; ++hi) {
                const std::uint32_t target = cell.empty() ? kNoLink : detail::rope_target(tree, cell, a, hi != 0);
                face(ordinal, cell, a, hi != 0, target);
            }
        ++ordinal;
    });
}

// Total face tree nodes: indirect links only (a direct link needs none).
std::uint64_t count_face_nodes(const TreeView& tree) {
    std::uint64_t total = 0;
    for_each_face(
        tree, [](std::uint32_t, const Box&) {},
        [&](std::uint32_t, const Box& cell, int a, bool hi, std::uint32_t target) {
            if (target != kNoLink && !tree.nodes[target].is_leaf())
                total += face_tree(tree, cell, a, hi, target, nullptr, 0);
        });
    return total;
}

}  // namespace

std::size_t rope_tree_bytes(const TreeView& tree) {
    if (tree.empty() || validate_tree(tree) != Status::ok) return 0;
    const std::uint64_t face_nodes = count_face_nodes(tree);
    if (face_nodes >= kFaceTreeLink) return SIZE_MAX;
    detail::Carver carver({});
    carve(carver, tree, detail::count_leaves(tree), face_nodes);
    return detail::to_size(carver.used());
}

Status build_rope_trees(const TreeView& tree, std::span<std::byte> aux, RopeTreeData& out) {
    out = {};
    if (tree.empty()) return Status::ok;
    if (validate_tree(tree) != Status::ok) return Status::invalid_tree;
    const std::uint64_t face_nodes = count_face_nodes(tree);
    if (face_nodes >= kFaceTreeLink) return Status::arena_too_small;
    const std::uint32_t leaves = detail::count_leaves(tree);
    detail::Carver carver(detail::align4(aux));
    const RopeTreeLayout l = carve(carver, tree, leaves, face_nodes);
    if (!carver.fits()) return Status::arena_too_small;

    const std::size_t words = static_cast<std::size_t>(NodeRank::words_for(tree.nodes.size()));
    detail::fill_rank(l.words, tree.nodes.size(), [&](std::uint32_t i) { return tree.nodes[i].is_leaf(); });
    std::uint64_t used = 0;
    for_each_face(
        tree, [&](std::uint32_t ordinal, const Box& cell) { l.leaves[ordinal].cell = cell; },
        [&](std::uint32_t ordinal, const Box& cell, int a, bool hi, std::uint32_t target) {
            std::uint32_t& link = l.leaves[ordinal].link[face_slot(a, hi)];
            if (target == kNoLink || tree.nodes[target].is_leaf()) {
                link = target;  // none, or a direct link
                return;
            }
            link = kFaceTreeLink | static_cast<std::uint32_t>(used);
            used += face_tree(tree, cell, a, hi, target, l.face_nodes + used, used);
        });
    out.leaf_rank.words = {l.words, words};
    out.leaves = {l.leaves, leaves};
    out.face_nodes = {l.face_nodes, static_cast<std::size_t>(face_nodes)};
    return Status::ok;
}

}  // namespace kdtrav::detail
