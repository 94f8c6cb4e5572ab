// SPDX-License-Identifier: Apache-2.0
// pushdown: kd-push-down (Horn, Sugerman, Houston, Hanrahan, "Interactive k-D Tree GPU
// Raytracing", I3D 2007, section 4.1; survey section 5.2, Algorithm 4). Like sequential
// (kd-restart), every leaf after the first is located anew, but the walk starts at the
// "pushed" node: the deepest node whose subtree holds all remaining work. Algorithm 4
// moves it down while the descent visits only one child; here (detail/ray_order_engine.hpp) it moves
// down while no far child is pending outside the current subtree, which is the same
// condition stated for restarts too, and its interval is remembered with it.
// Memory: two 12-byte entries and two indices per query; no stack.
//
// Step bound: restart_family_max_steps (detail/ray_order_engine.hpp), as for sequential; the walks are
// shorter by the depth of the pushed node.
#pragma once
#include "kdtrav/detail/ray_order_engine.hpp"

namespace kdtrav {

struct Pushdown : detail::RayOrderVariant<detail::CircularStack<detail::NodeInterval, 1>, detail::NextSubtree::relocate,
                                          detail::RestartFrom::pushdown> {
    static constexpr const char* name = "pushdown";
};

}  // namespace kdtrav
