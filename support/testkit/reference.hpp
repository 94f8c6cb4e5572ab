// SPDX-License-Identifier: Apache-2.0
// The answers every variant is compared with, and how they are compared: bit for bit.
//
// The brute-force reference tests every triangle with the library's own float triangle
// test and tie-break (TriangleIntersector, hit.hpp's closer()), so a variant that hands
// the intersector every triangle the segment touches returns the same bits (property D,
// docs/contract.md). It walks no tree and shares no code with the variants beyond that
// test, which is what makes it a reference.
#pragma once
#include <cstdint>
#include <span>

#include "kdtrav/hit.hpp"
#include "kdtrav/query.hpp"
#include "kdtrav/ray.hpp"
#include "kdtrav/triangle.hpp"

namespace kdtrav::testkit {

// The closest hit over all triangles (or, for any_hit, the first hit in index order).
// Malformed rays (is_well_formed) miss at tmax, as every variant answers them.
Hit brute_force(std::span<const Triangle> triangles, const Ray& ray, Query query = Query::closest_hit);

// The float test's hit of one triangle on the whole interval [tmin, tmax] (a miss at tmax
// if there is none): what a reported hit of that primitive must be, bit for bit.
Hit triangle_hit(std::span<const Triangle> triangles, std::uint32_t prim, const Ray& ray);

std::uint32_t bits(float x);  // the IEEE bit pattern: tells -0 from +0, NaN payloads apart
bool same_bits(float a, float b);
// The same primitive, t, u and v bits.
bool same_hit(const Hit& a, const Hit& b);

}  // namespace kdtrav::testkit
