// The variant registry as GoogleTest typed-test parameters, shared by every typed suite
// (tests/ and verify/), so that a variant added to the registry gets every suite.
#pragma once
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "kdtrav/registry.hpp"

namespace kdtrav::test {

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

}  // namespace kdtrav::test
