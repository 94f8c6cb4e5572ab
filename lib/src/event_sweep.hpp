// SPDX-License-Identifier: Apache-2.0
// Primitives for the exact SAH sweep (Wald & Havran 2006, section 4.3): each pending
// node's triangles are three per-axis lists of extent events, sorted once at the root
// and then divided in linear time, with perfect splits. Internal to the library.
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
struct Straddler {
    std::uint32_t triangle;
    Box left, right;
};

class EventSweep {
public:
    EventSweep(MeshSource triangles, const BuildConfig& config, const BuildLimits& limits)
        : tris_(triangles), config_(config), limits_(limits) {}

    void carve(Carver& c);
    void init_root();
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
    void straddler_events(int axis, Side side, std::uint32_t straddlers, Event* out) const;
    void merge_children(const Event* parent, std::uint32_t count, Event* left, const Event* left_fresh,
                        const Event* left_end, Event* right, const Event* right_fresh, const Event* right_end) const;

    MeshSource tris_;
    const BuildConfig& config_;
    BuildLimits limits_;
    // A node's events on axis a are events_[a][base .. base + 2 * count): every triangle
    // has exactly one start and one end event per axis.
    Event* events_[3] = {nullptr, nullptr, nullptr};  // 2 * max_refs each
    Event* scratch_ = nullptr;                        // 4 * N: both children's lists
    EventGroups groups_;                              // the same memory, for find_split
    Straddler* straddlers_ = nullptr;                 // N
    std::uint8_t* side_ = nullptr;                    // N
    std::uint32_t* radix_counts_ = nullptr;           // the root sort's histograms, large N only
};

}  // namespace kdtrav::detail
