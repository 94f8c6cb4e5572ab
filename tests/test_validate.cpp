// SPDX-License-Identifier: Apache-2.0
// validate_tree() is the gate in front of every traversal of untrusted bytes (images,
// fuzzers): it must reject each way a tree can be malformed, and accept what the
// builder makes.
#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <vector>

#include "kdtrav/kdtrav.hpp"
#include "testkit/rng.hpp"
#include "testkit/scenes.hpp"
#include "testkit/trees.hpp"

namespace kdtrav {

using namespace kdtrav::detail;
namespace {

using testkit::HandNode;

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// A small valid tree:
//   0: inner x = 0, right child 4
//   1:   inner y = 0, right child 3
//   2:     leaf refs [0, 2)
//   3:     leaf refs [2, 3)
//   4:   leaf refs [3, 5)
struct Fixture {
    std::vector<Node> nodes{Node::inner(0, 0.0f, 4), Node::inner(1, 0.0f, 3), Node::leaf(0, 2), Node::leaf(2, 1),
                            Node::leaf(3, 2)};
    std::vector<std::uint32_t> refs{0, 1, 1, 0, 2};
    Box bounds{{-1.0f, -1.0f, -1.0f}, {1.0f, 1.0f, 1.0f}};
    std::uint32_t depth = 2;
    std::uint32_t primitives = 3;

    TreeView view() const { return {nodes, refs, bounds, depth, primitives}; }
};

TEST(Validate, AcceptsTheFixture) {
    const Fixture f;
    EXPECT_EQ(validate_tree(f.view()), Status::ok);
    EXPECT_EQ(measure_depth(f.nodes), 2u);
}

TEST(Validate, AcceptsASingleEmptyLeaf) {
    const std::vector<Node> nodes{Node::leaf(0, 0)};
    const TreeView v{nodes, {}, Box{Vec3{}, Vec3{}}, 0, 0};
    EXPECT_EQ(validate_tree(v), Status::ok);
}

TEST(Validate, RejectsAnEmptyNodeArray) {
    const TreeView v{{}, {}, Box{Vec3{}, Vec3{}}, 0, 0};
    EXPECT_EQ(validate_tree(v), Status::invalid_tree);
}

TEST(Validate, RejectsRightChildNotAfterTheLeftSubtree) {
    for (std::uint32_t bad : {0u, 1u}) {  // own index, own index + 1 (no room for a left child)
        Fixture f;
        f.nodes[0] = Node::inner(0, 0.0f, bad);
        EXPECT_EQ(validate_tree(f.view()), Status::invalid_tree) << "root right child " << bad;
    }
    for (std::uint32_t bad : {0u, 1u, 2u}) {  // node 1: <= 1 + 1
        Fixture f;
        f.nodes[1] = Node::inner(1, 0.0f, bad);
        EXPECT_EQ(validate_tree(f.view()), Status::invalid_tree) << "node 1 right child " << bad;
    }
}

TEST(Validate, RejectsRightChildOutOfRange) {
    for (std::uint32_t bad : {5u, 6u, 1000u, kMaxNodes - 1}) {
        Fixture f;
        f.nodes[0] = Node::inner(0, 0.0f, bad);
        EXPECT_EQ(validate_tree(f.view()), Status::invalid_tree) << bad;
    }
    // Out of the parent's subtree range (node 1's subtree is [1, 4)), though inside the array.
    Fixture f;
    f.nodes[1] = Node::inner(1, 0.0f, 4);
    EXPECT_EQ(validate_tree(f.view()), Status::invalid_tree);
}

TEST(Validate, RejectsUnreachableTrailingNodes) {
    Fixture f;
    f.nodes.push_back(Node::leaf(0, 0));
    EXPECT_EQ(validate_tree(f.view()), Status::invalid_tree);
    const std::vector<Node> two_leaves{Node::leaf(0, 0), Node::leaf(0, 0)};
    EXPECT_EQ(validate_tree({two_leaves, {}, Box{Vec3{}, Vec3{}}, 0, 0}), Status::invalid_tree);
}

TEST(Validate, RejectsLeafRangesBeyondTheReferences) {
    struct Case {
        std::uint32_t first, count;
        bool ok;
    };
    // Leaf 4 normally covers [3, 5) of 5 references.
    const Case cases[] = {
        {3, 2, true},
        {5, 0, true},  // an empty range at the very end is fine
        {4, 2, false},
        {3, 3, false},
        {5, 1, false},
        {6, 0, false},
        {0xFFFFFFFFu, 0, false},
        {0xFFFFFFFFu, 2, false},  // would wrap in 32 bits
        {0, kMaxLeafReferences, false},
    };
    for (const Case& c : cases) {
        Fixture f;
        f.nodes[4] = Node::leaf(c.first, c.count);
        EXPECT_EQ(validate_tree(f.view()), c.ok ? Status::ok : Status::invalid_tree)
            << "first " << c.first << " count " << c.count;
    }
}

TEST(Validate, RejectsReferencesToMissingPrimitives) {
    Fixture f;
    f.refs[2] = 3;  // == primitive_count
    EXPECT_EQ(validate_tree(f.view()), Status::invalid_tree);
    f.refs[2] = 0xFFFFFFFFu;
    EXPECT_EQ(validate_tree(f.view()), Status::invalid_tree);
    Fixture g;
    g.primitives = 2;  // reference 2 in leaf 4 is now out of range
    EXPECT_EQ(validate_tree(g.view()), Status::invalid_tree);
}

TEST(Validate, RejectsNonFiniteSplits) {
    for (float bad : {kNaN, -kNaN, kInf, -kInf}) {
        for (std::uint32_t node : {0u, 1u}) {
            Fixture f;
            const Node n = f.nodes[node];
            f.nodes[node] = Node::inner(n.axis(), bad, n.right_child());
            EXPECT_EQ(validate_tree(f.view()), Status::invalid_tree) << "node " << node << " split " << bad;
        }
    }
    // Splits up to 2^100 in magnitude are accepted, even outside the scene box; beyond it
    // split distances have no proven error bound (detail/float_bounds.hpp), so the tree is refused.
    for (float fine : {kMaxCoordinate, -kMaxCoordinate, -0.0f, std::numeric_limits<float>::denorm_min()}) {
        Fixture f;
        f.nodes[1] = Node::inner(1, fine, 3);
        EXPECT_EQ(validate_tree(f.view()), Status::ok) << fine;
    }
    for (float too_large :
         {step_up(kMaxCoordinate, 1), -step_up(kMaxCoordinate, 1), std::numeric_limits<float>::max()}) {
        Fixture f;
        f.nodes[1] = Node::inner(1, too_large, 3);
        EXPECT_EQ(validate_tree(f.view()), Status::invalid_tree) << too_large;
    }
}

TEST(Validate, RejectsNonFiniteOrEmptyBounds) {
    for (int a = 0; a < 3; ++a) {
        for (float bad : {kNaN, kInf, -kInf}) {
            Fixture lo, hi;
            lo.bounds.lo[a] = bad;
            hi.bounds.hi[a] = bad;
            EXPECT_EQ(validate_tree(lo.view()), Status::invalid_tree) << "lo axis " << a << " " << bad;
            EXPECT_EQ(validate_tree(hi.view()), Status::invalid_tree) << "hi axis " << a << " " << bad;
        }
        Fixture inverted;
        inverted.bounds.lo[a] = 2.0f;  // lo > hi: the empty box
        EXPECT_EQ(validate_tree(inverted.view()), Status::invalid_tree) << "axis " << a;
        Fixture flat;
        flat.bounds.lo[a] = flat.bounds.hi[a] = 0.5f;  // a flat box is a valid cell
        EXPECT_EQ(validate_tree(flat.view()), Status::ok) << "axis " << a;
    }
    Fixture default_box;
    default_box.bounds = Box{};  // the default (empty) box
    EXPECT_EQ(validate_tree(default_box.view()), Status::invalid_tree);
}

TEST(Validate, RejectsAWrongDepthField) {
    for (std::uint32_t bad : {0u, 1u, 3u, 64u, 0xFFFFFFFFu}) {
        Fixture f;
        f.depth = bad;
        EXPECT_EQ(validate_tree(f.view()), Status::invalid_tree) << bad;
    }
}

// A chain of `inner_count` inner nodes, each with a leaf on one side: depth inner_count.
testkit::HandTree chain(std::uint32_t inner_count, bool left_deep) {
    std::vector<HandNode> pre;
    for (std::uint32_t i = 0; i < inner_count; ++i) {
        pre.push_back(HandNode::inner(static_cast<int>(i % 3), 0.0f));
        if (!left_deep) pre.push_back(HandNode::make_leaf());
    }
    pre.push_back(HandNode::make_leaf());
    if (left_deep)
        for (std::uint32_t i = 0; i < inner_count; ++i) pre.push_back(HandNode::make_leaf());
    return testkit::make_hand_tree({}, Box{{-1, -1, -1}, {1, 1, 1}}, pre);
}

TEST(Validate, AcceptsTheMaximumDepthAndRejectsDeeper) {
    for (bool left_deep : {false, true}) {
        testkit::HandTree ok = chain(kMaxTreeDepth, left_deep);
        EXPECT_EQ(measure_depth(ok.nodes), kMaxTreeDepth);
        EXPECT_EQ(ok.view.depth, kMaxTreeDepth);
        EXPECT_EQ(validate_tree(ok.view), Status::ok) << "left_deep " << left_deep;

        for (std::uint32_t n : {kMaxTreeDepth + 1, kMaxTreeDepth + 2, 3 * kMaxTreeDepth}) {
            testkit::HandTree deep = chain(n, left_deep);
            EXPECT_EQ(measure_depth(deep.nodes), kMaxTreeDepth + 1);
            // Whatever depth the view claims, the tree is too deep for any stack.
            for (std::uint32_t claimed : {kMaxTreeDepth, kMaxTreeDepth + 1, n}) {
                deep.view.depth = claimed;
                EXPECT_EQ(validate_tree(deep.view), Status::invalid_tree)
                    << "inner nodes " << n << " claimed " << claimed << " left_deep " << left_deep;
            }
        }
    }
}

TEST(Validate, MeasureDepthOfMalformedTreesIsTooDeep) {
    Fixture f;
    f.nodes[0] = Node::inner(0, 0.0f, 1);
    EXPECT_EQ(measure_depth(f.nodes), kMaxTreeDepth + 1);
    EXPECT_EQ(measure_depth({}), kMaxTreeDepth + 1);
}

TEST(Validate, AcceptsBuiltTrees) {
    for (const testkit::NamedScene& s : testkit::standard_scenes()) {
        for (float traversal_cost : {15.0f, 1.0f}) {
            BuildConfig config;
            config.traversal_cost = traversal_cost;
            const testkit::TestTree t = testkit::build_test_tree(s.triangles, config);
            ASSERT_TRUE(t.ok()) << s.name;
            EXPECT_EQ(validate_tree(t.tree()), Status::ok) << s.name;
            EXPECT_EQ(measure_depth(t.tree().nodes), t.tree().depth) << s.name;
        }
    }
    const testkit::TestTree empty = testkit::build_test_tree({});
    ASSERT_TRUE(empty.ok());
    EXPECT_EQ(validate_tree(empty.tree()), Status::ok);
}

TEST(Validate, RejectsEveryCorruptedWordOfABuiltTreeOrStaysSafe) {
    // Flipping bits of a valid tree must give either invalid_tree or a tree that still
    // satisfies every documented invariant (checked here independently).
    const testkit::TestTree t = testkit::build_test_tree(testkit::random_soup(21, 60));
    ASSERT_TRUE(t.ok());
    const TreeView base = t.tree();
    std::vector<Node> nodes(base.nodes.begin(), base.nodes.end());
    std::uint32_t accepted = 0, rejected = 0;
    testkit::Rng rng(5);
    for (int trial = 0; trial < 3000; ++trial) {
        std::vector<Node> corrupt = nodes;
        const std::uint32_t i = rng.below(static_cast<std::uint32_t>(corrupt.size()));
        const std::uint32_t bit = rng.below(64);
        std::uint32_t w0 = corrupt[i].word0(), w1 = corrupt[i].word1();
        (bit < 32 ? w0 : w1) ^= 1u << (bit % 32);
        corrupt[i] = Node::from_words(w0, w1);
        TreeView v = base;
        v.nodes = corrupt;
        v.depth = measure_depth(corrupt);
        if (validate_tree(v) != Status::ok) {
            ++rejected;
            continue;
        }
        ++accepted;
        // Independent check of what acceptance promises.
        for (const testkit::NodeCell& c : testkit::node_cells(v)) {
            const Node& n = v.nodes[c.index];
            if (n.is_leaf()) {
                ASSERT_LE(std::uint64_t{n.first_reference()} + n.reference_count(), v.references.size());
                for (std::uint32_t k = 0; k < n.reference_count(); ++k)
                    ASSERT_LT(v.references[n.first_reference() + k], v.primitive_count);
            } else {
                ASSERT_GT(n.right_child(), c.index + 1);
                ASSERT_LT(n.right_child(), v.nodes.size());
                ASSERT_TRUE(is_finite(n.split()));
            }
            ASSERT_LE(c.depth, v.depth);
        }
    }
    EXPECT_GT(rejected, 0u);
    EXPECT_GT(accepted, 0u);  // split bits of low significance keep a tree valid
}

}  // namespace
}  // namespace kdtrav
