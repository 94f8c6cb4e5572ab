// SPDX-License-Identifier: Apache-2.0
// Past the first trace: an indexed mesh read in place, a variant with auxiliary data in
// caller memory, an observer, an any-hit query, and a user's own leaf intersector.
#include <cstdio>
#include <vector>

#include <kdtrav/kdtrav.hpp>

// A user primitive: axis-aligned squares z = height, [0, 1] x [0, 1]. A leaf intersector
// makes, per ray, a test that sees the ray the traversal is tracing.
struct Squares {
    std::vector<float> heights;

    auto for_ray(const kdtrav::Ray& ray) const {
        return [this, ray](std::uint32_t prim, float tmin, kdtrav::Hit& best) {
            if (ray.dir[2] == 0.0f) return false;
            const float t = (heights[prim] - ray.org[2]) / ray.dir[2];
            const kdtrav::Vec3 p = ray.org + ray.dir * t;
            if (!(t >= tmin && t <= best.t) || p[0] < 0 || p[0] > 1 || p[1] < 0 || p[1] > 1) return false;
            if (!kdtrav::closer(t, prim, best)) return false;
            best = {t, p[0], p[1], prim};
            return true;
        };
    }
};

int main() {
    // A unit square at z = 5 as two triangles sharing the diagonal's vertices.
    const std::vector<kdtrav::Vec3> vertices = {{0, 0, 5}, {1, 0, 5}, {1, 1, 5}, {0, 1, 5}};
    const std::vector<kdtrav::IndexTriple> indices = {{0, 1, 2}, {0, 2, 3}};
    const kdtrav::IndexedMesh mesh{vertices, indices};

    std::vector<std::byte> memory(kdtrav::required_bytes(mesh.size()));
    const kdtrav::BuildResult built = kdtrav::build(mesh, memory);
    if (built.status != kdtrav::Status::ok) return 1;

    // Ropes keep six neighbor links per leaf in memory the caller provides.
    std::vector<std::byte> aux(kdtrav::aux_bytes<kdtrav::Ropes>(built.tree));
    const auto ropes = kdtrav::prepare<kdtrav::Ropes>(built.tree, aux);
    if (!ropes.ok()) return 1;

    const kdtrav::Ray ray{{0.75f, 0.5f, 0}, {0, 0, 1}};
    kdtrav::TraversalStats stats;
    const kdtrav::Hit hit = kdtrav::trace<kdtrav::Ropes>(ropes.data, mesh, ray, stats);
    std::printf("ropes: triangle %u at t = %g after %llu steps (%zu bytes of links)\n", hit.prim, hit.t,
                static_cast<unsigned long long>(stats.steps()), aux.size());
    std::printf("occluded: %s\n", kdtrav::occluded(built.tree, mesh, ray) ? "yes" : "no");

    // The same tree over user primitives: square i stands where triangle i was built.
    const Squares squares{{5.0f, 5.0f}};
    const kdtrav::Hit square = kdtrav::trace(built.tree, squares, ray);
    std::printf("squares: %u at t = %g\n", square.prim, square.t);
    return hit.prim == 0 && square.found() ? 0 : 1;
}
