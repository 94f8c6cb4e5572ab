// SPDX-License-Identifier: Apache-2.0
// Fuzz harness: bytes -> support::parse_ply (mesh_parser.hpp says what is checked).
#include "mesh_parser.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    kdtrav::fuzz::check_mesh_parser(kdtrav::support::parse_ply, data, size);
    return 0;
}
