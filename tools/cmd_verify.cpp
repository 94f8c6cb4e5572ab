// SPDX-License-Identifier: Apache-2.0
// kdtrav verify: random and adversarial rays on a real mesh, every answer judged by the
// exact oracle against the robustness contract (docs/verification.md).
#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <string>
#include <thread>
#include <tuple>
#include <utility>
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
#include "testkit/broken_variants.hpp"
#include "testkit/rays.hpp"
#include "verify_result.hpp"
#endif

namespace kdtrav::tool {

#if KDTRAV_HAVE_VERIFY
namespace {

// The generator's block: ray i is ray i % kRayBlock of block i / kRayBlock, and a block
// is a pure function of (seed, block index), so a shard makes only the blocks its rays
// lie in, whatever the run's size. A multiple of 5 (the kinds) and of 64 (malformed rays).
constexpr std::uint64_t kRayBlock = 5120;
// Rays a worker thread takes at a time: a divisor of kRayBlock, small enough to share
// even a one-block run between threads.
constexpr std::uint64_t kRayChunk = 128;

// The seed of a block's generator: distinct for the 2^32 blocks of one --seed (the test
// kit's Rng seeds its engine with any value below 2^32 as it is).
std::uint64_t block_seed(std::uint64_t seed, std::uint64_t block) {
    std::uint64_t z = seed + 0x9e3779b97f4a7c15ull;  // splitmix64's finaliser
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    z ^= z >> 31;
    return static_cast<std::uint32_t>(z + block);
}

// The scene's ray generator: the scene and the cells of its tree's inner nodes (the
// origins of split-plane rays), computed once rather than for every block: on the dragon
// that pass over three million nodes cost more than checking the block's rays.
struct RaySource {
    explicit RaySource(const support::BuiltScene& s) : scene(s), inner(testkit::inner_cells(s.tree())) {}
    const support::BuiltScene& scene;
    const std::vector<testkit::NodeCell> inner;
};

// The adversarial ray mix of one block, one kind after another (the test kit's
// generators): random, through a vertex or an edge midpoint, along an edge,
// axis-aligned (signed zeros), from a split plane (half of them inside it); every 64th
// ray of the run is made malformed and must miss.
std::vector<Ray> block_rays(const RaySource& source, std::uint64_t seed, std::uint64_t block) {
    testkit::Rng rng(block_seed(seed, block));
    const TreeView& tree = source.scene.tree();
    const std::span<const Triangle> triangles = source.scene.triangles;
    const std::size_t per_kind = kRayBlock / 5;
    const std::vector<Ray> kinds[5] = {
        testkit::random_rays(rng, tree.bounds, per_kind),
        testkit::vertex_rays(rng, tree.bounds, triangles, per_kind),
        testkit::edge_rays(rng, triangles, per_kind),
        testkit::axis_aligned_rays(rng, tree.bounds, triangles, per_kind),
        testkit::split_plane_rays(rng, tree, source.inner, per_kind),
    };
    std::vector<Ray> rays;
    rays.reserve(kRayBlock);
    for (std::uint64_t k = 0; k < kRayBlock; ++k) {
        const std::uint64_t i = block * kRayBlock + k;
        const Ray& r = kinds[k % 5][k / 5];
        rays.push_back(i % 64 == 63 ? testkit::malformed(r, i / 64) : r);
    }
    return rays;
}

// Checks rays [first, end) on `threads` threads, which take chunks of kRayChunk rays in
// turn; each thread keeps the block it generated last. Every sum of Counts is
// order-independent, so the result does not depend on the thread count. The checker is
// immutable once built and every ray gets its own oracle context, so the threads share
// nothing but the chunk counter and a counter for the progress bar.
template <class List>
std::vector<Counts> check_rays(const verify::Checker<List>& checker, const RaySource& source, std::uint64_t seed,
                               std::uint64_t first, std::uint64_t end, std::size_t variant_count, std::size_t threads) {
    const std::uint64_t first_chunk = first / kRayChunk, chunks = (end + kRayChunk - 1) / kRayChunk - first_chunk;
    threads = static_cast<std::size_t>(std::max<std::uint64_t>(1, std::min<std::uint64_t>(threads, chunks)));
    std::vector<std::vector<Counts>> shares(threads, std::vector<Counts>(variant_count));
    std::atomic<std::uint64_t> next_chunk{0}, done{0};
    std::vector<std::thread> workers;
    for (std::size_t w = 0; w < threads; ++w)
        workers.emplace_back([&, w] {
            std::uint64_t cached = kNoRay;
            std::vector<Ray> rays;
            for (std::uint64_t c; (c = next_chunk.fetch_add(1)) < chunks;) {
                const std::uint64_t from = std::max(first, (first_chunk + c) * kRayChunk);
                const std::uint64_t to = std::min(end, (first_chunk + c + 1) * kRayChunk);
                if (from / kRayBlock != cached) {
                    cached = from / kRayBlock;
                    rays = block_rays(source, seed, cached);
                }
                for (std::uint64_t i = from; i < to; ++i) {
                    std::vector<verify::Tally> per_variant(variant_count);
                    checker.check_ray_each(rays[i - cached * kRayBlock], per_variant);
                    for (std::size_t v = 0; v < variant_count; ++v) shares[w][v].add_ray(i, per_variant[v]);
                    done.fetch_add(1, std::memory_order_relaxed);
                }
            }
        });
    {
        support::Progress progress("checking rays");
        const double total = static_cast<double>(end - first);
        while (done.load() < end - first) {
            progress.update(static_cast<double>(done.load()) / total);
            std::this_thread::sleep_for(std::chrono::milliseconds(50));
        }
        progress.update(1.0);
    }
    for (auto& worker : workers) worker.join();
    std::vector<Counts> merged(variant_count);
    for (const auto& share : shares)
        for (std::size_t v = 0; v < variant_count; ++v) merged[v].add(share[v]);
    return merged;
}

// What the command line asked for.
struct Request {
    std::string mesh_arg;  // as given, for the reproducer; empty for the default scene
    std::uint64_t rays = 0, seed = 0;
    std::size_t threads = 1;
    std::string variant;  // a name or "all"
    std::uint64_t shard_index = 1, shard_count = 1;
    std::uint64_t single_ray = kNoRay;  // --ray
    std::string output;                 // -o
    bool json = false;
};

// The run's identity: what the rays and the judgement depend on.
Identity identity_of(const RaySource& source, const support::Mesh& mesh, const Request& request,
                     std::vector<std::string> names) {
    const support::BuiltScene& scene = source.scene;
    const TreeView& tree = scene.tree();
    Identity id;
    id.tool_version = kToolVersion;
    id.mesh_digest = digest_hex(fnv1a(scene.triangles.data(), scene.triangles.size() * sizeof(Triangle)));
    std::uint64_t h = fnv1a(tree.nodes.data(), tree.nodes.size_bytes());
    h = fnv1a(tree.references.data(), tree.references.size_bytes(), h);
    h = fnv1a(&tree.bounds, sizeof tree.bounds, h);
    id.tree_digest = digest_hex(fnv1a(&tree.depth, sizeof tree.depth, h));
    const std::vector<Ray> block0 = block_rays(source, request.seed, 0);
    id.rays_digest = digest_hex(fnv1a(block0.data(), block0.size() * sizeof(Ray)));
    id.triangles = scene.triangles.size();
    id.nodes = tree.nodes.size();
    id.depth = tree.depth;
    id.rays = request.rays;
    id.seed = request.seed;
    id.ray_block = kRayBlock;
    id.variant = request.variant;
    id.variants = std::move(names);
    id.mesh = mesh.name;
    id.mesh_arg = request.mesh_arg;
    return id;
}

// Writes the result file whole or not at all: a job killed while writing leaves no file
// that --merge could take for a shard.
void write_result_file(const std::string& path, const Result& result) {
    const std::string partial = path + ".partial";
    {
        std::ofstream out(partial, std::ios::binary | std::ios::trunc);
        if (!out) throw Failure(path + ": cannot write: " + std::strerror(errno));
        write_result_json(out, result);
        out.flush();
        if (!out) throw Failure(path + ": cannot write: " + std::strerror(errno));
    }
    if (std::rename(partial.c_str(), path.c_str()) != 0)
        throw Failure(path + ": cannot write: " + std::strerror(errno));
}

// A mesh is built by the checker (with the default configuration); a tree image's tree
// is checked as it lies, the tree firmware would trace.
template <class List>
std::unique_ptr<verify::Checker<List>> make_checker(Input& input) {
    if (input.from_image()) return std::make_unique<verify::Checker<List>>(std::move(input.scene));
    return std::make_unique<verify::Checker<List>>(input.mesh.triangles);
}

// `selection`: the variants of List to check, all when empty.
template <class List>
int verify_with(Input& input, const Request& request, const std::vector<std::string>& selection = {}) {
    std::ostream& out = request.json ? std::cerr : std::cout;  // with --json, the text report goes to stderr
    using Clock = std::chrono::steady_clock;
    const auto since = [](Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); };
    const auto start = Clock::now();
    const std::unique_ptr<verify::Checker<List>> checked = make_checker<List>(input);
    if (!selection.empty())
        if (const std::string unknown = checked->select(selection); !unknown.empty())
            throw UsageError("--variant: no variant named '" + unknown + "' (see kdtrav variants)");
    const verify::Checker<List>& checker = *checked;
    if (!checker.built()) throw Failure(input.mesh.name + ": " + checker.build_error());

    const RaySource source(checker.scene());
    Result result;
    result.identity = identity_of(source, input.mesh, request, checker.selected_names());
    result.single_ray = request.single_ray != kNoRay;
    result.shard = result.single_ray ? Shard{1, 1, request.single_ray, request.single_ray + 1}
                                     : shard_of(request.rays, request.shard_index, request.shard_count);
    result.threads = request.threads;
    result.shards_merged = 1;
    print_header(out, result);
    result.build_seconds = since(start);

    const auto tree_start = Clock::now();
    result.builder_checked = result.shard.index == 1;  // RC and PR: once per run
    if (result.builder_checked) {
        support::Progress progress("checking references (RC)");
        verify::Tally builder;
        checker.check_tree(builder);
        result.builder.add_ray(kNoRay, builder);
        progress.update(1.0);
    }
    result.tree_seconds = since(tree_start);
    const auto rays_start = Clock::now();
    result.variants = check_rays(checker, source, request.seed, result.shard.first_ray, result.shard.end_ray,
                                 result.identity.variants.size(), request.threads);
    result.ray_seconds = since(rays_start);

    print_report(out, result);
    if (request.json) write_result_json(std::cout, result);
    if (!request.output.empty()) write_result_file(request.output, result);
    return result.violations() == 0 ? kExitOk : kExitFailure;
}

// --merge FILES...: the unsharded run's report from its shards' result files.
int merge(const std::vector<std::string>& args) {
    const std::vector<std::string> names(std::max<std::size_t>(1, args.size()), "FILE");
    const CommandSpec spec{"verify --merge", names, 1, "", {{"--merge", "", "", ""}, json_option()}, ""};
    const ParsedArgs parsed = parse_args(spec, args);
    const Result merged = merge_result_files(parsed.positionals);
    std::ostream& out = text_stream(parsed);
    print_header(out, merged);
    print_report(out, merged);
    if (wants_json(parsed)) write_result_json(std::cout, merged);
    return merged.violations() == 0 ? kExitOk : kExitFailure;
}

// The test kit's broken variants (docs/verification.md, "Teeth") by name: what a
// violation looks like, and how it is reproduced, on any mesh.
template <class F, class... Vs>
bool with_broken(std::string_view name, F& f, VariantList<Vs...>) {
    bool found = false;
    ((!found && name == Vs::name ? (found = true, f.template operator()<Vs>()) : void()), ...);
    return found;
}
template <class F>
bool with_broken_variant(std::string_view name, F& f) {
    return with_broken(name, f, testkit::teeth::BrokenVariants{});
}

// "I/N" with 1 <= I <= N.
std::pair<std::uint64_t, std::uint64_t> parse_shard(const std::string& text) {
    const std::size_t slash = text.find('/');
    const std::string bad = "--shard: '" + text + "' is not I/N with 1 <= I <= N <= 1000000";
    if (slash == std::string::npos) throw UsageError(bad);
    try {
        const std::uint64_t n = parse_unsigned(std::string_view(text).substr(slash + 1), "--shard", 1, 1000000);
        return {parse_unsigned(std::string_view(text).substr(0, slash), "--shard", 1, n), n};
    } catch (const UsageError&) {
        throw UsageError(bad);
    }
}

}  // namespace
#endif

int cmd_verify(const std::vector<std::string>& args) {
    const CommandSpec spec{
        "verify",
        {"MESH"},
        0,
        "Check every variant against the robustness contract with the exact oracle on a mesh.",
        {{"--variant", "", "NAME[,NAME...]|all",
          "variants to check (default: all), or a broken one of the test kit (broken-early-exit, ...)"},
         {"--rays", "", "N", "number of rays (default 2000)"},
         {"--seed", "", "S", "seed of the ray generator (default 1)"},
         {"--threads", "", "N", "threads checking rays (default: one per core); the result does not depend on it"},
         {"--shard", "", "I/N", "check shard I of N: a contiguous 1/N of the rays (RC and PR in shard 1)"},
         {"--out", "-o", "FILE.json", "write the result (the --json document) to FILE.json, for --merge"},
         {"--merge", "", "", "kdtrav verify --merge FILE.json...: the report of the run the shard files make up"},
         {"--ray", "", "INDEX", "check ray INDEX of the seed's rays alone (the reproducer of a violation)"},
         json_option()},
        "Rays: random, through vertices and edge midpoints, along edges, axis-aligned with signed zeros,\n"
        "from split planes, and every 64th ray malformed (NaN and infinite components, zero directions,\n"
        "bad intervals). Ray i depends on the seed and i alone: a run of N rays is the union of its\n"
        "shards, and --seed S --ray I checks alone the ray I of every run with seed S.\n"
        "Properties (docs/verification.md): SC segment coverage, RC reference completeness, PC primitive\n"
        "coverage, D agreement with brute force, T termination, AH any-hit consistency, BR bad rays.\n"
        "MESH is a PLY, OBJ or STL file, or a tree image (kdtrav export), whose tree is checked as it lies;\n"
        "without it the built-in default scene is used. Exit status 1 on any violation, with a reproducer\n"
        "(the result file is written all the same). --merge refuses files that are not one complete set of\n"
        "shards of one run (same tool version, mesh, tree, rays, seed and variants), naming the file."};
    if (std::find(args.begin(), args.end(), "--merge") != args.end()) {
#if KDTRAV_HAVE_VERIFY
        return merge(args);
#endif
    }
    const ParsedArgs parsed = parse_args(spec, args);
    if (parsed.help) {
        print_help(spec, std::cout);
        return kExitOk;
    }
#if KDTRAV_HAVE_VERIFY
    Request request;
    request.mesh_arg = parsed.positionals.empty() ? "" : parsed.positionals[0];
    constexpr std::uint64_t kMaxRays = 10'000'000'000'000;  // 2^31 blocks of the generator
    request.rays = parsed.integer("--rays", 2000, 1, kMaxRays);
    request.seed = parsed.integer("--seed", 1, 0, ~std::uint64_t{0});
    request.variant = parsed.string_or("--variant", "all");
    request.threads = parsed.integer("--threads", std::max(1u, std::thread::hardware_concurrency()), 1, 256);
    request.json = wants_json(parsed);
    request.output = parsed.string_or("--out", "");
    if (const std::string* shard = parsed.find("--shard")) {
        std::tie(request.shard_index, request.shard_count) = parse_shard(*shard);
        if (request.shard_count > request.rays)
            throw UsageError("--shard: " + std::to_string(request.shard_count) + " shards of " +
                             std::to_string(request.rays) + " rays (--rays) would leave some empty");
    }
    if (parsed.find("--ray")) {
        for (const char* other : {"--rays", "--shard", "--out"})
            if (parsed.find(other)) throw UsageError(std::string("--ray checks one ray: it takes no ") + other);
        request.single_ray = parsed.integer("--ray", 0, 0, kMaxRays - 1);
        request.rays = request.single_ray + 1;
        request.threads = 1;
    }
    Input input;
    if (is_image_file(request.mesh_arg))
        input = load_input(request.mesh_arg, {}, false);
    else
        input.mesh = load_input_mesh(request.mesh_arg);
    if (request.variant == "all") return verify_with<Variants>(input, request);
    if (request.variant.find(',') != std::string::npos) {
        std::vector<std::string> names;
        for (std::size_t from = 0; from <= request.variant.size();) {
            const std::size_t comma = std::min(request.variant.find(',', from), request.variant.size());
            names.push_back(request.variant.substr(from, comma - from));
            from = comma + 1;
        }
        return verify_with<Variants>(input, request, names);
    }
    int status = kExitOk;
    const auto run = [&]<class V>() { status = verify_with<VariantList<V>>(input, request); };
    if (!with_variant(request.variant, run) && !with_broken_variant(request.variant, run))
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
