// SPDX-License-Identifier: Apache-2.0
// The surface area heuristic, shared by every split method. Internal to the library.
#pragma once
#include <cstdint>
#include <limits>

#include "kdtrav/box.hpp"
#include "kdtrav/build.hpp"

namespace kdtrav::detail {

// A chosen plane with the triangle counts of its children before clipping. The counts
// are exact under the closed-cell rule (left: extent starts at or before pos, right:
// extent ends at or after pos), so they bound the children's counts after clipping.
struct SplitCandidate {
    int axis = -1;
    float pos = 0.0f;
    double cost = 0.0;
    std::uint32_t left_count = 0, right_count = 0;
};

// SAH cost of splitting `cell` on `axis` at `pos` (Wald & Havran 2006, eq. 3, with the
// empty-space bonus lambda). Areas are relative to the parent and computed in double,
// since float products of extents near 1e30 would overflow.
class SahEvaluator {
public:
    SahEvaluator(const BuildConfig& config, const Box& cell, int axis)
        : SahEvaluator(config, cell, axis, 1.0 / cell.surface_area()) {}

    // With 1 / cell.surface_area() computed once for the node's three axes.
    SahEvaluator(const BuildConfig& config, const Box& cell, int axis, double inv_area)
        : traversal_(config.traversal_cost),
          intersection_(config.intersection_cost),
          empty_bonus_(config.empty_bonus),
          lo_(cell.lo[axis]),
          hi_(cell.hi[axis]),
          inv_area_(inv_area) {
        const int b = (axis + 1) % 3, c = (axis + 2) % 3;
        const double eb = cell.extent(b), ec = cell.extent(c);
        cap_ = eb * ec;
        rim_ = eb + ec;
    }

    // Two planes q1 < q2 with the same counts (L, R), L != R, of a node of n triangles:
    // if q2 - q1 > dominance_gap(n), the computed costs are ordered as the exact ones,
    // strictly: cost(q1) > cost(q2) for L < R and cost(q1) < cost(q2) for L > R. The
    // sweep then evaluates only the cheaper end of a gap between events.
    //
    // Why. Take cap, rim, inv_area, lo and hi as the exact constants of
    // F(q) = lambda (T + I inv (A_L(q) L + A_R(q) R)); the computed cost() is F with every
    // operation rounded. All terms are non-negative, so each rounding adds a relative
    // error of at most u = 2^-53: A_L and A_R carry 3u, their products with the counts 4u,
    // the sum 5u, the products with I and inv 7u, the sum with T >= 0 and the product
    // with lambda > 0 make it 9u, so |cost - F| <= 11u F < 2^-49 F. The exact difference
    // is |F(q2) - F(q1)| = 2 lambda I inv rim (q2 - q1) |L - R|, at least
    // 2 lambda I inv rim (q2 - q1), while F(q1) + F(q2) <= 2 lambda (T + 4 I inv (cap + rim (hi - lo)) n)
    // since A_L, A_R <= 2 (cap + rim (hi - lo)) and L + R <= 2n. The costs keep their
    // order if the difference exceeds 2^-49 (F(q1) + F(q2)), which holds when
    // q2 - q1 > 2^-49 (T / (I inv rim) + 4 n (cap / rim + hi - lo)). The bound returned is
    // 2^5 times that, which covers the rounding of this expression and of q2 - q1.
    // Infinite (never skip) unless T >= 0, I > 0, lambda > 0 and rim > 0.
    double dominance_gap(std::uint32_t n) const {
        if (!(traversal_ >= 0.0 && intersection_ > 0.0 && empty_bonus_ > 0.0 && rim_ > 0.0))
            return std::numeric_limits<double>::infinity();
        const double g = (traversal_ / (intersection_ * inv_area_) + 4.0 * n * cap_) / rim_ + 4.0 * n * (hi_ - lo_);
        return g * 0x1p-44;
    }

    double cost(float pos, std::uint32_t left_count, std::uint32_t right_count) const {
        const double area_left = 2.0 * (cap_ + (static_cast<double>(pos) - lo_) * rim_);
        const double area_right = 2.0 * (cap_ + (hi_ - static_cast<double>(pos)) * rim_);
        double cost = traversal_ + intersection_ * (area_left * left_count + area_right * right_count) * inv_area_;
        if (left_count == 0 || right_count == 0) cost *= empty_bonus_;
        return cost;
    }

private:
    double traversal_, intersection_, empty_bonus_;
    double lo_, hi_, cap_ = 0.0, rim_ = 0.0, inv_area_ = 0.0;
};

// Planes on a cell's faces make no progress (one child would be the whole cell).
inline bool inside_open_slab(const Box& cell, int axis, float pos) {
    return cell.lo[axis] < pos && pos < cell.hi[axis];
}

}  // namespace kdtrav::detail
