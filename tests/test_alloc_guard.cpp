// SPDX-License-Identifier: MIT
// The no-allocation guard itself: a negative control shows it catches allocations.
#include <gtest/gtest.h>

#include <cstdlib>
#include <memory>
#include <vector>

#include "alloc_guard.hpp"

namespace {

void* volatile g_sink = nullptr;  // keeps the compiler from eliding new/delete pairs

TEST(AllocGuard, CatchesOperatorNew) {
  if (!ptp::test::new_counted()) GTEST_SKIP() << "sanitizer build: the allocator is ASan's";
  const auto n = ptp::test::count_allocations([] {
    auto* p = new int(42);
    g_sink = p;
    delete p;
  });
  EXPECT_EQ(n, 1u);
}

TEST(AllocGuard, CatchesLibraryAllocations) {
  if (!ptp::test::new_counted()) GTEST_SKIP() << "sanitizer build: the allocator is ASan's";
  const auto n = ptp::test::count_allocations([] {
    std::vector<double> v(100);
    g_sink = v.data();
    auto sp = std::make_shared<int>(3);
    g_sink = sp.get();
  });
  EXPECT_EQ(n, 2u);
}

TEST(AllocGuard, CatchesMalloc) {
  if (!ptp::test::malloc_counted()) GTEST_SKIP() << "malloc is not interposed in this build";
  const auto n = ptp::test::count_allocations([] {
    void* p = std::malloc(16);
    g_sink = p;
    std::free(p);
  });
  EXPECT_EQ(n, 1u);
}

TEST(AllocGuard, CountsOnlyInsideScope) {
  auto* before = new int(1);
  g_sink = before;
  std::size_t n = 0;
  {
    ptp::test::AllocGuard g;
    n = g.count();
  }
  auto* after = new int(2);
  g_sink = after;
  delete before;
  delete after;
  EXPECT_EQ(n, 0u);
}

}  // namespace
