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

// The exact triangle test (triangle.hpp) over a soup or an indexed mesh.
//
// A triangle is referenced by every leaf it overlaps, so a ray passing through several of
// them hands it to the test again (on the firmware's target scene a fifth of all tests,
// a third of those on the exact path; on the dragon's random rays about 12%). The per-ray
// test remembers the last kRecentTests primitives and skips them, which changes no answer:
// intersect() is a function of the ray and the triangle, the segment only changes by
// best.t shrinking (tmin is the ray's; a call with another tmin is tested and not
// remembered), so a repeat would either find the same crossing,
// which best already holds or beats (best only ever moves to closer() hits), or miss. An
// any-hit query stops at its first hit, so its repeats were misses too.
template <TriangleMesh Mesh>
class TriangleIntersector {
public:
    static constexpr std::uint32_t kRecentTests = 8;

    explicit constexpr TriangleIntersector(const Mesh& mesh) : mesh_(mesh) {}

    class Test {
    public:
        constexpr Test(const Mesh& mesh, const Ray& ray) : mesh_(mesh), pre_(ray), tmin_(ray.tmin) {
            for (std::uint32_t& r : recent_) r = kNoHit;
        }

        KDTRAV_INLINE constexpr bool operator()(std::uint32_t prim, float tmin, Hit& best) {
            if (tmin == tmin_) {  // always, from the library; a caller's own segments are all tested
                for (const std::uint32_t r : recent_)
                    if (r == prim) return false;
                recent_[next_] = prim;
                next_ = next_ + 1 == kRecentTests ? 0 : next_ + 1;
            }
            return test_into(pre_, triangle_at(mesh_, prim), prim, tmin, best);
        }

        // For leaf-level tests of the same triangles (detail/leaf_block_test.hpp).
        constexpr const Mesh& mesh() const { return mesh_; }
        constexpr const TrianglePrecomputed& precomputed() const { return pre_; }

    private:
        Mesh mesh_;  // a span or an IndexedMesh: a view, cheap to copy
        TrianglePrecomputed pre_;
        float tmin_;                          // the ray's: the segments the recent tests saw start there
        std::uint32_t recent_[kRecentTests];  // kNoHit: empty (never an id: that takes 2^32 triangles)
        std::uint32_t next_ = 0;              // the slot the next primitive not in the ring takes
    };

    constexpr Test for_ray(const Ray& ray) const { return Test(mesh_, ray); }

private:
    Mesh mesh_;
};

TriangleIntersector(std::span<const Triangle>)->TriangleIntersector<std::span<const Triangle>>;
TriangleIntersector(IndexedMesh)->TriangleIntersector<IndexedMesh>;

}  // namespace kdtrav
