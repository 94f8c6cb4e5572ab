// SPDX-License-Identifier: Apache-2.0
// The PLY, OBJ and STL readers: round trips through files in every format, fan
// triangulation order, both PLY byte orders, ascii and binary STL alike, every error
// path with its message (file and line, or file and byte offset), absurd header counts,
// a no-crash sweep over truncated and mutated inputs, and real exporters' files from
// Debian's assimp-testmodels when it is installed.
#include <gtest/gtest.h>

#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <random>
#include <string>

#include "mesh.hpp"
#include "testkit/scratch_dir.hpp"

namespace kdtrav::support {
namespace {

namespace fs = std::filesystem;

// ------------------------------------------------------------------ helpers

class MeshFile : public testkit::ScratchDirTest {
protected:
    // Writes the file `name` in the scratch directory; its path.
    std::string write(const std::string& name, const std::string& bytes) const {
        testkit::write_file(path(name), bytes);
        return path(name).string();
    }
};

// Encoding of any arithmetic value in the given byte order, independent of the host's.
template <class T>
void put(std::string& out, T value, std::endian order = std::endian::little) {
    using U = std::conditional_t<sizeof(T) == 1, std::uint8_t,
                                 std::conditional_t<sizeof(T) == 2, std::uint16_t,
                                                    std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>>>;
    const auto bits = std::bit_cast<U>(value);
    for (std::size_t i = 0; i < sizeof(T); ++i) {
        const std::size_t byte = order == std::endian::little ? i : sizeof(T) - 1 - i;
        out.push_back(static_cast<char>((bits >> (8 * byte)) & 0xFF));
    }
}

constexpr std::endian kBothOrders[] = {std::endian::little, std::endian::big};

bool same_bits(const Vec3& a, const Vec3& b) {
    for (int k = 0; k < 3; ++k)
        if (std::bit_cast<std::uint32_t>(a[k]) != std::bit_cast<std::uint32_t>(b[k])) return false;
    return true;
}

void expect_triangle(const Triangle& t, Vec3 a, Vec3 b, Vec3 c) {
    EXPECT_TRUE(same_bits(t.v0, a) && same_bits(t.v1, b) && same_bits(t.v2, c))
        << "got (" << t.v0[0] << "," << t.v0[1] << "," << t.v0[2] << ") (" << t.v1[0] << "," << t.v1[1] << ","
        << t.v1[2] << ") (" << t.v2[0] << "," << t.v2[1] << "," << t.v2[2] << ")";
}

void expect_triangles(const MeshLoadResult& r, const std::vector<Triangle>& expected) {
    ASSERT_TRUE(r.ok) << r.error.message;
    ASSERT_EQ(r.mesh.triangles.size(), expected.size());
    for (std::size_t i = 0; i < expected.size(); ++i)
        expect_triangle(r.mesh.triangles[i], expected[i].v0, expected[i].v1, expected[i].v2);
}

void expect_error(const MeshLoadResult& r, const std::string& message) {
    EXPECT_FALSE(r.ok);
    EXPECT_EQ(r.error.message, message);
}

// Unit square corners, and a pentagon's fifth corner.
const Vec3 P0{0, 0, 0}, P1{1, 0, 0}, P2{1, 1, 0}, P3{0, 1, 0}, P4{0.5f, 2, 0};

// An ascii PLY with float x, y, z and a face list; lines 1-9 are the header.
std::string ascii_ply(std::uint64_t vertices, const std::string& vertex_lines, int faces,
                      const std::string& face_lines) {
    return "ply\nformat ascii 1.0\nelement vertex " + std::to_string(vertices) +
           "\nproperty float x\nproperty float y\nproperty float z\nelement face " + std::to_string(faces) +
           "\nproperty list uchar int vertex_indices\nend_header\n" + vertex_lines + face_lines;
}

const std::string kSquare = "0 0 0\n1 0 0\n1 1 0\n0 1 0\n";  // lines 10-13

// The square's quad as every reader must return it: fanned from its first corner.
const std::vector<Triangle> kSquareTriangles{{P0, P1, P2}, {P0, P2, P3}};

const char* ply_format(std::endian order) {
    return order == std::endian::little ? "binary_little_endian" : "binary_big_endian";
}

// A binary PLY with 4 float vertices (bytes H..H+47) followed by `faces` as raw bytes.
std::string binary_header(int faces, std::endian order = std::endian::little) {
    return "ply\nformat " + std::string(ply_format(order)) +
           " 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\nelement face " +
           std::to_string(faces) + "\nproperty list uchar int vertex_indices\nend_header\n";
}

std::string binary_square_vertices(std::endian order = std::endian::little) {
    std::string out;
    for (const Vec3& p : {P0, P1, P2, P3})
        for (int k = 0; k < 3; ++k) put(out, p[k], order);
    return out;
}

std::string binary_face(const std::vector<int>& indices, std::endian order = std::endian::little) {
    std::string out;
    put(out, static_cast<std::uint8_t>(indices.size()), order);
    for (int i : indices) put(out, static_cast<std::int32_t>(i), order);
    return out;
}

// The shortest decimal that reads back as the same float.
std::string decimal(float value) {
    char buffer[32];
    const auto end = std::to_chars(buffer, buffer + sizeof buffer, value).ptr;
    return {buffer, end};
}

// An ascii STL with one solid. Facet i takes lines 2 + 7i ("facet normal") to 8 + 7i
// ("endfacet"), its vertices lines 4 + 7i to 6 + 7i; "endsolid" is line 2 + 7n.
std::string ascii_stl(const std::vector<Triangle>& triangles) {
    std::string out = "solid test\n";
    for (const Triangle& t : triangles) {
        out += "  facet normal 0 0 1\n    outer loop\n";
        for (const Vec3& v : {t.v0, t.v1, t.v2})
            out += "      vertex " + decimal(v[0]) + " " + decimal(v[1]) + " " + decimal(v[2]) + "\n";
        out += "    endloop\n  endfacet\n";
    }
    return out + "endsolid test\n";
}

// A binary STL: 80-byte header, count, 50-byte records (normal, vertices, attribute).
std::string binary_stl(const std::vector<Triangle>& triangles, const std::string& header = "binary test") {
    std::string out = header;
    out.resize(80, ' ');
    put(out, static_cast<std::uint32_t>(triangles.size()));
    for (const Triangle& t : triangles) {
        for (const Vec3& v : {Vec3{0, 0, 1}, t.v0, t.v1, t.v2})
            for (int k = 0; k < 3; ++k) put(out, v[k]);
        put(out, static_cast<std::uint16_t>(0));
    }
    return out;
}

// ------------------------------------------------------------------ PLY: reading

TEST(Ply, AsciiQuadAndPentagonAreFanTriangulatedInFileOrder) {
    const auto r = parse_ply(ascii_ply(5, kSquare + "0.5 2 0\n", 2, "4 0 1 2 3\n5 0 1 2 4 3\n"), "m.ply");
    ASSERT_TRUE(r.ok) << r.error.message;
    EXPECT_EQ(r.mesh.name, "m.ply");
    ASSERT_EQ(r.mesh.triangles.size(), 5u);
    expect_triangle(r.mesh.triangles[0], P0, P1, P2);
    expect_triangle(r.mesh.triangles[1], P0, P2, P3);
    expect_triangle(r.mesh.triangles[2], P0, P1, P2);
    expect_triangle(r.mesh.triangles[3], P0, P2, P4);
    expect_triangle(r.mesh.triangles[4], P0, P4, P3);
}

TEST(Ply, AsciiSkipsOtherPropertiesAndElementsAndAcceptsCrlf) {
    const std::string text =
        "ply\r\nformat ascii 1.0\r\ncomment made by hand\r\nobj_info test\r\nelement material 2\r\n"
        "property uchar red\r\nproperty list uchar float coefficients\r\nelement vertex 3\r\n"
        "property double nx\r\nproperty int32 x\r\nproperty list ushort uchar extra\r\nproperty float64 y\r\n"
        "property uint8 z\r\nelement face 1\r\nproperty uchar flags\r\nproperty list uint8 uint32 vertex_index\r\n"
        "property list uchar float texcoord\r\nelement edge 1\r\nproperty int a\r\nend_header\r\n"
        "255 2 0.5 0.25\r\n0 0\r\n"  // materials
        "9 1 3 1 2 3 2.5 7\r\n"      // vertex (1, 2.5, 7)
        "-1e3 -2 0 -0.125 0\r\n"     // vertex (-2, -0.125, 0)
        "0.0 3 0 0.5 255\r\n"        // vertex (3, 0.5, 255)
        "7 3 0 1 2 2 0.1 0.2\r\n"    // face
        "42\r\n";                    // edge
    const auto r = parse_ply(text, "crlf.ply");
    ASSERT_TRUE(r.ok) << r.error.message;
    ASSERT_EQ(r.mesh.triangles.size(), 1u);
    expect_triangle(r.mesh.triangles[0], {1, 2.5f, 7}, {-2, -0.125f, 0}, {3, 0.5f, 255});
}

TEST(Ply, FacesMayComeBeforeVertices) {
    const std::string text =
        "ply\nformat ascii 1.0\nelement face 1\nproperty list uchar uint vertex_indices\nelement vertex 3\n"
        "property float x\nproperty float y\nproperty float z\nend_header\n3 2 1 0\n0 0 0\n1 0 0\n1 1 0\n";
    const auto r = parse_ply(text, "m.ply");
    ASSERT_TRUE(r.ok) << r.error.message;
    ASSERT_EQ(r.mesh.triangles.size(), 1u);
    expect_triangle(r.mesh.triangles[0], P2, P1, P0);
}

TEST(Ply, NonFiniteAndOutOfRangeCoordinatesAreParsedNotRejected) {
    const auto r = parse_ply(ascii_ply(3, "nan inf -inf\n1e400 -1e400 1e-400\n+1 0 0\n", 1, "3 0 1 2\n"), "m.ply");
    ASSERT_TRUE(r.ok) << r.error.message;
    const Triangle& t = r.mesh.triangles.at(0);
    EXPECT_TRUE(std::isnan(t.v0[0]));
    EXPECT_EQ(t.v0[1], INFINITY);
    EXPECT_EQ(t.v0[2], -INFINITY);
    EXPECT_EQ(t.v1[0], INFINITY);
    EXPECT_EQ(t.v1[1], -INFINITY);
    EXPECT_EQ(t.v1[2], 0.0f);
    EXPECT_EQ(t.v2[0], 1.0f);
}

TEST(Ply, NoFacesGivesAnEmptyMesh) {
    const auto r = parse_ply(
        "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
        "property float z\nend_header\n1 2 3\n",
        "m.ply");
    ASSERT_TRUE(r.ok) << r.error.message;
    EXPECT_TRUE(r.mesh.triangles.empty());
}

// Every scalar type (sizes 1, 2, 4, 8) in both byte orders, so the big-endian path
// decodes each width as the little-endian one does.
TEST(Ply, BinaryMixedTypesInBothByteOrders) {
    for (const std::endian order : kBothOrders) {
        std::string bytes = "ply\nformat " + std::string(ply_format(order)) +
                            " 1.0\nelement vertex 3\nproperty double x\nproperty uchar red\n"
                            "property float y\nproperty list uchar short junk\nproperty char z\nelement face 1\n"
                            "property int flags\nproperty list uint ushort vertex_index\nelement edge 2\n"
                            "property short a\nend_header\n";
        const double xs[3] = {0.1, -3.0, 1e300};
        const float ys[3] = {0.5f, -0.0f, 7.0f};
        const std::int8_t zs[3] = {-128, 0, 127};
        for (int i = 0; i < 3; ++i) {
            put(bytes, xs[i], order);
            put(bytes, static_cast<std::uint8_t>(200), order);
            put(bytes, ys[i], order);
            put(bytes, static_cast<std::uint8_t>(2), order);
            put(bytes, static_cast<std::int16_t>(-1), order);
            put(bytes, static_cast<std::int16_t>(5), order);
            put(bytes, zs[i], order);
        }
        put(bytes, static_cast<std::int32_t>(-7), order);
        put(bytes, static_cast<std::uint32_t>(3), order);
        for (std::uint16_t i : {2, 0, 1}) put(bytes, i, order);
        put(bytes, static_cast<std::int16_t>(1), order);
        put(bytes, static_cast<std::int16_t>(2), order);
        expect_triangles(parse_ply(bytes, "m.ply"), {{{INFINITY, 7, 127}, {0.1f, 0.5f, -128}, {-3, -0.0f, 0}}});
    }
}

TEST(Ply, BigEndianReadsLikeLittleEndian) {
    const auto little = parse_ply(
        binary_header(2) + binary_square_vertices() + binary_face({0, 1, 2, 3}) + binary_face({3, 2, 1}), "m.ply");
    const std::endian big = std::endian::big;
    const auto r = parse_ply(binary_header(2, big) + binary_square_vertices(big) + binary_face({0, 1, 2, 3}, big) +
                                 binary_face({3, 2, 1}, big),
                             "m.ply");
    expect_triangles(r, little.mesh.triangles);
    expect_triangles(r, {{P0, P1, P2}, {P0, P2, P3}, {P3, P2, P1}});
}

TEST(Ply, BinaryNanBitsPassThroughInBothByteOrders) {
    for (const std::endian order : kBothOrders) {
        std::string bytes = binary_header(1, order) + binary_square_vertices(order) + binary_face({0, 1, 2}, order);
        std::string nan;
        put(nan, 0x7FC00001u, order);
        bytes.replace(binary_header(1, order).size(), 4, nan);  // x of vertex 0: a NaN with a payload
        const auto r = parse_ply(bytes, "m.ply");
        ASSERT_TRUE(r.ok) << r.error.message;
        EXPECT_EQ(std::bit_cast<std::uint32_t>(r.mesh.triangles.at(0).v0[0]), 0x7FC00001u);
    }
}

// ------------------------------------------------------------------ PLY: header errors

TEST(PlyErrors, EmptyBytes) { expect_error(parse_ply("", "m.ply"), "m.ply: file is empty"); }

TEST(PlyErrors, MissingMagic) {
    expect_error(parse_ply("plx\nformat ascii 1.0\nend_header\n", "m.ply"),
                 "m.ply:1: bad header: the file does not start with the line 'ply'");
}

TEST(PlyErrors, NoEndHeader) {
    expect_error(parse_ply("ply\nformat ascii 1.0\nelement vertex 0\n", "m.ply"),
                 "m.ply:3: bad header: no end_header line");
}

TEST(PlyErrors, BadHeaderLines) {
    const std::string start = "ply\nformat ascii 1.0\n";
    expect_error(parse_ply("ply\nformat utf8 1.0\nend_header\n", "m.ply"),
                 "m.ply:2: bad header: unknown format 'utf8'");
    expect_error(parse_ply("ply\nformat ascii 2.0\nend_header\n", "m.ply"),
                 "m.ply:2: bad header: unsupported PLY version '2.0'");
    expect_error(parse_ply("ply\nformat ascii\nend_header\n", "m.ply"),
                 "m.ply:2: bad header: expected 'format <type> 1.0'");
    expect_error(parse_ply(start + "format ascii 1.0\nend_header\n", "m.ply"),
                 "m.ply:3: bad header: second format line");
    expect_error(parse_ply("ply\nelement vertex 0\nend_header\n", "m.ply"),
                 "m.ply:3: bad header: no format line before end_header");
    expect_error(parse_ply(start + "bogus line\nend_header\n", "m.ply"),
                 "m.ply:3: bad header: unknown header keyword 'bogus'");
    expect_error(parse_ply(start + "property float x\nend_header\n", "m.ply"),
                 "m.ply:3: bad header: property before any element");
    expect_error(parse_ply(start + "element vertex many\nend_header\n", "m.ply"),
                 "m.ply:3: bad header: element count 'many' is not a valid count");
    expect_error(parse_ply(start + "element vertex -1\nend_header\n", "m.ply"),
                 "m.ply:3: bad header: element count '-1' is not a valid count");
    expect_error(parse_ply(start + "element vertex\nend_header\n", "m.ply"),
                 "m.ply:3: bad header: expected 'element <name> <count>'");
    expect_error(parse_ply(start + "element vertex 0\nproperty float128 x\nend_header\n", "m.ply"),
                 "m.ply:4: bad header: unknown property type 'float128'");
    expect_error(parse_ply(start + "element vertex 0\nproperty float\nend_header\n", "m.ply"),
                 "m.ply:4: bad header: expected 'property <type> <name>'");
    expect_error(parse_ply(start + "element face 0\nproperty list uchar vertex_indices\nend_header\n", "m.ply"),
                 "m.ply:4: bad header: expected 'property list <count type> <item type> <name>'");
    expect_error(parse_ply(start + "element face 0\nproperty list float int vertex_indices\nend_header\n", "m.ply"),
                 "m.ply:4: bad header: list count type 'float' is not an integer type");
    expect_error(parse_ply(start + "element vertex 0\nproperty float x\nproperty int x\nend_header\n", "m.ply"),
                 "m.ply:5: bad header: second property 'x' in one element");
    expect_error(parse_ply(start + "element vertex 0\nelement vertex 0\nend_header\n", "m.ply"),
                 "m.ply:4: bad header: second element 'vertex'");
    expect_error(parse_ply("ply\nformat ascii 1.0\x01\x02\nend_header\n", "m.ply"),
                 "m.ply:2: bad header: unsupported PLY version '1.0?"
                 "?'");
}

TEST(PlyErrors, MissingOrMistypedRequiredProperties) {
    const std::string start = "ply\nformat ascii 1.0\n";
    expect_error(parse_ply(start + "element vertex 0\nproperty float x\nproperty float y\nend_header\n", "m.ply"),
                 "m.ply:3: element 'vertex' has no scalar property 'z'");
    expect_error(parse_ply(start + "comment\nelement vertex 0\nproperty list uchar float x\nend_header\n", "m.ply"),
                 "m.ply:4: element 'vertex' has no scalar property 'x'");
    expect_error(parse_ply(start + "element face 0\nproperty list uchar int indices\nend_header\n", "m.ply"),
                 "m.ply:3: element 'face' has no integer list property 'vertex_indices' or 'vertex_index'");
    expect_error(parse_ply(start + "element face 0\nproperty int vertex_indices\nend_header\n", "m.ply"),
                 "m.ply:3: element 'face' has no integer list property 'vertex_indices' or 'vertex_index'");
    expect_error(parse_ply(start + "element face 0\nproperty list uchar float vertex_indices\nend_header\n", "m.ply"),
                 "m.ply:3: element 'face' has no integer list property 'vertex_indices' or 'vertex_index'");
}

// A count the file cannot hold is an error at its header line, not a huge allocation.
TEST(PlyErrors, AbsurdHeaderCounts) {
    const std::string ascii = ascii_ply(4000000000, kSquare, 1, "4 0 1 2 3\n");
    expect_error(parse_ply(ascii, "m.ply"),
                 "m.ply:3: element 'vertex' declares 4000000000 records of at least 6 "
                 "bytes, but only 34 bytes follow the header");
    std::string binary = binary_header(1) + binary_square_vertices() + binary_face({0, 1, 2});
    binary.replace(binary.find("vertex 4"), 8, "vertex 4000000000");
    expect_error(parse_ply(binary, "m.ply"),
                 "m.ply:3: element 'vertex' declares 4000000000 records of at least 12 "
                 "bytes, but only 61 bytes follow the header");
    const std::string faces = binary_header(1000000) + binary_square_vertices() + binary_face({0, 1, 2});
    expect_error(parse_ply(faces, "m.ply"),
                 "m.ply:7: element 'face' declares 1000000 records of at least 1 bytes, "
                 "but only 61 bytes follow the header");
    std::string huge = ascii_ply(3, "0 0 0\n1 0 0\n1 1 0\n", 1, "3 0 1 2\n");
    huge.replace(huge.find("vertex 3"), 8, "vertex 99999999999999999999");
    expect_error(parse_ply(huge, "m.ply"),
                 "m.ply:3: bad header: element count '99999999999999999999' is not a valid count");
    std::string many = ascii_ply(3, "0 0 0\n1 0 0\n1 1 0\n", 1, "3 0 1 2\n");
    many.replace(many.find("vertex 3"), 8, "vertex 5000000000");
    expect_error(parse_ply(many, "m.ply"),
                 "m.ply:3: element 'vertex' declares 5000000000 vertices, more than 2^32 - 1");
}

// Records without properties occupy no bytes, so any count of them reads instantly.
TEST(PlyErrors, HugeCountOfEmptyRecordsIsHarmless) {
    const auto r =
        parse_ply("ply\nformat binary_little_endian 1.0\nelement nothing 18000000000000000000\nend_header\n", "m.ply");
    ASSERT_TRUE(r.ok) << r.error.message;
    EXPECT_TRUE(r.mesh.triangles.empty());
}

// ------------------------------------------------------------------ PLY: body errors, ascii

TEST(PlyErrors, AsciiTruncated) {
    expect_error(parse_ply(ascii_ply(4, "0.000 0.000 0.000\n1.000 0.000 0.000\n1.000 1.000 0.000\n", 0, ""), "m.ply"),
                 "m.ply:13: element 'vertex' record 3: unexpected end of file");
    expect_error(parse_ply(ascii_ply(4, kSquare, 2, "4 0 1 2 3\n4 0 1\n"), "m.ply"),
                 "m.ply:16: element 'face' record 1: unexpected end of file");
}

TEST(PlyErrors, AsciiNonNumericToken) {
    expect_error(parse_ply(ascii_ply(4, "0 0 0\n1 abc 0\n1 1 0\n0 1 0\n", 0, ""), "m.ply"),
                 "m.ply:11: element 'vertex' record 1: non-numeric token 'abc'");
    expect_error(parse_ply(ascii_ply(4, kSquare, 1, "4 0 1 2 0x3\n"), "m.ply"),
                 "m.ply:14: element 'face' record 0: non-numeric token '0x3'");
}

TEST(PlyErrors, AsciiFaceIndexOutOfRange) {
    expect_error(parse_ply(ascii_ply(4, kSquare, 2, "3 0 1 2\n3 0 1\n4\n"), "m.ply"),
                 "m.ply:16: element 'face' record 1: face index 4 is out of range (the file has 4 vertices)");
    expect_error(parse_ply(ascii_ply(4, kSquare, 1, "3 0 -1 2\n"), "m.ply"),
                 "m.ply:14: element 'face' record 0: face index -1 is out of range (the file has 4 vertices)");
}

TEST(PlyErrors, AsciiFaceWithFewerThanThreeVertices) {
    expect_error(parse_ply(ascii_ply(4, kSquare, 2, "3 0 1 2\n\n2 0 1\n"), "m.ply"),
                 "m.ply:16: element 'face' record 1: face has 2 vertices, at least 3 are needed");
}

TEST(PlyErrors, AsciiIntegersMustBeIntegersOfTheirType) {
    expect_error(parse_ply(ascii_ply(4, kSquare, 1, "3 0 1.5 2\n"), "m.ply"),
                 "m.ply:14: element 'face' record 0: expected an integer of type int");
    expect_error(parse_ply(ascii_ply(4, kSquare, 1, "256 0 1 2\n"), "m.ply"),
                 "m.ply:14: element 'face' record 0: expected an integer of type uchar");
    expect_error(parse_ply(ascii_ply(4, kSquare, 1, "nan 0 1 2\n"), "m.ply"),
                 "m.ply:14: element 'face' record 0: expected an integer of type uchar");
}

// ------------------------------------------------------------------ PLY: body errors, binary

// The binary body errors below hold in both byte orders, at the same offsets.
TEST(PlyErrors, BinaryFaceIndexOutOfRangeNamesTheByte) {
    for (const std::endian order : kBothOrders) {
        const std::size_t h = binary_header(1, order).size();
        const auto r =
            parse_ply(binary_header(1, order) + binary_square_vertices(order) + binary_face({0, 1, 4}, order), "m.ply");
        // Vertices take 48 bytes, then the count (1 byte) and two 4-byte indices.
        expect_error(r, "m.ply: byte " + std::to_string(h + 48 + 1 + 8) +
                            ": element 'face' record 0: face index 4 is out of range (the file has 4 vertices)");
    }
}

TEST(PlyErrors, BinaryFaceWithFewerThanThreeVertices) {
    for (const std::endian order : kBothOrders) {
        const std::size_t h = binary_header(2, order).size();
        const auto r = parse_ply(binary_header(2, order) + binary_square_vertices(order) +
                                     binary_face({0, 1, 2}, order) + binary_face({0, 1}, order),
                                 "m.ply");
        expect_error(r, "m.ply: byte " + std::to_string(h + 48 + 13) +
                            ": element 'face' record 1: face has 2 vertices, at least 3 are needed");
    }
}

TEST(PlyErrors, BinaryTruncated) {
    for (const std::endian order : kBothOrders) {
        const std::size_t h = binary_header(1, order).size();
        std::string bytes = binary_header(1, order) + binary_square_vertices(order) + binary_face({0, 1, 2, 3}, order);
        bytes.resize(bytes.size() - 2);  // the last index lacks 2 of its 4 bytes
        expect_error(parse_ply(bytes, "m.ply"), "m.ply: byte " + std::to_string(h + 48 + 1 + 12) +
                                                    ": element 'face' record 0: unexpected end of data: 4 bytes "
                                                    "needed, 2 left");
    }
}

// A big-endian count read as little-endian would be 2^24 here: the byte order decides.
TEST(PlyErrors, BigEndianListCountIsBigEndian) {
    const std::string header =
        "ply\nformat binary_big_endian 1.0\nelement face 1\nproperty list uint int vertex_indices\nend_header\n";
    std::string bytes = header;
    put(bytes, 1u, std::endian::big);
    expect_error(parse_ply(bytes, "m.ply"), "m.ply: byte " + std::to_string(header.size()) +
                                                ": element 'face' record 0: face has 1 vertices, at least 3 are "
                                                "needed");
}

// A list count of 4e9 with a few bytes left ends at the first missing item.
TEST(PlyErrors, BinaryHugeListCount) {
    const std::string header =
        "ply\nformat binary_little_endian 1.0\nelement face 1\nproperty list uint int vertex_indices\nend_header\n";
    std::string bytes = header;
    put(bytes, 4000000000u);
    put(bytes, static_cast<std::int32_t>(0));
    expect_error(parse_ply(bytes, "m.ply"), "m.ply: byte " + std::to_string(header.size() + 4) +
                                                ": element 'face' record 0: face index 0 is out of range (the file "
                                                "has 0 vertices)");
    std::string skipped =
        "ply\nformat binary_little_endian 1.0\nelement junk 1\nproperty list uint double d\n"
        "end_header\n";
    const std::size_t at = skipped.size();
    put(skipped, 4000000000u);
    put(skipped, 1.0);
    expect_error(parse_ply(skipped, "m.ply"),
                 "m.ply: byte " + std::to_string(at + 4) +
                     ": element 'junk' record 0: unexpected end of data: 32000000000 bytes needed, 8 left");
}

TEST(PlyErrors, BinaryNegativeListCount) {
    const std::string header =
        "ply\nformat binary_little_endian 1.0\nelement face 1\nproperty list char int vertex_indices\nend_header\n";
    expect_error(parse_ply(header + "\xFF", "m.ply"),
                 "m.ply: byte " + std::to_string(header.size()) + ": element 'face' record 0: negative list count -1");
}

// ------------------------------------------------------------------ OBJ

TEST(Obj, IndexFormsNegativeIndicesAndFanOrder) {
    const std::string text =
        "# a comment\nmtllib x.mtl\no thing\nv 0 0 0\nv 1 0 0\nv 1 1 0  # trailing comment\nv 0 1 0\n"
        "vt 0 0\nvn 0 0 1\ng group\nusemtl red\ns off\nl 1 2\n"
        "f 1 2 3\nf 1/1 3/2 4/3\nf 1/1/1 2/2/2 3/3/3\nf 1//1 3//1 4//1\n"
        "f -4 -3 -2 -1\nv 0.5 2 0\nf 1 2 3 -1 4\n";
    const auto r = parse_obj(text, "m.obj");
    ASSERT_TRUE(r.ok) << r.error.message;
    EXPECT_EQ(r.mesh.name, "m.obj");
    ASSERT_EQ(r.mesh.triangles.size(), 9u);
    expect_triangle(r.mesh.triangles[0], P0, P1, P2);
    expect_triangle(r.mesh.triangles[1], P0, P2, P3);
    expect_triangle(r.mesh.triangles[2], P0, P1, P2);
    expect_triangle(r.mesh.triangles[3], P0, P2, P3);
    expect_triangle(r.mesh.triangles[4], P0, P1, P2);  // -4..-1: the square, fanned
    expect_triangle(r.mesh.triangles[5], P0, P2, P3);
    expect_triangle(r.mesh.triangles[6], P0, P1, P2);  // the pentagon, fanned from its first corner
    expect_triangle(r.mesh.triangles[7], P0, P2, P4);
    expect_triangle(r.mesh.triangles[8], P0, P4, P3);
}

TEST(Obj, CrlfBomTabsAndExtraVertexComponents) {
    const auto r = parse_obj("\xEF\xBB\xBFv\t0 0 0 1\r\nv 1 0 0 0.5 0.5 0.5\r\nv +1 1 0\r\nf\t1 2\t3\r\n", "m.obj");
    ASSERT_TRUE(r.ok) << r.error.message;
    ASSERT_EQ(r.mesh.triangles.size(), 1u);
    expect_triangle(r.mesh.triangles[0], P0, P1, P2);
}

TEST(Obj, NonFiniteCoordinatesAreParsed) {
    const auto r = parse_obj("v nan 0 0\nv inf 0 0\nv 0 -infinity 1e999\nf 1 2 3\n", "m.obj");
    ASSERT_TRUE(r.ok) << r.error.message;
    EXPECT_TRUE(std::isnan(r.mesh.triangles.at(0).v0[0]));
    EXPECT_EQ(r.mesh.triangles[0].v1[0], INFINITY);
    EXPECT_EQ(r.mesh.triangles[0].v2[1], -INFINITY);
    EXPECT_EQ(r.mesh.triangles[0].v2[2], INFINITY);
}

TEST(Obj, OnlyCommentsGiveAnEmptyMesh) {
    const auto r = parse_obj("# nothing\n\n   \n", "m.obj");
    ASSERT_TRUE(r.ok) << r.error.message;
    EXPECT_TRUE(r.mesh.triangles.empty());
}

TEST(ObjErrors, EveryPathNamesFileAndLine) {
    const std::string v3 = "v 0 0 0\nv 1 0 0\nv 1 1 0\n";
    expect_error(parse_obj("", "m.obj"), "m.obj: file is empty");
    expect_error(parse_obj("v 0 0 0\nv 1 x1 0\n", "m.obj"), "m.obj:2: non-numeric token 'x1' in a vertex");
    expect_error(parse_obj("v 1 2 3.1+e2\n", "m.obj"), "m.obj:1: non-numeric token '3.1+e2' in a vertex");
    expect_error(parse_obj(std::string("\xFE\xFF\0v\0 \0\x31", 8), "m.obj"),
                 "m.obj:1: UTF-16 text is not supported (save the file as UTF-8 or ASCII)");
    expect_error(parse_obj("v 0 0 0\n\nv 1 0\n", "m.obj"), "m.obj:3: vertex needs 3 coordinates");
    expect_error(parse_obj(v3 + "f 1 2\n", "m.obj"), "m.obj:4: face has 2 vertices, at least 3 are needed");
    expect_error(parse_obj(v3 + "f\n", "m.obj"), "m.obj:4: face has 0 vertices, at least 3 are needed");
    expect_error(parse_obj(v3 + "f 1 2 4\n", "m.obj"),
                 "m.obj:4: face index 4 is out of range (3 vertices defined so far)");
    expect_error(parse_obj(v3 + "f 0 1 2\n", "m.obj"),
                 "m.obj:4: face index 0 is out of range (3 vertices defined so far)");
    expect_error(parse_obj(v3 + "f -1 -2 -4\n", "m.obj"),
                 "m.obj:4: face index -4 is out of range (3 vertices defined so far)");
    expect_error(parse_obj("v 0 0 0\nf 1 2 3\nv 1 0 0\nv 1 1 0\n", "m.obj"),
                 "m.obj:2: face index 2 is out of range (1 vertices defined so far)");
    expect_error(parse_obj(v3 + "f 1 2 -99999999999999999999\n", "m.obj"),
                 "m.obj:4: bad face vertex '-99999999999999999999' (expected i, i/j, i/j/k or i//k)");
    expect_error(parse_obj(v3 + "f 1/1/1/1 2 3\n", "m.obj"),
                 "m.obj:4: bad face vertex '1/1/1/1' (expected i, i/j, i/j/k or i//k)");
    expect_error(parse_obj(v3 + "f 1 2/a 3\n", "m.obj"),
                 "m.obj:4: bad face vertex '2/a' (expected i, i/j, i/j/k or i//k)");
    expect_error(parse_obj(v3 + "f 1 /2 3\n", "m.obj"),
                 "m.obj:4: bad face vertex '/2' (expected i, i/j, i/j/k or i//k)");
    expect_error(parse_obj(v3 + "f 1 2.0 3\n", "m.obj"),
                 "m.obj:4: bad face vertex '2.0' (expected i, i/j, i/j/k or i//k)");
}

// ------------------------------------------------------------------ STL

// Values an ascii writer must print exactly: a non-terminating binary fraction, -0,
// a subnormal, the largest float; the shortest decimals read back bit for bit.
const std::vector<Triangle> kAwkward{{{0.1f, -0.0f, 1e-40f}, {3.4028235e38f, 1, 2}, {-7.25f, 1e-30f, 5}}, {P0, P1, P2}};

TEST(Stl, AsciiAndBinaryGiveTheSameTriangles) {
    expect_triangles(parse_stl(ascii_stl(kAwkward), "m.stl"), kAwkward);
    expect_triangles(parse_stl(binary_stl(kAwkward), "m.stl"), kAwkward);
}

// Exporters write "solid" into binary headers too; the size 84 + 50 * count decides.
TEST(Stl, BinaryWhoseHeaderStartsWithSolid) {
    expect_triangles(parse_stl(binary_stl(kSquareTriangles, "solid exported by a CAD tool"), "m.stl"),
                     kSquareTriangles);
    expect_triangles(parse_stl(binary_stl({}, "solid"), "m.stl"), {});
}

TEST(Stl, AsciiSeveralSolidsAnyCaseCrlfTabsAndNames) {
    const std::string text =
        "SOLID part one facet\r\n"  // a name may hold a keyword: the rest of the line is skipped
        "FACET NORMAL 0 0 1\r\n\tOUTER LOOP\r\n\tVERTEX 0 0 0\r\n\tVERTEX 1 0 0\r\n\tVERTEX 1 1 0\r\n"
        "\tENDLOOP\r\nENDFACET\r\nENDSOLID part one\r\n"
        "solid empty\nendsolid\n"
        "solid\nfacet normal -0 -0 -1 outer loop vertex 0 0 0 vertex 1 1 0 vertex 0 1 0 endloop endfacet\n"
        "endsolid   \n\n";
    expect_triangles(parse_stl(text, "m.stl"), kSquareTriangles);
}

TEST(Stl, EmptySolidsGiveAnEmptyMesh) {
    expect_triangles(parse_stl("solid nothing\nendsolid nothing\n", "m.stl"), {});
    expect_triangles(parse_stl(binary_stl({}), "m.stl"), {});
}

// As in the PLY and OBJ readers: parsed, not rejected; the builder names the triangle.
TEST(Stl, NonFiniteCoordinatesAreParsed) {
    const auto ascii = parse_stl(
        "solid x\nfacet normal nan 0 0\nouter loop\nvertex nan inf -inf\nvertex 1e400 0 0\nvertex 0 1 0\nendloop\n"
        "endfacet\nendsolid x\n",
        "m.stl");
    ASSERT_TRUE(ascii.ok) << ascii.error.message;
    EXPECT_TRUE(std::isnan(ascii.mesh.triangles.at(0).v0[0]));
    EXPECT_EQ(ascii.mesh.triangles[0].v0[1], INFINITY);
    EXPECT_EQ(ascii.mesh.triangles[0].v0[2], -INFINITY);
    EXPECT_EQ(ascii.mesh.triangles[0].v1[0], INFINITY);
    std::string binary = binary_stl(kSquareTriangles);
    std::string nan;
    put(nan, 0x7FC00001u);
    binary.replace(84 + 12, 4, nan);  // x of record 0's first vertex (after its normal)
    const auto r = parse_stl(binary, "m.stl");
    ASSERT_TRUE(r.ok) << r.error.message;
    EXPECT_EQ(std::bit_cast<std::uint32_t>(r.mesh.triangles.at(0).v0[0]), 0x7FC00001u);
}

TEST(StlErrors, Empty) { expect_error(parse_stl("", "m.stl"), "m.stl: file is empty"); }

// Lines as ascii_stl lays them out: facet i's "facet normal" on 2 + 7i, its vertices on
// 4 + 7i .. 6 + 7i, "endloop" on 7 + 7i.
TEST(StlErrors, AsciiBadKeywordsNameLineAndFacet) {
    const std::string good = ascii_stl(kSquareTriangles);
    const auto with = [&](const std::string& from, const std::string& to, std::size_t nth = 0) {
        std::string bytes = good;
        std::size_t at = bytes.find(from);
        for (std::size_t k = 0; k < nth; ++k) at = bytes.find(from, at + 1);
        return bytes.replace(at, from.size(), to);
    };
    expect_error(parse_stl(with("solid test", "solidity"), "m.stl"), "m.stl:1: expected 'solid', found 'solidity'");
    expect_error(parse_stl(with("facet normal", "facets normal"), "m.stl"),
                 "m.stl:2: expected 'facet' or 'endsolid', found 'facets'");
    expect_error(parse_stl(with("facet normal", "facet norm"), "m.stl"),
                 "m.stl:2: facet 0: expected 'normal', found 'norm'");
    expect_error(parse_stl(with("outer loop", "outer_loop", 1), "m.stl"),
                 "m.stl:10: facet 1: expected 'outer', found 'outer_loop'");
    expect_error(parse_stl(with("outer loop", "outer lop"), "m.stl"), "m.stl:3: facet 0: expected 'loop', found 'lop'");
    expect_error(parse_stl(with("endloop", "end loop"), "m.stl"),
                 "m.stl:7: facet 0: expected 'endloop' (an STL facet "
                 "has exactly 3 vertices), found 'end'");
    expect_error(parse_stl(with("endfacet", "endfacets", 1), "m.stl"),
                 "m.stl:15: facet 1: expected 'endfacet', found 'endfacets'");
    expect_error(parse_stl(with("endsolid test", "endsolid test\nsolids"), "m.stl"),
                 "m.stl:17: expected 'solid', found 'solids'");
}

TEST(StlErrors, AsciiVertexCountsOtherThanThree) {
    const std::string good = ascii_stl(kSquareTriangles);
    std::string four = good;
    four.insert(four.find("    endloop"), "      vertex 0 1 0\n");
    expect_error(parse_stl(four, "m.stl"),
                 "m.stl:7: facet 0: expected 'endloop' (an STL facet has exactly 3 vertices), found 'vertex'");
    std::string two = good;
    const std::size_t third = two.find("vertex 1 1 0");
    two.erase(third, two.find('\n', third) + 1 - third);
    expect_error(parse_stl(two, "m.stl"), "m.stl:6: facet 0: expected 'vertex', found 'endloop'");
}

TEST(StlErrors, AsciiNonNumericTokens) {
    const std::string good = ascii_stl(kSquareTriangles);
    std::string vertex = good;
    vertex.replace(vertex.find("vertex 1 1 0"), 12, "vertex 1 abc 0");
    expect_error(parse_stl(vertex, "m.stl"), "m.stl:6: facet 0: non-numeric token 'abc' in a vertex");
    std::string comma = good;
    comma.replace(comma.rfind("vertex 0 1 0"), 12, "vertex 0 1,5 0");
    expect_error(parse_stl(comma, "m.stl"), "m.stl:13: facet 1: non-numeric token '1,5' in a vertex");
    std::string normal = good;
    normal.replace(normal.find("normal 0 0 1"), 12, "normal 0 0 z");
    expect_error(parse_stl(normal, "m.stl"), "m.stl:2: facet 0: non-numeric token 'z' in a facet normal");
    std::string missing = good;
    missing.replace(missing.find("vertex 1 0 0"), 12, "vertex 1 0");
    expect_error(parse_stl(missing, "m.stl"), "m.stl:6: facet 0: non-numeric token 'vertex' in a vertex");
}

// Every cut through a facet ends at a located "unexpected end of file".
TEST(StlErrors, AsciiTruncated) {
    const std::string good = ascii_stl(kSquareTriangles);
    const auto cut_before = [&](const std::string& text, std::size_t nth = 0) {
        std::size_t at = good.find(text);
        for (std::size_t k = 0; k < nth; ++k) at = good.find(text, at + 1);
        return good.substr(0, at);
    };
    expect_error(parse_stl(" \n\t", "m.stl"), "m.stl:2: unexpected end of file: expected 'solid'");
    expect_error(parse_stl("solid x\n", "m.stl"), "m.stl:2: unexpected end of file: expected 'facet' or 'endsolid'");
    expect_error(parse_stl(cut_before("endsolid"), "m.stl"),
                 "m.stl:16: unexpected end of file: expected 'facet' or 'endsolid'");
    expect_error(parse_stl(cut_before("vertex 1 0 0"), "m.stl"),
                 "m.stl:5: facet 0: unexpected end of file: expected 'vertex'");
    expect_error(parse_stl(cut_before("1 1 0"), "m.stl"),
                 "m.stl:6: facet 0: unexpected end of file: expected a number");
    expect_error(parse_stl(cut_before("endfacet", 1), "m.stl"),
                 "m.stl:15: facet 1: unexpected end of file: expected 'endfacet'");
}

TEST(StlErrors, BinaryCountMustMatchTheSize) {
    const std::string good = binary_stl(kSquareTriangles);  // 84 + 2 * 50 = 184 bytes
    expect_error(parse_stl(good.substr(0, 174), "m.stl"),
                 "m.stl: byte 80: binary STL declares 2 triangles (184 bytes), but the file has 174 bytes: record 1 "
                 "at byte 134 is truncated");
    expect_error(parse_stl(good + "xyz", "m.stl"),
                 "m.stl: byte 80: binary STL declares 2 triangles (184 bytes), but "
                 "the file has 187 bytes: 3 bytes follow the last record");
    std::string huge = good.substr(0, 84);
    huge.replace(80, 4, "\xFF\xFF\xFF\xFF");
    expect_error(parse_stl(huge, "m.stl"),
                 "m.stl: byte 80: binary STL declares 4294967295 triangles (214748364834 "
                 "bytes), but the file has 84 bytes: record 0 at byte 84 is truncated");
    expect_error(parse_stl(good.substr(0, 83), "m.stl"),
                 "m.stl: byte 0: too short for a binary STL: the header and triangle count take 84 bytes, the file "
                 "has 83");
    expect_error(parse_stl(std::string("\0\0\0", 3), "m.stl"),
                 "m.stl: byte 0: too short for a binary STL: the header and triangle count take 84 bytes, the file "
                 "has 3");
}

// A "solid" header with a wrong count fails as ascii; the message adds why it is not
// binary either, since a truncated binary file is the likelier story.
TEST(StlErrors, BinaryWithSolidHeaderAndWrongCount) {
    const std::string bytes = binary_stl(kSquareTriangles, "solid part").substr(0, 174);
    expect_error(parse_stl(bytes, "m.stl"),
                 "m.stl:1: unexpected end of file: expected 'facet' or 'endsolid' (nor is it binary STL: byte 80: "
                 "binary STL declares 2 triangles (184 bytes), but the file has 174 bytes: record 1 at byte 134 is "
                 "truncated)");
}

// ------------------------------------------------------------------ load_mesh and files

TEST_F(MeshFile, MissingFile) {
    const std::string path = (dir / "absent.ply").string();
    expect_error(load_mesh(path), path + ": cannot open: No such file or directory");
}

TEST_F(MeshFile, DirectoryIsNotAMesh) {
    const auto r = load_mesh(dir.string());
    EXPECT_FALSE(r.ok);
    EXPECT_EQ(r.error.message.rfind(dir.string() + ": cannot read:", 0), 0u) << r.error.message;
}

TEST_F(MeshFile, EmptyFiles) {
    for (const char* name : {"empty.ply", "empty.obj", "empty.stl"}) {
        const std::string path = write(name, "");
        expect_error(load_mesh(path), path + ": file is empty");
    }
}

TEST_F(MeshFile, AsciiPlyRoundTrip) {
    const std::string path = write("square.ply", ascii_ply(4, kSquare, 1, "4 0 1 2 3\n"));
    const auto r = load_mesh(path);
    ASSERT_TRUE(r.ok) << r.error.message;
    EXPECT_EQ(r.mesh.name, path);
    ASSERT_EQ(r.mesh.triangles.size(), 2u);
    expect_triangle(r.mesh.triangles[0], P0, P1, P2);
    expect_triangle(r.mesh.triangles[1], P0, P2, P3);
}

TEST_F(MeshFile, BinaryPlyRoundTrip) {
    const std::string path = write(
        "square.ply", binary_header(2) + binary_square_vertices() + binary_face({0, 1, 2, 3}) + binary_face({3, 2, 1}));
    const auto r = load_mesh(path);
    ASSERT_TRUE(r.ok) << r.error.message;
    ASSERT_EQ(r.mesh.triangles.size(), 3u);
    expect_triangle(r.mesh.triangles[0], P0, P1, P2);
    expect_triangle(r.mesh.triangles[1], P0, P2, P3);
    expect_triangle(r.mesh.triangles[2], P3, P2, P1);
}

// The square written in each format and read back through load_mesh: the same triangles.
TEST_F(MeshFile, RoundTripInEveryFormat) {
    const std::endian big = std::endian::big;
    const std::pair<std::string, std::string> files[] = {
        {"ascii.ply", ascii_ply(4, kSquare, 1, "4 0 1 2 3\n")},
        {"little.ply", binary_header(1) + binary_square_vertices() + binary_face({0, 1, 2, 3})},
        {"big.ply", binary_header(1, big) + binary_square_vertices(big) + binary_face({0, 1, 2, 3}, big)},
        {"square.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n"},
        {"ascii.stl", ascii_stl(kSquareTriangles)},
        {"binary.stl", binary_stl(kSquareTriangles)},
    };
    for (const auto& [name, bytes] : files) {
        SCOPED_TRACE(name);
        const std::string path = write(name, bytes);
        const auto r = load_mesh(path);
        expect_triangles(r, kSquareTriangles);
        EXPECT_EQ(r.mesh.name, path);
    }
}

TEST_F(MeshFile, ErrorsFromFilesNameThePath) {
    const std::string path = write("bad.ply", ascii_ply(4, kSquare, 1, "3 0 1 9\n"));
    expect_error(load_mesh(path),
                 path + ":14: element 'face' record 0: face index 9 is out of range (the file has 4 vertices)");
    const std::string obj = write("bad.obj", "v 0 0 0\nf 1 1 1 q\n");
    expect_error(load_mesh(obj), obj + ":2: bad face vertex 'q' (expected i, i/j, i/j/k or i//k)");
    const std::string stl = write("bad.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0\n");
    expect_error(load_mesh(stl), stl + ":5: facet 0: unexpected end of file: expected a number");
    const std::string binary = write("bad.STL", binary_stl(kSquareTriangles).substr(0, 100));
    expect_error(load_mesh(binary), binary +
                                        ": byte 80: binary STL declares 2 triangles (184 bytes), but the file "
                                        "has 100 bytes: record 0 at byte 84 is truncated");
}

TEST_F(MeshFile, FormatChosenByContentThenExtension) {
    const std::string ply_named_obj = write("really_ply.obj", ascii_ply(4, kSquare, 1, "3 0 1 2\n"));
    EXPECT_TRUE(load_mesh(ply_named_obj).ok) << load_mesh(ply_named_obj).error.message;
    const std::string upper = write("UPPER.OBJ", "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 3\n");
    EXPECT_TRUE(load_mesh(upper).ok) << load_mesh(upper).error.message;
    const std::string obj_named_ply = write("really_obj.ply", "v 0 0 0\n");
    expect_error(load_mesh(obj_named_ply),
                 obj_named_ply + ":1: bad header: the file does not start with the line 'ply'");
    // STL by content whatever the name: an OBJ reader would skip every STL line and
    // return an empty mesh.
    expect_triangles(load_mesh(write("really_stl.obj", ascii_stl(kSquareTriangles))), kSquareTriangles);
    expect_triangles(load_mesh(write("binary_stl.dat", binary_stl(kSquareTriangles))), kSquareTriangles);
    const std::string stl_by_name = write("UPPER.STL", "not a mesh");
    expect_error(load_mesh(stl_by_name), stl_by_name + ":1: expected 'solid', found 'not'");
    const std::string unknown = write("mesh.dat", "v 0 0 0\n");
    expect_error(load_mesh(unknown), unknown +
                                         ": unknown mesh format: not PLY or STL by content, and the name does "
                                         "not end in .ply, .obj or .stl");
}

// ------------------------------------------------------------------ robustness sweep

// Every prefix and many byte mutations of valid files: the parser must return (ok or
// an error naming the file) without crashing; under ASan this also checks reads.
void sweep(const std::string& valid, MeshLoadResult (*parser)(const std::string&, const std::string&)) {
    const auto parse = [parser](const std::string& bytes) { return parser(bytes, "f"); };
    const auto check = [](const MeshLoadResult& r) {
        if (!r.ok) {
            EXPECT_EQ(r.error.message.rfind("f:", 0), 0u) << r.error.message;
        }
    };
    for (std::size_t n = 0; n <= valid.size(); ++n) check(parse(valid.substr(0, n)));
    std::mt19937 rng(12345);
    for (int round = 0; round < 3000; ++round) {
        std::string bytes = valid;
        const int edits = 1 + static_cast<int>(rng() % 4);
        for (int e = 0; e < edits; ++e) bytes[rng() % bytes.size()] = static_cast<char>(rng() & 0xFF);
        check(parse(bytes));
    }
}

TEST(MeshRobustness, TruncationsAndMutationsNeverCrash) {
    for (const std::endian order : kBothOrders)
        sweep(binary_header(2, order) + binary_square_vertices(order) + binary_face({0, 1, 2, 3}, order) +
                  binary_face({3, 2, 1}, order),
              parse_ply);
    sweep(ascii_ply(5, kSquare + "0.5 2 0\n", 2, "4 0 1 2 3\n5 0 1 2 4 3\n"), parse_ply);
    sweep("v 0 0 0\nv 1 0 0\nv 1 1 0\nvt 0 0\nf 1/1 2//3 3/1/1 -1\nf -3 -2 -1\n", parse_obj);
    sweep(ascii_stl(kAwkward), parse_stl);
    sweep(binary_stl(kAwkward, "solid"), parse_stl);
}

// ------------------------------------------------------------------ real exporters' files

// Debian's assimp-testmodels, when installed (never copied into this repository): STL
// from 3ds Max, trueSpace and Blender, ascii files with several solids, and PLY files,
// some malformed, which must fail with a located message rather than a wrong mesh.
const fs::path kAssimpModels = "/usr/share/assimp/models";

TEST(AssimpModels, StlFilesReadAsTheirExportersWrote) {
    if (!fs::is_directory(kAssimpModels / "STL")) GTEST_SKIP() << "assimp-testmodels is not installed";
    const std::pair<const char*, std::size_t> counts[] = {
        {"STL/3DSMaxExport.STL", 2000},
        {"STL/Spider_binary.stl", 1368},
        {"STL/Spider_ascii.stl", 1368},
        {"STL/Wuson.stl", 3732},
        {"STL/sphereWithHole.stl", 285},
        {"STL/triangle.stl", 1},
        {"STL/triangle_with_two_solids.stl", 2},
        {"STL/triangle_with_empty_solid.stl", 1},
        {"STL/formatDetection", 1},  // no extension: STL by content
    };
    for (const auto& [file, triangles] : counts) {
        const auto r = load_mesh((kAssimpModels / file).string());
        ASSERT_TRUE(r.ok) << r.error.message;
        EXPECT_EQ(r.mesh.triangles.size(), triangles) << file;
    }
    // The spider in both forms: the ascii one has 6 decimals, so equal to 1e-6.
    const auto ascii = load_mesh((kAssimpModels / "STL/Spider_ascii.stl").string());
    const auto binary = load_mesh((kAssimpModels / "STL/Spider_binary.stl").string());
    ASSERT_EQ(ascii.mesh.triangles.size(), binary.mesh.triangles.size());
    for (std::size_t i = 0; i < ascii.mesh.triangles.size(); ++i) {
        const Triangle &a = ascii.mesh.triangles[i], &b = binary.mesh.triangles[i];
        for (int k = 0; k < 3; ++k) {
            EXPECT_NEAR(a.v0[k], b.v0[k], 1e-6) << i;
            EXPECT_NEAR(a.v1[k], b.v1[k], 1e-6) << i;
            EXPECT_NEAR(a.v2[k], b.v2[k], 1e-6) << i;
        }
    }
}

TEST(AssimpModels, PlyFilesReadOrFailWithALocation) {
    if (!fs::is_directory(kAssimpModels / "PLY")) GTEST_SKIP() << "assimp-testmodels is not installed";
    const auto ascii = load_mesh((kAssimpModels / "PLY/cube.ply").string());
    expect_triangles(load_mesh((kAssimpModels / "PLY/cube_binary.ply").string()), ascii.mesh.triangles);
    EXPECT_EQ(ascii.mesh.triangles.size(), 12u);
    EXPECT_EQ(load_mesh((kAssimpModels / "PLY/cube_uv.ply").string()).mesh.triangles.size(), 12u);
    EXPECT_TRUE(load_mesh((kAssimpModels / "PLY/points.ply").string()).ok);  // vertices only: an empty mesh
    const auto error = [](const char* file) { return load_mesh((kAssimpModels / file).string()).error.message; };
    const std::string at = kAssimpModels.string() + "/";
    // A header line that lost its "comment" keyword.
    EXPECT_EQ(error("PLY/Wuson.ply"), at + "PLY/Wuson.ply:3: bad header: unknown header keyword 'Created'");
    // A list property the body does not have: its count would be the next vertex's x.
    EXPECT_EQ(error("PLY/issue623.ply"),
              at + "PLY/issue623.ply:14: element 'vertex' record 0: expected an integer of type uchar");
    // 70051 records of 31 bytes need 2171581 bytes; the file is 69 bytes short.
    EXPECT_EQ(error("PLY/pond.0.ply"), at + "PLY/pond.0.ply:3: element 'vertex' declares 70051 records of at least "
                                            "31 bytes, but only 2171512 bytes follow the header");
    EXPECT_EQ(error("invalid/empty.ply"), at + "invalid/empty.ply: file is empty");
}

}  // namespace
}  // namespace kdtrav::support
