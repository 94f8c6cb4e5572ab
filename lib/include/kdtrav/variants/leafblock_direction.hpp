// SPDX-License-Identifier: Apache-2.0
// leafblock-direction: recursive-direction (variants/recursive_direction.hpp) with its
// leaves tested over leaf blocks (detail/leaf_blocks.hpp, detail/leaf_block_test.hpp):
// the triangles in reference order in SoA blocks of four, an SSE2 early reject of the
// lanes the scalar test would reject by its miss rule, the scalar test for the others.
// LeafblockDirectionOn<Lanes> is the same variant with the leaf test on other lanes
// (detail::avx2::Lanes, detail::avx512::Lanes: 8 and 16 at once, over the same Data), for
// translation units compiled for those instruction sets; the tool compiles its leaf loop
// once per instruction set and chooses at run time (tools/isa.hpp). It is its own type, so
// the wider code never shares a symbol with LeafblockDirection's.
// The walk is recursive-direction's, so the leaves, their intervals and the hits are
// bit-identical to its (same primitive id, closest and any hit).
//
// Two preparations. prepare(tree, mesh, aux) lays the blocks out into caller memory of
// block_bytes(tree) bytes (36 per reference): the fast configuration. prepare(tree, aux)
// (the Variant contract, which every generic check uses) has no mesh to copy: the test
// then gathers each block of four from the triangle intersector's mesh as the walk
// reaches it, with the same reject and the same answers. With blocks laid out, the
// triangles come from them (they are copies of the mesh the tree was built over, which
// trace() requires anyway). Any other leaf intersector (user primitives), and every
// bounded query (a budget counts single tests), gets the per-primitive leaf loop.
//
// Memory per ray: tree.depth stack entries of 12 bytes, and with gathering the blocks of
// one group (144 bytes per four lanes). Step bound: nodes.size(); tests: references.size(), as recursive-direction's.
#pragma once
#include <cstddef>
#include <cstdint>
#include <span>

#include "kdtrav/detail/leaf_block_test.hpp"
#include "kdtrav/variants/recursive_direction.hpp"

namespace kdtrav {

namespace detail {
struct LeafblockData {
    TreeView tree;
    LeafBlocks blocks;  // empty: gathered from the intersector's mesh
};
}  // namespace detail

template <class Lanes>
struct LeafblockDirectionOn;

using LeafblockDirection = LeafblockDirectionOn<detail::BaselineLanes>;

template <class Lanes>
struct LeafblockDirectionOn {
    static constexpr const char* name = "leafblock-direction";
    using LeafLanes = Lanes;

    // The same for every Lanes: prepared once, traced on any instruction set.
    using Data = detail::LeafblockData;

    static std::size_t aux_bytes(const TreeView&) { return 0; }
    static Status prepare(const TreeView& tree, std::span<std::byte>, Data& out) {
        out = {};
        if (tree.depth > kMaxTreeDepth) return Status::stack_too_small;
        out.tree = tree;
        return Status::ok;
    }

    // The fast configuration: the blocks of `mesh`, the mesh the tree was built over.
    static std::size_t block_bytes(const TreeView& tree) { return detail::leaf_block_bytes(tree); }
    template <TriangleMesh Mesh>
    static Status prepare(const TreeView& tree, const Mesh& mesh, std::span<std::byte> aux, Data& out) {
        Status s = prepare(tree, aux, out);
        if (s == Status::ok) s = detail::build_leaf_blocks(tree, mesh, aux, out.blocks);
        if (s != Status::ok) out = {};
        return s;
    }

    static std::uint64_t max_steps(const Data& d) { return d.tree.nodes.size(); }
    static std::uint64_t max_tests(const Data& d) { return d.tree.references.size(); }

    template <Query Q, class Intersector, class Observer>
    static Hit trace(const Data& d, const Ray& ray, const Intersector& intersector, Observer& observer) {
        if constexpr (detail::kTriangleIntersector<Intersector> && !detail::is_budget_meter<Observer>) {
            const auto base = detail::make_query<Q>(d.tree, ray, intersector, observer);
            if (!d.blocks.empty()) return walk(base, detail::LaidOutBlocks{d.blocks.blocks.data()});
            using Mesh = std::remove_cvref_t<decltype(base.test.mesh())>;
            return walk(base, detail::GatheredBlocks<Mesh, Lanes>{base.test.mesh()});
        } else {
            return detail::run_query<Q, RecursiveDirection>(d.tree, ray, intersector, observer);
        }
    }

private:
    // detail::run_query's start, with the block query in the walk.
    template <Query Q, class Test, class Observer, class Source>
    static Hit walk(const detail::QueryContext<Q, Test, Observer>& base, const Source& source) {
        detail::BlockQuery<Q, Test, Observer, Source, Lanes> q(base, source);
        const RayPrecomputed pre(q.ray);
        const detail::TInterval interval = detail::root_interval(q.tree, pre, q.ray);
        if (interval.lo <= interval.hi) RecursiveDirection::walk(q, pre, interval);
        return q.best;
    }
};

}  // namespace kdtrav
