# SPDX-License-Identifier: Apache-2.0
# Cross toolchain for bare-metal Cortex-M with Debian's arm-none-eabi GCC 12 and newlib.
#
#   cmake -S firmware -B build-arm -G Ninja \
#         -DCMAKE_TOOLCHAIN_FILE=cmake/toolchain-arm-none-eabi.cmake [-DKDTRAV_MCU=m3]
#
# KDTRAV_MCU selects the core and the QEMU machine that runs the test image:
#   m4 (default): Cortex-M4F, hard-float single-precision FPU, QEMU mps2-an386
#   m3:           Cortex-M3, soft-float,                        QEMU mps2-an385
# Both boards share one memory map (firmware/board_mps2.ld).
#
# The flags here are what every object of the image needs (architecture, section
# garbage collection, no exceptions/RTTI, no thread-safe statics or atexit, which would
# pull in locks and allocation). The library's own rounding flags (-ffp-contract=off,
# -fno-math-errno) come from the kdtrav target itself (lib/CMakeLists.txt).
# Startup, linker script and heap ban live in firmware/ (docs/firmware.md).

set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)

set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
set(CMAKE_ASM_COMPILER arm-none-eabi-gcc)
# The compiler checks cannot link an executable without our linker script and startup.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

if(NOT DEFINED KDTRAV_MCU)
  set(KDTRAV_MCU m4)
endif()
# try_compile projects re-read this file; hand them the same choice.
list(APPEND CMAKE_TRY_COMPILE_PLATFORM_VARIABLES KDTRAV_MCU)

if(KDTRAV_MCU STREQUAL "m4")
  set(_kdtrav_arch "-mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16")
  set(KDTRAV_QEMU_MACHINE mps2-an386)
elseif(KDTRAV_MCU STREQUAL "m3")
  set(_kdtrav_arch "-mcpu=cortex-m3 -mthumb -mfloat-abi=soft")
  set(KDTRAV_QEMU_MACHINE mps2-an385)
else()
  message(FATAL_ERROR "KDTRAV_MCU must be m4 or m3, not '${KDTRAV_MCU}'")
endif()

set(CMAKE_C_FLAGS_INIT "${_kdtrav_arch} -ffunction-sections -fdata-sections")
set(CMAKE_CXX_FLAGS_INIT
    "${_kdtrav_arch} -ffunction-sections -fdata-sections -fno-exceptions -fno-rtti -fno-threadsafe-statics -fno-use-cxa-atexit")
set(CMAKE_ASM_FLAGS_INIT "${_kdtrav_arch}")
# nano.specs: newlib-nano's small libc (memcpy, memmove, log2 ...). No rdimon: output
# goes through raw semihosting calls, so nothing pulls in newlib's stdio or its malloc.
set(CMAKE_EXE_LINKER_FLAGS_INIT "${_kdtrav_arch} --specs=nano.specs -nostartfiles -Wl,--gc-sections")

# Host programs (cmake, qemu) from the host; libraries and headers only from the sysroot.
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)

# Put in front of every add_test() whose command is an executable target, so ctest runs
# the image under QEMU. Semihosting output and the exit status go through one chardev
# on stdout (QEMU 7.2 otherwise splits SYS_WRITE0 to stderr); the list ends in -kernel.
set(CMAKE_CROSSCOMPILING_EMULATOR
    qemu-system-arm -M ${KDTRAV_QEMU_MACHINE} -display none -monitor none -serial none
    -chardev stdio,id=con0 -semihosting-config enable=on,target=native,chardev=con0 -kernel)
