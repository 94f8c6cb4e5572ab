// SPDX-License-Identifier: Apache-2.0
// Three-component single-precision vector. Components are stored in an array so that
// kd-tree code can index them by split axis without branches.
#pragma once

namespace kdtrav {

struct Vec3 {
    float e[3] = {0.0f, 0.0f, 0.0f};

    constexpr Vec3() = default;
    constexpr Vec3(float x, float y, float z) : e{x, y, z} {}

    constexpr float operator[](int axis) const { return e[axis]; }
    constexpr float& operator[](int axis) { return e[axis]; }
    constexpr float x() const { return e[0]; }
    constexpr float y() const { return e[1]; }
    constexpr float z() const { return e[2]; }
};

constexpr Vec3 operator+(Vec3 a, Vec3 b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
constexpr Vec3 operator-(Vec3 a, Vec3 b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
constexpr Vec3 operator*(Vec3 a, float s) { return {a[0] * s, a[1] * s, a[2] * s}; }
constexpr float dot(Vec3 a, Vec3 b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
constexpr Vec3 cross(Vec3 a, Vec3 b) {
    return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
constexpr Vec3 min(Vec3 a, Vec3 b) {
    return {a[0] < b[0] ? a[0] : b[0], a[1] < b[1] ? a[1] : b[1], a[2] < b[2] ? a[2] : b[2]};
}
constexpr Vec3 max(Vec3 a, Vec3 b) {
    return {a[0] > b[0] ? a[0] : b[0], a[1] > b[1] ? a[1] : b[1], a[2] > b[2] ? a[2] : b[2]};
}
constexpr bool operator==(Vec3 a, Vec3 b) { return a[0] == b[0] && a[1] == b[1] && a[2] == b[2]; }

}  // namespace kdtrav
