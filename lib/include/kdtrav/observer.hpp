// SPDX-License-Identifier: Apache-2.0
// Observers see what a traversal does: the nodes it steps through, the leaves it visits
// with their ray intervals, the primitives it hands to the leaf intersector, and the
// events specific to some variants. Statistics and the verifier are observers; the
// NullObserver compiles to nothing, so a traversal without one pays nothing.
#pragma once
#include <cstdint>

#include "kdtrav/node.hpp"

namespace kdtrav {

struct NullObserver {
    constexpr void inner_node(std::uint32_t) {}
    constexpr void leaf(std::uint32_t /*index*/, const Node&, float /*t0*/, float /*t1*/) {}
    constexpr void primitive_test(std::uint32_t) {}
    constexpr void stack_depth(std::uint32_t) {}
    constexpr void restart() {}
    constexpr void backtrack() {}
    constexpr void rope_follow() {}
    constexpr void spill() {}
};

// Per-ray (or accumulated) counters. "steps" counts every node a traversal enters,
// inner or leaf, and is what each variant's documented step bound limits.
struct TraversalStats {
    std::uint64_t inner_nodes = 0;
    std::uint64_t leaves = 0;
    std::uint64_t empty_leaves = 0;
    std::uint64_t primitive_tests = 0;
    std::uint64_t restarts = 0;
    std::uint64_t backtracks = 0;
    std::uint64_t rope_follows = 0;
    std::uint64_t spills = 0;
    std::uint32_t stack_high_water = 0;

    constexpr void inner_node(std::uint32_t) { ++inner_nodes; }
    constexpr void leaf(std::uint32_t, const Node& node, float, float) {
        ++leaves;
        if (node.reference_count() == 0) ++empty_leaves;
    }
    constexpr void primitive_test(std::uint32_t) { ++primitive_tests; }
    constexpr void stack_depth(std::uint32_t depth) {
        stack_high_water = depth > stack_high_water ? depth : stack_high_water;
    }
    constexpr void restart() { ++restarts; }
    constexpr void backtrack() { ++backtracks; }
    constexpr void rope_follow() { ++rope_follows; }
    constexpr void spill() { ++spills; }

    constexpr std::uint64_t steps() const { return inner_nodes + leaves; }
    constexpr void add(const TraversalStats& o) {
        inner_nodes += o.inner_nodes;
        leaves += o.leaves;
        empty_leaves += o.empty_leaves;
        primitive_tests += o.primitive_tests;
        restarts += o.restarts;
        backtracks += o.backtracks;
        rope_follows += o.rope_follows;
        spills += o.spills;
        stack_high_water = o.stack_high_water > stack_high_water ? o.stack_high_water : stack_high_water;
    }
};

}  // namespace kdtrav
