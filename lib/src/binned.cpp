// SPDX-License-Identifier: Apache-2.0
#include "binned.hpp"

#include <algorithm>

#include "clip.hpp"

namespace kdtrav::detail {

BinnedSah::BinnedSah(MeshSource triangles, const BuildConfig& config, const BuildLimits& limits)
    : tris_(triangles), config_(config), limits_(limits) {
    const std::uint32_t b = config.bins < 2 ? 2 : config.bins;
    bins_ = b > kMaxBins ? kMaxBins : b;
}

void BinnedSah::carve(Carver& c, Node*& nodes) {
    nodes = c.take<Node>(limits_.max_nodes);
    records_ = c.take<BoxedTriangle>(limits_.max_refs);
    scratch_ = c.take<BoxedTriangle>(2ull * limits_.triangles);
    counts_ = c.take<std::uint32_t>(3ull * 2 * kMaxBins);
    sah_ = c.take<float>(3ull * kMaxBins);
}

// Bins for a node of n triangles: the configured number, but no more than 2n + bins / 4.
// The n extents have at most 2n distinct ends per axis, so further bins only place
// planes more finely in empty space, which costs every small node (most nodes are
// small) as much as a large one. The bins / 4 keep some of that finer placement, whose
// worth grows with the configured number.
std::uint32_t BinnedSah::bins_for(std::uint32_t n) const {
    const std::uint64_t cap = 2ull * n + bins_ / 4;
    return cap < bins_ ? static_cast<std::uint32_t>(cap < 2 ? 2 : cap) : bins_;
}

std::uint32_t BinnedSah::init_root() {
    for (std::uint32_t t = 0; t < limits_.triangles; ++t) records_[t] = {t, triangle_bounds(tris_[t])};
    return 0;
}

SplitCandidate BinnedSah::find_split(const PendingNode& node) const {
    SplitCandidate best;
    bin_node(node, best);
    if (best.axis < 0) return best;
    // Bin counts are approximate (bin indices are rounded); the budget check needs the
    // exact closed-cell counts of the chosen plane.
    best.left_count = best.right_count = 0;
    const BoxedTriangle* r = records_ + node.base;
    for (std::uint32_t i = 0; i < node.count; ++i) {
        best.left_count += r[i].bounds.lo[best.axis] <= best.pos;
        best.right_count += r[i].bounds.hi[best.axis] >= best.pos;
    }
    return best;
}

// Min-max binning: count where extents start and end on each axis, in one pass over
// the records for all three axes, then evaluate the SAH at each interior bin boundary
// from prefix sums. The boundary positions are rounded floats, which only moves a
// candidate plane; the counts used for the decision are recomputed exactly in
// find_split.
void BinnedSah::bin_node(const PendingNode& node, SplitCandidate& best) const {
    const std::uint32_t bins = bins_for(node.count);
    float lo[3], scale[3];
    std::uint32_t* starts[3];
    std::uint32_t* ends[3];
    for (int a = 0; a < 3; ++a) {
        lo[a] = node.cell.lo[a];
        const float extent = node.cell.extent(a);
        // A flat axis gets no planes; its (meaningless) bins are filled all the same.
        scale[a] = extent > 0.0f ? static_cast<float>(bins) / extent : 0.0f;
        starts[a] = counts_ + 2 * a * bins;
        ends[a] = starts[a] + bins;
    }
    std::fill(counts_, counts_ + 6 * bins, 0u);
    // Clamped in float, before the conversion, so that any value (NaN from an
    // overflowing scale included) gives a bin.
    const auto last = static_cast<float>(bins - 1);
    auto bin_of = [&](int a, float x) {
        float f = (x - lo[a]) * scale[a];
        f = f > 0.0f ? f : 0.0f;
        f = f < last ? f : last;
        return static_cast<std::uint32_t>(static_cast<int>(f));
    };
    const BoxedTriangle* r = records_ + node.base;
    for (std::uint32_t i = 0; i < node.count; ++i)
        for (int a = 0; a < 3; ++a) {
            ++starts[a][bin_of(a, r[i].bounds.lo[a])];
            ++ends[a][bin_of(a, r[i].bounds.hi[a])];
        }
    // The SAH relative to the node's area, in float (the bins make it approximate
    // anyway, and float loops vectorize; IEEE float is the same on every target): with
    // t = (q - lo) / extent the children's relative areas are alpha + gamma t and
    // alpha + gamma (1 - t), all in [0, 1], so nothing overflows whatever the scale.
    // Costs of all boundaries first, in a loop without branches, then the first least.
    const double inv_area = 1.0 / node.cell.surface_area();
    const float traversal = config_.traversal_cost, intersection = config_.intersection_cost;
    const float empty_bonus = config_.empty_bonus;
    const float inv_bins = 1.0f / static_cast<float>(bins);
    float* const left_of = sah_;              // [k]: extents starting below boundary k
    float* const right_of = sah_ + kMaxBins;  // [k]: extents ending above it
    float* const cost = sah_ + 2 * kMaxBins;
    float best_cost = 0.0f;
    for (int a = 0; a < 3; ++a) {
        const float extent = node.cell.extent(a);
        if (!(extent > 0.0f)) continue;
        const int b = (a + 1) % 3, c = (a + 2) % 3;
        const double eb = node.cell.extent(b), ec = node.cell.extent(c);
        const auto alpha = static_cast<float>(2.0 * eb * ec * inv_area);
        const auto gamma = static_cast<float>(2.0 * (eb + ec) * static_cast<double>(extent) * inv_area);
        std::int32_t left = 0, right = static_cast<std::int32_t>(node.count);  // n < 2^28
        for (std::uint32_t k = 1; k < bins; ++k) {
            left += static_cast<std::int32_t>(starts[a][k - 1]);
            right -= static_cast<std::int32_t>(ends[a][k - 1]);
            left_of[k] = static_cast<float>(left);
            right_of[k] = static_cast<float>(right);
        }
        const float bonus_step = empty_bonus - 1.0f;
        const int bin_count = static_cast<int>(bins);
        for (int k = 1; k < bin_count; ++k) {
            const float t = static_cast<float>(k) * inv_bins;
            const float l = left_of[k], r = right_of[k];
            const float full = traversal + intersection * (l * (alpha + gamma * t) + r * (alpha + gamma * (1.0f - t)));
            const float empty = static_cast<float>(static_cast<int>((l == 0.0f) | (r == 0.0f)));
            cost[k] = full * (1.0f + bonus_step * empty);
        }
        auto take = [&](int k) {
            const float pos = lo[a] + extent * (static_cast<float>(k) / static_cast<float>(bins));
            if (!inside_open_slab(node.cell, a, pos)) return false;
            best_cost = cost[k];
            best = {a, pos, cost[k], static_cast<std::uint32_t>(left_of[k]), static_cast<std::uint32_t>(right_of[k])};
            return true;
        };
        int least = 1;
        float least_cost = cost[1];
        for (int k = 2; k < bin_count; ++k) {
            const bool less = cost[k] < least_cost;
            least_cost = less ? cost[k] : least_cost;
            least = less ? k : least;
        }
        if (best.axis >= 0 && !(least_cost < best_cost)) continue;  // nothing better on this axis
        if (take(least)) continue;
        // The least plane rounded onto the cell's face: the first least among the others.
        for (int k = 1; k < bin_count; ++k)
            if (best.axis < 0 || cost[k] < best_cost) take(k);
    }
}

// Right-side records are written forwards from the start of scratch and left-side ones
// backwards from its end (n records can produce at most 2n), then both are copied over
// the parent's list: right child first, left child on top.
ChildLayout BinnedSah::divide(const PendingNode& node, const SplitCandidate& split, const Box& left_cell,
                              const Box& right_cell) {
    const int a = split.axis;
    BoxedTriangle* right = scratch_;
    BoxedTriangle* left_end = scratch_ + 2ull * node.count;
    BoxedTriangle* left = left_end;
    const BoxedTriangle* r = records_ + node.base;
    for (std::uint32_t i = 0; i < node.count; ++i) {
        const BoxedTriangle& rec = r[i];
        if (rec.bounds.hi[a] < split.pos) {
            *--left = rec;
        } else if (rec.bounds.lo[a] > split.pos) {
            *right++ = rec;
        } else {
            const Triangle tri = tris_[rec.triangle];
            // Clipped to the child's cell, then kept inside the record's bounds, which hold
            // (triangle ∩ parent cell) ⊇ (triangle ∩ child cell). Clipping to the cell
            // alone crosses fewer planes than clipping to its intersection with the
            // record's bounds, where the triangle sticks out of the bounds on every axis
            // an earlier clip narrowed.
            Box in_left, in_right;
            clipped_bounds(tri, left_cell, right_cell, in_left, in_right);
            in_left = intersection(in_left, rec.bounds);
            in_right = intersection(in_right, rec.bounds);
            if (!in_left.empty()) *--left = {rec.triangle, in_left};
            if (!in_right.empty()) *right++ = {rec.triangle, in_right};
        }
    }
    const auto right_count = static_cast<std::uint32_t>(right - scratch_);
    const auto left_count = static_cast<std::uint32_t>(left_end - left);
    BoxedTriangle* out = records_ + node.base;
    std::copy(scratch_, right, out);
    std::copy(left, left_end, out + right_count);
    return {left_count, right_count, node.base + right_count, node.base};
}

void BinnedSah::write_references(const PendingNode& node, std::uint32_t* out) const {
    const BoxedTriangle* r = records_ + node.base;
    for (std::uint32_t i = 0; i < node.count; ++i) out[i] = r[i].triangle;
}

}  // namespace kdtrav::detail
