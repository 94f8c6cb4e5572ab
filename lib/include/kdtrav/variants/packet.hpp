// SPDX-License-Identifier: Apache-2.0
// packet-4, packet-8, packet-16: Wald's packet traversal (survey section 4.2) of 4, 8 or
// 16 rays at once, detail/packet_traversal.hpp. Each ray of a packet gets exactly the
// answer recursive-direction gives it alone, bit for bit; packets of rays with mixed
// direction signs are split by octant, and malformed rays in a packet miss.
//
// The packet entry point is trace_packet (kdtrav/packet.hpp). The single-ray entry that
// every variant has (and that the properties, the exhaustive check, the fuzzers and
// `kdtrav verify` call) traces the ray as one lane of a packet whose other lanes are its
// companions (detail/packet_companions.hpp): neighbours that share its octant and
// diverge from it, and malformed or mixed-sign rays. So every check of a single ray is
// also a check that the other lanes of its packet cannot change its answer.
//
// packet-entry-4, packet-entry-8, packet-entry-16: the same walk from each octant group's
// entry node (survey section 4.4, Reshetov et al.'s entry-point search): the group skips
// the top of the tree, where every lane provably takes the same one child, and each
// lane's answer and events stay exactly recursive-direction's (detail/packet_traversal.hpp,
// entry_node). Coherent packets (a pinhole camera's tiles) gain; others start at the root.
//
// packet-shaft-4, packet-shaft-8, packet-shaft-16: the same walk from each octant group's
// shaft entry (survey sections 4.4 and 4.5, MLRTA's deeper entry points and adaptive
// tiling): below entry_node's node the shaft also leaves out a side where its rays can
// reach only empty leaves, and a packet of more than four lanes is split into blocks of
// four where the geometry stops its shaft; each lane's answer stays recursive-direction's
// and it tests the same primitives in the same order, but it skips some empty leaves and
// the inner nodes above them (detail/packet_traversal.hpp, shaft_entry, walk_shaft).
//
// packet-omni-4, packet-omni-8, packet-omni-16: omnidirectional packets (survey section
// 4.7, Reshetov 2006, Tsakok et al. 2008): every lane walks together, whatever its
// direction, with no split by octant; each lane visits its children in its own
// single-ray order, so its answer and events are still recursive-direction's
// (detail/packet_traversal.hpp, omni_step). Meant for incoherent rays.
//
// Memory per packet: tree.depth stack entries of 8 + 8 * Lanes bytes (node, lane mask,
// two intervals per lane; omnidirectional: 8 more, the parent and the reversed lanes).
// Step bound: the lane's own nodes, at most nodes.size().
#pragma once
#include "kdtrav/detail/numbered_name.hpp"
#include "kdtrav/detail/packet_companions.hpp"
#include "kdtrav/detail/packet_traversal.hpp"
#include "kdtrav/detail/stack_preparation.hpp"

namespace kdtrav {

template <std::uint32_t Lanes, std::uint32_t StackCapacity = kMaxTreeDepth,
          detail::PacketWalk Walk = detail::PacketWalk::octant_groups, class Simd = detail::BaselineLanes>
struct PacketT : detail::StackPreparation<StackCapacity> {
    static_assert(Lanes >= 2 && Lanes <= 32, "a packet has 2 to 32 lanes (one bit each in a LaneMask)");
    using typename detail::StackPreparation<StackCapacity>::Data;

    static constexpr std::uint32_t lanes = Lanes;
    static constexpr detail::PacketWalk walk = Walk;
    // Whether each lane's events are exactly its single-ray ones; a shaft's lanes skip
    // some empty leaves and the inner nodes above them (their tests are the same).
    static constexpr bool single_ray_events = Walk != detail::PacketWalk::shaft;
    static constexpr const char* name =
        Walk == detail::PacketWalk::entry_search      ? detail::NumberedName<"packet-entry", Lanes, 0>::value
        : Walk == detail::PacketWalk::shaft           ? detail::NumberedName<"packet-shaft", Lanes, 0>::value
        : Walk == detail::PacketWalk::omnidirectional ? detail::NumberedName<"packet-omni", Lanes, 0>::value
                                                      : detail::NumberedName<"packet", Lanes, 0>::value;

    // Every lane of the packet; lane i reports its events to `observer`, all to the same one.
    template <Query Q, class Intersector, class Observer>
    static void trace_packet(const Data& d, std::span<const Ray, Lanes> rays, const Intersector& intersector,
                             Observer& observer, std::span<Hit, Lanes> hits) {
        Observer* observers[Lanes];
        for (auto& o : observers) o = &observer;
        detail::trace_lanes<Q, Lanes, StackCapacity, Walk, Simd>(d.tree, rays, intersector, observers,
                                                                 detail::kAllLanes<Lanes>, hits);
    }

    // One ray, as a lane of a packet of companions; only its lane reports events.
    template <Query Q, class Intersector, class Observer>
    static Hit trace(const Data& d, const Ray& ray, const Intersector& intersector, Observer& observer) {
        const detail::CompanionPacket<Lanes> packet(ray);
        Observer* observers[Lanes] = {};
        observers[packet.lane] = &observer;
        Hit hits[Lanes];
        detail::trace_lanes<Q, Lanes, StackCapacity, Walk, Simd>(
            d.tree, std::span<const Ray, Lanes>(packet.rays), intersector, observers,
            detail::LaneMask{1} << packet.lane, std::span<Hit, Lanes>(hits));
        return hits[packet.lane];
    }
};

using Packet4 = PacketT<4>;
using Packet8 = PacketT<8>;
using Packet16 = PacketT<16>;
using EntryPacket4 = PacketT<4, kMaxTreeDepth, detail::PacketWalk::entry_search>;
using EntryPacket8 = PacketT<8, kMaxTreeDepth, detail::PacketWalk::entry_search>;
using EntryPacket16 = PacketT<16, kMaxTreeDepth, detail::PacketWalk::entry_search>;
using ShaftPacket4 = PacketT<4, kMaxTreeDepth, detail::PacketWalk::shaft>;
using ShaftPacket8 = PacketT<8, kMaxTreeDepth, detail::PacketWalk::shaft>;
using ShaftPacket16 = PacketT<16, kMaxTreeDepth, detail::PacketWalk::shaft>;
using OmniPacket4 = PacketT<4, kMaxTreeDepth, detail::PacketWalk::omnidirectional>;
using OmniPacket8 = PacketT<8, kMaxTreeDepth, detail::PacketWalk::omnidirectional>;
using OmniPacket16 = PacketT<16, kMaxTreeDepth, detail::PacketWalk::omnidirectional>;

}  // namespace kdtrav
