// SPDX-License-Identifier: Apache-2.0
// `--json`, for every command that prints figures: the option, where the text report
// goes instead, and the fields every document starts with (docs/format.md, "JSON
// output"). Commands write their own fields after begin_document().
#pragma once
#include <iostream>
#include <string_view>

#include "args.hpp"
#include "json.hpp"
#include "version.hpp"

namespace kdtrav::tool {

// Raised when a field of any document is renamed or removed or changes its meaning;
// new fields do not raise it, so readers should ignore fields they do not know.
inline constexpr int kJsonSchemaVersion = 1;

inline OptionSpec json_option() {
    return {"--json", "", "", "print a JSON document on stdout (the text report goes to stderr)"};
}

inline bool wants_json(const ParsedArgs& args) { return args.flag("--json"); }

// With --json, stdout carries the document alone, so a script can parse it whole; the
// text report is still written, to stderr, for logs and people.
inline std::ostream& text_stream(const ParsedArgs& args) { return wants_json(args) ? std::cerr : std::cout; }

// Opens the document's top-level object with the fields every document carries; the
// command closes it (j.end_object()) after its own fields.
inline JsonWriter& begin_document(JsonWriter& j, std::string_view command) {
    return j.begin_object()
        .field("tool_version", kToolVersion)
        .field("schema_version", kJsonSchemaVersion)
        .field("command", command);
}

}  // namespace kdtrav::tool
