/* SPDX-License-Identifier: Apache-2.0 */
/* The rangefinder's scan pattern, shared by the firmware and the host program that writes
 * the same rays as a ray file (docs/firmware.md, "The rangefinder example"): a LiDAR-style
 * sensor with RF_BEAMS azimuths a degree apart on each of RF_RINGS elevations from -15 to
 * +15 degrees, 2 degrees apart, at a fixed pose in the scene. */
#ifndef KDTRAV_RANGEFINDER_SCAN_H
#define KDTRAV_RANGEFINDER_SCAN_H

#include "kdtrav/kdtrav.h"

#ifdef __cplusplus
extern "C" {
#endif

enum { RF_BEAMS = 360, RF_RINGS = 16, RF_RAYS = RF_BEAMS * RF_RINGS };

/* Writes the scan's rays, ring by ring, to out[0 .. RF_RAYS). Only + - * on floats, which
 * IEEE 754 rounds the same on every machine (no sin or cos, whose last bits differ
 * between C libraries), so host and target make the same bits. */
void rf_make_scan(kdtrav_ray out[RF_RAYS]);

/* 64-bit FNV-1a over each hit's t bits and prim, little-endian, in ray order: what the
 * firmware prints and the host computes from `kdtrav trace`'s hit file. */
typedef struct rf_digest {
    uint64_t state;
} rf_digest;
void rf_digest_init(rf_digest* d);
void rf_digest_add(rf_digest* d, float t, uint32_t prim);

#ifdef __cplusplus
}
#endif

#endif
