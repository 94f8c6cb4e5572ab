// SPDX-License-Identifier: Apache-2.0
// A translation unit compiled with -ffp-contract=fast -mfma (tests/CMakeLists.txt), as a
// caller who forgot -ffp-contract=off would build: self_check() called from here must fail.
// Only call this on a CPU with FMA (test_self_check.cpp checks /proc/cpuinfo first).
#include "kdtrav/self_check.hpp"

namespace kdtrav::test {

Status self_check_with_contraction() { return self_check(); }
std::uint8_t faults_with_contraction() { return float_mode_faults(); }

}  // namespace kdtrav::test
