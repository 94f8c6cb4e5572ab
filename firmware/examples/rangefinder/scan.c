/* SPDX-License-Identifier: Apache-2.0 */
/* The scan pattern and the hits' digest (scan.h). */
#include "scan.h"

#include <string.h>

/* The sensor: 0.6 above the floor, in front of the box and the sphere of the target scene,
 * beam 0 pointing along +x. */
static const float kOrigin[3] = {0.25f, 0.6f, 2.75f};

/* cos and sin of 1 and 2 degrees and of 15 degrees, as float literals: the rotations
 * below step by them, so every angle is made by the same multiplications everywhere. */
static const float kCos1 = 0.99984769515639124f, kSin1 = 0.017452406437283512f;
static const float kCos2 = 0.99939082701909576f, kSin2 = 0.034899496702500969f;
static const float kCos15 = 0.96592582628906831f, kSin15 = 0.25881904510252074f;

/* (c, s) turned by the angle whose cosine and sine are (dc, ds). */
static void rotate(float* c, float* s, float dc, float ds) {
    const float nc = *c * dc - *s * ds, ns = *s * dc + *c * ds;
    *c = nc;
    *s = ns;
}

void rf_make_scan(kdtrav_ray out[RF_RAYS]) {
    float ce = kCos15, se = -kSin15; /* elevation -15 degrees */
    int ring, beam;
    for (ring = 0; ring < RF_RINGS; ++ring, rotate(&ce, &se, kCos2, kSin2)) {
        float ca = 1.0f, sa = 0.0f;
        for (beam = 0; beam < RF_BEAMS; ++beam, rotate(&ca, &sa, kCos1, kSin1)) {
            kdtrav_ray* r = &out[ring * RF_BEAMS + beam];
            memcpy(r->org, kOrigin, sizeof kOrigin);
            r->dir[0] = ce * ca;
            r->dir[1] = se;
            r->dir[2] = ce * sa;
            r->tmin = 0.0f;
            r->tmax = 100.0f; /* the sensor's range */
        }
    }
}

void rf_digest_init(rf_digest* d) { d->state = 0xCBF29CE484222325ull; }

static void add_word(rf_digest* d, uint32_t word) {
    int i;
    for (i = 0; i < 4; ++i) {
        d->state ^= (word >> (8 * i)) & 0xFFu;
        d->state *= 0x100000001B3ull;
    }
}

void rf_digest_add(rf_digest* d, float t, uint32_t prim) {
    uint32_t bits;
    memcpy(&bits, &t, sizeof bits);
    add_word(d, bits);
    add_word(d, prim);
}
