// SPDX-License-Identifier: Apache-2.0
// Packet tracing (kdtrav/packet.hpp): every lane of every packet gets, bit for bit, the
// answer recursive-direction gives its ray alone, for closest hit and any hit, and the
// packet reports exactly the single-ray work of its lanes (docs/variants/packets.md).
//
// The registry's generic checks (test_traversal.cpp, the properties, the exhaustive check,
// the fuzzers) already trace every ray of theirs as a lane of a packet of companions
// (detail/packet_companions.hpp). This file checks the packet entry point itself, on
// packets as users make them: coherent ones (neighbouring pixels), incoherent ones
// (random and hazard rays, several octants per packet) and packets with malformed lanes.
#include <gtest/gtest.h>

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "kdtrav/observer.hpp"
#include "kdtrav/packet.hpp"
#include "kdtrav/registry.hpp"
#include "testkit/describe.hpp"
#include "testkit/rays.hpp"
#include "testkit/reference.hpp"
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
class Packets : public ::testing::Test {};
using PacketTypes = ::testing::Types<Packet4, Packet8, Packet16>;
TYPED_TEST_SUITE(Packets, PacketTypes, testkit::VariantTestName);

// Traces rays in consecutive packets of V::lanes (a short tail is left out) and each ray
// alone with recursive-direction; every lane must agree bit for bit, and the packet's
// events must add up to the single-ray ones.
template <class V, Query Q>
void expect_lanes_agree(const TestTree& t, std::span<const Ray> rays, const std::string& what) {
    const auto packet = prepared<V>(t.tree());
    const auto single = prepared<RecursiveDirection>(t.tree());
    const std::span<const Triangle> triangles(t.triangles);
    TraversalStats packet_work, single_work;
    std::size_t mismatches = 0;
    for (std::size_t first = 0; first + V::lanes <= rays.size(); first += V::lanes) {
        const std::span<const Ray, V::lanes> lanes(rays.data() + first, V::lanes);
        Hit hits[V::lanes];
        trace_packet<V, Q>(packet.data, triangles, lanes, std::span<Hit, V::lanes>(hits), packet_work);
        for (std::uint32_t i = 0; i < V::lanes; ++i) {
            const Hit alone = trace<RecursiveDirection, Q>(single.data, triangles, lanes[i], single_work);
            if (testkit::same_hit(alone, hits[i]) || ++mismatches > 5) continue;
            ADD_FAILURE() << what << ", " << query_label(Q) << ", ray " << first + i << " (lane " << i << "): packet "
                          << describe(hits[i]) << ", alone " << describe(alone) << "\n  " << describe(lanes[i]);
        }
    }
    EXPECT_EQ(mismatches, 0u) << what;
    EXPECT_EQ(packet_work.inner_nodes, single_work.inner_nodes) << what << ", " << query_label(Q);
    EXPECT_EQ(packet_work.leaves, single_work.leaves) << what << ", " << query_label(Q);
    EXPECT_EQ(packet_work.primitive_tests, single_work.primitive_tests) << what << ", " << query_label(Q);
    EXPECT_LE(packet_work.stack_high_water, t.tree().depth) << what;
}

template <class V>
void expect_lanes_agree_both(const TestTree& t, std::span<const Ray> rays, const std::string& what) {
    expect_lanes_agree<V, Query::closest_hit>(t, rays, what);
    expect_lanes_agree<V, Query::any_hit>(t, rays, what);
}

std::vector<TestTree> scenes() {
    std::vector<TestTree> s;
    s.push_back(testkit::build_test_tree(testkit::random_soup(11, 300)));
    s.push_back(testkit::build_test_tree(testkit::box_scene(12, 40)));
    s.push_back(testkit::build_test_tree(testkit::flat_scene(13, 200)));
    s.push_back(testkit::build_test_tree(testkit::dyadic_grid_scene(14, 200)));
    return s;
}

// Pixel rows of a pinhole camera: neighbouring lanes are neighbouring pixels.
TYPED_TEST(Packets, CoherentPrimaryRaysAgreeWithRecursiveDirection) {
    for (const TestTree& t : scenes()) {
        const std::vector<Ray> rays = testkit::primary_rays(support::frame_box(t.tree().bounds, 64, 48));
        expect_lanes_agree_both<TypeParam>(t, rays, "primary rays");
    }
}

// The hazard rays of the test kit, several octants and coincidences in every packet.
TYPED_TEST(Packets, IncoherentHazardRaysAgreeWithRecursiveDirection) {
    std::uint32_t seed = 100;
    for (const TestTree& t : scenes()) {
        const std::vector<Ray> rays = testkit::mixed_rays(seed++, t.tree(), t.triangles, 2000);
        expect_lanes_agree_both<TypeParam>(t, rays, "mixed rays");
    }
}

// Direction components outside the fast range (tiny, subnormal, huge), whose split
// distances take RayPrecomputed's division: in some lanes of a packet, not in others.
TYPED_TEST(Packets, TinyAndHugeDirectionComponentsInSomeLanes) {
    const float odd[] = {1e-30f, -3e-39f, 0x1p-149f, 1e30f, -2e35f};
    std::uint32_t seed = 200;
    for (const TestTree& t : scenes()) {
        std::vector<Ray> rays = testkit::mixed_rays(seed++, t.tree(), t.triangles, 1000);
        for (std::size_t i = 0; i < rays.size(); i += 3) rays[i].dir[static_cast<int>(i % 3)] = odd[i % 5];
        expect_lanes_agree_both<TypeParam>(t, rays, "tiny and huge direction components");
    }
}

// Every malformation in some lane, among well-formed rays: the malformed lanes miss at
// their tmax, the others are answered as if alone.
TYPED_TEST(Packets, MalformedLanesMissAndLeaveTheOthersAlone) {
    const TestTree t = testkit::build_test_tree(testkit::random_soup(21, 300));
    std::vector<Ray> rays = testkit::mixed_rays(22, t.tree(), t.triangles, 40 * testkit::kMalformations);
    for (std::size_t kind = 0; kind < testkit::kMalformations; ++kind) {
        Ray& r = rays[kind * 7 % rays.size()];
        r = testkit::malformed(r, kind);
    }
    expect_lanes_agree_both<TypeParam>(t, rays, "rays with malformed lanes");
    const auto packet = prepared<TypeParam>(t.tree());
    for (std::size_t first = 0; first + TypeParam::lanes <= rays.size(); first += TypeParam::lanes) {
        Hit hits[TypeParam::lanes];
        trace_packet<TypeParam>(packet.data, std::span<const Triangle>(t.triangles),
                                std::span<const Ray, TypeParam::lanes>(rays.data() + first, TypeParam::lanes),
                                std::span<Hit, TypeParam::lanes>(hits));
        for (std::uint32_t i = 0; i < TypeParam::lanes; ++i) {
            const Ray& r = rays[first + i];
            if (is_well_formed(r)) continue;
            EXPECT_FALSE(hits[i].found()) << describe(r);
            EXPECT_TRUE(testkit::same_bits(hits[i].t, r.tmax)) << describe(r);
        }
    }
}

// A packet whose lanes are one ray repeated, and one of each octant: the split by octant
// and the shared walk give every copy the same answer.
TYPED_TEST(Packets, RepeatedRaysAndEveryOctantInOnePacket) {
    const TestTree t = testkit::build_test_tree(testkit::random_soup(31, 300));
    const Vec3 c = (t.tree().bounds.lo + t.tree().bounds.hi) * 0.5f;
    std::vector<Ray> rays;
    for (std::uint32_t i = 0; rays.size() < 4 * TypeParam::lanes; ++i) {
        const float x = (i & 1) ? -1.0f : 1.0f, y = (i & 2) ? -0.75f : 0.75f, z = (i & 4) ? -0.5f : 0.5f;
        rays.push_back(Ray{c, {x, y, z}});
        if (i % 3 == 0) rays.push_back(rays.back());
    }
    expect_lanes_agree_both<TypeParam>(t, rays, "octants and repeats");
}

TEST(Packets, NamesAndLanesAreRegistered) {
    static_assert(PacketVariant<Packet4> && PacketVariant<Packet8> && PacketVariant<Packet16>);
    static_assert(!PacketVariant<RecursiveDirection>);
    EXPECT_STREQ(Packet4::name, "packet-4");
    EXPECT_STREQ(Packet8::name, "packet-8");
    EXPECT_STREQ(Packet16::name, "packet-16");
}

}  // namespace
}  // namespace kdtrav
