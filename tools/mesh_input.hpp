// SPDX-License-Identifier: Apache-2.0
// The scene every command starts from: a mesh file (or the built-in default scene) and
// a kd-tree built over it with the options the command line chose.
#pragma once
#include <span>
#include <string>
#include <vector>

#include "args.hpp"
#include "kdtrav/kdtrav.hpp"
#include "mesh.hpp"
#include "scene.hpp"

namespace kdtrav::tool {

// Loads a mesh file, or the default scene for "@default" or an empty path
// (support::load_mesh_or_default). Failure names the file and where it is wrong; a mesh
// without triangles is a failure.
support::Mesh load_input_mesh(const std::string& path);

// --method sweep|binned, shared by every command that builds a tree.
OptionSpec method_option();
BuildConfig build_config_from(const ParsedArgs& args);

// Builds a tree over the mesh (progress bar on a terminal when show_progress), or
// throws Failure naming the mesh and the triangle or memory at fault.
support::BuiltScene build_or_fail(const support::Mesh& mesh, const BuildConfig& config, bool show_progress);

}  // namespace kdtrav::tool
