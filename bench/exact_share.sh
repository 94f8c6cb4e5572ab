#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The share of triangle tests that leave the float path (docs/robustness.md section 7):
# runs bench/exact_share on the bunny, the dragon, the default scene and the firmware's
# target scene, and writes the table between the exact_share markers of
# docs/robustness.md.
#
# Usage: bench/exact_share.sh BUILD [COUNT]    BUILD holds bench/exact_share; COUNT rays per
#                                              set (default 20000)
# Environment: MESHES, directory with bunny.obj (or bunny.ply) and dragon.ply (default
# /tmp/meshes; scripts/fetch_meshes.sh /tmp/meshes).
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
build=${1:?usage: bench/exact_share.sh BUILD [COUNT]}
count=${2:-20000}
MESHES=${MESHES:-/tmp/meshes}
tool=$build/bench/exact_share
doc=$repo/docs/robustness.md
[[ -x $tool ]] || { echo "exact_share.sh: $tool not found (build the exact_share target)" >&2; exit 1; }
bunny=$MESHES/bunny.obj
[[ -f $bunny ]] || bunny=$MESHES/bunny.ply
for m in "$bunny" "$MESHES/dragon.ply"; do
  [[ -f $m ]] || { echo "exact_share.sh: $m missing (scripts/fetch_meshes.sh $MESHES)" >&2; exit 1; }
done

out=$(mktemp)
trap 'rm -f "$out"' EXIT
for scene in "$bunny" "$MESHES/dragon.ply" @default @target; do
  echo "exact_share.sh: $(basename "$scene") ..." >&2
  "$tool" "$scene" --count "$count" | tee -a "$out" >&2
done

# One row per scene: random, edge and vertex rays (the target scene has its own rays).
table=$(awk -v count="$count" '
  function cell(s, t, e) { return sprintf("%.3f%% (%d of %d)", s, e, t) }
  { scene = $2; set = $3; share[scene, set] = cell($11 + 0, $7, $9); if (!(scene in seen)) { seen[scene] = 1; order[n++] = scene } }
  END {
    print "| scene | random rays | rays along edges | rays through vertices |"
    print "|---|---:|---:|---:|"
    for (i = 0; i < n; i++) {
      s = order[i]; name = s; sub(".*/", "", name)
      if (s == "@target") printf "| firmware target scene (its own rays) | %s | | |\n", share[s, "target"]
      else printf "| %s | %s | %s | %s |\n", name, share[s, "random"], share[s, "edge"], share[s, "vertex"]
    }
  }' "$out")

awk -v table="$table" -v count="$count" '
  /<!-- exact_share:begin -->/ { print; print "`bench/exact_share.sh BUILD " count "`, closest hit, recursive-direction, " count " rays per set, seed 1:"; print ""; print table; skip = 1; next }
  /<!-- exact_share:end -->/ { skip = 0 }
  !skip { print }' "$doc" > "$doc.tmp" && mv "$doc.tmp" "$doc"
echo "exact_share.sh: table written to docs/robustness.md" >&2
