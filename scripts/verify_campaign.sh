#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# A sharded `kdtrav verify` campaign on this machine, the way a scheduler runs one on
# many (docs/verification.md, "Campaigns across machines"): SHARDS processes of one
# thread each, at once and niced, each writing its result file; then --merge prints the
# report of the whole run, and its exit status is the script's (1 on any violation).
#   scripts/verify_campaign.sh KDTRAV MESH|@default RAYS SHARDS OUTDIR [verify options...]
set -euo pipefail
[[ $# -ge 5 ]] || { echo "usage: $0 KDTRAV MESH|@default RAYS SHARDS OUTDIR [verify options...]" >&2; exit 2; }
kdtrav="$1" mesh="$2" rays="$3" shards="$4" out="$5"
shift 5
mkdir -p "$out"
rm -f "$out"/shard-*.json
start=$(date +%s)
pids=()
for i in $(seq 1 "$shards"); do
  nice "$kdtrav" verify "$mesh" --rays "$rays" --shard "$i/$shards" --threads 1 \
    -o "$out/shard-$i.json" "$@" >"$out/shard-$i.log" 2>&1 &
  pids+=($!)
done
# A shard that finds a violation exits 1 and still writes its file; one that crashed
# wrote none, and the merge names it as missing.
for pid in "${pids[@]}"; do wait "$pid" || true; done
echo "campaign: $shards shards of $rays rays in $(($(date +%s) - start)) s of wall time"
"$kdtrav" verify --merge "$out"/shard-*.json
