// SPDX-License-Identifier: Apache-2.0
// A pinhole camera that frames a bounding box, used by the tool's `render`, `rays --kind
// primary` and `bench`, through the test kit's primary rays (testkit/rays.hpp), so all
// of them see the model the same way.
#pragma once
#include "kdtrav/box.hpp"
#include "kdtrav/ray.hpp"

namespace kdtrav::support {

struct Camera {
    Vec3 eye;
    Vec3 forward;  // unit view direction
    Vec3 right;    // half the image plane's width at distance 1 along forward
    Vec3 up;       // half the image plane's height at distance 1
    int width = 1, height = 1;
};

// Looks at the box's center from the front, a little from the right and above (+y is
// up, +z towards the viewer, as in the Stanford scans), with a 40 degree field of view
// on the image's shorter side, as close as it gets with the whole box in view.
Camera frame_box(const Box& box, int width, int height);

// The ray through the center of pixel (x, y), y = 0 the top row: unit direction,
// tmin 0, tmax +inf.
Ray camera_ray(const Camera& camera, int x, int y);

}  // namespace kdtrav::support
