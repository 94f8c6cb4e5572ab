// SPDX-License-Identifier: Apache-2.0
// Rendering a built scene with primary rays from a camera (`kdtrav` and `kdtrav render`):
// the rays are traced once (timed), then shaded as a surface or as a heat map of the
// traversal work behind every pixel.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "args.hpp"
#include "camera.hpp"
#include "image.hpp"
#include "json.hpp"
#include "scene.hpp"
#include "stopwatch.hpp"
#include "table.hpp"

namespace kdtrav::tool {

enum class Shade {
    normal,    // the geometric normal as a color, darkened where the surface turns away
    distance,  // gray by hit distance, near bright
    cost,      // heat map of a per-ray count (CostMetric), with a legend bar
};

// What the cost heat map counts per ray (TraversalStats).
enum class CostMetric {
    steps,  // inner nodes + leaves entered: steps(), what the step bounds limit
    tests,  // ray/triangle tests: primitive_tests
};

// --shade normal|distance|cost and --cost steps|tests, shared by render and demo;
// --cost without --shade cost is a UsageError (it would be silently ignored).
OptionSpec shade_option();
OptionSpec cost_option();
Shade shade_from(const ParsedArgs& args, Shade fallback);
CostMetric cost_metric_from(const ParsedArgs& args, Shade shade);
const char* cost_metric_name(CostMetric metric);  // "steps", "tests": the legend's label
const char* shade_name(Shade shade);              // "normal", "distance", "cost"

// The camera's primary rays and their closest hits.
struct View {
    support::Camera camera;
    std::vector<Ray> rays;
    std::vector<Hit> hits;
    bench::Seconds trace_time;  // closest-hit tracing only (no ray generation, no shading)
    std::size_t hit_count = 0;
};

View trace_view(const support::BuiltScene& scene, std::string_view variant, const support::Camera& camera);

// Shade::cost: the range of the counts, and the top of the colour scale.
struct CostRange {
    std::uint64_t min = 0, max = 0;
    std::uint64_t scale_max = 0;  // the kCostScalePercentile-th percentile, <= max
};

// The colour scale ends at this percentile of the image's counts, not at their maximum:
// a few pixels with extreme counts (grazing rays along a wall, say) would otherwise
// leave everything else in the bottom tenth of the map. Counts above it share the top
// colour, and the legend's top label then reads "N+".
inline constexpr double kCostScalePercentile = 99.0;

struct Rendered {
    support::Image image;
    CostRange cost;
};

// Shades the view. Shade::cost traces the rays once more, untimed, with a TraversalStats
// per ray (the timed pass uses NullObserver), and maps [min, scale_max] of the metric
// linearly onto viridis.
Rendered shade_view(const support::BuiltScene& scene, std::string_view variant, const View& view, Shade shade,
                    CostMetric metric = CostMetric::steps);

// An image file written, as the reports describe it.
struct WrittenImage {
    std::string path;
    Shade shade = Shade::normal;
    CostMetric metric = CostMetric::steps;
    CostRange cost;
};

// Writes the PNG, or throws Failure naming the file.
WrittenImage write_image(const Rendered& rendered, const std::string& path, Shade shade, CostMetric metric);

// The figures of a render (images, variant, rays, hits, trace time and speed, CPU
// first) as rows of a field/value table, and as the "render" object of the JSON
// documents (docs/format.md).
void add_render_rows(Table& t, std::string_view variant, const View& view, const std::vector<WrittenImage>& images);
void write_render(JsonWriter& j, std::string_view variant, const View& view, const std::vector<WrittenImage>& images);

}  // namespace kdtrav::tool
