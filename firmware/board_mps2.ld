/* SPDX-License-Identifier: Apache-2.0 */
/* ARM MPS2 FPGA images as QEMU models them: mps2-an386 (Cortex-M4F) and mps2-an385
 * (Cortex-M3). The core boots from the vector table at address 0 (SSRAM1); SSRAM2/3
 * is the data RAM. Only the memory map is board-specific; sections.ld does the rest. */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}

/* Stack reserved at the top of RAM. The test image paints it and reports its
 * high-water mark, to compare with the static worst case (docs/firmware.md). */
__stack_size = 64K;

INCLUDE sections.ld
