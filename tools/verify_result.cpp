// SPDX-License-Identifier: Apache-2.0
#include "verify_result.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <ostream>
#include <sstream>
#include <utility>

#include "errors.hpp"
#include "json_output.hpp"
#include "json_reader.hpp"
#include "table.hpp"

namespace kdtrav::tool {
namespace {

using verify::Property;
constexpr std::size_t kKeep = verify::Tally::kKeep;
// A shard file is a few kilobytes (16 kept violations per variant); anything this large
// is not one.
constexpr std::size_t kMaxResultFileBytes = std::size_t{64} << 20;

int index_of(Property p) { return static_cast<int>(p); }

// Counts come from other machines: a sum that wraps would be a wrong result, not a crash,
// so it is refused like any other inconsistency.
std::uint64_t sum(std::uint64_t a, std::uint64_t b) {
    std::uint64_t s = 0;
    if (__builtin_add_overflow(a, b, &s)) throw Failure("the counts overflow 64 bits when added up");
    return s;
}

bool before(const Found& a, const Found& b) { return std::pair(a.ray, a.seq) < std::pair(b.ray, b.seq); }

// Keeps `f` if it is among the first kKeep by (ray, seq).
void keep(std::vector<Found>& first, Found f) {
    if (first.size() >= kKeep && !before(f, first.back())) return;
    first.insert(std::upper_bound(first.begin(), first.end(), f, before), std::move(f));
    if (first.size() > kKeep) first.pop_back();
}

// A word the shell reads back as itself.
std::string shell_word(const std::string& s) {
    const bool plain = !s.empty() && std::all_of(s.begin(), s.end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || std::strchr("@%+=:,./_-", c) != nullptr;
    });
    if (plain) return s;
    std::string out = "'";
    for (const char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return out + "'";
}

std::string mesh_words(const Identity& id) { return id.mesh_arg.empty() ? "" : " " + shell_word(id.mesh_arg); }

const Property kShown[] = {Property::SC, Property::PC, Property::D, Property::T, Property::AH, Property::BR};

// ---------------------------------------------------------------------------------
// Writing.

void write_counts(JsonWriter& j, const Counts& c) {
    for (const auto& [key, counts] : {std::pair{"checked", &c.checked}, std::pair{"violated", &c.violated}}) {
        j.key(key).begin_object();
        for (int p = 0; p < verify::kPropertyCount; ++p)
            if (c.checked[p] || c.violated[p]) j.field(verify::property_name(static_cast<Property>(p)), (*counts)[p]);
        j.end_object();
    }
    j.field("d_exemptions", c.d_exemptions);
}

void write_found(JsonWriter& j, const Identity& id, const std::string& variant, const Found& f) {
    j.begin_object().field("property", verify::property_name(f.property)).field("variant", variant);
    j.field("detail", f.detail);
    if (f.ray != kNoRay) j.field("ray", f.ray);
    j.field("seq", f.seq);
    j.field("reproduce", reproduce_ray(id, f.ray == kNoRay ? id.variant : variant, f.ray == kNoRay ? 0 : f.ray));
    j.end_object();
}

// ---------------------------------------------------------------------------------
// Reading: every field checked, every refusal naming the file, the field and its place.

class FileReader {
public:
    FileReader(const std::string& path, std::string_view text) : path_(path), text_(text) {}

    [[noreturn]] void fail(const JsonValue& at, const std::string& field, const std::string& what) const {
        throw Failure(path_ + ": " + field + ": " + what + " (" + json_position(text_, at.at) + ")");
    }
    const JsonValue& member(const JsonValue& object, const std::string& field, std::string_view key) const {
        if (object.kind != JsonValue::Kind::object) fail(object, field, "expected an object");
        const JsonValue* v = object.find(key);
        if (!v) fail(object, field, "no field \"" + std::string(key) + "\"");
        return *v;
    }
    std::uint64_t unsigned_of(const JsonValue& v, const std::string& field) const {
        std::uint64_t n = 0;
        const char* begin = v.text.data();
        const char* end = begin + v.text.size();
        const auto [stop, ec] = std::from_chars(begin, end, n);
        if (v.kind != JsonValue::Kind::number || ec != std::errc{} || stop != end)
            fail(v, field, "expected an unsigned integer below 2^64, found " + shown(v));
        return n;
    }
    double seconds_of(const JsonValue& v, const std::string& field) const {
        if (v.kind == JsonValue::Kind::null) return 0.0;  // the writer's non-finite numbers
        double d = 0;
        const auto [stop, ec] = std::from_chars(v.text.data(), v.text.data() + v.text.size(), d);
        if (v.kind != JsonValue::Kind::number || ec != std::errc{} || stop != v.text.data() + v.text.size() ||
            !(d >= 0.0) || !std::isfinite(d))
            fail(v, field, "expected a number of seconds, found " + shown(v));
        return d;
    }
    std::string string_of(const JsonValue& v, const std::string& field) const {
        if (v.kind != JsonValue::Kind::string) fail(v, field, "expected a string, found " + shown(v));
        return v.text;
    }
    bool bool_of(const JsonValue& v, const std::string& field) const {
        if (v.kind != JsonValue::Kind::boolean) fail(v, field, "expected true or false, found " + shown(v));
        return v.boolean;
    }
    const std::vector<JsonValue>& array_of(const JsonValue& v, const std::string& field) const {
        if (v.kind != JsonValue::Kind::array) fail(v, field, "expected an array, found " + shown(v));
        return v.items;
    }
    // Shorthands for a member of an object.
    std::uint64_t unsigned_at(const JsonValue& o, const std::string& field, std::string_view key) const {
        return unsigned_of(member(o, field, key), field + "." + std::string(key));
    }
    std::string string_at(const JsonValue& o, const std::string& field, std::string_view key) const {
        return string_of(member(o, field, key), field + "." + std::string(key));
    }

    Counts counts(const JsonValue& o, const std::string& field) const {
        Counts c;
        for (const auto& [key, counts] : {std::pair{"checked", &c.checked}, std::pair{"violated", &c.violated}}) {
            const JsonValue& map = member(o, field, key);
            const std::string where = field + "." + key;
            if (map.kind != JsonValue::Kind::object) fail(map, where, "expected an object, found " + shown(map));
            for (std::size_t i = 0; i < map.keys.size(); ++i)
                (*counts)[index_of(property(map, where, map.keys[i]))] =
                    unsigned_of(map.items[i], where + "." + map.keys[i]);
        }
        c.d_exemptions = unsigned_at(o, field, "d_exemptions");
        return c;
    }

    Property property(const JsonValue& at, const std::string& field, const std::string& name) const {
        for (int p = 0; p < verify::kPropertyCount; ++p)
            if (name == verify::property_name(static_cast<Property>(p))) return static_cast<Property>(p);
        fail(at, field, "unknown property \"" + name + "\"");
    }

private:
    static std::string shown(const JsonValue& v) {
        switch (v.kind) {
            case JsonValue::Kind::null: return "null";
            case JsonValue::Kind::boolean: return v.boolean ? "true" : "false";
            case JsonValue::Kind::number: return v.text;
            case JsonValue::Kind::string: return "a string";
            case JsonValue::Kind::array: return "an array";
            case JsonValue::Kind::object: return "an object";
        }
        return "?";
    }

    const std::string& path_;
    std::string_view text_;
};

std::string read_whole_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Failure(path + ": cannot open: " + std::strerror(errno));
    std::string bytes;
    char buffer[1 << 16];
    while (in.read(buffer, sizeof buffer) || in.gcount() > 0) {
        bytes.append(buffer, static_cast<std::size_t>(in.gcount()));
        if (bytes.size() > kMaxResultFileBytes)
            throw Failure(path + ": larger than " + std::to_string(kMaxResultFileBytes >> 20) +
                          " MiB, not a kdtrav verify result");
    }
    if (in.bad()) throw Failure(path + ": cannot read: " + std::strerror(errno));
    return bytes;
}

Identity read_identity(const FileReader& r, const JsonValue& doc) {
    const JsonValue& o = r.member(doc, "(document)", "identity");
    const std::string f = "identity";
    Identity id;
    id.tool_version = r.string_at(o, f, "tool_version");
    id.mesh_digest = r.string_at(o, f, "mesh_digest");
    id.tree_digest = r.string_at(o, f, "tree_digest");
    id.rays_digest = r.string_at(o, f, "rays_digest");
    id.triangles = r.unsigned_at(o, f, "triangles");
    id.nodes = r.unsigned_at(o, f, "nodes");
    id.depth = r.unsigned_at(o, f, "depth");
    id.rays = r.unsigned_at(o, f, "rays");
    id.seed = r.unsigned_at(o, f, "seed");
    id.ray_block = r.unsigned_at(o, f, "ray_block");
    id.variant = r.string_at(o, f, "variant");
    const JsonValue& names = r.member(o, f, "variants");
    for (std::size_t i = 0; i < r.array_of(names, f + ".variants").size(); ++i)
        id.variants.push_back(r.string_of(names.items[i], f + ".variants[" + std::to_string(i) + "]"));
    id.mesh = r.string_at(o, f, "mesh");
    id.mesh_arg = r.string_at(o, f, "mesh_arg");
    if (id.variants.empty()) r.fail(names, f + ".variants", "no variants");
    if (id.rays == 0) r.fail(o, f + ".rays", "zero rays");
    return id;
}

Shard read_shard(const FileReader& r, const JsonValue& doc, const Identity& id, bool& single_ray) {
    const JsonValue& o = r.member(doc, "(document)", "shard");
    Shard s;
    s.index = r.unsigned_at(o, "shard", "index");
    s.count = r.unsigned_at(o, "shard", "count");
    s.first_ray = r.unsigned_at(o, "shard", "first_ray");
    s.end_ray = r.unsigned_at(o, "shard", "end_ray");
    single_ray = r.bool_of(r.member(o, "shard", "single_ray"), "shard.single_ray");
    if (single_ray) r.fail(o, "shard", "the result of a --ray run, not of a shard");
    if (s.count == 0 || s.count > id.rays || s.index == 0 || s.index > s.count)
        r.fail(o, "shard",
               "shard " + std::to_string(s.index) + "/" + std::to_string(s.count) + " of " + std::to_string(id.rays) +
                   " rays does not exist");
    const Shard expected = shard_of(id.rays, s.index, s.count);
    if (s.first_ray != expected.first_ray || s.end_ray != expected.end_ray)
        r.fail(o, "shard",
               "covers rays [" + std::to_string(s.first_ray) + ", " + std::to_string(s.end_ray) + "), but shard " +
                   std::to_string(s.index) + "/" + std::to_string(s.count) + " of " + std::to_string(id.rays) +
                   " rays is [" + std::to_string(expected.first_ray) + ", " + std::to_string(expected.end_ray) + ")");
    return s;
}

// first_violations: each kept violation goes back to its variant's Counts.
void read_first_violations(const FileReader& r, const JsonValue& doc, Result& result) {
    const JsonValue& list = r.member(doc, "(document)", "first_violations");
    const auto& items = r.array_of(list, "first_violations");
    for (std::size_t i = 0; i < items.size(); ++i) {
        const std::string f = "first_violations[" + std::to_string(i) + "]";
        const JsonValue& o = items[i];
        const std::string variant = r.string_at(o, f, "variant");
        Found found;
        found.property = r.property(o, f + ".property", r.string_at(o, f, "property"));
        found.detail = r.string_at(o, f, "detail");
        found.seq = r.unsigned_at(o, f, "seq");
        Counts* counts = nullptr;
        if (variant == "builder") {
            if (!result.builder_checked) r.fail(o, f, "a builder violation in a shard that did not check the builder");
            if (o.find("ray")) r.fail(o, f, "a builder violation with a ray");
            counts = &result.builder;
        } else {
            const auto& names = result.identity.variants;
            const auto it = std::find(names.begin(), names.end(), variant);
            if (it == names.end()) r.fail(o, f + ".variant", "\"" + variant + "\" is not a variant of this run");
            counts = &result.variants[static_cast<std::size_t>(it - names.begin())];
            found.ray = r.unsigned_at(o, f, "ray");
            if (found.ray < result.shard.first_ray || found.ray >= result.shard.end_ray)
                r.fail(o, f + ".ray", "ray " + std::to_string(found.ray) + " is not one of this shard's rays");
        }
        if (counts->first.size() == kKeep || counts->first.size() >= counts->violations())
            r.fail(o, f, "more violations of " + variant + " listed than its counts say were kept");
        counts->first.push_back(std::move(found));
    }
    std::sort(result.builder.first.begin(), result.builder.first.end(), before);
    for (Counts& c : result.variants) std::sort(c.first.begin(), c.first.end(), before);
}

Result read_result(const std::string& path) {
    const std::string text = read_whole_file(path);
    JsonValue doc;
    try {
        doc = parse_json(text);
    } catch (const JsonError& e) {
        throw Failure(path + ": " + (e.at_end ? "truncated: " : "not valid JSON: ") + e.what() + " at byte " +
                      std::to_string(e.byte) + " (" + json_position(text, e.byte) + ")");
    }
    const FileReader r(path, text);
    if (doc.kind != JsonValue::Kind::object) r.fail(doc, "(document)", "not a kdtrav verify result (not an object)");
    const JsonValue* format = doc.find("result_format_version");
    if (!format || !doc.find("command") || doc.find("command")->text != "verify")
        r.fail(doc, "(document)",
               "not a kdtrav verify result file (no \"result_format_version\"; those come from kdtrav verify -o)");
    if (const std::uint64_t v = r.unsigned_of(*format, "result_format_version"); v != kResultFormatVersion)
        r.fail(*format, "result_format_version",
               "format version " + std::to_string(v) + "; this kdtrav (" + kToolVersion + ") reads version " +
                   std::to_string(kResultFormatVersion) + " only");

    Result result;
    result.identity = read_identity(r, doc);
    result.shard = read_shard(r, doc, result.identity, result.single_ray);
    const JsonValue& builder = r.member(doc, "(document)", "builder");
    result.builder_checked = r.bool_of(r.member(builder, "builder", "checked_here"), "builder.checked_here");
    if (result.builder_checked != (result.shard.index == 1))
        r.fail(builder, "builder.checked_here", "the builder is checked by shard 1 and by it alone");
    result.builder = r.counts(builder, "builder");
    if (!result.builder_checked && (result.builder.violations() != 0 || result.builder.d_exemptions != 0 ||
                                    std::any_of(result.builder.checked.begin(), result.builder.checked.end(),
                                                [](std::uint64_t n) { return n != 0; })))
        r.fail(builder, "builder", "counts from a shard that did not check the builder");
    const auto& variants = r.array_of(r.member(doc, "(document)", "variants"), "variants");
    if (variants.size() != result.identity.variants.size())
        r.fail(doc, "variants",
               std::to_string(variants.size()) + " variants, but the identity names " +
                   std::to_string(result.identity.variants.size()));
    for (std::size_t v = 0; v < variants.size(); ++v) {
        const std::string f = "variants[" + std::to_string(v) + "]";
        if (r.string_at(variants[v], f, "name") != result.identity.variants[v])
            r.fail(variants[v], f + ".name", "expected \"" + result.identity.variants[v] + "\" (the identity's order)");
        Counts c = r.counts(variants[v], f);
        if (r.unsigned_at(variants[v], f, "queries") != c.queries())
            r.fail(variants[v], f + ".queries", "not the number of T checks");
        result.variants.push_back(std::move(c));
    }
    const JsonValue& total = r.member(doc, "(document)", "violations");
    if (r.unsigned_of(total, "violations") != result.violations())
        r.fail(total, "violations", "not the sum of the counts (" + std::to_string(result.violations()) + ")");
    read_first_violations(r, doc, result);
    result.threads = r.unsigned_at(doc, "(document)", "threads");
    const JsonValue& seconds = r.member(doc, "(document)", "wall_seconds");
    result.build_seconds = r.seconds_of(r.member(seconds, "wall_seconds", "build_and_prepare"), "wall_seconds");
    result.tree_seconds = r.seconds_of(r.member(seconds, "wall_seconds", "rc_and_pr"), "wall_seconds");
    result.ray_seconds = r.seconds_of(r.member(seconds, "wall_seconds", "rays"), "wall_seconds");
    result.shards_merged = 1;
    return result;
}

// The fields two shards of one run must agree on, as printable values.
std::vector<std::pair<std::string, std::string>> run_fields(const Result& r) {
    const Identity& id = r.identity;
    std::string variants;
    for (const auto& n : id.variants) variants += (variants.empty() ? "" : ",") + n;
    return {{"the tool version", id.tool_version},
            {"the mesh digest", id.mesh_digest},
            {"the tree digest", id.tree_digest},
            {"the ray count", std::to_string(id.rays)},
            {"the seed", std::to_string(id.seed)},
            {"the ray block", std::to_string(id.ray_block)},
            {"the digest of the first ray block", id.rays_digest},
            {"the variant selection", id.variant},
            {"the variants", variants},
            {"the triangle count", std::to_string(id.triangles)},
            {"the node count", std::to_string(id.nodes)},
            {"the depth", std::to_string(id.depth)},
            {"the shard count", std::to_string(r.shard.count)}};
}

std::string shard_name(const Shard& s) { return std::to_string(s.index) + "/" + std::to_string(s.count); }

}  // namespace

// ---------------------------------------------------------------------------------

void Counts::add_ray(std::uint64_t ray, const verify::Tally& tally) {
    Counts one;
    one.checked = tally.checked;
    one.violated = tally.violated;
    one.d_exemptions = tally.d_exemptions;
    for (std::size_t k = 0; k < tally.violations.size(); ++k)
        one.first.push_back({ray, k, tally.violations[k].property, tally.violations[k].detail});
    add(one);
}

void Counts::add(const Counts& o) {
    for (int p = 0; p < verify::kPropertyCount; ++p) {
        checked[p] = sum(checked[p], o.checked[p]);
        violated[p] = sum(violated[p], o.violated[p]);
    }
    d_exemptions = sum(d_exemptions, o.d_exemptions);
    for (const Found& f : o.first) keep(first, f);
}

std::uint64_t Counts::violations() const {
    std::uint64_t n = 0;
    for (const std::uint64_t v : violated) n = sum(n, v);
    return n;
}

std::uint64_t Result::violations() const {
    std::uint64_t n = builder_checked ? builder.violations() : 0;
    for (const Counts& c : variants) n = sum(n, c.violations());
    return n;
}

Shard shard_of(std::uint64_t rays, std::uint64_t index, std::uint64_t count) {
    const std::uint64_t q = rays / count, r = rays % count;
    const auto start = [&](std::uint64_t k) { return k * q + std::min(k, r); };
    return {index, count, start(index - 1), start(index)};
}

std::string reproduce_run(const Identity& id) {
    return "kdtrav verify" + mesh_words(id) + " --variant " + shell_word(id.variant) + " --rays " +
           std::to_string(id.rays) + " --seed " + std::to_string(id.seed);
}

std::string reproduce_ray(const Identity& id, const std::string& variant, std::uint64_t ray) {
    return "kdtrav verify" + mesh_words(id) + " --seed " + std::to_string(id.seed) + " --ray " + std::to_string(ray) +
           " --variant " + shell_word(variant);
}

void print_header(std::ostream& out, const Result& r) {
    const Identity& id = r.identity;
    out << "verify: " << id.mesh << ", " << count(id.triangles) << " triangles, " << count(id.nodes) << " nodes, depth "
        << id.depth << "; " << id.variants.size() << " variant(s), ";
    if (r.single_ray)
        out << "ray " << r.shard.first_ray << " of seed " << id.seed << "\n";
    else if (r.shard.count == 1)
        out << count(id.rays) << " rays, seed " << id.seed << "\n";
    else
        out << "shard " << shard_name(r.shard) << " of " << count(id.rays) << " rays (rays " << r.shard.first_ray
            << " to " << r.shard.end_ray - 1 << "), seed " << id.seed << "\n";
}

void print_report(std::ostream& out, const Result& r) {
    std::vector<std::string> headers{"variant", "queries"};
    for (const Property p : kShown) headers.push_back(std::string(verify::property_name(p)) + " viol.");
    Table table(headers);
    std::uint64_t exemptions = 0;
    for (std::size_t v = 0; v < r.variants.size(); ++v) {
        const Counts& c = r.variants[v];
        std::vector<std::string> row{r.identity.variants[v], count(c.queries())};
        for (const Property p : kShown) row.push_back(c.checked[index_of(p)] ? count(c.violated[index_of(p)]) : "-");
        table.add_row(row);
        exemptions += c.d_exemptions;
    }
    table.print(out);
    const Counts& b = r.builder;
    if (r.builder_checked)
        out << "RC (builder): " << count(b.checked[index_of(Property::RC)]) << " leaf/triangle pairs, "
            << count(b.violated[index_of(Property::RC)])
            << " violations; PR: " << count(b.violated[index_of(Property::PR)]) << " refusals\n";
    else
        out << "RC (builder): checked by shard 1/" << r.shard.count << "\n";
    out << "queries count closest-hit and any-hit runs of each ray (T is checked for both)\n";
    if (exemptions) out << "D exemptions (oracle: brute-force winner not touched): " << count(exemptions) << "\n";
    const std::uint64_t rays = r.shard.end_ray - r.shard.first_ray;
    out << "wall time";
    if (r.shards_merged > 1)
        out << " summed over " << r.shards_merged << " shards (" << r.threads << " threads in all)";
    else
        out << " (" << r.threads << " thread(s))";
    out << ": build and prepare " << fixed(r.build_seconds, 1) << " s, RC and PR " << fixed(r.tree_seconds, 1)
        << " s, rays " << fixed(r.ray_seconds, 1) << " s (" << fixed(1e3 * r.ray_seconds / static_cast<double>(rays), 2)
        << " ms per ray, all variants)\n";

    const std::uint64_t violations = r.violations();
    if (violations == 0) {
        out << "no violations\n";
        return;
    }
    out << violations << " violation(s). Reproduce with: "
        << (r.single_ray ? reproduce_ray(r.identity, r.identity.variant, r.shard.first_ray) : reproduce_run(r.identity))
        << "\nFirst violations (rays as C++ initialisers, hexfloats):\n";
    if (r.builder_checked) {
        for (int p = 0; p < verify::kPropertyCount; ++p)
            if (b.checked[p])
                out << verify::property_name(static_cast<Property>(p)) << ": " << b.checked[p] << " checked, "
                    << b.violated[p] << " violated\n";
        for (const Found& f : b.first)
            out << "[" << verify::property_name(f.property) << "] builder: " << f.detail << "\n";
    }
    for (std::size_t v = 0; v < r.variants.size(); ++v)
        for (const Found& f : r.variants[v].first)
            out << "[" << verify::property_name(f.property) << "] " << r.identity.variants[v] << ", ray " << f.ray
                << ": " << f.detail << "\n  reproduce: " << reproduce_ray(r.identity, r.identity.variants[v], f.ray)
                << "\n";
}

void write_result_json(std::ostream& out, const Result& r) {
    const Identity& id = r.identity;
    JsonWriter j(out);
    begin_document(j, "verify").field("result_format_version", kResultFormatVersion);
    j.field("mesh", id.mesh).field("triangles", id.triangles);
    j.field("rays", id.rays).field("seed", id.seed).field("threads", r.threads);
    j.key("identity").begin_object();
    j.field("tool_version", id.tool_version).field("mesh_digest", id.mesh_digest).field("tree_digest", id.tree_digest);
    j.field("rays_digest", id.rays_digest).field("triangles", id.triangles).field("nodes", id.nodes);
    j.field("depth", id.depth).field("rays", id.rays).field("seed", id.seed).field("ray_block", id.ray_block);
    j.field("variant", id.variant).key("variants").begin_array();
    for (const auto& n : id.variants) j.value(n);
    j.end_array().field("mesh", id.mesh).field("mesh_arg", id.mesh_arg).end_object();
    j.key("shard").begin_object().field("index", r.shard.index).field("count", r.shard.count);
    j.field("first_ray", r.shard.first_ray).field("end_ray", r.shard.end_ray).field("single_ray", r.single_ray);
    j.end_object();
    const Counts& b = r.builder;
    j.key("builder").begin_object().field("checked_here", r.builder_checked);
    j.field("rc_pairs", b.checked[index_of(Property::RC)]);
    j.field("rc_violations", b.violated[index_of(Property::RC)]);
    j.field("pr_refusals", b.violated[index_of(Property::PR)]);
    write_counts(j, b);
    j.end_object();
    j.key("variants").begin_array();
    for (std::size_t v = 0; v < r.variants.size(); ++v) {
        j.begin_object().field("name", id.variants[v]).field("queries", r.variants[v].queries());
        write_counts(j, r.variants[v]);
        j.end_object();
    }
    j.end_array();
    j.field("violations", r.violations());
    j.key("first_violations").begin_array();
    for (const Found& f : b.first) write_found(j, id, "builder", f);
    for (std::size_t v = 0; v < r.variants.size(); ++v)
        for (const Found& f : r.variants[v].first) write_found(j, id, id.variants[v], f);
    j.end_array();
    j.key("wall_seconds").begin_object();
    j.field("build_and_prepare", r.build_seconds).field("rc_and_pr", r.tree_seconds).field("rays", r.ray_seconds);
    j.end_object();
    j.end_object();
}

Result merge_result_files(const std::vector<std::string>& paths) {
    if (paths.empty()) throw UsageError("--merge: no shard files given");
    std::vector<Result> shards;
    for (const std::string& path : paths) shards.push_back(read_result(path));
    const auto reference = run_fields(shards.front());
    std::map<std::uint64_t, std::size_t> by_index;  // shard index -> position in paths
    for (std::size_t i = 0; i < shards.size(); ++i) {
        const auto fields = run_fields(shards[i]);
        for (std::size_t k = 0; k < fields.size(); ++k)
            if (fields[k].second != reference[k].second)
                throw Failure(paths[i] + ": not a shard of the run " + paths[0] + " is from: " + fields[k].first +
                              " is " + fields[k].second + " in " + paths[i] + ", " + reference[k].second + " in " +
                              paths[0]);
        const auto [it, inserted] = by_index.emplace(shards[i].shard.index, i);
        if (!inserted)
            throw Failure(paths[i] + ": shard " + shard_name(shards[i].shard) + " is given twice (also " +
                          paths[it->second] + ")");
    }
    const std::uint64_t total = shards.front().shard.count;
    if (by_index.size() != total) {
        std::string missing;
        std::uint64_t missing_count = 0;
        for (std::uint64_t s = 1; s <= total; ++s)
            if (!by_index.count(s) && ++missing_count <= 8)
                missing += (missing.empty() ? "" : ", ") + std::to_string(s) + "/" + std::to_string(total);
        throw Failure("shard" + std::string(missing_count > 1 ? "s " : " ") + missing +
                      (missing_count > 8 ? " and " + std::to_string(missing_count - 8) + " more" : "") +
                      (missing_count > 1 ? " are" : " is") + " missing: the run " + paths[0] + " is from has " +
                      std::to_string(total) + " shards, " + std::to_string(by_index.size()) + " given");
    }
    Result merged = shards[by_index.at(1)];  // its builder tally and the mesh as shard 1 named it
    merged.shard = shard_of(merged.identity.rays, 1, 1);
    merged.shards_merged = shards.size();
    for (const auto& [index, i] : by_index) {
        if (index == 1) continue;
        const Result& s = shards[i];
        for (std::size_t v = 0; v < merged.variants.size(); ++v) merged.variants[v].add(s.variants[v]);
        merged.threads = sum(merged.threads, s.threads);
        merged.build_seconds += s.build_seconds;
        merged.tree_seconds += s.tree_seconds;
        merged.ray_seconds += s.ray_seconds;
    }
    return merged;
}

std::uint64_t fnv1a(const void* data, std::size_t size, std::uint64_t hash) {
    const auto* bytes = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < size; ++i) hash = (hash ^ bytes[i]) * 0x100000001b3ull;
    return hash;
}

std::string digest_hex(std::uint64_t hash) {
    char buffer[17];
    std::snprintf(buffer, sizeof buffer, "%016llx", static_cast<unsigned long long>(hash));
    return buffer;
}

}  // namespace kdtrav::tool
