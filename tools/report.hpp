// SPDX-License-Identifier: Apache-2.0
// The numbers that describe a built tree, printed by `kdtrav`, `build`, `info` and `bench`.
#pragma once
#include <cstdint>
#include <iosfwd>
#include <string>

#include "json.hpp"
#include "kdtrav/kdtrav.hpp"
#include "scene.hpp"

namespace kdtrav::tool {

struct TreeSummary {
    std::string method;  // "sweep" or "binned"
    std::uint64_t triangles = 0;
    std::uint64_t nodes = 0, inner_nodes = 0, leaves = 0, empty_leaves = 0;
    std::uint32_t depth = 0, max_depth = 0, max_leaf_size = 0;
    std::uint64_t references = 0;
    double references_per_triangle = 0.0;
    double sah_cost = 0.0;
    std::uint64_t bytes = 0;  // nodes (8 bytes each) + references (4 bytes each)
    double bytes_per_triangle = 0.0;
    double build_seconds = 0.0;  // wall clock, of the build that made this tree
    bool budget_exhausted = false;
};

TreeSummary summarize(const support::BuiltScene& scene, const BuildConfig& config);

void print_tree_summary(std::ostream& out, const TreeSummary& s, bool with_build_time);
// The same figures as a "tree" object, for the JSON documents (docs/format.md).
void write_tree_summary(JsonWriter& j, const TreeSummary& s);

// V::aux_bytes(tree) of every registered variant, in total and per node.
void print_variant_memory(std::ostream& out, const support::BuiltScene& scene);
// The same as a "variants" array of {name, aux_bytes, aux_bytes_per_node, aux_bytes_per_triangle}.
void write_variant_memory(JsonWriter& j, const support::BuiltScene& scene);

}  // namespace kdtrav::tool
