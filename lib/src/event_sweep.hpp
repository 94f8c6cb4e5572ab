// SPDX-License-Identifier: Apache-2.0
// Primitives for the exact SAH sweep (Wald & Havran 2006, section 4.3): each pending
// node's triangles are three per-axis lists of extent events, sorted once at the root
// and then divided in linear time, with perfect splits. Internal to the library.
//
// Memory. The output nodes and the events share one pool of 8-byte slots: nodes grow up
// from its start, the pending nodes' event blocks form a stack that grows down from its
// end, and the free gap between them holds whatever one step needs for a moment (the
// sweep's groups, a split's left block and its straddlers; the right child is made in
// place of its parent). Splits and searches that
// would not fit in the gap are refused (the node becomes a leaf), so the pool is a true
// bound, and it can be much smaller than the worst case of every array at once: the
// nodes and the pending events never both reach theirs.
#pragma once
#include <cstdint>
#include <span>

#include "build_driver.hpp"
#include "mesh_source.hpp"

namespace kdtrav::detail {

// An SAH event: a triangle's (clipped) extent starts or ends at pos on one axis.
// Ordering by (pos, packed) is a total order, so sorting is deterministic everywhere.
struct Event {
    float pos;
    std::uint32_t packed;  // (triangle << 1) | is_end

    std::uint32_t triangle() const { return packed >> 1; }
    bool is_end() const { return packed & 1u; }
    friend bool operator<(const Event& a, const Event& b) {
        return a.pos < b.pos || (a.pos == b.pos && a.packed < b.packed);
    }
};

// Runs of events at one position, as the sweep sees them, in three arrays: each run's
// position and the numbers of start and end events up to and including the run.
struct EventGroups {
    float* pos = nullptr;
    std::uint32_t* starts = nullptr;
    std::uint32_t* ends = nullptr;
};

// A straddling triangle's clipped bounds in each child; empty where it does not touch.
// `kept` marks which of its parent events on the axis being dealt a child keeps as they
// are (kKeptLeftLo << is_end, kKeptRightLo << is_end): clipping did not move them.
struct Straddler {
    std::uint32_t triangle;
    Box left, right;
    std::uint8_t kept;
};
inline constexpr std::uint8_t kKeptLeftLo = 1, kKeptRightLo = 4;

class EventSweep {
public:
    EventSweep(MeshSource triangles, const BuildConfig& config, const BuildLimits& limits)
        : tris_(triangles), config_(config), limits_(limits) {}

    void carve(Carver& c, Node*& nodes);
    std::uint32_t init_root();  // the root's block lies at the pool's end
    bool room_to_search(const PendingNode& node, std::uint32_t reserved_nodes) const;
    bool room_to_split(const PendingNode& node, const SplitCandidate& split, std::uint32_t reserved_nodes) const;
    SplitCandidate find_split(const PendingNode& node) const;
    ChildLayout divide(const PendingNode& node, const SplitCandidate& split, const Box& left_cell,
                       const Box& right_cell);
    void write_references(const PendingNode& node, std::uint32_t* out) const;

private:
    enum Side : std::uint8_t { kLeftOnly, kRightOnly, kBoth };

    // How a split divides a node's triangles: those entirely on one side, and the
    // straddlers, of which `left_straddlers` touch the left child and so on.
    struct Division {
        std::uint32_t left_only = 0, right_only = 0, straddlers = 0;
        std::uint32_t left_straddlers = 0, right_straddlers = 0;
    };

    Division classify(const PendingNode& node, const SplitCandidate& split, const Box& left_cell,
                      const Box& right_cell);
    // Where deal() left each child's kept events: they end before these.
    struct Dealt {
        Event* left_end;
        Event* right_end;
    };

    std::uint32_t changed_events(int axis, Side side, std::uint32_t straddlers, Event* out) const;
    EventGroups groups_below(const PendingNode& node) const;
    Dealt deal(Event* parent, std::uint32_t count, Event* left, int axis) const;

    MeshSource tris_;
    const BuildConfig& config_;
    BuildLimits limits_;
    // A node's block is pool_[base .. base + 6 * count): its events on axis a are
    // pool_[base + 2 * count * a ..][0 .. 2 * count), since every triangle has exactly one
    // start and one end event per axis. The output nodes are pool_[0 .. nodes_used).
    Event* pool_ = nullptr;
    std::uint32_t pool_slots_ = 0;
    Straddler* straddlers_ = nullptr;        // in the gap, during divide()
    std::uint8_t* side_ = nullptr;           // N
    std::uint32_t* straddler_of_ = nullptr;  // N: a straddler's index in straddlers_, during divide()
    std::uint32_t* radix_counts_ = nullptr;  // the root sort's histograms, large N only
};

}  // namespace kdtrav::detail
