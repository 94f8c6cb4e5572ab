// SPDX-License-Identifier: Apache-2.0
// Builds the cache-line treelets of detail/treelets.hpp into caller memory: one pass over
// the canonical nodes in index order fills the blocks (links to child blocks hold the
// child's canonical index at first), a second pass turns those into block positions by a
// binary search of `roots`. O(nodes + blocks log blocks) time, O(depth) stack.
#include "kdtrav/detail/treelets.hpp"

#include "arena.hpp"

namespace kdtrav::detail {
namespace {

// Visits the nodes of a validated tree in index order with their depths: visit(index,
// node, depth). In depth-first order the node after an inner node is its left child, and
// the node after a leaf is the right child of the nearest ancestor whose left subtree it
// ends, i.e. the most recent right child not yet reached: a stack of their depths, at most
// one per ancestor (tree.depth <= kMaxTreeDepth).
template <class Visit>
void for_each_depth(const TreeView& tree, Visit&& visit) {
    std::uint32_t pending[kMaxTreeDepth + 1];
    std::uint32_t size = 0, depth = 0;
    const std::uint32_t count = static_cast<std::uint32_t>(tree.nodes.size());
    for (std::uint32_t i = 0; i < count; ++i) {
        const Node node = tree.nodes[i];
        visit(i, node, depth);
        if (!node.is_leaf())
            pending[size++] = ++depth;
        else if (size > 0)
            depth = pending[--size];
    }
}

constexpr bool block_root(const Node& node, std::uint32_t depth) {
    return !node.is_leaf() && depth % kTreeletLevels == 0;
}

std::uint64_t count_blocks(const TreeView& tree) {
    std::uint64_t blocks = 0;
    for_each_depth(tree,
                   [&](std::uint32_t, const Node& node, std::uint32_t depth) { blocks += block_root(node, depth); });
    return blocks;
}

struct TreeletArrays {
    TreeletBlock* blocks;
    std::uint32_t* roots;
};

TreeletArrays carve(Carver& carver, std::uint64_t blocks) {
    TreeletArrays a;
    a.blocks = carver.take<TreeletBlock>(blocks);
    a.roots = carver.take<std::uint32_t>(blocks);
    return a;
}

// The start of `aux` aligned up to a cache line; empty when `aux` does not reach it.
std::span<std::byte> align64(std::span<std::byte> aux) {
    const auto address = reinterpret_cast<std::uintptr_t>(aux.data());
    const std::size_t skip = (64 - address % 64) % 64;
    return skip <= aux.size() ? aux.subspan(skip) : std::span<std::byte>{};
}

constexpr std::size_t kAlignmentSlack = 63;

constexpr std::uint32_t leaf_position(const Node& leaf, std::uint32_t index) {
    return kTreeletLeaf | (leaf.reference_count() == 0 ? kTreeletEmpty : 0u) | index;
}

// The block rooted at canonical inner node `root`. Slots are filled top-down (heap order
// puts parents first); a link to a child block holds the child's canonical index until
// link_blocks() replaces it.
TreeletBlock fill_block(const TreeView& tree, std::uint32_t root) {
    TreeletBlock b{};
    b.codes = 0xFFFFFFFFu;  // every slot: no inner node
    for (std::uint32_t& link : b.link) link = kUnusedLink;
    std::uint32_t node_of[kTreeletSlots];
    for (std::uint32_t& n : node_of) n = kUnusedLink;
    node_of[0] = root;
    for (std::uint32_t s = 0; s < kTreeletSlots; ++s) {
        const std::uint32_t index = node_of[s];
        if (index == kUnusedLink) continue;  // below a leaf
        const Node node = tree.nodes[index];
        if (node.is_leaf()) {
            b.link[kFirstLink[s]] = leaf_position(node, index);
            continue;
        }
        b.split[s] = node.split();
        b.codes &= ~(3u << (2 * s));
        b.codes |= static_cast<std::uint32_t>(node.axis()) << (2 * s);
        const std::uint32_t children[2] = {index + 1, node.right_child()};
        for (std::uint32_t side = 0; side < 2; ++side) {
            const std::uint32_t slot = 2 * s + 1 + side, child = children[side];
            if (slot < kTreeletSlots)
                node_of[slot] = child;
            else
                b.link[slot - kTreeletSlots] =
                    tree.nodes[child].is_leaf() ? leaf_position(tree.nodes[child], child) : child;
        }
    }
    return b;
}

// Replaces every link to a child block's canonical root by the block's position. The
// child's depth is its block root's depth + 3, so it is a block root itself: it is in
// `roots`, which is ascending.
void link_blocks(TreeletBlock* blocks, const std::uint32_t* roots, std::uint32_t count) {
    for (std::uint32_t b = 0; b < count; ++b)
        for (std::uint32_t& link : blocks[b].link) {
            if (link & kTreeletLeaf) continue;     // a leaf, or unused
            std::uint32_t lo = b + 1, hi = count;  // a child block comes after its parent
            while (lo < hi) {
                const std::uint32_t mid = lo + (hi - lo) / 2;
                if (roots[mid] < link)
                    lo = mid + 1;
                else
                    hi = mid;
            }
            link = lo << 3;
        }
}

}  // namespace

std::size_t treelet_bytes(const TreeView& tree) {
    if (tree.empty() || validate_tree(tree) != Status::ok) return 0;
    const std::uint64_t blocks = count_blocks(tree);
    if (blocks == 0) return 0;
    if (blocks > kMaxTreeletBlocks) return SIZE_MAX;
    Carver carver({});
    carve(carver, blocks);
    const std::uint64_t bytes = carver.used() + kAlignmentSlack;
    return bytes > static_cast<std::uint64_t>(SIZE_MAX) ? SIZE_MAX : static_cast<std::size_t>(bytes);
}

Status build_treelets(const TreeView& tree, std::span<std::byte> aux, TreeletLayout& out) {
    out = {};
    if (tree.empty()) return Status::ok;
    if (validate_tree(tree) != Status::ok) return Status::invalid_tree;
    const std::uint64_t blocks = count_blocks(tree);
    if (blocks == 0) return Status::ok;
    if (blocks > kMaxTreeletBlocks) return Status::arena_too_small;
    Carver carver(align64(aux));
    const TreeletArrays a = carve(carver, blocks);
    if (!carver.fits()) return Status::arena_too_small;

    std::uint32_t next = 0;
    for_each_depth(tree, [&](std::uint32_t index, const Node& node, std::uint32_t depth) {
        if (!block_root(node, depth)) return;
        a.blocks[next] = fill_block(tree, index);
        a.roots[next++] = index;
    });
    link_blocks(a.blocks, a.roots, next);
    out.blocks = {a.blocks, static_cast<std::size_t>(blocks)};
    out.roots = {a.roots, static_cast<std::size_t>(blocks)};
    return Status::ok;
}

}  // namespace kdtrav::detail
