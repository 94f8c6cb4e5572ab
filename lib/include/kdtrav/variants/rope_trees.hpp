// SPDX-License-Identifier: Apache-2.0
// rope-trees: neighbor links whose indirect links are replaced by 2D neighbor-link
// trees over the face (Havran, Bittner, Zara, "Ray tracing with rope trees", SCCG 1998;
// survey sections 3.3 and 3.4, case 2b). Data and exactly what a face tree is:
// rope_trees.hpp.
//
// After a leaf, take the link of its exit face: a direct link is the next leaf; a face
// tree is searched for the leaf holding the ray beyond the exit point, classifying only
// the splits that cut the face (germ_child, the classification every descent uses).
// Undecidable coincidences hand the rest of the ray to kd-push-down (detail/leaf_walk.hpp).
//
// Step bound: as ropes (variants/ropes.hpp), leaves * (depth + 1) + depth +
// hand_over_max_steps;
// the inner nodes a face-tree search classifies are reported as those kd nodes.
#pragma once
#include <cstddef>
#include <span>

#include "kdtrav/detail/rope_trees.hpp"
#include "kdtrav/variants/ropes.hpp"

namespace kdtrav {

namespace detail {

struct RopeTreeWalk {
    const TreeView& tree;
    const RopeTreeData& links;

    template <class Observer>
    std::uint32_t first(const WalkRay& ray, const RayParam& start, LeafPosition& at, Observer& observer) {
        Box unused;
        const std::uint32_t leaf = descend_to_germ<false>(tree, ray, 0, start, unused, observer, [](std::uint32_t) {});
        if (leaf != kUndecided) at = {leaf, links.of(leaf).cell};
        return leaf;
    }
    template <class Observer>
    std::uint32_t next(const WalkRay& ray, LeafPosition& at, const CellExit& exit, Observer& observer) {
        const std::uint32_t link = links.of(at.index).link[face_slot(exit.axis, !ray.negative(exit.axis))];
        if (link == kNoLink) return kNoLink;  // the face lies on the scene box
        observer.rope_follow();
        const std::uint32_t leaf = (link & kFaceTreeLink) ? search(ray, link & ~kFaceTreeLink, exit.t, observer) : link;
        if (leaf != kUndecided) at = {leaf, links.of(leaf).cell};
        return leaf;
    }
    // A face tree's children are the restrictions of the kd node's children, so the
    // kd classification picks between them.
    template <class Observer>
    std::uint32_t search(const WalkRay& ray, std::uint32_t f, const RayParam& tau, Observer& observer) {
        while (true) {
            const FaceTreeNode& n = links.face_nodes[f];
            if (n.right == kFaceTreeLeaf) return n.kd_node;
            observer.inner_node(n.kd_node);
            const std::uint32_t child = germ_child(ray, tree.nodes[n.kd_node], n.kd_node, tau);
            if (child == kUndecided) return kUndecided;
            f = child == n.kd_node + 1 ? f + 1 : n.right;
        }
    }
};

}  // namespace detail

struct RopeTrees {
    static constexpr const char* name = "rope-trees";

    struct Data {
        TreeView tree;
        detail::RopeTreeData links;
    };

    static std::size_t aux_bytes(const TreeView& tree) { return detail::rope_tree_bytes(tree); }
    static Status prepare(const TreeView& tree, std::span<std::byte> aux, Data& out) {
        out.tree = tree;
        const Status s = detail::build_rope_trees(tree, aux, out.links);
        if (s != Status::ok) out = {};
        return s;
    }
    static std::uint64_t max_steps(const Data& d) { return detail::neighbor_link_max_steps(d.tree); }
    static std::uint64_t max_tests(const Data& d) { return detail::leaf_walk_max_tests(d.tree); }

    template <Query Q, class Intersector, class Observer>
    static Hit trace(const Data& d, const Ray& ray, const Intersector& intersector, Observer& observer) {
        detail::RopeTreeWalk walk{d.tree, d.links};
        return detail::walk_leaves<Q>(d.tree, ray, walk, intersector, observer);
    }
};

}  // namespace kdtrav
