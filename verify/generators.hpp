// SPDX-License-Identifier: Apache-2.0
// RapidCheck generators biased to the coincidences that break kd-tree traversals
// (docs/verification.md): coordinates on a small dyadic grid (so split planes pass through
// vertices and ray origins), direction components 0 and -0, axis-aligned and coplanar
// triangles (flat cells), degenerate and duplicated triangles, rays aimed at vertices
// and edges, tmin / tmax on cell boundaries, magnitudes from 2^-100 to 2^96.
//
// Generators are size-scaled in RapidCheck (TOOLCHAIN.md section 4); every range here
// is wrapped in gen::resize(100, ...) unless small values first is what we want.
// Shrinking works on the structure (fewer parts, simpler choices), which gives small
// counterexamples.
#pragma once
#include <rapidcheck.h>

#include <cmath>
#include <limits>
#include <ostream>
#include <vector>

#include "default_scene.hpp"  // support::uv_sphere
#include "kdtrav/kdtrav.hpp"
#include "properties.hpp"
#include "scenes.hpp"
#include "testkit/describe.hpp"
#include "testkit/rays.hpp"
#include "testkit/scenes.hpp"

namespace kdtrav {
// How RapidCheck prints counterexamples: as the C++ reproducer.
inline void showValue(const Triangle& t, std::ostream& os) { os << testkit::describe(t); }
inline void showValue(const Ray& r, std::ostream& os) { os << testkit::describe(r); }
}  // namespace kdtrav

namespace kdtrav::verify::gen {

namespace g = rc::gen;

inline constexpr float kInf = std::numeric_limits<float>::infinity();

// A value k / 4 with |k| <= 8: the dyadic grid every scene is built on.
inline rc::Gen<float> grid_value() {
    return g::map(g::resize(100, g::inRange(-8, 9)), [](int k) { return static_cast<float>(k) * 0.25f; });
}

inline rc::Gen<Vec3> grid_point() {
    return g::apply([](float x, float y, float z) { return Vec3{x, y, z}; }, grid_value(), grid_value(), grid_value());
}

// A scene scale: mostly 1, sometimes tiny or huge (powers of two keep the grid exact).
inline rc::Gen<float> scene_scale() {
    return g::weightedOneOf<float>(
        {{6, g::just(1.0f)}, {1, g::element(0x1p-100f, 0x1p-60f, 0x1p-20f, 0x1p20f, 0x1p60f, 0x1p96f)}});
}

// A vector of lo..hi-1 elements (RapidCheck's container takes a fixed count).
template <class T>
rc::Gen<std::vector<T>> vector_of(std::size_t lo, std::size_t hi, rc::Gen<T> element) {
    return g::mapcat(g::inRange<std::size_t>(lo, hi),
                     [element](std::size_t n) { return g::container<std::vector<T>>(n, element); });
}

inline Triangle scaled(Triangle t, float s) { return {t.v0 * s, t.v1 * s, t.v2 * s}; }

// One triangle: general, axis-aligned (flat in one axis), or degenerate.
inline rc::Gen<Triangle> triangle() {
    auto general = g::apply(
        [](Vec3 a, Vec3 b, Vec3 c) {
            return Triangle{a, b, c};
        },
        grid_point(), grid_point(), grid_point());
    auto axis_aligned = g::apply(
        [](Triangle t, int axis) {
            t.v1[axis] = t.v0[axis];
            t.v2[axis] = t.v0[axis];
            return t;
        },
        general, g::inRange(0, 3));
    auto degenerate = g::apply(
        [](Vec3 a, Vec3 b, int how) {
            if (how == 0) return Triangle{a, a, a};
            if (how == 1) return Triangle{a, b, a};
            return Triangle{a, b, a + (b - a) * 0.5f};  // collinear, exact on the grid
        },
        grid_point(), grid_point(), g::inRange(0, 3));
    return g::weightedOneOf<Triangle>({{4, general}, {3, axis_aligned}, {1, degenerate}});
}

// A group of triangles added to a scene.
inline rc::Gen<std::vector<Triangle>> part() {
    auto single = g::map(triangle(), [](Triangle t) { return std::vector<Triangle>{t}; });
    auto box = g::apply(
        [](Vec3 a, Vec3 b) {
            return testkit::closed_box(min(a, b), max(a, b));  // may be flat: a flat closed box
        },
        grid_point(), grid_point());
    // Coplanar stack: several triangles in one axis plane.
    auto stack = g::apply(
        [](std::vector<Triangle> ts, int axis, float plane) {
            for (auto& t : ts) t.v0[axis] = t.v1[axis] = t.v2[axis] = plane;
            return ts;
        },
        vector_of<Triangle>(2, 5, triangle()), g::inRange(0, 3), grid_value());
    return g::weightedOneOf<std::vector<Triangle>>({{5, single}, {1, box}, {2, stack}});
}

// A scene: a few parts, some triangles duplicated, scaled. At most ~40 triangles so the
// exact brute-force checks stay cheap.
inline rc::Gen<std::vector<Triangle>> scene() {
    return g::apply(
        [](std::vector<std::vector<Triangle>> parts, std::vector<std::size_t> duplicates, float scale) {
            std::vector<Triangle> out;
            for (auto& p : parts) out.insert(out.end(), p.begin(), p.end());
            if (out.empty()) out.push_back({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
            const std::size_t n = out.size();
            for (const std::size_t d : duplicates) out.push_back(out[d % n]);
            for (auto& t : out) t = scaled(t, scale);
            return out;
        },
        vector_of<std::vector<Triangle>>(1, 5, part()), vector_of<std::size_t>(0, 3, g::inRange<std::size_t>(0, 64)),
        scene_scale());
}

// A scene far from the origin: scene() moved by 2^e (e from 10 to 40) along some axes, so
// that the grid's coincidences survive only partly the rounding of the sums (vertices,
// split planes and origins a few ulps apart, cells thinner than their coordinates' ulp).
inline rc::Gen<std::vector<Triangle>> far_scene() {
    return g::apply(
        [](std::vector<Triangle> s, int e, int axes, bool negative) {
            Vec3 offset{};
            for (int a = 0; a < 3; ++a)
                if ((axes >> a) & 1) offset[a] = std::ldexp(negative ? -1.0f : 1.0f, e);
            for (auto& t : s) t = {t.v0 + offset, t.v1 + offset, t.v2 + offset};
            return s;
        },
        scene(), g::inRange(10, 41), g::inRange(1, 8), g::arbitrary<bool>());
}

// The largest vertex magnitude of a scene, for scaling rays to it.
inline float scale_of(const std::vector<Triangle>& s) {
    float m = 0;
    for (const auto& t : s)
        for (const Vec3* v : {&t.v0, &t.v1, &t.v2})
            for (int a = 0; a < 3; ++a) m = std::max(m, abs((*v)[a]));
    return m > 0 ? std::exp2(std::ceil(std::log2(m)) - 1) : 1.0f;  // power of two
}

// A point of the scene: a vertex, a grid point at the scene's scale, an edge midpoint,
// or a point with one coordinate on a vertex plane (origins on split planes).
inline rc::Gen<Vec3> scene_point(const std::vector<Triangle>& s) {
    const float k = scale_of(s);
    auto vertex = g::map(g::inRange<std::size_t>(0, 3 * s.size()), [s](std::size_t i) {
        const Triangle& t = s[i / 3];
        return i % 3 == 0 ? t.v0 : (i % 3 == 1 ? t.v1 : t.v2);
    });
    auto grid = g::map(grid_point(), [k](Vec3 p) { return p * (k * 0.5f); });
    auto midpoint = g::map(g::inRange<std::size_t>(0, 3 * s.size()), [s](std::size_t i) {
        const Triangle& t = s[i / 3];
        const Vec3 a = i % 3 == 0 ? t.v0 : (i % 3 == 1 ? t.v1 : t.v2);
        const Vec3 b = i % 3 == 0 ? t.v1 : (i % 3 == 1 ? t.v2 : t.v0);
        return (a + b) * 0.5f;
    });
    auto on_plane = g::apply(
        [](Vec3 v, Vec3 p, int axis) {
            p[axis] = v[axis];
            return p;
        },
        vertex, grid, g::inRange(0, 3));
    // Off-grid: a float perturbation of a scene point, so split distances round.
    auto jittered = g::apply(
        [k](Vec3 p, int dx, int dy, int dz) {
            return Vec3{p[0] + k * static_cast<float>(dx) * 0x1p-13f, p[1] + k * static_cast<float>(dy) * 0x1p-11f,
                        p[2] + k * static_cast<float>(dz) * 0x1p-17f};
        },
        grid, g::resize(100, g::inRange(-1000, 1001)), g::resize(100, g::inRange(-1000, 1001)),
        g::resize(100, g::inRange(-1000, 1001)));
    return g::weightedOneOf<Vec3>({{3, vertex}, {3, grid}, {1, midpoint}, {2, on_plane}, {2, jittered}});
}

// A direction component: 0, -0, small dyadics, odd integers (whose reciprocals round),
// and magnitudes outside the trusted range of 1/d.
// `extreme_weight` 0 leaves out magnitudes below 2^-20 and above 2^30.
inline rc::Gen<float> direction_component(int extreme_weight = 1) {
    auto common = g::weightedOneOf<float>(
        {{3, g::element(0.0f, -0.0f)},
         {4, g::element(1.0f, -1.0f, 0.5f, -0.5f, 2.0f, -2.0f)},
         {2, g::map(g::resize(100, g::inRange(-9, 10)), [](int k) { return static_cast<float>(2 * k + 1) / 3.0f; })},
         {1, g::element(0x1p-20f, -0x1p-20f, 0x1p30f)}});
    if (extreme_weight == 0) return common;
    return g::weightedOneOf<float>(
        {{9, common},
         {extreme_weight, g::element(0x1p-110f, -0x1p-110f, 0x1p110f, 0x1p-60f, -0x1p-40f, 1e-30f, 1e30f)}});
}

inline Vec3 nonzero(Vec3 d) { return d == Vec3{} ? Vec3{1, 0, 0} : d; }

// A ray through the scene, biased to coincidences. Some aim at scene points (through
// vertices and along edges); tmin and tmax sometimes sit on a plane through a vertex.
inline rc::Gen<Ray> ray(const std::vector<Triangle>& s) {
    auto free_dir = g::map(g::apply(
                               [](float x, float y, float z) {
                                   return Vec3{x, y, z};
                               },
                               direction_component(), direction_component(), direction_component()),
                           nonzero);
    auto axis_dir = g::apply(
        [](int axis, bool neg, bool z1, bool z2) {
            Vec3 d{z1 ? -0.0f : 0.0f, z2 ? -0.0f : 0.0f, z1 != z2 ? -0.0f : 0.0f};
            d[axis] = neg ? -1.0f : 1.0f;
            return d;
        },
        g::inRange(0, 3), g::arbitrary<bool>(), g::arbitrary<bool>(), g::arbitrary<bool>());
    auto o = scene_point(s);
    auto aimed = g::apply(
        [](Vec3 org, Vec3 target) {
            return std::pair{org, nonzero(target - org)};
        },
        o, scene_point(s));
    auto free = g::apply(
        [](Vec3 org, Vec3 d) {
            return std::pair{org, d};
        },
        o, g::weightedOneOf<Vec3>({{3, free_dir}, {1, axis_dir}}));
    auto od = g::weightedOneOf<std::pair<Vec3, Vec3>>({{1, free}, {1, aimed}});
    // Interval ends: 0 / inf, or the computed distance to the plane of a scene point.
    auto bound = g::weightedOneOf<int>({{4, g::just(-1)}, {1, g::inRange(0, 3)}});
    return g::apply(
        [](std::pair<Vec3, Vec3> od, int lo_axis, int hi_axis, Vec3 p_lo, Vec3 p_hi) {
            Ray r{od.first, od.second, 0.0f, kInf};
            auto plane_t = [&](int axis, Vec3 p) {
                if (r.dir[axis] == 0.0f) return -1.0f;
                return (p[axis] - r.org[axis]) / r.dir[axis];
            };
            if (lo_axis >= 0) {
                const float t = plane_t(lo_axis, p_lo);
                if (t >= 0.0f && t < kInf) r.tmin = t;
            }
            if (hi_axis >= 0) {
                const float t = plane_t(hi_axis, p_hi);
                if (t >= r.tmin && t < kInf) r.tmax = t;
            }
            return r;
        },
        od, bound, bound, scene_point(s), scene_point(s));
}

// Malformed rays: a generated ray with one of the test kit's malformations (NaN and inf
// components, zero directions of either sign, tmin > tmax, negative or NaN tmin, NaN tmax).
inline rc::Gen<Ray> bad_ray(const std::vector<Triangle>& s) {
    return g::apply([](Ray r, std::size_t kind) { return testkit::malformed(r, kind); }, ray(s),
                    g::inRange<std::size_t>(0, testkit::kMalformations));
}

// A closed mesh for W: a box or a tessellated sphere, sometimes far from the origin,
// with a ray from a point strictly inside it (checked exactly by the property).
struct ClosedCase {
    std::vector<Triangle> mesh;
    Vec3 inside;
};

// `extreme` selects magnitudes beyond 2^60 and below 2^-60 (the contract covers
// 2^-100 .. 2^100); otherwise centres and sizes stay within 2^-30 .. 2^33.
inline rc::Gen<ClosedCase> closed_case(bool extreme = false) {
    auto center = extreme ? g::element(Vec3{3e20f, 0, 0}, Vec3{1e25f, -1e25f, 1e25f}, Vec3{1e-25f, 0, 0})
                          : g::element(Vec3{0, 0, 0}, Vec3{1000, -3000, 70000}, Vec3{1e6f, 1e6f, -1e6f},
                                       Vec3{0.1f, 0.2f, 0.3f}, Vec3{-5e9f, 2e9f, 1e9f});
    // Radius = scale * max(|centre|, 1) / 2^8: every vertex stays below 2^100.
    auto radius_scale = extreme ? g::element(1.0f, 0x1p-60f, 0x1p10f) : g::element(1.0f, 0x1p-20f, 0x1p10f);
    auto sphere = g::apply(
        [](Vec3 c, int slices, int stacks, int fx, int fy, int fz, float rscale) {
            const float r = rscale * std::max({abs(c[0]), abs(c[1]), abs(c[2]), 1.0f}) * 0x1p-8f;
            const Vec3 in{c[0] + r * static_cast<float>(fx) * 0.004f, c[1] + r * static_cast<float>(fy) * 0.004f,
                          c[2] + r * static_cast<float>(fz) * 0.004f};
            return ClosedCase{support::uv_sphere(c, r, slices, stacks), in};
        },
        center, g::inRange(3, 24), g::inRange(2, 16), g::resize(100, g::inRange(-100, 101)),
        g::resize(100, g::inRange(-100, 101)), g::resize(100, g::inRange(-100, 101)), radius_scale);
    auto box_scale = extreme ? g::element(0x1p-100f, 0x1p-70f, 0x1p64f, 0x1p96f) : g::element(1.0f, 0x1p-30f, 0x1p30f);
    auto box = g::apply(
        [](Vec3 a, Vec3 b, Vec3 frac, float scale) {
            const Vec3 lo = min(a, b) * scale, hi = (max(a, b) + Vec3{0.25f, 0.25f, 0.25f}) * scale;
            Vec3 in;
            for (int k = 0; k < 3; ++k) in[k] = lo[k] + (hi[k] - lo[k]) * (0.5f + 0.4f * frac[k] / 2.0f);
            return ClosedCase{testkit::closed_box(lo, hi), in};
        },
        grid_point(), grid_point(), grid_point(), box_scale);
    return g::weightedOneOf<ClosedCase>({{3, sphere}, {1, box}});
}

}  // namespace kdtrav::verify::gen

namespace rc {
template <>
struct Arbitrary<kdtrav::Vec3> {
    static Gen<kdtrav::Vec3> arbitrary() { return kdtrav::verify::gen::grid_point(); }
};
}  // namespace rc

namespace kdtrav {
inline void showValue(const Vec3& v, std::ostream& os) { os << "{" << v[0] << ", " << v[1] << ", " << v[2] << "}"; }
namespace verify::gen {
inline void showValue(const ClosedCase& c, std::ostream& os) {
    os << c.mesh.size() << "-triangle closed mesh, inside point {" << c.inside[0] << ", " << c.inside[1] << ", "
       << c.inside[2] << "}";
}
}  // namespace verify::gen
}  // namespace kdtrav
