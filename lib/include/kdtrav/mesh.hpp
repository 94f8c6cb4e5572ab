// SPDX-License-Identifier: Apache-2.0
// The two ways a mesh lives in caller memory: a triangle soup (std::span<const Triangle>,
// three vertices per triangle) or an indexed mesh (a vertex buffer and uint32 index
// triples, the form firmware and most mesh files keep). The builder and the triangle
// intersector read either through triangle_at(), so a program keeps one copy of a mesh.
#pragma once
#include <array>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <span>

#include "kdtrav/triangle.hpp"

namespace kdtrav {

using IndexTriple = std::array<std::uint32_t, 3>;

struct IndexedMesh {
    std::span<const Vec3> vertices;
    std::span<const IndexTriple> triangles;  // vertex indices, each < vertices.size()

    constexpr std::size_t size() const { return triangles.size(); }
};

constexpr std::size_t triangle_count(std::span<const Triangle> soup) { return soup.size(); }
constexpr std::size_t triangle_count(const IndexedMesh& mesh) { return mesh.size(); }

// Triangle i of a mesh. For an indexed mesh the indices must be in range: build()
// checks them once (Status::invalid_triangle, InvalidTriangle::index_out_of_range).
constexpr Triangle triangle_at(std::span<const Triangle> soup, std::size_t i) { return soup[i]; }
constexpr Triangle triangle_at(const IndexedMesh& mesh, std::size_t i) {
    const IndexTriple& t = mesh.triangles[i];
    return {mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]};
}

// What TriangleIntersector reads: one of the two views, never a container. (An owning
// type such as std::vector<Triangle> converts to the soup's span; taken as a mesh type of
// its own it would be copied into every intersector and every per-ray test.)
template <class M>
concept TriangleMesh = std::same_as<M, std::span<const Triangle>> || std::same_as<M, IndexedMesh>;

}  // namespace kdtrav
