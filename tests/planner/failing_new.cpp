#include "failing_new.hpp"

#include <atomic>
#include <cstdlib>
#include <new>

namespace {
std::atomic<long> allocations_before_failure{-1};
}  // namespace

namespace test_support {
void fail_allocation_after(long n) { allocations_before_failure = n; }
}  // namespace test_support

// The replaceable global allocation functions (the array and nothrow forms
// call these). In a file of their own: seen inlined next to the tests, GCC
// warns that malloc's memory is freed by a mismatched function.
void* operator new(std::size_t n) {
  if (allocations_before_failure.load(std::memory_order_relaxed) >= 0 && allocations_before_failure.fetch_sub(1) == 0)
    throw std::bad_alloc();
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
