// SPDX-License-Identifier: Apache-2.0
// brute-force: every primitive, no tree. The reference every variant is compared with:
// it uses the same leaf intersector and tie-break, so on the same primitives the closest
// hit is the same bits.
#pragma once
#include <cstddef>
#include <span>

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
        for (std::uint32_t prim = 0; prim < d.primitive_count; ++prim)
            if (!q.test_primitive(prim, ray.tmin) || q.done()) break;
        return q.best;
    }
};

}  // namespace kdtrav
