// SPDX-License-Identifier: Apache-2.0
// ropes: stackless traversal over neighbor links, six per leaf, pushed down as far as
// they go, with the leaf cells stored (MacDonald & Booth 1990; Havran, Bittner, Zara
// 1998; Popov et al., "Stackless kd-tree traversal for high performance GPU ray
// tracing", EG 2007; survey section 3.3.2, cases 1 and 2a). Data: ropes.hpp.
//
// After a leaf, follow the link of its exit face (detail/leaf_walk.hpp: exit_cell) and descend
// from the link's target to the leaf holding the ray beyond the exit point
// (descend_to_germ, the classification of cross_split). The target's cell contains the
// whole face and the space just beyond it, and a proven exit lies inside the face, so
// the descent always ends in the next leaf along the ray. Where the exit or a descent
// cannot be decided from rounded values (the ray within rounding of a cell edge or
// vertex), the rest of the ray is handed to kd-push-down (detail/leaf_walk.hpp).
//
// Step bound (docs/variants/auxiliary.md): the walk visits each leaf at most once (its
// exits strictly increase), reaching each by one descent of at most depth inner nodes,
// and may start one more descent that stops undecided; a hand-over adds at most
// hand_over_max_steps. So
//     steps <= leaves * (depth + 1) + depth + hand_over_max_steps(tree),
//     rope follows <= leaves.
#pragma once
#include <cstddef>
#include <span>

#include "kdtrav/detail/ropes.hpp"

namespace kdtrav {

namespace detail {

// The step bound of ropes and rope-trees (above; a face tree is no deeper than the tree).
constexpr std::uint64_t neighbor_link_max_steps(const TreeView& tree) {
    const std::uint64_t leaves = (tree.nodes.size() + 1) / 2;  // a full binary tree
    return leaves * (std::uint64_t{tree.depth} + 1) + tree.depth + hand_over_max_steps(tree);
}

struct RopeWalk {
    const TreeView& tree;
    const RopeData& ropes;

    template <class Observer>
    std::uint32_t first(const WalkRay& ray, const RayParam& start, LeafPosition& at, Observer& observer) {
        return enter(ray, 0, start, at, observer);
    }
    template <class Observer>
    std::uint32_t next(const WalkRay& ray, LeafPosition& at, const CellExit& exit, Observer& observer) {
        const std::uint32_t link = ropes.of(at.index).link[face_slot(exit.axis, !ray.negative(exit.axis))];
        if (link == kNoLink) return kNoLink;  // the face lies on the scene box
        observer.rope_follow();
        return enter(ray, link, exit.t, at, observer);
    }
    template <class Observer>
    std::uint32_t enter(const WalkRay& ray, std::uint32_t node, const RayParam& tau, LeafPosition& at,
                        Observer& observer) {
        Box unused;
        const std::uint32_t leaf = descend_to_germ<false>(tree, ray, node, tau, unused, observer, [](std::uint32_t) {});
        if (leaf != kUndecided) at = {leaf, ropes.of(leaf).cell};
        return leaf;
    }
};

}  // namespace detail

struct Ropes {
    static constexpr const char* name = "ropes";

    struct Data {
        TreeView tree;
        detail::RopeData ropes;
    };

    static std::size_t aux_bytes(const TreeView& tree) { return detail::rope_bytes(tree); }
    static Status prepare(const TreeView& tree, std::span<std::byte> aux, Data& out) {
        out.tree = tree;
        const Status s = detail::build_ropes(tree, aux, out.ropes);
        if (s != Status::ok) out = {};
        return s;
    }
    static std::uint64_t max_steps(const Data& d) { return detail::neighbor_link_max_steps(d.tree); }
    static std::uint64_t max_tests(const Data& d) { return detail::leaf_walk_max_tests(d.tree); }

    template <Query Q, class Intersector, class Observer>
    static Hit trace(const Data& d, const Ray& ray, const Intersector& intersector, Observer& observer) {
        detail::RopeWalk walk{d.tree, d.ropes};
        return detail::walk_leaves<Q>(d.tree, ray, walk, intersector, observer);
    }
};

}  // namespace kdtrav
