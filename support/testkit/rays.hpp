// SPDX-License-Identifier: Apache-2.0
// Ray sets: the hazards of kd-tree traversal for the tests and the verifier, and the
// plain sets the tool and the bench measure (pinhole primary rays, uniform random rays).
//
// Every generator returns well-formed rays (is_well_formed) except the malformed ones,
// and is a pure function of its Rng's seed. The hazard generators lean on what breaks
// traversals (docs/contract.md, "Where these bite"): zero and -0 direction components,
// origins on split planes and rays lying in them, rays through vertices and along edges,
// and ray intervals ending exactly at cell boundaries.
#pragma once
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "camera.hpp"
#include "kdtrav/tree.hpp"
#include "kdtrav/triangle.hpp"
#include "testkit/rng.hpp"
#include "testkit/trees.hpp"

namespace kdtrav::testkit {

// Origins in the scene box enlarged by half its size, random directions; about a third
// of the rays get one or two zero components (+0 or -0), a third tmin > 0, a third a
// finite tmax.
std::vector<Ray> random_rays(Rng& rng, const Box& bounds, std::size_t count);

// Directions +-e_axis (the other components +0 or -0), origins on the dyadic grid and on
// vertex coordinates.
std::vector<Ray> axis_aligned_rays(Rng& rng, const Box& bounds, std::span<const Triangle> triangles, std::size_t count);

// Rays from random origins aimed at random interior points of triangles (most of them
// hit something).
std::vector<Ray> aimed_rays(Rng& rng, const Box& bounds, std::span<const Triangle> triangles, std::size_t count);

// Rays aimed exactly at vertices and edge midpoints from random and grid origins.
std::vector<Ray> vertex_rays(Rng& rng, const Box& bounds, std::span<const Triangle> triangles, std::size_t count);

// Rays lying on the line of a triangle edge, starting half an edge before it.
std::vector<Ray> edge_rays(Rng& rng, std::span<const Triangle> triangles, std::size_t count);

// Origins exactly on the split plane of an inner node of the tree, inside the node's
// cell; half of them with dir[axis] = +0 or -0, i.e. lying in the plane.
std::vector<Ray> split_plane_rays(Rng& rng, const TreeView& tree, std::size_t count);
// The same rays from the tree's inner_cells(), computed once by a caller that makes many
// sets (computing them costs a pass over every node).
std::vector<Ray> split_plane_rays(Rng& rng, const TreeView& tree, std::span<const NodeCell> inner, std::size_t count);

// Random rays whose tmin or tmax is the computed distance to a split plane or cell face
// (the library's own formula and the correctly rounded quotient, plus or minus an ulp).
std::vector<Ray> cell_boundary_rays(Rng& rng, const TreeView& tree, std::size_t count);

// All of the above but edge_rays, in proportions suitable for comparing variants with
// brute force.
std::vector<Ray> mixed_rays(std::uint32_t seed, const TreeView& tree, std::span<const Triangle> triangles,
                            std::size_t count);

// `rays` with one direction component of every third ray replaced by a value outside the
// fast range (tiny, subnormal, huge: 1e-30, -3e-39, 2^-149, 1e30, -2e35 in turn), whose
// split distances take RayPrecomputed's division.
std::vector<Ray> with_odd_direction_components(std::vector<Ray> rays);

// Ways of making a ray malformed: NaN and infinite origin and direction components, the
// zero direction (with +0 and -0), tmin > tmax, negative or NaN tmin, NaN tmax.
inline constexpr std::size_t kMalformations = 31;
// The ray with malformation `kind` (mod kMalformations) applied: never well-formed.
Ray malformed(Ray ray, std::size_t kind);
// Every malformation, applied to one ordinary ray.
std::vector<Ray> malformed_rays();

// The benchmark's random rays: origins uniform in the box, directions uniform on the
// unit sphere, tmin 0, tmax +inf.
std::vector<Ray> uniform_rays(const Box& box, std::size_t count, std::uint64_t seed);

// One pinhole ray per pixel, row-major, top row first (support/camera.hpp).
std::vector<Ray> primary_rays(const support::Camera& camera);

}  // namespace kdtrav::testkit
