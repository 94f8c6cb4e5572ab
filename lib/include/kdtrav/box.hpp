// SPDX-License-Identifier: Apache-2.0
// Axis-aligned box. Kd-tree cells are *closed* boxes: a point on a face belongs to the
// cell (docs/contract.md). Zero-thickness ("flat") boxes are valid cells.
#pragma once
#include <limits>

#include "kdtrav/vec3.hpp"

namespace kdtrav {

struct Box {
    Vec3 lo{std::numeric_limits<float>::infinity(), std::numeric_limits<float>::infinity(),
            std::numeric_limits<float>::infinity()};
    Vec3 hi{-std::numeric_limits<float>::infinity(), -std::numeric_limits<float>::infinity(),
            -std::numeric_limits<float>::infinity()};

    // The empty box has lo > hi; a flat box has lo[a] == hi[a] and is not empty.
    constexpr bool empty() const { return lo[0] > hi[0] || lo[1] > hi[1] || lo[2] > hi[2]; }

    constexpr void extend(Vec3 p) {
        lo = kdtrav::min(lo, p);
        hi = kdtrav::max(hi, p);
    }
    constexpr void extend(const Box& b) {
        lo = kdtrav::min(lo, b.lo);
        hi = kdtrav::max(hi, b.hi);
    }
    constexpr float extent(int axis) const { return hi[axis] - lo[axis]; }

    // Surface area in double: the SAH only compares ratios, and a float product of
    // extents near 1e30 would overflow.
    constexpr double surface_area() const {
        const double dx = static_cast<double>(extent(0)), dy = static_cast<double>(extent(1)),
                     dz = static_cast<double>(extent(2));
        return 2.0 * (dx * dy + dy * dz + dz * dx);
    }
    constexpr bool contains(Vec3 p) const {
        return lo[0] <= p[0] && p[0] <= hi[0] && lo[1] <= p[1] && p[1] <= hi[1] && lo[2] <= p[2] && p[2] <= hi[2];
    }
};

constexpr Box intersection(const Box& a, const Box& b) { return {max(a.lo, b.lo), min(a.hi, b.hi)}; }

}  // namespace kdtrav
