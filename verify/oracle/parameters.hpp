// SPDX-License-Identifier: Apache-2.0
// Filtered ray parameters for SC's coverage sweep (docs/verification.md, section 2.1,
// step 5). A parameter is known by its source, a float t or the crossing of the ray's
// line with the plane x[axis] = value, and carries a double approximation enclosed with
// a proven radius. Comparisons decide by the source when they can (two crossings of one
// axis compare as their planes; adjacent cells meet on the same plane, so the common
// case "this cell starts where that one ends" is an exact tie decided with no
// arithmetic), then by the enclosures, and only then in rationals.
#pragma once
#include "oracle.hpp"

namespace kdtrav::oracle {

class Param {
public:
    static Param at(float t);
    // (value − s.o[axis]) / s.d[axis]; s.d[axis] != 0.
    static Param crossing(const Segment& s, int axis, float value, double bound_scale = 1.0);

    Rational exact(const Segment& s) const;

    // -1, 0, +1 as a <=> b exactly. The segment is the one both parameters belong to.
    friend int compare(const Param& a, const Param& b, const Segment& s, Arithmetic arithmetic);

    double approx() const { return approx_; }

private:
    double approx_ = 0, lo_ = 0, hi_ = 0;  // lo_ <= exact <= hi_
    int axis_ = -1;                        // -1: the float t = value_
    float value_ = 0;
};

int compare(const Param& a, const Param& b, const Segment& s, Arithmetic arithmetic);

// box_parameters with filtered end points: the parameters t in [tmin, t_stop] with
// o + t·d in the closed box.
struct ParamInterval {
    bool empty = true;
    Param lo, hi;
};
ParamInterval parameter_interval(const Segment& s, const Box& box, Arithmetic arithmetic = Arithmetic::filtered,
                                 double bound_scale = 1.0);

}  // namespace kdtrav::oracle
