// SPDX-License-Identifier: Apache-2.0
// Cache-line treelets: a second layout of a kd-tree, made from the canonical 8-byte tree
// into caller memory, in which one 64-byte block holds a complete subtree of three levels
// (survey section 6.2, Havran's regular subtree layout; section 6.3). A ray that descends
// through a block makes one cache-line fetch where the depth-first 8-byte layout makes up
// to three dependent ones, each of which may miss (a far child lies far away).
//
// A block is rooted at an inner node whose depth is a multiple of 3. Its slots are heap
// numbered: slot 0 the root, slots 2s + 1 and 2s + 2 the left and right child of slot s;
// slots 0..6 are the three levels, 7..14 the "virtual" slots below them, which are links.
// A slot holds an inner node (its split and axis), or nothing: a slot whose node is a leaf
// and the slots below such a leaf hold no node. Where the descent reaches a slot without a
// node, it follows a link: slot s's link is link[kFirstLink[s]], the first of the links
// below it (a leaf at slot s has no descendants in the block, so that link is its own).
//
// A link is a position: block << 3 (the root slot of another block), or kTreeletLeaf |
// the canonical index of a leaf, whose 8-byte node in the canonical tree holds the
// reference range (read once per visit, as every variant reads it). An empty leaf's link
// also carries kTreeletEmpty, so that the walk does not fetch a node to learn that
// there is nothing to test: most leaves a ray visits are empty (dragon: 8 of 9).
// Link words no descent reaches are kUnusedLink. The 8-byte tree stays the canonical and
// firmware format; this layout is derived from it and refers back to it.
//
// Blocks are numbered in the order of their roots' canonical indices, i.e. in preorder of
// the block tree: a block's first child block is usually the next one, and `roots` (the
// canonical index of each block's root, ascending) maps a block back to the tree, for
// the observer's node indices and for checks.
//
// Memory: 64 bytes per block plus 4 per block for `roots`, plus up to 63 bytes to align
// the blocks to 64 (treelet_bytes()). There is one block per inner node at a depth that is
// a multiple of 3: on the dragon about one per five inner nodes.
#pragma once
#include <cstddef>
#include <cstdint>
#include <span>

#include "kdtrav/node.hpp"
#include "kdtrav/status.hpp"
#include "kdtrav/tree.hpp"

namespace kdtrav::detail {

inline constexpr std::uint32_t kTreeletLevels = 3;
inline constexpr std::uint32_t kTreeletSlots = 7;  // inner-node slots per block
inline constexpr std::uint32_t kTreeletLinks = 8;

// A position: a block's slot (block << 3 | slot) or, with this bit, a canonical leaf;
// an empty leaf also has kTreeletEmpty (canonical indices are below 2^30, kMaxNodes).
inline constexpr std::uint32_t kTreeletLeaf = 1u << 31;
inline constexpr std::uint32_t kTreeletEmpty = 1u << 30;
inline constexpr std::uint32_t kTreeletIndex = kTreeletEmpty - 1;  // a leaf position's canonical index
static_assert(kMaxNodes <= kTreeletEmpty, "canonical indices leave bits 30 and 31 free");
inline constexpr std::uint32_t kUnusedLink = 0xFFFFFFFFu;  // a leaf index no tree has
// block << 3 stays below kTreeletLeaf.
inline constexpr std::uint32_t kMaxTreeletBlocks = 1u << 28;

// The link a descent takes from slot s (0..14) when s holds no inner node: the first link
// below s (for a virtual slot 7..14, its own).
inline constexpr std::uint8_t kFirstLink[15] = {0, 0, 4, 0, 2, 4, 6, 0, 1, 2, 3, 4, 5, 6, 7};

struct alignas(64) TreeletBlock {
    float split[kTreeletSlots];  // the split position of each slot's inner node (0 if none)
    // Two bits per slot, slots 0..14: the node's axis, or kLeafAxisCode (3) where the
    // slot holds no inner node; the virtual slots 7..14 are always 3. So "is slot s an
    // inner node" is one shift and mask for every slot a descent can reach.
    std::uint32_t codes;
    std::uint32_t link[kTreeletLinks];

    constexpr std::uint32_t code(std::uint32_t slot) const { return (codes >> (2 * slot)) & 3u; }
    constexpr bool inner(std::uint32_t slot) const { return code(slot) != kLeafAxisCode; }
};
static_assert(sizeof(TreeletBlock) == 64 && alignof(TreeletBlock) == 64, "one block, one cache line");

struct TreeletLayout {
    std::span<const TreeletBlock> blocks;
    std::span<const std::uint32_t> roots;  // canonical index of each block's root, ascending

    // Where a descent starts: block 0's root, or the canonical root when it is a leaf.
    constexpr std::uint32_t root_position() const { return blocks.empty() ? kTreeletLeaf : 0u; }

    // The canonical index of the node in `slot` of block `block`, found by walking the
    // canonical tree from the block's root (at most two node reads). For observers and
    // checks; the descent itself never needs it.
    constexpr std::uint32_t canonical(const TreeView& tree, std::uint32_t block, std::uint32_t slot) const {
        std::uint32_t right[kTreeletLevels];  // the path from the root, last step first
        std::uint32_t steps = 0;
        for (; slot > 0; slot = (slot - 1) / 2) right[steps++] = slot % 2 == 0;
        std::uint32_t index = roots[block];
        while (steps > 0) index = right[--steps] ? tree.nodes[index].right_child() : index + 1;
        return index;
    }
};

// Bytes of caller memory build_treelets() needs, at any alignment of its start: 68 per
// block and 63 of slack for aligning the blocks to 64. 0 for an empty or invalid tree and
// for a tree whose root is a leaf (no blocks); SIZE_MAX for one of more than
// kMaxTreeletBlocks blocks.
std::size_t treelet_bytes(const TreeView& tree);

// Status::invalid_tree if validate_tree() fails, Status::arena_too_small if `aux` is
// short (or the tree needs more than kMaxTreeletBlocks blocks); an empty tree gives empty
// data and ok.
Status build_treelets(const TreeView& tree, std::span<std::byte> aux, TreeletLayout& out);

}  // namespace kdtrav::detail
