// SPDX-License-Identifier: Apache-2.0
// What every tree-walking variant shares: the state of one query (QueryContext: the tree,
// the ray, the intersector's test for this ray, the best hit so far, the observer), the
// leaf loop, and the start of a query (run_query), so that no traversal loop repeats them.
#pragma once
#include <cstdint>

#include "kdtrav/budget.hpp"
#include "kdtrav/detail/inline.hpp"
#include "kdtrav/detail/split_crossing.hpp"
#include "kdtrav/hit.hpp"
#include "kdtrav/observer.hpp"
#include "kdtrav/query.hpp"
#include "kdtrav/tree.hpp"

namespace kdtrav::detail {

// The answer to give before anything is found: a miss at tmax.
constexpr Hit initial_hit(const Ray& ray) {
    Hit h;
    h.t = ray.tmax;
    return h;
}

// The ray's parameter interval inside the scene box. Malformed rays (is_well_formed)
// and empty trees yield an empty interval, so every variant answers them with a miss.
constexpr TInterval root_interval(const TreeView& tree, const RayPrecomputed& pre, const Ray& ray) {
    if (tree.empty() || !is_well_formed(ray)) return {1.0f, 0.0f};
    return clip_to_box(pre, tree.bounds, ray.tmin, ray.tmax);
}

// One query in flight. The intersector's per-ray test is made here, from the query's own
// ray, so a traversal and its intersector can never see two different rays.
template <Query Q, class Test, class Observer>
struct QueryContext {
    using ObserverType = Observer;

    const TreeView& tree;
    const Ray& ray;
    Test test;
    Observer& observer;
    Hit best;

    // A bounded query's observer is its BudgetMeter (budget.hpp); every other query
    // compiles the budget checks below away.
    static constexpr bool kBounded = is_budget_meter<Observer>;

    // Hands every primitive of leaf `index` to the intersector; [t0, t1] is the leaf's
    // interval, for the observer. An any-hit query stops at the first hit, a bounded one
    // when the budget does not cover the leaf or the next test.
    KDTRAV_INLINE void visit_leaf(std::uint32_t index, const Node& leaf, float t0, float t1) {
        observer.leaf(index, leaf, t0, t1);
        if constexpr (kBounded)
            if (!observer.leaf_allowed()) return;
        const std::uint32_t* refs = tree.references.data() + leaf.first_reference();
        const std::uint32_t count = leaf.reference_count();
        // Read once: the test writes `best`, and through the reference the compiler could
        // not assume that leaves ray.tmin unchanged, so it would reload it per primitive.
        const float tmin = ray.tmin;
        for (std::uint32_t i = 0; i < count; ++i) {
            if (!test_primitive(refs[i], tmin)) return;
            if constexpr (Q == Query::any_hit)
                if (best.found()) return;
        }
    }

    // Hands one primitive to the intersector on [tmin, best.t]; false when a bounded
    // query's budget has no test left (the primitive is then not tested).
    KDTRAV_INLINE bool test_primitive(std::uint32_t prim, float tmin) {
        if constexpr (kBounded)
            if (!observer.take_test()) return false;
        observer.primitive_test(prim);
        test(prim, tmin, best);
        return true;
    }

    // Whether the query is finished after a leaf: an any-hit query as soon as it has a
    // hit, a bounded one when its budget ran out.
    constexpr bool done() const {
        if constexpr (kBounded)
            if (observer.exhausted()) return true;
        return Q == Query::any_hit && best.found();
    }
};

template <Query Q, class Intersector, class Observer>
constexpr auto make_query(const TreeView& tree, const Ray& ray, const Intersector& intersector, Observer& observer) {
    using Test = decltype(intersector.for_ray(ray));
    return QueryContext<Q, Test, Observer>{tree, ray, intersector.for_ray(ray), observer, initial_hit(ray)};
}

// The start every descending variant shares: the ray's precomputation and its interval
// in the scene box. Walk::walk(query, pre, interval) runs only when that interval is not
// empty; it improves query.best and returns when the query is complete.
template <Query Q, class Walk, class Intersector, class Observer>
KDTRAV_INLINE Hit run_query(const TreeView& tree, const Ray& ray, const Intersector& intersector, Observer& observer) {
    auto query = make_query<Q>(tree, ray, intersector, observer);
    const RayPrecomputed pre(ray);
    const TInterval interval = root_interval(tree, pre, ray);
    if (interval.lo <= interval.hi) Walk::walk(query, pre, interval);
    return query.best;
}

}  // namespace kdtrav::detail
