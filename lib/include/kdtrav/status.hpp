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
    budget_exhausted,    // a bounded query ran out of steps or triangle tests: no final answer
    // open_image() refusals (image.hpp, docs/format.md), most specific first:
    image_truncated,       // fewer bytes than the header or a section says
    image_misaligned,      // the image does not start on an 8-byte boundary
    image_not_an_image,    // wrong magic
    image_foreign_endian,  // written on a machine of the other byte order
    image_bad_version,     // a format version this library does not read
    image_corrupt,         // a checksum does not match
    image_bad_layout,      // a size, offset, count or flag outside what the format allows
    unsafe_float_mode,     // self_check(): the caller's floating point breaks determinism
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
        case Status::budget_exhausted: return "budget exhausted";
        case Status::image_truncated: return "image truncated";
        case Status::image_misaligned: return "image misaligned";
        case Status::image_not_an_image: return "not a kdtrav image";
        case Status::image_foreign_endian: return "image of the other byte order";
        case Status::image_bad_version: return "unsupported image version";
        case Status::image_corrupt: return "image corrupt (checksum mismatch)";
        case Status::image_bad_layout: return "image layout invalid";
        case Status::unsafe_float_mode: return "unsafe floating-point mode (see float_mode_faults)";
    }
    return "unknown status";
}

}  // namespace kdtrav
