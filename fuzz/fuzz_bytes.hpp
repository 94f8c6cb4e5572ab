// SPDX-License-Identifier: Apache-2.0
// Reading fuzzer bytes as structured values: every read succeeds (zeros once the input
// is used up), so any byte string decodes to some scene, tree or ray.
#pragma once
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "kdtrav/ray.hpp"
#include "kdtrav/triangle.hpp"

namespace kdtrav::fuzz {

class Bytes {
public:
    Bytes(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

    bool empty() const { return pos_ >= size_; }
    std::uint8_t byte() { return pos_ < size_ ? data_[pos_++] : 0; }
    std::uint32_t word() {
        std::uint32_t w = 0;
        for (int i = 0; i < 4; ++i) w |= static_cast<std::uint32_t>(byte()) << (8 * i);
        return w;
    }
    float raw_float() { return std::bit_cast<float>(word()); }

    // A coordinate: mostly k/4 on the grid -2..2 (coincidences), sometimes raw bits.
    float coordinate() {
        const std::uint8_t b = byte();
        if (b < 240) return static_cast<float>(static_cast<int>(b % 17) - 8) * 0.25f;
        return raw_float();
    }
    Vec3 point() {
        const float x = coordinate(), y = coordinate();
        return {x, y, coordinate()};
    }

    // A direction component from a table of interesting values, or raw bits.
    float direction_component() {
        static constexpr float kTable[16] = {0.0f,        -0.0f, 1.0f,      -1.0f,     0.5f,     -0.5f,  2.0f, -2.0f,
                                             1.0f / 3.0f, -3.0f, 0x1p-110f, -0x1p110f, 0x1p-60f, 1e-30f, 7.0f, -0.25f};
        const std::uint8_t b = byte();
        if (b < 224) return kTable[b % 16];
        return raw_float();
    }

    // A ray: origin on the grid, direction from the table, interval ends 0 / inf or
    // small grid values (some malformed on purpose).
    Ray ray() {
        Ray r;
        r.org = point();
        const float dx = direction_component(), dy = direction_component();
        r.dir = {dx, dy, direction_component()};
        const std::uint8_t t = byte();
        if (t & 1) r.tmin = static_cast<float>(byte() % 9) * 0.25f;
        if (t & 2) r.tmax = static_cast<float>(byte() % 9) * 0.25f;
        if ((t & 0xF0) == 0xF0) r.tmin = raw_float();
        return r;
    }

private:
    const std::uint8_t* data_;
    std::size_t size_;
    std::size_t pos_ = 0;
};

// A power-of-two scene scale, mostly 1.
inline float scale_from(std::uint8_t b) {
    static constexpr float kScales[8] = {1.0f, 1.0f, 1.0f, 1.0f, 0x1p-100f, 0x1p-40f, 0x1p40f, 0x1p96f};
    return kScales[b % 8];
}

}  // namespace kdtrav::fuzz
