#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Agreement on a real mesh, end to end through `kdtrav trace` hit files:
#   brute-force == recursive-direction on SMALL random rays (brute force is O(N) a ray),
#   every registered variant == recursive-direction on BIG random rays.
# Usage: bench/agreement.sh [MESH] [SMALL] [BIG]   (default data/dragon.ply 20000 1000000)
# Prints one line per comparison; exits 1 if any hit file differs.
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
kdtrav=${KDTRAV:-$repo/build/kdtrav}
mesh=${1:-$repo/data/dragon.ply}
small=${2:-20000}
big=${3:-1000000}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
status=0
same() {  # same A B LABEL
  if cmp -s "$1" "$2"; then echo "same: $3"; else echo "DIFFERENT: $3 ($(cmp "$1" "$2" | head -1))"; status=1; fi
}
trace() { "$kdtrav" trace "$mesh" --rays "$1" --out "$2" --variant "$3" >/dev/null; }

"$kdtrav" rays "$mesh" --kind random --count "$small" --seed 11 -o "$work/small.bin" >/dev/null
trace "$work/small.bin" "$work/small_bf.bin" brute-force
trace "$work/small.bin" "$work/small_rd.bin" recursive-direction
same "$work/small_bf.bin" "$work/small_rd.bin" "brute-force vs recursive-direction, $small random rays"

"$kdtrav" rays "$mesh" --kind random --count "$big" --seed 12 -o "$work/big.bin" >/dev/null
trace "$work/big.bin" "$work/reference.bin" recursive-direction
for v in $("$kdtrav" variants | grep -v -x -e brute-force -e recursive-direction); do
  trace "$work/big.bin" "$work/$v.bin" "$v"
  same "$work/reference.bin" "$work/$v.bin" "$v vs recursive-direction, $big random rays"
done
exit $status
