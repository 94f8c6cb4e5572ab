// SPDX-License-Identifier: Apache-2.0
// The test kit's one random number generator, for scenes, rays and seeds everywhere in
// tests/, verify/, fuzz/, tools/ and bench/.
//
// Everything made from it is a pure function of its seed on every platform: the bits
// come from std::mt19937, whose output the standard fixes, and are turned into numbers by
// explicit integer arithmetic, never by std::uniform_*_distribution, whose algorithms
// the standard leaves to each library.
#pragma once
#include <cstdint>
#include <random>

#include "kdtrav/box.hpp"

namespace kdtrav::testkit {

class Rng {
public:
    // Seeds below 2^32 seed the engine with themselves; larger ones (a tool's 64-bit
    // --seed) fold their high half in, so that they too name distinct sequences.
    explicit Rng(std::uint64_t seed) : engine_(static_cast<std::uint32_t>(seed ^ (seed >> 32))) {}

    std::uint32_t bits() { return static_cast<std::uint32_t>(engine_()); }
    // Uniform in [0, n) by multiply-shift (n > 0).
    std::uint32_t below(std::uint32_t n) {
        return static_cast<std::uint32_t>((static_cast<std::uint64_t>(bits()) * n) >> 32);
    }
    // Uniform integer in [lo, hi].
    int between(int lo, int hi) { return lo + static_cast<int>(below(static_cast<std::uint32_t>(hi - lo + 1))); }
    // A multiple of 2^-24 in [0, 1): exact in float.
    float unit() { return static_cast<float>(bits() >> 8) * 0x1p-24f; }
    // A multiple of 2^-53 in [0, 1): exact in double, for values computed in double.
    double unit_double() {
        const std::uint64_t high = bits() >> 5, low = bits() >> 6;  // 27 + 26 bits, drawn in this order
        return static_cast<double>((high << 26) | low) * 0x1p-53;
    }
    // lo + (hi - lo) * unit(), in [lo, hi].
    float uniform(float lo, float hi) { return lo + (hi - lo) * unit(); }
    // True with probability percent / 100.
    bool chance(std::uint32_t percent) { return below(100) < percent; }
    // A dyadic value k / denominator with k in [lo * denominator, hi * denominator].
    float grid(int lo, int hi, int denominator) {
        return static_cast<float>(between(lo * denominator, hi * denominator)) / static_cast<float>(denominator);
    }
    // A point with coordinates uniform(lo, hi) per axis, in x, y, z order.
    Vec3 point_in(const Box& box) {
        const float x = uniform(box.lo[0], box.hi[0]), y = uniform(box.lo[1], box.hi[1]);
        return {x, y, uniform(box.lo[2], box.hi[2])};
    }
    // +0 or -0 with equal probability: the two signs send a ray to different sides.
    float signed_zero() { return chance(50) ? 0.0f : -0.0f; }

private:
    std::mt19937 engine_;
};

}  // namespace kdtrav::testkit
