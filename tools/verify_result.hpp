// SPDX-License-Identifier: Apache-2.0
// The result of a `kdtrav verify` run, or of one shard of it, and its JSON form: what
// the run printed, what `-o FILE.json` writes, and what `--merge` reads back and adds up
// (docs/verification.md, "Campaigns across machines").
//
// A run is named by its identity: the mesh and tree (digests), the ray set (seed, ray
// count, the generator's block size and a digest of its first block) and the variants
// judged. Shard I of N checks a contiguous share of the rays; the merge of shards 1..N
// of one identity is the unsharded run, table and JSON alike, because both are printed
// by the same functions from the same Result, and every sum in it is order-independent:
// counts add, and the first violations kept are the first by (ray, order within the
// ray), whichever shard or thread found them.
#pragma once
#include <array>
#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "properties.hpp"

namespace kdtrav::tool {

// Bumped when the result file changes in a way an older merge would misread.
inline constexpr std::uint64_t kResultFormatVersion = 1;
inline constexpr std::uint64_t kNoRay = ~std::uint64_t{0};

// One kept violation: the ray it came from (kNoRay for the builder's), its order among
// that ray's violations, and the oracle's description.
struct Found {
    std::uint64_t ray = kNoRay;
    std::uint64_t seq = 0;
    verify::Property property = verify::Property::SC;
    std::string detail;
};

// A verify::Tally that can be summed in any order.
struct Counts {
    std::array<std::uint64_t, verify::kPropertyCount> checked{}, violated{};
    std::uint64_t d_exemptions = 0;
    std::vector<Found> first;  // the first verify::Tally::kKeep by (ray, seq)

    void add_ray(std::uint64_t ray, const verify::Tally& tally);  // the tally of one ray (or of the builder)
    void add(const Counts& other);
    std::uint64_t violations() const;
    std::uint64_t queries() const { return checked[static_cast<int>(verify::Property::T)]; }
};

struct Identity {
    std::string tool_version;
    std::string mesh_digest, tree_digest, rays_digest;  // 16 hex digits each
    std::uint64_t triangles = 0, nodes = 0, depth = 0;
    std::uint64_t rays = 0, seed = 0, ray_block = 0;
    std::string variant;                // --variant as given: a name or "all"
    std::vector<std::string> variants;  // judged, in table order
    // Shown, not compared: where the mesh lay on the machine that ran the shard.
    std::string mesh, mesh_arg;
};

struct Shard {
    std::uint64_t index = 1, count = 1;
    std::uint64_t first_ray = 0, end_ray = 0;  // [first_ray, end_ray)
};

// Shard `index` (1-based) of `count`: rays [k q + min(k, r), ...) with k = index - 1,
// q = rays / count, r = rays % count, so the shares differ by at most one ray.
Shard shard_of(std::uint64_t rays, std::uint64_t index, std::uint64_t count);

struct Result {
    Identity identity;
    Shard shard;
    bool single_ray = false;       // --ray: the shard is that one ray
    bool builder_checked = false;  // RC and PR: shard 1's job
    Counts builder;
    std::vector<Counts> variants;  // as identity.variants
    std::uint64_t threads = 0, shards_merged = 0;
    double build_seconds = 0, tree_seconds = 0, ray_seconds = 0;

    std::uint64_t violations() const;
};

// The commands that reproduce the whole run, and one ray of it with one variant.
std::string reproduce_run(const Identity& id);
std::string reproduce_ray(const Identity& id, const std::string& variant, std::uint64_t ray);

// The text report: the header line (printed before the checks start), and the rest.
// Only the line starting "wall time" depends on the machine, the threads and the shards.
void print_header(std::ostream& out, const Result& r);
void print_report(std::ostream& out, const Result& r);
// The JSON document of --json, which is also the shard file of -o.
void write_result_json(std::ostream& out, const Result& r);

// Reads shard files and adds them up, refusing (Failure, naming the file and the place
// in it) anything that is not one complete, consistent set of shards of one run.
Result merge_result_files(const std::vector<std::string>& paths);

// FNV-1a over bytes, as 16 hex digits: the digests of the identity.
std::string digest_hex(std::uint64_t hash);
std::uint64_t fnv1a(const void* data, std::size_t size, std::uint64_t hash = 0xcbf29ce484222325ull);

}  // namespace kdtrav::tool
