// SPDX-License-Identifier: Apache-2.0
// The C++ half of the C API test (fixture.h): the image and rays come from the test kit,
// the expected answers from the C++ API on the same bytes.
#include "fixture.h"

#include <bit>
#include <cstring>
#include <vector>

#include "kdtrav/image.hpp"
#include "kdtrav/trace.hpp"
#include "testkit/rays.hpp"
#include "testkit/scenes.hpp"
#include "testkit/trees.hpp"

namespace {

std::span<const std::byte> bytes(const void* image, std::size_t size) {
    return {static_cast<const std::byte*>(image), size};
}

}  // namespace

extern "C" {

size_t fixture_write_image(void* out, size_t capacity) {
    const kdtrav::testkit::TestTree t = kdtrav::testkit::build_test_tree(kdtrav::testkit::box_scene(7, 24));
    if (t.result.status != kdtrav::Status::ok) return 0;
    // The image holds an indexed mesh: three vertices of their own per triangle.
    std::vector<kdtrav::Vec3> vertices;
    std::vector<kdtrav::IndexTriple> indices;
    for (const kdtrav::Triangle& tri : t.triangles) {
        const auto i = static_cast<std::uint32_t>(vertices.size());
        vertices.insert(vertices.end(), {tri.v0, tri.v1, tri.v2});
        indices.push_back({i, i + 1, i + 2});
    }
    kdtrav::ImageContents contents;
    contents.tree = t.result.tree;
    contents.mesh = {vertices, indices};
    const kdtrav::WrittenImage w = kdtrav::write_image(contents, {static_cast<std::byte*>(out), capacity});
    return w.status == kdtrav::Status::ok ? w.bytes_used : 0;
}

size_t fixture_rays(const void* image, size_t size, kdtrav_ray* out, size_t capacity) {
    const kdtrav::OpenedImage img = kdtrav::open_image(bytes(image, size));
    if (!img.ok()) return 0;
    std::vector<kdtrav::Triangle> soup;
    for (std::size_t i = 0; i < img.scene.mesh.size(); ++i) soup.push_back(kdtrav::triangle_at(img.scene.mesh, i));
    const std::vector<kdtrav::Ray> rays = kdtrav::testkit::mixed_rays(11, img.scene.tree, soup, capacity);
    std::memcpy(out, rays.data(), rays.size() * sizeof(kdtrav::Ray));
    return rays.size();
}

int fixture_trace(const void* image, size_t size, const kdtrav_ray* ray, int any_hit, kdtrav_hit* out) {
    const kdtrav::OpenedImage img = kdtrav::open_image(bytes(image, size));
    if (!img.ok()) return 0;
    const auto r = std::bit_cast<kdtrav::Ray>(*ray);
    const kdtrav::Hit h = any_hit ? kdtrav::trace<kdtrav::Query::any_hit>(img.scene.tree, img.scene.mesh, r)
                                  : kdtrav::trace(img.scene.tree, img.scene.mesh, r);
    *out = std::bit_cast<kdtrav_hit>(h);
    return 1;
}

}  // extern "C"
