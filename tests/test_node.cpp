// SPDX-License-Identifier: Apache-2.0
// The 8-byte node (docs/format.md): every field survives packing bit for bit, at
// the limits of its bit width.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>

#include "kdtrav/node.hpp"

namespace kdtrav {

namespace {

static_assert(sizeof(Node) == 8);
static_assert(alignof(Node) <= 8);
static_assert(std::is_trivially_copyable_v<Node>);
static_assert(std::is_standard_layout_v<Node>);
// The accessors are usable at compile time (an image can be checked in a static_assert).
static_assert(Node::inner(2, 1.5f, 7).right_child() == 7);
static_assert(Node::inner(2, 1.5f, 7).axis() == 2);
static_assert(Node::leaf(3, 4).reference_count() == 4);
static_assert(Node::leaf(3, 4).is_leaf());
static_assert(kMaxNodes == (1u << 30));
static_assert(kMaxLeafReferences == (1u << 30) - 1);

std::uint32_t bits(float x) { return std::bit_cast<std::uint32_t>(x); }

// Split positions whose bits must survive: signed zeros, subnormals, the extremes.
const float kSplits[] = {
    0.0f,
    -0.0f,
    1.0f,
    -1.0f,
    1.5f,
    -3.25f,
    0.1f,
    std::numeric_limits<float>::denorm_min(),  // 2^-149
    -std::numeric_limits<float>::denorm_min(),
    std::bit_cast<float>(0x007FFFFFu),  // largest subnormal
    std::bit_cast<float>(0x807FFFFFu),
    std::bit_cast<float>(0x00012345u),  // a subnormal with a mixed pattern
    std::numeric_limits<float>::min(),  // smallest normal
    -std::numeric_limits<float>::min(),
    std::numeric_limits<float>::max(),
    -std::numeric_limits<float>::max(),
    0x1p100f,
    -0x1p100f,
};

const std::uint32_t kRightChildren[] = {1, 2, 3, 1000, 123456789, (1u << 29), (1u << 30) - 2, (1u << 30) - 1};

TEST(Node, InnerRoundTripsAxisSplitAndRightChild) {
    for (int axis = 0; axis < 3; ++axis)
        for (float split : kSplits)
            for (std::uint32_t right : kRightChildren) {
                const Node n = Node::inner(axis, split, right);
                EXPECT_FALSE(n.is_leaf());
                EXPECT_EQ(n.axis(), axis);
                EXPECT_EQ(bits(n.split()), bits(split)) << "axis " << axis << " right " << right;
                EXPECT_EQ(n.right_child(), right);
                EXPECT_EQ(n.word0(), bits(split));
                EXPECT_EQ(n.word1(), (right << 2) | static_cast<std::uint32_t>(axis));
            }
}

TEST(Node, NegativeZeroSplitKeepsItsSign) {
    const Node n = Node::inner(1, -0.0f, 5);
    EXPECT_EQ(bits(n.split()), 0x80000000u);
    EXPECT_TRUE(std::signbit(n.split()));
    const Node p = Node::inner(1, 0.0f, 5);
    EXPECT_EQ(bits(p.split()), 0u);
}

TEST(Node, NonFiniteSplitBitsSurvivePacking) {
    // validate_tree() rejects these; the node itself must not alter them, so that the
    // validator sees what an image really contains.
    for (std::uint32_t b : {0x7F800000u, 0xFF800000u, 0x7FC00000u, 0x7FA00001u, 0xFFFFFFFFu}) {
        const Node n = Node::inner(0, std::bit_cast<float>(b), 9);
        EXPECT_EQ(bits(n.split()), b);
        EXPECT_EQ(n.right_child(), 9u);
    }
}

TEST(Node, LargestRightChildFitsThirtyBits) {
    const std::uint32_t largest = kMaxNodes - 1;
    for (int axis = 0; axis < 3; ++axis) {
        const Node n = Node::inner(axis, 2.0f, largest);
        EXPECT_EQ(n.right_child(), largest);
        EXPECT_EQ(n.axis(), axis);
        EXPECT_FALSE(n.is_leaf());
    }
}

TEST(Node, LeafRoundTripsFirstAndCount) {
    const std::uint32_t firsts[] = {0, 1, 2, 77, 0x3FFFFFFFu, 0x40000000u, 0x7FFFFFFFu, 0xFFFFFFFEu, 0xFFFFFFFFu};
    const std::uint32_t counts[] = {0, 1, 2, 3, 1000, (1u << 29), kMaxLeafReferences - 1, kMaxLeafReferences};
    for (std::uint32_t first : firsts)
        for (std::uint32_t count : counts) {
            const Node n = Node::leaf(first, count);
            EXPECT_TRUE(n.is_leaf());
            EXPECT_EQ(n.axis(), static_cast<int>(kLeafAxisCode));
            EXPECT_EQ(n.first_reference(), first);
            EXPECT_EQ(n.reference_count(), count);
            EXPECT_EQ(n.word0(), first);
            EXPECT_EQ(n.word1(), (count << 2) | kLeafAxisCode);
        }
}

TEST(Node, DefaultNodeIsAnEmptyLeaf) {
    const Node n;
    EXPECT_TRUE(n.is_leaf());
    EXPECT_EQ(n.first_reference(), 0u);
    EXPECT_EQ(n.reference_count(), 0u);
}

TEST(Node, FromWordsIsTheInverseOfTheWords) {
    const std::uint32_t words[] = {0u, 1u, 2u, 3u, 4u, 0x7F800000u, 0x80000000u, 0xDEADBEEFu, 0xFFFFFFFCu, 0xFFFFFFFFu};
    for (std::uint32_t w0 : words)
        for (std::uint32_t w1 : words) {
            const Node n = Node::from_words(w0, w1);
            EXPECT_EQ(n.word0(), w0);
            EXPECT_EQ(n.word1(), w1);
            EXPECT_EQ(n.is_leaf(), (w1 & 3u) == 3u);
            EXPECT_EQ(n.axis(), static_cast<int>(w1 & 3u));
            if (n.is_leaf()) {
                EXPECT_EQ(n.first_reference(), w0);
                EXPECT_EQ(n.reference_count(), w1 >> 2);
            } else {
                EXPECT_EQ(bits(n.split()), w0);
                EXPECT_EQ(n.right_child(), w1 >> 2);
            }
        }
    // Rebuilding from the words of a packed node gives the same node.
    for (float split : kSplits) {
        const Node a = Node::inner(2, split, 12345);
        const Node b = Node::from_words(a.word0(), a.word1());
        EXPECT_EQ(b.word0(), a.word0());
        EXPECT_EQ(b.word1(), a.word1());
    }
}

TEST(Node, ArraysAreDenselyPacked) {
    Node nodes[4] = {Node::inner(0, 1.0f, 2), Node::leaf(0, 1), Node::leaf(1, 0), Node::leaf(1, 2)};
    EXPECT_EQ(reinterpret_cast<const char*>(&nodes[3]) - reinterpret_cast<const char*>(&nodes[0]), 24);
    EXPECT_EQ(sizeof nodes, 32u);
}

}  // namespace
}  // namespace kdtrav
