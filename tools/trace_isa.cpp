// SPDX-License-Identifier: Apache-2.0
// leafblock-direction's tight loop for one instruction set: compiled once per ISA
// (tools/CMakeLists.txt: KDTRAV_TOOL_ISA = sse2, avx2 or avx512, with the matching -m
// flag, and KDTRAV_TOOL_LANES its lane type: detail::BaselineLanes, detail::avx2::Lanes,
// detail::avx512::Lanes), each copy in its own namespace and with its own lane type
// (LeafblockDirectionOn<KDTRAV_TOOL_LANES>), so no two copies share a symbol. The entry
// points are [[gnu::flatten]]: everything they call is inlined into them, so this object
// defines no out-of-line copy of a shared inline function (the ray precomputation, the
// triangle test) compiled with wider instructions, which the linker could otherwise pick
// for the baseline code (tests/tool_isa_symbols.sh checks that).
#include <span>

#include "kdtrav/kdtrav.hpp"
#include "kdtrav/variants/leafblock_direction.hpp"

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

}  // namespace kdtrav::tool::KDTRAV_TOOL_ISA
