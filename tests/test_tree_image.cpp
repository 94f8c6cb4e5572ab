// SPDX-License-Identifier: Apache-2.0
// Tree images (image.hpp, docs/format.md "Tree image"): what write_image() writes,
// open_image() gives back bit for bit and every variant traces to the same hits; every
// single-bit flip, every truncation and extension of an image is refused; each kind of
// foreign bytes gets its own status; and images whose checksums were recomputed after a
// hostile edit are refused by the structural checks, at the byte of the edit.
#include <gtest/gtest.h>

#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "kdtrav/detail/crc32c.hpp"
#include "kdtrav/kdtrav.hpp"
#include "kdtrav/registry.hpp"
#include "testkit/describe.hpp"
#include "testkit/rays.hpp"
#include "testkit/reference.hpp"
#include "testkit/scenes.hpp"
#include "testkit/trees.hpp"
#include "testkit/variant_types.hpp"
#include "tree_image.hpp"

namespace kdtrav {
namespace {

using namespace image_layout;
using support::AlignedBytes;
using testkit::same_hit;

// The check value of CRC-32C ("123456789", RFC 3720 B.4), and that pieces compose.
constexpr std::array<std::byte, 9> kDigits{std::byte{'1'}, std::byte{'2'}, std::byte{'3'},
                                           std::byte{'4'}, std::byte{'5'}, std::byte{'6'},
                                           std::byte{'7'}, std::byte{'8'}, std::byte{'9'}};
static_assert(detail::crc32c(kDigits) == 0xE3069283u);
static_assert(detail::crc32c_update(detail::crc32c(std::span(kDigits).first(4)), std::span(kDigits).subspan(4)) ==
              0xE3069283u);
static_assert(detail::crc32c({}) == 0u);

std::uint32_t load32(std::span<const std::byte> b, std::size_t at) {
    std::uint32_t v;
    std::memcpy(&v, b.data() + at, 4);
    return v;
}
std::uint64_t load64(std::span<const std::byte> b, std::size_t at) {
    std::uint64_t v;
    std::memcpy(&v, b.data() + at, 8);
    return v;
}
void store32(std::span<std::byte> b, std::size_t at, std::uint32_t v) { std::memcpy(b.data() + at, &v, 4); }
std::size_t section_offset(std::span<const std::byte> b, Section s) {
    return static_cast<std::size_t>(load64(b, section_entry(s)));
}

// Recomputes every checksum, as a hostile writer would after editing an image.
void reseal(std::span<std::byte> b) {
    for (std::uint32_t s = 0; s < Section::count; ++s) {
        const std::size_t entry = section_entry(static_cast<Section>(s));
        const auto offset = static_cast<std::size_t>(load64(b, entry));
        const auto size = static_cast<std::size_t>(load64(b, entry + 8));
        if (size != 0 || offset != 0) store32(b, entry + 16, detail::crc32c(b.subspan(offset, size)));
    }
    store32(b, kHeaderCrcOffset, detail::crc32c(b.first(kHeaderCrcOffset)));
}

struct Imaged {
    testkit::TestTree built;
    AlignedBytes image;
};

Imaged imaged(std::vector<Triangle> triangles, SplitMethod method = SplitMethod::sweep) {
    BuildConfig config;
    config.method = method;
    Imaged out{testkit::build_test_tree(std::move(triangles), config), {}};
    EXPECT_TRUE(out.built.ok());
    out.image = support::image_of(out.built.tree(), out.built.triangles, config);
    return out;
}

// A small image: the closed unit box, 12 triangles, about 700 bytes.
Imaged small_image() { return imaged(testkit::closed_box({0, 0, 0}, {1, 1, 1})); }

TEST(TreeImage, WritesWhatItSaysAndOpensInPlace) {
    const Imaged a = small_image();
    const OpenedImage img = open_image(a.image.bytes());
    ASSERT_EQ(img.status, Status::ok) << support::describe_refusal(img);
    EXPECT_EQ(a.image.size() % kImageAlignment, 0u);
    EXPECT_EQ(load64(a.image.bytes(), kImageBytesOffset), a.image.size());
    const TreeView& t = img.scene.tree;
    EXPECT_EQ(static_cast<const void*>(t.nodes.data()), a.image.bytes().data() + kHeaderBytes) << "no copy";
    ASSERT_EQ(t.nodes.size(), a.built.tree().nodes.size());
    EXPECT_EQ(std::memcmp(t.nodes.data(), a.built.tree().nodes.data(), t.nodes.size_bytes()), 0);
    ASSERT_EQ(t.references.size(), a.built.tree().references.size());
    EXPECT_EQ(std::memcmp(t.references.data(), a.built.tree().references.data(), t.references.size_bytes()), 0);
    EXPECT_EQ(t.depth, a.built.tree().depth);
    EXPECT_EQ(t.primitive_count, a.built.triangles.size());
    EXPECT_EQ(t.bounds.lo, a.built.tree().bounds.lo);
    EXPECT_EQ(t.bounds.hi, a.built.tree().bounds.hi);
    EXPECT_EQ(img.scene.mesh.vertices.size(), 8u) << "the box's corners, each stored once";
    ASSERT_EQ(img.scene.mesh.size(), a.built.triangles.size());
    for (std::size_t i = 0; i < img.scene.mesh.size(); ++i) {
        const Triangle got = triangle_at(img.scene.mesh, i), want = a.built.triangles[i];
        EXPECT_TRUE(got.v0 == want.v0 && got.v1 == want.v1 && got.v2 == want.v2) << "triangle " << i;
    }
    EXPECT_EQ(img.scene.method, SplitMethod::sweep);
    EXPECT_EQ(img.scene.traversal_cost, BuildConfig{}.traversal_cost);
    EXPECT_EQ(img.scene.intersection_cost, BuildConfig{}.intersection_cost);
    EXPECT_TRUE(img.scene.aux.empty());
    EXPECT_STREQ(img.scene.aux_variant, "");
}

TEST(TreeImage, WriterReportsShortMemoryAndBadContents) {
    const Imaged a = small_image();
    const OpenedImage img = open_image(a.image.bytes());
    ASSERT_TRUE(img.ok());
    ImageContents c;
    c.tree = img.scene.tree;
    c.mesh = img.scene.mesh;
    ASSERT_EQ(image_bytes(c), a.image.size());
    std::vector<std::uint64_t> words(a.image.size() / 8);
    const std::span<std::byte> out = std::as_writable_bytes(std::span(words));
    EXPECT_EQ(write_image(c, out.first(out.size() - 1)).status, Status::arena_too_small);
    const WrittenImage w = write_image(c, out);
    EXPECT_EQ(w.status, Status::ok);
    EXPECT_EQ(w.bytes_used, a.image.size());
    const std::array<std::byte, 4> aux{};
    c.aux = aux;  // aux data without its variant's name
    EXPECT_EQ(write_image(c, out).status, Status::image_bad_layout);
    EXPECT_EQ(image_bytes(c), 0u);
    c.aux_variant = "a-name-of-exactly-32-characters!";  // no room for the NUL
    EXPECT_EQ(write_image(c, out).status, Status::image_bad_layout);
}

TEST(TreeImage, AuxSectionAndNameRoundTrip) {
    const Imaged a = small_image();
    const OpenedImage plain = open_image(a.image.bytes());
    ASSERT_TRUE(plain.ok());
    const std::array<std::byte, 5> aux{std::byte{1}, std::byte{2}, std::byte{3}, std::byte{4}, std::byte{5}};
    const ImageContents c{plain.scene.tree, plain.scene.mesh, SplitMethod::binned, 1.0f, 2.0f, aux, "ropes"};
    AlignedBytes b;
    b.resize(image_bytes(c));
    ASSERT_EQ(write_image(c, b.bytes()).status, Status::ok);
    const OpenedImage img = open_image(b.bytes());
    ASSERT_EQ(img.status, Status::ok) << support::describe_refusal(img);
    EXPECT_STREQ(img.scene.aux_variant, "ropes");
    ASSERT_EQ(img.scene.aux.size(), aux.size());
    EXPECT_EQ(std::memcmp(img.scene.aux.data(), aux.data(), aux.size()), 0);
    EXPECT_EQ(img.scene.method, SplitMethod::binned);
    EXPECT_EQ(img.scene.traversal_cost, 1.0f);
}

// Every registered variant, prepared on the image's tree, answers every ray with the
// bits it answers from the tree the image was written from, on both queries.
template <class V>
void expect_same_hits(const Imaged& a, const OpenedImage& img, std::span<const Ray> rays) {
    const auto original = testkit::prepared<V>(a.built.tree());
    const auto from_image = testkit::prepared<V>(img.scene.tree);
    if (original.status != Status::ok || from_image.status != Status::ok) return;
    std::size_t differ = 0;
    for (const Ray& ray : rays) {
        const Hit want = trace<V>(original.data, std::span<const Triangle>(a.built.triangles), ray);
        const Hit got = trace<V>(from_image.data, img.scene.mesh, ray);
        const bool any_want = occluded<V>(original.data, std::span<const Triangle>(a.built.triangles), ray);
        const bool any_got = occluded<V>(from_image.data, img.scene.mesh, ray);
        if (!same_hit(got, want) || any_got != any_want) {
            if (++differ <= 3) ADD_FAILURE() << V::name << ": " << testkit::describe(ray);
        }
    }
    EXPECT_EQ(differ, 0u) << V::name;
}

TEST(TreeImage, EveryVariantTracesTheImageAsTheTree) {
    struct Case {
        const char* name;
        std::vector<Triangle> triangles;
        SplitMethod method;
    };
    std::vector<Case> cases;
    cases.push_back({"dyadic grid", testkit::dyadic_grid_scene(7, 300), SplitMethod::sweep});
    cases.push_back({"closed sphere", testkit::closed_sphere(6, 3.0f, {0.5f, -0.25f, 1.0f}), SplitMethod::binned});
    cases.push_back({"degenerate", testkit::degenerate_scene(3, 200), SplitMethod::sweep});
    for (Case& c : cases) {
        SCOPED_TRACE(c.name);
        const Imaged a = imaged(std::move(c.triangles), c.method);
        const OpenedImage img = open_image(a.image.bytes());
        ASSERT_EQ(img.status, Status::ok) << support::describe_refusal(img);
        const std::vector<Ray> rays = testkit::mixed_rays(11, a.built.tree(), a.built.triangles, 2000);
        for_each_variant([&]<class V>() { expect_same_hits<V>(a, img, rays); });
    }
}

// Five triangles, 15 vertices: the vertex and triangle sections (180 and 60 bytes) end
// with padding, whose flips the checksums do not see.
Imaged padded_image() { return imaged(testkit::random_soup(1, 5)); }

TEST(TreeImage, EverySingleBitFlipIsRefused) {
    Imaged a = padded_image();
    const std::span<std::byte> b = a.image.bytes();
    ASSERT_TRUE(open_image(b).ok());
    ASSERT_NE(load64(b, section_entry(Section::vertices) + 8) % 8, 0u) << "padding after the vertices";
    std::size_t accepted = 0;
    for (std::size_t bit = 0; bit < 8 * b.size(); ++bit) {
        b[bit / 8] ^= std::byte{1} << (bit % 8);
        const OpenedImage img = open_image(b);
        if (img.ok() && ++accepted <= 5) ADD_FAILURE() << "flip of bit " << bit % 8 << " of byte " << bit / 8;
        b[bit / 8] ^= std::byte{1} << (bit % 8);
    }
    EXPECT_EQ(accepted, 0u) << "of " << 8 * b.size() << " flips";
    EXPECT_TRUE(open_image(b).ok());
}

TEST(TreeImage, EveryTruncationAndExtensionIsRefused) {
    const Imaged a = padded_image();
    const std::span<const std::byte> b = a.image.bytes();
    for (std::size_t n = 0; n < b.size(); ++n) {
        const OpenedImage img = open_image(b.first(n));
        EXPECT_EQ(img.status, Status::image_truncated) << n << " of " << b.size() << " bytes";
    }
    AlignedBytes longer;
    longer.resize(b.size() + 8);
    std::memcpy(longer.bytes().data(), b.data(), b.size());
    EXPECT_EQ(open_image(longer.bytes()).status, Status::image_bad_layout);
    EXPECT_EQ(open_image(longer.bytes()).error_offset, kImageBytesOffset);
}

TEST(TreeImage, ForeignBytesGetTheirOwnStatus) {
    const Imaged a = small_image();
    const auto refused = [&](auto edit) {
        AlignedBytes copy = a.image;
        edit(copy.bytes());
        return open_image(copy.bytes());
    };
    const OpenedImage version = refused([](std::span<std::byte> b) { store32(b, kVersionOffset, kImageVersion + 1); });
    EXPECT_EQ(version.status, Status::image_bad_version);
    EXPECT_EQ(version.error_offset, kVersionOffset);
    const OpenedImage endian = refused([](std::span<std::byte> b) { store32(b, kEndianOffset, 0x04030201u); });
    EXPECT_EQ(endian.status, Status::image_foreign_endian);
    EXPECT_EQ(endian.error_offset, kEndianOffset);
    const OpenedImage magic = refused([](std::span<std::byte> b) { b[3] = std::byte{'x'}; });
    EXPECT_EQ(magic.status, Status::image_not_an_image);
    const OpenedImage text = refused([](std::span<std::byte> b) { std::memcpy(b.data(), "ply\nformat", 10); });
    EXPECT_EQ(text.status, Status::image_not_an_image);
    EXPECT_EQ(open_image(a.image.bytes().first(5)).status, Status::image_truncated) << "a prefix of the magic";
    const OpenedImage header = refused([](std::span<std::byte> b) { b[kDepthOffset] ^= std::byte{4}; });
    EXPECT_EQ(header.status, Status::image_corrupt);
    EXPECT_EQ(header.error_offset, 0u) << "the header's checksum";
    const std::size_t refs = section_offset(a.image.bytes(), Section::references);
    const OpenedImage section = refused([&](std::span<std::byte> b) { b[refs + 1] ^= std::byte{0x10}; });
    EXPECT_EQ(section.status, Status::image_corrupt);
    EXPECT_EQ(section.error_offset, refs) << "the references' checksum";
    // The same bytes one to seven bytes past an 8-byte boundary.
    std::vector<std::uint64_t> words(a.image.size() / 8 + 1);
    const std::span<std::byte> storage = std::as_writable_bytes(std::span(words));
    for (std::size_t shift = 1; shift < 8; ++shift) {
        std::memcpy(storage.data() + shift, a.image.bytes().data(), a.image.size());
        EXPECT_EQ(open_image(storage.subspan(shift, a.image.size())).status, Status::image_misaligned) << shift;
    }
}

// Structural checks behind the checksums: an edit that a hostile writer re-seals.
struct Hostile {
    Status status;
    std::size_t offset;
};
template <class Edit>
Hostile hostile(const Imaged& a, Edit edit) {
    AlignedBytes copy = a.image;
    const std::span<std::byte> b = copy.bytes();
    const std::size_t offset = edit(b);
    reseal(b);
    const OpenedImage img = open_image(b);
    EXPECT_EQ(img.error_offset, offset);
    return {img.status, img.error_offset};
}

TEST(TreeImage, ResealedHostileEditsAreRefusedWhereTheyAre) {
    const Imaged a = imaged(testkit::dyadic_grid_scene(5, 60));
    const std::span<const std::byte> b = a.image.bytes();
    ASSERT_TRUE(open_image(b).ok());
    const std::size_t nodes = section_offset(b, Section::nodes), refs = section_offset(b, Section::references);
    const std::size_t vertices = section_offset(b, Section::vertices);
    const std::size_t triangles = section_offset(b, Section::triangles);
    const std::uint32_t triangle_count = load32(b, kTriangleCountOffset);
    const std::uint32_t vertex_count = load32(b, kVertexCountOffset);
    ASSERT_FALSE(a.built.tree().nodes[0].is_leaf());

    EXPECT_EQ(hostile(a,
                      [&](std::span<std::byte> x) {
                          store32(x, refs + 4 * 3, triangle_count);  // a reference past the triangles
                          return refs + 4 * 3;
                      })
                  .status,
              Status::invalid_tree);
    EXPECT_EQ(hostile(a,
                      [&](std::span<std::byte> x) {
                          store32(x, triangles + 12 * 5 + 8, vertex_count);  // an index past the vertices
                          return triangles + 12 * 5 + 8;
                      })
                  .status,
              Status::invalid_triangle);
    for (const std::uint32_t right : {0u, 1u, load32(b, kNodeCountOffset)}) {  // the root's right child
        EXPECT_EQ(hostile(a,
                          [&](std::span<std::byte> x) {
                              store32(x, nodes + 4, (right << 2) | (load32(x, nodes + 4) & 3u));
                              return nodes;
                          })
                      .status,
                  Status::invalid_tree)
            << right;
    }
    EXPECT_EQ(hostile(a,
                      [&](std::span<std::byte> x) {
                          store32(x, nodes + 4, load32(x, nodes + 4) | 3u);  // the root made a leaf
                          return nodes;
                      })
                  .status,
              Status::invalid_tree);
    EXPECT_EQ(hostile(a,
                      [&](std::span<std::byte> x) {
                          const float nan = std::numeric_limits<float>::quiet_NaN();
                          store32(x, vertices + 12 * 2 + 4, std::bit_cast<std::uint32_t>(nan));
                          return vertices + 12 * 2 + 4;
                      })
                  .status,
              Status::invalid_triangle);
    EXPECT_EQ(hostile(a,
                      [&](std::span<std::byte> x) {
                          store32(x, vertices, std::bit_cast<std::uint32_t>(0x1p101f));  // beyond kMaxCoordinate
                          return vertices;
                      })
                  .status,
              Status::invalid_triangle);
    EXPECT_EQ(hostile(a,
                      [&](std::span<std::byte> x) {
                          store32(x, vertices, std::bit_cast<std::uint32_t>(100.0f));  // outside the scene box
                          return kBoundsOffset;
                      })
                  .status,
              Status::invalid_tree);
    EXPECT_EQ(hostile(a,
                      [&](std::span<std::byte> x) {
                          store32(x, kDepthOffset, load32(x, kDepthOffset) + 1);
                          return kDepthOffset;
                      })
                  .status,
              Status::invalid_tree);
    EXPECT_EQ(hostile(a,
                      [&](std::span<std::byte> x) {
                          store32(x, kTriangleCountOffset, triangle_count - 1);  // counts and sizes disagree
                          return section_entry(Section::triangles) + 8;
                      })
                  .status,
              Status::image_bad_layout);
    EXPECT_EQ(hostile(a,
                      [&](std::span<std::byte> x) {
                          x[kVariantNameOffset] = std::byte{'r'};  // a variant named, no aux section
                          return kVariantNameOffset;
                      })
                  .status,
              Status::image_bad_layout);
    EXPECT_EQ(hostile(a,
                      [&](std::span<std::byte> x) {
                          store32(x, kMethodOffset, 2);
                          return kMethodOffset;
                      })
                  .status,
              Status::image_bad_layout);
}

}  // namespace
}  // namespace kdtrav
