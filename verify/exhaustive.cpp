// SPDX-License-Identifier: Apache-2.0
// The bounded exhaustive check (docs/verification.md): every ray of a small enumerated
// domain against the fixed edge-case scenes (scenes.hpp), every variant, every query
// property. Prints the domain size and the number of queries checked.
//
// Domain, per scene: origins o and directions d with every component in
// {-1, -1/2, -0, 0, 1/2, 1} (216 x 216 pairs; the 8 all-zero directions are malformed
// rays and must miss), each with the intervals
//     [0, inf], [0, b1], [b1, inf], [b1, b1], [b1, b2]
// where b1 < b2 are the first two ray parameters >= 0 at which o + t d crosses one of
// the planes {-1, -1/2, 0, 1/2, 1} on some axis: the scenes' vertex planes, hence the
// split planes of their trees (cell boundaries). Rays without two such crossings use
// what they have.
//
// Usage: exhaustive [--scenes N] [--stride K]   (stride K checks every K-th ray, for a
// quick local run; ctest runs the full domain).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <vector>

#include "properties.hpp"
#include "scenes.hpp"

namespace kdtrav::verify {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kValues[6] = {-1.0f, -0.5f, -0.0f, 0.0f, 0.5f, 1.0f};
constexpr float kPlanes[5] = {-1.0f, -0.5f, 0.0f, 0.5f, 1.0f};

// The crossing parameters of the grid planes, sorted, distinct, >= 0. Exact here: every
// quotient (plane - o) / d of these dyadics with |d| in {1/2, 1} is a float.
std::vector<float> crossings(Vec3 o, Vec3 d) {
    std::vector<float> ts;
    for (int a = 0; a < 3; ++a) {
        if (d[a] == 0.0f) continue;
        for (const float p : kPlanes) {
            const float t = (p - o[a]) / d[a];
            if (t >= 0.0f) ts.push_back(t);
        }
    }
    std::sort(ts.begin(), ts.end());
    ts.erase(std::unique(ts.begin(), ts.end()), ts.end());
    return ts;
}

std::vector<Ray> rays_for(Vec3 o, Vec3 d) {
    std::vector<Ray> out{{o, d, 0.0f, kInf}};
    const auto b = crossings(o, d);
    if (!b.empty()) {
        out.push_back({o, d, 0.0f, b[0]});
        out.push_back({o, d, b[0], kInf});
        out.push_back({o, d, b[0], b[0]});
    }
    if (b.size() >= 2) out.push_back({o, d, b[0], b[1]});
    return out;
}

int run(int argc, char** argv) {
    std::size_t stride = 1, max_scenes = 1000;
    for (int i = 1; i + 1 < argc; i += 2) {
        if (!std::strcmp(argv[i], "--stride")) stride = std::strtoul(argv[i + 1], nullptr, 10);
        if (!std::strcmp(argv[i], "--scenes")) max_scenes = std::strtoul(argv[i + 1], nullptr, 10);
    }
    if (stride == 0) stride = 1;

    const auto start = std::chrono::steady_clock::now();
    Tally total;
    std::uint64_t domain = 0, checked_rays = 0;
    const auto scenes = edge_case_scenes();
    std::printf(
        "exhaustive: %zu scenes x %zu variants; origins and directions in "
        "{-1,-1/2,-0,0,1/2,1}^3, intervals on cell boundaries\n",
        std::min(scenes.size(), max_scenes), Variants::size);
    for (std::size_t s = 0; s < scenes.size() && s < max_scenes; ++s) {
        const Checker<> checker(scenes[s].triangles);
        if (!checker.built()) {
            std::printf("scene %s: build failed: %s\n", scenes[s].name.c_str(), checker.build_error().c_str());
            return 1;
        }
        Tally tally;
        checker.check_tree(tally);
        std::uint64_t scene_rays = 0, index = 0;
        for (const float ox : kValues)
            for (const float oy : kValues)
                for (const float oz : kValues)
                    for (const float dx : kValues)
                        for (const float dy : kValues)
                            for (const float dz : kValues)
                                for (const Ray& r : rays_for({ox, oy, oz}, {dx, dy, dz})) {
                                    ++domain;
                                    if (index++ % stride != 0) continue;
                                    ++scene_rays;
                                    checker.check_ray(r, tally);
                                }
        checked_rays += scene_rays;
        std::printf("scene %-18s %3zu triangles, %4zu nodes, depth %2u: %llu rays, %llu violations\n",
                    scenes[s].name.c_str(), scenes[s].triangles.size(), checker.scene().tree().nodes.size(),
                    checker.scene().tree().depth, static_cast<unsigned long long>(scene_rays),
                    static_cast<unsigned long long>(tally.total_violations()));
        std::fflush(stdout);
        total.add(tally);
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("domain size: %llu rays (%llu checked) x %zu variants = %llu queries of each kind; %.1f s\n",
                static_cast<unsigned long long>(domain), static_cast<unsigned long long>(checked_rays), Variants::size,
                static_cast<unsigned long long>(checked_rays * Variants::size), seconds);
    std::printf("%s", total.summary().c_str());
    if (!total.ok()) {
        std::printf("exhaustive check FAILED: %llu violations\n",
                    static_cast<unsigned long long>(total.total_violations()));
        return 1;
    }
    std::printf("exhaustive check passed: 0 violations\n");
    return 0;
}

}  // namespace
}  // namespace kdtrav::verify

int main(int argc, char** argv) { return kdtrav::verify::run(argc, argv); }
