// SPDX-License-Identifier: Apache-2.0
// The two ways a command fails, and the exit status each maps to. Commands throw; the
// dispatcher in main.cpp catches, prints "kdtrav CMD: MESSAGE" and exits. Messages say
// what is wrong and where (the option, the file, the line or byte offset).
#pragma once
#include <stdexcept>

namespace kdtrav::tool {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;  // a file cannot be read or written, a build fails
inline constexpr int kExitUsage = 2;    // bad command line

struct UsageError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

struct Failure : std::runtime_error {
    using std::runtime_error::runtime_error;
};

}  // namespace kdtrav::tool
