// SPDX-License-Identifier: Apache-2.0
#include "embree_peer.hpp"

#include <algorithm>
#include <atomic>
#include <vector>

#if KDTRAV_HAVE_EMBREE
#include <embree3/rtcore.h>
#endif

namespace kdtrav::bench {

#if KDTRAV_HAVE_EMBREE

namespace {

const char* error_name(RTCError e) {
    switch (e) {
        case RTC_ERROR_NONE: return "no error";
        case RTC_ERROR_UNKNOWN: return "unknown error";
        case RTC_ERROR_INVALID_ARGUMENT: return "invalid argument";
        case RTC_ERROR_INVALID_OPERATION: return "invalid operation";
        case RTC_ERROR_OUT_OF_MEMORY: return "out of memory";
        case RTC_ERROR_UNSUPPORTED_CPU: return "unsupported CPU";
        case RTC_ERROR_CANCELLED: return "cancelled";
    }
    return "unrecognized error";
}

// A miss: t = tmax, prim kNoHit (Hit's defaults).
Hit miss_of(const Ray& r) {
    Hit h;
    h.t = r.tmax;
    return h;
}

// One query per ray, as kdtrav's single-ray variants do.
void trace_all(RTCScene scene, std::span<const Ray> rays, Query query, std::span<Hit> hits) {
    for (std::size_t i = 0; i < rays.size(); ++i) {
        const Ray& r = rays[i];
        Hit h = miss_of(r);
        if (scene && is_well_formed(r)) {
            RTCIntersectContext context;
            rtcInitIntersectContext(&context);
            RTCRayHit rh;
            rh.ray.org_x = r.org[0];
            rh.ray.org_y = r.org[1];
            rh.ray.org_z = r.org[2];
            rh.ray.dir_x = r.dir[0];
            rh.ray.dir_y = r.dir[1];
            rh.ray.dir_z = r.dir[2];
            rh.ray.tnear = r.tmin;
            rh.ray.tfar = r.tmax;
            rh.ray.time = 0.0f;
            rh.ray.mask = 0xFFFFFFFFu;
            rh.ray.id = 0;
            rh.ray.flags = 0;
            if (query == Query::any_hit) {
                rtcOccluded1(scene, &context, &rh.ray);
                if (rh.ray.tfar < 0.0f) {  // Embree sets tfar to -inf on occlusion
                    h.t = r.tmin;
                    h.prim = 0;
                }
            } else {
                rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
                rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
                rtcIntersect1(scene, &context, &rh);
                if (rh.hit.geomID != RTC_INVALID_GEOMETRY_ID) {
                    h.t = rh.ray.tfar;
                    h.u = rh.hit.u;
                    h.v = rh.hit.v;
                    h.prim = rh.hit.primID;
                }
            }
        }
        hits[i] = h;
    }
}

// Embree's packet types and calls of width N. The structures carry their own alignment
// (RTC_ALIGN 16/32/64, what rtcIntersectN requires), so locals of these types are
// aligned; the valid mask gets the same alignment.
template <int N>
struct PacketApi;
template <>
struct PacketApi<4> {
    using RayHitN = RTCRayHit4;
    static void intersect(const int* valid, RTCScene s, RTCIntersectContext* c, RTCRayHit4* rh) {
        rtcIntersect4(valid, s, c, rh);
    }
    static void occluded(const int* valid, RTCScene s, RTCIntersectContext* c, RTCRay4* r) {
        rtcOccluded4(valid, s, c, r);
    }
};
template <>
struct PacketApi<8> {
    using RayHitN = RTCRayHit8;
    static void intersect(const int* valid, RTCScene s, RTCIntersectContext* c, RTCRayHit8* rh) {
        rtcIntersect8(valid, s, c, rh);
    }
    static void occluded(const int* valid, RTCScene s, RTCIntersectContext* c, RTCRay8* r) {
        rtcOccluded8(valid, s, c, r);
    }
};
template <>
struct PacketApi<16> {
    using RayHitN = RTCRayHit16;
    static void intersect(const int* valid, RTCScene s, RTCIntersectContext* c, RTCRayHit16* rh) {
        rtcIntersect16(valid, s, c, rh);
    }
    static void occluded(const int* valid, RTCScene s, RTCIntersectContext* c, RTCRay16* r) {
        rtcOccluded16(valid, s, c, r);
    }
};

// Consecutive groups of N rays as one packet each; lanes past the end of the rays (the
// tail packet) and malformed rays are masked off (valid 0) and answered with a miss, as
// trace_all answers malformed rays without asking Embree.
template <int N>
void trace_packets(RTCScene scene, std::span<const Ray> rays, Query query, std::span<Hit> hits) {
    using Api = PacketApi<N>;
    for (std::size_t first = 0; first < rays.size(); first += N) {
        const std::size_t lanes = std::min<std::size_t>(N, rays.size() - first);
        typename Api::RayHitN rh;
        alignas(alignof(typename Api::RayHitN)) int valid[N];
        bool any = false;
        for (std::size_t k = 0; k < std::size_t{N}; ++k) {
            const bool on = k < lanes && scene && is_well_formed(rays[first + k]);
            valid[k] = on ? -1 : 0;
            any |= on;
            const Ray r = on ? rays[first + k] : Ray{};  // inactive lanes: any finite values
            rh.ray.org_x[k] = r.org[0];
            rh.ray.org_y[k] = r.org[1];
            rh.ray.org_z[k] = r.org[2];
            rh.ray.dir_x[k] = r.dir[0];
            rh.ray.dir_y[k] = r.dir[1];
            rh.ray.dir_z[k] = r.dir[2];
            rh.ray.tnear[k] = r.tmin;
            rh.ray.tfar[k] = r.tmax;
            rh.ray.time[k] = 0.0f;
            rh.ray.mask[k] = 0xFFFFFFFFu;
            rh.ray.id[k] = static_cast<unsigned>(k);
            rh.ray.flags[k] = 0;
            rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
            rh.hit.primID[k] = RTC_INVALID_GEOMETRY_ID;
        }
        if (any) {
            // The default (incoherent) context: the coherent flag made no difference on the
            // dragon's tiled primary rays (rtcIntersect16 / rtcIntersect1: 1.57x and 1.46x
            // without, 1.60x and 1.50x with, alternating runs).
            RTCIntersectContext context;
            rtcInitIntersectContext(&context);
            if (query == Query::any_hit)
                Api::occluded(valid, scene, &context, &rh.ray);
            else
                Api::intersect(valid, scene, &context, &rh);
        }
        for (std::size_t k = 0; k < lanes; ++k) {
            const Ray& r = rays[first + k];
            Hit h = miss_of(r);
            if (valid[k] && query == Query::any_hit && rh.ray.tfar[k] < 0.0f) {  // -inf on occlusion
                h.t = r.tmin;
                h.prim = 0;
            } else if (valid[k] && query == Query::closest_hit && rh.hit.geomID[k] != RTC_INVALID_GEOMETRY_ID) {
                h.t = rh.ray.tfar[k];
                h.u = rh.hit.u[k];
                h.v = rh.hit.v[k];
                h.prim = rh.hit.primID[k];
            }
            hits[first + k] = h;
        }
    }
}

}  // namespace

struct EmbreePeer::Impl {
    RTCDevice device = nullptr;
    RTCScene scene = nullptr;
    std::vector<float> vertices;           // 3 per triangle corner, plus padding (Embree reads 16 bytes)
    std::vector<unsigned> indices;         // 0, 1, 2, ...
    std::atomic<long long> live_bytes{0};  // allocations minus frees, from the memory monitor
    Seconds build_seconds;
    std::size_t scene_bytes = 0;

    static bool monitor(void* self, ssize_t bytes, bool /*post*/) {
        static_cast<Impl*>(self)->live_bytes += bytes;
        return true;
    }

    void release_scene() {
        if (scene) rtcReleaseScene(scene);
        scene = nullptr;
    }
    ~Impl() {
        release_scene();
        if (device) rtcReleaseDevice(device);
    }
};

bool embree_available() { return true; }

std::string embree_description() {
    return "Embree " + std::to_string(RTC_VERSION_MAJOR) + "." + std::to_string(RTC_VERSION_MINOR) + "." +
           std::to_string(RTC_VERSION_PATCH);
}

std::unique_ptr<EmbreePeer> EmbreePeer::create(std::string& error) {
    auto impl = std::make_unique<Impl>();
    impl->device = rtcNewDevice("threads=1");
    if (!impl->device) {
        error = std::string("Embree: cannot create a device: ") + error_name(rtcGetDeviceError(nullptr));
        return nullptr;
    }
    rtcSetDeviceMemoryMonitorFunction(impl->device, &Impl::monitor, impl.get());
    return std::unique_ptr<EmbreePeer>(new EmbreePeer(std::move(impl)));
}

EmbreePeer::EmbreePeer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
EmbreePeer::~EmbreePeer() = default;

bool EmbreePeer::build(std::span<const Triangle> triangles, bool robust, std::string& error) {
    Impl& m = *impl_;
    m.release_scene();
    m.vertices.assign(triangles.size() * 9 + 4, 0.0f);
    m.indices.resize(triangles.size() * 3);
    for (std::size_t i = 0; i < triangles.size(); ++i) {
        const Vec3 corners[3] = {triangles[i].v0, triangles[i].v1, triangles[i].v2};
        for (int c = 0; c < 3; ++c) {
            for (int a = 0; a < 3; ++a) m.vertices[i * 9 + c * 3 + a] = corners[c][a];
            m.indices[i * 3 + c] = static_cast<unsigned>(i * 3 + c);
        }
    }
    const long long before = m.live_bytes.load();
    m.build_seconds = time_of([&] {
        m.scene = rtcNewScene(m.device);
        rtcSetSceneFlags(m.scene, robust ? RTC_SCENE_FLAG_ROBUST : RTC_SCENE_FLAG_NONE);
        RTCGeometry geometry = rtcNewGeometry(m.device, RTC_GEOMETRY_TYPE_TRIANGLE);
        rtcSetSharedGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, m.vertices.data(), 0,
                                   3 * sizeof(float), triangles.size() * 3);
        rtcSetSharedGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, m.indices.data(), 0,
                                   3 * sizeof(unsigned), triangles.size());
        rtcCommitGeometry(geometry);
        rtcAttachGeometry(m.scene, geometry);
        rtcReleaseGeometry(geometry);
        rtcCommitScene(m.scene);
    });
    const RTCError e = rtcGetDeviceError(m.device);
    if (e != RTC_ERROR_NONE) {
        error = std::string("Embree: scene build failed: ") + error_name(e);
        m.release_scene();
        return false;
    }
    const long long after = m.live_bytes.load();
    m.scene_bytes = after > before ? static_cast<std::size_t>(after - before) : 0;
    return true;
}

Seconds EmbreePeer::build_seconds() const { return impl_->build_seconds; }
std::size_t EmbreePeer::scene_bytes() const { return impl_->scene_bytes; }

bool is_embree_packet_width(int width) { return width == 1 || width == 4 || width == 8 || width == 16; }

Seconds EmbreePeer::trace(std::span<const Ray> rays, Query query, std::span<Hit> hits, int width) const {
    RTCScene scene = impl_->scene;
    return time_of([&] {
        switch (width) {
            case 4: trace_packets<4>(scene, rays, query, hits); break;
            case 8: trace_packets<8>(scene, rays, query, hits); break;
            case 16: trace_packets<16>(scene, rays, query, hits); break;
            default: trace_all(scene, rays, query, hits); break;
        }
    });
}

#else  // !KDTRAV_HAVE_EMBREE

struct EmbreePeer::Impl {};

bool embree_available() { return false; }
std::string embree_description() { return "built without Embree"; }

std::unique_ptr<EmbreePeer> EmbreePeer::create(std::string& error) {
    error = "built without Embree (Embree 3 was not found when the build was configured)";
    return nullptr;
}

EmbreePeer::EmbreePeer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
EmbreePeer::~EmbreePeer() = default;
bool EmbreePeer::build(std::span<const Triangle>, bool, std::string& error) {
    error = "built without Embree";
    return false;
}
Seconds EmbreePeer::build_seconds() const { return {}; }
std::size_t EmbreePeer::scene_bytes() const { return 0; }
bool is_embree_packet_width(int width) { return width == 1 || width == 4 || width == 8 || width == 16; }
Seconds EmbreePeer::trace(std::span<const Ray>, Query, std::span<Hit>, int) const { return {}; }

#endif

}  // namespace kdtrav::bench
