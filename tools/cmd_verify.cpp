// kdtrav verify: random and adversarial rays on a real mesh, every answer judged by the
// exact oracle against the robustness contract (docs/verification.md).
#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include "args.hpp"
#include "commands.hpp"
#include "errors.hpp"
#include "json_output.hpp"
#include "mesh_input.hpp"
#include "table.hpp"

#if KDTRAV_HAVE_VERIFY
#include "progress.hpp"
#include "properties.hpp"
#endif

namespace kdtrav::tool {

#if KDTRAV_HAVE_VERIFY
namespace {

// splitmix64: a fixed, portable generator, so a seed names the same rays everywhere.
class Random {
public:
    explicit Random(std::uint64_t seed) : state_(seed) {}
    std::uint64_t next() {
        std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        return z ^ (z >> 31);
    }
    std::size_t below(std::size_t n) { return static_cast<std::size_t>(next() % n); }
    float unit() { return static_cast<float>(next() >> 40) * 0x1p-24f; }  // [0, 1), exact
    float between(float lo, float hi) { return lo + (hi - lo) * unit(); }

private:
    std::uint64_t state_;
};

Vec3 vertex(const Triangle& t, std::size_t k) { return k == 0 ? t.v0 : (k == 1 ? t.v1 : t.v2); }

// The adversarial ray mix, one kind after another: uniform, through a vertex, along an
// edge, axis-aligned (signed zeros), from a split plane (half of them inside it); every
// 64th ray is malformed and must miss.
Ray make_ray(std::size_t i, Random& rng, const support::BuiltScene& scene) {
    const Box& b = scene.tree().bounds;
    const auto& tris = scene.triangles;
    auto inside = [&] {
        Vec3 p;
        for (int a = 0; a < 3; ++a) p[a] = rng.between(b.lo[a] - 0.1f * b.extent(a), b.hi[a] + 0.1f * b.extent(a));
        return p;
    };
    auto direction = [&] {
        Vec3 d{rng.between(-1, 1), rng.between(-1, 1), rng.between(-1, 1)};
        return d == Vec3{} ? Vec3{1, 0, 0} : d;
    };
    const float inf = std::numeric_limits<float>::infinity();
    const Triangle& t = tris[rng.below(tris.size())];
    if (i % 64 == 63) {  // malformed: NaN origin, zero direction, or tmin > tmax
        const float nan = std::numeric_limits<float>::quiet_NaN();
        const std::size_t k = rng.below(3);
        if (k == 0) return {{nan, 0, 0}, direction(), 0.0f, inf};
        if (k == 1) return {inside(), {-0.0f, 0.0f, -0.0f}, 0.0f, inf};
        return {inside(), direction(), 2.0f, 1.0f};
    }
    switch (i % 5) {
        case 0: return {inside(), direction(), 0.0f, inf};
        case 1: {
            const Vec3 o = inside(), target = vertex(t, rng.below(3));
            return {o, target == o ? Vec3{1, 0, 0} : target - o, 0.0f, inf};
        }
        case 2: {
            const std::size_t k = rng.below(3);
            const Vec3 a = vertex(t, k), e = vertex(t, (k + 1) % 3) - a;
            return {a - e * 0.5f, e == Vec3{} ? Vec3{0, 0, 1} : e, 0.0f, inf};
        }
        case 3: {
            Vec3 d{rng.below(2) ? -0.0f : 0.0f, rng.below(2) ? -0.0f : 0.0f, rng.below(2) ? -0.0f : 0.0f};
            d[static_cast<int>(rng.below(3))] = rng.below(2) ? -1.0f : 1.0f;
            return {inside(), d, 0.0f, inf};
        }
        default: {
            const auto& nodes = scene.tree().nodes;
            Vec3 o = inside(), d = direction();
            for (int tries = 0; tries < 16; ++tries) {
                const Node& n = nodes[rng.below(nodes.size())];
                if (n.is_leaf()) continue;
                o[n.axis()] = n.split();
                if (rng.below(2)) d[n.axis()] = rng.below(2) ? -0.0f : 0.0f;
                break;
            }
            return {o, d == Vec3{} ? Vec3{1, 0, 0} : d, 0.0f, inf};
        }
    }
}

// Checks the rays on `threads` threads, each a contiguous share, and merges the tallies
// in ray order (so the violations listed first are the same for any thread count). The
// checker is immutable once built and every ray gets its own oracle context, so the
// threads share nothing but a counter for the progress bar.
template <class List>
std::vector<verify::Tally> check_rays(const verify::Checker<List>& checker, const std::vector<Ray>& rays,
                                      std::size_t variant_count, std::size_t threads) {
    threads = std::max<std::size_t>(1, std::min(threads, rays.size()));
    std::vector<std::vector<verify::Tally>> shares(threads, std::vector<verify::Tally>(variant_count));
    std::atomic<std::size_t> done{0};
    std::vector<std::thread> workers;
    for (std::size_t w = 0; w < threads; ++w)
        workers.emplace_back([&, w] {
            for (std::size_t i = rays.size() * w / threads; i < rays.size() * (w + 1) / threads; ++i) {
                checker.check_ray_each(rays[i], shares[w]);
                done.fetch_add(1, std::memory_order_relaxed);
            }
        });
    {
        support::Progress progress("checking rays");
        while (done.load() < rays.size()) {
            progress.update(static_cast<double>(done.load()) / static_cast<double>(rays.size()));
            std::this_thread::sleep_for(std::chrono::milliseconds(50));
        }
        progress.update(1.0);
    }
    for (auto& worker : workers) worker.join();
    std::vector<verify::Tally> merged(variant_count);
    for (const auto& share : shares)
        for (std::size_t v = 0; v < variant_count; ++v) merged[v].add(share[v]);
    return merged;
}

// What the command line asked for.
struct Request {
    std::string mesh_arg;  // as given, for the reproducer; empty for the default scene
    std::size_t rays = 0;
    std::uint64_t seed = 0;
    std::size_t threads = 1;
    std::string variant;  // a name or "all"
    bool json = false;
};

struct Seconds {
    double build = 0, tree = 0, rays = 0;
};

void write_violations(JsonWriter& j, const verify::Tally& t) {
    for (const verify::Violation& v : t.violations)
        j.begin_object()
            .field("property", verify::property_name(v.property))
            .field("variant", v.variant)
            .field("detail", v.detail)
            .end_object();
}

// Every property the tally checked, as {"SC": n, ...}: `counts` is checked or violated.
void write_counts(JsonWriter& j, std::string_view key, const verify::Tally& t,
                  const std::array<std::uint64_t, verify::kPropertyCount>& counts) {
    j.key(key).begin_object();
    for (int p = 0; p < verify::kPropertyCount; ++p)
        if (t.checked[p]) j.field(verify::property_name(static_cast<verify::Property>(p)), counts[p]);
    j.end_object();
}

void write_json(std::ostream& out, const support::Mesh& mesh, const Request& request,
                const std::vector<std::string>& names, const verify::Tally& builder,
                const std::vector<verify::Tally>& per_variant, std::uint64_t violations, const Seconds& seconds) {
    using verify::Property;
    JsonWriter j(out);
    begin_document(j, "verify").field("mesh", mesh.name).field("triangles", mesh.triangles.size());
    j.field("rays", request.rays).field("seed", request.seed).field("threads", request.threads);
    j.key("builder").begin_object();
    j.field("rc_pairs", builder.checked[static_cast<int>(Property::RC)]);
    j.field("rc_violations", builder.violated[static_cast<int>(Property::RC)]);
    j.field("pr_refusals", builder.violated[static_cast<int>(Property::PR)]);
    j.end_object();
    j.key("variants").begin_array();
    for (std::size_t v = 0; v < names.size(); ++v) {
        const verify::Tally& t = per_variant[v];
        j.begin_object().field("name", names[v]).field("queries", t.checked[static_cast<int>(Property::T)]);
        write_counts(j, "checked", t, t.checked);
        write_counts(j, "violated", t, t.violated);
        j.end_object();
    }
    j.end_array();
    j.field("violations", violations);
    j.key("first_violations").begin_array();
    write_violations(j, builder);
    for (const verify::Tally& t : per_variant) write_violations(j, t);
    j.end_array();
    j.key("wall_seconds").begin_object();
    j.field("build_and_prepare", seconds.build).field("rc_and_pr", seconds.tree).field("rays", seconds.rays);
    j.end_object();
    j.end_object();
}

template <class List>
int verify_with(const support::Mesh& mesh, const Request& request) {
    const std::size_t ray_count = request.rays, threads = request.threads;
    const std::uint64_t seed = request.seed;
    const std::string& mesh_arg = request.mesh_arg;
    const std::string& variant_arg = request.variant;
    std::ostream& out = request.json ? std::cerr : std::cout;  // with --json, the text report goes to stderr
    using Clock = std::chrono::steady_clock;
    const auto since = [](Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); };
    const auto start = Clock::now();
    const verify::Checker<List> checker(mesh.triangles);
    if (!checker.built()) throw Failure(mesh.name + ": " + checker.build_error());
    const auto names = verify::Checker<List>::variant_names();
    out << "verify: " << mesh.name << ", " << count(mesh.triangles.size()) << " triangles, "
              << count(checker.scene().tree().nodes.size()) << " nodes, depth " << checker.scene().tree().depth
              << "; " << names.size() << " variant(s), " << count(ray_count) << " rays, seed " << seed << ", " << threads
              << " thread(s)\n";

    Seconds seconds;
    seconds.build = since(start);
    const auto tree_start = Clock::now();
    verify::Tally builder;
    {
        support::Progress progress("checking references (RC)");
        checker.check_tree(builder);
        progress.update(1.0);
    }
    seconds.tree = since(tree_start);
    const auto rays_start = Clock::now();
    std::vector<Ray> rays;  // made up front, in order, so a seed names the same rays for any thread count
    Random rng(seed);
    for (std::size_t i = 0; i < ray_count; ++i) rays.push_back(make_ray(i, rng, checker.scene()));
    const std::vector<verify::Tally> per_variant = check_rays(checker, rays, names.size(), threads);
    seconds.rays = since(rays_start);

    using verify::Property;
    const Property shown[] = {Property::SC, Property::PC, Property::D, Property::T, Property::AH, Property::BR};
    std::vector<std::string> headers{"variant", "queries"};
    for (const Property p : shown) headers.push_back(std::string(verify::property_name(p)) + " viol.");
    Table table(headers);
    std::uint64_t violations = builder.total_violations();
    for (std::size_t v = 0; v < names.size(); ++v) {
        const auto& t = per_variant[v];
        std::vector<std::string> row{names[v], count(t.checked[static_cast<int>(Property::T)])};
        for (const Property p : shown)
            row.push_back(t.checked[static_cast<int>(p)] ? count(t.violated[static_cast<int>(p)]) : "-");
        table.add_row(row);
        violations += t.total_violations();
    }
    table.print(out);
    out << "RC (builder): " << count(builder.checked[static_cast<int>(Property::RC)]) << " leaf/triangle pairs, "
              << count(builder.violated[static_cast<int>(Property::RC)]) << " violations; PR: "
              << count(builder.violated[static_cast<int>(Property::PR)]) << " refusals\n";
    out << "queries count closest-hit and any-hit runs of each ray (T is checked for both)\n"
              << "wall time: build and prepare " << fixed(seconds.build, 1) << " s, RC and PR " << fixed(seconds.tree, 1)
              << " s, rays " << fixed(seconds.rays, 1) << " s (" << fixed(1e3 * seconds.rays / ray_count, 2)
              << " ms per ray, all variants)\n";
    if (request.json) write_json(std::cout, mesh, request, names, builder, per_variant, violations, seconds);
    if (violations == 0) {
        out << "no violations\n";
        return kExitOk;
    }
    out << violations << " violation(s). Reproduce with: kdtrav verify "
              << (mesh_arg.empty() ? "" : mesh_arg + " ") << "--variant " << variant_arg << " --rays " << ray_count
              << " --seed " << seed << "\nFirst violations (rays as C++ initialisers, hexfloats):\n"
              << builder.summary();
    for (const auto& t : per_variant)
        for (const auto& v : t.violations)
            out << "[" << verify::property_name(v.property) << "] " << v.variant << ": " << v.detail << "\n";
    return kExitFailure;
}

}  // namespace
#endif

int cmd_verify(const std::vector<std::string>& args) {
    const CommandSpec spec{
        "verify",
        {"MESH"},
        0,
        "Check every variant against the robustness contract with the exact oracle on a mesh.",
        {{"--variant", "", "NAME|all", "variant to check (default: all)"},
         {"--rays", "", "N", "number of rays (default 2000)"},
         {"--seed", "", "S", "seed of the ray generator (default 1)"},
         {"--threads", "", "N", "threads checking rays (default: one per core); the result does not depend on it"},
         json_option()},
        "Rays: uniform, through vertices, along edges, axis-aligned with signed zeros, from split planes,\n"
        "and every 64th ray malformed (NaN, zero direction, tmin > tmax).\n"
        "Properties (docs/verification.md): SC segment coverage, RC reference completeness, PC primitive\n"
        "coverage, D agreement with brute force, T termination, AH any-hit consistency, BR bad rays.\n"
        "MESH is a PLY or OBJ file; without it the built-in default scene is used. Exit status 1 on any\n"
        "violation, with a reproducer."};
    const ParsedArgs parsed = parse_args(spec, args);
    if (parsed.help) {
        print_help(spec, std::cout);
        return kExitOk;
    }
#if KDTRAV_HAVE_VERIFY
    Request request;
    request.mesh_arg = parsed.positionals.empty() ? "" : parsed.positionals[0];
    request.rays = parsed.integer("--rays", 2000, 1, 100000000);
    request.seed = parsed.integer("--seed", 1, 0, ~std::uint64_t{0});
    request.variant = parsed.string_or("--variant", "all");
    request.threads = parsed.integer("--threads", std::max(1u, std::thread::hardware_concurrency()), 1, 256);
    request.json = wants_json(parsed);
    const support::Mesh mesh = load_input_mesh(request.mesh_arg);
    if (request.variant == "all") return verify_with<Variants>(mesh, request);
    int status = kExitOk;
    if (!with_variant(request.variant, [&]<class V>() { status = verify_with<VariantList<V>>(mesh, request); }))
        throw UsageError("--variant: no variant named '" + request.variant + "' (see kdtrav variants)");
    return status;
#else
    std::cerr << "kdtrav verify: this kdtrav was built without the exact oracle (verify/, which needs CGAL and "
                 "Boost). To build it:\n"
                 "  scripts/install_deps.sh verify && cmake --preset release -DKDTRAV_VERIFY=ON && "
                 "cmake --build --preset release --target kdtrav_tool\n";
    return kExitFailure;
#endif
}

}  // namespace kdtrav::tool
