// SPDX-License-Identifier: Apache-2.0
// Primitives for the binned SAH (Hunt, Mark & Stoll 2006; min-max bins of Shevtsov,
// Soupikov & Kapustin 2007): each pending node's triangles are a list of (triangle,
// clipped bounds) records; planes are evaluated only at bin boundaries, so no list is
// ever sorted. Small nodes get fewer bins (bins_for). Internal to the library.
#pragma once
#include <cstdint>
#include <span>

#include "build_driver.hpp"
#include "mesh_source.hpp"

namespace kdtrav::detail {

inline constexpr std::uint32_t kMaxBins = 256;

struct BoxedTriangle {
    std::uint32_t triangle;
    Box bounds;  // the triangle clipped to the node's cell
};

class BinnedSah {
public:
    BinnedSah(MeshSource triangles, const BuildConfig& config, const BuildLimits& limits);

    void carve(Carver& c, Node*& nodes);
    std::uint32_t init_root();  // the root's list starts at 0
    // The lists and the nodes have arrays of their own, sized for the worst case.
    bool room_to_search(const PendingNode&, std::uint32_t) const { return true; }
    bool room_to_split(const PendingNode&, const SplitCandidate&, std::uint32_t) const { return true; }
    SplitCandidate find_split(const PendingNode& node) const;
    ChildLayout divide(const PendingNode& node, const SplitCandidate& split, const Box& left_cell,
                       const Box& right_cell);
    void write_references(const PendingNode& node, std::uint32_t* out) const;

private:
    std::uint32_t bins_for(std::uint32_t n) const;
    void bin_node(const PendingNode& node, SplitCandidate& best) const;

    MeshSource tris_;
    const BuildConfig& config_;
    BuildLimits limits_;
    std::uint32_t bins_;
    BoxedTriangle* records_ = nullptr;  // max_refs: the pending nodes' lists, stacked
    BoxedTriangle* scratch_ = nullptr;  // 2 * N: both children's lists
    std::uint32_t* counts_ = nullptr;   // 3 axes * 2 * bins: extents starting / ending per bin
    float* sah_ = nullptr;              // 3 * kMaxBins: one axis's counts and costs per boundary
};

}  // namespace kdtrav::detail
