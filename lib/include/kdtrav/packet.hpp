// SPDX-License-Identifier: Apache-2.0
// Tracing packets of rays (survey section 4): the calls a user writes.
//
//   kdtrav::Hit hits[8];
//   kdtrav::trace_packet<kdtrav::Packet8>(prepared.data, mesh, rays, hits);
//
// `rays` and `hits` are spans (or arrays) of exactly V::lanes elements; hits[i] is the
// answer for rays[i], bit for bit what trace<RecursiveDirection> gives that ray alone, and
// a miss for a malformed one. Rays whose directions have different sign bits may share a
// packet (packet-N splits it by octant, packet-omni-N walks it whole), but coherent
// packets (neighbouring pixels of a tile, shadow rays towards one light) are what make
// packets fast.
#pragma once
#include <bit>
#include <cstdint>
#include <span>

#include "kdtrav/trace.hpp"
#include "kdtrav/variants/packet.hpp"

namespace kdtrav {

// A registered variant with a packet entry point of V::lanes rays.
template <class V>
concept PacketVariant = Variant<V> &&
    requires(const typename V::Data& data, std::span<const Ray, V::lanes> rays, std::span<Hit, V::lanes> hits,
             const TriangleIntersector<std::span<const Triangle>>& intersector, NullObserver& observer) {
    { V::lanes } -> std::convertible_to<std::uint32_t>;
    V::template trace_packet<Query::closest_hit>(data, rays, intersector, observer, hits);
    V::template trace_packet<Query::any_hit>(data, rays, intersector, observer, hits);
};

// TraversalStats (the lanes' events, each as if traced alone) and the packet's own work:
// the inner nodes its walks classified, all lanes at once, and those the entry search of
// the packet-entry variants stepped over (the lanes' inner_nodes count both). Without
// entry search a packet classifies classified + skipped nodes; lane_nodes_skipped sums
// the active lanes over the skipped nodes.
struct PacketStats : TraversalStats {
    std::uint64_t packet_classified = 0;
    std::uint64_t packet_skipped = 0;
    std::uint64_t lane_nodes_skipped = 0;
    std::uint64_t probed = 0;  // nodes the shafts' searches probed (packet-shaft-W)

    constexpr void shaft_probes(std::uint32_t nodes) { probed += nodes; }
    constexpr void packet_inner_node(std::uint32_t, detail::LaneMask lanes, bool skipped) {
        if (!skipped) {
            ++packet_classified;
            return;
        }
        ++packet_skipped;
        lane_nodes_skipped += static_cast<std::uint64_t>(std::popcount(lanes));
    }
    constexpr void add(const PacketStats& o) {
        TraversalStats::add(o);
        packet_classified += o.packet_classified;
        packet_skipped += o.packet_skipped;
        lane_nodes_skipped += o.lane_nodes_skipped;
        probed += o.probed;
    }
};

// The answers for a packet of rays with packet variant V prepared (prepare<V>, trace.hpp).
// The observer sees the events of every lane, as if each ray were traced alone.
template <PacketVariant V, Query Q = Query::closest_hit, Scene S, TraversalObserver O = NullObserver>
void trace_packet(const typename V::Data& data, const S& scene, std::span<const Ray, V::lanes> rays,
                  std::span<Hit, V::lanes> hits, O&& observer = {}) {
    if constexpr (LeafIntersector<S>)
        V::template trace_packet<Q>(data, rays, scene, observer, hits);
    else
        V::template trace_packet<Q>(data, rays, TriangleIntersector(scene), observer, hits);
}

// Whether anything lies on each ray's segment: occluded[i] for rays[i].
template <PacketVariant V, Scene S, TraversalObserver O = NullObserver>
void occluded_packet(const typename V::Data& data, const S& scene, std::span<const Ray, V::lanes> rays,
                     std::span<bool, V::lanes> occluded, O&& observer = {}) {
    Hit hits[V::lanes];
    trace_packet<V, Query::any_hit>(data, scene, rays, std::span<Hit, V::lanes>(hits), observer);
    for (std::uint32_t i = 0; i < V::lanes; ++i) occluded[i] = hits[i].found();
}

}  // namespace kdtrav
