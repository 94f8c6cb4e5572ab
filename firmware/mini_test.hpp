// SPDX-License-Identifier: Apache-2.0
// A test runner for the target: no heap, no exceptions, no RTTI, no stdio.
//
//   MT_TEST(name) { MT_CHECK(expr); MT_CHECK_EQ(a, b); }
//   int main() { return mt::run_all(); }
//
// Tests register themselves from static constructors (startup.c runs .init_array) into
// an intrusive list, and run in declaration order. Each prints "[  OK  ] name" or
// "[FAILED] name" with the failing checks above it; the run ends with "N passed, M
// failed" and run_all() returns M, which becomes the exit status of QEMU. Output is
// written with semihosting SYS_WRITE0 only (GoogleTest on the target is 241 KB and
// needs the heap; see TOOLCHAIN.md section 6).
#pragma once
#include <cstdint>

#include "semihosting.h"

namespace mt {

inline void out(const char* s) { fw_semihost_call(FW_SYS_WRITE0, s); }

// Unsigned decimal.
inline void out_uint(std::uint64_t v) {
    char buf[21];
    char* p = buf + sizeof buf;
    *--p = '\0';
    do {
        *--p = static_cast<char>('0' + v % 10);
        v /= 10;
    } while (v != 0);
    out(p);
}

inline void out_int(std::int64_t v) {
    if (v < 0) {
        out("-");
        out_uint(static_cast<std::uint64_t>(-(v + 1)) + 1);
    } else {
        out_uint(static_cast<std::uint64_t>(v));
    }
}

// 0x-prefixed, `digits` hex digits (8 for a float's bits, 16 for a digest).
inline void out_hex(std::uint64_t v, int digits) {
    char buf[19];
    buf[0] = '0';
    buf[1] = 'x';
    for (int i = 0; i < digits; ++i) buf[2 + i] = "0123456789abcdef"[(v >> (4 * (digits - 1 - i))) & 0xFu];
    buf[2 + digits] = '\0';
    out(buf);
}

struct Test {
    const char* name;
    void (*body)();
    Test* next = nullptr;
};

struct Registry {
    Test* first = nullptr;
    Test* last = nullptr;
    std::uint32_t current_failures = 0;
};

// Constant-initialised, so it is ready before any registering constructor runs.
inline Registry& registry() {
    static Registry r;
    return r;
}

struct Registrar {
    explicit Registrar(Test& t) {
        Registry& r = registry();
        (r.last ? r.last->next : r.first) = &t;
        r.last = &t;
    }
};

inline void report_failure(const char* file, int line, const char* expr) {
    ++registry().current_failures;
    out("  ");
    out(file);
    out(":");
    out_int(line);
    out(": check failed: ");
    out(expr);
    out("\n");
}

inline int run_all() {
    std::uint32_t passed = 0, failed = 0;
    for (Test* t = registry().first; t; t = t->next) {
        registry().current_failures = 0;
        t->body();
        const bool ok = registry().current_failures == 0;
        out(ok ? "[  OK  ] " : "[FAILED] ");
        out(t->name);
        out("\n");
        ++(ok ? passed : failed);
    }
    out_uint(passed);
    out(" passed, ");
    out_uint(failed);
    out(" failed\n");
    return static_cast<int>(failed);
}

}  // namespace mt

#define MT_TEST(name)                                               \
    static void mt_body_##name();                                   \
    static mt::Test mt_test_##name{#name, &mt_body_##name};         \
    static const mt::Registrar mt_registrar_##name{mt_test_##name}; \
    static void mt_body_##name()

// Records a failure and carries on; returns whether the check held.
#define MT_CHECK(expr) ((expr) ? true : (mt::report_failure(__FILE__, __LINE__, #expr), false))

// As MT_CHECK, and prints both sides (integers) when they differ.
#define MT_CHECK_EQ(a, b)                                         \
    do {                                                          \
        const auto mt_a_ = (a);                                   \
        const auto mt_b_ = (b);                                   \
        if (!(mt_a_ == mt_b_)) {                                  \
            mt::report_failure(__FILE__, __LINE__, #a " == " #b); \
            mt::out("    left:  ");                               \
            mt::out_hex(static_cast<std::uint64_t>(mt_a_), 16);   \
            mt::out("\n    right: ");                             \
            mt::out_hex(static_cast<std::uint64_t>(mt_b_), 16);   \
            mt::out("\n");                                        \
        }                                                         \
    } while (0)
