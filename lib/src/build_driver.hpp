// SPDX-License-Identifier: Apache-2.0
// The builder's driver, shared by every split method: a depth-first loop over a stack
// of pending nodes that emits nodes in depth-first order, decides leaf or split by the
// SAH, keeps every split within the reference and node budgets, and reports progress.
// What differs between methods, how a node's triangles are represented, how the best
// plane is found and how they are divided, is the Primitives strategy:
//
//   void carve(Carver&, Node*& nodes);                          // nodes: max_nodes, first
//   std::uint32_t init_root();                                  // the root's base
//   bool room_to_search(const PendingNode&, std::uint32_t reserved_nodes);
//   bool room_to_split(const PendingNode&, const SplitCandidate&, std::uint32_t reserved_nodes);
//   SplitCandidate find_split(const PendingNode&);            // axis < 0: none
//   ChildLayout divide(const PendingNode&, const SplitCandidate&, const Box& left, const Box& right);
//   void write_references(const PendingNode&, std::uint32_t* out);  // node.count ids
//
// Primitives keep the pending nodes' data as a stack too: a node's data starts at its
// `base`, and divide() replaces the parent's data with the right child's followed by the
// left child's (the left child is built next). A method that keeps the output nodes and
// its working data in one pool (the sweep) answers room_to_search and room_to_split:
// whether searching, then splitting, fits beside `reserved_nodes` nodes (those emitted and
// one for each pending node); where not, the node becomes a leaf, as with the budgets.
// Internal to the library.
#pragma once
#include <cstdint>
#include <cstring>

#include "arena.hpp"
#include "kdtrav/build.hpp"
#include "sah.hpp"

namespace kdtrav::detail {

struct BuildLimits {
    std::uint32_t triangles, max_refs, max_nodes, max_depth;
};

inline BuildLimits build_limits(std::size_t n, const BuildConfig& config) {
    BuildLimits l;
    l.triangles = static_cast<std::uint32_t>(n);
    l.max_refs = static_cast<std::uint32_t>(max_references(n, config));
    const std::uint64_t nodes = 2ull * l.max_refs + 1;
    l.max_nodes = static_cast<std::uint32_t>(nodes < kMaxNodes ? nodes : kMaxNodes);
    l.max_depth = resolved_max_depth(n, config);
    return l;
}

// A node whose subtree is still to be built.
struct PendingNode {
    std::uint32_t parent;  // inner node to patch with this node's index, or kNoParent
    std::uint32_t depth;
    std::uint32_t count;  // triangles
    std::uint32_t base;   // where the Primitives keep this node's data
    // References this subtree may hold at most. The root gets the whole budget and a
    // split divides its node's allowance between the children in proportion to their
    // triangle counts, so a tight budget coarsens the tree evenly instead of turning
    // whatever is built last into one huge leaf. Allowances of pending nodes and emitted
    // leaves never add up to more than the budget, which bounds every arena array.
    std::uint64_t allowance;
    Box cell;
    double weight;  // share of the build this subtree stands for, for progress reports
};
inline constexpr std::uint32_t kNoParent = 0xFFFFFFFFu;

struct ChildLayout {
    std::uint32_t left_count, right_count, left_base, right_base;
};

// The driver's arrays: the output tree and the pending-node stack. The nodes come from
// the Primitives' carve(), which puts them at the arena's start.
struct DriverArrays {
    Node* nodes = nullptr;
    std::uint32_t* refs = nullptr;
    PendingNode* pending = nullptr;

    void carve(Carver& c, const BuildLimits& l) {
        refs = c.take<std::uint32_t>(l.max_refs);
        pending = c.take<PendingNode>(kMaxTreeDepth + 2);  // one right sibling per level
    }
};

template <class Primitives>
class BuildDriver {
public:
    BuildDriver(const BuildConfig& config, const BuildLimits& limits, const DriverArrays& arrays,
                Primitives& primitives)
        : config_(config), limits_(limits), out_(arrays), primitives_(primitives) {}

    BuildResult run(const Box& bounds) {
        const std::uint32_t root_base = primitives_.init_root();
        out_.pending[pending_count_++] = {kNoParent, 0, limits_.triangles, root_base, limits_.max_refs, bounds, 1.0};
        while (pending_count_ > 0) {
            // A copy: splitting pushes children into the slot this node occupied.
            const PendingNode node = out_.pending[--pending_count_];
            process(node);
        }
        return finish(bounds);
    }

private:
    void process(const PendingNode& node) {
        const std::uint32_t index = nodes_used_++;
        if (node.parent != kNoParent) {
            const Node& p = out_.nodes[node.parent];
            out_.nodes[node.parent] = Node::inner(p.axis(), p.split(), index);
        }
        SplitCandidate best;
        if (node.count > 0 && node.depth < limits_.max_depth && node.cell.surface_area() > 0.0) {
            if (!primitives_.room_to_search(node, nodes_used_ + pending_count_)) {
                budget_exhausted_ = true;
                return make_leaf(node, index);
            }
            best = primitives_.find_split(node);
        }
        const double leaf_cost = static_cast<double>(config_.intersection_cost) * node.count;
        if (best.axis < 0 || !(best.cost < leaf_cost)) return make_leaf(node, index);
        if (!split_fits(node, best)) {
            budget_exhausted_ = true;
            return make_leaf(node, index);
        }
        split(node, index, best);
    }

    // A split is taken only if the references it may add fit the node's allowance, the
    // nodes fit the node budget and the method's working data fits, so every array is big
    // enough by construction.
    bool split_fits(const PendingNode& node, const SplitCandidate& split) const {
        const std::uint64_t refs = std::uint64_t{split.left_count} + split.right_count;
        const std::uint64_t nodes = std::uint64_t{nodes_used_} + pending_count_ + 2;
        return refs <= node.allowance && nodes <= limits_.max_nodes &&
               primitives_.room_to_split(node, split, static_cast<std::uint32_t>(nodes));
    }

    void split(const PendingNode& node, std::uint32_t index, const SplitCandidate& split) {
        out_.nodes[index] = Node::inner(split.axis, split.pos, 0);  // right child patched later
        Box left_cell = node.cell, right_cell = node.cell;
        left_cell.hi[split.axis] = split.pos;
        right_cell.lo[split.axis] = split.pos;
        const ChildLayout c = primitives_.divide(node, split, left_cell, right_cell);

        const std::uint64_t total = std::uint64_t{c.left_count} + c.right_count;
        // floor(allowance * left / total) >= left because allowance >= total, and the
        // right child's remainder >= right likewise.
        const std::uint64_t left_allowance = total > 0 ? node.allowance * c.left_count / total : node.allowance / 2;
        const double left_weight =
            total > 0 ? node.weight * static_cast<double>(c.left_count) / static_cast<double>(total) : node.weight / 2;
        const std::uint32_t depth = node.depth + 1;
        out_.pending[pending_count_++] = {index,
                                          depth,
                                          c.right_count,
                                          c.right_base,
                                          node.allowance - left_allowance,
                                          right_cell,
                                          node.weight - left_weight};
        out_.pending[pending_count_++] = {kNoParent,      depth,     c.left_count, c.left_base,
                                          left_allowance, left_cell, left_weight};
    }

    void make_leaf(const PendingNode& node, std::uint32_t index) {
        out_.nodes[index] = Node::leaf(refs_used_, node.count);
        primitives_.write_references(node, out_.refs + refs_used_);
        refs_used_ += node.count;
        depth_ = node.depth > depth_ ? node.depth : depth_;
        report_progress(node.weight);
    }

    void report_progress(double weight) {
        done_ += weight;
        if (!config_.progress) return;
        const float f = static_cast<float>(done_ < 1.0 ? done_ : 1.0);
        if (f >= reported_ + 0.01f) {
            reported_ = f;
            config_.progress(config_.progress_context, f);
        }
    }

    // Moves the references down next to the nodes: the tree is one contiguous block.
    BuildResult finish(const Box& bounds) {
        Node* nodes = out_.nodes;
        auto* refs = reinterpret_cast<std::uint32_t*>(nodes + nodes_used_);
        std::memmove(refs, out_.refs, sizeof(std::uint32_t) * refs_used_);
        BuildResult r;
        r.bytes_used = sizeof(Node) * nodes_used_ + sizeof(std::uint32_t) * refs_used_;
        r.budget_exhausted = budget_exhausted_;
        r.tree.nodes = {nodes, nodes_used_};
        r.tree.references = {refs, refs_used_};
        r.tree.bounds = bounds;
        r.tree.depth = depth_;
        r.tree.primitive_count = limits_.triangles;
        if (config_.progress) config_.progress(config_.progress_context, 1.0f);
        return r;
    }

    const BuildConfig& config_;
    BuildLimits limits_;
    DriverArrays out_;
    Primitives& primitives_;
    std::uint32_t pending_count_ = 0;
    std::uint32_t nodes_used_ = 0;
    std::uint32_t refs_used_ = 0;
    std::uint32_t depth_ = 0;
    bool budget_exhausted_ = false;
    double done_ = 0.0;
    float reported_ = 0.0f;
};

}  // namespace kdtrav::detail
