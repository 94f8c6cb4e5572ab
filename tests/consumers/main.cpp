// SPDX-License-Identifier: Apache-2.0
// A program outside kdtrav that uses it as a package: builds a tree over two triangles
// in memory it owns, traces a ray through it and prints the version. Built by tests/consumers/find_package,
// tests/consumers/add_subdirectory and by pkg-config (scripts/check_consumers.sh).
#include <array>
#include <cstddef>
#include <cstdio>
#include <vector>

#include "kdtrav/kdtrav.hpp"
#include "kdtrav/version.hpp"

int main() {
    const std::array<kdtrav::Triangle, 2> triangles{{
        {{0.0f, 0.0f, 0.0f}, {1.0f, 0.0f, 0.0f}, {0.0f, 1.0f, 0.0f}},
        {{1.0f, 0.0f, 1.0f}, {1.0f, 1.0f, 1.0f}, {0.0f, 1.0f, 1.0f}},
    }};
    const kdtrav::BuildConfig config;
    std::vector<std::byte> arena(kdtrav::required_bytes(triangles.size(), config));
    const kdtrav::BuildResult built = kdtrav::build(triangles, arena, config);
    if (built.status != kdtrav::Status::ok) {
        std::printf("kdtrav %s: build failed, status %d\n", KDTRAV_VERSION_STRING, static_cast<int>(built.status));
        return 1;
    }
    const kdtrav::Hit hit = kdtrav::trace(built.tree, triangles, kdtrav::Ray{{0.75f, 0.75f, -1.0f}, {0, 0, 1}});
    std::printf("kdtrav %s: built a tree over %zu triangles in %zu of %zu bytes, hit triangle %u at t = %g\n",
                KDTRAV_VERSION_STRING, triangles.size(), built.bytes_used, arena.size(), hit.prim, hit.t);
    return hit.prim == 1 ? 0 : 1;
}
