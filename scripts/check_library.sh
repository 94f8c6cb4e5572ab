#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The library's portability gate (docs/firmware.md, "What CI checks"):
#
#   a. host builds of lib/ with g++ and clang++-14, -Wall -Wextra -Werror -fno-exceptions
#      -fno-rtti (plus the library's own -Wpedantic -Wconversion), every public header
#      compiled alone in a TU of its own, every variant's traversal with the shipped
#      triangle test compiled with -Wdouble-promotion -Werror (scripts/checks/
#      double_promotion.cpp: no implicit double on a Cortex-M4F's hot path), and the golden
#      digests of the firmware test computed by each compiler, which must agree;
#   b. the Cortex-M4F cross build of the library and the on-target test image, run under
#      qemu-system-arm (mps2-an386): build, brute-force agreement and bit-identical
#      digests against the host, the rangefinder example (an exported image in flash,
#      traced through the C API) against the host's kdtrav trace, the heap link ban and
#      its proof, the tables of code size, stack and instructions per ray;
#   c. the nm heap check on the library archives (ARM and host) and the test object.
#
#   scripts/check_library.sh            # build dirs under build-check/ (KDTRAV_CHECK_DIR)
#   KDTRAV_CHECK_M3=1 scripts/check_library.sh   # also the soft-float Cortex-M3 (+~30 s)
#
# Needs cmake, g++, clang++-14, gcc-arm-none-eabi, libnewlib-arm-none-eabi,
# libstdc++-arm-none-eabi-newlib, qemu-system-arm (Debian 12 packages). About 1-2 min
# on 2 cores from scratch. Exits non-zero if any step fails, after running the others.
set -u
root=$(cd "$(dirname "$0")/.." && pwd)
out=${KDTRAV_CHECK_DIR:-$root/build-check}
jobs=${KDTRAV_CHECK_JOBS:-2}
mkdir -p "$out"

if command -v ninja >/dev/null 2>&1; then generator=Ninja; else generator="Unix Makefiles"; fi
host_flags="-Wall -Wextra -Werror -fno-exceptions -fno-rtti"

declare -a summary=()
failed=0
record() {  # record NAME STATUS [DETAIL]
  local mark=PASS
  if [ "$2" -ne 0 ]; then mark=FAIL; failed=1; fi
  summary+=("$(printf '%-4s  %-44s %s' "$mark" "$1" "${3:-}")")
}
section() { printf '\n======== %s  [%ds]\n' "$*" "$SECONDS"; }

missing=
for tool in cmake g++ clang++-14 arm-none-eabi-g++ arm-none-eabi-nm arm-none-eabi-size qemu-system-arm nm; do
  command -v "$tool" >/dev/null 2>&1 || missing="$missing $tool"
done
if [ -n "$missing" ]; then
  echo "check_library: missing tools:$missing" >&2
  echo "  apt-get install -y --no-install-recommends cmake ninja-build g++ clang-14 gcc-arm-none-eabi \\" >&2
  echo "    libnewlib-arm-none-eabi libstdc++-arm-none-eabi-newlib qemu-system-arm" >&2
  exit 2
fi

# ---- a. host compilers ------------------------------------------------------------------
declare -A digests=()
for cxx in g++ clang++-14; do
  case $cxx in g++) dir=$out/host-gcc ;; *) dir=$out/host-clang ;; esac
  section "a. host $cxx: library, standalone headers, host digests ($dir)"
  if cmake -S "$root/firmware" -B "$dir" -G "$generator" -DCMAKE_BUILD_TYPE=Release \
       -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_CXX_FLAGS="$host_flags" >"$dir.configure.log" 2>&1 \
     && cmake --build "$dir" -j "$jobs"; then
    record "host $cxx: lib + $(ls "$dir"/header_check/*.cpp 2>/dev/null | wc -l) header TUs" 0 "-Werror"
  else
    cat "$dir.configure.log" 2>/dev/null | tail -20
    record "host $cxx: lib + header TUs" 1 "build failed"
    continue
  fi
  # Traversal headers without implicit float -> double promotion (compile only).
  if "$cxx" -std=c++20 $host_flags -Wdouble-promotion -ffp-contract=off -fno-math-errno -I"$root/lib/include" \
       -c "$root/scripts/checks/double_promotion.cpp" -o "$dir/double_promotion.o"; then
    record "host $cxx: traversal headers, -Wdouble-promotion" 0 "every variant, soup and indexed"
  else
    record "host $cxx: traversal headers, -Wdouble-promotion" 1 "implicit float -> double"
  fi
  if digest=$("$dir/host_digest"); then
    printf '%s\n' "$digest"
    digests[$cxx]=$(printf '%s\n' "$digest" | grep -E '^(scene|tree|rays|reference|variant)')
    record "host $cxx: variants agree with brute force" 0
  else
    printf '%s\n' "$digest"
    record "host $cxx: variants agree with brute force" 1 "see host_digest output"
  fi
done
# Same bits from both compilers. A variant registered between the two builds (other
# work in the tree) is listed, not failed; in CI both builds see one checkout.
if [ -n "${digests[g++]:-}" ] && [ -n "${digests[clang++-14]:-}" ]; then
  declare -A from_gcc=()
  while read -r kind name rest; do
    [ "$kind" = variant ] && from_gcc["variant $name"]="$rest" || from_gcc["$kind"]="$name $rest"
  done <<<"${digests[g++]}"
  differ=0 compared=0 only=
  while read -r kind name rest; do
    if [ "$kind" = variant ]; then key="variant $name" value=$rest; else key=$kind value="$name $rest"; fi
    if [ -z "${from_gcc[$key]+x}" ]; then only="$only ${key#variant }"; continue; fi
    compared=$((compared + 1))
    if [ "${from_gcc[$key]}" != "$value" ]; then
      echo "differs: $key"; echo "  g++:        ${from_gcc[$key]}"; echo "  clang++-14: $value"; differ=1
    fi
    unset "from_gcc[$key]"
  done <<<"${digests[clang++-14]}"
  for key in "${!from_gcc[@]}"; do only="$only ${key#variant }"; done
  [ -n "$only" ] && echo "not compared (registered between the two builds):$only"
  record "host digests: g++ == clang++-14" $differ "$compared lines: scene, tree, rays, every variant"
fi

# ---- b. Cortex-M cross build and QEMU ------------------------------------------------------
run_arm() {  # run_arm MCU DIR
  local mcu=$1 dir=$2
  section "b. ARM $mcu: cross build, on-target test under QEMU, size and stack ($dir)"
  if ! { cmake -S "$root/firmware" -B "$dir" -G "$generator" \
           -DCMAKE_TOOLCHAIN_FILE="$root/cmake/toolchain-arm-none-eabi.cmake" -DKDTRAV_MCU="$mcu" \
           >"$dir.configure.log" 2>&1 && cmake --build "$dir" -j "$jobs"; }; then
    tail -20 "$dir.configure.log" 2>/dev/null
    record "ARM $mcu: cross build (lib, headers, test image)" 1 "build failed"
    return
  fi
  record "ARM $mcu: cross build (lib, headers, test image)" 0 "-Werror, heap ban linked"
  local log=$dir/ctest.log
  (cd "$dir" && ctest --output-on-failure -V) >"$log" 2>&1
  local st=$?
  # What the on-target test and the report printed (ctest -V puts the test's number in
  # front of each of its lines; the heap tests' expected link errors stay in the log),
  # then ctest's verdicts.
  local n
  for t in target_test rangefinder firmware_report; do
    n=$(sed -n "s/.*Test  *#\([0-9]*\): $t .*/\1/p" "$log" | head -1)
    [ -n "$n" ] && sed -n "s/^$n: //p" "$log" |
      grep -vE '^(Test command|Working Directory|Environment variables|Test timeout|Test Pass Reason|Test Passed|Required regular expression|Test Failed)'
  done
  grep -E 'Test +#' "$log"
  for t in target_test rangefinder heap_symbols heap_symbols_catches_probe heap_ban_catches_malloc firmware_report; do
    if grep -qE "Test +#[0-9]+: $t \.+ +Passed" "$log"; then record "ARM $mcu: ctest $t" 0
    else record "ARM $mcu: ctest $t" 1 "see $log"; fi
  done
  [ $st -eq 0 ] || failed=1
}
run_arm m4 "$out/arm-m4"
[ "${KDTRAV_CHECK_M3:-0}" = 1 ] && run_arm m3 "$out/arm-m3"

# ---- c. nm heap check on the archives -------------------------------------------------------
section "c. nm heap check (library archives and the test object)"
arm_objs=$(ls "$out/arm-m4/kdtrav/libkdtrav.a" "$out"/arm-m4/CMakeFiles/target_test_code.dir/target_test.cpp.obj 2>/dev/null)
if [ -n "$arm_objs" ]; then
  # shellcheck disable=SC2086
  sh "$root/firmware/check_heap_symbols.sh" arm-none-eabi-nm $arm_objs; record "nm heap check: ARM archive + test object" $?
else
  record "nm heap check: ARM archive + test object" 1 "not built"
fi
host_libs=$(ls "$out"/host-*/kdtrav/libkdtrav.a 2>/dev/null)
if [ -n "$host_libs" ]; then
  # shellcheck disable=SC2086
  sh "$root/firmware/check_heap_symbols.sh" nm $host_libs; record "nm heap check: host archives" $?
else
  record "nm heap check: host archives" 1 "not built"
fi

section "summary"
printf '%s\n' "${summary[@]}"
echo "(${SECONDS}s)"
if [ $failed -ne 0 ]; then
  echo "check_library: FAILED"
  exit 1
fi
echo "check_library: all checks passed"
