// SPDX-License-Identifier: Apache-2.0
// The code with one copy per instruction set: leafblock-direction's tight loop and the
// packet variants' walks, compiled once per ISA (tools/CMakeLists.txt: KDTRAV_TOOL_ISA =
// sse2, avx2 or avx512, with the matching -m flag, and KDTRAV_TOOL_LANES its lane type:
// detail::BaselineLanes, detail::avx2::Lanes, detail::avx512::Lanes), each copy in its own
// namespace and with its own lane type (LeafblockDirectionOn<KDTRAV_TOOL_LANES>,
// PacketT<..., KDTRAV_TOOL_LANES>), so no two copies share a symbol. The entry points are
// [[gnu::flatten]]: everything they call is inlined into them, except the functions the
// library keeps out of line (the packet walk and the shafts' probe, which have the lane
// type among their template arguments, and the triangle test's exact fallback: see
// tools/CMakeLists.txt), so this object defines no out-of-line copy of a shared inline
// function (the ray precomputation, the triangle test) compiled with wider instructions,
// which the linker could otherwise pick for the baseline code (tests/tool_isa.sh symbols
// checks that).
#include <span>

#include "kdtrav/kdtrav.hpp"
#include "kdtrav/variants/leafblock_direction.hpp"
#include "packet_groups.hpp"

#if !defined(KDTRAV_TOOL_ISA) || !defined(KDTRAV_TOOL_LANES)
#error "KDTRAV_TOOL_ISA (sse2, avx2 or avx512) and KDTRAV_TOOL_LANES name this translation unit's instruction set"
#endif

namespace kdtrav::tool::KDTRAV_TOOL_ISA {

using Variant = LeafblockDirectionOn<KDTRAV_TOOL_LANES>;

template <Query Q>
[[gnu::flatten]] void trace_all(const Variant::Data& data, std::span<const Triangle> triangles,
                                std::span<const Ray> rays, std::span<Hit> hits) {
    NullObserver observer;
    for (std::size_t i = 0; i < rays.size(); ++i)
        hits[i] = kdtrav::trace<Variant, Q>(data, triangles, rays[i], observer);
}

void trace_leafblocks(const Variant::Data& data, std::span<const Triangle> triangles, std::span<const Ray> rays,
                      std::span<Hit> hits, Query query) {
    if (query == Query::any_hit)
        trace_all<Query::any_hit>(data, triangles, rays, hits);
    else
        trace_all<Query::closest_hit>(data, triangles, rays, hits);
}

template <std::uint32_t Lanes, detail::PacketWalk Walk, Query Q>
[[gnu::flatten]] void trace_packets_as(const PacketData& data, std::span<const Triangle> triangles,
                                       std::span<const Ray> rays, std::span<Hit> hits) {
    NullObserver observer;
    trace_in_packets<PacketT<Lanes, kMaxTreeDepth, Walk, KDTRAV_TOOL_LANES>, Q>(data, triangles, rays, hits, observer);
}

template <std::uint32_t Lanes, Query Q>
void trace_packets_of(detail::PacketWalk walk, const PacketData& data, std::span<const Triangle> triangles,
                      std::span<const Ray> rays, std::span<Hit> hits) {
    using enum detail::PacketWalk;
    switch (walk) {
        case entry_search: return trace_packets_as<Lanes, entry_search, Q>(data, triangles, rays, hits);
        case shaft: return trace_packets_as<Lanes, shaft, Q>(data, triangles, rays, hits);
        case omnidirectional: return trace_packets_as<Lanes, omnidirectional, Q>(data, triangles, rays, hits);
        default: return trace_packets_as<Lanes, octant_groups, Q>(data, triangles, rays, hits);
    }
}

template <Query Q>
void trace_packets_for(PacketShape shape, const PacketData& data, std::span<const Triangle> triangles,
                       std::span<const Ray> rays, std::span<Hit> hits) {
    switch (shape.lanes) {
        case 4: return trace_packets_of<4, Q>(shape.walk, data, triangles, rays, hits);
        case 8: return trace_packets_of<8, Q>(shape.walk, data, triangles, rays, hits);
        default: return trace_packets_of<16, Q>(shape.walk, data, triangles, rays, hits);
    }
}

void trace_packets(PacketShape shape, const PacketData& data, std::span<const Triangle> triangles,
                   std::span<const Ray> rays, std::span<Hit> hits, Query query) {
    if (query == Query::any_hit)
        trace_packets_for<Query::any_hit>(shape, data, triangles, rays, hits);
    else
        trace_packets_for<Query::closest_hit>(shape, data, triangles, rays, hits);
}

}  // namespace kdtrav::tool::KDTRAV_TOOL_ISA
