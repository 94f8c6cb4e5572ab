// SPDX-License-Identifier: Apache-2.0
#include "mesh_input.hpp"

#include <cstdio>
#include <cstring>

#include "default_scene.hpp"
#include "errors.hpp"

namespace kdtrav::tool {
namespace {

// Reads and opens an image file, or throws Failure naming the file, the refusal and the
// byte at fault.
OpenedImage open_image_file(const std::string& path, support::AlignedBytes& bytes) {
    std::string error;
    if (!support::read_aligned_file(path, bytes, error)) throw Failure(error);
    const OpenedImage image = open_image(bytes.bytes());
    if (!image.ok()) throw Failure(path + ": " + support::describe_refusal(image));
    return image;
}

support::Mesh mesh_of(const OpenedImage& image, const std::string& path) {
    support::Mesh mesh{support::soup_of(image.scene.mesh), path};
    if (mesh.triangles.empty()) throw Failure(path + ": the image has no triangles");
    return mesh;
}

}  // namespace

// A mesh never starts with the image magic: PLY starts "ply", OBJ is text, and binary
// STL's free 80-byte header is told apart by its size rule.
bool is_image_file(const std::string& path) {
    if (path.empty() || path == "@default") return false;
    std::FILE* file = std::fopen(path.c_str(), "rb");
    if (file == nullptr) return false;  // the mesh loader reports why
    std::byte head[sizeof image_layout::kMagic];
    const std::size_t got = std::fread(head, 1, sizeof head, file);
    std::fclose(file);
    return support::looks_like_image(std::span(head, got));
}

support::Mesh load_input_mesh(const std::string& path) {
    if (is_image_file(path)) {
        support::AlignedBytes bytes;
        return mesh_of(open_image_file(path, bytes), path);
    }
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

Input load_input(const std::string& path, const BuildConfig& config, bool show_progress) {
    Input in;
    if (!is_image_file(path)) {
        in.mesh = load_input_mesh(path);
        in.config = config;
        in.scene = build_or_fail(in.mesh, config, show_progress);
        return in;
    }
    const OpenedImage image = open_image_file(path, in.image);
    in.mesh = mesh_of(image, path);
    in.config.method = image.scene.method;
    in.config.traversal_cost = image.scene.traversal_cost;
    in.config.intersection_cost = image.scene.intersection_cost;
    in.scene.triangles = in.mesh.triangles;
    in.scene.result.tree = image.scene.tree;  // into in.image's buffer, which moves with it
    in.scene.result.bytes_used = image.scene.tree.nodes.size_bytes() + image.scene.tree.references.size_bytes();
    return in;
}

support::AlignedBytes image_of_input(const Input& input) {
    if (input.from_image()) return input.image;
    return support::image_of(input.scene.tree(), input.scene.triangles, input.config);
}

}  // namespace kdtrav::tool
