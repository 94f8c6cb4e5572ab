// SPDX-License-Identifier: Apache-2.0
#include "scene.hpp"

#include <chrono>

#include "progress.hpp"

namespace kdtrav::support {

bool build_scene(std::vector<Triangle> triangles, const BuildConfig& config_in, BuiltScene& out, std::string& error,
                 bool show_progress) {
    out.triangles = std::move(triangles);
    BuildConfig config = config_in;
    Progress progress("building kd-tree");
    if (show_progress) {
        config.progress = &Progress::callback;
        config.progress_context = &progress;
    }
    out.arena.resize(required_bytes(out.triangles.size(), config));
    const auto start = std::chrono::steady_clock::now();
    out.result = build(out.triangles, out.arena, config);
    out.build_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    switch (out.result.status) {
        case Status::ok: return true;
        case Status::invalid_triangle:
            error = "triangle " + std::to_string(out.result.bad_triangle) + ": " +
                    (out.result.reason == InvalidTriangle::non_finite_vertex
                         ? "a vertex coordinate is NaN or infinite"
                         : "a vertex coordinate exceeds 2^100 in magnitude");
            return false;
        case Status::arena_too_small:
            error = "build arena too small: " + std::to_string(out.result.bytes_needed) + " bytes needed";
            return false;
        default: error = status_name(out.result.status); return false;
    }
}

}  // namespace kdtrav::support
