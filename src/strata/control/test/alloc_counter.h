#pragma once
// Counts global operator new calls between start and stop (replaced in alloc_counter.cc).
namespace strata::test {
void start_counting_allocations();
long stop_counting_allocations();
}  // namespace strata::test
