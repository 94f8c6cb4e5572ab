// SPDX-License-Identifier: Apache-2.0
// The reference answer of D from a conservative candidate set (docs/verification.md,
// section 2.2): a bounding volume hierarchy over the triangles' boxes, built here and
// independent of the kd-tree under test, yields a proven superset of the triangles the
// float triangle test can accept on the ray's line; the same float test on those, in
// index order, gives the brute-force answer without a pass over every triangle.
#pragma once
#include <cstdint>
#include <span>
#include <vector>

#include "kdtrav/box.hpp"
#include "kdtrav/hit.hpp"
#include "kdtrav/ray.hpp"
#include "kdtrav/triangle.hpp"

namespace kdtrav::verify {

// The proven bound: when the float test accepts a triangle for a ray whose origin is
// within m (per axis) of every vertex, some point of the triangle moved by at most the
// returned distance along the two non-dominant axes lies on the exact line o + t·d.
// Valid for m <= kMaxBoundedDistance (no float operation of the test overflows).
double float_test_error_bound(double m);
inline constexpr double kMaxBoundedDistance = 0x1p126;

class CandidateSet {
public:
    // `bound_scale` multiplies the proven widening; 1 is the proof, smaller values exist
    // only for the teeth test (a too-small widening must be caught).
    explicit CandidateSet(std::span<const Triangle> triangles, double bound_scale = 1.0);

    // The candidates for `ray`, sorted: a superset of the triangles the float test can
    // accept for any [tmin, tmax]. False (and `out` untouched) when the bound does not
    // apply (a malformed ray, or a scene too far from the origin): test every triangle.
    bool candidates(const Ray& ray, std::vector<std::uint32_t>& out) const;

    // testkit::brute_force(triangles, ray), closest hit, bit for bit.
    Hit closest(const Ray& ray) const;
    // The same from this ray's candidates(), when they were found (the float test on
    // them in index order).
    Hit closest_of(const Ray& ray, std::span<const std::uint32_t> candidates) const;

    std::size_t node_count() const { return nodes_.size(); }

private:
    struct Node {
        Box box;
        std::uint32_t first = 0, count = 0;  // a leaf: order_[first, first + count)
        std::uint32_t right = 0;             // an inner node: left child is this + 1
    };
    std::uint32_t build(std::uint32_t first, std::uint32_t count, std::vector<Box>& boxes);

    std::span<const Triangle> triangles_;
    double bound_scale_;
    std::vector<Node> nodes_;
    std::vector<std::uint32_t> order_;
    std::vector<Box> boxes_;  // boxes_[i]: the box of triangle order_[i]
};

}  // namespace kdtrav::verify
