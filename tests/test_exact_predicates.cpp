// SPDX-License-Identifier: Apache-2.0
// The exact edge predicate of the triangle test (detail/fixed_sum.hpp, detail/edge_side.hpp,
// triangle.hpp) against exact rationals (Boost.Multiprecision over GMP): the fixed-point
// sum, the exact side, the filter's soundness and its
// constant, and the test's hit/miss decision, on random and planted near-degenerate
// inputs from 2^-149 to 2^127.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <boost/multiprecision/gmp.hpp>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

#include "kdtrav/detail/edge_side.hpp"
#include "kdtrav/triangle.hpp"

namespace kdtrav {
namespace {

using Q = boost::multiprecision::mpq_rational;

Q q(double x) { return Q(x); }
int sign(const Q& x) { return x > 0 ? 1 : (x < 0 ? -1 : 0); }

// d · ((a − o) × (b − o)) in rationals.
Q exact_E(Vec3 o, Vec3 d, Vec3 a, Vec3 b) {
    Q A[3], B[3], D[3];
    for (int i = 0; i < 3; ++i) {
        A[i] = q(a[i]) - q(o[i]);
        B[i] = q(b[i]) - q(o[i]);
        D[i] = q(d[i]);
    }
    return D[0] * (A[1] * B[2] - A[2] * B[1]) + D[1] * (A[2] * B[0] - A[0] * B[2]) + D[2] * (A[0] * B[1] - A[1] * B[0]);
}

// Whether the line o + t·d crosses the closed triangle transversally: the contract of
// intersect()'s decision (triangle.hpp).
bool exact_crosses(Vec3 o, Vec3 d, const Triangle& t) {
    const int s0 = sign(exact_E(o, d, t.v1, t.v2)), s1 = sign(exact_E(o, d, t.v2, t.v0)),
              s2 = sign(exact_E(o, d, t.v0, t.v1));
    const bool pos = s0 > 0 || s1 > 0 || s2 > 0, neg = s0 < 0 || s1 < 0 || s2 < 0;
    return pos != neg;
}

class Random {
public:
    explicit Random(std::uint32_t seed) : rng_(seed) {}
    // A float with a random sign, 24 random bits and an exponent in [emin, emax]
    // (subnormal when below -126); zero with probability 1/32.
    float value(int emin, int emax) {
        if (rng_() % 32 == 0) return rng_() % 2 ? 0.0f : -0.0f;
        const int e = std::uniform_int_distribution<int>(emin, emax)(rng_);
        const float m = 1.0f + static_cast<float>(rng_() & 0x7FFFFF) * 0x1p-23f;
        const float x = std::ldexp(m, e);
        return rng_() % 2 ? -x : x;
    }
    Vec3 vec(int emin, int emax) { return {value(emin, emax), value(emin, emax), value(emin, emax)}; }
    int integer(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng_); }
    float unit() { return std::uniform_real_distribution<float>(-1.0f, 1.0f)(rng_); }

private:
    std::mt19937 rng_;
};

// Random triple products over the whole float range, subnormals included, with planted
// cancellations (the negation of an earlier term, or it with one factor an ulp off), so
// that sums are exactly zero or far below their terms: the sign is exact and the estimate
// within 2^-51 of the sum.
TEST(ExactArithmetic, FixedSumIsExact) {
    Random r(2);
    int zeros = 0, cancelled = 0;
    for (int i = 0; i < 20000; ++i) {
        detail::FixedSum sum;
        Q exact = 0, largest = 0;
        std::vector<std::array<float, 3>> added;
        const int n = r.integer(1, 18);
        for (int k = 0; k < n; ++k) {
            std::array<float, 3> f{r.value(-149, 127), r.value(-149, 127), r.value(-149, 127)};
            if (!added.empty() && r.integer(0, 2) == 0) {
                f = added[static_cast<std::size_t>(r.integer(0, static_cast<int>(added.size()) - 1))];
                f[0] = -f[0];
                if (r.integer(0, 1)) f[2] = std::nextafter(f[2], 0.0f);
            }
            added.push_back(f);
            sum.add(f[0], f[1], f[2]);
            const Q term = q(f[0]) * q(f[1]) * q(f[2]);
            exact += term;
            if (abs(term) > largest) largest = abs(term);
        }
        ASSERT_EQ(sum.sign(), sign(exact)) << "case " << i;
        zeros += exact == 0;
        cancelled += exact != 0 && abs(exact) * Q(1 << 20) < largest;
        if (exact == 0) {
            ASSERT_EQ(sum.estimate(), 0.0) << "case " << i;
        } else {
            ASSERT_LE(abs((q(sum.estimate()) - exact) / exact), Q(1) / Q(std::ldexp(1.0, 51))) << "case " << i;
        }
    }
    std::printf("FixedSum: %d exact zeros, %d sums below 2^-20 of their largest term\n", zeros, cancelled);
    EXPECT_GT(zeros, 200);
    EXPECT_GT(cancelled, 200);
}

// The extremes: the largest and smallest products, signs, carries across every word.
TEST(ExactArithmetic, FixedSumExtremes) {
    const float big = std::numeric_limits<float>::max(), tiny = std::numeric_limits<float>::denorm_min();
    detail::FixedSum sum;
    for (int k = 0; k < 18; ++k) sum.add(big, big, big);
    sum.add(tiny, tiny, tiny);
    EXPECT_EQ(sum.sign(), 1);
    const Q top = q(big) * q(big) * q(big);
    EXPECT_LE(abs(q(sum.estimate()) / (18 * top) - 1), Q(1) / Q(std::ldexp(1.0, 51)));
    for (int k = 0; k < 18; ++k) sum.add(-big, big, big);
    EXPECT_EQ(sum.sign(), 1);  // tiny^3 = 2^-447 is all that is left
    EXPECT_EQ(sum.estimate(), std::ldexp(1.0, -447));
    sum.add(-tiny, tiny, tiny);
    EXPECT_EQ(sum.sign(), 0);
    sum.add(-tiny, tiny, tiny);  // a borrow through all 27 words
    EXPECT_EQ(sum.sign(), -1);
    EXPECT_EQ(sum.estimate(), -std::ldexp(1.0, -447));
}

// Inputs for the edge predicate: random at a given scale, or planted near the ray's
// line-edge coplanarity: b = o + λ(a − o) + μ·d (rounded), so E(a, b) is tiny or zero.
struct EdgeCase {
    Vec3 o, d, a, b;
};

EdgeCase edge_case(Random& r, int emin, int emax, bool planted) {
    EdgeCase c{r.vec(emin, emax), r.vec(-20, 20), r.vec(emin, emax), {}};
    if (c.d[0] == 0.0f && c.d[1] == 0.0f && c.d[2] == 0.0f) c.d[0] = 1.0f;
    if (!planted) {
        c.b = r.vec(emin, emax);
        return c;
    }
    const float lambda = r.value(-4, 4), mu = r.value(emin, emax);
    for (int i = 0; i < 3; ++i) c.b[i] = c.o[i] + lambda * (c.a[i] - c.o[i]) + mu * c.d[i];
    if (r.integer(0, 3) == 0) c.b = c.o + Vec3{c.d[0] * 2.0f, c.d[1] * 2.0f, c.d[2] * 2.0f};  // b on the line
    if (r.integer(0, 7) == 0) c.b = c.a;                                                      // a zero-length edge
    return c;
}

bool finite(const Vec3& v) { return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]); }

// The scales: (exponent range of coordinates) from subnormal to 2^127.
constexpr int kScales[][2] = {{-3, 3}, {-30, 30}, {-149, -120}, {-149, 0}, {60, 100}, {100, 127}, {-149, 127}};

TEST(EdgeSide, ExactSideMatchesRationals) {
    Random r(3);
    int zeros = 0, total = 0;
    for (const auto& scale : kScales)
        for (int i = 0; i < 4000; ++i) {
            EdgeCase c = edge_case(r, scale[0], scale[1], i % 2 == 1);
            if (i % 8 == 3) {
                // An axis ray whose along-axis differences are inexact or huge: only the
                // components E uses must be exact (component_used).
                const int axis = r.integer(0, 2);
                c.d = {0.0f, 0.0f, 0.0f};
                c.d.e[axis] = r.integer(0, 1) ? 1.0f : -1.0f;
                c.o.e[axis] = r.value(60, 127);
            } else if (i % 8 == 5) {
                c.d.e[r.integer(0, 2)] = 0.0f;  // one zero component: every component is used
            }
            if (!finite(c.b)) continue;
            const Q e = exact_E(c.o, c.d, c.a, c.b);
            const detail::ExactSide s = detail::exact_side(c.o, c.d, c.a, c.b);
            ASSERT_EQ(s.sign, sign(e)) << "scale 2^" << scale[0] << "..2^" << scale[1] << " case " << i;
            // Antisymmetric, as a predicate must be for watertightness.
            ASSERT_EQ(detail::exact_side(c.o, c.d, c.b, c.a).sign, -s.sign);
            // The estimate (for the barycentrics) is within 2^-51 of E, and 0 when E is.
            ASSERT_LE(abs(q(s.estimate) - e), abs(e) / Q(std::ldexp(1.0, 51)));
            zeros += e == 0;
            ++total;
        }
    std::printf("exact_side: %d cases, %d exact zeros\n", total, zeros);
    EXPECT_GT(zeros, total / 20);
}

// The float evaluation with checked error-free steps: whenever it says exact, its value
// is E; on grid inputs (small integers and halves, the axis-aligned hazards) it almost
// always is, and on random floats of 24 bits almost never. Dense mantissas catch a
// product check that lets a 25-bit product through.
TEST(EdgeSide, FloatExactSideIsExactWhenItSaysSo) {
    Random r(8);
    int grid = 0, grid_exact = 0, random_exact = 0;
    for (int i = 0; i < 60000; ++i) {
        const bool on_grid = i % 4 == 0, sparse = i % 4 == 1, dense = i % 4 == 2;
        const auto vec = [&] {
            // Sparse mantissas (2^e·(1 + 2^-k)) and dense ones (2^e·(2^k − 1), k ones):
            // products of m and n significant bits near m + n = 24, exact or one bit too
            // long, probe the bound of the significant-bits rule.
            const auto s = [&] {
                const float m = dense ? static_cast<float>((1 << r.integer(8, 16)) - 1)
                                      : 1.0f + std::ldexp(1.0f, -r.integer(12, 23));
                return std::ldexp(r.integer(0, 1) ? m : -m, r.integer(-3, 3));
            };
            if (sparse || dense) return Vec3{s(), s(), s()};
            if (!on_grid) return r.vec(-10, 10);
            const auto c = [&] { return static_cast<float>(r.integer(-64, 64)) * 0.5f; };
            return Vec3{c(), c(), c()};
        };
        // Dense cases: A = a, B = b and d along an axis, so that E is one 2x2 minor and a
        // product check that passes 25 bits gives a wrong "exact" value.
        Vec3 o, d;
        if (dense) d.e[r.integer(0, 2)] = r.integer(0, 1) ? 1.0f : -1.0f;
        if (!dense) o = vec(), d = vec();
        const Vec3 a = vec(), b = vec();
        const Vec3 A = a - o, B = b - o;
        const detail::FloatExactSide f = detail::float_exact_side(d, A, B);
        grid += on_grid;
        grid_exact += on_grid && f.exact;
        random_exact += !on_grid && !sparse && !dense && f.exact;
        if (f.exact) {
            ASSERT_EQ(q(f.value), exact_E(o, d, a, b)) << "case " << i;
        }
    }
    std::printf("float_exact_side: %d of %d grid cases exact, %d random\n", grid_exact, grid, random_exact);
    EXPECT_GT(grid_exact, grid * 9 / 10);
}

// The zero certificate is sound: whenever it holds, the exact E is zero; and it holds
// on the planted axis-aligned cases it is for (a line in a coordinate plane, a ray along
// an axis onto a vertex).
TEST(EdgeSide, ZeroCertificateIsSound) {
    Random r(6);
    int certified = 0;
    for (const auto& scale : kScales)
        for (int i = 0; i < 20000; ++i) {
            EdgeCase c = edge_case(r, scale[0], scale[1], i % 2 == 1);
            // Plant exact zeros: copy origin coordinates into the vertices, zero direction
            // components.
            for (int k = 0; k < 3; ++k) {
                if (r.integer(0, 2) == 0) c.a.e[k] = c.o[k];
                if (r.integer(0, 2) == 0) c.b.e[k] = c.o[k];
                if (r.integer(0, 2) == 0) c.d.e[k] = 0.0f;
            }
            if (!finite(c.b) || (c.d[0] == 0.0f && c.d[1] == 0.0f && c.d[2] == 0.0f)) continue;
            if (!detail::certainly_zero(c.d, c.a - c.o, c.b - c.o)) continue;
            ++certified;
            ASSERT_EQ(exact_E(c.o, c.d, c.a, c.b), 0) << "scale 2^" << scale[0] << " case " << i;
        }
    EXPECT_GT(certified, 1000);
    // A ray in the plane y = 0 against an edge in it; a ray along -y onto a vertex.
    EXPECT_TRUE(
        detail::certainly_zero({1.0f, 0.0f, 0.25f}, Vec3{1, 0, 2} - Vec3{-5, 0, 1}, Vec3{3, 0, -1} - Vec3{-5, 0, 1}));
    EXPECT_TRUE(detail::certainly_zero({0.0f, -1.0f, -0.0f}, Vec3{2, 0, 3} - Vec3{2, 2.5f, 3},
                                       Vec3{3, 0, 3} - Vec3{2, 2.5f, 3}));
}

// The vertex certificate is sound: whenever on_line holds, v − o is exactly parallel to
// d (so both edges at v have E = 0 exactly). It holds on rays aimed at grid vertices and
// on axis rays from origins far enough to absorb the vertex's along-axis coordinate;
// rays aimed at rounded points of random lines (whose rounded products can agree where
// the exact ones do not) and aims one ulp off probe its exactness checks.
TEST(EdgeSide, VertexCertificateIsSound) {
    Random r(11);
    int aimed = 0, aimed_certified = 0, far_axis = 0, far_axis_certified = 0, random_certified = 0;
    const auto half = [&] { return static_cast<float>(r.integer(-64, 64)) * 0.5f; };
    for (int i = 0; i < 80000; ++i) {
        const int kind = i % 4;
        Vec3 o, d, v;
        if (kind <= 1) {  // a grid ray through o + k·d, or an ulp beside it
            o = {half(), half(), half()};
            d = {half(), half(), half()};
            if (d[0] == 0.0f && d[1] == 0.0f && d[2] == 0.0f) d.e[0] = 1.0f;
            const float k = static_cast<float>(r.integer(1, 8));
            for (int a = 0; a < 3; ++a) v.e[a] = o[a] + k * d[a];
            if (kind == 1) {
                const int a = r.integer(0, 2);
                v.e[a] = std::nextafter(v[a], std::numeric_limits<float>::infinity());
            }
            aimed += kind == 0;
        } else if (kind == 2) {  // a random line, aimed at a rounded point of it
            o = r.vec(-10, 10);
            d = r.vec(-10, 10);
            if (d[0] == 0.0f && d[1] == 0.0f && d[2] == 0.0f) d.e[0] = 1.0f;
            const float k = r.value(-4, 4);
            for (int a = 0; a < 3; ++a) v.e[a] = o[a] + k * d[a];
        } else {  // along an axis from 2^60..2^120 away, or an ulp beside the vertex
            const int axis = r.integer(0, 2);
            d = {0.0f, 0.0f, 0.0f};
            d.e[axis] = r.integer(0, 1) ? 1.0f : -1.0f;
            v = {half(), half(), half()};
            o = v;
            o.e[axis] = std::ldexp(-d[axis], r.integer(60, 120));
            const bool beside = r.integer(0, 1) == 1;
            if (beside) o.e[(axis + 1) % 3] = std::nextafter(o[(axis + 1) % 3], 100.0f);
            far_axis += !beside;
        }
        if (!finite(v)) continue;
        const bool on = detail::on_line(d, v, o);
        if (on) {
            Q A[3];
            for (int a = 0; a < 3; ++a) A[a] = q(v[a]) - q(o[a]);
            for (int a = 0; a < 3; ++a) {
                const int b = (a + 1) % 3;
                ASSERT_EQ(A[a] * q(d[b]), A[b] * q(d[a])) << "case " << i << " (kind " << kind << ")";
            }
            const Vec3 w = r.vec(-10, 10);
            ASSERT_EQ(exact_E(o, d, v, w), 0) << "case " << i;
        }
        aimed_certified += kind == 0 && on;
        far_axis_certified += kind == 3 && on;
        random_certified += kind == 2 && on;
    }
    std::printf("on_line: %d of %d grid aims, %d of %d far axis rays, %d random aims certified\n", aimed_certified,
                aimed, far_axis_certified, far_axis, random_certified);
    EXPECT_GT(aimed_certified, aimed * 9 / 10);
    EXPECT_EQ(far_axis_certified, far_axis);
}

// Soundness: whenever the filter is certain, its sign is the exact sign of E. The test
// also prints how close the float error came to the bound (the worst ratio seen).
struct FilterRun {
    int certain = 0, wrong = 0, total = 0;
    int unit_random = 0, unit_random_certain = 0;  // random inputs of magnitude about 1
    double worst_ratio = 0.0;
};

template <class Filter>
FilterRun run_filter(std::uint32_t seed) {
    Random r(seed);
    FilterRun run;
    for (const auto& scale : kScales)
        for (int i = 0; i < 20000; ++i) {
            const EdgeCase c = edge_case(r, scale[0], scale[1], i % 2 == 1);
            if (!finite(c.b)) continue;
            const TrianglePrecomputed p(Ray{c.o, c.d, 0.0f, 1.0f});
            const auto shear = [&p](const Vec3& v) { return detail::shear(v, p.org, p.kx, p.ky, p.kz, p.sx, p.sy); };
            const detail::ShearedVertex a = shear(c.a), b = shear(c.b);
            const detail::FilteredSide f = detail::filtered_side<Filter>(a, b);
            ++run.total;
            const bool unit_random = scale[0] == -3 && i % 2 == 0;
            run.unit_random += unit_random;
            run.unit_random_certain += unit_random && f.certain;
            if (!f.certain) continue;
            ++run.certain;
            // U = E / |d_kz| exactly (the shear's sign convention).
            const Q e = exact_E(c.o, c.d, c.a, c.b) / abs(q(c.d[p.kz]));
            if (sign(e) != (f.value > 0.0f ? 1 : -1)) ++run.wrong;
            const double bound =
                Filter::first_order * (static_cast<double>(a.size) * b.scale + static_cast<double>(b.size) * a.scale) +
                Filter::second_order * static_cast<double>(a.scale) * b.scale + 0x1p-126;
            run.worst_ratio = std::max(run.worst_ratio, (abs(q(f.value) - e) / q(bound)).convert_to<double>());
        }
    return run;
}

TEST(EdgeSide, FilterIsSound) {
    const FilterRun run = run_filter<ProvenEdgeFilter>(4);
    std::printf("filter: %d of %d cases certain, worst |error| / bound = %.3g\n", run.certain, run.total,
                run.worst_ratio);
    EXPECT_EQ(run.wrong, 0);
    EXPECT_LE(run.worst_ratio, 1.0);
    // The filter decides almost all random inputs of ordinary magnitude.
    EXPECT_GT(run.unit_random_certain, run.unit_random * 99 / 100)
        << run.unit_random_certain << " of " << run.unit_random;
}

// Teeth: a filter whose bound is too small is caught by the same inputs. The bound is
// not tight (worst ratio above), so it takes a factor well below the proven one to see a
// wrong sign; the constants themselves are checked against the proof below.
template <int Shift>
struct ScaledEdgeFilter {
    static constexpr float first_order = ProvenEdgeFilter::first_order / (1 << Shift);
    static constexpr float second_order = ProvenEdgeFilter::second_order / (1 << Shift);
};

TEST(EdgeSide, TooSmallBoundIsCaught) {
    const FilterRun run = run_filter<ScaledEdgeFilter<4>>(4);
    std::printf("filter with a bound / 16: %d wrong signs of %d certain\n", run.wrong, run.certain);
    EXPECT_GT(run.wrong, 0);
}

// The constants' derivation (docs/robustness.md section 7), in exact rationals. With
// c_f = u/(1 − u) + γ(3), the error of a sheared coordinate over its scale:
//   K1 >= (c_f + u/(1 − u)^3)·(1 + u)^7   and   K2 >= 2·c_f²·(1 + u)^10.
TEST(EdgeSide, FilterConstantsCoverTheProof) {
    const Q u = Q(1) / Q(std::ldexp(1.0, 24));
    const auto power = [](Q x, int n) {
        Q r = 1;
        for (int i = 0; i < n; ++i) r *= x;
        return r;
    };
    const Q c_f = u / (1 - u) + 3 * u / (1 - 3 * u);
    const Q k1 = (c_f + u / power(1 - u, 3)) * power(1 + u, 7);
    const Q k2 = 2 * c_f * c_f * power(1 + u, 10);
    EXPECT_GE(q(ProvenEdgeFilter::first_order), k1);
    EXPECT_GE(q(ProvenEdgeFilter::second_order), k2);
    // And they are not loose by more than the stated 2^-16.
    EXPECT_LT(q(ProvenEdgeFilter::first_order), k1 * (1 + Q(1) / 32768));
    EXPECT_LT(q(ProvenEdgeFilter::second_order), k2 * (1 + Q(1) / 32768));
}

// The triangle test's decision is the exact predicate: for the whole line (tmin = -inf,
// tmax = FLT_MAX), a hit iff the line crosses the closed triangle, except where t itself
// is not a finite float. Rays through vertices and edges are planted.
TEST(TriangleTest, DecisionIsExact) {
    Random r(5);
    int hits = 0, exact_paths = 0, total = 0;
    constexpr float kNoMin = -std::numeric_limits<float>::infinity(), kMax = std::numeric_limits<float>::max();
    for (const auto& scale : kScales) {
        if (scale[1] > 100) continue;  // the builder's vertex range
        for (int i = 0; i < 3000; ++i) {
            Triangle t{r.vec(scale[0], scale[1]), r.vec(scale[0], scale[1]), r.vec(scale[0], scale[1])};
            Vec3 o = r.vec(scale[0], scale[1]);
            Vec3 target = t.v0;
            // Aim at a vertex, a point of an edge, or a point inside (rounded).
            const float s = r.unit() * 0.5f + 0.5f, w = r.unit() * 0.5f + 0.5f;
            const int kind = i % 4;
            for (int k = 0; k < 3; ++k) {
                if (kind == 1) target.e[k] = t.v0[k] + s * (t.v1[k] - t.v0[k]);
                if (kind == 2) target.e[k] = t.v1[k] + s * (t.v2[k] - t.v1[k]);
                if (kind == 3) target.e[k] = t.v0[k] * (1 - s) * (1 - w) + t.v1[k] * s * (1 - w) + t.v2[k] * w;
            }
            Vec3 d = target - o;
            if (i % 7 == 0) d.e[i % 3] = 0.0f;  // zero components
            if (!finite(d) || (d[0] == 0.0f && d[1] == 0.0f && d[2] == 0.0f)) continue;
            const Ray ray{o, d, 0.0f, kMax};
            const TriangleHit h = intersect(TrianglePrecomputed(ray), t, kNoMin, kMax);
            const bool crosses = exact_crosses(o, d, t);
            ++total;
            hits += crosses;
            exact_paths += h.exact_path;
            if (h.hit) {
                ASSERT_TRUE(crosses) << "false hit, scale 2^" << scale[0] << " case " << i;
            }
            // A crossing is a hit unless its t is not a finite float (t = ±inf or NaN
            // from overflow is rejected by design).
            if (crosses && !h.hit) {
                const Q w0 = exact_E(o, d, t.v1, t.v2), w1 = exact_E(o, d, t.v2, t.v0), w2 = exact_E(o, d, t.v0, t.v1);
                int k = 0;
                for (int a = 1; a < 3; ++a)
                    if (std::abs(d[a]) > std::abs(d[k])) k = a;
                const Q exact_t =
                    (w0 * (q(t.v0[k]) - q(o[k])) + w1 * (q(t.v1[k]) - q(o[k])) + w2 * (q(t.v2[k]) - q(o[k]))) /
                    ((w0 + w1 + w2) * q(d[k]));
                if (abs(exact_t) < Q(std::ldexp(1.0, 126)))
                    ADD_FAILURE() << "false miss, scale 2^" << scale[0] << " case " << i;
            }
        }
    }
    std::printf("intersect: %d cases, %d crossings, %d took the exact path\n", total, hits, exact_paths);
    EXPECT_GT(hits, total / 4);
}

// A certified crossing's t from the sheared values is a mean of the z coordinates whose
// weights are only as good as the filter's bound: within it, a triangle reaching from
// behind the origin to ahead of it (z of both signs, |z| = 2^149 with d = 2^-149) can
// give an infinite t for a crossing at t = 2^125. Weights moved by one bound here, as the
// proof allows, must still give the exact crossing (sheared_hit's far_crossing).
TEST(TriangleTest, ShearedTWithinTheBoundIsRecomputed) {
    const Triangle tri{{1.0f, 0x1p-10f, 1.0f}, {-1.0f, 0x1p-10f, -1.0f}, {-1.0f, -0x1p-9f, -0x1.fffffap-1f}};
    const Ray ray{{0.0f, 0.0f, 0.0f}, {0.0f, 0.0f, 0x1p-149f}, 0.0f, std::numeric_limits<float>::infinity()};
    const TrianglePrecomputed p(ray);
    const auto shear = [&](Vec3 v) { return detail::shear(v, p.org, p.kx, p.ky, p.kz, p.sx, p.sy); };
    const detail::ShearedVertex a = shear(tri.v0), b = shear(tri.v1), c = shear(tri.v2);
    ASSERT_TRUE(detail::filtered_side<ProvenEdgeFilter>(c, b).certain);
    const Q w0 = exact_E(ray.org, ray.dir, tri.v1, tri.v2), w1 = exact_E(ray.org, ray.dir, tri.v2, tri.v0),
            w2 = exact_E(ray.org, ray.dir, tri.v0, tri.v1);
    const Q exact_t = (w0 * q(tri.v0[2]) + w1 * q(tri.v1[2]) + w2 * q(tri.v2[2])) / ((w0 + w1 + w2) * q(ray.dir[2]));
    ASSERT_LT(exact_t, Q(std::ldexp(1.0, 126)));
    detail::ShearedValues x = detail::sheared_values(a, b, c);
    const double bound = double(ProvenEdgeFilter::first_order) * double(c.size * b.scale + b.size * c.scale);
    const double more = x.u > 0.0 ? bound : -bound;  // more weight on a, the vertex ahead
    x.u += more;
    x.sum += more;
    const double sz = std::ldexp(1.0, 149);
    const double moved_t = (x.u * sz * a.z + x.v * sz * b.z + x.w * sz * c.z) / x.sum;
    ASSERT_GT(std::abs(moved_t), std::ldexp(1.0, 128)) << "the moved weights no longer make the sheared t overflow";
    const TriangleHit h = detail::sheared_hit(p, tri, a, b, c, x, ray.tmin, ray.tmax);
    ASSERT_TRUE(h.hit);
    EXPECT_LE(abs(q(h.t) - exact_t), exact_t / Q(1 << 23));
}

}  // namespace
}  // namespace kdtrav
