// Deliberately broken variants, built only in tests (docs/verification.md, teeth): the suite
// must catch each of them, which proves it has teeth. Each has the registry interface
// (contracts.hpp, Variant) and each breaks exactly one of the rules the real variants follow.
#pragma once
#include <cstddef>
#include <span>

#include "kdtrav/detail/stacks.hpp"
#include "kdtrav/detail/stack_preparation.hpp"
#include "kdtrav/detail/stack_traversal.hpp"
#include "kdtrav/detail/query_context.hpp"

namespace kdtrav::verify::teeth {

using namespace kdtrav::detail;

// 1. Sequential point location (Kaplan) with an epsilon nudge: after each leaf, the
// next leaf is located from the root at the point o + (t_exit + eps) d, computed in
// float, instead of by ray parameter. Cells thinner than eps along the ray are
// skipped, and a rounded point may be located in the wrong cell.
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

    template <Query Q, class Intersector, class Observer>
    static Hit trace(const Data& d, const Ray& ray, const Intersector& intersector, Observer& observer) {
        return detail::run_query<Q, NudgedSequential>(d.tree, ray, intersector, observer);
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

// The near/far classification of cross_split() without the error bound: the computed
// split distance is used as if it were exact.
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
// bound: this variant breaks only the embedded-origin rule.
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

// A classification function as the Classifier of the library's stack traversal.
template <SplitCrossing (*Cross)(const RayPrecomputed&, const Node&, std::uint32_t, float, float)>
struct ClassifierOf {
    explicit constexpr ClassifierOf(const Ray&) {}
    constexpr SplitCrossing operator()(const RayPrecomputed& pre, const Node& node, std::uint32_t index, float t0,
                                       float t1) const {
        return Cross(pre, node, index, t0, t1);
    }
};

// 2. recursive-direction with split distances, and the scene-box clip, compared without
// their error bound: the library's stack loop (detail/stack_traversal.hpp) with the
// classification broken, started from a broken scene-box clip.
struct UnwidenedDirection : StackPreparation<kMaxTreeDepth> {
    static constexpr const char* name = "broken-unwidened-direction";
    using Loop = StackTraversal<ClassifierOf<cross_split_unwidened>, ThreeValueEntries, kMaxTreeDepth>;

    // The slab test on the scene box with the computed plane distances taken as exact.
    static TInterval unwidened_clip(const TreeView& tree, const RayPrecomputed& pre, const Ray& ray) {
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

    template <Query Q, class Intersector, class Observer>
    static Hit trace(const Data& d, const Ray& ray, const Intersector& intersector, Observer& observer) {
        auto q = detail::make_query<Q>(d.tree, ray, intersector, observer);
        const RayPrecomputed pre(ray);
        const TInterval interval = unwidened_clip(d.tree, pre, ray);
        if (interval.lo <= interval.hi) Loop::walk(q, pre, interval);
        return q.best;
    }
};

// 3. recursive-origin without the embedded-origin case: the library's own stack loop
// (detail/stack_traversal.hpp) with only the classification broken.
struct OriginNoEmbedded : StackTraversal<ClassifierOf<cross_split_origin_side>, ThreeValueEntries, kMaxTreeDepth> {
    static constexpr const char* name = "broken-origin-no-embedded";
};

using BrokenVariants = VariantList<NudgedSequential, UnwidenedDirection, OriginNoEmbedded>;

}  // namespace kdtrav::verify::teeth
