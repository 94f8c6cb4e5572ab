// SPDX-License-Identifier: Apache-2.0
// The leaf-to-leaf walk shared by the auxiliary-data variants: ropes, rope-trees,
// backtrack and sparse-boxes (docs/variants/auxiliary.md has the proofs in full).
//
// All four walk the leaves the ray passes, in order and without a stack: leave the
// current leaf through its exit face, find a node whose cell holds the ray just beyond
// the exit point (a rope, a neighbor-link tree, a climb over parent links), descend from
// there to the leaf that holds it. Only that middle step differs between them; the exit
// computation, the descent and the loop live here, once.
//
// THE GERM. For a parameter tau, the germ of the ray at tau is o + t d for
// tau < t < tau + eps, every small enough eps: where the ray goes next. A closed cell
// "holds the germ" if it contains it. The walk keeps one parameter tau (detail/ray_param.hpp:
// a float or a plane crossing, never nudged) and a leaf X holding the germ at tau, and
// only ever takes decisions that compare() proves (detail/ray_param.hpp):
//
// - germ_child(): at an inner node holding the germ, the child holding it: the near
//   child if tau is before the split crossing, the far one if at or after it (on the
//   plane the ray moves to the far side). A ray parallel to the plane (dir +0 or -0)
//   stays on its origin's side. The decision is cross_split's, taken only when proven.
// - exit_cell(): the exit parameter e = min over axes with dir != 0 of the crossing of
//   the cell's far face (the face the sign bit points to), and its axis. The leaf's
//   closed cell contains o + t d for all t in [tau, e].
//
// A proven exit is through one face only, strictly before the other faces' planes, so
// the exit point lies inside that face's extent on every axis the ray moves along, and
// any node whose cell contains the whole face (and the space beyond it) holds the germ:
// the walk never lands in a cell that only touches the ray in a point.
//
// COINCIDENCES. When compare() cannot decide (the ray passes within rounding of a cell
// edge or vertex, crosses two planes within rounding of each other, or an interval
// end lies within rounding of a face), or the ray lies in a split plane or a face of
// the current cell (so in the closed cells on both sides of it: two sequences of cells
// to follow at once, which a walk cannot), the walk does not guess: it hands the rest of
// the ray, from the lower bound of the current parameter, to the ray-order engine of
// detail/ray_order_engine.hpp (kd-push-down, stackless), which visits exactly the leaves the recursive
// traversal visits with its conservative intervals. The walk is thus exact where it
// decides and as conservative as the recursive traversal where it cannot.
//
// COVERAGE (SC). Consecutive leaves of the walk share their exit/entry parameter, so the
// visited closed cells contain o + t d for all t from the segment's start to the last
// exit; the walk stops when that exit is provably at or beyond the best hit (or tmax),
// or when the exit face lies on the scene box, where the ray leaves the box for good (it
// is convex). An exit within rounding of the best hit does not stop the walk.
// A hand-over covers the rest from a parameter no later than the current one.
//
// PROGRESS. The leaf after X holds the germ at X's exit e, so its own exit is > e: the
// exits strictly increase and no leaf is visited twice by the walk.
#pragma once
#include <concepts>
#include <cstdint>
#include <limits>

#include "kdtrav/detail/query_context.hpp"
#include "kdtrav/detail/ray_order_engine.hpp"
#include "kdtrav/detail/ray_param.hpp"

namespace kdtrav::detail {

// A link that leads nowhere (a face on the scene box), and "undecided" for the walk.
inline constexpr std::uint32_t kNoLink = 0xFFFFFFFFu;
inline constexpr std::uint32_t kUndecided = 0xFFFFFFFEu;

// The cell of a child: the parent's cell intersected with the child's closed half-space.
// Clamping the split into the parent's range keeps cells nested even for a split outside
// its node's cell (validate_tree() allows it); the child beyond such a split gets an
// empty cell (lo > hi), which no descent enters.
constexpr Box child_cell(Box cell, const Node& node, bool right) {
    const int a = node.axis();
    const float p = node.split();
    if (right) {
        if (p > cell.lo[a]) cell.lo[a] = p;
    } else {
        if (p < cell.hi[a]) cell.hi[a] = p;
    }
    return cell;
}

// The face of a cell the ray leaves through on an axis (the sign bit of dir decides).
constexpr float far_face(const WalkRay& ray, const Box& cell, int axis) {
    return ray.negative(axis) ? cell.lo[axis] : cell.hi[axis];
}

// The child of an inner node that holds the germ at tau, or kUndecided. This is the
// decision cross_split makes, with its widened split distance and its near/far
// convention (near: the child the sign bit of dir leaves first), taken only when proven.
constexpr std::uint32_t germ_child(const WalkRay& ray, const Node& node, std::uint32_t index, const RayParam& tau) {
    const int axis = node.axis();
    const float split = node.split();
    bool left;
    if (ray.dir()[axis] == 0.0f) {
        const float o = ray.org()[axis];
        if (o == split) return kUndecided;  // in the plane, so in both closed children: see lies_in_face()
        left = o < split;
    } else {
        const Comparison o = ray.compare(tau, ray.crossing(axis, split));
        if (o == Comparison::unknown) return kUndecided;
        const bool near = o == Comparison::less;  // at the crossing the ray moves to the far side
        left = near != ray.negative(axis);
    }
    return left ? index + 1 : node.right_child();
}

// Descends from `index` (whose closed cell holds the germ at tau) to the leaf holding
// it, or returns kUndecided. With kTrackCell, `cell` enters as the cell of `index` and
// leaves as the leaf's. on_node(i) sees every node entered, `index` and the leaf too.
template <bool kTrackCell, class Observer, class OnNode>
constexpr std::uint32_t descend_to_germ(const TreeView& tree, const WalkRay& ray, std::uint32_t index,
                                        const RayParam& tau, Box& cell, Observer& observer, OnNode&& on_node) {
    on_node(index);
    Node node = tree.nodes[index];
    while (!node.is_leaf()) {
        observer.inner_node(index);
        const std::uint32_t child = germ_child(ray, node, index, tau);
        if (child == kUndecided) return kUndecided;
        if constexpr (kTrackCell) cell = child_cell(cell, node, child != index + 1);
        index = child;
        on_node(index);
        node = tree.nodes[index];
    }
    return index;
}

struct CellExit {
    RayParam t;     // the exit parameter
    int axis = -1;  // the exit face's axis; -1: undecided (or no axis with dir != 0)
};

constexpr CellExit exit_cell(const WalkRay& ray, const Box& cell) {
    CellExit e{RayParam::plain(std::numeric_limits<float>::infinity()), -1};
    for (int a = 0; a < 3; ++a) {
        if (ray.dir()[a] == 0.0f) continue;  // parallel to the faces of this axis
        const RayParam p = ray.crossing(a, far_face(ray, cell, a));
        const Comparison o = e.axis < 0 ? Comparison::less : ray.compare(p, e.t);
        if (o == Comparison::unknown || o == Comparison::equal) return {p, -1};  // an edge or vertex
        if (o == Comparison::less) e = {p, a};
    }
    return e;
}

// Whether the ray lies in a face of the cell that is not on the scene box (dir == 0 and
// the origin on the face's plane): it then runs in the closed cells on both sides.
constexpr bool lies_in_face(const WalkRay& ray, const Box& cell, const Box& bounds) {
    for (int a = 0; a < 3; ++a) {
        if (ray.dir()[a] != 0.0f) continue;
        const float o = ray.org()[a];
        if ((o == cell.lo[a] && o != bounds.lo[a]) || (o == cell.hi[a] && o != bounds.hi[a])) return true;
    }
    return false;
}

// Whether the closed box of an ancestor of a leaf holds the germ at the leaf's proven
// exit through the far face of `axis`: the exit point lies in the box (it lies in the
// leaf), strictly inside it on the other axes the ray moves along, so only the exit
// axis decides: the box must extend beyond the leaf's face.
constexpr bool holds_germ(const WalkRay& ray, const Box& ancestor, const Box& leaf, int axis) {
    return far_face(ray, ancestor, axis) != far_face(ray, leaf, axis);
}

enum class Start : std::uint8_t { miss, found, undecided };

// The start of the segment [tmin, tmax] inside the closed scene box: the latest of tmin
// and the entry crossings, provided it is no later than tmax and every exit crossing.
constexpr Start segment_start(const WalkRay& ray, const Box& bounds, float tmin, float tmax, RayParam& start) {
    RayParam lo = RayParam::plain(tmin);
    RayParam ends[4] = {RayParam::plain(tmax), lo, lo, lo};
    int end_count = 1;
    for (int a = 0; a < 3; ++a) {
        if (ray.dir()[a] == 0.0f) {
            if (ray.org()[a] < bounds.lo[a] || ray.org()[a] > bounds.hi[a]) return Start::miss;
            continue;
        }
        const bool negative = ray.negative(a);
        const RayParam entry = ray.crossing(a, negative ? bounds.hi[a] : bounds.lo[a]);
        ends[end_count++] = ray.crossing(a, negative ? bounds.lo[a] : bounds.hi[a]);
        const Comparison o = ray.compare(entry, lo);
        if (o == Comparison::unknown) return Start::undecided;
        if (o == Comparison::greater) lo = entry;
    }
    bool decided = true;
    for (int i = 0; i < end_count; ++i) {
        const Comparison o = ray.compare(lo, ends[i]);
        if (o == Comparison::greater) return Start::miss;
        if (o == Comparison::unknown) decided = false;
    }
    if (!decided) return Start::undecided;
    start = lo;
    return Start::found;
}

// The hand-over's pending entries: a short stack of three (short-stack-pushdown). A ray
// handed over lies in a split plane or runs along cell edges, so both sides of many splits
// are pending; with a single slot (kd-push-down) every one of them costs a restart walk,
// which on the firmware target scene made such rays enter up to 14 times the mean number of
// nodes (tests/test_bounded_work.cpp), with three slots fewer than 10 times. 36 bytes.
using HandOverStack = CircularStack<NodeInterval, 3>;

// The hand-over: the rest of the query from parameter `from` on, on the ray-order engine
// (short-stack-pushdown, detail/ray_order_engine.hpp), with the hits found so far. The engine
// visits every leaf whose conservative interval (the recursive traversal's, from a root
// interval starting at `from`) is non-empty and starts no later than the best hit, so it
// covers the segment from any parameter >= from; `from` is always the lower bound of a
// parameter the walk has covered up to.
template <class Context>
inline void finish_in_ray_order(Context& q, const WalkRay& walk_ray, float from) {
    q.observer.restart();  // the engine starts from the root
    TInterval interval = root_interval(q.tree, walk_ray.pre(), q.ray);
    if (from > interval.lo) interval.lo = from;  // from is never NaN (RayParam bounds)
    if (!(interval.lo <= interval.hi)) return;
    RayOrderWalk<HandOverStack, NextSubtree::pop, RestartFrom::pushdown>::walk(q, walk_ray.pre(), interval);
}

// A leaf reached by the walk, with its closed cell.
struct LeafPosition {
    std::uint32_t index = 0;
    Box cell;
};

// How an auxiliary-data variant finds the next leaf.
template <class P>
concept LeafWalkPolicy = requires(P& policy, const WalkRay& ray, const RayParam& start, LeafPosition& at,
                                  const CellExit& exit, NullObserver& observer) {
    { policy.first(ray, start, at, observer) } -> std::same_as<std::uint32_t>;
    { policy.next(ray, at, exit, observer) } -> std::same_as<std::uint32_t>;
};

// The query loop of every auxiliary-data variant. A Policy supplies
//   std::uint32_t first(const WalkRay&, const RayParam& start, LeafPosition& at, Observer&);
//       the leaf holding the germ at the segment's start (a descent from the root);
//   std::uint32_t next(const WalkRay&, LeafPosition& at, const CellExit& exit, Observer&);
//       the leaf holding the germ at exit.t, after `at`;
// each returning the leaf index, kNoLink (the ray leaves the scene) or kUndecided.
// Malformed rays (is_well_formed) and empty trees are misses.
template <Query Q, LeafWalkPolicy Policy, class Intersector, class Observer>
inline Hit walk_leaves(const TreeView& tree, const Ray& ray, Policy& policy, const Intersector& intersector,
                       Observer& observer) {
    auto q = make_query<Q>(tree, ray, intersector, observer);
    if (tree.empty() || !is_well_formed(ray)) return q.best;
    const WalkRay walk_ray(ray);
    RayParam tau;
    const Start start = segment_start(walk_ray, tree.bounds, ray.tmin, ray.tmax, tau);
    if (start == Start::miss) return q.best;
    auto hand_over = [&](float from) {
        finish_in_ray_order(q, walk_ray, from > ray.tmin ? from : ray.tmin);
        return q.best;
    };
    if (start == Start::undecided) return hand_over(ray.tmin);
    LeafPosition at;
    if (policy.first(walk_ray, tau, at, observer) == kUndecided) return hand_over(tau.bounds.lo);
    while (true) {
        const CellExit exit = exit_cell(walk_ray, at.cell);
        if (exit.axis < 0 || lies_in_face(walk_ray, at.cell, tree.bounds)) return hand_over(tau.bounds.lo);
        // The leaf's interval for the observer: float bounds of [tau, exit].
        const float t0 = tau.bounds.lo > ray.tmin ? tau.bounds.lo : ray.tmin;
        const float t1 = exit.t.bounds.hi < ray.tmax ? exit.t.bounds.hi : ray.tmax;
        q.visit_leaf(at.index, tree.nodes[at.index], t0, t1);
        if (q.done()) return q.best;
        // Covered up to the exit: done once it provably reaches the best hit (or tmax).
        // Within rounding of it (a hit on the exit face, tmax on it) the walk goes on,
        // which can only cover more.
        const Comparison reached = walk_ray.compare(exit.t, RayParam::plain(q.best.t));
        if (reached == Comparison::equal || reached == Comparison::greater) return q.best;
        const std::uint32_t leaf = policy.next(walk_ray, at, exit, observer);
        if (leaf == kNoLink) return q.best;
        if (leaf == kUndecided) return hand_over(exit.t.bounds.lo);
        tau = exit.t;
    }
}

// The slot of a face among a leaf's six links.
constexpr int face_slot(int axis, bool hi_face) { return 2 * axis + (hi_face ? 1 : 0); }

// The step bound of the hand-over (detail/ray_order_engine.hpp), which a query runs at most once.
constexpr std::uint64_t hand_over_max_steps(const TreeView& tree) { return restart_family_max_steps(tree); }

// The test bound of every auxiliary-data variant: the walk visits each leaf at most once
// (PROGRESS above), and the hand-over, which runs at most once, visits each leaf at most
// once more, so each reference is tested at most twice.
constexpr std::uint64_t leaf_walk_max_tests(const TreeView& tree) { return 2 * std::uint64_t{tree.references.size()}; }

}  // namespace kdtrav::detail
