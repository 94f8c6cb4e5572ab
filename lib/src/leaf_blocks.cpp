// SPDX-License-Identifier: Apache-2.0
// Builds the leaf blocks of detail/leaf_blocks.hpp into caller memory: one pass over the
// references. O(references) time, no stack.
#include "kdtrav/detail/leaf_blocks.hpp"

#include "arena.hpp"

namespace kdtrav::detail {
namespace {

constexpr std::size_t kAlignmentSlack = alignof(TriangleBlock) - 1;

// The blocks of the references and the zero blocks after them; none without references.
constexpr std::uint64_t block_count(const TreeView& tree) {
    const std::uint64_t filled = (std::uint64_t{tree.references.size()} + kBlockLanes - 1) / kBlockLanes;
    return filled == 0 ? 0 : filled + kMaxBlockGroup - 1;
}

std::span<std::byte> align16(std::span<std::byte> aux) {
    const auto address = reinterpret_cast<std::uintptr_t>(aux.data());
    const std::size_t skip = (alignof(TriangleBlock) - address % alignof(TriangleBlock)) % alignof(TriangleBlock);
    return skip <= aux.size() ? aux.subspan(skip) : std::span<std::byte>{};
}

// The triangles the tree refers to are all readable: every reference is below
// primitive_count (validate_tree), so the mesh must have that many, and an indexed
// mesh's vertex indices must be in range (build() checks them; a tree from elsewhere
// may come with any mesh).
Status check_mesh(const TreeView& tree, std::span<const Triangle> soup) {
    return tree.primitive_count <= soup.size() ? Status::ok : Status::invalid_tree;
}

Status check_mesh(const TreeView& tree, const IndexedMesh& mesh) {
    if (tree.primitive_count > mesh.size()) return Status::invalid_tree;
    for (std::uint32_t i = 0; i < tree.primitive_count; ++i)
        for (const std::uint32_t v : mesh.triangles[i])
            if (v >= mesh.vertices.size()) return Status::invalid_triangle;
    return Status::ok;
}

template <class Mesh>
Status build(const TreeView& tree, const Mesh& mesh, std::span<std::byte> aux, LeafBlocks& out) {
    out = {};
    if (tree.empty()) return Status::ok;
    if (validate_tree(tree) != Status::ok) return Status::invalid_tree;
    if (const Status s = check_mesh(tree, mesh); s != Status::ok) return s;
    const std::uint64_t count = block_count(tree);
    if (count == 0) return Status::ok;
    Carver carver(align16(aux));
    TriangleBlock* blocks = carver.take<TriangleBlock>(count);
    if (!carver.fits()) return Status::arena_too_small;
    for (std::uint64_t b = 0; b < count; ++b) blocks[b] = TriangleBlock{};  // the lanes after the last reference: zeros
    const std::span<const std::uint32_t> refs = tree.references;
    for (std::size_t k = 0; k < refs.size(); ++k)
        blocks[k / kBlockLanes].set(static_cast<std::uint32_t>(k % kBlockLanes), triangle_at(mesh, refs[k]));
    out.blocks = {blocks, static_cast<std::size_t>(count)};
    return Status::ok;
}

}  // namespace

std::size_t leaf_block_bytes(const TreeView& tree) {
    if (tree.empty() || validate_tree(tree) != Status::ok) return 0;
    const std::uint64_t count = block_count(tree);
    if (count == 0) return 0;
    const std::uint64_t bytes = count * sizeof(TriangleBlock) + kAlignmentSlack;
    return bytes > static_cast<std::uint64_t>(SIZE_MAX) ? SIZE_MAX : static_cast<std::size_t>(bytes);
}

Status build_leaf_blocks(const TreeView& tree, std::span<const Triangle> soup, std::span<std::byte> aux,
                         LeafBlocks& out) {
    return build(tree, soup, aux, out);
}

Status build_leaf_blocks(const TreeView& tree, const IndexedMesh& mesh, std::span<std::byte> aux, LeafBlocks& out) {
    return build(tree, mesh, aux, out);
}

}  // namespace kdtrav::detail
