// SPDX-License-Identifier: Apache-2.0
// The robustness contract as RapidCheck properties, for every variant in the registry
// (a typed test per variant) and for the builder. Cases per test: RC_PARAMS max_success
// (set by ctest, verify/CMakeLists.txt) scaled by each property's share; each case is a
// generated scene and kRaysPerCase rays. Every test prints the queries it checked.
#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <cstdio>

#include "generators.hpp"
#include "oracle/oracle.hpp"
#include "rc_support.hpp"

namespace kdtrav::verify {
namespace {

constexpr std::size_t kRaysPerCase = 8;

using AllVariants = GTestTypes<Variants>::type;

template <class V>
class Contract : public ::testing::Test {};
TYPED_TEST_SUITE(Contract, AllVariants, VariantTestName);

void print_tally(const char* what, const char* variant, const Tally& t) {
    std::printf("[%s] %s:\n%s", what, variant, t.summary().c_str());
}

// Generic ray property: a scene, rays from `ray_gen`, the properties in `mask`.
template <class V, class RayGen>
void ray_property(PropertyMask mask, RayGen ray_gen, double share, const char* what) {
    Tally total;
    const auto result = run_property(
        [&] {
            const auto triangles = *gen::scene();
            const Checker<VariantList<V>> checker(triangles);
            RC_ASSERT(checker.built());
            const auto rays = *gen::vector_of<Ray>(1, kRaysPerCase + 1, ray_gen(triangles));
            Tally tally;
            for (const Ray& r : rays) checker.check_ray(r, tally, mask);
            total.add(tally);
            assert_clean(tally);
        },
        share);
    print_tally(what, V::name, total);
    if (failed(result)) FAIL() << result_message(result);
}

auto general_rays = [](const std::vector<Triangle>& s) { return gen::ray(s); };
auto bad_rays = [](const std::vector<Triangle>& s) { return gen::bad_ray(s); };

TYPED_TEST(Contract, SegmentCoverage) {
    ray_property<TypeParam>(PropertyMask::only(Property::SC), general_rays, 1.0, "SC");
}
TYPED_TEST(Contract, PrimitiveCoverage) {
    ray_property<TypeParam>(PropertyMask::only(Property::PC), general_rays, 1.0, "PC");
}
TYPED_TEST(Contract, AgreesWithBruteForce) {
    ray_property<TypeParam>(PropertyMask::only(Property::D), general_rays, 1.0, "D");
}
TYPED_TEST(Contract, Terminates) { ray_property<TypeParam>(PropertyMask::only(Property::T), general_rays, 1.0, "T"); }
TYPED_TEST(Contract, AnyHitConsistent) {
    ray_property<TypeParam>(PropertyMask::only(Property::AH), general_rays, 1.0, "AH");
}
TYPED_TEST(Contract, BadRaysMiss) { ray_property<TypeParam>(PropertyMask::only(Property::BR), bad_rays, 0.5, "BR"); }

// Whether the exact first contact of the ray with the mesh is at most FLT_MAX.
bool hit_representable(const std::vector<Triangle>& mesh, const Ray& ray) {
    const oracle::Segment s{ray.org, ray.dir, ray.tmin, ray.tmax};
    const oracle::Rational limit = oracle::exact(std::numeric_limits<float>::max());
    for (const Triangle& t : mesh)
        if (const auto c = oracle::first_contact(s, t); c && *c <= limit) return true;
    return false;
}

// W: a ray from strictly inside a closed mesh (checked exactly) never misses.
template <class V>
void watertight(bool extreme, double share) {
    Tally total;
    const auto result = run_property(
        [&] {
            const auto c = *gen::closed_case(extreme);
            RC_PRE(strictly_inside(c.mesh, c.inside));
            const Checker<VariantList<V>> checker(c.mesh);
            RC_ASSERT(checker.built());
            const auto dirs = *gen::vector_of<Vec3>(
                1, kRaysPerCase + 1,
                rc::gen::map(rc::gen::apply(
                                 [](float x, float y, float z) {
                                     return Vec3{x, y, z};
                                 },
                                 gen::direction_component(extreme ? 3 : 0), gen::direction_component(extreme ? 3 : 0),
                                 gen::direction_component(extreme ? 3 : 0)),
                             gen::nonzero));
            Tally tally;
            const PropertyMask mask{(1u << static_cast<int>(Property::W)) | (1u << static_cast<int>(Property::T))};
            for (const Vec3& d : dirs) {
                const Ray ray{c.inside, d, 0.0f, gen::kInf};
                // W asks for a hit only where one can be reported: the exact distance to
                // the mesh must be a finite float (2^83 away at |d| = 2^-100 it is not).
                if (!hit_representable(c.mesh, ray)) continue;
                checker.check_ray(ray, tally, mask, true);
            }
            total.add(tally);
            assert_clean(tally);
        },
        share);
    print_tally("W", V::name, total);
    if (failed(result)) FAIL() << result_message(result);
}

TYPED_TEST(Contract, Watertight) { watertight<TypeParam>(false, 0.5); }

// Magnitudes beyond 2^+-60 and directions down to 2^-110: this found the float
// triangle test's overflow and underflow (docs/verification.md, "Findings").
TYPED_TEST(Contract, WatertightExtremeMagnitudes) { watertight<TypeParam>(true, 0.25); }

// RC (builder): every leaf references every triangle touching its closed cell, for the
// sweep and binned builders and shallow depth limits; and every variant prepares.
RC_GTEST_PROP(Builder, ReferenceCompleteness, ()) {
    const auto triangles = *gen::scene();
    BuildConfig config;
    config.method = *rc::gen::element(SplitMethod::sweep, SplitMethod::binned);
    config.max_depth = *rc::gen::element(0u, 1u, 3u, 8u, 64u);
    config.bins = *rc::gen::element(2u, 4u, 32u);
    const Checker<> checker(triangles, config);
    RC_ASSERT(checker.built());
    RC_ASSERT(validate_tree(checker.scene().tree()) == Status::ok);
    Tally tally;
    checker.check_tree(tally);
    assert_clean(tally);
}

// BT: a scene with NaN, inf or too-large vertices is rejected with the first bad index.
RC_GTEST_PROP(Builder, RejectsBadTriangles, ()) {
    auto triangles = *gen::scene();
    const auto bad = *gen::vector_of<std::pair<std::size_t, int>>(
        0, 3, rc::gen::pair(rc::gen::inRange<std::size_t>(0, 64), rc::gen::inRange(0, 9 * 4)));
    const float values[4] = {std::numeric_limits<float>::quiet_NaN(), gen::kInf, -gen::kInf, 0x1p101f};
    for (const auto& [where, what] : bad) {
        Triangle& t = triangles[where % triangles.size()];
        Vec3* v = (what / 4) / 3 == 0 ? &t.v0 : ((what / 4) / 3 == 1 ? &t.v1 : &t.v2);
        (*v)[(what / 4) % 3] = values[what % 4];
    }
    Tally tally;
    check_bad_triangles(triangles, tally);
    assert_clean(tally);
}

}  // namespace
}  // namespace kdtrav::verify
