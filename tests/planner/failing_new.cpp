#include "failing_new.hpp"

#include <atomic>
#include <cstdlib>
#include <new>

namespace {
std::atomic<long> allocations_before_failure{-1};
std::atomic<long> failures_left{0};  // after the countdown: how many fail in a row
std::atomic<bool> failed{false};
}  // namespace

namespace test_support {
void fail_allocation_after(long n) { fail_allocations_after(n, 1); }
void fail_allocations_after(long n, long count) {
  failures_left = n < 0 ? 0 : count;
  failed = false;
  allocations_before_failure = n;
}
bool allocation_failed() { return failed; }
}  // namespace test_support

// The replaceable global allocation functions (the array and nothrow forms
// call these). In a file of their own: seen inlined next to the tests, GCC
// warns that malloc's memory is freed by a mismatched function.
void* operator new(std::size_t n) {
  if (allocations_before_failure.load(std::memory_order_relaxed) >= 0 && allocations_before_failure.fetch_sub(1) == 0) {
    // Each failure but the last winds the countdown back to fail the next.
    if (failures_left.fetch_sub(1) > 1) allocations_before_failure = 0;
    failed = true;
    throw std::bad_alloc();
  }
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
