// SPDX-License-Identifier: Apache-2.0
// The answer of a ray query. A miss has prim == kNoHit and t == the ray's tmax.
#pragma once
#include <cstdint>

namespace kdtrav {

inline constexpr std::uint32_t kNoHit = 0xFFFFFFFFu;

struct Hit {
    float t = 0.0f;  // ray parameter of the hit (tmax of the ray on a miss)
    float u = 0.0f;  // barycentric coordinates: the hit point is (1-u-v)*v0 + u*v1 + v*v2
    float v = 0.0f;
    std::uint32_t prim = kNoHit;

    constexpr bool found() const { return prim != kNoHit; }
};

// The one tie-break every variant and the brute-force reference share: smaller t wins,
// and among equal t the smaller primitive id. It makes the closest hit a function of the
// set of primitives tested, independent of the order in which leaves present them.
constexpr bool closer(float t, std::uint32_t prim, const Hit& best) {
    return t < best.t || (t == best.t && prim < best.prim);
}

}  // namespace kdtrav
