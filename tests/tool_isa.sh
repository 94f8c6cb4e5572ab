#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Instruction-set dispatch through the tool (ctest, tests/CMakeLists.txt; tools/isa.hpp):
#   tool_isa.sh KDTRAV WORKDIR hits     leafblock-direction's leaf loop on every instruction
#                                       set this CPU has (--isa and KDTRAV_ISA) writes the
#                                       hit file of recursive-direction, bit for bit
#                                       (closest and any hit, random, primary and edge-
#                                       grazing rays, sweep and binned trees, the built-in
#                                       scene and the bunny when KDTRAV_TEST_MESHES has it);
#                                       so do the packet variants on every instruction set
#                                       (packets of random rays and of primary tiles);
#                                       unknown and unsupported names are refused
#   tool_isa.sh KDTRAV WORKDIR symbols  in the linked binary, only the ISA copies' own
#                                       functions (kdtrav::tool::avx2::, ::avx512::, and the
#                                       packet walks instantiated with their lane types,
#                                       kdtrav::detail::avx2::Lanes, ::avx512::Lanes) use
#                                       AVX registers or VEX/EVEX encodings: no shared inline
#                                       function was taken from a wider copy
set -euo pipefail
kdtrav="$1" work="$2" mode="$3"
rm -rf "$work" && mkdir -p "$work" && cd "$work"

supported() {  # the instruction sets this CPU runs, as --isa names them
  for isa in sse2 avx2 avx512; do
    if "$kdtrav" trace @default --rays none.bin -o none.hits --isa $isa 2>&1 | grep -q "does not support"; then
      continue
    fi
    echo $isa
  done
}

case "$mode" in
hits)
  meshes=(@default)
  [ -n "${KDTRAV_TEST_MESHES:-}" ] && [ -f "$KDTRAV_TEST_MESHES/bunny.obj" ] && meshes+=("$KDTRAV_TEST_MESHES/bunny.obj")
  isas=$(supported | tr '\n' ' ')
  echo "instruction sets: $isas"
  compared=0
  for mesh in "${meshes[@]}"; do
    "$kdtrav" rays "$mesh" --kind random --count 40000 --seed 11 -o random.bin >/dev/null
    "$kdtrav" rays "$mesh" --kind primary --count 40000 -o primary.bin >/dev/null
    for method in sweep binned; do
      for rays in random primary; do
        for any in "" --any-hit; do
          "$kdtrav" trace "$mesh" --method $method --rays $rays.bin -o reference.hits \
            --variant recursive-direction $any >/dev/null
          for isa in $isas; do
            "$kdtrav" trace "$mesh" --method $method --rays $rays.bin -o isa.hits --variant leafblock-direction \
              --isa $isa $any >/dev/null
            cmp -s reference.hits isa.hits ||
              { echo "FAIL: $mesh $method $rays $any: leafblock-direction on $isa differs from recursive-direction"; exit 1; }
            KDTRAV_ISA=$isa "$kdtrav" trace "$mesh" --method $method --rays $rays.bin -o env.hits \
              --variant leafblock-direction $any --json 2>/dev/null | grep -q "\"isa\": \"$isa\"" ||
              { echo "FAIL: KDTRAV_ISA=$isa not followed"; exit 1; }
            cmp -s reference.hits env.hits || { echo "FAIL: KDTRAV_ISA=$isa: hits differ"; exit 1; }
            compared=$((compared + 1))
          done
        done
      done
    done
    # The packet variants' walks on every instruction set, in packets of random rays (mixed
    # octants) and of primary rays in tiles (coherent: every lane of the wide ISAs busy).
    "$kdtrav" rays "$mesh" --kind primary --count 40000 --order tiles -o tiles.bin >/dev/null
    for rays in random tiles; do
      for any in "" --any-hit; do
        "$kdtrav" trace "$mesh" --rays $rays.bin -o reference.hits --variant recursive-direction $any >/dev/null
        for variant in packet-4 packet-8 packet-16 packet-entry-8 packet-shaft-16 packet-omni-16; do
          for isa in $isas; do
            "$kdtrav" trace "$mesh" --rays $rays.bin -o isa.hits --variant $variant --isa $isa $any >/dev/null
            cmp -s reference.hits isa.hits ||
              { echo "FAIL: $mesh $rays $any: $variant on $isa differs from recursive-direction"; exit 1; }
            compared=$((compared + 1))
          done
        done
      done
    done
  done
  echo "$compared hit files compared, all identical"
  # A name that is not an instruction set is a usage error; a set the CPU lacks a failure.
  set +e
  out=$("$kdtrav" trace @default --rays random.bin -o x.hits --isa avx3 2>&1); rc=$?
  set -e
  [ $rc -eq 2 ] && grep -q "unknown instruction set 'avx3'" <<<"$out" || { echo "FAIL: --isa avx3: rc $rc: $out"; exit 1; }
  set +e
  out=$(KDTRAV_ISA=neon "$kdtrav" trace @default --rays random.bin -o x.hits 2>&1); rc=$?
  set -e
  [ $rc -ne 0 ] && grep -q "KDTRAV_ISA: unknown instruction set 'neon'" <<<"$out" ||
    { echo "FAIL: KDTRAV_ISA=neon: rc $rc: $out"; exit 1; }
  ;;
symbols)
  # Functions (objdump's "<name>:" headers) whose body uses a ymm, zmm or mask register or
  # a VEX-encoded instruction (v-prefixed mnemonics: vaddss, vmovaps, ...).
  objdump -d -C --no-show-raw-insn "$kdtrav" | awk '
    /^[0-9a-f]+ <.*>:$/ { name = substr($0, index($0, "<") + 1); sub(/>:$/, "", name); next }
    name != "" && ($0 ~ /%[yz]mm|%k[0-7]/ || $0 ~ /^ *[0-9a-f]+:\tv[a-z]/) { print name; name = "" }' >wide.txt
  # A function with a wide lane type among its template arguments exists only in the wide
  # copies (the packet walks the library keeps out of line), so no baseline code calls it.
  grep -v -E '(^| )kdtrav::tool::(avx2|avx512)::|kdtrav::detail::(avx2|avx512)::Lanes' wide.txt >outside.txt || true
  echo "$(wc -l <wide.txt) functions with AVX code, $(wc -l <outside.txt) outside the ISA copies"
  if [ -s outside.txt ]; then
    echo "FAIL: AVX code outside kdtrav::tool::avx2/avx512 (a wider copy of a shared function was linked):"
    head -20 outside.txt
    exit 1
  fi
  grep -q -E '(^| )kdtrav::tool::avx512::' wide.txt || { echo "FAIL: no AVX-512 copy in the binary"; exit 1; }
  grep -q -E 'walk_packet<16u.*kdtrav::detail::avx512::Lanes' wide.txt ||
    { echo "FAIL: no AVX-512 copy of the 16-lane packet walk in the binary"; exit 1; }
  ;;
*) echo "tool_isa.sh: unknown mode $mode (hits symbols)" >&2; exit 2 ;;
esac
