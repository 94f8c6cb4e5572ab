// SPDX-License-Identifier: Apache-2.0
// kdtrav::self_check() (self_check.hpp, docs/bounded_queries.md): ok from a translation unit
// built like the library wants (this one), Status::unsafe_float_mode from one that contracts
// multiply-adds (self_check_fma.cpp, -ffp-contract=fast -mfma) and when the floating-point
// environment flushes subnormals (FTZ, DAZ) or rounds other than to nearest; each time the
// fault it names.
#include <gtest/gtest.h>

#include <cfenv>
#include <fstream>
#include <string>

#include "kdtrav/self_check.hpp"
#if defined(__SSE2__)
#include <xmmintrin.h>
#endif

#if defined(KDTRAV_TEST_FMA_TU)
namespace kdtrav::test {
Status self_check_with_contraction();  // self_check_fma.cpp
std::uint8_t faults_with_contraction();
}  // namespace kdtrav::test
#endif

namespace kdtrav {
namespace {

[[maybe_unused]] bool cpu_has_fma() {
    std::ifstream cpuinfo("/proc/cpuinfo");
    std::string word;
    while (cpuinfo >> word)
        if (word == "fma") return true;
    return false;
}

constexpr std::uint8_t bit(FloatFault f) { return static_cast<std::uint8_t>(f); }

TEST(SelfCheck, OkWithTheLibrarysFlags) {
    EXPECT_EQ(self_check(), Status::ok);
    EXPECT_EQ(float_mode_faults(), 0);
}

TEST(SelfCheck, FailsWhereMultiplyAddsAreContracted) {
#if !defined(KDTRAV_TEST_FMA_TU)
    GTEST_SKIP() << "no translation unit built with -mfma on this host architecture";
#else
    if (!cpu_has_fma()) GTEST_SKIP() << "this CPU has no FMA (no \"fma\" flag in /proc/cpuinfo): nothing to contract";
    EXPECT_EQ(test::self_check_with_contraction(), Status::unsafe_float_mode);
    EXPECT_EQ(test::faults_with_contraction(), bit(FloatFault::contraction));
#endif
}

TEST(SelfCheck, FailsWhenRoundingIsNotToNearest) {
    for (const int mode : {FE_UPWARD, FE_DOWNWARD, FE_TOWARDZERO}) {
        ASSERT_EQ(std::fesetround(mode), 0);
        const Status s = self_check();
        const std::uint8_t faults = float_mode_faults();
        std::fesetround(FE_TONEAREST);
        EXPECT_EQ(s, Status::unsafe_float_mode) << "rounding mode " << mode;
        EXPECT_TRUE(faults & bit(FloatFault::rounding)) << "rounding mode " << mode;
    }
    EXPECT_EQ(self_check(), Status::ok);
}

#if defined(__SSE2__)
// MXCSR bit 15 flushes subnormal results to zero, bit 6 reads subnormal operands as zero.
TEST(SelfCheck, FailsWhenSubnormalsAreFlushed) {
    const unsigned saved = _mm_getcsr();
    for (const auto& [mask, fault] :
         {std::pair{0x8000u, FloatFault::flush_to_zero}, {0x0040u, FloatFault::denormals_zero}}) {
        _mm_setcsr(saved | mask);
        const std::uint8_t faults = float_mode_faults();
        _mm_setcsr(saved);
        EXPECT_TRUE(faults & bit(fault)) << "MXCSR " << std::hex << mask << " faults " << int{faults};
    }
    EXPECT_EQ(self_check(), Status::ok);
}
#endif

}  // namespace
}  // namespace kdtrav
