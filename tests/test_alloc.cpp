// SPDX-License-Identifier: Apache-2.0
// Zero heap allocations (docs/contract.md section 1): building runs in caller memory, and
// traversal allocates nothing. Counted with tests/support/alloc_counter, which sees
// operator new and (outside sanitizer builds) malloc and friends of this thread.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <memory>
#include <new>
#include <string>
#include <thread>
#include <vector>

#include "kdtrav/kdtrav.hpp"
#include "scene.hpp"  // support::PreparedVariant
#include "support/alloc_counter.hpp"
#include "testkit/rays.hpp"
#include "testkit/scenes.hpp"
#include "testkit/trees.hpp"
#include "testkit/variant_types.hpp"

namespace kdtrav {
namespace {

namespace ac = test::alloc_counter;

// Keeps the optimizer from deleting an allocation whose result is unused.
void escape(void* p) { asm volatile("" : : "g"(p) : "memory"); }

// ---------------------------------------------------------------------------------
// The counter itself: it must see allocations (else every == 0 below proves nothing),
// and forward them correctly.

TEST(AllocCounter, SeesEveryAllocationFunction) {
    ac::Scope scope;
    {
        int* a = new int(1);
        escape(a);
        delete a;
    }
    scope.stop();
    EXPECT_GE(scope.allocations(), 1u) << "operator new is not counted";
    EXPECT_GE(scope.deallocations(), 1u) << "operator delete is not counted";

    struct alignas(64) Wide {
        char c[64];
    };
    ac::Scope aligned;
    {
        auto* w = new Wide;
        escape(w);
        EXPECT_EQ(reinterpret_cast<std::uintptr_t>(w) % 64, 0u);
        delete w;
        auto* arr = new Wide[3];
        escape(arr);
        delete[] arr;
        auto* nt = new (std::nothrow) int[10];
        escape(nt);
        delete[] nt;
    }
    aligned.stop();
    EXPECT_GE(aligned.allocations(), 3u);

    if (!ac::counts_malloc()) GTEST_SKIP() << "sanitizer build: only operator new is counted";
    ac::Scope c_functions;
    {
        void* m = std::malloc(40);
        escape(m);
        void* c = std::calloc(4, 10);
        escape(c);
        m = std::realloc(m, 4000);
        escape(m);
        void* al = std::aligned_alloc(256, 512);
        escape(al);
        EXPECT_EQ(reinterpret_cast<std::uintptr_t>(al) % 256, 0u);
        void* pm = nullptr;
        EXPECT_EQ(posix_memalign(&pm, 128, 100), 0);
        escape(pm);
        EXPECT_EQ(reinterpret_cast<std::uintptr_t>(pm) % 128, 0u);
        std::free(m);
        std::free(c);
        std::free(al);
        std::free(pm);
    }
    c_functions.stop();
    EXPECT_GE(c_functions.allocations(), 5u);
    EXPECT_GE(c_functions.deallocations(), 4u);
}

TEST(AllocCounter, ForwardsCorrectly) {
    // Memory crosses between the C and C++ entry points and libc's own callers.
    char* s = strdup("kd-tree");  // allocated inside libc
    escape(s);
    EXPECT_STREQ(s, "kd-tree");
    std::free(s);
    std::vector<std::string> v;
    for (int i = 0; i < 1000; ++i) v.push_back(std::string(100 + i % 7, 'x'));
    v.clear();
    v.shrink_to_fit();
    void* big = std::malloc(std::size_t{64} << 20);  // mmap-backed in glibc
    ASSERT_NE(big, nullptr);
    std::memset(big, 1, 4096);
    big = std::realloc(big, std::size_t{1} << 10);
    ASSERT_NE(big, nullptr);
    std::free(big);
    std::free(nullptr);
    delete static_cast<int*>(nullptr);
}

TEST(AllocCounter, CountsOnlyTheCallingThread) {
    std::atomic<int> phase{0};
    std::thread worker([&] {
        while (phase.load() != 1) {}
        for (int i = 0; i < 100; ++i) {
            void* p = std::malloc(64);
            escape(p);
            std::free(p);
            int* q = new int(i);
            escape(q);
            delete q;
        }
        phase.store(2);
    });
    ac::Scope scope;
    phase.store(1);
    while (phase.load() != 2) {}
    scope.stop();
    worker.join();
    EXPECT_EQ(scope.allocations(), 0u);
}

// ---------------------------------------------------------------------------------
// The library.

TEST(ZeroAllocation, Build) {
    for (const testkit::NamedScene& s : testkit::standard_scenes()) {
        for (int variant = 0; variant < 3; ++variant) {
            BuildConfig config;
            config.traversal_cost = variant == 1 ? 1.0f : 15.0f;
            if (variant == 2) config.method = SplitMethod::binned;
            std::vector<std::byte> arena(required_bytes(s.triangles.size(), config));
            std::vector<std::byte> small(arena.size() / 2);
            ac::Scope scope;
            const std::size_t need = required_bytes(s.triangles.size(), config);
            const BuildResult r = build(s.triangles, arena, config);
            const BuildResult too_small = build(s.triangles, small, config);
            const Status valid = validate_tree(r.tree);
            const TreeStatistics stats = tree_statistics(r.tree, config.traversal_cost, config.intersection_cost);
            const std::uint32_t depth = measure_depth(r.tree.nodes);
            scope.stop();
            EXPECT_EQ(scope.allocations(), 0u) << s.name;
            ASSERT_EQ(r.status, Status::ok) << s.name;
            EXPECT_EQ(too_small.status, Status::arena_too_small);
            EXPECT_EQ(valid, Status::ok);
            EXPECT_EQ(need, arena.size());
            EXPECT_EQ(stats.inner_nodes + stats.leaves, r.tree.nodes.size());
            EXPECT_EQ(depth, r.tree.depth);
        }
    }
}

TEST(ZeroAllocation, BuildRejectingInput) {
    std::vector<Triangle> tris = testkit::random_soup(4, 30);
    tris[17].v1[2] = std::numeric_limits<float>::quiet_NaN();
    std::vector<std::byte> arena(required_bytes(tris.size(), BuildConfig{}));
    ac::Scope scope;
    const BuildResult r = build(tris, arena);
    scope.stop();
    EXPECT_EQ(scope.allocations(), 0u);
    EXPECT_EQ(r.status, Status::invalid_triangle);
}

template <class V>
class ZeroAllocationTraversal : public ::testing::Test {};
TYPED_TEST_SUITE(ZeroAllocationTraversal, testkit::GTestTypes<Variants>::type, testkit::VariantTestName);

TYPED_TEST(ZeroAllocationTraversal, PrepareAndTrace) {
    using V = TypeParam;
    for (const testkit::NamedScene& s : testkit::standard_scenes()) {
        const testkit::TestTree t = testkit::build_test_tree(s.triangles);
        ASSERT_TRUE(t.ok());
        const std::vector<Ray> rays = testkit::mixed_rays(7, t.tree(), t.triangles, 400);
        std::vector<Ray> all = rays;
        for (const Ray& r : testkit::malformed_rays()) all.push_back(r);
        // Auxiliary memory comes from the caller: allocate it before counting.
        std::vector<std::byte> aux(V::aux_bytes(t.tree()));
        typename V::Data data{};

        ac::Scope scope;
        const Status prepared = V::prepare(t.tree(), aux, data);
        std::uint64_t found = 0;
        TraversalStats total;
        if (prepared == Status::ok) {
            for (const Ray& ray : all) {
                TraversalStats stats;
                found += kdtrav::trace<V, Query::closest_hit>(data, t.triangles, ray, stats).found();
                NullObserver none;
                found += kdtrav::trace<V, Query::any_hit>(data, t.triangles, ray, none).found();
                total.add(stats);
            }
        }
        scope.stop();
        ASSERT_EQ(prepared, Status::ok) << V::name << " on " << s.name;
        EXPECT_EQ(scope.allocations(), 0u) << V::name << " on " << s.name;
        escape(&found);
    }
}

}  // namespace
}  // namespace kdtrav
