// SPDX-License-Identifier: Apache-2.0
// Instruction-set dispatch, as Embree does it: the ISA-specific code (the leaf loop of
// leafblock-direction, whose lane width follows the instruction set, and the packet
// variants' walks, whose classification runs on 4, 8 or 16 lanes) is compiled once per
// instruction set (tools/trace_isa.cpp, built three times: baseline x86-64 = SSE2,
// -mavx2, -mavx512f; never -mfma, and -ffp-contract=off as everywhere), and one of them is
// chosen at run time: the widest the CPU has (__builtin_cpu_supports), unless the
// environment (KDTRAV_ISA=sse2|avx2|avx512) or --isa says otherwise. Every instruction set
// gives the same hits, bit for bit (the lanes run the scalar test's formulas); `kdtrav
// bench --isa sse2,avx2,avx512` times and compares them side by side.
//
// Only leafblock-direction and the packet variants have per-ISA code; every other variant
// is the baseline build whatever the choice (the variants' scalar code does not change
// with the instruction set). The ISA translation units contain nothing else, all inlined
// into their entry points ([[gnu::flatten]]) but for the packet walk and the shafts' probe,
// which have the lane type among their template arguments (so a symbol of their own) and
// are flattened themselves, so no wider code can stand in for a baseline symbol
// (tests/tool_isa.sh symbols checks the binary).
#pragma once
#include <span>
#include <string>
#include <vector>

#include "args.hpp"
#include "kdtrav/kdtrav.hpp"
#include "packet_groups.hpp"

namespace kdtrav::tool {

enum class Isa { sse2, avx2, avx512 };
inline constexpr Isa kIsas[] = {Isa::sse2, Isa::avx2, Isa::avx512};

const char* isa_name(Isa isa);
// Whether this CPU runs `isa` (and the tool was built with it: x86-64 only).
bool isa_supported(Isa isa);
// KDTRAV_ISA when set (Failure for an unknown or unsupported name), else the widest supported.
Isa default_isa();

// --isa NAME[,NAME...], shared by the commands that trace.
OptionSpec isa_option(bool many);
// The instruction sets --isa names (default: {default_isa()}); UsageError for an unknown
// name, a name given twice or a list when !many, Failure for one this CPU lacks.
std::vector<Isa> isas_from(const ParsedArgs& args, bool many);

// The packet variants of the registry (PacketT with the baseline lanes).
template <class V>
inline constexpr bool kRegistryPacket = false;
template <std::uint32_t Lanes, detail::PacketWalk Walk>
inline constexpr bool kRegistryPacket<PacketT<Lanes, kMaxTreeDepth, Walk>> = true;

// Variants with code per instruction set: leafblock-direction and the packet variants.
template <class V>
inline constexpr bool kPerIsa = std::is_same_v<V, LeafblockDirection> || kRegistryPacket<V>;

// The rays traced one by one with leafblock-direction's leaf loop compiled for `isa`, the
// triangle intersector over `triangles` and NullObserver: trace_rays' loop on that ISA.
void trace_leafblocks(Isa isa, const LeafblockDirection::Data& data, std::span<const Triangle> triangles,
                      std::span<const Ray> rays, std::span<Hit> hits, Query query);

// The rays traced in packets (trace_in_packets, packet_groups.hpp) with the packet variant
// of that shape (PacketT<lanes, kMaxTreeDepth, walk>) on `isa`'s lanes, the triangle
// intersector over `triangles` and NullObserver.
void trace_packets(Isa isa, PacketShape shape, const PacketData& data, std::span<const Triangle> triangles,
                   std::span<const Ray> rays, std::span<Hit> hits, Query query);

}  // namespace kdtrav::tool
