// SPDX-License-Identifier: Apache-2.0
// kdtrav bench: build time and traversal speed (one thread, or --threads N), the median of K runs,
// with per-ray statistics from a separate, untimed pass (TraversalStats), and
// optionally Embree 3 on the same rays in the same run. CPU time leads every figure: on
// a shared machine it is the one that does not include waiting for a core.
#include <algorithm>
#include <bit>
#include <cmath>
#include <iostream>
#include <optional>

#include "args.hpp"
#include "camera.hpp"
#include "commands.hpp"
#include "json_output.hpp"
#include "mesh_input.hpp"
#include "peer/embree_peer.hpp"
#include "progress.hpp"
#include "ray_file.hpp"
#include "ray_order.hpp"
#include "report.hpp"
#include "table.hpp"
#include "testkit/rays.hpp"
#include "tracing.hpp"

namespace kdtrav::tool {
namespace {

// In `--variant all`, brute force is skipped when it would test more ray/triangle
// pairs than this (a few seconds per pass); naming it runs it regardless.
constexpr double kBruteForceBudget = 2e8;

double median(std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Timed runs of one thing; medians of wall and CPU time taken separately.
struct Samples {
    std::vector<bench::Seconds> runs;

    void add(bench::Seconds s) { runs.push_back(s); }
    double cpu() const { return median(pick(&bench::Seconds::cpu)); }
    double wall() const { return median(pick(&bench::Seconds::wall)); }
    std::vector<double> pick(double bench::Seconds::*member) const {
        std::vector<double> v;
        for (const bench::Seconds& s : runs) v.push_back(s.*member);
        return v;
    }
};

// One progress bar per timed subject (the builds, a variant, a peer), advanced as its
// passes finish; the untimed statistics pass also reports within itself. A big mesh
// takes minutes in all, and this is what shows it is moving. support::Progress draws
// only when stderr is a terminal, so logs and --json output stay clean.
class PassProgress {
public:
    PassProgress(std::string_view who, std::size_t passes) : bar_(label(who)), passes_(double(passes)) {}
    void within_pass(double fraction) { bar_.update((done_ + fraction) / passes_); }
    void pass_done() { bar_.update(++done_ / passes_); }

private:
    // Padded, so the bars of one run line up under each other.
    static std::string label(std::string_view who) {
        std::string s = "bench " + std::string(who);
        if (s.size() < 30) s.resize(30, ' ');
        return s;
    }
    support::Progress bar_;
    double passes_, done_ = 0;
};

// How many rays the statistics pass traces between progress updates.
constexpr std::size_t kProgressStride = 4096;

struct Rays {
    std::string kind;  // "primary 1024x1024", "random (seed 1)", or the file name
    std::vector<Ray> rays;
};

// Per-ray means (and maxima) from the statistics pass.
struct PerRay {
    double inner = 0, leaves = 0, empty = 0, prims = 0, restarts = 0, backtracks = 0, ropes = 0, spills = 0;
    double stack_mean = 0;
    std::uint32_t stack_max = 0;
    std::uint64_t steps_max = 0, step_bound = 0;
    // Packet variants: packets traced, inner nodes their walks classified and those the
    // entry search stepped over (PacketStats), and the lane steps of the latter.
    std::uint64_t packets = 0, packet_classified = 0, packet_skipped = 0, lane_skipped = 0, lane_inner = 0, probed = 0;
};

// How a result compares with the reference (the first variant's closest hits).
struct Agreement {
    bool compared = false;
    std::size_t differ = 0;       // closest: different (t bits, prim); any-hit: different hit/miss
    std::size_t only_ours = 0;    // peers: rays the reference hits and this misses ...
    std::size_t only_theirs = 0;  // ... and the other way round
};

double mrays(std::size_t rays, double seconds) { return seconds > 0 ? rays / seconds / 1e6 : 0.0; }

struct QueryRun {
    std::string who;
    const char* isa = nullptr;  // the instruction set of a variant with code per ISA (kPerIsa)
    bool peer = false;
    Query query = Query::closest_hit;
    int width = 1;  // rays traced together: a packet variant's lanes, Embree's N of rtcIntersectN
    Samples time;
    std::size_t found = 0;
    std::optional<PerRay> per_ray;
    Agreement agreement;
};

struct BuildRun {
    std::string who;
    Samples time;
    std::size_t bytes = 0;
};

Agreement compare_hits(std::span<const Hit> reference, std::span<const Hit> hits, Query query, bool peer) {
    Agreement a;
    a.compared = true;
    for (std::size_t i = 0; i < hits.size(); ++i) {
        const Hit& r = reference[i];
        const Hit& h = hits[i];
        if (peer) {
            a.only_ours += !h.found() && r.found();
            a.only_theirs += h.found() && !r.found();
        }
        if (query == Query::any_hit)
            a.differ += r.found() != h.found();
        else if (peer)  // another ray/triangle test: its t may differ in the last bits
            a.differ += r.prim != h.prim;
        else
            a.differ += std::bit_cast<std::uint32_t>(r.t) != std::bit_cast<std::uint32_t>(h.t) || r.prim != h.prim;
    }
    return a;
}

std::size_t count_found(std::span<const Hit> hits) {
    return static_cast<std::size_t>(std::count_if(hits.begin(), hits.end(), [](const Hit& h) { return h.found(); }));
}

// Shadow rays start this far along their segment (which ends at the light, t = 1), so
// that they do not find the surface they start on.
constexpr float kShadowTmin = 1e-4f;

// A point light above, left of and in front of the box (+y up, +z towards the camera).
Vec3 light_of(const Box& box) {
    const Vec3 size = box.hi - box.lo;
    const float extent = std::sqrt(dot(size, size));
    return (box.lo + box.hi) * 0.5f + Vec3{-0.5f, 1.0f, 0.5f} * extent;
}

// One ray per primary hit, in the primary rays' order, from the hit point to the light:
// the segment t in [kShadowTmin, 1] (an any-hit query is the shadow test).
std::vector<Ray> shadow_rays(const support::BuiltScene& scene, std::span<const Ray> primary, const Vec3& light) {
    std::vector<Ray> rays;
    for (const Ray& p : primary) {
        const Hit h = kdtrav::trace(scene.tree(), scene.triangles, p);
        if (!h.found()) continue;
        const Vec3 at = p.org + p.dir * h.t;
        rays.push_back(Ray{at, light - at, kShadowTmin, 1.0f});
    }
    return rays;
}

Rays bench_rays(const ParsedArgs& args, const support::BuiltScene& scene) {
    const Box box = support::bounds_of(scene.triangles);
    const std::string source = args.string_or("--rays", "primary");
    Rays r;
    if (source == "primary" || source == "shadow") {
        const ImageSize size = parse_size(args.string_or("--size", "1024x1024"), "--size");
        const RayOrder order = order_from(args);
        r.kind = source + " " + std::to_string(size.width) + "x" + std::to_string(size.height);
        if (order != RayOrder::rows) r.kind += std::string(" (") + order_name(order) + ")";
        r.rays = in_order(testkit::primary_rays(support::frame_box(box, size.width, size.height)), size.width,
                          size.height, order);
        if (source == "shadow") r.rays = shadow_rays(scene, r.rays, light_of(box));
        if (r.rays.empty()) throw Failure("--rays shadow: no primary ray hits the mesh, so there are no shadow rays");
    } else if (source == "random") {
        const std::uint64_t n = args.integer("--count", std::uint64_t{1} << 20, 1, std::uint64_t{1} << 27);
        const std::uint64_t seed = args.integer("--seed", 1, 0, UINT64_MAX);
        r.kind = "random (seed " + std::to_string(seed) + ")";
        r.rays = testkit::uniform_rays(box, n, seed);
    } else {
        std::string error;
        if (!support::read_rays(source, r.rays, error)) throw Failure(error);
        if (r.rays.empty()) throw Failure(source + ": the ray file holds no rays");
        r.kind = source;
    }
    return r;
}

// K timed passes (NullObserver) and one statistics pass per query kind.
// `isa`: the instruction set of the timed passes of a variant with code per ISA.
template <class V>
void bench_variant(const support::BuiltScene& scene, std::span<const Ray> rays, const std::vector<Query>& queries,
                   int repeat, unsigned threads, Isa isa, std::vector<Hit>& reference, std::vector<QueryRun>& out) {
    const support::PreparedVariant<V> prepared = prepare_or_fail<V>(scene);
    std::vector<Hit> hits(rays.size());
    const std::string who = V::name + (kPerIsa<V> ? std::string(" ") + isa_name(isa) : std::string());
    PassProgress progress(who, queries.size() * (1 + repeat));
    for (const Query query : queries) {
        QueryRun run{V::name,
                     kPerIsa<V> ? isa_name(isa) : nullptr,
                     false,
                     query,
                     static_cast<int>(group_size<V>()),
                     {},
                     0,
                     std::nullopt,
                     {}};
        with_query(query, [&]<Query Q>() {
            // The statistics pass runs first and doubles as the warm-up of the timed ones.
            PerRay p;
            // PacketStats for packet variants: TraversalStats and the packet's own work.
            using Stats = std::conditional_t<PacketVariant<V>, PacketStats, TraversalStats>;
            Stats total;
            double stack_sum = 0;
            // A group at a time through trace_rays, as the timed passes trace: one ray, or
            // one packet whose counters are the sum of its lanes' (so for packet variants
            // the stack and steps-max figures are per packet).
            constexpr std::size_t group = group_size<V>();
            for (std::size_t i = 0; i < rays.size(); i += group) {
                if (i % kProgressStride < group) progress.within_pass(double(i) / rays.size());
                const std::size_t m = std::min(group, rays.size() - i);
                Stats s;
                trace_rays<V, Q>(prepared.data, scene.triangles, rays.subspan(i, m), std::span(hits).subspan(i, m), s);
                total.add(s);
                stack_sum += double(s.stack_high_water) * m;
                p.steps_max = std::max(p.steps_max, s.steps());
            }
            const double n = static_cast<double>(rays.size());
            p.inner = total.inner_nodes / n;
            p.leaves = total.leaves / n;
            p.empty = total.empty_leaves / n;
            p.prims = total.primitive_tests / n;
            p.restarts = total.restarts / n;
            p.backtracks = total.backtracks / n;
            p.ropes = total.rope_follows / n;
            p.spills = total.spills / n;
            p.stack_mean = stack_sum / n;
            p.stack_max = total.stack_high_water;
            p.step_bound = V::max_steps(prepared.data);
            if constexpr (PacketVariant<V>) {
                p.packets = (rays.size() + group - 1) / group;
                p.packet_classified = total.packet_classified;
                p.packet_skipped = total.packet_skipped;
                p.lane_skipped = total.lane_nodes_skipped;
                p.probed = total.probed;
                p.lane_inner = total.inner_nodes;
            }
            run.per_ray = p;
            progress.pass_done();
            for (int k = 0; k < repeat; ++k) {
                run.time.add(bench::time_of(
                    [&] { trace_rays_on<V, Q>(threads, isa, prepared.data, scene.triangles, rays, hits); }));
                progress.pass_done();
            }
        });
        run.found = count_found(hits);
        if (reference.empty() && query == Query::closest_hit)
            reference = hits;
        else if (!reference.empty())
            run.agreement = compare_hits(reference, hits, query, false);
        out.push_back(std::move(run));
    }
}

BuildRun time_builds(support::BuiltScene& scene, const BuildConfig& config, int repeat, const std::string& name,
                     std::size_t tree_bytes) {
    BuildRun run{"kdtrav " + std::string(config.method == SplitMethod::binned ? "binned" : "sweep"), {}, tree_bytes};
    PassProgress progress(run.who + " builds", repeat);
    for (int k = 0; k < repeat; ++k) {
        run.time.add(bench::time_of([&] { scene.result = build(scene.triangles, scene.arena, config); }));
        if (scene.result.status != Status::ok)
            throw Failure(name + ": rebuild failed: " + status_name(scene.result.status));
        progress.pass_done();
    }
    return run;
}

// Embree's name for a width: "embree" (rtcIntersect1), "embree-16" (rtcIntersect16).
std::string embree_who(bool robust, int width) {
    std::string who = robust ? "embree-robust" : "embree";
    if (width > 1) who += '-' + std::to_string(width);
    return who;
}

// rtcIntersect1 on both scenes (robust flag off and on), and rtcIntersectN for each of
// `widths` on the default one, each on the same rays in the same order as kdtrav.
void bench_embree(const support::BuiltScene& scene, std::span<const Ray> rays, const std::vector<Query>& queries,
                  const std::vector<int>& widths, int repeat, const std::vector<Hit>& reference,
                  std::vector<BuildRun>& builds, std::vector<QueryRun>& runs) {
    std::string error;
    const std::unique_ptr<bench::EmbreePeer> peer = bench::EmbreePeer::create(error);
    if (!peer) throw Failure("--peer embree: " + error);
    std::vector<Hit> hits(rays.size());
    for (const bool robust : {false, true}) {
        const std::string who = embree_who(robust, 1);
        std::vector<int> traced{1};
        if (!robust) traced.insert(traced.end(), widths.begin(), widths.end());
        PassProgress progress(who, repeat + traced.size() * queries.size() * (1 + repeat));
        BuildRun build{who, {}, 0};
        for (int k = 0; k < repeat; ++k) {
            if (!peer->build(scene.triangles, robust, error)) throw Failure(error);
            build.time.add(peer->build_seconds());
            progress.pass_done();
        }
        build.bytes = peer->scene_bytes();
        builds.push_back(build);
        for (const int width : traced)
            for (const Query query : queries) {
                QueryRun run{embree_who(robust, width), nullptr, true, query, width, {}, 0, std::nullopt, {}};
                (void)peer->trace(rays, query, hits, width);  // warm-up, untimed, as kdtrav's statistics pass
                progress.pass_done();
                for (int k = 0; k < repeat; ++k) {
                    run.time.add(peer->trace(rays, query, hits, width));
                    progress.pass_done();
                }
                run.found = count_found(hits);
                if (!reference.empty()) run.agreement = compare_hits(reference, hits, query, true);
                runs.push_back(std::move(run));
            }
    }
}

const QueryRun* find_run(const std::vector<QueryRun>& runs, std::string_view who, Query query) {
    for (const QueryRun& r : runs)
        if (r.who == who && r.query == query) return &r;
    return nullptr;
}

std::string ratio(double ours, double theirs) { return theirs > 0 ? fixed(ours / theirs, 2) + "x" : "-"; }

// kdtrav speed / peer speed for the same query, from CPU time (robust on a shared machine).
std::optional<double> speed_ratio(const std::vector<QueryRun>& runs, const QueryRun& r, std::string_view peer) {
    const QueryRun* p = find_run(runs, peer, r.query);
    if (!p || r.peer || r.time.cpu() <= 0) return std::nullopt;
    return p->time.cpu() / r.time.cpu();
}

// kdtrav packet speed / Embree's speed with packets of the same width.
std::optional<double> packet_ratio(const std::vector<QueryRun>& runs, const QueryRun& r) {
    if (r.width == 1) return std::nullopt;
    return speed_ratio(runs, r, embree_who(false, r.width));
}

std::string agreement_text(const QueryRun& r, std::size_t rays) {
    if (!r.agreement.compared) return "reference";
    const Agreement& a = r.agreement;
    if (!r.peer) return a.differ == 0 ? "identical" : count(a.differ) + " differ";
    std::string s = fixed(100.0 * (rays - a.differ) / rays, 3) + "% same";
    if (a.only_ours || a.only_theirs)
        s += " (" + count(a.only_ours) + " misses, " + count(a.only_theirs) + " extra hits)";
    return s;
}

double share(double part, double whole) { return whole > 0 ? 100.0 * part / whole : 0.0; }

// The packets' own work: what a packet classified (all lanes at once) and what the entry
// search of packet-entry-W skipped, as a share of the inner nodes it enters.
void print_packet_work(std::ostream& out, const std::vector<QueryRun>& runs) {
    Table t({"per packet (untimed pass)", "query", "packets", "classified", "skipped", "skipped %",
             "lane steps skipped %", "probed"});
    for (const QueryRun& r : runs) {
        if (!r.per_ray || r.per_ray->packets == 0) continue;
        const PerRay& p = *r.per_ray;
        const double n = double(p.packets), entered = double(p.packet_classified + p.packet_skipped);
        t.add_row({r.who, query_name(r.query), count(p.packets), fixed(p.packet_classified / n, 2),
                   fixed(p.packet_skipped / n, 2), fixed(share(double(p.packet_skipped), entered), 2),
                   fixed(share(double(p.lane_skipped), double(p.lane_inner)), 2), fixed(p.probed / n, 2)});
    }
    t.print(out);
    out << "  classified: inner nodes a packet's walks classify, all lanes at once; skipped: those the entry\n"
           "  search steps over (packet-entry-W); skipped % of the inner nodes entered; lane steps: the lanes'\n"
           "  inner-node steps the entry search covers; probed: nodes a shaft's searches probed (packet-shaft-W)\n\n";
}

void print_tables(std::ostream& out, const support::Mesh& mesh, const Rays& rays, int repeat, unsigned threads,
                  const TreeSummary& tree, const std::vector<BuildRun>& builds, const std::vector<QueryRun>& runs,
                  bool with_peer, bool with_packets, const std::vector<std::string>& notes) {
    const std::size_t n = rays.rays.size();
    out << "kdtrav bench: " << mesh.name << " (" << count(mesh.triangles.size()) << " triangles), " << count(n)
        << " rays (" << rays.kind << "), " << threads << (threads == 1 ? " thread" : " threads") << ", median of "
        << repeat << "\n\n";
    Table b({"build", "cpu s", "wall s", "bytes", "bytes/tri", "cpu time vs kdtrav"});
    const bool built = !builds.empty() && !builds.front().who.starts_with("embree");
    const double kd_build = built ? builds.front().time.cpu() : 0.0;
    if (!built) out << "  kdtrav: the tree of the image, as exported (nothing built)\n";
    for (const BuildRun& r : builds)
        b.add_row({r.who, fixed(r.time.cpu(), 3), fixed(r.time.wall(), 3), byte_size(double(r.bytes)),
                   fixed(double(r.bytes) / mesh.triangles.size(), 2), ratio(r.time.cpu(), kd_build)});
    if (!builds.empty()) b.print(out);
    out << "  kdtrav: " << count(tree.nodes) << " nodes, depth " << tree.depth << ", "
        << fixed(tree.references_per_triangle, 2) << " references/triangle, SAH cost " << fixed(tree.sah_cost, 1)
        << "; bytes are nodes + references" << (with_peer ? "; Embree's are its BVH and leaf triangles" : "") << "\n\n";

    std::vector<std::string> head{"traversal", "query", "cpu Mrays/s", "wall Mrays/s", "hit %"};
    if (with_peer) head.insert(head.end(), {"vs embree", "vs robust"});
    if (with_peer && with_packets) head.push_back("vs embree-N");
    head.push_back("agreement");
    Table t(head);
    for (const QueryRun& r : runs) {
        std::vector<std::string> row{r.isa ? r.who + " (" + r.isa + ")" : r.who, query_name(r.query),
                                     fixed(mrays(n, r.time.cpu()), 3), fixed(mrays(n, r.time.wall()), 3),
                                     fixed(100.0 * r.found / n, 2)};
        if (with_peer)
            for (const char* peer : {"embree", "embree-robust"}) {
                const std::optional<double> x = speed_ratio(runs, r, peer);
                row.push_back(x ? fixed(*x, 2) + "x" : "");
            }
        if (with_peer && with_packets) {
            const std::optional<double> x = packet_ratio(runs, r);
            row.push_back(x ? fixed(*x, 2) + "x" : "");
        }
        row.push_back(agreement_text(r, n));
        t.add_row(row);
    }
    t.print(out);
    out << "  cpu Mrays/s from the median process CPU time, wall Mrays/s from the median wall time\n";
    if (with_peer)
        out << "  vs embree: kdtrav speed / Embree speed on the same rays, from CPU time (above 1: kdtrav faster)\n";
    if (with_peer && with_packets)
        out << "  vs embree-N: a packet variant's speed / Embree's rtcIntersectN (rtcOccludedN) with the same N\n";
    out << "  agreement: closest hits compared with the first variant's (t bits and prim); any-hit: hit or miss\n\n";

    Table s({"per ray (untimed pass)", "query", "inner", "leaves", "empty", "prim tests", "restarts", "backtracks",
             "ropes", "spills", "stack mean", "stack max", "steps max", "step bound"});
    for (const QueryRun& r : runs) {
        if (!r.per_ray) continue;
        const PerRay& p = *r.per_ray;
        s.add_row({r.isa ? r.who + " (" + r.isa + ")" : r.who, query_name(r.query), fixed(p.inner, 2),
                   fixed(p.leaves, 2), fixed(p.empty, 2), fixed(p.prims, 2), fixed(p.restarts, 2),
                   fixed(p.backtracks, 2), fixed(p.ropes, 2), fixed(p.spills, 2), fixed(p.stack_mean, 2),
                   std::to_string(p.stack_max), count(p.steps_max), count(p.step_bound)});
    }
    s.print(out);
    if (with_packets) print_packet_work(out, runs);
    for (const std::string& note : notes) out << "note: " << note << "\n";
}

void write_samples(JsonWriter& j, const Samples& s) {
    j.field("median_cpu_seconds", s.cpu()).field("median_wall_seconds", s.wall());
    j.key("cpu_seconds").begin_array();
    for (const bench::Seconds& r : s.runs) j.value(r.cpu);
    j.end_array();
    j.key("wall_seconds").begin_array();
    for (const bench::Seconds& r : s.runs) j.value(r.wall);
    j.end_array();
}

void print_json(std::ostream& out, const support::Mesh& mesh, const Rays& rays, int repeat, unsigned threads,
                const TreeSummary& tree, const std::vector<BuildRun>& builds, const std::vector<QueryRun>& runs,
                const std::vector<std::string>& notes) {
    const std::size_t n = rays.rays.size();
    JsonWriter j(out);
    begin_document(j, "bench");
    j.field("mesh", mesh.name).field("triangles", mesh.triangles.size());
    j.field("rays", n).field("ray_kind", rays.kind).field("repeat", repeat).field("threads", threads);
    write_tree_summary(j, tree);
    j.key("builds").begin_array();
    for (const BuildRun& b : builds) {
        j.begin_object().field("who", b.who);
        write_samples(j, b.time);
        j.field("bytes", b.bytes).field("bytes_per_triangle", double(b.bytes) / mesh.triangles.size());
        j.end_object();
    }
    j.end_array();
    j.key("traversal").begin_array();
    for (const QueryRun& r : runs) {
        j.begin_object().field("who", r.who).field("peer", r.peer).field("query", query_name(r.query));
        if (r.isa) j.field("isa", r.isa);
        j.field("packet_width", r.width);
        write_samples(j, r.time);
        j.field("cpu_mrays_per_second", mrays(n, r.time.cpu())).field("wall_mrays_per_second", mrays(n, r.time.wall()));
        j.field("hits", r.found);
        if (r.agreement.compared) {
            j.key("agreement").begin_object().field("differ", r.agreement.differ);
            if (r.peer) j.field("misses", r.agreement.only_ours).field("extra_hits", r.agreement.only_theirs);
            j.end_object();
        }
        for (const char* peer : {"embree", "embree-robust"})
            if (const std::optional<double> x = speed_ratio(runs, r, peer))
                j.field(std::string("cpu_speed_vs_") + peer, *x);
        if (const std::optional<double> x = packet_ratio(runs, r)) j.field("cpu_speed_vs_embree_same_width", *x);
        if (r.per_ray) {
            const PerRay& p = *r.per_ray;
            j.key("per_ray").begin_object();
            j.field("inner_nodes", p.inner).field("leaves", p.leaves).field("empty_leaves", p.empty);
            j.field("primitive_tests", p.prims).field("restarts", p.restarts).field("backtracks", p.backtracks);
            j.field("rope_follows", p.ropes).field("spills", p.spills).field("stack_mean", p.stack_mean);
            j.field("stack_max", p.stack_max).field("steps_max", p.steps_max).field("step_bound", p.step_bound);
            j.end_object();
            if (p.packets > 0) {
                j.key("per_packet").begin_object().field("packets", p.packets);
                j.field("classified_nodes", p.packet_classified).field("skipped_nodes", p.packet_skipped);
                j.field("lane_inner_nodes", p.lane_inner).field("lane_inner_nodes_skipped", p.lane_skipped);
                j.field("probed_nodes", p.probed);
                j.end_object();
            }
        }
        j.end_object();
    }
    j.end_array();
    j.key("notes").begin_array();
    for (const std::string& note : notes) j.value(note);
    j.end_array();
    j.end_object();
}

}  // namespace

int cmd_bench(const std::vector<std::string>& args) {
    const CommandSpec spec{
        "bench",
        {"MESH"},
        0,
        "Benchmark the build and traversal on MESH (default: the built-in scene), on one thread unless --threads.",
        {{"--rays", "", "primary|shadow|random|RAYS.bin",
          "ray set (default primary; shadow: from each primary hit to a point light, time them with --any-hit)"},
         {"--size", "", "WxH", "primary and shadow rays: image size (default 1024x1024)"},
         {"--count", "", "N", "random rays: how many (default 1048576)"},
         {"--seed", "", "S", "random rays: generator seed (default 1)"},
         order_option(),
         {"--variant", "", "NAME[,NAME...]|all",
          "variants to time, in registry order (default all, or recursive-direction with --packets; all skips "
          "brute force on large inputs)"},
         packets_option("also time the packet variants of these widths (a comma list: --packets 4,8,16); with "
                        "--peer, Embree's rtcIntersectN of each width too"),
         {"--entry", "", "", "with --packets: also time packet-entry-W (entry-point search) of each width"},
         {"--shaft", "", "", "with --packets: also time packet-shaft-W (shafts, adaptive tiling) of each width"},
         {"--repeat", "", "K", "timed runs of each build and pass; the median is reported (default 5)"},
         threads_option(),
         isa_option(true),
         {"--any-hit", "", "", "also time any-hit queries"},
         {"--peer", "", "embree", "trace the same rays with Embree 3 (robust flag off and on)"},
         method_option(),
         json_option()},
        "Timed passes use NullObserver; per-ray statistics come from a separate pass with TraversalStats.\n"
        "--packets W runs packet-W besides the --variant set, whose default becomes recursive-direction (the\n"
        "reference every packet lane must equal bit for bit); --variant all runs every variant once.\n"
        "Packets are consecutive rays: --order tiles makes primary-ray packets coherent; random rays are not.\n"
        "--isa sse2,avx2,avx512 times leafblock-direction and the packet variants once per instruction set (the\n"
        "leaf loop and the packet classification are 4, 8 or 16 lanes wide), each row compared with the\n"
        "reference like any other; the other variants have one build.\n"
        "--threads N traces kdtrav's timed passes on N threads (cpu Mrays/s then counts the CPU time of all of\n"
        "them; wall Mrays/s shows the scaling); builds, the statistics pass and Embree stay on one thread."};
    const ParsedArgs parsed = parse_args(spec, args);
    if (parsed.help) {
        print_help(spec, std::cout);
        return kExitOk;
    }
    const int repeat = static_cast<int>(parsed.integer("--repeat", 5, 1, 1000));
    const unsigned threads = threads_from(parsed);
    const std::vector<Isa> isas = isas_from(parsed, true);
    const std::vector<int> widths = packet_widths_from(parsed, true);
    const std::string variant = parsed.string_or("--variant", widths.empty() ? "all" : default_variant_name());
    const std::vector<std::string> chosen = variant == "all" ? std::vector<std::string>{} : variant_list(variant);
    std::vector<std::string> packet_variants;
    for (const int w : widths) packet_variants.push_back(packet_variant_name(w));
    if (parsed.flag("--entry")) {
        if (widths.empty()) throw UsageError("--entry needs --packets (the widths of packet-entry-W)");
        for (const int w : widths) {
            packet_variants.push_back("packet-entry-" + std::to_string(w));
            require_variant(packet_variants.back());
        }
    }
    if (parsed.flag("--shaft")) {
        if (widths.empty()) throw UsageError("--shaft needs --packets (the widths of packet-shaft-W)");
        for (const int w : widths) {
            packet_variants.push_back("packet-shaft-" + std::to_string(w));
            require_variant(packet_variants.back());
        }
    }
    const bool with_peer = parsed.choice("--peer", {"embree"}, "") == "embree";
    if (with_peer && !bench::embree_available())
        throw Failure("--peer embree: built without Embree (Embree 3 was not found when the build was configured)");
    const std::string ray_source = parsed.string_or("--rays", "primary");
    if (ray_source != "random" && (parsed.find("--count") || parsed.find("--seed")))
        throw UsageError("--count and --seed apply to --rays random only");
    if (ray_source != "primary" && ray_source != "shadow" && (parsed.find("--size") || parsed.find("--order")))
        throw UsageError("--size and --order apply to --rays primary and shadow only");
    const BuildConfig config = build_config_from(parsed);
    std::vector<Query> queries{Query::closest_hit};
    if (parsed.flag("--any-hit")) queries.push_back(Query::any_hit);

    // A mesh is built once untimed (progress bar, and the error message if the mesh is
    // rejected), then K times into the same arena: the timing is the library's alone. A
    // tree image is traced as it lies, as firmware would; there is no build to time.
    Input input = load_input(parsed.positionals.empty() ? "" : parsed.positionals[0], config, true);
    const support::Mesh& mesh = input.mesh;
    support::BuiltScene& scene = input.scene;
    const Rays rays = bench_rays(parsed, scene);
    const TreeSummary tree = summarize(scene, input.config);
    std::vector<BuildRun> builds;
    if (!input.from_image()) builds.push_back(time_builds(scene, config, repeat, mesh.name, tree.bytes));

    std::vector<std::string> notes;
    std::vector<QueryRun> runs;
    std::vector<Hit> reference;
    for_each_variant([&]<class V>() {
        const bool packet = std::find(packet_variants.begin(), packet_variants.end(), V::name) != packet_variants.end();
        const bool named = std::find(chosen.begin(), chosen.end(), V::name) != chosen.end();
        if (variant != "all" && !named && !packet) return;
        const double pairs = static_cast<double>(rays.rays.size()) * static_cast<double>(mesh.triangles.size());
        if (variant == "all" && std::is_same_v<V, BruteForce> && pairs > kBruteForceBudget) {
            notes.push_back(std::string(V::name) + " skipped (" + count(static_cast<std::uint64_t>(pairs)) +
                            " ray/triangle tests per pass); name it with --variant to run it");
            return;
        }
        if constexpr (kPerIsa<V>)
            for (const Isa isa : isas)
                bench_variant<V>(scene, rays.rays, queries, repeat, threads, isa, reference, runs);
        else
            bench_variant<V>(scene, rays.rays, queries, repeat, threads, isas.front(), reference, runs);
    });
    if (with_peer) bench_embree(scene, rays.rays, queries, widths, repeat, reference, builds, runs);
    if (with_peer) notes.push_back(bench::embree_description() + ", device threads=1, default build quality");

    if (!widths.empty())
        notes.push_back(
            "packet variants: per-ray means are each packet's counters over its rays; stack and steps "
            "max are per packet");
    print_tables(text_stream(parsed), mesh, rays, repeat, threads, tree, builds, runs, with_peer, !widths.empty(),
                 notes);
    if (wants_json(parsed)) print_json(std::cout, mesh, rays, repeat, threads, tree, builds, runs, notes);
    return kExitOk;
}

}  // namespace kdtrav::tool
