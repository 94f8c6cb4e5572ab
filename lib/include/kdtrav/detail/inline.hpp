// SPDX-License-Identifier: Apache-2.0
// KDTRAV_INLINE marks the small functions of the traversal hot loop. GCC 12 otherwise
// keeps cross_split and the ray precomputation as calls inside the loop (seen with
// objdump), which costs more than the arithmetic they do.
#pragma once

#if defined(__GNUC__) || defined(__clang__)
#define KDTRAV_INLINE [[gnu::always_inline]] inline
#else
#define KDTRAV_INLINE inline
#endif

// KDTRAV_NOINLINE keeps a function with a large frame out of its callers, so that two
// calls of it in one caller do not add up their frames on the call stack (the firmware's
// stack budget, docs/firmware.md).
#if defined(__GNUC__) || defined(__clang__)
#define KDTRAV_NOINLINE [[gnu::noinline]]
#else
#define KDTRAV_NOINLINE
#endif

namespace kdtrav::detail {

// A read prefetch hint; no effect where the compiler has no such builtin.
KDTRAV_INLINE void prefetch(const void* address) {
#if defined(__GNUC__) || defined(__clang__)
    __builtin_prefetch(address, 0, 3);
#else
    (void)address;
#endif
}

}  // namespace kdtrav::detail
