#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Tree images through the tool (ctest, tests/CMakeLists.txt):
#   tool_image.sh KDTRAV WORKDIR trace    kdtrav trace on a mesh and on its exported image
#                                         write the same hit file (closest and any hit,
#                                         several variants), bit for bit
#   tool_image.sh KDTRAV WORKDIR corrupt  a damaged image is refused with its status and
#                                         byte, a non-zero exit, never a crash
#   tool_image.sh KDTRAV WORKDIR commands info, bench and verify use an image's own tree,
#                                         not one rebuilt from its triangles (a binned
#                                         image, whose node count the default sweep
#                                         build does not have)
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
commands)
  "$kdtrav" export "$mesh" --method binned -o binned.kdt >/dev/null
  # awk reads to the end: grep -m1 would close the pipe early, and with pipefail the
  # tool's SIGPIPE then fails the assignment (a race that failed this test now and then)
  nodes_of() { "$kdtrav" info "$1" --json 2>/dev/null | awk '/"nodes"/ && !seen { seen = 1; gsub(/[^0-9]/, ""); print }'; }
  image_nodes=$(nodes_of binned.kdt) mesh_nodes=$(nodes_of "$mesh")
  [[ -n $image_nodes && $image_nodes != "$mesh_nodes" ]] ||
    { echo "FAIL: the binned image should have a node count of its own ($image_nodes vs $mesh_nodes)"; exit 1; }
  grouped=$(sed -e ':a' -e 's/\B[0-9]\{3\}\>/,&/' -e 'ta' <<<"$image_nodes")  # as the text report prints it
  "$kdtrav" bench binned.kdt --variant recursive-direction --size 32x32 --repeat 1 --json 2>/dev/null >bench.json
  grep -q "\"nodes\": $image_nodes," bench.json || { echo "FAIL: bench did not trace the image's tree"; exit 1; }
  grep -q '"builds": \[\]' bench.json || { echo "FAIL: bench timed a build of an image"; exit 1; }
  set +e
  "$kdtrav" verify binned.kdt --rays 100 >verify.txt 2>&1
  rc=$?
  set -e
  cat verify.txt
  if grep -q "built without the exact oracle" verify.txt; then
    echo "verify: not built here, skipped"
  else
    [[ $rc -eq 0 ]] || { echo "FAIL: verify on the image exited $rc"; exit 1; }
    grep -qF " $grouped nodes," verify.txt ||
      { echo "FAIL: verify did not check the image's tree ($image_nodes nodes)"; exit 1; }
  fi
  echo "info, bench and verify used the image's tree ($image_nodes nodes)"
  ;;
*) echo "unknown mode $mode" >&2; exit 2 ;;
esac
