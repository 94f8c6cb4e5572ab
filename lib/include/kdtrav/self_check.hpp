// SPDX-License-Identifier: Apache-2.0
// kdtrav::self_check(): a boot-time check that the caller's translation unit evaluates
// floating point the way the library's results rely on (docs/bounded_queries.md;
// docs/contract.md, determinism). The traversal is header code, compiled with the flags of
// whoever includes it, so only code compiled with those same flags can tell: this header is
// inline on purpose, and must be called from a translation unit built like the one that
// traces rays.
//
// Each probe reads its operands through volatile, so the compiler cannot fold it at compile
// time and evaluates it with the translation unit's own code generation:
//   contraction      a * b + c fused into one rounding (-ffp-contract=off missing), in float
//                    and in double;
//   flush_to_zero    a subnormal result replaced by zero (FTZ);
//   denormals_zero   a subnormal operand read as zero (DAZ);
//   excess_precision intermediates kept wider than their type (FLT_EVAL_METHOD != 0, x87);
//   rounding         a rounding mode other than to nearest, ties to even.
// No <cfenv> state is read or changed.
#pragma once
#include <cfloat>
#include <cstdint>

#include "kdtrav/status.hpp"

namespace kdtrav {

enum class FloatFault : std::uint8_t {
    contraction = 1,
    flush_to_zero = 2,
    denormals_zero = 4,
    excess_precision = 8,
    rounding = 16,
};

// The faults found, as a bit set of FloatFault values (0: none).
inline std::uint8_t float_mode_faults() {
    std::uint8_t faults = 0;
    auto flag = [&](bool bad, FloatFault f) {
        if (bad) faults = static_cast<std::uint8_t>(faults | static_cast<std::uint8_t>(f));
    };
    // (1 + 2^-12)^2 = 1 + 2^-11 + 2^-24: rounded, the 2^-24 (half an ulp, a tie to even) is
    // lost and the sum below is 0; fused, it is 2^-24. The same in double with 2^-27.
    volatile float fa = 1.0f + 0x1p-12f, fc = -(1.0f + 0x1p-11f);
    const float fa_ = fa, fc_ = fc;
    const float fused_f = fa_ * fa_ + fc_;
    volatile double da = 1.0 + 0x1p-27, dc = -(1.0 + 0x1p-26);
    const double da_ = da, dc_ = dc;
    const double fused_d = da_ * da_ + dc_;
    flag(fused_f != 0.0f || fused_d != 0.0, FloatFault::contraction);
    // FLT_MIN / 2 is the subnormal 2^-127; the smallest subnormal doubled is 2^-148.
    volatile float min_normal = FLT_MIN, smallest = 0x1p-149f, half = 0.5f, two = 2.0f;
    const float sub = min_normal * half;
    flag(sub == 0.0f, FloatFault::flush_to_zero);
    const float doubled = smallest * two;
    flag(doubled == 0.0f, FloatFault::denormals_zero);
    // (1 + 2^-24) - 1: 0 in float (the sum ties to even, 1), 2^-24 if the sum is kept wider.
    volatile float one = 1.0f, tiny = 0x1p-24f;
    const float wide = (one + tiny) - one;
    flag(wide != 0.0f || FLT_EVAL_METHOD != 0, FloatFault::excess_precision);
    // 1 + 3 * 2^-25 (three quarters of an ulp) rounds up only to nearest or upwards;
    // 1 + 2^-25 (a quarter) rounds down only to nearest, downwards or toward zero.
    volatile float three_quarters = 3.0f * 0x1p-25f, quarter = 0x1p-25f;
    const float up = one + three_quarters, down = one + quarter;
    flag(up != 1.0f + 0x1p-23f || down != 1.0f, FloatFault::rounding);
    return faults;
}

// Status::ok, or Status::unsafe_float_mode when this translation unit's floating point
// differs from what the library's results rely on (see float_mode_faults() for which).
inline Status self_check() { return float_mode_faults() == 0 ? Status::ok : Status::unsafe_float_mode; }

}  // namespace kdtrav
