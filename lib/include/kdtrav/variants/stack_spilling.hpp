// SPDX-License-Identifier: Apache-2.0
// stack-spilling: Novak, "Stack spilling for kd-tree traversal" (2009; survey section
// 5.4, Fig. 8). A short stack of N entries whose bottom entry, on overflow, is spilled
// to a large stack instead of being dropped; when the short stack runs empty, pops
// continue from the large stack, so a restart is never needed (SpillingStack,
// detail/stacks.hpp; the loop is detail/ray_order_engine.hpp's).
//
// Where the large stack lives. On a GPU it is slow global memory and the short stack is
// registers. kdtrav's traversal is a pure function of a read-only tree view (Data is
// shared by all rays, so it cannot hold per-ray scratch), so both parts are fixed-size
// arrays on the call stack: N entries for the short part and kMaxTreeDepth for the
// large one, 12 bytes each (800 bytes with N = 3). Spills are reported through
// observer.spill(), which is what the bench measures; on a machine with one memory level
// the split costs a little and buys nothing, and the variant exists to be measured.
//
// Step bound: nodes.size(), as the recursive traversal: nothing is dropped, so every
// node is entered at most once.
#pragma once
#include "kdtrav/detail/numbered_name.hpp"
#include "kdtrav/detail/ray_order_engine.hpp"
#include "kdtrav/tree.hpp"
#include "kdtrav/variants/short_stack.hpp"

namespace kdtrav {

// N is the short part's size; the registered variant uses N = 3, the bench sweeps N
// (names "stack-spilling-N" for N != 3).
template <std::uint32_t N = kShortStackEntries>
struct StackSpillingT : detail::RayOrderVariant<detail::SpillingStack<detail::NodeInterval, N, kMaxTreeDepth>,
                                                detail::NextSubtree::pop, detail::RestartFrom::root> {
    static constexpr const char* name = detail::NumberedName<"stack-spilling", N, kShortStackEntries>::value;
};

using StackSpilling = StackSpillingT<>;

}  // namespace kdtrav
