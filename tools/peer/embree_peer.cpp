// SPDX-License-Identifier: Apache-2.0
#include "embree_peer.hpp"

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

// One query per ray, as kdtrav's single-ray variants do.
void trace_all(RTCScene scene, std::span<const Ray> rays, Query query, std::span<Hit> hits) {
    for (std::size_t i = 0; i < rays.size(); ++i) {
        const Ray& r = rays[i];
        Hit h;
        h.t = r.tmax;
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

Seconds EmbreePeer::trace(std::span<const Ray> rays, Query query, std::span<Hit> hits) const {
    RTCScene scene = impl_->scene;
    return time_of([&] { trace_all(scene, rays, query, hits); });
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
Seconds EmbreePeer::trace(std::span<const Ray>, Query, std::span<Hit>) const { return {}; }

#endif

}  // namespace kdtrav::bench
