// SPDX-License-Identifier: Apache-2.0
// What every stack traversal (detail/stack_traversal.hpp, branchless, recursive-havran) needs
// before its first ray: nothing but the tree, and a stack of StackCapacity entries. The
// pending entries are far children (or crossings) of distinct ancestors of the current
// node, so a tree deeper than the stack is refused here, once, instead of being checked
// on every push.
//
// Step bound: each node is entered at most once per query (detail/stack_traversal.hpp gives
// the argument), so a query takes at most nodes.size() steps.
#pragma once
#include <cstddef>
#include <cstdint>
#include <span>

#include "kdtrav/status.hpp"
#include "kdtrav/tree.hpp"

namespace kdtrav::detail {

template <std::uint32_t StackCapacity>
struct StackPreparation {
    struct Data {
        TreeView tree;
    };

    static std::size_t aux_bytes(const TreeView&) { return 0; }
    static Status prepare(const TreeView& tree, std::span<std::byte>, Data& out) {
        if (tree.depth > StackCapacity) return Status::stack_too_small;
        out.tree = tree;
        return Status::ok;
    }
    static std::uint64_t max_steps(const Data& d) { return d.tree.nodes.size(); }
    // Each leaf is entered at most once (detail/stack_traversal.hpp), so each reference is
    // tested at most once.
    static std::uint64_t max_tests(const Data& d) { return d.tree.references.size(); }
};

}  // namespace kdtrav::detail
