// SPDX-License-Identifier: Apache-2.0
// recursive-direction-2v: recursive-direction (Keller 1998, Wald 2004; survey section 3.2)
// with two-value stack entries, the node and its exit distance (Zlatuska and Havran 2010,
// survey section 5.4); the entry distance of a popped entry is recovered from the exit of the
// leaf traversed last, conservatively (detail/stack_entries.hpp derives why it never gets later).
//
// Memory per ray: tree.depth entries of 8 bytes instead of 12. Step bound: nodes.size()
// (detail/stack_traversal.hpp). Visits the nodes recursive-direction visits, plus, rarely, a few where
// the recovered entry distance (about 2^-20 |t| earlier) lets a popped subtree's near side in.
#pragma once
#include "kdtrav/detail/stack_traversal.hpp"

namespace kdtrav {

template <std::uint32_t StackCapacity = kMaxTreeDepth>
struct RecursiveDirection2vT
    : detail::StackTraversal<detail::DirectionClassifier, detail::TwoValueEntries, StackCapacity> {
    static constexpr const char* name = "recursive-direction-2v";
};

using RecursiveDirection2v = RecursiveDirection2vT<>;

}  // namespace kdtrav
