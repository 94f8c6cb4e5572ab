// SPDX-License-Identifier: Apache-2.0
// Ray and hit files: exact round trips (every bit, including -0, inf and NaN payloads),
// the little-endian packed layout, and the error messages.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>

#include "ray_file.hpp"
#include "testkit/reference.hpp"
#include "testkit/scratch_dir.hpp"

namespace kdtrav::support {
namespace {

namespace fs = std::filesystem;

using testkit::bits;

class RayFile : public testkit::ScratchDirTest {
protected:
    // A file in the scratch directory, named as the readers' messages name it.
    std::string file(const char* name) const { return path(name).string(); }
};

std::vector<Ray> sample_rays() {
    const float inf = std::numeric_limits<float>::infinity();
    std::vector<Ray> rays;
    rays.push_back({{1.0f, 2.0f, 3.0f}, {-0.0f, 0.0f, 1.0f}, 0.0f, inf});
    rays.push_back({{-1e30f, 1e-45f, 0.1f}, {1.0f, -1.0f, 0.5f}, 0.25f, 1e30f});
    rays.push_back({{std::bit_cast<float>(0x7FC01234u), -inf, inf}, {0.0f, 0.0f, 0.0f}, -1.0f, -inf});
    return rays;
}

void expect_same_bits(const Ray& a, const Ray& b) {
    for (int k = 0; k < 3; ++k) {
        EXPECT_EQ(bits(a.org[k]), bits(b.org[k]));
        EXPECT_EQ(bits(a.dir[k]), bits(b.dir[k]));
    }
    EXPECT_EQ(bits(a.tmin), bits(b.tmin));
    EXPECT_EQ(bits(a.tmax), bits(b.tmax));
}

TEST_F(RayFile, RaysRoundTripBitExactly) {
    const auto rays = sample_rays();
    std::string error;
    ASSERT_TRUE(write_rays(file("r.bin"), rays, error)) << error;
    EXPECT_EQ(fs::file_size(file("r.bin")), rays.size() * 32);
    std::vector<Ray> back{Ray{}};  // replaced, not appended to
    ASSERT_TRUE(read_rays(file("r.bin"), back, error)) << error;
    ASSERT_EQ(back.size(), rays.size());
    for (std::size_t i = 0; i < rays.size(); ++i) expect_same_bits(back[i], rays[i]);
}

// ox oy oz dx dy dz tmin tmax, each a little-endian float32.
TEST_F(RayFile, RayLayoutIsPackedLittleEndian) {
    std::string error;
    ASSERT_TRUE(write_rays(file("r.bin"), {Ray{{1.0f, 2.0f, -2.0f}, {0.5f, 0.0f, -0.0f}, 0.0f, 3.0f}}, error));
    EXPECT_EQ(testkit::read_file(file("r.bin")), std::string("\x00\x00\x80\x3F"
                                                             "\x00\x00\x00\x40"
                                                             "\x00\x00\x00\xC0"
                                                             "\x00\x00\x00\x3F"
                                                             "\x00\x00\x00\x00"
                                                             "\x00\x00\x00\x80"
                                                             "\x00\x00\x00\x00"
                                                             "\x00\x00\x40\x40",
                                                             32));
}

TEST_F(RayFile, HitsRoundTripAndLayout) {
    std::vector<Hit> hits(3);
    hits[0].t = 1.5f;
    hits[0].prim = 7;
    hits[0].u = 0.25f;  // not stored
    hits[1].t = std::numeric_limits<float>::infinity();
    hits[1].prim = kNoHit;
    hits[2].t = 2.0f;
    hits[2].prim = 0x01020304u;
    std::string error;
    ASSERT_TRUE(write_hits(file("h.bin"), hits, error)) << error;
    const std::string bytes = testkit::read_file(file("h.bin"));
    ASSERT_EQ(bytes.size(), 24u);
    EXPECT_EQ(bytes.substr(0, 8), std::string("\x00\x00\xC0\x3F\x07\x00\x00\x00", 8));
    EXPECT_EQ(bytes.substr(8, 8), std::string("\x00\x00\x80\x7F\xFF\xFF\xFF\xFF", 8));
    EXPECT_EQ(bytes.substr(16, 8), std::string("\x00\x00\x00\x40\x04\x03\x02\x01", 8));
    std::vector<Hit> back;
    ASSERT_TRUE(read_hits(file("h.bin"), back, error)) << error;
    ASSERT_EQ(back.size(), 3u);
    for (std::size_t i = 0; i < 3; ++i) {
        EXPECT_EQ(bits(back[i].t), bits(hits[i].t));
        EXPECT_EQ(back[i].prim, hits[i].prim);
        EXPECT_EQ(back[i].u, 0.0f);
        EXPECT_EQ(back[i].v, 0.0f);
    }
    EXPECT_FALSE(back[1].found());
}

TEST_F(RayFile, EmptyFilesAreEmptyBatches) {
    std::string error;
    ASSERT_TRUE(write_rays(file("r.bin"), {}, error)) << error;
    ASSERT_TRUE(write_hits(file("h.bin"), {}, error)) << error;
    std::vector<Ray> rays(2);
    std::vector<Hit> hits(2);
    ASSERT_TRUE(read_rays(file("r.bin"), rays, error)) << error;
    ASSERT_TRUE(read_hits(file("h.bin"), hits, error)) << error;
    EXPECT_TRUE(rays.empty());
    EXPECT_TRUE(hits.empty());
}

TEST_F(RayFile, SizeNotAMultipleOfTheRecord) {
    testkit::write_file(file("r.bin"), std::string(33, '\0'));
    std::vector<Ray> rays;
    std::string error;
    EXPECT_FALSE(read_rays(file("r.bin"), rays, error));
    EXPECT_EQ(error, file("r.bin") + ": size 33 is not a multiple of 32 bytes");
    std::vector<Hit> hits;
    EXPECT_FALSE(read_hits(file("r.bin"), hits, error));
    EXPECT_EQ(error, file("r.bin") + ": size 33 is not a multiple of 8 bytes");
}

TEST_F(RayFile, CannotOpen) {
    std::vector<Ray> rays;
    std::vector<Hit> hits;
    std::string error;
    EXPECT_FALSE(read_rays(file("absent.bin"), rays, error));
    EXPECT_EQ(error, file("absent.bin") + ": cannot open: No such file or directory");
    EXPECT_FALSE(read_hits(file("absent.bin"), hits, error));
    EXPECT_EQ(error, file("absent.bin") + ": cannot open: No such file or directory");
    const std::string nested = (dir / "no_dir" / "x.bin").string();
    EXPECT_FALSE(write_rays(nested, sample_rays(), error));
    EXPECT_EQ(error, nested + ": cannot open for writing: No such file or directory");
    EXPECT_FALSE(write_hits(nested, {Hit{}}, error));
    EXPECT_EQ(error, nested + ": cannot open for writing: No such file or directory");
    EXPECT_FALSE(read_rays(dir.string(), rays, error));
    EXPECT_EQ(error, dir.string() + ": cannot read: Is a directory");
}

TEST_F(RayFile, WriteFailure) {
    if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
    std::string error;
    EXPECT_FALSE(write_rays("/dev/full", sample_rays(), error));
    EXPECT_EQ(error, "/dev/full: write failed: No space left on device");
    EXPECT_FALSE(write_hits("/dev/full", std::vector<Hit>(100000), error));
    EXPECT_EQ(error, "/dev/full: write failed: No space left on device");
}

}  // namespace
}  // namespace kdtrav::support
