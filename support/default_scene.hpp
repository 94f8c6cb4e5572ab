// SPDX-License-Identifier: Apache-2.0
// The built-in default scene: procedural, deterministic (no randomness that depends on
// the platform), at least 100k triangles, with what breaks ray tracers: large
// axis-aligned walls and floor (flat cells, rays in split planes), closed curved meshes
// (tessellated spheres and a torus, watertight with shared edges and vertices), and
// coplanar stacks.
#pragma once
#include "mesh.hpp"

namespace kdtrav::support {

Mesh default_scene();

// The mesh argument of a command line naming the default scene instead of a file.
inline constexpr const char* kDefaultSceneArgument = "@default";

// The default scene for kDefaultSceneArgument or an empty path, else load_mesh(path).
MeshLoadResult load_mesh_or_default(const std::string& path);

// A closed latitude-longitude sphere, as the default scene makes them: `stacks` bands
// from pole to pole (on the y axis), `slices` around (slices >= 3, stacks >= 2), every
// shared vertex computed once, so that neighbouring triangles share bit-identical
// vertices; outward-facing. Rounded to float, so only nearly convex.
std::vector<Triangle> uv_sphere(Vec3 center, float radius, int slices, int stacks);

}  // namespace kdtrav::support
