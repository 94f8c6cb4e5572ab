// SPDX-License-Identifier: Apache-2.0
// The numeric limits of the contract (docs/contract.md): the coordinate range the library
// guarantees its error bounds for, and the direction components it trusts for 1/d.
#pragma once
#include <limits>

namespace kdtrav {

// Largest coordinate magnitude the library guarantees its bounds for: 2^100 (about
// 1.27e30). With |plane|, |org| <= 2^100 the difference plane - org cannot overflow.
// The builder rejects larger vertices; a ray whose origin is larger on some axis gets
// no culling on that axis (see RayPrecomputed).
inline constexpr float kMaxCoordinate = 0x1p100f;

// The fast range of direction components, 2^-100 <= |d| <= 2^100: there 1/d is a normal
// float with relative error <= u, and split distances are (plane - org) * (1/d). Smaller
// nonzero (down to subnormal) and larger components are bounded just as well, by a
// division per split distance (RayPrecomputed, docs/robustness.md section 10): they cost
// time, never culling.
inline constexpr float kMinTrustedDirection = 0x1p-100f;
inline constexpr float kMaxTrustedDirection = 0x1p100f;

// |x|, clearing the sign bit (abs(-0) = +0): one instruction (vabs.f32 on a Cortex-M4F,
// andps on x86-64), where a compare and a conditional negation cost four on the M4F. The
// filters call it a dozen times per triangle test.
constexpr float abs(float x) { return __builtin_fabsf(x); }

// Neither NaN (the comparison is false) nor +-inf: one comparison of |x|, where x == x and
// two comparisons with the infinities were three (is_well_formed asks it six times a ray).
constexpr bool is_finite(float x) { return abs(x) <= std::numeric_limits<float>::max(); }

}  // namespace kdtrav
