// SPDX-License-Identifier: Apache-2.0
// Variant names with a parameter in them, made at compile time: "short-stack-restart-5"
// for ShortStackRestartT<5>. The registered instance of a family keeps the bare name.
#pragma once
#include <cstddef>
#include <cstdint>

namespace kdtrav::detail {

// A string literal as a template argument.
template <std::size_t N>
struct FixedString {
    char text[N] = {};
    constexpr FixedString(const char (&s)[N]) {
        for (std::size_t i = 0; i < N; ++i) text[i] = s[i];
    }
};

constexpr std::size_t decimal_digits(std::uint32_t n) { return n < 10 ? 1 : 1 + decimal_digits(n / 10); }

// Base when K == kBareK, otherwise Base-K.
template <FixedString Base, std::uint32_t K, std::uint32_t kBareK>
class NumberedName {
    static constexpr std::size_t kBaseLength = sizeof(Base.text) - 1;
    static constexpr std::size_t kLength = K == kBareK ? kBaseLength : kBaseLength + 1 + decimal_digits(K);

    struct Storage {
        char text[kLength + 1] = {};
    };
    static constexpr Storage make() {
        Storage s;
        for (std::size_t i = 0; i < kBaseLength; ++i) s.text[i] = Base.text[i];
        if (K != kBareK) {
            s.text[kBaseLength] = '-';
            std::uint32_t k = K;
            for (std::size_t i = kLength; i > kBaseLength + 1; --i, k /= 10)
                s.text[i - 1] = static_cast<char>('0' + k % 10);
        }
        return s;
    }
    static constexpr Storage storage_ = make();

public:
    static constexpr const char* value = storage_.text;
};

}  // namespace kdtrav::detail
