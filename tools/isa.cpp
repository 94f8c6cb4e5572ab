// SPDX-License-Identifier: Apache-2.0
#include "isa.hpp"

#include <algorithm>
#include <cstdlib>

#include "errors.hpp"

namespace kdtrav::tool {

// The entry points of tools/trace_isa.cpp, one per instruction set.
#define KDTRAV_DECLARE_ISA(isa)                                                                             \
    namespace isa {                                                                                         \
    void trace_leafblocks(const LeafblockDirection::Data&, std::span<const Triangle>, std::span<const Ray>, \
                          std::span<Hit>, Query);                                                           \
    void trace_packets(PacketShape, const PacketData&, std::span<const Triangle>, std::span<const Ray>,     \
                       std::span<Hit>, Query);                                                              \
    }
KDTRAV_DECLARE_ISA(sse2)
#if defined(KDTRAV_TOOL_WIDE_ISAS)  // x86-64: tools/CMakeLists.txt builds the AVX2 and AVX-512 copies
KDTRAV_DECLARE_ISA(avx2)
KDTRAV_DECLARE_ISA(avx512)
#endif
#undef KDTRAV_DECLARE_ISA

namespace {

Isa isa_named(std::string_view name, std::string_view where) {
    for (const Isa isa : kIsas)
        if (name == isa_name(isa)) return isa;
    throw UsageError(std::string(where) + ": unknown instruction set '" + std::string(name) +
                     "'; valid: sse2, avx2, avx512");
}

Isa require_supported(Isa isa, std::string_view where) {
    if (!isa_supported(isa))
        throw Failure(std::string(where) + ": this CPU does not support " + isa_name(isa) + " (it supports: " + [] {
            std::string s;
            for (const Isa i : kIsas)
                if (isa_supported(i)) s += (s.empty() ? "" : ", ") + std::string(isa_name(i));
            return s;
        }() + ")");
    return isa;
}

}  // namespace

const char* isa_name(Isa isa) {
    switch (isa) {
        case Isa::avx2: return "avx2";
        case Isa::avx512: return "avx512";
        default: return "sse2";
    }
}

bool isa_supported(Isa isa) {
    switch (isa) {
#if defined(KDTRAV_TOOL_WIDE_ISAS)
        // The lanes use AVX2 (and AVX) instructions only; AVX-512F only (lanes_avx512.hpp).
        case Isa::avx2: return __builtin_cpu_supports("avx2");
        case Isa::avx512: return __builtin_cpu_supports("avx512f");
#endif
        case Isa::sse2: return true;  // the baseline (on another host: its baseline lanes, NoLanes)
        default: return false;
    }
}

Isa default_isa() {
    if (const char* env = std::getenv("KDTRAV_ISA"); env && *env)
        return require_supported(isa_named(env, "KDTRAV_ISA"), "KDTRAV_ISA");
    Isa best = Isa::sse2;
    for (const Isa isa : kIsas)
        if (isa_supported(isa)) best = isa;
    return best;
}

OptionSpec isa_option(bool many) {
    return {"--isa", "", many ? "sse2|avx2|avx512[,...]" : "sse2|avx2|avx512",
            std::string("instruction set of leafblock-direction's leaf loop and the packet variants' lanes") +
                (many ? " (a comma list: each timed)" : "") +
                " (default: $KDTRAV_ISA, else the widest this CPU has: " + isa_name(default_isa()) + ")"};
}

std::vector<Isa> isas_from(const ParsedArgs& args, bool many) {
    const std::string* text = args.find("--isa");
    if (!text) return {default_isa()};
    std::vector<Isa> isas;
    std::size_t start = 0;
    while (true) {
        const std::size_t comma = text->find(',', start);
        const Isa isa =
            isa_named(text->substr(start, comma == std::string::npos ? std::string::npos : comma - start), "--isa");
        if (std::find(isas.begin(), isas.end(), isa) != isas.end())
            throw UsageError(std::string("--isa: ") + isa_name(isa) + " given twice");
        isas.push_back(isa);
        if (comma == std::string::npos) break;
        start = comma + 1;
    }
    if (isas.size() > 1 && !many) throw UsageError("--isa takes one instruction set here, not a list");
    for (const Isa isa : isas) require_supported(isa, "--isa");
    return isas;
}

void trace_leafblocks(Isa isa, const LeafblockDirection::Data& data, std::span<const Triangle> triangles,
                      std::span<const Ray> rays, std::span<Hit> hits, Query query) {
    // Never an instruction the CPU lacks, whoever asks (isas_from and default_isa check first).
    require_supported(isa, "trace");
    switch (isa) {
#if defined(KDTRAV_TOOL_WIDE_ISAS)
        case Isa::avx2: return avx2::trace_leafblocks(data, triangles, rays, hits, query);
        case Isa::avx512: return avx512::trace_leafblocks(data, triangles, rays, hits, query);
#endif
        default: return sse2::trace_leafblocks(data, triangles, rays, hits, query);
    }
}

void trace_packets(Isa isa, PacketShape shape, const PacketData& data, std::span<const Triangle> triangles,
                   std::span<const Ray> rays, std::span<Hit> hits, Query query) {
    require_supported(isa, "trace");
    switch (isa) {
#if defined(KDTRAV_TOOL_WIDE_ISAS)
        case Isa::avx2: return avx2::trace_packets(shape, data, triangles, rays, hits, query);
        case Isa::avx512: return avx512::trace_packets(shape, data, triangles, rays, hits, query);
#endif
        default: return sse2::trace_packets(shape, data, triangles, rays, hits, query);
    }
}

}  // namespace kdtrav::tool
