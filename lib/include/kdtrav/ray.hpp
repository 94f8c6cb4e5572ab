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
// inv_dir[a] is 1/dir[a] when that is trustworthy (see detail/float_bounds.hpp), +-inf for a
// zero component (sign of the zero kept: 1/-0 = -inf), and NaN when the axis cannot be
// bounded: a nonzero component outside [2^-100, 2^100], or an origin coordinate beyond
// kMaxCoordinate. A NaN split distance makes every variant visit both children with the
// unclipped interval, which is slow but never misses.
struct RayPrecomputed {
    Vec3 org;
    Vec3 inv_dir;
    bool dir_negative[3];  // sign bit of dir, so -0 counts as negative

    explicit constexpr RayPrecomputed(const Ray& r) : org(r.org), inv_dir(), dir_negative{} {
        for (int a = 0; a < 3; ++a) {
            const float d = r.dir[a];
            const float mag = abs(d);
            const bool trusted = (d == 0.0f || (mag >= kMinTrustedDirection && mag <= kMaxTrustedDirection)) &&
                                 abs(r.org[a]) <= kMaxCoordinate;
            inv_dir[a] = trusted ? 1.0f / d : std::numeric_limits<float>::quiet_NaN();
            dir_negative[a] = std::bit_cast<std::uint32_t>(d) >> 31;
        }
    }

    // Computed distance to the plane x[axis] == plane; see widen_split_distance().
    KDTRAV_INLINE constexpr float distance_to_plane(int axis, float plane) const {
        return (plane - org[axis]) * inv_dir[axis];
    }
};

}  // namespace kdtrav
