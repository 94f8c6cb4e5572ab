// SPDX-License-Identifier: Apache-2.0
// An intersector of the user's, judged like a variant's closest-hit answer (properties.hpp).
#include "properties.hpp"

namespace kdtrav::verify {

Tally check_intersector_on(std::span<const Triangle> triangles, const Intersector& closest_hit,
                           std::span<const Ray> rays) {
    Tally tally;
    if (first_invalid_triangle(triangles) >= 0) return tally;  // the builder's business (BT)
    // The tree is only the oracle's: its candidate set gives the brute-force answers.
    const Checker<VariantList<BruteForce>> checker(std::vector<Triangle>(triangles.begin(), triangles.end()));
    if (!checker.built()) {
        tally.violate(Property::PR, "intersector", "the reference tree was not built: " + checker.build_error());
        return tally;
    }
    PropertyMask mask;
    mask.bits = PropertyMask::only(Property::D).bits | PropertyMask::only(Property::BR).bits;
    for (const Ray& ray : rays) {
        const RayContext context(checker.tree(), ray);
        VariantRun run;
        run.name = "intersector";
        run.closest.hit = closest_hit(checker.scene().triangles, ray);
        run.any = run.closest;  // not asked; BR judges it like the closest-hit answer
        check_run(checker.tree(), context, run, mask, tally);
    }
    return tally;
}

}  // namespace kdtrav::verify
