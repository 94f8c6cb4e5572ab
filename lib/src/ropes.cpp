// SPDX-License-Identifier: Apache-2.0
// Builds the neighbor links of ropes.hpp into caller memory.
#include "kdtrav/detail/ropes.hpp"

#include "aux_cells.hpp"

namespace kdtrav::detail {
namespace {

struct RopeLayout {
    RankWord* words;
    LeafLinks* leaves;
};

// Measuring and carving take the same path: a Carver over an empty span only adds up.
RopeLayout carve(detail::Carver& carver, const TreeView& tree, std::uint32_t leaves) {
    RopeLayout l;
    l.words = carver.take<RankWord>(static_cast<std::size_t>(NodeRank::words_for(tree.nodes.size())));
    l.leaves = carver.take<LeafLinks>(leaves);
    return l;
}

}  // namespace

std::size_t rope_bytes(const TreeView& tree) {
    if (tree.empty() || validate_tree(tree) != Status::ok) return 0;
    detail::Carver carver({});
    carve(carver, tree, detail::count_leaves(tree));
    return detail::to_size(carver.used());
}

Status build_ropes(const TreeView& tree, std::span<std::byte> aux, RopeData& out) {
    out = {};
    if (tree.empty()) return Status::ok;
    if (validate_tree(tree) != Status::ok) return Status::invalid_tree;
    const std::uint32_t leaves = detail::count_leaves(tree);
    detail::Carver carver(detail::align4(aux));
    const RopeLayout l = carve(carver, tree, leaves);
    if (!carver.fits()) return Status::arena_too_small;

    const std::size_t words = static_cast<std::size_t>(NodeRank::words_for(tree.nodes.size()));
    detail::fill_rank(l.words, tree.nodes.size(), [&](std::uint32_t i) { return tree.nodes[i].is_leaf(); });
    std::uint32_t next = 0;  // leaves come in index order, so record index == rank
    detail::for_each_place(tree, 1, [&](std::uint32_t, const Node& node, const detail::NodePlace& place) {
        if (!node.is_leaf()) return;
        const Box& cell = place.cell;
        LeafLinks& r = l.leaves[next++];
        r.cell = cell;
        for (int a = 0; a < 3; ++a)
            for (int hi = 0; hi < 2; ++hi)
                r.link[face_slot(a, hi != 0)] = cell.empty() ? kNoLink : detail::rope_target(tree, cell, a, hi != 0);
    });
    out.leaf_rank.words = {l.words, words};
    out.leaves = {l.leaves, leaves};
    return Status::ok;
}

}  // namespace kdtrav::detail
