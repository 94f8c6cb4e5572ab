// SPDX-License-Identifier: Apache-2.0
// CRC-32C (Castagnoli; polynomial 0x1EDC6F41, reflected 0x82F63B78, initial value and
// final XOR 0xFFFFFFFF), the checksum of tree images (docs/format.md). Like every CRC-32
// it detects every single-bit flip and every burst of up to 32 bits, whatever the length;
// Castagnoli's polynomial keeps Hamming distance 4 up to 2^31 bits (Koopman 2002), where
// IEEE CRC-32 has 3 beyond 91,607 bits.
//
// Four bits per step from a 16-entry table (64 bytes of flash), not the usual 256-entry
// byte table (1 KiB): an image is checked once per boot, and on a Cortex-M4 flash matters
// more than the microseconds. constexpr so that tests check it against known values at
// compile time.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

namespace kdtrav::detail {

inline constexpr std::uint32_t kCrc32cPolynomial = 0x82F63B78u;  // bit-reversed 0x1EDC6F41

// table[n] is the CRC register after shifting the four bits n out of it.
constexpr std::array<std::uint32_t, 16> crc32c_nibble_table() {
    std::array<std::uint32_t, 16> table{};
    for (std::uint32_t n = 0; n < 16; ++n) {
        std::uint32_t r = n;
        for (int bit = 0; bit < 4; ++bit) r = (r & 1u) ? (r >> 1) ^ kCrc32cPolynomial : r >> 1;
        table[n] = r;
    }
    return table;
}

inline constexpr std::array<std::uint32_t, 16> kCrc32cNibbles = crc32c_nibble_table();

// Continues a CRC over more bytes: crc32c_update(crc32c_update(0, a), b) == crc32c(a + b).
// `crc` is a finished CRC (0 to start), so pieces compose without exposing the register.
constexpr std::uint32_t crc32c_update(std::uint32_t crc, std::span<const std::byte> bytes) {
    std::uint32_t r = ~crc;
    for (const std::byte b : bytes) {
        r ^= static_cast<std::uint32_t>(b);
        r = (r >> 4) ^ kCrc32cNibbles[r & 15u];
        r = (r >> 4) ^ kCrc32cNibbles[r & 15u];
    }
    return ~r;
}

constexpr std::uint32_t crc32c(std::span<const std::byte> bytes) { return crc32c_update(0, bytes); }

}  // namespace kdtrav::detail
