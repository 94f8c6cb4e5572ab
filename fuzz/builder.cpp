// SPDX-License-Identifier: Apache-2.0
// Fuzz harness: the builder under hostile configurations. Bytes -> up to 48 triangles, a
// BuildConfig whose every field may be at or beyond its limits (costs and the empty bonus
// NaN, infinite, negative, huge; max_depth 0, 1, kMaxTreeDepth and past it; a reference
// budget below 1, NaN or huge; bins 0, 1, 256, 257, UINT32_MAX; a method value that names
// no method), an arena from empty to larger than required_bytes, at any of the 8
// alignments, holding any garbage -> build(). Whatever the configuration (docs/contract.md):
//   - invalid vertices are refused first, naming the first bad triangle (BT);
//   - an arena of required_bytes() or more builds: required_bytes is a true upper bound;
//   - a refusal for memory says so (arena_too_small, bytes_needed = required_bytes) only
//     when the arena is smaller than that, and leaves no tree;
//   - a built tree lies in the arena's first bytes_used <= required bytes, passes
//     validate_tree, keeps the resolved depth and reference limits, references every
//     triangle that touches a leaf's closed cell (RC, by the exact oracle), and is the
//     same bits in an arena of another size and content (the builder reads nothing it
//     did not write);
//   - progress is reported from 0 to 1, never backwards.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <memory>
#include <vector>

#include "fuzz_bytes.hpp"
#include "properties.hpp"
#include "testkit/describe.hpp"

namespace {

using namespace kdtrav;

// Builds needing more arena than this are only asked to refuse a smaller arena.
constexpr std::size_t kMaxArena = std::size_t{16} << 20;

[[noreturn]] void fail(const char* what, const std::vector<Triangle>& triangles, const BuildConfig& config) {
    std::fprintf(stderr,
                 "builder: %s\nconfig: traversal_cost %a intersection_cost %a empty_bonus %a max_depth %u "
                 "reference_budget %a method %u bins %u\nscene: %s\n",
                 what, config.traversal_cost, config.intersection_cost, config.empty_bonus, config.max_depth,
                 config.reference_budget, static_cast<unsigned>(config.method), config.bins,
                 testkit::describe(triangles).c_str());
    std::abort();
}

// A float field: mostly its default, else a hostile value, a small multiple of 1/2, or raw bits.
float hostile_float(fuzz::Bytes& in, float usual) {
    static constexpr float kInf = std::numeric_limits<float>::infinity();
    static constexpr float kHostile[16] = {0.0f,      -0.0f,  -1.0f,   std::numeric_limits<float>::quiet_NaN(),
                                           kInf,      -kInf,  3.4e38f, -3.4e38f,
                                           0x1p-149f, 1e-38f, 1e-30f,  1e30f,
                                           1.0f,      0.5f,   1.0001f, 0x1p100f};
    const std::uint8_t b = in.byte();
    if (b < 128) return usual;
    if (b < 192) return kHostile[b % 16];
    if (b < 224) return static_cast<float>(b - 192) * 0.5f;
    return in.raw_float();
}

std::uint32_t hostile_u32(fuzz::Bytes& in, std::uint32_t usual) {
    static constexpr std::uint32_t kHostile[12] = {
        0, 1, 2, 3, 8, kMaxTreeDepth - 1, kMaxTreeDepth, kMaxTreeDepth + 1, 255, 256, 257, 0xFFFFFFFFu};
    const std::uint8_t b = in.byte();
    if (b < 128) return usual;
    if (b < 224) return kHostile[b % 12];
    return in.word();
}

BuildConfig decode_config(fuzz::Bytes& in) {
    BuildConfig c;
    c.traversal_cost = hostile_float(in, c.traversal_cost);
    c.intersection_cost = hostile_float(in, c.intersection_cost);
    c.empty_bonus = hostile_float(in, c.empty_bonus);
    c.reference_budget = hostile_float(in, c.reference_budget);
    c.max_depth = hostile_u32(in, c.max_depth);
    c.bins = hostile_u32(in, c.bins);
    const std::uint8_t method = in.byte();
    c.method = static_cast<SplitMethod>(method < 240 ? method % 2 : method);  // sometimes no method at all
    return c;
}

// The arena's size relative to required_bytes: exactly it, a few bytes short, tiny, a
// fraction of it, or more than it.
std::size_t arena_size(fuzz::Bytes& in, std::size_t required) {
    const std::uint8_t b = in.byte();
    switch (b % 5) {
        case 0: return required;
        case 1: return required - std::min<std::size_t>(required, 1 + b / 5 % 8);
        case 2: return in.byte() % 64;
        case 3: return required / 256 * (in.byte() + 1) / 2;
        default: return required + in.byte() * 64;
    }
}

struct Progress {
    float last = -1.0f;
    bool backwards = false;
    static void report(void* self, float f) {
        auto& p = *static_cast<Progress*>(self);
        if (!(f >= 0.0f && f <= 1.0f && f >= p.last)) p.backwards = true;
        p.last = f;
    }
};

// An arena of `size` bytes starting `shift` bytes past an 8-byte boundary, holding `fill`.
struct Arena {
    std::unique_ptr<std::uint64_t[]> words;
    std::span<std::byte> bytes;
    Arena(std::size_t size, std::size_t shift, std::uint8_t fill) : words(new std::uint64_t[(size + shift + 7) / 8]) {
        bytes = {reinterpret_cast<std::byte*>(words.get()) + shift, size};
        std::memset(bytes.data(), fill, size);
    }
};

bool same_tree(const TreeView& a, const TreeView& b) {
    return a.nodes.size() == b.nodes.size() && a.references.size() == b.references.size() && a.depth == b.depth &&
           a.primitive_count == b.primitive_count && a.bounds.lo == b.bounds.lo && a.bounds.hi == b.bounds.hi &&
           std::memcmp(a.nodes.data(), b.nodes.data(), a.nodes.size_bytes()) == 0 &&
           std::memcmp(a.references.data(), b.references.data(), a.references.size_bytes()) == 0;
}

void check_built(const BuildResult& r, std::span<const std::byte> arena, std::size_t required,
                 const std::vector<Triangle>& triangles, const BuildConfig& config) {
    const TreeView& tree = r.tree;
    const auto* first = reinterpret_cast<const std::byte*>(tree.nodes.data());
    if (r.bytes_used > arena.size() || r.bytes_used > required)
        fail("bytes_used beyond the arena or required_bytes", triangles, config);
    if (first < arena.data() || first + tree.nodes.size_bytes() > arena.data() + arena.size() ||
        reinterpret_cast<const std::byte*>(tree.references.data()) + tree.references.size_bytes() >
            arena.data() + arena.size())
        fail("the tree lies outside the arena", triangles, config);
    if (validate_tree(tree) != Status::ok) fail("the built tree fails validate_tree", triangles, config);
    if (tree.primitive_count != triangles.size()) fail("primitive_count is not the triangle count", triangles, config);
    if (tree.depth > resolved_max_depth(triangles.size(), config)) fail("deeper than max_depth", triangles, config);
    if (tree.references.size() > max_references(triangles.size(), config))
        fail("more references than the budget", triangles, config);
    verify::Tally tally;
    verify::TreeContext(triangles, tree).check_references(tally);
    if (!tally.ok()) fail(("RC violated\n" + tally.summary()).c_str(), triangles, config);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    fuzz::Bytes in(data, size);
    const std::size_t triangle_count = in.byte() % 49;
    const float scale = fuzz::scale_from(in.byte());
    BuildConfig config = decode_config(in);
    Progress progress;
    config.progress = &Progress::report;
    config.progress_context = &progress;
    const std::size_t required = required_bytes(triangle_count, config);
    const std::size_t wanted = arena_size(in, required);
    const std::size_t shift = in.byte() % 8;
    const std::uint8_t fill = in.byte();
    std::vector<Triangle> triangles(triangle_count);
    for (auto& t : triangles) t = {in.point() * scale, in.point() * scale, in.point() * scale};

    if (required == 0) fail("required_bytes is 0 for a supported triangle count", triangles, config);
    Arena arena(std::min(wanted, kMaxArena), shift, fill);
    const BuildResult r = build(triangles, arena.bytes, config);
    const std::int64_t bad = verify::first_invalid_triangle(triangles);
    if (bad >= 0) {
        if (r.status != Status::invalid_triangle || r.bad_triangle != static_cast<std::uint64_t>(bad))
            fail("an invalid triangle was not refused by its index", triangles, config);
        return 0;
    }
    if (r.status == Status::arena_too_small) {
        if (arena.bytes.size() >= required) fail("arena_too_small with required_bytes or more", triangles, config);
        if (r.bytes_needed != required) fail("bytes_needed is not required_bytes", triangles, config);
        if (!r.tree.nodes.empty() || !r.tree.references.empty()) fail("a refused build left a tree", triangles, config);
        return 0;
    }
    if (r.status != Status::ok) fail(status_name(r.status), triangles, config);
    if (progress.backwards || progress.last != 1.0f) fail("progress not monotone from 0 to 1", triangles, config);
    check_built(r, arena.bytes, required, triangles, config);
    // The same build in an arena of exactly required_bytes, aligned, of other content.
    if (required <= kMaxArena && (arena.bytes.size() != required || shift != 0)) {
        Arena other(required, 0, static_cast<std::uint8_t>(~fill));
        const BuildResult again = build(triangles, other.bytes, config);
        if (again.status != Status::ok || !same_tree(again.tree, r.tree))
            fail("the tree depends on the arena's size, alignment or content", triangles, config);
    }
    return 0;
}
