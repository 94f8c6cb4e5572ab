// SPDX-License-Identifier: Apache-2.0
#include "render.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "errors.hpp"
#include "heatmap.hpp"
#include "image.hpp"
#include "testkit/rays.hpp"
#include "tracing.hpp"

namespace kdtrav::tool {
namespace {

std::uint8_t to_byte(double v) { return static_cast<std::uint8_t>(std::clamp(v, 0.0, 1.0) * 255.0 + 0.5); }

Vec3 unit_normal(const Triangle& tri) {
    const Vec3 n = cross(tri.v1 - tri.v0, tri.v2 - tri.v0);
    const double len = std::sqrt(static_cast<double>(n[0]) * n[0] + static_cast<double>(n[1]) * n[1] +
                                 static_cast<double>(n[2]) * n[2]);
    return len > 0.0 ? n * static_cast<float>(1.0 / len) : Vec3{0.0f, 0.0f, 0.0f};
}

constexpr std::uint8_t kBackground[3] = {38, 40, 48};

void shade_surface(const support::BuiltScene& scene, const View& view, Shade shade, support::Image& image) {
    float nearest = INFINITY, farthest = 0.0f;
    for (const Hit& h : view.hits) {
        if (!h.found()) continue;
        nearest = std::min(nearest, h.t);
        farthest = std::max(farthest, h.t);
    }
    const double range = farthest > nearest ? static_cast<double>(farthest) - nearest : 1.0;

    for (int y = 0; y < view.camera.height; ++y) {
        for (int x = 0; x < view.camera.width; ++x) {
            const std::size_t i = static_cast<std::size_t>(y) * view.camera.width + x;
            const Hit& h = view.hits[i];
            if (!h.found()) {
                image.set(x, y, kBackground[0], kBackground[1], kBackground[2]);
            } else if (shade == Shade::distance) {
                const std::uint8_t g = to_byte(1.0 - 0.85 * (h.t - nearest) / range);
                image.set(x, y, g, g, g);
            } else {
                const Vec3 n = unit_normal(scene.triangles[h.prim]);
                // Facing factor |n . d|: a headlight, so both sides of a surface are lit.
                const double facing = std::abs(static_cast<double>(dot(n, view.rays[i].dir)));
                const double light = 0.25 + 0.75 * facing;
                image.set(x, y, to_byte((0.5 + 0.5 * n[0]) * light), to_byte((0.5 + 0.5 * n[1]) * light),
                          to_byte((0.5 + 0.5 * n[2]) * light));
            }
        }
    }
}

CostRange cost_range(std::vector<std::uint64_t> cost) {
    if (cost.empty()) return {};
    const auto [lo, hi] = std::minmax_element(cost.begin(), cost.end());
    CostRange r{*lo, *hi, 0};
    const auto at = cost.begin() + static_cast<std::ptrdiff_t>((cost.size() - 1) * kCostScalePercentile / 100.0);
    std::nth_element(cost.begin(), at, cost.end());
    r.scale_max = *at;
    return r;
}

std::uint64_t cost_of(const TraversalStats& s, CostMetric metric) {
    return metric == CostMetric::tests ? s.primitive_tests : s.steps();
}

// Every pixel, hit or miss, shows its ray's work: the rays that cross much empty space
// or many leaves beside the surface they hit are what a heat map is for.
void shade_cost(const support::BuiltScene& scene, std::string_view variant, const View& view, CostMetric metric,
                Rendered& out) {
    const std::vector<TraversalStats> stats = trace_stats(scene, variant, view.rays);
    std::vector<std::uint64_t> cost(stats.size());
    std::transform(stats.begin(), stats.end(), cost.begin(),
                   [&](const TraversalStats& s) { return cost_of(s, metric); });
    out.cost = cost_range(cost);
    const CostRange& r = out.cost;
    const double range = r.scale_max > r.min ? static_cast<double>(r.scale_max - r.min) : 1.0;
    for (int y = 0; y < view.camera.height; ++y)
        for (int x = 0; x < view.camera.width; ++x) {
            const std::size_t i = static_cast<std::size_t>(y) * view.camera.width + x;
            set_pixel(out.image, x, y, viridis(static_cast<double>(cost[i] - r.min) / range));
        }
    draw_legend(out.image, r.min, r.scale_max, r.scale_max < r.max, cost_metric_name(metric));
}

}  // namespace

OptionSpec shade_option() {
    return {"--shade", "", "normal|distance|cost",
            "color by surface normal (default), hit distance, or traversal cost per pixel (a heat map)"};
}

OptionSpec cost_option() {
    return {"--cost", "", "steps|tests",
            "what the cost heat map counts per ray: nodes entered (steps, default) or triangle tests (tests)"};
}

Shade shade_from(const ParsedArgs& args, Shade fallback) {
    const std::string shade = args.choice("--shade", {"normal", "distance", "cost"}, "");
    if (shade.empty()) return fallback;
    return shade == "cost" ? Shade::cost : (shade == "distance" ? Shade::distance : Shade::normal);
}

CostMetric cost_metric_from(const ParsedArgs& args, Shade shade) {
    const std::string metric = args.choice("--cost", {"steps", "tests"}, "steps");
    if (args.find("--cost") && shade != Shade::cost) throw UsageError("--cost applies to --shade cost only");
    return metric == "tests" ? CostMetric::tests : CostMetric::steps;
}

const char* cost_metric_name(CostMetric metric) { return metric == CostMetric::tests ? "tests" : "steps"; }

const char* shade_name(Shade shade) {
    return shade == Shade::cost ? "cost" : (shade == Shade::distance ? "distance" : "normal");
}

View trace_view(const support::BuiltScene& scene, std::string_view variant, const support::Camera& camera) {
    View view{camera, testkit::primary_rays(camera), {}, {}, 0};
    view.trace_time = trace_batch(scene, variant, Query::closest_hit, view.rays, view.hits);
    view.hit_count = static_cast<std::size_t>(
        std::count_if(view.hits.begin(), view.hits.end(), [](const Hit& h) { return h.found(); }));
    return view;
}

Rendered shade_view(const support::BuiltScene& scene, std::string_view variant, const View& view, Shade shade,
                    CostMetric metric) {
    Rendered out{support::Image(view.camera.width, view.camera.height), {}};
    if (shade == Shade::cost)
        shade_cost(scene, variant, view, metric, out);
    else
        shade_surface(scene, view, shade, out.image);
    return out;
}

}  // namespace kdtrav::tool

namespace kdtrav::tool {
namespace {

double mrays(std::size_t rays, double seconds) { return seconds > 0 ? rays / seconds / 1e6 : 0.0; }

std::string describe(const WrittenImage& image, const support::Camera& camera) {
    std::string s = image.path + " (" + std::to_string(camera.width) + "x" + std::to_string(camera.height) + ", ";
    if (image.shade != Shade::cost) return s + shade_name(image.shade) + ")";
    const CostRange& r = image.cost;
    return s + "cost: " + cost_metric_name(image.metric) + " per ray, " + std::to_string(r.min) + " to " +
           std::to_string(r.max) + ", colour scale to " + std::to_string(r.scale_max) + ")";
}

}  // namespace

WrittenImage write_image(const Rendered& rendered, const std::string& path, Shade shade, CostMetric metric) {
    std::string error;
    if (!support::write_png(rendered.image, path, error)) throw Failure(error);
    return {path, shade, metric, rendered.cost};
}

void add_render_rows(Table& t, std::string_view variant, const View& view, const std::vector<WrittenImage>& images) {
    const std::size_t n = view.rays.size();
    for (const WrittenImage& image : images) t.add_row({"image", describe(image, view.camera)});
    t.add_row({"variant", std::string(variant) + ", closest hit, 1 thread"});
    t.add_row({"rays", count(n) + " (" + fixed(n ? 100.0 * view.hit_count / n : 0.0, 1) + "% hit)"});
    t.add_row({"trace time", fixed(view.trace_time.cpu, 3) + " s CPU, " + fixed(view.trace_time.wall, 3) + " s wall"});
    t.add_row({"rays per second", fixed(mrays(n, view.trace_time.cpu), 3) + " M (CPU), " +
                                      fixed(mrays(n, view.trace_time.wall), 3) + " M (wall)"});
}

void write_render(JsonWriter& j, std::string_view variant, const View& view, const std::vector<WrittenImage>& images) {
    const std::size_t n = view.rays.size();
    j.key("render").begin_object();
    j.field("width", view.camera.width).field("height", view.camera.height);
    j.key("images").begin_array();
    for (const WrittenImage& image : images) {
        j.begin_object().field("path", image.path).field("shade", shade_name(image.shade));
        if (image.shade == Shade::cost)
            j.field("cost", cost_metric_name(image.metric))
                .field("cost_min", image.cost.min)
                .field("cost_max", image.cost.max)
                .field("cost_scale_max", image.cost.scale_max);
        j.end_object();
    }
    j.end_array();
    j.field("variant", variant).field("query", "closest-hit").field("rays", n).field("hits", view.hit_count);
    j.field("trace_cpu_seconds", view.trace_time.cpu).field("trace_wall_seconds", view.trace_time.wall);
    j.field("cpu_mrays_per_second", mrays(n, view.trace_time.cpu));
    j.field("wall_mrays_per_second", mrays(n, view.trace_time.wall));
    j.end_object();
}

}  // namespace kdtrav::tool
