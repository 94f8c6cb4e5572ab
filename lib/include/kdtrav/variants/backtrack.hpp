// SPDX-License-Identifier: Apache-2.0
// backtrack: kd-backtrack (Foley & Sugerman, "KD-tree acceleration structures for a GPU
// raytracer", Graphics Hardware 2005; survey section 5.1.1, Algorithm 3): every node has
// its cell and a parent link. After a leaf, climb until the node's box contains the rest
// of the ray (holds the ray beyond the leaf's exit point: detail/leaf_walk.hpp, holds_germ),
// then descend from there to the leaf holding it. Algorithm 3 moves the point "a bit
// forward" past the exit; here the decision is taken on the exit face itself, so there
// is no epsilon to choose. Undecidable coincidences hand the rest of the ray to
// kd-push-down (detail/leaf_walk.hpp).
//
// The same code with augmentation every K levels is sparse-boxes (variants/
// sparse_boxes.hpp): kd-backtrack is its K = 1 case, the cached augmented node then
// being the leaf itself. Data: augmented_nodes.hpp.
//
// Step bound (docs/variants/auxiliary.md). The node the climb stops at lies on the path
// from the root to the next leaf, so the walk visits the leaves along the ray, each once.
// The parameters at which a node holds the ray form an interval, so an inner node is
// classified at most twice (when first entered, and once more when a climb stops there
// to cross into its other child); with K > 1 each descent from an augmented node also
// re-classifies at most K - 1 nodes above the climb node, and there is one descent per
// leaf visited plus at most one that stops undecided. So
//     steps <= 2 * inner + leaves + (K - 1) * (leaves + 1) + hand_over_max_steps(tree),
// and every augmented node is climbed out of at most once: backtracks <= augmented nodes.
#pragma once
#include <cstddef>
#include <span>

#include "kdtrav/detail/augmented_nodes.hpp"

namespace kdtrav {

namespace detail {

struct BoxBacktrackWalk {
    const TreeView& tree;
    const AugmentedNodes& augmented;
    std::uint32_t cache = 0;  // the deepest augmented node on the path to the current leaf

    template <class Observer>
    std::uint32_t first(const WalkRay& ray, const RayParam& start, LeafPosition& at, Observer& observer) {
        return enter(ray, 0, tree.bounds, start, at, observer);
    }
    template <class Observer>
    std::uint32_t next(const WalkRay& ray, LeafPosition& at, const CellExit& exit, Observer& observer) {
        std::uint32_t node = cache;
        while (!holds_germ(ray, augmented.of(node).cell, at.cell, exit.axis)) {
            observer.backtrack();
            node = augmented.of(node).parent;
            if (node == kNoLink) return kNoLink;  // the ray leaves the scene box
        }
        return enter(ray, node, augmented.of(node).cell, exit.t, at, observer);
    }
    template <class Observer>
    std::uint32_t enter(const WalkRay& ray, std::uint32_t node, Box cell, const RayParam& tau, LeafPosition& at,
                        Observer& observer) {
        cache = node;
        const std::uint32_t leaf = descend_to_germ<true>(tree, ray, node, tau, cell, observer, [&](std::uint32_t i) {
            if (augmented.augmented(i)) cache = i;
        });
        if (leaf != kUndecided) at = {leaf, cell};
        return leaf;
    }
};

}  // namespace detail

template <std::uint32_t K>
struct BoxBacktrackT {
    static_assert(K >= 1);
    static constexpr const char* name = K == 1 ? "backtrack" : "sparse-boxes";
    static constexpr std::uint32_t levels = K;

    struct Data {
        TreeView tree;
        detail::AugmentedNodes augmented;
    };

    static std::size_t aux_bytes(const TreeView& tree) { return detail::augmented_bytes(tree, K); }
    static Status prepare(const TreeView& tree, std::span<std::byte> aux, Data& out) {
        out.tree = tree;
        const Status s = detail::build_augmented_nodes(tree, K, aux, out.augmented);
        if (s != Status::ok) out = {};
        return s;
    }
    static std::uint64_t max_steps(const Data& d) {
        const std::uint64_t leaves = (d.tree.nodes.size() + 1) / 2;  // a full binary tree
        return 2 * (d.tree.nodes.size() - leaves) + leaves + (K - 1) * (leaves + 1) +
               detail::hand_over_max_steps(d.tree);
    }
    static std::uint64_t max_tests(const Data& d) { return detail::leaf_walk_max_tests(d.tree); }

    template <Query Q, class Intersector, class Observer>
    static Hit trace(const Data& d, const Ray& ray, const Intersector& intersector, Observer& observer) {
        detail::BoxBacktrackWalk walk{d.tree, d.augmented};
        return detail::walk_leaves<Q>(d.tree, ray, walk, intersector, observer);
    }
};

using Backtrack = BoxBacktrackT<1>;

}  // namespace kdtrav
