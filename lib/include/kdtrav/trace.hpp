// SPDX-License-Identifier: Apache-2.0
// Tracing a ray: the calls a user writes. No heap, no exceptions, nothing global.
//
//   kdtrav::trace(tree, mesh, ray)           closest hit, with DefaultVariant
//   kdtrav::occluded(tree, mesh, ray)        whether anything lies on the segment
//
// `mesh` is the triangle soup or indexed mesh the tree was built over (mesh.hpp), or any
// leaf intersector (contracts.hpp) for user primitives. The advanced spellings take a
// variant, a query kind and an observer as well:
//
//   kdtrav::trace<kdtrav::Ropes>(prepared.data, mesh, ray, stats)
//   kdtrav::trace<kdtrav::Query::any_hit>(tree, mesh, ray)
//
// A variant with auxiliary data is prepared first, into caller memory of
// aux_bytes<V>(tree) bytes: auto prepared = kdtrav::prepare<V>(tree, memory).
//
// Every form also takes a Budget (budget.hpp, docs/bounded_queries.md) after the ray and
// then answers a BoundedHit, whose status says whether the hit is final:
//
//   kdtrav::trace(tree, mesh, ray, kdtrav::Budget{.steps = 200, .tests = 64})
#pragma once
#include <cstddef>
#include <span>
#include <type_traits>

#include "kdtrav/budget.hpp"
#include "kdtrav/contracts.hpp"
#include "kdtrav/detail/query_context.hpp"
#include "kdtrav/variants/recursive_direction.hpp"

namespace kdtrav {

// The variant of the one-call forms: the reference stack traversal, fast on every ray
// set measured (docs/results.md) and with no auxiliary data.
using DefaultVariant = RecursiveDirection;

// Anything trace() accepts as the scene: a mesh, or a leaf intersector.
template <class S>
concept Scene =
    LeafIntersector<S> || std::convertible_to<const S&, std::span<const Triangle>> || std::same_as<S, IndexedMesh>;

// A variant's prepared data, or why it could not be prepared.
template <Variant V>
struct Prepared {
    Status status = Status::ok;
    typename V::Data data{};

    constexpr bool ok() const { return status == Status::ok; }
};

// Bytes of caller memory prepare<V>() needs for the tree (0 for most variants).
template <Variant V>
std::size_t aux_bytes(const TreeView& tree) {
    return V::aux_bytes(tree);
}

// Prepares variant V over a valid tree, its auxiliary data into `aux` (at least
// aux_bytes<V>(tree) bytes, 8-byte aligned; none needed for variants without it).
// Status::arena_too_small when `aux` is short, stack_too_small when the tree is deeper
// than the variant's fixed stack.
template <Variant V>
Prepared<V> prepare(const TreeView& tree, std::span<std::byte> aux = {}) {
    Prepared<V> p;
    p.status = V::prepare(tree, aux, p.data);
    return p;
}

// The closest hit (or, with Query::any_hit, some hit) of a ray with variant V prepared.
// A miss has prim == kNoHit and t == ray.tmax; malformed rays (is_well_formed) miss.
template <Variant V, Query Q = Query::closest_hit, Scene S, TraversalObserver O = NullObserver>
Hit trace(const typename V::Data& data, const S& scene, const Ray& ray, O&& observer = {}) {
    if constexpr (LeafIntersector<S>)
        return V::template trace<Q>(data, ray, scene, observer);
    else
        return V::template trace<Q>(data, ray, TriangleIntersector(scene), observer);
}

// The one-call form over a tree built by build() (or accepted by validate_tree), with
// DefaultVariant, which needs no preparation. A tree deeper than kMaxTreeDepth, which
// neither makes, is answered with a miss.
template <Query Q = Query::closest_hit, Scene S, TraversalObserver O = NullObserver>
Hit trace(const TreeView& tree, const S& scene, const Ray& ray, O&& observer = {}) {
    const Prepared<DefaultVariant> p = prepare<DefaultVariant>(tree);
    if (!p.ok()) return detail::initial_hit(ray);
    return trace<DefaultVariant, Q>(p.data, scene, ray, observer);
}

// A query of at most budget.tests primitive tests and about budget.steps steps
// (budget.hpp): status ok and the unbounded answer, bit for bit, or budget_exhausted and
// the best hit found so far. Any observer sees the events of the work done.
template <Variant V, Query Q = Query::closest_hit, Scene S, TraversalObserver O = NullObserver>
BoundedHit trace(const typename V::Data& data, const S& scene, const Ray& ray, Budget budget, O&& observer = {}) {
    detail::BudgetMeter<std::remove_reference_t<O>> meter(observer, budget);
    const Hit hit = trace<V, Q>(data, scene, ray, meter);
    return {meter.exhausted() ? Status::budget_exhausted : Status::ok, hit};
}

template <Query Q = Query::closest_hit, Scene S, TraversalObserver O = NullObserver>
BoundedHit trace(const TreeView& tree, const S& scene, const Ray& ray, Budget budget, O&& observer = {}) {
    const Prepared<DefaultVariant> p = prepare<DefaultVariant>(tree);
    if (!p.ok()) return {Status::ok, detail::initial_hit(ray)};
    return trace<DefaultVariant, Q>(p.data, scene, ray, budget, observer);
}

// Whether anything lies on the segment [tmin, tmax] of the ray (an any-hit query).
template <Variant V, Scene S, TraversalObserver O = NullObserver>
bool occluded(const typename V::Data& data, const S& scene, const Ray& ray, O&& observer = {}) {
    return trace<V, Query::any_hit>(data, scene, ray, observer).found();
}

template <Scene S, TraversalObserver O = NullObserver>
bool occluded(const TreeView& tree, const S& scene, const Ray& ray, O&& observer = {}) {
    return trace<Query::any_hit>(tree, scene, ray, observer).found();
}

// A bounded any-hit query: a found hit is final (status ok); budget_exhausted means
// nothing was found within the budget, which does not mean nothing is there.
template <Variant V, Scene S, TraversalObserver O = NullObserver>
BoundedHit occluded(const typename V::Data& data, const S& scene, const Ray& ray, Budget budget, O&& observer = {}) {
    return trace<V, Query::any_hit>(data, scene, ray, budget, observer);
}

template <Scene S, TraversalObserver O = NullObserver>
BoundedHit occluded(const TreeView& tree, const S& scene, const Ray& ray, Budget budget, O&& observer = {}) {
    return trace<Query::any_hit>(tree, scene, ray, budget, observer);
}

}  // namespace kdtrav
