#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The leaf-block figures of docs/results.md ("Leaf blocks"): recursive-direction,
# leafblock-direction and treelet-direction side by side in one `kdtrav bench` run per ray
# set against Embree 3 (dragon, primary and random rays, CPU-time medians), the
# instructions and branches per ray of recursive-direction and leafblock-direction on the
# bunny's random rays (bench/callgrind_per_ray.sh), and the memory of the fast
# configuration (tree + leaf blocks + triangles) in bytes per triangle next to Embree's.
#
#   bench/leafblocks.sh [STAGE...]    stages: bench callgrind table (default: all three)
#
# Environment: KDTRAV (the tool, default <repo>/build/kdtrav), MESHES (default /tmp/meshes,
# dragon.ply and bunny.obj), OUT (JSON and the table, default /tmp/kdtrav-leafblocks),
# REPEAT (passes per run, default 5), RUNS (runs per ray set, default 3), PRIMARY (default 1024x1024), RANDOM_RAYS (default 524288),
# CALLGRIND_RAYS (default 65536), VARIANTS (the comma list timed, default
# recursive-direction,leafblock-direction,treelet-direction; recursive-direction first), DOCS
# (set to a results.md to splice the table in between its "leafblocks:begin" and
# "leafblocks:end" markers).
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
kdtrav=${KDTRAV:-$repo/build/kdtrav}
MESHES=${MESHES:-/tmp/meshes}
OUT=${OUT:-/tmp/kdtrav-leafblocks}
REPEAT=${REPEAT:-5}
PRIMARY=${PRIMARY:-1024x1024}
RANDOM_RAYS=${RANDOM_RAYS:-524288}
CALLGRIND_RAYS=${CALLGRIND_RAYS:-65536}
RUNS=${RUNS:-3}
variants=${VARIANTS:-recursive-direction,leafblock-direction,treelet-direction}
mkdir -p "$OUT"
stages=("$@")
[ ${#stages[@]} -gt 0 ] || stages=(bench callgrind table)

for stage in "${stages[@]}"; do
    case $stage in
        bench)
            # RUNS runs of each set, alternating: `bench` times a variant's passes back to
            # back, so load that changes during a run shifts the ratios of one run.
            for run in $(seq 1 "$RUNS"); do
                "$kdtrav" bench "$MESHES/dragon.ply" --rays primary --size "$PRIMARY" --variant $variants \
                    --peer embree --repeat "$REPEAT" --json >"$OUT/dragon_primary.$run.json"
                "$kdtrav" bench "$MESHES/dragon.ply" --rays random --count "$RANDOM_RAYS" --variant $variants \
                    --peer embree --repeat "$REPEAT" --json >"$OUT/dragon_random.$run.json"
            done
            ;;
        callgrind)
            for v in recursive-direction leafblock-direction; do
                "$repo/bench/callgrind_per_ray.sh" "$kdtrav" "$MESHES/bunny.obj" "$v" "$CALLGRIND_RAYS" random
            done >"$OUT/callgrind.txt"
            ;;
        table)
            python3 - "$OUT" "$(git -C "$repo" log -1 --format=%h)" "$RUNS" >"$OUT/leafblocks.md" <<'EOF'
import json, statistics, sys
out, commit = sys.argv[1], sys.argv[2]
def load(name):
    with open(f"{out}/{name}.json") as f:
        return json.load(f)
runs = int(sys.argv[3])
print(f"Measured by `bench/leafblocks.sh` at {commit}: {runs} `kdtrav bench` runs per ray set, alternating, "
      "one thread; each run's speeds are medians of process CPU time, and the ratios (to recursive-direction "
      "and to Embree 3 `rtcIntersect1`, robust flag off and on, in the same run) are the median over the runs, "
      "with their range.\n")
print("| ray set | variant | Mrays/s (cpu) | vs recursive-direction | vs Embree | vs Embree robust | hits vs recursive-direction |")
print("|---|---|---|---|---|---|---|")
def cell(values):
    return f"{statistics.median(values):.2f}x ({min(values):.2f}-{max(values):.2f})"
for name, label in (("dragon_primary", "dragon primary"), ("dragon_random", "dragon random")):
    docs = [load(f"{name}.{r}") for r in range(1, runs + 1)]
    rows = [[t for t in d["traversal"] if t["query"] == "closest-hit" and not t["peer"]] for d in docs]
    for i, first in enumerate(rows[0]):
        per_run = [r[i] for r in rows]
        refs = [next(t for t in r if t["who"] == "recursive-direction") for r in rows]
        agree = [t.get("agreement") for t in per_run]
        same = "reference" if agree[0] is None else (
            "identical" if all(a["differ"] == 0 for a in agree) else f"{max(a['differ'] for a in agree)} differ")
        print(f"| {label} ({docs[0]['rays']:,} rays) | `{first['who']}` | "
              f"{statistics.median(t['cpu_mrays_per_second'] for t in per_run):.3f} | "
              f"{cell([f['median_cpu_seconds'] / t['median_cpu_seconds'] for f, t in zip(refs, per_run)])} | "
              f"{cell([t['cpu_speed_vs_embree'] for t in per_run])} | "
              f"{cell([t['cpu_speed_vs_embree-robust'] for t in per_run])} | {same} |")
print()
d = load("dragon_primary.1")
tris, refs, tree = d["triangles"], d["tree"]["references"], d["tree"]["bytes"]
blocks = 144 * ((refs + 3) // 4 + 3) + 15  # LeafblockDirection::block_bytes (3 zero blocks after the last)
soup = 36 * tris
embree = next(b for b in d["builds"] if b["who"] == "embree")["bytes"]
total = tree + blocks + soup
print(f"Memory on the dragon ({tris:,} triangles, {refs:,} references): the fast configuration is the tree "
      f"(nodes + references) {tree / tris:.1f} B/triangle + leaf blocks {blocks / tris:.1f} + the triangle soup "
      f"{soup / tris:.1f} = **{total / tris:.1f} bytes per triangle**; Embree's BVH with its leaf triangles "
      f"(as `kdtrav bench` reports it) {embree / tris:.1f}, so {total / embree:.2f}x Embree's "
      f"(tree + blocks alone, which is all a trace reads: {(tree + blocks) / embree:.2f}x).\n")
print("Instructions and conditional branches per ray on the bunny's random rays "
      "(`bench/callgrind_per_ray.sh`, timed passes only):\n")
print("| variant | rays | instructions/ray | branches/ray |")
print("|---|---|---|---|")
import re
with open(f"{out}/callgrind.txt") as f:
    for line in f:
        m = re.match(r"(\S+): (\d+) rays, (\d+) instructions/ray, ([\d.]+) conditional branches/ray", line)
        print(f"| `{m[1]}` | {int(m[2]):,} | {int(m[3]):,} | {m[4]} |")
EOF
            cat "$OUT/leafblocks.md"
            if [ -n "${DOCS:-}" ]; then
                python3 "$(dirname "$0")/splice_docs.py" "$DOCS" "$OUT/leafblocks.md" leafblocks bench/leafblocks.sh
            fi
            ;;
        *) echo "leafblocks.sh: unknown stage $stage (bench callgrind table)" >&2; exit 2 ;;
    esac
done
