// SPDX-License-Identifier: Apache-2.0
// Tree images on the host (lib's image.hpp, docs/format.md): the aligned storage
// open_image() needs, a soup turned into the vertex and index buffers an image holds, an
// image written from a built tree, image files read, and refusals put into words. Shared
// by the tool (`kdtrav export`, images as input), the tests and the fuzzers' seeds.
#pragma once
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "kdtrav/build.hpp"
#include "kdtrav/image.hpp"

namespace kdtrav::support {

// Bytes that start on an 8-byte boundary (kImageAlignment), as open_image() requires;
// a std::vector<std::byte> or std::string promises only the allocator's alignment of
// their element type.
class AlignedBytes {
public:
    void resize(std::size_t bytes) {
        words_.assign((bytes + 7) / 8, 0);
        size_ = bytes;
    }
    std::size_t size() const { return size_; }
    std::span<std::byte> bytes() { return std::as_writable_bytes(std::span(words_)).first(size_); }
    std::span<const std::byte> bytes() const { return std::as_bytes(std::span(words_)).first(size_); }

private:
    std::vector<std::uint64_t> words_;
    std::size_t size_ = 0;
};

// A triangle soup as a vertex buffer and index triples, each distinct vertex (by bit
// pattern, so -0 and +0 stay apart and triangle_at() gives back the soup's triangles bit
// for bit) stored once, in order of first use.
struct IndexedSoup {
    std::vector<Vec3> vertices;
    std::vector<IndexTriple> triangles;

    IndexedMesh mesh() const { return {vertices, triangles}; }
};
IndexedSoup index_soup(std::span<const Triangle> soup);

// The triangles of an indexed mesh, in order (its indices must be in range).
std::vector<Triangle> soup_of(const IndexedMesh& mesh);

// The image of a tree built over `soup` with `config` (method and SAH costs recorded).
AlignedBytes image_of(const TreeView& tree, std::span<const Triangle> soup, const BuildConfig& config);

// Whether bytes start like an image (the magic), so that a file can be told from a mesh.
bool looks_like_image(std::span<const std::byte> bytes);

// Reads a whole file into aligned storage; false with a message naming the file.
bool read_aligned_file(const std::string& path, AlignedBytes& out, std::string& error);

// Writes bytes as the whole file; false with a message naming the file.
bool write_bytes_file(const std::string& path, std::span<const std::byte> bytes, std::string& error);

// "image corrupt (checksum mismatch) at byte 1234": the status and the offending byte.
std::string describe_refusal(const OpenedImage& image);

}  // namespace kdtrav::support
