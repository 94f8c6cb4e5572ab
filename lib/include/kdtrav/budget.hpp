// SPDX-License-Identifier: Apache-2.0
// Bounded queries: a cap on the work of one query (docs/bounded_queries.md).
//
// A Budget caps the steps (nodes entered, inner or leaf: TraversalStats::steps) and the
// primitive tests of one query. trace(..., Budget) answers a BoundedHit: with Status::ok
// the hit is the final answer, exactly the unbudgeted one; with Status::budget_exhausted
// the query stopped early and the hit is only the best found so far (a miss there means
// "nothing found yet", never "nothing there").
//
// The budget is counted once, in the shared engine: BudgetMeter is the observer the
// bounded trace() hands the variant, so every event a variant reports is counted the
// same way, and detail/query_context.hpp's leaf loop refuses a test or a leaf that the
// budget no longer covers. An unbounded trace() never sees a meter: the checks are
// `if constexpr` on the observer type, so it compiles to exactly what it was.
//
// Guarantees of a query that reports budget_exhausted: at most budget.tests primitive
// tests, exactly; at most budget.steps + budget_step_slack(tree) steps, because a variant
// looks at the budget when it reaches a leaf, not at every inner node of a descent.
#pragma once
#include <cstdint>

#include "kdtrav/hit.hpp"
#include "kdtrav/node.hpp"
#include "kdtrav/status.hpp"
#include "kdtrav/tree.hpp"

namespace kdtrav {

struct Budget {
    std::uint32_t steps = UINT32_MAX;  // nodes entered, inner or leaf
    std::uint32_t tests = UINT32_MAX;  // primitives handed to the leaf intersector
};

struct BoundedHit {
    Status status = Status::ok;  // ok: `hit` is final; budget_exhausted: only the best found so far
    Hit hit;
};

// How far past budget.steps a query that stops for its budget may have gone: the nodes
// entered between two leaves. A descent enters at most tree.depth inner nodes, and before
// it come at most a restart walk (restart family) or a climb over parent links and a
// descent that ended undecided (the leaf-walk variants' hand-over, detail/leaf_walk.hpp), each
// at most tree.depth more; the leaf itself is the one more.
constexpr std::uint64_t budget_step_slack(const TreeView& tree) { return 3 * std::uint64_t{tree.depth} + 1; }

namespace detail {

// The observer of a bounded query: counts steps and tests against the budget and forwards
// every event to the caller's observer.
template <class Observer>
class BudgetMeter {
public:
    constexpr BudgetMeter(Observer& inner, Budget budget) : inner_(inner), budget_(budget) {}

    constexpr void inner_node(std::uint32_t i) {
        ++steps_;
        inner_.inner_node(i);
    }
    constexpr void leaf(std::uint32_t i, const Node& node, float t0, float t1) {
        ++steps_;
        inner_.leaf(i, node, t0, t1);
    }
    constexpr void primitive_test(std::uint32_t i) { inner_.primitive_test(i); }
    constexpr void stack_depth(std::uint32_t d) { inner_.stack_depth(d); }
    constexpr void restart() { inner_.restart(); }
    constexpr void backtrack() { inner_.backtrack(); }
    constexpr void rope_follow() { inner_.rope_follow(); }
    constexpr void spill() { inner_.spill(); }

    // Called by the leaf loop as a leaf is entered: false (and exhausted from now on) when
    // the steps so far, this leaf included, exceed the budget.
    constexpr bool leaf_allowed() {
        if (steps_ > budget_.steps) exhausted_ = true;
        return !exhausted_;
    }
    // Called before each primitive test: false (and exhausted) when none is left.
    constexpr bool take_test() {
        if (exhausted_ || tests_ >= budget_.tests) return !(exhausted_ = true);
        ++tests_;
        return true;
    }
    constexpr bool exhausted() const { return exhausted_; }
    constexpr std::uint64_t steps() const { return steps_; }
    constexpr std::uint32_t tests() const { return tests_; }

private:
    Observer& inner_;
    Budget budget_;
    std::uint64_t steps_ = 0;
    std::uint32_t tests_ = 0;
    bool exhausted_ = false;
};

template <class O>
inline constexpr bool is_budget_meter = false;
template <class O>
inline constexpr bool is_budget_meter<BudgetMeter<O>> = true;

}  // namespace detail
}  // namespace kdtrav
