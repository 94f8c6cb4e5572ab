// SPDX-License-Identifier: Apache-2.0
// The variant registry: the one list of traversal variants. Tests, the verifier, the
// fuzzers, the benchmark and the `kdtrav` tool all enumerate it, so a variant added here
// gets the whole battery of checks without further code.
//
// Every variant satisfies the Variant concept (contracts.hpp); the static_assert below
// checks them all at once.
#pragma once
#include <string_view>

#include "kdtrav/contracts.hpp"

#include "kdtrav/variants/backtrack.hpp"
#include "kdtrav/variants/branchless.hpp"
#include "kdtrav/variants/brute_force.hpp"
#include "kdtrav/variants/leafblock_direction.hpp"
#include "kdtrav/variants/packet.hpp"
#include "kdtrav/variants/pushdown.hpp"
#include "kdtrav/variants/recursive_direction.hpp"
#include "kdtrav/variants/recursive_direction_2v.hpp"
#include "kdtrav/variants/recursive_havran.hpp"
#include "kdtrav/variants/recursive_origin.hpp"
#include "kdtrav/variants/rope_trees.hpp"
#include "kdtrav/variants/ropes.hpp"
#include "kdtrav/variants/sequential.hpp"
#include "kdtrav/variants/short_stack.hpp"
#include "kdtrav/variants/sparse_boxes.hpp"
#include "kdtrav/variants/stack_spilling.hpp"
#include "kdtrav/variants/stream.hpp"
#include "kdtrav/variants/treelet_direction.hpp"

namespace kdtrav {

template <class... Vs>
struct VariantList {
    static constexpr std::size_t size = sizeof...(Vs);
};

using Variants =
    VariantList<RecursiveDirection, BruteForce, Sequential, Pushdown, ShortStackRestart, ShortStackPushdown,
                StackSpilling, RecursiveOrigin, RecursiveHavran, Branchless, Branchless2v, RecursiveDirection2v, Ropes,
                RopeTrees, Backtrack, SparseBoxes, TreeletDirection, LeafblockDirection, Packet4, Packet8, Packet16,
                EntryPacket4, EntryPacket8, EntryPacket16, ShaftPacket4, ShaftPacket8, ShaftPacket16, OmniPacket4,
                OmniPacket8, OmniPacket16, Stream4, Stream8>;

static_assert(
    []<Variant... Vs>(VariantList<Vs...>) { return (Variant<Vs> && ...); }(Variants{}),
    "every registered variant satisfies the Variant contract");

// Calls f.template operator()<V>() for every registered variant, in registry order.
template <class F>
constexpr void for_each_variant(F&& f) {
    [&]<class... Vs>(VariantList<Vs...>) { (f.template operator()<Vs>(), ...); }(Variants{});
}

// Calls f.template operator()<V>() for the variant named `name`; false if there is none.
template <class F>
constexpr bool with_variant(std::string_view name, F&& f) {
    bool found = false;
    for_each_variant([&]<class V>() {
        if (!found && name == V::name) {
            found = true;
            f.template operator()<V>();
        }
    });
    return found;
}

}  // namespace kdtrav
