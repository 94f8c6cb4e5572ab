// SPDX-License-Identifier: Apache-2.0
// What a traversal did, for tests that compare two traversals node by node (same visits,
// same leaf intervals, one a subsequence of the other) or check a leaf-coverage property:
// an observer recording every node entered and every leaf's interval, on top of the
// library's own counters. And an intersector that never hits, so that a traversal visits
// everything its segment touches, unpruned by hits.
#pragma once
#include <bit>
#include <cstdint>
#include <vector>

#include "kdtrav/hit.hpp"
#include "kdtrav/observer.hpp"
#include "kdtrav/ray.hpp"

namespace kdtrav::testkit {

// A visited leaf with its ray interval [t0, t1]; equal means the same bits.
struct LeafVisit {
    std::uint32_t index = 0;
    float t0 = 0.0f, t1 = 0.0f;

    friend bool operator==(const LeafVisit& a, const LeafVisit& b) {
        return a.index == b.index && std::bit_cast<std::uint32_t>(a.t0) == std::bit_cast<std::uint32_t>(b.t0) &&
               std::bit_cast<std::uint32_t>(a.t1) == std::bit_cast<std::uint32_t>(b.t1);
    }
};

struct VisitLog : TraversalStats {
    std::vector<std::uint32_t> entered;  // every node entered, inner and leaf, in order
    std::vector<LeafVisit> visited;      // the leaves, in order (TraversalStats::leaves counts them)

    void inner_node(std::uint32_t index) {
        TraversalStats::inner_node(index);
        entered.push_back(index);
    }
    void leaf(std::uint32_t index, const Node& node, float t0, float t1) {
        TraversalStats::leaf(index, node, t0, t1);
        entered.push_back(index);
        visited.push_back({index, t0, t1});
    }
    std::vector<std::uint32_t> leaf_indices() const {
        std::vector<std::uint32_t> out;
        for (const LeafVisit& v : visited) out.push_back(v.index);
        return out;
    }
};

struct NeverHit {
    auto for_ray(const Ray&) const {
        return [](std::uint32_t, float, Hit&) { return false; };
    }
};

}  // namespace kdtrav::testkit
