// SPDX-License-Identifier: Apache-2.0
// short-stack-restart and short-stack-pushdown: the short stack of Horn, Sugerman,
// Houston and Hanrahan, "Interactive k-D Tree GPU Raytracing", I3D 2007, section 4.2
// (survey section 5.4). The recursive traversal with a stack of N entries
// (CircularStack, detail/stacks.hpp) that drops its bottom entry on overflow. When it runs
// empty after a drop, the traversal restarts -- from the root (short-stack-restart) or
// from the push-down node (short-stack-pushdown) -- walking to just after the last
// subtree it took from the stack, which re-records the dropped entries
// (detail/ray_order_engine.hpp). Memory: N 12-byte entries (plus one for the push-down node).
//
// The registered variants use N = 3; the templates serve the bench's sweep over N
// (names "short-stack-restart-N" for N != 3). Step bound: restart_family_max_steps.
#pragma once
#include "kdtrav/detail/numbered_name.hpp"
#include "kdtrav/detail/ray_order_engine.hpp"

namespace kdtrav {

inline constexpr std::uint32_t kShortStackEntries = 3;

template <std::uint32_t N = kShortStackEntries>
struct ShortStackRestartT : detail::RayOrderVariant<detail::CircularStack<detail::NodeInterval, N>,
                                                    detail::NextSubtree::pop, detail::RestartFrom::root> {
    static constexpr const char* name = detail::NumberedName<"short-stack-restart", N, kShortStackEntries>::value;
};

template <std::uint32_t N = kShortStackEntries>
struct ShortStackPushdownT : detail::RayOrderVariant<detail::CircularStack<detail::NodeInterval, N>,
                                                     detail::NextSubtree::pop, detail::RestartFrom::pushdown> {
    static constexpr const char* name = detail::NumberedName<"short-stack-pushdown", N, kShortStackEntries>::value;
};

using ShortStackRestart = ShortStackRestartT<>;
using ShortStackPushdown = ShortStackPushdownT<>;

}  // namespace kdtrav
