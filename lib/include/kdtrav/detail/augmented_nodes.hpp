// SPDX-License-Identifier: Apache-2.0
// Augmented nodes: closed cells and parent links for the nodes at depths 0, k, 2k, ...
// With k = 1 every node is augmented: the parent links and node boxes of kd-backtrack
// (Foley & Sugerman, "KD-tree acceleration structures for a GPU raytracer", Graphics
// Hardware 2005; survey section 5.1.1). With k > 1 they are the sparse boxes of Havran &
// Bittner ("Ray tracing with sparse boxes", SCCG 2007; survey section 5.1.2), where each
// augmented node links to its nearest augmented ancestor.
//
// Memory, built into caller memory: 28 bytes per augmented node (AugmentedRecord), plus
// a NodeRank (0.25 bytes per node) when k > 1; with k = 1 a node's record index is its
// node index.
#pragma once
#include <cstddef>
#include <cstdint>
#include <span>

#include "kdtrav/detail/leaf_walk.hpp"
#include "kdtrav/detail/node_rank.hpp"

namespace kdtrav::detail {

struct AugmentedRecord {
    Box cell;              // the node's closed cell
    std::uint32_t parent;  // node index of the nearest augmented proper ancestor, or kNoLink
};
static_assert(sizeof(AugmentedRecord) == 28);

struct AugmentedNodes {
    std::uint32_t k = 1;
    NodeRank rank;  // empty when k == 1
    std::span<const AugmentedRecord> records;

    constexpr bool augmented(std::uint32_t node) const { return k == 1 || rank.has(node); }
    constexpr const AugmentedRecord& of(std::uint32_t node) const { return records[k == 1 ? node : rank.rank(node)]; }
};

// Exact bytes of caller memory for augmentation every k levels (k >= 1) when `aux`
// starts 4-byte aligned (else up to 3 more). 0 for an empty or invalid tree or k == 0.
std::size_t augmented_bytes(const TreeView& tree, std::uint32_t k);

// Status::invalid_tree if validate_tree() fails (or k == 0), Status::arena_too_small if
// `aux` is short; an empty tree gives empty data and ok.
Status build_augmented_nodes(const TreeView& tree, std::uint32_t k, std::span<std::byte> aux, AugmentedNodes& out);

}  // namespace kdtrav::detail
