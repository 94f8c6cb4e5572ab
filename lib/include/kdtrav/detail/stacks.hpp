// SPDX-License-Identifier: Apache-2.0
// The stacks of pending far children, all with one interface (the PendingStack concept
// of contracts.hpp), so the traversal loops are written once for each of them:
//
// - FixedStack<E, C>: a plain stack of C entries on the call stack. Variants that use one
//   refuse, in prepare(), any tree deeper than C, so push never overflows on a validated
//   tree (its pending entries are far children of distinct ancestors).
// - CircularStack<E, N>: the short stack of Horn, Sugerman, Houston and Hanrahan,
//   "Interactive k-D Tree GPU Raytracing", I3D 2007, section 4.2: N entries in a ring; a
//   push onto a full stack overwrites the bottom (oldest, shallowest) entry and remembers
//   that something was dropped, so the traversal knows a restart is due when the stack
//   runs empty. With N == 1 it is the single slot that kd-restart and kd-push-down
//   (sequential, pushdown) keep during one descent.
// - SpillingStack<E, N, Large>: Novak's stack spilling ("Stack spilling for kd-tree
//   traversal", 2009; survey section 5.4, Fig. 8): the same ring, but the bottom entry
//   moves to a second, large stack instead of being dropped, and pops fall through to the
//   large stack when the ring is empty. With Large >= tree depth nothing is ever dropped.
//
// The interface (PendingStack, below): push(entry, observer) (which reports the depth, and
// spills, to the observer), pop(), empty(), size(), clear(), dropped(); capacity, can_drop.
#pragma once
#include <concepts>
#include <cstdint>

#include "kdtrav/observer.hpp"

namespace kdtrav::detail {

// A node together with the part [t0, t1] of the ray's parameter interval that lies
// (conservatively) in its cell: what the recursive traversal keeps on its stack.
struct NodeInterval {
    std::uint32_t node;
    float t0, t1;
};
static_assert(sizeof(NodeInterval) == 12, "three 4-byte values");

// The interface all three share.
template <class S>
concept PendingStack = requires(S& stack, const S& read, const typename S::value_type& entry, NullObserver& observer) {
    { S::capacity } -> std::convertible_to<std::uint32_t>;
    { S::can_drop } -> std::convertible_to<bool>;
    stack.push(entry, observer);  // reports the depth (and spills) to the observer
    { stack.pop() } -> std::same_as<typename S::value_type>;
    { read.empty() } -> std::same_as<bool>;
    { read.size() } -> std::same_as<std::uint32_t>;
    { read.dropped() } -> std::same_as<bool>;  // whether an entry was lost since clear()
    stack.clear();
};

template <class Entry, std::uint32_t Capacity>
class FixedStack {
public:
    using value_type = Entry;
    static constexpr std::uint32_t capacity = Capacity;
    static constexpr bool can_drop = false;

    template <class Observer>
    constexpr void push(const Entry& e, Observer& observer) {
        items_[size_++] = e;
        observer.stack_depth(size_);
    }
    constexpr Entry pop() { return items_[--size_]; }
    constexpr bool empty() const { return size_ == 0; }
    constexpr std::uint32_t size() const { return size_; }
    constexpr void clear() { size_ = 0; }
    static constexpr bool dropped() { return false; }

private:
    Entry items_[Capacity];
    std::uint32_t size_ = 0;
};

// The ring both bounded stacks keep their newest N entries in. When full, top_ indexes
// the bottom (oldest) entry, which the next push overwrites; bottom() reads it first.
template <class Entry, std::uint32_t N>
class Ring {
    static_assert(N >= 1, "a short stack holds at least one entry");

public:
    constexpr bool full() const { return size_ == N; }
    constexpr const Entry& bottom() const { return items_[top_]; }  // only when full()
    constexpr void push(const Entry& e) {
        items_[top_] = e;
        top_ = top_ + 1 == N ? 0 : top_ + 1;
        if (size_ < N) ++size_;
    }
    constexpr Entry pop() {
        top_ = top_ == 0 ? N - 1 : top_ - 1;
        --size_;
        return items_[top_];
    }
    constexpr bool empty() const { return size_ == 0; }
    constexpr std::uint32_t size() const { return size_; }
    constexpr void clear() { size_ = 0; }

private:
    Entry items_[N];
    std::uint32_t top_ = 0;  // slot the next push writes
    std::uint32_t size_ = 0;
};

template <class Entry, std::uint32_t N>
class CircularStack {
public:
    using value_type = Entry;
    static constexpr std::uint32_t capacity = N;
    static constexpr bool can_drop = true;

    template <class Observer>
    constexpr void push(const Entry& e, Observer& observer) {
        if (ring_.full()) dropped_ = true;
        ring_.push(e);
        observer.stack_depth(ring_.size());
    }
    constexpr Entry pop() { return ring_.pop(); }
    constexpr bool empty() const { return ring_.empty(); }
    constexpr std::uint32_t size() const { return ring_.size(); }
    // Whether an entry was overwritten since the last clear(): then entries the traversal
    // still needs may exist that no stack holds, and an empty stack means "restart".
    constexpr bool dropped() const { return dropped_; }
    constexpr void clear() {
        ring_.clear();
        dropped_ = false;
    }

private:
    Ring<Entry, N> ring_;
    bool dropped_ = false;
};

template <class Entry, std::uint32_t N, std::uint32_t Large>
class SpillingStack {
public:
    using value_type = Entry;
    static constexpr std::uint32_t capacity = N + Large;
    static constexpr bool can_drop = false;

    template <class Observer>
    constexpr void push(const Entry& e, Observer& observer) {
        if (ring_.full()) {
            // Spill the bottom entry, the oldest one. Spilled entries arrive in push
            // order, so the large stack stays in LIFO order too.
            NullObserver quiet;  // the depth is reported below, for both parts at once
            large_.push(ring_.bottom(), quiet);
            observer.spill();
        }
        ring_.push(e);
        observer.stack_depth(size());
    }
    // Underflow of the short part falls through to the large stack (Fig. 8b).
    constexpr Entry pop() { return ring_.empty() ? large_.pop() : ring_.pop(); }
    constexpr bool empty() const { return ring_.empty() && large_.empty(); }
    constexpr std::uint32_t size() const { return ring_.size() + large_.size(); }
    static constexpr bool dropped() { return false; }  // nothing is ever lost
    constexpr void clear() {
        ring_.clear();
        large_.clear();
    }

private:
    Ring<Entry, N> ring_;
    FixedStack<Entry, Large> large_;
};

static_assert(PendingStack<FixedStack<NodeInterval, 4>> && PendingStack<CircularStack<NodeInterval, 4>> &&
              PendingStack<SpillingStack<NodeInterval, 2, 4>>);

}  // namespace kdtrav::detail
