// SPDX-License-Identifier: Apache-2.0
/* Raw ARM semihosting (ARM DUI 0471, "Semihosting operations"), shared by startup.c and
 * mini_test.hpp. A `bkpt 0xAB` with the operation in r0 and its argument in r1 traps
 * into the debugger, here QEMU with -semihosting-config enable=on. Nothing of newlib is
 * involved, so output needs neither stdio nor a heap. */
#ifndef KDTRAV_FIRMWARE_SEMIHOSTING_H
#define KDTRAV_FIRMWARE_SEMIHOSTING_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

enum {
    FW_SYS_WRITE0 = 0x04,        /* r1: a NUL-terminated string, written to the console */
    FW_SYS_EXIT_EXTENDED = 0x20, /* r1: {reason, exit status} */
};

static inline uint32_t fw_semihost_call(uint32_t op, const void* arg) {
    register uint32_t r0 __asm("r0") = op;
    register const void* r1 __asm("r1") = arg;
    __asm volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}

/* Ends the program with `status` as QEMU's exit status (startup.c). */
void fw_semihost_exit(int status) __attribute__((noreturn));

/* Bytes of the stack reservation written since reset, and its size (startup.c). */
uint32_t fw_stack_high_water(void);
uint32_t fw_stack_reserved(void);

#ifdef __cplusplus
}
#endif

#endif
