// SPDX-License-Identifier: Apache-2.0
#include "mesh_input.hpp"

#include "default_scene.hpp"
#include "errors.hpp"

namespace kdtrav::tool {

support::Mesh load_input_mesh(const std::string& path) {
    support::MeshLoadResult loaded = support::load_mesh_or_default(path);
    if (!loaded.ok) throw Failure(loaded.error.message.empty() ? path + ": cannot read mesh" : loaded.error.message);
    support::Mesh mesh = std::move(loaded.mesh);
    if (mesh.name.empty()) mesh.name = path;
    if (mesh.triangles.empty()) throw Failure(mesh.name + ": the mesh has no triangles");
    return mesh;
}

OptionSpec method_option() {
    return {"--method", "", "sweep|binned", "SAH builder: exact event sweep (default) or binned"};
}

BuildConfig build_config_from(const ParsedArgs& args) {
    BuildConfig config;
    config.method =
        args.choice("--method", {"sweep", "binned"}, "sweep") == "binned" ? SplitMethod::binned : SplitMethod::sweep;
    return config;
}

support::BuiltScene build_or_fail(const support::Mesh& mesh, const BuildConfig& config, bool show_progress) {
    support::BuiltScene scene;
    std::string error;
    if (!support::build_scene(mesh.triangles, config, scene, error, show_progress))
        throw Failure(mesh.name + ": " + error);
    return scene;
}

}  // namespace kdtrav::tool
