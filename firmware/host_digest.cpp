// SPDX-License-Identifier: Apache-2.0
// The host half of the determinism check (docs/contract.md, determinism; docs/firmware.md): runs the scene,
// build and rays of target_cases.hpp on the build machine, prints the digests, and with
// `--header FILE` writes them as the golden_digest.hpp the target image is compiled
// with. The target then recomputes everything on the Cortex-M and requires equal bits.
//
//   host_digest                  print the digests; exit 1 if a variant disagrees
//                                with the brute-force reference on the host
//   host_digest --header FILE    also write them; a disagreement is only reported, since
//                                the golden digests record what the host computed and
//                                the target test then reports the disagreement itself
//
// Either way the exit status is 1 if the scene cannot be built or FILE not written.
#include <cinttypes>
#include <cstdio>
#include <cstring>

#include "target_cases.hpp"

namespace {

alignas(16) std::byte g_arena[fw::kArenaBytes];
alignas(16) std::byte g_aux[fw::kAuxBytes];
fw::Triangle g_tris[fw::kMaxTriangles];
fw::Ray g_rays[fw::kMaxRays];

struct Result {
    std::size_t triangle_count = 0, ray_count = 0, required = 0;
    std::uint64_t scene = 0, tree = 0, rays = 0, reference = 0;
    kdtrav::BuildResult built;
    fw::VariantRun runs[kdtrav::Variants::size];
    std::size_t mismatches[kdtrav::Variants::size] = {};
};

// False if there is nothing to digest (scene or build failed); agreement goes to `agree`.
bool compute(Result& r, bool& agree) {
    r.triangle_count = fw::make_scene(g_tris);
    if (r.triangle_count == 0) return std::fputs("host_digest: scene does not fit\n", stderr), false;
    const std::span<const fw::Triangle> tris(g_tris, r.triangle_count);
    r.scene = fw::scene_digest(tris);
    r.required = kdtrav::required_bytes(tris.size(), {});
    r.built = kdtrav::build(tris, g_arena);
    if (r.built.status != kdtrav::Status::ok) {
        std::fprintf(stderr, "host_digest: build failed: %s (needs %zu bytes)\n", kdtrav::status_name(r.built.status),
                     r.built.bytes_needed);
        return false;
    }
    const kdtrav::TreeView& tree = r.built.tree;
    r.tree = fw::tree_digest(tree);
    r.ray_count = fw::make_rays(tree, g_rays);
    if (r.ray_count == 0) return std::fputs("host_digest: rays do not fit\n", stderr), false;
    const std::span<const fw::Ray> rays(g_rays, r.ray_count);
    r.rays = fw::rays_digest(rays);

    fw::Digest reference;
    static kdtrav::Hit expected[fw::kMaxRays];
    for (std::size_t i = 0; i < rays.size(); ++i) reference.add(expected[i] = fw::reference_hit(tris, rays[i]));
    r.reference = reference.value();

    std::size_t v = 0;
    agree = true;
    kdtrav::for_each_variant([&]<class V>() {
        std::size_t& bad = r.mismatches[v];
        r.runs[v] =
            fw::run_variant<V>(tree, tris, rays, g_aux, [&](std::size_t i, const kdtrav::Hit& c, const kdtrav::Hit& a) {
                const kdtrav::Hit& e = expected[i];
                if (fw::same_bits(c, e) && a.found() == e.found()) return;
                if (++bad <= 3) {
                    const fw::Ray& ray = rays[i];
                    std::fprintf(
                        stderr,
                        "host_digest: %s ray %zu (org %a %a %a, dir %a %a %a, t %a..%a): closest t=%a prim=%d, "
                        "any prim=%d, brute force t=%a prim=%d\n",
                        V::name, i, double(ray.org[0]), double(ray.org[1]), double(ray.org[2]), double(ray.dir[0]),
                        double(ray.dir[1]), double(ray.dir[2]), double(ray.tmin), double(ray.tmax), double(c.t),
                        int(c.prim), int(a.prim), double(e.t), int(e.prim));
                }
            });
        agree = agree && r.runs[v].status == kdtrav::Status::ok && bad == 0;
        ++v;
    });
    return true;
}

void print(const Result& r) {
    const kdtrav::TreeView& t = r.built.tree;
    std::printf("scene      %zu triangles, digest 0x%016" PRIx64 "\n", r.triangle_count, r.scene);
    std::printf("build      required_bytes %zu, bytes_used %zu, %zu nodes, %zu references, depth %u\n", r.required,
                r.built.bytes_used, t.nodes.size(), t.references.size(), t.depth);
    std::printf("tree       digest 0x%016" PRIx64 "\n", r.tree);
    std::printf("rays       %zu rays, digest 0x%016" PRIx64 "\n", r.ray_count, r.rays);
    std::printf("reference  closest 0x%016" PRIx64 "\n", r.reference);
    for (std::size_t v = 0; v < kdtrav::Variants::size; ++v) {
        const fw::VariantRun& run = r.runs[v];
        std::printf("variant    %-22s closest 0x%016" PRIx64 " any 0x%016" PRIx64 "  %s, %zu mismatches\n", run.name,
                    run.closest_digest, run.any_digest, kdtrav::status_name(run.status), r.mismatches[v]);
    }
}

bool write_header(const Result& r, const char* path) {
    std::FILE* f = std::fopen(path, "w");
    if (!f) return false;
    std::fprintf(f,
                 "// Generated by firmware/host_digest from firmware/target_cases.hpp. Do not edit.\n"
                 "#pragma once\n#include \"target_cases.hpp\"\n\nnamespace fw::golden {\n\n");
    std::fprintf(f, "inline constexpr std::size_t triangle_count = %zu;\n", r.triangle_count);
    std::fprintf(f, "inline constexpr std::uint64_t scene = 0x%016" PRIx64 "ull;\n", r.scene);
    std::fprintf(f, "inline constexpr std::uint64_t tree = 0x%016" PRIx64 "ull;\n", r.tree);
    std::fprintf(f, "inline constexpr std::size_t ray_count = %zu;\n", r.ray_count);
    std::fprintf(f, "inline constexpr std::uint64_t rays = 0x%016" PRIx64 "ull;\n", r.rays);
    std::fprintf(f, "inline constexpr std::uint64_t reference = 0x%016" PRIx64 "ull;\n", r.reference);
    std::fprintf(f, "inline constexpr GoldenVariant variants[] = {\n");
    for (const fw::VariantRun& run : r.runs)
        std::fprintf(f, "    {\"%s\", 0x%016" PRIx64 "ull, 0x%016" PRIx64 "ull},\n", run.name, run.closest_digest,
                     run.any_digest);
    std::fprintf(f, "};\n\n}  // namespace fw::golden\n");
    return std::fclose(f) == 0;
}

}  // namespace

int main(int argc, char** argv) {
    const bool header = argc == 3 && std::strcmp(argv[1], "--header") == 0;
    if (argc != 1 && !header) {
        std::fputs("usage: host_digest [--header FILE]\n", stderr);
        return 1;
    }
    static Result r;
    bool agree = false;
    if (!compute(r, agree)) {
        std::fputs("host_digest: nothing to digest; no golden digests written\n", stderr);
        return 1;
    }
    print(r);
    if (!agree) std::fputs("host_digest: a variant disagrees with the brute-force reference on the host\n", stderr);
    if (header && !write_header(r, argv[2])) {
        std::fprintf(stderr, "host_digest: cannot write %s\n", argv[2]);
        return 1;
    }
    return agree || header ? 0 : 1;
}
