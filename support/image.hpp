// SPDX-License-Identifier: Apache-2.0
// An 8-bit RGB image and a PNG writer (rows filtered per PNG's adaptive heuristic, then
// deflated by zlib).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace kdtrav::support {

struct Image {
    int width = 0, height = 0;
    std::vector<std::uint8_t> rgb;  // width * height * 3, row-major, top row first

    Image(int w, int h) : width(w), height(h), rgb(static_cast<std::size_t>(w) * h * 3, 0) {}
    void set(int x, int y, std::uint8_t r, std::uint8_t g, std::uint8_t b);
};

// Writes a PNG; returns false (and sets error) when the file cannot be written.
bool write_png(const Image& image, const std::string& path, std::string& error);

}  // namespace kdtrav::support
