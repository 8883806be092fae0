// SPDX-License-Identifier: MIT
#include "alloc_guard.hpp"

#include <atomic>
#include <cstdlib>
#include <new>

#if defined(__SANITIZE_ADDRESS__)
#define PTP_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define PTP_TEST_ASAN 1
#endif
#endif

namespace {
std::atomic<std::size_t> g_count{0};
std::atomic<bool> g_active{false};
[[maybe_unused]] inline void note() noexcept {
  if (g_active.load(std::memory_order_relaxed)) g_count.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

namespace ptp::test {

#if !defined(PTP_TEST_ASAN) && defined(__GLIBC__)
bool malloc_counted() noexcept { return true; }
#else
bool malloc_counted() noexcept { return false; }
#endif
#if !defined(PTP_TEST_ASAN)
bool new_counted() noexcept { return true; }
#else
bool new_counted() noexcept { return false; }
#endif

AllocGuard::AllocGuard() noexcept : start_(g_count.load()), outer_active_(g_active.exchange(true)) {}
AllocGuard::~AllocGuard() { g_active.store(outer_active_); }
std::size_t AllocGuard::count() const noexcept { return g_count.load() - start_; }

}  // namespace ptp::test

// --- malloc family (glibc, not under ASan) ------------------------------------------------------
#if !defined(PTP_TEST_ASAN) && defined(__GLIBC__)
extern "C" {
void* __libc_memalign(std::size_t, std::size_t);
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void __libc_free(void*);

void* malloc(std::size_t n) {
  note();
  return __libc_malloc(n);
}
void* calloc(std::size_t a, std::size_t b) {
  note();
  return __libc_calloc(a, b);
}
void* realloc(void* p, std::size_t n) {
  note();
  return __libc_realloc(p, n);
}
void free(void* p) { __libc_free(p); }
}
#endif

// --- operator new / delete ------------------------------------------------------------------------
#if !defined(PTP_TEST_ASAN)
namespace {
// The underlying allocator, not counted again (malloc itself counts when interposed).
#if defined(__GLIBC__)
void* raw_malloc(std::size_t n) noexcept { return __libc_malloc(n); }
void* raw_aligned(std::size_t a, std::size_t n) noexcept { return __libc_memalign(a, n); }
void raw_free(void* p) noexcept { __libc_free(p); }
#else
void* raw_malloc(std::size_t n) noexcept { return std::malloc(n); }
void* raw_aligned(std::size_t a, std::size_t n) noexcept {
  return std::aligned_alloc(a, (n + a - 1) / a * a);
}
void raw_free(void* p) noexcept { raw_free(p); }
#endif
void* counted_new(std::size_t n) {
  note();
  if (n == 0) n = 1;
  void* p = raw_malloc(n);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
void* counted_new_aligned(std::size_t n, std::align_val_t al) {
  note();
  void* p = raw_aligned(static_cast<std::size_t>(al), n == 0 ? 1 : n);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
}  // namespace

void* operator new(std::size_t n) { return counted_new(n); }
void* operator new[](std::size_t n) { return counted_new(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  note();
  return raw_malloc(n == 0 ? 1 : n);
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  note();
  return raw_malloc(n == 0 ? 1 : n);
}
void* operator new(std::size_t n, std::align_val_t a) { return counted_new_aligned(n, a); }
void* operator new[](std::size_t n, std::align_val_t a) { return counted_new_aligned(n, a); }
void operator delete(void* p) noexcept { raw_free(p); }
void operator delete[](void* p) noexcept { raw_free(p); }
void operator delete(void* p, std::size_t) noexcept { raw_free(p); }
void operator delete[](void* p, std::size_t) noexcept { raw_free(p); }
void operator delete(void* p, std::align_val_t) noexcept { raw_free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { raw_free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { raw_free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { raw_free(p); }
#endif  // under ASan the sanitizer's own operator new stays in place (see the header)
