#pragma once
// This thread's CPU clock: benchmarks and the planner node measure planning work with it, because other
// processes on a shared machine stretch wall times but not the CPU a thread gets.
#include <time.h>

namespace dtrrt::eval {

inline double threadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace dtrrt::eval
