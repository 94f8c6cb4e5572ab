// SPDX-License-Identifier: Apache-2.0
// Host-side meshes: triangles in file face order, polygons fan-triangulated as
// (0,1,2), (0,2,3), ..., so that triangle i of a Mesh is the `prim` id i in hit files.
#pragma once
#include <span>
#include <string>
#include <vector>

#include "kdtrav/box.hpp"
#include "kdtrav/triangle.hpp"

namespace kdtrav::support {

struct Mesh {
    std::vector<Triangle> triangles;
    std::string name;  // file name or scene name, for messages and tables
};

// A mesh file could not be read. `message` names the file and where (line for text
// formats, byte offset for binary ones, and the record or facet index) and says what is
// wrong.
struct MeshError {
    std::string message;
};

struct MeshLoadResult {
    Mesh mesh;
    bool ok = false;
    MeshError error;
};

// Reads PLY (ascii, binary_little_endian, binary_big_endian; float/double/int vertex
// properties; list faces of any index type), OBJ (v and f lines, negative and v/vt/vn
// indices) and STL (ascii, one or more solids; binary). The format is chosen by content
// (PLY magic; a binary STL's size, 84 + 50 * its triangle count; a first word "solid"),
// else by extension (.ply, .obj, .stl, any case). Non-finite coordinates are passed
// through; the builder rejects them, naming the triangle.
MeshLoadResult load_mesh(const std::string& path);

// Parsers over bytes already in memory (fuzzers use these). `name` is used in messages.
// parse_stl reads binary STL when the size says so (84 + 50 * count bytes, whatever
// the header says), else ascii STL when the first word is "solid" or the bytes are text.
MeshLoadResult parse_ply(const std::string& bytes, const std::string& name);
MeshLoadResult parse_obj(const std::string& bytes, const std::string& name);
MeshLoadResult parse_stl(const std::string& bytes, const std::string& name);

// The bounding box of a triangle's vertices, and of a mesh's (empty for no triangles).
inline Box bounds_of(const Triangle& t) {
    Box b;
    b.extend(t.v0);
    b.extend(t.v1);
    b.extend(t.v2);
    return b;
}
inline Box bounds_of(std::span<const Triangle> triangles) {
    Box b;
    for (const Triangle& t : triangles)
        for (const Vec3& v : {t.v0, t.v1, t.v2}) b.extend(v);
    return b;
}

}  // namespace kdtrav::support
