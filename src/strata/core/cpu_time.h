#pragma once
/// @file
/// CPU time of the calling thread, for solve-time statistics that a loaded
/// machine's preemption must not inflate.

namespace strata {

/// CPU time the calling thread has used, in microseconds (CLOCK_THREAD_CPUTIME_ID).
double thread_cpu_us();

}  // namespace strata
