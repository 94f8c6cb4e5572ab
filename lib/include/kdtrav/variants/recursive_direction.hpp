// SPDX-License-Identifier: Apache-2.0
// recursive-direction: the stack-based ("recursive") traversal with near/far children
// chosen by the sign of the ray direction (Keller 1998, Wald 2004; survey section 3.2,
// Algorithm 2 with the direction-based change of line 10). The reference variant: the
// loop is detail/stack_traversal.hpp's, the classification detail/split_crossing.hpp's cross_split.
//
// Memory per ray: tree.depth stack entries of 12 bytes (node, t0, t1). Step bound:
// nodes.size(), since each node is entered at most once per query.
#pragma once
#include "kdtrav/detail/stack_traversal.hpp"

namespace kdtrav {

template <std::uint32_t StackCapacity = kMaxTreeDepth>
struct RecursiveDirectionT
    : detail::StackTraversal<detail::DirectionClassifier, detail::ThreeValueEntries, StackCapacity> {
    static constexpr const char* name = "recursive-direction";
};

using RecursiveDirection = RecursiveDirectionT<>;

}  // namespace kdtrav
