// SPDX-License-Identifier: Apache-2.0
// The leaf test of a packet across its lanes (walk_packet, detail/packet_traversal.hpp):
// at a leaf, each triangle is first rejected for many lanes at once, and only the lanes
// it does not reject get the scalar triangle test.
//
// THE REJECT. The scalar test (triangle.hpp, intersect) returns a miss as soon as two of
// the three edge values have certain opposite signs (detail::opposite), before it looks
// at t; most tests end there. The leaf blocks' reject (leaf_block_test.hpp) computes that
// rule for one ray and several triangles; here it is one triangle and several rays: the
// vertices are broadcast, and each lane's origin (in its ray's axis order kx, ky, kz) and
// shear sx, sy are its own. The shear and the filtered sides are the same templates
// (detail/edge_side.hpp) on the lanes of the instruction set, so each lane's values and
// certain flags are the scalar ones, and a lane is rejected exactly when intersect()
// would return a miss by that rule. The vertices must be picked in one axis order, so
// the lanes of a leaf are taken in groups of rays with the same order (a coherent packet
// has one). Every other lane goes to intersect() itself, with the lane's own tmin and best
// hit, so t, u, v, the exact fallback and the tie-break are the scalar test's by
// construction. Each lane tests the leaf's primitives in their order and an any-hit lane
// stops at its first hit, as QueryContext::visit_leaf does; skipping the intersector's
// ring of recent tests changes no answer (a primitive tested again gives the same t, and
// closer() keeps the earlier hit: the argument of the leaf blocks, which skip it too).
// The observer of each lane sees its leaf and every primitive it tests, in order.
//
// Used where the lanes have SIMD (not on NoLanes: the Cortex-M4F build keeps the
// per-lane loop), the leaf intersector is the triangle intersector and the query is not
// bounded (a budget counts single tests: those keep QueryContext's loop).
#pragma once
#include <bit>
#include <cstdint>
#include <span>

#include "kdtrav/detail/inline.hpp"
#include "kdtrav/detail/leaf_block_test.hpp"
#include "kdtrav/detail/packet_crossing.hpp"
#include "kdtrav/detail/packet_lanes.hpp"
#include "kdtrav/mesh.hpp"

namespace kdtrav::detail {

// The query kind of a lane context (QueryContext<Q, Test, Observer>).
template <class Context>
inline constexpr Query kQueryOf = Query::closest_hit;
template <Query Q, class Test, class Observer>
inline constexpr Query kQueryOf<QueryContext<Q, Test, Observer>> = Q;

// A lane context whose leaves can be tested across lanes: the triangle intersector's test,
// not a bounded query.
template <class Context>
concept TriangleLaneContext = !Context::kBounded && requires(const Context& c) {
    c.test.precomputed();
    c.test.mesh();
};

// Each lane's shear (TrianglePrecomputed), one array per value: the origin in the lane's
// own axis order, sx, sy, and the order itself (kx | ky << 2 | kz << 4).
template <std::uint32_t Lanes>
struct PacketShear {
    float org[3][Lanes];
    float sx[Lanes], sy[Lanes];
    std::uint32_t order[Lanes];

    constexpr void set(std::uint32_t lane, const TrianglePrecomputed& p) {
        org[0][lane] = p.org[p.kx];
        org[1][lane] = p.org[p.ky];
        org[2][lane] = p.org[p.kz];
        sx[lane] = p.sx;
        sy[lane] = p.sy;
        order[lane] = static_cast<std::uint32_t>(p.kx | p.ky << 2 | p.kz << 4);
    }
};

struct NoShear {};  // where the leaves are tested lane by lane

// The lanes of `group` (all with axis order k) for which `tri` is certainly a miss of
// intersect(), by its miss rule; L::kWidth lanes at a time.
template <class L, std::uint32_t Lanes>
KDTRAV_INLINE LaneMask lanes_missing(const PacketShear<Lanes>& s, LaneMask group, const Triangle& tri, const int k[3]) {
    using F = typename L::Float;
    constexpr LaneMask kChunk = (LaneMask{1} << L::kWidth) - 1;
    const Lanes3<F> v0{{F(tri.v0[k[0]]), F(tri.v0[k[1]]), F(tri.v0[k[2]])}};
    const Lanes3<F> v1{{F(tri.v1[k[0]]), F(tri.v1[k[1]]), F(tri.v1[k[2]])}};
    const Lanes3<F> v2{{F(tri.v2[k[0]]), F(tri.v2[k[1]]), F(tri.v2[k[2]])}};
    LaneMask misses = 0;
    for (std::uint32_t c = 0; c < Lanes; c += L::kWidth) {
        if (((group >> c) & kChunk) == 0) continue;
        const Lanes3<F> org{{L::load(s.org[0] + c), L::load(s.org[1] + c), L::load(s.org[2] + c)}};
        const F sx = L::load(s.sx + c), sy = L::load(s.sy + c);
        misses |= LaneMask{miss_rule(shear(v0, org, 0, 1, 2, sx, sy), shear(v1, org, 0, 1, 2, sx, sy),
                                     shear(v2, org, 0, 1, 2, sx, sy))}
                  << c;
    }
    return misses & group;
}

// A read prefetch of triangle `prim` of a mesh: a triangle soup's 36 bytes (which may
// straddle two cache lines), an indexed mesh's vertex indices.
KDTRAV_INLINE void prefetch_triangle(std::span<const Triangle> soup, std::uint32_t prim) {
    const auto* bytes = reinterpret_cast<const unsigned char*>(soup.data() + prim);
    prefetch(bytes);
    prefetch(bytes + sizeof(Triangle) - 1);
}
KDTRAV_INLINE void prefetch_triangle(const IndexedMesh& mesh, std::uint32_t prim) {
    prefetch(mesh.triangles.data() + prim);
}

// Tests leaf `index` for the lanes of `active` (contexts lanes[i], intervals t for the
// observers); returns the lanes that are done after it (any hit: found one).
template <class Simd, std::uint32_t Lanes, class Context>
KDTRAV_INLINE LaneMask visit_leaf_across(Context* const* lanes, const PacketShear<Lanes>& s, std::uint32_t index,
                                         const Node& node, const LaneIntervals<Lanes>& t, LaneMask active) {
    using L = CrossingLanes<Simd, Lanes>;
    constexpr Query Q = kQueryOf<Context>;
    for_each_lane(active, [&](std::uint32_t i) { lanes[i]->observer.leaf(index, node, t.t0[i], t.t1[i]); });
    const std::uint32_t count = node.reference_count();
    if (count == 0) return 0;  // most leaves a ray visits are empty
    const Context& lead = *lanes[std::countr_zero(active)];
    const std::uint32_t* refs = lead.tree.references.data() + node.first_reference();
    const auto& mesh = lead.test.mesh();  // the same intersector for every lane
    // Every triangle of the leaf requested at once, so that their cache misses overlap
    // instead of each waiting for the previous triangle's tests.
    for (std::uint32_t j = 0; j < count; ++j) prefetch_triangle(mesh, refs[j]);
    LaneMask done = 0;
    for (LaneMask todo = active; todo != 0;) {
        const std::uint32_t order = s.order[std::countr_zero(todo)];
        LaneMask group = 0;
        for_each_lane(todo, [&](std::uint32_t i) { group |= LaneMask{s.order[i] == order} << i; });
        todo &= ~group;
        const int k[3] = {static_cast<int>(order & 3u), static_cast<int>((order >> 2) & 3u),
                          static_cast<int>(order >> 4)};
        for (std::uint32_t j = 0; j < count && group != 0; ++j) {
            const std::uint32_t prim = refs[j];
            const Triangle tri = triangle_at(mesh, prim);
            const LaneMask kept = group & ~lanes_missing<L>(s, group, tri, k);
            for_each_lane(group, [&](std::uint32_t i) { lanes[i]->observer.primitive_test(prim); });
            for_each_lane(kept, [&](std::uint32_t i) {
                Context& c = *lanes[i];
                if (!test_into(c.test.precomputed(), tri, prim, c.ray.tmin, c.best)) return;
                if constexpr (Q == Query::any_hit) {
                    group &= ~(LaneMask{1} << i);
                    done |= LaneMask{1} << i;
                }
            });
        }
    }
    return done;
}

}  // namespace kdtrav::detail
