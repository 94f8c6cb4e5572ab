#!/bin/sh
# SPDX-License-Identifier: Apache-2.0
# Code size and stack tables of the firmware build (ctest: firmware_report;
# docs/firmware.md shows its output).
#
#   report.sh --size SIZE --nm NM --stack-report TOOL --budget BYTES --elf IMAGE.elf
#             --lib LIB.a --objects OBJ... -- EMULATOR... IMAGE.elf
#
#  1. image size (text/data/bss), and its bytes by origin from the linker map
#     (library objects, test code, startup, libgcc, libc/libm) after --gc-sections;
#  2. the library archive per object, before garbage collection;
#  3. per entry point (main, kdtrav::build, validate_tree, each variant's closest-hit
#     and any-hit query through fw::trace_one<V, Q>): worst-case stack from the objects'
#     -fcallgraph-info files and the code it reaches in the image
#     (tools/stack_report.cpp), with --budget as the stack limit;
#  4. the stack high-water mark measured on the target (the image paints its stack).
# Exit status: non-zero if the stack analysis exceeds the budget or the image fails.
set -u
size= nm= stack_tool= budget= elf= lib= objects=
while [ $# -gt 0 ]; do
  case $1 in
    --size) size=$2; shift 2 ;;
    --nm) nm=$2; shift 2 ;;
    --stack-report) stack_tool=$2; shift 2 ;;
    --budget) budget=$2; shift 2 ;;
    --elf) elf=$2; shift 2 ;;
    --lib) lib=$2; shift 2 ;;
    --objects) shift
      while [ $# -gt 0 ] && [ "$1" != "--" ]; do objects="$objects $1"; shift; done ;;
    --) shift; break ;;
    *) echo "report.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
[ -n "$elf" ] && [ -n "$lib" ] && [ -n "$size" ] && [ -n "$nm" ] && [ -n "$stack_tool" ] || {
  echo "report.sh: missing arguments" >&2; exit 2; }
status=0
map=${elf%.elf}.map

echo "== 1. Image $(basename "$elf") ($(basename "$map"), after --gc-sections)"
"$size" "$elf"
echo
awk '
function hex(s,   i, c, v) {
  v = 0; s = tolower(s); sub(/^0x/, "", s)
  for (i = 1; i <= length(s); ++i) { c = index("0123456789abcdef", substr(s, i, 1)); v = v * 16 + c - 1 }
  return v
}
function origin(f) {
  if (f ~ /libkdtrav\.a\(/) { sub(/.*libkdtrav\.a\(/, "", f); sub(/\)$/, "", f); return "kdtrav " f }
  if (f ~ /target_test\.cpp\.obj/) return "test code (target_test.cpp, incl. all header-only variants)"
  if (f ~ /startup\.c\.obj/) return "startup.c"
  if (f ~ /libgcc\.a/) return "libgcc (soft double, 64-bit division)"
  if (f ~ /libm\.a|libm_nano\.a/) return "newlib libm (log2, lround)"
  if (f ~ /libc\.a|libc_nano\.a|libg_nano\.a/) return "newlib libc (memcpy, memmove, memset)"
  return f
}
function add(sec, sz, f,   o) {
  if (hex(sz) == 0) return
  o = origin(f); seen[o] = 1
  if (sec ~ /^\.(bss|COMMON)/ || sec == "COMMON") bss[o] += hex(sz)
  else if (sec ~ /^\.data/) data[o] += hex(sz)
  else if (sec ~ /^\.(text|rodata|isr_vector|ARM|init_array|preinit_array|fini_array|glue|vfp11)/) text[o] += hex(sz)
}
/^Linker script and memory map/ { inmap = 1; next }
!inmap { next }
/^ [.A-Za-z_]/ && $1 != "*fill*" {
  if (NF >= 4 && $2 ~ /^0x/ && $3 ~ /^0x/) { add($1, $3, $4); pending = "" } else if (NF == 1) pending = $1
  next
}
pending != "" && NF >= 3 && $1 ~ /^0x/ && $2 ~ /^0x/ { add(pending, $2, $3); pending = ""; next }
{ pending = "" }
END {
  printf "  %8s %8s %8s  %s\n", "text", "data", "bss", "origin"
  n = 0; for (o in seen) names[++n] = o
  for (i = 1; i <= n; ++i) for (j = i + 1; j <= n; ++j) if (names[j] < names[i]) { t = names[i]; names[i] = names[j]; names[j] = t }
  for (i = 1; i <= n; ++i) {
    o = names[i]; printf "  %8d %8d %8d  %s\n", text[o], data[o], bss[o], o
    tt += text[o]; td += data[o]; tb += bss[o]
  }
  printf "  %8d %8d %8d  total\n", tt, td, tb
}' "$map"

echo
echo "== 2. Library archive $(basename "$lib") per object (before --gc-sections)"
"$size" -t "$lib" | sed 's/ (ex [^)]*)//'

echo
echo "== 3. Stack and code per entry point (static: -fstack-usage, -fcallgraph-info=su, nm -S)"
cis=
for o in $objects; do
  ci=${o%.*}.ci
  [ -f "$ci" ] && cis="$cis $ci"
done
for ci in "$(dirname "$elf")"/CMakeFiles/target_test.dir/*.ci; do
  [ -f "$ci" ] && cis="$cis $ci"
done
# Indirect calls: the test runner calls its bodies, the startup its constructors, through
# pointers. Recursion: std::sort's introsort recurses at most 2*log2(n) + 1 <= 63 levels
# for n < 2^32 elements (libstdc++ bits/stl_algo.h, depth limit 2 * __lg(n)), then
# switches to heap sort. fw::add_sphere_face subdivides 2 levels (3 frames).
symbols=${elf%.elf}.symbols
"$nm" -S "$elf" >"$symbols"
# shellcheck disable=SC2086  # word splitting of the file lists is intended
"$stack_tool" --budget "$budget" --sizes "$symbols" --strip 'kdtrav::' --root 'main(' --root 'Reset_Handler' --root 'kdtrav::build(' \
  --root 'kdtrav::validate_tree(' --root 'kdtrav::tree_statistics(' --root 'fw::trace_one<' \
  --indirect 'mt::run_all=mt_body_' --indirect 'Reset_Handler=_GLOBAL__sub_I' \
  --recursion 'std::__introsort_loop=64' --recursion 'fw::add_sphere_face=3' $cis || status=1

echo
echo "== 4. Stack measured on the target (painted stack, whole test run)"
out=$("$@" </dev/null 2>&1) || { echo "report.sh: the image failed under the emulator:"; echo "$out"; status=1; }
printf '%s\n' "$out" | grep 'stack high water' | sed 's/^ */  /'
exit $status
