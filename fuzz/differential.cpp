// SPDX-License-Identifier: Apache-2.0
// Fuzz harness (a), differential: bytes -> a small scene and rays -> build -> every
// variant of the registry -> every property, judged by the exact oracle. Any violation
// aborts with its report (libFuzzer saves the input).
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "fuzz_bytes.hpp"
#include "properties.hpp"
#include "testkit/describe.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace kdtrav;
    fuzz::Bytes in(data, size);
    const std::size_t triangle_count = 1 + in.byte() % 16;
    const float scale = fuzz::scale_from(in.byte());
    std::vector<Triangle> triangles(triangle_count);
    for (auto& t : triangles) t = {in.point() * scale, in.point() * scale, in.point() * scale};
    verify::Tally tally;
    if (verify::first_invalid_triangle(triangles) >= 0) {
        verify::check_bad_triangles(triangles, tally);
    } else {
        const verify::Checker<> checker(triangles);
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
    if (!tally.ok()) {
        std::fprintf(stderr, "contract violation on scene %s\n%s", testkit::describe(triangles).c_str(),
                     tally.summary().c_str());
        std::abort();
    }
    return 0;
}
