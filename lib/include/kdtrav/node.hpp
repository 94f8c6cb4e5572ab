// SPDX-License-Identifier: Apache-2.0
// The 8-byte kd-tree node (Wald, Slusallek, Benthin, Wagner 2001; survey section 6.1,
// Fig. 9b). docs/format.md documents the bit layout.
//
//   inner: word0 = split position (float bits), word1 = (right_child << 2) | axis
//   leaf:  word0 = first reference index,       word1 = (reference_count << 2) | 3
//
// The left child of an inner node is implicit: it is stored right after its parent.
// Indices, not pointers, keep a tree position-independent (it can live in flash), and
// because right_child > own index every descent moves forward in memory, which is what
// lets validate_tree() prove termination.
#pragma once
#include <bit>
#include <cstdint>

namespace kdtrav {

inline constexpr std::uint32_t kLeafAxisCode = 3;
inline constexpr std::uint32_t kMaxNodes = 1u << 30;                 // right_child has 30 bits
inline constexpr std::uint32_t kMaxLeafReferences = (1u << 30) - 1;  // count has 30 bits

class Node {
public:
    constexpr Node() = default;

    static constexpr Node inner(int axis, float split, std::uint32_t right_child) {
        return Node(std::bit_cast<std::uint32_t>(split), (right_child << 2) | static_cast<std::uint32_t>(axis));
    }
    static constexpr Node leaf(std::uint32_t first_reference, std::uint32_t reference_count) {
        return Node(first_reference, (reference_count << 2) | kLeafAxisCode);
    }
    // Raw words, for images and fuzzers that build trees from bytes.
    static constexpr Node from_words(std::uint32_t word0, std::uint32_t word1) { return Node(word0, word1); }

    constexpr bool is_leaf() const { return (word1_ & 3u) == kLeafAxisCode; }
    constexpr int axis() const { return static_cast<int>(word1_ & 3u); }
    constexpr float split() const { return std::bit_cast<float>(word0_); }
    constexpr std::uint32_t right_child() const { return word1_ >> 2; }
    constexpr std::uint32_t first_reference() const { return word0_; }
    constexpr std::uint32_t reference_count() const { return word1_ >> 2; }

    constexpr std::uint32_t word0() const { return word0_; }
    constexpr std::uint32_t word1() const { return word1_; }

private:
    constexpr Node(std::uint32_t w0, std::uint32_t w1) : word0_(w0), word1_(w1) {}
    std::uint32_t word0_ = 0;
    std::uint32_t word1_ = kLeafAxisCode;
};

static_assert(sizeof(Node) == 8, "the node format is 8 bytes (docs/format.md)");

}  // namespace kdtrav
