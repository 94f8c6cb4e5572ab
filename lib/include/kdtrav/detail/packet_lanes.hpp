// SPDX-License-Identifier: Apache-2.0
// The lanes of a packet (detail/packet_traversal.hpp, packet_leaf.hpp): a bit per lane,
// and each lane's parameter interval at a node.
#pragma once
#include <bit>
#include <cstdint>

#include "kdtrav/detail/inline.hpp"

namespace kdtrav::detail {

// One bit per lane; packets have at most 32 lanes.
using LaneMask = std::uint32_t;

template <std::uint32_t Lanes>
inline constexpr LaneMask kAllLanes = Lanes == 32 ? ~LaneMask{0} : (LaneMask{1} << Lanes) - 1;

// Calls f(lane) for every set bit of mask, lowest lane first.
template <class F>
KDTRAV_INLINE constexpr void for_each_lane(LaneMask mask, F&& f) {
    while (mask) {
        f(static_cast<std::uint32_t>(std::countr_zero(mask)));
        mask &= mask - 1;
    }
}

// The parameter intervals of every lane of a packet at one node.
template <std::uint32_t Lanes>
struct LaneIntervals {
    float t0[Lanes];
    float t1[Lanes];
};

}  // namespace kdtrav::detail
