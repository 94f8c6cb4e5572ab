// SPDX-License-Identifier: Apache-2.0
// The robustness contract (docs/contract.md) as executable checks, for any variant
// of the registry and any built tree. The RapidCheck properties, the exhaustive check,
// the fuzzers and `kdtrav verify` all call these.
//
// A check has two halves:
//   - run_variant<V>() (a template, in this header): traces one ray with variant V, for
//     closest-hit and for any-hit, through a recording observer and intersector: the
//     leaves visited, the primitives handed to the intersector, the steps and stack
//     depth, the answer. A step guard turns a hang into a T violation.
//   - check_run() (properties.cpp): judges a recorded run with the exact oracle.
// Keeping the oracle out of the template keeps Boost and CGAL out of every user's
// compile time and makes the judgement code one copy for all variants.
//
// Properties (docs/verification.md explains each and how it is decided exactly):
//   SC  the closed cells of the visited leaves cover the exact segment [tmin, t_stop]
//       inside the scene box (t_stop = hit t, or tmax on a miss);
//   RC  every leaf references every triangle touching its closed cell (builder);
//   PC  every triangle the exact segment touches was handed to the intersector;
//   D   the answer equals the brute-force answer (same triangle test and tie-break),
//       unless the exact segment of the answer does not touch the brute-force winner;
//   W   a ray from strictly inside a closed mesh does not miss;
//   T   steps <= V::max_steps(data), stack high water <= tree depth, no hang;
//   AH  any-hit answers are genuine hits, found exactly when closest-hit finds one
//       (unless the exact segment does not touch the hit triangle);
//   BR  malformed rays (NaN, inf, zero direction, bad interval) answer a miss at tmax;
//   BT  the builder rejects non-finite or too-large vertices with the first bad index;
//   PR  every variant prepares every tree the builder makes;
//   EX  the triangle test's hit/miss decision for every triangle handed to it is the exact
//       predicate for the ray's line (oracle::line_crossing): it crosses the closed
//       triangle transversally; only t and the barycentrics are rounded.
#pragma once
#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <functional>
#include <initializer_list>
#include <limits>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <tuple>
#include <vector>

#include "candidates.hpp"
#include "kdtrav/kdtrav.hpp"
#include "scene.hpp"

namespace kdtrav::verify {

enum class Property : std::uint8_t { SC, RC, PC, D, W, T, AH, BR, BT, PR, EX };
inline constexpr int kPropertyCount = 11;
const char* property_name(Property p);

// A set of properties to check; all by default.
struct PropertyMask {
    std::uint32_t bits = (1u << kPropertyCount) - 1;
    static PropertyMask only(Property p) { return {1u << static_cast<int>(p)}; }
    bool has(Property p) const { return (bits >> static_cast<int>(p)) & 1u; }
};

struct Violation {
    Property property;
    std::string variant;
    std::string detail;  // what failed, exact values, and a reproducer
};

// Queries checked, violations found, and exemptions used, per property.
struct Tally {
    std::array<std::uint64_t, kPropertyCount> checked{}, violated{};
    std::uint64_t d_exemptions = 0;     // D differences excused by the oracle
    std::vector<Violation> violations;  // the first few, with details
    static constexpr std::size_t kKeep = 16;

    bool ok() const;
    std::uint64_t total_violations() const;
    void check(Property p) { ++checked[static_cast<int>(p)]; }
    void violate(Property p, const std::string& variant, const std::string& detail);
    void add(const Tally& other);
    std::string summary() const;  // one line per property with checks
};

// The primitives handed to the intersector, in order, as runs of consecutive indices: a
// brute-force run over a whole mesh is one run, not 10^6 entries to store and judge.
struct TestedPrimitives {
    struct Run {
        std::uint32_t first = 0, count = 0;
        std::uint64_t end() const { return std::uint64_t{first} + count; }
        friend bool operator==(const Run&, const Run&) = default;
    };
    std::vector<Run> runs;  // in testing order
    std::uint64_t total = 0;

    void push(std::uint32_t prim) {
        ++total;
        if (!runs.empty() && runs.back().end() == prim)
            ++runs.back().count;
        else
            runs.push_back({prim, 1});
    }
    std::uint64_t size() const { return total; }
    friend bool operator==(const TestedPrimitives&, const TestedPrimitives&) = default;
};

// The set of primitives some records handed over: sorted, disjoint, non-adjacent runs.
std::vector<TestedPrimitives::Run> tested_set(std::initializer_list<const TestedPrimitives*> records);

// What one traversal did.
struct QueryRecord {
    Hit hit;
    std::vector<std::uint32_t> leaves;    // leaf node indices, in visiting order
    std::vector<std::uint32_t> left_out;  // empty leaves a shaft left out (packet-shaft-N)
    TestedPrimitives tested;              // primitives handed to the intersector
    TraversalStats stats;
    bool aborted = false;  // the step guard fired: the traversal was not ending
};

struct VariantRun {
    std::string name;
    std::uint64_t max_steps = 0;
    QueryRecord closest, any;
};

// Thrown by the recording observer when a traversal exceeds its guard.
struct StepGuardExceeded {};

// The recording observer. It derives from NullObserver so that events it does not
// care about (and events added to the observer interface later) cost nothing.
class RecordingObserver : public NullObserver {
public:
    RecordingObserver(QueryRecord& record, std::uint64_t guard_steps, std::uint64_t guard_tests)
        : record_(record), guard_steps_(guard_steps), guard_tests_(guard_tests) {}

    void inner_node(std::uint32_t index) {
        record_.stats.inner_node(index);
        guard();
    }
    void leaf(std::uint32_t index, const Node& node, float t0, float t1) {
        record_.stats.leaf(index, node, t0, t1);
        record_.leaves.push_back(index);
        guard();
    }
    // An empty leaf the ray's shaft left out (packet-shaft-N, LeftOutLeafObserver): not a
    // step; SC counts its cell if the leaf is empty.
    void left_out_leaf(std::uint32_t index, const Node&) { record_.left_out.push_back(index); }
    void primitive_test(std::uint32_t prim) {
        record_.stats.primitive_test(prim);
        record_.tested.push(prim);
        if (record_.stats.primitive_tests > guard_tests_) throw StepGuardExceeded{};
    }
    void stack_depth(std::uint32_t depth) { record_.stats.stack_depth(depth); }
    void restart() { record_.stats.restart(); }
    void backtrack() { record_.stats.backtrack(); }
    void rope_follow() { record_.stats.rope_follow(); }
    void spill() { record_.stats.spill(); }

private:
    void guard() {
        if (record_.stats.steps() > guard_steps_) throw StepGuardExceeded{};
    }
    QueryRecord& record_;
    std::uint64_t guard_steps_, guard_tests_;
};

// The guard: twice the documented bound plus slack, so that a wrong bound is still
// reported as a T violation with the rest of the run judged, while a hang stops.
inline std::uint64_t guard_steps(std::uint64_t max_steps) { return 2 * max_steps + 64; }

template <class V, Query Q>
QueryRecord run_query(const typename V::Data& data, std::span<const Triangle> triangles, std::uint64_t max_steps,
                      std::uint64_t max_tests, const Ray& ray) {
    QueryRecord record;
    // Room for a typical walk, so that recording does not grow them step by step.
    record.leaves.reserve(16);
    record.tested.runs.reserve(16);
    RecordingObserver observer(record, guard_steps(max_steps), max_tests);
    try {
        record.hit = kdtrav::trace<V, Q>(data, triangles, ray, observer);
    } catch (const StepGuardExceeded&) {
        record.aborted = true;
    }
    return record;
}

// Traces one ray with a prepared variant, closest-hit and any-hit.
template <class V>
VariantRun run_variant(const support::PreparedVariant<V>& prepared, std::span<const Triangle> triangles,
                       std::size_t reference_count, const Ray& ray) {
    VariantRun run;
    run.name = V::name;
    run.max_steps = V::max_steps(prepared.data);
    // Primitive tests: at most every reference of every leaf entered, plus slack.
    const std::uint64_t max_tests = (guard_steps(run.max_steps) + 1) * (reference_count + triangles.size() + 1);
    run.closest = run_query<V, Query::closest_hit>(prepared.data, triangles, run.max_steps, max_tests, ray);
    run.any = run_query<V, Query::any_hit>(prepared.data, triangles, run.max_steps, max_tests, ray);
    return run;
}

// ---------------------------------------------------------------------------------
// Exact judgement.

class RayContext;

// One built tree as the oracle sees it: the triangles, the tree, the closed cell of
// every node (computed from the tree by splitting the root box), and each leaf's sorted
// references.
class TreeContext {
public:
    TreeContext(std::span<const Triangle> triangles, const TreeView& tree);
    ~TreeContext();

    std::span<const Triangle> triangles() const { return triangles_; }
    const TreeView& tree() const { return tree_; }
    const Box& cell(std::uint32_t node) const { return cells_[node]; }
    bool references(std::uint32_t leaf, std::uint32_t prim) const;
    // D's reference answers come from here, not from a pass over every triangle.
    const CandidateSet& candidates() const { return candidates_; }

    // RC: every leaf references every triangle that touches its closed cell. Each
    // triangle is pushed down the tree to the leaves whose cells its bounding box
    // overlaps (exact float comparisons: touching the cell implies that), and the
    // exact triangle/box test decides there.
    void check_references(Tally& tally) const;

private:
    std::span<const Triangle> triangles_;
    TreeView tree_;
    std::vector<Box> cells_;
    std::vector<std::uint32_t> sorted_refs_;  // the tree's references, each leaf's range sorted
    CandidateSet candidates_;
};

// Per-ray state shared by every variant's judgement: the brute-force answer (from the
// candidate set: the same answer as a pass over every triangle, section 2.2) and
// memoised exact quantities (the parameter interval of each leaf cell, the triangles
// the segment up to a given t_stop touches).
class RayContext {
public:
    // `runs`: how many variants' runs will be judged on it; a single run's verdict is not
    // kept (check_run), since no other run can reuse it.
    RayContext(const TreeContext& tree, const Ray& ray, bool from_inside_closed_mesh = false,
               std::size_t runs = std::numeric_limits<std::size_t>::max());
    ~RayContext();
    RayContext(const RayContext&) = delete;
    RayContext& operator=(const RayContext&) = delete;

    const Ray& ray() const { return ray_; }
    const Hit& brute_closest() const { return brute_closest_; }
    bool well_formed() const { return well_formed_; }
    bool from_inside() const { return from_inside_; }
    bool keeps_verdicts() const { return runs_ > 1; }

    struct Memo;  // oracle values, defined in properties.cpp
    Memo& memo() const { return *memo_; }
    struct Verdicts;  // the clean judgements of this ray's runs so far (check_run)
    Verdicts& verdicts() const { return *verdicts_; }

private:
    const TreeContext& tree_;
    Ray ray_;
    bool well_formed_, from_inside_;
    std::size_t runs_;
    Hit brute_closest_;
    std::unique_ptr<Memo> memo_;
    std::unique_ptr<Verdicts> verdicts_;
};

// Judges one variant's run of the ray of `ray` (closest-hit and any-hit).
void check_run(const TreeContext& tree, const RayContext& ray, const VariantRun& run, PropertyMask mask, Tally& tally);

// PR: a variant refused a tree the builder made.
void report_prepare_failure(const std::string& variant, Status status, Tally& tally);

// EX for one triangle and ray: the library's decision for the ray's whole line,
// intersect() over [-inf, FLT_MAX] (with the filter a teeth test may plant).
template <class Filter = ProvenEdgeFilter>
bool line_hit(const TrianglePrecomputed& ray, const Triangle& tri) {
    return intersect<Filter>(ray, tri, -std::numeric_limits<float>::infinity(), std::numeric_limits<float>::max()).hit;
}
template <class Filter = ProvenEdgeFilter>
bool line_hit(const Triangle& tri, const Ray& ray) {
    return line_hit<Filter>(TrianglePrecomputed(ray), tri);
}

// "" when `hit` (the test's decision for the line) is the exact predicate for the ray's
// line and the triangle, else what differs. A crossing whose exact t is beyond 2^126 may
// be a miss: its float t may overflow, which the test rejects by design.
std::string decision_problem(const Triangle& tri, const Ray& ray, bool hit);

// BT: builds `triangles` (some may be invalid) and checks the builder's verdict.
void check_bad_triangles(std::span<const Triangle> triangles, Tally& tally);

// The index of the first triangle build() must refuse (a vertex coordinate NaN, infinite
// or beyond kMaxCoordinate), or -1 when it must accept them all.
std::int64_t first_invalid_triangle(std::span<const Triangle> triangles);

// ---------------------------------------------------------------------------------
// All variants of a list at once.

template <class List>
struct PreparedList;
template <class... Vs>
struct PreparedList<VariantList<Vs...>> {
    std::tuple<support::PreparedVariant<Vs>...> prepared;
    // Each element is constructed in place from the tree: a prepared variant's data may
    // point into its own auxiliary memory.
    explicit PreparedList(const TreeView& tree) : prepared(((void)sizeof(Vs), tree)...) {}
};

// A built scene with every variant of List prepared on it, ready to check rays.
template <class List = Variants>
class Checker {
public:
    explicit Checker(std::vector<Triangle> triangles, const BuildConfig& config = {}) {
        std::string error;
        built_ok_ = support::build_scene(std::move(triangles), config, scene_, error, false);
        build_error_ = error;
        if (built_ok_) adopt_tree();
    }

    // A scene whose tree was made elsewhere, such as a tree image's (the tree's memory
    // must outlive the checker).
    explicit Checker(support::BuiltScene scene) : built_ok_(true), scene_(std::move(scene)) { adopt_tree(); }

    Checker(const Checker&) = delete;  // the tree context points into scene_
    Checker& operator=(const Checker&) = delete;

    bool built() const { return built_ok_; }
    const std::string& build_error() const { return build_error_; }
    const support::BuiltScene& scene() const { return scene_; }
    const TreeContext& tree() const { return *tree_; }

    // RC and PR, once per tree.
    void check_tree(Tally& tally, PropertyMask mask = {}) const {
        if (!built_ok_) return;
        if (mask.has(Property::RC)) tree_->check_references(tally);
        if (mask.has(Property::PR)) {
            std::size_t i = 0;
            std::apply([&](const auto&... p) { ((selected_[i++] ? check_prepared(p, tally) : void()), ...); },
                       prepared_->prepared);
        }
    }

    // Every selected variant of the list on one ray.
    void check_ray(const Ray& ray, Tally& tally, PropertyMask mask = {}, bool from_inside = false) const {
        if (!built_ok_) return;
        const RayContext context(*tree_, ray, from_inside, selected_count());
        std::size_t i = 0;
        std::apply([&](const auto&... p) { ((selected_[i++] ? check_one(p, context, mask, tally) : void()), ...); },
                   prepared_->prepared);
    }

    // Every selected variant on one ray, each into its own tally (in list order).
    void check_ray_each(const Ray& ray, std::span<Tally> per_variant, PropertyMask mask = {},
                        bool from_inside = false) const {
        if (!built_ok_) return;
        const RayContext context(*tree_, ray, from_inside, selected_count());
        std::size_t i = 0, k = 0;
        std::apply(
            [&](const auto&... p) { ((selected_[i++] ? check_one(p, context, mask, per_variant[k++]) : void()), ...); },
            prepared_->prepared);
    }

    // The list's variants, all selected unless select() chose some.
    static std::vector<std::string> variant_names() { return names(List{}); }
    std::vector<std::string> selected_names() const {
        std::vector<std::string> all = variant_names(), chosen;
        for (std::size_t i = 0; i < all.size(); ++i)
            if (selected_[i]) chosen.push_back(all[i]);
        return chosen;
    }
    // Checks only the named variants (one or more of the list's); returns a name the list
    // does not have, or "" when all were found.
    std::string select(const std::vector<std::string>& chosen) {
        const std::vector<std::string> all = variant_names();
        selected_.fill(false);
        for (const std::string& name : chosen) {
            const auto it = std::find(all.begin(), all.end(), name);
            if (it == all.end()) return name;
            selected_[static_cast<std::size_t>(it - all.begin())] = true;
        }
        return "";
    }

private:
    std::size_t selected_count() const {
        return static_cast<std::size_t>(std::count(selected_.begin(), selected_.end(), true));
    }
    void adopt_tree() {
        static_assert(List::size > 0);
        // A builder bug (or a tree from elsewhere) must be reported, not crash the oracle:
        // judge only valid trees.
        if (const Status v = validate_tree(scene_.tree()); v != Status::ok) {
            built_ok_ = false;
            build_error_ = std::string("the tree fails validate_tree (") + status_name(v) + "), " +
                           std::to_string(scene_.tree().nodes.size()) + " nodes";
            return;
        }
        tree_ = std::make_unique<TreeContext>(scene_.triangles, scene_.tree());
        prepared_ = std::make_unique<PreparedList<List>>(scene_.tree());
    }

    template <class... Vs>
    static std::vector<std::string> names(VariantList<Vs...>) {
        return {Vs::name...};
    }
    template <class V>
    void check_prepared(const support::PreparedVariant<V>& p, Tally& tally) const {
        tally.check(Property::PR);
        if (p.status != Status::ok) report_prepare_failure(V::name, p.status, tally);
    }
    template <class V>
    void check_one(const support::PreparedVariant<V>& p, const RayContext& context, PropertyMask mask,
                   Tally& tally) const {
        if (p.status != Status::ok) return;  // reported by check_tree (PR)
        const VariantRun run = run_variant<V>(p, scene_.triangles, scene_.tree().references.size(), context.ray());
        check_run(*tree_, context, run, mask, tally);
    }

    bool built_ok_ = false;
    std::string build_error_;
    std::array<bool, List::size> selected_ = filled(true);
    static constexpr std::array<bool, List::size> filled(bool value) {
        std::array<bool, List::size> a{};
        a.fill(value);
        return a;
    }
    support::BuiltScene scene_;
    std::unique_ptr<TreeContext> tree_;
    std::unique_ptr<PreparedList<List>> prepared_;
};

// ---------------------------------------------------------------------------------
// Checks for users on given scenes and rays (check.hpp adds RapidCheck's adversarial ones).

// A closest-hit intersector over a triangle soup: the answer the library's contract asks
// of a traversal (docs/contract.md): the closest float-test hit, ties to the lower index,
// a miss at tmax, and a miss at tmax for a malformed ray.
using Intersector = std::function<Hit(std::span<const Triangle>, const Ray&)>;

// Variant V on one scene and its rays: every property (SC, RC, PC, D, W, T, AH, BR, PR).
template <class V>
Tally check_variant_on(std::vector<Triangle> triangles, std::span<const Ray> rays) {
    Tally tally;
    if (first_invalid_triangle(triangles) >= 0) {
        check_bad_triangles(triangles, tally);
        return tally;
    }
    const Checker<VariantList<V>> checker(std::move(triangles));
    checker.check_tree(tally);
    for (const Ray& r : rays) checker.check_ray(r, tally);
    return tally;
}

// An intersector on one scene and its rays: D (the answer is the brute-force answer of
// the library's triangle test, unless the exact segment of the answer does not touch the
// brute-force winner) and BR. It walks no tree of ours, so SC, PC and T do not apply.
Tally check_intersector_on(std::span<const Triangle> triangles, const Intersector& closest_hit,
                           std::span<const Ray> rays);

}  // namespace kdtrav::verify
