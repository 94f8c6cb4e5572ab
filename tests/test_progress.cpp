// SPDX-License-Identifier: Apache-2.0
// The progress bar stays silent when stderr is not a terminal (CI logs, pipes), and the
// build-callback adapter tolerates a null context.
#include <gtest/gtest.h>

#include "progress.hpp"

namespace kdtrav::support {
namespace {

TEST(Progress, SilentWhenStderrIsNotATerminal) {
    testing::internal::CaptureStderr();  // stderr becomes a file, so not a terminal
    {
        Progress progress("building");
        for (int i = 0; i <= 10; ++i) Progress::callback(&progress, static_cast<float>(i) / 10.0f);
        progress.update(-1.0);
        progress.update(2.0);
    }
    EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
}

TEST(Progress, NullContextIsIgnored) { Progress::callback(nullptr, 0.5f); }

}  // namespace
}  // namespace kdtrav::support
