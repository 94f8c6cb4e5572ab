// SPDX-License-Identifier: Apache-2.0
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
#include <memory>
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
#include "testkit/rays.hpp"
#endif

namespace kdtrav::tool {

#if KDTRAV_HAVE_VERIFY
namespace {

// The adversarial ray mix, one kind after another (the test kit's generators): random,
// through a vertex or an edge midpoint, along an edge, axis-aligned (signed zeros), from
// a split plane (half of them inside it); every 64th ray is made malformed and must miss.
std::vector<Ray> verification_rays(const support::BuiltScene& scene, std::size_t count, std::uint64_t seed) {
    testkit::Rng rng(seed);
    const TreeView& tree = scene.tree();
    const std::span<const Triangle> triangles = scene.triangles;
    const std::size_t per_kind = count / 5 + 1;
    const std::vector<Ray> kinds[5] = {
        testkit::random_rays(rng, tree.bounds, per_kind),
        testkit::vertex_rays(rng, tree.bounds, triangles, per_kind),
        testkit::edge_rays(rng, triangles, per_kind),
        testkit::axis_aligned_rays(rng, tree.bounds, triangles, per_kind),
        testkit::split_plane_rays(rng, tree, per_kind),
    };
    std::vector<Ray> rays;
    for (std::size_t i = 0; i < count; ++i) {
        const Ray& r = kinds[i % 5][i / 5];
        rays.push_back(i % 64 == 63 ? testkit::malformed(r, i / 64) : r);
    }
    return rays;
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

// A mesh is built by the checker (with the default configuration); a tree image's tree
// is checked as it lies, the tree firmware would trace.
template <class List>
std::unique_ptr<verify::Checker<List>> make_checker(Input& input) {
    if (input.from_image()) return std::make_unique<verify::Checker<List>>(std::move(input.scene));
    return std::make_unique<verify::Checker<List>>(input.mesh.triangles);
}

template <class List>
int verify_with(Input& input, const Request& request) {
    const support::Mesh& mesh = input.mesh;
    const std::size_t ray_count = request.rays, threads = request.threads;
    const std::uint64_t seed = request.seed;
    const std::string& mesh_arg = request.mesh_arg;
    const std::string& variant_arg = request.variant;
    std::ostream& out = request.json ? std::cerr : std::cout;  // with --json, the text report goes to stderr
    using Clock = std::chrono::steady_clock;
    const auto since = [](Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); };
    const auto start = Clock::now();
    const std::unique_ptr<verify::Checker<List>> checked = make_checker<List>(input);
    const verify::Checker<List>& checker = *checked;
    if (!checker.built()) throw Failure(mesh.name + ": " + checker.build_error());
    const auto names = verify::Checker<List>::variant_names();
    out << "verify: " << mesh.name << ", " << count(mesh.triangles.size()) << " triangles, "
        << count(checker.scene().tree().nodes.size()) << " nodes, depth " << checker.scene().tree().depth << "; "
        << names.size() << " variant(s), " << count(ray_count) << " rays, seed " << seed << ", " << threads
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
    // Made up front, in order, so a seed names the same rays for any thread count.
    const std::vector<Ray> rays = verification_rays(checker.scene(), ray_count, seed);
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
        << count(builder.violated[static_cast<int>(Property::RC)])
        << " violations; PR: " << count(builder.violated[static_cast<int>(Property::PR)]) << " refusals\n";
    out << "queries count closest-hit and any-hit runs of each ray (T is checked for both)\n"
        << "wall time: build and prepare " << fixed(seconds.build, 1) << " s, RC and PR " << fixed(seconds.tree, 1)
        << " s, rays " << fixed(seconds.rays, 1) << " s (" << fixed(1e3 * seconds.rays / ray_count, 2)
        << " ms per ray, all variants)\n";
    if (request.json) write_json(std::cout, mesh, request, names, builder, per_variant, violations, seconds);
    if (violations == 0) {
        out << "no violations\n";
        return kExitOk;
    }
    out << violations << " violation(s). Reproduce with: kdtrav verify " << (mesh_arg.empty() ? "" : mesh_arg + " ")
        << "--variant " << variant_arg << " --rays " << ray_count << " --seed " << seed
        << "\nFirst violations (rays as C++ initialisers, hexfloats):\n"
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
        "Rays: random, through vertices and edge midpoints, along edges, axis-aligned with signed zeros,\n"
        "from split planes, and every 64th ray malformed (NaN and infinite components, zero directions,\n"
        "bad intervals).\n"
        "Properties (docs/verification.md): SC segment coverage, RC reference completeness, PC primitive\n"
        "coverage, D agreement with brute force, T termination, AH any-hit consistency, BR bad rays.\n"
        "MESH is a PLY, OBJ or STL file, or a tree image (kdtrav export), whose tree is checked as it lies;\n"
        "without it the built-in default scene is used. Exit status 1 on any\n"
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
    Input input;
    if (is_image_file(request.mesh_arg))
        input = load_input(request.mesh_arg, {}, false);
    else
        input.mesh = load_input_mesh(request.mesh_arg);
    if (request.variant == "all") return verify_with<Variants>(input, request);
    int status = kExitOk;
    if (!with_variant(request.variant, [&]<class V>() { status = verify_with<VariantList<V>>(input, request); }))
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
