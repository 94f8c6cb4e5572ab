#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Tree images through the tool (ctest, tests/CMakeLists.txt):
#   tool_image.sh KDTRAV WORKDIR trace    kdtrav trace on a mesh and on its exported image
#                                         write the same hit file (closest and any hit,
#                                         several variants), bit for bit
#   tool_image.sh KDTRAV WORKDIR corrupt  a damaged image is refused with its status and
#                                         byte, a non-zero exit, never a crash
set -euo pipefail
kdtrav="$1" work="$2" mode="$3"
rm -rf "$work" && mkdir -p "$work" && cd "$work"
mesh=@default
"$kdtrav" export "$mesh" -o scene.kdt --c-source scene.c --symbol test_scene >/dev/null
"$kdtrav" rays "$mesh" --kind random --count 20000 --seed 7 -o random.bin >/dev/null
"$kdtrav" rays "$mesh" --kind primary --count 20000 -o primary.bin >/dev/null

case "$mode" in
trace)
  for rays in random primary; do
    for variant in recursive-direction ropes short-stack-restart branchless; do
      for any in "" --any-hit; do
        "$kdtrav" trace "$mesh" --rays $rays.bin -o mesh.hits --variant $variant $any >/dev/null
        "$kdtrav" trace scene.kdt --rays $rays.bin -o image.hits --variant $variant $any >/dev/null
        cmp mesh.hits image.hits || { echo "FAIL: $rays rays, $variant $any: hits differ"; exit 1; }
      done
    done
  done
  # The C source holds the image's bytes.
  grep -q '^KDTRAV_IMAGE_ALIGNED const unsigned char test_scene\[' scene.c
  grep -q '^extern const size_t test_scene_size;' scene.h
  echo "hits from the image equal hits from the mesh"
  ;;
corrupt)
  expect_refusal() {  # expect_refusal FILE MESSAGE
    set +e
    "$kdtrav" trace "$1" --rays random.bin -o x.hits 2>err.txt
    local rc=$?
    set -e
    cat err.txt
    [[ $rc -eq 1 ]] || { echo "FAIL: $1: exit status $rc, expected 1"; exit 1; }
    grep -qF -- "$2" err.txt || { echo "FAIL: $1: expected '$2'"; exit 1; }
  }
  # A flipped byte in the reference section (its offset is in the section table: entry 1
  # at byte 120 + 24, a little-endian uint64).
  refs=$(od -An -tu8 -j144 -N8 scene.kdt | tr -d ' ')
  cp scene.kdt flipped.kdt
  printf '\x5a' | dd of=flipped.kdt bs=1 seek=$((refs + 3)) conv=notrunc status=none
  expect_refusal flipped.kdt "kdtrav trace: flipped.kdt: image corrupt (checksum mismatch) at byte $refs"
  head -c 1000 scene.kdt >short.kdt
  expect_refusal short.kdt "short.kdt: image truncated at byte 1000"
  cp scene.kdt version.kdt
  printf '\x07' | dd of=version.kdt bs=1 seek=12 conv=notrunc status=none
  expect_refusal version.kdt "version.kdt: unsupported image version at byte 12"
  echo "damaged images refused"
  ;;
*) echo "unknown mode $mode" >&2; exit 2 ;;
esac
