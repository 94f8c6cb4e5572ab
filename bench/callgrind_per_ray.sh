#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Instructions and conditional branches per ray of one variant's timed pass, counted by
# callgrind (exact counts, independent of the machine's load).
#
#   bench/callgrind_per_ray.sh KDTRAV MESH VARIANT [COUNT] [RAYS]
#
# KDTRAV is the tool binary, MESH a mesh or tree image, RAYS random (default) or primary.
# The mesh is exported to a tree image first, so that no build is counted. Then
# `kdtrav bench IMAGE --variant VARIANT --repeat R` runs under callgrind for R = 1 and R = 3:
# both runs make the same rays, the same statistics pass and the same checks, so the
# difference of their totals is exactly two timed (NullObserver) passes over COUNT rays
# (default 65536). Prints: variant, rays, instructions/ray, conditional branches/ray.
set -euo pipefail
if [[ $# -lt 3 ]]; then
    echo "usage: $0 KDTRAV MESH VARIANT [COUNT] [random|primary]" >&2
    exit 2
fi
kdtrav=$1 mesh=$2 variant=$3 count=${4:-65536} kind=${5:-random}
command -v valgrind >/dev/null || { echo "$0: valgrind not found" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

image=$mesh
if [[ $mesh != *.kdt ]]; then
    image=$work/scene.kdt
    "$kdtrav" export "$mesh" -o "$image" >/dev/null 2>&1 || { echo "$0: kdtrav export $mesh failed" >&2; exit 1; }
fi
if [[ $kind == random ]]; then ray_args=(--rays random --count "$count"); else
    side=$(awk -v n="$count" 'BEGIN { printf "%d", sqrt(n) }')
    count=$((side * side)) ray_args=(--rays primary --size "${side}x${side}")
fi

# Totals of the events Ir (instructions) and Bc (conditional branches) of one run.
totals() {
    local out=$work/cg.$1
    valgrind --tool=callgrind --branch-sim=yes --callgrind-out-file="$out" \
        "$kdtrav" bench "$image" "${ray_args[@]}" --variant "$variant" --repeat "$1" >/dev/null 2>&1 ||
        { echo "$0: kdtrav bench under callgrind failed (repeat $1)" >&2; exit 1; }
    awk '/^events:/ { for (i = 2; i <= NF; ++i) col[$i] = i - 1 }
         /^(summary|totals):/ { print $(col["Ir"] + 1), $(col["Bc"] + 1); exit }' "$out"
}
read -r ir1 bc1 < <(totals 1)
read -r ir3 bc3 < <(totals 3)
awk -v v="$variant" -v n="$count" -v i1="$ir1" -v i3="$ir3" -v b1="$bc1" -v b3="$bc3" \
    'BEGIN { printf "%s: %d rays, %.0f instructions/ray, %.1f conditional branches/ray\n", v, n, (i3 - i1) / (2 * n), (b3 - b1) / (2 * n) }'
