#pragma once
// An operator new that can be told to fail: this test program replaces the
// global one (failing_new.cpp) so that tests reach the code paths a
// std::bad_alloc takes. Off unless a test turns it on.

namespace test_support {

/// The next n allocations by operator new succeed and the one after throws
/// std::bad_alloc (once: the countdown then stops). n < 0: none fails.
void fail_allocation_after(long n);

/// The same, but `count` allocations in a row fail (then none does).
void fail_allocations_after(long n, long count);

/// Whether an allocation has failed since the countdown was last set.
bool allocation_failed();

}  // namespace test_support
