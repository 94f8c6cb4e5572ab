/* SPDX-License-Identifier: Apache-2.0 */
/* Instruction counts under QEMU (TOOLCHAIN.md section 8). Run with `-icount shift=N`:
 * QEMU's virtual clock then advances by exactly 2^N ns per guest instruction, so the
 * mps2's CMSDK APB timer 0, read before and after a piece of code, counts the
 * instructions it ran. Without -icount the figures are meaningless (fw_icount_calibrate
 * says so). Instructions, not cycles: a real M4 with flash wait states needs more. */
#ifndef KDTRAV_FIRMWARE_ICOUNT_H
#define KDTRAV_FIRMWARE_ICOUNT_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Starts the timer and measures the ticks per instruction on a loop of known length.
 * Returns 0 when the ratio is not constant (QEMU without -icount). */
int fw_icount_calibrate(void);

/* The timer now (a down counter: earlier readings are larger). */
uint32_t fw_icount_now(void);

/* Instructions between two readings, less the cost of the readings themselves. */
uint32_t fw_icount_between(uint32_t start, uint32_t end);

#ifdef __cplusplus
}
#endif

#endif
