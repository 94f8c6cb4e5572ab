// SPDX-License-Identifier: Apache-2.0
// The subcommands of `kdtrav`. Each lives in its own cmd_NAME.cpp and is listed once in
// the dispatch table in main.cpp. A command returns its exit status, or throws
// UsageError / Failure (errors.hpp); `args` are the arguments after the command name.
#pragma once
#include <string>
#include <vector>

#include "errors.hpp"

namespace kdtrav::tool {

int cmd_demo(const std::vector<std::string>& args);
int cmd_build(const std::vector<std::string>& args);
int cmd_export(const std::vector<std::string>& args);
int cmd_info(const std::vector<std::string>& args);
int cmd_render(const std::vector<std::string>& args);
int cmd_rays(const std::vector<std::string>& args);
int cmd_trace(const std::vector<std::string>& args);
int cmd_bench(const std::vector<std::string>& args);
int cmd_variants(const std::vector<std::string>& args);
int cmd_verify(const std::vector<std::string>& args);
int cmd_version(const std::vector<std::string>& args);

}  // namespace kdtrav::tool
