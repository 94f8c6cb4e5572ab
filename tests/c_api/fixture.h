/* SPDX-License-Identifier: Apache-2.0 */
/* What test_c_api.c needs from C++ (fixture.cpp): a test image written with
 * kdtrav::write_image, its rays, and the C++ API's answers to compare the C API with. */
#ifndef KDTRAV_TESTS_C_API_FIXTURE_H
#define KDTRAV_TESTS_C_API_FIXTURE_H

#include "kdtrav/kdtrav.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Writes the image of a box scene to `out` (8-byte aligned); returns its size, or 0 when
 * `capacity` is short or the build failed. */
size_t fixture_write_image(void* out, size_t capacity);

/* Fills `out` with up to `capacity` test rays (aimed, axis-aligned, on split planes...)
 * over the image's tree; returns how many. */
size_t fixture_rays(const void* image, size_t size, kdtrav_ray* out, size_t capacity);

/* kdtrav::trace on the image through the C++ API (open_image, then trace<Q>); any_hit
 * selects Query::any_hit. Returns 0 if the image does not open. */
int fixture_trace(const void* image, size_t size, const kdtrav_ray* ray, int any_hit, kdtrav_hit* out);

#ifdef __cplusplus
}
#endif

#endif
