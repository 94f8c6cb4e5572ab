// SPDX-License-Identifier: Apache-2.0
// Batch ray and hit files (docs/format.md):
//   ray record: ox oy oz dx dy dz tmin tmax, float32 little-endian, 32 bytes
//   hit record: t float32, prim uint32 (0xFFFFFFFF on a miss), little-endian, 8 bytes
#pragma once
#include <string>
#include <vector>

#include "kdtrav/hit.hpp"
#include "kdtrav/ray.hpp"

namespace kdtrav::support {

// Reads a ray file; false with error ("FILE: size N is not a multiple of 32 bytes", ...).
bool read_rays(const std::string& path, std::vector<Ray>& rays, std::string& error);
bool write_rays(const std::string& path, const std::vector<Ray>& rays, std::string& error);
bool read_hits(const std::string& path, std::vector<Hit>& hits, std::string& error);
bool write_hits(const std::string& path, const std::vector<Hit>& hits, std::string& error);

}  // namespace kdtrav::support
