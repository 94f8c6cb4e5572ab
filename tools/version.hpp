// SPDX-License-Identifier: Apache-2.0
// The version the tool reports (`kdtrav --version`, "tool_version" in every JSON
// document): the library's, from the header CMake generates (kdtrav/version.hpp).
#pragma once

#if __has_include(<kdtrav/version.hpp>)
#include <kdtrav/version.hpp>
#endif

namespace kdtrav::tool {

#ifdef KDTRAV_VERSION_STRING
inline constexpr const char* kToolVersion = KDTRAV_VERSION_STRING;
#else
// A build configured before the library generated its version header.
inline constexpr const char* kToolVersion = "unknown";
#endif

}  // namespace kdtrav::tool
