// SPDX-License-Identifier: Apache-2.0
// Exact arithmetic in double: error-free transformations and Shewchuk's expansions.
//
// J. R. Shewchuk, "Adaptive Precision Floating-Point Arithmetic and Fast Robust Geometric
// Predicates", Discrete Comput. Geom. 18 (1997): an *expansion* is a sum of doubles,
// nonoverlapping and in increasing order of magnitude; its value is exact, and its sign
// is the sign of its largest (last) component. Two-sum (Knuth) and two-product (Dekker,
// with Veltkamp's split) turn one rounded operation into an exact pair (result, error).
//
// Valid under IEEE round-to-nearest, without fused multiply-add (the library is built,
// and must be used, with -ffp-contract=off: a contracted `a * b - p` would make the error
// term of two_product wrong), and without overflow. two_product is exact when the error
// term does not underflow: for |a * b| >= 2^-969 (Shewchuk section 2.6); the triangle
// test's products are at least 2^-447 (three float factors), far above.
#pragma once

namespace kdtrav::detail {

// An exact pair: hi + lo == the exact result, hi == the rounded result.
struct ExactPair {
    double hi, lo;
};

// Knuth's two-sum (Shewchuk Theorem 7): no precondition on the magnitudes.
constexpr ExactPair two_sum(double a, double b) {
    const double s = a + b;
    const double b_virtual = s - a;
    const double a_virtual = s - b_virtual;
    return {s, (a - a_virtual) + (b - b_virtual)};
}

// Veltkamp's split (Shewchuk Theorem 17): a == hi + lo with hi and lo of at most 26
// significant bits each, so that products of halves are exact in double. Needs
// |a| * (2^27 + 1) to be finite: |a| < 2^996.
constexpr ExactPair split(double a) {
    const double c = 134217729.0 * a;  // 2^27 + 1
    const double big = c - a;
    const double hi = c - big;
    return {hi, a - hi};
}

// Dekker's two-product (Shewchuk Theorem 18).
constexpr ExactPair two_product(double a, double b) {
    const double p = a * b;
    const ExactPair as = split(a), bs = split(b);
    const double err1 = p - as.hi * bs.hi;
    const double err2 = err1 - as.lo * bs.hi;
    const double err3 = err2 - as.hi * bs.lo;
    return {p, as.lo * bs.lo - err3};
}

// An expansion of at most N components on the stack (no heap), grown one double at a
// time. add() is Shewchuk's GROW-EXPANSION with zero elimination (Theorem 10): it keeps
// the components nonoverlapping and increasing, and the length grows by at most one per
// addend, so N addends always fit.
template <int N>
class Expansion {
public:
    constexpr void add(double b) {
        if (b == 0.0) return;
        double q = b;
        int kept = 0;
        for (int i = 0; i < length_; ++i) {
            // In place: e_[i] is read before e_[kept] (kept <= i) is written.
            const ExactPair s = two_sum(q, e_[i]);
            q = s.hi;
            if (s.lo != 0.0) e_[kept++] = s.lo;
        }
        if (q != 0.0) e_[kept++] = q;
        length_ = kept;
    }

    // The exact sign: that of the largest component (all components are nonzero).
    constexpr int sign() const {
        if (length_ == 0) return 0;
        return e_[length_ - 1] > 0.0 ? 1 : -1;
    }

    // An approximation of the value, with relative error a few units of 2^-53: the
    // components summed from the smallest (Shewchuk's ESTIMATE).
    constexpr double estimate() const {
        double s = 0.0;
        for (int i = 0; i < length_; ++i) s += e_[i];
        return s;
    }

    constexpr int length() const { return length_; }

private:
    double e_[N];  // e_[0, length_) are set; the rest is never read
    int length_ = 0;
};

}  // namespace kdtrav::detail
