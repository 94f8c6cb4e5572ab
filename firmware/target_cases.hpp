// SPDX-License-Identifier: Apache-2.0
// The deterministic scene, rays and digests of the on-target test, shared by the
// target image (target_test.cpp) and the host program that computes the golden digests
// (host_digest.cpp). Both run exactly this code, so equal digests mean the library gave
// the same bits on x86-64 and on the Cortex-M (docs/contract.md, determinism).
//
// Everything here is computed with + - * / and sqrt, which IEEE 754 rounds correctly on
// both machines; no libm function whose last bit differs between glibc and newlib (sin,
// cos, pow ...) is used. Integers drive the pseudo-random parts.
#pragma once
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <span>

#include "kdtrav/kdtrav.hpp"

namespace fw {

using kdtrav::Hit;
using kdtrav::Ray;
using kdtrav::TreeView;
using kdtrav::Triangle;
using kdtrav::Vec3;

inline constexpr std::size_t kMaxTriangles = 512;
inline constexpr std::size_t kMaxRays = 1024;
// Static build arena and auxiliary-data arena of the test image (checked at run time
// against required_bytes() and each variant's aux_bytes()).
inline constexpr std::size_t kArenaBytes = 192 * 1024;
inline constexpr std::size_t kAuxBytes = 256 * 1024;

// ---------------------------------------------------------------------------------------
// Digests: 64-bit FNV-1a over little-endian 32-bit words.

class Digest {
public:
    constexpr void add(std::uint32_t word) {
        for (int i = 0; i < 4; ++i) {
            state_ ^= (word >> (8 * i)) & 0xFFu;
            state_ *= 0x100000001B3ull;
        }
    }
    constexpr void add(float f) { add(std::bit_cast<std::uint32_t>(f)); }
    constexpr void add(Vec3 v) {
        add(v[0]);
        add(v[1]);
        add(v[2]);
    }
    // A hit is its t, u, v bits and its primitive id (kNoHit on a miss, with t == tmax).
    constexpr void add(const Hit& h) {
        add(h.t);
        add(h.u);
        add(h.v);
        add(h.prim);
    }
    constexpr std::uint64_t value() const { return state_; }

private:
    std::uint64_t state_ = 0xCBF29CE484222325ull;
};

inline std::uint64_t tree_digest(const TreeView& tree) {
    Digest d;
    for (const kdtrav::Node& n : tree.nodes) {
        d.add(n.word0());
        d.add(n.word1());
    }
    for (std::uint32_t r : tree.references) d.add(r);
    d.add(tree.bounds.lo);
    d.add(tree.bounds.hi);
    d.add(tree.depth);
    return d.value();
}

inline std::uint64_t scene_digest(std::span<const Triangle> tris) {
    Digest d;
    for (const Triangle& t : tris) {
        d.add(t.v0);
        d.add(t.v1);
        d.add(t.v2);
    }
    return d.value();
}

inline std::uint64_t rays_digest(std::span<const Ray> rays) {
    Digest d;
    for (const Ray& r : rays) {
        d.add(r.org);
        d.add(r.dir);
        d.add(r.tmin);
        d.add(r.tmax);
    }
    return d.value();
}

// A deterministic integer sequence (Knuth's MMIX LCG) and exact float draws from it.
class Lcg {
public:
    explicit constexpr Lcg(std::uint64_t seed) : state_(seed) {}
    constexpr std::uint32_t next() {
        state_ = state_ * 6364136223846793005ull + 1442695040888963407ull;
        return static_cast<std::uint32_t>(state_ >> 32);
    }
    // A multiple of 2^-24 in [-1, 1): exact in float, no rounding anywhere.
    constexpr float symmetric() {
        return static_cast<float>(static_cast<std::int32_t>(next() >> 7) - (1 << 24)) * 0x1p-24f;
    }
    // A multiple of 2^-24 in [0, 1).
    constexpr float unit() { return static_cast<float>(next() >> 8) * 0x1p-24f; }

private:
    std::uint64_t state_;
};

// ---------------------------------------------------------------------------------------
// The scene: a grid floor, a box standing on it (its bottom face coplanar with the floor,
// its faces on the floor's grid planes), a tessellated sphere, and a few triangles made
// for ties and degeneracies. About 310 triangles; every coordinate except the sphere's is
// a small dyadic number, so rays through vertices and along edges are exact.

class TriangleSink {
public:
    explicit TriangleSink(std::span<Triangle> out) : out_(out) {}
    void add(Vec3 a, Vec3 b, Vec3 c) {
        if (count_ < out_.size()) out_[count_] = {a, b, c};
        ++count_;
    }
    // Two triangles a-b-c and a-c-d.
    void quad(Vec3 a, Vec3 b, Vec3 c, Vec3 d) {
        add(a, b, c);
        add(a, c, d);
    }
    std::size_t count() const { return count_; }
    bool overflowed() const { return count_ > out_.size(); }

private:
    std::span<Triangle> out_;
    std::size_t count_ = 0;
};

// Floor y = 0, x and z in [-4, 4], 8 x 8 unit cells with alternating diagonals.
inline void add_floor(TriangleSink& s) {
    for (int i = 0; i < 8; ++i)
        for (int k = 0; k < 8; ++k) {
            const float x0 = static_cast<float>(i - 4), x1 = x0 + 1.0f;
            const float z0 = static_cast<float>(k - 4), z1 = z0 + 1.0f;
            const Vec3 a{x0, 0.0f, z0}, b{x1, 0.0f, z0}, c{x1, 0.0f, z1}, d{x0, 0.0f, z1};
            if ((i + k) % 2 == 0)
                s.quad(a, b, c, d);
            else
                s.quad(b, c, d, a);
        }
}

// Axis-aligned box [lo, hi], each face split into 2 x 2 quads (vertices at face centres
// and edge midpoints, where the axis rays of the inside cases land).
inline void add_box(TriangleSink& s, Vec3 lo, Vec3 hi) {
    const Vec3 mid{(lo[0] + hi[0]) * 0.5f, (lo[1] + hi[1]) * 0.5f, (lo[2] + hi[2]) * 0.5f};
    for (int axis = 0; axis < 3; ++axis) {
        const int u = (axis + 1) % 3, v = (axis + 2) % 3;
        const float us[3] = {lo[u], mid[u], hi[u]};
        const float vs[3] = {lo[v], mid[v], hi[v]};
        for (int side = 0; side < 2; ++side) {
            const float w = side ? hi[axis] : lo[axis];
            for (int i = 0; i < 2; ++i)
                for (int j = 0; j < 2; ++j) {
                    Vec3 p[4];
                    const int di[4] = {0, 1, 1, 0}, dj[4] = {0, 0, 1, 1};
                    for (int c = 0; c < 4; ++c) {
                        p[c][axis] = w;
                        p[c][u] = us[i + di[c]];
                        p[c][v] = vs[j + dj[c]];
                    }
                    if (side)
                        s.quad(p[0], p[1], p[2], p[3]);
                    else
                        s.quad(p[0], p[3], p[2], p[1]);
                }
        }
    }
}

// Octahedron subdivided twice (128 triangles), vertices pushed onto the sphere with an
// IEEE sqrt and divide (correctly rounded on both machines).
inline Vec3 on_sphere(Vec3 p, Vec3 centre, float radius) {
    const float len = std::sqrt(kdtrav::dot(p, p));
    const float k = radius / len;
    return {centre[0] + p[0] * k, centre[1] + p[1] * k, centre[2] + p[2] * k};
}

inline Vec3 midpoint(Vec3 a, Vec3 b) { return {(a[0] + b[0]) * 0.5f, (a[1] + b[1]) * 0.5f, (a[2] + b[2]) * 0.5f}; }

inline void add_sphere_face(TriangleSink& s, Vec3 a, Vec3 b, Vec3 c, int levels, Vec3 centre, float radius) {
    if (levels == 0) {
        s.add(on_sphere(a, centre, radius), on_sphere(b, centre, radius), on_sphere(c, centre, radius));
        return;
    }
    const Vec3 ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
    add_sphere_face(s, a, ab, ca, levels - 1, centre, radius);
    add_sphere_face(s, ab, b, bc, levels - 1, centre, radius);
    add_sphere_face(s, ca, bc, c, levels - 1, centre, radius);
    add_sphere_face(s, ab, bc, ca, levels - 1, centre, radius);
}

inline void add_sphere(TriangleSink& s, Vec3 centre, float radius) {
    const Vec3 px{1, 0, 0}, nx{-1, 0, 0}, py{0, 1, 0}, ny{0, -1, 0}, pz{0, 0, 1}, nz{0, 0, -1};
    const Vec3 faces[8][3] = {{px, py, pz}, {py, nx, pz}, {nx, ny, pz}, {ny, px, pz},
                              {py, px, nz}, {nx, py, nz}, {ny, nx, nz}, {px, ny, nz}};
    for (const auto& f : faces) add_sphere_face(s, f[0], f[1], f[2], 2, centre, radius);
}

inline constexpr Vec3 kBoxLo{-3.0f, 0.0f, -2.0f}, kBoxHi{-1.0f, 1.5f, 0.0f};
inline constexpr Vec3 kSphereCentre{1.5f, 1.0f, 1.0f};
inline constexpr float kSphereRadius = 0.875f;

// Fills `out` and returns the triangle count (0 if out is too small).
inline std::size_t make_scene(std::span<Triangle> out) {
    TriangleSink s(out);
    add_floor(s);
    add_box(s, kBoxLo, kBoxHi);
    add_sphere(s, kSphereCentre, kSphereRadius);
    // A copy of floor triangle 37: equal t on every ray through it, the smaller id wins.
    const Triangle floor37 = out.size() > 37 ? out[37] : Triangle{};
    s.add(floor37.v0, floor37.v1, floor37.v2);
    // Zero-area triangles (never hit), one lying in the floor's grid plane x = 1.
    s.add({1, 0.5f, -1}, {1, 1, -0.5f}, {1, 1.5f, 0});
    s.add({2, 2, 2}, {2, 2, 2}, {2, 2, 2});
    // A vertical wall on the grid plane x = 3 and a tilted one crossing split planes.
    s.quad({3, 0, -3}, {3, 0, -1}, {3, 2, -1}, {3, 2, -3});
    s.add({-3.5f, 0.25f, 2.0f}, {-0.5f, 2.5f, 3.0f}, {-2.0f, 0.25f, 3.5f});
    // A tiny triangle and a sliver.
    s.add({0.5f, 2.0f, 0.5f}, {0.5009765625f, 2.0f, 0.5f}, {0.5f, 2.0009765625f, 0.5f});
    s.add({-4, 0.75f, 3.75f}, {4, 0.75f, 3.75f}, {4, 0.7509765625f, 3.75f});
    return s.overflowed() ? 0 : s.count();
}

// ---------------------------------------------------------------------------------------
// The rays. Several groups aim at the places where traversal is fragile (docs/contract.md,
// "Where these bite"): zero and -0 direction components, origins exactly on split planes (taken
// from the built tree, which is the same bits on both machines), rays lying in a plane,
// segment ends on surfaces, origins inside closed meshes, untrusted magnitudes and
// malformed rays. Returns the ray count (0 if out is too small).

class RaySink {
public:
    explicit RaySink(std::span<Ray> out) : out_(out) {}
    void add(Vec3 org, Vec3 dir, float tmin = 0.0f, float tmax = std::numeric_limits<float>::infinity()) {
        if (count_ < out_.size()) out_[count_] = {org, dir, tmin, tmax};
        ++count_;
    }
    std::size_t count() const { return count_; }
    bool overflowed() const { return count_ > out_.size(); }

private:
    std::span<Ray> out_;
    std::size_t count_ = 0;
};

inline std::size_t make_rays(const TreeView& tree, std::span<Ray> out) {
    constexpr float inf = std::numeric_limits<float>::infinity();
    constexpr float nan = std::numeric_limits<float>::quiet_NaN();
    RaySink s(out);

    // A. A pinhole camera, 24 x 16 rays through a window on the plane z = 0.
    const Vec3 eye{0.25f, 3.0f, 7.5f};
    for (int j = 0; j < 16; ++j)
        for (int i = 0; i < 24; ++i) {
            const Vec3 target{-4.0f + 8.0f * (static_cast<float>(i) + 0.5f) / 24.0f,
                              -0.5f + 3.5f * (static_cast<float>(j) + 0.5f) / 16.0f, 0.0f};
            s.add(eye, target - eye);
        }

    // B. Straight down onto every floor vertex (and box and wall vertices above them),
    //    the four sign combinations of the zero x and z components in turn.
    const float zeros[4][2] = {{0.0f, 0.0f}, {-0.0f, 0.0f}, {0.0f, -0.0f}, {-0.0f, -0.0f}};
    int n = 0;
    for (int i = -4; i <= 4; ++i)
        for (int k = -4; k <= 4; ++k, ++n) {
            const float* z = zeros[n % 4];
            s.add({static_cast<float>(i), 2.5f, static_cast<float>(k)}, {z[0], -1.0f, z[1]});
            // and through cell centres, diagonals and half-grid lines
            s.add({static_cast<float>(i) + 0.5f, 2.5f, static_cast<float>(k) + 0.25f * static_cast<float>(n % 3)},
                  {z[1], -2.0f, z[0]});
        }

    // C. Origins exactly on split planes of the first inner nodes, the direction's
    //    component along the split axis +0, -0, tiny (2^-20) or ordinary in turn.
    Lcg lcg(20240611);
    std::size_t planes = 0;
    const Vec3 lo = tree.bounds.lo, hi = tree.bounds.hi;
    for (std::uint32_t index = 0; index < tree.nodes.size() && planes < 120; ++index) {
        const kdtrav::Node node = tree.nodes[index];
        if (node.is_leaf()) continue;
        Vec3 org, dir;
        for (int a = 0; a < 3; ++a) {
            org[a] = lo[a] + (hi[a] - lo[a]) * lcg.unit();
            dir[a] = lcg.symmetric();
        }
        const int axis = node.axis();
        org[axis] = node.split();
        const float along[4] = {0.0f, -0.0f, 0x1p-20f, lcg.symmetric()};
        dir[axis] = along[planes % 4];
        if (dir[0] == 0.0f && dir[1] == 0.0f && dir[2] == 0.0f) dir[(axis + 1) % 3] = 1.0f;
        s.add(org, dir);
        ++planes;
    }

    // D. Rays lying in the floor plane (y = +0 and y = -0 origins, dir.y = +-0), along
    //    grid lines, diagonals and off the grid; they can only hit the box and walls.
    for (int k = 0; k < 12; ++k) {
        const float z = -3.0f + 0.5f * static_cast<float>(k);
        const float y = k % 2 ? -0.0f : 0.0f;
        const float dy = k % 3 ? 0.0f : -0.0f;
        s.add({-5.0f, y, z}, {1.0f, dy, 0.0f});
        s.add({5.0f, y, z}, {-1.0f, dy, k % 4 ? 0.25f : -0.0f});
    }

    // E. Segments from the eye to floor vertices: tmax == 1 ends exactly on the floor
    //    (closed interval), tmax just below stops short, tmin > 0 skips near geometry.
    for (int i = -3; i <= 3; i += 2)
        for (int k = -3; k <= 3; k += 2) {
            const Vec3 target{static_cast<float>(i), 0.0f, static_cast<float>(k)};
            s.add(eye, target - eye, 0.0f, 1.0f);
            s.add(eye, target - eye, 0.0f, 0.99999994f);
            s.add(eye, target - eye, 0.5f, inf);
        }

    // F. From inside the closed box and sphere, along the axes (through the box's face
    //    centres and the sphere's octahedron vertices) and diagonals: watertightness.
    const Vec3 box_mid = midpoint(kBoxLo, kBoxHi);
    for (int a = 0; a < 3; ++a)
        for (float sign : {1.0f, -1.0f}) {
            Vec3 d{0.0f, 0.0f, 0.0f};
            d[a] = sign;
            s.add(box_mid, d);
            s.add(kSphereCentre, d);
        }
    for (int c = 0; c < 8; ++c) {
        const Vec3 d{c & 1 ? 1.0f : -1.0f, c & 2 ? 1.0f : -1.0f, c & 4 ? 1.0f : -1.0f};
        s.add(box_mid, d);
        s.add(kSphereCentre, d);
    }

    // G. Large and untrusted magnitudes: a far origin, an origin beyond 2^100 on one
    //    axis, direction components too tiny to invert (2^-110, a subnormal).
    s.add({1.0e6f, 5.0f, -3.0e5f}, {-1.0e6f, -4.0f, 3.0e5f});
    s.add({1.0e31f, 1.0f, 0.5f}, {-1.0f, 0.0f, 0.0f});
    s.add({0.5f, 3.0f, 0.25f}, {0x1p-110f, -1.0f, 0.0f});
    s.add({1.25f, 3.0f, -0.75f}, {1.0e-45f, -1.0f, -1.0e-45f});
    s.add({-6.0f, 0.75f, 1.0f}, {1.0f, 0x1p-30f, 0.0f});

    // H. Malformed rays: every variant answers a miss at tmax.
    s.add({0, 1, 0}, {0.0f, 0.0f, 0.0f});
    s.add({0, 1, 0}, {-0.0f, 0.0f, -0.0f});
    s.add({nan, 1, 0}, {0, -1, 0});
    s.add({0, 1, 0}, {0, -inf, 0});
    s.add({0, 1, 0}, {0, -1, 0}, 2.0f, 1.0f);
    s.add({0, 1, 0}, {0, -1, 0}, -1.0f, inf);
    s.add({0, 1, 0}, {0, -1, 0}, 0.0f, nan);
    return s.overflowed() ? 0 : s.count();
}

// ---------------------------------------------------------------------------------------
// The reference answer: every triangle, the same float test and tie-break as the
// library (D, docs/contract.md), written here independently of the registry.
inline Hit reference_hit(std::span<const Triangle> tris, const Ray& ray) {
    Hit best = kdtrav::detail::initial_hit(ray);
    if (!kdtrav::is_well_formed(ray)) return best;
    auto test = kdtrav::TriangleIntersector(tris).for_ray(ray);
    for (std::uint32_t prim = 0; prim < tris.size(); ++prim) test(prim, ray.tmin, best);
    return best;
}

// Equal answers: the same t, u and v bits (so +0 differs from -0) and the same primitive.
constexpr bool same_bits(const Hit& a, const Hit& b) {
    return std::bit_cast<std::uint32_t>(a.t) == std::bit_cast<std::uint32_t>(b.t) &&
           std::bit_cast<std::uint32_t>(a.u) == std::bit_cast<std::uint32_t>(b.u) &&
           std::bit_cast<std::uint32_t>(a.v) == std::bit_cast<std::uint32_t>(b.v) && a.prim == b.prim;
}

// One query with one variant, not inlined: the variant's code then has a symbol of its
// own in the image, which docs/firmware.md's size and stack tables report.
template <class V, kdtrav::Query Q>
[[gnu::noinline]] Hit trace_one(const typename V::Data& data, std::span<const Triangle> tris, const Ray& ray) {
    kdtrav::NullObserver observer;
    return kdtrav::trace<V, Q>(data, tris, ray, observer);
}

struct VariantRun {
    const char* name = "";
    kdtrav::Status status = kdtrav::Status::ok;  // of prepare()
    std::size_t aux_bytes = 0;
    std::uint64_t closest_digest = 0;  // over the closest-hit answers
    std::uint64_t any_digest = 0;      // over the any-hit answers
};

// Prepares variant V in `aux` and traces every ray as a closest-hit and an any-hit
// query, digesting the answers; on_answer(ray_index, closest, any) sees each pair.
// A variant needing more than aux.size() bytes reports Status::arena_too_small.
template <class V, class OnAnswer>
VariantRun run_variant(const TreeView& tree, std::span<const Triangle> tris, std::span<const Ray> rays,
                       std::span<std::byte> aux, OnAnswer&& on_answer) {
    VariantRun run;
    run.name = V::name;
    run.aux_bytes = V::aux_bytes(tree);
    if (run.aux_bytes > aux.size()) {
        run.status = kdtrav::Status::arena_too_small;
        return run;
    }
    typename V::Data data{};
    run.status = V::prepare(tree, aux.first(run.aux_bytes), data);
    if (run.status != kdtrav::Status::ok) return run;
    Digest closest, any;
    for (std::size_t i = 0; i < rays.size(); ++i) {
        const Hit c = trace_one<V, kdtrav::Query::closest_hit>(data, tris, rays[i]);
        const Hit a = trace_one<V, kdtrav::Query::any_hit>(data, tris, rays[i]);
        closest.add(c);
        any.add(a);
        on_answer(i, c, a);
    }
    run.closest_digest = closest.value();
    run.any_digest = any.value();
    return run;
}

// What the host computed, as the generated golden_digest.hpp lists it.
struct GoldenVariant {
    const char* name;
    std::uint64_t closest_digest;
    std::uint64_t any_digest;
};

}  // namespace fw
