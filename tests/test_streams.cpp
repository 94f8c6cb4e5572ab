// SPDX-License-Identifier: Apache-2.0
// Stream tracing (kdtrav/stream.hpp): every ray of a batch traced with K rays in flight
// gets, bit for bit, the answer recursive-direction gives it alone, for closest hit and
// any hit, and the stream reports exactly the single-ray work of its rays
// (docs/variants/streams.md).
//
// The registry's generic checks (test_traversal.cpp, the properties, the exhaustive check,
// the fuzzers) already trace every ray of theirs in a batch of companions
// (detail/packet_companions.hpp). This file checks the stream entry point itself, on
// batches as users make them: coherent, shuffled, random and hazard rays, malformed rays
// among them, batches shorter than K and empty ones.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "kdtrav/observer.hpp"
#include "kdtrav/registry.hpp"
#include "kdtrav/stream.hpp"
#include "testkit/describe.hpp"
#include "testkit/rays.hpp"
#include "testkit/reference.hpp"
#include "testkit/rng.hpp"
#include "testkit/scenes.hpp"
#include "testkit/trees.hpp"
#include "testkit/variant_types.hpp"

namespace kdtrav {
namespace {

using testkit::describe;
using testkit::prepared;
using testkit::TestTree;

constexpr const char* query_label(Query q) { return q == Query::any_hit ? "any hit" : "closest hit"; }

template <class V>
class Streams : public ::testing::Test {};
using StreamTypes = ::testing::Types<Stream4, Stream8, Stream16>;
TYPED_TEST_SUITE(Streams, StreamTypes, testkit::VariantTestName);

// Traces the rays as one stream and each ray alone with recursive-direction; every ray
// must agree bit for bit, and the stream's events must add up to the single-ray ones.
template <class V, Query Q>
void expect_stream_agrees(const TestTree& t, std::span<const Ray> rays, const std::string& what) {
    const auto stream = prepared<V>(t.tree());
    const auto single = prepared<RecursiveDirection>(t.tree());
    const std::span<const Triangle> triangles(t.triangles);
    TraversalStats stream_work, single_work;
    // One more hit than rays, which the stream must leave alone.
    std::vector<Hit> hits(rays.size() + 1);
    hits.back().prim = 12345;
    ASSERT_EQ((trace_stream<V, Q>(stream.data, triangles, rays, std::span(hits), stream_work)), Status::ok);
    EXPECT_EQ(hits.back().prim, 12345u) << what << ": a hit past the batch was written";
    std::size_t mismatches = 0;
    for (std::size_t i = 0; i < rays.size(); ++i) {
        const Hit alone = trace<RecursiveDirection, Q>(single.data, triangles, rays[i], single_work);
        if (testkit::same_hit(alone, hits[i]) || ++mismatches > 5) continue;
        ADD_FAILURE() << what << ", " << query_label(Q) << ", ray " << i << " of " << rays.size() << ": stream "
                      << describe(hits[i]) << ", alone " << describe(alone) << "\n  " << describe(rays[i]);
    }
    EXPECT_EQ(mismatches, 0u) << what;
    EXPECT_EQ(stream_work.inner_nodes, single_work.inner_nodes) << what << ", " << query_label(Q);
    EXPECT_EQ(stream_work.leaves, single_work.leaves) << what << ", " << query_label(Q);
    EXPECT_EQ(stream_work.primitive_tests, single_work.primitive_tests) << what << ", " << query_label(Q);
    EXPECT_LE(stream_work.stack_high_water, t.tree().depth) << what;
}

template <class V>
void expect_stream_agrees_both(const TestTree& t, std::span<const Ray> rays, const std::string& what) {
    expect_stream_agrees<V, Query::closest_hit>(t, rays, what);
    expect_stream_agrees<V, Query::any_hit>(t, rays, what);
}

std::vector<TestTree> scenes() {
    std::vector<TestTree> s;
    s.push_back(testkit::build_test_tree(testkit::random_soup(11, 300)));
    s.push_back(testkit::build_test_tree(testkit::box_scene(12, 40)));
    s.push_back(testkit::build_test_tree(testkit::flat_scene(13, 200)));
    s.push_back(testkit::build_test_tree(testkit::dyadic_grid_scene(14, 200)));
    return s;
}

std::vector<Ray> shuffled(std::vector<Ray> rays, std::uint64_t seed) {
    testkit::Rng rng(seed);
    for (std::size_t i = rays.size(); i > 1; --i)
        std::swap(rays[i - 1], rays[rng.below(static_cast<std::uint32_t>(i))]);
    return rays;
}

// Pixel rows of a pinhole camera, in order and shuffled: neighbours in flight together,
// then strangers.
TYPED_TEST(Streams, PrimaryRaysInOrderAndShuffledAgreeWithRecursiveDirection) {
    std::uint64_t seed = 1;
    for (const TestTree& t : scenes()) {
        const std::vector<Ray> rays = testkit::primary_rays(support::frame_box(t.tree().bounds, 64, 48));
        expect_stream_agrees_both<TypeParam>(t, rays, "primary rays");
        expect_stream_agrees_both<TypeParam>(t, shuffled(rays, seed++), "shuffled primary rays");
    }
}

// Uniform random rays through the scene box, and the hazard rays of the test kit.
TYPED_TEST(Streams, RandomAndHazardRaysAgreeWithRecursiveDirection) {
    std::uint32_t seed = 100;
    for (const TestTree& t : scenes()) {
        expect_stream_agrees_both<TypeParam>(t, testkit::uniform_rays(t.tree().bounds, 2000, seed++), "random rays");
        expect_stream_agrees_both<TypeParam>(t, testkit::mixed_rays(seed++, t.tree(), t.triangles, 2000), "mixed rays");
    }
}

// Direction components outside the fast range (tiny, subnormal, huge), whose split
// distances take RayPrecomputed's division, next to ordinary rays.
TYPED_TEST(Streams, TinyAndHugeDirectionComponents) {
    std::uint32_t seed = 200;
    for (const TestTree& t : scenes()) {
        const std::vector<Ray> rays =
            testkit::with_odd_direction_components(testkit::mixed_rays(seed++, t.tree(), t.triangles, 1000));
        expect_stream_agrees_both<TypeParam>(t, rays, "tiny and huge direction components");
    }
}

// Every malformation, at the start, in the middle and at the end of a batch, and runs of
// them longer than K: they miss at their tmax and never hold a slot.
TYPED_TEST(Streams, MalformedRaysMissAndLeaveTheOthersAlone) {
    const TestTree t = testkit::build_test_tree(testkit::random_soup(21, 300));
    std::vector<Ray> rays = testkit::mixed_rays(22, t.tree(), t.triangles, 40 * testkit::kMalformations);
    for (std::size_t kind = 0; kind < testkit::kMalformations; ++kind) {
        rays[kind * 7 % rays.size()] = testkit::malformed(rays[kind * 7 % rays.size()], kind);
        rays[kind] = testkit::malformed(rays[kind], kind);
        rays[rays.size() - 1 - kind] = testkit::malformed(rays[rays.size() - 1 - kind], kind);
    }
    for (std::size_t i = 0; i < 3 * TypeParam::rays_in_flight; ++i)
        rays[rays.size() / 2 + i] = testkit::malformed(rays[rays.size() / 2 + i], i % testkit::kMalformations);
    expect_stream_agrees_both<TypeParam>(t, rays, "batch with malformed rays");
    const auto stream = prepared<TypeParam>(t.tree());
    std::vector<Hit> hits(rays.size());
    ASSERT_EQ(trace_stream<TypeParam>(stream.data, std::span<const Triangle>(t.triangles), rays, std::span(hits)),
              Status::ok);
    for (std::size_t i = 0; i < rays.size(); ++i) {
        if (is_well_formed(rays[i])) continue;
        EXPECT_FALSE(hits[i].found()) << describe(rays[i]);
        EXPECT_TRUE(testkit::same_bits(hits[i].t, rays[i].tmax)) << describe(rays[i]);
    }
}

// Every batch length from empty to past 2K, so that batches shorter than K (slots never
// filled), exactly K and with a partial second round are all traced.
TYPED_TEST(Streams, BatchesOfEveryLengthUpToTwiceK) {
    const TestTree t = testkit::build_test_tree(testkit::random_soup(41, 300));
    const std::vector<Ray> rays = testkit::mixed_rays(42, t.tree(), t.triangles, 3 * TypeParam::rays_in_flight);
    for (std::size_t n = 0; n <= rays.size(); ++n)
        expect_stream_agrees_both<TypeParam>(t, std::span(rays).first(n), "batch of " + std::to_string(n));
}

// One ray repeated, in flight next to itself, and rays that miss the scene box (answered
// without a slot) between ones that walk.
TYPED_TEST(Streams, RepeatedRaysAndRaysMissingTheScene) {
    const TestTree t = testkit::build_test_tree(testkit::random_soup(31, 300));
    const Box& b = t.tree().bounds;
    const Vec3 c = (b.lo + b.hi) * 0.5f, outside = b.hi + (b.hi - b.lo);
    std::vector<Ray> rays;
    for (std::uint32_t i = 0; rays.size() < 6 * TypeParam::rays_in_flight; ++i) {
        const float x = (i & 1) ? -1.0f : 1.0f, y = (i & 2) ? -0.75f : 0.75f, z = (i & 4) ? -0.5f : 0.5f;
        rays.push_back(Ray{c, {x, y, z}});
        if (i % 3 == 0) rays.push_back(rays.back());
        if (i % 4 == 0) rays.push_back(Ray{outside, {1.0f, 0.5f, 0.25f}});
    }
    expect_stream_agrees_both<TypeParam>(t, rays, "repeats and misses");
}

// A hits span shorter than the batch is refused, and nothing is written.
TYPED_TEST(Streams, ShortHitSpanIsRefused) {
    const TestTree t = testkit::build_test_tree(testkit::random_soup(51, 100));
    const std::vector<Ray> rays = testkit::mixed_rays(52, t.tree(), t.triangles, 10);
    std::vector<Hit> hits(rays.size() - 1);
    for (Hit& h : hits) h.prim = 777;
    const auto stream = prepared<TypeParam>(t.tree());
    EXPECT_EQ(trace_stream<TypeParam>(stream.data, std::span<const Triangle>(t.triangles), rays, std::span(hits)),
              Status::arena_too_small);
    for (const Hit& h : hits) EXPECT_EQ(h.prim, 777u);
}

TEST(Streams, NamesAndWidthsAreRegistered) {
    static_assert(StreamVariant<Stream4> && StreamVariant<Stream8> && StreamVariant<Stream16>);
    static_assert(!StreamVariant<RecursiveDirection> && !StreamVariant<Packet8>);
    EXPECT_STREQ(Stream4::name, "stream-4");
    EXPECT_STREQ(Stream8::name, "stream-8");
    EXPECT_STREQ(Stream16::name, "stream-16");
}

}  // namespace
}  // namespace kdtrav
