/* SHIFT benchmark (issue #3): a road of N vehicles written in SHIFT, lowered and run on
 * the kernel, against the same model written with the C API. Each vehicle has 4
 * continuous states (x, v, y, vy), two lane modes with a guarded lane change, belongs
 * to the controller's set, which synchronises with all of them (tick) once per
 * simulated second, and at the end of the road (x >= 1000 m) exits, creating its
 * successor at the start and adding it to the set. RK4, h = 0.01 s, 10 000 steps,
 * SHIFT semantics. Prints per N:
 *   shift n=N component_steps_per_s=... capi_component_steps_per_s=... ratio=...
 *   bytecode_component_steps_per_s=... (the same program in the interpreter)
 *   allocs_in_steps=... (allocations of the SHIFT world inside continuous steps, where
 *   the flows run) ...
 * component_steps_per_s is the program lowered with native code (ms_shift_lower_options
 * .native: translated to C and built by the system compiler, native_build_s its wall
 * time); the run checks that both give the same state bits (same_bits=1).
 * restart_component_steps_per_s is the native program in the 1998 order
 * (MS_SWEEP_RESTART, what `mobshift shift` runs by default); the others sweep
 * MS_SWEEP_CONTINUE. N = 1000, 10 000 and 100 000 (a tenth of the steps).
 * Rates are per CPU second of this process. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <mobshift/hybrid.h>
#include <mobshift/shift.h>

#include "alloc_count.h"
#include "bench_clock.h"

/* The SHIFT program: models/shift/road.hs, N given to its preprocessor. */
#define ROAD MS_SOURCE_DIR "/models/shift/road.hs"

/* ------------------------------------------------------------- C API model -- */

typedef struct capi {
  ms_model *m;
  ms_type *veh, *ctl;
  int x, v, y, vy, vref, next, vctl, c, fleet, tick;
} capi;

static const capi *K; /* the model (read-only after build) */

static int flow0(ms_eval *ev, const double *x, double *dx, void *u) {
  (void)u;
  double vref = ms_get(ev, ms_self(ev), K->vref);
  dx[0] = x[1];
  dx[1] = 0.1 * (vref - x[1]);
  dx[2] = x[3];
  dx[3] = -2 * x[2] - 1.5 * x[3];
  return 0;
}

static int flow1(ms_eval *ev, const double *x, double *dx, void *u) {
  (void)u;
  double vref = ms_get(ev, ms_self(ev), K->vref);
  dx[0] = x[1];
  dx[1] = 0.1 * (vref - x[1]);
  dx[2] = x[3];
  dx[3] = -2 * (x[2] - 3.5) - 1.5 * x[3];
  return 0;
}

static int g_lane(ms_eval *ev, void *u) {
  (void)u;
  ms_cid s = ms_self(ev);
  return ms_get(ev, s, K->x) >= ms_get(ev, s, K->next);
}

static int a_lane(ms_eval *ev, void *u) {
  (void)u;
  ms_cid s = ms_self(ev);
  return ms_set(ev, s, K->next, ms_get(ev, s, K->next) + 150) == MS_OK ? 0 : -1;
}

static int a_tick(ms_eval *ev, void *u) {
  (void)u;
  ms_cid s = ms_self(ev);
  double vref = ms_get(ev, s, K->vref);
  return ms_set(ev, s, K->vref, vref > 26 ? 24 : vref + 0.5) == MS_OK ? 0 : -1;
}

static int g_exit(ms_eval *ev, void *u) {
  (void)u;
  return ms_get(ev, ms_self(ev), K->x) >= 1000;
}

static int a_exit(ms_eval *ev, void *u) {
  (void)u;
  ms_cid s = ms_self(ev), n;
  ms_cid ctl = ms_get_link(ev, s, K->vctl);
  if (ms_create(ev, K->veh, &n) != MS_OK) return -1;
  ms_set_link(ev, n, K->vctl, ctl);
  ms_set(ev, n, K->x, ms_get(ev, s, K->x) - 1000);
  ms_set(ev, n, K->v, ms_get(ev, s, K->v));
  ms_set(ev, n, K->next, 150);
  return ms_set_add(ev, ctl, K->fleet, n) == MS_OK ? 0 : -1;
}

static int ctl_flow(ms_eval *ev, const double *x, double *dx, void *u) {
  (void)ev, (void)x, (void)u;
  dx[0] = 1;
  return 0;
}

static int g_ctl(ms_eval *ev, void *u) {
  (void)u;
  return ms_get(ev, ms_self(ev), K->c) >= 1;
}

static int a_ctl(ms_eval *ev, void *u) {
  (void)u;
  return ms_set(ev, ms_self(ev), K->c, 0) == MS_OK ? 0 : -1;
}

static void capi_build(capi *k) {
  k->m = ms_model_create();
  ms_type *v = k->veh = ms_model_add_type(k->m, "Veh", NULL);
  ms_type *c = k->ctl = ms_model_add_type(k->m, "Ctl", NULL);
  k->vctl = ms_type_add_var(v, "ctl", MS_VAR_LINK, MS_ROLE_STATE, 0);
  ms_type_set_var_target(v, k->vctl, c);
  k->vref = ms_type_add_var(v, "vref", MS_VAR_NUMBER, MS_ROLE_STATE, 0);
  k->next = ms_type_add_var(v, "next", MS_VAR_NUMBER, MS_ROLE_STATE, 0);
  k->x = ms_type_add_var(v, "x", MS_VAR_NUMBER, MS_ROLE_OUTPUT, MS_VAR_CONTINUOUS);
  k->v = ms_type_add_var(v, "v", MS_VAR_NUMBER, MS_ROLE_OUTPUT, MS_VAR_CONTINUOUS);
  k->y = ms_type_add_var(v, "y", MS_VAR_NUMBER, MS_ROLE_OUTPUT, MS_VAR_CONTINUOUS);
  k->vy = ms_type_add_var(v, "vy", MS_VAR_NUMBER, MS_ROLE_OUTPUT, MS_VAR_CONTINUOUS);
  ms_type_set_var_default(v, k->vref, 25);
  ms_type_set_var_default(v, k->next, 150);
  ms_type_set_var_default(v, k->v, 25);
  k->tick = ms_type_add_event(v, "tick", MS_EVENT_CLOSED);
  int l0 = ms_type_add_mode(v, "lane0"), l1 = ms_type_add_mode(v, "lane1");
  ms_mode_set_flow(v, l0, flow0, NULL);
  ms_mode_set_flow(v, l1, flow1, NULL);
  int t = ms_type_add_transition(v, l0, l1);
  ms_trans_set_guard(v, t, g_lane, NULL);
  ms_trans_set_action(v, t, a_lane, NULL);
  t = ms_type_add_transition(v, l1, l0);
  ms_trans_set_guard(v, t, g_lane, NULL);
  ms_trans_set_action(v, t, a_lane, NULL);
  for (int md = 0; md < 2; md++) {
    t = ms_type_add_transition(v, md, md);
    ms_trans_add_event(v, t, k->tick);
    ms_trans_set_action(v, t, a_tick, NULL);
  }
  t = ms_type_add_transition(v, MS_MODE_ANY, MS_MODE_EXIT);
  ms_trans_set_guard(v, t, g_exit, NULL);
  ms_trans_set_action(v, t, a_exit, NULL);
  k->fleet = ms_type_add_var(c, "fleet", MS_VAR_SET, MS_ROLE_INPUT, 0);
  ms_type_set_var_target(c, k->fleet, v);
  k->c = ms_type_add_var(c, "c", MS_VAR_NUMBER, MS_ROLE_STATE, MS_VAR_CONTINUOUS);
  int run = ms_type_add_mode(c, "run");
  ms_mode_set_flow(c, run, ctl_flow, NULL);
  t = ms_type_add_transition(c, run, run);
  ms_trans_add_sync_set(c, t, k->fleet, k->tick, MS_SYNC_ALL, -1);
  ms_trans_set_guard(c, t, g_ctl, NULL);
  ms_trans_set_action(c, t, a_ctl, NULL);
  if (ms_model_finalize(k->m, NULL) != MS_OK) {
    fprintf(stderr, "bench_shift: %s\n", ms_model_error(k->m));
    exit(1);
  }
  K = k;
}

/* Runs `steps` steps of world w; returns CPU seconds. */
static double timed(ms_world *w, long steps, long *transitions) {
  ms_world_settle(w);
  ms_hooks hooks = {ms_bench_count_on, ms_bench_count_off, NULL, NULL, NULL};
  ms_world_set_hooks(w, &hooks);
  long t0 = ms_world_transitions(w);
  double c0 = cpu_now();
  if (ms_world_run_steps(w, steps) != MS_OK) {
    fprintf(stderr, "bench_shift: %s\n", ms_world_error(w));
    exit(1);
  }
  *transitions = ms_world_transitions(w) - t0;
  return cpu_now() - c0;
}

static ms_world_def world_def(void) {
  ms_world_def d = ms_world_def_default();
  d.step = 0.01;
  d.seed = 1;
  d.semantics = MS_SEM_SHIFT;
  return d;
}

typedef struct shift_run {
  double cpu_s, build_s;
  long allocs, transitions;
  size_t alive;
  uint64_t hash;
  int codes, native;
} shift_run;

/* The SHIFT program for n vehicles, lowered (to bytecode, or native code) and run. */
static shift_run run_shift(long n, long steps, int native, ms_sweep sweep) {
  shift_run R = {0};
  char def[32];
  snprintf(def, sizeof def, "N=%ld", n);
  const char *defs[1] = {def};
  ms_shift_options o = ms_shift_options_default();
  o.defines = defs;
  o.n_defines = 1;
  ms_shift_program *p = NULL;
  ms_error err;
  if (ms_shift_parse_file(ROAD, &o, &p, &err) != MS_OK) {
    fprintf(stderr, "bench_shift: %s: %s\n", ROAD, err.message);
    exit(1);
  }
  ms_shift_lower_options lo = ms_shift_lower_options_default();
  lo.native = native;
  ms_shift_model *sm = NULL;
  if (ms_shift_lower(p, &lo, &sm, &err) != MS_OK) {
    fprintf(stderr, "bench_shift: %s\n", err.message);
    exit(1);
  }
  R.codes = ms_shift_model_code_count(sm, &R.native, &R.build_s);
  ms_world_def d = world_def();
  d.sweep = sweep;
  ms_world *w = ms_world_create(ms_shift_model_kernel(sm), &d, &err);
  if (!w) {
    fprintf(stderr, "bench_shift: %s\n", err.message);
    exit(1);
  }
  ms_bench_allocs = 0;
  R.cpu_s = timed(w, steps, &R.transitions);
  R.allocs = ms_bench_allocs;
  R.alive = ms_world_count(w, ms_shift_model_type(sm, "Veh"));
  R.hash = ms_world_hash(w);
  ms_world_free(w);
  ms_shift_model_free(sm);
  ms_shift_program_free(p);
  return R;
}

/* The C API model with the SHIFT program's initial fleet, run; CPU seconds. */
static double run_capi(long n, long steps, const capi *k, long *tr_c, size_t *alive_c) {
  ms_world_def d = world_def();
  ms_error err;
  ms_world *w = ms_world_create(k->m, &d, &err);
  ms_cid ctl;
  ms_world_create_component(w, k->ctl, &ctl);
  for (long i = 0; i < n; i++) { /* the order of the SHIFT set former */
    ms_cid v;
    ms_world_create_component(w, k->veh, &v);
    ms_world_set_link(w, v, k->vctl, ctl);
    ms_world_set(w, v, k->x, 1000.0 * (double)i / (double)n);
    ms_world_set(w, v, k->v, 20.0 + 7.0 * (double)i / (double)n);
    ms_world_set(w, v, k->next, 1000.0 * (double)i / (double)n + 150);
    ms_world_set_add(w, ctl, k->fleet, v);
  }
  double cpu_c = timed(w, steps, tr_c);
  *alive_c = ms_world_count(w, k->veh);
  ms_world_free(w);
  return cpu_c;
}

/* Each rate is the best of `reps` runs, native, bytecode and C API runs alternating: the
 * machine is shared, and the fastest run is the one least disturbed. MS_BENCH_SHIFT_ONLY=native
 * (or bytecode, capi) runs that one alone, for profiling. */
static void run(long n, long steps, int reps, const capi *k) {
  const char *only = getenv("MS_BENCH_SHIFT_ONLY");
  if (only && *only) {
    long tr;
    size_t alive;
    double s = !strcmp(only, "capi")
                   ? run_capi(n, steps, k, &tr, &alive)
                   : run_shift(n, steps, !strcmp(only, "native"), MS_SWEEP_CONTINUE).cpu_s;
    printf("shift n=%ld %s_component_steps_per_s=%.3g\n", n, only,
           (double)n * (double)steps / s);
    return;
  }
  shift_run nat = {0}, byt = {0}, r98 = {0};
  double cpu_c = 0;
  long tr_c = 0;
  size_t alive_c = 0;
  for (int r = 0; r < reps; r++) {
    shift_run x = run_shift(n, steps, 1, MS_SWEEP_CONTINUE),
              y = run_shift(n, steps, 0, MS_SWEEP_CONTINUE);
    shift_run z = run_shift(n, steps, 1, MS_SWEEP_RESTART); /* the 1998 order */
    if (x.hash != y.hash || x.transitions != y.transitions) {
      fprintf(stderr, "bench_shift: native and bytecode runs differ\n");
      exit(1);
    }
    if (r == 0 || x.cpu_s < nat.cpu_s) nat = x;
    if (r == 0 || y.cpu_s < byt.cpu_s) byt = y;
    if (r == 0 || z.cpu_s < r98.cpu_s) r98 = z;
    double c = run_capi(n, steps, k, &tr_c, &alive_c);
    if (r == 0 || c < cpu_c) cpu_c = c;
  }
  double rs = (double)n * (double)steps / nat.cpu_s, rb = (double)n * (double)steps / byt.cpu_s,
         rc = (double)n * (double)steps / cpu_c;
  printf(
      "shift n=%ld component_steps_per_s=%.3g capi_component_steps_per_s=%.3g ratio=%.2f "
      "bytecode_component_steps_per_s=%.3g bytecode_ratio=%.2f native_codes=%d/%d "
      "native_build_s=%.2f allocs_in_steps=%ld transitions=%ld capi_transitions=%ld "
      "alive=%zu capi_alive=%zu same_bits=%d restart_component_steps_per_s=%.3g "
      "restart_transitions=%ld\n",
      n, rs, rc, rc / rs, rb, rc / rb, nat.native, nat.codes, nat.build_s, byt.allocs,
      nat.transitions, tr_c, nat.alive, alive_c, nat.hash == byt.hash,
      (double)n * (double)steps / r98.cpu_s, r98.transitions);
  fflush(stdout);
}

int main(int argc, char **argv) {
  capi k;
  capi_build(&k);
  long only = argc > 1 ? atol(argv[1]) : 0;
  long steps = argc > 2 ? atol(argv[2]) : 10000;
  /* N = 100 000 runs a tenth of the steps (10^8 component-steps each, as N = 10 000) */
  const long ns[3] = {1000, 10000, 100000};
  if (only > 0) run(only, steps, 1, &k); /* any N: bench_shift N [STEPS] */
  for (int i = 0; i < 3 && only <= 0; i++)
    run(ns[i], ns[i] > 10000 ? steps / 10 : steps, ns[i] > 1000 ? 2 : 3, &k);
  ms_model_free(k.m);
  return 0;
}
