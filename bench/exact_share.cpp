// SPDX-License-Identifier: Apache-2.0
// The share of triangle tests that take the exact path (docs/robustness.md section 7):
// closest-hit queries with the default variant through an instrumented intersector
// that counts the tests and those whose TriangleHit says the exact fallback ran.
//
//   exact_share MESH|@default|@target [--count N] [--seed S]
//
// @target is the firmware's on-target scene and rays (firmware/target_cases.hpp). For a
// mesh: N uniform random rays (as `kdtrav bench --rays random`), N rays through points
// of its edges and N through its vertices (testkit/rays.hpp). One line per ray set:
//   exact_share SCENE RAYS rays R tests T exact E share P%
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "default_scene.hpp"
#include "kdtrav/kdtrav.hpp"
#include "scene.hpp"
#include "target_cases.hpp"
#include "testkit/rays.hpp"

namespace {

using namespace kdtrav;

struct Counts {
    std::uint64_t tests = 0, exact = 0;
};

// TriangleIntersector's per-ray test (leaf_intersector.hpp), counting.
class CountingIntersector {
public:
    CountingIntersector(std::span<const Triangle> tris, Counts& counts) : tris_(tris), counts_(&counts) {}

    class Test {
    public:
        Test(std::span<const Triangle> tris, Counts* counts, const Ray& ray)
            : tris_(tris), counts_(counts), pre_(ray) {}
        bool operator()(std::uint32_t prim, float tmin, Hit& best) const {
            const TriangleHit h = intersect(pre_, tris_[prim], tmin, best.t);
            ++counts_->tests;
            counts_->exact += h.exact_path;
            if (!h.hit || !closer(h.t, prim, best)) return false;
            best = {h.t, h.u, h.v, prim};
            return true;
        }

    private:
        std::span<const Triangle> tris_;
        Counts* counts_;
        TrianglePrecomputed pre_;
    };

    Test for_ray(const Ray& ray) const { return Test(tris_, counts_, ray); }

private:
    std::span<const Triangle> tris_;
    Counts* counts_;
};

void report(const std::string& scene, const char* rays_name, std::span<const Triangle> tris, const TreeView& tree,
            std::span<const Ray> rays) {
    Counts counts;
    const CountingIntersector intersector(tris, counts);
    for (const Ray& r : rays) (void)trace(tree, intersector, r);
    std::printf("exact_share %s %s rays %zu tests %llu exact %llu share %.4f%%\n", scene.c_str(), rays_name,
                rays.size(), static_cast<unsigned long long>(counts.tests),
                static_cast<unsigned long long>(counts.exact),
                counts.tests ? 100.0 * static_cast<double>(counts.exact) / static_cast<double>(counts.tests) : 0.0);
}

int target_scene() {
    static Triangle tris[fw::kMaxTriangles];
    static Ray rays[fw::kMaxRays];
    const std::size_t n = fw::make_scene(tris);
    support::BuiltScene scene;
    std::string error;
    if (!support::build_scene(std::vector<Triangle>(tris, tris + n), {}, scene, error)) {
        std::fprintf(stderr, "exact_share: @target: %s\n", error.c_str());
        return 1;
    }
    const std::size_t m = fw::make_rays(scene.tree(), rays);
    report("@target", "target", scene.triangles, scene.tree(), std::span(rays, m));
    return 0;
}

int run(int argc, char** argv) {
    if (argc < 2) {
        std::fprintf(stderr, "usage: exact_share MESH|@default|@target [--count N] [--seed S]\n");
        return 2;
    }
    std::size_t count = 100000;
    std::uint64_t seed = 1;
    for (int i = 2; i + 1 < argc; i += 2) {
        if (!std::strcmp(argv[i], "--count")) count = std::strtoull(argv[i + 1], nullptr, 10);
        if (!std::strcmp(argv[i], "--seed")) seed = std::strtoull(argv[i + 1], nullptr, 10);
    }
    const std::string name = argv[1];
    if (name == "@target") return target_scene();
    support::MeshLoadResult loaded = support::load_mesh_or_default(name);
    if (!loaded.ok) {
        std::fprintf(stderr, "exact_share: %s: %s\n", name.c_str(), loaded.error.message.c_str());
        return 1;
    }
    support::BuiltScene scene;
    std::string error;
    if (!support::build_scene(std::move(loaded.mesh.triangles), {}, scene, error)) {
        std::fprintf(stderr, "exact_share: %s: %s\n", name.c_str(), error.c_str());
        return 1;
    }
    const Box box = scene.tree().bounds;
    testkit::Rng rng(seed);
    report(name, "random", scene.triangles, scene.tree(), testkit::uniform_rays(box, count, seed));
    report(name, "edge", scene.triangles, scene.tree(), testkit::edge_rays(rng, scene.triangles, count));
    report(name, "vertex", scene.triangles, scene.tree(), testkit::vertex_rays(rng, box, scene.triangles, count));
    return 0;
}

}  // namespace

int main(int argc, char** argv) { return run(argc, argv); }
