// SPDX-License-Identifier: Apache-2.0
// PLY, OBJ and STL readers. All are fuzzed (parse_ply / parse_obj / parse_stl over
// arbitrary bytes), so every read is bounds-checked, every count from a file is checked
// against the bytes that could hold it before anything is allocated from it, and every
// loop consumes input on each iteration (so none can spin on a huge declared count).
//
// PLY: Turk, "The PLY Polygon File Format" (1994), as written by common tools: ascii,
// binary_little_endian and binary_big_endian bodies, any scalar type for x, y, z, list
// faces under "vertex_indices" or "vertex_index". OBJ: Wavefront's "v" and "f"
// statements. STL: 3D Systems' StereoLithography Interface Specification (1989), ascii
// (one or more solids) and binary (80-byte header, uint32 count, 50-byte records).
#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <span>
#include <string_view>

#include "file_bytes.hpp"
#include "kdtrav/hit.hpp"
#include "mesh.hpp"

namespace kdtrav::support {
namespace {

// ---------------------------------------------------------------- shared helpers

MeshLoadResult failure(std::string message) {
    MeshLoadResult result;
    result.error.message = std::move(message);
    return result;
}

std::string at_line(const std::string& name, std::size_t line) { return name + ":" + std::to_string(line) + ": "; }
std::string at_byte(const std::string& name, std::size_t offset) {
    return name + ": byte " + std::to_string(offset) + ": ";
}

// A token as it may appear in a message: at most 40 characters, control and non-ASCII
// bytes shown as '?', so a binary file cannot garble the terminal.
std::string shown(std::string_view token) {
    std::string out = "'";
    for (std::size_t i = 0; i < token.size() && i < 40; ++i)
        out.push_back(token[i] >= 0x20 && token[i] < 0x7F ? token[i] : '?');
    return out + (token.size() > 40 ? "...'" : "'");
}

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v'; }

void split(std::string_view line, std::vector<std::string_view>& tokens) {
    tokens.clear();
    std::size_t at = 0;
    while (at < line.size()) {
        while (at < line.size() && is_space(line[at])) ++at;
        const std::size_t start = at;
        while (at < line.size() && !is_space(line[at])) ++at;
        if (at > start) tokens.push_back(line.substr(start, at - start));
    }
}

// from_chars rejects a leading '+', which some OBJ writers emit; strip one (but not "+-").
std::string_view without_plus(std::string_view token) {
    if (token.size() > 1 && token[0] == '+' && token[1] != '-') token.remove_prefix(1);
    return token;
}

// A whole token as a double. from_chars is locale-independent and accepts nan and inf,
// which are passed through (the builder rejects them, naming the triangle). Out of
// range values are what strtod makes of them (+-inf or a zero), not an error.
bool parse_double(std::string_view token, double& value) {
    token = without_plus(token);
    const char* end = token.data() + token.size();
    const auto [ptr, ec] = std::from_chars(token.data(), end, value);
    if (ptr != end || token.empty()) return false;
    if (ec == std::errc::result_out_of_range) value = std::strtod(std::string(token).c_str(), nullptr);
    return ec == std::errc() || ec == std::errc::result_out_of_range;
}

// A whole token as an integer of type T; out of range for T is an error.
template <class T>
bool parse_integer(std::string_view token, T& value) {
    token = without_plus(token);
    const char* end = token.data() + token.size();
    const auto [ptr, ec] = std::from_chars(token.data(), end, value);
    return ec == std::errc() && ptr == end && !token.empty();
}

// Lines of text, numbered from 1; a trailing '\r' is dropped so CRLF files read alike.
struct LineCursor {
    std::string_view text;
    std::size_t pos = 0;   // start of the next line
    std::size_t line = 0;  // number of the line last returned

    bool next(std::string_view& out) {
        if (pos >= text.size()) return false;
        const std::size_t newline = text.find('\n', pos);
        const std::size_t end = newline == std::string_view::npos ? text.size() : newline;
        out = text.substr(pos, end - pos);
        if (!out.empty() && out.back() == '\r') out.remove_suffix(1);
        pos = newline == std::string_view::npos ? text.size() : newline + 1;
        ++line;
        return true;
    }
};

// Whitespace-separated tokens of a text, each with the number of the line it starts on.
struct TokenCursor {
    std::string_view text;
    std::size_t pos = 0;         // first byte not yet read
    std::size_t line = 1;        // line of `pos`
    std::size_t token_line = 1;  // line of the token last returned, or of the end of the text

    bool next(std::string_view& token) {
        while (pos < text.size() && is_space(text[pos])) line += text[pos++] == '\n' ? 1 : 0;
        token_line = line;
        if (pos >= text.size()) return false;
        const std::size_t start = pos;
        while (pos < text.size() && !is_space(text[pos])) ++pos;
        token = text.substr(start, pos - start);
        return true;
    }

    // Drops the rest of the current line (free text such as an STL solid's name).
    void skip_line() {
        while (pos < text.size() && text[pos] != '\n') ++pos;
    }
};

// Triangle ids are uint32 with kNoHit reserved for a miss.
bool fits_primitive_ids(std::size_t triangles) { return triangles < kNoHit; }

MeshLoadResult too_many_triangles(std::size_t triangles, const std::string& name) {
    return failure(name + ": " + std::to_string(triangles) + " triangles exceed the 32-bit primitive ids");
}

MeshLoadResult mesh_of(std::vector<Triangle> triangles, const std::string& name) {
    if (!fits_primitive_ids(triangles.size())) return too_many_triangles(triangles.size(), name);
    MeshLoadResult result;
    result.ok = true;
    result.mesh.name = name;
    result.mesh.triangles = std::move(triangles);
    return result;
}

// Vertices and triangles by index while a file is read; positions are looked up at the
// end because a PLY file may list its faces before its vertices.
struct IndexedMesh {
    std::vector<Vec3> vertices;
    std::vector<std::array<std::uint32_t, 3>> triangles;

    // Fan triangulation (0,1,2), (0,2,3), ...: the order mesh.hpp promises, so triangle
    // ids in hit files can be traced back to file faces.
    void add_polygon(std::span<const std::uint32_t> polygon) {
        for (std::size_t k = 1; k + 1 < polygon.size(); ++k)
            triangles.push_back({polygon[0], polygon[k], polygon[k + 1]});
    }

    MeshLoadResult finish(const std::string& name) const {
        std::vector<Triangle> out;
        out.reserve(triangles.size());
        for (const auto& t : triangles) out.push_back({vertices[t[0]], vertices[t[1]], vertices[t[2]]});
        return mesh_of(std::move(out), name);
    }
};

// ---------------------------------------------------------------- PLY header

enum class Scalar : std::uint8_t { i8, u8, i16, u16, i32, u32, f32, f64 };

struct ScalarInfo {
    std::string_view name, alias;  // PLY 1.0 names and the sized names of newer writers
    int bytes;
    double min, max;  // range of the integer types; +-inf for the float types
};

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::array<ScalarInfo, 8> kScalars{{
    {"char", "int8", 1, -128.0, 127.0},
    {"uchar", "uint8", 1, 0.0, 255.0},
    {"short", "int16", 2, -32768.0, 32767.0},
    {"ushort", "uint16", 2, 0.0, 65535.0},
    {"int", "int32", 4, -2147483648.0, 2147483647.0},
    {"uint", "uint32", 4, 0.0, 4294967295.0},
    {"float", "float32", 4, -kInf, kInf},
    {"double", "float64", 8, -kInf, kInf},
}};

const ScalarInfo& info(Scalar s) { return kScalars[static_cast<std::size_t>(s)]; }
bool is_integer(Scalar s) { return s < Scalar::f32; }

bool scalar_from_name(std::string_view name, Scalar& out) {
    for (std::size_t i = 0; i < kScalars.size(); ++i) {
        if (kScalars[i].name == name || kScalars[i].alias == name) {
            out = static_cast<Scalar>(i);
            return true;
        }
    }
    return false;
}

struct PlyProperty {
    std::string name;
    Scalar type = Scalar::f32;  // the item type, for a list
    bool list = false;
    Scalar count_type = Scalar::u8;
};

struct PlyElement {
    std::string name;
    std::uint64_t count = 0;
    std::size_t line = 0;  // header line, for messages about the declaration
    std::vector<PlyProperty> properties;
};

enum class PlyFormat : std::uint8_t { none, ascii, binary_little_endian, binary_big_endian };

struct PlyHeader {
    PlyFormat format = PlyFormat::none;
    std::vector<PlyElement> elements;
    std::size_t data_offset = 0;  // first byte after the end_header line
    std::size_t data_line = 0;    // line number of that byte, for ascii bodies
};

// Parses one header line (already split); false with a message body on error.
class PlyHeaderParser {
public:
    PlyHeader header;
    std::string problem;
    bool done = false;

    bool line(const std::vector<std::string_view>& tok, std::size_t number) {
        if (tok.empty() || tok[0] == "comment" || tok[0] == "obj_info") return true;
        if (tok[0] == "format") return format(tok);
        if (tok[0] == "element") return element(tok, number);
        if (tok[0] == "property") return property(tok);
        if (tok[0] == "end_header") return done = true;
        return bad("unknown header keyword " + shown(tok[0]));
    }

private:
    bool bad(std::string what) {
        problem = "bad header: " + std::move(what);
        return false;
    }

    bool format(const std::vector<std::string_view>& tok) {
        if (header.format != PlyFormat::none) return bad("second format line");
        if (tok.size() != 3) return bad("expected 'format <type> 1.0'");
        if (tok[2] != "1.0") return bad("unsupported PLY version " + shown(tok[2]));
        if (tok[1] == "ascii")
            header.format = PlyFormat::ascii;
        else if (tok[1] == "binary_little_endian")
            header.format = PlyFormat::binary_little_endian;
        else if (tok[1] == "binary_big_endian")
            header.format = PlyFormat::binary_big_endian;
        else
            return bad("unknown format " + shown(tok[1]));
        return true;
    }

    bool element(const std::vector<std::string_view>& tok, std::size_t number) {
        if (tok.size() != 3) return bad("expected 'element <name> <count>'");
        PlyElement e;
        e.name = tok[1];
        e.line = number;
        if (!parse_integer(tok[2], e.count)) return bad("element count " + shown(tok[2]) + " is not a valid count");
        for (const PlyElement& other : header.elements)
            if (other.name == e.name && (e.name == "vertex" || e.name == "face"))
                return bad("second element " + shown(e.name));
        header.elements.push_back(std::move(e));
        return true;
    }

    bool property(const std::vector<std::string_view>& tok) {
        if (header.elements.empty()) return bad("property before any element");
        PlyProperty p;
        p.list = tok.size() >= 2 && tok[1] == "list";
        if (tok.size() != (p.list ? 5u : 3u))
            return bad(p.list ? "expected 'property list <count type> <item type> <name>'"
                              : "expected 'property <type> <name>'");
        const std::string_view type = tok[tok.size() - 2];
        if (!scalar_from_name(type, p.type)) return bad("unknown property type " + shown(type));
        if (p.list && !scalar_from_name(tok[2], p.count_type)) return bad("unknown list count type " + shown(tok[2]));
        if (p.list && !is_integer(p.count_type))
            return bad("list count type " + shown(tok[2]) + " is not an integer type");
        p.name = tok.back();
        std::vector<PlyProperty>& props = header.elements.back().properties;
        for (const PlyProperty& other : props)
            if (other.name == p.name) return bad("second property " + shown(p.name) + " in one element");
        props.push_back(std::move(p));
        return true;
    }
};

bool parse_ply_header(std::string_view bytes, const std::string& name, PlyHeader& header, std::string& error) {
    LineCursor lines{bytes};
    std::string_view line;
    if (!lines.next(line) || line != "ply") {
        error = at_line(name, 1) + "bad header: the file does not start with the line 'ply'";
        return false;
    }
    PlyHeaderParser parser;
    std::vector<std::string_view> tokens;
    while (!parser.done) {
        if (!lines.next(line)) {
            error = at_line(name, lines.line) + "bad header: no end_header line";
            return false;
        }
        split(line, tokens);
        if (!parser.line(tokens, lines.line)) {
            error = at_line(name, lines.line) + parser.problem;
            return false;
        }
    }
    if (parser.header.format == PlyFormat::none) {
        error = at_line(name, lines.line) + "bad header: no format line before end_header";
        return false;
    }
    header = std::move(parser.header);
    header.data_offset = lines.pos;
    header.data_line = lines.line + 1;
    return true;
}

// ---------------------------------------------------------------- PLY layout

constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();

// Where the reader finds what it needs: positions of elements and properties.
struct PlyLayout {
    std::size_t vertex_element = kNone, face_element = kNone;
    std::array<std::size_t, 3> xyz{kNone, kNone, kNone};  // property positions in the vertex element
    std::size_t face_indices = kNone;                     // list position in the face element
    std::uint64_t vertex_count = 0;
};

std::size_t find_property(const PlyElement& e, std::string_view name) {
    for (std::size_t i = 0; i < e.properties.size(); ++i)
        if (e.properties[i].name == name) return i;
    return kNone;
}

std::size_t find_element(const PlyHeader& h, std::string_view name) {
    for (std::size_t i = 0; i < h.elements.size(); ++i)
        if (h.elements[i].name == name) return i;
    return kNone;
}

bool plan_vertices(const PlyHeader& h, const std::string& name, PlyLayout& layout, std::string& error) {
    layout.vertex_element = find_element(h, "vertex");
    if (layout.vertex_element == kNone) return true;  // no vertices: any face index is out of range
    const PlyElement& e = h.elements[layout.vertex_element];
    constexpr std::array<std::string_view, 3> kAxes{"x", "y", "z"};
    for (std::size_t a = 0; a < 3; ++a) {
        layout.xyz[a] = find_property(e, kAxes[a]);
        const bool missing = layout.xyz[a] == kNone;
        if (missing || e.properties[layout.xyz[a]].list) {
            error = at_line(name, e.line) + "element 'vertex' has no scalar property '" + std::string(kAxes[a]) + "'";
            return false;
        }
    }
    // Indices are kept as uint32; more vertices than that could not be addressed anyway.
    if (e.count > std::numeric_limits<std::uint32_t>::max()) {
        error = at_line(name, e.line) + "element 'vertex' declares " + std::to_string(e.count) +
                " vertices, more than 2^32 - 1";
        return false;
    }
    layout.vertex_count = e.count;
    return true;
}

bool plan_faces(const PlyHeader& h, const std::string& name, PlyLayout& layout, std::string& error) {
    layout.face_element = find_element(h, "face");
    if (layout.face_element == kNone) return true;
    const PlyElement& e = h.elements[layout.face_element];
    layout.face_indices = find_property(e, "vertex_indices");
    if (layout.face_indices == kNone) layout.face_indices = find_property(e, "vertex_index");
    const PlyProperty* p = layout.face_indices == kNone ? nullptr : &e.properties[layout.face_indices];
    if (p == nullptr || !p->list || !is_integer(p->type)) {
        error =
            at_line(name, e.line) + "element 'face' has no integer list property 'vertex_indices' or 'vertex_index'";
        return false;
    }
    return true;
}

// Fewest bytes one record can take: each scalar its size in binary; in ascii each value
// is a token of at least one character plus a separator. A list takes at least its count.
std::uint64_t min_record_bytes(const PlyElement& e, PlyFormat format) {
    std::uint64_t bytes = 0;
    for (const PlyProperty& p : e.properties)
        bytes +=
            format == PlyFormat::ascii ? 2 : static_cast<std::uint64_t>(info(p.list ? p.count_type : p.type).bytes);
    return bytes;
}

// Rejects declared counts the file is too small to hold, before any allocation sized by
// them: "element vertex 4000000000" in a 100-byte file is an error, not a 48 GB vector.
bool check_counts(const PlyHeader& h, const std::string& name, std::size_t file_size, std::string& error) {
    // +1 in ascii: the last token needs no separator after it.
    std::uint64_t left = file_size - h.data_offset + (h.format == PlyFormat::ascii ? 1 : 0);
    for (const PlyElement& e : h.elements) {
        const std::uint64_t per_record = min_record_bytes(e, h.format);
        if (per_record == 0) continue;
        if (e.count > left / per_record) {
            error = at_line(name, e.line) + "element '" + e.name + "' declares " + std::to_string(e.count) +
                    " records of at least " + std::to_string(per_record) + " bytes, but only " +
                    std::to_string(file_size - h.data_offset) + " bytes follow the header";
            return false;
        }
        left -= e.count * per_record;
    }
    return true;
}

// ---------------------------------------------------------------- PLY body readers
// Two readers with one interface, so the element logic below exists once (and the
// binary one takes the byte order, so both binary formats share it):
//   read(type, value)  the next value; false on failure, see fail()
//   skip(type, count)  skips the items of a list
//   fail(what)         false; `location` = where the last value attempted starts
//                      ("FILE:LINE: " or "FILE: byte OFFSET: "), `problem` = what

class AsciiReader {
public:
    std::string location, problem;

    AsciiReader(std::string_view data, std::size_t offset, std::size_t line, const std::string& name)
        : tokens_{data, offset, line, line}, name_(name) {}

    bool read(Scalar, double& value) {
        std::string_view token;
        if (!tokens_.next(token)) return fail("unexpected end of file");
        if (!parse_double(token, value)) return fail("non-numeric token " + shown(token));
        return true;
    }

    bool skip(Scalar type, std::uint64_t count) {
        double ignored = 0.0;
        for (std::uint64_t i = 0; i < count; ++i)  // each read consumes a token or fails
            if (!read(type, ignored)) return false;
        return true;
    }

    bool fail(const std::string& what) {
        location = at_line(name_, tokens_.token_line);
        problem = what;
        return false;
    }

private:
    TokenCursor tokens_;
    const std::string& name_;
};

class BinaryReader {
public:
    std::string location, problem;

    BinaryReader(std::string_view data, std::size_t offset, std::endian order, const std::string& name)
        : data_(data), pos_(offset), mark_(offset), order_(order), name_(name) {}

    bool read(Scalar type, double& value) {
        mark_ = pos_;
        const auto bytes = static_cast<std::size_t>(info(type).bytes);
        if (data_.size() - pos_ < bytes) return truncated(bytes);
        value = decode(type, load(data_.data() + pos_, info(type).bytes));
        pos_ += bytes;
        return true;
    }

    bool skip(Scalar type, std::uint64_t count) {
        const auto bytes = static_cast<std::uint64_t>(info(type).bytes);
        if (count > (data_.size() - pos_) / bytes) return truncated(count * bytes);  // count < 2^32: no overflow
        pos_ += static_cast<std::size_t>(count * bytes);
        return true;
    }

    bool fail(const std::string& what) {
        location = at_byte(name_, mark_);
        problem = what;
        return false;
    }

private:
    bool truncated(std::uint64_t needed) {
        mark_ = pos_;
        return fail("unexpected end of data: " + std::to_string(needed) + " bytes needed, " +
                    std::to_string(data_.size() - pos_) + " left");
    }

    std::uint64_t load(const char* p, int bytes) const {
        return order_ == std::endian::little ? detail::load_le(p, bytes) : detail::load_be(p, bytes);
    }

    static double decode(Scalar type, std::uint64_t bits) {
        switch (type) {  // C++20 makes the unsigned-to-signed conversions modular
            case Scalar::i8: return static_cast<std::int8_t>(bits);
            case Scalar::u8: return static_cast<std::uint8_t>(bits);
            case Scalar::i16: return static_cast<std::int16_t>(bits);
            case Scalar::u16: return static_cast<std::uint16_t>(bits);
            case Scalar::i32: return static_cast<std::int32_t>(bits);
            case Scalar::u32: return static_cast<std::uint32_t>(bits);
            case Scalar::f32: return std::bit_cast<float>(static_cast<std::uint32_t>(bits));
            case Scalar::f64: return std::bit_cast<double>(bits);
        }
        return 0.0;
    }

    std::string_view data_;
    std::size_t pos_, mark_;
    std::endian order_;
    const std::string& name_;
};

// ---------------------------------------------------------------- PLY elements

// An integer value of `type`: integral and in the type's range (ascii tokens can hold
// anything; binary ones always pass). Keeps later casts to integers defined.
template <class Reader>
bool read_integer(Reader& r, Scalar type, std::int64_t& out) {
    double v = 0.0;
    if (!r.read(type, v)) return false;
    if (!(v >= info(type).min && v <= info(type).max && v == std::floor(v)))
        return r.fail("expected an integer of type " + std::string(info(type).name));
    out = static_cast<std::int64_t>(v);
    return true;
}

template <class Reader>
bool read_list_count(Reader& r, const PlyProperty& p, std::uint64_t& count) {
    std::int64_t n = 0;
    if (!read_integer(r, p.count_type, n)) return false;
    if (n < 0) return r.fail("negative list count " + std::to_string(n));
    count = static_cast<std::uint64_t>(n);
    return true;
}

template <class Reader>
bool skip_property(Reader& r, const PlyProperty& p) {
    double ignored = 0.0;
    if (!p.list) return r.read(p.type, ignored);
    std::uint64_t count = 0;
    return read_list_count(r, p, count) && r.skip(p.type, count);
}

template <class Reader>
bool read_vertex(Reader& r, const PlyElement& e, const PlyLayout& layout, IndexedMesh& mesh) {
    double xyz[3] = {0.0, 0.0, 0.0};
    for (std::size_t i = 0; i < e.properties.size(); ++i) {
        const std::size_t axis = i == layout.xyz[0] ? 0 : i == layout.xyz[1] ? 1 : i == layout.xyz[2] ? 2 : 3;
        if (axis == 3) {
            if (!skip_property(r, e.properties[i])) return false;
        } else if (!r.read(e.properties[i].type, xyz[axis])) {
            return false;
        }
    }
    // A double beyond float range becomes +-inf, which the builder reports.
    mesh.vertices.push_back({static_cast<float>(xyz[0]), static_cast<float>(xyz[1]), static_cast<float>(xyz[2])});
    return true;
}

template <class Reader>
bool read_face_indices(Reader& r, const PlyProperty& p, const PlyLayout& layout, std::vector<std::uint32_t>& polygon) {
    std::uint64_t count = 0;
    if (!read_list_count(r, p, count)) return false;
    if (count < 3) return r.fail("face has " + std::to_string(count) + " vertices, at least 3 are needed");
    polygon.clear();
    for (std::uint64_t k = 0; k < count; ++k) {  // each read consumes input or fails
        std::int64_t index = 0;
        if (!read_integer(r, p.type, index)) return false;
        if (index < 0 || static_cast<std::uint64_t>(index) >= layout.vertex_count)
            return r.fail("face index " + std::to_string(index) + " is out of range (the file has " +
                          std::to_string(layout.vertex_count) + " vertices)");
        polygon.push_back(static_cast<std::uint32_t>(index));
    }
    return true;
}

template <class Reader>
bool read_face(Reader& r, const PlyElement& e, const PlyLayout& layout, IndexedMesh& mesh,
               std::vector<std::uint32_t>& polygon) {
    for (std::size_t i = 0; i < e.properties.size(); ++i) {
        const bool ok = i == layout.face_indices ? read_face_indices(r, e.properties[i], layout, polygon)
                                                 : skip_property(r, e.properties[i]);
        if (!ok) return false;
    }
    mesh.add_polygon(polygon);
    return true;
}

template <class Reader>
bool read_record(Reader& r, const PlyHeader& h, std::size_t element, const PlyLayout& layout, IndexedMesh& mesh,
                 std::vector<std::uint32_t>& polygon) {
    const PlyElement& e = h.elements[element];
    if (element == layout.vertex_element) return read_vertex(r, e, layout, mesh);
    if (element == layout.face_element) return read_face(r, e, layout, mesh, polygon);
    for (const PlyProperty& p : e.properties)
        if (!skip_property(r, p)) return false;
    return true;
}

template <class Reader>
bool read_elements(Reader& r, const PlyHeader& h, const PlyLayout& layout, IndexedMesh& mesh, std::string& error) {
    std::vector<std::uint32_t> polygon;
    for (std::size_t element = 0; element < h.elements.size(); ++element) {
        const PlyElement& e = h.elements[element];
        if (e.properties.empty()) continue;  // such records occupy no bytes: nothing to read
        for (std::uint64_t i = 0; i < e.count; ++i) {
            if (!read_record(r, h, element, layout, mesh, polygon)) {
                error = r.location + "element '" + e.name + "' record " + std::to_string(i) + ": " + r.problem;
                return false;
            }
        }
    }
    return true;
}

bool looks_like_ply(std::string_view bytes) { return bytes.starts_with("ply\n") || bytes.starts_with("ply\r\n"); }

// ---------------------------------------------------------------- OBJ

// One "i", "i/j", "i/j/k" or "i//k" reference; only the position index i is used, the
// others are checked to be integers or empty. Indices are 1-based, negative ones count
// back from the last vertex defined so far (OBJ spec, "Referencing vertex data").
bool parse_obj_index(std::string_view token, std::size_t defined, std::uint32_t& out, std::string& problem) {
    std::array<std::string_view, 3> parts{};
    std::size_t count = 0;  // parts found; 4 means too many
    for (std::size_t start = 0;;) {
        const std::size_t slash = token.find('/', start);
        if (count == 3) {
            count = 4;
            break;
        }
        parts[count++] = token.substr(start, slash - start);  // npos - start: to the end
        if (slash == std::string_view::npos) break;
        start = slash + 1;
    }
    std::int64_t ignored = 0, index = 0;
    bool ok = count <= 3 && parse_integer(parts[0], index);
    for (std::size_t i = 1; ok && i < count; ++i) ok = parts[i].empty() || parse_integer(parts[i], ignored);
    if (!ok) {
        problem = "bad face vertex " + shown(token) + " (expected i, i/j, i/j/k or i//k)";
        return false;
    }
    const auto n = static_cast<std::int64_t>(defined);
    const std::int64_t resolved = index > 0 ? index - 1 : n + index;  // index == 0 resolves out of range below
    if (index == 0 || resolved < 0 || resolved >= n) {
        problem = "face index " + std::to_string(index) + " is out of range (" + std::to_string(defined) +
                  " vertices defined so far)";
        return false;
    }
    out = static_cast<std::uint32_t>(resolved);
    return true;
}

bool parse_obj_vertex(const std::vector<std::string_view>& tok, IndexedMesh& mesh, std::string& problem) {
    if (tok.size() < 4) {
        problem = "vertex needs 3 coordinates";
        return false;
    }
    // Vertex indices are uint32 (mesh.hpp triangles); a larger file cannot be addressed.
    if (mesh.vertices.size() == std::numeric_limits<std::uint32_t>::max()) {
        problem = "more than 2^32 - 1 vertices";
        return false;
    }
    double xyz[3];
    for (std::size_t a = 0; a < 3; ++a) {
        if (!parse_double(tok[a + 1], xyz[a])) {
            problem = "non-numeric token " + shown(tok[a + 1]) + " in a vertex";
            return false;
        }
    }
    mesh.vertices.push_back({static_cast<float>(xyz[0]), static_cast<float>(xyz[1]), static_cast<float>(xyz[2])});
    return true;
}

bool parse_obj_face(const std::vector<std::string_view>& tok, IndexedMesh& mesh, std::vector<std::uint32_t>& polygon,
                    std::string& problem) {
    if (tok.size() < 4) {
        problem = "face has " + std::to_string(tok.size() - 1) + " vertices, at least 3 are needed";
        return false;
    }
    polygon.resize(tok.size() - 1);
    for (std::size_t i = 1; i < tok.size(); ++i)
        if (!parse_obj_index(tok[i], mesh.vertices.size(), polygon[i - 1], problem)) return false;
    mesh.add_polygon(polygon);
    return true;
}

// Everything after '#' is a comment.
std::string_view strip_comment(std::string_view line) { return line.substr(0, line.find('#')); }

// ---------------------------------------------------------------- STL, binary

constexpr std::size_t kStlHeaderBytes = 80;  // free text, may begin with "solid"
constexpr std::size_t kStlFirstRecord = kStlHeaderBytes + 4;
constexpr std::size_t kStlRecordBytes = 50;  // normal, 3 vertices (12 floats), uint16 attribute

std::uint64_t declared_stl_triangles(std::string_view bytes) {
    return detail::load_le(bytes.data() + kStlHeaderBytes, 4);
}

// A binary STL has no magic, only a size: 84 + 50 * count. Robust readers decide by it,
// since exporters also write headers starting with "solid".
bool is_binary_stl(std::string_view bytes) {
    return bytes.size() >= kStlFirstRecord &&
           kStlFirstRecord + kStlRecordBytes * declared_stl_triangles(bytes) == bytes.size();
}

// Why `bytes` is not a binary STL, and at which byte; for a file where is_binary_stl fails.
std::string binary_stl_problem(std::string_view bytes, std::size_t& offset) {
    if (bytes.size() < kStlFirstRecord) {
        offset = 0;
        return "too short for a binary STL: the header and triangle count take 84 bytes, the file has " +
               std::to_string(bytes.size());
    }
    offset = kStlHeaderBytes;
    const std::uint64_t count = declared_stl_triangles(bytes);
    const std::uint64_t expected = kStlFirstRecord + kStlRecordBytes * count;
    std::string what = "binary STL declares " + std::to_string(count) + " triangles (" + std::to_string(expected) +
                       " bytes), but the file has " + std::to_string(bytes.size()) + " bytes: ";
    if (bytes.size() > expected)
        return what + std::to_string(bytes.size() - expected) + " bytes follow the last record";
    const std::size_t record = (bytes.size() - kStlFirstRecord) / kStlRecordBytes;
    return what + "record " + std::to_string(record) + " at byte " +
           std::to_string(kStlFirstRecord + record * kStlRecordBytes) + " is truncated";
}

// Records are read as bits: NaN and infinite coordinates pass through, like every
// reader here, and the builder rejects them naming the triangle.
MeshLoadResult parse_binary_stl(std::string_view bytes, const std::string& name) {
    const auto load_float = [&](std::size_t at) {
        return std::bit_cast<float>(static_cast<std::uint32_t>(detail::load_le(bytes.data() + at, 4)));
    };
    const auto load_vertex = [&](std::size_t at) {
        return Vec3{load_float(at), load_float(at + 4), load_float(at + 8)};
    };
    std::vector<Triangle> triangles;
    const std::uint64_t count = declared_stl_triangles(bytes);  // is_binary_stl: the bytes are there
    triangles.reserve(static_cast<std::size_t>(count));
    for (std::size_t at = kStlFirstRecord; at < bytes.size(); at += kStlRecordBytes)  // the normal at `at` is unused
        triangles.push_back({load_vertex(at + 12), load_vertex(at + 24), load_vertex(at + 36)});
    return mesh_of(std::move(triangles), name);
}

// ---------------------------------------------------------------- STL, ascii

// Keywords in any case: some CAD exporters write "SOLID", "FACET NORMAL", ...
bool is_keyword(std::string_view token, std::string_view keyword) {
    if (token.size() != keyword.size()) return false;
    for (std::size_t i = 0; i < token.size(); ++i)
        if ((token[i] >= 'A' && token[i] <= 'Z' ? token[i] - 'A' + 'a' : token[i]) != keyword[i]) return false;
    return true;
}

// "solid" as the first word: ascii STL, or a binary one whose header says so.
bool starts_with_solid(std::string_view bytes) {
    TokenCursor tokens{bytes};
    std::string_view first;
    return tokens.next(first) && is_keyword(first, "solid");
}

// solid NAME (facet normal N N N outer loop vertex V V V x3 endloop endfacet)* endsolid NAME,
// one or more times. Errors name the line of the offending token and, inside a facet,
// its index (the triangle id).
class AsciiStlParser {
public:
    AsciiStlParser(std::string_view text, const std::string& name) : tokens_{text}, name_(name) {}

    bool parse() {
        std::string_view token;
        if (!next(token, "'solid'")) return false;
        for (;;) {  // each pass consumes a solid or fails
            if (!is_keyword(token, "solid")) return unexpected(token, "'solid'");
            tokens_.skip_line();
            if (!read_solid()) return false;
            if (!tokens_.next(token)) return true;  // end of file after endsolid
        }
    }

    std::vector<Triangle> triangles;
    std::string error;

private:
    bool read_solid() {
        for (std::string_view token;;) {  // each pass consumes a facet or fails
            if (!next(token, "'facet' or 'endsolid'")) return false;
            if (is_keyword(token, "endsolid")) {
                tokens_.skip_line();
                return true;
            }
            if (!is_keyword(token, "facet")) return unexpected(token, "'facet' or 'endsolid'");
            if (!read_facet()) return false;
        }
    }

    bool read_facet() {
        facet_ = "facet " + std::to_string(triangles.size()) + ": ";
        Vec3 normal, v0, v1, v2;  // the normal is checked to be numbers, then unused
        const bool ok = expect("normal") && read_vec3(normal, "facet normal") && expect("outer") && expect("loop") &&
                        expect("vertex") && read_vec3(v0, "vertex") && expect("vertex") && read_vec3(v1, "vertex") &&
                        expect("vertex") && read_vec3(v2, "vertex") &&
                        expect("endloop", " (an STL facet has exactly 3 vertices)") && expect("endfacet");
        if (ok) triangles.push_back({v0, v1, v2});
        facet_.clear();
        return ok;
    }

    bool read_vec3(Vec3& out, std::string_view what) {
        for (int a = 0; a < 3; ++a) {
            std::string_view token;
            double value = 0.0;
            if (!next(token, "a number")) return false;
            if (!parse_double(token, value))
                return fail("non-numeric token " + shown(token) + " in a " + std::string(what));
            out[a] = static_cast<float>(value);  // beyond float range: +-inf, which the builder reports
        }
        return true;
    }

    bool expect(std::string_view keyword, std::string_view note = "") {
        std::string_view token;
        const std::string wanted = "'" + std::string(keyword) + "'";
        if (!next(token, wanted)) return false;
        return is_keyword(token, keyword) || unexpected(token, wanted + std::string(note));
    }

    bool next(std::string_view& token, const std::string& wanted) {
        return tokens_.next(token) || fail("unexpected end of file: expected " + wanted);
    }

    bool unexpected(std::string_view token, const std::string& wanted) {
        return fail("expected " + wanted + ", found " + shown(token));
    }

    bool fail(const std::string& what) {
        error = at_line(name_, tokens_.token_line) + facet_ + what;
        return false;
    }

    TokenCursor tokens_;
    const std::string& name_;
    std::string facet_;  // "facet K: " while inside one
};

// Printable ASCII and whitespace only, as ascii STL is. A file with other bytes that
// fails as ascii STL may be a binary STL with a wrong count, and the message says so.
bool is_text(std::string_view bytes) {
    for (const char c : bytes)
        if (!(is_space(c) || (c >= 0x20 && c < 0x7F))) return false;
    return true;
}

MeshLoadResult parse_ascii_stl(std::string_view bytes, const std::string& name) {
    AsciiStlParser parser(bytes, name);
    if (parser.parse()) return mesh_of(std::move(parser.triangles), name);
    if (bytes.size() >= kStlFirstRecord && !is_text(bytes)) {
        std::size_t offset = 0;
        const std::string problem = binary_stl_problem(bytes, offset);
        return failure(parser.error + " (nor is it binary STL: byte " + std::to_string(offset) + ": " + problem + ")");
    }
    return failure(parser.error);
}

}  // namespace

// ---------------------------------------------------------------- public API

MeshLoadResult parse_ply(const std::string& bytes, const std::string& name) {
    if (bytes.empty()) return failure(name + ": file is empty");
    PlyHeader header;
    PlyLayout layout;
    std::string error;
    if (!parse_ply_header(bytes, name, header, error) || !plan_vertices(header, name, layout, error) ||
        !plan_faces(header, name, layout, error) || !check_counts(header, name, bytes.size(), error))
        return failure(error);
    IndexedMesh mesh;
    mesh.vertices.reserve(static_cast<std::size_t>(layout.vertex_count));  // bounded by check_counts
    if (header.format == PlyFormat::ascii) {
        AsciiReader reader(bytes, header.data_offset, header.data_line, name);
        if (!read_elements(reader, header, layout, mesh, error)) return failure(error);
    } else {
        const auto order = header.format == PlyFormat::binary_big_endian ? std::endian::big : std::endian::little;
        BinaryReader reader(bytes, header.data_offset, order, name);
        if (!read_elements(reader, header, layout, mesh, error)) return failure(error);
    }
    return mesh.finish(name);
}

MeshLoadResult parse_obj(const std::string& bytes, const std::string& name) {
    if (bytes.empty()) return failure(name + ": file is empty");
    std::string_view text = bytes;
    if (text.starts_with("\xEF\xBB\xBF")) text.remove_prefix(3);  // UTF-8 byte order mark
    // UTF-16 would otherwise read as lines of unknown statements: an empty mesh, silently.
    if (text.starts_with("\xFE\xFF") || text.starts_with("\xFF\xFE"))
        return failure(at_line(name, 1) + "UTF-16 text is not supported (save the file as UTF-8 or ASCII)");
    LineCursor lines{text};
    IndexedMesh mesh;
    std::vector<std::string_view> tokens;
    std::vector<std::uint32_t> polygon;
    std::string_view line;
    std::string problem;
    while (lines.next(line)) {
        split(strip_comment(line), tokens);
        if (tokens.empty()) continue;
        const bool ok = tokens[0] == "v"   ? parse_obj_vertex(tokens, mesh, problem)
                        : tokens[0] == "f" ? parse_obj_face(tokens, mesh, polygon, problem)
                                           : true;  // vt, vn, g, o, usemtl, l, ...: not geometry we trace
        if (!ok) return failure(at_line(name, lines.line) + problem);
    }
    return mesh.finish(name);
}

MeshLoadResult parse_stl(const std::string& bytes, const std::string& name) {
    if (bytes.empty()) return failure(name + ": file is empty");
    if (is_binary_stl(bytes)) return parse_binary_stl(bytes, name);
    // Text is read as ascii even without "solid", so that its errors are about keywords.
    if (starts_with_solid(bytes) || is_text(bytes)) return parse_ascii_stl(bytes, name);
    std::size_t offset = 0;
    const std::string problem = binary_stl_problem(bytes, offset);
    return failure(at_byte(name, offset) + problem);
}

MeshLoadResult load_mesh(const std::string& path) {
    std::string bytes, error;
    if (!detail::read_file_bytes(path, bytes, error)) return failure(error);
    // Content first: a file's name can lie, its first bytes rarely do. An OBJ reader
    // would read an STL file as an empty mesh, silently.
    if (looks_like_ply(bytes)) return parse_ply(bytes, path);
    if (is_binary_stl(bytes) || starts_with_solid(bytes)) return parse_stl(bytes, path);
    std::string extension = std::filesystem::path(path).extension().string();
    for (char& c : extension) c = static_cast<char>(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c);
    if (extension == ".ply") return parse_ply(bytes, path);
    if (extension == ".obj") return parse_obj(bytes, path);
    if (extension == ".stl") return parse_stl(bytes, path);
    if (bytes.empty()) return failure(path + ": file is empty");
    return failure(path +
                   ": unknown mesh format: not PLY or STL by content, and the name does not end in .ply, .obj or .stl");
}

}  // namespace kdtrav::support
