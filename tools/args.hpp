// SPDX-License-Identifier: Apache-2.0
// Command-line parsing shared by every subcommand: a command declares its positionals
// and options once (CommandSpec), which gives both the parser and the --help text.
//
// Accepted forms: `--name VALUE`, `--name=VALUE`, `-o VALUE`, flags `--name`, and `--`
// ending the options. Unknown options, missing values, repeated options and wrong
// positional counts are UsageErrors that name the offending argument.
#pragma once
#include <cstdint>
#include <initializer_list>
#include <iosfwd>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace kdtrav::tool {

struct OptionSpec {
    std::string name;   // "--size"
    std::string alias;  // "-o", or empty
    std::string value;  // placeholder shown in help ("WxH"); empty for a flag
    std::string help;
    bool required = false;  // parse_args reports a missing required option
};

struct CommandSpec {
    std::string name;                      // "render"
    std::vector<std::string> positionals;  // names in order; the first min_positionals are required
    std::size_t min_positionals = 0;
    std::string summary;  // one line
    std::vector<OptionSpec> options;
    std::string details;  // more text for --help, may be empty
};

class ParsedArgs {
public:
    bool help = false;  // --help or -h was given
    std::vector<std::string> positionals;

    bool flag(std::string_view name) const;
    // The value of an option, or nullptr when it was not given.
    const std::string* find(std::string_view name) const;
    std::string string_or(std::string_view name, std::string_view fallback) const;
    // A required option (UsageError when absent).
    std::string required(std::string_view name) const;
    // One of `allowed`, or fallback when absent.
    std::string choice(std::string_view name, std::initializer_list<std::string_view> allowed,
                       std::string_view fallback) const;
    // An unsigned integer in [lo, hi], or fallback when absent.
    std::uint64_t integer(std::string_view name, std::uint64_t fallback, std::uint64_t lo, std::uint64_t hi) const;

    void set(std::string name, std::string value) { values_[std::move(name)] = std::move(value); }

private:
    std::map<std::string, std::string, std::less<>> values_;
};

ParsedArgs parse_args(const CommandSpec& spec, const std::vector<std::string>& args);
void print_help(const CommandSpec& spec, std::ostream& out);

// Strict conversions: the whole text must be the number. `what` names the argument in
// the error message ("--count").
std::uint64_t parse_unsigned(std::string_view text, std::string_view what, std::uint64_t lo, std::uint64_t hi);

struct ImageSize {
    int width = 0, height = 0;
};
// "WxH", both in [1, max_side].
ImageSize parse_size(std::string_view text, std::string_view what, int max_side = 8192);

}  // namespace kdtrav::tool
