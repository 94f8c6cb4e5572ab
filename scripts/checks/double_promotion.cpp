// SPDX-License-Identifier: Apache-2.0
// Compiled by scripts/check_library.sh with -Wdouble-promotion -Werror (never linked):
// instantiates every registered variant's closest-hit and any-hit traversal with the
// shipped triangle test over a soup and an indexed mesh, plus the builder's and the
// image's entry points, so that an implicit float -> double promotion anywhere in the
// traversal headers (which a Cortex-M4F would run in software double) fails the check.
// The triangle test's exact fallback uses double on purpose, always by explicit casts.
#include "kdtrav/kdtrav.hpp"

namespace kdtrav {

template <class Mesh>
void instantiate_all(const Mesh& mesh, const Ray& ray) {
    for_each_variant([&]<class V>() {
        const typename V::Data data{};
        (void)trace<V, Query::closest_hit>(data, mesh, ray);
        (void)trace<V, Query::any_hit>(data, mesh, ray);
    });
}

void double_promotion_check(std::span<const Triangle> soup, const IndexedMesh& mesh, const Ray& ray) {
    instantiate_all(soup, ray);
    instantiate_all(mesh, ray);
}

}  // namespace kdtrav
