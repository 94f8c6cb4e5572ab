// SPDX-License-Identifier: Apache-2.0
// tests/leaf_lanes_isa.hpp for one instruction set: KDTRAV_TEST_ISA names it, and
// KDTRAV_TEST_LANES its lane type (tests/CMakeLists.txt compiles this file once per ISA,
// with its -m flag, as tools/ does with tools/trace_isa.cpp).
#include <cstring>

#include "kdtrav/kdtrav.hpp"
#include "leaf_lanes_isa.hpp"

namespace kdtrav::lanes_test::KDTRAV_TEST_ISA {
namespace {

using Lanes = KDTRAV_TEST_LANES;
using F = Lanes::Float;
constexpr std::uint32_t W = Lanes::kWidth;

F lanes_of(const detail::ShearedVertex* v, float detail::ShearedVertex::*member) {
    alignas(64) float f[W];
    for (std::uint32_t i = 0; i < W; ++i) f[i] = v[i].*member;
    F out;
    std::memcpy(&out.v, f, sizeof out.v);
    return out;
}

detail::ShearedLanes<F> sheared_lanes(const detail::ShearedVertex* v) {
    using S = detail::ShearedVertex;
    return {lanes_of(v, &S::x), lanes_of(v, &S::y), lanes_of(v, &S::z), lanes_of(v, &S::size), lanes_of(v, &S::scale)};
}

void filtered_sides(const detail::ShearedVertex* a, const detail::ShearedVertex* b, std::size_t n, float* value,
                    bool* certain) {
    for (std::size_t g = 0; g < n; g += W) {
        const detail::FilteredLanes<F> f =
            detail::filtered_side<ProvenEdgeFilter>(sheared_lanes(a + g), sheared_lanes(b + g));
        std::memcpy(value + g, &f.value.v, sizeof f.value.v);
        const unsigned certain_bits = bits(f.certain);
        for (std::uint32_t i = 0; i < W; ++i) certain[g + i] = (certain_bits >> i) & 1u;
    }
}

void misses(const TrianglePrecomputed& p, const detail::TriangleBlock* blocks, std::size_t groups, unsigned* out) {
    const detail::BlockReject<Lanes> reject(p);
    for (std::size_t g = 0; g < groups; ++g) out[g] = reject.misses(blocks + g * (W / detail::kBlockLanes));
}

void trace(const detail::LeafblockData& data, std::span<const Triangle> triangles, std::span<const Ray> rays,
           std::span<Hit> closest, std::span<Hit> any) {
    using V = LeafblockDirectionOn<Lanes>;
    for (std::size_t i = 0; i < rays.size(); ++i) {
        closest[i] = kdtrav::trace<V>(data, triangles, rays[i]);
        any[i] = kdtrav::trace<V, Query::any_hit>(data, triangles, rays[i]);
    }
}

void crossings(const detail::PacketRays<16>* rays, const detail::LaneIntervals<16>* t, const Node* nodes, std::size_t n,
               detail::PacketCrossing<16>* out) {
    for (std::size_t k = 0; k < n; ++k)
        out[k] = detail::cross_split_lanes<Lanes>(rays[k], nodes[k], t[k], detail::kAllLanes<16>);
}

template <class V>
void packets_of(const PacketT<4>::Data& data, std::span<const Triangle> triangles, std::span<const Ray> rays,
                std::span<Hit> closest, std::span<Hit> any) {
    constexpr std::size_t n = V::lanes;
    for (std::size_t i = 0; i + n <= rays.size(); i += n) {
        trace_packet<V>(data, triangles, std::span<const Ray, n>(rays.data() + i, n),
                        std::span<Hit, n>(closest.data() + i, n));
        trace_packet<V, Query::any_hit>(data, triangles, std::span<const Ray, n>(rays.data() + i, n),
                                        std::span<Hit, n>(any.data() + i, n));
    }
}

void packets(std::size_t variant, const PacketT<4>::Data& data, std::span<const Triangle> triangles,
             std::span<const Ray> rays, std::span<Hit> closest, std::span<Hit> any) {
    using detail::PacketWalk;
    switch (variant) {
        case 0:
            return packets_of<PacketT<4, kMaxTreeDepth, PacketWalk::octant_groups, Lanes>>(data, triangles, rays,
                                                                                           closest, any);
        case 1:
            return packets_of<PacketT<8, kMaxTreeDepth, PacketWalk::octant_groups, Lanes>>(data, triangles, rays,
                                                                                           closest, any);
        case 2:
            return packets_of<PacketT<16, kMaxTreeDepth, PacketWalk::octant_groups, Lanes>>(data, triangles, rays,
                                                                                            closest, any);
        case 3:
            return packets_of<PacketT<16, kMaxTreeDepth, PacketWalk::shaft, Lanes>>(data, triangles, rays, closest,
                                                                                    any);
        default:
            return packets_of<PacketT<16, kMaxTreeDepth, PacketWalk::omnidirectional, Lanes>>(data, triangles, rays,
                                                                                              closest, any);
    }
}

}  // namespace

#define KDTRAV_STRING(x) KDTRAV_STRING2(x)
#define KDTRAV_STRING2(x) #x
IsaLanes lanes() { return {KDTRAV_STRING(KDTRAV_TEST_ISA), W, filtered_sides, misses, trace, crossings, packets}; }

}  // namespace kdtrav::lanes_test::KDTRAV_TEST_ISA
