// SPDX-License-Identifier: Apache-2.0
// `kdtrav`: the command-line tool. The dispatch table below is the one list of
// subcommands; adding one is a new cmd_NAME.cpp, a declaration in commands.hpp and a row.
#include <algorithm>
#include <cstring>
#include <iostream>
#include <new>
#include <string>
#include <vector>

#include "commands.hpp"
#include "errors.hpp"

namespace kdtrav::tool {
namespace {

struct Command {
    const char* name;
    int (*run)(const std::vector<std::string>& args);
    const char* summary;
};

constexpr Command kCommands[] = {
    {"demo", cmd_demo,
     "build, render (kdtrav.png, cost heat map kdtrav-cost.png) and time the built-in scene; what `kdtrav` alone does"},
    {"build", cmd_build, "build a kd-tree over a mesh and print the build time and tree statistics"},
    {"export", cmd_export, "write a mesh's tree image (file or C source) that commands and firmware open in place"},
    {"info", cmd_info, "tree statistics and memory of a mesh's kd-tree, with each variant's auxiliary bytes"},
    {"render", cmd_render, "render a mesh to a PNG image"},
    {"rays", cmd_rays, "write a ray file (primary or random rays) for a mesh"},
    {"trace", cmd_trace, "trace a ray file against a mesh and write a hit file"},
    {"bench", cmd_bench, "benchmark build and traversal (median of repeated runs), optionally against Embree"},
    {"variants", cmd_variants, "list the registered traversal variants"},
    {"verify", cmd_verify, "check every variant against the robustness contract with the exact oracle"},
    {"version", cmd_version, "print the version (also: kdtrav --version)"},
};

void print_usage(std::ostream& out) {
    out << "usage: kdtrav [COMMAND [ARGS...]]\n"
           "kd-tree ray traversal: build, trace, render, benchmark.\n\ncommands:\n";
    std::size_t width = 0;
    for (const Command& c : kCommands) width = std::max(width, std::strlen(c.name));
    for (const Command& c : kCommands)
        out << "  " << c.name << std::string(width - std::strlen(c.name) + 2, ' ') << c.summary << "\n";
    out << "\nMESH is a .ply, .obj or .stl file, a tree image from `kdtrav export` (used as it is, nothing\n"
           "rebuilt), or @default for the built-in scene.\n"
           "Commands that print figures take --json (a JSON document on stdout).\n"
           "'kdtrav COMMAND --help' describes a command's options.\n";
}

const Command* find_command(const std::string& name) {
    for (const Command& c : kCommands)
        if (name == c.name) return &c;
    return nullptr;
}

// Runs a command and turns what it throws into a message on stderr and an exit status.
int run(const Command& command, const std::vector<std::string>& args) {
    const std::string prefix = std::string("kdtrav ") + command.name + ": ";
    try {
        return command.run(args);
    } catch (const UsageError& e) {
        std::cerr << prefix << e.what() << "\n(see 'kdtrav " << command.name << " --help')\n";
        return kExitUsage;
    } catch (const Failure& e) {
        std::cerr << prefix << e.what() << "\n";
        return kExitFailure;
    } catch (const std::bad_alloc&) {
        std::cerr << prefix << "out of memory\n";
        return kExitFailure;
    } catch (const std::exception& e) {
        std::cerr << prefix << "unexpected error: " << e.what() << "\n";
        return kExitFailure;
    }
}

int dispatch(const std::vector<std::string>& argv) {
    if (argv.empty()) return run(*find_command("demo"), {});
    const std::string& name = argv.front();
    const std::vector<std::string> rest(argv.begin() + 1, argv.end());
    if (name == "--help" || name == "-h" || name == "help") {
        if (rest.empty()) {
            print_usage(std::cout);
            return kExitOk;
        }
        if (const Command* c = find_command(rest.front())) return run(*c, {"--help"});
        std::cerr << "kdtrav help: unknown command '" << rest.front() << "'\n";
        return kExitUsage;
    }
    if (name == "--version") return run(*find_command("version"), rest);
    if (const Command* c = find_command(name)) return run(*c, rest);
    std::cerr << "kdtrav: unknown command '" << name << "'\n\n";
    print_usage(std::cerr);
    return kExitUsage;
}

}  // namespace
}  // namespace kdtrav::tool

int main(int argc, char** argv) { return kdtrav::tool::dispatch(std::vector<std::string>(argv + 1, argv + argc)); }
