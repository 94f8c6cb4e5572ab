// SPDX-License-Identifier: Apache-2.0
// Leaf blocks: the triangles of a tree's references, copied in reference order (which is
// leaf order: a leaf's references are one contiguous range) into SoA blocks of four, in
// caller memory. Block b holds the triangles of references 4b .. 4b + 3, so a leaf's
// triangles are the lanes [first, first + count) of blocks first / 4 .. (first + count - 1) / 4:
// no index table, no padding between leaves (lanes of a neighbouring leaf are masked
// off), and no reference -> triangle indirection at test time (issue 11 measured that
// miss as about half the triangle time on random rays).
//
// A block is nine rows of four floats, row 3k + axis holding that coordinate of vertex k
// of the four triangles: one aligned SSE2 load per row (detail/leaf_block_test.hpp); the
// AVX2 and AVX-512 leaf tests read the same row of two or four consecutive blocks, so
// one layout serves every instruction set. The lanes after the last reference are zero:
// a triangle of zero area, which no ray hits, and which the test masks off anyway; so are
// the kMaxBlockGroup - 1 blocks after the last, which a wide read starting in the last
// block reaches. Copies of the mesh's floats, bit for bit.
//
// Memory: 144 bytes per four references (36 per reference), 432 for the three blocks of
// zeros and 15 of slack to align the blocks to 16 (leaf_block_bytes()).
#pragma once
#include <cstddef>
#include <cstdint>
#include <span>

#include "kdtrav/mesh.hpp"
#include "kdtrav/status.hpp"
#include "kdtrav/tree.hpp"

namespace kdtrav::detail {

inline constexpr std::uint32_t kBlockLanes = 4;
// The most blocks a leaf test reads at once: four, the sixteen lanes of AVX-512.
inline constexpr std::uint32_t kMaxBlockGroup = 4;

struct alignas(16) TriangleBlock {
    float rows[9][kBlockLanes];  // rows[3 * k + axis][lane]: coordinate axis of vertex k

    constexpr Triangle triangle(std::uint32_t lane) const {
        const auto vertex = [&](int k) {
            return Vec3(rows[3 * k][lane], rows[3 * k + 1][lane], rows[3 * k + 2][lane]);
        };
        return {vertex(0), vertex(1), vertex(2)};
    }
    constexpr void set(std::uint32_t lane, const Triangle& t) {
        const Vec3 v[3] = {t.v0, t.v1, t.v2};
        for (int k = 0; k < 3; ++k)
            for (int axis = 0; axis < 3; ++axis) rows[3 * k + axis][lane] = v[k][axis];
    }
};
static_assert(sizeof(TriangleBlock) == 144, "nine rows of four floats");

struct LeafBlocks {
    // Block b: the triangles of references 4b .. 4b + 3; the last kMaxBlockGroup - 1 are zeros.
    std::span<const TriangleBlock> blocks;

    constexpr bool empty() const { return blocks.empty(); }
};

// Bytes of caller memory build_leaf_blocks() needs, at any alignment of its start: 144 per
// four references and per block of zeros after them, and 15 of alignment slack. 0 for an empty or invalid tree and for a tree
// without references; SIZE_MAX when the size does not fit a size_t.
std::size_t leaf_block_bytes(const TreeView& tree);

// Status::invalid_tree if validate_tree() fails or the mesh has fewer triangles than the
// tree's primitive_count, Status::invalid_triangle for an indexed triangle whose vertex
// index is out of range, Status::arena_too_small if `aux` is short; an empty tree gives
// empty blocks and ok.
Status build_leaf_blocks(const TreeView& tree, std::span<const Triangle> soup, std::span<std::byte> aux,
                         LeafBlocks& out);
Status build_leaf_blocks(const TreeView& tree, const IndexedMesh& mesh, std::span<std::byte> aux, LeafBlocks& out);

}  // namespace kdtrav::detail
