// SPDX-License-Identifier: Apache-2.0
// Fuzz harness (d): bytes -> open_image -> if accepted, every variant of the registry
// traces rays from the bytes. Nothing may crash, read out of bounds or hang, whatever the
// bytes. The first byte chooses how the rest is presented:
//   bit 0  reseal: every checksum the header names is recomputed first, as a hostile
//          writer would, so that mutations reach the structural checks behind the CRCs
//          (without it almost every mutation stops at a checksum);
//   bit 1  misalign the copy by 1 + (byte >> 2) % 7 bytes (open_image must refuse it).
// Every variant is judged by the exact oracle (verify/properties.hpp), as in fuzz_tree: an
// accepted image whose tree is the one build() makes from its mesh (the seeds, and
// mutations of the mesh that leave the tree as built) must meet the contract of a built
// tree, brute force's hits included (D, with its exact exemption); any other accepted
// tree is hostile (it may leave triangles unreferenced) and must meet what every valid
// tree promises: cells covering the segment (SC), the step bound (T), malformed rays
// missing (BR).
//
// Input: the mode byte, the image (as long as its header's image size says, or all the
// rest), then the rays' bytes (fuzz_bytes.hpp; zeros when absent).
//
// Seeds (fuzz/corpus/fuzz_image/): small meshes exported by the tool, a mode byte in front and
// ray bytes behind, e.g.
//   kdtrav export fuzz/corpus/fuzz_obj/tetra.obj -o t.kdt
//   { printf '\001'; cat t.kdt; head -c 64 /dev/urandom; } >tetra-resealed
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <vector>

#include "fuzz_bytes.hpp"
#include "kdtrav/detail/crc32c.hpp"
#include "kdtrav/kdtrav.hpp"
#include "kdtrav/registry.hpp"
#include "properties.hpp"
#include "scene.hpp"
#include "testkit/reference.hpp"
#include "tree_image.hpp"

namespace {

using namespace kdtrav;
using namespace kdtrav::image_layout;

std::uint64_t load64(const std::byte* p) {
    std::uint64_t v;
    std::memcpy(&v, p, 8);
    return v;
}
void store32(std::byte* p, std::uint32_t v) { std::memcpy(p, &v, 4); }

// Recomputes the checksums of every section whose table entry lies inside the bytes,
// then the header's.
void reseal(std::span<std::byte> b) {
    if (b.size() < kHeaderBytes) return;
    for (std::uint32_t s = 0; s < Section::count; ++s) {
        std::byte* entry = b.data() + section_entry(static_cast<Section>(s));
        const std::uint64_t offset = load64(entry), size = load64(entry + 8);
        if (offset <= b.size() && size <= b.size() - offset)
            store32(entry + 16,
                    detail::crc32c(b.subspan(static_cast<std::size_t>(offset), static_cast<std::size_t>(size))));
    }
    store32(b.data() + kHeaderCrcOffset, detail::crc32c(b.first(kHeaderCrcOffset)));
}

// Whether the image's tree is exactly what build() makes from its mesh.
bool is_built_tree(const ImageScene& scene) {
    BuildConfig config;
    config.method = scene.method;
    config.traversal_cost = scene.traversal_cost;
    config.intersection_cost = scene.intersection_cost;
    std::vector<std::byte> arena(required_bytes(scene.mesh.size(), config));
    const BuildResult built = build(scene.mesh, arena, config);
    if (built.status != Status::ok) return false;
    const TreeView& a = built.tree;
    const TreeView& b = scene.tree;
    return a.nodes.size() == b.nodes.size() && a.references.size() == b.references.size() && a.depth == b.depth &&
           std::memcmp(a.nodes.data(), b.nodes.data(), a.nodes.size_bytes()) == 0 &&
           std::memcmp(a.references.data(), b.references.data(), a.references.size_bytes()) == 0 &&
           a.bounds.lo == b.bounds.lo && a.bounds.hi == b.bounds.hi;
}

verify::PropertyMask mask_of(std::initializer_list<verify::Property> properties) {
    verify::PropertyMask mask{0};
    for (const verify::Property p : properties) mask.bits |= 1u << static_cast<int>(p);
    return mask;
}

// Every variant on every ray, judged by the exact oracle (verify/properties.hpp): on a
// built tree everything a built tree promises (SC, PC, D with its exact exemption, T, AH,
// BR), on a hostile one what any valid tree promises (SC, T, BR). The variant also
// traces the image's indexed mesh in place, which must give the soup's bits.
void trace_all(const ImageScene& scene, fuzz::Bytes& in) {
    using verify::Property;
    const std::vector<Triangle> soup = support::soup_of(scene.mesh);
    const verify::PropertyMask mask =
        is_built_tree(scene)
            ? mask_of({Property::SC, Property::PC, Property::D, Property::T, Property::AH, Property::BR})
            : mask_of({Property::SC, Property::T, Property::BR});
    const verify::TreeContext context(soup, scene.tree);
    std::vector<Ray> rays;
    for (int i = 0; i < 4; ++i) rays.push_back(in.ray());
    verify::Tally tally;
    for_each_variant([&]<class V>() {
        const support::PreparedVariant<V> prepared(scene.tree);
        if (prepared.status != Status::ok) return;  // a variant may refuse a tree; it must not crash
        for (const Ray& r : rays) {
            const verify::RayContext ray_context(context, r);
            const verify::VariantRun run = verify::run_variant<V>(prepared, soup, scene.tree.references.size(), r);
            verify::check_run(context, ray_context, run, mask, tally);
            if (!run.closest.aborted && !testkit::same_hit(trace<V>(prepared.data, scene.mesh, r), run.closest.hit)) {
                std::fprintf(stderr, "%s: the image's indexed mesh traced in place differs from its soup\n", V::name);
                std::abort();
            }
        }
    });
    if (!tally.ok()) {
        std::fprintf(stderr, "contract violation on an accepted image (%zu nodes, %zu triangles)\n%s",
                     scene.tree.nodes.size(), soup.size(), tally.summary().c_str());
        std::abort();
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size == 0) return 0;
    const std::uint8_t mode = data[0];
    // The image is the bytes after the mode byte, up to the size its header gives; what
    // follows it describes the rays, so that mutating them leaves the image alone.
    std::size_t length = size - 1;
    if (length >= kImageBytesOffset + 8) {
        const std::uint64_t total = load64(reinterpret_cast<const std::byte*>(data + 1 + kImageBytesOffset));
        if (total < length) length = static_cast<std::size_t>(total);
    }
    const std::size_t shift = (mode & 2) ? 1 + (mode >> 2) % 7 : 0;
    // Heap storage of exactly the image's length past `shift` (operator new aligns to 16),
    // so that the sanitizer sees any read beyond it.
    const std::unique_ptr<std::byte[]> storage(new std::byte[shift + length]);
    const std::span<std::byte> bytes(storage.get() + shift, length);
    if (length != 0) std::memcpy(bytes.data(), data + 1, length);
    if (mode & 1) reseal(bytes);
    const OpenedImage image = open_image(bytes);
    if (shift != 0 && image.status != Status::image_misaligned) {
        std::fprintf(stderr, "a misaligned image was not refused as misaligned: %s\n", status_name(image.status));
        std::abort();
    }
    if (!image.ok()) return 0;
    fuzz::Bytes in(data + 1 + length, size - 1 - length);
    trace_all(image.scene, in);
    return 0;
}
