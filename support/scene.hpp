// SPDX-License-Identifier: Apache-2.0
// A built scene on the host: the triangles, the arena the builder filled, and the tree.
// Also prepared variants, owning their auxiliary memory.
#pragma once
#include <cstddef>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "kdtrav/kdtrav.hpp"
#include "mesh.hpp"

namespace kdtrav::support {

// Memory handed to the builder. Not zero-filled: the builder writes everything it reads,
// and filling a few hundred megabytes first would cost more than some builds.
class ArenaBuffer {
public:
    void resize(std::size_t bytes) {
        memory_.reset(new std::byte[bytes]);
        size_ = bytes;
    }
    std::size_t size() const { return size_; }
    operator std::span<std::byte>() const { return {memory_.get(), size_}; }

private:
    std::unique_ptr<std::byte[]> memory_;
    std::size_t size_ = 0;
};

struct BuiltScene {
    std::vector<Triangle> triangles;
    ArenaBuffer arena;
    BuildResult result;
    double build_seconds = 0.0;

    const TreeView& tree() const { return result.tree; }
};

// Builds a tree over mesh triangles; on failure returns false with a message naming
// the triangle (index and reason) or the memory needed.
bool build_scene(std::vector<Triangle> triangles, const BuildConfig& config, BuiltScene& out, std::string& error,
                 bool show_progress = false);

// A variant prepared for one tree, owning the auxiliary memory it asked for.
template <class V>
struct PreparedVariant {
    std::vector<std::byte> aux;
    typename V::Data data{};
    Status status = Status::ok;

    explicit PreparedVariant(const TreeView& tree) : aux(V::aux_bytes(tree)) { status = V::prepare(tree, aux, data); }

    // With the mesh the tree was built over, for a variant that lays out data of the mesh
    // too (leafblock-direction's blocks); any other variant is prepared from the tree.
    PreparedVariant(const TreeView& tree, std::span<const Triangle> mesh) {
        if constexpr (requires { V::prepare(tree, mesh, std::span<std::byte>{}, data); }) {
            aux.resize(V::block_bytes(tree));
            status = V::prepare(tree, mesh, aux, data);
        } else {
            aux.resize(V::aux_bytes(tree));
            status = V::prepare(tree, aux, data);
        }
    }
};

}  // namespace kdtrav::support
