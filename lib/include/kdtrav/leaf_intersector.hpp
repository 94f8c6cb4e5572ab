// SPDX-License-Identifier: Apache-2.0
// Leaf intersectors: what a traversal hands each referenced primitive id to.
//
// A leaf intersector (the LeafIntersector concept, contracts.hpp) is a scene-wide object.
// For each query the traversal calls intersector.for_ray(ray) once, with the query's own
// ray, and gets the per-ray test (with whatever it precomputes for that ray); then, for
// every referenced primitive,
//     bool test(std::uint32_t prim, float tmin, Hit& best);
// tests primitive `prim` against the ray segment [tmin, best.t] and, if it finds a hit
// that is closer() than best, stores it in best and returns true. best.t starts at the
// ray's tmax and only shrinks, so best.t is always the current end of the segment. Since
// the ray reaches the test only through the traversal, the two cannot disagree.
#pragma once
#include <cstdint>

#include "kdtrav/detail/inline.hpp"
#include "kdtrav/hit.hpp"
#include "kdtrav/mesh.hpp"

namespace kdtrav {

// The watertight triangle test (triangle.hpp) over a soup or an indexed mesh.
template <TriangleMesh Mesh>
class TriangleIntersector {
public:
    explicit constexpr TriangleIntersector(const Mesh& mesh) : mesh_(mesh) {}

    class Test {
    public:
        constexpr Test(const Mesh& mesh, const Ray& ray) : mesh_(mesh), pre_(ray) {}

        KDTRAV_INLINE constexpr bool operator()(std::uint32_t prim, float tmin, Hit& best) const {
            const TriangleHit h = intersect(pre_, triangle_at(mesh_, prim), tmin, best.t);
            if (!h.hit || !closer(h.t, prim, best)) return false;
            best = {h.t, h.u, h.v, prim};
            return true;
        }

        // For leaf-level tests of the same triangles (detail/leaf_block_test.hpp).
        constexpr const Mesh& mesh() const { return mesh_; }
        constexpr const TrianglePrecomputed& precomputed() const { return pre_; }

    private:
        Mesh mesh_;  // a span or an IndexedMesh: a view, cheap to copy
        TrianglePrecomputed pre_;
    };

    constexpr Test for_ray(const Ray& ray) const { return Test(mesh_, ray); }

private:
    Mesh mesh_;
};

TriangleIntersector(std::span<const Triangle>)->TriangleIntersector<std::span<const Triangle>>;
TriangleIntersector(IndexedMesh)->TriangleIntersector<IndexedMesh>;

}  // namespace kdtrav
