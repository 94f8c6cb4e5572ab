// SPDX-License-Identifier: Apache-2.0
// The tables of docs/results.md's "Packets" section and the CSV of docs/packets.png, from
// the JSON bench/packets.sh collects in OUT (packets-SCENE-RAYS.json, `kdtrav bench
// --json`). Missing files leave their rows out. Every ratio is between passes of one
// process (one ray set of one scene), from median CPU times.
//
// Usage: node bench/packet_tables.js OUT CSV > OUT/packets.md
"use strict";
const fs = require("fs");
const path = require("path");
const [out, csvFile] = process.argv.slice(2);
const scenes = ["dragon", "bunny", "default"];
const raySets = ["primary", "shadow", "random"];
const widths = [4, 8, 16];
const SCHEMA_VERSION = 1;  // of `kdtrav bench --json` (docs/format.md)
const read = (f) => {
    const file = path.join(out, f);
    if (!fs.existsSync(file)) return null;
    const doc = JSON.parse(fs.readFileSync(file, "utf8"));
    if (doc.schema_version !== SCHEMA_VERSION)
        throw new Error(`${file}: schema_version ${doc.schema_version}; packet_tables.js reads ${SCHEMA_VERSION}`);
    return doc;
};
const f = (v, d = 2) => (v === undefined || v === null ? "-" : v.toFixed(d));
const x = (v) => (v === undefined || v === null ? "-" : v.toFixed(2) + "x");
const int = (v) => Math.round(v).toLocaleString("en-US");
const lines = [];
const p = (s = "") => lines.push(s);
const table = (head, rows) => {
    p("| " + head.join(" | ") + " |");
    p("|" + head.map((_, i) => (i < 2 ? "---" : "---:")).join("|") + "|");
    for (const r of rows) p("| " + r.join(" | ") + " |");
    p();
};
const kdtravWho = (w) => (w === 1 ? "recursive-direction" : `packet-${w}`);
const entryWho = (w) => `packet-entry-${w}`;
const omniWho = (w) => `packet-omni-${w}`;
const shaftWho = (w) => `packet-shaft-${w}`;
const singleBest = ["recursive-direction", "stream-8"];  // kdtrav's fastest single-ray variants
const embreeWho = (w) => (w === 1 ? "embree" : `embree-${w}`);
const speed = (b, who, q) => b.traversal.find((t) => t.who === who && t.query === q)?.cpu_mrays_per_second;
const run = (b, who, q) => b.traversal.find((t) => t.who === who && t.query === q);
// The fastest of `whos` (names), as {who, v}.
const fastest = (b, whos, q) =>
    whos.map((who) => ({ who, v: speed(b, who, q) })).filter((e) => e.v).sort((a, c) => c.v - a.v)[0];
const kdtravAll = [1, ...widths].map(kdtravWho).concat(widths.map(entryWho), widths.map(shaftWho), widths.map(omniWho),
    ["stream-8"]);
const embreePackets = widths.map(embreeWho);
const pct = (part, whole) => (whole > 0 ? f((100 * part) / whole, 1) + "%" : "-");

const csv = ["scene,rays,query,who,width,cpu_mrays_per_second"];
const speedRows = [], ratioRows = [], agreeRows = [], entryRows = [], omniRows = [], shaftRows = [];
let first = null;
for (const s of scenes)
    for (const r of raySets) {
        const b = read(`packets-${s}-${r}.json`);
        if (!b) continue;
        first = first || b;
        const queries = [...new Set(b.traversal.map((t) => t.query))];
        for (const q of queries) {
            const label = [`${s} (${int(b.triangles)})`, `${b.ray_kind}, ${int(b.rays)} rays, ${q}`];
            speedRows.push([...label, ...[1, ...widths].map((w) => f(speed(b, kdtravWho(w), q))),
                ...[1, ...widths].map((w) => f(speed(b, embreeWho(w), q)))]);
            // One curve's rows adjacent (the plot draws a line through adjacent rows only).
            for (const w of [1, ...widths]) csv.push([s, r, q, "kdtrav", w, speed(b, kdtravWho(w), q)].join(","));
            for (const w of [1, ...widths]) csv.push([s, r, q, "embree", w, speed(b, embreeWho(w), q)].join(","));
            for (const w of widths) csv.push([s, r, q, "kdtrav-entry", w, speed(b, entryWho(w), q)].join(","));
            const rd = speed(b, kdtravWho(1), q);
            const kb = fastest(b, kdtravAll, q), eb = fastest(b, embreePackets, q);
            ratioRows.push([...label, ...widths.map((w) => x(speed(b, kdtravWho(w), q) / rd)),
                ...widths.map((w) => x(speed(b, kdtravWho(w), q) / speed(b, embreeWho(w), q))),
                kb && eb ? `${x(kb.v / eb.v)} (${kb.who} / ${eb.who})` : "-"]);
            const diff = [...widths.map(kdtravWho), ...widths.map(entryWho), ...widths.map(shaftWho),
                ...widths.map(omniWho)].map(
                (who) => run(b, who, q)?.agreement?.differ);
            agreeRows.push([...label, ...diff.map((d) => (d === undefined ? "-" : d === 0 ? "identical" : `${d} differ`))]);
            // Entry-point search: packet-entry-N against packet-N and Embree's N, and the
            // inner nodes it skips (per_packet, from the untimed pass).
            const skipped = (w) => {
                const pp = run(b, entryWho(w), q)?.per_packet;
                return pp ? [pct(pp.skipped_nodes, pp.classified_nodes + pp.skipped_nodes),
                    pct(pp.lane_inner_nodes_skipped, pp.lane_inner_nodes)] : ["-", "-"];
            };
            entryRows.push([...label, ...widths.map((w) => x(speed(b, entryWho(w), q) / speed(b, kdtravWho(w), q))),
                ...widths.map((w) => x(speed(b, entryWho(w), q) / speed(b, embreeWho(w), q))),
                ...widths.flatMap(skipped)]);
            // Shafts (timed on primary and shadow rays): packet-shaft-N against packet-N and
            // Embree's N; the lanes' steps (inner nodes and leaves) it saves against
            // recursive-direction's (packet-entry-N's lanes take exactly those), and per
            // packet the nodes it classifies against packet-N's and the nodes its searches probe.
            if (widths.some((w) => speed(b, shaftWho(w), q))) {
                const steps = (who) => {
                    const pr = run(b, who, q)?.per_ray;
                    return pr ? pr.inner_nodes + pr.leaves : undefined;
                };
                const perPacket = (who, key) => {
                    const pp = run(b, who, q)?.per_packet;
                    return pp ? pp[key] / pp.packets : undefined;
                };
                const rdSteps = steps(kdtravWho(1));
                shaftRows.push([...label, ...widths.map((w) => x(speed(b, shaftWho(w), q) / speed(b, kdtravWho(w), q))),
                    ...widths.map((w) => x(speed(b, shaftWho(w), q) / speed(b, embreeWho(w), q))),
                    ...widths.map((w) => (rdSteps && steps(shaftWho(w)) !== undefined
                        ? pct(rdSteps - steps(shaftWho(w)), rdSteps) : "-")),
                    ...widths.map((w) => `${f(perPacket(shaftWho(w), "classified_nodes"), 1)} / ` +
                        `${f(perPacket(kdtravWho(w), "classified_nodes"), 1)}`),
                    ...widths.map((w) => f(perPacket(shaftWho(w), "probed_nodes"), 1))]);
            }
            // Omnidirectional packets (timed on random rays): against packet-N of the same N
            // and against the faster of kdtrav's best single-ray variants.
            if (widths.some((w) => speed(b, omniWho(w), q))) {
                const sb = fastest(b, singleBest, q), ob = fastest(b, widths.map(omniWho), q);
                omniRows.push([...label, ...singleBest.map((who) => f(speed(b, who, q))),
                    ...widths.map((w) => f(speed(b, omniWho(w), q))),
                    ...widths.map((w) => x(speed(b, omniWho(w), q) / speed(b, kdtravWho(w), q))),
                    ...widths.map((w) => x(speed(b, omniWho(w), q) / sb.v)),
                    ob ? `${x(ob.v / sb.v)} (${ob.who} / ${sb.who}): ${ob.v >= sb.v ? "met" : "not met"}` : "-"]);
            }
        }
    }
fs.writeFileSync(csvFile, csv.join("\n") + "\n");
if (!first) throw new Error(`${out}: no packets-*.json`);
p(`Generated by \`bench/packets.sh\` (bench/packet_tables.js); ${first.threads} thread, median of ${first.repeat} ` +
    "passes, Mrays/s from the median process CPU time. Each row is one `kdtrav bench` process, so its ratios are " +
    "side by side; rows of different processes saw different machine loads.");
p();
p("Speed, Mrays/s (kdtrav: recursive-direction, then packet-N; Embree: rtcIntersect1, then rtcIntersectN; " +
    "any-hit: rtcOccluded1/N):");
p();
table(["scene", "rays", "recursive-direction", "packet-4", "packet-8", "packet-16", "embree 1", "embree 4", "embree 8",
    "embree 16"], speedRows);
p("Ratios: packet-N / recursive-direction, packet-N / Embree rtcIntersectN of the same N, and kdtrav's best " +
    "configuration (any timed, packet-entry-N, packet-shaft-N, packet-omni-N and stream-8 included) / Embree's best " +
    "packet width:");
p();
table(["scene", "rays", "p4 / rd", "p8 / rd", "p16 / rd", "p4 / e4", "p8 / e8", "p16 / e16", "best / Embree best packet"],
    ratioRows);
p("Entry-point search (packet-entry-N, docs/variants/packets.md): its speed against packet-N and against Embree's " +
    "rtcIntersectN (rtcOccludedN) of the same N, and the share of the inner nodes a packet enters that the search " +
    "steps over without classifying its lanes (node %; without the search, each is one classification of all N " +
    "lanes) and the share of the lanes' inner-node steps it covers (lane %), from the untimed pass:");
p();
table(["scene", "rays", "pe4 / p4", "pe8 / p8", "pe16 / p16", "pe4 / e4", "pe8 / e8", "pe16 / e16", "node % (4)",
    "lane % (4)", "node % (8)", "lane % (8)", "node % (16)", "lane % (16)"], entryRows);
if (shaftRows.length) {
    p("Shafts (packet-shaft-N, docs/variants/packets.md: MLRTA's deeper entry points and adaptive tiling), timed on " +
        "primary and shadow rays: its speed against packet-N and against Embree's rtcIntersectN (rtcOccludedN) of " +
        "the same N; the share of the traversal steps (inner nodes and leaves, per ray) of recursive-direction that " +
        "its lanes do not take (packet-N's and packet-entry-N's lanes take them all); and per packet, the inner " +
        "nodes it classifies against those packet-N classifies, and the nodes its searches probe (from the untimed " +
        "pass):");
    p();
    table(["scene", "rays", "ps4 / p4", "ps8 / p8", "ps16 / p16", "ps4 / e4", "ps8 / e8", "ps16 / e16",
        "steps saved (4)", "steps saved (8)", "steps saved (16)", "classified ps4 / p4", "classified ps8 / p8",
        "classified ps16 / p16", "probed (4)", "probed (8)", "probed (16)"], shaftRows);
}
if (omniRows.length) {
    p("Omnidirectional packets (packet-omni-N, docs/variants/packets.md), timed on random rays: Mrays/s of kdtrav's " +
        "best single-ray variants and of packet-omni-N; packet-omni-N / packet-N (octant split) of the same N; " +
        "packet-omni-N / the faster single-ray variant; and the issue's target, the best packet-omni-N at least as " +
        "fast as the faster single-ray variant:");
    p();
    table(["scene", "rays", ...singleBest, ...widths.map(omniWho), ...widths.map((w) => `o${w} / p${w}`),
        ...widths.map((w) => `o${w} / single best`), "best omni / single best"], omniRows);
}
p("Per-ray hits of packet-N, packet-entry-N, packet-shaft-N and packet-omni-N against recursive-direction's in the same process " +
    "(t bits and prim; any-hit: hit or miss; - where not timed):");
p();
table(["scene", "rays", "packet-4", "packet-8", "packet-16", "packet-entry-4", "packet-entry-8", "packet-entry-16",
    "packet-shaft-4", "packet-shaft-8", "packet-shaft-16", "packet-omni-4", "packet-omni-8", "packet-omni-16"], agreeRows);
p("![speed per packet size](packets.png)");
process.stdout.write(lines.join("\n") + "\n");
