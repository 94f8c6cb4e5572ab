// SPDX-License-Identifier: Apache-2.0
// Counting heap allocations in tests (TOOLCHAIN.md section 7).
//
// alloc_counter.cpp replaces every global operator new and delete and interposes the C
// allocation functions (malloc, calloc, realloc, memalign, aligned_alloc,
// posix_memalign, valloc, pvalloc) with versions that bump a thread_local counter and
// forward to glibc's __libc_malloc family. glibc 2.36 no longer has __malloc_hook, so
// interposition is the way to see allocations made inside libstdc++ and libc as well.
//
// Use it only to prove that a path does NOT allocate:
//     alloc_counter::Scope scope;
//     run_the_path();
//     EXPECT_EQ(scope.allocations(), 0u);
// The optimizer may delete or merge allocations (g++ elides a malloc/free pair, clang
// merges vector allocations), so counts above zero are not meaningful; the self-test
// that proves the counter sees allocations at all must make the pointers escape.
//
// Under AddressSanitizer, ThreadSanitizer or MemorySanitizer (or with
// KDTRAV_ALLOC_COUNTER_NO_MALLOC defined) the C functions are left to the sanitizer
// runtime and only operator new/delete are counted; counts_malloc() then says false.
#pragma once
#include <cstdint>

namespace kdtrav::test::alloc_counter {

// Allocation calls made by the calling thread since it started.
std::uint64_t thread_allocations();
// Deallocation calls (free, operator delete) made by the calling thread.
std::uint64_t thread_deallocations();
// Whether malloc and friends are counted (false under sanitizers).
bool counts_malloc();

// Counts the calling thread's allocations from construction until stop() (or until
// now, while not stopped). Reading the count does not allocate.
class Scope {
public:
    Scope();
    Scope(const Scope&) = delete;
    Scope& operator=(const Scope&) = delete;

    void stop();
    std::uint64_t allocations() const;
    std::uint64_t deallocations() const;

private:
    std::uint64_t alloc_start_, free_start_;
    std::uint64_t alloc_end_ = 0, free_end_ = 0;
    bool stopped_ = false;
};

}  // namespace kdtrav::test::alloc_counter
