// SPDX-License-Identifier: Apache-2.0
#include "testkit/scenes.hpp"

#include <algorithm>
#include <cmath>

#include "testkit/rng.hpp"

namespace kdtrav::testkit {
namespace {

Box cube(float extent) { return {{-extent, -extent, -extent}, {extent, extent, extent}}; }

Vec3 clamped(Vec3 p, float extent) {
    for (int a = 0; a < 3; ++a) p[a] = std::clamp(p[a], -extent, extent);
    return p;
}

// The quad a-b-c-d as two triangles sharing the diagonal a-c.
void add_quad(std::vector<Triangle>& out, Vec3 a, Vec3 b, Vec3 c, Vec3 d) {
    out.push_back({a, b, c});
    out.push_back({a, c, d});
}

void add_box(std::vector<Triangle>& out, Vec3 lo, Vec3 hi) {
    const float x0 = lo[0], y0 = lo[1], z0 = lo[2], x1 = hi[0], y1 = hi[1], z1 = hi[2];
    add_quad(out, {x0, y0, z0}, {x0, y1, z0}, {x1, y1, z0}, {x1, y0, z0});  // z = z0
    add_quad(out, {x0, y0, z1}, {x1, y0, z1}, {x1, y1, z1}, {x0, y1, z1});  // z = z1
    add_quad(out, {x0, y0, z0}, {x1, y0, z0}, {x1, y0, z1}, {x0, y0, z1});  // y = y0
    add_quad(out, {x0, y1, z0}, {x0, y1, z1}, {x1, y1, z1}, {x1, y1, z0});  // y = y1
    add_quad(out, {x0, y0, z0}, {x0, y0, z1}, {x0, y1, z1}, {x0, y1, z0});  // x = x0
    add_quad(out, {x1, y0, z0}, {x1, y1, z0}, {x1, y1, z1}, {x1, y0, z1});  // x = x1
}

}  // namespace

std::vector<Triangle> random_soup(std::uint32_t seed, std::size_t count, float extent, float max_size) {
    Rng rng(seed);
    std::vector<Triangle> out;
    out.reserve(count);
    for (std::size_t i = 0; i < count; ++i) {
        if (rng.below(10) == 0) {  // a large one, straddling many splits
            const Vec3 a = rng.point_in(cube(extent)), b = rng.point_in(cube(extent));
            out.push_back({a, b, rng.point_in(cube(extent))});
            continue;
        }
        const Vec3 c = rng.point_in(cube(extent));
        const float s = rng.uniform(0.05f, 1.0f) * max_size;
        Triangle t;
        for (Vec3* v : {&t.v0, &t.v1, &t.v2}) {
            const float dx = rng.uniform(-s, s), dy = rng.uniform(-s, s);
            *v = clamped(c + Vec3{dx, dy, rng.uniform(-s, s)}, extent);
        }
        out.push_back(t);
    }
    return out;
}

std::vector<Triangle> closed_box(Vec3 lo, Vec3 hi) {
    std::vector<Triangle> out;
    add_box(out, lo, hi);
    return out;
}

std::vector<Triangle> box_scene(std::uint32_t seed, std::size_t boxes, int extent) {
    Rng rng(seed);
    std::vector<Triangle> out;
    out.reserve(12 * boxes);
    for (std::size_t i = 0; i < boxes; ++i) {
        Vec3 lo, hi;
        for (int a = 0; a < 3; ++a) {
            lo[a] = rng.grid(-extent, extent - 1, 4);
            hi[a] = std::min(lo[a] + rng.grid(1, 12, 1) * 0.25f, static_cast<float>(extent));
        }
        // Now and then a box that shares a face plane with the previous one.
        if (i > 0 && rng.chance(30)) {
            const Triangle& prev = out[out.size() - 12];
            const int a = rng.between(0, 2);
            const float plane = prev.v0[a];
            lo[a] = plane;
            hi[a] = plane + 0.25f * static_cast<float>(rng.between(1, 8));
        }
        add_box(out, lo, hi);
    }
    return out;
}

std::vector<Triangle> coplanar_stack(std::uint32_t seed, std::size_t layers, std::size_t per_layer) {
    Rng rng(seed);
    std::vector<Triangle> out;
    for (std::size_t k = 0; k < layers; ++k) {
        const float z = 0.5f * static_cast<float>(k);
        for (std::size_t i = 0; i < per_layer; ++i) {
            if (i > 0 && rng.chance(20)) {  // an exact duplicate
                out.push_back(out.back());
                continue;
            }
            Triangle t;
            for (Vec3* v : {&t.v0, &t.v1, &t.v2}) {
                const float x = rng.grid(-4, 4, 4);
                *v = {x, rng.grid(-4, 4, 4), z};
            }
            out.push_back(t);
        }
    }
    // A few walls crossing every layer, so that rays along z have something to hit too.
    const float top = 0.5f * static_cast<float>(layers);
    for (std::size_t i = 0; i < layers / 2 + 1; ++i) {
        const float x = rng.grid(-4, 4, 4);
        out.push_back({{x, -3.0f, -0.5f}, {x, 3.0f, -0.5f}, {x, 0.0f, top}});
    }
    return out;
}

std::vector<Triangle> flat_scene(std::uint32_t seed, std::size_t count) {
    Rng rng(seed);
    std::vector<Triangle> out;
    out.reserve(count);
    for (std::size_t i = 0; i < count; ++i) {
        Triangle t;
        const bool on_grid = rng.chance(50);
        const float cx = rng.uniform(-4.0f, 4.0f), cy = rng.uniform(-4.0f, 4.0f);
        for (Vec3* v : {&t.v0, &t.v1, &t.v2}) {
            float x, y;
            if (on_grid) {
                x = rng.grid(-4, 4, 2);
                y = rng.grid(-4, 4, 2);
            } else {
                x = cx + rng.uniform(-1.0f, 1.0f);
                y = cy + rng.uniform(-1.0f, 1.0f);
            }
            *v = {x, y, 0.0f};
        }
        out.push_back(t);
    }
    return out;
}

std::vector<Triangle> dyadic_grid_scene(std::uint32_t seed, std::size_t count, int extent, int denominator) {
    Rng rng(seed);
    std::vector<Triangle> out;
    out.reserve(count);
    const float step = 1.0f / static_cast<float>(denominator);
    const float limit = static_cast<float>(extent);
    auto grid = [&] { return rng.grid(-extent, extent, denominator); };
    auto nudged = [&](float x, int lo, int hi) {
        return std::clamp(x + step * static_cast<float>(rng.between(lo, hi)), -limit, limit);
    };
    for (std::size_t i = 0; i < count; ++i) {
        const float cx = grid(), cy = grid();
        const Vec3 c{cx, cy, grid()};
        auto near = [&] {
            Vec3 p;
            for (int a = 0; a < 3; ++a) p[a] = nudged(c[a], -4, 4);
            return p;
        };
        const Vec3 v1 = near();
        Triangle t{c, v1, near()};
        switch (rng.below(4)) {
            case 0: {  // axis-aligned: all three vertices share one coordinate
                const int a = rng.between(0, 2);
                t.v1[a] = t.v2[a] = c[a];
                break;
            }
            case 1: {  // a right triangle along grid lines
                const int a = rng.between(0, 2), b = (a + 1) % 3;
                t.v1 = c;
                t.v2 = c;
                t.v1[a] = nudged(c[a], 1, 6);
                t.v2[b] = std::clamp(c[b] - step * static_cast<float>(rng.between(1, 6)), -limit, limit);
                break;
            }
            default: break;
        }
        out.push_back(t);
    }
    return out;
}

std::vector<Triangle> degenerate_scene(std::uint32_t seed, std::size_t count) {
    Rng rng(seed);
    std::vector<Triangle> out;
    out.reserve(count);
    auto grid_point = [&](int lo, int hi) {
        const float x = rng.grid(lo, hi, 8), y = rng.grid(lo, hi, 8);
        return Vec3{x, y, rng.grid(lo, hi, 8)};
    };
    for (std::size_t i = 0; i < count; ++i) {
        const Vec3 a = grid_point(-4, 4);
        const Vec3 step = grid_point(-1, 1);
        switch (i % 7) {
            case 0:  // ordinary
                out.push_back({a, a + step, a + Vec3{step[1], step[2], step[0]} + Vec3{0.25f, 0.0f, 0.0f}});
                break;
            case 1:  // a point
                out.push_back({a, a, a});
                break;
            case 2:  // collinear, exactly (dyadic steps)
                out.push_back({a, a + step, a + step * 2.0f});
                break;
            case 3:  // two equal vertices: a segment
                out.push_back({a, a + step, a});
                break;
            case 4:  // an exact duplicate of a previous triangle
                out.push_back(out[rng.below(static_cast<std::uint32_t>(out.size()))]);
                break;
            case 5: {  // an axis-aligned sliver, 2^-20 wide
                const Vec3 b = a + Vec3{1.0f, 0.0f, 0.0f};
                out.push_back({a, b, a + Vec3{0.5f, 0x1p-20f, 0.0f}});
                break;
            }
            default: {  // a random non-dyadic triangle
                const Vec3 p = rng.point_in(cube(4)), q = rng.point_in(cube(4));
                out.push_back({p, q, rng.point_in(cube(4))});
                break;
            }
        }
    }
    return out;
}

std::vector<Triangle> closed_sphere(int n, float radius, Vec3 center) {
    // Lattice coordinates run over -n, -n + 2, ..., n; the cube's faces are at +-n.
    auto vertex_at = [&](int i, int j, int k) {
        const double x = i, y = j, z = k, len = std::sqrt(x * x + y * y + z * z);
        const double p[3] = {x / len, y / len, z / len};
        Vec3 v;
        for (int a = 0; a < 3; ++a)
            v[a] = static_cast<float>(static_cast<double>(center[a]) + p[a] * static_cast<double>(radius));
        return v;
    };
    std::vector<Triangle> out;
    for (int axis = 0; axis < 3; ++axis)
        for (int side : {-n, n})
            for (int a = -n; a < n; a += 2)
                for (int b = -n; b < n; b += 2) {
                    auto at = [&](int u, int w) {
                        int c[3];
                        c[axis] = side;
                        c[(axis + 1) % 3] = u;
                        c[(axis + 2) % 3] = w;
                        return vertex_at(c[0], c[1], c[2]);
                    };
                    add_quad(out, at(a, b), at(a + 2, b), at(a + 2, b + 2), at(a, b + 2));
                }
    return out;
}

std::vector<Triangle> scaled_to(std::vector<Triangle> triangles, float magnitude) {
    float m = 0.0f;
    for (const Triangle& t : triangles)
        for (const Vec3& v : {t.v0, t.v1, t.v2})
            for (int a = 0; a < 3; ++a) m = std::max(m, std::abs(v[a]));
    if (!(m > 0.0f)) return triangles;
    // A power of two, rounded down so that no coordinate exceeds magnitude: exact scaling.
    const int e = static_cast<int>(std::floor(std::log2(static_cast<double>(magnitude) / m)));
    for (Triangle& t : triangles)
        for (Vec3* v : {&t.v0, &t.v1, &t.v2})
            for (int a = 0; a < 3; ++a) (*v)[a] = std::ldexp((*v)[a], e);
    return triangles;
}

std::vector<Triangle> translated(std::vector<Triangle> triangles, Vec3 offset) {
    for (Triangle& t : triangles)
        for (Vec3* v : {&t.v0, &t.v1, &t.v2}) *v = *v + offset;
    return triangles;
}

std::vector<NamedScene> standard_scenes() {
    std::vector<NamedScene> s;
    s.push_back({"soup_1", random_soup(1, 1)});
    s.push_back({"soup_2", random_soup(2, 2)});
    s.push_back({"soup_17", random_soup(3, 17)});
    s.push_back({"soup_250", random_soup(4, 250)});
    s.push_back({"soup_dense_500", random_soup(5, 500, 3.0f, 1.5f)});
    s.push_back({"boxes_25", box_scene(6, 25)});
    s.push_back({"coplanar_stack", coplanar_stack(7, 6, 30)});
    s.push_back({"flat_z0", flat_scene(8, 150)});
    s.push_back({"dyadic_200", dyadic_grid_scene(9, 200)});
    s.push_back({"dyadic_coarse", dyadic_grid_scene(10, 120, 2, 2)});
    s.push_back({"degenerate", degenerate_scene(11, 140)});
    s.push_back({"huge_1e30", scaled_to(random_soup(12, 120), 1e30f)});
    s.push_back({"tiny_1e-30", scaled_to(dyadic_grid_scene(13, 120), 1e-30f)});
    s.push_back({"big_boxes_2^40", scaled_to(box_scene(14, 12), 0x1p40f)});
    s.push_back({"small_soup_2^-40", scaled_to(random_soup(15, 120), 0x1p-40f)});
    // Far from the origin: coordinates near 2^20, where the float grid is 1/8.
    s.push_back({"boxes_far_from_origin", translated(box_scene(16, 12), {0x1p20f, -0x1p20f, 0x1p19f})});
    return s;
}

}  // namespace kdtrav::testkit
