// SPDX-License-Identifier: Apache-2.0
// Filtered ray parameters (parameters.hpp; docs/verification.md 2.1, step 5).
#include "parameters.hpp"

#include <cmath>

namespace kdtrav::oracle {

Param Param::at(float t) {
    Param p;
    p.approx_ = p.lo_ = p.hi_ = t;
    p.value_ = t;
    return p;
}

// The difference and the quotient round once each (relative error <= 2·eps·(1 + eps));
// the radius 6·eps·|x| also covers the rounding of x ± radius, as in the slab filter.
// When neither rounds, the enclosure is the point itself: the difference is exact when
// its TwoSum error term is 0, the quotient when q·d − difference, which fma computes
// exactly (the remainder of a division is representable), is 0. On grid scenes most
// crossings are exact, and exact ties across axes (a ray through a cell's edge) are
// then decided without rationals.
Param Param::crossing(const Segment& s, int axis, float value, double bound_scale) {
    Param p;
    p.axis_ = axis;
    p.value_ = value;
    const double v = value, o = -static_cast<double>(s.o[axis]), d = s.d[axis];
    const double diff = v + o, back = diff - v;
    const bool diff_exact = (v - (diff - back)) + (o - back) == 0.0;
    p.approx_ = diff / d;
    const bool exact = diff_exact && std::fma(p.approx_, d, -diff) == 0.0;
    const double r = exact ? 0.0 : bound_scale * 6.0 * 0x1p-53 * std::abs(p.approx_);
    p.lo_ = p.approx_ - r;
    p.hi_ = p.approx_ + r;
    return p;
}

Rational Param::exact(const Segment& s) const {
    if (axis_ < 0) return oracle::exact(value_);
    return (oracle::exact(value_) - oracle::exact(s.o[axis_])) / oracle::exact(s.d[axis_]);
}

int compare(const Param& a, const Param& b, const Segment& s, Arithmetic arithmetic) {
    // t = +inf (an unbounded segment's end) has no rational value; it is above every
    // crossing, which is finite.
    if (std::isinf(a.approx_) || std::isinf(b.approx_)) return a.approx_ < b.approx_ ? -1 : (a.approx_ > b.approx_);
    if (arithmetic == Arithmetic::filtered) {
        if (a.axis_ == b.axis_) {
            // Two floats t, or two crossings of one axis: (va − o) / d against (vb − o) / d
            // is va against vb, reversed when d < 0. Exact, with no arithmetic.
            if (a.value_ == b.value_) return 0;
            const int order = a.value_ < b.value_ ? -1 : 1;
            return a.axis_ < 0 || s.d[a.axis_] > 0.0f ? order : -order;
        }
        if (a.hi_ < b.lo_) return -1;
        if (a.lo_ > b.hi_) return 1;
        if (a.lo_ == a.hi_ && b.lo_ == b.hi_) return 0;  // two exact values, equal
    }
    const Rational x = a.exact(s), y = b.exact(s);
    return x < y ? -1 : (x > y ? 1 : 0);
}

ParamInterval parameter_interval(const Segment& s, const Box& box, Arithmetic arithmetic, double bound_scale) {
    if (box.empty()) return {};
    // As box_parameters: t_stop = +inf is replaced by the first exit, since d != 0 on
    // some axis.
    ParamInterval r{false, Param::at(s.tmin), Param::at(s.t_stop)};
    for (int a = 0; a < 3; ++a) {
        if (s.d[a] == 0.0f) {
            if (s.o[a] < box.lo[a] || s.o[a] > box.hi[a]) return {};
            continue;
        }
        Param enter = Param::crossing(s, a, box.lo[a], bound_scale);
        Param leave = Param::crossing(s, a, box.hi[a], bound_scale);
        if (s.d[a] < 0.0f) std::swap(enter, leave);
        if (compare(enter, r.lo, s, arithmetic) > 0) r.lo = enter;
        if (compare(leave, r.hi, s, arithmetic) < 0) r.hi = leave;
    }
    r.empty = compare(r.lo, r.hi, s, arithmetic) > 0;
    return r;
}

}  // namespace kdtrav::oracle
