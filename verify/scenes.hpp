// SPDX-License-Identifier: Apache-2.0
// Scenes the verification suite adds to the test kit's (testkit/scenes.hpp): the exact
// inside test of closed meshes for W, and the fixed edge-case scenes of the exhaustive
// check. All deterministic, all on dyadic grids.
#pragma once
#include <vector>

#include "kdtrav/triangle.hpp"
#include "testkit/scenes.hpp"

namespace kdtrav::verify {

// Exact: p lies strictly on the inner side of every face plane of the closed,
// consistently oriented mesh (either orientation). Such a p sees every face with a
// positive solid angle, so the mesh's winding number around p is at least 1: p is
// inside, and every ray from p must cross the surface.
bool strictly_inside(const std::vector<Triangle>& closed_mesh, Vec3 p);

// The fixed edge-case scenes of the exhaustive check. Every vertex coordinate is in
// {-1, -1/2, 0, 1/2, 1}, so split planes fall where the enumerated rays start, end
// and cross: flat cells, rays inside split planes, through vertices and along edges.
std::vector<testkit::NamedScene> edge_case_scenes();

}  // namespace kdtrav::verify
