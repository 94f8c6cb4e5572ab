// SPDX-License-Identifier: Apache-2.0
#include "camera.hpp"

#include <algorithm>
#include <cmath>

namespace kdtrav::support {
namespace {

struct D3 {
    double x, y, z;
};
D3 operator+(D3 a, D3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
D3 operator*(D3 a, double s) { return {a.x * s, a.y * s, a.z * s}; }
D3 cross(D3 a, D3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
D3 normalized(D3 a) { return a * (1.0 / std::sqrt(a.x * a.x + a.y * a.y + a.z * a.z)); }
Vec3 to_vec(D3 a) { return {static_cast<float>(a.x), static_cast<float>(a.y), static_cast<float>(a.z)}; }

constexpr double kFieldOfViewDegrees = 40.0;
constexpr double kPi = 3.14159265358979323846;

}  // namespace

Camera frame_box(const Box& box, int width, int height) {
    const D3 lo{box.lo[0], box.lo[1], box.lo[2]}, hi{box.hi[0], box.hi[1], box.hi[2]};
    const D3 center = (lo + hi) * 0.5;

    const D3 to_eye = normalized({0.45, 0.35, 1.0});
    const D3 forward = to_eye * -1.0;
    const D3 right = normalized(cross(forward, {0.0, 1.0, 0.0}));
    const D3 up = cross(right, forward);

    const double tan_half = std::tan(kFieldOfViewDegrees * kPi / 360.0);
    const double aspect = static_cast<double>(width) / height;
    const double half_w = aspect >= 1.0 ? tan_half * aspect : tan_half;
    const double half_h = aspect >= 1.0 ? tan_half : tan_half / aspect;

    // The nearest distance from the center at which all eight box corners project into
    // the central 90% of the image: a corner at offset p (camera coordinates x, y, and z
    // along forward) is inside when |x| <= k * half_w * (distance + z), likewise for y.
    constexpr double kFill = 0.9;
    double distance = 0.0, extent = 0.0;
    for (int corner = 0; corner < 8; ++corner) {
        const D3 c{corner & 1 ? hi.x : lo.x, corner & 2 ? hi.y : lo.y, corner & 4 ? hi.z : lo.z};
        const D3 p = c + center * -1.0;
        const double x = p.x * right.x + p.y * right.y + p.z * right.z;
        const double y = p.x * up.x + p.y * up.y + p.z * up.z;
        const double z = p.x * forward.x + p.y * forward.y + p.z * forward.z;
        distance = std::max({distance, std::abs(x) / (kFill * half_w) - z, std::abs(y) / (kFill * half_h) - z});
        extent = std::max(extent, std::abs(z));
    }
    if (!(distance > extent)) distance = extent > 0.0 ? 2.0 * extent : 1.0;  // flat or point-like boxes

    Camera c;
    c.eye = to_vec(center + to_eye * distance);
    c.forward = to_vec(forward);
    c.right = to_vec(right * half_w);
    c.up = to_vec(up * half_h);
    c.width = width;
    c.height = height;
    return c;
}

Ray camera_ray(const Camera& c, int x, int y) {
    const double sx = (2.0 * (x + 0.5) / c.width) - 1.0;
    const double sy = 1.0 - (2.0 * (y + 0.5) / c.height);
    const D3 d = normalized(D3{c.forward[0], c.forward[1], c.forward[2]} + D3{c.right[0], c.right[1], c.right[2]} * sx +
                            D3{c.up[0], c.up[1], c.up[2]} * sy);
    Ray r;
    r.org = c.eye;
    r.dir = to_vec(d);
    return r;
}

}  // namespace kdtrav::support
