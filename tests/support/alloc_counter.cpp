// SPDX-License-Identifier: Apache-2.0
// See alloc_counter.hpp. Every replacement forwards to the glibc allocator proper
// (__libc_malloc and friends, exported by glibc for exactly this purpose), so memory
// from either side may be released by the other: a block that libc allocated before the
// interposer was linked in, or that a shared library obtains through its own reference
// to malloc, is still freed correctly. Nothing here allocates or takes a lock.
#include "support/alloc_counter.hpp"

#include <cerrno>
#include <cstddef>
#include <cstdlib>
#include <new>

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define KDTRAV_ALLOC_COUNTER_NO_MALLOC 1
#endif
#if defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || __has_feature(memory_sanitizer)
#ifndef KDTRAV_ALLOC_COUNTER_NO_MALLOC
#define KDTRAV_ALLOC_COUNTER_NO_MALLOC 1
#endif
#endif
#endif

namespace {

// Plain integers with static TLS: no constructor, so no TLS wrapper function, and the
// initial-exec model never calls __tls_get_addr (which may itself allocate).
#define KDTRAV_TLS thread_local __attribute__((tls_model("initial-exec")))
KDTRAV_TLS std::uint64_t g_allocations = 0;
KDTRAV_TLS std::uint64_t g_deallocations = 0;

inline void count_allocation() { ++g_allocations; }
inline void count_deallocation() { ++g_deallocations; }

}  // namespace

#ifndef KDTRAV_ALLOC_COUNTER_NO_MALLOC

extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
void* __libc_valloc(std::size_t size);
void* __libc_pvalloc(std::size_t size);
void __libc_free(void* p);

void* malloc(std::size_t size) noexcept {
    count_allocation();
    return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) noexcept {
    count_allocation();
    return __libc_calloc(count, size);
}
void* realloc(void* p, std::size_t size) noexcept {
    // Every realloc may allocate; realloc(p, 0) with p != nullptr frees.
    if (p != nullptr && size == 0)
        count_deallocation();
    else
        count_allocation();
    return __libc_realloc(p, size);
}
void free(void* p) noexcept {
    if (p != nullptr) count_deallocation();
    __libc_free(p);
}
void* memalign(std::size_t alignment, std::size_t size) noexcept {
    count_allocation();
    return __libc_memalign(alignment, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) noexcept {
    count_allocation();
    return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) noexcept {
    // POSIX: the alignment must be a power of two multiple of sizeof(void*).
    if (alignment < sizeof(void*) || (alignment & (alignment - 1)) != 0) return EINVAL;
    count_allocation();
    void* p = __libc_memalign(alignment, size);
    if (p == nullptr) return ENOMEM;
    *out = p;
    return 0;
}
void* valloc(std::size_t size) noexcept {
    count_allocation();
    return __libc_valloc(size);
}
void* pvalloc(std::size_t size) noexcept {
    count_allocation();
    return __libc_pvalloc(size);
}
}  // extern "C"

namespace {
inline void* raw_allocate(std::size_t size) { return __libc_malloc(size); }
inline void* raw_allocate_aligned(std::size_t size, std::size_t alignment) { return __libc_memalign(alignment, size); }
inline void raw_free(void* p) { __libc_free(p); }
}  // namespace

#else  // sanitizer runtime owns malloc: count operator new only

namespace {
inline void* raw_allocate(std::size_t size) { return std::malloc(size); }
inline void* raw_allocate_aligned(std::size_t size, std::size_t alignment) {
    void* p = nullptr;
    if (alignment < sizeof(void*)) alignment = sizeof(void*);
    return posix_memalign(&p, alignment, size) == 0 ? p : nullptr;
}
inline void raw_free(void* p) { std::free(p); }
}  // namespace

#endif

// operator new: the standard's loop over the new-handler ([new.delete.single]).
namespace {

void* new_impl(std::size_t size, std::size_t alignment, bool nothrow) {
    if (size == 0) size = 1;
    while (true) {
        count_allocation();
        void* p =
            alignment > __STDCPP_DEFAULT_NEW_ALIGNMENT__ ? raw_allocate_aligned(size, alignment) : raw_allocate(size);
        if (p != nullptr) return p;
        std::new_handler handler = std::get_new_handler();
        if (handler == nullptr) {
            if (nothrow) return nullptr;
            throw std::bad_alloc();
        }
        handler();
    }
}

void delete_impl(void* p) {
    if (p == nullptr) return;
    count_deallocation();
    raw_free(p);
}

constexpr std::size_t kDefault = __STDCPP_DEFAULT_NEW_ALIGNMENT__;

}  // namespace

void* operator new(std::size_t size) { return new_impl(size, kDefault, false); }
void* operator new[](std::size_t size) { return new_impl(size, kDefault, false); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept { return new_impl(size, kDefault, true); }
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept { return new_impl(size, kDefault, true); }
void* operator new(std::size_t size, std::align_val_t a) { return new_impl(size, static_cast<std::size_t>(a), false); }
void* operator new[](std::size_t size, std::align_val_t a) {
    return new_impl(size, static_cast<std::size_t>(a), false);
}
void* operator new(std::size_t size, std::align_val_t a, const std::nothrow_t&) noexcept {
    return new_impl(size, static_cast<std::size_t>(a), true);
}
void* operator new[](std::size_t size, std::align_val_t a, const std::nothrow_t&) noexcept {
    return new_impl(size, static_cast<std::size_t>(a), true);
}

void operator delete(void* p) noexcept { delete_impl(p); }
void operator delete[](void* p) noexcept { delete_impl(p); }
void operator delete(void* p, std::size_t) noexcept { delete_impl(p); }
void operator delete[](void* p, std::size_t) noexcept { delete_impl(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { delete_impl(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { delete_impl(p); }
void operator delete(void* p, std::align_val_t) noexcept { delete_impl(p); }
void operator delete[](void* p, std::align_val_t) noexcept { delete_impl(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { delete_impl(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { delete_impl(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { delete_impl(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { delete_impl(p); }

namespace kdtrav::test::alloc_counter {

std::uint64_t thread_allocations() { return g_allocations; }
std::uint64_t thread_deallocations() { return g_deallocations; }

bool counts_malloc() {
#ifdef KDTRAV_ALLOC_COUNTER_NO_MALLOC
    return false;
#else
    return true;
#endif
}

Scope::Scope() : alloc_start_(g_allocations), free_start_(g_deallocations) {}

void Scope::stop() {
    if (stopped_) return;
    alloc_end_ = g_allocations;
    free_end_ = g_deallocations;
    stopped_ = true;
}

std::uint64_t Scope::allocations() const { return (stopped_ ? alloc_end_ : g_allocations) - alloc_start_; }
std::uint64_t Scope::deallocations() const { return (stopped_ ? free_end_ : g_deallocations) - free_start_; }

}  // namespace kdtrav::test::alloc_counter
