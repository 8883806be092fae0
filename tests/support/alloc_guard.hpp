// SPDX-License-Identifier: MIT
// Host no-allocation guard for tests.
//
// alloc_guard.cpp replaces the global operator new/delete family and (with glibc, outside
// sanitizer builds) malloc/calloc/realloc/free with counting versions. Counting happens only
// while an AllocGuard is alive, so gtest's own allocations elsewhere do not count.
//
//   ptp::test::AllocGuard g;
//   block.step(x);
//   EXPECT_EQ(g.count(), 0u);
#pragma once

#include <cstddef>

namespace ptp::test {

/// True when operator new/delete are counted (false under ASan, which owns the allocator:
/// there the guard counts nothing and the negative-control test is skipped).
bool new_counted() noexcept;
/// True when malloc/calloc/realloc are counted too (glibc, not under ASan).
bool malloc_counted() noexcept;

class AllocGuard {
 public:
  AllocGuard() noexcept;
  ~AllocGuard();
  AllocGuard(const AllocGuard&) = delete;
  AllocGuard& operator=(const AllocGuard&) = delete;
  /// Allocations (new or malloc family) since this guard was created.
  [[nodiscard]] std::size_t count() const noexcept;

 private:
  std::size_t start_;
  bool outer_active_;
};

/// Run f() inside a guard and return how many allocations it made.
template <class F>
std::size_t count_allocations(F&& f) {
  AllocGuard g;
  f();
  return g.count();
}

}  // namespace ptp::test
