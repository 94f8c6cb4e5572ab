// SPDX-License-Identifier: Apache-2.0
// The contracts between the library and the code around it, as concepts the compiler
// checks: what a traversal variant offers (registry.hpp checks every registered variant
// against Variant once), what a leaf intersector and an observer must provide. The
// engine's own contracts (stack entries, pending stacks, leaf-walk policies) are in
// detail/engine_contracts.hpp. docs/contract.md states what the answers must satisfy.
#pragma once
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <span>

#include "kdtrav/hit.hpp"
#include "kdtrav/leaf_intersector.hpp"
#include "kdtrav/node.hpp"
#include "kdtrav/observer.hpp"
#include "kdtrav/query.hpp"
#include "kdtrav/ray.hpp"
#include "kdtrav/status.hpp"
#include "kdtrav/tree.hpp"

namespace kdtrav {

// The per-ray test a leaf intersector makes for a query (leaf_intersector.hpp).
template <class T>
concept PrimitiveTest = requires(T& test, std::uint32_t prim, float tmin, Hit& best) {
    { test(prim, tmin, best) } -> std::convertible_to<bool>;
};

// A scene-wide intersector: for_ray(ray) is called once per query, with the query's ray.
template <class I>
concept LeafIntersector = requires(const I& intersector, const Ray& ray) {
    { intersector.for_ray(ray) } -> PrimitiveTest;
};

// What a traversal reports while it works (observer.hpp). Every event is a call, so an
// observer that ignores them all (NullObserver) compiles to nothing.
template <class O>
concept TraversalObserver = requires(O& o, std::uint32_t i, const Node& node, float t) {
    o.inner_node(i);        // an inner node is classified
    o.leaf(i, node, t, t);  // a leaf is visited with its ray interval [t0, t1]
    o.primitive_test(i);    // a primitive is handed to the intersector
    o.stack_depth(i);       // the number of pending entries after a push
    o.restart();            // a restart walk begins (restart family, hand-overs)
    o.backtrack();          // a climb over a parent link (backtrack, sparse-boxes)
    o.rope_follow();        // a neighbor link is followed (ropes, rope-trees)
    o.spill();              // an entry moves to the large stack (stack-spilling)
};

// A traversal variant: a named type in the registry (registry.hpp).
//   name          stable, as `kdtrav variants` prints it;
//   Data          what a prepared query needs (a tree view, and auxiliary data);
//   aux_bytes     caller memory prepare() needs for the auxiliary data (0: none);
//   prepare       builds Data into that memory, or says why not (Status);
//   max_steps     the documented bound on nodes entered (or primitives tested) per query;
//   max_tests     the documented bound on primitive tests per query (each reference times
//                 the number of times the variant may visit its leaf);
//   trace<Q>      one query, with any leaf intersector and observer.
template <class V>
concept Variant = requires(const TreeView& tree, std::span<std::byte> aux, typename V::Data& data,
                           const typename V::Data& prepared, const Ray& ray,
                           const TriangleIntersector<std::span<const Triangle>>& intersector, NullObserver& observer) {
    { V::name } -> std::convertible_to<const char*>;
    { V::aux_bytes(tree) } -> std::same_as<std::size_t>;
    { V::prepare(tree, aux, data) } -> std::same_as<Status>;
    { V::max_steps(prepared) } -> std::same_as<std::uint64_t>;
    { V::max_tests(prepared) } -> std::same_as<std::uint64_t>;
    { V::template trace<Query::closest_hit>(prepared, ray, intersector, observer) } -> std::same_as<Hit>;
    { V::template trace<Query::any_hit>(prepared, ray, intersector, observer) } -> std::same_as<Hit>;
};

static_assert(TraversalObserver<NullObserver> && TraversalObserver<TraversalStats>);
static_assert(LeafIntersector<TriangleIntersector<std::span<const Triangle>>>);
static_assert(LeafIntersector<TriangleIntersector<IndexedMesh>>);

}  // namespace kdtrav
