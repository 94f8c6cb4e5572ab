// SPDX-License-Identifier: Apache-2.0
// The leaf test over leaf blocks (detail/leaf_blocks.hpp): 4, 8 or 16 triangles at a time
// (the lane type's width), an early reject in SIMD, and the scalar triangle test for every
// lane not rejected.
//
// THE REJECT. The scalar test (triangle.hpp, intersect) returns a miss as soon as two of
// the three edge values have certain opposite signs (detail::opposite), before it looks
// at t or at the uncertain edges; most tests end there. The block reject computes the
// shear and the three filtered sides of a block's triangles with the same templates
// (detail/edge_side.hpp: shear, filtered_side) on SIMD lanes, so each lane's values and
// certain flags are the scalar ones, and rejects the lanes where some pair is opposite:
// exactly the triangles on which intersect() returns a miss by that rule (it evaluates
// all three sides when the first pair is not opposite; evaluating the third anyway
// changes nothing). Every other lane in the leaf goes to intersect() itself, so t, u, v,
// the exact fallback and the tie-break are the scalar test's by construction, and the
// answers are bit-identical to recursive-direction's.
//
// ONE ALGORITHM, ONE HEADER PER INSTRUCTION SET. The reject and the leaf loop are templates
// over a `Lanes` struct (a lane type, its width, and how to read a row of that many lanes):
// sse2::Lanes (lanes_sse2.hpp, four lanes, one block), avx2::Lanes (eight, two consecutive
// blocks) and avx512::Lanes (sixteen, four), each defined only where the translation unit
// is compiled for its instruction set. BaselineLanes is what the target has without
// flags: SSE2 on x86-64, NoLanes elsewhere. Where there are no lanes (the Cortex-M4F
// build) nothing is rejected early: every lane goes to intersect(), which is the same
// decision, and the blocks still give each leaf's triangles in order, without the
// reference -> triangle indirection.
//
// The observer sees what the per-primitive leaf loop (detail/query_context.hpp) shows it:
// every primitive of the leaf in order, up to the first hit of an any-hit query.
#pragma once
#include <bit>
#include <cstdint>
#include <type_traits>

#include "kdtrav/detail/lanes_avx2.hpp"
#include "kdtrav/detail/lanes_avx512.hpp"
#include "kdtrav/detail/lanes_sse2.hpp"
#include "kdtrav/detail/leaf_blocks.hpp"
#include "kdtrav/detail/query_context.hpp"
#include "kdtrav/leaf_intersector.hpp"
#include "kdtrav/triangle.hpp"

namespace kdtrav::detail {

// No SIMD: blocks of four, none rejected early.
struct NoLanes {
    static constexpr std::uint32_t kWidth = kBlockLanes;
};

#if defined(KDTRAV_LANES_SSE2)
using BaselineLanes = sse2::Lanes;
#else
using BaselineLanes = NoLanes;
#endif

template <class Lanes>
concept SimdLanes = requires {
    typename Lanes::Float;
};

// A vertex (or the origin) as three lane values, for shear()'s V3.
template <class F>
struct Lanes3 {
    F e[3];
    KDTRAV_INLINE F operator[](int axis) const { return e[axis]; }
};

template <class F>
KDTRAV_INLINE Lanes3<F> operator-(const Lanes3<F>& a, const Lanes3<F>& b) {
    return {{a.e[0] - b.e[0], a.e[1] - b.e[1], a.e[2] - b.e[2]}};
}

// detail::opposite (triangle.hpp), lane by lane: both signs certain and different.
template <class F>
KDTRAV_INLINE auto opposite(const FilteredLanes<F>& a, const FilteredLanes<F>& b) {
    return a.certain & b.certain & (positive(a.value) ^ positive(b.value));
}

// intersect()'s miss rule on lanes, from the sheared vertices a, b, c of a triangle: bit i
// is set where two of the three filtered sides have certain opposite signs.
template <class F>
KDTRAV_INLINE unsigned miss_rule(const ShearedLanes<F>& a, const ShearedLanes<F>& b, const ShearedLanes<F>& c) {
    const auto su = filtered_side<ProvenEdgeFilter>(c, b);
    const auto sw = filtered_side<ProvenEdgeFilter>(b, a);
    const auto sv = filtered_side<ProvenEdgeFilter>(a, c);
    return bits(opposite(su, sw) | opposite(sv, su) | opposite(sv, sw));
}

// The per-ray constants of the reject: the origin and the vertices' rows picked in the
// shear's axis order (kx, ky, kz), so that the lanes' shear indexes 0, 1, 2.
template <class Lanes>
class BlockReject {
    using F = typename Lanes::Float;

public:
    static constexpr bool kRejects = true;

    explicit BlockReject(const TrianglePrecomputed& p)
        : org_{{p.org[p.kx], p.org[p.ky], p.org[p.kz]}}, sx_(p.sx), sy_(p.sy), k_{p.kx, p.ky, p.kz} {}

    // Bit i: lane i of the Lanes::kWidth / 4 blocks from `b` is certainly a miss of
    // intersect(), by its miss rule.
    KDTRAV_INLINE unsigned misses(const TriangleBlock* b) const {
        return miss_rule(sheared(b, 0), sheared(b, 1), sheared(b, 2));
    }

private:
    // A member, not a lambda: always inlined (a lambda is not, in some callers).
    KDTRAV_INLINE ShearedLanes<F> sheared(const TriangleBlock* b, int vertex) const {
        const Lanes3<F> v{
            {Lanes::row(b, 3 * vertex + k_[0]), Lanes::row(b, 3 * vertex + k_[1]), Lanes::row(b, 3 * vertex + k_[2])}};
        return shear(v, org_, 0, 1, 2, sx_, sy_);
    }

    Lanes3<F> org_;
    F sx_, sy_;
    int k_[3];
};

template <>
class BlockReject<NoLanes> {
public:
    static constexpr bool kRejects = false;
    explicit constexpr BlockReject(const TrianglePrecomputed&) {}
    constexpr unsigned misses(const TriangleBlock*) const { return 0; }
};

// Where a group of blocks (Lanes::kWidth lanes from reference `at`, a multiple of four)
// comes from: the laid-out blocks, or (a variant prepared from the tree alone) the mesh,
// gathered into scratch blocks as the walk reaches them, only when something will read
// their lanes.
struct LaidOutBlocks {
    const TriangleBlock* blocks;

    template <class Prims>
    KDTRAV_INLINE const TriangleBlock* group(std::uint32_t at, const Prims&, unsigned) {
        return blocks + at / kBlockLanes;
    }
    KDTRAV_INLINE Triangle triangle(const TriangleBlock* g, unsigned lane, std::uint32_t) const {
        return g[lane / kBlockLanes].triangle(lane % kBlockLanes);
    }
};

template <TriangleMesh Mesh, class Lanes>
struct GatheredBlocks {
    Mesh mesh;
    TriangleBlock scratch[Lanes::kWidth / kBlockLanes]{};

    // The lanes of `lanes` (primitives refs[at + i]); the others keep what they had:
    // finite floats, which the caller masks off.
    template <class Prims>
    KDTRAV_INLINE const TriangleBlock* group(std::uint32_t at, const Prims& refs, unsigned lanes) {
        if constexpr (BlockReject<Lanes>::kRejects)
            for (; lanes != 0; lanes &= lanes - 1) {
                const unsigned lane = static_cast<unsigned>(std::countr_zero(lanes));
                scratch[lane / kBlockLanes].set(lane % kBlockLanes, triangle_at(mesh, refs[at + lane]));
            }
        return scratch;
    }
    KDTRAV_INLINE Triangle triangle(const TriangleBlock*, unsigned, std::uint32_t prim) const {
        return triangle_at(mesh, prim);
    }
};

// The primitives 0, 1, 2, ... as a sequence of references (brute_force.hpp's order).
struct EveryPrimitive {
    constexpr std::uint32_t operator[](std::uint32_t i) const { return i; }
};

// The lanes of the `width` lanes starting at reference `at` that lie in [first, end).
constexpr unsigned lanes_in(std::uint32_t first, std::uint32_t end, std::uint32_t at, std::uint32_t width) {
    const std::uint32_t lo = first > at ? first - at : 0, hi = end - at < width ? end - at : width;
    return ((1u << hi) - 1u) & ~((1u << lo) - 1u);
}

template <class T>
inline constexpr bool kTriangleIntersector = false;
template <TriangleMesh Mesh>
inline constexpr bool kTriangleIntersector<TriangleIntersector<Mesh>> = true;

// A query whose leaves are tested over blocks: QueryContext with its visit_leaf replaced
// (the walks call visit_leaf on the context type they are given). Never a bounded query:
// a budget counts single tests, and the variant hands those to the per-primitive loop.
// A leaf is read in groups of Lanes::kWidth lanes from the block of its first reference
// (so a group may reach past the leaf, into the zero blocks at the end at most).
template <Query Q, class Test, class Observer, class Source, class Lanes>
struct BlockQuery : QueryContext<Q, Test, Observer> {
    using Base = QueryContext<Q, Test, Observer>;
    static_assert(!Base::kBounded);
    static_assert(Lanes::kWidth % kBlockLanes == 0 && Lanes::kWidth <= kBlockLanes * kMaxBlockGroup);
    // NullObserver ignores primitive_test: only the lanes not rejected need a reference.
    static constexpr bool kObserved = !std::is_same_v<Observer, NullObserver>;

    Source source;
    BlockReject<Lanes> reject;

    BlockQuery(const Base& base, const Source& s) : Base(base), source(s), reject(base.test.precomputed()) {}

    KDTRAV_INLINE void visit_leaf(std::uint32_t index, const Node& leaf, float t0, float t1) {
        this->observer.leaf(index, leaf, t0, t1);
        const std::uint32_t first = leaf.first_reference(), end = first + leaf.reference_count();
        if (first == end) return;  // most leaves a ray visits are empty (dragon: 8 of 9)
        test_references(first, end, this->tree.references.data());
    }

    // Hands the primitives refs[first, end) to the test in order, Lanes::kWidth lanes at a
    // time from the block of reference `first` (a pointer into the tree's references, or
    // EveryPrimitive); an any-hit query stops at its first hit.
    template <class Prims>
    KDTRAV_INLINE void test_references(std::uint32_t first, std::uint32_t end, const Prims& refs) {
        const float tmin = this->ray.tmin;  // read once, as QueryContext::visit_leaf does
        for (std::uint32_t at = first & ~(kBlockLanes - 1); at < end; at += Lanes::kWidth) {
            const unsigned in_leaf = lanes_in(first, end, at, Lanes::kWidth);
            const TriangleBlock* g = source.group(at, refs, in_leaf);
            const unsigned kept = in_leaf & ~reject.misses(g);
            for (unsigned lanes = kObserved ? in_leaf : kept; lanes != 0; lanes &= lanes - 1) {
                const unsigned lane = static_cast<unsigned>(std::countr_zero(lanes));
                const std::uint32_t prim = refs[at + lane];
                this->observer.primitive_test(prim);
                if (!((kept >> lane) & 1u)) continue;
                if (!test_into(this->test.precomputed(), source.triangle(g, lane, prim), prim, tmin, this->best))
                    continue;
                if constexpr (Q == Query::any_hit) return;
            }
        }
    }
};

}  // namespace kdtrav::detail
