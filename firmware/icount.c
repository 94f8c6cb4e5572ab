/* SPDX-License-Identifier: Apache-2.0 */
/* Instruction counting with the CMSDK APB timer 0 of mps2-an385/an386 (icount.h). */
#include "icount.h"

/* CMSDK APB timer 0 (ARM DDI 0479, 4.3): CTRL, VALUE (counts down at PCLK), RELOAD. */
#define FW_TIMER0 ((volatile uint32_t*)0x40000000u)
enum { TIMER_CTRL = 0, TIMER_VALUE = 1, TIMER_RELOAD = 2 };

/* A loop of exactly 2 instructions per iteration (subs, bne). */
static uint32_t ticks_for_loop(uint32_t iterations) {
    const uint32_t start = fw_icount_now();
    __asm volatile("1: subs %0, %0, #1\n\tbne 1b" : "+r"(iterations) : : "cc");
    return start - fw_icount_now();
}

/* ticks = g_base + instructions * g_ticks / g_instructions */
static uint32_t g_base, g_ticks, g_instructions;

int fw_icount_calibrate(void) {
    enum { SHORT = 1000, LONG = 101000 };
    FW_TIMER0[TIMER_CTRL] = 0;
    FW_TIMER0[TIMER_RELOAD] = 0xFFFFFFFFu;
    FW_TIMER0[TIMER_VALUE] = 0xFFFFFFFFu;
    FW_TIMER0[TIMER_CTRL] = 1;
    {
        const uint32_t a = ticks_for_loop(SHORT), b = ticks_for_loop(LONG), c = ticks_for_loop(LONG);
        const uint32_t empty_start = fw_icount_now();
        g_base = empty_start - fw_icount_now();
        g_ticks = b - a;
        g_instructions = 2u * (LONG - SHORT);
        /* Under -icount the same code takes the same time, to the tick: the timer's
         * 40 ns ticks and the 2^N ns instructions only differ in phase. */
        return (b > c ? b - c : c - b) <= 1 && g_ticks > 0;
    }
}

uint32_t fw_icount_now(void) { return FW_TIMER0[TIMER_VALUE]; }

uint32_t fw_icount_between(uint32_t start, uint32_t end) {
    const uint32_t ticks = start - end;
    const uint32_t net = ticks > g_base ? ticks - g_base : 0;
    return (uint32_t)(((uint64_t)net * g_instructions + g_ticks / 2) / g_ticks);
}
