// SPDX-License-Identifier: Apache-2.0
// Worst-case stack use from GCC's call-graph files (TOOLCHAIN.md section 7).
//
//   stack_report [--budget BYTES] [--sizes NM_OUTPUT] [--tsv FILE] [--strip TEXT]... [--root TEXT]...
//                [--indirect CALLER=TARGET]... [--recursion NAME=DEPTH]... FILE.ci...
//
// -fcallgraph-info=su writes, per translation unit, a VCG graph whose nodes carry each
// function's frame size (the same number as -fstack-usage's .su file) and whose edges
// are the calls the compiler saw. This program merges the graphs of all given files,
// and for every function whose demangled name starts with a --root text ("name(" means
// exactly `name`) prints the deepest call chain: the sum of the frames along it.
//
// With --sizes (the output of `nm -S IMAGE`, mangled names) each entry point's line also
// gives its code: the bytes of every function in the image it can reach, itself
// included. For a traversal variant that is the flash the variant costs on its own.
// Library helpers count at their own symbol's size (log2 without __ieee754_log).
//
// Calls through a function pointer made by a function whose name starts with CALLER
// are taken to reach every function whose name contains TARGET (the test runner calls
// its test bodies that way); other indirect calls count as uncovered. A function that
// calls itself and matches a --recursion rule counts DEPTH frames; other recursion is
// flagged as unbounded. Also flagged: dynamic frames (alloca, VLAs), and callees
// without stack information (libc, and libgcc's soft-float and division helpers,
// which are assembly).
//
// --strip removes a text (a namespace prefix) from the names it prints.
//
// --tsv FILE also writes one line per entry point, "stack<TAB>code<TAB>unbounded<TAB>symbol<TAB>name"
// (code -1 without --sizes, unbounded 0 or 1, symbol mangled), for report.sh's JSON.
//
// Exit status: 0; 1 if some root's worst case exceeds --budget or is unbounded, if a
// --root matches nothing, or if a file cannot be read.
#include <cxxabi.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace {

struct Function {
    std::string label;      // demangled name
    long frame = -1;        // bytes; -1: no stack information (defined elsewhere)
    std::string qualifier;  // static, dynamic or bounded
    std::set<std::string> callees;
};

using Graph = std::map<std::string, Function>;

// The value of `key: "..."` in a VCG line, or "" when absent.
std::string field(const std::string& line, const std::string& key) {
    const std::string open = key + ": \"";
    const std::size_t start = line.find(open);
    if (start == std::string::npos) return {};
    std::string out;
    for (std::size_t i = start + open.size(); i < line.size(); ++i) {
        if (line[i] == '\\' && i + 1 < line.size()) {
            out += line[i + 1] == 'n' ? '\n' : line[i + 1];
            ++i;
        } else if (line[i] == '"') {
            break;
        } else {
            out += line[i];
        }
    }
    return out;
}

// Node titles are mangled names, prefixed with "file:" for functions local to a file;
// this is the symbol name without that prefix.
std::string symbol_of(const std::string& title) {
    const std::size_t z = title.find(":_Z");
    return z == std::string::npos ? title : title.substr(z + 1);
}

std::string demangle(const std::string& title) {
    const std::string mangled = symbol_of(title);
    int status = 0;
    char* d = abi::__cxa_demangle(mangled.c_str(), nullptr, nullptr, &status);
    if (status != 0 || d == nullptr) return mangled;
    std::string out = d;
    std::free(d);
    return out;
}

bool read_graph(const char* path, Graph& graph) {
    std::ifstream in(path);
    if (!in) return false;
    std::string line;
    while (std::getline(in, line)) {
        if (line.rfind("node:", 0) == 0) {
            const std::string title = field(line, "title");
            Function& f = graph[title];
            const std::string label = field(line, "label");
            if (f.label.empty()) f.label = demangle(title);
            // The last label line reads "N bytes (static|dynamic|bounded)" when known.
            const std::size_t last = label.rfind('\n');
            const std::string tail = last == std::string::npos ? "" : label.substr(last + 1);
            long bytes = 0;
            char qual[32] = {};
            if (std::sscanf(tail.c_str(), "%ld bytes (%31[a-z ,])", &bytes, qual) == 2) {
                // One inline/template function can be emitted by several files: keep the largest.
                if (bytes > f.frame) f.frame = bytes;
                f.qualifier = qual;
            }
        } else if (line.rfind("edge:", 0) == 0) {
            graph[field(line, "sourcename")].callees.insert(field(line, "targetname"));
        }
    }
    return true;
}

// Calls to a complete-object constructor or destructor (C1, D1) name a symbol that GCC
// emits as an alias of the base-object one (C2, D2), whose node has the frame size.
void resolve_aliases(Graph& graph) {
    auto known = [&](const std::string& t) {
        const auto it = graph.find(t);
        return it != graph.end() && it->second.frame >= 0;
    };
    std::map<std::string, std::string> alias;
    for (const auto& [title, f] : graph)
        for (const std::string& callee : f.callees) {
            if (known(callee)) continue;
            for (const char* from : {"C1E", "D1E", "C1I", "D1I"}) {
                const std::size_t p = callee.find(from);
                if (p == std::string::npos) continue;
                std::string base = callee;
                base[p + 1] = '2';
                if (known(base)) alias[callee] = base;
            }
        }
    for (auto& [title, f] : graph) {
        std::set<std::string> callees;
        for (const std::string& c : f.callees) callees.insert(alias.count(c) ? alias[c] : c);
        f.callees = callees;
    }
}

// Symbol sizes from `nm -S` (mangled names): "address size type name".
using Sizes = std::map<std::string, long>;
bool read_sizes(const char* path, Sizes& sizes) {
    std::ifstream in(path);
    if (!in) return false;
    std::string line;
    while (std::getline(in, line)) {
        char name[4096];
        unsigned long address = 0, size = 0;
        char type = 0;
        if (std::sscanf(line.c_str(), "%lx %lx %c %4095s", &address, &size, &type, name) != 4) continue;
        if (std::string("tTwW").find(type) == std::string::npos) continue;
        long& s = sizes[name];
        s = std::max(s, static_cast<long>(size));
    }
    return true;
}

// "kdtrav::Hit fw::trace_one<V, Q>(const Data&, ...)" -> "fw::trace_one<V, Q>".
std::string short_name(const std::string& label) {
    std::string s = label;
    for (std::size_t p; (p = s.find("(anonymous namespace)::")) != std::string::npos;) s.erase(p, 23);
    const std::size_t clone = s.find(" [clone");
    if (clone != std::string::npos) s.erase(clone);
    // Depth of <> and () nesting at each character; "operator<" and the like do not nest.
    std::vector<int> depth(s.size() + 1, 0);
    int d = 0;
    for (std::size_t i = 0; i < s.size(); ++i) {
        if (s.compare(i, 8, "operator") == 0) {
            std::size_t j = i + 8;
            while (j < s.size() && std::string("<>=!+-*/%&|^~[]").find(s[j]) != std::string::npos) depth[j++] = d;
            for (std::size_t k = i; k < j; ++k) depth[k] = d;
            i = j - 1;
            continue;
        }
        const char c = s[i];
        if (c == '<' || c == '(') ++d;
        depth[i] = d;
        if (c == '>' || c == ')') --d;
    }
    // Cut the parameter list: the last top-level '('.
    std::size_t cut = s.size();
    for (std::size_t i = s.size(); i-- > 0;)
        if (s[i] == '(' && depth[i] == 1) {
            cut = i;
            break;
        }
    std::string name = s.substr(0, cut);
    // Drop the return type: everything up to the last top-level space.
    for (std::size_t i = name.size(); i-- > 0;)
        if (name[i] == ' ' && depth[i] == 0) {
            name = name.substr(i + 1);
            break;
        }
    return name;
}

struct Worst {
    long bytes = 0;
    bool unbounded = false;  // recursion
    bool dynamic = false;    // a dynamic frame on the chain
    std::vector<std::string> chain;
    std::map<std::string, long> levels;  // bounded recursion on the chain: frames counted
};

// An --indirect rule: calls through a pointer made by a function whose name starts with
// `caller` may reach every function whose name contains `target`.
struct IndirectRule {
    std::string caller, target;
};

// A --recursion rule: a function whose name starts with `name` calls itself at most
// `depth` levels deep (documented by its implementation), so its frame counts that often.
struct RecursionRule {
    std::string name;
    long depth;
};

class Analyzer {
public:
    Analyzer(const Graph& g, const std::vector<IndirectRule>& rules, const std::vector<RecursionRule>& recursion)
        : graph_(g), recursion_(recursion) {
        for (const auto& [title, f] : g) {
            if (f.frame < 0) continue;
            const std::string name = short_name(f.label);
            for (const IndirectRule& r : rules)
                if (name.find(r.target) != std::string::npos) targets_[r.caller].insert(title);
        }
    }

    const Worst& worst(const std::string& title) {
        const auto done = memo_.find(title);
        if (done != memo_.end()) return done->second;
        if (active_.count(title)) {  // a cycle: recursion has no static bound
            cycle_ = Worst{0, true, false, {title}, {}};
            return cycle_;
        }
        active_.insert(title);
        Worst w;
        const auto it = graph_.find(title);
        if (it != graph_.end()) {
            const Function& f = it->second;
            w.dynamic = f.qualifier.find("dynamic") != std::string::npos;
            const long levels = recursion_depth(title);
            Worst best;
            for (const std::string& callee : callees(title)) {
                if (levels > 1 && callee == title) continue;  // counted as `levels` frames below
                const Worst c = worst(callee);
                if (c.unbounded ? !best.unbounded : (!best.unbounded && c.bytes >= best.bytes)) best = c;
            }
            w.bytes = levels * (f.frame > 0 ? f.frame : 0) + best.bytes;
            if (levels > 1) w.levels[title] = levels;
            w.unbounded = best.unbounded;
            w.dynamic = w.dynamic || best.dynamic;
            w.chain.push_back(title);
            w.chain.insert(w.chain.end(), best.chain.begin(), best.chain.end());
            w.levels.insert(best.levels.begin(), best.levels.end());
        }
        active_.erase(title);
        return memo_[title] = w;
    }

    // Reachable callees without stack information (libc, libgcc, unresolved pointers).
    void uncovered(const std::string& title, std::set<std::string>& out, std::set<std::string>& seen) {
        if (!seen.insert(title).second) return;
        const auto it = graph_.find(title);
        if (it == graph_.end() || it->second.frame < 0) {
            out.insert(title);
            return;
        }
        for (const std::string& c : callees(title)) uncovered(c, out, seen);
    }

private:
    long recursion_depth(const std::string& title) const {
        const Function& f = graph_.at(title);
        if (!f.callees.count(title)) return 1;
        const std::string name = short_name(f.label);
        for (const RecursionRule& r : recursion_)
            if (name.rfind(r.name, 0) == 0) return r.depth;
        return 1;  // unbounded: worst() reports the cycle
    }

    // A function's callees, with its indirect call replaced by the targets of its rules
    // (kept as an uncovered indirect call when no rule names the caller).
    std::set<std::string> callees(const std::string& title) const {
        const Function& f = graph_.at(title);
        if (!f.callees.count("__indirect_call")) return f.callees;
        std::set<std::string> out = f.callees;
        const std::string name = short_name(f.label);
        bool resolved = false;
        for (const auto& [caller, targets] : targets_)
            if (name.rfind(caller, 0) == 0) {
                out.insert(targets.begin(), targets.end());
                resolved = true;
            }
        if (resolved) out.erase("__indirect_call");
        return out;
    }

    const Graph& graph_;
    std::vector<RecursionRule> recursion_;
    std::map<std::string, std::set<std::string>> targets_;  // caller prefix -> possible targets
    std::map<std::string, Worst> memo_;
    std::set<std::string> active_;
    Worst cycle_;
};

// Texts removed from every displayed name (--strip), e.g. a namespace prefix.
std::vector<std::string> g_strip;

std::string clip(std::string s, std::size_t n) {
    for (const std::string& t : g_strip)
        for (std::size_t p; !t.empty() && (p = s.find(t)) != std::string::npos;) s.erase(p, t.size());
    return s.size() <= n ? s : s.substr(0, n - 3) + "...";
}

std::string display(const Graph& g, const std::string& title) {
    const auto it = g.find(title);
    if (title == "__indirect_call") return "<indirect call>";
    return it == g.end() || it->second.label.empty() ? title : short_name(it->second.label);
}

}  // namespace

int main(int argc, char** argv) {
    long budget = -1;
    Sizes sizes;
    std::vector<std::string> roots;
    std::vector<IndirectRule> indirect;
    std::vector<RecursionRule> recursion;
    Graph graph;
    std::FILE* tsv = nullptr;
    bool ok = true;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--budget" && i + 1 < argc) {
            budget = std::strtol(argv[++i], nullptr, 10);
        } else if (a == "--tsv" && i + 1 < argc) {
            tsv = std::fopen(argv[++i], "w");
            if (tsv == nullptr) {
                std::fprintf(stderr, "stack_report: cannot write %s\n", argv[i]);
                return 2;
            }
        } else if (a == "--strip" && i + 1 < argc) {
            g_strip.emplace_back(argv[++i]);
        } else if (a == "--root" && i + 1 < argc) {
            roots.emplace_back(argv[++i]);
        } else if (a == "--sizes" && i + 1 < argc) {
            if (!read_sizes(argv[++i], sizes)) {
                std::fprintf(stderr, "stack_report: cannot read %s\n", argv[i]);
                ok = false;
            }
        } else if (a == "--indirect" && i + 1 < argc) {
            const std::string rule = argv[++i];
            const std::size_t eq = rule.find('=');
            if (eq == std::string::npos) {
                std::fprintf(stderr, "stack_report: --indirect wants CALLER=TARGET, not %s\n", rule.c_str());
                return 2;
            }
            indirect.push_back({rule.substr(0, eq), rule.substr(eq + 1)});
        } else if (a == "--recursion" && i + 1 < argc) {
            const std::string rule = argv[++i];
            const std::size_t eq = rule.find('=');
            const long depth = eq == std::string::npos ? 0 : std::strtol(rule.c_str() + eq + 1, nullptr, 10);
            if (depth < 1) {
                std::fprintf(stderr, "stack_report: --recursion wants NAME=DEPTH, not %s\n", rule.c_str());
                return 2;
            }
            recursion.push_back({rule.substr(0, eq), depth});
        } else if (!read_graph(argv[i], graph)) {
            std::fprintf(stderr, "stack_report: cannot read %s\n", argv[i]);
            ok = false;
        }
    }
    if (roots.empty()) roots = {"main("};
    resolve_aliases(graph);

    // The largest frames, for the table in docs/firmware.md.
    std::vector<std::pair<long, std::string>> frames;
    for (const auto& [title, f] : graph)
        if (f.frame >= 0) frames.emplace_back(f.frame, title);
    std::sort(frames.rbegin(), frames.rend());
    std::printf("Largest stack frames (-fstack-usage)\n");
    std::printf("  %6s  %-8s %s\n", "bytes", "kind", "function");
    for (std::size_t i = 0; i < frames.size() && i < 10; ++i)
        std::printf("  %6ld  %-8s %s\n", frames[i].first, graph[frames[i].second].qualifier.c_str(),
                    clip(display(graph, frames[i].second), 100).c_str());

    std::printf("\nPer entry point: worst-case stack (frames summed along the deepest call chain)\n");
    if (!sizes.empty()) std::printf("and code (bytes of every function it can reach that is in the image)\n");
    std::printf("  %6s %7s  %-70s %s\n", "stack", sizes.empty() ? "" : "code", "entry point", "notes");
    Analyzer analyzer(graph, indirect, recursion);
    std::string details;
    for (const std::string& root : roots) {
        // "name(" matches exactly that function name, other texts match a prefix.
        const bool exact = !root.empty() && root.back() == '(';
        const std::string text = exact ? root.substr(0, root.size() - 1) : root;
        std::string deepest;  // the chain printed for this --root: its deepest match
        long deepest_bytes = -1;
        for (const auto& [title, f] : graph) {
            if (f.frame < 0) continue;
            const std::string name = short_name(f.label);
            if (exact ? name != text : name.rfind(text, 0) != 0) continue;
            const Worst& w = analyzer.worst(title);
            std::set<std::string> ext, seen;
            analyzer.uncovered(title, ext, seen);
            std::string notes;
            if (w.unbounded) notes += "RECURSIVE (unbounded) ";
            if (w.dynamic) notes += "dynamic frame ";
            if (ext.count("__indirect_call")) notes += "unresolved indirect calls ";
            const std::size_t helpers = ext.size() - ext.count("__indirect_call");
            if (helpers) notes += "+ " + std::to_string(helpers) + " callees without stack info";
            long code = 0;
            for (const std::string& t : seen) {
                const auto sz = sizes.find(symbol_of(t));
                if (sz != sizes.end()) code += sz->second;
            }
            const std::string code_text = sizes.empty() ? "" : std::to_string(code);
            std::printf("  %6ld %7s  %-70s %s\n", w.bytes, code_text.c_str(), clip(name, 70).c_str(), notes.c_str());
            if (tsv != nullptr)
                std::fprintf(tsv, "%ld\t%ld\t%d\t%s\t%s\n", w.bytes, sizes.empty() ? -1L : code, w.unbounded ? 1 : 0,
                             symbol_of(title).c_str(), name.c_str());
            if (budget >= 0 && (w.unbounded || w.bytes > budget)) {
                std::fprintf(stderr, "stack_report: %s needs %ld bytes, over the budget of %ld\n", name.c_str(),
                             w.bytes, budget);
                ok = false;
            }
            if (w.bytes <= deepest_bytes) continue;
            deepest_bytes = w.bytes;
            deepest = "  " + clip(name, 100) + ":\n";
            for (const std::string& t : w.chain) {
                const auto it = graph.find(t);
                const long frame = it == graph.end() ? -1 : it->second.frame;
                char bytes[24];
                if (frame < 0)
                    std::snprintf(bytes, sizeof bytes, "%6s", "?");
                else
                    std::snprintf(bytes, sizeof bytes, "%6ld", frame);
                const auto lv = w.levels.find(t);
                const std::string times = lv == w.levels.end() ? "" : " (x" + std::to_string(lv->second) + " levels)";
                deepest += std::string("    ") + bytes + "  " + clip(display(graph, t), 100) + times + "\n";
            }
            if (!ext.empty()) {
                std::string names;
                for (const std::string& e : ext) names += (names.empty() ? "" : ", ") + display(graph, e);
                deepest += "    not covered: " + clip(names, 200) + "\n";
            }
        }
        if (deepest_bytes < 0) {
            std::fprintf(stderr, "stack_report: no function matches --root '%s'\n", root.c_str());
            ok = false;
        }
        details += deepest;
    }
    std::printf("\nDeepest chain per --root\n%s", details.c_str());
    if (budget >= 0) std::printf("\nBudget %ld bytes: %s\n", budget, ok ? "ok" : "EXCEEDED or unbounded");
    if (tsv != nullptr && std::fclose(tsv) != 0) ok = false;
    return ok ? 0 : 1;
}
