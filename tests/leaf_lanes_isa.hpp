// SPDX-License-Identifier: Apache-2.0
// The leaf lanes of one instruction set, as plain functions (tests/leaf_lanes_isa.cpp,
// compiled once per ISA into test_leaf_lanes_isa): inputs and the scalar expectations are
// made by the baseline test (tests/test_leaf_lanes_isa.cpp), which calls these only when
// the CPU has the instruction set.
#pragma once
#include <cstddef>
#include <cstdint>
#include <span>

#include "kdtrav/detail/edge_side.hpp"
#include "kdtrav/detail/leaf_blocks.hpp"
#include "kdtrav/variants/leafblock_direction.hpp"

namespace kdtrav::lanes_test {

struct IsaLanes {
    const char* name;
    std::uint32_t width;  // lanes: 4, 8 or 16
    // value[i], certain[i]: filtered_side(a[i], b[i]) on the lanes; n a multiple of width.
    void (*filtered_sides)(const detail::ShearedVertex* a, const detail::ShearedVertex* b, std::size_t n, float* value,
                           bool* certain);
    // misses[g]: BlockReject's lane bits for the group of width / 4 blocks from blocks[g * width / 4].
    void (*misses)(const TrianglePrecomputed& p, const detail::TriangleBlock* blocks, std::size_t groups,
                   unsigned* misses);
    // leafblock-direction on these lanes, closest and any hit of every ray.
    void (*trace)(const detail::LeafblockData& data, std::span<const Triangle> triangles, std::span<const Ray> rays,
                  std::span<Hit> closest, std::span<Hit> any);
    // The packet classification (cross_split_lanes) of 16-lane packets on these lanes:
    // near_t1, far_t0 and the near and far lane bits of packet k at node nodes[k].
    void (*crossings)(const detail::PacketRays<16>* rays, const detail::LaneIntervals<16>* t, const Node* nodes,
                      std::size_t n, detail::PacketCrossing<16>* out);
    // The packet variants on these lanes (packet-4, -8, -16, packet-shaft-16, packet-omni-16,
    // in that order), rays in consecutive packets, closest and any hit of every ray.
    static constexpr std::size_t kPacketVariants = 5;
    void (*packets)(std::size_t variant, const PacketT<4>::Data& data, std::span<const Triangle> triangles,
                    std::span<const Ray> rays, std::span<Hit> closest, std::span<Hit> any);
};

#define KDTRAV_DECLARE_LANES_TEST(isa) \
    namespace isa {                    \
    IsaLanes lanes();                  \
    }
KDTRAV_DECLARE_LANES_TEST(sse2)
KDTRAV_DECLARE_LANES_TEST(avx2)
KDTRAV_DECLARE_LANES_TEST(avx512)
#undef KDTRAV_DECLARE_LANES_TEST

}  // namespace kdtrav::lanes_test
