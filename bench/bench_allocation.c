/* Thrust allocation benchmark: the shipped MOB module layout (eight azimuths on four
 * buses, ms_alloc_def_mob_module) on a station-keeping sequence of 1e5 control steps
 * (dt = 0.5 s): a mean environmental load plus a seeded first-order filtered random
 * process (time constant 60 s) in each DOF, with saturated stretches (the load
 * 2.2 times larger), a power limit on every bus, a thruster failure in the middle and
 * a bus power cut later. Warm-started as in use. Prints, per method,
 *   allocation thrusters=8 method=... us_per_call=... iters_mean=... iters_max=...
 *   saturated_pct=... allocs_in_calls=0
 * and allocation_calm for the QP on the same sequence without the storms.
 * us_per_call is CPU time of this process per call. `bench_allocation N` runs N calls
 * per method (at most 1e5); `bench_allocation N qp` (or `calm`) only the QP on the storm
 * (or calm) sequence: for callgrind, `valgrind --tool=callgrind bench_allocation 20000
 * qp`, then divide the instructions of ms_alloc_solve by N. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <mobshift/base.h>

#include "mob/devctl/allocation.h"

#include "alloc_count.h"
#include "bench_clock.h"

#define MAX_CALLS 100000

static int CALLS = MAX_CALLS;

typedef struct demand {
  double tau[MAX_CALLS][3];
} demand;

static demand seq;

/* storms = 1: 20 % of the time the load is 2.2 times larger (saturating the plant). */
static void make_sequence(int storms) {
  ms_rng g;
  ms_rng_seed(&g, 20261217);
  const double mean[3] = {3.0e6, 1.5e6, 5.0e7};      /* [N, N, N m] */
  const double sigma[3] = {2.0e6, 2.0e6, 1.5e8};     /* stationary std of the filter */
  const double dt = 0.5, tc = 60.0, phi = exp(-dt / tc), kq = sqrt(1 - phi * phi);
  double f[3] = {0, 0, 0};
  for (int k = 0; k < CALLS; k++) {
    double gain = (storms && (k / 5000) % 5 == 3) ? 2.2 : 1.0;
    for (int j = 0; j < 3; j++) {
      f[j] = phi * f[j] + kq * sigma[j] * ms_rng_normal(&g);
      seq.tau[k][j] = gain * (mean[j] + f[j]);
    }
  }
}

static int run(ms_alloc_method method, const char *label) {
  ms_alloc_def d = ms_alloc_def_mob_module();
  d.method = method;
  ms_alloc a;
  ms_alloc_state s;
  ms_alloc_result r;
  ms_error err;
  if (ms_alloc_compile(&d, &a, &err)) {
    fprintf(stderr, "bench_allocation: %s\n", err.message);
    return 1;
  }
  ms_alloc_state_init(&a, &s, NULL);
  ms_alloc_limits l = ms_alloc_limits_default();
  for (int b = 0; b < 4; b++) l.p_available[b] = 20e6; /* of 25 MW rated per bus */
  long iters = 0, iters_max = 0, sat = 0;
  double sink = 0;
  long a0 = ms_bench_allocs;
  ms_bench_counting = 1;
  double c0 = cpu_now();
  for (int k = 0; k < CALLS; k++) {
    if (k == CALLS / 2) l.available[5] = 0;           /* a thruster fails */
    if (k == 3 * CALLS / 4) l.p_available[2] = 8e6;   /* bus 2 loses generators */
    ms_status st = ms_alloc_solve(&a, &s, seq.tau[k], &l, &r, &err);
    if (st) {
      fprintf(stderr, "bench_allocation: %s\n", err.message);
      return 1;
    }
    iters += r.iterations;
    if (r.iterations > iters_max) iters_max = r.iterations;
    sat += r.saturated;
    sink += r.thrust[0] + r.slack[2] * 1e-9;
  }
  double cpu = cpu_now() - c0;
  ms_bench_counting = 0;
  long allocs = ms_bench_allocs - a0;
  printf("%s thrusters=%d method=%s us_per_call=%.3f iters_mean=%.2f iters_max=%ld "
         "saturated_pct=%.1f allocs_in_calls=%ld checksum=%.6e\n",
         label, d.n, ms_alloc_method_name(method), cpu / CALLS * 1e6, (double)iters / CALLS, iters_max,
         100.0 * (double)sat / CALLS, allocs, sink);
  return 0;
}

int main(int argc, char **argv) {
  if (argc > 1) {
    CALLS = atoi(argv[1]);
    if (CALLS < 1 || CALLS > MAX_CALLS) {
      fprintf(stderr, "bench_allocation: calls must be 1..%d\n", MAX_CALLS);
      return 2;
    }
  }
  const char *only = argc > 2 ? argv[2] : "";
  if (strcmp(only, "calm") == 0) {
    make_sequence(0);
    return run(MS_ALLOC_QP, "allocation_calm");
  }
  make_sequence(1);
  if (run(MS_ALLOC_QP, "allocation")) return 1;
  if (strcmp(only, "qp") == 0) return 0;
  if (run(MS_ALLOC_EXTENDED, "allocation")) return 1;
  if (run(MS_ALLOC_PSEUDO_INVERSE, "allocation")) return 1;
  make_sequence(0); /* the same without the storm stretches */
  return run(MS_ALLOC_QP, "allocation_calm");
}
