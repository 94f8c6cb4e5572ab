// SPDX-License-Identifier: Apache-2.0
// Embree 3 as a peer for `kdtrav bench --peer embree`: the same triangles and rays,
// traced with rtcIntersect1 / rtcOccluded1 or in packets with rtcIntersect4/8/16 /
// rtcOccluded4/8/16, as a performance baseline (TOOLCHAIN.md
// section 1). Embree headers stay inside embree_peer.cpp, so this header compiles with
// or without Embree; embree_available() says which.
#pragma once
#include <cstddef>
#include <memory>
#include <span>
#include <string>

#include "kdtrav/hit.hpp"
#include "kdtrav/query.hpp"
#include "kdtrav/ray.hpp"
#include "kdtrav/triangle.hpp"
#include "stopwatch.hpp"

namespace kdtrav::bench {

// True when Embree 3 was found at configure time.
bool embree_available();

// The Embree version string ("3.13.5"), or "built without Embree".
std::string embree_description();

// The widths EmbreePeer::trace takes: 1 (single rays), 4, 8 and 16.
bool is_embree_packet_width(int width);

class EmbreePeer {
public:
    // A device limited to one thread ("threads=1"), so build and trace times compare
    // with kdtrav's single-threaded ones. Null with error when Embree is unavailable or
    // the device cannot be created.
    static std::unique_ptr<EmbreePeer> create(std::string& error);
    ~EmbreePeer();
    EmbreePeer(const EmbreePeer&) = delete;
    EmbreePeer& operator=(const EmbreePeer&) = delete;

    // (Re)builds a scene of the triangles (one triangle geometry, vertex and index buffers
    // shared with this object, so Embree's memory is its BVH and its leaf triangles).
    // robust sets RTC_SCENE_FLAG_ROBUST. Returns false with error on an Embree error.
    bool build(std::span<const Triangle> triangles, bool robust, std::string& error);
    Seconds build_seconds() const;  // of the last build (scene setup and rtcCommitScene)
    // Bytes Embree holds for the scene after the last build, summed from the device's
    // memory monitor (allocations minus frees between scene creation and commit).
    std::size_t scene_bytes() const;

    // Traces every ray into hits (prim = primitive id in triangle order). Closest hit:
    // t and prim of Embree's hit. Any hit (rtcOccluded1 tells only whether): prim 0 and
    // t = tmin on a hit. Malformed rays (kdtrav::is_well_formed) are misses without a
    // call to Embree. width 1 traces one ray per call (rtcIntersect1); 4, 8 or 16 traces
    // consecutive groups of that many rays as one packet (rtcIntersectN), malformed rays
    // and the missing lanes of a short last packet masked off. Returns the time spent.
    Seconds trace(std::span<const Ray> rays, Query query, std::span<Hit> hits, int width = 1) const;

private:
    struct Impl;
    explicit EmbreePeer(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> impl_;
};

}  // namespace kdtrav::bench
