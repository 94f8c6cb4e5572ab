// SPDX-License-Identifier: Apache-2.0
// The engine shared by the restart family of variants: sequential (Kaplan 1985;
// kd-restart of Foley & Sugerman 2005), pushdown (kd-push-down, Horn et al. 2007),
// short-stack-restart and short-stack-pushdown (Horn et al. 2007) and stack-spilling
// (Novak 2009). docs/variants/stackless.md has the proofs summarised here.
//
// RAY ORDER. For one ray, order the leaves of the tree depth-first with, at every inner
// node, the near child (cross_split: chosen by the direction's sign bit) before the far
// child. The order depends on the direction only, not on any computed distance. The
// recursive traversal (recursive_direction.hpp) visits its leaves in this order, and its
// stack always holds exactly the "pending" far children of the current path: far(K) for
// each ancestor K where the path went near and cross_split said far is visited too.
//
// EVERY VARIANT HERE VISITS THE SAME LEAVES, WITH THE SAME INTERVALS, AS THE RECURSIVE
// TRAVERSAL. Intervals are pure functions of the root interval and the path (t0 only
// grows by max(), t1 only shrinks by min(), both through cross_split), so re-descending
// a path recomputes the very same floats. What differs is where the pending far children
// live: in a full stack (recursive), a ring of N that drops the oldest (short stack), a
// ring that spills (stack spilling), or a single slot that is turned back into a
// position after every leaf (sequential, pushdown).
//
// EPSILON-FREE RESTARTS. A restart must not find the next leaf by nudging a point or a
// parameter past the previous leaf's exit: with conservatively widened split distances
// the leaf intervals overlap, so restarting at the exit re-enters the same leaf forever,
// and restarting one float after it can skip a cell that the exact segment crosses
// inside the widening band (a corner where two planes of different axes are crossed
// within a few ulps of each other). A restart here instead walks from the root (or the
// push-down node) to a *ray-order position* -- "before subtree G" (enter G) or "after
// subtree X" (leave X) -- following G's or X's index, which the depth-first layout makes
// a comparison with right_child() per level. On the way it re-records the pending far
// children above the position (they are exactly the ones on that path). Positions
// strictly increase in ray order from one restart to the next, which is the progress
// argument; flat cells, zero extents and exit == entry do not enter it at all.
//
// STEPS. Nodes entered by descents from an entered subtree root are entered at most once
// per query, as in the recursive traversal (each is entered only at its ray-order
// position, and positions only increase): at most nodes.size() such steps. A restart
// walk classifies at most depth inner nodes, and every restart either ends by entering a
// subtree, which leads to a leaf not visited before, or ends the query. Hence
//     steps <= nodes.size() + restarts * depth,   restarts <= leaves visited.
#pragma once
#include <cstddef>
#include <cstdint>
#include <span>

#include "kdtrav/detail/query_context.hpp"
#include "kdtrav/detail/stacks.hpp"

namespace kdtrav::detail {

// How the traversal reaches the next subtree after a leaf.
enum class NextSubtree : std::uint8_t {
    pop,       // take the top pending entry directly (short stacks, stack spilling)
    relocate,  // locate the top pending entry anew by a restart walk (kd-restart, push-down)
};

// Where a restart walk begins.
enum class RestartFrom : std::uint8_t {
    root,      // kd-restart
    pushdown,  // the deepest node known to contain all remaining work (Horn et al. 2007)
};

// A ray-order position: just before subtree `node` (enter) or just after it (leave).
struct RayOrderPosition {
    std::uint32_t node;
    bool enter;
};

// Worst-case steps of a query of any variant built on RayOrderEngine (see above):
// nodes.size() steps of descents plus depth steps per restart, with at most one restart
// per leaf of the tree, (nodes.size() + 1) / 2 leaves in a full binary tree.
constexpr std::uint64_t restart_family_max_steps(const TreeView& tree) {
    const std::uint64_t nodes = tree.nodes.size();
    return nodes + (nodes + 1) / 2 * tree.depth;
}

template <PendingStack Pending, NextSubtree kNext, RestartFrom kFrom, class Observer>
class RayOrderEngine {
public:
    constexpr RayOrderEngine(const TreeView& tree, const RayPrecomputed& pre, NodeInterval root, Observer& observer)
        : tree_(tree), pre_(pre), observer_(observer), root_(root), pushdown_(root), finished_(root.node) {}

    // Descends from the subtree root c to the first leaf of c's interval in ray order,
    // recording the far children still to visit; returns the leaf with its interval.
    // This is the descent loop of recursive_direction.hpp, with the stack abstracted.
    constexpr NodeInterval descend(NodeInterval c, float best_t) {
        Node node = tree_.nodes[c.node];
        while (!node.is_leaf()) {
            observer_.inner_node(c.node);
            const SplitCrossing x = cross_split(pre_, node, c.node, c.t0, c.t1);
            if (!x.visit_near) {
                c = {x.far_child, x.far_t0, c.t1};
            } else {
                if (x.visit_far) record({x.far_child, x.far_t0, c.t1}, best_t);
                c = {x.near_child, c.t0, x.near_t1};
            }
            moved(c);
            node = tree_.nodes[c.node];
        }
        return c;
    }

    // After a leaf: the next subtree root to descend from, or false when the query is
    // complete (no pending far child whose interval starts at or before best_t).
    constexpr bool next(float best_t, NodeInterval& out) {
        if constexpr (kNext == NextSubtree::relocate) {
            if (!pending_.empty()) return restart({pending_.pop().node, true}, best_t, out);
        } else {
            if (pop_next(best_t, out)) return true;
        }
        // Entries were dropped: they are pending far children above finished_, whose
        // subtree is complete (every entry recorded inside it has been taken).
        if (!pending_.dropped()) return false;
        return restart({finished_, false}, best_t, out);
    }

private:
    // A far child is pending unless its interval starts beyond the best hit so far;
    // best_t only shrinks, so an entry skipped now is never needed later (the pop test
    // of recursive_direction.hpp, applied early so it cannot crowd a short stack).
    constexpr void record(const NodeInterval& far, float best_t) {
        if (far.t0 <= best_t) pending_.push(far, observer_);
    }

    // Push-down (Horn et al. 2007, survey Alg. 4): while nothing is pending outside the
    // current subtree, it contains all remaining work and becomes the restart node.
    constexpr void moved(const NodeInterval& c) {
        if constexpr (kFrom == RestartFrom::pushdown)
            if (pending_.empty() && !pending_.dropped()) pushdown_ = c;
    }

    // Takes pending entries until one still starts at or before best_t.
    constexpr bool pop_next(float best_t, NodeInterval& out) {
        while (!pending_.empty()) {
            const NodeInterval e = pending_.pop();
            finished_ = e.node;  // entered now, or skipped for good
            if (e.t0 <= best_t) {
                out = e;
                moved(e);
                return true;
            }
        }
        return false;
    }

    // Walks from the restart node to `goal`, re-recording the pending far children on
    // the way (those are exactly the ones above the goal), then continues there.
    constexpr bool restart(RayOrderPosition goal, float best_t, NodeInterval& out) {
        observer_.restart();
        pending_.clear();  // the walk re-records everything still pending
        NodeInterval w = kFrom == RestartFrom::pushdown ? pushdown_ : root_;
        while (w.node != goal.node) {
            const Node node = tree_.nodes[w.node];
            // Unreachable on a validated tree (the goal lies below w); never loop.
            if (node.is_leaf() || goal.node < w.node) return false;
            observer_.inner_node(w.node);
            const SplitCrossing x = cross_split(pre_, node, w.node, w.t0, w.t1);
            const bool goal_left = goal.node < node.right_child();
            const bool goal_near = goal_left == (x.near_child == w.node + 1);
            if (goal_near) {
                if (x.visit_far) record({x.far_child, x.far_t0, w.t1}, best_t);
                w = {x.near_child, w.t0, x.near_t1};
            } else {
                w = {x.far_child, x.far_t0, w.t1};
            }
            moved(w);
        }
        finished_ = w.node;
        if (goal.enter && w.t0 <= best_t) {
            out = w;
            return true;
        }
        // Leaving the goal (or it is no longer needed): the deepest recorded entry is
        // next. Entries recorded by this walk pass the best_t test, so an empty stack
        // here means nothing was recorded and nothing is pending.
        return pop_next(best_t, out);
    }

    const TreeView& tree_;
    const RayPrecomputed& pre_;
    Observer& observer_;
    Pending pending_;
    NodeInterval root_;
    NodeInterval pushdown_;
    std::uint32_t finished_;  // root of the last subtree entered or skipped
};

// A whole query on the engine, from the interval `interval` on: the loop every
// restart-family variant's trace() is, and the leaf walk's hand-over (detail/leaf_walk.hpp).
template <class Pending, NextSubtree kNext, RestartFrom kFrom>
struct RayOrderWalk {
    template <class Context>
    KDTRAV_INLINE static void walk(Context& q, const RayPrecomputed& pre, TInterval interval) {
        NodeInterval subtree{0, interval.lo, interval.hi};
        RayOrderEngine<Pending, kNext, kFrom, typename Context::ObserverType> engine(q.tree, pre, subtree, q.observer);
        while (true) {
            const NodeInterval leaf = engine.descend(subtree, q.best.t);
            q.visit_leaf(leaf.node, q.tree.nodes[leaf.node], leaf.t0, leaf.t1);
            if (q.done() || !engine.next(q.best.t, subtree)) return;
        }
    }
};

// The Variant interface (contracts.hpp) of a restart-family variant; each variant
// header derives from it and adds its name. No auxiliary data: a view of the tree.
template <class Pending, NextSubtree kNext, RestartFrom kFrom>
struct RayOrderVariant {
    struct Data {
        TreeView tree;
    };

    static std::size_t aux_bytes(const TreeView&) { return 0; }
    static Status prepare(const TreeView& tree, std::span<std::byte>, Data& out) {
        // A stack that never drops must hold every pending entry: at most one per level.
        if constexpr (!Pending::can_drop)
            if (tree.depth > Pending::capacity) return Status::stack_too_small;
        out.tree = tree;
        return Status::ok;
    }
    // Without drops and relocation there are no restarts, and each node is entered at
    // most once, as in the recursive traversal.
    static std::uint64_t max_steps(const Data& d) {
        if constexpr (kNext == NextSubtree::pop && !Pending::can_drop)
            return d.tree.nodes.size();
        else
            return restart_family_max_steps(d.tree);
    }

    // Leaves are entered only at the end of descents, at their ray-order position, which
    // only increases (STEPS above): each at most once, so each reference is tested once.
    static std::uint64_t max_tests(const Data& d) { return d.tree.references.size(); }

    template <Query Q, class Intersector, class Observer>
    static Hit trace(const Data& d, const Ray& ray, const Intersector& intersector, Observer& observer) {
        return run_query<Q, RayOrderWalk<Pending, kNext, kFrom>>(d.tree, ray, intersector, observer);
    }
};

}  // namespace kdtrav::detail
