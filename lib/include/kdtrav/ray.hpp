// SPDX-License-Identifier: Apache-2.0
// Rays and their per-ray precomputation.
#pragma once
#include <limits>
#include "kdtrav/detail/inline.hpp"

#include <bit>
#include <cstdint>

#include "kdtrav/limits.hpp"
#include "kdtrav/status.hpp"
#include "kdtrav/vec3.hpp"

namespace kdtrav {

// The query segment is {org + t * dir : tmin <= t <= tmax}; tmax may be +inf.
struct Ray {
    Vec3 org;
    Vec3 dir;
    float tmin = 0.0f;
    float tmax = std::numeric_limits<float>::infinity();
};

// A ray is well-formed when its origin and direction are finite, the direction is not
// the zero vector, and 0 <= tmin <= tmax (tmax may be +inf). Every variant answers a
// miss for any other ray; check_ray() tells a caller which rays those are.
constexpr bool is_well_formed(const Ray& r) {
    for (int a = 0; a < 3; ++a)
        if (!is_finite(r.org[a]) || !is_finite(r.dir[a])) return false;
    if (r.dir[0] == 0.0f && r.dir[1] == 0.0f && r.dir[2] == 0.0f) return false;
    return r.tmin >= 0.0f && r.tmin <= r.tmax;  // false for NaN tmin or tmax
}

// Status::invalid_ray for a ray that is not well-formed, so that a caller who reads rays
// from outside (a file, a sensor) can report them instead of getting their misses.
constexpr Status check_ray(const Ray& r) { return is_well_formed(r) ? Status::ok : Status::invalid_ray; }

// What traversal needs per ray: the origin and the reciprocal direction.
//
// Every split distance (plane - org[a]) / dir[a] is computed with a proven error bound
// (docs/robustness.md, sections 2 and 10), by one of two formulas:
// - the fast one, (plane - org[a]) * inv_dir[a], when 1/dir[a] is a normal float with
//   relative error <= u: a component in [kMinTrustedDirection, kMaxTrustedDirection], and
//   +-0, whose reciprocal +-inf keeps the ray on its origin's side;
// - the division (plane - org[a]) / dir[a] for any other nonzero component (tiny,
//   subnormal, huge): two roundings instead of three. inv_dir is NaN there, so the fast
//   formula yields NaN and distance_to_plane() divides instead: the common case pays one
//   test of a NaN, a branch that is always taken the same way.
// An origin coordinate beyond kMaxCoordinate makes both NaN: that axis cannot be bounded,
// and a NaN split distance makes every variant visit both children with the unclipped
// interval, which is slow but never misses.
struct RayPrecomputed {
    Vec3 org;
    Vec3 inv_dir;
    Vec3 divisor;          // dir, for the division; NaN where the origin is out of range
    bool dir_negative[3];  // sign bit of dir, so -0 counts as negative

    explicit constexpr RayPrecomputed(const Ray& r) : org(r.org), inv_dir(), divisor(), dir_negative{} {
        constexpr float nan = std::numeric_limits<float>::quiet_NaN();
        for (int a = 0; a < 3; ++a) {
            const float d = r.dir[a];
            const float mag = abs(d);
            const bool fast = d == 0.0f || (mag >= kMinTrustedDirection && mag <= kMaxTrustedDirection);
            const bool origin_ok = abs(r.org[a]) <= kMaxCoordinate;
            inv_dir[a] = fast && origin_ok ? 1.0f / d : nan;
            divisor[a] = origin_ok ? d : nan;
            dir_negative[a] = std::bit_cast<std::uint32_t>(d) >> 31;
        }
    }

    // Computed distance to the plane x[axis] == plane; see widen_split_distance(). NaN
    // only for a ray lying in the plane (dir 0, origin on it: 0 / 0) or an unbounded axis.
    KDTRAV_INLINE constexpr float distance_to_plane(int axis, float plane) const {
        const float x = plane - org[axis];
        const float t = x * inv_dir[axis];
        if (t == t) [[likely]]
            return t;
        return x / divisor[axis];
    }
};

}  // namespace kdtrav
