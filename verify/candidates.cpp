// SPDX-License-Identifier: Apache-2.0
// The candidate set of D's reference answer (candidates.hpp). The proof of the superset
// claim is docs/verification.md, section 2.2; the comments here point at its steps.
#include "candidates.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "kdtrav/leaf_intersector.hpp"
#include "mesh.hpp"
#include "testkit/reference.hpp"

namespace kdtrav::verify {
namespace {

constexpr std::uint32_t kLeafSize = 4;

// The ray's line in the float test's sheared frame: the exact projection along d of a
// point p onto the plane spanned by axes kx and ky is
//   ((p - o)[kx] - sx·(p - o)[kz], (p - o)[ky] - sy·(p - o)[kz]),  sx = d[kx] / d[kz], ...
// and p is on the line exactly when both are 0. |sx|, |sy| <= 1 (kz is dominant).
struct LineFrame {
    Vec3 o;
    int k[2] = {0, 1};
    int kz = 2;
    double s[2] = {0, 0};
    double tolerance = 0;  // the proven widening plus the rounding of may_meet

    // Whether the line may meet the box moved by up to the widening along kx and ky:
    // false only when the bounding rectangle of the box's projection, computed in double
    // (error <= 6·2^-53·m per end, section 2.2 step 4), misses the origin by more than
    // the tolerance.
    bool may_meet(const Box& b) const {
        const double z0 = static_cast<double>(b.lo[kz]) - o[kz], z1 = static_cast<double>(b.hi[kz]) - o[kz];
        for (int i = 0; i < 2; ++i) {
            const double p0 = s[i] * z0, p1 = s[i] * z1;
            const double lo = (static_cast<double>(b.lo[k[i]]) - o[k[i]]) - std::max(p0, p1);
            const double hi = (static_cast<double>(b.hi[k[i]]) - o[k[i]]) - std::min(p0, p1);
            if (lo > tolerance || hi < -tolerance) return false;
        }
        return true;
    }
};

}  // namespace

// Section 2.2 steps 1-3: each float operation of the sheared coordinates rounds with a
// relative error of at most u = 2^-24 and, for a product that underflows, an absolute
// error of at most 2^-150; summed over the four operations the coordinate of a vertex is
// off by at most 6.001·u·m + 2^-150·(m + 2). 7·u and 2^-149 leave room for the double
// evaluation of this expression (relative error below 2^-50, covered by the factor).
double float_test_error_bound(double m) { return (7.0 * 0x1p-24 * m + 0x1p-149 * (m + 2.0)) * (1.0 + 0x1p-40); }

CandidateSet::CandidateSet(std::span<const Triangle> triangles, double bound_scale)
    : triangles_(triangles), bound_scale_(bound_scale) {
    if (triangles.empty()) return;
    std::vector<Box> boxes(triangles.size());
    order_.resize(triangles.size());
    for (std::uint32_t i = 0; i < triangles.size(); ++i) {
        boxes[i] = support::bounds_of(triangles[i]);
        order_[i] = i;
    }
    nodes_.reserve(2 * triangles.size() / kLeafSize + 1);
    build(0, static_cast<std::uint32_t>(triangles.size()), boxes);
    boxes_.resize(order_.size());
    for (std::size_t i = 0; i < order_.size(); ++i) boxes_[i] = boxes[order_[i]];
}

// Median split of the centroids on the axis of their widest spread: depth about
// log2(n / kLeafSize), whatever the triangles' sizes.
std::uint32_t CandidateSet::build(std::uint32_t first, std::uint32_t count, std::vector<Box>& boxes) {
    const auto index = static_cast<std::uint32_t>(nodes_.size());
    nodes_.push_back({});
    Box box, centroids;
    for (std::uint32_t i = first; i < first + count; ++i) {
        const Box& b = boxes[order_[i]];
        box.extend(b);
        centroids.extend((b.lo + b.hi) * 0.5f);
    }
    nodes_[index].box = box;
    if (count <= kLeafSize) {
        nodes_[index].first = first;
        nodes_[index].count = count;
        return index;
    }
    const Vec3 spread = centroids.hi - centroids.lo;
    const int axis = spread[0] >= spread[1] && spread[0] >= spread[2] ? 0 : (spread[1] >= spread[2] ? 1 : 2);
    const std::uint32_t half = count / 2;
    std::nth_element(order_.begin() + first, order_.begin() + first + half, order_.begin() + first + count,
                     [&](std::uint32_t a, std::uint32_t b) {
                         return boxes[a].lo[axis] + boxes[a].hi[axis] < boxes[b].lo[axis] + boxes[b].hi[axis];
                     });
    build(first, half, boxes);
    const std::uint32_t right = build(first + half, count - half, boxes);
    nodes_[index].right = right;
    return index;
}

bool CandidateSet::candidates(const Ray& ray, std::vector<std::uint32_t>& out) const {
    if (!is_well_formed(ray)) return false;
    if (nodes_.empty()) return true;
    // m bounds |v - o| on every axis for every vertex v (all lie in the root box); the
    // double differences are within 2^-53 of exact, hence the factor.
    const Box& root = nodes_[0].box;
    double m = 0;
    for (int a = 0; a < 3; ++a)
        m = std::max({m, std::abs(static_cast<double>(root.lo[a]) - ray.org[a]),
                      std::abs(static_cast<double>(root.hi[a]) - ray.org[a])});
    m *= 1.0 + 0x1p-50;
    if (!(m <= kMaxBoundedDistance)) return false;

    const TrianglePrecomputed pre(ray);  // the float test's frame
    LineFrame line;
    line.o = ray.org;
    line.k[0] = pre.kx;
    line.k[1] = pre.ky;
    line.kz = pre.kz;
    for (int i = 0; i < 2; ++i) line.s[i] = static_cast<double>(ray.dir[line.k[i]]) / ray.dir[pre.kz];
    line.tolerance = bound_scale_ * (float_test_error_bound(m) + 0x1p-49 * m);

    const std::size_t before = out.size();
    // Median splits halve the count at each level: the depth is below 32 + 1, and the
    // stack holds at most one pending sibling per level.
    std::array<std::uint32_t, 40> stack;
    std::size_t size = 0;
    stack[size++] = 0;
    while (size > 0) {
        const auto index = stack[--size];
        const Node& n = nodes_[index];
        if (!line.may_meet(n.box)) continue;
        if (n.count == 0) {
            stack[size++] = n.right;
            stack[size++] = index + 1;
            continue;
        }
        for (std::uint32_t i = n.first; i < n.first + n.count; ++i)
            if (line.may_meet(boxes_[i])) out.push_back(order_[i]);
    }
    std::sort(out.begin() + static_cast<std::ptrdiff_t>(before), out.end());
    return true;
}

Hit CandidateSet::closest(const Ray& ray) const {
    std::vector<std::uint32_t> list;
    if (!candidates(ray, list)) return testkit::brute_force(triangles_, ray);
    return closest_of(ray, list);
}

Hit CandidateSet::closest_of(const Ray& ray, std::span<const std::uint32_t> list) const {
    Hit best;
    best.t = ray.tmax;
    auto test = TriangleIntersector(triangles_).for_ray(ray);
    for (const std::uint32_t prim : list) test(prim, ray.tmin, best);
    return best;
}

}  // namespace kdtrav::verify
