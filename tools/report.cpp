// SPDX-License-Identifier: Apache-2.0
#include "report.hpp"

#include <ostream>
#include <vector>

#include "table.hpp"

namespace kdtrav::tool {

TreeSummary summarize(const support::BuiltScene& scene, const BuildConfig& config) {
    const TreeView& tree = scene.tree();
    const TreeStatistics st = tree_statistics(tree, config.traversal_cost, config.intersection_cost);
    TreeSummary s;
    s.method = config.method == SplitMethod::binned ? "binned" : "sweep";
    s.triangles = scene.triangles.size();
    s.nodes = tree.nodes.size();
    s.inner_nodes = st.inner_nodes;
    s.leaves = st.leaves;
    s.empty_leaves = st.empty_leaves;
    s.depth = tree.depth;
    s.max_depth = resolved_max_depth(scene.triangles.size(), config);
    s.max_leaf_size = st.max_leaf_size;
    s.references = tree.references.size();
    s.references_per_triangle = s.triangles ? static_cast<double>(s.references) / s.triangles : 0.0;
    s.sah_cost = st.sah_cost;
    s.bytes = tree.nodes.size_bytes() + tree.references.size_bytes();
    s.bytes_per_triangle = s.triangles ? static_cast<double>(s.bytes) / s.triangles : 0.0;
    s.build_seconds = scene.build_seconds;
    s.budget_exhausted = scene.result.budget_exhausted;
    return s;
}

void print_tree_summary(std::ostream& out, const TreeSummary& s, bool with_build_time) {
    Table t;
    t.add_row({"triangles", count(s.triangles)});
    if (with_build_time) t.add_row({"build time", fixed(s.build_seconds, 3) + " s wall (" + s.method + ")"});
    t.add_row({"nodes", count(s.nodes)});
    t.add_row({"inner nodes", count(s.inner_nodes)});
    t.add_row({"leaves", count(s.leaves)});
    t.add_row({"empty leaves",
               count(s.empty_leaves) + " (" + fixed(s.leaves ? 100.0 * s.empty_leaves / s.leaves : 0.0, 1) + "%)"});
    t.add_row({"depth", std::to_string(s.depth) + " (limit " + std::to_string(s.max_depth) + ")"});
    t.add_row({"largest leaf", count(s.max_leaf_size)});
    t.add_row({"references", count(s.references)});
    t.add_row({"references per triangle", fixed(s.references_per_triangle, 3)});
    t.add_row({"SAH cost", fixed(s.sah_cost, 2)});
    t.add_row({"bytes (nodes + references)", count(s.bytes) + " (" + byte_size(static_cast<double>(s.bytes)) + ")"});
    t.add_row({"bytes per triangle", fixed(s.bytes_per_triangle, 2)});
    if (s.budget_exhausted) t.add_row({"note", "the reference budget stopped some splits"});
    t.print(out, 2);
}

void write_tree_summary(JsonWriter& j, const TreeSummary& s) {
    j.key("tree").begin_object();
    j.field("method", s.method).field("triangles", s.triangles).field("nodes", s.nodes);
    j.field("inner_nodes", s.inner_nodes).field("leaves", s.leaves).field("empty_leaves", s.empty_leaves);
    j.field("depth", s.depth).field("max_depth", s.max_depth).field("max_leaf_size", s.max_leaf_size);
    j.field("references", s.references).field("references_per_triangle", s.references_per_triangle);
    j.field("sah_cost", s.sah_cost).field("bytes", s.bytes).field("bytes_per_triangle", s.bytes_per_triangle);
    j.field("build_wall_seconds", s.build_seconds).field("budget_exhausted", s.budget_exhausted);
    j.end_object();
}

namespace {

struct AuxMemory {
    const char* variant;
    std::size_t bytes;
    double per_node, per_triangle;
};

// V::aux_bytes(tree) of every registered variant, in registry order: what the text
// table and the JSON array both show.
std::vector<AuxMemory> variant_memory(const support::BuiltScene& scene) {
    const TreeView& tree = scene.tree();
    const double nodes = static_cast<double>(tree.nodes.size());
    const double tris = static_cast<double>(scene.triangles.size());
    std::vector<AuxMemory> rows;
    for_each_variant([&]<class V>() {
        const std::size_t bytes = V::aux_bytes(tree);
        rows.push_back({V::name, bytes, nodes > 0 ? bytes / nodes : 0.0, tris > 0 ? bytes / tris : 0.0});
    });
    return rows;
}

}  // namespace

void print_variant_memory(std::ostream& out, const support::BuiltScene& scene) {
    Table t({"variant", "aux bytes", "per node", "per triangle"});
    for (const AuxMemory& m : variant_memory(scene))
        t.add_row({m.variant, count(m.bytes), fixed(m.per_node, 2), fixed(m.per_triangle, 2)});
    t.print(out, 2);
}

void write_variant_memory(JsonWriter& j, const support::BuiltScene& scene) {
    j.key("variants").begin_array();
    for (const AuxMemory& m : variant_memory(scene)) {
        j.begin_object().field("name", m.variant).field("aux_bytes", m.bytes);
        j.field("aux_bytes_per_node", m.per_node).field("aux_bytes_per_triangle", m.per_triangle).end_object();
    }
    j.end_array();
}

}  // namespace kdtrav::tool
