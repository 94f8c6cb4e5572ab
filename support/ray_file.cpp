// SPDX-License-Identifier: Apache-2.0
// Batch ray and hit files: packed little-endian records, no header, so that a file is
// a plain array another program can mmap or produce with a one-line numpy call.
#include "ray_file.hpp"

#include <bit>
#include <cstdint>

#include "file_bytes.hpp"

namespace kdtrav::support {
namespace {

constexpr std::size_t kRayRecordBytes = 32;  // 8 float32
constexpr std::size_t kHitRecordBytes = 8;   // float32 t, uint32 prim

float load_float(const char* p) { return std::bit_cast<float>(static_cast<std::uint32_t>(detail::load_le(p, 4))); }
void append_float(std::string& out, float value) { detail::append_le32(out, std::bit_cast<std::uint32_t>(value)); }

// Reads a file of fixed-size records; a size that is not a whole number of records
// means the file is not what the caller thinks it is, so nothing is decoded.
bool read_records(const std::string& path, std::size_t record_bytes, std::string& bytes, std::string& error) {
    if (!detail::read_file_bytes(path, bytes, error)) return false;
    if (bytes.size() % record_bytes == 0) return true;
    error = path + ": size " + std::to_string(bytes.size()) + " is not a multiple of " + std::to_string(record_bytes) +
            " bytes";
    return false;
}

}  // namespace

bool read_rays(const std::string& path, std::vector<Ray>& rays, std::string& error) {
    std::string bytes;
    if (!read_records(path, kRayRecordBytes, bytes, error)) return false;
    rays.clear();
    rays.reserve(bytes.size() / kRayRecordBytes);
    for (std::size_t at = 0; at < bytes.size(); at += kRayRecordBytes) {
        const char* p = bytes.data() + at;
        Ray ray;
        for (int a = 0; a < 3; ++a) {
            ray.org[a] = load_float(p + 4 * a);
            ray.dir[a] = load_float(p + 12 + 4 * a);
        }
        ray.tmin = load_float(p + 24);
        ray.tmax = load_float(p + 28);
        rays.push_back(ray);
    }
    return true;
}

bool write_rays(const std::string& path, const std::vector<Ray>& rays, std::string& error) {
    std::string bytes;
    bytes.reserve(rays.size() * kRayRecordBytes);
    for (const Ray& ray : rays) {
        for (int a = 0; a < 3; ++a) append_float(bytes, ray.org[a]);
        for (int a = 0; a < 3; ++a) append_float(bytes, ray.dir[a]);
        append_float(bytes, ray.tmin);
        append_float(bytes, ray.tmax);
    }
    return detail::write_file_bytes(path, bytes, error);
}

// The barycentrics are not stored: the format carries what two runs must agree on
// (distance and primitive), and u, v follow from them.
bool read_hits(const std::string& path, std::vector<Hit>& hits, std::string& error) {
    std::string bytes;
    if (!read_records(path, kHitRecordBytes, bytes, error)) return false;
    hits.clear();
    hits.reserve(bytes.size() / kHitRecordBytes);
    for (std::size_t at = 0; at < bytes.size(); at += kHitRecordBytes) {
        Hit hit;
        hit.t = load_float(bytes.data() + at);
        hit.prim = static_cast<std::uint32_t>(detail::load_le(bytes.data() + at + 4, 4));
        hits.push_back(hit);
    }
    return true;
}

bool write_hits(const std::string& path, const std::vector<Hit>& hits, std::string& error) {
    std::string bytes;
    bytes.reserve(hits.size() * kHitRecordBytes);
    for (const Hit& hit : hits) {
        append_float(bytes, hit.t);
        detail::append_le32(bytes, hit.prim);
    }
    return detail::write_file_bytes(path, bytes, error);
}

}  // namespace kdtrav::support
