// SPDX-License-Identifier: Apache-2.0
// The default scene: a room (floor and three walls) with spheres, a torus, boxes and a
// coplanar stack, about 136k triangles. Each part is chosen for a case that breaks
// kd-tree traversals:
//   - floor and walls are fine grids exactly on x = 0, y = 0, z = 0 and x = 60, with
//     vertices on a 0.5 lattice: flat cells, rays lying in split planes, rays through
//     vertices and along edges;
//   - spheres and the torus are closed meshes whose shared edges share vertex indices, so
//     the two triangles of an edge see bit-identical endpoints (watertightness, W);
//   - a box lies on the floor and another against the x = 0 wall: coplanar overlaps;
//   - a thin slab, a pillar, and a stack of coplanar and duplicated triangles.
// Deterministic: no random numbers; the few sin/cos calls run once on the host, in
// double, and are rounded to float once.
#include "default_scene.hpp"

#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <numbers>
#include <utility>

namespace kdtrav::support {
namespace {

using Index = std::uint32_t;

Vec3 to_float(double x, double y, double z) {
    return {static_cast<float>(x), static_cast<float>(y), static_cast<float>(z)};
}

// One object as an indexed triangle mesh, so triangles sharing an edge share the vertex
// entries (and therefore the exact floats) of that edge.
struct Part {
    std::vector<Vec3> vertices;
    std::vector<std::array<Index, 3>> triangles;

    Index add(Vec3 v) {
        vertices.push_back(v);
        return static_cast<Index>(vertices.size() - 1);
    }
    void triangle(Index a, Index b, Index c) { triangles.push_back({a, b, c}); }
    // Quad a-b-c-d in counter-clockwise order, split along the diagonal a-c.
    void quad(Index a, Index b, Index c, Index d) {
        triangle(a, b, c);
        triangle(a, c, d);
    }
    void append_to(std::vector<Triangle>& out) const {
        for (const auto& t : triangles) out.push_back({vertices[t[0]], vertices[t[1]], vertices[t[2]]});
    }
};

// An axis-aligned box divided into cells[a] equal steps along each axis. Its faces are
// grids; a coordinate on a grid line is computed by one formula from (axis, step), so
// the faces meeting at a box edge produce identical floats there.
struct Lattice {
    std::array<double, 3> lo, hi;
    std::array<int, 3> cells;

    double coordinate(int axis, int step) const {
        if (step == cells[axis]) return hi[axis];  // exactly hi, whatever the rounding of the step
        return lo[axis] + (hi[axis] - lo[axis]) * step / cells[axis];
    }
};

// The face of `box` at its lo or hi side of `axis`, facing out of the box (or into it
// when `inward`, for the room). With u = axis+1 and v = axis+2 (mod 3), the quad
// (i,j), (i+1,j), (i+1,j+1), (i,j+1) faces +axis because e_u x e_v = e_axis.
Part lattice_face(const Lattice& box, int axis, bool hi_side, bool inward) {
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    const int nu = box.cells[u], nv = box.cells[v];
    Part part;
    for (int j = 0; j <= nv; ++j) {
        for (int i = 0; i <= nu; ++i) {
            std::array<double, 3> p{};
            p[axis] = hi_side ? box.hi[axis] : box.lo[axis];
            p[u] = box.coordinate(u, i);
            p[v] = box.coordinate(v, j);
            part.add(to_float(p[0], p[1], p[2]));
        }
    }
    const bool flip = hi_side == inward;  // the lo side faces -axis outward
    const auto at = [nu](int i, int j) { return static_cast<Index>(j * (nu + 1) + i); };
    for (int j = 0; j < nv; ++j) {
        for (int i = 0; i < nu; ++i) {
            if (flip)
                part.quad(at(i, j), at(i, j + 1), at(i + 1, j + 1), at(i + 1, j));
            else
                part.quad(at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
        }
    }
    return part;
}

void add_box(const Lattice& box, std::vector<Triangle>& out) {
    for (int axis = 0; axis < 3; ++axis) {
        lattice_face(box, axis, false, false).append_to(out);
        lattice_face(box, axis, true, false).append_to(out);
    }
}

// A latitude-longitude sphere: `stacks` bands from pole to pole (y axis), `slices`
// around. The seam reuses the first column by index (j mod slices), so no vertex is
// duplicated and the mesh is closed. Triangles face outward.
Part uv_sphere_part(std::array<double, 3> c, double r, int slices, int stacks) {
    Part part;
    const Index north = part.add(to_float(c[0], c[1] + r, c[2]));
    for (int i = 1; i < stacks; ++i) {
        const double theta = std::numbers::pi * i / stacks;
        for (int j = 0; j < slices; ++j) {
            const double phi = 2.0 * std::numbers::pi * j / slices;
            part.add(to_float(c[0] + r * std::sin(theta) * std::cos(phi), c[1] + r * std::cos(theta),
                              c[2] + r * std::sin(theta) * std::sin(phi)));
        }
    }
    const Index south = part.add(to_float(c[0], c[1] - r, c[2]));
    const auto ring = [slices](int i, int j) { return static_cast<Index>(1 + (i - 1) * slices + j % slices); };
    for (int j = 0; j < slices; ++j) {
        part.triangle(north, ring(1, j + 1), ring(1, j));
        for (int i = 1; i + 1 < stacks; ++i) part.quad(ring(i, j), ring(i, j + 1), ring(i + 1, j + 1), ring(i + 1, j));
        part.triangle(south, ring(stacks - 1, j), ring(stacks - 1, j + 1));
    }
    return part;
}

// A geodesic sphere: the octahedron subdivided `levels` times (each triangle into four
// at its edge midpoints), points pushed to the sphere. Midpoints are cached per edge so
// the two triangles of an edge share them. Its six octahedron vertices lie exactly on
// the axis lines through the center, unlike the UV spheres' seam vertices.
class GeodesicSphere {
public:
    Part build(std::array<double, 3> c, double r, int levels) {
        constexpr double kAxes[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
        for (const auto& a : kAxes) unit_.push_back({a[0], a[1], a[2]});
        // The eight faces, one per octant, each ordered to face outward.
        for (Index x : {0u, 1u})
            for (Index y : {2u, 3u})
                for (Index z : {4u, 5u}) {
                    const bool odd = (x + y + z) % 2 == 1;  // an odd number of negative axes flips the order
                    faces_.push_back(odd ? std::array<Index, 3>{x, z, y} : std::array<Index, 3>{x, y, z});
                }
        for (int level = 0; level < levels; ++level) subdivide();
        Part part;
        for (const auto& u : unit_) part.add(to_float(c[0] + r * u[0], c[1] + r * u[1], c[2] + r * u[2]));
        part.triangles = faces_;
        return part;
    }

private:
    Index midpoint(Index a, Index b) {
        const std::pair<Index, Index> key = a < b ? std::pair{a, b} : std::pair{b, a};  // edges are unordered
        const auto found = cache_.find(key);
        if (found != cache_.end()) return found->second;
        std::array<double, 3> m{};
        for (int k = 0; k < 3; ++k) m[k] = unit_[a][k] + unit_[b][k];
        const double length = std::sqrt(m[0] * m[0] + m[1] * m[1] + m[2] * m[2]);
        for (double& x : m) x /= length;
        unit_.push_back(m);
        const auto index = static_cast<Index>(unit_.size() - 1);
        cache_.emplace(key, index);
        return index;
    }

    void subdivide() {
        std::vector<std::array<Index, 3>> next;
        next.reserve(faces_.size() * 4);
        for (const auto& f : faces_) {
            const Index ab = midpoint(f[0], f[1]), bc = midpoint(f[1], f[2]), ca = midpoint(f[2], f[0]);
            next.push_back({f[0], ab, ca});
            next.push_back({ab, f[1], bc});
            next.push_back({ca, bc, f[2]});
            next.push_back({ab, bc, ca});
        }
        faces_ = std::move(next);
        cache_.clear();  // every edge of the old level has been split
    }

    std::vector<std::array<double, 3>> unit_;
    std::vector<std::array<Index, 3>> faces_;
    std::map<std::pair<Index, Index>, Index> cache_;
};

// A torus around the vertical axis through c; both angles wrap by index (mod n), so it
// is closed. Major radius R, minor radius r.
Part torus(std::array<double, 3> c, double R, double r, int around, int tube) {
    Part part;
    for (int i = 0; i < around; ++i) {
        const double phi = 2.0 * std::numbers::pi * i / around;
        for (int j = 0; j < tube; ++j) {
            const double theta = 2.0 * std::numbers::pi * j / tube;
            const double d = R + r * std::cos(theta);
            part.add(to_float(c[0] + d * std::cos(phi), c[1] + r * std::sin(theta), c[2] + d * std::sin(phi)));
        }
    }
    const auto at = [around, tube](int i, int j) { return static_cast<Index>((i % around) * tube + j % tube); };
    for (int i = 0; i < around; ++i)
        for (int j = 0; j < tube; ++j) part.quad(at(i, j), at(i, j + 1), at(i + 1, j + 1), at(i + 1, j));
    return part;
}

// Triangles all exactly in the plane y = 18 (every vertex has y == 18.0f), overlapping
// each other around one center, plus exact duplicates of the first one: ties in t
// between different primitives, broken by the primitive id.
void add_coplanar_stack(std::vector<Triangle>& out) {
    constexpr double kY = 18.0, kCx = 40.0, kCz = 25.0;
    const auto corner = [&](double angle, double scale) {
        return to_float(kCx + scale * std::cos(angle), kY, kCz + scale * std::sin(angle));
    };
    for (int k = 0; k < 16; ++k) {
        for (int s = 1; s <= 4; ++s) {
            const double a = 2.0 * std::numbers::pi * k / 16;
            out.push_back({corner(a, s), corner(a + 2.1, s), corner(a + 4.2, s)});
        }
    }
    const Triangle first = out[out.size() - 64];
    for (int k = 0; k < 8; ++k) out.push_back(first);
}

// The room is the box [0,60] x [0,30] x [0,60] seen from inside, without its ceiling and
// its z = 60 wall (open towards a camera there), in cells of 0.5.
void add_room(std::vector<Triangle>& out) {
    const Lattice room{{0.0, 0.0, 0.0}, {60.0, 30.0, 60.0}, {120, 60, 120}};
    lattice_face(room, 1, false, true).append_to(out);  // floor, y = 0
    lattice_face(room, 0, false, true).append_to(out);  // wall x = 0
    lattice_face(room, 0, true, true).append_to(out);   // wall x = 60
    lattice_face(room, 2, false, true).append_to(out);  // wall z = 0
}

void add_boxes(std::vector<Triangle>& out) {
    add_box({{22.25, 0.0, 48.25}, {26.25, 4.0, 52.25}, {8, 8, 8}}, out);   // on the floor: bottom face in y = 0
    add_box({{0.0, 0.0, 24.25}, {3.0, 6.0, 30.25}, {4, 8, 8}}, out);       // against the x = 0 wall
    add_box({{52.0, 0.0, 50.0}, {54.0, 24.0, 52.0}, {4, 24, 4}}, out);     // a pillar
    add_box({{5.0, 15.0, 5.0}, {15.0, 15.0625, 10.0}, {20, 1, 10}}, out);  // a thin slab in the air
}

}  // namespace

Mesh default_scene() {
    Mesh mesh;
    mesh.name = "default";
    std::vector<Triangle>& out = mesh.triangles;
    out.reserve(140000);
    add_room(out);
    uv_sphere_part({30.0, 10.0, 30.0}, 8.0, 128, 96).append_to(out);
    uv_sphere_part({12.0, 5.0, 45.0}, 4.5, 64, 48).append_to(out);
    uv_sphere_part({48.0, 6.0, 14.0}, 5.0, 64, 48).append_to(out);
    uv_sphere_part({45.25, 3.0, 45.75}, 0.75, 32, 16).append_to(out);
    uv_sphere_part({20.0, 22.0, 15.0}, 3.0, 48, 32).append_to(out);
    GeodesicSphere().build({14.0, 6.0, 16.0}, 5.0, 5).append_to(out);
    torus({44.0, 12.0, 40.0}, 5.0, 1.5, 128, 48).append_to(out);
    add_boxes(out);
    add_coplanar_stack(out);
    return mesh;
}

MeshLoadResult load_mesh_or_default(const std::string& path) {
    if (!path.empty() && path != kDefaultSceneArgument) return load_mesh(path);
    MeshLoadResult r;
    r.mesh = default_scene();
    r.ok = true;
    return r;
}

std::vector<Triangle> uv_sphere(Vec3 center, float radius, int slices, int stacks) {
    std::vector<Triangle> out;
    uv_sphere_part({center[0], center[1], center[2]}, radius, slices, stacks).append_to(out);
    return out;
}

}  // namespace kdtrav::support
