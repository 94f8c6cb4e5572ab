// SPDX-License-Identifier: Apache-2.0
// The default scene: size, determinism, finiteness, and the properties its parts exist
// for (axis-aligned planar triangles, closed spheres with shared edges).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <map>
#include <numeric>
#include <unordered_map>

#include "default_scene.hpp"
#include "scene.hpp"

namespace kdtrav::support {
namespace {

using Key = std::array<std::uint32_t, 3>;  // a vertex by its exact bits

Key key_of(Vec3 v) {
    Key k{};
    std::memcpy(k.data(), v.e, sizeof k);
    return k;
}

struct KeyHash {
    std::size_t operator()(const Key& k) const { return (k[0] * 73856093u) ^ (k[1] * 19349663u) ^ (k[2] * 83492791u); }
};

const Mesh& scene() {
    static const Mesh mesh = default_scene();
    return mesh;
}

const Vec3& vertex(const Triangle& t, int i) { return i == 0 ? t.v0 : i == 1 ? t.v1 : t.v2; }

TEST(DefaultScene, HasAtLeast100kTriangles) {
    EXPECT_EQ(scene().name, "default");
    EXPECT_GE(scene().triangles.size(), 100000u);
    EXPECT_LE(scene().triangles.size(), 250000u);
    std::printf("default scene: %zu triangles\n", scene().triangles.size());
}

TEST(DefaultScene, TwoCallsGiveIdenticalBits) {
    const Mesh again = default_scene();
    ASSERT_EQ(again.triangles.size(), scene().triangles.size());
    EXPECT_EQ(std::memcmp(again.triangles.data(), scene().triangles.data(), again.triangles.size() * sizeof(Triangle)),
              0);
}

TEST(DefaultScene, AllFiniteAndNoZeroAreaTriangles) {
    for (std::size_t i = 0; i < scene().triangles.size(); ++i) {
        const Triangle& t = scene().triangles[i];
        for (int k = 0; k < 3; ++k)
            for (int a = 0; a < 3; ++a) ASSERT_TRUE(std::isfinite(vertex(t, k)[a])) << "triangle " << i;
        // Exact in double: differences and products of floats of this size are exact.
        std::array<double, 3> e1{}, e2{};
        for (int a = 0; a < 3; ++a) {
            e1[a] = double(t.v1[a]) - t.v0[a];
            e2[a] = double(t.v2[a]) - t.v0[a];
        }
        const double cx = e1[1] * e2[2] - e1[2] * e2[1], cy = e1[2] * e2[0] - e1[0] * e2[2],
                     cz = e1[0] * e2[1] - e1[1] * e2[0];
        ASSERT_TRUE(cx != 0.0 || cy != 0.0 || cz != 0.0) << "degenerate triangle " << i;
    }
}

// Triangles lying exactly in x = 0, y = 0 and z = 0 (the walls and the floor).
TEST(DefaultScene, ContainsAxisAlignedPlanarTriangles) {
    std::array<std::size_t, 3> in_zero_plane{};
    for (const Triangle& t : scene().triangles)
        for (int a = 0; a < 3; ++a)
            if (t.v0[a] == 0.0f && t.v1[a] == 0.0f && t.v2[a] == 0.0f) ++in_zero_plane[a];
    for (int a = 0; a < 3; ++a) EXPECT_GE(in_zero_plane[a], 1000u) << "axis " << a;
}

// Connected components of triangles that share vertex positions (exact bits).
std::vector<std::vector<std::size_t>> components(const std::vector<Triangle>& tris) {
    std::vector<std::size_t> parent(tris.size());
    std::iota(parent.begin(), parent.end(), 0);
    const auto find = [&](std::size_t x) {
        while (parent[x] != x) x = parent[x] = parent[parent[x]];
        return x;
    };
    std::unordered_map<Key, std::size_t, KeyHash> owner;
    for (std::size_t i = 0; i < tris.size(); ++i) {
        for (int k = 0; k < 3; ++k) {
            const auto [it, inserted] = owner.emplace(key_of(vertex(tris[i], k)), i);
            if (!inserted) parent[find(i)] = find(it->second);
        }
    }
    std::map<std::size_t, std::vector<std::size_t>> groups;
    for (std::size_t i = 0; i < tris.size(); ++i) groups[find(i)].push_back(i);
    std::vector<std::vector<std::size_t>> out;
    for (auto& [root, members] : groups) out.push_back(std::move(members));
    return out;
}

// Every vertex at the same distance from the vertices' centroid, to float precision.
bool is_sphere(const std::vector<Triangle>& tris, const std::vector<std::size_t>& members) {
    if (members.size() < 100) return false;
    std::array<double, 3> c{};
    for (std::size_t i : members)
        for (int k = 0; k < 3; ++k)
            for (int a = 0; a < 3; ++a) c[a] += vertex(tris[i], k)[a];
    for (double& x : c) x /= 3.0 * members.size();
    double lo = 1e300, hi = 0.0;
    for (std::size_t i : members) {
        for (int k = 0; k < 3; ++k) {
            const Vec3 v = vertex(tris[i], k);
            const double d = std::hypot(v[0] - c[0], v[1] - c[1], v[2] - c[2]);
            lo = std::min(lo, d);
            hi = std::max(hi, d);
        }
    }
    return hi - lo <= 1e-5 * hi;
}

// Closed and consistently oriented: each directed edge once, its reverse once.
bool is_closed(const std::vector<Triangle>& tris, const std::vector<std::size_t>& members) {
    std::map<std::pair<Key, Key>, int> directed;
    for (std::size_t i : members)
        for (int k = 0; k < 3; ++k) ++directed[{key_of(vertex(tris[i], k)), key_of(vertex(tris[i], (k + 1) % 3))}];
    for (const auto& [edge, count] : directed) {
        const auto reverse = directed.find({edge.second, edge.first});
        if (count != 1 || reverse == directed.end() || reverse->second != 1) return false;
    }
    return true;
}

// Positive for a closed mesh whose triangles face outward (divergence theorem).
double signed_volume(const std::vector<Triangle>& tris, const std::vector<std::size_t>& members) {
    double volume = 0.0;
    for (std::size_t i : members) {
        const Triangle& t = tris[i];
        const double a[3] = {t.v0[0], t.v0[1], t.v0[2]}, b[3] = {t.v1[0], t.v1[1], t.v1[2]},
                     c[3] = {t.v2[0], t.v2[1], t.v2[2]};
        volume += a[0] * (b[1] * c[2] - b[2] * c[1]) + a[1] * (b[2] * c[0] - b[0] * c[2]) +
                  a[2] * (b[0] * c[1] - b[1] * c[0]);
    }
    return volume / 6.0;
}

TEST(DefaultScene, SpheresAreWatertightByExactSharedEdges) {
    const auto& tris = scene().triangles;
    std::size_t spheres = 0, closed = 0;
    for (const auto& members : components(tris)) {
        const bool sphere = is_sphere(tris, members);
        const bool is_closed_mesh = is_closed(tris, members);
        if (sphere) {
            ++spheres;
            EXPECT_TRUE(is_closed_mesh) << "a sphere of " << members.size() << " triangles is not closed";
        }
        if (is_closed_mesh) {
            ++closed;
            EXPECT_GT(signed_volume(tris, members), 0.0) << "closed part of " << members.size() << " faces inward";
        }
    }
    std::printf("%zu sphere-like components, %zu closed components\n", spheres, closed);
    EXPECT_GE(spheres, 6u);  // five UV spheres and a geodesic one
    EXPECT_GE(closed, 9u);   // and the torus, the box on the floor and the slab
}

TEST(DefaultScene, BuildsWithTheDefaultConfig) {
    BuiltScene built;
    std::string error;
    ASSERT_TRUE(build_scene(scene().triangles, BuildConfig{}, built, error)) << error;
    EXPECT_EQ(built.result.status, Status::ok);
}

}  // namespace
}  // namespace kdtrav::support
