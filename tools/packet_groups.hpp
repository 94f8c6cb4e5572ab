// SPDX-License-Identifier: Apache-2.0
// How the tool hands a batch of rays to a packet variant: consecutive groups of V::lanes
// rays, one packet each (so the ray order decides how coherent its packets are); a short
// last group is padded with malformed rays, which miss and whose hits are dropped, so
// every ray goes through trace_packet. Used by trace_rays (tracing.hpp) and by the packet
// walks compiled per instruction set (trace_isa.cpp), so it includes only the library:
// nothing here may instantiate a standard-library function in a wider translation unit.
#pragma once
#include <cstddef>
#include <span>

#include "kdtrav/kdtrav.hpp"

namespace kdtrav::tool {

// A packet variant of the registry by its shape: PacketT<lanes, kMaxTreeDepth, walk>. Every
// packet variant's Data is the same (the tree).
struct PacketShape {
    std::uint32_t lanes;
    detail::PacketWalk walk;
};
using PacketData = PacketT<4>::Data;

inline constexpr Ray kPaddingRay{{0, 0, 0}, {1, 0, 0}, 1.0f, 0.0f};  // tmin > tmax: malformed, a miss

template <class V, Query Q, class Observer>
void trace_in_packets(const typename V::Data& data, std::span<const Triangle> triangles, std::span<const Ray> rays,
                      std::span<Hit> hits, Observer& observer) {
    constexpr std::size_t n = V::lanes;
    std::size_t i = 0;
    for (; i + n <= rays.size(); i += n)
        trace_packet<V, Q>(data, triangles, std::span<const Ray, n>(rays.data() + i, n),
                           std::span<Hit, n>(hits.data() + i, n), observer);
    if (i == rays.size()) return;
    Ray tail[n];
    Hit tail_hits[n];
    for (std::size_t k = 0; k < n; ++k) tail[k] = i + k < rays.size() ? rays[i + k] : kPaddingRay;
    trace_packet<V, Q>(data, triangles, std::span<const Ray, n>(tail), std::span<Hit, n>(tail_hits), observer);
    for (std::size_t k = 0; i + k < rays.size(); ++k) hits[i + k] = tail_hits[k];
}

}  // namespace kdtrav::tool
