// SPDX-License-Identifier: Apache-2.0
#include "testkit/reference.hpp"

#include <bit>

#include "kdtrav/leaf_intersector.hpp"

namespace kdtrav::testkit {
namespace {

Hit miss(const Ray& ray) {
    Hit h;
    h.t = ray.tmax;
    return h;
}

}  // namespace

Hit brute_force(std::span<const Triangle> triangles, const Ray& ray, Query query) {
    Hit best = miss(ray);
    if (!is_well_formed(ray)) return best;
    auto test = TriangleIntersector(triangles).for_ray(ray);
    for (std::uint32_t prim = 0; prim < triangles.size(); ++prim) {
        test(prim, ray.tmin, best);
        if (query == Query::any_hit && best.found()) break;
    }
    return best;
}

Hit triangle_hit(std::span<const Triangle> triangles, std::uint32_t prim, const Ray& ray) {
    Hit h = miss(ray);
    TriangleIntersector(triangles).for_ray(ray)(prim, ray.tmin, h);
    return h;
}

std::uint32_t bits(float x) { return std::bit_cast<std::uint32_t>(x); }

bool same_bits(float a, float b) { return bits(a) == bits(b); }

bool same_hit(const Hit& a, const Hit& b) {
    return a.prim == b.prim && same_bits(a.t, b.t) && same_bits(a.u, b.u) && same_bits(a.v, b.v);
}

}  // namespace kdtrav::testkit
