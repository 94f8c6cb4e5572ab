// Small deterministic scenes and rays for the core tests.
//
// Everything here is a pure function of its seed: random numbers come from
// std::mt19937 (whose output the standard fixes) turned into floats by explicit integer
// arithmetic, never by std::uniform_real_distribution, whose algorithm the standard
// leaves to the library. The generators lean on the coincidences that break kd-tree
// traversals (docs/contract.md, "Where these bite"): coordinates on a dyadic grid so split planes
// pass through vertices, axis-aligned and coplanar triangles (flat cells), degenerate
// and duplicated triangles, zero and -0 direction components, origins on split planes
// and ray intervals ending exactly at cell boundaries.
#pragma once
#include <cstddef>
#include <cstdint>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "kdtrav/kdtrav.hpp"

namespace kdtrav::test {

// ---------------------------------------------------------------------------------
// Random numbers.

class Rng {
public:
    explicit Rng(std::uint32_t seed) : engine_(seed) {}

    std::uint32_t bits() { return static_cast<std::uint32_t>(engine_()); }
    // Uniform in [0, n) by multiply-shift (n > 0).
    std::uint32_t below(std::uint32_t n) {
        return static_cast<std::uint32_t>((static_cast<std::uint64_t>(bits()) * n) >> 32);
    }
    // Uniform integer in [lo, hi].
    int between(int lo, int hi) { return lo + static_cast<int>(below(static_cast<std::uint32_t>(hi - lo + 1))); }
    // A multiple of 2^-24 in [0, 1): exact in float.
    float unit() { return static_cast<float>(bits() >> 8) * 0x1p-24f; }
    // lo + (hi - lo) * unit(), in [lo, hi].
    float uniform(float lo, float hi) { return lo + (hi - lo) * unit(); }
    // True with probability percent / 100.
    bool chance(std::uint32_t percent) { return below(100) < percent; }
    // A dyadic value k / denominator with k in [lo * denominator, hi * denominator].
    float grid(int lo, int hi, int denominator) {
        return static_cast<float>(between(lo * denominator, hi * denominator)) / static_cast<float>(denominator);
    }

private:
    std::mt19937 engine_;
};

// ---------------------------------------------------------------------------------
// Scenes. Coordinates stay in [-extent, extent] unless said otherwise.

struct Scene {
    std::string name;
    std::vector<Triangle> triangles;
};

// Triangles with random vertices around random centres; sizes up to max_size, and one
// in ten spanning much of the scene (it straddles many splits).
std::vector<Triangle> random_soup(std::uint32_t seed, std::size_t count, float extent = 8.0f, float max_size = 2.0f);

// Axis-aligned boxes (12 triangles each) with corners on a 1/4 grid, so that many box
// faces share planes and the builder makes flat cells on them.
std::vector<Triangle> box_scene(std::uint32_t seed, std::size_t boxes, int extent = 6);

// `layers` planes z = k/2, each holding `per_layer` triangles lying in it, some of them
// duplicated and overlapping.
std::vector<Triangle> coplanar_stack(std::uint32_t seed, std::size_t layers, std::size_t per_layer);

// Every triangle in the plane z = 0 (the whole scene box is flat).
std::vector<Triangle> flat_scene(std::uint32_t seed, std::size_t count);

// Vertices on the dyadic grid {k / denominator : |k| <= extent * denominator}, so that
// split planes coincide with vertex coordinates and rays through grid points pass
// exactly through vertices and edges.
std::vector<Triangle> dyadic_grid_scene(std::uint32_t seed, std::size_t count, int extent = 4, int denominator = 4);

// A mix of ordinary triangles, zero-area ones (three equal points, collinear points),
// exact duplicates and axis-aligned slivers.
std::vector<Triangle> degenerate_scene(std::uint32_t seed, std::size_t count);

// A closed, watertight mesh: the surface of a cube, each face subdivided into n x n
// quads (two triangles each), projected onto the sphere of `radius` around `center`.
// Every vertex is computed from its integer lattice point, so triangles sharing an edge
// share its vertices bit for bit. With n even, the rays from the centre along the axes
// pass exactly through vertices.
std::vector<Triangle> closed_sphere(int n, float radius, Vec3 center);

// The scene scaled so that its largest coordinate magnitude is `magnitude` (a power of
// two factor when magnitude is one, so that the scene's coincidences survive).
std::vector<Triangle> scaled_to(std::vector<Triangle> triangles, float magnitude);

// The fixed list of scenes the builder and traversal tests run on.
std::vector<Scene> standard_scenes();

Box bounds_of(std::span<const Triangle> triangles);

// ---------------------------------------------------------------------------------
// Trees.

// A built tree owning its triangles and arena. Movable (the vectors' buffers move with
// it), not copyable (the view points into the arena).
struct TestTree {
    std::vector<Triangle> triangles;
    std::vector<std::byte> arena;
    BuildResult result;

    TestTree() = default;
    TestTree(TestTree&&) = default;
    TestTree& operator=(TestTree&&) = default;
    TestTree(const TestTree&) = delete;
    TestTree& operator=(const TestTree&) = delete;

    const TreeView& tree() const { return result.tree; }
    bool ok() const { return result.status == Status::ok; }
};

// Builds into an arena of exactly required_bytes().
TestTree build_test_tree(std::vector<Triangle> triangles, const BuildConfig& config = {});

// Every node of a structurally valid tree with its closed cell and depth, in index order.
struct NodeCell {
    std::uint32_t index = 0;
    std::uint32_t depth = 0;
    Box cell;
};
std::vector<NodeCell> node_cells(const TreeView& tree);

// Whether a triangle's bounding box touches a closed box (float comparisons, exact).
bool bbox_touches(const Triangle& triangle, const Box& box);

// A tree written by hand: nodes in depth-first order from a preorder description, leaves
// referencing every triangle whose bounding box touches the leaf's closed cell (a
// superset of the triangles touching it, so reference completeness holds).
struct HandNode {
    bool leaf = true;
    int axis = 0;
    float split = 0.0f;

    static HandNode inner(int axis, float split) { return {false, axis, split}; }
    static HandNode make_leaf() { return {}; }
};
struct HandTree {
    std::vector<Triangle> triangles;
    std::vector<Node> nodes;
    std::vector<std::uint32_t> references;
    TreeView view;  // depth from measure_depth(); points into the vectors above

    HandTree() = default;
    HandTree(HandTree&&) = default;
    HandTree& operator=(HandTree&&) = default;
    HandTree(const HandTree&) = delete;
    HandTree& operator=(const HandTree&) = delete;
};
HandTree make_hand_tree(std::vector<Triangle> triangles, const Box& bounds, std::span<const HandNode> preorder);

// ---------------------------------------------------------------------------------
// Rays. Every generator returns well-formed rays (is_well_formed) except malformed_rays.

// Origins in the scene box enlarged by half its size, random directions; about a third
// of the rays get one or two zero components (+0 or -0), a third tmin > 0, a third a
// finite tmax.
std::vector<Ray> random_rays(Rng& rng, const Box& bounds, std::size_t count);

// Directions +-e_axis (the other components +0 or -0), origins on the dyadic grid and on
// vertex coordinates.
std::vector<Ray> axis_aligned_rays(Rng& rng, const Box& bounds, std::span<const Triangle> triangles, std::size_t count);

// Rays from random origins aimed at random interior points of triangles (most of them
// hit something).
std::vector<Ray> aimed_rays(Rng& rng, const Box& bounds, std::span<const Triangle> triangles, std::size_t count);

// Rays aimed exactly at vertices and edge midpoints from random and grid origins.
std::vector<Ray> vertex_rays(Rng& rng, const Box& bounds, std::span<const Triangle> triangles, std::size_t count);

// Origins exactly on the split plane of an inner node of the tree, inside the node's
// cell; half of them with dir[axis] = +0 or -0, i.e. lying in the plane.
std::vector<Ray> split_plane_rays(Rng& rng, const TreeView& tree, std::size_t count);

// Random rays whose tmin or tmax is the computed distance to a split plane or cell face
// (the library's own formula and the correctly rounded quotient, plus or minus an ulp).
std::vector<Ray> cell_boundary_rays(Rng& rng, const TreeView& tree, std::size_t count);

// All of the above, in proportions suitable for comparing variants with brute force.
std::vector<Ray> mixed_rays(std::uint32_t seed, const TreeView& tree, std::span<const Triangle> triangles,
                            std::size_t count);

// Rays that are not well-formed: NaN and infinite components, the zero direction
// (with +0 and -0), tmin > tmax, negative or NaN tmin, NaN tmax.
std::vector<Ray> malformed_rays();

// "org=(..) dir=(..) tmin=.. tmax=.." with hex floats, for reproducers.
std::string describe(const Ray& ray);
std::string describe(const Triangle& triangle);
std::string hex(float x);

}  // namespace kdtrav::test
