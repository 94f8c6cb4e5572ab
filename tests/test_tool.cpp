// SPDX-License-Identifier: Apache-2.0
// The `kdtrav` command-line tool, run as a program: its output, files and exit status.
//
// The binary is found through KDTRAV_TOOL_PATH (set by tools/CMakeLists.txt), the
// KDTRAV_TOOL environment variable, or next to the tests directory of the build.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
#include <iostream>
#include <iterator>
#include <map>
#include <numbers>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "testkit/scratch_dir.hpp"

namespace {

namespace fs = std::filesystem;
using kdtrav::testkit::read_file;
using kdtrav::testkit::write_file;

std::string tool_path() {
    if (const char* env = std::getenv("KDTRAV_TOOL")) return env;
#ifdef KDTRAV_TOOL_PATH
    return KDTRAV_TOOL_PATH;
#else
    return (fs::read_symlink("/proc/self/exe").parent_path().parent_path() / "kdtrav").string();
#endif
}

std::string quoted(const std::string& s) { return "'" + s + "'"; }

struct ToolRun {
    int status = -1;
    std::string out, err;
};

// Each test runs the tool in a scratch directory of its own.
class ToolTest : public kdtrav::testkit::ScratchDirTest {
public:
    using ScratchDirTest::path;

    // Runs `kdtrav ARGS` in the scratch directory (args are already shell-quoted).
    ToolRun run(const std::string& args) const {
        const fs::path out = path("stdout.txt"), err = path("stderr.txt");
        const std::string command = "cd " + quoted(dir.string()) + " && " + quoted(tool_path()) + " " + args + " >" +
                                    quoted(out.string()) + " 2>" + quoted(err.string());
        const int raw = std::system(command.c_str());
        ToolRun r;
        r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
        r.out = read_file(out);
        r.err = read_file(err);
        return r;
    }

    // A small OBJ: a closed octahedron subdivided into a sphere-like mesh, an axis-aligned
    // floor grid on the plane y = 0 with vertices on a 0.5 lattice (flat cells, rays in
    // split planes), and a fan of thin triangles; about 600 triangles.
    std::string write_mesh() const {
        std::ostringstream obj;
        int vertex_count = 0;
        const auto v = [&](double x, double y, double z) {
            obj << "v " << x << " " << y << " " << z << "\n";
            return ++vertex_count;
        };
        const int n = 12;  // floor: n x n quads
        const int floor0 = vertex_count + 1;
        for (int i = 0; i <= n; ++i)
            for (int j = 0; j <= n; ++j) v(-3.0 + 0.5 * i, 0.0, -3.0 + 0.5 * j);
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j) {
                const int a = floor0 + i * (n + 1) + j;
                obj << "f " << a << " " << a + 1 << " " << a + n + 2 << " " << a + n + 1 << "\n";  // a quad
            }
        const int rings = 10, slices = 16;
        const int top = v(0.0, 2.5, 0.0);
        const int ring0 = vertex_count + 1;
        for (int r = 1; r < rings; ++r)
            for (int s = 0; s < slices; ++s) {
                const double theta = std::numbers::pi * r / rings, phi = 2.0 * std::numbers::pi * s / slices;
                v(std::sin(theta) * std::cos(phi), 1.5 + std::cos(theta), std::sin(theta) * std::sin(phi));
            }
        const int bottom = v(0.0, 0.5, 0.0);
        const auto ring = [&](int r, int s) { return ring0 + (r - 1) * slices + (s % slices); };
        for (int s = 0; s < slices; ++s) {
            obj << "f " << top << " " << ring(1, s + 1) << " " << ring(1, s) << "\n";
            for (int r = 1; r + 1 < rings; ++r)
                obj << "f " << ring(r, s) << " " << ring(r, s + 1) << " " << ring(r + 1, s + 1) << " " << ring(r + 1, s)
                    << "\n";
            obj << "f " << bottom << " " << ring(rings - 1, s) << " " << ring(rings - 1, s + 1) << "\n";
        }
        const int hub = v(2.0, 1.0, 2.0);
        for (int k = 0; k < 24; ++k) {
            const int a = v(2.0 + std::cos(k * 0.26), 1.0 + 0.01 * k, 2.0 + std::sin(k * 0.26));
            const int b = v(2.0 + std::cos(k * 0.26 + 0.2), 1.0, 2.0 + std::sin(k * 0.26 + 0.2));
            obj << "f " << hub << " " << a << " " << b << "\n";
        }
        const fs::path file = path("mesh.obj");
        write_file(file, obj.str());
        return file.string();
    }

    std::vector<std::string> variants() const {
        const ToolRun r = run("variants");
        EXPECT_EQ(r.status, 0) << r.err;
        std::vector<std::string> names;
        std::istringstream lines(r.out);
        for (std::string line; std::getline(lines, line);)
            if (!line.empty()) names.push_back(line);
        return names;
    }
};

struct HitRecord {
    float t;
    std::uint32_t prim;
};

std::vector<HitRecord> hit_records(const std::string& bytes) {
    std::vector<HitRecord> hits(bytes.size() / 8);
    std::memcpy(hits.data(), bytes.data(), hits.size() * 8);
    return hits;
}

std::string ray_record(std::initializer_list<float> values) {
    std::string bytes(32, '\0');
    std::memcpy(bytes.data(), std::data(values), 32);
    return bytes;
}

TEST_F(ToolTest, VariantsListsTheRegistry) {
    const std::vector<std::string> names = variants();
    EXPECT_NE(std::find(names.begin(), names.end(), "recursive-direction"), names.end());
    EXPECT_NE(std::find(names.begin(), names.end(), "brute-force"), names.end());
}

TEST_F(ToolTest, HelpExitsZero) {
    for (const char* args : {"--help", "help", "help trace", "trace --help", "bench -h"}) {
        const ToolRun r = run(args);
        EXPECT_EQ(r.status, 0) << args << ": " << r.err;
        EXPECT_NE(r.out.find("usage"), std::string::npos) << args;
    }
}

// Every variant answers random rays with the bits brute force gives (docs/contract.md,
// D), so the hit files are byte-identical.
TEST_F(ToolTest, TraceMatchesBruteForceOnRandomRays) {
    const std::string mesh = quoted(write_mesh());
    const ToolRun rays = run("rays " + mesh + " --kind random --count 4000 --seed 7 -o rays.bin");
    ASSERT_EQ(rays.status, 0) << rays.err;
    ASSERT_EQ(fs::file_size(path("rays.bin")), 4000u * 32);

    const ToolRun reference = run("trace " + mesh + " --rays rays.bin --out brute.bin --variant brute-force");
    ASSERT_EQ(reference.status, 0) << reference.err;
    const std::string expected = read_file(path("brute.bin"));
    ASSERT_EQ(expected.size(), 4000u * 8);
    std::size_t found = 0;
    for (const HitRecord& h : hit_records(expected)) found += h.prim != 0xFFFFFFFFu;
    EXPECT_GT(found, 1000u);  // the origins are inside the bounding box, most rays hit

    for (const std::string& variant : variants()) {
        const ToolRun r = run("trace " + mesh + " --rays rays.bin --out hits.bin --variant " + variant);
        ASSERT_EQ(r.status, 0) << variant << ": " << r.err;
        EXPECT_TRUE(read_file(path("hits.bin")) == expected) << variant << " differs from brute-force";

        // Any-hit finds a hit exactly when closest-hit does.
        const ToolRun any = run("trace " + mesh + " --rays rays.bin --out any.bin --any-hit --variant " + variant);
        ASSERT_EQ(any.status, 0) << variant << ": " << any.err;
        const std::vector<HitRecord> closest = hit_records(expected),
                                     any_hits = hit_records(read_file(path("any.bin")));
        ASSERT_EQ(any_hits.size(), closest.size());
        for (std::size_t i = 0; i < closest.size(); ++i)
            ASSERT_EQ(any_hits[i].prim == 0xFFFFFFFFu, closest[i].prim == 0xFFFFFFFFu) << variant << " ray " << i;
    }
}

TEST_F(ToolTest, TraceMatchesBruteForceOnPrimaryRays) {
    const std::string mesh = quoted(write_mesh());
    ASSERT_EQ(run("rays " + mesh + " --kind primary --count 3000 -o rays.bin").status, 0);
    ASSERT_EQ(fs::file_size(path("rays.bin")), 3000u * 32);
    ASSERT_EQ(run("trace " + mesh + " --rays rays.bin -o brute.bin --variant brute-force").status, 0);
    ASSERT_EQ(run("trace " + mesh + " --rays rays.bin -o hits.bin").status, 0);
    EXPECT_TRUE(read_file(path("hits.bin")) == read_file(path("brute.bin")));
}

// Malformed rays are answered as misses, not crashes.
TEST_F(ToolTest, MalformedRaysAreMisses) {
    const std::string mesh = quoted(write_mesh());
    const float inf = INFINITY, nan = NAN;
    write_file(path("rays.bin"), ray_record({0.1f, 1.3f, 5, 0, 0, -1, 0, inf}) +  // well-formed, hits the sphere
                                     ray_record({0, 1, 5, 0, 0, 0, 0, inf}) +     // zero direction
                                     ray_record({nan, 1, 5, 0, 0, -1, 0, inf}) +
                                     ray_record({0, 1, 5, 0, 0, -1, 2, 1}) +  // tmin > tmax
                                     ray_record({0, 1, 5, 0, 0, -1, -1, inf}));
    for (const std::string& variant : variants()) {
        const ToolRun r = run("trace " + mesh + " --rays rays.bin -o hits.bin --variant " + variant);
        ASSERT_EQ(r.status, 0) << r.err;
        const std::vector<HitRecord> hits = hit_records(read_file(path("hits.bin")));
        ASSERT_EQ(hits.size(), 5u);
        EXPECT_NE(hits[0].prim, 0xFFFFFFFFu) << variant;
        EXPECT_NEAR(hits[0].t, 4.03f, 0.1f) << variant;
        for (int i = 1; i < 5; ++i) EXPECT_EQ(hits[i].prim, 0xFFFFFFFFu) << variant << " ray " << i;
        EXPECT_NE(r.out.find("4, the first is ray 1"), std::string::npos) << "counted and located: " << r.out;
    }
}

TEST_F(ToolTest, UsageErrorsExitTwoWithAMessage) {
    const std::string mesh = quoted(write_mesh());
    const char* const cases[][2] = {
        {"frob", "frob"},
        {"trace", "MESH"},
        {"trace @MESH --rays r.bin", "--out"},
        {"trace @MESH --rays r.bin --out h.bin --variant nope", "brute-force"},  // lists the valid names
        {"render @MESH -o x.png --size 80x", "--size"},
        {"render @MESH -o x.png --shade rainbow", "--shade"},
        {"render @MESH -o x.png --shade cost --cost joules", "--cost"},
        {"render @MESH -o x.png --cost tests", "--cost"},  // --cost without --shade cost
        {"demo @MESH --cost joules", "--cost"},
        {"rays @MESH --kind random --count 5 -o r.bin --json", "--json"},  // prints no figures
        {"variants --json", "--json"},
        {"rays @MESH --kind sideways -o r.bin", "--kind"},
        {"rays @MESH --kind random --count 0 -o r.bin", "--count"},
        {"info @MESH --frob", "--frob"},
        {"info @MESH extra", "extra"},
        {"bench @MESH --repeat 0", "--repeat"},
        {"bench @MESH --repeat", "--repeat"},
        {"variants --size 1x1", "--size"},
        {"bench @MESH --packets 3", "--packets: '3' is not a packet width"},
        {"bench @MESH --packets 4,32", "--packets: '32'"},
        {"bench @MESH --packets 8,8", "given twice"},
        {"bench @MESH --packets", "--packets"},
        {"render @MESH -o x.png --packets 2", "--packets: '2'"},
        {"render @MESH -o x.png --packets 4,8", "one width"},
        {"render @MESH -o x.png --packets 4 --variant ropes", "not both"},
        {"bench @MESH --rays random --order tiles", "--order"},
        {"bench @MESH --order diagonal", "--order"},
        {"rays @MESH --kind random -o r.bin --order tiles", "--order"},
        {"trace @MESH --rays r.bin --out h.bin --threads 0", "--threads: '0' is not an integer in [1, 256]"},
        {"trace @MESH --rays r.bin --out h.bin --threads two", "--threads: 'two'"},
        {"bench @MESH --threads 257", "--threads: '257'"},
        {"bench @MESH --threads -1", "--threads"},
        {"bench @MESH --variant stream-8,nope", "unknown variant 'nope'"},
        {"bench @MESH --variant stream-8,,ropes", "empty name"},
        {"bench @MESH --variant ropes,ropes", "ropes given twice"},
    };
    for (const auto& c : cases) {
        std::string args = c[0];
        if (const std::size_t at = args.find("@MESH"); at != std::string::npos) args.replace(at, 5, mesh);
        const ToolRun r = run(args);
        EXPECT_EQ(r.status, 2) << args << "\n" << r.err;
        EXPECT_NE(r.err.find(c[1]), std::string::npos) << args << ": message does not mention " << c[1] << "\n"
                                                       << r.err;
    }
}

TEST_F(ToolTest, MissingMeshExitsOneNamingTheFile) {
    for (const std::string command : {"info", "build", "render", "bench"}) {
        const std::string args =
            command + " " + quoted(path("no_such_mesh.ply").string()) + (command == "render" ? " -o x.png" : "");
        const ToolRun r = run(args);
        EXPECT_EQ(r.status, 1) << args << "\n" << r.err;
        EXPECT_NE(r.err.find("no_such_mesh.ply"), std::string::npos) << r.err;
    }
}

TEST_F(ToolTest, MalformedMeshExitsOneNamingTheFile) {
    write_file(path("bad.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n");
    const ToolRun r = run("info bad.obj");
    EXPECT_EQ(r.status, 1) << r.err;
    EXPECT_NE(r.err.find("bad.obj"), std::string::npos) << r.err;
}

TEST_F(ToolTest, TruncatedRayFileIsAnError) {
    const std::string mesh = quoted(write_mesh());
    write_file(path("short.bin"), ray_record({0, 1, 5, 0, 0, -1, 0, 10}) + std::string(8, '\0'));  // 40 bytes
    const ToolRun r = run("trace " + mesh + " --rays short.bin --out hits.bin");
    EXPECT_EQ(r.status, 1) << r.err;
    EXPECT_NE(r.err.find("short.bin"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(path("hits.bin")));

    const ToolRun bench = run("bench " + mesh + " --rays short.bin --repeat 1");
    EXPECT_EQ(bench.status, 1) << bench.err;
    EXPECT_NE(bench.err.find("short.bin"), std::string::npos) << bench.err;
}

TEST_F(ToolTest, UnwritableOutputExitsOne) {
    const std::string mesh = quoted(write_mesh());
    const ToolRun r =
        run("rays " + mesh + " --kind random --count 10 -o " + quoted(path("no/such/dir/r.bin").string()));
    EXPECT_EQ(r.status, 1) << r.err;
    EXPECT_NE(r.err.find("r.bin"), std::string::npos) << r.err;
}

TEST_F(ToolTest, RenderWritesAPng) {
    const std::string mesh = quoted(write_mesh());
    for (const char* shade : {"normal", "distance", "cost", "cost --cost tests"}) {
        const ToolRun r = run("render " + mesh + " -o img.png --size 64x48 --shade " + shade);
        ASSERT_EQ(r.status, 0) << r.err;
        const std::string png = read_file(path("img.png"));
        ASSERT_GT(png.size(), 8u);
        EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
    }
}

TEST_F(ToolTest, InfoAndBenchReportTheTree) {
    const std::string mesh = quoted(write_mesh());
    const ToolRun info = run("info " + mesh);
    ASSERT_EQ(info.status, 0) << info.err;
    for (const char* field : {"nodes", "leaves", "empty leaves", "depth", "references per triangle", "SAH cost",
                              "bytes per triangle", "recursive-direction"})
        EXPECT_NE(info.out.find(field), std::string::npos) << field;

    const ToolRun bench = run("bench " + mesh + " --size 32x32 --repeat 1 --any-hit --json");
    ASSERT_EQ(bench.status, 0) << bench.err;
    EXPECT_EQ(bench.out.front(), '{');
    EXPECT_NE(bench.out.find("\"cpu_mrays_per_second\""), std::string::npos);
    EXPECT_NE(bench.err.find("Mrays/s"), std::string::npos);  // the table moves to stderr with --json
}

// --packets W runs packet-W beside recursive-direction (its reference), every lane's hit
// bit-identical to it, in both ray orders; with Embree, rtcIntersectW of the same width.
TEST_F(ToolTest, BenchPacketsRunBesideTheReference) {
    const std::string mesh = quoted(write_mesh());
    for (const char* order : {"rows", "tiles"}) {
        const ToolRun r =
            run("bench " + mesh + " --size 30x17 --repeat 1 --any-hit --packets 4,8,16 --order " + order + " --json");
        ASSERT_EQ(r.status, 0) << r.err;
        for (const char* who : {"recursive-direction", "packet-4", "packet-8", "packet-16"})
            EXPECT_NE(r.out.find(std::string("\"who\": \"") + who + "\""), std::string::npos) << who;
        EXPECT_EQ(r.out.find("\"who\": \"ropes\""), std::string::npos) << "--packets narrows the default set";
        EXPECT_NE(r.out.find("\"packet_width\": 16"), std::string::npos);
        std::istringstream table(r.err);
        int identical = 0;  // the speed table's agreement column
        for (std::string line; std::getline(table, line);)
            if (line.starts_with("packet-")) {
                identical += line.find("identical") != std::string::npos;
                EXPECT_EQ(line.find("differ"), std::string::npos) << order << ": " << line;
            }
        EXPECT_EQ(identical, 6) << r.err;  // 3 widths x 2 queries
    }
    // Shadow rays: one per primary hit, towards a light above the mesh.
    const ToolRun shadow = run("bench " + mesh + " --rays shadow --size 30x17 --repeat 1 --any-hit --packets 4 --json");
    ASSERT_EQ(shadow.status, 0) << shadow.err;
    EXPECT_NE(shadow.out.find("\"ray_kind\": \"shadow 30x17\""), std::string::npos) << shadow.out;
    EXPECT_EQ(shadow.err.find("differ"), std::string::npos) << shadow.err;

    const ToolRun peer = run("bench " + mesh + " --size 30x17 --repeat 1 --packets 8 --peer embree --json");
    if (peer.err.find("built without Embree") != std::string::npos) GTEST_SKIP() << "built without Embree";
    ASSERT_EQ(peer.status, 0) << peer.err;
    EXPECT_NE(peer.out.find("\"who\": \"embree-8\""), std::string::npos) << peer.out;
    EXPECT_NE(peer.out.find("\"cpu_speed_vs_embree_same_width\""), std::string::npos) << peer.out;
    EXPECT_NE(peer.err.find("vs embree-N"), std::string::npos) << peer.err;
    // rtcIntersect8 answers every ray as rtcIntersect1 does: the same hit % and agreement.
    std::map<std::string, std::vector<std::string>> columns;  // who -> hit %, agreement
    std::istringstream table(peer.err);
    for (std::string line; std::getline(table, line);) {
        std::istringstream words(line);
        std::vector<std::string> w{std::istream_iterator<std::string>(words), {}};
        if (w.size() > 5 && w[1] == "closest-hit" && (w[0] == "embree" || w[0] == "embree-8"))
            columns[w[0]] = std::vector<std::string>(w.begin() + 4, w.end());
    }
    ASSERT_EQ(columns.size(), 2u) << peer.err;
    EXPECT_EQ(columns["embree-8"], columns["embree"]) << peer.err;
}

// Threads and streams change how rays are traced, never what they hit: the hit files of
// 1, 2 and 3 threads are byte-identical, for a single-ray, a packet and a stream variant,
// on more rays than one thread's chunk (tools/tracing.hpp, kThreadChunk).
TEST_F(ToolTest, TraceHitsDoNotDependOnThreads) {
    const std::string mesh = quoted(write_mesh());
    ASSERT_EQ(run("rays " + mesh + " --kind random --count 10001 --seed 3 -o rays.bin").status, 0);
    ASSERT_EQ(run("trace " + mesh + " --rays rays.bin -o reference.bin --variant recursive-direction").status, 0);
    const std::string expected = read_file(path("reference.bin"));
    ASSERT_EQ(expected.size(), 10001u * 8);
    for (const char* variant : {"recursive-direction", "packet-8", "stream-4", "stream-8"})
        for (const char* threads : {"1", "2", "3"})
            for (const char* query : {"", " --any-hit"}) {
                const std::string out = std::string("hits-") + variant + "-" + threads + ".bin";
                const ToolRun r = run("trace " + mesh + " --rays rays.bin -o " + out + " --variant " + variant +
                                      " --threads " + threads + query + " --json");
                ASSERT_EQ(r.status, 0) << variant << " " << threads << ": " << r.err;
                EXPECT_NE(r.out.find(std::string("\"threads\": ") + threads), std::string::npos) << r.out;
                if (*query) continue;
                EXPECT_TRUE(read_file(path(out)) == expected) << variant << " on " << threads << " threads";
            }
    const ToolRun bench = run("bench " + mesh +
                              " --size 40x30 --repeat 1 --threads 2 --any-hit --variant "
                              "recursive-direction,stream-8 --json");
    ASSERT_EQ(bench.status, 0) << bench.err;
    EXPECT_NE(bench.out.find("\"threads\": 2"), std::string::npos) << bench.out;
    EXPECT_NE(bench.err.find("2 threads"), std::string::npos) << bench.err;
    EXPECT_NE(bench.out.find("\"who\": \"stream-8\""), std::string::npos) << bench.out;
    EXPECT_EQ(bench.out.find("\"who\": \"ropes\""), std::string::npos) << "the list narrows the set";
    EXPECT_EQ(bench.err.find("differ"), std::string::npos) << bench.err;
}

// Packets change how rays are traced, never what they hit: the same image.
TEST_F(ToolTest, RenderWithPacketsIsTheSameImage) {
    const std::string mesh = quoted(write_mesh());
    ASSERT_EQ(run("render " + mesh + " -o single.png --size 45x31 --variant recursive-direction").status, 0);
    for (const char* width : {"4", "8", "16"}) {
        const ToolRun r = run("render " + mesh + " -o packets.png --size 45x31 --packets " + width);
        ASSERT_EQ(r.status, 0) << r.err;
        EXPECT_NE(r.out.find("packet-" + std::string(width)), std::string::npos) << r.out;
        EXPECT_EQ(read_file(path("packets.png")), read_file(path("single.png"))) << "--packets " << width;
    }
}

// --order tiles: the same rays as rows, 8x8 tiles in row order and Z order inside, so
// rays 0-15 are the 4x4 block at the top-left corner; cut tiles at the edges keep
// their pixels.
TEST_F(ToolTest, TileOrderIsAPermutationOfRows) {
    const std::string mesh = quoted(write_mesh());
    const auto records = [&](const std::string& order, const std::string& size) {
        const ToolRun r = run("rays " + mesh + " --kind primary --size " + size + " --order " + order + " -o r.bin");
        EXPECT_EQ(r.status, 0) << r.err;
        const std::string bytes = read_file(path("r.bin"));
        std::vector<std::string> rays;
        for (std::size_t i = 0; i + 32 <= bytes.size(); i += 32) rays.push_back(bytes.substr(i, 32));
        return rays;
    };
    const std::vector<std::string> rows = records("rows", "16x16"), tiles = records("tiles", "16x16");
    ASSERT_EQ(tiles.size(), 256u);
    const int block[16][2] = {{0, 0}, {1, 0}, {0, 1}, {1, 1}, {2, 0}, {3, 0}, {2, 1}, {3, 1},
                              {0, 2}, {1, 2}, {0, 3}, {1, 3}, {2, 2}, {3, 2}, {2, 3}, {3, 3}};
    for (int k = 0; k < 16; ++k) EXPECT_EQ(tiles[k], rows[block[k][1] * 16 + block[k][0]]) << "ray " << k;
    EXPECT_EQ(tiles[64], rows[8]) << "the second tile starts at pixel (8, 0)";
    for (const std::string size : {"16x16", "13x10"}) {
        std::vector<std::string> a = records("rows", size), b = records("tiles", size);
        EXPECT_NE(a, b) << size;
        std::sort(a.begin(), a.end());
        std::sort(b.begin(), b.end());
        EXPECT_EQ(a, b) << size;
    }
}

// kdtrav verify: every variant clean on the test mesh, and the per-variant table (the
// counts) the same whether one thread or two check the rays.
TEST_F(ToolTest, VerifyIsCleanAndIndependentOfThreads) {
    const std::string mesh = quoted(write_mesh());
    const ToolRun one = run("verify " + mesh + " --rays 256 --seed 7 --threads 1");
    if (one.err.find("without the exact oracle") != std::string::npos) GTEST_SKIP() << "built without the oracle";
    ASSERT_EQ(one.status, 0) << one.out << one.err;
    EXPECT_NE(one.out.find("no violations"), std::string::npos) << one.out;
    const ToolRun two = run("verify " + mesh + " --rays 256 --seed 7 --threads 2");
    ASSERT_EQ(two.status, 0) << two.out << two.err;
    const auto table = [](const std::string& out) {  // from the header row to the RC line
        const std::size_t from = out.find("\nvariant "), to = out.find("RC (builder)");
        return from < to && to != std::string::npos ? out.substr(from, to - from) : std::string();
    };
    EXPECT_FALSE(table(one.out).empty()) << one.out;
    EXPECT_EQ(table(one.out), table(two.out));
    EXPECT_NE(one.out.find("recursive-direction"), std::string::npos);
}

// The part of a verify report that does not depend on the machine: every line but the
// one with the wall times (and thread and shard counts).
std::string without_timings(const std::string& text) {
    std::istringstream lines(text);
    std::string kept;
    for (std::string line; std::getline(lines, line);)
        if (line.rfind("wall time", 0) != 0) kept += line + "\n";
    return kept;
}

// The same for the JSON document: without the "threads" field and "wall_seconds" object.
std::string json_without_timings(const std::string& json) {
    std::istringstream lines(json);
    std::string kept;
    bool in_seconds = false;
    for (std::string line; std::getline(lines, line);) {
        if (line.find("\"wall_seconds\": {") != std::string::npos) in_seconds = true;
        if (!in_seconds && line.find("\"threads\": ") == std::string::npos) kept += line + "\n";
        if (in_seconds && line.find('}') != std::string::npos) in_seconds = false;
    }
    return kept;
}

// Runs shards 1..n of `args` with -o shard<I>.json; true when each wrote its file.
bool run_shards(const ToolTest& t, const std::string& args, int n);

// kdtrav verify --shard I/N -o FILE and --merge: the merge of the shards prints exactly
// the unsharded run's report and JSON (all but the timings), for a clean run of every
// variant and for a broken variant with violations (the first 16 listed come from the
// shards in ray order, whatever order the files are given in: in the last run, from
// shards 1 and 2); shard 3 of the second run crosses the ray generator's block boundary (5120).
// The first violation's --ray reproducer finds it again.
TEST_F(ToolTest, VerifyShardsMergeToTheUnshardedRun) {
    const std::string mesh = quoted(write_mesh());
    const std::pair<std::string, int> runs[] = {
        {"--rays 1500 --seed 7", 0},
        {"--rays 6000 --seed 7 --variant broken-early-exit", 1},
        {"--rays 240 --seed 7 --variant broken-early-exit", 1},  // fewer than 16 violations per shard
    };
    for (const auto& [args, status] : runs) {
        const ToolRun whole = run("verify " + mesh + " " + args + " --threads 2 --json");
        if (whole.err.find("without the exact oracle") != std::string::npos) GTEST_SKIP() << "built without the oracle";
        ASSERT_EQ(whole.status, status) << args << "\n" << whole.err;
        for (int i = 1; i <= 3; ++i) {
            const ToolRun shard = run("verify " + mesh + " " + args + " --threads 1 --shard " + std::to_string(i) +
                                      "/3 -o shard" + std::to_string(i) + ".json");
            ASSERT_TRUE(shard.status == 0 || shard.status == status) << shard.out << shard.err;
            ASSERT_TRUE(fs::exists(path("shard" + std::to_string(i) + ".json"))) << shard.err;
        }
        const ToolRun merged = run("verify --merge shard3.json shard1.json shard2.json --json");
        ASSERT_EQ(merged.status, status) << merged.err;
        EXPECT_EQ(without_timings(merged.err), without_timings(whole.err)) << args;
        EXPECT_EQ(json_without_timings(merged.out), json_without_timings(whole.out)) << args;
        EXPECT_NE(merged.err.find("wall time summed over 3 shards"), std::string::npos) << merged.err;
        if (status == 0) {
            EXPECT_NE(merged.err.find("no violations"), std::string::npos) << merged.err;
            continue;
        }
        // The first violation's reproducer, as printed, finds the same violation.
        const std::size_t at = merged.err.find("  reproduce: kdtrav verify ");
        ASSERT_NE(at, std::string::npos) << merged.err;
        const std::size_t line_start = merged.err.rfind('\n', at - 1) + 1;
        const std::string violation = merged.err.substr(line_start, at - line_start);
        const std::size_t from = at + std::string("  reproduce: kdtrav verify ").size();
        const std::string command = merged.err.substr(from, merged.err.find('\n', from) - from);
        const ToolRun again = run("verify " + command);
        EXPECT_EQ(again.status, 1) << command << "\n" << again.out << again.err;
        EXPECT_NE(again.out.find(violation), std::string::npos) << command << "\n" << violation << "\n" << again.out;
    }
}

// --merge refuses shard sets that are not one complete run, naming the file and what is
// wrong, with exit status 1 and never a crash. Each case makes shards 1..3 of a small
// run (shard<I>.json), spoils them, and lists the files given to --merge.
struct RefusalCase {
    const char* name;
    const char* files;     // given to --merge
    const char* expected;  // in the message
    std::function<void(const ToolTest&)> spoil;
};

class VerifyMergeRefuses : public ToolTest, public ::testing::WithParamInterface<RefusalCase> {};

const std::string kShardRun = "--rays 300 --seed 5 --variant recursive-direction --threads 1";

bool run_shards(const ToolTest& t, const std::string& args, int n) {
    bool ok = true;
    for (int i = 1; i <= n; ++i) {
        const std::string file = "shard" + std::to_string(i) + ".json";
        t.run(args + " --shard " + std::to_string(i) + "/" + std::to_string(n) + " -o " + file);
        ok = ok && fs::exists(t.path(file));
    }
    return ok;
}

void replace_in_file(const fs::path& file, const std::string& from, const std::string& to) {
    std::string text = read_file(file);
    const std::size_t at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    write_file(file, text.replace(at, from.size(), to));
}

TEST_P(VerifyMergeRefuses, WithAClearMessage) {
    const RefusalCase& c = GetParam();
    const std::string mesh = quoted(write_mesh());
    const ToolRun probe = run("verify " + mesh + " --rays 1 --variant recursive-direction");
    if (probe.err.find("without the exact oracle") != std::string::npos) GTEST_SKIP() << "built without the oracle";
    ASSERT_TRUE(run_shards(*this, "verify " + mesh + " " + kShardRun, 3));
    ASSERT_EQ(run("verify --merge shard1.json shard2.json shard3.json").status, 0);  // the control
    c.spoil(*this);
    const ToolRun r = run(std::string("verify --merge ") + c.files);
    EXPECT_EQ(r.status, 1) << r.err;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << r.err;
    EXPECT_EQ(r.out, "");
    std::cout << "[" << c.name << "] " << r.err;
}

// A shard of the same run with another setting, made in a subdirectory and copied over.
void other_shard(const ToolTest& t, const std::string& args) {
    const std::string mesh = quoted(t.path("mesh.obj").string());
    t.run("verify " + mesh + " " + args + " --shard 2/3 -o other.json");
    fs::rename(t.path("other.json"), t.path("shard2.json"));
}

const RefusalCase kRefusals[] = {
    {"truncated", "shard1.json shard2.json shard3.json", "kdtrav verify: shard2.json: truncated: ",
     [](const ToolTest& t) {
         const std::string text = read_file(t.path("shard2.json"));
         write_file(t.path("shard2.json"), text.substr(0, text.size() / 2));
     }},
    {"empty", "shard1.json shard2.json shard3.json",
     "shard3.json: truncated: ", [](const ToolTest& t) { write_file(t.path("shard3.json"), ""); }},
    {"not JSON", "shard1.json shard2.json shard3.json", "shard2.json: not valid JSON: expected a value, found 'P'",
     [](const ToolTest& t) { write_file(t.path("shard2.json"), "PLY is not JSON\n"); }},
    {"nested too deep", "shard1.json shard2.json shard3.json",
     "shard2.json: not valid JSON: nested deeper than 64 levels at byte 64 (line 1, column 65)",
     [](const ToolTest& t) { write_file(t.path("shard2.json"), std::string(100000, '[')); }},
    {"JSON, not a result", "shard1.json shard2.json shard3.json",
     "shard1.json: (document): not a kdtrav verify result file",
     [](const ToolTest& t) { write_file(t.path("shard1.json"), "{\"command\": \"bench\", \"rays\": 300}"); }},
    {"another format version", "shard1.json shard2.json shard3.json",
     "shard3.json: result_format_version: format version 2; this kdtrav",
     [](const ToolTest& t) {
         replace_in_file(t.path("shard3.json"), "\"result_format_version\": 1", "\"result_format_version\": 2");
     }},
    {"another seed", "shard1.json shard2.json shard3.json",
     "shard2.json: not a shard of the run shard1.json is from: the seed is 6 in shard2.json, 5 in shard1.json",
     [](const ToolTest& t) { other_shard(t, "--rays 300 --seed 6 --variant recursive-direction"); }},
    {"another ray count", "shard1.json shard2.json shard3.json", "the ray count is 301 in shard2.json, 300",
     [](const ToolTest& t) { other_shard(t, "--rays 301 --seed 5 --variant recursive-direction"); }},
    {"another variant", "shard1.json shard2.json shard3.json", "the variant selection is ropes in shard2.json",
     [](const ToolTest& t) { other_shard(t, "--rays 300 --seed 5 --variant ropes"); }},
    {"another mesh", "shard1.json shard2.json shard3.json",
     "shard2.json: not a shard of the run shard1.json is from: the mesh digest",
     [](const ToolTest& t) {
         replace_in_file(t.path("mesh.obj"), "v -3 0 -3\n", "v -3 0.25 -3\n");  // one vertex moved
         other_shard(t, kShardRun);
     }},
    {"another shard count", "shard1.json shard2.json shard3.json", "the shard count is 4 in shard3.json, 3",
     [](const ToolTest& t) {
         t.run("verify " + quoted(t.path("mesh.obj").string()) + " " + kShardRun + " --shard 3/4 -o shard3.json");
     }},
    {"duplicated shard", "shard1.json shard2.json shard3.json shard2.json",
     "shard2.json: shard 2/3 is given twice (also shard2.json)", [](const ToolTest&) {}},
    {"missing shard", "shard3.json shard1.json",
     "shard 2/3 is missing: the run shard3.json is from has 3 shards, 2 given", [](const ToolTest&) {}},
    {"a count that does not add up", "shard1.json shard2.json shard3.json",
     "shard2.json: violations: not the sum of the counts (0)",
     [](const ToolTest& t) { replace_in_file(t.path("shard2.json"), "\"violations\": 0", "\"violations\": 1"); }},
    {"a range not its own", "shard1.json shard2.json shard3.json",
     "shard2.json: shard: covers rays [0, 200), but shard 2/3 of 300 rays is [100, 200)",
     [](const ToolTest& t) { replace_in_file(t.path("shard2.json"), "\"first_ray\": 100", "\"first_ray\": 0"); }},
    {"a negative count", "shard1.json shard2.json shard3.json",
     "shard3.json: variants[0].checked.T: expected an unsigned integer below 2^64, found -4",
     [](const ToolTest& t) {
         std::string text = read_file(t.path("shard3.json"));
         const std::size_t at = text.find("\"T\": ", text.find("\"variants\""));
         write_file(t.path("shard3.json"), text.replace(at, text.find(',', at) - at, "\"T\": -4"));
     }},
    {"no such file", "shard1.json shard2.json shard4.json", "shard4.json: cannot open: No such file",
     [](const ToolTest&) {}},
};

INSTANTIATE_TEST_SUITE_P(Cases, VerifyMergeRefuses, ::testing::ValuesIn(kRefusals),
                         [](const ::testing::TestParamInfo<RefusalCase>& info) {
                             std::string name = info.param.name;
                             for (char& ch : name)
                                 if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                             return name;
                         });

// Hostile input: every prefix of a shard file, and the file with each of many single
// bytes changed, is refused or merged, never a crash; a refusal names the file.
TEST_F(ToolTest, VerifyMergeSurvivesDamagedShards) {
    const std::string mesh = quoted(write_mesh());
    const ToolRun probe = run("verify " + mesh + " --rays 1 --variant recursive-direction");
    if (probe.err.find("without the exact oracle") != std::string::npos) GTEST_SKIP() << "built without the oracle";
    ASSERT_TRUE(run_shards(*this, "verify " + mesh + " " + kShardRun, 2));
    const std::string good = read_file(path("shard2.json"));
    const std::string bytes[] = {"\"", "{", "[", "}", "0", "-", "\\", "\x01", "9", "e", ",", " "};
    int refused = 0, cases = 0;
    for (std::size_t at = 0; at < good.size(); at += 23) {
        for (const std::string& variant :
             {good.substr(0, at), std::string(good).replace(at, 1, bytes[(at / 23) % std::size(bytes)])}) {
            write_file(path("shard2.json"), variant);
            const ToolRun r = run("verify --merge shard1.json shard2.json");
            ++cases;
            ASSERT_TRUE(r.status == 0 || r.status == 1) << "status " << r.status << " at byte " << at << "\n" << r.err;
            if (r.status == 1) {
                ++refused;
                EXPECT_EQ(r.err.rfind("kdtrav verify: shard2.json: ", 0), 0u) << r.err;
            }
        }
    }
    EXPECT_GT(refused, cases / 2);
    std::cout << refused << " of " << cases << " damaged shard files refused, none crashed\n";
}

TEST_F(ToolTest, VersionPrintsTheVersion) {
    const ToolRun dash = run("--version");
    ASSERT_EQ(dash.status, 0) << dash.err;
    ASSERT_EQ(dash.out.rfind("kdtrav ", 0), 0u) << dash.out;
    EXPECT_GT(dash.out.size(), std::string("kdtrav \n").size()) << dash.out;
    const ToolRun command = run("version");
    ASSERT_EQ(command.status, 0) << command.err;
    EXPECT_EQ(command.out, dash.out);
}

// Every command that prints figures has --json: stdout holds one JSON object that
// starts with the fields every document carries (docs/format.md), and the text report
// moves to stderr.
TEST_F(ToolTest, EveryJsonDocumentCarriesTheVersions) {
    const std::string mesh = quoted(write_mesh());
    ASSERT_EQ(run("rays " + mesh + " --kind random --count 100 -o rays.bin").status, 0);
    const ToolRun version = run("--version");
    const std::string tool_version = version.out.substr(7, version.out.find('\n') - 7);  // after "kdtrav "
    const std::pair<std::string, std::string> cases[] = {
        {"version", "version"},
        {"info", "info " + mesh},
        {"build", "build " + mesh},
        {"trace", "trace " + mesh + " --rays rays.bin -o hits.bin"},
        {"render", "render " + mesh + " -o img.png --size 32x24 --shade cost"},
        {"demo", "demo " + mesh + " --size 32x24"},
        {"bench", "bench " + mesh + " --size 16x16 --repeat 1 --variant recursive-direction"},
        {"verify", "verify " + mesh + " --rays 16 --threads 1"},
    };
    for (const auto& [command, args] : cases) {
        const ToolRun r = run(args + " --json");
        if (command == "verify" && r.err.find("without the exact oracle") != std::string::npos) continue;
        ASSERT_EQ(r.status, 0) << args << "\n" << r.err;
        ASSERT_FALSE(r.out.empty()) << args;
        EXPECT_EQ(r.out.front(), '{') << args;
        EXPECT_EQ(r.out[r.out.find_last_not_of('\n')], '}') << args;  // one document, nothing after it
        EXPECT_NE(r.out.find("\"tool_version\": \"" + tool_version + "\""), std::string::npos) << args << "\n" << r.out;
        EXPECT_NE(r.out.find("\"schema_version\": 1"), std::string::npos) << args;
        EXPECT_NE(r.out.find("\"command\": \"" + command + "\""), std::string::npos) << args;
        if (command != "version") {
            EXPECT_FALSE(r.err.empty()) << args << ": the text report belongs on stderr";
        }
    }
}

// The default command's job: the shaded image and, beside it, the heat map of the
// traversal work per pixel (with its legend), a different picture.
TEST_F(ToolTest, DemoWritesTheCostHeatMapBesideTheImage) {
    const std::string mesh = quoted(write_mesh());
    const ToolRun r = run("demo " + mesh + " --size 64x48");
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find("kdtrav-cost.png"), std::string::npos) << r.out;
    const std::string shaded = read_file(path("kdtrav.png")), cost = read_file(path("kdtrav-cost.png"));
    const std::string signature("\x89PNG\r\n\x1a\n", 8);
    ASSERT_GT(cost.size(), 8u);
    EXPECT_EQ(cost.substr(0, 8), signature);
    EXPECT_EQ(shaded.substr(0, 8), signature);
    EXPECT_NE(cost, shaded);

    // -o moves both; the heat map keeps the image's name with -cost.
    ASSERT_EQ(run("demo " + mesh + " --size 64x48 -o view.png --cost tests").status, 0);
    EXPECT_TRUE(fs::exists(path("view.png")));
    EXPECT_TRUE(fs::exists(path("view-cost.png")));
}

}  // namespace
