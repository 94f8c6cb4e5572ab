// SPDX-License-Identifier: Apache-2.0
// The markdown tables of docs/results.md, made from the JSON documents bench/results.sh
// collects in OUT (`kdtrav bench --json`, `kdtrav info --json`) and the cachegrind
// outputs. Missing files leave their rows or tables out.
//
// Usage: node bench/tables.js OUT > OUT/tables.md
// Environment (set by results.sh from its own lists, so the tables follow them):
//   PRIMARY      primary image size, as in the ray files ("1024x1024")
//   AB_SETS      "scene rays;..."   the ab stage's ray sets
//   AB_PAIRS     "A B;..."          the ab stage's variant pairs
//   CG_VARIANTS  "V;..."            the cachegrind stage's variants
"use strict";
const fs = require("fs");
const path = require("path");
const out = process.argv[2];
const scenes = ["dragon", "bunny", "default"];
const raySets = ["primary", "random"];
// The schema of `kdtrav ... --json` this script reads (docs/format.md, "JSON output").
// Documents written before the field existed have the same fields, so they are read too.
const SCHEMA_VERSION = 1;
const read = (f) => {
    const file = path.join(out, f);
    if (!fs.existsSync(file)) return null;
    const doc = JSON.parse(fs.readFileSync(file, "utf8"));
    if (doc.schema_version !== undefined && doc.schema_version !== SCHEMA_VERSION)
        throw new Error(`${file}: schema_version ${doc.schema_version}; tables.js reads ${SCHEMA_VERSION}`);
    return doc;
};
const f = (v, d = 2) => (v === undefined || v === null || Number.isNaN(v) ? "-" : v.toFixed(d));
const x = (v) => (v === undefined || v === null ? "-" : v.toFixed(2) + "x");
const pct = (r, d = 1) => (r >= 1 ? "+" : "") + (100 * (r - 1)).toFixed(d) + "%";
const int = (v) => Math.round(v).toLocaleString("en-US");
const lines = [];
const p = (s = "") => lines.push(s);
const table = (head, rows, align) => {
    p("| " + head.join(" | ") + " |");
    p("|" + head.map((_, i) => (align && align[i] === "l" ? "---" : "---:")).join("|") + "|");
    for (const r of rows) p("| " + r.join(" | ") + " |");
    p();
};
// Auxiliary bytes per variant from `kdtrav info --json`.
const aux = {};
for (const s of scenes) {
    aux[s] = {};
    const info = read(`info-${s}.json`);
    if (!info) continue;
    for (const v of info.variants) aux[s][v.name] = { bytes: v.aux_bytes, perTri: v.aux_bytes_per_triangle };
}
const runOf = (b, who) => b.traversal.find((t) => t.who === who && t.query === "closest-hit");
const cpuSpeed = (b, who) => runOf(b, who)?.cpu_mrays_per_second;
const steps = (t) => t.per_ray.inner_nodes + t.per_ray.leaves;
// (max - min) / median of the K timed passes' CPU times: how much the load moved them.
const spread = (t) => {
    const v = t.cpu_seconds;
    return v.length > 1 ? (100 * (Math.max(...v) - Math.min(...v)) / t.median_cpu_seconds).toFixed(0) + "%" : "-";
};
const agreement = (t, n) => {
    if (!t.agreement) return "reference";
    if (!t.peer) return t.agreement.differ === 0 ? "identical" : `${t.agreement.differ} differ`;
    return `${(100 * (n - t.agreement.differ) / n).toFixed(3)}% same prim`;
};
const benches = {};
for (const s of scenes) for (const r of raySets) benches[`${s}-${r}`] = read(`bench-${s}-${r}.json`);
const kind = (b, r) => (r === "primary" ? `primary ${process.env.PRIMARY}` : `random, ${int(b.rays)} rays`);

p("### 1. Every variant, closest hit, one thread");
p();
for (const s of scenes)
    for (const r of raySets) {
        const b = benches[`${s}-${r}`];
        if (!b) continue;
        const ref = runOf(b, "recursive-direction");
        p(`#### ${s} (${int(b.triangles)} triangles), ${kind(b, r)}, ${f(100 * ref.hits / b.rays, 1)}% hit, median of ${b.repeat}`);
        p();
        const rows = b.traversal
            .filter((t) => t.query === "closest-hit")
            .map((t) => {
                const q = t.per_ray;
                return [
                    t.who,
                    f(t.cpu_mrays_per_second, 2),
                    t.peer ? "" : x(t["cpu_speed_vs_embree"]),
                    t.peer ? "" : x(t["cpu_speed_vs_embree-robust"]),
                    t.peer ? "" : x(t.cpu_mrays_per_second / ref.cpu_mrays_per_second),
                    q ? f(q.inner_nodes) : "",
                    q ? f(q.leaves) : "",
                    q ? f(q.primitive_tests) : "",
                    q ? f(q.restarts) : "",
                    q ? f(q.backtracks) : "",
                    q ? f(q.rope_follows) : "",
                    q ? f(q.spills) : "",
                    q ? String(q.stack_max) : "",
                    t.peer ? "" : aux[s][t.who] ? int(aux[s][t.who].bytes) : "-",
                    spread(t),
                    agreement(t, b.rays),
                ];
            });
        table(
            ["variant", "Mrays/s (CPU)", "vs Embree", "vs Embree robust", "vs recursive-direction", "inner/ray",
             "leaves/ray", "prim tests/ray", "restarts/ray", "backtracks/ray", "rope follows/ray", "spills/ray",
             "stack max", "aux bytes", "CPU time spread", "hits"],
            rows, ["l"]);
        for (const n of b.notes) p(`note: ${n}`);
        p();
    }
const brute = read("brute-bunny-primary-small.json");
if (brute) {
    const t = runOf(brute, "brute-force");
    p(`brute-force (skipped by \`--variant all\` on these inputs), bunny, primary 128x128 (${int(brute.rays)} rays), ` +
      `median of ${brute.repeat}: ${f(t.cpu_mrays_per_second, 3)} Mrays/s (CPU), ${x(t.cpu_speed_vs_embree)} Embree, ` +
      `${f(t.per_ray.primitive_tests, 0)} primitive tests/ray, hits ${agreement(runOf(brute, "embree"), brute.rays)} with Embree's.`);
    p();
}

p("### Foundation: recursive-direction vs Embree (rtcIntersect1, robust flag off and on)");
p();
{
    const rows = [];
    for (const s of scenes)
        for (const r of raySets) {
            const b = read(`build-${s}-sweep-${r}.json`);
            if (!b) continue;
            const t = runOf(b, "recursive-direction");
            const e = runOf(b, "embree"), er = runOf(b, "embree-robust");
            rows.push([s, kind(b, r), f(t.cpu_mrays_per_second), f(e.cpu_mrays_per_second), f(er.cpu_mrays_per_second),
                       x(t.cpu_speed_vs_embree), x(t["cpu_speed_vs_embree-robust"]), agreement(e, b.rays),
                       f(t.per_ray.inner_nodes), f(t.per_ray.leaves), f(t.per_ray.empty_leaves), f(t.per_ray.primitive_tests)]);
        }
    table(["scene", "rays", "kdtrav Mrays/s", "Embree Mrays/s", "Embree robust Mrays/s", "kdtrav / Embree",
           "kdtrav / Embree robust", "Embree hits vs kdtrav", "inner/ray", "leaves/ray", "empty leaves/ray", "prim tests/ray"],
          rows, ["l", "l"]);
}

p("### Foundation: builds and trees");
p();
const buildsFrom = lines.length;
{
    const rows = [], trees = [];
    for (const s of scenes) {
        const sw = read(`build-${s}-sweep-primary.json`), bi = read(`build-${s}-binned.json`);
        if (!sw || !bi) continue;
        const cpu = (b, who) => b.builds.find((x) => x.who === who);
        const ks = sw.builds[0], kb = bi.builds[0];
        // Embree appears in both runs; its median from the sweep run is the side-by-side one.
        const e = cpu(sw, "embree"), er = cpu(sw, "embree-robust");
        rows.push([s, int(sw.triangles), f(ks.median_cpu_seconds, 3), f(kb.median_cpu_seconds, 3), f(e.median_cpu_seconds, 3),
                   f(er.median_cpu_seconds, 3), x(ks.median_cpu_seconds / e.median_cpu_seconds),
                   x(kb.median_cpu_seconds / cpu(bi, "embree").median_cpu_seconds), x(kb.median_cpu_seconds / ks.median_cpu_seconds),
                   f(sw.triangles / ks.median_cpu_seconds / 1e6, 3)]);
        for (const [name, b] of [["sweep", sw], ["binned", bi]]) {
            const t = runOf(b, "recursive-direction");
            trees.push([s, name, int(b.tree.nodes), String(b.tree.depth), f(b.tree.references_per_triangle), f(b.tree.sah_cost, 1),
                        f(b.tree.bytes_per_triangle), f(cpu(b, "embree").bytes_per_triangle), f(t.per_ray.inner_nodes),
                        f(t.per_ray.leaves), f(t.per_ray.primitive_tests), f(t.cpu_mrays_per_second), x(t.cpu_speed_vs_embree)]);
        }
    }
    table(["scene", "triangles", "sweep cpu s", "binned cpu s", "Embree cpu s", "Embree robust cpu s", "sweep / Embree",
           "binned / Embree", "binned / sweep", "sweep Mtri/s"], rows, ["l"]);
    p("Trees, and recursive-direction on them (primary rays):");
    p();
    table(["scene", "builder", "nodes", "depth", "refs/tri", "SAH cost", "bytes/tri", "Embree bytes/tri", "inner/ray",
           "leaves/ray", "prim tests/ray", "Mrays/s (CPU)", "vs Embree"], trees, ["l", "l"]);
}

// The builder rows alone too, for `bench/results.sh builddocs` to splice into docs/results.md.
fs.writeFileSync(path.join(out, "builds.md"), lines.slice(buildsFrom).join("\n").trimEnd() + "\n");

p("### 3. The survey's other hardware-independent claims");
p();
{
    const seq = [], ropes = [], twov = [];
    for (const s of scenes)
        for (const r of raySets) {
            const b = benches[`${s}-${r}`];
            if (!b) continue;
            const rd = runOf(b, "recursive-direction");
            const ipl = (t) => t.per_ray.inner_nodes / t.per_ray.leaves;
            const sq = runOf(b, "sequential"), pd = runOf(b, "pushdown");
            seq.push([s, r, f(ipl(rd)), f(ipl(sq)), x(ipl(sq) / ipl(rd)), f(ipl(pd)), x(ipl(pd) / ipl(rd)),
                      f(sq.per_ray.restarts), x(sq.cpu_mrays_per_second / rd.cpu_mrays_per_second)]);
            const ro = runOf(b, "ropes"), rt = runOf(b, "rope-trees");
            if (ro && rt)
                ropes.push([s, r, f(rd.per_ray.inner_nodes), f(ro.per_ray.inner_nodes), pct(ro.per_ray.inner_nodes / rd.per_ray.inner_nodes),
                            f(rt.per_ray.inner_nodes), pct(rt.per_ray.inner_nodes / rd.per_ray.inner_nodes),
                            f(ro.per_ray.rope_follows), pct(steps(ro) / steps(rd)), pct(steps(rt) / steps(rd)),
                            x(ro.cpu_mrays_per_second / rd.cpu_mrays_per_second), x(rt.cpu_mrays_per_second / rd.cpu_mrays_per_second),
                            f(aux[s].ropes?.perTri ?? NaN, 1), f(aux[s]["rope-trees"]?.perTri ?? NaN, 1)]);
            for (const [three, two] of [["recursive-direction", "recursive-direction-2v"], ["branchless", "branchless-2v"]]) {
                const a = runOf(b, three), c = runOf(b, two);
                twov.push([s, r, `${three} / ${two}`, "12 B / 8 B", `${12 * b.tree.depth} B / ${8 * b.tree.depth} B`,
                           pct(steps(c) / steps(a), 3), f(a.cpu_mrays_per_second), f(c.cpu_mrays_per_second),
                           x(c.cpu_mrays_per_second / a.cpu_mrays_per_second)]);
            }
        }
    p("Sequential (kd-restart) re-visits inner nodes for every leaf:");
    p();
    table(["scene", "rays", "recursive inner/leaf", "sequential inner/leaf", "sequential / recursive", "pushdown inner/leaf",
           "pushdown / recursive", "sequential restarts/ray", "sequential speed / recursive"], seq, ["l", "l"]);
    if (ropes.length) {
        p("Ropes skip inner nodes (\"on average less nodes are traversed than in stack-based traversal\", survey Table 3):");
        p();
        table(["scene", "rays", "recursive inner/ray", "ropes inner/ray", "ropes vs recursive", "rope-trees inner/ray",
               "rope-trees vs recursive", "rope follows/ray", "ropes steps vs recursive", "rope-trees steps vs recursive",
               "ropes speed / recursive", "rope-trees speed / recursive", "ropes aux B/tri", "rope-trees aux B/tri"], ropes, ["l", "l"]);
    }
    p("Two-value vs three-value stack entries (Zlatuska and Havran 2010, survey section 5.4):");
    p();
    table(["scene", "rays", "3-value / 2-value", "bytes per entry", "entries for the tree depth", "2v extra steps",
           "3v Mrays/s", "2v Mrays/s", "2v speed / 3v"], twov, ["l", "l", "l", "l", "l"]);
}

p("### Alternating runs (A B A B A B, one variant per process, medians of 3 passes each)");
p();
{
    const rows = [];
    const words = (list) => list.split(";").map((item) => item.split(" "));
    const abSets = words(process.env.AB_SETS), abPairs = words(process.env.AB_PAIRS);
    for (const [s, r] of abSets)
        for (const [a, c] of abPairs) {
            const ratios = [], sa = [], sc = [];
            for (let i = 1; ; ++i) {
                const ja = read(`ab-${s}-${r}-${a}-${c}-${a}-${i}.json`), jc = read(`ab-${s}-${r}-${a}-${c}-${c}-${i}.json`);
                if (!ja || !jc) break;
                const va = cpuSpeed(ja, a), vc = cpuSpeed(jc, c);
                sa.push(va);
                sc.push(vc);
                ratios.push(vc / va);
            }
            if (!ratios.length) continue;
            const med = (v) => [...v].sort((x, y) => x - y)[Math.floor(v.length / 2)];
            rows.push([s, r, a, c, String(ratios.length), sa.map((v) => f(v)).join(", "), sc.map((v) => f(v)).join(", "),
                       x(med(ratios)), `${x(Math.min(...ratios))} - ${x(Math.max(...ratios))}`]);
        }
    if (rows.length)
        table(["scene", "rays", "A", "B", "pairs", "A Mrays/s (CPU)", "B Mrays/s (CPU)", "B / A median", "B / A range"],
              rows, ["l", "l", "l", "l"]);
}

p("### Simulated caches and branches (cachegrind; default scene, 32,761 primary / 32,768 random rays)");
p();
{
    const summary = (file) => {
        const full = path.join(out, file);
        if (!fs.existsSync(full)) return null;
        const text = fs.readFileSync(full, "utf8");
        const events = text.match(/^events: (.*)$/m)[1].split(" ");
        const values = text.match(/^summary: (.*)$/m)[1].split(" ").map(Number);
        return Object.fromEntries(events.map((e, i) => [e, values[i]]));
    };
    const rows = [];
    for (const r of ["primary", "random"])
        for (const v of process.env.CG_VARIANTS.split(";")) {
            const a = summary(`cg-${v}-${r}.out`), z = summary(`cg-${v}-one.out`);
            if (!a || !z) continue;
            const d = Object.fromEntries(Object.keys(a).map((k) => [k, a[k] - z[k]]));
            const n = r === "primary" ? 181 * 181 - 1 : 32767;
            rows.push([r, v, f(d.Ir / n, 0), f((d.Dr + d.Dw) / n, 0), f((d.D1mr + d.D1mw) / n, 2), f((d.DLmr + d.DLmw) / n, 3),
                       f(d.Bc / n, 0), f(d.Bcm / n, 2), f(100 * d.Bcm / d.Bc, 1) + "%"]);
        }
    if (rows.length)
        table(["rays", "variant", "instructions/ray", "data refs/ray", "D1 misses/ray", "LL (1 MiB) misses/ray",
               "cond. branches/ray", "mispredicts/ray", "mispredict rate"], rows, ["l", "l"]);
}

p("### Fastest variant per scene and ray set (CPU time, same run)");
p();
{
    const rows = [];
    for (const s of scenes)
        for (const r of raySets) {
            const b = benches[`${s}-${r}`];
            if (!b) continue;
            const ranked = b.traversal.filter((t) => !t.peer && t.query === "closest-hit" && t.who !== "brute-force")
                .sort((a, c) => c.cpu_mrays_per_second - a.cpu_mrays_per_second);
            const top = ranked.slice(0, 4).map((t) => `${t.who} ${f(t.cpu_mrays_per_second)}`).join(", ");
            const last = ranked[ranked.length - 1];
            rows.push([s, r, top, `${last.who} ${f(last.cpu_mrays_per_second)}`]);
        }
    table(["scene", "rays", "fastest four (Mrays/s)", "slowest (brute force aside)"], rows, ["l", "l", "l", "l"]);
}
process.stdout.write(lines.join("\n") + "\n");
