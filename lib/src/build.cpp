// SPDX-License-Identifier: Apache-2.0
// The public build entry points: input checks, arena sizing, and the choice of split
// method. The depth-first driver is build_driver.hpp; the methods are event_sweep.cpp
// (exact SAH) and binned.cpp (binned SAH).
#include "kdtrav/build.hpp"

#include <cstring>

#include "binned.hpp"
#include "clip.hpp"
#include "event_sweep.hpp"

namespace kdtrav {
namespace {

using detail::BuildLimits;
using detail::Carver;

// More triangles than this would let reference and node budgets overflow 32 bits.
constexpr std::size_t kMaxTriangles = std::size_t{1} << 28;

// Carves the driver's arrays and the method's, from `memory` (or from nothing, to
// measure); returns whether they fit. Measuring and building share this one path, so
// required_bytes() cannot disagree with build().
template <class Primitives>
bool carve_all(Carver& carver, detail::DriverArrays& arrays, Primitives& primitives, const BuildLimits& limits) {
    primitives.carve(carver, arrays.nodes);
    arrays.carve(carver, limits);
    return carver.fits();
}

template <class Primitives>
BuildResult build_with(detail::MeshSource triangles, std::span<std::byte> arena, const BuildConfig& config,
                       const Box& bounds) {
    const BuildLimits limits = detail::build_limits(triangles.size(), config);
    Primitives primitives(triangles, config, limits);
    detail::DriverArrays arrays;
    Carver carver(detail::align8(arena));
    if (!carve_all(carver, arrays, primitives, limits)) {
        BuildResult result;
        result.status = Status::arena_too_small;
        result.bytes_needed = required_bytes(triangles.size(), config);
        return result;
    }
    return detail::BuildDriver<Primitives>(config, limits, arrays, primitives).run(bounds);
}

template <class Primitives>
std::uint64_t measure(std::size_t n, const BuildConfig& config) {
    const BuildLimits limits = detail::build_limits(n, config);
    Primitives primitives(detail::MeshSource{}, config, limits);
    detail::DriverArrays arrays;
    Carver carver({});
    carve_all(carver, arrays, primitives, limits);
    return carver.used();
}

// Rejects what traversal cannot bound: NaN, infinite and too-large coordinates.
InvalidTriangle check_triangle(const Triangle& t) {
    for (const Vec3* v : {&t.v0, &t.v1, &t.v2})
        for (int a = 0; a < 3; ++a) {
            if (!is_finite((*v)[a])) return InvalidTriangle::non_finite_vertex;
            if (abs((*v)[a]) > kMaxCoordinate) return InvalidTriangle::vertex_too_large;
        }
    return InvalidTriangle::none;
}

// log2 from +, -, * and / only, which IEEE 754 rounds identically on every target: a
// libm log2 may differ in the last bit between glibc and newlib, and that could move
// round(8 + 1.3 log2 N) across a .5 boundary and change the tree. With n = 2^k * m,
// m in [1, 2): log2 m = 2 atanh(z) / ln 2, z = (m - 1) / (m + 1) <= 1/3, whose series
// has converged to double precision after 20 terms (z^41 < 2^-64).
double deterministic_log2(std::size_t n) {
    int k = 0;
    double m = static_cast<double>(n);
    while (m >= 2.0) {
        m *= 0.5;
        ++k;
    }
    const double z = (m - 1.0) / (m + 1.0), z2 = z * z;
    double term = z, sum = 0.0;
    for (int i = 0; i < 20; ++i) {
        sum += term / (2 * i + 1);
        term *= z2;
    }
    constexpr double kLn2 = 0.6931471805599453094;
    return k + 2.0 * sum / kLn2;
}

}  // namespace

std::uint32_t resolved_max_depth(std::size_t n, const BuildConfig& config) {
    std::uint32_t depth = config.max_depth;
    if (depth == 0) depth = static_cast<std::uint32_t>(8.0 + 1.3 * deterministic_log2(n > 1 ? n : 1) + 0.5);
    return depth < kMaxTreeDepth ? depth : kMaxTreeDepth;
}

std::size_t max_references(std::size_t n, const BuildConfig& config) {
    const float budget = config.reference_budget >= 1.0f ? config.reference_budget : 1.0f;
    const double refs = static_cast<double>(budget) * static_cast<double>(n) + 64.0;
    return refs < 4.0e9 ? static_cast<std::size_t>(refs) : static_cast<std::size_t>(4000000000u);
}

std::size_t required_bytes(std::size_t n, const BuildConfig& config) {
    if (n > kMaxTriangles) return 0;
    const std::uint64_t bytes = (config.method == SplitMethod::binned ? measure<detail::BinnedSah>(n, config)
                                                                      : measure<detail::EventSweep>(n, config)) +
                                7;  // room to align the arena's start
    return bytes <= static_cast<std::size_t>(-1) ? static_cast<std::size_t>(bytes) : static_cast<std::size_t>(-1);
}

namespace {

BuildResult failed(Status status, std::size_t triangle = 0, InvalidTriangle reason = InvalidTriangle::none) {
    BuildResult result;
    result.status = status;
    result.bad_triangle = static_cast<std::uint32_t>(triangle);
    result.reason = reason;
    return result;
}

// Both mesh forms end here, once their indices (if any) are known to be in range.
BuildResult build_from(detail::MeshSource triangles, std::span<std::byte> arena, const BuildConfig& config) {
    Box bounds;
    for (std::size_t i = 0; i < triangles.size(); ++i) {
        const Triangle t = triangles[i];
        const InvalidTriangle why = check_triangle(t);
        if (why != InvalidTriangle::none) return failed(Status::invalid_triangle, i, why);
        bounds.extend(detail::triangle_bounds(t));
    }
    if (triangles.size() == 0) bounds = Box{Vec3{}, Vec3{}};  // one empty leaf at a point
    if (config.method == SplitMethod::binned) return build_with<detail::BinnedSah>(triangles, arena, config, bounds);
    return build_with<detail::EventSweep>(triangles, arena, config, bounds);
}

}  // namespace

BuildResult build(std::span<const Triangle> triangles, std::span<std::byte> arena, const BuildConfig& config) {
    if (triangles.size() > kMaxTriangles) return failed(Status::too_many_triangles);
    return build_from(triangles, arena, config);
}

BuildResult build(const IndexedMesh& mesh, std::span<std::byte> arena, const BuildConfig& config) {
    if (mesh.size() > kMaxTriangles) return failed(Status::too_many_triangles);
    for (std::size_t i = 0; i < mesh.size(); ++i)
        for (const std::uint32_t v : mesh.triangles[i])
            if (v >= mesh.vertices.size())
                return failed(Status::invalid_triangle, i, InvalidTriangle::index_out_of_range);
    return build_from(mesh, arena, config);
}

std::size_t compact_bytes(const TreeView& tree) {
    return sizeof(Node) * tree.nodes.size() + sizeof(std::uint32_t) * tree.references.size();
}

CompactResult compact(const TreeView& tree, std::span<std::byte> memory) {
    CompactResult result;
    result.bytes_needed = compact_bytes(tree);
    Carver carver(detail::align8(memory));
    Node* nodes = carver.take<Node>(tree.nodes.size());
    auto* refs = carver.take<std::uint32_t>(tree.references.size());
    if (!carver.fits()) {
        result.status = Status::arena_too_small;
        return result;
    }
    // Nodes are 8 bytes and references 4: the references follow the nodes with no padding,
    // so the copy takes exactly compact_bytes().
    if (!tree.nodes.empty()) std::memcpy(nodes, tree.nodes.data(), sizeof(Node) * tree.nodes.size());
    if (!tree.references.empty())
        std::memcpy(refs, tree.references.data(), sizeof(std::uint32_t) * tree.references.size());
    result.tree = tree;
    result.tree.nodes = {nodes, tree.nodes.size()};
    result.tree.references = {refs, tree.references.size()};
    return result;
}

}  // namespace kdtrav
