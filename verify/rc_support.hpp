// SPDX-License-Identifier: Apache-2.0
// Glue between RapidCheck, GoogleTest and the variant registry, shared by the property
// tests and the teeth.
#pragma once
#include <gtest/gtest.h>
#include <rapidcheck.h>

#include <algorithm>
#include <iostream>
#include <sstream>
#include <string>

#include "kdtrav/registry.hpp"
#include "properties.hpp"
#include "testkit/variant_types.hpp"

namespace kdtrav::verify {

// The registry as typed-test parameters (testkit/variant_types.hpp), so a typed test
// runs for every registered variant, including the ones added after this file.
using testkit::GTestTypes;
using testkit::VariantTestName;

// Runs a RapidCheck property inside the current GoogleTest test, with the number of
// cases from RC_PARAMS (max_success) scaled by `share`: the expensive properties run
// fewer cases so the whole suite stays within its time budget. Returns the result;
// the caller decides whether failure is expected (the teeth) or not.
template <class Testable>
rc::detail::TestResult run_property(Testable&& testable, double share = 1.0) {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    rc::detail::TestMetadata metadata;
    metadata.id = std::string(info->test_suite_name()) + "/" + info->name();
    metadata.description = info->name();
    rc::detail::TestParams params = rc::detail::configuration().testParams;
    params.maxSuccess = std::max(1, static_cast<int>(params.maxSuccess * share));
    return rc::detail::checkTestable(std::forward<Testable>(testable), metadata, params);
}

inline std::string result_message(const rc::detail::TestResult& result) {
    std::ostringstream s;
    rc::detail::printResultMessage(result, s);
    return s.str();
}

inline bool failed(const rc::detail::TestResult& result) { return result.template is<rc::detail::FailureResult>(); }

// Fails the property (RapidCheck shrinks from here) with every violation found.
inline void assert_clean(const Tally& tally) {
    if (!tally.ok()) RC_FAIL(tally.summary());
}

}  // namespace kdtrav::verify
