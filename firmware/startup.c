// SPDX-License-Identifier: Apache-2.0
/* Reset and fault handling for the kdtrav test image on Cortex-M (ARMv7-M).
 *
 * Newlib's crt0 assumes a hosted loader; a Cortex-M core instead reads its initial
 * stack pointer and reset vector from the table at address 0, so the image brings its
 * own. Reset_Handler enables the FPU, initialises .data/.bss, paints the stack (for the
 * high-water mark), runs the static constructors and calls main(). The exit status
 * leaves through semihosting SYS_EXIT_EXTENDED, which QEMU turns into its own exit
 * status; a fault exits with 131 instead of hanging. No newlib stdio, no rdimon: there
 * is nothing here that could allocate.
 */
#include <stdint.h>

#include "semihosting.h"

extern uint32_t _sidata, _sdata, _edata, _sbss, _ebss, __stack_limit, _estack;
extern void (*__preinit_array_start[])(void);
extern void (*__preinit_array_end[])(void);
extern void (*__init_array_start[])(void);
extern void (*__init_array_end[])(void);

int main(int argc, char** argv);

/* What an untouched stack word holds; see fw_stack_high_water(). */
#define STACK_PAINT 0xC5C5C5C5u

/* Exit status of any fault: 128 + 3 (HardFault's exception number), as in the probe. */
#define FAULT_EXIT_STATUS 131

void fw_semihost_exit(int status) {
    /* ARM semihosting SYS_EXIT_EXTENDED (0x20): r1 points at {reason, subcode};
     * ADS_ApplicationExit (0x20026) with the subcode becomes QEMU's exit status. */
    const uint32_t block[2] = {0x20026u, (uint32_t)status};
    fw_semihost_call(FW_SYS_EXIT_EXTENDED, block);
    for (;;) {}
}

static void Fault_Handler(void) { fw_semihost_exit(FAULT_EXIT_STATUS); }

/* Stack bytes never written since reset: the painted words left at the bottom of the
 * stack reservation. */
uint32_t fw_stack_high_water(void) {
    const uint32_t* p = &__stack_limit;
    while (p < &_estack && *p == STACK_PAINT) ++p;
    return (uint32_t)((uintptr_t)&_estack - (uintptr_t)p);
}

uint32_t fw_stack_reserved(void) { return (uint32_t)((uintptr_t)&_estack - (uintptr_t)&__stack_limit); }

void Reset_Handler(void) {
#if defined(__ARM_FP)
    /* CPACR: full access to coprocessors 10 and 11 (the FPU) before any float code. */
    volatile uint32_t* const cpacr = (volatile uint32_t*)0xE000ED88u;
    *cpacr |= 0xFu << 20;
    __asm volatile("dsb\n\tisb" ::: "memory");
#endif
    for (uint32_t *src = &_sidata, *dst = &_sdata; dst < &_edata;) *dst++ = *src++;
    for (uint32_t* dst = &_sbss; dst < &_ebss;) *dst++ = 0;

    /* Paint the stack below this frame, leaving 64 bytes below the stack pointer alone. */
    uint32_t* sp;
    __asm volatile("mov %0, sp" : "=r"(sp));
    for (volatile uint32_t* p = &__stack_limit; p < sp - 16;) *p++ = STACK_PAINT;

    for (void (**f)(void) = __preinit_array_start; f < __preinit_array_end; ++f) (*f)();
    for (void (**f)(void) = __init_array_start; f < __init_array_end; ++f) (*f)();

    static char name[] = "kdtrav-target";
    static char* argv[] = {name, 0};
    fw_semihost_exit(main(1, argv));
}

/* ARMv7-M system exceptions 1..15, then a few external interrupts (none is enabled).
   Laid out by hand, a row per group of the architecture's table. */
/* clang-format off */
__attribute__((section(".isr_vector"), used)) void (*const fw_vector_table[16 + 16])(void) = {
    (void (*)(void))(&_estack),
    Reset_Handler,
    Fault_Handler, /* NMI */
    Fault_Handler, /* HardFault */
    Fault_Handler, /* MemManage */
    Fault_Handler, /* BusFault */
    Fault_Handler, /* UsageFault */
    0, 0, 0, 0,
    Fault_Handler, /* SVCall */
    Fault_Handler, /* DebugMonitor */
    0,
    Fault_Handler, /* PendSV */
    Fault_Handler, /* SysTick */
    Fault_Handler, Fault_Handler, Fault_Handler, Fault_Handler, Fault_Handler, Fault_Handler,
    Fault_Handler, Fault_Handler, Fault_Handler, Fault_Handler, Fault_Handler, Fault_Handler,
    Fault_Handler, Fault_Handler, Fault_Handler, Fault_Handler,
};
/* clang-format on */
