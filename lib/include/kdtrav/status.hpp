// SPDX-License-Identifier: Apache-2.0
// Status values the library reports instead of throwing. Every fallible entry point
// returns one of these; the `kdtrav` tool turns them into messages.
#pragma once
#include <cstdint>

namespace kdtrav {

enum class Status : std::uint8_t {
    ok = 0,
    arena_too_small,     // caller memory is short; BuildResult::bytes_needed says how much
    invalid_triangle,    // a vertex is NaN, infinite or beyond kMaxCoordinate
    too_many_triangles,  // more triangles than the node format can reference
    invalid_tree,        // a tree view failed validation (see validate_tree)
    stack_too_small,     // a fixed-capacity stack cannot hold the tree's depth
    invalid_ray,         // check_ray(): NaN/inf components, zero direction, bad interval
};

// A short, stable, human-readable name for a status (no allocation, no I/O).
constexpr const char* status_name(Status s) {
    switch (s) {
        case Status::ok: return "ok";
        case Status::arena_too_small: return "arena too small";
        case Status::invalid_triangle: return "invalid triangle";
        case Status::too_many_triangles: return "too many triangles";
        case Status::invalid_tree: return "invalid tree";
        case Status::stack_too_small: return "stack too small";
        case Status::invalid_ray: return "invalid ray";
    }
    return "unknown status";
}

}  // namespace kdtrav
