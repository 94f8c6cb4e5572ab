// SPDX-License-Identifier: Apache-2.0
// Builds the augmented nodes of augmented_nodes.hpp (node boxes and parent links every
// k levels) into caller memory.
#include "kdtrav/detail/augmented_nodes.hpp"

#include "aux_cells.hpp"

namespace kdtrav::detail {
namespace {

struct AugmentedLayout {
    RankWord* words;  // null when k == 1
    AugmentedRecord* records;
};

AugmentedLayout carve(detail::Carver& carver, const TreeView& tree, std::uint32_t k, std::uint32_t records) {
    AugmentedLayout l{nullptr, nullptr};
    if (k > 1) l.words = carver.take<RankWord>(static_cast<std::size_t>(NodeRank::words_for(tree.nodes.size())));
    l.records = carver.take<AugmentedRecord>(records);
    return l;
}

std::uint32_t count_augmented(const TreeView& tree, std::uint32_t k) {
    std::uint32_t count = 0;
    detail::for_each_place(tree, k, [&](std::uint32_t, const Node&, const detail::NodePlace& place) {
        count += place.depth % k == 0 ? 1u : 0u;
    });
    return count;
}

}  // namespace

std::size_t augmented_bytes(const TreeView& tree, std::uint32_t k) {
    if (k == 0 || tree.empty() || validate_tree(tree) != Status::ok) return 0;
    detail::Carver carver({});
    carve(carver, tree, k, count_augmented(tree, k));
    return detail::to_size(carver.used());
}

Status build_augmented_nodes(const TreeView& tree, std::uint32_t k, std::span<std::byte> aux, AugmentedNodes& out) {
    out = {};
    out.k = k == 0 ? 1 : k;
    if (k == 0) return Status::invalid_tree;
    if (tree.empty()) return Status::ok;
    if (validate_tree(tree) != Status::ok) return Status::invalid_tree;
    const std::uint32_t records = count_augmented(tree, k);
    detail::Carver carver(detail::align4(aux));
    const AugmentedLayout l = carve(carver, tree, k, records);
    if (!carver.fits()) return Status::arena_too_small;

    std::uint32_t next = 0;  // augmented nodes come in index order, so record index == rank
    if (l.words)
        for (std::size_t w = 0; w < NodeRank::words_for(tree.nodes.size()); ++w) l.words[w] = {0, 0};
    detail::for_each_place(tree, k, [&](std::uint32_t index, const Node&, const detail::NodePlace& place) {
        if (place.depth % k != 0) return;
        if (l.words) l.words[index >> 5].members |= 1u << (index & 31u);
        l.records[next++] = {place.cell, place.augmented_parent};
    });
    const std::size_t words = l.words ? static_cast<std::size_t>(NodeRank::words_for(tree.nodes.size())) : 0;
    std::uint32_t before = 0;
    for (std::size_t w = 0; w < words; ++w) {
        l.words[w].before = before;
        before += static_cast<std::uint32_t>(std::popcount(l.words[w].members));
    }
    out.rank.words = {l.words, words};
    out.records = {l.records, records};
    return Status::ok;
}

}  // namespace kdtrav::detail
