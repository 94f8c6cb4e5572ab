// SPDX-License-Identifier: Apache-2.0
// Reproducers: values printed as C++ initialisers with hexfloats, which compile back to
// the same bits. Every failure message in tests/, verify/, fuzz/ and `kdtrav verify`
// prints its rays and triangles this way, so a failure can be pasted into a regression
// case as it is.
#pragma once
#include <span>
#include <string>

#include "kdtrav/hit.hpp"
#include "kdtrav/ray.hpp"
#include "kdtrav/triangle.hpp"

namespace kdtrav::testkit {

// "0x1.8p+1f", "-0x0p+0f", "INFINITY", "-INFINITY", "NAN".
std::string hex(float x);

std::string describe(Vec3 v);                               // {x, y, z}
std::string describe(const Ray& ray);                       // Ray{{org}, {dir}, tmin, tmax}
std::string describe(const Triangle& triangle);             // Triangle{{v0}, {v1}, {v2}}
std::string describe(std::span<const Triangle> triangles);  // {Triangle{...},\n Triangle{...}}
std::string describe(const Hit& hit);                       // prim 3 t=.. u=.. v=.., or miss (t=..)

}  // namespace kdtrav::testkit
