// SPDX-License-Identifier: Apache-2.0
// Tests that write files get a scratch directory of their own, and the two file helpers
// they all need. GoogleTest only (target kdtrav_testkit_gtest): the directory is named
// after the process and the test, made empty before the test and removed after it, so
// that tests run in parallel by ctest never share one.
#pragma once
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <string_view>

namespace kdtrav::testkit {

// The whole file (empty if it cannot be read).
inline std::string read_file(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline void write_file(const std::filesystem::path& path, std::string_view bytes) {
    std::ofstream(path, std::ios::binary) << bytes;
}

class ScratchDirTest : public ::testing::Test {
protected:
    std::filesystem::path dir;

    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        std::string name =
            "kdtrav_" + std::string(info->test_suite_name()) + "_" + info->name() + "_" + std::to_string(getpid());
        for (char& c : name)
            if (c == '/') c = '_';  // typed and parameterized test names
        dir = std::filesystem::temp_directory_path() / name;
        std::filesystem::remove_all(dir);
        std::filesystem::create_directories(dir);
    }
    void TearDown() override { std::filesystem::remove_all(dir); }

    std::filesystem::path path(const std::string& name) const { return dir / name; }
};

}  // namespace kdtrav::testkit
