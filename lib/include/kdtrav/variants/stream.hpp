// SPDX-License-Identifier: Apache-2.0
// stream-4, stream-8 (and StreamT<K> for other K): recursive-direction's walk for a batch of independent
// rays, K of them in flight on one thread, each one's next node prefetched while the
// others take a step (survey section 6.4; detail/stream_traversal.hpp). Each ray gets
// exactly the answer recursive-direction gives it alone, bit for bit.
//
// The batch entry point is trace_stream (kdtrav/stream.hpp). The single-ray entry that
// every variant has (and that the properties, the exhaustive check, the fuzzers and
// `kdtrav verify` call) traces the ray in a batch of K + K/2 rays with its companions
// (detail/packet_companions.hpp): neighbours, a mixed-sign ray, malformed rays; so the ray
// sometimes starts in a slot of its own and sometimes in one a finished companion left,
// and every check of a single ray is also a check that the others in flight cannot change
// its answer.
//
// Memory per batch: K slots of one ray's state each, a stack of StackCapacity entries of
// 12 bytes among it: about 1 KB per slot at the default capacity of 64. Step bound:
// recursive-direction's, nodes.size() per ray. stream-16 is not registered: its 15 KB of
// slots do not fit the firmware test's 16 KB stack budget beside the rest of the test.
#pragma once
#include <span>

#include "kdtrav/detail/numbered_name.hpp"
#include "kdtrav/detail/packet_companions.hpp"
#include "kdtrav/detail/stream_traversal.hpp"
#include "kdtrav/variants/recursive_direction.hpp"

namespace kdtrav {

template <std::uint32_t K, std::uint32_t StackCapacity = kMaxTreeDepth>
struct StreamT : detail::StackPreparation<StackCapacity> {
    using typename detail::StackPreparation<StackCapacity>::Data;
    // recursive-direction's walk with the branch-free push (detail/stack_traversal.hpp, Push).
    using Walk = detail::StackWalk<detail::DirectionClassifier, detail::ThreeValueEntries, StackCapacity,
                                   detail::Push::branch_free>;

    static constexpr std::uint32_t rays_in_flight = K;
    static constexpr const char* name = detail::NumberedName<"stream", K, 0>::value;

    // Every ray of the batch; each reports its events to `observer`, all to the same one.
    template <Query Q, class Intersector, class Observer>
    static void trace_stream(const Data& d, std::span<const Ray> rays, const Intersector& intersector,
                             Observer& observer, std::span<Hit> hits) {
        detail::trace_stream<Q, Walk, K>(
            d.tree, rays, intersector, [&](std::size_t) { return &observer; }, hits);
    }

    // One ray, in a batch of companions; only the ray itself reports events.
    template <Query Q, class Intersector, class Observer>
    static Hit trace(const Data& d, const Ray& ray, const Intersector& intersector, Observer& observer) {
        constexpr std::uint32_t n = K + K / 2;
        const detail::CompanionPacket<n> batch(ray);
        Hit hits[n];
        detail::trace_stream<Q, Walk, K>(
            d.tree, std::span<const Ray>(batch.rays), intersector,
            [&](std::size_t i) { return i == batch.lane ? &observer : nullptr; }, std::span<Hit>(hits));
        return hits[batch.lane];
    }
};

using Stream4 = StreamT<4>;
using Stream8 = StreamT<8>;
using Stream16 = StreamT<16>;

}  // namespace kdtrav
