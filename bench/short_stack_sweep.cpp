// SPDX-License-Identifier: Apache-2.0
// short_stack_sweep: measures Horn et al.'s claim that "the algorithm with short stack
// visits fewer than 3% more nodes than the one with unlimited stack" (Horn, Sugerman,
// Houston, Hanrahan, "Interactive k-D Tree GPU Raytracing", I3D 2007, section 4.2, as
// quoted by the survey, section 5.4).
//
// For every scene and ray set it traces closest-hit queries with recursive-direction
// (the unlimited stack) and with ShortStackPushdownT<N> and ShortStackRestartT<N> for
// N = 1..8 (variants/short_stack.hpp), plus the stackless ends of the family, sequential
// (kd-restart) and pushdown (kd-push-down), and compares TraversalStats::steps() =
// inner nodes + leaves, the nodes a traversal enters, restart walks included. Steps are
// counts, not times, so the machine's load does not enter them.
//
// Every variant of the family visits the same leaves with the same intervals as the
// recursive traversal (docs/variants/stackless.md, section 1), so the hits are compared
// bit for bit as a check; any difference is reported.
//
// Usage:
//   short_stack_sweep [--csv FILE]
//       --scene LABEL MESH|@default --rays LABEL RAYS.bin [--rays LABEL RAYS.bin ...]
//       [--scene ...]
// Prints markdown tables on stdout; --csv writes the counts, one row per scene, ray set
// and variant, which bench/plot_short_stack.sh turns into docs/short_stack.png.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "default_scene.hpp"
#include "kdtrav/kdtrav.hpp"
#include "mesh.hpp"
#include "ray_file.hpp"
#include "scene.hpp"

namespace kdtrav::bench {
namespace {

constexpr std::uint32_t kMaxN = 8;

struct Count {
    std::uint64_t steps = 0;
    std::uint64_t restarts = 0;
    std::size_t differ = 0;  // rays whose hit differs from recursive-direction's (t bits, prim)
};

// One scene and ray set: the reference and every variant's counts.
struct Row {
    std::string scene, rays;
    std::size_t ray_count = 0;
    Count recursive, sequential, pushdown;
    Count pushdown_n[kMaxN], restart_n[kMaxN];  // index N - 1
};

// Traces every ray with V, summing steps and restarts; compares hits with reference
// (or fills it when empty).
template <class V>
Count count_steps(const support::BuiltScene& scene, std::span<const Ray> rays, std::vector<Hit>& reference) {
    const support::PreparedVariant<V> prepared(scene.tree());
    if (prepared.status != Status::ok) {
        std::cerr << "short_stack_sweep: " << V::name << " cannot be prepared: " << status_name(prepared.status)
                  << "\n";
        std::exit(1);
    }
    const bool fill = reference.empty();
    if (fill) reference.resize(rays.size());
    Count c;
    for (std::size_t i = 0; i < rays.size(); ++i) {
        TraversalStats s;
        const Hit h = kdtrav::trace<V, Query::closest_hit>(prepared.data, scene.triangles, rays[i], s);
        c.steps += s.steps();
        c.restarts += s.restarts;
        if (fill)
            reference[i] = h;
        else
            c.differ += std::bit_cast<std::uint32_t>(h.t) != std::bit_cast<std::uint32_t>(reference[i].t) ||
                        h.prim != reference[i].prim;
    }
    return c;
}

template <std::uint32_t... Ns>
void sweep_n(const support::BuiltScene& scene, std::span<const Ray> rays, std::vector<Hit>& reference, Row& row,
             std::integer_sequence<std::uint32_t, Ns...>) {
    ((row.pushdown_n[Ns] = count_steps<ShortStackPushdownT<Ns + 1>>(scene, rays, reference),
      row.restart_n[Ns] = count_steps<ShortStackRestartT<Ns + 1>>(scene, rays, reference)),
     ...);
}

Row measure(const std::string& scene_label, const support::BuiltScene& scene, const std::string& rays_label,
            std::span<const Ray> rays) {
    Row row{scene_label, rays_label, rays.size(), {}, {}, {}, {}, {}};
    std::vector<Hit> reference;
    row.recursive = count_steps<RecursiveDirection>(scene, rays, reference);
    row.sequential = count_steps<Sequential>(scene, rays, reference);
    row.pushdown = count_steps<Pushdown>(scene, rays, reference);
    sweep_n(scene, rays, reference, row, std::make_integer_sequence<std::uint32_t, kMaxN>{});
    return row;
}

double ratio(const Count& c, const Row& row) {
    return static_cast<double>(c.steps) / static_cast<double>(row.recursive.steps);
}

std::string fixed(double v, int decimals) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%.*f", decimals, v);
    return buffer;
}

// "+2.50%" for a ratio of 1.025 (snprintf's "%+" sign; avoids GCC 12's -Wrestrict false
// positive on `const char* + std::string`).
std::string percent_more(double r) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%+.2f%%", 100.0 * (r - 1.0));
    return buffer;
}

void print_markdown(std::ostream& out, const std::vector<Row>& rows) {
    auto header = [&](const char* first) {
        out << "| scene | rays | " << first;
        for (std::uint32_t n = 1; n <= kMaxN; ++n) out << " | N=" << n;
        out << " |\n|---|---|---:";
        for (std::uint32_t n = 1; n <= kMaxN; ++n) out << "|---:";
        out << "|\n";
    };
    out << "Extra steps (inner nodes + leaves, restart walks included) over recursive-direction, "
           "short stack with push-down (ShortStackPushdownT<N>):\n\n";
    header("recursive steps/ray");
    for (const Row& r : rows) {
        out << "| " << r.scene << " | " << r.rays << " | " << fixed(double(r.recursive.steps) / r.ray_count, 2);
        for (const Count& c : r.pushdown_n) out << " | " << percent_more(ratio(c, r));
        out << " |\n";
    }
    out << "\nShort stack with restart from the root (ShortStackRestartT<N>):\n\n";
    header("recursive steps/ray");
    for (const Row& r : rows) {
        out << "| " << r.scene << " | " << r.rays << " | " << fixed(double(r.recursive.steps) / r.ray_count, 2);
        for (const Count& c : r.restart_n) out << " | " << percent_more(ratio(c, r));
        out << " |\n";
    }
    out << "\nRestarts per ray, short stack with push-down:\n\n";
    header("pushdown (no stack)");
    for (const Row& r : rows) {
        out << "| " << r.scene << " | " << r.rays << " | " << fixed(double(r.pushdown.restarts) / r.ray_count, 3);
        for (const Count& c : r.pushdown_n) out << " | " << fixed(double(c.restarts) / r.ray_count, 3);
        out << " |\n";
    }
    out << "\nThe stackless ends of the family (one pending slot, relocated by a walk after every leaf):\n\n"
           "| scene | rays | rays traced | sequential (kd-restart) | pushdown (kd-push-down) |\n"
           "|---|---|---:|---:|---:|\n";
    for (const Row& r : rows)
        out << "| " << r.scene << " | " << r.rays << " | " << r.ray_count << " | "
            << percent_more(ratio(r.sequential, r)) << " | " << percent_more(ratio(r.pushdown, r)) << " |\n";
    std::size_t differ = 0;
    for (const Row& r : rows) {
        differ += r.sequential.differ + r.pushdown.differ;
        for (std::uint32_t i = 0; i < kMaxN; ++i) differ += r.pushdown_n[i].differ + r.restart_n[i].differ;
    }
    out << "\nHits compared with recursive-direction (t bits and prim) for every variant and ray: " << differ
        << " differ.\n";
}

// extra_steps_percent is the figure the plot draws (steps over recursive-direction's,
// same scene and rays), so the plotting script needs no arithmetic across rows.
bool write_csv(const std::string& path, const std::vector<Row>& rows) {
    std::ofstream f(path);
    f << "scene,rays,ray_count,variant,n,steps,restarts,hits_differ,extra_steps_percent\n";
    auto line = [&](const Row& r, const char* variant, int n, const Count& c) {
        f << r.scene << "," << r.rays << "," << r.ray_count << "," << variant << "," << n << "," << c.steps << ","
          << c.restarts << "," << c.differ << "," << fixed(100.0 * (ratio(c, r) - 1.0), 4) << "\n";
    };
    for (const Row& r : rows) {
        line(r, "recursive-direction", 0, r.recursive);
        line(r, "sequential", 0, r.sequential);
        line(r, "pushdown", 0, r.pushdown);
        // Each variant's N = 1..8 on adjacent rows: a plotted curve is one run of rows.
        for (std::uint32_t i = 0; i < kMaxN; ++i)
            line(r, "short-stack-pushdown", static_cast<int>(i + 1), r.pushdown_n[i]);
        for (std::uint32_t i = 0; i < kMaxN; ++i)
            line(r, "short-stack-restart", static_cast<int>(i + 1), r.restart_n[i]);
    }
    f.close();
    if (!f) std::cerr << "short_stack_sweep: cannot write " << path << "\n";
    return static_cast<bool>(f);
}

[[noreturn]] void usage(const char* why) {
    std::cerr << "short_stack_sweep: " << why
              << "\nusage: short_stack_sweep [--csv FILE] --scene LABEL MESH|@default "
                 "--rays LABEL RAYS.bin [--rays LABEL RAYS.bin ...] [--scene ...]\n";
    std::exit(2);
}

support::Mesh load(const std::string& path) {
    support::MeshLoadResult loaded = support::load_mesh_or_default(path);
    if (!loaded.ok) {
        std::cerr << "short_stack_sweep: " << loaded.error.message << "\n";
        std::exit(1);
    }
    return std::move(loaded.mesh);
}

int run(int argc, char** argv) {
    std::string csv;
    std::vector<Row> rows;
    support::BuiltScene scene;
    std::string scene_label;
    bool have_scene = false;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        auto next = [&]() -> std::string {
            if (i + 1 >= argc) usage(("missing value after " + a).c_str());
            return argv[++i];
        };
        if (a == "--csv") {
            csv = next();
        } else if (a == "--scene") {
            scene_label = next();
            const std::string path = next();
            std::string error;
            if (!support::build_scene(load(path).triangles, BuildConfig{}, scene, error)) {
                std::cerr << "short_stack_sweep: " << path << ": " << error << "\n";
                return 1;
            }
            have_scene = true;
            std::cerr << scene_label << ": " << scene.triangles.size() << " triangles, " << scene.tree().nodes.size()
                      << " nodes, depth " << scene.tree().depth << "\n";
        } else if (a == "--rays") {
            if (!have_scene) usage("--rays before any --scene");
            const std::string label = next();
            const std::string path = next();
            std::vector<Ray> rays;
            std::string error;
            if (!support::read_rays(path, rays, error)) {
                std::cerr << "short_stack_sweep: " << error << "\n";
                return 1;
            }
            std::cerr << "  " << label << ": " << rays.size() << " rays\n";
            rows.push_back(measure(scene_label, scene, label, rays));
        } else {
            usage(("unknown argument " + a).c_str());
        }
    }
    if (rows.empty()) usage("nothing to measure");
    print_markdown(std::cout, rows);
    return csv.empty() || write_csv(csv, rows) ? 0 : 1;
}

}  // namespace
}  // namespace kdtrav::bench

int main(int argc, char** argv) { return kdtrav::bench::run(argc, argv); }
