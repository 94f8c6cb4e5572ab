// SPDX-License-Identifier: Apache-2.0
// The scene every command starts from: a mesh file (or the built-in default scene) and a
// kd-tree built over it with the options the command line chose, or a tree image
// (`kdtrav export`), whose tree is used where it lies, nothing rebuilt.
#pragma once
#include <span>
#include <string>
#include <vector>

#include "args.hpp"
#include "kdtrav/kdtrav.hpp"
#include "mesh.hpp"
#include "scene.hpp"
#include "tree_image.hpp"

namespace kdtrav::tool {

// Loads a mesh file, or the default scene for "@default" or an empty path
// (support::load_mesh_or_default), or the triangles of a tree image (in the image's
// order, which is the mesh file's). Failure names the file and where it is wrong; a mesh
// without triangles is a failure.
support::Mesh load_input_mesh(const std::string& path);

// --method sweep|binned, shared by every command that builds a tree.
OptionSpec method_option();
BuildConfig build_config_from(const ParsedArgs& args);

// Builds a tree over the mesh (progress bar on a terminal when show_progress), or
// throws Failure naming the mesh and the triangle or memory at fault.
support::BuiltScene build_or_fail(const support::Mesh& mesh, const BuildConfig& config, bool show_progress);

// A command's scene. Move-only: for an image, the tree points into `image`.
struct Input {
    support::Mesh mesh;
    support::BuiltScene scene;
    BuildConfig config;           // what built the tree (an image's recorded method and costs)
    support::AlignedBytes image;  // the image's bytes; empty for a mesh

    bool from_image() const { return image.size() != 0; }
};

// A mesh with the tree built over it by `config`, or an image opened in place (--method
// is then ignored: the image's tree is the one it was exported with). A refused image is
// a Failure: "scene.kdt: image corrupt (checksum mismatch) at byte 1234".
Input load_input(const std::string& path, const BuildConfig& config, bool show_progress);

// Whether the file at `path` starts with the tree image magic (false for @default and
// for files that cannot be read: the mesh loader then reports why).
bool is_image_file(const std::string& path);

// The input's tree image: an image's own bytes, or one written from the built tree.
support::AlignedBytes image_of_input(const Input& input);

}  // namespace kdtrav::tool
