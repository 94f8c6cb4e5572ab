// SPDX-License-Identifier: Apache-2.0
// The on-target test (docs/firmware.md): builds a kd-tree on the Cortex-M in a static
// arena, traces the rays of target_cases.hpp with every registered variant, and requires
// every answer to equal (a) the brute-force reference computed here on the target and
// (b) the golden digests the host computed from the same code (golden_digest.hpp,
// generated at build time by host_digest). Run under QEMU with semihosting; the exit
// status is the number of failed tests.
#include <new>

#include "golden_digest.hpp"
#include "mini_test.hpp"
#include "target_cases.hpp"

namespace {

using kdtrav::Status;

// Zero-filled (.bss) storage for N objects of an implicit-lifetime type T (an aggregate
// such as Ray or Hit: C++20 [intro.object] creates them in the byte array as needed).
// Plain arrays of Ray and Hit would go to .data, and their default member initializers
// (tmax = inf, prim = kNoHit) would cost 48 KB of flash for the copy.
template <class T, std::size_t N>
struct Storage {
    alignas(T) std::byte bytes[sizeof(T) * N];
    T* get() { return std::launder(reinterpret_cast<T*>(bytes)); }
    T& operator[](std::size_t i) { return get()[i]; }
};

alignas(16) std::byte g_arena[fw::kArenaBytes];
alignas(16) std::byte g_aux[fw::kAuxBytes];
fw::Triangle g_tris[fw::kMaxTriangles];
Storage<fw::Ray, fw::kMaxRays> g_rays;
Storage<kdtrav::Hit, fw::kMaxRays> g_expected;

// What earlier tests produce for later ones (tests run in declaration order).
struct State {
    std::size_t triangle_count = 0;
    std::size_t ray_count = 0;
    kdtrav::BuildResult built;
    fw::VariantRun runs[kdtrav::Variants::size];
};
State g;

std::span<const fw::Triangle> triangles() { return {g_tris, g.triangle_count}; }
std::span<const fw::Ray> rays() { return {g_rays.get(), g.ray_count}; }

void info(const char* label, std::uint64_t value) {
    mt::out("  ");
    mt::out(label);
    mt::out(" ");
    mt::out_uint(value);
    mt::out("\n");
}

void print_hit(const char* label, const kdtrav::Hit& h) {
    mt::out(label);
    mt::out(" t=");
    mt::out_hex(std::bit_cast<std::uint32_t>(h.t), 8);
    mt::out(" prim=");
    mt::out_int(h.prim == kdtrav::kNoHit ? -1 : static_cast<std::int64_t>(h.prim));
}

}  // namespace

MT_TEST(scene_matches_host) {
    g.triangle_count = fw::make_scene(g_tris);
    MT_CHECK_EQ(g.triangle_count, fw::golden::triangle_count);
    MT_CHECK_EQ(fw::scene_digest(triangles()), fw::golden::scene);
    info("triangles", g.triangle_count);
}

// required_bytes() is an upper bound a caller can size an arena with; a short arena is
// refused up front with the size it needs, and nothing is built.
MT_TEST(build_reports_arena_too_small) {
    const std::size_t need = kdtrav::required_bytes(triangles().size(), {});
    info("required_bytes", need);
    MT_CHECK(need > 8 && need + 8 <= fw::kArenaBytes);  // room for the skewed builds below

    const kdtrav::BuildResult none = kdtrav::build(triangles(), {});
    MT_CHECK(none.status == Status::arena_too_small);
    MT_CHECK_EQ(none.bytes_needed, need);
    MT_CHECK(none.tree.empty());

    // need includes 7 bytes for aligning the start; an aligned arena 8 bytes shorter
    // misses the last byte.
    const kdtrav::BuildResult short_by_one = kdtrav::build(triangles(), std::span(g_arena, need - 8));
    MT_CHECK(short_by_one.status == Status::arena_too_small);
    MT_CHECK_EQ(short_by_one.bytes_needed, need);
    MT_CHECK(short_by_one.tree.empty());

    // Exactly required_bytes, starting at every misalignment, always suffices.
    for (std::size_t skew = 1; skew < 8; ++skew) {
        const kdtrav::BuildResult r = kdtrav::build(triangles(), std::span(g_arena + skew, need));
        MT_CHECK(r.status == Status::ok);
        MT_CHECK(r.bytes_used + 7 <= need);
    }
}

MT_TEST(build_rejects_invalid_triangles) {
    alignas(8) static std::byte small[16 * 1024];
    fw::Triangle tris[3] = {g_tris[0], g_tris[1], g_tris[2]};
    tris[1].v2[1] = std::numeric_limits<float>::quiet_NaN();
    kdtrav::BuildResult r = kdtrav::build(tris, small);
    MT_CHECK(r.status == Status::invalid_triangle);
    MT_CHECK_EQ(r.bad_triangle, 1u);
    MT_CHECK(r.reason == kdtrav::InvalidTriangle::non_finite_vertex);
    MT_CHECK(r.tree.empty());

    tris[1] = g_tris[1];
    tris[2].v0[0] = 1.0e31f;  // beyond kMaxCoordinate = 2^100
    r = kdtrav::build(tris, small);
    MT_CHECK(r.status == Status::invalid_triangle);
    MT_CHECK_EQ(r.bad_triangle, 2u);
    MT_CHECK(r.reason == kdtrav::InvalidTriangle::vertex_too_large);
}

MT_TEST(build_matches_host) {
    g.built = kdtrav::build(triangles(), g_arena);
    const kdtrav::TreeView& tree = g.built.tree;
    if (!MT_CHECK(g.built.status == Status::ok)) return;
    MT_CHECK(g.built.bytes_used + 7 <= kdtrav::required_bytes(triangles().size(), {}));
    MT_CHECK(kdtrav::validate_tree(tree) == Status::ok);
    MT_CHECK_EQ(fw::tree_digest(tree), fw::golden::tree);
    info("nodes", tree.nodes.size());
    info("references", tree.references.size());
    info("depth", tree.depth);
    info("bytes_used", g.built.bytes_used);
}

MT_TEST(rays_match_host) {
    g.ray_count = g.built.status == Status::ok ? fw::make_rays(g.built.tree, std::span(g_rays.get(), fw::kMaxRays)) : 0;
    MT_CHECK_EQ(g.ray_count, fw::golden::ray_count);
    MT_CHECK_EQ(fw::rays_digest(rays()), fw::golden::rays);
    fw::Digest reference;
    for (std::size_t i = 0; i < g.ray_count; ++i)
        reference.add(g_expected[i] = fw::reference_hit(triangles(), g_rays[i]));
    MT_CHECK_EQ(reference.value(), fw::golden::reference);
    info("rays", g.ray_count);
}

// Every variant, closest-hit: the same bits as brute force on every ray; any-hit: a hit
// exactly when brute force finds one.
MT_TEST(variants_agree_with_brute_force) {
    if (!MT_CHECK(g.built.status == Status::ok && g.ray_count > 0)) return;
    std::size_t v = 0;
    kdtrav::for_each_variant([&]<class V>() {
        std::size_t closest_bad = 0, any_bad = 0;
        g.runs[v] = fw::run_variant<V>(g.built.tree, triangles(), rays(), g_aux,
                                       [&](std::size_t i, const kdtrav::Hit& c, const kdtrav::Hit& a) {
                                           const kdtrav::Hit& e = g_expected[i];
                                           const bool closest_ok = fw::same_bits(c, e), any_ok = a.found() == e.found();
                                           closest_bad += !closest_ok;
                                           any_bad += !any_ok;
                                           if ((!closest_ok || !any_ok) && closest_bad + any_bad <= 5) {
                                               mt::out("  mismatch ");
                                               mt::out(V::name);
                                               mt::out(" ray ");
                                               mt::out_uint(i);
                                               print_hit(": closest", c);
                                               print_hit(", any", a);
                                               print_hit(", brute force", e);
                                               mt::out("\n");
                                           }
                                       });
        const fw::VariantRun& run = g.runs[v];
        mt::out("  ");
        mt::out(run.name);
        mt::out(": prepare ");
        mt::out(kdtrav::status_name(run.status));
        mt::out(", aux ");
        mt::out_uint(run.aux_bytes);
        mt::out(" bytes, closest-hit mismatches ");
        mt::out_uint(closest_bad);
        mt::out(", any-hit mismatches ");
        mt::out_uint(any_bad);
        mt::out("\n");
        MT_CHECK(run.status == Status::ok);
        MT_CHECK_EQ(closest_bad, 0u);
        MT_CHECK_EQ(any_bad, 0u);
        ++v;
    });
}

// Bit-identical answers on the host and the target, per variant, looked up by name.
MT_TEST(variants_match_host_digests) {
    MT_CHECK_EQ(sizeof fw::golden::variants / sizeof fw::golden::variants[0], kdtrav::Variants::size);
    for (const fw::VariantRun& run : g.runs) {
        const fw::GoldenVariant* golden = nullptr;
        for (const fw::GoldenVariant& gv : fw::golden::variants) {
            const char *a = gv.name, *b = run.name;
            while (*a && *a == *b) ++a, ++b;
            if (*a == *b) golden = &gv;
        }
        mt::out("  digest ");
        mt::out(run.name);
        mt::out(" closest ");
        mt::out_hex(run.closest_digest, 16);
        mt::out(" any ");
        mt::out_hex(run.any_digest, 16);
        mt::out(golden && golden->closest_digest == run.closest_digest && golden->any_digest == run.any_digest
                    ? "  == host\n"
                    : "  != host\n");
        if (!MT_CHECK(golden != nullptr)) continue;
        MT_CHECK_EQ(run.closest_digest, golden->closest_digest);
        MT_CHECK_EQ(run.any_digest, golden->any_digest);
    }
}

// The painted stack's high-water mark: what the whole run used, against the reservation
// (sections.ld). The static worst case is in the build's stack report.
MT_TEST(stack_high_water) {
    const std::uint32_t used = fw_stack_high_water(), reserved = fw_stack_reserved();
    mt::out("  stack high water ");
    mt::out_uint(used);
    mt::out(" of ");
    mt::out_uint(reserved);
    mt::out(" bytes\n");
    MT_CHECK(used < reserved);
}

int main(int, char**) { return mt::run_all(); }
