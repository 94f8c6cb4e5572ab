// SPDX-License-Identifier: Apache-2.0
// Fuzz harness: the C API (kdtrav/kdtrav.h) with hostile arguments. Bytes -> a small
// scene (fuzz_bytes.hpp) -> build -> its tree image (support/tree_image.hpp) ->
// kdtrav_scene_open on the image as written, then misaligned, cut short and with one byte
// changed -> queries with rays and budgets from the bytes, NULL pointers, and scenes that
// were zeroed, refused or copied. What kdtrav.h promises, checked:
//   - the intact image opens, and kdtrav_scene_get_info describes its tree;
//   - every answer is the C++ API's bits on the same tree and ray (kdtrav::trace, closest
//     and any hit, with and without the same budget); a malformed ray is
//     KDTRAV_INVALID_RAY with a miss record; a budget that runs out gives
//     KDTRAV_BUDGET_EXHAUSTED and, for closest hit, no hit nearer than the true one;
//   - a misaligned image is refused as misaligned, a truncated one is refused, a changed
//     byte is refused or changes no answer; a refused open leaves the scene closed;
//   - a NULL pointer or a scene never opened is KDTRAV_INVALID_ARGUMENT, *hit untouched;
//   - kdtrav_status_string never returns NULL or ""; kdtrav_self_check passes;
//     kdtrav_version_string spells kdtrav_version.
// Needs the library and support/ only (no oracle), so it builds under MemorySanitizer.
#include <bit>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "fuzz_bytes.hpp"
#include "kdtrav/kdtrav.h"
#include "kdtrav/kdtrav.hpp"
#include "scene.hpp"
#include "tree_image.hpp"

namespace {

using namespace kdtrav;

[[noreturn]] void fail(const char* what) {
    std::fprintf(stderr, "C API: %s\n", what);
    std::abort();
}

void expect(bool ok, const char* what) {
    if (!ok) fail(what);
}

bool same_bits(const kdtrav_hit& a, const Hit& b) {
    return std::bit_cast<std::uint32_t>(a.t) == std::bit_cast<std::uint32_t>(b.t) &&
           std::bit_cast<std::uint32_t>(a.u) == std::bit_cast<std::uint32_t>(b.u) &&
           std::bit_cast<std::uint32_t>(a.v) == std::bit_cast<std::uint32_t>(b.v) && a.prim == b.prim;
}

constexpr kdtrav_hit kUntouched = {-7.0f, -7.0f, -7.0f, 12345u};

// A closed scene answers every query with KDTRAV_INVALID_ARGUMENT and leaves *hit alone.
void expect_closed(const kdtrav_scene* scene, const kdtrav_ray& ray) {
    kdtrav_hit hit = kUntouched;
    kdtrav_scene_info info;
    expect(kdtrav_closest_hit(scene, &ray, nullptr, &hit) == KDTRAV_INVALID_ARGUMENT &&
               kdtrav_any_hit(scene, &ray, nullptr, &hit) == KDTRAV_INVALID_ARGUMENT &&
               kdtrav_scene_get_info(scene, &info) == KDTRAV_INVALID_ARGUMENT,
           "a closed scene answered a query");
    expect(std::memcmp(&hit, &kUntouched, sizeof hit) == 0, "a refused query wrote *hit");
}

struct Expected {
    const TreeView& tree;
    std::span<const Triangle> soup;
};

// One query through the C API against the C++ API's answer on the built tree.
template <Query Q>
void check_query(const kdtrav_scene& scene, const Expected& cpp, const Ray& r, const kdtrav_budget* budget) {
    constexpr auto c_query = Q == Query::closest_hit ? kdtrav_closest_hit : kdtrav_any_hit;
    const kdtrav_ray ray = std::bit_cast<kdtrav_ray>(r);
    kdtrav_hit hit = kUntouched;
    const kdtrav_status status = c_query(&scene, &ray, budget, &hit);
    const Hit full = trace<Q>(cpp.tree, cpp.soup, r);
    if (check_ray(r) != Status::ok) {
        expect(status == KDTRAV_INVALID_RAY && hit.prim == KDTRAV_NO_HIT, "a malformed ray was not refused as invalid");
        return;
    }
    if (budget == nullptr) {
        expect(status == KDTRAV_OK && same_bits(hit, full), "an answer differs from the C++ API's");
        return;
    }
    const BoundedHit bounded = trace<Q>(cpp.tree, cpp.soup, r, Budget{budget->steps, budget->tests});
    expect(static_cast<int>(status) == static_cast<int>(bounded.status) && same_bits(hit, bounded.hit),
           "a budgeted answer differs from the C++ API's");
    if (status == KDTRAV_OK) {
        expect(same_bits(hit, full), "a budget that sufficed changed the answer");
    } else {
        expect(status == KDTRAV_BUDGET_EXHAUSTED, "a budgeted query failed otherwise");
        if (Q == Query::closest_hit && hit.prim != KDTRAV_NO_HIT)
            expect(full.prim != kNoHit && hit.t >= full.t,
                   "an exhausted budget reported a hit nearer than the closest");
    }
}

void check_queries(const kdtrav_scene& scene, const Expected& cpp, const std::vector<Ray>& rays,
                   const kdtrav_budget& budget) {
    for (const Ray& r : rays) {
        check_query<Query::closest_hit>(scene, cpp, r, nullptr);
        check_query<Query::any_hit>(scene, cpp, r, nullptr);
        check_query<Query::closest_hit>(scene, cpp, r, &budget);
        check_query<Query::any_hit>(scene, cpp, r, &budget);
    }
}

void check_null_arguments(const kdtrav_scene& opened, const kdtrav_ray& ray, std::span<const std::byte> image) {
    kdtrav_hit hit = kUntouched;
    expect(kdtrav_closest_hit(&opened, nullptr, nullptr, &hit) == KDTRAV_INVALID_ARGUMENT &&
               kdtrav_any_hit(&opened, nullptr, nullptr, &hit) == KDTRAV_INVALID_ARGUMENT &&
               kdtrav_closest_hit(&opened, &ray, nullptr, nullptr) == KDTRAV_INVALID_ARGUMENT &&
               kdtrav_any_hit(&opened, &ray, nullptr, nullptr) == KDTRAV_INVALID_ARGUMENT &&
               kdtrav_scene_get_info(&opened, nullptr) == KDTRAV_INVALID_ARGUMENT,
           "a NULL argument was not refused");
    expect(std::memcmp(&hit, &kUntouched, sizeof hit) == 0, "a refused query wrote *hit");
    expect_closed(nullptr, ray);
    std::size_t offset = 0;
    expect(kdtrav_scene_open(nullptr, image.data(), image.size(), &offset) == KDTRAV_INVALID_ARGUMENT &&
               kdtrav_scene_open(nullptr, image.data(), image.size(), nullptr) == KDTRAV_INVALID_ARGUMENT,
           "a NULL scene was not refused");
    kdtrav_scene scene;
    std::memcpy(&scene, &opened, sizeof scene);
    expect(kdtrav_scene_open(&scene, nullptr, image.size(), &offset) == KDTRAV_INVALID_ARGUMENT,
           "a NULL image of nonzero size was not refused");
    expect(kdtrav_scene_open(&scene, nullptr, 0, nullptr) != KDTRAV_OK, "an empty image was accepted");
    expect_closed(&scene, ray);
    kdtrav_scene zeroed;
    std::memset(&zeroed, 0, sizeof zeroed);
    expect_closed(&zeroed, ray);
}

// Opens a damaged copy of the image: misaligned, truncated or with one byte changed.
void check_damaged(const kdtrav_scene& opened, const Expected& cpp, std::span<const std::byte> image, fuzz::Bytes& in,
                   const std::vector<Ray>& rays, const kdtrav_budget& budget) {
    const std::uint8_t how = in.byte();
    const std::size_t where = (std::size_t{in.byte()} << 8 | in.byte()) % image.size();
    const std::size_t shift = (how >> 2) % 8;
    std::vector<std::uint64_t> words(image.size() / 8 + 2);
    auto* copy = reinterpret_cast<std::byte*>(words.data()) + shift;
    std::memcpy(copy, image.data(), image.size());
    std::size_t size = image.size();
    if (how & 1) size = where;                                                // cut short at `where`
    if (how & 2) copy[where] ^= static_cast<std::byte>(1 + in.byte() % 255);  // one byte changed
    kdtrav_scene scene;
    std::memcpy(&scene, &opened, sizeof scene);  // reused storage must not stay open
    std::size_t offset = ~std::size_t{0};
    const kdtrav_status status = kdtrav_scene_open(&scene, copy, size, (how & 0x80) ? nullptr : &offset);
    if (shift != 0) expect(status == KDTRAV_IMAGE_MISALIGNED, "a misaligned image was not refused as misaligned");
    if (how & 1) expect(status != KDTRAV_OK, "a truncated image was accepted");
    if (status == KDTRAV_OK) {
        check_queries(scene, cpp, rays, budget);  // only a byte no answer depends on changed
        return;
    }
    expect(std::strcmp(kdtrav_status_string(status), "unknown status") != 0, "a refusal has no name");
    if (!(how & 0x80)) expect(offset <= image.size(), "the error offset lies beyond the image");
    if (!rays.empty()) expect_closed(&scene, std::bit_cast<kdtrav_ray>(rays.front()));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    fuzz::Bytes in(data, size);
    expect(kdtrav_self_check() == KDTRAV_OK, "kdtrav_self_check refused this build's floating point");
    const int v = kdtrav_version();
    expect(std::to_string(v / 10000) + "." + std::to_string(v / 100 % 100) + "." + std::to_string(v % 100) ==
               kdtrav_version_string(),
           "kdtrav_version_string is not kdtrav_version");
    for (int s = 0; s < 128; ++s) {
        const char* name = kdtrav_status_string(static_cast<kdtrav_status>(s));
        expect(name != nullptr && name[0] != '\0', "kdtrav_status_string gave no name");
    }
    const std::size_t triangle_count = 1 + in.byte() % 12;
    const float scale = fuzz::scale_from(in.byte());
    std::vector<Triangle> soup(triangle_count);
    for (auto& t : soup) t = {in.point() * scale, in.point() * scale, in.point() * scale};
    const kdtrav_budget budget = {in.byte() % 16u, in.byte() % 16u};
    std::vector<Ray> rays;
    for (int i = 0; i < 3; ++i) {
        Ray r = in.ray();
        r.org = r.org * scale;
        rays.push_back(r);
    }

    support::BuiltScene built;
    std::string error;
    if (!support::build_scene(soup, {}, built, error)) return 0;  // invalid vertices: nothing to open
    const support::AlignedBytes image = support::image_of(built.tree(), built.triangles, {});
    kdtrav_scene scene;
    std::memset(&scene, 0xA5, sizeof scene);  // garbage before the open
    expect(kdtrav_scene_open(&scene, image.bytes().data(), image.size(), nullptr) == KDTRAV_OK,
           "the image of a built tree was refused");
    kdtrav_scene_info info;
    const TreeView& tree = built.tree();
    expect(kdtrav_scene_get_info(&scene, &info) == KDTRAV_OK && info.triangles == soup.size() &&
               info.nodes == tree.nodes.size() && info.references == tree.references.size() &&
               info.depth == tree.depth && std::memcmp(info.bounds_min, &tree.bounds.lo, 12) == 0 &&
               std::memcmp(info.bounds_max, &tree.bounds.hi, 12) == 0,
           "kdtrav_scene_get_info does not describe the tree");
    const Expected cpp{tree, built.triangles};
    check_queries(scene, cpp, rays, budget);
    kdtrav_scene copy;
    std::memcpy(&copy, &scene, sizeof copy);  // a C caller may copy a scene
    check_queries(copy, cpp, rays, budget);
    check_null_arguments(scene, std::bit_cast<kdtrav_ray>(rays.front()), image.bytes());
    check_damaged(scene, cpp, image.bytes(), in, rays, budget);
    return 0;
}
