// SPDX-License-Identifier: Apache-2.0
#include "clip.hpp"
#include "kdtrav/detail/float_bounds.hpp"

namespace kdtrav::detail {
namespace {

// A clipped polygon in double precision, with the exact bounds of its vertices.
// A triangle clipped by six planes has at most 3 + 6 = 9 vertices.
constexpr int kMaxPolygon = 9;

struct Polygon {
    double p[kMaxPolygon][3];
    double lo[3], hi[3];
    int n = 0;
};

// Sutherland-Hodgman against one half-space {p : sign * (p[axis] - plane) <= 0}, also
// computing the output's bounds. Against a half-space that already holds every vertex it
// would return its input unchanged (every vertex kept, no edge crossing), so
// clipped_bounds() skips those planes, decided from the exact vertex bounds: the result
// is the same bits.
void clip_polygon(const Polygon& in, Polygon& out, int axis, double plane, double sign) {
    double d[kMaxPolygon];
    for (int i = 0; i < in.n; ++i) d[i] = sign * (in.p[i][axis] - plane);
    int m = 0;
    for (int k = 0; k < 3; ++k) {
        out.lo[k] = in.hi[k];  // the output lies inside the input's bounds
        out.hi[k] = in.lo[k];
    }
    auto emit = [&](const double* q) {
        for (int k = 0; k < 3; ++k) {
            out.p[m][k] = q[k];
            out.lo[k] = q[k] < out.lo[k] ? q[k] : out.lo[k];
            out.hi[k] = q[k] > out.hi[k] ? q[k] : out.hi[k];
        }
        ++m;
    };
    for (int i = 0; i < in.n; ++i) {
        const int j = i + 1 == in.n ? 0 : i + 1;
        const double* a = in.p[i];
        const double* b = in.p[j];
        const double da = d[i], db = d[j];
        if (da <= 0.0) emit(a);
        if ((da < 0.0 && db > 0.0) || (da > 0.0 && db < 0.0)) {
            const double s = da / (da - db);
            double q[3];
            for (int k = 0; k < 3; ++k) q[k] = a[k] + (b[k] - a[k]) * s;
            q[axis] = plane;
            emit(q);
        }
    }
    out.n = m;
}

// The largest float <= x and the smallest float >= x (x is finite).
float round_down(double x) {
    float f = static_cast<float>(x);
    return static_cast<double>(f) > x ? step_down(f, 1) : f;
}
float round_up(double x) {
    float f = static_cast<float>(x);
    return static_cast<double>(f) < x ? step_up(f, 1) : f;
}

float max_magnitude(float m, float x) {
    const float a = x < 0.0f ? -x : x;
    return a > m ? a : m;
}

}  // namespace

Box triangle_bounds(const Triangle& t) {
    Box b;
    b.extend(t.v0);
    b.extend(t.v1);
    b.extend(t.v2);
    return b;
}

namespace {

// A triangle as the clipper's starting polygon, with its bounding box and the largest
// magnitude among the box's coordinates: what both children of a split share.
struct PreparedTriangle {
    Polygon polygon;
    Box box;
    float magnitude = 0.0f;

    explicit PreparedTriangle(const Triangle& triangle) : box(triangle_bounds(triangle)) {
        const Vec3 v[3] = {triangle.v0, triangle.v1, triangle.v2};
        for (int i = 0; i < 3; ++i)
            for (int k = 0; k < 3; ++k) polygon.p[i][k] = v[i][k];
        for (int k = 0; k < 3; ++k) {  // the vertices' bounds, exactly
            polygon.lo[k] = box.lo[k];
            polygon.hi[k] = box.hi[k];
            magnitude = max_magnitude(magnitude, box.lo[k]);
            magnitude = max_magnitude(magnitude, box.hi[k]);
        }
        polygon.n = 3;
    }
};

Box clip_prepared(const PreparedTriangle& t, const Box& cell) {
    const Box coarse = intersection(t.box, cell);
    if (coarse.empty()) return coarse;  // exact: bounding boxes do not even touch

    // M bounds every coordinate involved. Each clipping stage computes a point as
    // a + (b - a) * s in double, with an absolute error of a few units of 2^-53 * M; six
    // stages stay far below margin = 2^-40 * M. Clipping against the cell enlarged by
    // the margin therefore keeps every point of the exact (triangle ∩ cell), even one
    // touching the cell in a single point, and the computed bounds widened by the margin
    // contain it. Rounding outward to float and intersecting with the exact float boxes
    // loses nothing. (The maximum of float magnitudes is exact, so it is taken in float.)
    float mf = t.magnitude;
    for (int a = 0; a < 3; ++a) {
        mf = max_magnitude(mf, cell.lo[a]);
        mf = max_magnitude(mf, cell.hi[a]);
    }
    const double margin = static_cast<double>(mf) * 0x1p-40 + 0x1p-140;

    Polygon poly_a, poly_b;
    const Polygon* in = &t.polygon;
    Polygon* out = &poly_a;
    Polygon* spare = &poly_b;
    auto clip = [&](int axis, double plane, double sign) {
        clip_polygon(*in, *out, axis, plane, sign);
        in = out;
        Polygon* next = spare;
        spare = out;
        out = next;
        return in->n > 0;
    };
    // The planes in a fixed order (x low, x high, y low, ...), each skipped where the
    // polygon already lies inside it; most straddlers cross only the new split plane.
    for (int axis = 0; axis < 3; ++axis) {
        const double lo_plane = static_cast<double>(cell.lo[axis]) - margin;
        if (in->lo[axis] < lo_plane && !clip(axis, lo_plane, -1.0)) return Box{};  // provably disjoint
        const double hi_plane = static_cast<double>(cell.hi[axis]) + margin;
        if (in->hi[axis] > hi_plane && !clip(axis, hi_plane, +1.0)) return Box{};
    }

    // Widened, rounded outward and intersected with the coarse box. Where the widened
    // bound already lies beyond the coarse box, the coarse bound is the result without
    // rounding: rounding outward only moves it further.
    Box b;
    for (int k = 0; k < 3; ++k) {
        const double lo = in->lo[k] - margin, hi = in->hi[k] + margin;
        b.lo[k] = lo <= static_cast<double>(coarse.lo[k]) ? coarse.lo[k] : round_down(lo);
        b.hi[k] = hi >= static_cast<double>(coarse.hi[k]) ? coarse.hi[k] : round_up(hi);
    }
    return b;
}

}  // namespace

Box clipped_bounds(const Triangle& triangle, const Box& cell) {
    return clip_prepared(PreparedTriangle(triangle), cell);
}

void clipped_bounds(const Triangle& triangle, const Box& left_cell, const Box& right_cell, Box& left, Box& right) {
    const PreparedTriangle t(triangle);
    left = clip_prepared(t, left_cell);
    right = clip_prepared(t, right_cell);
}

}  // namespace kdtrav::detail
