// SPDX-License-Identifier: Apache-2.0
// Carving typed arrays out of caller memory. Internal to the library.
#pragma once
#include <cstddef>
#include <cstdint>
#include <span>

namespace kdtrav::detail {

// A bump allocator over a caller span. Measuring and carving use the same code path:
// a Carver over an empty span just adds up sizes, so required_bytes() can never disagree
// with what build() takes.
class Carver {
public:
    explicit Carver(std::span<std::byte> memory) : memory_(memory) {}

    // The count is 64-bit, like the offset, so that no size is truncated on a 32-bit target.
    template <class T>
    T* take(std::uint64_t count) {
        offset_ = (offset_ + alignof(T) - 1) / alignof(T) * alignof(T);
        const std::uint64_t start = offset_;
        offset_ += static_cast<std::uint64_t>(count) * sizeof(T);
        if (offset_ > memory_.size()) return nullptr;
        return reinterpret_cast<T*>(memory_.data() + start);
    }
    // 64-bit, so that measuring a huge build on a 32-bit target cannot wrap around.
    std::uint64_t used() const { return offset_; }
    bool fits() const { return offset_ <= memory_.size(); }

private:
    std::span<std::byte> memory_;
    std::uint64_t offset_ = 0;
};

// Aligns an arena's start to 8 bytes, the strictest alignment the builder needs.
inline std::span<std::byte> align8(std::span<std::byte> arena) {
    const auto address = reinterpret_cast<std::uintptr_t>(arena.data());
    const std::size_t skip = (8 - address % 8) % 8;
    return skip <= arena.size() ? arena.subspan(skip) : std::span<std::byte>{};
}

}  // namespace kdtrav::detail
