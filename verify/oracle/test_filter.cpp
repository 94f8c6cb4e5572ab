// SPDX-License-Identifier: Apache-2.0
// The cross-check of the oracle's filters (filter.hpp, docs/verification.md 2.1): on
// random and planted near-degenerate cases (points exactly on planes and edges, rays
// through vertices and box corners, nearly parallel rays, huge and tiny coordinates),
// every filtered decision equals the exact one, and a filter decision, when it is made,
// is the exact answer. Teeth: with the error bounds cut, wrong decisions appear.
//
// KDTRAV_FILTER_CASES sets the number of cases per decision kind (six kinds); ctest
// runs the defaults: 170,000 per kind for the cross-check (1.02·10^6 cases), 40,000 for
// the teeth.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <limits>
#include <string>

#include "oracle/filter.hpp"
#include "oracle/oracle.hpp"
#include "oracle/parameters.hpp"
#include "testkit/describe.hpp"
#include "testkit/rng.hpp"

namespace kdtrav::oracle {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// KDTRAV_FILTER_CASES, else `fallback`.
std::size_t cases_per_kind(std::size_t fallback) {
    const char* env = std::getenv("KDTRAV_FILTER_CASES");
    return env ? std::strtoull(env, nullptr, 10) : fallback;
}
// The cross-check's default: 6 kinds of 170,000, over 10^6 cases; the teeth, which
// only need to see a wrong decision, 40,000 per kind.
constexpr std::size_t kCrossCheckCases = 170000, kTeethCases = 40000;

// A scale 2^k: 2^-100 .. 2^100 with the extremes often, so huge and tiny coordinates come up.
float scale(testkit::Rng& rng) {
    static constexpr int kExponents[] = {-100, -60, -20, -3, 0, 0, 0, 5, 20, 60, 100};
    return std::ldexp(1.0f, kExponents[rng.below(std::size(kExponents))]);
}

// An integer point (exact in float) with |coordinates| <= 2^bits.
Vec3 lattice(testkit::Rng& rng, int bits) {
    const int r = 1 << bits;
    return {static_cast<float>(rng.between(-r, r)), static_cast<float>(rng.between(-r, r)),
            static_cast<float>(rng.between(-r, r))};
}

// Random floats of mixed magnitude (non-dyadic fractions, so the double evaluation rounds).
Vec3 random_point(testkit::Rng& rng) { return Vec3{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)} * 3.0f; }

// Sometimes a component is 0, -0 or tiny: axis-parallel and nearly parallel rays.
Vec3 direction(testkit::Rng& rng) {
    Vec3 d = random_point(rng);
    for (int a = 0; a < 3; ++a) {
        const std::uint32_t k = rng.below(10);
        if (k == 0) d[a] = 0.0f;
        if (k == 1) d[a] = -0.0f;
        if (k == 2) d[a] = d[a] * 0x1p-60f;
    }
    if (d[0] == 0 && d[1] == 0 && d[2] == 0) d[0] = 1;
    return d;
}

struct Tally {
    std::size_t cases = 0, decided = 0, wrong = 0;
    std::string first;
    void record(bool decided_here, bool agrees, const std::string& what) {
        ++cases;
        decided += decided_here;
        if (!agrees && wrong++ == 0) first = what;
    }
};

std::string describe(Vec3 v) { return testkit::describe(v); }

// Four points with a planted coincidence, scaled by a power of two (which keeps it).
// kind 0: random; 1: p exactly on the plane of a, b, c (lattice points on an integer
// plane, products rounded in double); 2: a, b, c collinear; 3: p = a vertex; 4: p on
// the edge a-b (midpoint of even lattice points); 5: near-degenerate, the points of
// kind 1 with one coordinate of one point moved by one ulp (off the plane by far less
// than any rounding of the evaluation: the exact sign is not 0, and the double value's
// sign is often wrong).
std::array<Vec3, 4> planted_points(testkit::Rng& rng) {
    std::array<Vec3, 4> v;
    const std::uint32_t kind = rng.below(6);
    if (kind == 0) {
        for (auto& p : v) p = random_point(rng);
    } else if (kind == 1 || kind == 5) {
        // The plane n·x = 0 through the origin with small integer n, points found by
        // solving for the coordinate whose coefficient is ±1.
        const int n0 = rng.between(-7, 7), n1 = rng.between(-7, 7), n2 = rng.chance(50) ? 1 : -1;
        for (auto& p : v) {
            const float x = static_cast<float>(rng.between(-(1 << 20), 1 << 20));
            const float y = static_cast<float>(rng.between(-(1 << 20), 1 << 20));
            p = {x, y, -(static_cast<float>(n0) * x + static_cast<float>(n1) * y) * static_cast<float>(n2)};
        }
        if (kind == 5) {
            float& c = v[rng.below(4)][rng.below(3)];
            c = std::nextafter(c, rng.chance(50) ? kInf : -kInf);
        }
    } else if (kind == 2) {
        const Vec3 a = lattice(rng, 10), step = lattice(rng, 6);
        v = {a, a + step * static_cast<float>(rng.between(-9, 9)), a + step * static_cast<float>(rng.between(-9, 9)),
             random_point(rng) * 500.0f};
    } else {
        for (auto& p : v) p = lattice(rng, 22) * 2.0f;
        v[3] = kind == 3 ? v[rng.below(3)] : (v[0] + v[1]) * 0.5f;
    }
    const float s = scale(rng);
    for (auto& p : v) p = p * s;
    return v;
}

void cross_check_orientation(std::size_t n, double bound_scale, Tally& t) {
    testkit::Rng rng(1);
    for (std::size_t i = 0; i < n; ++i) {
        const auto v = planted_points(rng);
        const int exact = orientation(v[0], v[1], v[2], v[3], Arithmetic::exact);
        const std::optional<int> quick = filter::orientation(v[0], v[1], v[2], v[3], bound_scale);
        const bool agrees =
            (!quick || *quick == exact) && (bound_scale != 1.0 || orientation(v[0], v[1], v[2], v[3]) == exact);
        t.record(quick.has_value(), agrees,
                 "orientation " + describe(v[0]) + " " + describe(v[1]) + " " + describe(v[2]) + " " + describe(v[3]) +
                     ": exact " + std::to_string(exact) + (quick ? ", filter " + std::to_string(*quick) : ""));
    }
}

// Rays through a vertex: o and d lattice points, a = o + k·d exactly.
void cross_check_edge_side(std::size_t n, double bound_scale, Tally& t) {
    testkit::Rng rng(2);
    for (std::size_t i = 0; i < n; ++i) {
        auto v = planted_points(rng);
        Vec3 o = v[0], d = direction(rng) * scale(rng), a = v[2], b = v[3];
        if (rng.chance(40)) {
            const float s = scale(rng);
            o = lattice(rng, 12) * s;
            d = lattice(rng, 8) * s;
            if (d[0] == 0 && d[1] == 0 && d[2] == 0) d[2] = s;
            a = o + d * static_cast<float>(rng.between(-6, 6));
        }
        const int exact = edge_side(o, d, a, b, Arithmetic::exact);
        const std::optional<int> quick = filter::edge_side(o, d, a, b, bound_scale);
        const bool agrees = (!quick || *quick == exact) && (bound_scale != 1.0 || edge_side(o, d, a, b) == exact);
        t.record(quick.has_value(), agrees,
                 "edge_side o " + describe(o) + " d " + describe(d) + " a " + describe(a) + " b " + describe(b) +
                     ": exact " + std::to_string(exact) + (quick ? ", filter " + std::to_string(*quick) : ""));
    }
}

// A segment for box and triangle cases: from a random or planted origin, aimed at a
// target (a corner, a vertex, an edge point) or random, with t_stop at the target's
// parameter (1), an ulp around it, or unbounded.
Segment planted_segment(testkit::Rng& rng, Vec3 origin, Vec3 target) {
    Segment s;
    s.o = origin;
    s.d = rng.chance(70) ? target - origin : direction(rng);
    if (s.d[0] == 0 && s.d[1] == 0 && s.d[2] == 0) s.d = {1, 0, 0};
    if (rng.chance(20)) s.d[rng.below(3)] *= 0x1p-40f;  // nearly parallel to a face or plane
    const std::uint32_t k = rng.below(5);
    s.tmin = k == 0 ? 1.0f : (k == 1 ? std::nextafter(1.0f, 0.0f) : 0.0f);
    s.t_stop = k == 2 ? 1.0f : (k == 3 ? std::nextafter(1.0f, 2.0f) : kInf);
    if (s.t_stop < s.tmin) s.t_stop = s.tmin;
    return s;
}

void cross_check_segment_box(std::size_t n, double bound_scale, Tally& t) {
    testkit::Rng rng(3);
    for (std::size_t i = 0; i < n; ++i) {
        const float s = scale(rng);
        Box box;
        box.extend(random_point(rng) * s);
        box.extend(random_point(rng) * s);
        if (rng.chance(25)) box.hi[rng.below(3)] = box.lo[rng.below(3)];  // flat, or empty
        Vec3 corner;
        for (int a = 0; a < 3; ++a) corner[a] = rng.chance(50) ? box.lo[a] : box.hi[a];
        Vec3 origin = random_point(rng) * s * 2.0f;
        if (rng.chance(30)) origin[rng.below(3)] = corner[rng.below(3)];  // on a face plane
        // A tiny origin and a huge box: box − o rounds in double (the only way the slab
        // parameters of float inputs round twice), and d = corner − o rounds to corner in
        // float, so the corner's exact parameter is within 2^-100 of t = 1.
        if (rng.chance(25)) origin = random_point(rng) * (s * 0x1p-100f);
        const Segment seg = planted_segment(rng, origin, corner);
        const bool exact = touches(seg, box, Arithmetic::exact);
        const std::optional<bool> quick = filter::touches(seg, box, bound_scale);
        const bool agrees = (!quick || *quick == exact) && (bound_scale != 1.0 || touches(seg, box) == exact);
        t.record(quick.has_value(), agrees,
                 "segment o " + describe(seg.o) + " d " + describe(seg.d) + " [" + to_string(seg.tmin) + ", " +
                     to_string(seg.t_stop) + "] box " + describe(box.lo) + " " + describe(box.hi) + ": exact " +
                     std::to_string(exact));
    }
}

// SC's parameters: a box and its neighbour across a face plane (adjacent cells), the
// intervals' emptiness against box_parameters and the order of their ends, filtered
// against rationals.
void cross_check_parameters(std::size_t n, double bound_scale, Tally& t) {
    testkit::Rng rng(5);
    for (std::size_t i = 0; i < n; ++i) {
        const float s = scale(rng);
        Box box, next;
        box.extend(random_point(rng) * s);
        box.extend(random_point(rng) * s);
        const int axis = static_cast<int>(rng.below(3));
        next = box;
        next.lo[axis] = box.hi[axis];
        next.hi[axis] = box.hi[axis] + (box.hi[axis] - box.lo[axis]) * rng.uniform(0, 2);
        Vec3 corner;
        for (int a = 0; a < 3; ++a) corner[a] = rng.chance(50) ? box.lo[a] : box.hi[a];
        Vec3 origin = random_point(rng) * s * 2.0f;
        if (rng.chance(25)) origin = random_point(rng) * (s * 0x1p-100f);
        const Segment seg = planted_segment(rng, origin, corner);
        bool agrees = true;
        ParamInterval f[2], e[2];
        for (int k = 0; k < 2; ++k) {
            const Box& b = k == 0 ? box : next;
            f[k] = parameter_interval(seg, b, Arithmetic::filtered, bound_scale);
            e[k] = parameter_interval(seg, b, Arithmetic::exact);
            agrees &= f[k].empty == e[k].empty && f[k].empty == box_parameters(seg, b).empty;
        }
        if (agrees && !f[0].empty && !f[1].empty) {
            const std::pair<const Param*, const Param*> pairs[3] = {
                {&f[0].lo, &f[1].hi}, {&f[0].hi, &f[1].lo}, {&f[0].lo, &f[1].lo}};
            const std::pair<const Param*, const Param*> exact_pairs[3] = {
                {&e[0].lo, &e[1].hi}, {&e[0].hi, &e[1].lo}, {&e[0].lo, &e[1].lo}};
            for (int k = 0; k < 3; ++k) {
                const int x = compare(*pairs[k].first, *pairs[k].second, seg, Arithmetic::filtered);
                const int y = compare(*exact_pairs[k].first, *exact_pairs[k].second, seg, Arithmetic::exact);
                agrees &= x == y;
            }
        }
        t.record(false, agrees,  // several decisions per case: no single "decided"
                 "segment o " + describe(seg.o) + " d " + describe(seg.d) + " [" + to_string(seg.tmin) + ", " +
                     to_string(seg.t_stop) + "] boxes " + describe(box.lo) + " " + describe(box.hi) + " and " +
                     describe(next.lo) + " " + describe(next.hi));
    }
}

// The segment of a hit: t_stop at the float nearest the line's exact crossing of the
// triangle (as a traversal's closest hit, whose t is rounded), or an ulp around it, and
// sometimes tmin there too (a point segment).
void stop_at_crossing(testkit::Rng& rng, Segment& s, const Triangle& tri) {
    const std::optional<Rational> crossing = line_crossing(s.o, s.d, tri);
    if (!crossing) return;
    const float t = static_cast<float>(crossing->convert_to<double>());
    if (!std::isfinite(t) || t < 0.0f) return;
    const std::uint32_t k = rng.below(3);
    s.t_stop = k == 0 ? t : std::nextafter(t, k == 1 ? 0.0f : kInf);
    s.tmin = rng.chance(30) ? s.t_stop : std::min(s.tmin, s.t_stop);
}

void cross_check_segment_triangle(std::size_t n, double bound_scale, Tally& t) {
    testkit::Rng rng(4);
    for (std::size_t i = 0; i < n; ++i) {
        const auto v = planted_points(rng);
        const Triangle tri{v[0], v[1], v[2]};
        // Aimed at a vertex, an edge midpoint or the plane point v[3]; from a point of the
        // triangle's plane (coplanar segments) or anywhere.
        const Vec3 targets[3] = {v[rng.below(3)], (v[0] + v[1]) * 0.5f, v[3]};
        const Vec3 target = targets[rng.below(3)];
        const Vec3 origin = rng.chance(30) ? v[3] + (v[3] - target) : random_point(rng) * (std::abs(v[0][0]) + 1.0f);
        Segment seg = planted_segment(rng, origin, target);
        if (rng.chance(40)) stop_at_crossing(rng, seg, tri);
        if (!well_formed(seg)) continue;
        const bool exact = touches(seg, tri, Arithmetic::exact);
        const std::optional<bool> quick = filter::touches(seg, tri, bound_scale);
        const bool agrees = (!quick || *quick == exact) && (bound_scale != 1.0 || touches(seg, tri) == exact);
        t.record(quick.has_value(), agrees,
                 "segment o " + describe(seg.o) + " d " + describe(seg.d) + " [" + to_string(seg.tmin) + ", " +
                     to_string(seg.t_stop) + "] triangle " + describe(v[0]) + " " + describe(v[1]) + " " +
                     describe(v[2]) + ": exact " + std::to_string(exact));
    }
}

// EX's question: the line o + t·d through a vertex, an edge midpoint or a point of the
// triangle's plane (from that plane: lines in it), or exactly through a vertex (lattice
// o and d, a vertex at o + k·d), against the sign rule in rationals.
void cross_check_line_triangle(std::size_t n, double bound_scale, Tally& t) {
    testkit::Rng rng(5);
    for (std::size_t i = 0; i < n; ++i) {
        auto v = planted_points(rng);
        Vec3 o, d;
        if (rng.chance(25)) {
            const float s = scale(rng);
            o = lattice(rng, 12) * s;
            d = lattice(rng, 8) * s;
            if (d[0] == 0 && d[1] == 0 && d[2] == 0) d[2] = s;
            v[rng.below(3)] = o + d * static_cast<float>(rng.between(-6, 6));
        } else {
            const Vec3 targets[3] = {v[rng.below(3)], (v[0] + v[1]) * 0.5f, v[3]};
            const Vec3 target = targets[rng.below(3)];
            o = rng.chance(30) ? v[3] + (v[3] - target) : random_point(rng) * (std::abs(v[0][0]) + 1.0f);
            d = rng.chance(70) ? target - o : direction(rng);
            if (d[0] == 0 && d[1] == 0 && d[2] == 0) d = {1, 0, 0};
        }
        const Triangle tri{v[0], v[1], v[2]};
        const bool exact = line_crossing(o, d, tri).has_value();
        const std::optional<bool> quick = filter::line_crosses(o, d, tri, bound_scale);
        const bool agrees = (!quick || *quick == exact) && (bound_scale != 1.0 || line_crosses(o, d, tri) == exact);
        t.record(quick.has_value(), agrees,
                 "line o " + describe(o) + " d " + describe(d) + " triangle " + describe(v[0]) + " " + describe(v[1]) +
                     " " + describe(v[2]) + ": exact " + std::to_string(exact));
    }
}

// Each check, and the cut of its bound that the teeth use. Edge sides (and with them
// line/triangle) and the slab parameters are seen wrong with a bound of one unit
// roundoff (eps·P for the triple product, a radius of eps·|t| for a slab parameter,
// 1/8 and 1/6 of the proven ones): the rounding errors of planted exact zeros and of
// tiny origins aimed at huge boxes exceed one eps. Orientation and segment/triangle
// errors stay below one eps on these cases (0 wrong of 170,000 each), so they are cut
// to 1/16. SC's parameter comparisons have no teeth of their own: with no bound at all
// they still send equal approximations to rationals, and an order reversal needs a
// twice-rounded crossing strictly past another parameter, which no planted case
// produced; their enclosure is the slab filter's (same radius).
struct Kind {
    const char* name;
    std::function<void(std::size_t, double, Tally&)> check;
    double teeth_scale;  // < 0: no teeth
};
const Kind kChecks[] = {{"orientation", cross_check_orientation, 1.0 / 16},
                        {"edge_side", cross_check_edge_side, 1.0 / 8},
                        {"segment/box", cross_check_segment_box, 1.0 / 6},
                        {"SC parameters", cross_check_parameters, -1.0},
                        {"segment/triangle", cross_check_segment_triangle, 1.0 / 16},
                        {"line/triangle", cross_check_line_triangle, 1.0 / 8}};

TEST(Filter, AgreesWithExactArithmetic) {
    const std::size_t n = cases_per_kind(kCrossCheckCases);
    std::size_t total = 0;
    for (const auto& [name, check, teeth] : kChecks) {
        Tally t;
        check(n, 1.0, t);
        total += t.cases;
        if (t.decided)
            std::printf("%-17s %zu cases, filter decided %zu (%.1f%%), %zu disagreements\n", name, t.cases, t.decided,
                        100.0 * static_cast<double>(t.decided) / static_cast<double>(t.cases), t.wrong);
        else
            std::printf("%-17s %zu cases, %zu disagreements\n", name, t.cases, t.wrong);
        EXPECT_EQ(t.wrong, 0u) << name << ": " << t.first;
    }
    std::printf("%zu cases cross-checked\n", total);
}

// Teeth: an error bound cut (kChecks) makes a filter decide cases whose exact answer it
// cannot know; the cross-check must see a wrong decision in each kind.
TEST(Filter, TooOptimisticBoundsAreCaught) {
    const std::size_t n = cases_per_kind(kTeethCases);
    for (const auto& [name, check, teeth] : kChecks) {
        if (teeth < 0) continue;  // none (above)
        Tally t;
        check(n, teeth, t);
        std::printf("%-17s bound x %g: %zu wrong of %zu; first: %s\n", name, teeth, t.wrong, t.cases, t.first.c_str());
        EXPECT_GT(t.wrong, 0u) << name;
    }
}

}  // namespace
}  // namespace kdtrav::oracle
