// SPDX-License-Identifier: Apache-2.0
// Variants in GoogleTest, the test kit's one GoogleTest piece (target
// kdtrav_testkit_gtest): the registry as typed-test parameters, shared by every typed
// suite (tests/ and verify/), so that a variant added to the registry gets every suite;
// and a variant prepared for a test, which fails the test if it cannot be.
#pragma once
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "kdtrav/registry.hpp"
#include "scene.hpp"  // support::PreparedVariant

namespace kdtrav::testkit {

// kdtrav::VariantList<Vs...> as ::testing::Types<Vs...>.
template <class List>
struct GTestTypes;
template <class... Vs>
struct GTestTypes<VariantList<Vs...>> {
    using type = ::testing::Types<Vs...>;
};

// Test names from the variants' stable names ("recursive-direction" -> "recursive_direction").
struct VariantTestName {
    template <class V>
    static std::string GetName(int) {
        std::string s = V::name;
        std::replace(s.begin(), s.end(), '-', '_');
        return s;
    }
};

// V prepared on `tree`, owning its auxiliary memory; a refusal fails the current test.
template <class V>
support::PreparedVariant<V> prepared(const TreeView& tree) {
    support::PreparedVariant<V> p(tree);
    EXPECT_EQ(p.status, Status::ok) << V::name << " refused the tree: " << status_name(p.status);
    return p;
}

}  // namespace kdtrav::testkit
