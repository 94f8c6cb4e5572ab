// SPDX-License-Identifier: Apache-2.0
// Conservative bounds of a triangle clipped to a closed box ("perfect splits",
// Havran 2001; Wald & Havran 2006 section 4.5). Internal to the library.
#pragma once
#include "kdtrav/box.hpp"
#include "kdtrav/triangle.hpp"

namespace kdtrav::detail {

// Returns a float box that contains every point of (triangle ∩ cell), computed exactly,
// and lies inside the cell and the triangle's bounding box. Returns an empty box only if
// the triangle provably does not touch the closed cell. docs/robustness.md, "Perfect
// splits", gives the error argument.
Box clipped_bounds(const Triangle& triangle, const Box& cell);

// clipped_bounds() to both children of a split at once, sharing the work on the
// triangle; the same bits as two calls.
void clipped_bounds(const Triangle& triangle, const Box& left_cell, const Box& right_cell, Box& left, Box& right);

Box triangle_bounds(const Triangle& triangle);

}  // namespace kdtrav::detail
