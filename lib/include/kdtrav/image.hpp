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
inline constexpr std::size_t kImageAlignment = 8;     // an image starts on this boundary
inline constexpr std::size_t kImageVariantName = 32;  // bytes of the aux variant's name field

// What an image holds, as a program uses it.
struct ImageScene {
    TreeView tree;
    IndexedMesh mesh;                       // primitive i of the tree is mesh.triangles[i]
    SplitMethod method = SplitMethod::sweep;  // how the tree was built (informative)
    float traversal_cost = 0.0f;            // the build's SAH constants (informative)
    float intersection_cost = 0.0f;
    std::span<const std::byte> aux;   // a variant's auxiliary data, empty when absent
    const char* aux_variant = "";     // that variant's registered name, "" when absent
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
