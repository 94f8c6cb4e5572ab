// SPDX-License-Identifier: Apache-2.0
// The leaf lanes of every instruction set (detail/lanes_sse2.hpp, lanes_avx2.hpp,
// lanes_avx512.hpp: 4, 8 and 16 lanes) against the scalar formulas they share and against
// recursive-direction: each lane's filtered side (value bits and certain flag, exact ties
// included), the block reject (exactly the scalar miss rule, over groups of two and four
// blocks), and leafblock-direction's hits on those lanes, laid out and gathered, closest
// and any hit, bit-identical to recursive-direction's; the packet classification on those
// lanes (bit-identical to the portable loop) and the packet variants' hits on them. The lane code is compiled once per
// instruction set (tests/leaf_lanes_isa.cpp); a set this CPU lacks is skipped, by name.
#include <gtest/gtest.h>

#include <bit>
#include <string>
#include <vector>

#include "kdtrav/kdtrav.hpp"
#include "leaf_lanes_isa.hpp"
#include "scene.hpp"  // support::PreparedVariant
#include "testkit/describe.hpp"
#include "testkit/rays.hpp"
#include "testkit/reference.hpp"
#include "testkit/rng.hpp"
#include "testkit/scenes.hpp"
#include "testkit/trees.hpp"

namespace kdtrav::lanes_test {
namespace {

using namespace kdtrav::detail;

#if defined(KDTRAV_TEST_WIDE_ISAS)
struct Isa {
    IsaLanes lanes;
    bool supported;
};
std::vector<Isa> isas() {
    return {{sse2::lanes(), true},
            {avx2::lanes(), bool(__builtin_cpu_supports("avx2"))},
            {avx512::lanes(), bool(__builtin_cpu_supports("avx512f"))}};
}

class LeafLanes : public ::testing::TestWithParam<int> {
protected:
    IsaLanes lanes() {
        const Isa isa = isas()[static_cast<std::size_t>(GetParam())];
        skipped_ = !isa.supported;
        return isa.lanes;
    }
    bool skipped_ = false;
};

#define KDTRAV_LANES_OR_SKIP(l) \
    const IsaLanes l = lanes(); \
    if (skipped_) GTEST_SKIP() << l.name << ": this CPU does not have the instruction set"

// Each lane's filtered side equals the scalar one: the value's bits and the certain flag,
// also where |value| equals the bound exactly (every fourth lane: a tie, not certain).
TEST_P(LeafLanes, FilteredSideEqualsTheScalarOne) {
    KDTRAV_LANES_OR_SKIP(l);
    testkit::Rng rng(77);
    const auto any = [&] {
        const float m = rng.uniform(-1.0f, 1.0f);
        switch (rng.below(4)) {
            case 0: return m;
            case 1: return m * 0x1p-120f;
            case 2: return 0.0f;
            default: return m * 0x1p30f;
        }
    };
    const std::size_t n = 16 * 5000;
    std::vector<ShearedVertex> a(n), b(n);
    for (std::size_t i = 0; i < n; ++i) {
        a[i] = {any(), any(), any(), std::abs(any()), std::abs(any())};
        b[i] = {any(), any(), any(), std::abs(any()), std::abs(any())};
        if (i % 4 == 3) {  // with zero scales the bound is kShearAbsolute, and x_a·y_b is it
            a[i] = {1.0f, 0.0f, 0.0f, 1.0f, 0.0f};
            b[i] = {0.0f, i % 8 == 3 ? kShearAbsolute : -kShearAbsolute, 0.0f, 1.0f, 0.0f};
        }
    }
    std::vector<float> value(n);
    std::vector<char> certain_bytes(n);
    bool* certain = reinterpret_cast<bool*>(certain_bytes.data());
    l.filtered_sides(a.data(), b.data(), n, value.data(), certain);
    std::size_t certain_count = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const FilteredSide s = filtered_side<ProvenEdgeFilter>(a[i], b[i]);
        ASSERT_TRUE(testkit::same_bits(value[i], s.value)) << l.name << ", lane " << i % l.width << " of input " << i;
        ASSERT_EQ(certain[i], s.certain) << l.name << ", lane " << i % l.width << " of input " << i
                                         << (i % 4 == 3 ? " (a tie)" : "");
        certain_count += s.certain;
    }
    EXPECT_GT(certain_count, n / 4);
    EXPECT_LT(certain_count, n);
}

struct Case {
    std::string name;
    testkit::TestTree built;
};

std::vector<Case> cases() {
    std::vector<Case> out;
    for (testkit::NamedScene& s : testkit::standard_scenes())
        out.push_back({s.name, testkit::build_test_tree(std::move(s.triangles))});
    out.push_back({"soup_3001", testkit::build_test_tree(testkit::random_soup(31, 3001))});
    BuildConfig big_leaves;
    big_leaves.traversal_cost = 40.0f;  // few, large leaves: groups of 8 and 16 lanes within one leaf
    out.push_back({"soup_1500_big_leaves", testkit::build_test_tree(testkit::random_soup(33, 1500), big_leaves)});
    return out;
}

std::vector<Ray> rays_for(const Case& c, std::size_t count) {
    const std::span<const Triangle> tris(c.built.triangles);
    std::vector<Ray> rays = testkit::with_odd_direction_components(testkit::mixed_rays(9, c.built.tree(), tris, count));
    testkit::Rng rng(1009);
    for (const Ray& r : testkit::edge_rays(rng, tris, count / 4)) rays.push_back(r);
    for (const Ray& r : testkit::malformed_rays()) rays.push_back(r);
    return rays;
}

// The reject over a group of blocks: exactly the lanes where the scalar miss rule fires.
TEST_P(LeafLanes, RejectIsTheScalarMissRule) {
    KDTRAV_LANES_OR_SKIP(l);
    std::uint64_t rejected = 0, tested = 0;
    for (const Case& c : cases()) {
        ASSERT_TRUE(c.built.ok());
        const std::span<const Triangle> tris(c.built.triangles);
        const std::size_t groups = tris.size() / l.width;
        std::vector<TriangleBlock> blocks(groups * l.width / kBlockLanes);
        for (std::size_t k = 0; k < groups * l.width; ++k) blocks[k / 4].set(k % 4, tris[k]);
        std::vector<unsigned> misses(groups);
        for (const Ray& ray : rays_for(c, 60)) {
            if (!is_well_formed(ray)) continue;
            const TrianglePrecomputed p(ray);
            l.misses(p, blocks.data(), groups, misses.data());
            for (std::size_t k = 0; k < groups * l.width; ++k) {
                const auto shear = [&](const Vec3& v) { return detail::shear(v, p.org, p.kx, p.ky, p.kz, p.sx, p.sy); };
                const ShearedVertex a = shear(tris[k].v0), v1 = shear(tris[k].v1), v2 = shear(tris[k].v2);
                const FilteredSide su = filtered_side<ProvenEdgeFilter>(v2, v1);
                const FilteredSide sw = filtered_side<ProvenEdgeFilter>(v1, a);
                const FilteredSide sv = filtered_side<ProvenEdgeFilter>(a, v2);
                const bool rule = opposite(su, sw) || opposite(sv, su) || opposite(sv, sw);
                const bool lane_rejected = (misses[k / l.width] >> (k % l.width)) & 1u;
                ASSERT_EQ(lane_rejected, rule)
                    << l.name << ", " << c.name << ", triangle " << k << ", " << testkit::describe(ray);
                rejected += lane_rejected;
                ++tested;
            }
        }
    }
    EXPECT_GT(rejected, tested / 2) << "most tests are such misses";
}

// leafblock-direction on these lanes, blocks laid out and gathered: recursive-direction's
// hits, bit for bit.
TEST_P(LeafLanes, TracesLikeRecursiveDirection) {
    KDTRAV_LANES_OR_SKIP(l);
    std::size_t compared = 0;
    for (const Case& c : cases()) {
        const std::span<const Triangle> tris(c.built.triangles);
        const support::PreparedVariant<LeafblockDirection> laid_out(c.built.tree(), tris), gathered(c.built.tree());
        const support::PreparedVariant<RecursiveDirection> reference(c.built.tree());
        ASSERT_EQ(laid_out.status, Status::ok);
        ASSERT_EQ(gathered.status, Status::ok);
        const std::vector<Ray> rays = rays_for(c, 400);
        std::vector<Hit> closest(rays.size()), any(rays.size());
        for (const auto* data : {&laid_out.data, &gathered.data}) {
            l.trace(*data, tris, rays, closest, any);
            for (std::size_t i = 0; i < rays.size(); ++i) {
                const Hit want = kdtrav::trace<RecursiveDirection>(reference.data, tris, rays[i]);
                const Hit want_any = kdtrav::trace<RecursiveDirection, Query::any_hit>(reference.data, tris, rays[i]);
                const char* how = data == &laid_out.data ? "laid out" : "gathered";
                ASSERT_TRUE(testkit::same_hit(closest[i], want))
                    << l.name << ", " << how << ", " << c.name << ": " << testkit::describe(rays[i]);
                ASSERT_EQ(any[i].found(), want_any.found())
                    << l.name << ", " << how << ", " << c.name << ", any hit: " << testkit::describe(rays[i]);
                ++compared;
            }
        }
    }
    EXPECT_GT(compared, 1000u);
}

// The packet classification on these lanes: every lane's near exit and far entry (bits)
// and its near and far flags equal the portable loop's (the scalar formulas), for
// packets with tiny, huge, zero and NaN-making direction components, lanes in the plane,
// and lanes whose interval touches the near or the far child in exactly one point.
TEST_P(LeafLanes, PacketCrossingEqualsThePortableOne) {
    KDTRAV_LANES_OR_SKIP(l);
    testkit::Rng rng(4242);
    const auto component = [&] {
        const float m = rng.uniform(-1.0f, 1.0f);
        switch (rng.below(8)) {
            case 0: return m * 0x1p-140f;  // tiny: the reciprocal is infinite, the product NaN or inf
            case 1: return m * 0x1p100f;   // huge: the reciprocal is subnormal or zero
            case 2: return 0.0f;
            default: return m;
        }
    };
    const std::size_t n = 20000;
    std::vector<PacketRays<16>> rays(n);
    std::vector<LaneIntervals<16>> t(n);
    std::vector<Node> nodes(n);
    std::size_t touching = 0;
    for (std::size_t k = 0; k < n; ++k) {
        const int axis = static_cast<int>(rng.below(3));
        const float split = rng.uniform(-2.0f, 2.0f);
        nodes[k] = Node::inner(axis, split, 2);
        for (std::uint32_t i = 0; i < 16; ++i) {
            Ray r{{rng.uniform(-2.0f, 2.0f), rng.uniform(-2.0f, 2.0f), rng.uniform(-2.0f, 2.0f)},
                  {component(), component(), component()},
                  0.0f,
                  10.0f};
            if (rng.below(8) == 0) r.org[axis] = split;  // in the plane
            const RayPrecomputed pre(r);
            rays[k].set(i, pre);
            const float a = rng.uniform(0.0f, 4.0f), b = rng.uniform(0.0f, 4.0f);
            t[k].t0[i] = a < b ? a : b;
            t[k].t1[i] = a < b ? b : a;
            // Some lanes touch a child in one point: t0 == the near exit, or t1 == the far entry.
            const TInterval w = widen_split_distance(pre.distance_to_plane(axis, split));
            if (i % 4 == 1 && w.hi == w.hi) t[k].t0[i] = w.hi, t[k].t1[i] = w.hi + 1.0f, ++touching;
            if (i % 4 == 2 && w.lo == w.lo) t[k].t1[i] = w.lo, t[k].t0[i] = w.lo - 1.0f, ++touching;
        }
    }
    std::vector<PacketCrossing<16>> got(n);
    l.crossings(rays.data(), t.data(), nodes.data(), n, got.data());
    std::size_t near_and_far = 0;
    for (std::size_t k = 0; k < n; ++k) {
        const PacketCrossing<16> want = cross_split_portable(rays[k], nodes[k], t[k], kAllLanes<16>);
        ASSERT_EQ(got[k].near, want.near) << l.name << ", packet " << k;
        ASSERT_EQ(got[k].far, want.far) << l.name << ", packet " << k;
        for (std::uint32_t i = 0; i < 16; ++i) {
            ASSERT_TRUE(testkit::same_bits(got[k].near_t1[i], want.near_t1[i]))
                << l.name << ", packet " << k << " lane " << i;
            ASSERT_TRUE(testkit::same_bits(got[k].far_t0[i], want.far_t0[i]))
                << l.name << ", packet " << k << " lane " << i;
        }
        near_and_far += static_cast<std::size_t>(std::popcount(want.near & want.far));
    }
    EXPECT_GT(touching, n * 4);
    EXPECT_GT(near_and_far, n);  // lanes crossing the plane (both children) are common
}

// The packet variants on these lanes: every ray's closest hit is recursive-direction's,
// bit for bit, and its any hit finds a hit exactly when recursive-direction's does, in
// packets of the mixed rays as they come (several octants and malformed rays per packet)
// and in coherent bundles (one origin, directions a little apart).
TEST_P(LeafLanes, PacketsTraceLikeRecursiveDirection) {
    KDTRAV_LANES_OR_SKIP(l);
    std::size_t compared = 0;
    for (const Case& c : cases()) {
        const std::span<const Triangle> tris(c.built.triangles);
        const support::PreparedVariant<Packet4> prepared(c.built.tree());
        const support::PreparedVariant<RecursiveDirection> reference(c.built.tree());
        ASSERT_EQ(prepared.status, Status::ok);
        std::vector<Ray> rays = rays_for(c, 160);
        const std::size_t mixed = rays.size();
        for (std::size_t k = 0; k < mixed; k += 7)
            for (std::uint32_t i = 0; i < 16; ++i) {
                Ray r = rays[k];
                r.dir[i % 3] += 0x1p-9f * static_cast<float>(i) * (abs(r.dir[i % 3]) + 0.01f);
                rays.push_back(r);
            }
        rays.resize(rays.size() / 16 * 16);
        std::vector<Hit> closest(rays.size()), any(rays.size());
        for (std::size_t v = 0; v < IsaLanes::kPacketVariants; ++v) {
            l.packets(v, prepared.data, tris, rays, closest, any);
            for (std::size_t i = 0; i < rays.size(); ++i) {
                const Hit want = kdtrav::trace<RecursiveDirection>(reference.data, tris, rays[i]);
                const Hit want_any = kdtrav::trace<RecursiveDirection, Query::any_hit>(reference.data, tris, rays[i]);
                ASSERT_TRUE(testkit::same_hit(closest[i], want))
                    << l.name << ", packet variant " << v << ", " << c.name << ": " << testkit::describe(rays[i]);
                ASSERT_EQ(any[i].found(), want_any.found()) << l.name << ", packet variant " << v << ", " << c.name
                                                            << ", any hit: " << testkit::describe(rays[i]);
                ++compared;
            }
        }
    }
    EXPECT_GT(compared, 10000u);
}

INSTANTIATE_TEST_SUITE_P(Isas, LeafLanes, ::testing::Values(0, 1, 2), [](const auto& info) {
    return std::string(isas()[static_cast<std::size_t>(info.param)].lanes.name);
});
#else
TEST(LeafLanes, OnlyOnX86) { GTEST_SKIP() << "the AVX2 and AVX-512 lanes are x86-64 code"; }
#endif

}  // namespace
}  // namespace kdtrav::lanes_test
