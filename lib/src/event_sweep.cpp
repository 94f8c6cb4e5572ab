// SPDX-License-Identifier: Apache-2.0
#include "event_sweep.hpp"

#include <algorithm>
#include <bit>
#include <cstring>
#include <limits>

#include "clip.hpp"
#include "kdtrav/detail/float_bounds.hpp"
#include "kdtrav/detail/inline.hpp"

namespace kdtrav::detail {
namespace {

// Folds sorted events into runs of equal position: run g's position is its first
// event's (-0 and +0 compare equal, and the first one's bits are what the sweep has
// always used), its counts are those of starts and ends up to the run's end.
// Branch-free: each event writes its run's counts and the next event's position as the
// next run's position, and only an event that ends a run moves on to the next run; the
// last write to a run's position is made by the last event of the run before.
// Writes up to count + 1 entries; returns the number of runs.
std::uint32_t group_events(const Event* events, std::uint32_t count, const EventGroups& groups) {
    if (count == 0) return 0;
    float* const pos = groups.pos;
    std::uint32_t* const starts = groups.starts;
    std::uint32_t* const ends = groups.ends;
    std::uint32_t g = 0, ended = 0;
    pos[0] = events[0].pos;
    for (std::uint32_t i = 0; i + 1 < count; ++i) {
        ended += events[i].packed & 1u;
        starts[g] = i + 1 - ended;
        ends[g] = ended;
        pos[g + 1] = events[i + 1].pos;
        g += events[i].pos < events[i + 1].pos;  // sorted: unequal means less
    }
    ended += events[count - 1].packed & 1u;
    starts[g] = count - ended;
    ends[g] = ended;
    return g + 1;
}

// step_up(x, 1) and step_down(x, 1) for finite x, on the bits (-0 counts as +0, as
// there: the float above -0 is the smallest subnormal, the one above -denorm_min is +0).
constexpr float next_up(float x) {
    const std::uint32_t b = std::bit_cast<std::uint32_t>(x);
    const std::uint32_t up = (b >> 31) ? (b <= 0x80000001u ? (b == 0x80000000u ? 1u : 0u) : b - 1) : b + 1;
    return std::bit_cast<float>(up);
}
constexpr float next_down(float x) {
    const std::uint32_t b = std::bit_cast<std::uint32_t>(x);
    const std::uint32_t down = (b >> 31) ? b + 1 : (b == 0 ? 0x80000001u : b - 1);
    return std::bit_cast<float>(down);
}
constexpr bool same_bits(float a, float b) {
    return std::bit_cast<std::uint32_t>(a) == std::bit_cast<std::uint32_t>(b);
}
constexpr bool steps_agree(float x) {
    return same_bits(next_up(x), step_up(x, 1)) && same_bits(next_down(x), step_down(x, 1));
}
static_assert(steps_agree(0.0f) && steps_agree(-0.0f) && steps_agree(0x1p-149f) && steps_agree(-0x1p-149f) &&
              steps_agree(0x1p-148f) && steps_agree(-0x1p-148f) && steps_agree(1.0f) && steps_agree(-1.0f) &&
              steps_agree(std::numeric_limits<float>::max()) && steps_agree(-std::numeric_limits<float>::max()) &&
              steps_agree(std::numeric_limits<float>::min()) && steps_agree(-std::numeric_limits<float>::min()));

// The root's event lists are sorted by a least-significant-digit radix sort over the
// positions' order-preserving integer keys (11 + 11 + 10 bits). The lists start in
// increasing `packed` order and the sort is stable, so the result is the (pos, packed)
// order: the same array std::sort gives, since that order is total.
constexpr std::uint32_t kRadixMinTriangles = 2048;
constexpr std::uint32_t kRadixBuckets = 2048;
constexpr int kRadixPasses = 3;

// -0 and +0 get the same key, as they compare equal.
std::uint32_t sort_key(float pos) { return static_cast<std::uint32_t>(ordered_bits(pos) + 0x80000000ll); }

void radix_sort_by_position(Event* data, Event* buffer, std::uint32_t count, std::uint32_t* counts) {
    std::fill(counts, counts + kRadixPasses * kRadixBuckets, 0u);
    for (std::uint32_t i = 0; i < count; ++i) {
        const std::uint32_t k = sort_key(data[i].pos);
        ++counts[k & 2047u];
        ++counts[kRadixBuckets + ((k >> 11) & 2047u)];
        ++counts[2 * kRadixBuckets + (k >> 22)];
    }
    Event* from = data;
    Event* to = buffer;
    for (int pass = 0; pass < kRadixPasses; ++pass) {
        const int shift = 11 * pass;
        std::uint32_t* c = counts + pass * kRadixBuckets;
        const std::uint32_t first = (sort_key(from[0].pos) >> shift) & 2047u;
        if (c[first] == count) continue;  // one digit everywhere: the pass would copy
        std::uint32_t sum = 0;
        for (std::uint32_t b = 0; b < kRadixBuckets; ++b) {
            const std::uint32_t here = c[b];
            c[b] = sum;
            sum += here;
        }
        for (std::uint32_t i = 0; i < count; ++i) to[c[(sort_key(from[i].pos) >> shift) & 2047u]++] = from[i];
        Event* t = from;
        from = to;
        to = t;
    }
    if (from != data) std::memcpy(data, from, sizeof(Event) * count);
}

// (a < b) for events, without branches.
bool event_less(const Event& a, const Event& b) { return (a.pos < b.pos) | ((a.pos == b.pos) & (a.packed < b.packed)); }

// Best split along one axis by a sweep over its sorted events. Under the closed-cell
// rule a plane at q has on its left every triangle whose extent starts at or before q,
// and on its right every one whose extent ends at or after q: a triangle touching the
// plane counts on both sides.
//
// A plane exactly at an event position p therefore duplicates every triangle touching
// it (all triangles sharing a vertex there). The planes one ulp below and above p, where
// they fall strictly between p and its neighbouring event positions, separate those
// triangles instead, at an area cost of one ulp: they dominate p, and since the SAH is
// linear in q between events, the ends of each gap are the only candidates needed.
// p itself is evaluated only where no float lies between p and a neighbour.
//
// The sweep runs in two passes, so that neither has a branch that depends on the data:
// the first folds runs of equal positions into groups without branching, the second
// evaluates each group's candidates, whose branches nearly always go the same way.
void sweep_axis(const Event* events, std::uint32_t count, const Box& cell, int axis, const SahEvaluator& sah,
                const EventGroups& groups, SplitCandidate& best) {
    const std::uint32_t group_count = group_events(events, count, groups);
    const std::uint32_t n = count / 2;
    auto consider = [&](float q, std::uint32_t left, std::uint32_t right) {
        if (!inside_open_slab(cell, axis, q)) return;
        const double cost = sah.cost(q, left, right);
        if (best.axis < 0 || cost < best.cost) best = {axis, q, cost, left, right};
    };
    // Between two neighbouring positions p < p' the counts are constant, so the two ends
    // step_up(p) and step_down(p') of the gap share them, and the SAH, linear in q,
    // prefers the right end when fewer triangles lie left (L < R) and the left end when
    // L > R. Where the gap is wide enough for rounding to keep that order (see
    // SahEvaluator::dominance_gap), the dominated end is skipped: it could not be the
    // first candidate of least cost, so the result is the same bits. The right end is
    // skipped only when the left one is a candidate (inside the cell), and vice versa.
    const double wide = sah.dominance_gap(n);
    std::uint32_t starts_before = 0, ends_before = 0;
    bool gap_below = true;  // nothing lies below the first position
    bool skip_below = false;
    for (std::uint32_t g = 0; g < group_count; ++g) {
        const float pos = groups.pos[g];
        const std::uint32_t starts_after = groups.starts[g], ends_after = groups.ends[g];
        const bool last = g + 1 == group_count;
        const float next = last ? std::numeric_limits<float>::infinity() : groups.pos[g + 1];
        const float above = next_up(pos);
        // A float lies between pos and next exactly when step_up(pos) < next, which is
        // also the next group's gap below (previous < step_down(next)).
        const bool gap_above = above < next;
        bool skip_above = false, skip_next_below = false;
        if (gap_above && !last) {
            const std::uint32_t left = starts_after, right = n - ends_after;
            const float next_below = next_down(next);
            if (next_below == above) {
                skip_next_below = true;  // one plane in the gap: the same cost twice
            } else if (left != right && static_cast<double>(next_below) - static_cast<double>(above) > wide) {
                if (left < right)
                    skip_above = inside_open_slab(cell, axis, next_below);
                else
                    skip_next_below = inside_open_slab(cell, axis, above);
            }
        }
        if (gap_below && !skip_below) consider(next_down(pos), starts_before, n - ends_before);
        if (gap_above && !skip_above) consider(above, starts_after, n - ends_after);
        if (!gap_below || !gap_above) consider(pos, starts_after, n - ends_before);
        starts_before = starts_after;
        ends_before = ends_after;
        gap_below = gap_above;
        skip_below = skip_next_below;
    }
}

// Sorts a few events by insertion, std::sort beyond that: most fresh lists hold a
// handful of events, for which std::sort's set-up costs more than the sorting.
void sort_events(Event* first, Event* last) {
    if (last - first > 16) return std::sort(first, last);
    for (Event* i = first + (first != last); i < last; ++i) {
        const Event e = *i;
        Event* j = i;
        for (; j > first && e < j[-1]; --j) *j = j[-1];
        *j = e;
    }
}

}  // namespace

void EventSweep::carve(Carver& c) {
    for (auto& e : events_) e = c.take<Event>(2ull * limits_.max_refs);
    // Scratch holds both children's events (4N) in divide() and the sweep's three group
    // arrays (2n + 1 entries of 4 bytes each) in find_split(), never both at once.
    const std::uint64_t group_capacity = 2ull * limits_.triangles + 1;
    const std::uint64_t for_groups = (3 * 4 * group_capacity + sizeof(Event) - 1) / sizeof(Event);
    scratch_ = c.take<Event>(std::max<std::uint64_t>(4ull * limits_.triangles, for_groups));
    static_assert(sizeof(float) == 4 && sizeof(Event) == 8);
    if (scratch_ != nullptr) {  // null when only measuring
        groups_.pos = reinterpret_cast<float*>(scratch_);
        groups_.starts = reinterpret_cast<std::uint32_t*>(groups_.pos + group_capacity);
        groups_.ends = groups_.starts + group_capacity;
    }
    straddlers_ = c.take<Straddler>(limits_.triangles);
    side_ = c.take<std::uint8_t>(limits_.triangles);
    const bool radix = limits_.triangles >= kRadixMinTriangles;
    radix_counts_ = c.take<std::uint32_t>(radix ? std::size_t{kRadixPasses} * kRadixBuckets : 0);
}

void EventSweep::init_root() {
    for (std::uint32_t t = 0; t < limits_.triangles; ++t) {
        const Box b = triangle_bounds(tris_[t]);
        for (int a = 0; a < 3; ++a) {
            events_[a][2 * t] = {b.lo[a], t << 1};
            events_[a][2 * t + 1] = {b.hi[a], (t << 1) | 1u};
        }
    }
    const std::uint32_t count = 2 * limits_.triangles;
    for (auto* e : events_) {
        if (limits_.triangles >= kRadixMinTriangles)
            radix_sort_by_position(e, scratch_, count, radix_counts_);
        else
            std::sort(e, e + count);
    }
}

SplitCandidate EventSweep::find_split(const PendingNode& node) const {
    SplitCandidate best;
    const double inv_area = 1.0 / node.cell.surface_area();
    for (int a = 0; a < 3; ++a) {
        // A flat axis has no plane strictly inside the cell.
        if (!(node.cell.lo[a] < node.cell.hi[a])) continue;
        const SahEvaluator sah(config_, node.cell, a, inv_area);
        sweep_axis(events_[a] + node.base, 2 * node.count, node.cell, a, sah, groups_, best);
    }
    return best;
}

void EventSweep::write_references(const PendingNode& node, std::uint32_t* out) const {
    const Event* events = events_[0] + node.base;
    for (std::uint32_t i = 0; i < 2 * node.count; ++i)
        if (!events[i].is_end()) *out++ = events[i].triangle();
}

// Both children's lists are built in scratch, then copied over the parent's events: the
// right child's first (it is built last), the left child's on top. Each child's list is
// the parent's events of the triangles entirely on its side, in their sorted order,
// merged with the freshly sorted events of the straddlers clipped to the child. The
// fresh events are sorted at the end of the child's range in scratch and merged forwards
// in place: the merge writes at most as far as it has read, since the parent's events it
// still has to write fill exactly the gap before the unread fresh events.
ChildLayout EventSweep::divide(const PendingNode& node, const SplitCandidate& split, const Box& left_cell,
                               const Box& right_cell) {
    const Division d = classify(node, split, left_cell, right_cell);
    const std::uint32_t right_events = 2 * (d.right_only + d.right_straddlers);
    const std::uint32_t left_events = 2 * (d.left_only + d.left_straddlers);
    Event* const right_begin = scratch_;
    Event* const right_end = scratch_ + right_events;
    Event* const left_begin = right_end;
    Event* const left_end = left_begin + left_events;
    for (int a = 0; a < 3; ++a) {
        Event* const right_fresh = right_end - 2 * d.right_straddlers;
        Event* const left_fresh = left_end - 2 * d.left_straddlers;
        straddler_events(a, kRightOnly, d.straddlers, right_fresh);
        straddler_events(a, kLeftOnly, d.straddlers, left_fresh);
        sort_events(right_fresh, right_end);
        sort_events(left_fresh, left_end);
        merge_children(events_[a] + node.base, 2 * node.count, left_begin, left_fresh, left_end, right_begin,
                       right_fresh, right_end);
        std::memcpy(events_[a] + node.base, scratch_, sizeof(Event) * (right_events + left_events));
    }
    return {left_events / 2, right_events / 2, node.base + right_events, node.base};
}

// Deals the parent's events to the children and merges in the fresh ones. The side of
// an event varies unpredictably, so it selects the output pointer (a conditional move)
// instead of a branch; straddlers' parent events are written to a slot never advanced
// past. A branch is taken only where a fresh event comes first, which is rare.
void EventSweep::merge_children(const Event* parent, std::uint32_t count, Event* left, const Event* left_fresh,
                                const Event* left_end, Event* right, const Event* right_fresh,
                                const Event* right_end) const {
    // Above every event: positions are finite.
    constexpr Event kNone{std::numeric_limits<float>::infinity(), 0xFFFFFFFFu};
    Event left_next = left_fresh < left_end ? *left_fresh : kNone;
    Event right_next = right_fresh < right_end ? *right_fresh : kNone;
    Event discard;
    for (std::uint32_t i = 0; i < count; ++i) {
        const Event e = parent[i];
        const std::uint8_t side = side_[e.triangle()];
        const bool to_left = side == kLeftOnly, to_right = side == kRightOnly;
        // Nearly always e lies below the next fresh event of its side; only otherwise
        // (or for a straddler's event, whose side has no list here) look closer.
        const float next = to_left ? left_next.pos : right_next.pos;
        if (!(e.pos < next)) {
            if (to_left && event_less(left_next, e)) {
                while (left_fresh < left_end && *left_fresh < e) *left++ = *left_fresh++;
                left_next = left_fresh < left_end ? *left_fresh : kNone;
            } else if (to_right && event_less(right_next, e)) {
                while (right_fresh < right_end && *right_fresh < e) *right++ = *right_fresh++;
                right_next = right_fresh < right_end ? *right_fresh : kNone;
            }
        }
        Event* out = to_left ? left : (to_right ? right : &discard);
        *out = e;
        left += to_left;
        right += to_right;
    }
    // What is left of the fresh events already lies where it belongs.
}

// Marks each triangle of the node left-only, right-only or straddling, and clips the
// straddlers to both child cells. The split axis's events fall into three runs: before
// the plane, at it and after it; each run is marked without branches, in an order that
// lets later marks overwrite earlier ones:
//   after:  every event marks its triangle right-only (a straddler's end, too: fixed next);
//   before: a start marks both, an end (whose start came first) left-only;
//   at:     every event marks both (an end here belongs to a triangle that started at or
//           before the plane).
// A triangle still marked both is a straddler; its start lies before or at the plane.
EventSweep::Division EventSweep::classify(const PendingNode& node, const SplitCandidate& split, const Box& left_cell,
                                          const Box& right_cell) {
    const Event* events = events_[split.axis] + node.base;
    const std::uint32_t count = 2 * node.count;
    const float pos = split.pos;
    const Event* at = std::partition_point(events, events + count, [pos](const Event& e) { return e.pos < pos; });
    const Event* after = std::partition_point(at, events + count, [pos](const Event& e) { return e.pos <= pos; });
    const Event* end = events + count;
    Division d;
    for (const Event* e = after; e < end; ++e) {
        side_[e->triangle()] = kRightOnly;
        d.right_only += 1u - (e->packed & 1u);
    }
    for (const Event* e = events; e < at; ++e) {
        const std::uint32_t is_end = e->packed & 1u;
        side_[e->triangle()] = is_end ? kLeftOnly : kBoth;
        d.left_only += is_end;
    }
    for (const Event* e = at; e < after; ++e) side_[e->triangle()] = kBoth;
    // The straddlers first, with their triangles prefetched (they lie anywhere in the
    // caller's array), then their clipping.
    for (const Event* e = events; e < after; ++e) {
        const std::uint32_t t = e->triangle();
        if (e->is_end() || side_[t] != kBoth) continue;
        prefetch(tris_.address(t));
        straddlers_[d.straddlers++].triangle = t;
    }
    for (std::uint32_t i = 0; i < d.straddlers; ++i) {
        Straddler& s = straddlers_[i];
        clipped_bounds(tris_[s.triangle], left_cell, right_cell, s.left, s.right);
        d.left_straddlers += !s.left.empty();
        d.right_straddlers += !s.right.empty();
    }
    return d;
}

// The events on one axis of the straddlers' clipped bounds in one child, unsorted.
void EventSweep::straddler_events(int axis, Side side, std::uint32_t straddlers, Event* out) const {
    for (std::uint32_t s = 0; s < straddlers; ++s) {
        const Straddler& st = straddlers_[s];
        const Box& b = side == kLeftOnly ? st.left : st.right;
        if (b.empty()) continue;
        *out++ = {b.lo[axis], st.triangle << 1};
        *out++ = {b.hi[axis], (st.triangle << 1) | 1u};
    }
}

}  // namespace kdtrav::detail
