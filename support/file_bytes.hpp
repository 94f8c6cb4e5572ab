// SPDX-License-Identifier: Apache-2.0
// Internal to the support library: whole-file reads and writes with messages that name
// the file, and encodings independent of the host's byte order. Shared by the mesh,
// ray-file and PNG code so that every file error reads the same way ("FILE: cannot
// open: reason").
#pragma once
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <string_view>

namespace kdtrav::support::detail {

inline std::string errno_text(int code) { return code != 0 ? std::strerror(code) : "unknown error"; }

// Reads the whole file into `bytes`. Reads until EOF rather than trusting a size from
// stat, so that pipes and /dev/stdin work and a file that grows is not cut short.
inline bool read_file_bytes(const std::string& path, std::string& bytes, std::string& error) {
    std::FILE* file = std::fopen(path.c_str(), "rb");
    if (file == nullptr) {
        error = path + ": cannot open: " + errno_text(errno);
        return false;
    }
    bytes.clear();
    char buffer[1 << 16];
    std::size_t got = 0;
    while ((got = std::fread(buffer, 1, sizeof buffer, file)) > 0) bytes.append(buffer, got);
    // A directory opens fine on Linux and fails on the first read (EISDIR).
    const bool failed = std::ferror(file) != 0;
    const int code = errno;
    std::fclose(file);
    if (failed) error = path + ": cannot read: " + errno_text(code);
    return !failed;
}

// Writes `bytes` as the whole file. fclose is checked too: buffered data is written
// there, and a full disk may only show up then.
inline bool write_file_bytes(const std::string& path, std::string_view bytes, std::string& error) {
    std::FILE* file = std::fopen(path.c_str(), "wb");
    if (file == nullptr) {
        error = path + ": cannot open for writing: " + errno_text(errno);
        return false;
    }
    const bool wrote = std::fwrite(bytes.data(), 1, bytes.size(), file) == bytes.size();
    int code = errno;
    const bool closed = std::fclose(file) == 0;
    if (wrote && !closed) code = errno;
    if (!wrote || !closed) error = path + ": write failed: " + errno_text(code);
    return wrote && closed;
}

// Loads and stores assembled byte by byte, so the file format does not depend on the
// host's byte order.
inline std::uint64_t load_le(const char* p, int bytes) {
    std::uint64_t value = 0;
    for (int i = bytes - 1; i >= 0; --i) value = (value << 8) | static_cast<unsigned char>(p[i]);
    return value;
}

inline std::uint64_t load_be(const char* p, int bytes) {
    std::uint64_t value = 0;
    for (int i = 0; i < bytes; ++i) value = (value << 8) | static_cast<unsigned char>(p[i]);
    return value;
}

inline void append_le32(std::string& out, std::uint32_t value) {
    for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((value >> (8 * i)) & 0xFFu));
}

inline void append_be32(std::string& out, std::uint32_t value) {
    for (int i = 3; i >= 0; --i) out.push_back(static_cast<char>((value >> (8 * i)) & 0xFFu));
}

}  // namespace kdtrav::support::detail
