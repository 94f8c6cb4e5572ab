// SPDX-License-Identifier: Apache-2.0
// The pieces of the cost heat map (`kdtrav render --shade cost`): the viridis colour map,
// chosen because its lightness rises monotonically (the order of the values survives
// grey-scale printing and the common colour-vision deficiencies), and a legend bar with
// its end values, drawn into the image with a 5x7 bitmap font. The font holds digits and
// the letters of "steps" and "tests" and '+', all a legend needs, so no font library is
// used.
#pragma once
#include <algorithm>
#include <array>
#include <cstdint>
#include <iterator>
#include <string>
#include <string_view>

#include "image.hpp"

namespace kdtrav::tool {

struct Rgb {
    std::uint8_t r = 0, g = 0, b = 0;
};

// viridis (matplotlib) at t = 0, 1/8, ..., 1, interpolated linearly; t is clamped to
// [0, 1] and NaN maps to 0.
inline Rgb viridis(double t) {
    static constexpr Rgb kStops[] = {{68, 1, 84},    {72, 40, 120},  {62, 73, 137},  {49, 104, 142}, {38, 130, 142},
                                     {31, 158, 137}, {53, 183, 121}, {110, 206, 88}, {253, 231, 37}};
    constexpr int kSegments = static_cast<int>(std::size(kStops)) - 1;
    const double x = (t > 0.0 ? std::min(t, 1.0) : 0.0) * kSegments;
    const int i = std::min(static_cast<int>(x), kSegments - 1);
    const double f = x - i;
    const auto mix = [f](std::uint8_t a, std::uint8_t b) { return static_cast<std::uint8_t>(a + (b - a) * f + 0.5); };
    return {mix(kStops[i].r, kStops[i + 1].r), mix(kStops[i].g, kStops[i + 1].g), mix(kStops[i].b, kStops[i + 1].b)};
}

inline void set_pixel(support::Image& image, int x, int y, Rgb c) { image.set(x, y, c.r, c.g, c.b); }

inline void fill_rect(support::Image& image, int x0, int y0, int width, int height, Rgb c) {
    for (int y = y0; y < y0 + height; ++y)
        for (int x = x0; x < x0 + width; ++x) set_pixel(image, x, y, c);
}

// 5x7 glyphs, seven rows each, bit 4 the leftmost column (HD44780 shapes).
struct Glyph {
    char c;
    std::array<std::uint8_t, 7> rows;
};
inline constexpr Glyph kLegendFont[] = {
    {'0', {0x0E, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0E}}, {'1', {0x04, 0x0C, 0x04, 0x04, 0x04, 0x04, 0x0E}},
    {'2', {0x0E, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1F}}, {'3', {0x1F, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0E}},
    {'4', {0x02, 0x06, 0x0A, 0x12, 0x1F, 0x02, 0x02}}, {'5', {0x1F, 0x10, 0x1E, 0x01, 0x01, 0x11, 0x0E}},
    {'6', {0x06, 0x08, 0x10, 0x1E, 0x11, 0x11, 0x0E}}, {'7', {0x1F, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08}},
    {'8', {0x0E, 0x11, 0x11, 0x0E, 0x11, 0x11, 0x0E}}, {'9', {0x0E, 0x11, 0x11, 0x0F, 0x01, 0x02, 0x0C}},
    {'e', {0x00, 0x00, 0x0E, 0x11, 0x1F, 0x10, 0x0E}}, {'p', {0x00, 0x00, 0x1E, 0x11, 0x1E, 0x10, 0x10}},
    {'s', {0x00, 0x00, 0x0E, 0x10, 0x0E, 0x01, 0x1E}}, {'t', {0x08, 0x08, 0x1C, 0x08, 0x08, 0x09, 0x06}},
    {'+', {0x00, 0x04, 0x04, 0x1F, 0x04, 0x04, 0x00}},
};
inline constexpr int kGlyphWidth = 5, kGlyphHeight = 7, kGlyphAdvance = 6;

inline int text_width(std::string_view s, int scale) {
    return s.empty() ? 0 : (static_cast<int>(s.size()) * kGlyphAdvance - 1) * scale;
}

// Text with its top-left corner at (x, y), every font pixel a scale x scale square;
// characters outside the font are left blank.
inline void draw_text(support::Image& image, int x, int y, std::string_view s, Rgb c, int scale) {
    for (std::size_t k = 0; k < s.size(); ++k) {
        const Glyph* glyph =
            std::find_if(std::begin(kLegendFont), std::end(kLegendFont), [&](const Glyph& g) { return g.c == s[k]; });
        if (glyph == std::end(kLegendFont)) continue;
        const int left = x + static_cast<int>(k) * kGlyphAdvance * scale;
        for (int row = 0; row < kGlyphHeight; ++row)
            for (int col = 0; col < kGlyphWidth; ++col)
                if (glyph->rows[row] >> (kGlyphWidth - 1 - col) & 1)
                    fill_rect(image, left + col * scale, y + row * scale, scale, scale, c);
    }
}

// The legend in the image's bottom-left corner: on a dark panel, the colour bar from
// `low` (left) to `high` (right), the two values under its ends ("high+" when
// `saturated`: higher values exist and share the top colour) and the quantity's name
// between them (left out when the image is too narrow for it). Font and bar grow with
// the image, so the labels stay readable on large renders.
inline void draw_legend(support::Image& image, std::uint64_t low, std::uint64_t high, bool saturated,
                        std::string_view quantity) {
    constexpr Rgb kPanel{38, 40, 48}, kText{235, 235, 235};
    const int scale = std::max(1, std::min(image.width, image.height) / 240);
    const int pad = 3 * scale, bar_height = 8 * scale, text_height = kGlyphHeight * scale;
    const std::string lo = std::to_string(low), hi = std::to_string(high) + (saturated ? "+" : "");
    const int labels = text_width(lo, scale) + text_width(quantity, scale) + text_width(hi, scale) + 4 * pad;
    const int bar_width = std::max(1, std::min(std::max(image.width / 3, labels), image.width - 4 * pad));
    const int panel_height = 3 * pad + bar_height + text_height;
    const int x0 = pad, y0 = image.height - pad - panel_height;
    fill_rect(image, x0, y0, bar_width + 2 * pad, panel_height, kPanel);
    const int bar_x = x0 + pad, bar_y = y0 + pad;
    for (int i = 0; i < bar_width; ++i)
        fill_rect(image, bar_x + i, bar_y, 1, bar_height, viridis(bar_width > 1 ? i / (bar_width - 1.0) : 0.0));
    const int text_y = bar_y + bar_height + pad;
    draw_text(image, bar_x, text_y, lo, kText, scale);
    draw_text(image, bar_x + bar_width - text_width(hi, scale), text_y, hi, kText, scale);
    if (labels <= bar_width)
        draw_text(image, bar_x + (bar_width - text_width(quantity, scale)) / 2, text_y, quantity, kText, scale);
}

}  // namespace kdtrav::tool
