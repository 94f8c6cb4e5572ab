// Weak-spot tests of the restart family (docs/variants/stackless.md): sequential,
// pushdown, short-stack-restart, short-stack-pushdown and stack-spilling, the short
// stacks with every N in 1..8.
//
// Every ray is checked four ways:
//   - closest hit: the same t bits and primitive as kdtrav::BruteForce;
//   - any hit: found iff brute force finds a hit;
//   - termination: steps <= V::max_steps(data), and the per-ray form of the bound,
//     steps <= nodes + restarts * depth with restarts <= leaves visited;
//   - the leaves visited, with their interval bits, equal recursive-direction's: the
//     engine (detail/ray_order_engine.hpp) claims to emulate it exactly, which carries its coverage
//     argument (SC, docs/contract.md) over to every variant here.
// Scenes: hand-built trees with flat cells (two splits at one position), a flat scene
// box (one extent zero), splits on the flat axis (exit == entry everywhere), a deep
// chain of flat cells, a lattice whose corners rays pass exactly (cells touched in one
// point), and random built scenes on a dyadic grid. Rays: origins on split planes and
// outside the box, direction components 0 and -0, rays lying in split planes, tmax=+inf
// and segments ending exactly on a plane.
#include <gtest/gtest.h>

#include <array>
#include <bit>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "kdtrav/kdtrav.hpp"
#include "kdtrav/variants/pushdown.hpp"
#include "kdtrav/variants/sequential.hpp"
#include "kdtrav/variants/short_stack.hpp"
#include "kdtrav/variants/stack_spilling.hpp"

namespace kdtrav {

using namespace kdtrav::detail;
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

std::uint32_t bits(float x) { return std::bit_cast<std::uint32_t>(x); }

// ---------------------------------------------------------------------------------
// Scenes that own their memory. Not copyable: the view points into the vectors.

struct TestScene {
    std::string name;
    std::vector<Triangle> triangles;
    std::vector<Node> nodes;
    std::vector<std::uint32_t> refs;
    std::vector<std::byte> arena;  // built scenes only
    TreeView tree;

    TestScene() = default;
    TestScene(const TestScene&) = delete;
    TestScene& operator=(const TestScene&) = delete;
};

// A tree written as nested splits; a sketch without children is a leaf.
struct Sketch {
    int axis = -1;
    float split = 0.0f;
    std::vector<Sketch> kids;
};
Sketch leaf() { return {}; }
Sketch split(int axis, float pos, Sketch left, Sketch right) { return {axis, pos, {std::move(left), std::move(right)}}; }

Box bounds_of(const Triangle& t) {
    Box b;
    b.extend(t.v0);
    b.extend(t.v1);
    b.extend(t.v2);
    return b;
}

bool closed_overlap(const Box& a, const Box& b) {
    for (int k = 0; k < 3; ++k)
        if (a.lo[k] > b.hi[k] || b.lo[k] > a.hi[k]) return false;
    return true;
}

// Depth-first layout (left child right after its parent). A leaf references every
// triangle whose bounding box meets its closed cell: a superset of the triangles that
// touch it, so reference completeness (RC, docs/contract.md) holds.
void emit(const Sketch& s, const Box& cell, TestScene& scene) {
    const std::uint32_t index = static_cast<std::uint32_t>(scene.nodes.size());
    scene.nodes.emplace_back();
    if (s.kids.empty()) {
        const std::uint32_t first = static_cast<std::uint32_t>(scene.refs.size());
        for (std::uint32_t i = 0; i < scene.triangles.size(); ++i)
            if (closed_overlap(bounds_of(scene.triangles[i]), cell)) scene.refs.push_back(i);
        scene.nodes[index] = Node::leaf(first, static_cast<std::uint32_t>(scene.refs.size()) - first);
        return;
    }
    Box left = cell, right = cell;
    left.hi[s.axis] = s.split;
    right.lo[s.axis] = s.split;
    emit(s.kids[0], left, scene);
    const std::uint32_t right_index = static_cast<std::uint32_t>(scene.nodes.size());
    emit(s.kids[1], right, scene);
    scene.nodes[index] = Node::inner(s.axis, s.split, right_index);
}

void finish_view(TestScene& scene, const Box& bounds) {
    scene.tree.nodes = scene.nodes;
    scene.tree.references = scene.refs;
    scene.tree.bounds = bounds;
    scene.tree.primitive_count = static_cast<std::uint32_t>(scene.triangles.size());
    scene.tree.depth = measure_depth(scene.nodes);
}

void make_hand_scene(TestScene& scene, std::string name, const Sketch& sketch, const Box& bounds,
                     std::vector<Triangle> triangles) {
    scene.name = std::move(name);
    scene.triangles = std::move(triangles);
    for (const Triangle& t : scene.triangles) {
        const Box b = bounds_of(t);
        ASSERT_TRUE(bounds.contains(b.lo) && bounds.contains(b.hi)) << scene.name << ": a triangle outside the box";
    }
    emit(sketch, bounds, scene);
    finish_view(scene, bounds);
    ASSERT_EQ(validate_tree(scene.tree), Status::ok) << scene.name;
}

void make_built_scene(TestScene& scene, std::string name, std::vector<Triangle> triangles) {
    scene.name = std::move(name);
    scene.triangles = std::move(triangles);
    BuildConfig config;
    scene.arena.assign(required_bytes(scene.triangles.size(), config), std::byte{0});
    const BuildResult r = build(scene.triangles, scene.arena, config);
    ASSERT_EQ(r.status, Status::ok) << scene.name;
    scene.tree = r.tree;
    ASSERT_EQ(validate_tree(scene.tree), Status::ok) << scene.name;
}

// Our own int -> float conversion: k / den with k from std::mt19937, whose output the
// standard fixes (std::uniform_*_distribution is implementation-defined).
class Dyadic {
public:
    explicit Dyadic(std::uint32_t seed) : rng_(seed) {}
    int between(int lo, int hi) {
        const std::uint32_t n = static_cast<std::uint32_t>(hi - lo + 1);
        return lo + static_cast<int>(static_cast<std::uint32_t>(rng_()) % n);
    }
    float grid(int lo, int hi, int den) { return static_cast<float>(between(lo * den, hi * den)) / static_cast<float>(den); }
    Vec3 point(int lo, int hi, int den) { return {grid(lo, hi, den), grid(lo, hi, den), grid(lo, hi, den)}; }

private:
    std::mt19937 rng_;
};

std::vector<Triangle> random_grid_triangles(std::uint32_t seed, int count) {
    Dyadic d(seed);
    std::vector<Triangle> out;
    for (int i = 0; i < count; ++i) {
        const Vec3 c = d.point(0, 8, 4);
        Triangle t{c, c + Vec3{d.grid(-1, 1, 4), d.grid(-1, 1, 4), d.grid(-1, 1, 4)},
                   c + Vec3{d.grid(-1, 1, 4), d.grid(-1, 1, 4), d.grid(-1, 1, 4)}};
        const int kind = d.between(0, 5);
        if (kind < 3) {  // axis-aligned: all three vertices in one plane (flat cells)
            t.v1[kind] = c[kind];
            t.v2[kind] = c[kind];
        }
        out.push_back(t);
        if (d.between(0, 9) == 0) out.push_back(t);  // duplicates: tie-break by prim id
    }
    return out;
}

// ---------------------------------------------------------------------------------
// Observers and runners.

struct LeafLog : TraversalStats {
    std::vector<std::array<std::uint32_t, 3>> visited;
    void leaf(std::uint32_t index, const Node& node, float t0, float t1) {
        TraversalStats::leaf(index, node, t0, t1);
        visited.push_back({index, bits(t0), bits(t1)});
    }
};

template <class V>
typename V::Data prepared(const TreeView& tree) {
    typename V::Data data{};
    EXPECT_EQ(V::prepare(tree, {}, data), Status::ok) << V::name;
    return data;
}

template <class V, Query Q>
Hit run(const TestScene& scene, const typename V::Data& data, const Ray& ray, LeafLog& log) {
    return kdtrav::trace<V, Q>(data, scene.triangles, ray, log);
}

template <class... Vs>
struct TypeList {};

template <class... Vs, class F>
void for_each_type(TypeList<Vs...>, F&& f) {
    (f.template operator()<Vs>(), ...);
}

template <template <std::uint32_t> class T>
using AllN = TypeList<T<1>, T<2>, T<3>, T<4>, T<5>, T<6>, T<7>, T<8>>;

template <class... A, class... B>
constexpr TypeList<A..., B...> concat(TypeList<A...>, TypeList<B...>) {
    return {};
}

using StacklessVariants = decltype(concat(
    concat(TypeList<Sequential, Pushdown>{}, AllN<ShortStackRestartT>{}),
    concat(AllN<ShortStackPushdownT>{}, AllN<StackSpillingT>{})));

// What one variant did on one scene, summed over its rays.
struct Totals {
    TraversalStats stats;
    std::uint64_t rays = 0;
    std::uint64_t failures = 0;
};

std::string describe(const Ray& r) {
    char buf[256];
    std::snprintf(buf, sizeof buf, "org (%a %a %a) dir (%a %a %a) t [%a, %a]", r.org[0], r.org[1], r.org[2], r.dir[0],
                  r.dir[1], r.dir[2], r.tmin, r.tmax);
    return buf;
}

// What the references say about one ray: brute force's closest and any hit, and the
// leaves recursive-direction visits.
struct Reference {
    Hit closest;
    bool any = false;
    std::vector<std::array<std::uint32_t, 3>> leaves;
};

Reference reference(const TestScene& scene, const Ray& ray) {
    const BruteForce::Data brute = prepared<BruteForce>(scene.tree);
    const RecursiveDirection::Data recursive = prepared<RecursiveDirection>(scene.tree);
    LeafLog brute_log, brute_any_log, recursive_log;
    Reference r;
    r.closest = run<BruteForce, Query::closest_hit>(scene, brute, ray, brute_log);
    r.any = run<BruteForce, Query::any_hit>(scene, brute, ray, brute_any_log).found();
    run<RecursiveDirection, Query::closest_hit>(scene, recursive, ray, recursive_log);
    r.leaves = std::move(recursive_log.visited);
    return r;
}

// Checks one variant on one ray against the references; reports the first few
// mismatches of a scene.
template <class V>
bool check_ray(const TestScene& scene, const typename V::Data& data, const Ray& ray, const Reference& ref,
               Totals& totals) {
    LeafLog log, any_log;
    const Hit got = run<V, Query::closest_hit>(scene, data, ray, log);
    const Hit got_any = run<V, Query::any_hit>(scene, data, ray, any_log);

    const std::uint64_t nodes = scene.tree.nodes.size(), depth = scene.tree.depth;
    const auto within_bounds = [&](const TraversalStats& s) {
        return s.steps() <= nodes + s.restarts * depth && s.restarts <= s.leaves && s.steps() <= V::max_steps(data);
    };
    ++totals.rays;
    totals.stats.add(log);
    const bool ok = bits(got.t) == bits(ref.closest.t) && got.prim == ref.closest.prim && got_any.found() == ref.any &&
                    within_bounds(log) && within_bounds(any_log) && log.visited == ref.leaves;
    if (!ok && ++totals.failures <= 3) {
        ADD_FAILURE() << V::name << " on " << scene.name << ", ray " << describe(ray) << "\n  closest: got t=" << got.t
                      << " prim=" << got.prim << ", brute force t=" << ref.closest.t << " prim=" << ref.closest.prim
                      << "\n  any: got " << got_any.found() << ", brute force " << ref.any << "\n  steps "
                      << log.steps() << " (any-hit " << any_log.steps() << "), restarts " << log.restarts
                      << ", leaves " << log.leaves << ", max_steps " << V::max_steps(data) << ", nodes " << nodes
                      << ", depth " << depth << "\n  leaves " << log.visited.size() << " vs recursive "
                      << ref.leaves.size() << (log.visited == ref.leaves ? " (same)" : " (DIFFERENT)");
    }
    return ok;
}

// Every variant, every ray.
void check_all(const TestScene& scene, const std::vector<Ray>& rays) {
    std::vector<Reference> refs;
    refs.reserve(rays.size());
    for (const Ray& ray : rays) refs.push_back(reference(scene, ray));
    for_each_type(StacklessVariants{}, [&]<class V>() {
        const typename V::Data data = prepared<V>(scene.tree);
        Totals totals;
        for (std::size_t i = 0; i < rays.size(); ++i) check_ray<V>(scene, data, rays[i], refs[i], totals);
        EXPECT_EQ(totals.failures, 0u) << V::name << " on " << scene.name << ": " << totals.failures << " of "
                                       << totals.rays << " rays wrong";
    });
}

// Origins from a coordinate set, directions with components in {-1, -0, 0, 1, 2}
// (the zero vector excluded), two tmin and two tmax choices.
std::vector<Ray> lattice_rays(const std::vector<float>& coords, const std::vector<float>& tmins,
                              const std::vector<float>& tmaxs) {
    const float comps[] = {-1.0f, -0.0f, 0.0f, 1.0f, 2.0f};
    std::vector<Ray> rays;
    for (float x : coords)
        for (float y : coords)
            for (float z : coords)
                for (float dx : comps)
                    for (float dy : comps)
                        for (float dz : comps) {
                            if (dx == 0.0f && dy == 0.0f && dz == 0.0f) continue;
                            for (float tmin : tmins)
                                for (float tmax : tmaxs)
                                    if (tmin <= tmax) rays.push_back({{x, y, z}, {dx, dy, dz}, tmin, tmax});
                        }
    return rays;
}

// ---------------------------------------------------------------------------------
// The weak-spot scenes.

// Flat cells: two splits at x = 2 (the cells [2,2] x ...), split again in y at 1, twice
// (a cell flat in x and y: a segment), and in z; triangles lying in those planes.
void flat_cell_scene(TestScene& s) {
    const Sketch sketch = split(
        0, 2.0f,
        split(0, 2.0f, split(1, 1.0f, leaf(), leaf()),
              split(1, 1.0f, split(1, 1.0f, leaf(), leaf()), split(2, 3.0f, leaf(), leaf()))),
        split(0, 2.0f, split(2, 3.0f, split(2, 3.0f, leaf(), leaf()), leaf()), split(1, 3.0f, leaf(), leaf())));
    std::vector<Triangle> tris = {
        {{2, 0.5f, 0.5f}, {2, 1.5f, 0.5f}, {2, 0.5f, 1.5f}},     // in the plane x = 2
        {{2, 1, 2}, {2, 3, 2}, {2, 1, 3.5f}},                    // x = 2, edge on y = 1
        {{0.5f, 1, 0.5f}, {3.5f, 1, 0.5f}, {2, 1, 3.5f}},        // in y = 1
        {{1, 1, 3}, {3, 1, 3}, {2, 3, 3}},                       // in z = 3
        {{0.3f, 0.2f, 0.1f}, {3.7f, 3.5f, 0.4f}, {1, 3.9f, 3.8f}},  // general
        {{2, 1, 2}, {2.25f, 1, 2}, {2, 1.25f, 2}},               // in z = 2, vertex on the line x=2,y=1
        {{1, 1, 1}, {2, 2, 2}, {3, 3, 3}},                       // degenerate (zero area)
        {{2, 0.5f, 0.5f}, {2, 1.5f, 0.5f}, {2, 0.5f, 1.5f}},     // duplicate of 0
        {{2, 2, 1}, {2, 2, 1}, {2, 2, 1}},                       // a point in the flat cell
    };
    make_hand_scene(s, "flat cells", sketch, Box{{0, 0, 0}, {4, 4, 4}}, std::move(tris));
}

// The scene box has zero extent in z, and the tree splits on z at that very position:
// both children are the same flat cell, so every ray's exit from one equals its entry
// into the other.
void zero_extent_scene(TestScene& s) {
    const Sketch sketch =
        split(0, 2.0f, split(2, 1.0f, split(1, 2.0f, leaf(), leaf()), split(2, 1.0f, leaf(), leaf())),
              split(1, 1.0f, leaf(), split(2, 1.0f, leaf(), split(0, 3.0f, leaf(), leaf()))));
    std::vector<Triangle> tris = {
        {{0.5f, 0.5f, 1}, {1.5f, 0.5f, 1}, {0.5f, 3.5f, 1}},
        {{2, 0, 1}, {4, 0, 1}, {2, 4, 1}},
        {{3, 1, 1}, {3.5f, 3, 1}, {2.5f, 3, 1}},
        {{1, 1, 1}, {3, 1, 1}, {2, 2, 1}},
        {{2, 1, 1}, {2, 3, 1}, {3, 3, 1}},  // an edge on the split x = 2
    };
    make_hand_scene(s, "zero extent", sketch, Box{{0, 0, 1}, {4, 4, 1}}, std::move(tris));
}

// A chain of 40 splits all at x = 2, alternating sides, each with a y split beside it:
// 40 nested flat cells, deeper than any short stack, that a ray across x = 2 enters and
// leaves at one parameter.
Sketch flat_chain(int k) {
    if (k == 0) return split(1, 2.0f, leaf(), leaf());
    if (k % 2) return split(0, 2.0f, flat_chain(k - 1), split(1, 2.0f, leaf(), leaf()));
    return split(0, 2.0f, split(1, 2.0f, leaf(), leaf()), flat_chain(k - 1));
}
void flat_chain_scene(TestScene& s) {
    std::vector<Triangle> tris = {
        {{2, 1, 1}, {2, 3, 1}, {2, 1, 3}},
        {{2, 2, 2}, {2, 3, 3}, {2, 2, 3}},
        {{1, 2, 0}, {3, 2, 0}, {2, 2, 4}},  // in y = 2
        {{0, 0, 0}, {4, 4, 0}, {4, 0, 4}},
    };
    make_hand_scene(s, "flat chain", flat_chain(40), Box{{0, 0, 0}, {4, 4, 4}}, std::move(tris));
}

// A balanced 4 x 4 x 4 lattice (splits at 1, 2, 3 on every axis): diagonal rays through
// lattice points touch cells in a single point (exit == entry). Small triangles at
// lattice points, axis-aligned through them or with a vertex on them.
void lattice_scene(TestScene& s) {
    // Splits on x at 2 then 1 | 3, then the same on y, then on z: 64 cells of size 1.
    std::function<Sketch(int)> level = [&](int axis) -> Sketch {
        if (axis == 3) return leaf();
        return split(axis, 2.0f, split(axis, 1.0f, level(axis + 1), level(axis + 1)),
                     split(axis, 3.0f, level(axis + 1), level(axis + 1)));
    };
    std::vector<Triangle> tris;
    Dyadic d(7);
    for (int i = 0; i < 40; ++i) {
        // Lattice points inside, so that the triangles stay inside the scene box.
        const Vec3 c{static_cast<float>(d.between(1, 3)), static_cast<float>(d.between(1, 3)),
                     static_cast<float>(d.between(1, 3))};
        const int kind = d.between(0, 3);
        Vec3 a = c, b = c;
        if (kind == 3) {  // a triangle with a vertex on the lattice point
            a = c + Vec3{0.5f, 0.25f, 0};
            b = c + Vec3{0, 0.5f, 0.25f};
        } else {  // axis-aligned, through the lattice point
            const int u = (kind + 1) % 3, v = (kind + 2) % 3;
            a[u] += 0.5f;
            b[v] += 0.5f;
            a[v] -= 0.25f;
        }
        tris.push_back({c, a, b});
    }
    make_hand_scene(s, "lattice", level(0), Box{{0, 0, 0}, {4, 4, 4}}, std::move(tris));
}

// ---------------------------------------------------------------------------------

TEST(StacklessVariants, Names) {
    EXPECT_STREQ(Sequential::name, "sequential");
    EXPECT_STREQ(Pushdown::name, "pushdown");
    EXPECT_STREQ(ShortStackRestart::name, "short-stack-restart");
    EXPECT_STREQ(ShortStackPushdown::name, "short-stack-pushdown");
    EXPECT_STREQ(StackSpilling::name, "stack-spilling");
    EXPECT_STREQ(ShortStackRestartT<1>::name, "short-stack-restart-1");
    EXPECT_STREQ(ShortStackPushdownT<8>::name, "short-stack-pushdown-8");
    EXPECT_STREQ(StackSpillingT<5>::name, "stack-spilling-5");
    for (const char* n : {"sequential", "pushdown", "short-stack-restart", "short-stack-pushdown", "stack-spilling"})
        EXPECT_TRUE(with_variant(n, []<class V>() {})) << n << " is not registered";
}

TEST(StacklessVariants, FlatCells) {
    TestScene s;
    flat_cell_scene(s);
    check_all(s, lattice_rays({-1, 0, 1, 2, 3, 4, 5, 2.5f}, {0, 0.5f}, {kInf, 1}));
}

TEST(StacklessVariants, ZeroExtentCells) {
    TestScene s;
    zero_extent_scene(s);
    check_all(s, lattice_rays({-1, 0, 1, 2, 3, 5}, {0, 1}, {kInf, 1}));
}

TEST(StacklessVariants, FlatChainDeeperThanShortStacks) {
    TestScene s;
    flat_chain_scene(s);
    ASSERT_GT(s.tree.depth, 40u);
    check_all(s, lattice_rays({-1, 0, 1, 2, 3, 5}, {0}, {kInf, 1}));
}

TEST(StacklessVariants, LatticeCornersExitEqualsEntry) {
    TestScene s;
    lattice_scene(s);
    check_all(s, lattice_rays({-1, 0, 1, 2, 4, 5}, {0, 1}, {kInf, 2}));
}

// Random built scenes on a dyadic grid; rays from grid points (many on split planes,
// the builder's splits are at vertex coordinates) with small-integer directions.
std::vector<Ray> random_rays(std::uint32_t seed, int count) {
    Dyadic d(seed);
    std::vector<Ray> rays;
    const float zeros[] = {0.0f, -0.0f};
    while (static_cast<int>(rays.size()) < count) {
        Ray r;
        r.org = d.point(-1, 9, 4);
        for (int k = 0; k < 3; ++k) {
            const int c = d.between(-3, 3);
            r.dir[k] = c == 0 ? zeros[d.between(0, 1)] : static_cast<float>(c) / static_cast<float>(d.between(1, 4));
        }
        if (r.dir[0] == 0.0f && r.dir[1] == 0.0f && r.dir[2] == 0.0f) continue;
        if (d.between(0, 3) == 0) r.tmin = d.grid(0, 2, 4);
        if (d.between(0, 2) == 0) r.tmax = r.tmin + d.grid(0, 4, 4);
        rays.push_back(r);
    }
    return rays;
}

TEST(StacklessVariants, RandomBuiltScenes) {
    for (std::uint32_t seed : {1u, 2u, 3u}) {
        TestScene s;
        make_built_scene(s, "random grid " + std::to_string(seed), random_grid_triangles(seed, 300));
        check_all(s, random_rays(seed * 977u, 1500));
    }
}

// Malformed rays are misses without a step (root_interval).
TEST(StacklessVariants, MalformedRaysMiss) {
    TestScene s;
    flat_cell_scene(s);
    const std::vector<Ray> bad = {
        {{kNaN, 1, 1}, {1, 0, 0}, 0, kInf}, {{1, 1, 1}, {kInf, 0, 0}, 0, kInf}, {{1, 1, 1}, {0, -0.0f, 0}, 0, kInf},
        {{1, 1, 1}, {1, 0, 0}, -1, kInf},   {{1, 1, 1}, {1, 0, 0}, 2, 1},       {{1, 1, 1}, {1, 0, 0}, 0, kNaN},
        {{1, 1, 1}, {kNaN, 1, 0}, 0, 5},
    };
    for_each_type(StacklessVariants{}, [&]<class V>() {
        const typename V::Data data = prepared<V>(s.tree);
        for (const Ray& r : bad) {
            LeafLog log;
            const Hit h = run<V, Query::closest_hit>(s, data, r, log);
            EXPECT_FALSE(h.found()) << V::name << " " << describe(r);
            EXPECT_EQ(log.steps(), 0u) << V::name << " " << describe(r);
        }
    });
}

// ---------------------------------------------------------------------------------
// The mechanisms do what they claim: restarts where expected, none where not; push-down
// never costs more than restarting from the root; spilling costs what the full stack
// costs; short stacks never hold more than N.

template <class V>
Totals totals_on(const TestScene& s, const std::vector<Ray>& rays) {
    const typename V::Data data = prepared<V>(s.tree);
    Totals t;
    for (const Ray& r : rays) {
        LeafLog log;
        run<V, Query::closest_hit>(s, data, r, log);
        t.stats.add(log);
        ++t.rays;
    }
    return t;
}

// `deep`: the scene is deep enough that a one-entry stack must overflow on these rays.
template <std::uint32_t N>
void check_mechanisms(const TestScene& s, const std::vector<Ray>& rays, bool deep) {
    const Totals rec = totals_on<RecursiveDirection>(s, rays);
    const Totals seq = totals_on<Sequential>(s, rays);
    const Totals push = totals_on<Pushdown>(s, rays);
    const Totals ssr = totals_on<ShortStackRestartT<N>>(s, rays);
    const Totals ssp = totals_on<ShortStackPushdownT<N>>(s, rays);
    const Totals spill = totals_on<StackSpillingT<N>>(s, rays);
    SCOPED_TRACE(s.name + ", N = " + std::to_string(N));

    // The same leaves as the full stack (checked per ray above), so only the walks differ.
    for (const Totals* t : {&seq, &push, &ssr, &ssp, &spill}) EXPECT_EQ(t->stats.leaves, rec.stats.leaves);
    // kd-restart and push-down relocate every leaf after the first of each ray.
    EXPECT_GE(seq.stats.restarts + seq.rays, seq.stats.leaves);
    EXPECT_EQ(push.stats.restarts, seq.stats.restarts);
    EXPECT_LE(push.stats.steps(), seq.stats.steps());
    EXPECT_LT(push.stats.steps(), seq.stats.steps()) << "push-down should save some walking";
    // Short stacks restart at the same moments from the root or the push-down node.
    EXPECT_EQ(ssp.stats.restarts, ssr.stats.restarts);
    EXPECT_LE(ssp.stats.steps(), ssr.stats.steps());
    EXPECT_LE(ssr.stats.steps(), seq.stats.steps());
    EXPECT_LE(ssr.stats.stack_high_water, N);
    if (N >= s.tree.depth) {
        EXPECT_EQ(ssr.stats.restarts, 0u);
        EXPECT_EQ(ssr.stats.steps(), rec.stats.steps());
    }
    // Spilling never restarts and enters exactly the nodes the full stack enters.
    EXPECT_EQ(spill.stats.restarts, 0u);
    EXPECT_EQ(spill.stats.steps(), rec.stats.steps());
    // Entries that start beyond the best hit are not even pushed (detail/ray_order_engine.hpp, record()).
    EXPECT_LE(spill.stats.stack_high_water, rec.stats.stack_high_water);
    if (N == 1 && deep) {
        EXPECT_GT(ssr.stats.restarts, 0u) << "a one-entry stack must overflow on this scene";
        EXPECT_GT(spill.stats.spills, 0u);
    }
    if (rec.stats.stack_high_water <= N) {
        EXPECT_EQ(spill.stats.spills, 0u);
    }
}

TEST(StacklessVariants, MechanismsOnFlatChain) {
    TestScene s;
    flat_chain_scene(s);
    const std::vector<Ray> rays = lattice_rays({-1, 1, 2, 3, 5}, {0}, {kInf});
    [&]<std::uint32_t... N>(std::integer_sequence<std::uint32_t, N...>) {
        (check_mechanisms<N + 1>(s, rays, true), ...);
    }(std::make_integer_sequence<std::uint32_t, 8>{});
}

// Depth 4: stacks of 4..8 entries never overflow, so they never restart.
TEST(StacklessVariants, MechanismsOnShallowFlatCells) {
    TestScene s;
    flat_cell_scene(s);
    ASSERT_EQ(s.tree.depth, 4u);
    const std::vector<Ray> rays = lattice_rays({-1, 1, 2, 3, 5}, {0}, {kInf});
    [&]<std::uint32_t... N>(std::integer_sequence<std::uint32_t, N...>) {
        (check_mechanisms<N + 1>(s, rays, false), ...);
    }(std::make_integer_sequence<std::uint32_t, 8>{});
}

TEST(StacklessVariants, MechanismsOnRandomScene) {
    TestScene s;
    make_built_scene(s, "random grid 4", random_grid_triangles(4, 1000));
    const std::vector<Ray> rays = random_rays(4, 1000);
    [&]<std::uint32_t... N>(std::integer_sequence<std::uint32_t, N...>) {
        (check_mechanisms<N + 1>(s, rays, true), ...);
    }(std::make_integer_sequence<std::uint32_t, 8>{});
}

// A ray running inside the flat cells of the chain: in the plane x = 2 (direction 0 in
// x), crossing every y split; and one across them with exit == entry at every flat cell.
TEST(StacklessVariants, RaysInsideAndAcrossFlatCellsTerminate) {
    TestScene s;
    flat_chain_scene(s);
    const std::vector<Ray> rays = {
        {{2, -1, 2}, {0, 1, 0}, 0, kInf},       {{2, 5, 2}, {-0.0f, -1, 0}, 0, kInf},
        {{2, 2, 2}, {0, 0, 1}, 0, kInf},        {{2, 2, 2}, {0.0f, -0.0f, -1}, 0, kInf},
        {{-1, 1.5f, 2}, {1, 0, 0}, 0, kInf},    {{5, 2, 2}, {-1, 0, 0}, 0, kInf},
        {{0, 0, 0}, {1, 1, 1}, 0, kInf},        {{2, 2, 0}, {0, 0, 1}, 1, 1},
    };
    for_each_type(StacklessVariants{}, [&]<class V>() {
        const typename V::Data data = prepared<V>(s.tree);
        for (const Ray& r : rays) {
            LeafLog log;
            run<V, Query::closest_hit>(s, data, r, log);
            EXPECT_LE(log.steps(), V::max_steps(data)) << V::name << " " << describe(r);
        }
    });
    check_all(s, rays);
}

}  // namespace
}  // namespace kdtrav
