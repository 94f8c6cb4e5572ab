// SPDX-License-Identifier: Apache-2.0
// brute-force: every primitive, no tree. The reference every variant is compared with:
// it uses the same leaf intersector and tie-break, so on the same primitives the closest
// hit is the same bits.
//
// With the library's triangle test (and no budget) the primitives go through the leaf
// blocks' test (detail/leaf_block_test.hpp), gathered from the mesh in index order: the
// SIMD reject drops exactly lanes intersect() misses by its own rule, every other lane is
// intersect() itself, and the observer still sees every primitive, so hits and tallies are
// the per-primitive loop's. It skips the intersector's ring of recent tests too, which
// never finds a repeat here. Without SIMD lanes (the Cortex-M4F) every lane is intersect().
#pragma once
#include <cstddef>
#include <span>
#include <type_traits>

#include "kdtrav/detail/leaf_block_test.hpp"
#include "kdtrav/detail/query_context.hpp"

namespace kdtrav {

struct BruteForce {
    static constexpr const char* name = "brute-force";

    struct Data {
        std::uint32_t primitive_count = 0;
    };

    static std::size_t aux_bytes(const TreeView&) { return 0; }
    static Status prepare(const TreeView& tree, std::span<std::byte>, Data& out) {
        out.primitive_count = tree.primitive_count;
        return Status::ok;
    }
    // Step bound: one primitive test per primitive.
    static std::uint64_t max_steps(const Data& d) { return d.primitive_count; }
    static std::uint64_t max_tests(const Data& d) { return d.primitive_count; }

    template <Query Q, class Intersector, class Observer>
    static Hit trace(const Data& d, const Ray& ray, const Intersector& intersector, Observer& observer) {
        const TreeView no_tree;
        auto q = detail::make_query<Q>(no_tree, ray, intersector, observer);
        if (!is_well_formed(ray)) return q.best;
        if constexpr (detail::kTriangleIntersector<Intersector> && !detail::is_budget_meter<Observer>) {
            using Lanes = detail::BaselineLanes;
            using Source = detail::GatheredBlocks<std::remove_cvref_t<decltype(q.test.mesh())>, Lanes>;
            detail::BlockQuery<Q, decltype(q.test), Observer, Source, Lanes> blocks(q, Source{q.test.mesh()});
            blocks.test_references(0, d.primitive_count, detail::EveryPrimitive{});
            return blocks.best;
        } else {
            for (std::uint32_t prim = 0; prim < d.primitive_count; ++prim)
                if (!q.test_primitive(prim, ray.tmin) || q.done()) break;
            return q.best;
        }
    }
};

}  // namespace kdtrav
