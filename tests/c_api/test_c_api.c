/* SPDX-License-Identifier: Apache-2.0 */
/* The C API from C99 (ctest: c_api): an image written by the C++ fixture is opened into
 * caller storage, traced ray by ray and compared bit for bit with the C++ API; bad images,
 * NULL pointers, unopened scenes, malformed rays and exhausted budgets get their statuses.
 * Compiled with -std=c99 -Wall -Wextra -Werror -pedantic. Exit status: failed checks. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "fixture.h"
#include "kdtrav/kdtrav.h"

#define IMAGE_CAPACITY (256 * 1024)
#define RAY_COUNT 2000

/* The union gives the buffers the 8-byte alignment images need; the +8 leaves room for a
 * deliberately misaligned copy. */
static union {
    unsigned char bytes[IMAGE_CAPACITY + 8];
    uint64_t align;
} g_image, g_copy;
static kdtrav_ray g_rays[RAY_COUNT];
static int g_failures;

#define CHECK(cond)                                                        \
    do {                                                                   \
        if (!(cond)) {                                                     \
            printf("%s:%d: check failed: %s\n", __FILE__, __LINE__, #cond); \
            ++g_failures;                                                  \
        }                                                                  \
    } while (0)
#define CHECK_STATUS(expr, expected)                                                                      \
    do {                                                                                                  \
        const kdtrav_status got_ = (expr);                                                                \
        if (got_ != (expected)) {                                                                         \
            printf("%s:%d: %s returned %d (%s), expected %s\n", __FILE__, __LINE__, #expr, (int)got_,     \
                   kdtrav_status_string(got_), #expected);                                                \
            ++g_failures;                                                                                 \
        }                                                                                                 \
    } while (0)

static int same_hit(const kdtrav_hit* a, const kdtrav_hit* b) { return memcmp(a, b, sizeof *a) == 0; }

static void test_version(void) {
    int major = -1, minor = -1, patch = -1;
    CHECK(sscanf(kdtrav_version_string(), "%d.%d.%d", &major, &minor, &patch) == 3);
    CHECK(kdtrav_version() == major * 10000 + minor * 100 + patch);
    printf("kdtrav %s (%d)\n", kdtrav_version_string(), kdtrav_version());
}

static void test_status_strings(void) {
    CHECK(strcmp(kdtrav_status_string(KDTRAV_OK), "ok") == 0);
    CHECK(strcmp(kdtrav_status_string(KDTRAV_BUDGET_EXHAUSTED), "budget exhausted") == 0);
    CHECK(strcmp(kdtrav_status_string(KDTRAV_IMAGE_CORRUPT), "image corrupt (checksum mismatch)") == 0);
    CHECK(strncmp(kdtrav_status_string(KDTRAV_INVALID_ARGUMENT), "invalid argument", 16) == 0);
    CHECK(strcmp(kdtrav_status_string((kdtrav_status)63), "unknown status") == 0);
}

/* Every ray: the C API's closest and any hit are the C++ API's bits. */
static void test_matches_cpp(const kdtrav_scene* scene, size_t size, size_t rays) {
    size_t i, hits = 0, invalid = 0, mismatches = 0;
    for (i = 0; i < rays; ++i) {
        int any;
        for (any = 0; any < 2; ++any) {
            kdtrav_hit got, expected;
            const kdtrav_status st = any ? kdtrav_any_hit(scene, &g_rays[i], NULL, &got)
                                         : kdtrav_closest_hit(scene, &g_rays[i], NULL, &got);
            CHECK(fixture_trace(g_image.bytes, size, &g_rays[i], any, &expected));
            CHECK(st == KDTRAV_OK || st == KDTRAV_INVALID_RAY);
            if (!same_hit(&got, &expected) && mismatches++ < 5)
                printf("ray %u (%s): C t=%a prim=%u, C++ t=%a prim=%u\n", (unsigned)i, any ? "any" : "closest",
                       (double)got.t, (unsigned)got.prim, (double)expected.t, (unsigned)expected.prim);
            hits += !any && got.prim != KDTRAV_NO_HIT;
            invalid += !any && st == KDTRAV_INVALID_RAY;
        }
    }
    CHECK(mismatches == 0);
    CHECK(hits > rays / 4); /* the comparison is not between two lists of misses */
    printf("%u rays, %u hits, %u malformed, %u mismatches with the C++ API\n", (unsigned)rays, (unsigned)hits,
           (unsigned)invalid, (unsigned)mismatches);
}

/* A closed scene answers nothing; an image with one fault gets that fault's status. */
static void test_bad_images(size_t size) {
    kdtrav_scene scene;
    size_t offset = 12345;
    memset(&scene, 0, sizeof scene);
    {
        kdtrav_ray ray = {{0, 0, 0}, {0, 0, 1}, 0.0f, INFINITY};
        kdtrav_hit hit;
        CHECK_STATUS(kdtrav_closest_hit(&scene, &ray, NULL, &hit), KDTRAV_INVALID_ARGUMENT);
    }
    CHECK_STATUS(kdtrav_scene_open(&scene, g_image.bytes, size - 1, &offset), KDTRAV_IMAGE_TRUNCATED);
    CHECK(offset <= size);
    CHECK_STATUS(kdtrav_scene_open(&scene, g_image.bytes, 16, NULL), KDTRAV_IMAGE_TRUNCATED);
    CHECK_STATUS(kdtrav_scene_open(&scene, NULL, 0, NULL), KDTRAV_IMAGE_TRUNCATED);

    memcpy(g_copy.bytes + 1, g_image.bytes, size);
    CHECK_STATUS(kdtrav_scene_open(&scene, g_copy.bytes + 1, size, NULL), KDTRAV_IMAGE_MISALIGNED);

    memcpy(g_copy.bytes, g_image.bytes, size);
    g_copy.bytes[0] ^= 0x01; /* the magic */
    CHECK_STATUS(kdtrav_scene_open(&scene, g_copy.bytes, size, NULL), KDTRAV_IMAGE_NOT_AN_IMAGE);

    memcpy(g_copy.bytes, g_image.bytes, size);
    g_copy.bytes[size - 5] ^= 0x10; /* inside the last section */
    CHECK_STATUS(kdtrav_scene_open(&scene, g_copy.bytes, size, &offset), KDTRAV_IMAGE_CORRUPT);
    CHECK(offset < size);
    printf("corrupt image refused, error offset %u of %u\n", (unsigned)offset, (unsigned)size);
}

static void test_null_arguments(const kdtrav_scene* scene) {
    kdtrav_ray ray = {{0, 0, 0}, {0, 0, 1}, 0.0f, INFINITY};
    kdtrav_hit hit;
    kdtrav_scene_info info;
    CHECK_STATUS(kdtrav_scene_open(NULL, g_image.bytes, 64, NULL), KDTRAV_INVALID_ARGUMENT);
    CHECK_STATUS(kdtrav_scene_open(&(kdtrav_scene){{{0}}}, NULL, 64, NULL), KDTRAV_INVALID_ARGUMENT);
    CHECK_STATUS(kdtrav_closest_hit(NULL, &ray, NULL, &hit), KDTRAV_INVALID_ARGUMENT);
    CHECK_STATUS(kdtrav_closest_hit(scene, NULL, NULL, &hit), KDTRAV_INVALID_ARGUMENT);
    CHECK_STATUS(kdtrav_closest_hit(scene, &ray, NULL, NULL), KDTRAV_INVALID_ARGUMENT);
    CHECK_STATUS(kdtrav_any_hit(NULL, &ray, NULL, &hit), KDTRAV_INVALID_ARGUMENT);
    CHECK_STATUS(kdtrav_any_hit(scene, NULL, NULL, &hit), KDTRAV_INVALID_ARGUMENT);
    CHECK_STATUS(kdtrav_any_hit(scene, &ray, NULL, NULL), KDTRAV_INVALID_ARGUMENT);
    CHECK_STATUS(kdtrav_scene_get_info(NULL, &info), KDTRAV_INVALID_ARGUMENT);
    CHECK_STATUS(kdtrav_scene_get_info(scene, NULL), KDTRAV_INVALID_ARGUMENT);
}

static void test_bad_rays(const kdtrav_scene* scene) {
    const kdtrav_ray good = {{0, 0, 0}, {0, 0, 1}, 0.0f, INFINITY};
    kdtrav_ray bad[5];
    kdtrav_hit hit;
    size_t i;
    for (i = 0; i < 5; ++i) bad[i] = good;
    bad[0].org[1] = NAN;
    bad[1].dir[2] = 0.0f; /* the zero direction */
    bad[2].dir[0] = INFINITY;
    bad[3].tmin = 2.0f, bad[3].tmax = 1.0f;
    bad[4].tmin = -1.0f;
    for (i = 0; i < 5; ++i) {
        CHECK_STATUS(kdtrav_closest_hit(scene, &bad[i], NULL, &hit), KDTRAV_INVALID_RAY);
        CHECK(hit.prim == KDTRAV_NO_HIT);
        CHECK_STATUS(kdtrav_any_hit(scene, &bad[i], NULL, &hit), KDTRAV_INVALID_RAY);
    }
}

/* A budget too small for a ray's query says so; a budget large enough changes nothing. */
static void test_budget(const kdtrav_scene* scene, size_t rays) {
    const kdtrav_budget none = {0, 0}, no_tests = {1000000u, 0}, ample = {1000000u, 1000000u};
    size_t i, exhausted = 0;
    for (i = 0; i < rays; ++i) {
        kdtrav_hit unbounded, bounded;
        if (kdtrav_closest_hit(scene, &g_rays[i], NULL, &unbounded) != KDTRAV_OK) continue;
        CHECK_STATUS(kdtrav_closest_hit(scene, &g_rays[i], &ample, &bounded), KDTRAV_OK);
        CHECK(same_hit(&bounded, &unbounded));
        CHECK_STATUS(kdtrav_any_hit(scene, &g_rays[i], &ample, &bounded), KDTRAV_OK);
        if (unbounded.prim == KDTRAV_NO_HIT) continue;
        /* A hit needs at least one node and one triangle test: without them nothing is
         * found, and the status, not a miss, says so. */
        CHECK_STATUS(kdtrav_closest_hit(scene, &g_rays[i], &none, &bounded), KDTRAV_BUDGET_EXHAUSTED);
        CHECK(bounded.prim == KDTRAV_NO_HIT);
        CHECK_STATUS(kdtrav_closest_hit(scene, &g_rays[i], &no_tests, &bounded), KDTRAV_BUDGET_EXHAUSTED);
        CHECK(bounded.prim == KDTRAV_NO_HIT);
        CHECK_STATUS(kdtrav_any_hit(scene, &g_rays[i], &no_tests, &bounded), KDTRAV_BUDGET_EXHAUSTED);
        ++exhausted;
    }
    CHECK(exhausted > 0);
    printf("budget: %u hitting rays refused a final answer without the work it needs\n", (unsigned)exhausted);
}

int main(void) {
    static kdtrav_scene scene; /* caller storage */
    kdtrav_scene_info info;
    const size_t size = fixture_write_image(g_image.bytes, IMAGE_CAPACITY);
    size_t rays;
    CHECK(size > 0);
    if (size == 0) return 1;
    CHECK(sizeof(kdtrav_scene) == KDTRAV_SCENE_SIZE);
    test_version();
    test_status_strings();

    CHECK_STATUS(kdtrav_scene_open(&scene, g_image.bytes, size, NULL), KDTRAV_OK);
    CHECK_STATUS(kdtrav_scene_get_info(&scene, &info), KDTRAV_OK);
    CHECK(info.triangles > 0 && info.nodes > 0 && info.depth > 0);
    printf("image %u bytes: %u triangles, %u nodes, %u references, depth %u\n", (unsigned)size,
           (unsigned)info.triangles, (unsigned)info.nodes, (unsigned)info.references, (unsigned)info.depth);

    rays = fixture_rays(g_image.bytes, size, g_rays, RAY_COUNT);
    CHECK(rays == RAY_COUNT);
    test_matches_cpp(&scene, size, rays);
    test_null_arguments(&scene);
    test_bad_rays(&scene);
    test_budget(&scene, rays);
    test_bad_images(size);

    /* A refused open closes a scene that was open. */
    CHECK_STATUS(kdtrav_scene_open(&scene, g_image.bytes, size - 8, NULL), KDTRAV_IMAGE_TRUNCATED);
    CHECK_STATUS(kdtrav_closest_hit(&scene, &g_rays[0], NULL, &(kdtrav_hit){0}), KDTRAV_INVALID_ARGUMENT);

    printf("%d failed checks\n", g_failures);
    return g_failures != 0;
}
