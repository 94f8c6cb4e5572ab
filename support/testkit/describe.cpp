// SPDX-License-Identifier: Apache-2.0
#include "testkit/describe.hpp"

#include <cmath>
#include <cstdio>

namespace kdtrav::testkit {
namespace {

// The parts appended in order (g++ 12 warns falsely, -Wrestrict, on `"text" + string`).
template <class... Parts>
std::string cat(const Parts&... parts) {
    std::string s;
    (s += ... += parts);
    return s;
}

}  // namespace

std::string hex(float x) {
    if (std::isnan(x)) return "NAN";
    if (std::isinf(x)) return x > 0 ? "INFINITY" : "-INFINITY";
    char buffer[48];
    std::snprintf(buffer, sizeof buffer, "%af", static_cast<double>(x));
    return buffer;
}

std::string describe(Vec3 v) { return cat("{", hex(v[0]), ", ", hex(v[1]), ", ", hex(v[2]), "}"); }

std::string describe(const Ray& r) {
    return cat("Ray{", describe(r.org), ", ", describe(r.dir), ", ", hex(r.tmin), ", ", hex(r.tmax), "}");
}

std::string describe(const Triangle& t) {
    return cat("Triangle{", describe(t.v0), ", ", describe(t.v1), ", ", describe(t.v2), "}");
}

std::string describe(std::span<const Triangle> triangles) {
    std::string s = "{";
    for (std::size_t i = 0; i < triangles.size(); ++i) s += cat(i ? ",\n " : "", describe(triangles[i]));
    return s + "}";
}

std::string describe(const Hit& h) {
    if (!h.found()) return cat("miss (t=", hex(h.t), ")");
    return cat("prim ", std::to_string(h.prim), " t=", hex(h.t), " u=", hex(h.u), " v=", hex(h.v));
}

}  // namespace kdtrav::testkit
