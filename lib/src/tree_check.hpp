// SPDX-License-Identifier: Apache-2.0
// Internal to the library: validate_tree() with the place of the fault, so that
// open_image() can name the byte an image is refused at (error_offset).
#pragma once
#include <cstdint>

#include "kdtrav/tree.hpp"

namespace kdtrav::detail {

struct TreeFault {
    enum class At : std::uint8_t { none, bounds, depth, node, reference };
    At at = At::none;
    std::uint32_t index = 0;  // the node or reference at fault

    constexpr bool ok() const { return at == At::none; }
};

// What validate_tree() decides, and where the first fault is.
TreeFault check_tree(const TreeView& tree);

}  // namespace kdtrav::detail
