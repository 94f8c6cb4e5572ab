// SPDX-License-Identifier: Apache-2.0
// A strict JSON reader for the files the tool reads back (`kdtrav verify --merge`).
// The files come from other machines and may be truncated, edited or not JSON at all,
// so the reader is written for hostile input: RFC 8259 grammar only, nesting depth and
// size limits, no recursion deeper than the limit, every error a JsonError with the
// byte offset, line and column where the text stops making sense.
#pragma once
#include <cstddef>
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace kdtrav::tool {

struct JsonError : std::runtime_error {
    JsonError(const std::string& what, std::size_t byte, bool at_end)
        : std::runtime_error(what), byte(byte), at_end(at_end) {}
    std::size_t byte;  // offset of the offending character
    bool at_end;       // the text ended before the document did (a truncated file)
};

class JsonValue {
public:
    enum class Kind { null, boolean, number, string, array, object };

    Kind kind = Kind::null;
    std::size_t at = 0;  // byte offset of the value in the text, for messages
    bool boolean = false;
    std::string text;               // a string's value, or a number's literal as written
    std::vector<JsonValue> items;   // an array's elements, or an object's values
    std::vector<std::string> keys;  // an object's keys, in document order (items[i] is keys[i]'s value)

    // The member called `key`, or nullptr (also when this is not an object).
    const JsonValue* find(std::string_view key) const;
};

inline constexpr std::size_t kJsonMaxDepth = 64;

// Parses one document (surrounding white space allowed, nothing else after it).
// Duplicate keys in an object are an error: a reader could not tell which one counts.
JsonValue parse_json(std::string_view text);

// "line 3, column 7" for a byte offset of `text`.
std::string json_position(std::string_view text, std::size_t byte);

}  // namespace kdtrav::tool
