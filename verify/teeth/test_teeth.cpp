// SPDX-License-Identifier: Apache-2.0
// The teeth: the properties must catch every deliberately broken variant of the test kit
// (testkit/broken_variants.hpp). Each test runs the same RapidCheck property the real
// variants pass and expects a failure; it prints the shrunk counterexample (which
// verify/regressions/ keeps as a named case).
#include <gtest/gtest.h>
#include <rapidcheck.h>

#include <cstdio>

#include "generators.hpp"
#include "rc_support.hpp"
#include "testkit/broken_variants.hpp"

namespace kdtrav::verify {
namespace {

using Broken = GTestTypes<testkit::teeth::BrokenVariants>::type;

template <class V>
class Teeth : public ::testing::Test {};
TYPED_TEST_SUITE(Teeth, Broken, VariantTestName);

// The query properties together (SC, PC, D): a broken variant must fail at least one.
TYPED_TEST(Teeth, CaughtByTheRayProperties) {
    using V = TypeParam;
    const PropertyMask mask{(1u << static_cast<int>(Property::SC)) | (1u << static_cast<int>(Property::PC)) |
                            (1u << static_cast<int>(Property::D))};
    // More cases than the real variants get: a bug must be found, not just not found.
    const auto result = run_property(
        [&] {
            const auto triangles = *gen::scene();
            const Checker<VariantList<V>> checker(triangles);
            RC_ASSERT(checker.built());
            const auto rays = *gen::vector_of<Ray>(1, 9, gen::ray(triangles));
            Tally tally;
            for (const Ray& r : rays) checker.check_ray(r, tally, mask);
            assert_clean(tally);
        },
        10.0);
    ASSERT_TRUE(failed(result)) << V::name << " was not caught";
    std::printf("%s caught; shrunk counterexample:\n%s\n", V::name, result_message(result).c_str());
}

}  // namespace
}  // namespace kdtrav::verify
