// SPDX-License-Identifier: Apache-2.0
#include "testkit/rays.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "testkit/trees.hpp"

namespace kdtrav::testkit {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// The box a ray generator draws origins from: the scene box enlarged by half its size on
// each side, with a floor on the size so that flat and point scenes get a real volume.
Box enlarged(const Box& bounds) {
    float size = 0.0f;
    for (int a = 0; a < 3; ++a) size = std::max(size, bounds.extent(a));
    if (!(size > 0.0f)) size = std::max(1.0f, std::abs(bounds.lo[0]) + std::abs(bounds.lo[1]));
    Box b = bounds;
    for (int a = 0; a < 3; ++a) {
        b.lo[a] -= 0.5f * size;
        b.hi[a] += 0.5f * size;
    }
    return b;
}

float diagonal(const Box& box) {
    double s = 0.0;
    for (int a = 0; a < 3; ++a) s += static_cast<double>(box.extent(a)) * box.extent(a);
    return static_cast<float>(std::sqrt(s));
}

Vec3 random_direction(Rng& rng) {
    Vec3 d;
    do {
        for (int a = 0; a < 3; ++a) d[a] = rng.uniform(-1.0f, 1.0f);
    } while (d[0] == 0.0f && d[1] == 0.0f && d[2] == 0.0f);
    // Directions are not normalized; vary the magnitude by powers of two.
    const float scale = std::ldexp(1.0f, rng.between(-3, 3));
    return d * scale;
}

// Zeroes one or two components (with either sign), keeping the direction nonzero.
Vec3 zero_some_components(Rng& rng, Vec3 d) {
    const int keep = rng.between(0, 2);
    const bool two = rng.chance(50);
    for (int a = 0; a < 3; ++a) {
        if (a == keep) continue;
        if (two || a == (keep + 1) % 3) d[a] = rng.signed_zero();
    }
    if (d[keep] == 0.0f) d[keep] = 1.0f;
    return d;
}

// Gives the ray a tmin > 0 and/or a finite tmax now and then.
void random_interval(Rng& rng, Ray& r, float scale) {
    r.tmin = 0.0f;
    r.tmax = kInf;
    if (rng.chance(30)) r.tmin = rng.uniform(0.0f, 0.5f) * scale;
    if (rng.chance(35)) r.tmax = r.tmin + rng.uniform(0.0f, 1.5f) * scale;
}

// A scale for ray parameters: the time a ray of this direction needs to cross the box.
float parameter_scale(const Box& box, Vec3 dir) {
    float m = 0.0f;
    for (int a = 0; a < 3; ++a) m = std::max(m, std::abs(dir[a]));
    const float s = diagonal(box) / m;
    return std::isfinite(s) && s > 0.0f ? s : 1.0f;
}

Vec3 vertex(const Triangle& t, int i) { return i == 0 ? t.v0 : (i == 1 ? t.v1 : t.v2); }

const Triangle& pick(Rng& rng, std::span<const Triangle> triangles) {
    return triangles[rng.below(static_cast<std::uint32_t>(triangles.size()))];
}

// `count` rays from make(), in order.
template <class MakeRay>
std::vector<Ray> generate(std::size_t count, MakeRay&& make) {
    std::vector<Ray> out;
    out.reserve(count);
    for (std::size_t i = 0; i < count; ++i) out.push_back(make());
    return out;
}

}  // namespace

std::vector<Ray> random_rays(Rng& rng, const Box& bounds, std::size_t count) {
    const Box box = enlarged(bounds);
    return generate(count, [&] {
        Ray r;
        r.org = rng.point_in(box);
        r.dir = random_direction(rng);
        if (rng.chance(33)) r.dir = zero_some_components(rng, r.dir);
        random_interval(rng, r, parameter_scale(box, r.dir));
        return r;
    });
}

std::vector<Ray> aimed_rays(Rng& rng, const Box& bounds, std::span<const Triangle> triangles, std::size_t count) {
    if (triangles.empty()) return random_rays(rng, bounds, count);
    const Box box = enlarged(bounds);
    return generate(count, [&] {
        const Triangle& t = pick(rng, triangles);
        float b1 = rng.unit(), b2 = rng.unit();
        if (b1 + b2 > 1.0f) {
            b1 = 1.0f - b1;
            b2 = 1.0f - b2;
        }
        const Vec3 target = t.v0 + (t.v1 - t.v0) * b1 + (t.v2 - t.v0) * b2;
        Ray r;
        r.org = rng.point_in(box);
        r.dir = target - r.org;
        if (r.dir == Vec3{}) r.dir = random_direction(rng);
        if (rng.chance(15)) random_interval(rng, r, 1.0f);  // the target is at t ~ 1
        return r;
    });
}

std::vector<Ray> axis_aligned_rays(Rng& rng, const Box& bounds, std::span<const Triangle> triangles,
                                   std::size_t count) {
    const Box box = enlarged(bounds);
    return generate(count, [&] {
        const int axis = rng.between(0, 2);
        Ray r;
        for (int a = 0; a < 3; ++a) r.dir[a] = rng.signed_zero();
        r.dir[axis] = (rng.chance(50) ? 1.0f : -1.0f) * std::ldexp(1.0f, rng.between(-2, 2));
        // The two other coordinates: a vertex's (so the ray runs through vertices and
        // along edges of axis-aligned triangles) or a random one.
        const bool from_vertex = !triangles.empty() && rng.chance(60);
        if (from_vertex) {
            const int k = rng.between(0, 2);  // before the triangle: see vertex_rays
            r.org = vertex(pick(rng, triangles), k);
        } else {
            r.org = rng.point_in(box);
        }
        // Along the axis: outside the box, before the entry, or anywhere inside.
        if (rng.chance(50))
            r.org[axis] = r.dir[axis] > 0.0f ? box.lo[axis] : box.hi[axis];
        else
            r.org[axis] = rng.uniform(box.lo[axis], box.hi[axis]);
        if (rng.chance(25)) random_interval(rng, r, parameter_scale(box, r.dir));
        return r;
    });
}

std::vector<Ray> vertex_rays(Rng& rng, const Box& bounds, std::span<const Triangle> triangles, std::size_t count) {
    if (triangles.empty()) return random_rays(rng, bounds, count);
    const Box box = enlarged(bounds);
    return generate(count, [&] {
        const Triangle& t = pick(rng, triangles);
        const int k = rng.between(0, 2);
        Vec3 target = vertex(t, k);
        if (rng.chance(40)) target = (vertex(t, k) + vertex(t, (k + 1) % 3)) * 0.5f;  // an edge midpoint
        Ray r;
        switch (rng.below(3)) {
            case 0: {  // from a vertex of another triangle: exact on grid scenes
                // The corner is drawn before the triangle, the order g++ gave these sets
                // when both draws were arguments of one call; the tests are tuned on them.
                const int corner = rng.between(0, 2);
                r.org = vertex(pick(rng, triangles), corner);
                break;
            }
            case 1:  // starting at the target itself, in a random direction
                r.org = target;
                break;
            default: r.org = rng.point_in(box); break;
        }
        r.dir = target - r.org;
        if (r.dir == Vec3{}) r.dir = random_direction(rng);
        if (rng.chance(30)) r.dir = zero_some_components(rng, r.dir);
        return r;
    });
}

std::vector<Ray> edge_rays(Rng& rng, std::span<const Triangle> triangles, std::size_t count) {
    if (triangles.empty()) return {};
    return generate(count, [&] {
        const Triangle& t = pick(rng, triangles);
        const int k = rng.between(0, 2);
        const Vec3 a = vertex(t, k), e = vertex(t, (k + 1) % 3) - a;
        return Ray{a - e * 0.5f, e == Vec3{} ? Vec3{0, 0, 1} : e, 0.0f, kInf};
    });
}

std::vector<Ray> split_plane_rays(Rng& rng, const TreeView& tree, std::size_t count) {
    return split_plane_rays(rng, tree, inner_cells(tree), count);
}

std::vector<Ray> split_plane_rays(Rng& rng, const TreeView& tree, std::span<const NodeCell> inner, std::size_t count) {
    if (inner.empty()) return random_rays(rng, tree.bounds, count);
    const Box box = enlarged(tree.bounds);
    return generate(count, [&] {
        const NodeCell& c = inner[rng.below(static_cast<std::uint32_t>(inner.size()))];
        const Node& n = tree.nodes[c.index];
        const int axis = n.axis();
        Ray r;
        // Inside the node's cell (sometimes on its faces), or anywhere on the plane.
        r.org = rng.chance(75) ? rng.point_in(c.cell) : rng.point_in(box);
        for (int a = 0; a < 3; ++a)
            if (a != axis && rng.chance(15)) r.org[a] = rng.chance(50) ? c.cell.lo[a] : c.cell.hi[a];
        r.org[axis] = n.split();
        r.dir = random_direction(rng);
        if (rng.chance(50)) r.dir[axis] = rng.signed_zero();  // the ray lies in the plane
        if (rng.chance(20)) r.dir = zero_some_components(rng, r.dir);
        if (r.dir == Vec3{}) r.dir[(axis + 1) % 3] = 1.0f;
        if (rng.chance(25)) random_interval(rng, r, parameter_scale(box, r.dir));
        return r;
    });
}

std::vector<Ray> cell_boundary_rays(Rng& rng, const TreeView& tree, std::size_t count) {
    const std::vector<NodeCell> cells = node_cells(tree);
    if (cells.empty()) return random_rays(rng, tree.bounds, count);
    const Box box = enlarged(tree.bounds);
    std::vector<Ray> out;
    out.reserve(count);
    for (std::size_t attempt = 0; out.size() < count && attempt < 100 * count; ++attempt) {
        const NodeCell& c = cells[rng.below(static_cast<std::uint32_t>(cells.size()))];
        const Node& n = tree.nodes[c.index];
        // A plane bounding or splitting the cell.
        int axis = rng.between(0, 2);
        float plane = rng.chance(50) ? c.cell.lo[axis] : c.cell.hi[axis];
        if (!n.is_leaf() && rng.chance(60)) {
            axis = n.axis();
            plane = n.split();
        }
        Ray r;
        r.org = rng.point_in(box);
        Vec3 target = rng.point_in(c.cell);
        target[axis] = plane;
        r.dir = target - r.org;
        if (r.dir[axis] == 0.0f) continue;
        if (rng.chance(20)) {  // also zero another component
            const int b = (axis + rng.between(1, 2)) % 3;
            r.dir[b] = rng.signed_zero();
        }
        // The distance as the library computes it, and as the rounded quotient.
        const RayPrecomputed pre(r);
        float t = rng.chance(50) ? pre.distance_to_plane(axis, plane) : (plane - r.org[axis]) / r.dir[axis];
        const int ulps = rng.between(-1, 1);
        if (ulps < 0) t = std::nextafter(t, -kInf);
        if (ulps > 0) t = std::nextafter(t, kInf);
        if (!(t >= 0.0f) || !std::isfinite(t)) continue;
        switch (rng.below(3)) {
            case 0:  // the interval ends at the plane
                r.tmin = rng.chance(50) ? 0.0f : t * rng.unit();
                r.tmax = t;
                break;
            case 1:  // the interval starts at the plane
                r.tmin = t;
                r.tmax = rng.chance(50) ? kInf : t * 2.0f;
                break;
            default:  // the interval is the single point on the plane
                r.tmin = t;
                r.tmax = t;
                break;
        }
        out.push_back(r);
    }
    return out;
}

std::vector<Ray> with_odd_direction_components(std::vector<Ray> rays) {
    const float odd[] = {1e-30f, -3e-39f, 0x1p-149f, 1e30f, -2e35f};
    for (std::size_t i = 0; i < rays.size(); i += 3) rays[i].dir[static_cast<int>(i % 3)] = odd[i % 5];
    return rays;
}

std::vector<Ray> mixed_rays(std::uint32_t seed, const TreeView& tree, std::span<const Triangle> triangles,
                            std::size_t count) {
    Rng rng(seed);
    const Box& bounds = tree.bounds;
    std::vector<Ray> out;
    auto append = [&](std::vector<Ray> more) { out.insert(out.end(), more.begin(), more.end()); };
    append(random_rays(rng, bounds, count * 20 / 100));
    append(aimed_rays(rng, bounds, triangles, count * 20 / 100));
    append(axis_aligned_rays(rng, bounds, triangles, count * 15 / 100));
    append(vertex_rays(rng, bounds, triangles, count * 15 / 100));
    append(split_plane_rays(rng, tree, count * 15 / 100));
    append(cell_boundary_rays(rng, tree, count - out.size()));
    while (out.size() < count) append(random_rays(rng, bounds, count - out.size()));
    return out;
}

Ray malformed(Ray r, std::size_t kind) {
    kind %= kMalformations;
    if (kind < 18) {  // per axis: origin NaN, +inf, -inf, then the same for the direction
        const float bad[3] = {kNaN, kInf, -kInf};
        const int axis = static_cast<int>(kind / 6), k = static_cast<int>(kind % 6);
        (k < 3 ? r.org : r.dir)[axis] = bad[k % 3];
        return r;
    }
    auto with = [&](float tmin, float tmax) {
        r.tmin = tmin;
        r.tmax = tmax;
        return r;
    };
    switch (kind - 18) {
        case 0: r.dir = {0.0f, 0.0f, 0.0f}; return r;
        case 1: r.dir = {-0.0f, 0.0f, -0.0f}; return r;
        case 2: r.dir = {-0.0f, -0.0f, -0.0f}; return with(r.tmin, 10.0f);
        case 3: return with(2.0f, 1.0f);  // tmin > tmax
        case 4: return with(std::nextafter(1.0f, 2.0f), 1.0f);
        case 5: return with(kInf, 1.0f);
        case 6: return with(-1.0f, r.tmax);       // negative tmin
        case 7: return with(-0x1p-149f, r.tmax);  // the smallest negative tmin
        case 8: return with(-kInf, r.tmax);
        case 9: return with(kNaN, r.tmax);
        case 10: return with(r.tmin, kNaN);
        case 11: return with(kNaN, kNaN);
        default: return with(0.0f, -1.0f);
    }
}

std::vector<Ray> malformed_rays() {
    const Ray ordinary{{0.5f, 0.25f, -0.125f}, {1.0f, -0.5f, 0.25f}, 0.0f, kInf};
    std::vector<Ray> out;
    for (std::size_t kind = 0; kind < kMalformations; ++kind) out.push_back(malformed(ordinary, kind));
    return out;
}

std::vector<Ray> uniform_rays(const Box& box, std::size_t count, std::uint64_t seed) {
    constexpr double kTwoPi = 6.28318530717958647692;
    Rng rng(seed);
    std::vector<Ray> rays(count);
    for (Ray& r : rays) {
        for (int a = 0; a < 3; ++a) {
            const double lo = box.lo[a], hi = box.hi[a];
            const float o = static_cast<float>(lo + (hi - lo) * rng.unit_double());
            r.org[a] = std::min(o, box.hi[a]);  // rounding must not leave the box
        }
        // Uniform on the sphere (Archimedes): z uniform in [-1, 1], azimuth uniform.
        const double z = 1.0 - 2.0 * rng.unit_double();
        const double phi = kTwoPi * rng.unit_double();
        const double s = std::sqrt(1.0 - z * z);
        r.dir = {static_cast<float>(s * std::cos(phi)), static_cast<float>(s * std::sin(phi)), static_cast<float>(z)};
    }
    return rays;
}

std::vector<Ray> primary_rays(const support::Camera& camera) {
    std::vector<Ray> rays;
    rays.reserve(static_cast<std::size_t>(camera.width) * camera.height);
    for (int y = 0; y < camera.height; ++y)
        for (int x = 0; x < camera.width; ++x) rays.push_back(support::camera_ray(camera, x, y));
    return rays;
}

}  // namespace kdtrav::testkit
