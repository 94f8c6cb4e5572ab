// SPDX-License-Identifier: Apache-2.0
#include "tracing.hpp"

namespace kdtrav::tool {

std::vector<std::string> variant_names() {
    std::vector<std::string> names;
    for_each_variant([&]<class V>() { names.emplace_back(V::name); });
    return names;
}

std::string default_variant_name() { return variant_names().front(); }

void require_variant(std::string_view name) {
    if (with_variant(name, []<class>() {})) return;
    std::string valid;
    for (const std::string& n : variant_names()) valid += (valid.empty() ? "" : ", ") + n;
    throw UsageError("unknown variant '" + std::string(name) + "'; valid variants: " + valid);
}

OptionSpec variant_option() {
    return {"--variant", "", "NAME",
            "traversal variant (default " + default_variant_name() + "; see 'kdtrav variants')"};
}

std::string variant_from(const ParsedArgs& args) {
    const std::string name = args.string_or("--variant", default_variant_name());
    require_variant(name);
    return name;
}

std::vector<std::string> variant_list(std::string_view text) {
    std::vector<std::string> names;
    std::size_t start = 0;
    while (true) {
        const std::size_t comma = text.find(',', start);
        const std::string name(
            text.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
        if (name.empty()) throw UsageError("--variant: empty name in the list '" + std::string(text) + "'");
        require_variant(name);
        if (std::find(names.begin(), names.end(), name) != names.end())
            throw UsageError("--variant: " + name + " given twice");
        names.push_back(name);
        if (comma == std::string_view::npos) return names;
        start = comma + 1;
    }
}

OptionSpec packets_option(const std::string& help) { return {"--packets", "", "4|8|16", help}; }

std::vector<int> packet_widths_from(const ParsedArgs& args, bool many) {
    const std::string* text = args.find("--packets");
    if (!text) return {};
    std::vector<int> widths;
    std::size_t start = 0;
    while (true) {
        const std::size_t comma = text->find(',', start);
        const std::string item = text->substr(start, comma == std::string::npos ? std::string::npos : comma - start);
        if (item != "4" && item != "8" && item != "16")
            throw UsageError("--packets: '" + item + "' is not a packet width; valid widths: 4, 8, 16" +
                             (many ? " (or a comma list of them)" : ""));
        if (std::find(widths.begin(), widths.end(), std::stoi(item)) != widths.end())
            throw UsageError("--packets: width " + item + " given twice");
        widths.push_back(std::stoi(item));
        if (comma == std::string::npos) break;
        start = comma + 1;
    }
    if (widths.size() > 1 && !many) throw UsageError("--packets takes one width here (4, 8 or 16), not a list");
    return widths;
}

std::string packet_variant_name(int width) {
    const std::string name = "packet-" + std::to_string(width);
    require_variant(name);
    return name;
}

OptionSpec threads_option() {
    return {
        "--threads", "", "N",
        "threads tracing rays (default 1, at most " + std::to_string(kMaxThreads) + "); the hits do not depend on it"};
}

unsigned threads_from(const ParsedArgs& args) {
    return static_cast<unsigned>(args.integer("--threads", 1, 1, kMaxThreads));
}

bench::Seconds trace_batch(const support::BuiltScene& scene, std::string_view variant, Query query,
                           std::span<const Ray> rays, std::vector<Hit>& hits, unsigned threads, Isa isa) {
    require_variant(variant);
    hits.assign(rays.size(), Hit{});
    bench::Seconds seconds;
    with_variant(variant, [&]<class V>() {
        const support::PreparedVariant<V> prepared = prepare_or_fail<V>(scene);
        with_query(query, [&]<Query Q>() {
            seconds =
                bench::time_of([&] { trace_rays_on<V, Q>(threads, isa, prepared.data, scene.triangles, rays, hits); });
        });
    });
    return seconds;
}

std::vector<TraversalStats> trace_stats(const support::BuiltScene& scene, std::string_view variant,
                                        std::span<const Ray> rays) {
    require_variant(variant);
    std::vector<TraversalStats> stats(rays.size());
    with_variant(variant, [&]<class V>() {
        const support::PreparedVariant<V> prepared = prepare_or_fail<V>(scene);
        Hit hit;
        // One ray at a time through trace_rays, so every ray's counters start from zero.
        for (std::size_t i = 0; i < rays.size(); ++i)
            trace_rays<V, Query::closest_hit>(prepared.data, scene.triangles, rays.subspan(i, 1), std::span(&hit, 1),
                                              stats[i]);
    });
    return stats;
}

}  // namespace kdtrav::tool
