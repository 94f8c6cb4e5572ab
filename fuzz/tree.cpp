// SPDX-License-Identifier: Apache-2.0
// Fuzz harness (b): bytes -> a TreeView (nodes, references, bounds straight from the
// bytes) -> validate_tree -> if accepted, prepare and trace every variant of the
// registry on rays from the bytes. Nothing may crash, read out of bounds or hang, and
// on any valid tree the visited cells must cover the segment (SC), the step and stack
// bounds must hold (T) and malformed rays must miss (BR). PC and D are not asked:
// references in a fuzzed tree need not follow the builder's rule (RC).
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "fuzz_bytes.hpp"
#include "properties.hpp"

namespace {

using namespace kdtrav;

struct FuzzTree {
    std::vector<Node> nodes;
    std::vector<std::uint32_t> references;
    std::vector<Triangle> triangles;
    TreeView view;
};

// Mostly structured (an axis, a grid split and a right-child offset per inner node, a
// reference range per leaf), sometimes raw 8-byte words, so both the validator's
// rejections and deep valid trees are reached.
FuzzTree decode(fuzz::Bytes& in) {
    FuzzTree t;
    const std::uint8_t header = in.byte();
    const bool raw = header & 0x80;
    const std::size_t node_count = 1 + in.byte() % 96;
    const std::size_t ref_count = in.byte() % 64;
    const std::uint32_t prim_count = 1 + in.byte() % 12;
    for (std::size_t i = 0; i < node_count; ++i) {
        if (raw) {
            const std::uint32_t w0 = in.word();
            t.nodes.push_back(Node::from_words(w0, in.word()));
            continue;
        }
        const std::uint8_t kind = in.byte();
        if ((kind & 3) == 3 || i + 2 >= node_count) {
            const std::uint32_t first = in.byte() % (ref_count + 1);
            t.nodes.push_back(Node::leaf(first, in.byte() % 8));
        } else {
            const float split = in.coordinate();
            const std::uint32_t span = static_cast<std::uint32_t>(node_count - i - 2);
            const std::uint32_t right = static_cast<std::uint32_t>(i) + 2 + in.byte() % (span ? span : 1);
            t.nodes.push_back(Node::inner(kind & 3, split, right));
        }
    }
    for (std::size_t i = 0; i < ref_count; ++i) t.references.push_back(in.byte() % (prim_count + (header & 1)));
    for (std::uint32_t i = 0; i < prim_count; ++i) t.triangles.push_back({in.point(), in.point(), in.point()});
    Box bounds{in.point(), in.point()};
    if (!(header & 2)) bounds = {min(bounds.lo, bounds.hi), max(bounds.lo, bounds.hi)};
    t.view.nodes = t.nodes;
    t.view.references = t.references;
    t.view.bounds = bounds;
    t.view.primitive_count = prim_count;
    t.view.depth = (header & 4) ? in.byte() % 70 : measure_depth(t.nodes);
    return t;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    fuzz::Bytes in(data, size);
    const FuzzTree t = decode(in);
    if (validate_tree(t.view) != Status::ok) return 0;
    const verify::TreeContext context(t.triangles, t.view);
    std::vector<Ray> rays;
    for (int i = 0; i < 4; ++i) rays.push_back(in.ray());
    const verify::PropertyMask mask{(1u << static_cast<int>(verify::Property::SC)) |
                                    (1u << static_cast<int>(verify::Property::T)) |
                                    (1u << static_cast<int>(verify::Property::BR))};
    verify::Tally tally;
    for_each_variant([&]<class V>() {
        const support::PreparedVariant<V> prepared(t.view);
        if (prepared.status != Status::ok) return;  // a variant may refuse a tree; it must not crash
        for (const Ray& r : rays) {
            const verify::RayContext ray_context(context, r);
            const auto run = verify::run_variant<V>(prepared, t.triangles, t.references.size(), r);
            verify::check_run(context, ray_context, run, mask, tally);
        }
    });
    if (!tally.ok()) {
        std::fprintf(stderr, "contract violation on a validated fuzzed tree (%zu nodes)\n%s", t.nodes.size(),
                     tally.summary().c_str());
        std::abort();
    }
    return 0;
}
