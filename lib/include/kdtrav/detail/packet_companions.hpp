// SPDX-License-Identifier: Apache-2.0
// The packet a packet variant's single-ray entry traces one ray in (variants/packet.hpp):
// the ray in one lane, companions in the others. The companions are what a packet meets
// in use, made from the ray itself so that the packet is a function of the ray alone:
// coherent neighbours (a slightly turned direction, a shifted origin, a shorter segment,
// the ray again) that share the ray's octant and leave the packet's shared walk at
// different nodes; a ray with one direction sign flipped, which the packet splits off into
// another octant group; and malformed rays (NaN and zero directions, tmin > tmax), which
// must miss without disturbing the others. The lane of the ray and the order of the kinds
// follow a hash of the ray's bits, so a property run puts rays in every lane and next to
// every kind of companion.
#pragma once
#include <bit>
#include <cstdint>
#include <limits>

#include "kdtrav/ray.hpp"

namespace kdtrav::detail {

inline constexpr std::uint32_t kCompanionKinds = 8;

constexpr std::uint32_t ray_hash(const Ray& r) {
    std::uint32_t h = 0x9E3779B9u;
    for (int a = 0; a < 3; ++a) {
        h = (h ^ std::bit_cast<std::uint32_t>(r.org[a])) * 0x85EBCA6Bu;
        h = (h ^ std::bit_cast<std::uint32_t>(r.dir[a])) * 0xC2B2AE35u;
    }
    return h ^ (h >> 16);
}

// Companion of kind 0..7 of ray r; `axis` picks the component a kind changes.
constexpr Ray companion(const Ray& r, std::uint32_t kind, int axis) {
    Ray c = r;
    switch (kind) {
        case 0: c.dir[axis] *= 1.125f; break;                                  // turned a little
        case 1: c.org[axis] += (abs(c.org[axis]) + 1.0f) * 0x1p-5f; break;     // shifted
        case 2: c.tmax = c.tmin + (c.tmax - c.tmin) * 0.5f; break;             // shorter
        case 3: break;                                                         // the same ray
        case 4: c.dir[axis] = -c.dir[axis]; break;                             // another octant
        case 5: c.dir[axis] = std::numeric_limits<float>::quiet_NaN(); break;  // malformed
        case 6: c.tmin = 1.0f, c.tmax = 0.5f; break;                           // tmin > tmax
        default: c.dir = Vec3{0.0f, 0.0f, 0.0f}; break;                        // zero direction
    }
    return c;
}

template <std::uint32_t Lanes>
struct CompanionPacket {
    Ray rays[Lanes];
    std::uint32_t lane;  // where the ray itself is

    explicit constexpr CompanionPacket(const Ray& ray) : rays{}, lane(ray_hash(ray) % Lanes) {
        const std::uint32_t h = ray_hash(ray) / Lanes;
        for (std::uint32_t i = 0, c = 0; i < Lanes; ++i) {
            if (i == lane) {
                rays[i] = ray;
                continue;
            }
            rays[i] = companion(ray, (h + c) % kCompanionKinds, static_cast<int>((h / kCompanionKinds + c) % 3));
            ++c;
        }
    }
};

}  // namespace kdtrav::detail
