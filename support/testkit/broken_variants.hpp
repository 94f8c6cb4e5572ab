// SPDX-License-Identifier: Apache-2.0
// Deliberately broken variants, built only in tests (docs/verification.md, teeth): the
// suites must catch each of them, which proves they have teeth. tests/test_traversal.cpp
// (brute-force agreement on the standard scenes) and verify/teeth/test_teeth.cpp (the
// RapidCheck properties against the exact oracle) both run the whole list.
//
// Each has the registry interface (contracts.hpp, Variant) and breaks exactly one rule
// the real variants follow. A broken policy is plugged into the library's own engine
// (detail/stack_traversal.hpp), so that what is caught is the broken rule and not a
// re-typed loop: a Classifier (the near/far decision at an inner node), a Start (the
// interval the walk begins with, the scene-box clip) or a Stop (when a closest-hit query
// may end after a leaf). The two algorithms of their own are the epsilon-nudged point
// location and the naive rope walk, broken as a whole.
#pragma once
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>

#include "kdtrav/detail/query_context.hpp"
#include "kdtrav/detail/stack_preparation.hpp"
#include "kdtrav/detail/stack_traversal.hpp"
#include "kdtrav/detail/stacks.hpp"
#include "kdtrav/registry.hpp"
#include "kdtrav/variants/ropes.hpp"

namespace kdtrav::testkit::teeth {

using namespace kdtrav::detail;

// ---------------------------------------------------------------------------------
// The harness: StackTraversal's walk with a chosen start and stopping rule.

// The library's start: the scene-box clip with its error bound (query_context.hpp).
struct LibraryClip {
    static TInterval interval(const TreeView& tree, const RayPrecomputed& pre, const Ray& ray) {
        return root_interval(tree, pre, ray);
    }
};

// The library's stopping rule: a closest-hit query ends when the stack is empty.
struct NeverStopEarly {
    static constexpr bool after_leaf(const Hit&, float /*leaf_t1*/) { return false; }
};

// The query context of the library with a stopping rule added: it remembers each
// leaf's exit distance, which the rule may look at when the walk asks done().
template <class Context, class Stop>
struct StoppingContext : Context {
    float leaf_t1 = 0.0f;

    void visit_leaf(std::uint32_t index, const Node& leaf, float t0, float t1) {
        leaf_t1 = t1;
        Context::visit_leaf(index, leaf, t0, t1);
    }
    bool done() const { return Context::done() || Stop::after_leaf(this->best, leaf_t1); }
};

// The start of run_query (query_context.hpp) with the start interval a policy: calls
// walk(query, pre, interval) unless the interval is empty, and returns the answer.
template <class Start, class Context, class Walk>
Hit walk_from(const Ray& ray, Context query, Walk&& walk) {
    const RayPrecomputed pre(ray);
    const TInterval interval = Start::interval(query.tree, pre, ray);
    if (interval.lo <= interval.hi) walk(query, pre, interval);
    return query.best;
}

// recursive-direction's loop (three-value entries, the full stack) with its classifier,
// start and stopping rule given.
template <class Classifier, class Start = LibraryClip, class Stop = NeverStopEarly>
struct BrokenStack : StackTraversal<Classifier, ThreeValueEntries, kMaxTreeDepth> {
    using Walk = StackTraversal<Classifier, ThreeValueEntries, kMaxTreeDepth>;
    using typename Walk::Data;

    template <Query Q, class Intersector, class Observer>
    static Hit trace(const Data& d, const Ray& ray, const Intersector& intersector, Observer& observer) {
        using Context = decltype(make_query<Q>(d.tree, ray, intersector, observer));
        return walk_from<Start>(
            ray, StoppingContext<Context, Stop>{make_query<Q>(d.tree, ray, intersector, observer)},
            [](auto& q, const RayPrecomputed& pre, TInterval interval) { Walk::walk(q, pre, interval); });
    }
};

// A classification function as the Classifier of the library's stack traversal.
template <SplitCrossing (*Cross)(const RayPrecomputed&, const Node&, std::uint32_t, float, float)>
struct ClassifierOf {
    explicit constexpr ClassifierOf(const Ray&) {}
    constexpr SplitCrossing operator()(const RayPrecomputed& pre, const Node& node, std::uint32_t index, float t0,
                                       float t1) const {
        return Cross(pre, node, index, t0, t1);
    }
};

// ---------------------------------------------------------------------------------
// Broken policies.

// cross_split() without the error bound: the computed split distance is used as if it
// were exact.
constexpr SplitCrossing cross_split_unwidened(const RayPrecomputed& ray, const Node& node, std::uint32_t index,
                                              float t0, float t1) {
    const int axis = node.axis();
    const float t = ray.distance_to_plane(axis, node.split());
    const std::uint32_t left = index + 1, right = node.right_child();
    const bool negative = ray.dir_negative[axis];
    SplitCrossing c{negative ? right : left, negative ? left : right, false, false, t1, t0};
    c.visit_near = !(t0 > t);
    c.visit_far = !(t > t1);
    if (t < t1) c.near_t1 = t;
    if (t > t0) c.far_t0 = t;
    return c;
}

// The near/far classification by the origin's side (Jansen, Arvo; survey section 3.2)
// without the embedded-origin case: an origin exactly on the split plane is taken to be
// on the right side whatever the direction, so a ray leaving the plane to the right
// gets the right child with the interval [t0, t0] only. The distance keeps its error
// bound: this breaks only the embedded-origin rule.
constexpr SplitCrossing cross_split_origin_side(const RayPrecomputed& ray, const Node& node, std::uint32_t index,
                                                float t0, float t1) {
    const int axis = node.axis();
    const TInterval t = widen_split_distance(ray.distance_to_plane(axis, node.split()));
    const std::uint32_t left = index + 1, right = node.right_child();
    const bool origin_left = ray.org[axis] < node.split();
    SplitCrossing c{origin_left ? left : right, origin_left ? right : left, true, true, t1, t0};
    if (t.hi < 0.0f || t.lo > t1) {  // the plane is behind the origin or beyond t1
        c.visit_far = false;
    } else if (t.hi < t0) {  // the plane is crossed before the interval starts
        c.visit_near = false;
    } else {
        if (t.hi < t1) c.near_t1 = t.hi;
        if (t.lo > t0) c.far_t0 = t.lo;
    }
    return c;
}

// The textbook cull "plane at or behind the origin: near child only", which loses the
// far child when the origin lies on the plane.
constexpr SplitCrossing cross_split_behind_origin_near_only(const RayPrecomputed& pre, const Node& node,
                                                            std::uint32_t index, float t0, float t1) {
    SplitCrossing c = cross_split(pre, node, index, t0, t1);
    if (pre.distance_to_plane(node.axis(), node.split()) <= 0.0f) {
        c.visit_near = true;
        c.visit_far = false;
        c.near_t1 = t1;
    }
    return c;
}

// A -0 direction component treated like +0 when choosing the near child (as `d < 0`
// would): the ray, which never leaves its side of the plane, is sent to the other side.
// (Sending a ray that lies in the plane, NaN distance, to one child only is NOT a bug:
// under the closed-cell rule both children reference every triangle touching the
// plane, so either child covers the segment.)
constexpr SplitCrossing cross_split_negative_zero_as_positive(const RayPrecomputed& pre, const Node& node,
                                                              std::uint32_t index, float t0, float t1) {
    RayPrecomputed p = pre;
    const int a = node.axis();
    if (p.inv_dir[a] == -std::numeric_limits<float>::infinity()) p.dir_negative[a] = false;
    return cross_split(p, node, index, t0, t1);
}

// The slab test on the scene box with the computed plane distances taken as exact.
struct UnwidenedClip {
    static TInterval interval(const TreeView& tree, const RayPrecomputed& pre, const Ray& ray) {
        if (tree.empty() || !is_well_formed(ray)) return {1.0f, 0.0f};
        TInterval r{ray.tmin, ray.tmax};
        for (int a = 0; a < 3; ++a) {
            const float lo = pre.distance_to_plane(a, tree.bounds.lo[a]);
            const float hi = pre.distance_to_plane(a, tree.bounds.hi[a]);
            const float entry = pre.dir_negative[a] ? hi : lo, exit = pre.dir_negative[a] ? lo : hi;
            if (entry > r.lo) r.lo = entry;
            if (exit < r.hi) r.hi = exit;
        }
        return r;
    }
};

// Closest-hit stopping at the first leaf with a hit, without checking that the hit lies
// in the leaf's interval.
struct StopAtFirstHit {
    static constexpr bool after_leaf(const Hit& best, float) { return best.found(); }
};

// Stopping when the hit lies in the leaf's (widened) interval: wrong when the next cell
// overlaps that interval and holds a closer hit or an equal-t hit of a smaller id.
struct StopAtHitInLeaf {
    static constexpr bool after_leaf(const Hit& best, float leaf_t1) { return best.found() && best.t <= leaf_t1; }
};

// ---------------------------------------------------------------------------------
// The broken variants.

struct UnwidenedSplit : BrokenStack<ClassifierOf<cross_split_unwidened>> {
    static constexpr const char* name = "broken-unwidened-split";
};

// Split distances and the scene-box clip compared without their error bound.
struct UnwidenedDirection : BrokenStack<ClassifierOf<cross_split_unwidened>, UnwidenedClip> {
    static constexpr const char* name = "broken-unwidened-direction";
};

struct OriginNoEmbedded : BrokenStack<ClassifierOf<cross_split_origin_side>> {
    static constexpr const char* name = "broken-origin-no-embedded";
};

struct BehindOriginNearOnly : BrokenStack<ClassifierOf<cross_split_behind_origin_near_only>> {
    static constexpr const char* name = "broken-behind-origin-near-only";
};

struct NegativeZeroAsPositive : BrokenStack<ClassifierOf<cross_split_negative_zero_as_positive>> {
    static constexpr const char* name = "broken-negative-zero-as-positive";
};

struct EarlyExit : BrokenStack<DirectionClassifier, LibraryClip, StopAtFirstHit> {
    static constexpr const char* name = "broken-early-exit";
};

struct EarlyExitInclusive : BrokenStack<DirectionClassifier, LibraryClip, StopAtHitInLeaf> {
    static constexpr const char* name = "broken-early-exit-inclusive";
};

// The control: the harness with every policy correct must agree everywhere, so that a
// tooth caught is caught for its broken rule, not for the harness.
struct CorrectThroughHarness : BrokenStack<ClassifierOf<cross_split>> {
    static constexpr const char* name = "correct-through-teeth-harness";
};

// Sequential point location (Kaplan) with an epsilon nudge: after each leaf, the next
// leaf is located from the root at the point o + (t_exit + eps) d, computed in float,
// instead of by ray parameter. Cells thinner than eps along the ray are skipped, and a
// rounded point may be located in the wrong cell.
struct NudgedSequential {
    static constexpr const char* name = "broken-nudged-sequential";
    static constexpr float kEpsilon = 1e-4f;  // relative to max(1, t): the classic nudge

    struct Data {
        TreeView tree;
    };
    static std::size_t aux_bytes(const TreeView&) { return 0; }
    static Status prepare(const TreeView& tree, std::span<std::byte>, Data& out) {
        out.tree = tree;
        return Status::ok;
    }
    static std::uint64_t max_steps(const Data& d) { return (d.tree.nodes.size() + 1) * (d.tree.depth + 1) * 64; }
    // Every step may be a leaf holding every reference.
    static std::uint64_t max_tests(const Data& d) { return max_steps(d) * d.tree.references.size(); }

    template <Query Q, class Intersector, class Observer>
    static Hit trace(const Data& d, const Ray& ray, const Intersector& intersector, Observer& observer) {
        return run_query<Q, NudgedSequential>(d.tree, ray, intersector, observer);
    }

    template <class Context>
    static void walk(Context& q, const RayPrecomputed& pre, TInterval interval) {
        const TreeView& tree = q.tree;
        const Ray& ray = q.ray;
        float t = interval.lo;
        while (t <= interval.hi && t <= q.best.t) {
            const Vec3 p = ray.org + ray.dir * t;
            std::uint32_t index = 0;
            Box cell = tree.bounds;
            Node node = tree.nodes[0];
            while (!node.is_leaf()) {
                q.observer.inner_node(index);
                const int a = node.axis();
                if (p[a] < node.split()) {
                    cell.hi[a] = node.split();
                    index = index + 1;
                } else {
                    cell.lo[a] = node.split();
                    index = node.right_child();
                }
                node = tree.nodes[index];
            }
            float exit = interval.hi;
            for (int a = 0; a < 3; ++a) {
                if (ray.dir[a] == 0.0f) continue;
                const float e = pre.distance_to_plane(a, ray.dir[a] > 0.0f ? cell.hi[a] : cell.lo[a]);
                if (e < exit) exit = e;
            }
            q.visit_leaf(index, node, t, exit);
            if (q.done()) return;
            const float next = (exit > t ? exit : t) + kEpsilon * (t > 1.0f ? t : 1.0f);
            if (!(next > t)) return;
            t = next;
        }
    }
};

// A rope traversal as it is usually written, on the ropes' own auxiliary data: the exit
// face by the smallest computed distance, the next leaf by locating the computed exit
// point below the rope's target, ties to the right.
struct NaiveRopes {
    static constexpr const char* name = "broken-naive-ropes";
    static constexpr int kMaxLeaves = 100000;  // a guard: the walk need not end

    using Data = Ropes::Data;
    static std::size_t aux_bytes(const TreeView& tree) { return Ropes::aux_bytes(tree); }
    static Status prepare(const TreeView& tree, std::span<std::byte> aux, Data& out) {
        return Ropes::prepare(tree, aux, out);
    }
    static std::uint64_t max_steps(const Data& d) { return std::uint64_t{kMaxLeaves} * (d.tree.depth + 1); }
    // Every step may be a leaf holding every reference.
    static std::uint64_t max_tests(const Data& d) { return max_steps(d) * d.tree.references.size(); }

    template <Query Q, class Intersector, class Observer>
    static Hit trace(const Data& d, const Ray& ray, const Intersector& intersector, Observer& observer) {
        return walk_from<LibraryClip>(
            ray, make_query<Q>(d.tree, ray, intersector, observer),
            [&](auto& q, const RayPrecomputed& pre, TInterval interval) { walk(q, pre, interval, d.ropes); });
    }

    template <class Context>
    static void walk(Context& q, const RayPrecomputed& pre, TInterval interval, const RopeData& ropes) {
        const TreeView& tree = q.tree;
        const Ray& ray = q.ray;
        float t = interval.lo;
        std::uint32_t node = 0;
        for (int guard = 0; guard < kMaxLeaves; ++guard) {
            const Vec3 p = ray.org + ray.dir * t;
            while (!tree.nodes[node].is_leaf()) {
                const Node& n = tree.nodes[node];
                node = p[n.axis()] < n.split() ? node + 1 : n.right_child();
            }
            const LeafLinks& links = ropes.of(node);
            float exit = std::numeric_limits<float>::infinity();
            int axis = 0;
            for (int a = 0; a < 3; ++a) {
                if (ray.dir[a] == 0.0f) continue;
                const float e = pre.distance_to_plane(a, ray.dir[a] < 0 ? links.cell.lo[a] : links.cell.hi[a]);
                if (e < exit) {
                    exit = e;
                    axis = a;
                }
            }
            q.visit_leaf(node, tree.nodes[node], t, exit);
            if (q.done() || exit >= q.best.t) return;
            node = links.link[face_slot(axis, ray.dir[axis] > 0)];
            if (node == kNoLink) return;
            t = exit;
        }
    }
};

// Every broken variant; each must be caught by both suites.
using BrokenVariants =
    VariantList<NudgedSequential, UnwidenedSplit, UnwidenedDirection, OriginNoEmbedded, BehindOriginNearOnly,
                NegativeZeroAsPositive, EarlyExit, EarlyExitInclusive, NaiveRopes>;

}  // namespace kdtrav::testkit::teeth
