// SPDX-License-Identifier: Apache-2.0
// An exact sum of products of three floats, in fixed-point integer arithmetic: the exact
// fallback of the edge predicate (edge_side.hpp).
//
// A finite float is m·2^e with m an integer below 2^24 and e in [−149, 104], so a product
// of three is M·2^E with M below 2^72 and E in [−447, 312]: an integer multiple of 2^−447
// below 2^831. A sum of up to 64 of them is an integer multiple of 2^−447 below 2^837 in
// magnitude, which 27 words of 32 bits (864 bits, two's complement) hold exactly. Each
// product is formed with integer multiplies and added at its bit position; nothing
// rounds, so the sign is exact and the value is known to every bit.
//
// Why integers and not expansions of doubles (Shewchuk): a Cortex-M4F does double in
// software, where one exact two-product costs about a thousand instructions; here a term
// is three 32x32-bit multiplies and a few word additions on every target. The result is a
// function of the inputs alone, so host and target agree bit for bit.
#pragma once
#include <bit>
#include <cstdint>

#include "kdtrav/detail/inline.hpp"

namespace kdtrav::detail {

// A finite float as (−1)^negative · m · 2^e; m = 0 for ±0.
struct FloatParts {
    std::uint32_t m = 0;
    int e = 0;
    bool negative = false;
};

KDTRAV_INLINE constexpr FloatParts float_parts(float x) {
    const std::uint32_t bits = std::bit_cast<std::uint32_t>(x);
    const std::uint32_t field = (bits >> 23) & 0xFFu, fraction = bits & 0x7FFFFFu;
    const bool negative = (bits >> 31) != 0;
    if (field == 0) return {fraction, -149, negative};  // zero or subnormal
    return {fraction | 0x800000u, static_cast<int>(field) - 150, negative};
}

class FixedSum {
public:
    static constexpr int kWords = 27;
    static constexpr int kMaxTerms = 64;  // the magnitude bound above; callers add at most 24
    static constexpr int kLowestExponent = -447;

    // Adds f·g·h (finite floats; a zero factor adds nothing).
    constexpr void add(float f, float g, float h) {
        const FloatParts a = float_parts(f), b = float_parts(g), c = float_parts(h);
        if (a.m == 0 || b.m == 0 || c.m == 0) return;
        const int position = a.e + b.e + c.e - kLowestExponent;  // >= 0: the bit of M's unit
        std::uint32_t term[4];
        shifted_product(std::uint64_t{a.m} * b.m, c.m, position % 32, term);
        if ((a.negative != b.negative) != c.negative)
            subtract(term, position / 32);
        else
            add(term, position / 32);
    }

    constexpr int sign() const {
        if (words_[kWords - 1] >> 31) return -1;
        for (const std::uint32_t w : words_)
            if (w != 0) return 1;
        return 0;
    }

    // The sum rounded to double, within 2^-51 of it relative (the top 96 bits of the
    // magnitude, two roundings to 53 bits); exactly 0 for a zero sum.
    constexpr double estimate() const {
        std::uint32_t magnitude[kWords];
        const bool negative = words_[kWords - 1] >> 31;
        std::uint64_t carry = negative ? 1 : 0;  // two's complement: ~w + 1
        for (int i = 0; i < kWords; ++i) {
            carry += negative ? ~words_[i] : words_[i];
            magnitude[i] = static_cast<std::uint32_t>(carry);
            carry >>= 32;
        }
        int top = kWords - 1;
        while (top > 0 && magnitude[top] == 0) --top;
        const auto word = [&](int i) { return i >= 0 ? static_cast<double>(magnitude[i]) : 0.0; };
        const double value = (word(top) * 0x1p32 + word(top - 1)) * 0x1p32 + word(top - 2);
        const double scaled = value * power_of_two(32 * (top - 2) + kLowestExponent);
        return negative ? -scaled : scaled;
    }

private:
    // m48·m24 (below 2^72) shifted left by `shift` (< 32), as four words, lowest first.
    static constexpr void shifted_product(std::uint64_t m48, std::uint32_t m24, int shift, std::uint32_t (&out)[4]) {
        const std::uint64_t low = (m48 & 0xFFFFFFFFu) * m24;         // < 2^56
        const std::uint64_t high = (m48 >> 32) * m24 + (low >> 32);  // < 2^41
        const std::uint32_t w[3] = {static_cast<std::uint32_t>(low), static_cast<std::uint32_t>(high),
                                    static_cast<std::uint32_t>(high >> 32)};
        out[0] = w[0] << shift;
        for (int i = 1; i < 4; ++i) {
            const std::uint32_t here = i < 3 ? w[i] << shift : 0u;
            out[i] = shift == 0 ? here : here | (w[i - 1] >> (32 - shift));
        }
    }

    constexpr void add(const std::uint32_t (&term)[4], int at) {
        std::uint64_t carry = 0;
        for (int i = at; i < kWords && (i < at + 4 || carry != 0); ++i) {
            carry += std::uint64_t{words_[i]} + (i < at + 4 ? term[i - at] : 0u);
            words_[i] = static_cast<std::uint32_t>(carry);
            carry >>= 32;
        }
    }

    constexpr void subtract(const std::uint32_t (&term)[4], int at) {
        std::uint64_t borrow = 0;
        for (int i = at; i < kWords && (i < at + 4 || borrow != 0); ++i) {
            const std::uint64_t d = std::uint64_t{words_[i]} - (i < at + 4 ? term[i - at] : 0u) - borrow;
            words_[i] = static_cast<std::uint32_t>(d);
            borrow = d >> 63;
        }
    }

    // 2^p for p in [−511, 385], exactly (a normal double).
    static constexpr double power_of_two(int p) {
        return std::bit_cast<double>(static_cast<std::uint64_t>(p + 1023) << 52);
    }

    std::uint32_t words_[kWords] = {};
};

}  // namespace kdtrav::detail
