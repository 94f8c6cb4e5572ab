// SPDX-License-Identifier: Apache-2.0
// Tracing batches of rays with a variant chosen by name at run time: the one place
// where the tool turns a name into a registry type (kdtrav::with_variant) and a
// run-time query kind into the compile-time one.
#pragma once
#include <algorithm>
#include <atomic>
#include <span>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "args.hpp"
#include "errors.hpp"
#include "isa.hpp"
#include "kdtrav/kdtrav.hpp"
#include "packet_groups.hpp"
#include "scene.hpp"
#include "stopwatch.hpp"

namespace kdtrav::tool {

// Registered variant names, in registry order; the first is the default.
std::vector<std::string> variant_names();
std::string default_variant_name();
// Throws UsageError ("unknown variant 'x'; valid: a, b") for a name not in the registry.
void require_variant(std::string_view name);
// --variant NAME, shared by the commands that trace; checked with require_variant.
OptionSpec variant_option();
std::string variant_from(const ParsedArgs& args);
// The names of a comma list "a,b" given to --variant, each checked with require_variant;
// UsageError for an empty item or a name given twice.
std::vector<std::string> variant_list(std::string_view text);

// --packets W: shorthand for the packet variant of width W, "packet-W" (W = 4, 8 or 16).
OptionSpec packets_option(const std::string& help);
// The widths --packets names, in the order given (a comma list "4,8,16" when `many`),
// empty when it is absent. UsageError for any other width, or a list when !many.
std::vector<int> packet_widths_from(const ParsedArgs& args, bool many);
// "packet-W", checked with require_variant.
std::string packet_variant_name(int width);

// Prepares V for the scene's tree (and its mesh, for a variant that lays the mesh out), or
// throws Failure naming the variant and the status.
// Returned by move: the aux vector keeps its buffer, so spans in data stay valid.
template <class V>
support::PreparedVariant<V> prepare_or_fail(const support::BuiltScene& scene) {
    support::PreparedVariant<V> prepared(scene.tree(), scene.triangles);
    if (prepared.status != Status::ok)
        throw Failure(std::string("variant ") + V::name +
                      " cannot be prepared for this tree: " + status_name(prepared.status));
    return prepared;
}

// The rays trace_rays hands a variant at once: V::lanes for packet variants, 1 otherwise.
template <class V>
constexpr std::size_t group_size() {
    if constexpr (PacketVariant<V>)
        return V::lanes;
    else
        return 1;
}

// Traces rays[i] into hits[i] with the triangle intersector; the tight loop every
// command times. Observer is NullObserver for timed passes. A packet variant traces
// consecutive groups of V::lanes rays as one packet each (trace_in_packets,
// packet_groups.hpp). A stream variant traces the whole span as one stream (trace_stream).
template <class V, Query Q, class Observer>
void trace_rays(const typename V::Data& data, std::span<const Triangle> triangles, std::span<const Ray> rays,
                std::span<Hit> hits, Observer& observer) {
    if constexpr (PacketVariant<V>) {
        trace_in_packets<V, Q>(data, triangles, rays, hits, observer);
    } else if constexpr (StreamVariant<V>) {
        if (trace_stream<V, Q>(data, triangles, rays, hits, observer) != Status::ok)
            throw Failure("internal error: fewer hits than rays for " + std::string(V::name));
    } else {
        for (std::size_t i = 0; i < rays.size(); ++i) hits[i] = kdtrav::trace<V, Q>(data, triangles, rays[i], observer);
    }
}

// trace_rays with NullObserver, with the leaf loop (leafblock-direction) or the packet walk
// (packet-N, packet-entry-N, packet-shaft-N, packet-omni-N) compiled for `isa` where V has
// one per instruction set (kPerIsa), V's one build otherwise.
template <class V, Query Q>
void trace_rays_isa(Isa isa, const typename V::Data& data, std::span<const Triangle> triangles,
                    std::span<const Ray> rays, std::span<Hit> hits) {
    if constexpr (std::is_same_v<V, LeafblockDirection>) {
        trace_leafblocks(isa, data, triangles, rays, hits, Q);
    } else if constexpr (kPerIsa<V>) {
        trace_packets(isa, {V::lanes, V::walk}, data, triangles, rays, hits, Q);
    } else {
        NullObserver observer;
        trace_rays<V, Q>(data, triangles, rays, hits, observer);
    }
}

// Traces like trace_rays_isa, on `threads` threads that take chunks of kThreadChunk rays in
// turn (whole packets: the same packets as on one thread). The library keeps no global
// state and the prepared data is read-only, so the hits do not depend on the thread
// count. One thread traces the whole span at once.
inline constexpr std::size_t kThreadChunk = 4096;  // a multiple of every packet width

template <class V, Query Q>
void trace_rays_on(unsigned threads, Isa isa, const typename V::Data& data, std::span<const Triangle> triangles,
                   std::span<const Ray> rays, std::span<Hit> hits) {
    static_assert(kThreadChunk % group_size<V>() == 0, "a chunk holds whole packets");
    if (threads <= 1) return trace_rays_isa<V, Q>(isa, data, triangles, rays, hits);
    std::atomic<std::size_t> next{0};
    const auto work = [&] {
        for (std::size_t first; (first = next.fetch_add(kThreadChunk)) < rays.size();) {
            const std::size_t n = std::min(kThreadChunk, rays.size() - first);
            trace_rays_isa<V, Q>(isa, data, triangles, rays.subspan(first, n), hits.subspan(first, n));
        }
    };
    std::vector<std::thread> workers;
    for (unsigned t = 1; t < threads; ++t) workers.emplace_back(work);
    work();
    for (std::thread& w : workers) w.join();
}

// --threads N (1 to kMaxThreads, default 1), shared by the commands that trace batches.
inline constexpr unsigned kMaxThreads = 256;
OptionSpec threads_option();
unsigned threads_from(const ParsedArgs& args);

// Calls f.template operator()<Q>() with the compile-time query kind for `query`.
template <class F>
void with_query(Query query, F&& f) {
    if (query == Query::any_hit)
        f.template operator()<Query::any_hit>();
    else
        f.template operator()<Query::closest_hit>();
}

constexpr const char* query_name(Query q) { return q == Query::any_hit ? "any-hit" : "closest-hit"; }

// Prepares the named variant (UsageError if unknown) and traces every ray on `threads`
// threads (trace_rays_on, on `isa`) into hits (resized). Returns the CPU time (of all threads) and
// the wall time spent tracing (preparation excluded).
bench::Seconds trace_batch(const support::BuiltScene& scene, std::string_view variant, Query query,
                           std::span<const Ray> rays, std::vector<Hit>& hits, unsigned threads = 1,
                           Isa isa = default_isa());

// Traces every ray closest-hit with the named variant, each with its own TraversalStats:
// the work of every single ray (the cost heat map). Untimed; the hits are discarded.
std::vector<TraversalStats> trace_stats(const support::BuiltScene& scene, std::string_view variant,
                                        std::span<const Ray> rays);

}  // namespace kdtrav::tool
