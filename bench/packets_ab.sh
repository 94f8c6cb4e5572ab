#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Two builds of kdtrav side by side on the packet variants (docs/results.md section 5,
# "before and after"): `kdtrav bench` runs alternating between the two binaries, each
# timing recursive-direction, packet-N and packet-shaft-N and Embree's rtcIntersect1 and
# rtcIntersectN on the same rays (primary rays in tiles by default), then a table of the
# medians over the runs: Mrays/s of each binary, after / before, each packet variant
# against Embree's rtcIntersectN of the same N, and the best packet variant against
# Embree's best packet width, each ratio taken within one process and then the median.
#
# Usage: bench/packets_ab.sh BEFORE_KDTRAV AFTER_KDTRAV MESH [RUNS]
# Environment: OUT (default /tmp/kdtrav-packets-ab), REPEAT (timed passes per run, default
# 3), WIDTHS (default 4,8,16), RAYS (default "--rays primary --size 1024x1024 --order
# tiles"), EXTRA (more bench options, e.g. --isa sse2 for both binaries).
set -euo pipefail
before=$1 after=$2 mesh=$3 runs=${4:-3}
OUT=${OUT:-/tmp/kdtrav-packets-ab}
REPEAT=${REPEAT:-3}
WIDTHS=${WIDTHS:-4,8,16}
RAYS=${RAYS:---rays primary --size 1024x1024 --order tiles}
EXTRA=${EXTRA:-}
mkdir -p "$OUT"
rm -f "$OUT"/*.json
for run in $(seq 1 "$runs"); do
    for side in before after; do
        bin=$before
        [ $side = after ] && bin=$after
        # shellcheck disable=SC2086
        "$bin" bench "$mesh" $RAYS --packets "$WIDTHS" --shaft --peer embree --repeat "$REPEAT" $EXTRA --json \
            >"$OUT/$side-$run.json" 2>"$OUT/$side-$run.log"
        echo "run $run $side done" >&2
    done
done
/usr/bin/python3 - "$OUT" "$runs" <<'PY'
import json, statistics, sys
out, runs = sys.argv[1], int(sys.argv[2])
def load(side, run):
    d = json.load(open(f"{out}/{side}-{run}.json"))
    return d, {r["who"]: r for r in d["traversal"] if r["query"] == "closest-hit"}
med = statistics.median
sides = ("before", "after")
data = {s: [load(s, r)[1] for r in range(1, runs + 1)] for s in sides}
first = load("before", 1)[0]
print(f"{first['mesh']}, {first['rays']:,} rays, {first['ray_kind']}, closest hit; {runs} runs per binary, "
      f"alternating; each run the median of {first['repeat']} passes (process CPU time), one thread.\n")
names = [n for n in data["after"][0] if n in data["before"][0]]
kd = [n for n in names if not n.startswith("embree")]
print("| variant | before Mrays/s | after Mrays/s | after / before | before / embree-N | after / embree-N |")
print("|---|---:|---:|---:|---:|---:|")
for n in names:
    b = [r[n]["cpu_mrays_per_second"] for r in data["before"]]
    a = [r[n]["cpu_mrays_per_second"] for r in data["after"]]
    ratio = med([x / y for x, y in zip(a, b)])
    def vs(side):
        v = [r[n].get("cpu_speed_vs_embree_same_width") for r in data[side]]
        return f"{med(v):.2f}x" if all(x is not None for x in v) else ""
    print(f"| {n} | {med(b):.2f} | {med(a):.2f} | {ratio:.2f}x | {vs('before')} | {vs('after')} |")
print()
for side in sides:
    best = []
    for r in data[side]:
        k = max((n for n in r if not n.startswith("embree") and r[n]["packet_width"] > 1),
                key=lambda n: r[n]["cpu_mrays_per_second"])
        e = max((n for n in r if n.startswith("embree-") and n[7:].isdigit()), key=lambda n: r[n]["cpu_mrays_per_second"])
        best.append((r[k]["cpu_mrays_per_second"] / r[e]["cpu_mrays_per_second"], k, e))
    best.sort()
    m = best[len(best) // 2]
    print(f"{side}: best packet variant / Embree's best packet width, median over the runs: {m[0]:.2f}x "
          f"({m[1]} / {m[2]} in that run; range {best[0][0]:.2f}x-{best[-1][0]:.2f}x)")
PY
