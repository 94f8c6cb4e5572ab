// SPDX-License-Identifier: Apache-2.0
// Tree images (docs/format.md, "Tree image"): the writer, and the loader that checks
// every byte it hands out before a variant can read it.
//
// open_image() works in four passes, each trusting only what the previous one proved:
// the prefix (alignment, magic, byte order, version, header size and checksum), the
// header's fields (reserved zeros, sections present, image size, method, costs, name),
// the sections (canonical offsets, sizes from the counts, zero padding, checksums), and
// the contents (vertices, indices, scene box, tree). A refusal is a Check: the status and
// the byte offset of the field at fault. The passes keep no copy of the header (fields are
// read where they lie) and are not inlined into each other (gnu::noinline), so their frames
// do not add up: open_image()'s worst stack is its own small frame plus the tree check's,
// within the 512 bytes a boot-time check may use (docs/firmware.md).
#include "kdtrav/image.hpp"

#include <bit>
#include <cstring>
#include <type_traits>

#include "kdtrav/detail/crc32c.hpp"
#include "kdtrav/limits.hpp"
#include "tree_check.hpp"

namespace kdtrav {
namespace {

using namespace image_layout;

// Images are little-endian and sections are read in place, so the host must be too
// (every target kdtrav supports is; a big-endian port would need a converting loader).
static_assert(std::endian::native == std::endian::little, "tree images are read in place: little-endian only");

// Why the sections can be read in place: each element type below is trivially copyable
// and standard-layout, has exactly the size the format gives it (no padding, so the
// bytes are its value representation) and needs at most 4-byte alignment, which every
// section has since the image and each section start on an 8-byte boundary (checked).
// Such types are implicit-lifetime types: the storage that holds the image (a buffer of
// bytes, a const array in flash) implicitly creates the objects when it begins its
// lifetime (C++20 [intro.object]/10), so the spans below point at real objects.
template <class T, std::size_t bytes>
constexpr bool kReadInPlace = std::is_trivially_copyable_v<T>&& std::is_standard_layout_v<T> && sizeof(T) == bytes &&
                              alignof(T) <= kImageAlignment;
static_assert(kReadInPlace<Node, 8>, "node section: two uint32 words per node");
static_assert(kReadInPlace<std::uint32_t, 4>, "reference section: one uint32 per reference");
static_assert(kReadInPlace<Vec3, 12>, "vertex section: three floats per vertex");
static_assert(kReadInPlace<IndexTriple, 12>, "triangle section: three uint32 indices per triangle");

// Bytes per element of each section (aux is raw bytes), and the header field that
// counts the elements (aux has none: its size is its own).
constexpr std::size_t kElementBytes[Section::count] = {8, 4, 12, 12, 1};
constexpr std::size_t kCountField[Section::aux] = {kNodeCountOffset, kReferenceCountOffset, kVertexCountOffset,
                                                   kTriangleCountOffset};

constexpr std::uint64_t align_up(std::uint64_t n) {
    return (n + (kImageAlignment - 1)) & ~std::uint64_t{kImageAlignment - 1};
}

std::uint32_t load32(std::span<const std::byte> b, std::size_t at) {
    std::uint32_t v;
    std::memcpy(&v, b.data() + at, sizeof v);
    return v;
}
std::uint64_t load64(std::span<const std::byte> b, std::size_t at) {
    std::uint64_t v;
    std::memcpy(&v, b.data() + at, sizeof v);
    return v;
}
float load_float(std::span<const std::byte> b, std::size_t at) { return std::bit_cast<float>(load32(b, at)); }
void store32(std::span<std::byte> b, std::size_t at, std::uint32_t v) { std::memcpy(b.data() + at, &v, sizeof v); }
void store64(std::span<std::byte> b, std::size_t at, std::uint64_t v) { std::memcpy(b.data() + at, &v, sizeof v); }
void store_float(std::span<std::byte> b, std::size_t at, float v) { store32(b, at, std::bit_cast<std::uint32_t>(v)); }

constexpr std::uint32_t byte_swapped(std::uint32_t v) {
    return (v >> 24) | ((v >> 8) & 0xFF00u) | ((v << 8) & 0xFF0000u) | (v << 24);
}

bool all_zero(std::span<const std::byte> b) {
    for (const std::byte x : b)
        if (x != std::byte{0}) return false;
    return true;
}

struct Check {
    Status status = Status::ok;
    std::size_t offset = 0;
    constexpr bool ok() const { return status == Status::ok; }
};

// Magic, byte order, version, header size and checksum: after this the header's
// fields are the writer's.
[[gnu::noinline]] Check check_prefix(std::span<const std::byte> b) {
    if (reinterpret_cast<std::uintptr_t>(b.data()) % kImageAlignment != 0) return {Status::image_misaligned, 0};
    const std::size_t magic = b.size() < sizeof kMagic ? b.size() : sizeof kMagic;
    if (magic != 0 && std::memcmp(b.data(), kMagic, magic) != 0) return {Status::image_not_an_image, kMagicOffset};
    if (b.size() < kVersionOffset + 4) return {Status::image_truncated, b.size()};
    const std::uint32_t marker = load32(b, kEndianOffset);
    if (marker == byte_swapped(kEndianMarker)) return {Status::image_foreign_endian, kEndianOffset};
    if (marker != kEndianMarker) return {Status::image_bad_layout, kEndianOffset};
    if (load32(b, kVersionOffset) != kImageVersion) return {Status::image_bad_version, kVersionOffset};
    if (b.size() < kHeaderBytes) return {Status::image_truncated, b.size()};
    if (load32(b, kHeaderBytesOffset) != kHeaderBytes) return {Status::image_bad_layout, kHeaderBytesOffset};
    if (detail::crc32c(b.first(kHeaderCrcOffset)) != load32(b, kHeaderCrcOffset)) return {Status::image_corrupt, 0};
    return {};
}

// The header's own fields, now known to be as written.
[[gnu::noinline]] Check check_fields(std::span<const std::byte> b) {
    if (load32(b, kHeaderCrcOffset + 4) != 0) return {Status::image_bad_layout, kHeaderCrcOffset + 4};
    const std::uint32_t present = load32(b, kSectionsPresentOffset);
    if ((present & kRequiredSections) != kRequiredSections || present >> Section::count != 0)
        return {Status::image_bad_layout, kSectionsPresentOffset};
    const std::uint64_t total = load64(b, kImageBytesOffset);
    if (b.size() < total) return {Status::image_truncated, b.size()};
    if (b.size() > total) return {Status::image_bad_layout, kImageBytesOffset};
    if (load32(b, kMethodOffset) > static_cast<std::uint32_t>(SplitMethod::binned))
        return {Status::image_bad_layout, kMethodOffset};
    for (const std::size_t cost : {kTraversalCostOffset, kIntersectionCostOffset})
        if (!(load_float(b, cost) >= 0.0f) || !is_finite(load_float(b, cost))) return {Status::image_bad_layout, cost};
    // The variant name: NUL-terminated inside its field, zero after the NUL, and given
    // exactly when there is an aux section.
    const std::span<const std::byte> name = b.subspan(kVariantNameOffset, kImageVariantName);
    std::size_t length = 0;
    while (length < name.size() && name[length] != std::byte{0}) ++length;
    if (length == name.size() || !all_zero(name.subspan(length))) return {Status::image_bad_layout, kVariantNameOffset};
    if ((length != 0) != ((present >> Section::aux & 1u) != 0)) return {Status::image_bad_layout, kVariantNameOffset};
    return {};
}

// Every section where the writer puts it: right after the previous one, 8-byte aligned,
// its size what the header's count says, zero padding up to the next, its checksum
// right. So sections cannot overlap and no byte of the image goes unchecked.
[[gnu::noinline]] Check check_sections(std::span<const std::byte> b) {
    const std::uint32_t present = load32(b, kSectionsPresentOffset);
    const std::uint64_t total = b.size();  // == the image size field (check_fields)
    std::uint64_t at = kHeaderBytes;
    for (std::uint32_t s = 0; s < Section::count; ++s) {
        const std::size_t entry = section_entry(static_cast<Section>(s));
        const std::uint64_t offset = load64(b, entry), size = load64(b, entry + 8);
        const std::uint32_t crc = load32(b, entry + 16);
        if (load32(b, entry + 20) != 0) return {Status::image_bad_layout, entry + 20};
        if ((present >> s & 1u) == 0) {
            if (offset != 0 || size != 0 || crc != 0) return {Status::image_bad_layout, entry};
            continue;
        }
        if (offset != at) return {Status::image_bad_layout, entry};
        // Counts are uint32 and elements at most 12 bytes: the product fits in 64 bits.
        if (s < Section::aux && size != std::uint64_t{load32(b, kCountField[s])} * kElementBytes[s])
            return {Status::image_bad_layout, entry + 8};
        if (size > total - offset || align_up(offset + size) > total) return {Status::image_bad_layout, entry + 8};
        // Now offset + size <= total <= SIZE_MAX: the casts below lose nothing.
        const std::span<const std::byte> data =
            b.subspan(static_cast<std::size_t>(offset), static_cast<std::size_t>(size));
        const std::uint64_t next = align_up(offset + size);
        const std::span<const std::byte> padding =
            b.subspan(static_cast<std::size_t>(offset + size), static_cast<std::size_t>(next - offset - size));
        if (!all_zero(padding)) return {Status::image_bad_layout, static_cast<std::size_t>(offset + size)};
        if (detail::crc32c(data) != crc) return {Status::image_corrupt, static_cast<std::size_t>(offset)};
        at = next;
    }
    if (at != total) return {Status::image_bad_layout, kImageBytesOffset};
    return {};
}

template <class T>
std::span<const T> section(std::span<const std::byte> b, Section s) {
    const std::size_t entry = section_entry(s);
    const auto offset = static_cast<std::size_t>(load64(b, entry));
    const auto size = static_cast<std::size_t>(load64(b, entry + 8));
    return {reinterpret_cast<const T*>(b.data() + offset), size / sizeof(T)};
}

Box load_bounds(std::span<const std::byte> b) {
    Box box;
    for (int a = 0; a < 3; ++a) {
        box.lo[a] = load_float(b, kBoundsOffset + 4 * static_cast<std::size_t>(a));
        box.hi[a] = load_float(b, kBoundsOffset + 12 + 4 * static_cast<std::size_t>(a));
    }
    return box;
}

// The views the checked sections describe (their contents not yet checked).
TreeView tree_of(std::span<const std::byte> b) {
    return {section<Node>(b, Section::nodes), section<std::uint32_t>(b, Section::references), load_bounds(b),
            load32(b, kDepthOffset), load32(b, kTriangleCountOffset)};
}
IndexedMesh mesh_of(std::span<const std::byte> b) {
    return {section<Vec3>(b, Section::vertices), section<IndexTriple>(b, Section::triangles)};
}

// Vertices finite and within kMaxCoordinate (what build() demands of a mesh), every index
// below the vertex count, every triangle inside the scene box (the root cell: a triangle
// outside it would be missed by rays that hit it).
[[gnu::noinline]] Check check_mesh(std::span<const std::byte> b) {
    const IndexedMesh mesh = mesh_of(b);
    const Box bounds = load_bounds(b);
    const std::size_t vertices_at = static_cast<std::size_t>(load64(b, section_entry(Section::vertices)));
    const std::size_t triangles_at = static_cast<std::size_t>(load64(b, section_entry(Section::triangles)));
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
        for (int a = 0; a < 3; ++a)
            if (!(abs(mesh.vertices[i][a]) <= kMaxCoordinate))  // also NaN
                return {Status::invalid_triangle, vertices_at + 12 * i + 4 * static_cast<std::size_t>(a)};
    for (std::size_t i = 0; i < mesh.triangles.size(); ++i)
        for (std::size_t k = 0; k < 3; ++k) {
            const std::uint32_t v = mesh.triangles[i][k];
            if (v >= mesh.vertices.size()) return {Status::invalid_triangle, triangles_at + 12 * i + 4 * k};
            if (!bounds.contains(mesh.vertices[v])) return {Status::invalid_tree, kBoundsOffset};
        }
    return {};
}

// validate_tree() over the sections, with the byte of its fault.
[[gnu::noinline]] Check check_tree(std::span<const std::byte> b) {
    const detail::TreeFault fault = detail::check_tree(tree_of(b));
    using At = detail::TreeFault::At;
    switch (fault.at) {
        case At::none: return {};
        case At::bounds: return {Status::invalid_tree, kBoundsOffset};
        case At::depth: return {Status::invalid_tree, kDepthOffset};
        case At::node:
            return {Status::invalid_tree,
                    static_cast<std::size_t>(load64(b, section_entry(Section::nodes))) + 8 * std::size_t{fault.index}};
        case At::reference:
            return {Status::invalid_tree, static_cast<std::size_t>(load64(b, section_entry(Section::references))) +
                                              4 * std::size_t{fault.index}};
    }
    return {Status::invalid_tree, 0};
}

// Every check, in order, each trusting what the ones before it proved.
Check check_image(std::span<const std::byte> b) {
    Check check = check_prefix(b);
    if (check.ok()) check = check_fields(b);
    if (check.ok()) check = check_sections(b);
    if (check.ok()) check = check_mesh(b);
    if (check.ok()) check = check_tree(b);
    return check;
}

// Fills the scene in place: a temporary ImageScene would add its 96 bytes (on a 32-bit
// target) to open_image()'s frame.
void fill_scene(std::span<const std::byte> b, ImageScene& s) {
    s.tree = tree_of(b);
    s.mesh = mesh_of(b);
    s.method = static_cast<SplitMethod>(load32(b, kMethodOffset));
    s.traversal_cost = load_float(b, kTraversalCostOffset);
    s.intersection_cost = load_float(b, kIntersectionCostOffset);
    if ((load32(b, kSectionsPresentOffset) >> Section::aux & 1u) != 0) {
        s.aux = section<std::byte>(b, Section::aux);
        s.aux_variant = reinterpret_cast<const char*>(b.data() + kVariantNameOffset);
    }
}

// --- writing ---------------------------------------------------------------------------

struct Plan {
    std::uint32_t present = kRequiredSections;
    std::uint64_t size[Section::count] = {};
    std::uint64_t offset[Section::count] = {};
    std::uint64_t total = kHeaderBytes;
    std::size_t name_length = 0;
    bool ok = true;  // the contents fit the format
};

Plan plan(const ImageContents& c) {
    Plan p;
    const char* name = c.aux_variant != nullptr ? c.aux_variant : "";
    while (p.name_length < kImageVariantName && name[p.name_length] != '\0') ++p.name_length;
    p.ok = p.name_length < kImageVariantName && (p.name_length != 0) == !c.aux.empty() &&
           c.mesh.vertices.size() <= UINT32_MAX && c.mesh.triangles.size() <= UINT32_MAX &&
           c.tree.nodes.size() <= UINT32_MAX && c.tree.references.size() <= UINT32_MAX;
    if (!c.aux.empty()) p.present |= 1u << Section::aux;
    p.size[Section::nodes] = c.tree.nodes.size_bytes();
    p.size[Section::references] = c.tree.references.size_bytes();
    p.size[Section::vertices] = c.mesh.vertices.size_bytes();
    p.size[Section::triangles] = c.mesh.triangles.size_bytes();
    p.size[Section::aux] = c.aux.size();
    for (std::uint32_t s = 0; s < Section::count; ++s) {
        if ((p.present >> s & 1u) == 0) continue;
        p.offset[s] = p.total;
        p.total = align_up(p.total + p.size[s]);
    }
    return p;
}

std::span<const std::byte> section_source(const ImageContents& c, std::uint32_t s) {
    switch (s) {
        case Section::nodes: return std::as_bytes(c.tree.nodes);
        case Section::references: return std::as_bytes(c.tree.references);
        case Section::vertices: return std::as_bytes(c.mesh.vertices);
        case Section::triangles: return std::as_bytes(c.mesh.triangles);
        default: return c.aux;
    }
}

}  // namespace

OpenedImage open_image(std::span<const std::byte> bytes) {
    OpenedImage out;
    const Check check = check_image(bytes);
    out.status = check.status;
    out.error_offset = check.offset;
    if (check.ok()) fill_scene(bytes, out.scene);
    return out;
}

std::size_t image_bytes(const ImageContents& contents) {
    const Plan p = plan(contents);
    return p.ok && p.total <= SIZE_MAX ? static_cast<std::size_t>(p.total) : 0;
}

WrittenImage write_image(const ImageContents& c, std::span<std::byte> out) {
    const Plan p = plan(c);
    if (!p.ok || p.total > SIZE_MAX) return {Status::image_bad_layout, 0};
    if (out.size() < p.total) return {Status::arena_too_small, 0};
    const std::span<std::byte> b = out.first(static_cast<std::size_t>(p.total));
    std::memset(b.data(), 0, b.size());  // padding, reserved fields and the name's tail
    std::memcpy(b.data() + kMagicOffset, kMagic, sizeof kMagic);
    store32(b, kEndianOffset, kEndianMarker);
    store32(b, kVersionOffset, kImageVersion);
    store32(b, kHeaderBytesOffset, kHeaderBytes);
    store32(b, kSectionsPresentOffset, p.present);
    store64(b, kImageBytesOffset, p.total);
    store32(b, kNodeCountOffset, static_cast<std::uint32_t>(c.tree.nodes.size()));
    store32(b, kReferenceCountOffset, static_cast<std::uint32_t>(c.tree.references.size()));
    store32(b, kVertexCountOffset, static_cast<std::uint32_t>(c.mesh.vertices.size()));
    store32(b, kTriangleCountOffset, static_cast<std::uint32_t>(c.mesh.triangles.size()));
    store32(b, kDepthOffset, c.tree.depth);
    store32(b, kMethodOffset, static_cast<std::uint32_t>(c.method));
    store_float(b, kTraversalCostOffset, c.traversal_cost);
    store_float(b, kIntersectionCostOffset, c.intersection_cost);
    for (int a = 0; a < 3; ++a) {
        store_float(b, kBoundsOffset + 4 * static_cast<std::size_t>(a), c.tree.bounds.lo[a]);
        store_float(b, kBoundsOffset + 12 + 4 * static_cast<std::size_t>(a), c.tree.bounds.hi[a]);
    }
    if (p.name_length != 0) std::memcpy(b.data() + kVariantNameOffset, c.aux_variant, p.name_length);
    for (std::uint32_t s = 0; s < Section::count; ++s) {
        if ((p.present >> s & 1u) == 0) continue;
        const std::span<const std::byte> data = section_source(c, s);
        if (!data.empty()) std::memcpy(b.data() + p.offset[s], data.data(), data.size());
        const std::size_t entry = section_entry(static_cast<Section>(s));
        store64(b, entry, p.offset[s]);
        store64(b, entry + 8, p.size[s]);
        store32(b, entry + 16, detail::crc32c(data));
    }
    store32(b, kHeaderCrcOffset, detail::crc32c(b.first(kHeaderCrcOffset)));
    return {Status::ok, b.size()};
}

}  // namespace kdtrav
