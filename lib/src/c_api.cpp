// SPDX-License-Identifier: Apache-2.0
// The C API (kdtrav/kdtrav.h) over the C++ one: open_image() into the caller's
// kdtrav_scene, trace() with DefaultVariant, bounded by a Budget when one is given.
// Nothing here allocates or throws (the library is built with -fno-exceptions), and
// every C type is checked against its C++ counterpart at compile time.
#include "kdtrav/kdtrav.h"

#include <bit>
#include <cstring>

#include "kdtrav/budget.hpp"
#include "kdtrav/image.hpp"
#include "kdtrav/self_check.hpp"
#include "kdtrav/trace.hpp"
#include "kdtrav/version.hpp"

namespace kdtrav {
namespace {

// ---- kdtrav_status mirrors Status --------------------------------------------------------
#define KDTRAV_SAME_STATUS(c, cpp) static_assert(static_cast<int>(c) == static_cast<int>(Status::cpp));
KDTRAV_SAME_STATUS(KDTRAV_OK, ok)
KDTRAV_SAME_STATUS(KDTRAV_ARENA_TOO_SMALL, arena_too_small)
KDTRAV_SAME_STATUS(KDTRAV_INVALID_TRIANGLE, invalid_triangle)
KDTRAV_SAME_STATUS(KDTRAV_TOO_MANY_TRIANGLES, too_many_triangles)
KDTRAV_SAME_STATUS(KDTRAV_INVALID_TREE, invalid_tree)
KDTRAV_SAME_STATUS(KDTRAV_STACK_TOO_SMALL, stack_too_small)
KDTRAV_SAME_STATUS(KDTRAV_INVALID_RAY, invalid_ray)
KDTRAV_SAME_STATUS(KDTRAV_BUDGET_EXHAUSTED, budget_exhausted)
KDTRAV_SAME_STATUS(KDTRAV_IMAGE_TRUNCATED, image_truncated)
KDTRAV_SAME_STATUS(KDTRAV_IMAGE_MISALIGNED, image_misaligned)
KDTRAV_SAME_STATUS(KDTRAV_IMAGE_NOT_AN_IMAGE, image_not_an_image)
KDTRAV_SAME_STATUS(KDTRAV_IMAGE_FOREIGN_ENDIAN, image_foreign_endian)
KDTRAV_SAME_STATUS(KDTRAV_IMAGE_BAD_VERSION, image_bad_version)
KDTRAV_SAME_STATUS(KDTRAV_IMAGE_CORRUPT, image_corrupt)
KDTRAV_SAME_STATUS(KDTRAV_IMAGE_BAD_LAYOUT, image_bad_layout)
KDTRAV_SAME_STATUS(KDTRAV_UNSAFE_FLOAT_MODE, unsafe_float_mode)
#undef KDTRAV_SAME_STATUS

constexpr bool same_string(const char* a, const char* b) {
    while (*a != '\0' && *a == *b) ++a, ++b;
    return *a == *b;
}
// A Status added after the last one mirrored has a name; then kdtrav.h needs its value too.
constexpr int kLastMirrored = KDTRAV_UNSAFE_FLOAT_MODE;
static_assert(same_string(status_name(static_cast<Status>(kLastMirrored + 1)), "unknown status"),
              "kdtrav::Status has a value kdtrav.h does not mirror");
static_assert(KDTRAV_INVALID_ARGUMENT > kLastMirrored + 16, "room for Status to grow below it");

// ---- the value types are the C++ ones, byte for byte ---------------------------------------
static_assert(sizeof(kdtrav_ray) == sizeof(Ray) && alignof(kdtrav_ray) == alignof(Ray));
static_assert(offsetof(kdtrav_ray, dir) == offsetof(Ray, dir) && offsetof(kdtrav_ray, tmin) == offsetof(Ray, tmin) &&
              offsetof(kdtrav_ray, tmax) == offsetof(Ray, tmax));
static_assert(sizeof(kdtrav_hit) == sizeof(Hit) && offsetof(kdtrav_hit, prim) == offsetof(Hit, prim));
static_assert(KDTRAV_NO_HIT == kNoHit);

// ---- what a kdtrav_scene holds --------------------------------------------------------------
// Set only by a successful open, so that a zeroed, garbage or refused scene is told apart
// from an opened one.
constexpr std::uint32_t kOpenMark = 0x6b64744fu;  // "kdtO"

struct SceneState {
    std::uint32_t mark;
    TreeView tree;
    IndexedMesh mesh;
};
static_assert(sizeof(SceneState) <= KDTRAV_SCENE_SIZE, "raise KDTRAV_SCENE_SIZE in kdtrav.h");
static_assert(alignof(SceneState) <= KDTRAV_SCENE_ALIGN && alignof(kdtrav_scene) >= KDTRAV_SCENE_ALIGN);
static_assert(std::is_trivially_copyable_v<SceneState>, "a C caller may copy a kdtrav_scene");

// The state goes in and out of the caller's bytes by memcpy, which is defined for a
// trivially copyable type whatever those bytes held before (a C caller may copy or zero
// a kdtrav_scene), and constructs nothing in caller storage.
void store(kdtrav_scene& scene, const SceneState& state) { std::memcpy(scene.opaque.bytes, &state, sizeof state); }

bool opened(const kdtrav_scene* scene, SceneState& state) {
    if (scene == nullptr) return false;
    std::memcpy(&state, scene->opaque.bytes, sizeof state);
    return state.mark == kOpenMark;
}

Ray to_ray(const kdtrav_ray& r) { return std::bit_cast<Ray>(r); }
kdtrav_hit to_c(const Hit& h) { return std::bit_cast<kdtrav_hit>(h); }

template <Query Q>
kdtrav_status query(const kdtrav_scene* scene, const kdtrav_ray* ray, const kdtrav_budget* budget, kdtrav_hit* hit) {
    SceneState state;
    if (!opened(scene, state) || ray == nullptr || hit == nullptr) return KDTRAV_INVALID_ARGUMENT;
    const Ray r = to_ray(*ray);
    if (check_ray(r) != Status::ok) {
        *hit = to_c(detail::initial_hit(r));
        return KDTRAV_INVALID_RAY;
    }
    if (budget == nullptr) {
        *hit = to_c(trace<Q>(state.tree, state.mesh, r));
        return KDTRAV_OK;
    }
    const BoundedHit b = trace<Q>(state.tree, state.mesh, r, Budget{budget->steps, budget->tests});
    *hit = to_c(b.hit);
    return static_cast<kdtrav_status>(b.status);
}

}  // namespace
}  // namespace kdtrav

extern "C" {

const char* kdtrav_status_string(kdtrav_status status) {
    if (status == KDTRAV_INVALID_ARGUMENT) return "invalid argument (NULL pointer or scene not opened)";
    const int value = static_cast<int>(status);
    if (value < KDTRAV_OK || value > kdtrav::kLastMirrored) return "unknown status";
    return kdtrav::status_name(static_cast<kdtrav::Status>(value));
}

kdtrav_status kdtrav_self_check(void) { return static_cast<kdtrav_status>(kdtrav::self_check()); }

int kdtrav_version(void) { return KDTRAV_VERSION; }
const char* kdtrav_version_string(void) { return kdtrav::version_string(); }

kdtrav_status kdtrav_scene_open(kdtrav_scene* scene, const void* image, size_t size, size_t* error_offset) {
    if (scene == nullptr || (image == nullptr && size != 0)) return KDTRAV_INVALID_ARGUMENT;
    kdtrav::store(*scene, kdtrav::SceneState{});  // not open, unless the image is accepted
    const kdtrav::OpenedImage img = kdtrav::open_image({static_cast<const std::byte*>(image), size});
    if (!img.ok()) {
        if (error_offset != nullptr) *error_offset = img.error_offset;
        return static_cast<kdtrav_status>(img.status);
    }
    kdtrav::store(*scene, {kdtrav::kOpenMark, img.scene.tree, img.scene.mesh});
    return KDTRAV_OK;
}

kdtrav_status kdtrav_scene_get_info(const kdtrav_scene* scene, kdtrav_scene_info* info) {
    kdtrav::SceneState state;
    if (!kdtrav::opened(scene, state) || info == nullptr) return KDTRAV_INVALID_ARGUMENT;
    const kdtrav::TreeView& tree = state.tree;
    *info = {static_cast<std::uint32_t>(state.mesh.size()),
             static_cast<std::uint32_t>(tree.nodes.size()),
             static_cast<std::uint32_t>(tree.references.size()),
             tree.depth,
             {tree.bounds.lo[0], tree.bounds.lo[1], tree.bounds.lo[2]},
             {tree.bounds.hi[0], tree.bounds.hi[1], tree.bounds.hi[2]}};
    return KDTRAV_OK;
}

kdtrav_status kdtrav_closest_hit(const kdtrav_scene* scene, const kdtrav_ray* ray, const kdtrav_budget* budget,
                                 kdtrav_hit* hit) {
    return kdtrav::query<kdtrav::Query::closest_hit>(scene, ray, budget, hit);
}

kdtrav_status kdtrav_any_hit(const kdtrav_scene* scene, const kdtrav_ray* ray, const kdtrav_budget* budget,
                             kdtrav_hit* hit) {
    return kdtrav::query<kdtrav::Query::any_hit>(scene, ray, budget, hit);
}

}  // extern "C"
