// SPDX-License-Identifier: Apache-2.0
// treelet-direction: recursive-direction (variants/recursive_direction.hpp) over cache-line
// treelets (survey section 6.2, Havran's regular subtree layout, and section 6.3): the tree
// re-laid into 64-byte blocks of three levels (detail/treelets.hpp), prepared into caller
// memory, traversed with the same decisions (detail/treelet_traversal.hpp). Hits, leaf
// visits and their intervals are bit-identical to recursive-direction's.
//
// Memory: 68 bytes per block (one per inner node at a depth divisible by 3) plus 63 of
// alignment slack; per ray, tree.depth stack entries of 12 bytes. Step bound: nodes.size(),
// tests: references.size(), as recursive-direction's (each node entered at most once).
#pragma once
#include <cstddef>
#include <cstdint>
#include <span>

#include "kdtrav/detail/treelet_traversal.hpp"

namespace kdtrav {

struct TreeletDirection {
    static constexpr const char* name = "treelet-direction";

    struct Data {
        TreeView tree;
        detail::TreeletLayout layout;
    };

    static std::size_t aux_bytes(const TreeView& tree) { return detail::treelet_bytes(tree); }
    static Status prepare(const TreeView& tree, std::span<std::byte> aux, Data& out) {
        out.tree = tree;
        const Status s = detail::build_treelets(tree, aux, out.layout);
        if (s != Status::ok) out = {};
        return s;
    }
    static std::uint64_t max_steps(const Data& d) { return d.tree.nodes.size(); }
    static std::uint64_t max_tests(const Data& d) { return d.tree.references.size(); }

    // The start of detail::run_query, with the layout handed to the walk.
    template <Query Q, class Intersector, class Observer>
    static Hit trace(const Data& d, const Ray& ray, const Intersector& intersector, Observer& observer) {
        auto query = detail::make_query<Q>(d.tree, ray, intersector, observer);
        const RayPrecomputed pre(ray);
        const detail::TInterval interval = detail::root_interval(d.tree, pre, ray);
        if (interval.lo <= interval.hi) detail::TreeletTraversal::walk(query, d.layout, pre, interval);
        return query.best;
    }
};

}  // namespace kdtrav
