// SPDX-License-Identifier: Apache-2.0
// Checking an intersector of one's own against the contract with kdtrav_verify
// (verify/check.hpp): RapidCheck draws adversarial scenes and rays (flat cells, duplicated
// and coplanar triangles, origins in split planes, zero and -0 direction components, rays
// through vertices and edges, scenes far from the origin), the exact oracle judges each
// answer. Exit 0 when every case is clean, 1 with the shrunk counterexample otherwise.
//
// The intersector here tests the newest triangles first (as one might for a scene that
// grows) with the library's triangle test. Built with PLANTED_BUG, it keeps a hit only
// when strictly closer: two triangles hit at the same t (a duplicated triangle, an edge
// shared by two) then give the higher index, where the contract says the lower one wins.
#include <cstdio>

#include "check.hpp"

namespace {

kdtrav::Hit newest_first(std::span<const kdtrav::Triangle> triangles, const kdtrav::Ray& ray) {
    kdtrav::Hit best;
    best.t = ray.tmax;
    if (!kdtrav::is_well_formed(ray)) return best;
    auto test = kdtrav::TriangleIntersector(triangles).for_ray(ray);
    for (std::uint32_t prim = static_cast<std::uint32_t>(triangles.size()); prim-- > 0;) {
        kdtrav::Hit h;
        h.t = best.t;
        test(prim, ray.tmin, h);
        if (!h.found()) continue;
#ifdef PLANTED_BUG
        const bool keep = h.t < best.t;
#else
        const bool keep = kdtrav::closer(h.t, h.prim, best);  // equal t: the lower index
#endif
        if (keep) best = h;
    }
    return best;
}

}  // namespace

int main() {
    // A variant (one's own, or the registry's as here) is checked the same way, with every
    // property: it walks a tree, so the oracle also judges the leaves it visits.
    if (!kdtrav::verify::check_variant<kdtrav::Sequential>()) return 2;
    const bool clean = kdtrav::verify::check_intersector("newest-first intersector", newest_first);
    std::puts(clean ? "the intersector keeps the contract" : "the intersector breaks the contract");
    return clean ? 0 : 1;
}
