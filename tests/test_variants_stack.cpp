// The stack-based variants at their weak spots (docs/variants/stack-based.md):
// recursive-origin (embedded origins), recursive-havran (points within rounding error of
// a plane), branchless (same visits as recursive-direction), and the two-value stack
// entries (recovered entry distances). Every result is compared with BruteForce: the same
// t bits and primitive for closest hit, "found" iff found for any hit.
//
// The generic checks over the whole registry live in test_traversal.cpp; this file only
// builds what it needs, from std::mt19937 and explicit integer-to-float conversions, so that
// its scenes are the same on every platform.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "kdtrav/trace.hpp"
#include "kdtrav/build.hpp"
#include "kdtrav/leaf_intersector.hpp"
#include "kdtrav/observer.hpp"
#include "kdtrav/registry.hpp"
#include "kdtrav/variants/branchless.hpp"
#include "kdtrav/variants/brute_force.hpp"
#include "kdtrav/variants/recursive_direction.hpp"
#include "kdtrav/variants/recursive_direction_2v.hpp"
#include "kdtrav/variants/recursive_havran.hpp"
#include "kdtrav/variants/recursive_origin.hpp"
#include "support/variant_types.hpp"

namespace kdtrav {

using namespace kdtrav::detail;
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// ---------------------------------------------------------------------------------------
// Deterministic random numbers: mt19937 output is fixed by the standard; the conversions
// to float below are ours (exact integer arithmetic, then one exact or correctly rounded
// int -> float conversion).

class Random {
public:
    explicit Random(std::uint32_t seed) : engine_(seed) {}

    std::uint32_t bits() { return static_cast<std::uint32_t>(engine_()); }
    std::uint32_t below(std::uint32_t n) {
        return static_cast<std::uint32_t>((static_cast<std::uint64_t>(bits()) * n) >> 32);
    }
    int between(int lo, int hi) { return lo + static_cast<int>(below(static_cast<std::uint32_t>(hi - lo + 1))); }
    bool chance(std::uint32_t percent) { return below(100) < percent; }
    // k / denominator for k in [lo * denominator, hi * denominator]; exact for powers of two.
    float grid(int lo, int hi, int denominator) {
        return static_cast<float>(between(lo * denominator, hi * denominator)) / static_cast<float>(denominator);
    }
    // A multiple of 2^-24 in [0, 1).
    float unit() { return static_cast<float>(bits() >> 8) * 0x1p-24f; }
    float uniform(float lo, float hi) { return lo + (hi - lo) * unit(); }
    // A direction component: dyadic, fine-grained, or a signed zero.
    float component(std::uint32_t zero_percent) {
        if (chance(zero_percent)) return chance(50) ? 0.0f : -0.0f;
        return chance(50) ? grid(-4, 4, 8) : uniform(-1.0f, 1.0f);
    }

private:
    std::mt19937 engine_;
};

std::string hex(float x) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%a", static_cast<double>(x));
    return buf;
}
std::string describe(const Ray& r) {
    return "org=(" + hex(r.org[0]) + "," + hex(r.org[1]) + "," + hex(r.org[2]) + ") dir=(" + hex(r.dir[0]) + "," +
           hex(r.dir[1]) + "," + hex(r.dir[2]) + ") tmin=" + hex(r.tmin) + " tmax=" + hex(r.tmax);
}

// ---------------------------------------------------------------------------------------
// Scenes and trees.

// Triangles with vertices on a 1/8 grid (split planes then pass through vertices and
// coincide across triangles), a quarter of them axis-aligned (flat cells), some long ones
// straddling many splits, some with fine-grained coordinates.
std::vector<Triangle> random_scene(std::uint32_t seed, int count, int extent = 8) {
    Random rng(seed);
    std::vector<Triangle> tris;
    for (int i = 0; i < count; ++i) {
        const Vec3 c{rng.grid(-extent, extent, 8), rng.grid(-extent, extent, 8), rng.grid(-extent, extent, 8)};
        const int size = rng.chance(10) ? 8 * extent : 16;
        auto corner = [&] {
            if (rng.chance(20))
                return Vec3{c[0] + rng.uniform(-2.0f, 2.0f), c[1] + rng.uniform(-2.0f, 2.0f),
                            c[2] + rng.uniform(-2.0f, 2.0f)};
            return Vec3{c[0] + static_cast<float>(rng.between(-size, size)) / 8.0f,
                        c[1] + static_cast<float>(rng.between(-size, size)) / 8.0f,
                        c[2] + static_cast<float>(rng.between(-size, size)) / 8.0f};
        };
        Triangle t{corner(), corner(), corner()};
        if (rng.chance(25)) {  // lying in an axis plane
            const int a = rng.between(0, 2);
            t.v1[a] = t.v0[a];
            t.v2[a] = t.v0[a];
        }
        tris.push_back(t);
    }
    return tris;
}

std::vector<Triangle> translated(std::vector<Triangle> tris, Vec3 offset) {
    for (Triangle& t : tris) {
        t.v0 = t.v0 + offset;
        t.v1 = t.v1 + offset;
        t.v2 = t.v2 + offset;
    }
    return tris;
}

struct BuiltTree {
    std::vector<Triangle> triangles;
    std::vector<std::uint64_t> storage;  // 8-byte aligned arena
    TreeView tree;
};

BuiltTree build_tree(std::vector<Triangle> tris, BuildConfig config = {}) {
    BuiltTree t;
    t.triangles = std::move(tris);
    const std::size_t bytes = required_bytes(t.triangles.size(), config);
    t.storage.resize(bytes / 8 + 1);
    const std::span<std::byte> arena(reinterpret_cast<std::byte*>(t.storage.data()), t.storage.size() * 8);
    const BuildResult r = build(t.triangles, arena, config);
    EXPECT_EQ(r.status, Status::ok);
    t.tree = r.tree;
    return t;
}

// A tree written by hand from a preorder list, with leaves referencing every triangle whose
// bounding box touches the leaf's closed cell (a superset of the triangles touching it, so
// reference completeness holds).
struct HandSpec {
    bool leaf;
    int axis;
    float split;
};
constexpr HandSpec inner(int axis, float split) { return {false, axis, split}; }
constexpr HandSpec leaf() { return {true, 0, 0.0f}; }

bool bbox_touches(const Triangle& t, const Box& cell) {
    Box b;
    b.extend(t.v0);
    b.extend(t.v1);
    b.extend(t.v2);
    for (int a = 0; a < 3; ++a)
        if (b.hi[a] < cell.lo[a] || cell.hi[a] < b.lo[a]) return false;
    return true;
}

struct HandTree {
    std::vector<Triangle> triangles;
    std::vector<Node> nodes;
    std::vector<std::uint32_t> references;
    TreeView tree;
};

void emit(HandTree& h, const std::vector<HandSpec>& spec, std::size_t& pos, const Box& cell) {
    const HandSpec s = spec[pos++];
    const std::uint32_t index = static_cast<std::uint32_t>(h.nodes.size());
    if (s.leaf) {
        const std::uint32_t first = static_cast<std::uint32_t>(h.references.size());
        for (std::uint32_t i = 0; i < h.triangles.size(); ++i)
            if (bbox_touches(h.triangles[i], cell)) h.references.push_back(i);
        h.nodes.push_back(Node::leaf(first, static_cast<std::uint32_t>(h.references.size()) - first));
        return;
    }
    h.nodes.push_back(Node());
    Box left = cell, right = cell;
    left.hi[s.axis] = s.split;
    right.lo[s.axis] = s.split;
    emit(h, spec, pos, left);
    const std::uint32_t right_index = static_cast<std::uint32_t>(h.nodes.size());
    emit(h, spec, pos, right);
    h.nodes[index] = Node::inner(s.axis, s.split, right_index);
}

HandTree hand_tree(std::vector<Triangle> tris, const Box& bounds, const std::vector<HandSpec>& spec) {
    HandTree h;
    h.triangles = std::move(tris);
    std::size_t pos = 0;
    emit(h, spec, pos, bounds);
    EXPECT_EQ(pos, spec.size());
    h.tree.nodes = h.nodes;
    h.tree.references = h.references;
    h.tree.bounds = bounds;
    h.tree.depth = measure_depth(h.nodes);
    h.tree.primitive_count = static_cast<std::uint32_t>(h.triangles.size());
    EXPECT_EQ(validate_tree(h.tree), Status::ok);
    return h;
}

// Every inner node with its closed cell.
struct InnerCell {
    std::uint32_t index;
    Box cell;
};
void collect_inner(const TreeView& tree, std::uint32_t index, const Box& cell, std::vector<InnerCell>& out) {
    const Node n = tree.nodes[index];
    if (n.is_leaf()) return;
    out.push_back({index, cell});
    Box left = cell, right = cell;
    left.hi[n.axis()] = n.split();
    right.lo[n.axis()] = n.split();
    collect_inner(tree, index + 1, left, out);
    collect_inner(tree, n.right_child(), right, out);
}
std::vector<InnerCell> inner_cells(const TreeView& tree) {
    std::vector<InnerCell> out;
    if (!tree.empty()) collect_inner(tree, 0, tree.bounds, out);
    return out;
}

// ---------------------------------------------------------------------------------------
// Rays.

Vec3 random_direction(Random& rng, std::uint32_t zero_percent) {
    Vec3 d;
    do {
        d = {rng.component(zero_percent), rng.component(zero_percent), rng.component(zero_percent)};
    } while (d[0] == 0.0f && d[1] == 0.0f && d[2] == 0.0f);
    return d;
}

Vec3 point_in(Random& rng, const Box& b) {
    Vec3 p;
    for (int a = 0; a < 3; ++a) p[a] = rng.chance(50) ? rng.uniform(b.lo[a], b.hi[a]) : (rng.chance(50) ? b.lo[a] : b.hi[a]);
    return p;
}

Box enlarged(const Box& b, float factor) {
    Box e = b;
    for (int a = 0; a < 3; ++a) {
        const float m = (b.hi[a] - b.lo[a]) * factor + 1.0f;
        e.lo[a] -= m;
        e.hi[a] += m;
    }
    return e;
}

void randomize_interval(Random& rng, Ray& r) {
    if (rng.chance(30)) r.tmin = rng.grid(0, 4, 8);
    if (rng.chance(40)) r.tmax = r.tmin + rng.grid(0, 16, 8);
}

// Origins in and around the scene, random and grid directions, a third with signed zeros.
std::vector<Ray> random_rays(std::uint32_t seed, const Box& bounds, int count) {
    Random rng(seed);
    const Box around = enlarged(bounds, 0.5f);
    std::vector<Ray> rays;
    for (int i = 0; i < count; ++i) {
        Ray r;
        for (int a = 0; a < 3; ++a)
            r.org[a] = rng.chance(50) ? rng.uniform(around.lo[a], around.hi[a]) : rng.grid(-8, 8, 8);
        r.dir = random_direction(rng, 15);
        randomize_interval(rng, r);
        rays.push_back(r);
    }
    return rays;
}

// Rays aimed at points of triangles (most of them hit).
std::vector<Ray> aimed_rays(std::uint32_t seed, const std::vector<Triangle>& tris, const Box& bounds, int count) {
    Random rng(seed);
    const Box around = enlarged(bounds, 0.5f);
    std::vector<Ray> rays;
    for (int i = 0; i < count; ++i) {
        const Triangle& t = tris[rng.below(static_cast<std::uint32_t>(tris.size()))];
        const float u = rng.grid(0, 1, 8), v = rng.grid(0, 1, 8) * (1.0f - u);
        const Vec3 target = t.v0 + (t.v1 - t.v0) * u + (t.v2 - t.v0) * v;
        Ray r;
        r.org = point_in(rng, around);
        if (rng.chance(30)) r.org[rng.between(0, 2)] = target[rng.between(0, 2)];
        r.dir = target - r.org;
        if (r.dir[0] == 0.0f && r.dir[1] == 0.0f && r.dir[2] == 0.0f) continue;
        rays.push_back(r);
    }
    return rays;
}

// Origins exactly on the split plane of inner nodes, inside the node's cell; a quarter of
// them with dir[axis] = +0 or -0 (the ray lies in the plane), a quarter with a tiny nonzero
// dir[axis] (leaving the plane, on an axis whose split distances cannot be bounded), the
// others with zero or -0 components elsewhere too.
std::vector<Ray> origin_on_plane_rays(std::uint32_t seed, const TreeView& tree, int per_node, int max_nodes) {
    Random rng(seed);
    std::vector<Ray> rays;
    const std::vector<InnerCell> cells = inner_cells(tree);
    const int nodes = static_cast<int>(cells.size()) < max_nodes ? static_cast<int>(cells.size()) : max_nodes;
    for (int n = 0; n < nodes; ++n) {
        const InnerCell& ic = cells[rng.below(static_cast<std::uint32_t>(cells.size()))];
        const Node node = tree.nodes[ic.index];
        for (int k = 0; k < per_node; ++k) {
            Ray r;
            r.org = point_in(rng, ic.cell);
            r.org[node.axis()] = node.split();
            r.dir = random_direction(rng, 20);
            const int choice = rng.between(0, 3);
            if (choice == 0) r.dir[node.axis()] = rng.chance(50) ? 0.0f : -0.0f;
            // A nonzero component too small to invert (untrusted axis: split distances NaN).
            if (choice == 1) r.dir[node.axis()] = (rng.chance(50) ? 1.0f : -1.0f) * std::ldexp(1.0f, -rng.between(101, 149));
            if (r.dir[0] == 0.0f && r.dir[1] == 0.0f && r.dir[2] == 0.0f) r.dir[(node.axis() + 1) % 3] = 1.0f;
            if (rng.chance(30)) r.tmax = rng.grid(0, 8, 8);
            rays.push_back(r);
        }
    }
    return rays;
}

// Segments that start (tmin) or end (tmax) exactly on a split plane, or both (exit ==
// entry): P on the plane inside the cell, origin P - k d with k a power of two, so that
// o + k d == P exactly (checked in double, where every value involved is exact).
std::vector<Ray> endpoint_on_plane_rays(std::uint32_t seed, const TreeView& tree, int count) {
    Random rng(seed);
    std::vector<Ray> rays;
    const std::vector<InnerCell> cells = inner_cells(tree);
    if (cells.empty()) return rays;
    while (static_cast<int>(rays.size()) < count) {
        const InnerCell& ic = cells[rng.below(static_cast<std::uint32_t>(cells.size()))];
        const Node node = tree.nodes[ic.index];
        Vec3 p = point_in(rng, ic.cell);
        p[node.axis()] = node.split();
        Vec3 d = random_direction(rng, 20);
        for (int a = 0; a < 3; ++a)
            if (d[a] != 0.0f) d[a] = rng.grid(-4, 4, 8);
        if (d[0] == 0.0f && d[1] == 0.0f && d[2] == 0.0f) d[node.axis()] = 0.5f;
        const float k = std::ldexp(1.0f, rng.between(-2, 3));
        Ray r;
        r.dir = d;
        bool exact = true;
        for (int a = 0; a < 3; ++a) {
            r.org[a] = p[a] - k * d[a];
            exact = exact && static_cast<double>(r.org[a]) + static_cast<double>(k) * d[a] == static_cast<double>(p[a]);
        }
        if (!exact) continue;
        switch (rng.between(0, 3)) {
            case 0: r.tmin = k; break;                 // entry point on the plane
            case 1: r.tmax = k; break;                 // exit point on the plane
            case 2: r.tmin = r.tmax = k; break;        // exit == entry, on the plane
            default: r.tmin = k; r.tmax = k + 1.0f;    // short segment from the plane
        }
        rays.push_back(r);
    }
    return rays;
}

std::vector<Ray> malformed_rays() {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    std::vector<Ray> rays;
    Ray r;
    r.dir = {1.0f, 0.0f, 0.0f};
    Ray a = r; a.org[0] = nan; rays.push_back(a);
    a = r; a.org[1] = kInf; rays.push_back(a);
    a = r; a.dir[2] = nan; rays.push_back(a);
    a = r; a.dir = {0.0f, -0.0f, 0.0f}; rays.push_back(a);
    a = r; a.tmin = 2.0f; a.tmax = 1.0f; rays.push_back(a);
    a = r; a.tmin = -1.0f; rays.push_back(a);
    a = r; a.tmin = nan; rays.push_back(a);
    a = r; a.tmax = nan; rays.push_back(a);
    return rays;
}

// ---------------------------------------------------------------------------------------
// Running variants.

struct NeverHit {
    auto for_ray(const Ray&) const {
        return [](std::uint32_t, float, Hit&) { return false; };
    }
};

// Records every node a traversal enters, and each leaf's interval bits.
struct Recorder : NullObserver {
    std::vector<std::uint32_t> nodes;
    std::vector<std::uint64_t> leaf_intervals;
    void inner_node(std::uint32_t i) { nodes.push_back(i); }
    void leaf(std::uint32_t i, const Node&, float t0, float t1) {
        nodes.push_back(i);
        leaf_intervals.push_back(static_cast<std::uint64_t>(std::bit_cast<std::uint32_t>(t0)) << 32 |
                                 std::bit_cast<std::uint32_t>(t1));
    }
};

template <class V>
typename V::Data prepared(const TreeView& tree) {
    typename V::Data data{};
    EXPECT_EQ(V::prepare(tree, {}, data), Status::ok);
    return data;
}


// Compares V with brute force on every ray; counts and reports disagreements. Also checks
// the step bound and the stack bound on the way.
template <class V>
void expect_agrees(const TreeView& tree, std::span<const Triangle> tris, const std::vector<Ray>& rays,
                   const char* what) {
    const typename V::Data data = prepared<V>(tree);
    const BruteForce::Data bf = prepared<BruteForce>(tree);
    int failures = 0;
    std::uint64_t hits = 0;
    for (const Ray& ray : rays) {
        NullObserver none;
        TraversalStats stats;
        const Hit expected = trace<BruteForce, Query::closest_hit>(bf, tris, ray, none);
        const Hit got = trace<V, Query::closest_hit>(data, tris, ray, stats);
        const bool any_expected = trace<BruteForce, Query::any_hit>(bf, tris, ray, none).found();
        const bool any_got = trace<V, Query::any_hit>(data, tris, ray, none).found();
        hits += expected.found();
        const bool same = expected.prim == got.prim &&
                          std::bit_cast<std::uint32_t>(expected.t) == std::bit_cast<std::uint32_t>(got.t);
        const bool bounded = stats.steps() <= V::max_steps(data) && stats.stack_high_water <= tree.depth;
        if (!same || any_expected != any_got || !bounded) {
            if (++failures <= 5)
                ADD_FAILURE() << V::name << " on " << what << ": " << describe(ray) << "\n  brute force prim "
                              << expected.prim << " t " << hex(expected.t) << ", variant prim " << got.prim << " t "
                              << hex(got.t) << "; any-hit " << any_expected << " vs " << any_got << "; steps "
                              << stats.steps() << " of " << V::max_steps(data);
        }
    }
    EXPECT_EQ(failures, 0) << V::name << " on " << what << " (" << rays.size() << " rays)";
    if (std::string(what).find("aimed") != std::string::npos) {
        EXPECT_GT(hits, rays.size() / 4) << what;
    }
}

// ---------------------------------------------------------------------------------------
// Typed tests: every stack-based variant of this file.

using RecursiveOrigin2v = RecursiveOriginT<kMaxTreeDepth, TwoValueEntries>;

template <class V>
class StackVariant : public ::testing::Test {};

using StackVariants = ::testing::Types<RecursiveOrigin, RecursiveOrigin2v, RecursiveHavran, Branchless, Branchless2v,
                                       RecursiveDirection2v>;
TYPED_TEST_SUITE(StackVariant, StackVariants, test::VariantTestName);

TYPED_TEST(StackVariant, RandomScenesAgreeWithBruteForce) {
    for (std::uint32_t seed = 1; seed <= 4; ++seed) {
        const BuiltTree t = build_tree(random_scene(seed, 150 * static_cast<int>(seed)));
        expect_agrees<TypeParam>(t.tree, t.triangles, random_rays(seed * 7, t.tree.bounds, 800), "random rays");
        expect_agrees<TypeParam>(t.tree, t.triangles, aimed_rays(seed * 11, t.triangles, t.tree.bounds, 800),
                                 "aimed rays");
    }
}

TYPED_TEST(StackVariant, OriginsOnSplitPlanes) {
    for (std::uint32_t seed = 1; seed <= 3; ++seed) {
        const BuiltTree t = build_tree(random_scene(seed + 20, 300));
        expect_agrees<TypeParam>(t.tree, t.triangles, origin_on_plane_rays(seed, t.tree, 6, 300), "origins on planes");
    }
}

TYPED_TEST(StackVariant, EndpointsOnSplitPlanes) {
    for (std::uint32_t seed = 1; seed <= 3; ++seed) {
        const BuiltTree t = build_tree(random_scene(seed + 40, 300));
        expect_agrees<TypeParam>(t.tree, t.triangles, endpoint_on_plane_rays(seed, t.tree, 1500),
                                 "segment ends on planes");
    }
}

// Axis-aligned rays with +0 and -0 in the other components, from grid origins: they run
// along split planes and through vertices and edges.
TYPED_TEST(StackVariant, ZeroAndNegativeZeroComponents) {
    const BuiltTree t = build_tree(random_scene(61, 400));
    Random rng(5);
    std::vector<Ray> rays;
    for (int i = 0; i < 2000; ++i) {
        Ray r;
        r.org = {rng.grid(-9, 9, 8), rng.grid(-9, 9, 8), rng.grid(-9, 9, 8)};
        const int a = rng.between(0, 2);
        r.dir = {rng.chance(50) ? 0.0f : -0.0f, rng.chance(50) ? 0.0f : -0.0f, rng.chance(50) ? 0.0f : -0.0f};
        r.dir[a] = rng.chance(50) ? 1.0f : -1.0f;
        if (rng.chance(30)) r.dir[(a + 1) % 3] = rng.grid(-2, 2, 4);  // one zero component left
        randomize_interval(rng, r);
        rays.push_back(r);
    }
    expect_agrees<TypeParam>(t.tree, t.triangles, rays, "signed-zero directions");
}

// Direction components outside [2^-100, 2^100] and origins beyond 2^100: the axis gets no
// culling (RayPrecomputed makes its split distances NaN), so both children are visited with
// the whole interval, and two-value entries must restart such far children from the root
// entry distance.
TYPED_TEST(StackVariant, UntrustedAxes) {
    const BuiltTree t = build_tree(random_scene(51, 300));
    Random rng(8);
    std::vector<Ray> rays = origin_on_plane_rays(9, t.tree, 4, 300);
    for (int i = 0; i < 1500; ++i) {
        Ray r;
        r.org = {rng.grid(-9, 9, 8), rng.grid(-9, 9, 8), rng.grid(-9, 9, 8)};
        r.dir = random_direction(rng, 10);
        const int a = rng.between(0, 2);
        const float sign = rng.chance(50) ? 1.0f : -1.0f;
        switch (rng.between(0, 2)) {
            case 0: r.dir[a] = sign * std::ldexp(1.0f, -rng.between(101, 149)); break;
            case 1: r.dir[a] = sign * std::ldexp(1.0f, rng.between(101, 120)); break;
            default:
                r.org[a] = sign * std::ldexp(1.0f, rng.between(101, 110));
                r.dir[a] = -sign * std::ldexp(1.0f, rng.between(95, 105));
        }
        randomize_interval(rng, r);
        if (rng.chance(50)) r.tmax = kInf;
        rays.push_back(r);
    }
    expect_agrees<TypeParam>(t.tree, t.triangles, rays, "untrusted axes");
}

// Coordinates near 2^20, where an ulp is 1/8, the grid spacing: split distances and
// Havran's points are at their least precise, and computed points fall within their error of
// the planes everywhere.
TYPED_TEST(StackVariant, LargeOffsetScene) {
    const Vec3 offset{0x1p20f, -0x1p20f, 0x1p19f};
    const BuiltTree t = build_tree(translated(random_scene(71, 300), offset));
    std::vector<Ray> rays = aimed_rays(3, t.triangles, t.tree.bounds, 1000);
    const std::vector<Ray> on_planes = origin_on_plane_rays(4, t.tree, 4, 200);
    rays.insert(rays.end(), on_planes.begin(), on_planes.end());
    expect_agrees<TypeParam>(t.tree, t.triangles, rays, "large offset (aimed and on planes)");
}

// Hand-built trees with flat cells: two (or three) splits at the same position, so a
// zero-thickness cell lies between them, holding the triangles lying in that plane.
std::vector<Triangle> flat_cell_triangles(std::uint32_t seed) {
    Random rng(seed);
    std::vector<Triangle> tris;
    for (int i = 0; i < 60; ++i) {
        auto v = [&] { return Vec3{rng.grid(-4, 4, 4), rng.grid(-4, 4, 4), rng.grid(-4, 4, 4)}; };
        Triangle t{v(), v(), v()};
        const int kind = rng.between(0, 3);
        if (kind == 0) t.v0[0] = t.v1[0] = t.v2[0] = 0.0f;            // lying in x = 0
        if (kind == 1) t.v0[1] = t.v1[1] = t.v2[1] = 1.0f;            // lying in y = 1
        if (kind == 2) t.v0[0] = 0.0f;                                // touching x = 0 with a vertex
        tris.push_back(t);
    }
    return tris;
}

std::vector<std::vector<HandSpec>> flat_cell_layouts() {
    return {
        // x = 0 twice on the left: left-right is the flat cell [0, 0].
        {inner(0, 0.0f), inner(0, 0.0f), leaf(), leaf(), inner(1, 1.0f), leaf(), leaf()},
        // x = 0 twice on the right: right-left is the flat cell.
        {inner(0, 0.0f), leaf(), inner(0, 0.0f), leaf(), inner(1, 1.0f), leaf(), leaf()},
        // three times, with y = 1 twice below: flat cells inside flat cells.
        {inner(0, 0.0f), inner(0, 0.0f), leaf(), inner(0, 0.0f), leaf(), inner(1, 1.0f), inner(1, 1.0f), leaf(),
         leaf(), leaf(), inner(1, 1.0f), leaf(), inner(1, 1.0f), leaf(), leaf()},
        // a split on the scene face: the left cell is flat at x = -4.
        {inner(0, -4.0f), leaf(), inner(2, 0.5f), inner(0, 0.0f), leaf(), leaf(), leaf()},
    };
}

std::vector<Ray> flat_cell_rays(std::uint32_t seed) {
    Random rng(seed);
    std::vector<Ray> rays;
    for (int i = 0; i < 1500; ++i) {
        Ray r;
        r.org = {rng.grid(-6, 6, 4), rng.grid(-6, 6, 4), rng.grid(-6, 6, 4)};
        r.dir = random_direction(rng, 25);
        switch (rng.between(0, 4)) {
            case 0:  // in the flat cell's plane
                r.org[0] = 0.0f;
                r.dir[0] = rng.chance(50) ? 0.0f : -0.0f;
                break;
            case 1:  // in y = 1
                r.org[1] = 1.0f;
                r.dir[1] = rng.chance(50) ? 0.0f : -0.0f;
                break;
            case 2:  // crossing x = 0 at t = 1 exactly, the segment starting or ending there
                r.org[0] = rng.chance(50) ? -1.0f : 1.0f;
                r.dir[0] = -r.org[0];
                if (rng.chance(50)) r.tmin = 1.0f; else r.tmax = 1.0f;
                break;
            case 3:  // starting on x = 0
                r.org[0] = 0.0f;
                break;
            default: randomize_interval(rng, r);
        }
        if (r.dir[0] == 0.0f && r.dir[1] == 0.0f && r.dir[2] == 0.0f) r.dir[2] = 1.0f;
        rays.push_back(r);
    }
    return rays;
}

TYPED_TEST(StackVariant, FlatCells) {
    const Box bounds{{-4.0f, -4.0f, -4.0f}, {4.0f, 4.0f, 4.0f}};
    std::uint32_t seed = 1;
    for (const std::vector<HandSpec>& layout : flat_cell_layouts()) {
        const HandTree h = hand_tree(flat_cell_triangles(seed), bounds, layout);
        expect_agrees<TypeParam>(h.tree, h.triangles, flat_cell_rays(seed + 100), "flat cells");
        ++seed;
    }
}

// Square walls lying in planes x = c, for c on and within a few ulps of the split planes
// x = 0 and x = +-2^-22, and short segments that begin and end within a few ulps of a wall
// (tmin and tmax from the computed distance to it): whether a wall is hit is decided in the
// last bits, where rounded split distances and rounded entry/exit points misclassify.
std::vector<float> sliver_planes() {
    std::vector<float> planes{0.0f, 0x1p-22f, -0x1p-22f};
    for (int k = 18; k <= 40; k += 2) {
        planes.push_back(std::ldexp(1.0f, -k));
        planes.push_back(-std::ldexp(1.0f, -k));
        planes.push_back(0x1p-22f + std::ldexp(1.0f, -k - 10));
        planes.push_back(0x1p-22f - std::ldexp(1.0f, -k - 10));
    }
    return planes;
}

HandTree sliver_tree() {
    std::vector<Triangle> tris;
    for (const float c : sliver_planes()) {
        tris.push_back({{c, -2.0f, -2.0f}, {c, 2.0f, -2.0f}, {c, 2.0f, 2.0f}});
        tris.push_back({{c, -2.0f, -2.0f}, {c, 2.0f, 2.0f}, {c, -2.0f, 2.0f}});
    }
    const Box bounds{{-2.0f, -2.0f, -2.0f}, {2.0f, 2.0f, 2.0f}};
    return hand_tree(tris, bounds,
                     {inner(0, 0.0f), inner(0, -0x1p-22f), leaf(), leaf(), inner(0, 0x1p-22f), leaf(), leaf()});
}

std::vector<Ray> sliver_rays(std::uint32_t seed, int count) {
    Random rng(seed);
    const std::vector<float> planes = sliver_planes();
    std::vector<Ray> rays;
    while (static_cast<int>(rays.size()) < count) {
        Ray r;
        const float side = rng.chance(50) ? 1.0f : -1.0f;
        r.org = {side * rng.uniform(0.25f, 3.0f), rng.uniform(-1.0f, 1.0f), rng.uniform(-1.0f, 1.0f)};
        if (rng.chance(10)) r.org[0] = side * std::ldexp(1.0f, -rng.between(20, 40));
        r.dir = {-side * rng.uniform(0.01f, 1.0f), rng.uniform(-1.0f, 1.0f), rng.uniform(-1.0f, 1.0f)};
        if (rng.chance(15)) r.dir[1] = -0.0f;
        const float c = planes[rng.below(static_cast<std::uint32_t>(planes.size()))];
        // The library's formula and the correctly rounded quotient.
        const float t = rng.chance(50) ? (c - r.org[0]) * (1.0f / r.dir[0])
                                       : static_cast<float>((static_cast<double>(c) - r.org[0]) / r.dir[0]);
        if (!(t > 0.0f)) continue;
        const std::int64_t before = rng.between(0, 4), after = rng.between(0, 4);
        r.tmin = rng.chance(20) ? 0.0f : from_ordered_bits(ordered_bits(t) - before);
        r.tmax = rng.chance(20) ? kInf : from_ordered_bits(ordered_bits(t) + after);
        if (r.tmin < 0.0f) r.tmin = 0.0f;
        rays.push_back(r);
    }
    return rays;
}

TYPED_TEST(StackVariant, SegmentsEndingWithinUlpsOfPlanes) {
    const HandTree h = sliver_tree();
    expect_agrees<TypeParam>(h.tree, h.triangles, sliver_rays(17, 20000), "sliver segments");
}

TYPED_TEST(StackVariant, MalformedRaysMiss) {
    const BuiltTree t = build_tree(random_scene(3, 50));
    const typename TypeParam::Data data = prepared<TypeParam>(t.tree);
    for (const Ray& ray : malformed_rays()) {
        NullObserver none;
        const Hit h = trace<TypeParam, Query::closest_hit>(data, t.triangles, ray, none);
        EXPECT_FALSE(h.found()) << describe(ray);
        EXPECT_FALSE((trace<TypeParam, Query::any_hit>(data, t.triangles, ray, none).found())) << describe(ray);
    }
}

TYPED_TEST(StackVariant, EmptyAndSingleLeafTrees) {
    const Box bounds{{-1.0f, -1.0f, -1.0f}, {1.0f, 1.0f, 1.0f}};
    const std::vector<Triangle> tris{{{-1, -1, 0}, {1, -1, 0}, {0, 1, 0}}};
    const HandTree h = hand_tree(tris, bounds, {leaf()});
    Ray r;
    r.org = {0.0f, 0.0f, -2.0f};
    r.dir = {0.0f, -0.0f, 1.0f};
    expect_agrees<TypeParam>(h.tree, h.triangles, {r}, "single leaf");
    const TreeView empty;
    typename TypeParam::Data data{};
    ASSERT_EQ(TypeParam::prepare(empty, {}, data), Status::ok);
    NullObserver none;
    EXPECT_FALSE((trace<TypeParam, Query::closest_hit>(data, tris, r, none).found()));
}

// ---------------------------------------------------------------------------------------
// The stack capacity is checked against the tree's depth.

template <class V>
void expect_stack_check(const TreeView& deep, std::uint32_t capacity) {
    typename V::Data data{};
    EXPECT_EQ(V::prepare(deep, {}, data), deep.depth > capacity ? Status::stack_too_small : Status::ok) << V::name;
}

TEST(StackVariants, PrepareRefusesTreesDeeperThanTheStack) {
    const BuiltTree t = build_tree(random_scene(9, 400));
    ASSERT_GT(t.tree.depth, 3u);
    expect_stack_check<RecursiveOriginT<3>>(t.tree, 3);
    expect_stack_check<RecursiveOriginT<3, TwoValueEntries>>(t.tree, 3);
    expect_stack_check<RecursiveHavranT<3>>(t.tree, 3);
    expect_stack_check<BranchlessT<3>>(t.tree, 3);
    expect_stack_check<BranchlessT<3, TwoValueEntries>>(t.tree, 3);
    expect_stack_check<RecursiveDirection2vT<3>>(t.tree, 3);
    // A larger capacity than the depth works as well.
    const std::uint32_t depth = t.tree.depth;
    ASSERT_LE(depth, 40u);
    const std::vector<Ray> rays = random_rays(4, t.tree.bounds, 500);
    expect_agrees<RecursiveHavranT<40>>(t.tree, t.triangles, rays, "capacity 40");
    expect_agrees<BranchlessT<40>>(t.tree, t.triangles, rays, "capacity 40");
}

// Trees as deep as the stack allows, walked by rays that push at every level.
TEST(StackVariants, FullDepthStacks) {
    // A chain of splits x = 1/2, 1/4, ... each with the left child going deeper: a ray along
    // -x from the right pushes at every node.
    std::vector<HandSpec> spec;
    float split = 2.0f;
    for (std::uint32_t i = 0; i < kMaxTreeDepth; ++i) {
        split *= 0.5f;
        spec.push_back(inner(0, split));
    }
    spec.push_back(leaf());
    for (std::uint32_t i = 0; i < kMaxTreeDepth; ++i) spec.push_back(leaf());
    // Preorder: inner, inner, ..., leaf, then the right leaves from the deepest up.
    const Box bounds{{0.0f, -1.0f, -1.0f}, {4.0f, 1.0f, 1.0f}};
    const std::vector<Triangle> tris{{{0.0f, -1.0f, -1.0f}, {0.0f, 1.0f, -1.0f}, {0.0f, 0.0f, 1.0f}}};
    const HandTree h = hand_tree(tris, bounds, spec);
    ASSERT_EQ(h.tree.depth, kMaxTreeDepth);
    std::vector<Ray> rays;
    for (const float x : {5.0f, 3.0f, 0.25f}) {
        Ray r;
        r.org = {x, 0.0f, 0.0f};
        r.dir = {-1.0f, 0.0f, -0.0f};
        rays.push_back(r);
        r.dir = {1.0f, 0.0f, 0.0f};
        r.org[0] = -1.0f;
        rays.push_back(r);
    }
    expect_agrees<RecursiveOrigin>(h.tree, h.triangles, rays, "full depth");
    expect_agrees<RecursiveOrigin2v>(h.tree, h.triangles, rays, "full depth");
    expect_agrees<RecursiveHavran>(h.tree, h.triangles, rays, "full depth");
    expect_agrees<Branchless>(h.tree, h.triangles, rays, "full depth");
    expect_agrees<Branchless2v>(h.tree, h.triangles, rays, "full depth");
    expect_agrees<RecursiveDirection2v>(h.tree, h.triangles, rays, "full depth");
}

// ---------------------------------------------------------------------------------------
// Visit order.

std::vector<Ray> visit_order_rays(const BuiltTree& t, std::uint32_t seed) {
    std::vector<Ray> rays = random_rays(seed, t.tree.bounds, 600);
    for (const std::vector<Ray>& more : {aimed_rays(seed + 1, t.triangles, t.tree.bounds, 600),
                                         origin_on_plane_rays(seed + 2, t.tree, 3, 200),
                                         endpoint_on_plane_rays(seed + 3, t.tree, 600)})
        rays.insert(rays.end(), more.begin(), more.end());
    return rays;
}

template <class V, class Scene>
Recorder record(const typename V::Data& data, const Ray& ray, const Scene& scene, Hit* hit = nullptr) {
    Recorder rec;
    const Hit h = kdtrav::trace<V>(data, scene, ray, rec);
    if (hit) *hit = h;
    return rec;
}

// Whether a is a subsequence of b.
bool subsequence(const std::vector<std::uint32_t>& a, const std::vector<std::uint32_t>& b) {
    std::size_t j = 0;
    for (std::uint32_t x : b)
        if (j < a.size() && a[j] == x) ++j;
    return j == a.size();
}

// Branchless makes recursive-direction's decisions without branching on them: the same
// nodes, in the same order, with the same leaf intervals, with or without hits pruning.
template <class V>
void expect_same_visits_as_recursive_direction() {
    for (std::uint32_t seed = 1; seed <= 3; ++seed) {
        const BuiltTree t = build_tree(random_scene(seed + 80, 400));
        const RecursiveDirection::Data ref = prepared<RecursiveDirection>(t.tree);
        const typename V::Data data = prepared<V>(t.tree);
        int mismatches = 0;
        for (const Ray& ray : visit_order_rays(t, seed)) {
            NeverHit never;
            const Recorder a = record<RecursiveDirection>(ref, ray, never);
            const Recorder b = record<V>(data, ray, never);
            Hit ha, hb;
            const Recorder c = record<RecursiveDirection>(ref, ray, std::span<const Triangle>(t.triangles), &ha);
            const Recorder e = record<V>(data, ray, std::span<const Triangle>(t.triangles), &hb);
            if (a.nodes != b.nodes || a.leaf_intervals != b.leaf_intervals || c.nodes != e.nodes ||
                c.leaf_intervals != e.leaf_intervals || ha.prim != hb.prim)
                if (++mismatches <= 3) ADD_FAILURE() << V::name << " visits differ: " << describe(ray);
        }
        EXPECT_EQ(mismatches, 0) << V::name;
    }
}

TEST(StackVariants, BranchlessVisitsWhatRecursiveDirectionVisits) {
    expect_same_visits_as_recursive_direction<Branchless>();
}

// The generic loop with direction order and three values is recursive-direction itself.
struct GenericDirection : StackTraversal<DirectionClassifier, ThreeValueEntries, kMaxTreeDepth> {
    static constexpr const char* name = "generic stack loop, direction order";
};
TEST(StackVariants, GenericLoopIsRecursiveDirection) {
    expect_same_visits_as_recursive_direction<GenericDirection>();
}

// recursive-origin and recursive-havran make exact decisions where recursive-direction's are
// widened, and otherwise the same ones with the same intervals: without hits (no pruning) they
// visit a subsequence of its nodes. The two-value variants visit a supersequence.
TEST(StackVariants, VisitSubsetsOfRecursiveDirection) {
    for (std::uint32_t seed = 1; seed <= 3; ++seed) {
        const BuiltTree t = build_tree(random_scene(seed + 90, 400));
        const RecursiveDirection::Data ref = prepared<RecursiveDirection>(t.tree);
        const RecursiveOrigin::Data origin = prepared<RecursiveOrigin>(t.tree);
        const RecursiveHavran::Data havran = prepared<RecursiveHavran>(t.tree);
        const RecursiveDirection2v::Data two = prepared<RecursiveDirection2v>(t.tree);
        const Branchless2v::Data branchless_two = prepared<Branchless2v>(t.tree);
        int bad = 0;
        for (const Ray& ray : visit_order_rays(t, seed + 10)) {
            NeverHit never;
            const Recorder r = record<RecursiveDirection>(ref, ray, never);
            const Recorder o = record<RecursiveOrigin>(origin, ray, never);
            const Recorder h = record<RecursiveHavran>(havran, ray, never);
            const Recorder w = record<RecursiveDirection2v>(two, ray, never);
            const Recorder b = record<Branchless2v>(branchless_two, ray, never);
            if (!subsequence(o.nodes, r.nodes) || !subsequence(h.nodes, r.nodes) || !subsequence(r.nodes, w.nodes) ||
                w.nodes != b.nodes)
                if (++bad <= 3) ADD_FAILURE() << "visit sets: " << describe(ray);
        }
        EXPECT_EQ(bad, 0);
    }
}

// ---------------------------------------------------------------------------------------
// Measured work against recursive-direction (printed; see docs/variants/stack-based.md).

template <class V>
TraversalStats total_stats(const BuiltTree& t, const std::vector<Ray>& rays) {
    const typename V::Data data = prepared<V>(t.tree);
    TraversalStats total;
    for (const Ray& ray : rays) {
        TraversalStats s;
        trace<V, Query::closest_hit>(data, t.triangles, ray, s);
        total.add(s);
    }
    return total;
}

void print_work(const BuiltTree& t, const std::vector<Ray>& rays, const char* what) {
    const TraversalStats ref = total_stats<RecursiveDirection>(t, rays);
    std::printf("%s: %zu triangles, %zu nodes, depth %u, %zu rays\n", what, t.triangles.size(), t.tree.nodes.size(),
                t.tree.depth, rays.size());
    auto row = [&](const char* name, const TraversalStats& s) {
        std::printf("  %-24s inner %9llu  leaves %8llu  prim tests %9llu  steps %+.3f%%  stack high water %u\n", name,
                    static_cast<unsigned long long>(s.inner_nodes), static_cast<unsigned long long>(s.leaves),
                    static_cast<unsigned long long>(s.primitive_tests),
                    100.0 * (static_cast<double>(s.steps()) - static_cast<double>(ref.steps())) /
                        static_cast<double>(ref.steps()),
                    s.stack_high_water);
    };
    row(RecursiveDirection::name, ref);
    const TraversalStats o = total_stats<RecursiveOrigin>(t, rays);
    const TraversalStats h = total_stats<RecursiveHavran>(t, rays);
    const TraversalStats b = total_stats<Branchless>(t, rays);
    const TraversalStats d2 = total_stats<RecursiveDirection2v>(t, rays);
    row(RecursiveOrigin::name, o);
    row(RecursiveOrigin2v::name, total_stats<RecursiveOrigin2v>(t, rays));
    row(RecursiveHavran::name, h);
    row(Branchless::name, b);
    row(Branchless2v::name, total_stats<Branchless2v>(t, rays));
    row(RecursiveDirection2v::name, d2);
    EXPECT_EQ(b.steps(), ref.steps()) << what;
    EXPECT_LE(o.steps(), ref.steps()) << what;
    // Pruning by hits makes the subset argument approximate here; a 1% margin is generous.
    EXPECT_LE(h.steps(), ref.steps() + ref.steps() / 100) << what;
    // Two-value entries pay for recovered entry distances, most where split distances are
    // NaN (untrusted axes restart far children from the root entry): measured +1.7% on the
    // weak-spot rays, +0.03% without the untrusted axes, 0 on random rays.
    EXPECT_LE(d2.steps(), ref.steps() + ref.steps() / 20) << what;
}

TEST(StackVariants, WorkComparedWithRecursiveDirection) {
    const BuiltTree t = build_tree(random_scene(2024, 2000));
    std::vector<Ray> rays = random_rays(1, t.tree.bounds, 5000);
    const std::vector<Ray> aimed = aimed_rays(2, t.triangles, t.tree.bounds, 5000);
    rays.insert(rays.end(), aimed.begin(), aimed.end());
    print_work(t, rays, "random and aimed rays");
    std::vector<Ray> weak = origin_on_plane_rays(3, t.tree, 4, 1000);
    const std::vector<Ray> ends = endpoint_on_plane_rays(4, t.tree, 4000);
    weak.insert(weak.end(), ends.begin(), ends.end());
    print_work(t, weak, "origins and segment ends on split planes");
}

// The registry lists the variants of this file under their names.
TEST(StackVariants, Registered) {
    for (const char* name : {"recursive-origin", "recursive-havran", "branchless", "branchless-2v",
                             "recursive-direction-2v"}) {
        EXPECT_TRUE(with_variant(name, []<class V>() {})) << name;
    }
}

}  // namespace
}  // namespace kdtrav
