// SPDX-License-Identifier: Apache-2.0
// Exact judgement of recorded traversals (properties.hpp).
#include "properties.hpp"

#include <algorithm>
#include <cstdio>
#include <iterator>
#include <limits>
#include <sstream>
#include <unordered_map>
#include <utility>

#include "kdtrav/detail/leaf_block_test.hpp"
#include "oracle/oracle.hpp"
#include "oracle/parameters.hpp"
#include "testkit/describe.hpp"
#include "testkit/reference.hpp"
#include "testkit/trees.hpp"

namespace kdtrav::verify {

using namespace kdtrav::detail;
using testkit::describe;
using testkit::same_bits;
using testkit::same_hit;

using oracle::Param;
using oracle::ParamInterval;
using oracle::Rational;

const char* property_name(Property p) {
    switch (p) {
        case Property::SC: return "SC";
        case Property::RC: return "RC";
        case Property::PC: return "PC";
        case Property::D: return "D";
        case Property::W: return "W";
        case Property::T: return "T";
        case Property::AH: return "AH";
        case Property::BR: return "BR";
        case Property::BT: return "BT";
        case Property::PR: return "PR";
        case Property::EX: return "EX";
    }
    return "?";
}

bool Tally::ok() const { return total_violations() == 0; }

std::uint64_t Tally::total_violations() const {
    std::uint64_t n = 0;
    for (const auto v : violated) n += v;
    return n;
}

void Tally::violate(Property p, const std::string& variant, const std::string& detail) {
    ++violated[static_cast<int>(p)];
    if (violations.size() < kKeep) violations.push_back({p, variant, detail});
}

void Tally::add(const Tally& o) {
    for (int i = 0; i < kPropertyCount; ++i) {
        checked[i] += o.checked[i];
        violated[i] += o.violated[i];
    }
    d_exemptions += o.d_exemptions;
    for (const auto& v : o.violations)
        if (violations.size() < kKeep) violations.push_back(v);
}

std::string Tally::summary() const {
    std::ostringstream out;
    for (int i = 0; i < kPropertyCount; ++i) {
        if (checked[i] == 0) continue;
        out << property_name(static_cast<Property>(i)) << ": " << checked[i] << " checked, " << violated[i]
            << " violated\n";
    }
    if (d_exemptions) out << "D exemptions (oracle: brute-force winner not touched): " << d_exemptions << "\n";
    for (const auto& v : violations)
        out << "[" << property_name(v.property) << "] " << v.variant << ": " << v.detail << "\n";
    return out.str();
}

// ---------------------------------------------------------------------------------
// The tree as the oracle sees it.

TreeContext::TreeContext(std::span<const Triangle> triangles, const TreeView& tree)
    : triangles_(triangles),
      tree_(tree),
      sorted_refs_(tree.references.begin(), tree.references.end()),
      candidates_(triangles) {
    for (const testkit::NodeCell& c : testkit::node_cells(tree)) cells_.push_back(c.cell);
    for (const Node& n : tree.nodes)
        if (n.is_leaf())
            std::sort(sorted_refs_.begin() + n.first_reference(),
                      sorted_refs_.begin() + n.first_reference() + n.reference_count());
}

TreeContext::~TreeContext() = default;

bool TreeContext::references(std::uint32_t leaf, std::uint32_t prim) const {
    const Node& n = tree_.nodes[leaf];
    if (!n.is_leaf()) return false;
    const auto first = sorted_refs_.begin() + n.first_reference();
    return std::binary_search(first, first + n.reference_count(), prim);
}

void TreeContext::check_references(Tally& tally) const {
    if (tree_.nodes.empty()) return;
    std::vector<std::uint32_t> stack;
    for (std::uint32_t prim = 0; prim < triangles_.size(); ++prim) {
        const Triangle& tri = triangles_[prim];
        stack.assign(1, 0);
        while (!stack.empty()) {
            const std::uint32_t i = stack.back();
            stack.pop_back();
            if (!testkit::bbox_touches(tri, cells_[i])) continue;
            const Node& n = tree_.nodes[i];
            if (!n.is_leaf()) {
                stack.push_back(n.right_child());
                stack.push_back(i + 1);
                continue;
            }
            tally.check(Property::RC);
            if (references(i, prim) || !oracle::touches(tri, cells_[i])) continue;
            const Box& c = cells_[i];
            tally.violate(Property::RC, "builder",
                          "leaf " + std::to_string(i) + " (cell lo " + describe(c.lo) + " hi " + describe(c.hi) +
                              ") does not reference triangle " + std::to_string(prim) + " " + describe(tri) +
                              ", which touches the closed cell");
        }
    }
}

std::vector<TestedPrimitives::Run> tested_set(std::initializer_list<const TestedPrimitives*> records) {
    std::vector<TestedPrimitives::Run> runs;
    for (const TestedPrimitives* r : records) runs.insert(runs.end(), r->runs.begin(), r->runs.end());
    std::sort(runs.begin(), runs.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    std::vector<TestedPrimitives::Run> set;
    for (const auto& r : runs) {
        if (!set.empty() && r.first <= set.back().end()) {
            const std::uint64_t end = std::max(set.back().end(), r.end());
            set.back().count = static_cast<std::uint32_t>(end - set.back().first);
        } else {
            set.push_back(r);
        }
    }
    return set;
}

// ---------------------------------------------------------------------------------
// Per-ray memo.

std::string decision_problem(const Triangle& tri, const Ray& ray, bool hit) {
    if (hit == oracle::line_crosses(ray.org, ray.dir, tri)) return "";
    const std::optional<Rational> crossing = oracle::line_crossing(ray.org, ray.dir, tri);
    if (hit == crossing.has_value()) return "";
    if (crossing && abs(*crossing) > Rational(0x1p126)) return "";
    const auto side = [&](Vec3 a, Vec3 b) { return std::to_string(oracle::edge_side(ray.org, ray.dir, a, b)); };
    return std::string(hit ? "false hit" : "false miss") + " of triangle " + describe(tri) + " by " + describe(ray) +
           ": exact edge sides (v1v2, v2v0, v0v1) = (" + side(tri.v1, tri.v2) + ", " + side(tri.v2, tri.v0) + ", " +
           side(tri.v0, tri.v1) + ")" + (crossing ? ", exact t = " + oracle::to_string(*crossing) : "");
}

struct RayContext::Memo {
    using Lanes = detail::BaselineLanes;
    static constexpr std::uint32_t kLanes = Lanes::kWidth;

    Memo(const TreeContext& t, const Ray& r) : tree(&t), ray(r), frame(r), reject(frame), gathered{t.triangles()} {
        bounded = t.candidates().candidates(r, candidates);
    }

    const TreeContext* tree;
    Ray ray;
    TrianglePrecomputed frame;  // the float test's, for EX's line_hit
    // The test's own miss rule on kLanes triangles at a time (detail/leaf_block_test.hpp).
    detail::BlockReject<Lanes> reject;
    detail::GatheredBlocks<std::span<const Triangle>, Lanes> gathered;
    // D's candidate set for this ray (candidates.hpp), when its bound applies (`bounded`).
    bool bounded = false;
    std::vector<std::uint32_t> candidates;
    std::unordered_map<std::uint32_t, ParamInterval> leaf_interval;  // cell ∩ [tmin, +inf)
    std::map<std::uint32_t, std::vector<std::uint32_t>> touched;     // by t_stop bits
    std::map<std::pair<std::uint32_t, std::uint32_t>, bool> touches_prim;
    std::unordered_map<std::uint32_t, std::string> decisions;  // EX, by primitive

    oracle::Segment segment(float t_stop) const { return {ray.org, ray.dir, ray.tmin, t_stop}; }

    // The ray from tmin on: every parameter of this ray compares on its line.
    oracle::Segment line() const { return segment(std::numeric_limits<float>::infinity()); }

    const ParamInterval& cell_interval(std::uint32_t leaf) {
        auto it = leaf_interval.find(leaf);
        if (it == leaf_interval.end())
            it = leaf_interval.emplace(leaf, oracle::parameter_interval(line(), tree->cell(leaf))).first;
        return it->second;
    }

    // The triangles the exact segment [tmin, t_stop] touches, sorted. Small scenes test
    // every triangle; large ones the references of the leaves whose closed cells the
    // segment touches (an exact walk), which is complete when RC holds.
    const std::vector<std::uint32_t>& touched_up_to(float t_stop) {
        const std::uint32_t key = std::bit_cast<std::uint32_t>(t_stop);
        auto it = touched.find(key);
        if (it != touched.end()) return it->second;
        const oracle::Segment s = segment(t_stop);
        std::vector<std::uint32_t> candidates;
        const auto& tv = tree->tree();
        if (tree->triangles().size() <= kAllTrianglesLimit || tv.nodes.empty()) {
            candidates.resize(tree->triangles().size());
            for (std::uint32_t i = 0; i < candidates.size(); ++i) candidates[i] = i;
        } else {
            std::vector<std::uint32_t> stack{0};
            while (!stack.empty()) {
                const std::uint32_t i = stack.back();
                stack.pop_back();
                if (!oracle::touches(s, tree->cell(i))) continue;
                const Node& n = tv.nodes[i];
                if (n.is_leaf()) {
                    for (std::uint32_t k = 0; k < n.reference_count(); ++k)
                        candidates.push_back(tv.references[n.first_reference() + k]);
                } else {
                    stack.push_back(n.right_child());
                    stack.push_back(i + 1);
                }
            }
            std::sort(candidates.begin(), candidates.end());
            candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
        }
        return touched.emplace(key, oracle::touching(s, tree->triangles(), candidates)).first->second;
    }

    // EX for one triangle: "" or the problem. A triangle outside the candidate set is
    // missed by the exact line: a point of the line in the triangle lies in the triangle's
    // box and every box above it, whose widened line test it would pass (section 2.2). So
    // the exact predicate there is a miss, and only the float test's decision is asked,
    // each time (a brute-force run hands over 10^6 of them, a memo would cost more than
    // the test). A candidate, or any triangle when the bound does not apply, goes to the
    // filtered oracle once per ray; so does a non-candidate the test says it hits.
    const std::string& decision(std::uint32_t prim, bool candidate) {
        static const std::string no_problem;
        const Triangle& tri = tree->triangles()[prim];
        if (bounded && !candidate && !line_hit(frame, tri)) return no_problem;
        auto it = decisions.find(prim);
        if (it == decisions.end()) it = decisions.emplace(prim, decision_problem(tri, ray, line_hit(frame, tri))).first;
        return it->second;
    }

    // Bit i: intersect() misses triangle at + i (one of those below end) by its rule of
    // two certainly opposite edge signs, which the leaf blocks' SIMD reject evaluates with
    // the scalar test's templates lane by lane: line_hit() would say false, whatever the
    // interval. Without SIMD lanes, no bit.
    unsigned line_misses(std::uint32_t at, std::uint32_t end) {
        const unsigned lanes = detail::lanes_in(at, end, at, kLanes);
        return lanes & reject.misses(gathered.group(at, detail::EveryPrimitive{}, lanes));
    }

    bool touches(std::uint32_t prim, float t_stop) {
        const auto key = std::make_pair(prim, std::bit_cast<std::uint32_t>(t_stop));
        auto it = touches_prim.find(key);
        if (it == touches_prim.end())
            it = touches_prim.emplace(key, oracle::touches(segment(t_stop), tree->triangles()[prim])).first;
        return it->second;
    }

    static constexpr std::size_t kAllTrianglesLimit = 4096;
};

// What the judgement of a run's answers depends on (Judge::answers): a run recorded with
// the same values gets the same verdict, whichever variant made it.
struct RunRecord {
    struct QueryPart {
        explicit QueryPart(const QueryRecord& q)
            : hit(q.hit), leaves(q.leaves), left_out(q.left_out), tested(q.tested), inner_nodes(q.stats.inner_nodes) {}
        Hit hit;
        std::vector<std::uint32_t> leaves, left_out;
        TestedPrimitives tested;
        std::uint64_t inner_nodes;
        bool same(const QueryRecord& q) const {
            return same_hit(hit, q.hit) && inner_nodes == q.stats.inner_nodes && leaves == q.leaves &&
                   left_out == q.left_out && tested == q.tested;
        }
    };
    RunRecord(const VariantRun& run, PropertyMask m, Tally t)
        : closest(run.closest), any(run.any), mask(m.bits), verdict(std::move(t)) {}
    QueryPart closest, any;
    std::uint32_t mask;
    Tally verdict;  // with no violation
    bool same(const VariantRun& run, PropertyMask m) const {
        return mask == m.bits && closest.same(run.closest) && any.same(run.any);
    }
};

// The verdicts on this ray so far: most variants walk the same leaves, test the same
// primitives and answer the same bits as another one, and are judged once.
struct RayContext::Verdicts {
    std::vector<RunRecord> clean;
};

RayContext::RayContext(const TreeContext& tree, const Ray& ray, bool from_inside, std::size_t runs)
    : tree_(tree),
      ray_(ray),
      well_formed_(is_well_formed(ray)),
      from_inside_(from_inside),
      runs_(runs),
      memo_(std::make_unique<Memo>(tree, ray)),
      verdicts_(std::make_unique<Verdicts>()) {
    // Brute force: the same float test and tie-break as every variant's intersector, on
    // a proven superset of the triangles it can accept (docs/verification.md 2.2).
    brute_closest_ = memo_->bounded ? tree.candidates().closest_of(ray, memo_->candidates)
                                    : testkit::brute_force(tree.triangles(), ray);
}

RayContext::~RayContext() = default;

// ---------------------------------------------------------------------------------
// Judgement of one run.

namespace {

struct Judge {
    const TreeContext& tree;
    const RayContext& context;
    RayContext::Memo& memo;
    const VariantRun& run;
    PropertyMask mask;
    Tally& tally;

    const Ray& ray() const { return context.ray(); }

    std::string where(const char* query) const {
        return std::string(query) + " " + describe(ray()) + " on " + std::to_string(tree.triangles().size()) +
               " triangles";
    }

    // The float test of one primitive against the whole ray interval.
    Hit float_test(std::uint32_t prim) const { return testkit::triangle_hit(tree.triangles(), prim, ray()); }

    void bad_ray() {
        if (!mask.has(Property::BR)) return;
        for (const QueryRecord* q : {&run.closest, &run.any}) {
            tally.check(Property::BR);
            if (q->aborted || q->hit.found() || !same_bits(q->hit.t, ray().tmax))
                tally.violate(Property::BR, run.name,
                              where(q == &run.closest ? "closest" : "any") + ": malformed ray answered " +
                                  describe(q->hit) + (q->aborted ? " (step guard)" : ""));
        }
    }

    // tmin = tmax = +inf is a well-formed ray (ray.hpp) whose exact segment holds no point:
    // SC and PC have nothing to cover, and the one right answer of either query is brute
    // force's, a miss at tmax (D for closest-hit, AH for any-hit). The oracle's segment
    // questions need a finite tmin, so they are not asked.
    void empty_segment() {
        const std::pair<const QueryRecord*, Property> queries[] = {{&run.closest, Property::D},
                                                                   {&run.any, Property::AH}};
        for (const auto& [q, property] : queries) {
            if (!mask.has(property)) continue;
            tally.check(property);
            if (q->hit.found() || !same_bits(q->hit.t, ray().tmax))
                tally.violate(property, run.name,
                              where(q == &run.closest ? "closest" : "any") +
                                  ": the segment [+inf, +inf] holds no point, but the answer is " + describe(q->hit));
        }
    }

    void termination(const QueryRecord& q, const char* query) {
        if (!mask.has(Property::T)) return;
        tally.check(Property::T);
        const auto steps = q.stats.steps();
        if (q.aborted || steps > run.max_steps || q.stats.stack_high_water > tree.tree().depth)
            tally.violate(Property::T, run.name,
                          where(query) + ": steps " + std::to_string(steps) + " (bound " +
                              std::to_string(run.max_steps) + "), stack high water " +
                              std::to_string(q.stats.stack_high_water) + " (depth " +
                              std::to_string(tree.tree().depth) + ")" + (q.aborted ? ", step guard fired" : ""));
    }

    // SC: the visited leaves' closed cells cover [tmin, t_stop] inside the scene box.
    void coverage(const QueryRecord& q, float t_stop, const char* query) {
        if (!mask.has(Property::SC)) return;
        tally.check(Property::SC);
        const oracle::Segment s = memo.segment(t_stop);
        const ParamInterval need = oracle::parameter_interval(s, tree.tree().bounds);
        if (need.empty) return;
        // A variant that walks no tree and tests every primitive (brute force) covers
        // the segment in the sense that matters: nothing can be missed.
        if (q.leaves.empty() && q.stats.inner_nodes == 0 && tests_everything(q)) return;
        std::vector<const ParamInterval*> have;
        std::vector<std::uint32_t> leaves = q.leaves;
        // A shaft may leave out leaves with nothing to test: their cells count, if the
        // tree says they are empty.
        for (const std::uint32_t leaf : q.left_out) {
            if (leaf >= tree.tree().nodes.size() || !tree.tree().nodes[leaf].is_leaf() ||
                tree.tree().nodes[leaf].reference_count() != 0) {
                tally.violate(Property::SC, run.name,
                              where(query) + ": left out node " + std::to_string(leaf) + ", not an empty leaf");
                return;
            }
            leaves.push_back(leaf);
        }
        std::sort(leaves.begin(), leaves.end());
        leaves.erase(std::unique(leaves.begin(), leaves.end()), leaves.end());
        for (const std::uint32_t leaf : leaves) {
            if (leaf >= tree.tree().nodes.size() || !tree.tree().nodes[leaf].is_leaf()) {
                tally.violate(Property::SC, run.name,
                              where(query) + ": visited node " + std::to_string(leaf) + " is not a leaf");
                return;
            }
            const ParamInterval& j = memo.cell_interval(leaf);
            if (!j.empty && cmp(j.lo, need.hi) <= 0 && cmp(j.hi, need.lo) >= 0) have.push_back(&j);
        }
        std::sort(have.begin(), have.end(),
                  [&](const ParamInterval* a, const ParamInterval* b) { return cmp(a->lo, b->lo) < 0; });
        // Closed intervals: [a, c] and [c, b] cover [a, b]. reach is covered once some
        // interval contained it.
        Param reach = need.lo;
        bool covered = false;
        for (const ParamInterval* j : have) {
            if (cmp(j->lo, reach) > 0) return gap(q, exact(reach), exact(j->lo), covered, true, query);
            covered = true;
            if (cmp(j->hi, reach) > 0) reach = j->hi;
            if (cmp(reach, need.hi) >= 0) return;
        }
        if (!covered || cmp(reach, need.hi) < 0) gap(q, exact(reach), exact(need.hi), covered, false, query);
    }

    // Parameters of the ray compared exactly (filtered: docs/verification.md 2.1).
    int cmp(const Param& a, const Param& b) const { return compare(a, b, memo.line(), oracle::Arithmetic::filtered); }
    Rational exact(const Param& p) const { return p.exact(memo.line()); }

    // Linear in the number of tests: a brute-force run on a real mesh hands every one of
    // its ~10^6 triangles over, twice per ray, and sorting those dominated `kdtrav verify`.
    bool tests_everything(const QueryRecord& q) const {
        const std::uint64_t n = tree.triangles().size();
        if (q.tested.size() < n) return false;  // the common case, every tree variant
        std::uint64_t distinct = 0;
        for (const auto& r : tested_set({&q.tested}))
            distinct += std::min(r.end(), n) - std::min<std::uint64_t>(r.first, n);
        return distinct == n;
    }

    void gap(const QueryRecord& q, const Rational& from, const Rational& to, bool from_covered, bool to_covered,
             const char* query) {
        std::string leaves;
        for (std::size_t i = 0; i < q.leaves.size() && i < 24; ++i) leaves += " " + std::to_string(q.leaves[i]);
        if (q.leaves.size() > 24) leaves += " ...";
        tally.violate(Property::SC, run.name,
                      where(query) + ": answer " + describe(q.hit) + "; segment parameters " +
                          (from_covered ? "(" : "[") + oracle::to_string(from) + ", " + oracle::to_string(to) +
                          (to_covered ? ")" : "]") + " lie in no visited leaf cell; leaves visited:" + leaves);
    }

    // PC: every triangle the exact segment touches was handed to the intersector.
    void primitives(const QueryRecord& q, float t_stop, const char* query) {
        if (!mask.has(Property::PC)) return;
        tally.check(Property::PC);
        // The (few) touched triangles looked up in the set of runs tested: a brute-force
        // run over a whole mesh is one run.
        const std::vector<std::uint32_t>& touched = memo.touched_up_to(t_stop);
        const auto tested = tested_set({&q.tested});
        for (const std::uint32_t prim : touched) {
            const auto after = std::upper_bound(tested.begin(), tested.end(), prim,
                                                [](std::uint32_t p, const auto& r) { return p < r.first; });
            if (after != tested.begin() && prim < std::prev(after)->end()) continue;
            const auto contact = oracle::first_contact(memo.segment(t_stop), tree.triangles()[prim]);
            tally.violate(Property::PC, run.name,
                          where(query) + ": answer " + describe(q.hit) + "; triangle " + std::to_string(prim) + " " +
                              describe(tree.triangles()[prim]) + " touches the segment at t = " +
                              (contact ? oracle::to_string(*contact) : "?") + " but was never tested");
            return;
        }
    }

    // D: the answer is the brute-force answer, unless the exact segment of the answer
    // does not touch the brute-force winner (its float hit is not an exact contact
    // within the answer's segment, so no leaf on the way needs to hold it).
    void agreement() {
        if (!mask.has(Property::D)) return;
        tally.check(Property::D);
        const Hit& r = run.closest.hit;
        const Hit& b = context.brute_closest();
        if (same_hit(r, b)) return;
        const float t_stop = r.found() ? r.t : ray().tmax;
        const bool genuine = !r.found() || (r.prim < tree.triangles().size() && same_hit(float_test(r.prim), r));
        const bool order_ok = b.found() && closer(b.t, b.prim, r.found() ? r : initial_hit(ray()));
        if (genuine && order_ok && !memo.touches(b.prim, t_stop)) {
            ++tally.d_exemptions;
            return;
        }
        tally.violate(Property::D, run.name,
                      where("closest") + ": answer " + describe(r) + ", brute force " + describe(b) +
                          (genuine ? "" : " (the answer is not the float test's hit)") +
                          (b.found() && order_ok ? "; the exact segment touches the brute-force winner" : ""));
    }

    void any_hit() {
        if (!mask.has(Property::AH)) return;
        tally.check(Property::AH);
        const Hit& a = run.any.hit;
        const Hit& c = run.closest.hit;
        if (a.found() && !(a.prim < tree.triangles().size() && same_hit(float_test(a.prim), a))) {
            tally.violate(Property::AH, run.name,
                          where("any") + ": answer " + describe(a) + " is not the float test's hit of that triangle");
            return;
        }
        if (!a.found() && !same_bits(a.t, ray().tmax)) {
            tally.violate(Property::AH, run.name, where("any") + ": a miss must report t = tmax, got " + describe(a));
            return;
        }
        if (a.found() == c.found()) return;
        const Hit& found = a.found() ? a : c;
        if (found.prim < tree.triangles().size() && !memo.touches(found.prim, ray().tmax)) return;
        tally.violate(Property::AH, run.name,
                      where("any") + ": any-hit " + describe(a) + " but closest-hit " + describe(c));
    }

    // EX: the decision for every triangle handed to the test is the exact predicate.
    void exact_decision() {
        if (!mask.has(Property::EX)) return;
        tally.check(Property::EX);
        // Each triangle either query handed over once, in index order, walking the
        // ray's sorted candidates alongside. A non-candidate is missed by the exact line
        // (Memo::decision), so the test must miss it: most are seen to, kLanes at a time,
        // by the test's own miss rule (Memo::line_misses), the others ask line_hit().
        const std::uint64_t n = tree.triangles().size();
        const std::vector<std::uint32_t>& candidates = memo.candidates;
        constexpr std::uint32_t kLanes = RayContext::Memo::kLanes;
        std::size_t next = 0;  // the first candidate not below prim
        for (const auto& r : tested_set({&run.closest.tested, &run.any.tested})) {
            const auto end = static_cast<std::uint32_t>(std::min(r.end(), n));
            for (std::uint32_t at = r.first; at < end; at += kLanes) {
                const unsigned misses = memo.bounded ? memo.line_misses(at, end) : 0u;
                for (std::uint32_t prim = at; prim < end && prim - at < kLanes; ++prim) {
                    while (next < candidates.size() && candidates[next] < prim) ++next;
                    const bool candidate = next < candidates.size() && candidates[next] == prim;
                    if (!candidate && ((misses >> (prim - at)) & 1u)) continue;
                    const std::string& problem = memo.decision(prim, candidate);
                    if (problem.empty()) continue;
                    tally.violate(Property::EX, run.name, where("closest") + ": " + problem);
                    return;
                }
            }
        }
    }

    void watertight() {
        if (!mask.has(Property::W) || !context.from_inside()) return;
        for (const QueryRecord* q : {&run.closest, &run.any}) {
            tally.check(Property::W);
            if (!q->hit.found())
                tally.violate(Property::W, run.name,
                              where(q == &run.closest ? "closest" : "any") +
                                  ": a ray from inside a closed mesh missed (brute force " +
                                  describe(context.brute_closest()) + ")");
        }
    }

    // BR, T and the empty segment; whether the answers are left to judge.
    bool preliminaries() {
        if (!context.well_formed()) {
            bad_ray();
            return false;
        }
        termination(run.closest, "closest");
        termination(run.any, "any");
        if (run.closest.aborted || run.any.aborted) return false;
        if (ray().tmin == std::numeric_limits<float>::infinity()) {
            empty_segment();
            return false;
        }
        return true;
    }

    // SC, PC, D, AH, EX and W: functions of the run's answers, leaves, tests and inner
    // node count alone (RunRecord), given the ray and the tree.
    void answers() {
        const float t_stop = run.closest.hit.found() ? run.closest.hit.t : ray().tmax;
        coverage(run.closest, t_stop, "closest");
        primitives(run.closest, t_stop, "closest");
        agreement();
        if (!run.any.hit.found()) {
            coverage(run.any, ray().tmax, "any");
            primitives(run.any, ray().tmax, "any");
        }
        any_hit();
        exact_decision();
        watertight();
    }
};

}  // namespace

void check_run(const TreeContext& tree, const RayContext& ray, const VariantRun& run, PropertyMask mask, Tally& tally) {
    Judge judge{tree, ray, ray.memo(), run, mask, tally};
    if (!judge.preliminaries()) return;
    // A verdict is reused only when it found nothing: a violation is judged again, so
    // that its report names this variant.
    std::vector<RunRecord>& clean = ray.verdicts().clean;
    for (const RunRecord& r : clean)
        if (r.same(run, mask)) return tally.add(r.verdict);
    Tally verdict;
    Judge{tree, ray, ray.memo(), run, mask, verdict}.answers();
    tally.add(verdict);
    if (verdict.ok() && ray.keeps_verdicts()) clean.emplace_back(run, mask, std::move(verdict));
}

void report_prepare_failure(const std::string& variant, Status status, Tally& tally) {
    tally.violate(Property::PR, variant, std::string("prepare() refused a built tree: ") + status_name(status));
}

std::int64_t first_invalid_triangle(std::span<const Triangle> triangles) {
    for (std::size_t i = 0; i < triangles.size(); ++i)
        for (const Vec3& v : {triangles[i].v0, triangles[i].v1, triangles[i].v2})
            for (int a = 0; a < 3; ++a)
                if (!is_finite(v[a]) || abs(v[a]) > kMaxCoordinate) return static_cast<std::int64_t>(i);
    return -1;
}

void check_bad_triangles(std::span<const Triangle> triangles, Tally& tally) {
    tally.check(Property::BT);
    const std::int64_t first_bad = first_invalid_triangle(triangles);
    std::vector<std::byte> arena(required_bytes(triangles.size(), {}));
    const BuildResult r = build(triangles, arena);
    if (first_bad < 0) {
        if (r.status != Status::ok)
            tally.violate(
                Property::BT, "builder",
                std::string("valid triangles rejected: ") + status_name(r.status) + " " + describe(triangles));
        return;
    }
    if (r.status != Status::invalid_triangle || r.bad_triangle != first_bad || r.reason == InvalidTriangle::none ||
        !r.tree.empty())
        tally.violate(Property::BT, "builder",
                      std::string("expected invalid triangle ") + std::to_string(first_bad) + ", got " +
                          status_name(r.status) + " index " + std::to_string(r.bad_triangle) +
                          (r.tree.empty() ? "" : " with a non-empty tree") + " " + describe(triangles));
}

}  // namespace kdtrav::verify
