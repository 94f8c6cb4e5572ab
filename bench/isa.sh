#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The ISA-dispatch figures of docs/results.md ("ISA dispatch"): leafblock-direction's leaf
# loop on each instruction set (--isa sse2,avx2,avx512: 4, 8 and 16 lanes) next to
# recursive-direction and Embree 3 `rtcIntersect1` (robust flag off and on), side by side
# in one `kdtrav bench` run per ray set (dragon and bunny, primary and random rays,
# CPU-time medians), RUNS runs per set, alternating. The trees are exported once to tree
# images, so that the runs time traversal only (bench rebuilds a mesh's tree K times).
#
#   bench/isa.sh [STAGE...]    stages: bench table (default: both)
#
# Environment: KDTRAV (the tool, default <repo>/build/kdtrav), MESHES (default /tmp/meshes,
# dragon.ply and bunny.obj), OUT (JSON and the table, default /tmp/kdtrav-isa), REPEAT
# (passes per run, default 5), RUNS (runs per ray set, default 3), PRIMARY (default
# 1024x1024), RANDOM_RAYS (default 524288), ISAS (default sse2,avx2,avx512), DOCS (set to a
# results.md to splice the table in between its "isa:begin" and "isa:end" markers).
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
kdtrav=${KDTRAV:-$repo/build/kdtrav}
MESHES=${MESHES:-/tmp/meshes}
OUT=${OUT:-/tmp/kdtrav-isa}
REPEAT=${REPEAT:-5}
RUNS=${RUNS:-3}
PRIMARY=${PRIMARY:-1024x1024}
RANDOM_RAYS=${RANDOM_RAYS:-524288}
ISAS=${ISAS:-sse2,avx2,avx512}
mkdir -p "$OUT"
stages=("$@")
[ ${#stages[@]} -gt 0 ] || stages=(bench table)

for stage in "${stages[@]}"; do
    case $stage in
        bench)
            for mesh in dragon.ply bunny.obj; do
                "$kdtrav" export "$MESHES/$mesh" -o "$OUT/${mesh%.*}.kdt" >/dev/null
            done
            for run in $(seq 1 "$RUNS"); do
                for mesh in dragon bunny; do
                    common=(--variant recursive-direction,leafblock-direction --isa "$ISAS" --peer embree
                            --repeat "$REPEAT" --json)
                    "$kdtrav" bench "$OUT/$mesh.kdt" --rays primary --size "$PRIMARY" "${common[@]}" \
                        >"$OUT/${mesh}_primary.$run.json" 2>/dev/null
                    "$kdtrav" bench "$OUT/$mesh.kdt" --rays random --count "$RANDOM_RAYS" "${common[@]}" \
                        >"$OUT/${mesh}_random.$run.json" 2>/dev/null
                done
            done
            ;;
        table)
            python3 - "$OUT" "$(git -C "$repo" log -1 --format=%h)" "$RUNS" "$(nproc)" \
                "$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)" >"$OUT/isa.md" <<'EOF_PY'
import json, statistics, sys
out, commit, runs, cores, cpu = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4], sys.argv[5]
def load(name):
    with open(f"{out}/{name}.json") as f:
        return json.load(f)
def cell(values):
    return f"{statistics.median(values):.2f}x ({min(values):.2f}-{max(values):.2f})"
print(f"Measured by `bench/isa.sh` at {commit} on {cpu} ({cores} cores, shared): {runs} `kdtrav bench` runs "
      "per ray set, alternating, one thread, on tree images of the sweep build; each run's speeds are medians "
      "of process CPU time, and the ratios (to recursive-direction, to leafblock-direction on SSE2 and to "
      "Embree 3 `rtcIntersect1`, robust flag off and on, all in the same run) are the median over the runs, "
      "with their range.\n")
print("| ray set | variant | ISA (lanes) | Mrays/s (cpu) | vs recursive-direction | vs SSE2 | vs Embree | "
      "vs Embree robust | hits vs recursive-direction |")
print("|---|---|---|---|---|---|---|---|---|")
lanes = {"sse2": 4, "avx2": 8, "avx512": 16}
for mesh in ("dragon", "bunny"):
    for kind in ("primary", "random"):
        docs = [load(f"{mesh}_{kind}.{r}") for r in range(1, runs + 1)]
        rows = [[t for t in d["traversal"] if t["query"] == "closest-hit" and not t["peer"]] for d in docs]
        label = f"{mesh} {kind} ({docs[0]['rays']:,} rays)"
        for i, first in enumerate(rows[0]):
            per_run = [r[i] for r in rows]
            ref = [next(t for t in r if t["who"] == "recursive-direction") for r in rows]
            sse2 = [next(t for t in r if t.get("isa") == "sse2") for r in rows]
            agree = [t.get("agreement") for t in per_run]
            same = "reference" if agree[0] is None else (
                "identical" if all(a["differ"] == 0 for a in agree) else f"{max(a['differ'] for a in agree)} differ")
            isa = first.get("isa")
            speed = lambda base: cell([b["median_cpu_seconds"] / t["median_cpu_seconds"] for b, t in zip(base, per_run)])
            print(f"| {label} | `{first['who']}` | {f'{isa} ({lanes[isa]})' if isa else 'baseline'} | "
                  f"{statistics.median(t['cpu_mrays_per_second'] for t in per_run):.3f} | {speed(ref)} | "
                  f"{speed(sse2) if isa else ''} | {cell([t['cpu_speed_vs_embree'] for t in per_run])} | "
                  f"{cell([t['cpu_speed_vs_embree-robust'] for t in per_run])} | {same} |")
EOF_PY
            cat "$OUT/isa.md"
            if [ -n "${DOCS:-}" ]; then
                python3 "$(dirname "$0")/splice_docs.py" "$DOCS" "$OUT/isa.md" isa bench/isa.sh
            fi
            ;;
        *) echo "isa.sh: unknown stage $stage (bench table)" >&2; exit 2 ;;
    esac
done
