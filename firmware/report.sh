#!/bin/sh
# SPDX-License-Identifier: Apache-2.0
# Code size and stack tables of the firmware build (ctest: firmware_report;
# docs/firmware.md shows its output).
#
#   report.sh --size SIZE --nm NM --stack-report TOOL --budget BYTES --elf IMAGE.elf
#             --lib LIB.a --objects OBJ... [--ray-cost RAY_COST.elf --icount "EMULATOR..."
#             --json OUT.json --tables OUT.md] -- EMULATOR... IMAGE.elf
#
#  1. image size (text/data/bss), and its bytes by origin from the linker map
#     (library objects, test code, startup, libgcc, libc/libm) after --gc-sections;
#  2. the library archive per object, before garbage collection;
#  3. per entry point (main, kdtrav::build, validate_tree, each variant's closest-hit
#     and any-hit query through fw::trace_one<V, Q>): worst-case stack from the objects'
#     -fcallgraph-info files and the code it reaches in the image
#     (tools/stack_report.cpp), with --budget as the stack limit;
#  4. the stack high-water mark measured on the target (the image paints its stack);
#  5. with --ray-cost: instructions per ray of every variant (ray_cost.cpp under QEMU
#     with -icount), joined with each variant's code and stack in that image, and the
#     issue's targets; written as JSON (--json) and as the Markdown tables of
#     docs/firmware.md (--tables); with --docs PAGE.md also into that page, between its
#     "<!-- report:begin -->" and "<!-- report:end -->" lines. --baseline OLD.json (an
#     earlier report's JSON) adds its figures to the targets table as "before". With
#     --c-api FIRMWARE.elf --c-api-objects OBJ... (a firmware that uses the C API, the
#     rangefinder, and its own objects; the library's come from --objects): stack and code of the C API's entry points and of open_image there,
#     and the code of the whole firmware reachable from its main.
# Exit status: non-zero if the stack analysis exceeds the budget or the image fails.
set -u
size= nm= stack_tool= budget= elf= lib= objects= ray_cost= icount= json= tables= docs= baseline= c_api= c_api_cis=
while [ $# -gt 0 ]; do
  case $1 in
    --size) size=$2; shift 2 ;;
    --nm) nm=$2; shift 2 ;;
    --stack-report) stack_tool=$2; shift 2 ;;
    --budget) budget=$2; shift 2 ;;
    --elf) elf=$2; shift 2 ;;
    --lib) lib=$2; shift 2 ;;
    --ray-cost) ray_cost=$2; shift 2 ;;
    --icount) icount=$2; shift 2 ;;
    --json) json=$2; shift 2 ;;
    --tables) tables=$2; shift 2 ;;
    --docs) docs=$2; shift 2 ;;
    --baseline) baseline=$2; shift 2 ;;
    --c-api) c_api=$2; shift 2 ;;
    --c-api-objects) shift
      while [ $# -gt 0 ] && [ "${1#--}" = "$1" ]; do c_api_cis="$c_api_cis ${1%.*}.ci"; shift; done ;;
    --objects) shift
      while [ $# -gt 0 ] && [ "${1#--}" = "$1" ]; do objects="$objects $1"; shift; done ;;
    --) shift; break ;;
    *) echo "report.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
[ -n "$elf" ] && [ -n "$lib" ] && [ -n "$size" ] && [ -n "$nm" ] && [ -n "$stack_tool" ] || {
  echo "report.sh: missing arguments" >&2; exit 2; }
status=0
map=${elf%.elf}.map

# Bytes by origin (library object, libgcc, libc, the program's own objects) from a linker
# map, text + rodata under "text".
origins() {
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
  sub(/.*\//, "", f); return f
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
}' "$1"
}

echo "== 1. Image $(basename "$elf") ($(basename "$map"), after --gc-sections)"
"$size" "$elf"
echo
origins "$map"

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
high_water=$(printf '%s\n' "$out" | sed -n 's/.*stack high water \([0-9]*\).*/\1/p')

[ -n "$ray_cost" ] || exit $status
echo
echo "== 5. Instructions per ray ($(basename "$ray_cost") under QEMU -icount), code and stack per variant"
# shellcheck disable=SC2086  # $icount is the emulator's command line
costs=$($icount "$ray_cost" </dev/null 2>&1) || { echo "report.sh: $(basename "$ray_cost") failed:"; echo "$costs"; status=1; }
printf '%s\n' "$costs"
dir=$(dirname "$ray_cost")
rc_symbols=${ray_cost%.elf}.symbols rc_tsv=${ray_cost%.elf}.entry_points.tsv
"$nm" -S "$ray_cost" >"$rc_symbols"
rc_cis=
for ci in "$dir"/CMakeFiles/ray_cost.dir/*.ci; do [ -f "$ci" ] && rc_cis="$rc_cis $ci"; done
for o in $objects; do case $o in */kdtrav.dir/*) [ -f "${o%.*}.ci" ] && rc_cis="$rc_cis ${o%.*}.ci" ;; esac; done
# The loader is an entry point once the library has one.
set -- --root 'kdtrav::build(' --root 'kdtrav::validate_tree(' --root 'fw::trace_one<'
grep -q '_ZN6kdtrav10open_image' "$rc_symbols" && set -- "$@" --root 'kdtrav::open_image('
# shellcheck disable=SC2086
"$stack_tool" --budget "$budget" --sizes "$rc_symbols" --tsv "$rc_tsv" --strip 'kdtrav::' "$@" \
  --recursion 'std::__introsort_loop=64' $rc_cis >/dev/null || status=1
if [ -n "$c_api" ]; then
  api_symbols=${c_api%.elf}.symbols api_tsv=${c_api%.elf}.entry_points.tsv
  "$nm" -S "$c_api" >"$api_symbols"
  set -- --root 'main('
  for fn in kdtrav_scene_open kdtrav_closest_hit kdtrav_any_hit kdtrav_self_check; do
    grep -q " $fn\$" "$api_symbols" && set -- "$@" --root "$fn("
  done
  grep -q '_ZN6kdtrav10open_image' "$api_symbols" && set -- "$@" --root 'kdtrav::open_image('
  grep -q '_ZN6kdtrav13validate_tree' "$api_symbols" && set -- "$@" --root 'kdtrav::validate_tree('
  for o in $objects; do case $o in */kdtrav.dir/*) [ -f "${o%.*}.ci" ] && c_api_cis="$c_api_cis ${o%.*}.ci" ;; esac; done
  # shellcheck disable=SC2086
  "$stack_tool" --budget "$budget" --sizes "$api_symbols" --tsv "$api_tsv" --strip 'kdtrav::' "$@" \
    $c_api_cis >/dev/null || status=1
  echo
  echo "== 6. $(basename "$c_api") by origin ($(basename "${c_api%.elf}.map"), text + rodata, after --gc-sections)"
  api_origins=${c_api%.elf}.origins
  origins "${c_api%.elf}.map" | tee "$api_origins"
  # shellcheck disable=SC2086
  scan=$($icount "$c_api" </dev/null 2>&1) || { echo "report.sh: $(basename "$c_api") failed:"; echo "$scan"; status=1; }
  printf '%s\n' "$scan"
  scan_instructions=$(printf '%s\n' "$scan" | sed -n 's/.*instructions per scan \([0-9]*\).*/\1/p')
  scan_beams=$(printf '%s\n' "$scan" | sed -n 's/.*scan: \([0-9]*\) beams.*/\1/p')
  sed "s/\tmain\$/\t$(basename "${c_api%.elf}"): main, everything it reaches/" "$api_tsv" >>"$rc_tsv"
fi
commit=$(git -C "$(dirname "$0")" describe --always --dirty 2>/dev/null || echo unknown)
compiler=$("${size%size}g++" --version 2>/dev/null | head -1)
printf '%s\n' "$costs" | awk -v symbols="$rc_symbols" -v tsv="$rc_tsv" -v json="${json:-/dev/null}" \
  -v tables="${tables:-/dev/null}" -v scan_instructions="${scan_instructions:-}" -v scan_beams="${scan_beams:-}" -v api_origins="${api_origins:-/dev/null}" -v baseline="${baseline:-/dev/null}" -v commit="$commit" -v compiler="$compiler" -v high_water="${high_water:-0}" '
function num(x) { return x == "" ? "null" : x }
function thousands(n,   s, out) { if (n == "") return "-"; s = sprintf("%d", n); out = ""; while (length(s) > 3) { out = "," substr(s, length(s) - 2) out; s = substr(s, 1, length(s) - 3) } return s out }
function row(a, b, c, d, e) { printf "| %s | %s | %s | %s | %s |\n", a, b, c, d, e > tables }
BEGIN {
  while ((getline line < symbols) > 0) { split(line, f, " "); if (f[3] ~ /^[TtWw]$/) at[f[1]] = f[4] }
  FS = "\t"
  # Overloads (build of a soup, of an indexed mesh) share a row: the larger figures.
  while ((getline line < tsv) > 0) {
    split(line, f, "\t"); s = f[4]; l = f[5]
    if (l !~ /^fw::trace_one/) { s = l; if (!(s in label)) order[++entries] = s }
    if (!(s in stack) || f[1] + 0 > stack[s]) stack[s] = f[1] + 0
    if (!(s in code) || f[2] + 0 > code[s]) code[s] = f[2] + 0
    label[s] = l
  }
  FS = " "
  while ((getline line < baseline) > 0) {
    if (line ~ /"commit":/) { base_commit = line; sub(/.*"commit": "/, "", base_commit); sub(/".*/, "", base_commit) }
    if (line ~ /"limit":/) { v = line; sub(/.*"measured": /, "", v); sub(/,.*/, "", v); before[++nb] = v }
  }
  while ((getline line < api_origins) > 0) {
    split(line, f, " "); if (f[1] !~ /^[0-9]+$/ || f[4] == "total") continue
    o = line; sub(/^ *[0-9]+ +[0-9]+ +[0-9]+  /, "", o); flash_of[++no] = o; flash[no] = f[1] + 0
    if (o ~ /^(kdtrav |libgcc)/) library_flash += f[1]
  }
}
$1 == "ray_cost" && $3 == "rays" {
  n = ++variants; name[n] = $2; mean[n] = $6; worst[n] = $8; worst_ray[n] = $10
  a = $12; sub(/^0x/, "", a); sym[n] = at[a]
}
END {
  printf "{\n  \"generated_by\": \"firmware/report.sh\",\n  \"commit\": \"%s\",\n  \"compiler\": \"%s\",\n", commit, compiler > json
  printf "  \"target\": \"Cortex-M4F (mps2-an386 under QEMU), -Os\",\n  \"stack_high_water\": %s,\n", num(high_water) > json
  printf "  \"entry_points\": [" > json
  sep = ""
  for (i = 1; i <= entries; ++i) {
    s = order[i]
    printf "%s\n    {\"name\": \"%s\", \"stack_bytes\": %s, \"code_bytes\": %s}", sep, label[s], stack[s], code[s] > json; sep = ","
  }
  printf "\n  ],\n  \"variants\": [" > json
  best_code = -1
  for (i = 1; i <= variants; ++i) {
    s = sym[i]
    printf "%s\n    {\"name\": \"%s\", \"code_bytes\": %s, \"stack_bytes\": %s, \"mean_instructions_per_ray\": %s, \"worst_instructions_per_ray\": %s, \"worst_ray\": %s}", \
      (i > 1 ? "," : ""), name[i], num(code[s]), num(stack[s]), mean[i], worst[i], worst_ray[i] > json
    if (name[i] != "brute-force" && code[s] != "" && (best_code < 0 || code[s] + 0 < best_code)) { best_code = code[s] + 0; smallest = name[i] }
    # The 1 KiB target is for one ray; the stack of a packet variant holds an interval per lane
    # per level (docs/variants/packets.md), that of a stream variant the state of K rays
    # (docs/variants/streams.md), and their rows in the table say how much.
    if (name[i] !~ /^(packet|stream)-/ && stack[s] + 0 > worst_stack) { worst_stack = stack[s] + 0; deepest = name[i] }
    if (name[i] == "recursive-direction") { rd_mean = mean[i]; rd_worst = worst[i] }
  }
  printf "\n  ],\n  \"c_api_firmware_flash\": [" > json
  for (i = 1; i <= no; ++i) printf "%s\n    {\"origin\": \"%s\", \"text_rodata_bytes\": %d}", (i > 1 ? "," : ""), flash_of[i], flash[i] > json
  printf "\n  ],\n  \"c_api_library_flash_bytes\": %s,\n", no ? library_flash + 0 : "null" > json
  printf "  \"rangefinder_scan\": {\"beams\": %s, \"instructions\": %s},\n  \"targets\": [", num(scan_beams), num(scan_instructions) > json
  nt = 0
  t_name[++nt] = "recursive-direction mean instructions per ray"; t_limit[nt] = 2500; t_value[nt] = rd_mean
  t_name[++nt] = "recursive-direction worst instructions per ray"; t_limit[nt] = 25000; t_value[nt] = rd_worst
  t_name[++nt] = "smallest tree variant with its intersector, code bytes (" smallest ")"; t_limit[nt] = 4096; t_value[nt] = best_code
  t_name[++nt] = "worst stack of a query, bytes (" deepest ")"; t_limit[nt] = 1024; t_value[nt] = worst_stack
  for (i = 1; i <= entries; ++i) if (label[order[i]] == "kdtrav::open_image") open_stack = stack[order[i]]
  t_name[++nt] = "open_image stack, bytes"; t_limit[nt] = 512; t_value[nt] = open_stack
  for (i = 1; i <= nt; ++i)
    printf "%s\n    {\"name\": \"%s\", \"limit\": %d, \"measured\": %s, \"met\": %s}", (i > 1 ? "," : ""), t_name[i], t_limit[i], \
      num(t_value[i]), t_value[i] == "" ? "null" : (t_value[i] + 0 <= t_limit[i] ? "true" : "false") > json
  printf "\n  ]\n}\n" > json

  printf "<!-- generated by firmware/report.sh at %s (%s) -->\n\n", commit, compiler > tables
  row("variant (closest hit)", "code bytes", "worst-case stack", "instructions per ray, mean", "worst")
  row("---", "---:", "---:", "---:", "---:")
  for (i = 1; i <= variants; ++i) row(name[i], thousands(code[sym[i]]), thousands(stack[sym[i]]), thousands(mean[i]), thousands(worst[i]))
  printf "\n" > tables
  printf "| entry point | worst-case stack | code bytes |\n|---|---:|---:|\n" > tables
  for (i = 1; i <= entries; ++i) {
    s = order[i]
    printf "| `%s` | %s | %s |\n", label[s], thousands(stack[s]), thousands(code[s]) > tables
  }
  if (no) {
    printf "\n| the rangefinder firmware by origin | flash bytes (text + rodata) |\n|---|---:|\n" > tables
    for (i = 1; i <= no; ++i) printf "| %s | %s |\n", flash_of[i], thousands(flash[i]) > tables
    printf "| **kdtrav in it**: its objects (C API, loader, traversal, intersector) and the libgcc helpers | **%s** |\n", thousands(library_flash) > tables
  }
  if (scan_instructions != "")
    printf "\nOne rangefinder scan (%s beams, closest hit through the C API, the digest included): %s instructions, %s per beam.\n", \
      thousands(scan_beams), thousands(scan_instructions), thousands(int(scan_instructions / scan_beams + 0.5)) > tables
  printf "\n| target | limit | before (%s) | measured | met |\n|---|---:|---:|---:|---|\n", nb ? base_commit : "no baseline" > tables
  for (i = 1; i <= nt; ++i)
    printf "| %s | %s | %s | %s | %s |\n", t_name[i], thousands(t_limit[i]), before[i] == "" || before[i] == "null" ? "-" : thousands(before[i]),
      t_value[i] == "" ? "not measured" : thousands(t_value[i]), t_value[i] == "" ? "-" : (t_value[i] + 0 <= t_limit[i] ? "yes" : "**no**") > tables
}'
[ -n "$tables" ] && cat "$tables"
if [ -n "$docs" ] && [ -n "$tables" ]; then
  grep -q '^<!-- report:begin -->$' "$docs" && grep -q '^<!-- report:end -->$' "$docs" ||
    { echo "report.sh: $docs has no report:begin/report:end lines" >&2; exit 1; }
  awk -v tables="$tables" '
    /^<!-- report:begin -->$/ { print; while ((getline l < tables) > 0) print l; skip = 1; next }
    /^<!-- report:end -->$/ { skip = 0 }
    !skip' "$docs" >"$docs.new" && mv "$docs.new" "$docs" && echo "report.sh: tables written into $docs"
fi
exit $status
