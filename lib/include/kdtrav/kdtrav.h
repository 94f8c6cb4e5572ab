/* SPDX-License-Identifier: Apache-2.0 */
/* The C API of kdtrav (C99; also valid C++). A scene is opened from a tree image
 * (docs/format.md, written by `kdtrav export`, for example as a const array in flash)
 * into storage the caller owns; rays are traced against it in place, closest hit or any
 * hit, optionally under a work budget. Implemented in lib/src/c_api.cpp: no heap, no
 * exception or global state, every call returns a status.
 *
 *   static kdtrav_scene scene;
 *   if (kdtrav_scene_open(&scene, image, image_size, NULL) != KDTRAV_OK) fail();
 *   kdtrav_ray ray = {{0, 0, 5}, {0, 0, -1}, 0.0f, INFINITY};
 *   kdtrav_hit hit;
 *   if (kdtrav_closest_hit(&scene, &ray, NULL, &hit) == KDTRAV_OK && hit.prim != KDTRAV_NO_HIT)
 *       use(hit.t, hit.prim);
 *
 * Answers are the bits the C++ API gives for the same image and ray (kdtrav::trace with
 * DefaultVariant, recursive-direction), on every target (docs/contract.md). */
#ifndef KDTRAV_KDTRAV_H
#define KDTRAV_KDTRAV_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Values 0 to KDTRAV_UNSAFE_FLOAT_MODE equal kdtrav::Status (status.hpp; c_api.cpp checks
 * it at compile time). KDTRAV_INVALID_ARGUMENT is the C API's own. */
typedef enum kdtrav_status {
    KDTRAV_OK = 0,
    KDTRAV_ARENA_TOO_SMALL = 1,
    KDTRAV_INVALID_TRIANGLE = 2,
    KDTRAV_TOO_MANY_TRIANGLES = 3,
    KDTRAV_INVALID_TREE = 4,
    KDTRAV_STACK_TOO_SMALL = 5,
    KDTRAV_INVALID_RAY = 6,        /* NaN/inf components, zero direction, tmin < 0 or > tmax */
    KDTRAV_BUDGET_EXHAUSTED = 7,   /* the budget ran out: neither a hit nor a miss */
    KDTRAV_IMAGE_TRUNCATED = 8,    /* fewer bytes than the header or a section says */
    KDTRAV_IMAGE_MISALIGNED = 9,   /* the image does not start on an 8-byte boundary */
    KDTRAV_IMAGE_NOT_AN_IMAGE = 10, /* wrong magic */
    KDTRAV_IMAGE_FOREIGN_ENDIAN = 11,
    KDTRAV_IMAGE_BAD_VERSION = 12,
    KDTRAV_IMAGE_CORRUPT = 13,     /* a checksum does not match */
    KDTRAV_IMAGE_BAD_LAYOUT = 14,  /* a size, offset, count or flag the format does not allow */
    KDTRAV_UNSAFE_FLOAT_MODE = 15, /* kdtrav_self_check(): FMA, flush to zero, excess precision or rounding */
    KDTRAV_INVALID_ARGUMENT = 64   /* a NULL pointer, or a scene that was not opened */
} kdtrav_status;

/* A short, stable name of a status ("ok", "image corrupt (checksum mismatch)", ...);
 * "unknown status" for a value that is none of the above. Never NULL. */
const char* kdtrav_status_string(kdtrav_status status);

/* The library's version: major * 10000 + minor * 100 + patch, and as "major.minor.patch". */
int kdtrav_version(void);
const char* kdtrav_version_string(void);

/* kdtrav::self_check() (self_check.hpp) as compiled into the C API, which is where a C
 * program's traversal code is compiled: KDTRAV_OK when that code's arithmetic is what the
 * bit-identical results rely on (no contracted multiply-adds, ...). Run it at boot. */
kdtrav_status kdtrav_self_check(void);

/* The query segment is {org + t * dir : tmin <= t <= tmax}; tmax may be INFINITY. The
 * layout is the ray file's record (docs/format.md). */
typedef struct kdtrav_ray {
    float org[3];
    float dir[3]; /* need not be normalised */
    float tmin;
    float tmax;
} kdtrav_ray;

#define KDTRAV_NO_HIT 0xFFFFFFFFu

/* prim is the triangle's index in the image (KDTRAV_NO_HIT on a miss, then t == tmax);
 * the hit point is (1-u-v)*v0 + u*v1 + v*v2. */
typedef struct kdtrav_hit {
    float t;
    float u;
    float v;
    uint32_t prim;
} kdtrav_hit;

/* At most `steps` traversal steps (nodes entered) and `tests` triangle tests per query. */
typedef struct kdtrav_budget {
    uint32_t steps;
    uint32_t tests;
} kdtrav_budget;

/* What kdtrav_scene_open() keeps: views into the image, no copy of it. The caller
 * allocates it (static, on the stack, inside its own structs) and never reads its bytes;
 * c_api.cpp checks that the library's state fits in KDTRAV_SCENE_SIZE bytes at
 * KDTRAV_SCENE_ALIGN alignment on every target. */
#define KDTRAV_SCENE_SIZE 128
#define KDTRAV_SCENE_ALIGN 8
typedef struct kdtrav_scene {
    union {
        unsigned char bytes[KDTRAV_SCENE_SIZE];
        uint64_t align_u64; /* the members below give the union KDTRAV_SCENE_ALIGN */
        double align_double;
        void* align_pointer;
    } opaque;
} kdtrav_scene;

/* Opens the image of `size` bytes at `image` (8-byte aligned) after checking all of it
 * (kdtrav::open_image: magic, version, byte order, sizes, checksums, the tree, the mesh).
 * The image must stay in place and unchanged while the scene is used. On a refusal the
 * scene is left closed (every query on it returns KDTRAV_INVALID_ARGUMENT) and, if
 * `error_offset` is not NULL, it receives the byte offset of the field at fault. */
kdtrav_status kdtrav_scene_open(kdtrav_scene* scene, const void* image, size_t size, size_t* error_offset);

typedef struct kdtrav_scene_info {
    uint32_t triangles;
    uint32_t nodes;
    uint32_t references;
    uint32_t depth;
    float bounds_min[3];
    float bounds_max[3];
} kdtrav_scene_info;

kdtrav_status kdtrav_scene_get_info(const kdtrav_scene* scene, kdtrav_scene_info* info);

/* The closest hit of `ray` (ties: the smaller prim), or KDTRAV_NO_HIT. `budget` may be
 * NULL (no limit). Returns KDTRAV_OK with the answer in *hit; KDTRAV_INVALID_RAY (*hit is
 * a miss record); KDTRAV_BUDGET_EXHAUSTED: the query stopped early and *hit is only the
 * best hit found so far (a real intersection, maybe not the closest; KDTRAV_NO_HIT means
 * "nothing found yet", never "nothing there"); or KDTRAV_INVALID_ARGUMENT (*hit untouched).
 * A budget large enough changes nothing: the same bits as without one. */
kdtrav_status kdtrav_closest_hit(const kdtrav_scene* scene, const kdtrav_ray* ray, const kdtrav_budget* budget,
                                 kdtrav_hit* hit);

/* Some hit on the segment, if there is one (the first one found), as kdtrav_closest_hit. */
kdtrav_status kdtrav_any_hit(const kdtrav_scene* scene, const kdtrav_ray* ray, const kdtrav_budget* budget,
                             kdtrav_hit* hit);

#ifdef __cplusplus
}
#endif

#endif
