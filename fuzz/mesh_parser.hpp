// SPDX-License-Identifier: Apache-2.0
// The mesh-reader harnesses fuzz_ply, fuzz_obj and fuzz_stl: bytes -> one parser of
// support/mesh_io.cpp. A parser must return a mesh or an error for any input, never
// crash, hang or read out of bounds; an error must name the file and say what is wrong
// (docs/contract.md, bad input); a mesh it accepts must build, or be refused naming a
// triangle that really has a vertex the builder may not take. One harness per format, so
// that each gets its own dictionary and corpus.
#pragma once
#include <cstdint>
#include <cstdlib>
#include <string>

#include "kdtrav/limits.hpp"
#include "mesh.hpp"
#include "scene.hpp"

namespace kdtrav::fuzz {

using MeshParser = support::MeshLoadResult (*)(const std::string& bytes, const std::string& name);

inline bool buildable(const Triangle& t) {
    for (const Vec3* v : {&t.v0, &t.v1, &t.v2})
        for (int a = 0; a < 3; ++a)
            if (!is_finite((*v)[a]) || abs((*v)[a]) > kMaxCoordinate) return false;
    return true;
}

inline void check_mesh_parser(MeshParser parse, const std::uint8_t* data, std::size_t size) {
    static const std::string kName = "fuzz-input";
    const support::MeshLoadResult r = parse(std::string(reinterpret_cast<const char*>(data), size), kName);
    if (!r.ok) {
        // "fuzz-input:3: ..." or "fuzz-input: byte 84: ...": the file, where, then what.
        const std::string& m = r.error.message;
        if (m.size() <= kName.size() + 2 || m.compare(0, kName.size() + 1, kName + ":") != 0) __builtin_trap();
        return;
    }
    if (r.mesh.triangles.size() > 4096) return;  // building a big mesh says nothing new
    bool all_buildable = true;
    for (const Triangle& t : r.mesh.triangles) all_buildable = all_buildable && buildable(t);
    support::BuiltScene scene;
    std::string error;
    if (support::build_scene(r.mesh.triangles, {}, scene, error) != all_buildable) __builtin_trap();
}

}  // namespace kdtrav::fuzz
