/* SPDX-License-Identifier: Apache-2.0 */
/* A rangefinder firmware for mps2-an386 (docs/firmware.md, "The rangefinder example"),
 * in C through kdtrav's C API. The scene image lies in flash, as `kdtrav export
 * --c-source` wrote it; at boot the firmware checks the library's build (self check)
 * and the image (kdtrav_scene_open verifies every checksum and the tree), then casts one
 * LiDAR scan (scan.h) and prints by semihosting the ranges' digest and the instructions
 * the scan took (under QEMU -icount). Exit status: 0 when the digest equals the host's
 * `kdtrav trace` of the same rays (rangefinder_expected.h, written at build time). */
#include <stdint.h>

#include "icount.h"
#include "kdtrav/kdtrav.h"
#include "rangefinder_expected.h"
#include "rangefinder_scene_image.h" /* kdtrav export --c-source --symbol rf_scene_image */
#include "scan.h"
#include "semihosting.h"

static kdtrav_scene g_scene; /* the library's view of the image: 128 bytes of RAM */
static kdtrav_ray g_rays[RF_RAYS];

static void out(const char* s) { fw_semihost_call(FW_SYS_WRITE0, s); }

static void out_uint(uint64_t v) {
    char buf[21];
    int i = 20;
    buf[i] = '\0';
    do buf[--i] = (char)('0' + v % 10u);
    while ((v /= 10u) != 0);
    out(buf + i);
}

static void out_hex(uint64_t v) {
    char buf[19];
    int i;
    buf[0] = '0', buf[1] = 'x', buf[18] = '\0';
    for (i = 0; i < 16; ++i) buf[2 + i] = "0123456789abcdef"[(v >> (60 - 4 * i)) & 0xFu];
    out(buf);
}

static int fail(const char* what, kdtrav_status status) {
    out("rangefinder: ");
    out(what);
    out(": ");
    out(kdtrav_status_string(status));
    out("\n");
    return 2;
}

int main(int argc, char** argv) {
    kdtrav_scene_info info;
    kdtrav_status st;
    rf_digest digest;
    uint32_t returns = 0, start, instructions;
    int i, matches;
    const int counted = fw_icount_calibrate();
    (void)argc, (void)argv;

    out("rangefinder: kdtrav ");
    out(kdtrav_version_string());
    out("\n");
    st = kdtrav_self_check();
    if (st != KDTRAV_OK) return fail("self check", st);
    st = kdtrav_scene_open(&g_scene, rf_scene_image, rf_scene_image_size, 0);
    if (st != KDTRAV_OK) return fail("scene image", st);
    kdtrav_scene_get_info(&g_scene, &info);
    out("  scene image ");
    out_uint(rf_scene_image_size);
    out(" bytes in flash: ");
    out_uint(info.triangles);
    out(" triangles, ");
    out_uint(info.nodes);
    out(" nodes, depth ");
    out_uint(info.depth);
    out("\n");

    rf_make_scan(g_rays);
    rf_digest_init(&digest);
    start = fw_icount_now();
    for (i = 0; i < RF_RAYS; ++i) {
        kdtrav_hit hit;
        st = kdtrav_closest_hit(&g_scene, &g_rays[i], 0, &hit);
        if (st != KDTRAV_OK) return fail("beam", st);
        rf_digest_add(&digest, hit.t, hit.prim);
        returns += hit.prim != KDTRAV_NO_HIT;
    }
    instructions = fw_icount_between(start, fw_icount_now());
    matches = digest.state == RF_EXPECTED_DIGEST && returns == RF_EXPECTED_RETURNS;

    out("  scan: ");
    out_uint(RF_RAYS);
    out(" beams, ");
    out_uint(returns);
    out(" returns, ranges digest ");
    out_hex(digest.state);
    out(matches ? " == host\n" : " != host\n");
    if (counted) {
        out("  instructions per scan ");
        out_uint(instructions);
        out(" (");
        out_uint((instructions + RF_RAYS / 2) / RF_RAYS);
        out(" per beam, the digest included)\n");
    } else {
        out("  instructions per scan: not counted (run QEMU with -icount shift=N)\n");
    }
    return matches ? 0 : 1;
}
