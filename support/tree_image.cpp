// SPDX-License-Identifier: Apache-2.0
#include "tree_image.hpp"

#include <bit>
#include <cstring>
#include <map>

#include "file_bytes.hpp"

namespace kdtrav::support {

IndexedSoup index_soup(std::span<const Triangle> soup) {
    IndexedSoup out;
    out.triangles.reserve(soup.size());
    std::map<std::array<std::uint32_t, 3>, std::uint32_t> seen;
    for (const Triangle& t : soup) {
        IndexTriple ids{};
        const Vec3* corners[3] = {&t.v0, &t.v1, &t.v2};
        for (int k = 0; k < 3; ++k) {
            const Vec3& v = *corners[k];
            const std::array<std::uint32_t, 3> key{std::bit_cast<std::uint32_t>(v[0]),
                                                   std::bit_cast<std::uint32_t>(v[1]),
                                                   std::bit_cast<std::uint32_t>(v[2])};
            const auto [it, fresh] = seen.try_emplace(key, static_cast<std::uint32_t>(out.vertices.size()));
            if (fresh) out.vertices.push_back(v);
            ids[k] = it->second;
        }
        out.triangles.push_back(ids);
    }
    return out;
}

std::vector<Triangle> soup_of(const IndexedMesh& mesh) {
    std::vector<Triangle> out;
    out.reserve(mesh.size());
    for (std::size_t i = 0; i < mesh.size(); ++i) out.push_back(triangle_at(mesh, i));
    return out;
}

AlignedBytes image_of(const TreeView& tree, std::span<const Triangle> soup, const BuildConfig& config) {
    const IndexedSoup indexed = index_soup(soup);
    ImageContents contents;
    contents.tree = tree;
    contents.mesh = indexed.mesh();
    contents.method = config.method;
    contents.traversal_cost = config.traversal_cost;
    contents.intersection_cost = config.intersection_cost;
    AlignedBytes out;
    out.resize(image_bytes(contents));
    write_image(contents, out.bytes());
    return out;
}

bool looks_like_image(std::span<const std::byte> bytes) {
    return bytes.size() >= sizeof image_layout::kMagic &&
           std::memcmp(bytes.data(), image_layout::kMagic, sizeof image_layout::kMagic) == 0;
}

bool read_aligned_file(const std::string& path, AlignedBytes& out, std::string& error) {
    std::string bytes;
    if (!detail::read_file_bytes(path, bytes, error)) return false;
    out.resize(bytes.size());
    if (!bytes.empty()) std::memcpy(out.bytes().data(), bytes.data(), bytes.size());
    return true;
}

bool write_bytes_file(const std::string& path, std::span<const std::byte> bytes, std::string& error) {
    return detail::write_file_bytes(path, {reinterpret_cast<const char*>(bytes.data()), bytes.size()}, error);
}

std::string describe_refusal(const OpenedImage& image) {
    return std::string(status_name(image.status)) + " at byte " + std::to_string(image.error_offset);
}

}  // namespace kdtrav::support
