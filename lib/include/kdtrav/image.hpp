// SPDX-License-Identifier: Apache-2.0
// Tree images: a built tree and its mesh in one versioned, checksummed block of bytes
// that a program traverses where it lies (a file read into memory, a const array in
// flash). The format is docs/format.md; `kdtrav export` writes images.
//
//   const kdtrav::OpenedImage img = kdtrav::open_image(bytes);
//   if (!img.ok()) return img.status;          // every refusal has its own Status
//   kdtrav::Hit h = kdtrav::trace(img.scene.tree, img.scene.mesh, ray);
//
// open_image() copies nothing: the scene's spans point into `bytes`, which must stay
// alive and unchanged while the scene is used.
#pragma once
#include <cstddef>
#include <cstdint>
#include <span>

#include "kdtrav/build.hpp"
#include "kdtrav/mesh.hpp"
#include "kdtrav/status.hpp"
#include "kdtrav/tree.hpp"

namespace kdtrav {

inline constexpr std::uint32_t kImageVersion = 1;     // the format version written and read
inline constexpr std::size_t kImageAlignment = 8;     // an image and each section start on this boundary
inline constexpr std::size_t kImageVariantName = 32;  // bytes of the aux variant's name field

// The byte layout of a version-1 image (docs/format.md, "Tree image"): offsets of the
// header's fields, for tests and tools that inspect or deliberately damage an image.
namespace image_layout {
inline constexpr unsigned char kMagic[8] = {'K', 'D', 'T', 'R', 'A', 'V', 'I', 'M'};
inline constexpr std::uint32_t kEndianMarker = 0x01020304u;  // reads 0x04030201 in the other byte order

inline constexpr std::size_t kMagicOffset = 0;
inline constexpr std::size_t kEndianOffset = 8;
inline constexpr std::size_t kVersionOffset = 12;
inline constexpr std::size_t kHeaderBytesOffset = 16;
inline constexpr std::size_t kSectionsPresentOffset = 20;
inline constexpr std::size_t kImageBytesOffset = 24;  // uint64
inline constexpr std::size_t kNodeCountOffset = 32;
inline constexpr std::size_t kReferenceCountOffset = 36;
inline constexpr std::size_t kVertexCountOffset = 40;
inline constexpr std::size_t kTriangleCountOffset = 44;
inline constexpr std::size_t kDepthOffset = 48;
inline constexpr std::size_t kMethodOffset = 52;
inline constexpr std::size_t kTraversalCostOffset = 56;
inline constexpr std::size_t kIntersectionCostOffset = 60;
inline constexpr std::size_t kBoundsOffset = 64;  // 6 floats: lo x, y, z, hi x, y, z
inline constexpr std::size_t kVariantNameOffset = 88;
inline constexpr std::size_t kSectionTableOffset = 120;
inline constexpr std::size_t kSectionEntryBytes = 24;  // uint64 offset, uint64 size, uint32 crc, uint32 zero
inline constexpr std::size_t kHeaderCrcOffset = 240;   // CRC-32C of bytes [0, 240)
inline constexpr std::size_t kHeaderBytes = 248;

// Sections in the order they follow the header; bit (1 << section) of "sections present".
enum Section : std::uint32_t { nodes, references, vertices, triangles, aux, count };
inline constexpr std::uint32_t kRequiredSections = 0xFu;  // nodes, references, vertices, triangles

constexpr std::size_t section_entry(Section s) { return kSectionTableOffset + s * kSectionEntryBytes; }
}  // namespace image_layout

// What an image holds, as a program uses it.
struct ImageScene {
    TreeView tree;
    IndexedMesh mesh;                         // primitive i of the tree is mesh.triangles[i]
    SplitMethod method = SplitMethod::sweep;  // how the tree was built (informative)
    float traversal_cost = 0.0f;              // the build's SAH constants (informative)
    float intersection_cost = 0.0f;
    std::span<const std::byte> aux;  // a variant's auxiliary data, empty when absent
    const char* aux_variant = "";    // that variant's registered name, "" when absent
};

struct OpenedImage {
    Status status = Status::ok;
    std::size_t error_offset = 0;  // with a refusal: byte offset of the field at fault
    ImageScene scene;              // empty unless status == ok
    constexpr bool ok() const { return status == Status::ok; }
};

// Checks an image completely before it hands out a view: magic, version, byte order,
// every size and offset against bytes.size(), each checksum, the tree (validate_tree),
// references below the triangle count, indices below the vertex count, finite vertices
// within kMaxCoordinate. An accepted image cannot make any variant read out of bounds.
OpenedImage open_image(std::span<const std::byte> bytes);

// What write_image() puts into an image.
struct ImageContents {
    TreeView tree;
    IndexedMesh mesh;
    SplitMethod method = SplitMethod::sweep;
    float traversal_cost = 0.0f;
    float intersection_cost = 0.0f;
    std::span<const std::byte> aux;  // optional
    const char* aux_variant = "";    // its variant's name, shorter than kImageVariantName
};

// Exact size in bytes of the image of `contents`.
std::size_t image_bytes(const ImageContents& contents);

struct WrittenImage {
    Status status = Status::ok;  // arena_too_small when `out` is shorter than image_bytes()
    std::size_t bytes_used = 0;
};

// Writes the image of `contents` to the start of `out` (8-byte aligned). The image is
// little-endian, the byte order of every target kdtrav supports.
WrittenImage write_image(const ImageContents& contents, std::span<std::byte> out);

}  // namespace kdtrav
