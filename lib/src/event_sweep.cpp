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

namespace {

// The pool, in 8-byte slots, for n triangles. It must hold the root's block (6n) with,
// below it, the root sort's buffer (2n) and the root search's groups (3n + 2); the rest
// is room for splits and, later, for the nodes beside the pending blocks. The root's
// split is the peak on the standard meshes (bunny, dragon, default scene: 9.3 to 9.9
// slots per triangle), and nothing of theirs is refused; fifteen slots (120 bytes) let
// a root split through whose straddlers are up to about half of the triangles.
// 15 * 2^28 + 64 < 2^32, so every slot index fits the 32-bit bases.
constexpr std::uint64_t kPoolSlotsPerTriangle = 15;
constexpr std::uint64_t pool_slots(std::uint64_t n) { return kPoolSlotsPerTriangle * n + 64; }
static_assert(pool_slots(std::uint64_t{1} << 28) < (std::uint64_t{1} << 32));

// The sweep's three group arrays (2c + 1 entries of 4 bytes each) of a node of c triangles.
constexpr std::uint64_t group_capacity(std::uint64_t c) { return 2 * c + 1; }
constexpr std::uint64_t group_slots(std::uint64_t c) { return (3 * 4 * group_capacity(c) + 7) / 8; }

constexpr std::uint64_t straddler_slots(std::uint64_t s) { return (sizeof(Straddler) * s + 7) / 8; }

// A plane that cuts off empty space (one closed child touches no triangle) leaves every
// triangle to the other child, wholly inside it: nothing is clipped, and that child's
// events are the parent's, in the same order.
bool cuts_off_empty_space(const SplitCandidate& split) { return split.left_count == 0 || split.right_count == 0; }

// Slots below a block that a split of it takes at most, from the closed-cell counts
// (which bound the counts after clipping): the left child's block, one axis of the right
// child's fresh events and, below them, the straddlers, the triangles counted on both sides.
// None where the split cuts off empty space: the parent's block becomes the child's.
std::uint64_t split_slots(const PendingNode& node, const SplitCandidate& split) {
    if (cuts_off_empty_space(split)) return 0;
    const std::uint64_t straddlers = std::uint64_t{split.left_count} + split.right_count - node.count;
    return 6 * std::uint64_t{split.left_count} + 2 * straddlers + straddler_slots(straddlers);
}

// Merges the sorted events [begin, middle) with the sorted events `fresh` into
// [begin, begin + (middle - begin) + fresh_count), from the back, so in place.
void merge_backwards(Event* begin, Event* middle, const Event* fresh, std::uint32_t fresh_count) {
    Event* out = middle + fresh_count;
    const Event* f = fresh + fresh_count;
    while (f > fresh) {
        const bool take_old = middle > begin && f[-1] < middle[-1];
        *--out = take_old ? *--middle : *--f;
    }
}

}  // namespace

void EventSweep::carve(Carver& c, Node*& nodes) {
    static_assert(sizeof(Node) == sizeof(Event) && alignof(Node) <= alignof(Event));
    static_assert(sizeof(float) == 4 && sizeof(Event) == 8 && alignof(Straddler) <= alignof(Event));
    const std::uint64_t slots = pool_slots(limits_.triangles);
    pool_ = c.take<Event>(slots);
    pool_slots_ = static_cast<std::uint32_t>(slots);
    nodes = reinterpret_cast<Node*>(pool_);  // null when only measuring
    side_ = c.take<std::uint8_t>(limits_.triangles);
    straddler_of_ = c.take<std::uint32_t>(limits_.triangles);
    const bool radix = limits_.triangles >= kRadixMinTriangles;
    radix_counts_ = c.take<std::uint32_t>(radix ? std::size_t{kRadixPasses} * kRadixBuckets : 0);
}

std::uint32_t EventSweep::init_root() {
    const std::uint32_t n = limits_.triangles;
    const std::uint32_t base = pool_slots_ - 6 * n;
    Event* const events[3] = {pool_ + base, pool_ + base + 2 * n, pool_ + base + 4 * n};
    for (std::uint32_t t = 0; t < n; ++t) {
        const Box b = triangle_bounds(tris_[t]);
        for (int a = 0; a < 3; ++a) {
            events[a][2 * t] = {b.lo[a], t << 1};
            events[a][2 * t + 1] = {b.hi[a], (t << 1) | 1u};
        }
    }
    for (Event* e : events) {
        if (n >= kRadixMinTriangles)
            radix_sort_by_position(e, pool_ + base - 2 * n, 2 * n, radix_counts_);
        else
            std::sort(e, e + 2 * n);
    }
    return base;
}

bool EventSweep::room_to_search(const PendingNode& node, std::uint32_t reserved_nodes) const {
    return std::uint64_t{reserved_nodes} + group_slots(node.count) <= node.base;
}

bool EventSweep::room_to_split(const PendingNode& node, const SplitCandidate& split,
                               std::uint32_t reserved_nodes) const {
    return std::uint64_t{reserved_nodes} + split_slots(node, split) <= node.base;
}

// The groups lie just below the node's block.
EventGroups EventSweep::groups_below(const PendingNode& node) const {
    EventGroups g;
    g.pos = reinterpret_cast<float*>(pool_ + node.base - group_slots(node.count));
    g.starts = reinterpret_cast<std::uint32_t*>(g.pos + group_capacity(node.count));
    g.ends = g.starts + group_capacity(node.count);
    return g;
}

SplitCandidate EventSweep::find_split(const PendingNode& node) const {
    SplitCandidate best;
    const double inv_area = 1.0 / node.cell.surface_area();
    const EventGroups groups = groups_below(node);
    for (int a = 0; a < 3; ++a) {
        // A flat axis has no plane strictly inside the cell.
        if (!(node.cell.lo[a] < node.cell.hi[a])) continue;
        const SahEvaluator sah(config_, node.cell, a, inv_area);
        sweep_axis(pool_ + node.base + 2 * node.count * a, 2 * node.count, node.cell, a, sah, groups, best);
    }
    return best;
}

void EventSweep::write_references(const PendingNode& node, std::uint32_t* out) const {
    const Event* events = pool_ + node.base;  // axis 0
    for (std::uint32_t i = 0; i < 2 * node.count; ++i)
        if (!events[i].is_end()) *out++ = events[i].triangle();
}

// The left child's block is built in the gap just below the parent's block and the
// right child's lists in place of the parent's, one axis at a time; then both move up so
// that the right child's block ends where the parent's did and the left child's (built
// next, the stack's top) lies just below it. On each axis, a child's list is the parent's
// events of the triangles entirely on its side and those of straddlers that clipping left
// as they were, in their sorted order, merged with the freshly sorted events that
// clipping changed. Dealing packs the left child's kept events at the start of its list
// and the right child's at the start of the parent's (a child holds at most as many
// triangles as its parent); then each child's fresh events, sorted below the left block,
// are merged in from the back.
ChildLayout EventSweep::divide(const PendingNode& node, const SplitCandidate& split, const Box& left_cell,
                               const Box& right_cell) {
    // The stack's layout without moving an event: the empty child's block is empty and
    // lies at the parent's block's end (right child) or start (left child).
    if (split.left_count == 0) return {0, node.count, node.base, node.base};
    if (split.right_count == 0) return {node.count, 0, node.base, node.base + 6 * node.count};
    straddlers_ = reinterpret_cast<Straddler*>(pool_ + node.base - split_slots(node, split));
    const Division d = classify(node, split, left_cell, right_cell);
    const std::uint32_t right_events = 2 * (d.right_only + d.right_straddlers);
    const std::uint32_t left_events = 2 * (d.left_only + d.left_straddlers);
    Event* const parent = pool_ + node.base;
    Event* const left_block = parent - 3 * left_events;
    Event* const fresh = left_block - 2 * d.straddlers;  // either child's, one at a time
    for (int a = 0; a < 3; ++a) {
        Event* const left_begin = left_block + left_events * a;
        Event* const list = parent + 2 * node.count * a;
        const Dealt dealt = deal(list, 2 * node.count, left_begin, a);
        const std::uint32_t left_fresh = changed_events(a, kLeftOnly, d.straddlers, fresh);
        sort_events(fresh, fresh + left_fresh);
        merge_backwards(left_begin, dealt.left_end, fresh, left_fresh);
        const std::uint32_t right_fresh = changed_events(a, kRightOnly, d.straddlers, fresh);
        sort_events(fresh, fresh + right_fresh);
        merge_backwards(list, dealt.right_end, fresh, right_fresh);
    }
    // The right lists move up (each to no lower than it lies, and the last first, so none
    // overwrites one still to move), then the left block to just below them.
    Event* const end = parent + 6 * node.count;
    for (int a = 2; a >= 0; --a)
        std::memmove(end - right_events * (3 - a), parent + 2 * node.count * a, sizeof(Event) * right_events);
    Event* const right_block = end - 3 * right_events;
    std::memmove(right_block - 3 * left_events, left_block, sizeof(Event) * 3 * left_events);
    const auto right_base = static_cast<std::uint32_t>(right_block - pool_);
    return {left_events / 2, right_events / 2, right_base - 3 * left_events, right_base};
}

// Deals the parent's events on one axis: those of left-only triangles to `left`, those of
// right-only triangles packed at the start of `parent` (which writes no further than it
// has read), and a straddler's to each child whose clipped bounds kept it (the same
// position, bit for bit), noting which it kept. The side of an event varies
// unpredictably, so for the one-sided triangles it selects the output pointer (a
// conditional move) instead of a branch; only a straddler's event, which is rare, takes
// a branch.
EventSweep::Dealt EventSweep::deal(Event* parent, std::uint32_t count, Event* left, int axis) const {
    Event* right = parent;
    for (std::uint32_t i = 0; i < count; ++i) {
        const Event e = parent[i];
        const std::uint8_t side = side_[e.triangle()];
        if (side == kBoth) {
            Straddler& s = straddlers_[straddler_of_[e.triangle()]];
            const std::uint8_t end = e.is_end() ? 1 : 0;
            if (!s.left.empty() && same_bits(end ? s.left.hi[axis] : s.left.lo[axis], e.pos)) {
                *left++ = e;
                s.kept |= kKeptLeftLo << end;
            }
            if (!s.right.empty() && same_bits(end ? s.right.hi[axis] : s.right.lo[axis], e.pos)) {
                *right++ = e;
                s.kept |= kKeptRightLo << end;
            }
            continue;
        }
        const bool to_left = side == kLeftOnly;
        *(to_left ? left : right) = e;
        left += to_left;
        right += !to_left;
    }
    return {left, right};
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
    const Event* events = pool_ + node.base + 2 * node.count * split.axis;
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
    // caller's array), then their clipping. The split's counts say how many there are,
    // so the search stops at the last one's start.
    const std::uint32_t straddlers = split.left_count + split.right_count - node.count;
    for (const Event* e = events; e < after && d.straddlers < straddlers; ++e) {
        const std::uint32_t t = e->triangle();
        if (e->is_end() || side_[t] != kBoth) continue;
        prefetch(tris_.address(t));
        straddler_of_[t] = d.straddlers;
        straddlers_[d.straddlers].triangle = t;
        straddlers_[d.straddlers++].kept = 0;
    }
    for (std::uint32_t i = 0; i < d.straddlers; ++i) {
        Straddler& s = straddlers_[i];
        clipped_bounds(tris_[s.triangle], left_cell, right_cell, s.left, s.right);
        d.left_straddlers += !s.left.empty();
        d.right_straddlers += !s.right.empty();
    }
    return d;
}

// The events on one axis of the straddlers' clipped bounds in one child that deal() did
// not keep, unsorted; returns how many. The right child's come last on each axis, so
// they clear the kept marks for the next.
std::uint32_t EventSweep::changed_events(int axis, Side side, std::uint32_t straddlers, Event* out) const {
    const Event* const first = out;
    const std::uint8_t lo_kept = side == kLeftOnly ? kKeptLeftLo : kKeptRightLo;
    for (std::uint32_t s = 0; s < straddlers; ++s) {
        Straddler& st = straddlers_[s];
        const Box& b = side == kLeftOnly ? st.left : st.right;
        if (!b.empty()) {
            if (!(st.kept & lo_kept)) *out++ = {b.lo[axis], st.triangle << 1};
            if (!(st.kept & (lo_kept << 1))) *out++ = {b.hi[axis], (st.triangle << 1) | 1u};
        }
        if (side == kRightOnly) st.kept = 0;
    }
    return static_cast<std::uint32_t>(out - first);
}

}  // namespace kdtrav::detail
