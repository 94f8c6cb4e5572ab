// SPDX-License-Identifier: Apache-2.0
// Packet tracing (kdtrav/packet.hpp): every lane of every packet gets, bit for bit, the
// answer recursive-direction gives its ray alone, for closest hit and any hit, and the
// packet reports exactly the single-ray work of its lanes (docs/variants/packets.md).
//
// The registry's generic checks (test_traversal.cpp, the properties, the exhaustive check,
// the fuzzers) already trace every ray of theirs as a lane of a packet of companions
// (detail/packet_companions.hpp). This file checks the packet entry point itself, on
// packets as users make them: coherent ones (neighbouring pixels), incoherent ones
// (random and hazard rays, several octants per packet) and packets with malformed lanes;
// and the entry-point search of the packet-entry variants: tiles of pinhole cameras
// outside and inside the scenes, with the eye on split planes and in flat cells, rays
// through vertices and edges, packets of shadow rays from many origins, and the
// comparisons of its proof at their edge cases (docs/variants/packets.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "camera.hpp"
#include "kdtrav/observer.hpp"
#include "kdtrav/packet.hpp"
#include "kdtrav/registry.hpp"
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
class Packets : public ::testing::Test {};
using PacketTypes = ::testing::Types<Packet4, Packet8, Packet16, EntryPacket4, EntryPacket8, EntryPacket16,
                                     ShaftPacket4, ShaftPacket8, ShaftPacket16, OmniPacket4, OmniPacket8, OmniPacket16>;
TYPED_TEST_SUITE(Packets, PacketTypes, testkit::VariantTestName);

// One lane's events, in order: the primitives it tests and the leaves with primitives it
// visits (a shaft's lanes skip only empty leaves and the inner nodes above them).
struct LaneTrace : NullObserver {
    std::vector<std::uint32_t> tests, full_leaves;
    void primitive_test(std::uint32_t prim) { tests.push_back(prim); }
    void leaf(std::uint32_t index, const Node& node, float, float) {
        if (node.reference_count() != 0) full_leaves.push_back(index);
    }
};

// For variants whose lanes do not see exactly the single-ray events: each lane of each
// packet, traced with its own observer, tests the same primitives in the same order and
// visits the same leaves with primitives as its ray alone with recursive-direction.
template <class V, Query Q>
void expect_same_tests_in_order(const TestTree& t, std::span<const Ray> rays, const std::string& what) {
    const auto packet = prepared<V>(t.tree());
    const auto single = prepared<RecursiveDirection>(t.tree());
    const TriangleIntersector intersector{std::span<const Triangle>(t.triangles)};
    std::size_t mismatches = 0;
    for (std::size_t first = 0; first + V::lanes <= rays.size(); first += V::lanes) {
        const std::span<const Ray, V::lanes> lanes(rays.data() + first, V::lanes);
        LaneTrace traces[V::lanes];
        LaneTrace* observers[V::lanes];
        for (std::uint32_t i = 0; i < V::lanes; ++i) observers[i] = &traces[i];
        Hit hits[V::lanes];
        detail::trace_lanes<Q, V::lanes, kMaxTreeDepth, V::walk>(packet.data.tree, lanes, intersector, observers,
                                                                 detail::kAllLanes<V::lanes>,
                                                                 std::span<Hit, V::lanes>(hits));
        for (std::uint32_t i = 0; i < V::lanes; ++i) {
            LaneTrace alone;
            trace<RecursiveDirection, Q>(single.data, std::span<const Triangle>(t.triangles), lanes[i], alone);
            if ((alone.tests == traces[i].tests && alone.full_leaves == traces[i].full_leaves) || ++mismatches > 5)
                continue;
            ADD_FAILURE() << what << ", " << query_label(Q) << ", ray " << first + i << " (lane " << i
                          << "): " << traces[i].tests.size() << " tests in " << traces[i].full_leaves.size()
                          << " leaves with primitives, alone " << alone.tests.size() << " in "
                          << alone.full_leaves.size() << "\n  " << describe(lanes[i]);
        }
    }
    EXPECT_EQ(mismatches, 0u) << what;
}

// Traces rays in consecutive packets of V::lanes (a short tail is left out) and each ray
// alone with recursive-direction; every lane must agree bit for bit, and the packet's
// events must add up to the single-ray ones (for a shaft: the same tests, in the same
// order, and no more steps). Returns the packets' work.
template <class V, Query Q>
PacketStats expect_lanes_agree(const TestTree& t, std::span<const Ray> rays, const std::string& what) {
    const auto packet = prepared<V>(t.tree());
    const auto single = prepared<RecursiveDirection>(t.tree());
    const std::span<const Triangle> triangles(t.triangles);
    PacketStats packet_work;
    TraversalStats single_work;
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
    EXPECT_EQ(packet_work.primitive_tests, single_work.primitive_tests) << what << ", " << query_label(Q);
    if constexpr (V::single_ray_events) {
        EXPECT_EQ(packet_work.inner_nodes, single_work.inner_nodes) << what << ", " << query_label(Q);
        EXPECT_EQ(packet_work.leaves, single_work.leaves) << what << ", " << query_label(Q);
    } else {
        EXPECT_LE(packet_work.inner_nodes, single_work.inner_nodes) << what << ", " << query_label(Q);
        EXPECT_LE(packet_work.leaves, single_work.leaves) << what << ", " << query_label(Q);
        EXPECT_EQ(packet_work.leaves - packet_work.empty_leaves, single_work.leaves - single_work.empty_leaves)
            << what << ", " << query_label(Q);
        expect_same_tests_in_order<V, Q>(t, rays, what);
    }
    EXPECT_LE(packet_work.stack_high_water, t.tree().depth) << what;
    return packet_work;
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
    std::uint32_t seed = 200;
    for (const TestTree& t : scenes()) {
        const std::vector<Ray> rays =
            testkit::with_odd_direction_components(testkit::mixed_rays(seed++, t.tree(), t.triangles, 1000));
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

// ENTRY-POINT SEARCH (packet-entry-4/8/16). Besides each lane's answer and events (which
// expect_lanes_agree checks), the packet's own work: the entry search only skips nodes
// the plain walk classifies, so on the same packets classified + skipped of packet-entry-W
// equals classified of packet-W, and the skipped lane steps are some of the lanes' steps.

template <class V>
class EntrySearch : public ::testing::Test {};
using EntryTypes =
    ::testing::Types<EntryPacket4, EntryPacket8, EntryPacket16, ShaftPacket4, ShaftPacket8, ShaftPacket16>;
TYPED_TEST_SUITE(EntrySearch, EntryTypes, testkit::VariantTestName);

// The plain packet variant of the same width.
template <class V>
using PlainPacket = PacketT<V::lanes>;

template <class V>
PacketStats packet_work(const TestTree& t, std::span<const Ray> rays) {
    const auto p = prepared<V>(t.tree());
    PacketStats work;
    for (std::size_t first = 0; first + V::lanes <= rays.size(); first += V::lanes) {
        Hit hits[V::lanes];
        trace_packet<V>(p.data, std::span<const Triangle>(t.triangles),
                        std::span<const Ray, V::lanes>(rays.data() + first, V::lanes), std::span<Hit, V::lanes>(hits),
                        work);
    }
    return work;
}

// Every lane as recursive-direction, closest and any hit, and the work accounted for;
// returns the nodes skipped (closest hit).
template <class V>
std::uint64_t expect_entry_exact(const TestTree& t, std::span<const Ray> rays, const std::string& what) {
    const PacketStats entry = expect_lanes_agree<V, Query::closest_hit>(t, rays, what);
    expect_lanes_agree<V, Query::any_hit>(t, rays, what);
    const PacketStats plain = packet_work<PlainPacket<V>>(t, rays);
    EXPECT_EQ(plain.packet_skipped, 0u) << what;
    if constexpr (V::single_ray_events) {
        EXPECT_EQ(entry.packet_classified + entry.packet_skipped, plain.packet_classified) << what;
    }
    EXPECT_LE(entry.lane_nodes_skipped, entry.inner_nodes) << what;
    EXPECT_LE(entry.lane_nodes_skipped, entry.packet_skipped * V::lanes) << what;
    EXPECT_GE(entry.lane_nodes_skipped, entry.packet_skipped) << what;  // a skipped node has a lane
    return entry.packet_skipped;
}

// A camera at `eye` looking along `forward`, tan_half the tangent of half its field of view.
support::Camera camera_at(const Vec3& eye, const Vec3& forward, float tan_half, int width, int height) {
    const Vec3 f = forward * (1.0f / std::sqrt(dot(forward, forward)));
    const Vec3 helper = std::abs(f[1]) < 0.9f ? Vec3{0.0f, 1.0f, 0.0f} : Vec3{1.0f, 0.0f, 0.0f};
    Vec3 right = cross(f, helper);
    right = right * (tan_half / std::sqrt(dot(right, right)));
    Vec3 up = cross(right, f);
    up = up * (tan_half / std::sqrt(dot(up, up)));
    support::Camera c;
    c.eye = eye;
    c.forward = f;
    c.right = right;
    c.up = up;
    c.width = width;
    c.height = height;
    return c;
}

// The camera's rays tile after tile (as `kdtrav bench --order tiles`): one packet per tile
// of V::lanes pixels, 2x2, 4x2 or 4x4.
template <class V>
std::vector<Ray> tile_rays(const support::Camera& c) {
    constexpr int w = V::lanes == 4 ? 2 : 4, h = static_cast<int>(V::lanes) / w;
    std::vector<Ray> rays;
    for (int ty = 0; ty + h <= c.height; ty += h)
        for (int tx = 0; tx + w <= c.width; tx += w)
            for (int y = ty; y < ty + h; ++y)
                for (int x = tx; x < tx + w; ++x) rays.push_back(support::camera_ray(c, x, y));
    return rays;
}

// Eyes inside the scene: the box's center, then the point moved onto the split plane of
// each node on its way down (so that it lies on the planes of all its ancestors), and the
// center of every flat cell (zero width on some axis) of the tree, up to `max_flat`.
std::vector<Vec3> inner_eyes(const TreeView& tree, std::size_t max_flat, std::size_t& flat_found) {
    std::vector<Vec3> eyes;
    Vec3 p = (tree.bounds.lo + tree.bounds.hi) * 0.5f;
    eyes.push_back(p);
    for (std::uint32_t i = 0, depth = 0; !tree.nodes[i].is_leaf() && depth < 8; ++depth) {
        const Node n = tree.nodes[i];
        p[n.axis()] = n.split();
        eyes.push_back(p);
        i = depth % 2 ? i + 1 : n.right_child();
    }
    struct Cell {
        std::uint32_t node;
        Box box;
    };
    std::vector<Cell> pending{{0, tree.bounds}};
    flat_found = 0;
    while (!pending.empty() && flat_found < max_flat) {
        const Cell c = pending.back();
        pending.pop_back();
        bool flat = false;
        for (int a = 0; a < 3; ++a) flat = flat || c.box.lo[a] == c.box.hi[a];
        if (flat) {
            eyes.push_back((c.box.lo + c.box.hi) * 0.5f);
            ++flat_found;
            continue;
        }
        const Node n = tree.nodes[c.node];
        if (n.is_leaf()) continue;
        Box left = c.box, right = c.box;
        left.hi[n.axis()] = n.split();
        right.lo[n.axis()] = n.split();
        pending.push_back({c.node + 1, left});
        pending.push_back({n.right_child(), right});
    }
    return eyes;
}

// Pinhole tiles from outside (the tool's framing camera, and a narrow one looking at the
// center) and from inside every scene: eyes on split planes and in flat cells, looking
// along an axis, obliquely and backwards, with wide and narrow fields of view. Packets from
// inside gain the most, so the search must skip nodes there.
TYPED_TEST(EntrySearch, PinholeTilesAgreeWithRecursiveDirection) {
    const Vec3 forwards[] = {{1.0f, 0.0f, 0.0f}, {0.3f, 1.0f, 0.2f}, {-0.4f, -0.2f, -1.0f}, {0.0f, 0.0f, 1.0f}};
    std::uint64_t skipped = 0;
    std::size_t flat_cells = 0;
    for (const TestTree& t : scenes()) {
        const Box& box = t.tree().bounds;
        const support::Camera outside = support::frame_box(box, 32, 32);
        skipped += expect_entry_exact<TypeParam>(t, tile_rays<TypeParam>(outside), "framing camera");
        const Vec3 center = (box.lo + box.hi) * 0.5f;
        skipped += expect_entry_exact<TypeParam>(
            t, tile_rays<TypeParam>(camera_at(outside.eye, center - outside.eye, 0.02f, 16, 16)), "narrow outside");
        std::size_t flat = 0;
        const std::vector<Vec3> eyes = inner_eyes(t.tree(), 4, flat);
        flat_cells += flat;
        for (std::size_t e = 0; e < eyes.size(); ++e)
            for (const Vec3& f : forwards)
                for (const float tan_half : {0.5f, 0.05f})
                    skipped += expect_entry_exact<TypeParam>(
                        t, tile_rays<TypeParam>(camera_at(eyes[e], f, tan_half, 16, 16)),
                        "eye " + describe(eyes[e]) + " (eye " + std::to_string(e) + "), forward " + describe(f));
    }
    EXPECT_GT(flat_cells, 0u) << "no scene has a flat cell to put an eye in";
    EXPECT_GT(skipped, 0u) << "the entry search never skipped a node";
}

// From one eye, outside and inside, rays aimed at the scene's vertices and edge midpoints
// (grazing triangles, touching cells' corners), neighbouring targets in the same packet.
TYPED_TEST(EntrySearch, RaysThroughVerticesAndEdges) {
    for (const TestTree& t : scenes()) {
        const Box& box = t.tree().bounds;
        const Vec3 center = (box.lo + box.hi) * 0.5f;
        for (const Vec3& eye : {support::frame_box(box, 8, 8).eye, center}) {
            std::vector<Ray> rays;
            for (std::size_t i = 0; i < t.triangles.size() && rays.size() < 1600; ++i) {
                const Triangle& tri = t.triangles[i];
                for (const Vec3& target : {tri.v0, tri.v1, tri.v2, (tri.v0 + tri.v1) * 0.5f, (tri.v1 + tri.v2) * 0.5f,
                                           (tri.v2 + tri.v0) * 0.5f})
                    rays.push_back(Ray{eye, target - eye});
            }
            expect_entry_exact<TypeParam>(t, rays, "vertices and edges from " + describe(eye));
        }
    }
}

// Shadow rays: from each primary hit of a tile to a point light, so a packet's origins
// differ (the search bounds them by their range) and its directions converge.
TYPED_TEST(EntrySearch, ShadowRaysFromManyOrigins) {
    for (const TestTree& t : scenes()) {
        const Box& box = t.tree().bounds;
        const auto single = prepared<RecursiveDirection>(t.tree());
        const Vec3 size = box.hi - box.lo;
        for (const Vec3& light : {box.hi + size * 0.5f, box.lo - size * 0.25f, (box.lo + box.hi) * 0.5f}) {
            std::vector<Ray> rays;
            for (const Ray& p : tile_rays<TypeParam>(support::frame_box(box, 48, 48))) {
                const Hit h = trace<RecursiveDirection>(single.data, std::span<const Triangle>(t.triangles), p);
                if (h.found()) {
                    const Vec3 at = p.org + p.dir * h.t;
                    rays.push_back(Ray{at, light - at, 1e-4f, 1.0f});
                }
            }
            expect_entry_exact<TypeParam>(t, rays, "shadow rays to " + describe(light));
        }
    }
}

// The comparisons at their edges. A packet from one eye towards the root's split plane
// (every lane reaches it at a positive distance): with every tmax equal to the least
// widened lower end of the lanes' distances, the lane that has it touches the far child in
// one point (lo == t1) and must enter it, so the node cannot be skipped; with every tmin
// equal to the greatest widened upper end, the lane that has it touches the near child
// (t0 == hi). And the eye on the plane with one lane's direction in it (0 on the axis): that
// lane needs both children (a NaN distance) while the others start beyond the plane.
TYPED_TEST(EntrySearch, LanesTouchingThePlaneInOnePointStopTheSearch) {
    std::size_t built = 0;
    for (const TestTree& t : scenes()) {
        const Box& box = t.tree().bounds;
        const Node root = t.tree().nodes[0];
        if (root.is_leaf()) continue;
        const int a = root.axis();
        const float extent = box.hi[a] - box.lo[a];
        Vec3 eye = (box.lo + box.hi) * 0.5f;
        eye[a] = root.split() - 0.25f * extent;
        if (!(eye[a] > box.lo[a])) continue;
        Vec3 forward{0.2f, 0.3f, 0.1f};
        forward[a] = 1.0f;
        std::vector<Ray> rays = tile_rays<TypeParam>(camera_at(eye, forward, 0.3f, 8, 8));
        for (std::size_t first = 0; first + TypeParam::lanes <= rays.size(); first += TypeParam::lanes) {
            float least_lo = std::numeric_limits<float>::infinity(), greatest_hi = -least_lo;
            for (std::uint32_t i = 0; i < TypeParam::lanes; ++i) {
                const detail::TInterval w =
                    detail::widen_split_distance(RayPrecomputed(rays[first + i]).distance_to_plane(a, root.split()));
                least_lo = std::min(least_lo, w.lo);
                greatest_hi = std::max(greatest_hi, w.hi);
            }
            ASSERT_GT(least_lo, 0.0f) << describe(rays[first]);
            for (std::uint32_t i = 0; i < TypeParam::lanes; ++i) rays[first + i].tmax = least_lo;
        }
        expect_entry_exact<TypeParam>(t, rays, "tmax at the far child's touch");
        for (Ray& r : rays) r.tmax = std::numeric_limits<float>::infinity();
        for (std::size_t first = 0; first + TypeParam::lanes <= rays.size(); first += TypeParam::lanes) {
            float greatest_hi = -std::numeric_limits<float>::infinity();
            for (std::uint32_t i = 0; i < TypeParam::lanes; ++i)
                greatest_hi = std::max(
                    greatest_hi,
                    detail::widen_split_distance(RayPrecomputed(rays[first + i]).distance_to_plane(a, root.split()))
                        .hi);
            for (std::uint32_t i = 0; i < TypeParam::lanes; ++i) rays[first + i].tmin = greatest_hi;
        }
        expect_entry_exact<TypeParam>(t, rays, "tmin at the near child's touch");
        eye[a] = root.split();
        rays = tile_rays<TypeParam>(camera_at(eye, forward, 0.3f, 8, 8));
        for (std::size_t first = 0; first < rays.size(); first += TypeParam::lanes) {
            rays[first + 1].dir[a] = 0.0f;
            for (std::uint32_t i = 0; i < TypeParam::lanes; ++i) rays[first + i].tmin = 1e-3f;
        }
        expect_entry_exact<TypeParam>(t, rays, "eye on the plane, a lane in it");
        ++built;
    }
    EXPECT_GT(built, 0u);
}

// The proof's monotonicity: both ends of widen_split_distance are nondecreasing, on every
// float of the 2^16 smallest and largest magnitudes (underflow, overflow, infinity) of
// both signs and on random ones.
TEST(EntrySearch, WideningIsNondecreasing) {
    std::vector<float> xs;
    for (std::uint32_t k = 0; k < (1u << 16); ++k) {
        xs.push_back(std::bit_cast<float>(k));
        xs.push_back(std::bit_cast<float>(0x7F800000u - k));
    }
    testkit::Rng rng(7);
    for (int k = 0; k < 1000000; ++k) {
        const float x = std::bit_cast<float>(rng.bits() & 0x7FFFFFFFu);
        if (x == x) xs.push_back(x);
    }
    const std::size_t n = xs.size();
    for (std::size_t i = 0; i < n; ++i) xs.push_back(-xs[i]);
    std::sort(xs.begin(), xs.end());
    std::size_t bad = 0;
    for (std::size_t i = 1; i < xs.size(); ++i) {
        const detail::TInterval p = detail::widen_split_distance(xs[i - 1]), q = detail::widen_split_distance(xs[i]);
        if ((q.lo < p.lo || q.hi < p.hi) && ++bad <= 5)
            ADD_FAILURE() << "widen_split_distance decreases from " << testkit::hex(xs[i - 1]) << " to "
                          << testkit::hex(xs[i]);
    }
    EXPECT_EQ(bad, 0u);
}

// OMNIDIRECTIONAL PACKETS (packet-omni-4/8/16). The Packets.* tests above run on them
// too (mixed octants in every hazard packet, malformed lanes, every octant in one
// packet), with every lane bit-identical to recursive-direction, closest and any hit, and
// the lanes' events adding up to the single-ray ones: each lane visits its own nodes in
// its own order, so these sums hold exactly. What is particular to them: rays of every
// direction from shared origins (Tsakok et al.'s case, where the packet stays whole), and
// origins on split planes or within 2^-126 of them, where a lane needs both children with
// the one away from its origin first, and lanes of one packet disagree on which child
// comes first: the packet enters a node twice, for its lanes and later for its reversed
// ones (omni_step). Stack depths are the packet's, at most tree.depth (one pending entry
// per ancestor), which expect_lanes_agree checks; they are not the lanes' own.

template <class V>
class OmniPackets : public ::testing::Test {};
using OmniTypes = ::testing::Types<OmniPacket4, OmniPacket8, OmniPacket16>;
TYPED_TEST_SUITE(OmniPackets, OmniTypes, testkit::VariantTestName);

// The octant-split packet variant of the same width.
template <class V>
using OctantPacket = PacketT<V::lanes>;

// Counts, per packet, the inner nodes it enters more than once (for reversed lanes).
struct ReentryCounter : TraversalStats {
    std::vector<std::uint32_t> entered;
    std::uint64_t reentries = 0;

    void packet_inner_node(std::uint32_t index, detail::LaneMask, bool) { entered.push_back(index); }
    void end_packet() {
        std::sort(entered.begin(), entered.end());
        reentries += static_cast<std::uint64_t>(entered.end() - std::unique(entered.begin(), entered.end()));
        entered.clear();
    }
};

template <class V>
std::uint64_t reentries(const TestTree& t, std::span<const Ray> rays) {
    const auto p = prepared<V>(t.tree());
    ReentryCounter counter;
    for (std::size_t first = 0; first + V::lanes <= rays.size(); first += V::lanes) {
        Hit hits[V::lanes];
        trace_packet<V>(p.data, std::span<const Triangle>(t.triangles),
                        std::span<const Ray, V::lanes>(rays.data() + first, V::lanes), std::span<Hit, V::lanes>(hits),
                        counter);
        counter.end_packet();
    }
    return counter.reentries;
}

// A direction uniform in the cube [-1, 1]^3, so every octant, with a zero component now
// and then (a ray parallel to, or lying in, the planes of that axis).
Vec3 any_direction(testkit::Rng& rng) {
    Vec3 d;
    for (int a = 0; a < 3; ++a) d[a] = rng.chance(5) ? rng.signed_zero() : rng.uniform(-1.0f, 1.0f);
    if (d[0] == 0.0f && d[1] == 0.0f && d[2] == 0.0f) d[0] = 1.0f;
    return d;
}

// Rays of every direction from shared origins (a hit point's ambient-occlusion or
// diffuse rays): the origins are points inside the box and triangle vertices, each the
// origin of 4 packets' worth of rays, some starting at tmin > 0. Every lane as
// recursive-direction, and the packet, not split, classifies fewer nodes than the octant
// groups of packet-N on the same packets.
TYPED_TEST(OmniPackets, RaysOfEveryDirectionFromSharedOrigins) {
    testkit::Rng rng(300);
    for (const TestTree& t : scenes()) {
        std::vector<Ray> rays;
        for (int k = 0; k < 24; ++k) {
            const Triangle& tri = t.triangles[rng.below(static_cast<std::uint32_t>(t.triangles.size()))];
            const Vec3 o = k % 2 ? rng.point_in(t.tree().bounds) : k % 4 ? tri.v0 : tri.v2;
            for (std::uint32_t i = 0; i < 4 * TypeParam::lanes; ++i) {
                Ray r{o, any_direction(rng)};
                if (rng.chance(20)) r.tmin = rng.uniform(0.0f, 0.5f);
                rays.push_back(r);
            }
        }
        const PacketStats omni = expect_lanes_agree<TypeParam, Query::closest_hit>(t, rays, "shared origins");
        expect_lanes_agree<TypeParam, Query::any_hit>(t, rays, "shared origins");
        const PacketStats octant = packet_work<OctantPacket<TypeParam>>(t, rays);
        EXPECT_LT(omni.packet_classified, octant.packet_classified);
    }
}

// Origins on split planes: a point moved onto the planes of eight ancestors at once and
// the centers of flat cells (inner_eyes), and points one ulp to either side of a plane,
// with rays of every direction, some lying in the plane; and lanes whose distance to a
// plane they move away from underflows (a huge direction component on its axis, the origin
// an ulp off), which cross_split sends to both children, the one away from the origin
// first. Lanes of one packet then disagree on the order, and the packets must enter some
// nodes twice, for their reversed lanes.
TYPED_TEST(OmniPackets, OriginsInAndNextToSplitPlanes) {
    testkit::Rng rng(310);
    std::uint64_t twice = 0;
    for (const TestTree& t : scenes()) {
        std::size_t flat = 0;
        std::vector<Vec3> origins = inner_eyes(t.tree(), 8, flat);
        const std::size_t on_planes = origins.size();
        for (std::size_t k = 1; k < on_planes; ++k)
            for (int a = 0; a < 3; ++a)
                for (const float toward : {-INFINITY, INFINITY}) {
                    Vec3 o = origins[k];
                    o[a] = std::nextafter(o[a], toward);
                    origins.push_back(o);
                }
        std::vector<Ray> rays;
        for (const Vec3& o : origins)
            for (std::uint32_t i = 0; i < 2 * TypeParam::lanes; ++i) {
                Ray r{o, any_direction(rng)};
                const int a = static_cast<int>(rng.below(3));
                if (rng.chance(25)) r.dir[a] = rng.signed_zero();                        // in a plane of axis a
                if (rng.chance(25)) r.dir[a] = (rng.chance(50) ? 0x1p110f : -0x1p110f);  // underflowing distances
                rays.push_back(r);
            }
        expect_lanes_agree_both<TypeParam>(t, rays, "origins in and next to split planes");
        twice += reentries<TypeParam>(t, rays);
    }
    EXPECT_GT(twice, 0u) << "no packet had reversed lanes: the test does not reach the deferred path";
}

// Mixed octants and malformed lanes (NaN, zero direction, tmin > tmax, ...) in packets of
// one origin: the malformed lanes miss at their tmax, the others are answered as alone.
TYPED_TEST(OmniPackets, MalformedLanesAmongSharedOriginRays) {
    const TestTree t = testkit::build_test_tree(testkit::box_scene(320, 40));
    testkit::Rng rng(321);
    std::vector<Ray> rays;
    const Vec3 o = (t.tree().bounds.lo + t.tree().bounds.hi) * 0.5f;
    for (std::uint32_t i = 0; i < 8 * TypeParam::lanes; ++i) rays.push_back(Ray{o, any_direction(rng)});
    for (std::size_t i = 0; i < rays.size(); i += 3) rays[i] = testkit::malformed(rays[i], i % testkit::kMalformations);
    expect_lanes_agree_both<TypeParam>(t, rays, "malformed lanes among shared-origin rays");
    const auto p = prepared<TypeParam>(t.tree());
    for (std::size_t first = 0; first + TypeParam::lanes <= rays.size(); first += TypeParam::lanes) {
        Hit hits[TypeParam::lanes];
        trace_packet<TypeParam>(p.data, std::span<const Triangle>(t.triangles),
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

TEST(Packets, NamesAndLanesAreRegistered) {
    static_assert(PacketVariant<Packet4> && PacketVariant<Packet8> && PacketVariant<Packet16>);
    static_assert(!PacketVariant<RecursiveDirection>);
    EXPECT_STREQ(Packet4::name, "packet-4");
    EXPECT_STREQ(Packet8::name, "packet-8");
    EXPECT_STREQ(Packet16::name, "packet-16");
    static_assert(PacketVariant<EntryPacket4> && PacketVariant<EntryPacket8> && PacketVariant<EntryPacket16>);
    EXPECT_STREQ(EntryPacket4::name, "packet-entry-4");
    EXPECT_STREQ(EntryPacket16::name, "packet-entry-16");
    static_assert(PacketVariant<OmniPacket4> && PacketVariant<OmniPacket8> && PacketVariant<OmniPacket16>);
    EXPECT_STREQ(OmniPacket4::name, "packet-omni-4");
    EXPECT_STREQ(OmniPacket8::name, "packet-omni-8");
    EXPECT_STREQ(OmniPacket16::name, "packet-omni-16");
}

}  // namespace
}  // namespace kdtrav
