/* Kernel benchmark (issue #2): N components, each with 4 continuous states and 2 modes
 * with guarded transitions; half of them belong to a set that a controller component
 * synchronises with `members:tick(all)` once per simulated second. RK4, h = 0.01 s,
 * 10 000 steps (1 000 for N = 100 000). Prints per N:
 *   kernel n=N component_steps_per_s=... bytes_per_component=... allocs_in_steps=...
 * allocs_in_steps counts allocations inside continuous steps (between the before_step
 * and after_step hooks). Rates are per CPU second of this process. */
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include <mobshift/hybrid.h>

#include "alloc_count.h"
#include "bench_clock.h"

typedef struct model {
  ms_model *m;
  ms_type *veh, *mem, *ctl; /* free vehicles, set members (with tick edges), controller */
  int x[4], up, down, tick;
  int c, members;
} model;

static model M;

/* Two oscillators per vehicle; the mode switches the sign of a forcing term. */
static int flow_up(ms_eval *ev, const double *x, double *dx, void *user) {
  (void)ev;
  (void)user;
  dx[0] = x[1];
  dx[1] = -x[0] - 0.1 * x[1] + 1.0;
  dx[2] = x[3];
  dx[3] = -2.0 * x[2];
  return 0;
}

static int flow_down(ms_eval *ev, const double *x, double *dx, void *user) {
  (void)ev;
  (void)user;
  dx[0] = x[1];
  dx[1] = -x[0] - 0.1 * x[1] - 1.0;
  dx[2] = x[3];
  dx[3] = -2.0 * x[2];
  return 0;
}

static int guard_high(ms_eval *ev, void *user) {
  (void)user;
  return ms_get(ev, ms_self(ev), M.x[0]) > 0.5;
}

static int guard_low(ms_eval *ev, void *user) {
  (void)user;
  return ms_get(ev, ms_self(ev), M.x[0]) < -0.5;
}

static int tick_action(ms_eval *ev, void *user) {
  (void)user;
  ms_cid s = ms_self(ev);
  return ms_set(ev, s, M.x[3], 0.5 * ms_get(ev, s, M.x[3]));
}

static int ctl_flow(ms_eval *ev, const double *x, double *dx, void *user) {
  (void)ev;
  (void)x;
  (void)user;
  dx[0] = 1.0;
  return 0;
}

static int ctl_guard(ms_eval *ev, void *user) {
  (void)user;
  return ms_get(ev, ms_self(ev), M.c) >= 1.0;
}

static int ctl_action(ms_eval *ev, void *user) {
  (void)user;
  return ms_set(ev, ms_self(ev), M.c, 0.0);
}

/* A vehicle type; members also answer the controller's tick (a closed event: a
 * vehicle outside the set would take such an edge alone, again and again). */
static ms_type *vehicle_type(const char *name, int with_tick) {
  ms_type *t = ms_model_add_type(M.m, name, NULL);
  const char *names[4] = {"x1", "x2", "x3", "x4"};
  for (int i = 0; i < 4; i++)
    M.x[i] = ms_type_add_var(t, names[i], MS_VAR_NUMBER, MS_ROLE_OUTPUT, MS_VAR_CONTINUOUS);
  M.tick = ms_type_add_event(t, "tick", MS_EVENT_CLOSED);
  M.up = ms_type_add_mode(t, "up");
  M.down = ms_type_add_mode(t, "down");
  ms_mode_set_flow(t, M.up, flow_up, NULL);
  ms_mode_set_flow(t, M.down, flow_down, NULL);
  int tr = ms_type_add_transition(t, M.up, M.down);
  ms_trans_set_guard(t, tr, guard_high, NULL);
  tr = ms_type_add_transition(t, M.down, M.up);
  ms_trans_set_guard(t, tr, guard_low, NULL);
  for (int mode = 0; with_tick && mode < 2; mode++) {
    tr = ms_type_add_transition(t, mode, mode);
    ms_trans_add_event(t, tr, M.tick);
    ms_trans_set_action(t, tr, tick_action, NULL);
  }
  return t;
}

static void build(void) {
  M.m = ms_model_create();
  M.veh = vehicle_type("Vehicle", 0);
  M.mem = vehicle_type("Member", 1);
  M.ctl = ms_model_add_type(M.m, "Controller", NULL);
  M.c = ms_type_add_var(M.ctl, "c", MS_VAR_NUMBER, MS_ROLE_STATE, MS_VAR_CONTINUOUS);
  M.members = ms_type_add_var(M.ctl, "members", MS_VAR_SET, MS_ROLE_STATE, 0);
  ms_type_set_var_target(M.ctl, M.members, M.mem);
  int run = ms_type_add_mode(M.ctl, "run");
  ms_mode_set_flow(M.ctl, run, ctl_flow, NULL);
  int t = ms_type_add_transition(M.ctl, run, run);
  ms_trans_add_sync_set(M.ctl, t, M.members, M.tick, MS_SYNC_ALL, -1);
  ms_trans_set_guard(M.ctl, t, ctl_guard, NULL);
  ms_trans_set_action(M.ctl, t, ctl_action, NULL);
  if (ms_model_finalize(M.m, NULL) != MS_OK) {
    fprintf(stderr, "bench_kernel: %s\n", ms_model_error(M.m));
    exit(1);
  }
}

static void run(long n, long steps) {
  ms_world_def d = ms_world_def_default();
  d.step = 0.01;
  d.seed = 1;
  ms_error err;
  ms_world *w = ms_world_create(M.m, &d, &err);
  ms_cid ctl;
  ms_world_create_component(w, M.ctl, &ctl);
  for (long i = 0; i < n; i++) {
    ms_cid v;
    ms_world_create_component(w, i % 2 == 0 ? M.mem : M.veh, &v);
    ms_world_set(w, v, M.x[0], -0.4 + 0.8 * (double)i / (double)n);
    ms_world_set(w, v, M.x[2], 1.0);
    if (i % 2 == 0) ms_world_set_add(w, ctl, M.members, v);
  }
  ms_world_settle(w);
  ms_hooks hooks = {ms_bench_count_on, ms_bench_count_off, NULL, NULL, NULL};
  ms_world_set_hooks(w, &hooks);
  ms_bench_allocs = 0;
  long tr0 = ms_world_transitions(w);
  double c0 = cpu_now(), t0 = wall_now();
  ms_status st = ms_world_run_steps(w, steps);
  double cpu = cpu_now() - c0, wall = wall_now() - t0;
  if (st != MS_OK) {
    fprintf(stderr, "bench_kernel: %s\n", ms_world_error(w));
    exit(1);
  }
  printf("kernel n=%ld component_steps_per_s=%.3g bytes_per_component=%.0f allocs_in_steps=%ld "
         "transitions=%ld cpu_s=%.3f wall_s=%.3f\n",
         n, (double)n * (double)steps / cpu, ms_world_bytes_per_component(w), ms_bench_allocs,
         ms_world_transitions(w) - tr0, cpu, wall);
  fflush(stdout);
  ms_world_free(w);
}

int main(int argc, char **argv) {
  build();
  long only = argc > 1 ? atol(argv[1]) : 0;
  const long ns[4] = {100, 1000, 10000, 100000};
  for (int i = 0; i < 4; i++) {
    if (only && ns[i] != only) continue;
    run(ns[i], ns[i] >= 100000 ? 1000 : 10000);
  }
  ms_model_free(M.m);
  return 0;
}
