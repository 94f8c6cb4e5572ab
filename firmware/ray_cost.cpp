// SPDX-License-Identifier: Apache-2.0
// Instructions per ray on the target scene (docs/firmware.md, "Measured"): the on-target
// test's scene and rays (target_cases.hpp), each registered variant's closest-hit query
// timed ray by ray with the icount timer (icount.h). Run under QEMU with -icount; prints
// one line per variant,
//   ray_cost VARIANT rays N mean M worst W worst_ray I at ADDRESS
// which report.sh turns into JSON; ADDRESS is the variant's fw::trace_one, by which the
// report finds the variant's code and stack in the image's symbols. Exit status: 0, or 1 if the timer is not calibrated.
#include "icount.h"
#include "mini_test.hpp"
#include "target_cases.hpp"

namespace {

alignas(16) std::byte g_arena[fw::kArenaBytes];
alignas(16) std::byte g_aux[fw::kAuxBytes];
fw::Triangle g_tris[fw::kMaxTriangles];
alignas(fw::Ray) std::byte g_ray_bytes[sizeof(fw::Ray) * fw::kMaxRays];  // .bss, see target_test.cpp

template <class V>
void measure(const kdtrav::TreeView& tree, std::span<const fw::Triangle> tris, std::span<const fw::Ray> rays) {
    typename V::Data data{};
    if (V::aux_bytes(tree) > sizeof g_aux ||
        V::prepare(tree, std::span(g_aux).first(V::aux_bytes(tree)), data) != kdtrav::Status::ok) {
        mt::out("ray_cost ");
        mt::out(V::name);
        mt::out(" not prepared\n");
        return;
    }
    std::uint64_t total = 0;
    std::uint32_t worst = 0;
    std::size_t worst_ray = 0;
    for (std::size_t i = 0; i < rays.size(); ++i) {
        const std::uint32_t start = fw_icount_now();
        const kdtrav::Hit h = fw::trace_one<V, kdtrav::Query::closest_hit>(data, tris, rays[i]);
        const std::uint32_t n = fw_icount_between(start, fw_icount_now());
        asm volatile("" : : "r"(h.prim) : "memory");  // the answer is used
        total += n;
        if (n > worst) worst = n, worst_ray = i;
    }
    mt::out("ray_cost ");
    mt::out(V::name);
    mt::out(" rays ");
    mt::out_uint(rays.size());
    mt::out(" mean ");
    mt::out_uint((total + rays.size() / 2) / rays.size());
    mt::out(" worst ");
    mt::out_uint(worst);
    mt::out(" worst_ray ");
    mt::out_uint(worst_ray);
    mt::out(" at ");
    mt::out_hex(reinterpret_cast<std::uintptr_t>(&fw::trace_one<V, kdtrav::Query::closest_hit>) & ~std::uintptr_t{1},
                8);
    mt::out("\n");
}

}  // namespace

int main(int, char**) {
    if (!fw_icount_calibrate()) {
        mt::out("ray_cost: the timer does not count instructions (run QEMU with -icount shift=N)\n");
        return 1;
    }
    const std::size_t triangle_count = fw::make_scene(g_tris);
    const std::span<const fw::Triangle> tris(g_tris, triangle_count);
    const kdtrav::BuildResult built = kdtrav::build(tris, g_arena);
    if (built.status != kdtrav::Status::ok) return 1;
    auto* rays = std::launder(reinterpret_cast<fw::Ray*>(g_ray_bytes));
    const std::size_t ray_count = fw::make_rays(built.tree, std::span(rays, fw::kMaxRays));
    kdtrav::for_each_variant([&]<class V>() { measure<V>(built.tree, tris, std::span(rays, ray_count)); });
    return 0;
}
