// SPDX-License-Identifier: Apache-2.0
// Fuzz harness (a), differential: bytes -> a small scene and rays -> build -> one variant
// of the registry -> every property, judged by the exact oracle. Any violation aborts
// with its report (libFuzzer saves the input).
//
// The scale byte's low three bits choose the scale, its high five bits the variant
// (k mod N). One variant per execution, not all N: libFuzzer books the coverage features
// of an execution on every run, and N variants' features and N judgements made an
// execution several times slower (docs/verification.md, "Fuzzing"); mutations of that
// byte reach every variant over a campaign, and a failing input names its variant.
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "fuzz_bytes.hpp"
#include "properties.hpp"
#include "testkit/describe.hpp"

namespace {

using namespace kdtrav;

// Builds the scene, checks the tree (RC, PR), then up to eight rays with variant V.
template <class V>
void check_scene(const std::vector<Triangle>& triangles, float scale, fuzz::Bytes& in, verify::Tally& tally) {
    const verify::Checker<VariantList<V>> checker(triangles);
    if (!checker.built()) {
        std::fprintf(stderr, "build failed on valid triangles: %s\n%s\n", checker.build_error().c_str(),
                     testkit::describe(triangles).c_str());
        std::abort();
    }
    checker.check_tree(tally);
    for (int i = 0; i < 8 && !in.empty(); ++i) {
        Ray r = in.ray();
        r.org = r.org * scale;
        checker.check_ray(r, tally);
    }
}

// check_scene with variant k of the registry.
template <class... Vs>
void check_scene_with(VariantList<Vs...>, std::size_t k, const std::vector<Triangle>& triangles, float scale,
                      fuzz::Bytes& in, verify::Tally& tally) {
    std::size_t i = 0;
    ((i++ == k ? check_scene<Vs>(triangles, scale, in, tally) : void()), ...);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    fuzz::Bytes in(data, size);
    const std::size_t triangle_count = 1 + in.byte() % 16;
    const std::uint8_t scale_byte = in.byte();
    const float scale = fuzz::scale_from(scale_byte);
    std::vector<Triangle> triangles(triangle_count);
    for (auto& t : triangles) t = {in.point() * scale, in.point() * scale, in.point() * scale};
    verify::Tally tally;
    if (verify::first_invalid_triangle(triangles) >= 0)
        verify::check_bad_triangles(triangles, tally);
    else
        check_scene_with(Variants{}, (scale_byte >> 3) % Variants::size, triangles, scale, in, tally);
    if (!tally.ok()) {
        std::fprintf(stderr, "contract violation on scene %s\n%s", testkit::describe(triangles).c_str(),
                     tally.summary().c_str());
        std::abort();
    }
    return 0;
}
