// SPDX-License-Identifier: Apache-2.0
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

#include <cstdint>
#include <cstdio>
#include <functional>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "kdtrav/kdtrav.hpp"
#include "kdtrav/variants/pushdown.hpp"
#include "kdtrav/variants/sequential.hpp"
#include "kdtrav/variants/short_stack.hpp"
#include "kdtrav/variants/stack_spilling.hpp"
#include "mesh.hpp"  // support::bounds_of
#include "testkit/describe.hpp"
#include "testkit/rays.hpp"
#include "testkit/reference.hpp"
#include "testkit/rng.hpp"
#include "testkit/trees.hpp"
#include "testkit/variant_types.hpp"
#include "testkit/visit_log.hpp"

namespace kdtrav {

using namespace kdtrav::detail;
namespace {

using testkit::bits;
using testkit::describe;
using testkit::HandNode;
using testkit::LeafVisit;
using testkit::prepared;
using testkit::Rng;
using testkit::VisitLog;

constexpr float kInf = std::numeric_limits<float>::infinity();

// ---------------------------------------------------------------------------------
// Scenes: a hand-written tree or a built one over its triangles. Not copyable: the
// view points into the tree it was made from.

struct TestScene {
    std::string name;
    testkit::HandTree hand;   // hand-written scenes
    testkit::TestTree built;  // built scenes
    std::span<const Triangle> triangles;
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
Sketch split(int axis, float pos, Sketch left, Sketch right) {
    return {axis, pos, {std::move(left), std::move(right)}};
}

// The sketch in preorder, as testkit::make_hand_tree takes it.
void flatten(const Sketch& s, std::vector<HandNode>& out) {
    if (s.kids.empty()) {
        out.push_back(HandNode::make_leaf());
        return;
    }
    out.push_back(HandNode::inner(s.axis, s.split));
    flatten(s.kids[0], out);
    flatten(s.kids[1], out);
}

// Leaves reference every triangle whose bounding box meets their closed cell: a
// superset of the triangles that touch it, so reference completeness (RC,
// docs/contract.md) holds.
void make_hand_scene(TestScene& scene, std::string name, const Sketch& sketch, const Box& bounds,
                     std::vector<Triangle> triangles) {
    scene.name = std::move(name);
    for (const Triangle& t : triangles) {
        const Box b = support::bounds_of(t);
        ASSERT_TRUE(bounds.contains(b.lo) && bounds.contains(b.hi)) << scene.name << ": a triangle outside the box";
    }
    std::vector<HandNode> preorder;
    flatten(sketch, preorder);
    scene.hand = testkit::make_hand_tree(std::move(triangles), bounds, preorder);
    scene.triangles = scene.hand.triangles;
    scene.tree = scene.hand.view;
    ASSERT_EQ(validate_tree(scene.tree), Status::ok) << scene.name;
}

void make_built_scene(TestScene& scene, std::string name, std::vector<Triangle> triangles) {
    scene.name = std::move(name);
    scene.built = testkit::build_test_tree(std::move(triangles));
    ASSERT_TRUE(scene.built.ok()) << scene.name;
    scene.triangles = scene.built.triangles;
    scene.tree = scene.built.tree();
    ASSERT_EQ(validate_tree(scene.tree), Status::ok) << scene.name;
}

// Triangles with vertices on the 1/4 grid of [0, 8]^3, half of them axis-aligned
// (flat cells), some duplicated (ties broken by the primitive id).
std::vector<Triangle> random_grid_triangles(std::uint32_t seed, int count) {
    Rng rng(seed);
    auto offset = [&] {
        const float x = rng.grid(-1, 1, 4), y = rng.grid(-1, 1, 4);
        return Vec3{x, y, rng.grid(-1, 1, 4)};
    };
    std::vector<Triangle> out;
    for (int i = 0; i < count; ++i) {
        const float cx = rng.grid(0, 8, 4), cy = rng.grid(0, 8, 4);
        const Vec3 c{cx, cy, rng.grid(0, 8, 4)};
        const Vec3 b = c + offset();
        Triangle t{c, b, c + offset()};
        const int kind = rng.between(0, 5);
        if (kind < 3) {  // axis-aligned: all three vertices in one plane (flat cells)
            t.v1[kind] = c[kind];
            t.v2[kind] = c[kind];
        }
        out.push_back(t);
        if (rng.between(0, 9) == 0) out.push_back(t);  // duplicates: tie-break by prim id
    }
    return out;
}

template <class V, Query Q>
Hit run(const TestScene& scene, const typename V::Data& data, const Ray& ray, VisitLog& log) {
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

using StacklessVariants = decltype(concat(concat(TypeList<Sequential, Pushdown>{}, AllN<ShortStackRestartT>{}),
                                          concat(AllN<ShortStackPushdownT>{}, AllN<StackSpillingT>{})));

// What one variant did on one scene, summed over its rays.
struct Totals {
    TraversalStats stats;
    std::uint64_t rays = 0;
    std::uint64_t failures = 0;
};

// What the references say about one ray: brute force's closest and any hit, and the
// leaves recursive-direction visits.
struct Reference {
    Hit closest;
    bool any = false;
    std::vector<LeafVisit> leaves;
};

Reference reference(const TestScene& scene, const Ray& ray) {
    const auto recursive = prepared<RecursiveDirection>(scene.tree);
    VisitLog recursive_log;
    Reference r;
    r.closest = testkit::brute_force(scene.triangles, ray);
    r.any = testkit::brute_force(scene.triangles, ray, Query::any_hit).found();
    run<RecursiveDirection, Query::closest_hit>(scene, recursive.data, ray, recursive_log);
    r.leaves = std::move(recursive_log.visited);
    return r;
}

// Checks one variant on one ray against the references; reports the first few
// mismatches of a scene.
template <class V>
bool check_ray(const TestScene& scene, const typename V::Data& data, const Ray& ray, const Reference& ref,
               Totals& totals) {
    VisitLog log, any_log;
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
        ADD_FAILURE() << V::name << " on " << scene.name << ", ray " << describe(ray) << "\n  closest: got "
                      << describe(got) << ", brute force " << describe(ref.closest) << "\n  any: got "
                      << got_any.found() << ", brute force " << ref.any << "\n  steps " << log.steps() << " (any-hit "
                      << any_log.steps() << "), restarts " << log.restarts << ", leaves " << log.leaves
                      << ", max_steps " << V::max_steps(data) << ", nodes " << nodes << ", depth " << depth
                      << "\n  leaves " << log.visited.size() << " vs recursive " << ref.leaves.size()
                      << (log.visited == ref.leaves ? " (same)" : " (DIFFERENT)");
    }
    return ok;
}

// Every variant, every ray.
void check_all(const TestScene& scene, const std::vector<Ray>& rays) {
    std::vector<Reference> refs;
    refs.reserve(rays.size());
    for (const Ray& ray : rays) refs.push_back(reference(scene, ray));
    for_each_type(StacklessVariants{}, [&]<class V>() {
        const auto p = prepared<V>(scene.tree);
        Totals totals;
        for (std::size_t i = 0; i < rays.size(); ++i) check_ray<V>(scene, p.data, rays[i], refs[i], totals);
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
    const Sketch sketch =
        split(0, 2.0f,
              split(0, 2.0f, split(1, 1.0f, leaf(), leaf()),
                    split(1, 1.0f, split(1, 1.0f, leaf(), leaf()), split(2, 3.0f, leaf(), leaf()))),
              split(0, 2.0f, split(2, 3.0f, split(2, 3.0f, leaf(), leaf()), leaf()), split(1, 3.0f, leaf(), leaf())));
    std::vector<Triangle> tris = {
        {{2, 0.5f, 0.5f}, {2, 1.5f, 0.5f}, {2, 0.5f, 1.5f}},        // in the plane x = 2
        {{2, 1, 2}, {2, 3, 2}, {2, 1, 3.5f}},                       // x = 2, edge on y = 1
        {{0.5f, 1, 0.5f}, {3.5f, 1, 0.5f}, {2, 1, 3.5f}},           // in y = 1
        {{1, 1, 3}, {3, 1, 3}, {2, 3, 3}},                          // in z = 3
        {{0.3f, 0.2f, 0.1f}, {3.7f, 3.5f, 0.4f}, {1, 3.9f, 3.8f}},  // general
        {{2, 1, 2}, {2.25f, 1, 2}, {2, 1.25f, 2}},                  // in z = 2, vertex on the line x=2,y=1
        {{1, 1, 1}, {2, 2, 2}, {3, 3, 3}},                          // degenerate (zero area)
        {{2, 0.5f, 0.5f}, {2, 1.5f, 0.5f}, {2, 0.5f, 1.5f}},        // duplicate of 0
        {{2, 2, 1}, {2, 2, 1}, {2, 2, 1}},                          // a point in the flat cell
    };
    make_hand_scene(s, "flat cells", sketch, Box{{0, 0, 0}, {4, 4, 4}}, std::move(tris));
}

// The scene box has zero extent in z, and the tree splits on z at that very position:
// both children are the same flat cell, so every ray's exit from one equals its entry
// into the other.
void zero_extent_scene(TestScene& s) {
    const Sketch sketch = split(0, 2.0f, split(2, 1.0f, split(1, 2.0f, leaf(), leaf()), split(2, 1.0f, leaf(), leaf())),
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
    Rng rng(7);
    for (int i = 0; i < 40; ++i) {
        // Lattice points inside, so that the triangles stay inside the scene box.
        const Vec3 c{static_cast<float>(rng.between(1, 3)), static_cast<float>(rng.between(1, 3)),
                     static_cast<float>(rng.between(1, 3))};
        const int kind = rng.between(0, 3);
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
std::vector<Ray> grid_rays(std::uint32_t seed, int count) {
    Rng rng(seed);
    std::vector<Ray> rays;
    while (static_cast<int>(rays.size()) < count) {
        Ray r;
        for (int a = 0; a < 3; ++a) r.org[a] = rng.grid(-1, 9, 4);
        for (int k = 0; k < 3; ++k) {
            const int c = rng.between(-3, 3);
            r.dir[k] = c == 0 ? rng.signed_zero() : static_cast<float>(c) / static_cast<float>(rng.between(1, 4));
        }
        if (r.dir[0] == 0.0f && r.dir[1] == 0.0f && r.dir[2] == 0.0f) continue;
        if (rng.between(0, 3) == 0) r.tmin = rng.grid(0, 2, 4);
        if (rng.between(0, 2) == 0) r.tmax = r.tmin + rng.grid(0, 4, 4);
        rays.push_back(r);
    }
    return rays;
}

TEST(StacklessVariants, RandomBuiltScenes) {
    for (std::uint32_t seed : {1u, 2u, 3u}) {
        TestScene s;
        make_built_scene(s, "random grid " + std::to_string(seed), random_grid_triangles(seed, 300));
        check_all(s, grid_rays(seed * 977u, 1500));
    }
}

// Malformed rays are misses without a step (root_interval).
TEST(StacklessVariants, MalformedRaysMiss) {
    TestScene s;
    flat_cell_scene(s);
    for_each_type(StacklessVariants{}, [&]<class V>() {
        const auto p = prepared<V>(s.tree);
        for (const Ray& r : testkit::malformed_rays()) {
            VisitLog log;
            const Hit h = run<V, Query::closest_hit>(s, p.data, r, log);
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
    const auto p = prepared<V>(s.tree);
    Totals t;
    for (const Ray& r : rays) {
        VisitLog log;
        run<V, Query::closest_hit>(s, p.data, r, log);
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
    }
    (std::make_integer_sequence<std::uint32_t, 8>{});
}

// Depth 4: stacks of 4..8 entries never overflow, so they never restart.
TEST(StacklessVariants, MechanismsOnShallowFlatCells) {
    TestScene s;
    flat_cell_scene(s);
    ASSERT_EQ(s.tree.depth, 4u);
    const std::vector<Ray> rays = lattice_rays({-1, 1, 2, 3, 5}, {0}, {kInf});
    [&]<std::uint32_t... N>(std::integer_sequence<std::uint32_t, N...>) {
        (check_mechanisms<N + 1>(s, rays, false), ...);
    }
    (std::make_integer_sequence<std::uint32_t, 8>{});
}

TEST(StacklessVariants, MechanismsOnRandomScene) {
    TestScene s;
    make_built_scene(s, "random grid 4", random_grid_triangles(4, 1000));
    const std::vector<Ray> rays = grid_rays(4, 1000);
    [&]<std::uint32_t... N>(std::integer_sequence<std::uint32_t, N...>) {
        (check_mechanisms<N + 1>(s, rays, true), ...);
    }
    (std::make_integer_sequence<std::uint32_t, 8>{});
}

// A ray running inside the flat cells of the chain: in the plane x = 2 (direction 0 in
// x), crossing every y split; and one across them with exit == entry at every flat cell.
TEST(StacklessVariants, RaysInsideAndAcrossFlatCellsTerminate) {
    TestScene s;
    flat_chain_scene(s);
    const std::vector<Ray> rays = {
        {{2, -1, 2}, {0, 1, 0}, 0, kInf},        {{2, 5, 2}, {-0.0f, -1, 0}, 0, kInf}, {{2, 2, 2}, {0, 0, 1}, 0, kInf},
        {{2, 2, 2}, {0.0f, -0.0f, -1}, 0, kInf}, {{-1, 1.5f, 2}, {1, 0, 0}, 0, kInf},  {{5, 2, 2}, {-1, 0, 0}, 0, kInf},
        {{0, 0, 0}, {1, 1, 1}, 0, kInf},         {{2, 2, 0}, {0, 0, 1}, 1, 1},
    };
    for_each_type(StacklessVariants{}, [&]<class V>() {
        const auto p = prepared<V>(s.tree);
        for (const Ray& r : rays) {
            VisitLog log;
            run<V, Query::closest_hit>(s, p.data, r, log);
            EXPECT_LE(log.steps(), V::max_steps(p.data)) << V::name << " " << describe(r);
        }
    });
    check_all(s, rays);
}

}  // namespace
}  // namespace kdtrav
