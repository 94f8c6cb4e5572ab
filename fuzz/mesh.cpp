// SPDX-License-Identifier: Apache-2.0
// Fuzz harness (c): bytes -> the PLY, OBJ and STL parsers (support/mesh_io.cpp). They
// must return a mesh or an error for any input, never crash, hang or read out of
// bounds; a mesh they accept must build (or be rejected with a triangle index) without
// crashing. Every input goes to every parser, so no byte is spent choosing one.
#include <string>

#include "mesh.hpp"
#include "scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace kdtrav;
    using Parser = support::MeshLoadResult (*)(const std::string&, const std::string&);
    static constexpr struct {
        Parser parse;
        const char* name;
    } kParsers[] = {
        {support::parse_ply, "fuzz.ply"}, {support::parse_obj, "fuzz.obj"}, {support::parse_stl, "fuzz.stl"}};
    const std::string bytes(reinterpret_cast<const char*>(data), size);
    for (const auto& parser : kParsers) {
        const support::MeshLoadResult r = parser.parse(bytes, parser.name);
        if (!r.ok) {
            if (r.error.message.empty()) __builtin_trap();  // an error must say what is wrong
            continue;
        }
        if (r.mesh.triangles.size() > 4096) continue;
        support::BuiltScene scene;
        std::string error;
        support::build_scene(r.mesh.triangles, {}, scene, error);
    }
    return 0;
}
