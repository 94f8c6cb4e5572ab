// SPDX-License-Identifier: Apache-2.0
// Tracing streams (batches) of independent rays, several in flight per thread so that one
// ray's cache misses overlap the others' work (survey section 6.4): the calls a user
// writes.
//
//   std::span<const kdtrav::Ray> rays = ...;   // any number, in any order
//   std::span<kdtrav::Hit> hits = ...;         // as many
//   kdtrav::trace_stream<kdtrav::Stream8>(prepared.data, mesh, rays, hits);
//
// hits[i] is the answer for rays[i], bit for bit what trace<RecursiveDirection> gives that
// ray alone, and a miss for a malformed one. Memory is fixed (V::rays_in_flight rays'
// state on the stack), whatever the batch's length. Unlike a packet, a stream needs no
// coherence: its rays share nothing but the thread.
#pragma once
#include <span>

#include "kdtrav/trace.hpp"
#include "kdtrav/variants/stream.hpp"

namespace kdtrav {

// A registered variant with a stream entry point.
template <class V>
concept StreamVariant = Variant<V> &&
    requires(const typename V::Data& data, std::span<const Ray> rays, std::span<Hit> hits,
             const TriangleIntersector<std::span<const Triangle>>& intersector, NullObserver& observer) {
    { V::rays_in_flight } -> std::convertible_to<std::uint32_t>;
    V::template trace_stream<Query::closest_hit>(data, rays, intersector, observer, hits);
    V::template trace_stream<Query::any_hit>(data, rays, intersector, observer, hits);
};

// The answers for a batch of rays with stream variant V prepared (prepare<V>, trace.hpp).
// The observer sees the events of every ray, interleaved. arena_too_small (and nothing
// traced) when hits is shorter than rays.
template <StreamVariant V, Query Q = Query::closest_hit, Scene S, TraversalObserver O = NullObserver>
[[nodiscard]] Status trace_stream(const typename V::Data& data, const S& scene, std::span<const Ray> rays,
                                  std::span<Hit> hits, O&& observer = {}) {
    if (hits.size() < rays.size()) return Status::arena_too_small;
    if constexpr (LeafIntersector<S>)
        V::template trace_stream<Q>(data, rays, scene, observer, hits);
    else
        V::template trace_stream<Q>(data, rays, TriangleIntersector(scene), observer, hits);
    return Status::ok;
}

}  // namespace kdtrav
