// SPDX-License-Identifier: Apache-2.0
// A rank directory over the nodes of a tree: which nodes carry a record in an auxiliary
// array (leaves for neighbor links, augmented nodes for sparse boxes), and where it is.
// One bit per node plus a 32-bit running count per 32 nodes, 0.25 bytes per node, so the
// 8-byte node format stays untouched and auxiliary arrays hold only the nodes they need.
#pragma once
#include <bit>
#include <cstdint>
#include <span>

namespace kdtrav::detail {

struct RankWord {
    std::uint32_t members;  // bit j: node 32 * w + j has a record
    std::uint32_t before;   // records of the nodes before 32 * w
};

struct NodeRank {
    std::span<const RankWord> words;

    static constexpr std::uint64_t words_for(std::uint64_t nodes) { return (nodes + 31) / 32; }

    constexpr bool has(std::uint32_t node) const { return (words[node >> 5].members >> (node & 31u)) & 1u; }
    // The record index of a member node: the number of members before it.
    constexpr std::uint32_t rank(std::uint32_t node) const {
        const RankWord& w = words[node >> 5];
        const std::uint32_t below = (1u << (node & 31u)) - 1u;
        return w.before + static_cast<std::uint32_t>(std::popcount(w.members & below));
    }
};

}  // namespace kdtrav::detail
