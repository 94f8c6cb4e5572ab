// SPDX-License-Identifier: Apache-2.0
// The PNG writer: the file is read back and decoded here (chunk CRCs with a bitwise
// CRC-32, the zlib header, zlib's inflate, which checks the Adler-32 trailer, and an
// un-filter written from the spec), then compared with the pixels; compression of flat
// and of incompressible images.
#include <gtest/gtest.h>
#include <zlib.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <random>
#include <set>
#include <string>

#include "image.hpp"
#include "testkit/scratch_dir.hpp"

namespace kdtrav::support {
namespace {

namespace fs = std::filesystem;

std::uint32_t be32(const std::string& s, std::size_t at) {
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v = (v << 8) | static_cast<unsigned char>(s.at(at + i));
    return v;
}

// Bitwise CRC-32 (no table), to check the writer's (zlib's table-driven one) independently.
std::uint32_t crc32_bitwise(const std::string& bytes) {
    std::uint32_t c = 0xFFFFFFFFu;
    for (unsigned char b : bytes) {
        c ^= b;
        for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
    }
    return ~c;
}

struct Png {
    std::map<std::string, std::string> chunks;  // type -> data (IDAT concatenated)
    std::vector<std::string> order;
    std::string raw;                // inflated scanlines: filter type byte, filtered row
    std::vector<std::uint8_t> rgb;  // the pixels, un-filtered
    std::set<int> filters;          // the filter types the rows use
};

std::string read_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Splits the chunks, checking each CRC; every failure is a test failure.
void read_chunks(const std::string& file, Png& png) {
    ASSERT_GE(file.size(), 8u);
    ASSERT_EQ(file.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
    for (std::size_t at = 8; at < file.size();) {
        ASSERT_LE(at + 12, file.size());
        const std::uint32_t length = be32(file, at);
        ASSERT_LE(at + 12 + length, file.size());
        const std::string type = file.substr(at + 4, 4);
        EXPECT_EQ(be32(file, at + 8 + length), crc32_bitwise(file.substr(at + 4, 4 + length))) << type;
        png.chunks[type] += file.substr(at + 8, length);
        png.order.push_back(type);
        at += 12 + length;
    }
}

// Inflates the zlib stream with zlib itself, which also checks the Adler-32 trailer, and
// requires the stream to end exactly at the end of the data.
void inflate_idat(const std::string& z, std::size_t expected_size, Png& png) {
    ASSERT_GE(z.size(), 2u);
    const auto cmf = static_cast<unsigned char>(z[0]), flg = static_cast<unsigned char>(z[1]);
    EXPECT_EQ(cmf & 0x0F, 8);              // deflate
    EXPECT_LE(cmf >> 4, 7);                // window at most 32 KiB
    EXPECT_EQ((cmf * 256 + flg) % 31, 0);  // header check bits
    EXPECT_EQ(flg & 0x20, 0);              // no preset dictionary
    z_stream stream{};
    ASSERT_EQ(inflateInit(&stream), Z_OK);
    png.raw.assign(expected_size + 1, '\0');  // one spare byte: more data than expected is seen
    stream.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(z.data()));
    stream.avail_in = static_cast<uInt>(z.size());
    stream.next_out = reinterpret_cast<Bytef*>(png.raw.data());
    stream.avail_out = static_cast<uInt>(png.raw.size());
    const int status = inflate(&stream, Z_FINISH);
    inflateEnd(&stream);
    ASSERT_EQ(status, Z_STREAM_END) << (stream.msg != nullptr ? stream.msg : "");
    EXPECT_EQ(stream.avail_in, 0u) << "bytes after the end of the zlib stream";
    png.raw.resize(stream.total_out);
    ASSERT_EQ(png.raw.size(), expected_size);
}

// Reverses PNG filter method 0 (spec section 9) the plain way, byte by byte, with
// a = left, b = above, c = upper left, all 0 outside the image.
int unfilter_predictor(int type, int a, int b, int c) {
    if (type == 1) return a;
    if (type == 2) return b;
    if (type == 3) return (a + b) / 2;
    if (type == 4) {
        const int p = a + b - c, pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
        return pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
    }
    return 0;
}

void unfilter(int width, int height, Png& png) {
    const std::size_t row_bytes = static_cast<std::size_t>(width) * 3;
    png.rgb.assign(row_bytes * height, 0);
    for (std::size_t y = 0; y < static_cast<std::size_t>(height); ++y) {
        const int type = static_cast<unsigned char>(png.raw[y * (row_bytes + 1)]);
        ASSERT_LE(type, 4) << "row " << y;
        png.filters.insert(type);
        for (std::size_t x = 0; x < row_bytes; ++x) {
            const auto at = [&](std::size_t yy, std::size_t xx) {
                return static_cast<int>(png.rgb[yy * row_bytes + xx]);
            };
            const int a = x >= 3 ? at(y, x - 3) : 0, b = y > 0 ? at(y - 1, x) : 0;
            const int c = x >= 3 && y > 0 ? at(y - 1, x - 3) : 0;
            const int filtered = static_cast<unsigned char>(png.raw[y * (row_bytes + 1) + 1 + x]);
            png.rgb[y * row_bytes + x] = static_cast<std::uint8_t>(filtered + unfilter_predictor(type, a, b, c));
        }
    }
}

Png decode(const std::string& path) {
    Png png;
    read_chunks(read_file(path), png);
    const std::string& ihdr = png.chunks["IHDR"];
    if (ihdr.size() != 13) {
        ADD_FAILURE() << "IHDR has " << ihdr.size() << " bytes";
        return png;
    }
    const auto width = static_cast<int>(be32(ihdr, 0)), height = static_cast<int>(be32(ihdr, 4));
    inflate_idat(png.chunks["IDAT"], (static_cast<std::size_t>(width) * 3 + 1) * height, png);
    if (png.raw.size() == (static_cast<std::size_t>(width) * 3 + 1) * height) unfilter(width, height, png);
    return png;
}

Image pattern(int w, int h) {
    Image image(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            image.set(x, y, static_cast<std::uint8_t>(x * 7), static_cast<std::uint8_t>(y * 13),
                      static_cast<std::uint8_t>(x ^ y));
    return image;
}

// Bytes no filter predicts: deflate cannot shrink them, the round trip must still hold.
Image noise(int w, int h) {
    Image image(w, h);
    std::mt19937 rng(7);
    for (std::uint8_t& b : image.rgb) b = static_cast<std::uint8_t>(rng());
    return image;
}

// Smooth shading with hard edges, like a render: rows where each filter type wins.
Image shaded(int w, int h) {
    Image image(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const bool wall = (x / 9 + y / 7) % 3 == 0;
            image.set(x, y, static_cast<std::uint8_t>(wall ? 40 : x * 3 + y), static_cast<std::uint8_t>(y * 2),
                      static_cast<std::uint8_t>(wall ? 200 : (x * y) / 8));
        }
    return image;
}

class PngFile : public testkit::ScratchDirTest {};

TEST(Image, SetWritesRgbAndIgnoresOutOfRange) {
    Image image(3, 2);
    image.set(2, 1, 10, 20, 30);
    EXPECT_EQ(image.rgb[(1 * 3 + 2) * 3 + 0], 10);
    EXPECT_EQ(image.rgb[(1 * 3 + 2) * 3 + 1], 20);
    EXPECT_EQ(image.rgb[(1 * 3 + 2) * 3 + 2], 30);
    const auto before = image.rgb;
    for (const auto& [x, y] : {std::pair{-1, 0}, {0, -1}, {3, 0}, {0, 2}, {1 << 30, 1 << 30}}) image.set(x, y, 1, 2, 3);
    EXPECT_EQ(image.rgb, before);
}

// Writes `image` to a file in the fixture's directory and decodes it back.
Png round_trip(const Image& image, const fs::path& path) {
    std::string error;
    EXPECT_TRUE(write_png(image, path.string(), error)) << error;
    return decode(path.string());
}

TEST_F(PngFile, SmallImageStructure) {
    const Image image = pattern(7, 5);
    const Png png = round_trip(image, dir / "small.png");
    EXPECT_EQ(png.order, (std::vector<std::string>{"IHDR", "IDAT", "IEND"}));
    const std::string& ihdr = png.chunks.at("IHDR");
    ASSERT_EQ(ihdr.size(), 13u);
    EXPECT_EQ(be32(ihdr, 0), 7u);
    EXPECT_EQ(be32(ihdr, 4), 5u);
    EXPECT_EQ(ihdr.substr(8), std::string("\x08\x02\x00\x00\x00", 5));  // 8-bit RGB, deflate, no interlace
    EXPECT_TRUE(png.chunks.at("IEND").empty());
    EXPECT_EQ(png.rgb, image.rgb);
}

// Images of several sizes and kinds decode to their pixels; together their rows use
// every filter type, so each one's un-filtering is checked against the writer's.
TEST_F(PngFile, PixelsSurviveEveryFilterType) {
    std::set<int> filters;
    const std::pair<const char*, Image> images[] = {
        {"pattern", pattern(200, 120)}, {"noise", noise(33, 17)}, {"shaded", shaded(160, 90)},
        {"column", pattern(1, 50)},     {"row", pattern(300, 1)}, {"tall", shaded(2, 400)},
    };
    for (const auto& [name, image] : images) {
        const Png png = round_trip(image, dir / (std::string(name) + ".png"));
        EXPECT_EQ(png.rgb, image.rgb) << name;
        filters.insert(png.filters.begin(), png.filters.end());
    }
    EXPECT_EQ(filters, (std::set<int>{0, 1, 2, 3, 4}));
}

TEST_F(PngFile, OnePixel) {
    Image image(1, 1);
    image.set(0, 0, 255, 0, 128);
    EXPECT_EQ(round_trip(image, dir / "one.png").rgb, image.rgb);
}

// A flat 512 x 512 image is 786,944 bytes of scanlines; deflated, well under 1% of it.
TEST_F(PngFile, FlatImageCompressesToASmallFraction) {
    Image image(512, 512);
    for (int y = 0; y < 512; ++y)
        for (int x = 0; x < 512; ++x) image.set(x, y, 30, 144, 255);
    const fs::path path = dir / "flat.png";
    EXPECT_EQ(round_trip(image, path).rgb, image.rgb);
    EXPECT_LT(fs::file_size(path), (512u * 3 + 1) * 512 / 100);
}

// Noise cannot be compressed; zlib falls back to stored blocks, the file stays near raw.
TEST_F(PngFile, IncompressibleImageStaysNearItsRawSize) {
    const Image image = noise(256, 256);
    const fs::path path = dir / "noise.png";
    EXPECT_EQ(round_trip(image, path).rgb, image.rgb);
    EXPECT_LT(fs::file_size(path), (256u * 3 + 1) * 256 * 101 / 100);
}

TEST_F(PngFile, ErrorsNameThePath) {
    std::string error;
    const std::string missing_dir = (dir / "no_such_dir" / "x.png").string();
    EXPECT_FALSE(write_png(pattern(2, 2), missing_dir, error));
    EXPECT_EQ(error, missing_dir + ": cannot open for writing: No such file or directory");
    const std::string empty = (dir / "empty.png").string();
    EXPECT_FALSE(write_png(Image(0, 4), empty, error));
    EXPECT_EQ(error, empty + ": cannot write an image of size 0x4");
    EXPECT_FALSE(fs::exists(empty));
    if (fs::exists("/dev/full")) {
        EXPECT_FALSE(write_png(pattern(2, 2), "/dev/full", error));
        EXPECT_EQ(error, "/dev/full: write failed: No space left on device");
    }
}

}  // namespace
}  // namespace kdtrav::support
