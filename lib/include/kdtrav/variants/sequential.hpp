// SPDX-License-Identifier: Apache-2.0
// sequential: Kaplan's sequential traversal ("Space-tracing: a constant time ray
// tracer", SIGGRAPH 1985 course notes; survey section 3.1, Algorithm 1), the algorithm
// Foley and Sugerman ported to the GPU as kd-restart ("KD-tree acceleration structures
// for a GPU raytracer", Graphics Hardware 2005; survey section 5.1). Every leaf after
// the first is located anew by a descent from the root.
//
// Epsilon-free. Algorithm 1 moves the search point "a small epsilon" past the leaf's
// exit, which loops forever or skips cells when the epsilon does not fit the scale (the
// survey's own caveat). Here the next leaf is located by its ray-order position in the
// tree instead of a nudged point (detail/ray_order_engine.hpp): one pending far child is remembered
// during a descent, and after the leaf the descent from the root walks to that subtree
// by its index, recomputing every interval with the same classification (cross_split).
// Memory: one 12-byte entry and two indices per query; no stack.
//
// Step bound: restart_family_max_steps (detail/ray_order_engine.hpp): nodes + leaves * depth, one
// restart walk of at most depth inner nodes per leaf visited.
#pragma once
#include "kdtrav/detail/ray_order_engine.hpp"

namespace kdtrav {

struct Sequential : detail::RayOrderVariant<detail::CircularStack<detail::NodeInterval, 1>,
                                            detail::NextSubtree::relocate, detail::RestartFrom::root> {
    static constexpr const char* name = "sequential";
};

}  // namespace kdtrav
