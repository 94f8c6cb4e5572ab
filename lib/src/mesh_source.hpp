// SPDX-License-Identifier: Apache-2.0
// The builder's view of its input: a triangle soup or an indexed mesh (mesh.hpp), read
// triangle by triangle, so both split methods serve both without a copy of the mesh.
#pragma once
#include <cstddef>

#include "kdtrav/mesh.hpp"

namespace kdtrav::detail {

class MeshSource {
public:
    constexpr MeshSource() = default;
    constexpr MeshSource(std::span<const Triangle> soup) : soup_(soup.data()), count_(soup.size()) {}
    constexpr MeshSource(const IndexedMesh& mesh)
        : vertices_(mesh.vertices.data()), indices_(mesh.triangles.data()), count_(mesh.size()) {}

    constexpr std::size_t size() const { return count_; }
    constexpr Triangle operator[](std::size_t i) const {
        if (soup_ != nullptr) return soup_[i];
        const IndexTriple& t = indices_[i];
        return {vertices_[t[0]], vertices_[t[1]], vertices_[t[2]]};
    }
    // Where triangle i's data starts, for a prefetch hint.
    constexpr const void* address(std::size_t i) const {
        return soup_ != nullptr ? static_cast<const void*>(soup_ + i) : static_cast<const void*>(indices_ + i);
    }

private:
    const Triangle* soup_ = nullptr;
    const Vec3* vertices_ = nullptr;
    const IndexTriple* indices_ = nullptr;
    std::size_t count_ = 0;
};

}  // namespace kdtrav::detail
