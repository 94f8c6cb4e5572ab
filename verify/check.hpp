// SPDX-License-Identifier: Apache-2.0
// Checks for users (target kdtrav_verify, host only, with KDTRAV_TESTS): the contract's properties, judged by
// the exact oracle, on a variant of one's own or on an intersector of one's own, on given
// scenes and rays or on RapidCheck's adversarial ones (generators.hpp: origins in split
// planes, zero and -0 direction components, rays in a plane, through vertices and along
// edges, flat cells, far-from-origin scenes). The oracle's questions themselves (does a
// segment touch a triangle, the first contact, a segment's parameters in a box) are in
// oracle/oracle.hpp; examples/check_intersector.cpp shows the use.
#pragma once
#include <ostream>
#include <string>
#include <vector>

#include "generators.hpp"
#include "properties.hpp"
#include "rc_support.hpp"

namespace kdtrav::verify {

// An adversarial scene (near or far from the origin) and up to eight rays through it,
// well-formed or not.
struct Case {
    std::vector<Triangle> triangles;
    std::vector<Ray> rays;
};
// How RapidCheck prints a counterexample: the scene and the rays as C++ initialisers.
inline void showValue(const Case& c, std::ostream& os) {
    os << testkit::describe(c.triangles) << "\nrays:";
    for (const Ray& r : c.rays) os << "\n  " << testkit::describe(r);
}

inline rc::Gen<Case> adversarial_case() {
    namespace g = rc::gen;
    return g::mapcat(g::weightedOneOf<std::vector<Triangle>>({{3, gen::scene()}, {1, gen::far_scene()}}),
                     [](std::vector<Triangle> s) {
                         auto ray = g::weightedOneOf<Ray>({{7, gen::ray(s)}, {1, gen::bad_ray(s)}});
                         return g::map(gen::vector_of<Ray>(1, 9, ray), [s](std::vector<Ray> rays) {
                             return Case{s, std::move(rays)};
                         });
                     });
}

// RapidCheck properties over adversarial cases (RC_PARAMS sets their number and seed):
// true when every case is clean; otherwise RapidCheck prints the shrunk counterexample
// (the scene and rays as C++ initialisers) with its violations.
template <class V>
bool check_variant(const std::string& description = V::name) {
    return rc::check(description, [] {
        const Case c = *adversarial_case();
        assert_clean(check_variant_on<V>(c.triangles, c.rays));
    });
}

inline bool check_intersector(const std::string& description, Intersector closest_hit) {
    return rc::check(description, [closest_hit] {
        const Case c = *adversarial_case();
        assert_clean(check_intersector_on(c.triangles, closest_hit, c.rays));
    });
}

}  // namespace kdtrav::verify
