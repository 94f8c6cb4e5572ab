// SPDX-License-Identifier: Apache-2.0
#include <cstdio>
#include <vector>

#include <kdtrav/kdtrav.hpp>

int main() {
    const std::vector<kdtrav::Triangle> triangles = {{{0, 0, 5}, {1, 0, 5}, {0, 1, 5}}};
    std::vector<std::byte> memory(kdtrav::required_bytes(triangles.size()));  // or a static array
    const kdtrav::BuildResult built = kdtrav::build(triangles, memory);
    if (built.status != kdtrav::Status::ok) return 1;

    const kdtrav::Ray ray{{0.25f, 0.25f, 0}, {0, 0, 1}};
    const kdtrav::Hit hit = kdtrav::trace(built.tree, triangles, ray);
    std::printf("hit triangle %u at t = %g\n", hit.prim, hit.t);
}
