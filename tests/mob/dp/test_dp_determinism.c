/* Determinism of the DP loop of one module (the shipped module and DP system in the
 * small test environment models/mob/env-test.yaml: waves, gusts, current), and the
 * controller plug-in in the loop:
 *
 *   plugin_same_bits     examples/plugin-pid as the controller (kind plugin, the
 *                        built-in PID's gains as its parameters, mode plugin from the
 *                        scenario) gives the built-in PID's trajectory bit for bit: every
 *                        step's output equal (its mode number aside);
 *   same_seed_same_hash  two runs of one seed end with the same ms_world_hash, another
 *                        seed with another; and a committed hash of one run;
 *   snapshot_restore     snapshot at t1, run to t2, restore, run to t2 again: the same
 *                        hash and outputs (sensors', device control's and controller's
 *                        data blocks included: failures happen between t1 and t2);
 *   two_threads          two worlds of one ms_dp_system stepped on two threads at once
 *                        end as they do stepped one after the other. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>
#include <math.h>
#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <mobshift/base.h>
#include <mobshift/dp.h>
#include <mobshift/mob.h>

#include "base/ms_math.h"

#include "dp_rig.h"

#define TEST_ENV MS_SOURCE_DIR "/models/mob/env-test.yaml"

/* An output's bytes, hashed (the output call memsets the record first). */
static uint64_t hash_output(uint64_t h, const ms_dp_output *o) {
  return ms_hash_bytes(h, o, sizeof *o);
}

/* Runs n steps from where r is; returns the outputs' hash chained from h. */
static uint64_t run_steps(rig *r, int n, uint64_t h) {
  for (int k = 0; k < n; k++) {
    rig_step(r);
    h = hash_output(h, &r->o);
  }
  return h;
}

/* -------------------------------------------------------------- plug-in = PID -- */

#define PLUGIN_STEPS 1200 /* 600 s: the loads ramp up, the integral starts working */

static void add_param(ms_dp_controller_def *c, const char *name, double v) {
  assert_true(c->n_params < MS_DP_MAX_PARAMS);
  snprintf(c->params[c->n_params].name, sizeof c->params[0].name, "%s", name);
  c->params[c->n_params++].value = v;
}

/* The plug-in (examples/plugin-pid/pid_plugin.c: "the operations are written in the order
 * of mobshift's built-in PID") with the shipped file's gains and feed-forward terms (the
 * built-in's acceleration feed-forward is on, ms_pid_def_default, and its bias
 * feed-forward off) follows the built-in's trajectory to the bit: every step's output
 * the same bytes once the controller's mode number (plugin vs station_keeping) is
 * cleared. */
static void plugin_same_bits(void **state) {
  (void)state;
  rig *ref = rig_read(TEST_ENV), *plg = rig_read(TEST_ENV);
  ms_dp_controller_def *c = &plg->dp.controller;
  c->kind = MS_DP_CONTROLLER_PLUGIN;
  snprintf(c->plugin, sizeof c->plugin, "%s", MS_PID_PLUGIN_PATH);
  static const char *const dof[3] = {"surge", "sway", "yaw"};
  char key[32];
  for (int i = 0; i < 3; i++) {
    snprintf(key, sizeof key, "Tn_%s", dof[i]);
    add_param(c, key, c->natural_period[i]);
    snprintf(key, sizeof key, "zeta_%s", dof[i]);
    add_param(c, key, c->damping[i]);
    snprintf(key, sizeof key, "integral_limit_%s", dof[i]);
    add_param(c, key, c->integral_limit[i]);
  }
  add_param(c, "ki_factor", c->ki_factor);
  add_param(c, "wind_ff", c->wind_feedforward);
  add_param(c, "accel_ff", 1);
  add_param(c, "bias_ff", 0);
  rig_scenario(plg, "dp_plugin.yaml",
               "kind: scenario\n"
               "name: plug-in\n"
               "ramp: 60\n"
               "set_point: [3, -2]\n"
               "heading_deg: 2\n"
               "mode: plugin\n");
  ref->sc.set_point[0] = 3, ref->sc.set_point[1] = -2, ref->sc.heading_deg = 2;
  rig_start(ref, 9);
  rig_start(plg, 9);
  assert_int_equal(plg->o.controller_mode, MS_CONTROL_PLUGIN);
  assert_int_equal(ref->o.controller_mode, MS_CONTROL_STATION_KEEPING);
  int first_diff = -1;
  double tau_max = 0;
  for (int k = 0; k < PLUGIN_STEPS; k++) {
    rig_step(ref);
    rig_step(plg);
    assert_int_equal(plg->o.controller_mode, MS_CONTROL_PLUGIN);
    plg->o.controller_mode = ref->o.controller_mode;
    if (first_diff < 0 && memcmp(&ref->o, &plg->o, sizeof ref->o) != 0) first_diff = k;
    if (fabs(ref->o.tau_cmd[0]) > tau_max) tau_max = fabs(ref->o.tau_cmd[0]);
  }
  printf("plug-in vs built-in: %d steps, first difference at step %d; largest surge command "
         "%.3g N, final radial error %.3f m\n",
         PLUGIN_STEPS, first_diff, tau_max, ref->o.radial_error);
  assert_true(tau_max > 1e5); /* the law worked */
  assert_int_equal(first_diff, -1);
  rig_free(ref);
  rig_free(plg);
}

/* ------------------------------------------------------------------- one seed -- */

#define HASH_STEPS 600
/* ms_world_hash after HASH_STEPS steps of the shipped module and DP system in
 * env-test.yaml, seed 42, the default scenario with a 60 s ramp. It changes whenever
 * the physics, a device, the observer, the allocation or the controller changes, or the
 * shipped files do: when such a change is meant, run t_mob_dp_dp_determinism, check
 * the change is the intended one, and copy the hash it prints ("run hash") here. */
#define COMMITTED_HASH 0x45d14e899aaeb1e3ull

static void same_seed_same_hash(void **state) {
  (void)state;
  uint64_t hash[3], outs[3];
  const uint64_t seed[3] = {42, 42, 43};
  for (int j = 0; j < 3; j++) {
    rig *r = rig_read(TEST_ENV);
    rig_start(r, seed[j]);
    outs[j] = run_steps(r, HASH_STEPS, MS_HASH_INIT);
    hash[j] = ms_world_hash(r->w);
    rig_free(r);
  }
  printf("run hash %#llx (outputs %#llx); seed 43: %#llx\n", (unsigned long long)hash[0],
         (unsigned long long)outs[0], (unsigned long long)hash[2]);
  assert_true(hash[0] == hash[1] && outs[0] == outs[1]);
  assert_true(hash[2] != hash[0] && outs[2] != outs[0]);
  assert_true(hash[0] == COMMITTED_HASH);
}

/* ------------------------------------------------------------------- snapshots -- */

static const char failures_scenario[] =
    "kind: scenario\n"
    "name: failures between t1 and t2\n"
    "ramp: 60\n"
    "commands:\n"
    "  - {at: 320, command: fail, target: dgps1, failure: drift, rate: 0.1,\n"
    "     direction_deg: 45}\n"
    "  - {at: 350, command: fail, target: fp2, failure: stopped}\n"
    "  - {at: 380, command: fail, target: gyro1, failure: frozen}\n"
    "  - {at: 400, command: set_point, position: [2, 1], heading_deg: 3}\n";

/* t1 = 300 s, t2 = 600 s, failures of a reference, a thruster and a gyro and a new set
 * point in between: restored at t1 the world has t1's hash and reaches t2 with the same
 * hash and the same outputs at every step as the first time. */
static void snapshot_restore(void **state) {
  (void)state;
  rig *r = rig_read(TEST_ENV);
  rig_scenario(r, "dp_snap.yaml", failures_scenario);
  rig_start(r, 17);
  run_steps(r, 600, MS_HASH_INIT);
  uint64_t h1 = ms_world_hash(r->w);
  ms_error err;
  ms_snapshot *snap = ms_world_snapshot(r->w, &err);
  assert_non_null(snap);
  uint64_t o_first = run_steps(r, 600, MS_HASH_INIT);
  uint64_t h2 = ms_world_hash(r->w);
  assert_true(r->o.posref_status[0] != 0 || r->o.posref_mode[0] != 0);
  assert_int_not_equal(r->o.thruster_mode[1], 0); /* fp2 stopped */
  assert_int_equal(ms_world_restore(r->w, snap, &err), MS_OK);
  assert_true(ms_world_hash(r->w) == h1);
  assert_true(ms_world_time(r->w) == 300.0);
  uint64_t o_again = run_steps(r, 600, MS_HASH_INIT);
  printf("t1 %#llx, t2 %#llx, again %#llx (%zu snapshot bytes)\n", (unsigned long long)h1,
         (unsigned long long)h2, (unsigned long long)ms_world_hash(r->w), ms_snapshot_bytes(snap));
  assert_true(ms_world_hash(r->w) == h2);
  assert_true(o_again == o_first);
  ms_snapshot_free(snap);
  rig_free(r);
}

/* ----------------------------------------------------------------- two threads -- */

#define THREAD_STEPS 1200

typedef struct job {
  rig *r;          /* the system is shared; the world is the job's */
  int which;       /* 0: at the file's pose; 1: moved */
  uint64_t hash, outputs;
  int ok;
} job;

/* One world of the shared system, THREAD_STEPS steps; no cmocka calls (threads). */
static void *run_job(void *arg) {
  job *j = arg;
  const rig *r = j->r;
  ms_error err;
  ms_world_def wd = ms_dp_system_world_def(r->sys, 23);
  ms_world *w = ms_world_create(ms_dp_system_model(r->sys), &wd, &err);
  ms_dp_handles h;
  j->ok = 0;
  if (!w || ms_dp_system_add(r->sys, w, &h, &err) != MS_OK) return NULL;
  if (j->which) {
    const ms_mob_vars *v = ms_mob_system_vars(ms_dp_system_mob(r->sys));
    ms_world_set(w, h.module, v->n, 4.0);
    ms_world_set(w, h.module, v->e, -3.0);
    ms_world_set(w, h.module, v->psi, 0.02);
  }
  int ok = ms_world_settle(w) == MS_OK;
  uint64_t hh = MS_HASH_INIT;
  ms_dp_output o;
  for (int k = 0; k < THREAD_STEPS && ok; k++) {
    ok = ms_world_step(w) == MS_OK && ms_dp_system_output(r->sys, w, &h, &o) == MS_OK;
    hh = hash_output(hh, &o);
  }
  j->hash = ms_world_hash(w);
  j->outputs = hh;
  j->ok = ok;
  ms_world_free(w);
  return NULL;
}

static void two_threads(void **state) {
  (void)state;
  rig *r = rig_read(TEST_ENV);
  rig_scenario(r, "dp_threads.yaml", failures_scenario);
  rig_start(r, 23); /* builds the system; its own world is not used */
  job seq[2] = {{r, 0, 0, 0, 0}, {r, 1, 0, 0, 0}};
  run_job(&seq[0]);
  run_job(&seq[1]);
  assert_true(seq[0].ok && seq[1].ok);
  assert_true(seq[0].hash != seq[1].hash);
  job par[2] = {{r, 0, 0, 0, 0}, {r, 1, 0, 0, 0}};
  pthread_t th[2];
  for (int i = 0; i < 2; i++) assert_int_equal(pthread_create(&th[i], NULL, run_job, &par[i]), 0);
  for (int i = 0; i < 2; i++) assert_int_equal(pthread_join(th[i], NULL), 0);
  for (int i = 0; i < 2; i++) {
    printf("world %d: sequential %#llx / %#llx, threads %#llx / %#llx\n", i,
           (unsigned long long)seq[i].hash, (unsigned long long)seq[i].outputs,
           (unsigned long long)par[i].hash, (unsigned long long)par[i].outputs);
    assert_true(par[i].ok);
    assert_true(par[i].hash == seq[i].hash && par[i].outputs == seq[i].outputs);
  }
  rig_free(r);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(plugin_same_bits),
      cmocka_unit_test(same_seed_same_hash),
      cmocka_unit_test(snapshot_restore),
      cmocka_unit_test(two_threads),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
