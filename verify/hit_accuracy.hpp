// SPDX-License-Identifier: Apache-2.0
// Where a reported hit may lie: the error bound of the watertight triangle test
// (triangle.hpp), checked exactly against the float inputs.
//
// Property D compares every variant with a brute force that calls the same triangle
// test, so D alone cannot see a test that reports the right triangle with a wrong t or
// wrong barycentrics. This check can: it bounds, in exact arithmetic, how far the
// reported point o + t·d may lie from the triangle's plane, and how far the point the
// barycentrics name may lie from o + t·d (docs/verification.md, "Hit accuracy", derives
// both bounds from the test's roundings).
#pragma once
#include <string>

#include "kdtrav/hit.hpp"
#include "kdtrav/ray.hpp"
#include "kdtrav/triangle.hpp"

namespace kdtrav::verify {

struct HitAccuracy {
    bool ok = true;
    double worst = 0.0;  // the larger of the two distances over its bound (ok: <= 1)
    std::string detail;  // what is off, and by how much, when !ok
};

// Checks a hit the triangle test reported on `tri` for `ray` (hit.found()).
HitAccuracy check_hit_accuracy(const Ray& ray, const Triangle& tri, const Hit& hit);

}  // namespace kdtrav::verify
