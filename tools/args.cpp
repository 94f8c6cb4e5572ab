// SPDX-License-Identifier: Apache-2.0
#include "args.hpp"

#include <charconv>
#include <ostream>

#include "errors.hpp"

namespace kdtrav::tool {
namespace {

const OptionSpec* find_option(const CommandSpec& spec, std::string_view name) {
    for (const OptionSpec& o : spec.options)
        if (o.name == name || (!o.alias.empty() && o.alias == name)) return &o;
    return nullptr;
}

std::string option_list(const CommandSpec& spec) {
    std::string list;
    for (const OptionSpec& o : spec.options) list += (list.empty() ? "" : ", ") + o.name;
    return list.empty() ? "none" : list;
}

std::string synopsis(const CommandSpec& spec) {
    std::string s = "kdtrav " + spec.name;
    for (std::size_t i = 0; i < spec.positionals.size(); ++i)
        s += i < spec.min_positionals ? " " + spec.positionals[i] : " [" + spec.positionals[i] + "]";
    bool optional = false;
    for (const OptionSpec& o : spec.options) {
        if (o.required) s += " " + (o.alias.empty() ? o.name : o.alias) + " " + o.value;
        optional = optional || !o.required;
    }
    if (optional) s += " [options]";
    return s;
}

}  // namespace

bool ParsedArgs::flag(std::string_view name) const { return values_.find(name) != values_.end(); }

const std::string* ParsedArgs::find(std::string_view name) const {
    const auto it = values_.find(name);
    return it == values_.end() ? nullptr : &it->second;
}

std::string ParsedArgs::string_or(std::string_view name, std::string_view fallback) const {
    const std::string* v = find(name);
    return v ? *v : std::string(fallback);
}

std::string ParsedArgs::required(std::string_view name) const {
    const std::string* v = find(name);
    if (!v) throw UsageError("missing required option " + std::string(name));
    return *v;
}

std::string ParsedArgs::choice(std::string_view name, std::initializer_list<std::string_view> allowed,
                               std::string_view fallback) const {
    const std::string* v = find(name);
    if (!v) return std::string(fallback);
    std::string list;
    for (std::string_view a : allowed) {
        if (*v == a) return *v;
        list += (list.empty() ? "" : ", ") + std::string(a);
    }
    throw UsageError(std::string(name) + ": '" + *v + "' is not one of " + list);
}

std::uint64_t ParsedArgs::integer(std::string_view name, std::uint64_t fallback, std::uint64_t lo,
                                  std::uint64_t hi) const {
    const std::string* v = find(name);
    return v ? parse_unsigned(*v, name, lo, hi) : fallback;
}

ParsedArgs parse_args(const CommandSpec& spec, const std::vector<std::string>& args) {
    ParsedArgs parsed;
    bool options_ended = false;
    for (std::size_t i = 0; i < args.size(); ++i) {
        const std::string& arg = args[i];
        if (options_ended || arg.size() < 2 || arg[0] != '-') {
            parsed.positionals.push_back(arg);
            continue;
        }
        if (arg == "--") {
            options_ended = true;
            continue;
        }
        if (arg == "--help" || arg == "-h") {
            parsed.help = true;
            continue;
        }
        const std::size_t eq = arg.find('=');
        const std::string name = arg.substr(0, eq);
        const OptionSpec* option = find_option(spec, name);
        // --json is common enough to deserve its own answer where a command has none.
        if (!option && name == "--json")
            throw UsageError("option --json: '" + spec.name + "' prints no figures, so it has no JSON output");
        if (!option)
            throw UsageError("unknown option '" + name + "' (options of '" + spec.name + "': " + option_list(spec) +
                             ")");
        if (parsed.find(option->name)) throw UsageError("option " + option->name + " given more than once");
        if (option->value.empty()) {
            if (eq != std::string::npos) throw UsageError("option " + option->name + " takes no value");
            parsed.set(option->name, "");
        } else if (eq != std::string::npos) {
            parsed.set(option->name, arg.substr(eq + 1));
        } else {
            if (i + 1 >= args.size())
                throw UsageError("option " + option->name + " needs a value (" + option->value + ")");
            parsed.set(option->name, args[++i]);
        }
    }
    if (parsed.help) return parsed;
    for (const OptionSpec& o : spec.options)
        if (o.required && !parsed.find(o.name))
            throw UsageError("missing required option " + o.name + " " + o.value + " (usage: " + synopsis(spec) + ")");
    if (parsed.positionals.size() < spec.min_positionals)
        throw UsageError("missing argument " + spec.positionals[parsed.positionals.size()] +
                         " (usage: " + synopsis(spec) + ")");
    if (parsed.positionals.size() > spec.positionals.size())
        throw UsageError("unexpected argument '" + parsed.positionals[spec.positionals.size()] +
                         "' (usage: " + synopsis(spec) + ")");
    return parsed;
}

void print_help(const CommandSpec& spec, std::ostream& out) {
    out << "usage: " << synopsis(spec) << "\n" << spec.summary << "\n";
    if (!spec.details.empty()) out << "\n" << spec.details << "\n";
    if (spec.options.empty()) return;
    out << "\noptions:\n";
    std::vector<std::string> heads;
    std::size_t width = 0;
    for (const OptionSpec& o : spec.options) {
        std::string head = (o.alias.empty() ? "    " : o.alias + ", ") + o.name;
        if (!o.value.empty()) head += " " + o.value;
        width = head.size() > width ? head.size() : width;
        heads.push_back(std::move(head));
    }
    for (std::size_t i = 0; i < heads.size(); ++i)
        out << "  " << heads[i] << std::string(width - heads[i].size() + 2, ' ') << spec.options[i].help << "\n";
}

std::uint64_t parse_unsigned(std::string_view text, std::string_view what, std::uint64_t lo, std::uint64_t hi) {
    std::uint64_t value = 0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (text.empty() || ec != std::errc{} || end != text.data() + text.size() || value < lo || value > hi)
        throw UsageError(std::string(what) + ": '" + std::string(text) + "' is not an integer in [" +
                         std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return value;
}

ImageSize parse_size(std::string_view text, std::string_view what, int max_side) {
    const std::size_t x = text.find('x');
    if (x == std::string_view::npos)
        throw UsageError(std::string(what) + ": '" + std::string(text) + "' is not WxH (e.g. 800x600)");
    const auto side = [&](std::string_view part) {
        try {
            return static_cast<int>(parse_unsigned(part, what, 1, static_cast<std::uint64_t>(max_side)));
        } catch (const UsageError&) {
            throw UsageError(std::string(what) + ": '" + std::string(text) + "' is not WxH with sides in [1, " +
                             std::to_string(max_side) + "]");
        }
    };
    return {side(text.substr(0, x)), side(text.substr(x + 1))};
}

}  // namespace kdtrav::tool
