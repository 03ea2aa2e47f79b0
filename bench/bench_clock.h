/* Clocks of the benchmarks: CPU time of this process (the figures are per core, and
 * other processes on a shared machine must not count against them) and wall time. */
#ifndef MS_BENCH_CLOCK_H
#define MS_BENCH_CLOCK_H
#include <time.h>

static inline double bench_seconds(clockid_t clock) {
  struct timespec ts;
  clock_gettime(clock, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}
static inline double cpu_now(void) { return bench_seconds(CLOCK_PROCESS_CPUTIME_ID); }
static inline double wall_now(void) { return bench_seconds(CLOCK_MONOTONIC); }
#endif
