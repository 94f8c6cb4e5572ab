// SPDX-License-Identifier: Apache-2.0
// Small deterministic scenes for tests, the verifier, the fuzzers' seeds and the bench.
//
// Every generator is a pure function of its seed (testkit::Rng) and leans on the
// coincidences that break kd-tree traversals (docs/contract.md, "Where these bite"):
// coordinates on a dyadic grid so split planes pass through vertices, axis-aligned and
// coplanar triangles (flat cells), degenerate and duplicated triangles, closed meshes
// whose neighbouring triangles share their vertices bit for bit, and scales from 2^-100
// to 2^100. Coordinates stay in [-extent, extent] unless said otherwise.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "kdtrav/triangle.hpp"

namespace kdtrav::testkit {

struct NamedScene {
    std::string name;
    std::vector<Triangle> triangles;
};

// Triangles with random vertices around random centres; sizes up to max_size, and one
// in ten spanning much of the scene (it straddles many splits).
std::vector<Triangle> random_soup(std::uint32_t seed, std::size_t count, float extent = 8.0f, float max_size = 2.0f);

// The 12 triangles of the surface of the closed box [lo, hi], facing outward; a flat
// box (lo[a] == hi[a]) is a closed flat mesh.
std::vector<Triangle> closed_box(Vec3 lo, Vec3 hi);

// Axis-aligned closed boxes with corners on a 1/4 grid, so that many box faces share
// planes and the builder makes flat cells on them.
std::vector<Triangle> box_scene(std::uint32_t seed, std::size_t boxes, int extent = 6);

// `layers` planes z = k/2, each holding `per_layer` triangles lying in it, some of them
// duplicated and overlapping.
std::vector<Triangle> coplanar_stack(std::uint32_t seed, std::size_t layers, std::size_t per_layer);

// Every triangle in the plane z = 0 (the whole scene box is flat).
std::vector<Triangle> flat_scene(std::uint32_t seed, std::size_t count);

// Vertices on the dyadic grid {k / denominator : |k| <= extent * denominator}, so that
// split planes coincide with vertex coordinates and rays through grid points pass
// exactly through vertices and edges.
std::vector<Triangle> dyadic_grid_scene(std::uint32_t seed, std::size_t count, int extent = 4, int denominator = 4);

// A mix of ordinary triangles, zero-area ones (three equal points, collinear points),
// exact duplicates and axis-aligned slivers.
std::vector<Triangle> degenerate_scene(std::uint32_t seed, std::size_t count);

// A closed, watertight mesh: the surface of a cube, each face subdivided into n x n
// quads (two triangles each), projected onto the sphere of `radius` around `center`.
// Every vertex is computed from its integer lattice point, so triangles sharing an edge
// share its vertices bit for bit. With n even, the rays from the centre along the axes
// pass exactly through vertices. (support::uv_sphere is the latitude-longitude kind.)
std::vector<Triangle> closed_sphere(int n, float radius, Vec3 center);

// The scene scaled so that its largest coordinate magnitude is at most `magnitude`, by a
// power of two, so that the scene's coincidences survive.
std::vector<Triangle> scaled_to(std::vector<Triangle> triangles, float magnitude);

// The scene moved by `offset` (far from the origin the float grid is coarse).
std::vector<Triangle> translated(std::vector<Triangle> triangles, Vec3 offset);

// The fixed list of scenes the builder and traversal tests run on.
std::vector<NamedScene> standard_scenes();

}  // namespace kdtrav::testkit
