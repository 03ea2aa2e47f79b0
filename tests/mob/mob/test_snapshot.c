/* Snapshots of a MOB world in mid-transition and its determinism (three shipped modules,
 * the default supervisor, the small test sea models/mob/env-test.yaml: waves, gusts,
 * current, a soliton at 300 s):
 *
 *   mid_disassembly  the MOB starts assembled; module 3 disassembles at 60 s (departs 30 m
 *                    astern); at 150 s, halfway out, the world is snapshot and restored into
 *                    a fresh world of the same model (created with another seed: the
 *                    snapshot carries the streams). Both continue to 20 s past the end of
 *                    the disassembly (disassembling -> assembled, at 385 s): the world hash
 *                    and every byte of the MOB's output record equal at every step, the
 *                    supervisor's changes at the same instants.
 *   mid_approach     calm water; the modules start 20 m apart and assemble at 10 s;
 *                    snapshot at 60 s, while the followers approach; the same comparison
 *                    to 60 s past assembling -> assembled (at 328 s), through the bridges'
 *                    lowering after their 30 s hold.
 * Both take capture tolerances of 2 m and 0.06 m/s (the MOB file's defaults are 1 m and
 * 0.03 m/s) so that the modules settle sooner: the test stays short under ASan.
 *   seeds            one seed twice: the same hash and outputs; another seed: another;
 *                    and the committed hash of one run (COMMITTED_MOB_HASH).
 * The uninterrupted world runs beside the restored one, step by step. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>
#include <math.h>
#include <stdint.h>

#include <mobshift/base.h>

#include "mb_rig.h"

#define TEST_ENV MS_SOURCE_DIR "/models/mob/env-test.yaml"

/* The supervisor's mode changes of one world: time and new mode. */
typedef struct sup_log {
  int n;
  double t[16];
  int to[16];
} sup_log;

static int log_sup(ms_world *w, const ms_transition_info *info, void *user) {
  (void)w;
  sup_log *l = user;
  if (info->from_mode != info->to_mode && !strcmp(ms_type_name(info->type), "Supervisory_Controller") &&
      l->n < 16) {
    l->t[l->n] = info->t;
    l->to[l->n++] = info->to_mode;
  }
  return 0;
}

/* Steps r's world to t_snap, snapshots it, restores into a fresh world (seed + 1000),
 * then steps both comparing hashes and outputs at every step, until `after` seconds
 * past the supervisor's first mode change (at most to t_max). Returns the number of
 * compared steps; the supervisor logs after the snapshot in la, lb. */
static long branch_and_compare(mb_rig *r, uint64_t seed, double t_snap, double after, double t_max,
                               int mode_at_snap, sup_log *la, sup_log *lb) {
  while (ms_world_time(r->w) < t_snap - 1e-9) mb_rig_step(r);
  assert_int_equal(r->o.mode, mode_at_snap);
  ms_error err;
  ms_snapshot *snap = ms_world_snapshot(r->w, &err);
  assert_non_null(snap);
  ms_world_def wd = ms_mb_system_world_def(r->sys, seed + 1000);
  ms_world *w2 = ms_world_create(ms_mb_system_model(r->sys), &wd, &err);
  assert_non_null(w2);
  assert_int_equal(ms_world_restore(w2, snap, &err), MS_OK);
  assert_true(ms_world_hash(w2) == ms_world_hash(r->w));
  assert_true(ms_world_time(w2) == ms_world_time(r->w));
  ms_hooks ha = {.after_transition = log_sup, .user = la}, hb = {.after_transition = log_sup, .user = lb};
  ms_world_set_hooks(r->w, &ha);
  ms_world_set_hooks(w2, &hb);
  static ms_mb_output o2;
  long n = 0;
  while (ms_world_time(r->w) < t_max - 1e-9 && !(la->n && ms_world_time(r->w) >= la->t[0] + after)) {
    mb_rig_step(r);
    if (ms_world_step(w2) != MS_OK) fail_msg("restored world: %s", ms_world_error(w2));
    assert_int_equal(ms_mb_system_output(r->sys, w2, &r->h, &o2), MS_OK);
    n++;
    if (ms_world_hash(w2) != ms_world_hash(r->w))
      fail_msg("t = %g s: the restored world's hash differs", ms_world_time(r->w));
    if (memcmp(&o2, &r->o, sizeof o2) != 0)
      fail_msg("t = %g s: the restored world's outputs differ", ms_world_time(r->w));
  }
  printf("snapshot at %.0f s (%zu bytes), %ld steps compared, final hash %#llx\n", t_snap,
         ms_snapshot_bytes(snap), n, (unsigned long long)ms_world_hash(w2));
  ms_snapshot_free(snap);
  ms_world_free(w2);
  return n;
}

static void same_log(const sup_log *a, const sup_log *b) {
  assert_int_equal(a->n, b->n);
  for (int i = 0; i < a->n; i++) {
    assert_true(a->t[i] == b->t[i]);
    assert_int_equal(a->to[i], b->to[i]);
  }
}

static void mid_disassembly(void **state) {
  (void)state;
  mb_rig *r = mb_rig_read(TEST_ENV);
  r->mb.start_assembled = 1;
  r->mb.depart_distance = 30;
  r->mb.capture_distance = 2.0, r->mb.capture_speed = 0.06; /* a shorter settling */
  mb_rig_command(r, 60, MS_CMD_DISASSEMBLE, "m3");
  mb_rig_start(r, 11, NULL);
  sup_log la = {0}, lb = {0};
  branch_and_compare(r, 11, 150, 20, 1500, MS_MB_DISASSEMBLING, &la, &lb);
  /* the transition ended after the snapshot, in both worlds alike */
  assert_true(la.n >= 1);
  assert_int_equal(la.to[0], MS_MB_ASSEMBLED);
  printf("mid disassembly: disassembling -> assembled at %.1f s in both\n", la.t[0]);
  same_log(&la, &lb);
  assert_int_equal(r->o.platform_mode[2], MS_PLATFORM_FREE);
  mb_rig_free(r);
}

static void mid_approach(void **state) {
  (void)state;
  mb_rig *r = mb_rig_read(NULL);
  r->mb.standoff = 20;
  r->mb.capture_distance = 2.0, r->mb.capture_speed = 0.06;
  mb_rig_command(r, 10, MS_CMD_ASSEMBLE, NULL);
  mb_rig_start(r, 12, NULL);
  sup_log la = {0}, lb = {0};
  branch_and_compare(r, 12, 60, 60, 1500, MS_MB_ASSEMBLING, &la, &lb);
  assert_true(la.n >= 1);
  assert_int_equal(la.to[0], MS_MB_ASSEMBLED);
  printf("mid approach: assembling -> assembled at %.1f s in both\n", la.t[0]);
  same_log(&la, &lb);
  assert_true(r->o.bridge[0].usable || r->o.bridge[1].usable); /* lowered after the hold */
  mb_rig_free(r);
}

#define HASH_STEPS 200
/* ms_world_hash after HASH_STEPS steps of the MOB of three shipped modules (module.yaml,
 * dp-8az.yaml) in env-test.yaml, started assembled, module 3 disassembling at 30 s, seed
 * 42, the default supervisor. It changes whenever a module's physics, DP system, a joint,
 * a platform, the supervisor or the shipped files change (the committed DP hash of
 * tests/mob/dp/test_dp_determinism.c changes with most of these): when such a change is
 * meant, run t_mob_mob_snapshot, check the change is the intended one, and copy the hash
 * it prints ("MOB run hash") here. */
#define COMMITTED_MOB_HASH 0x3c9858893c4db5caull

static uint64_t hashed_run(uint64_t seed, uint64_t *outputs) {
  mb_rig *r = mb_rig_read(TEST_ENV);
  r->mb.start_assembled = 1;
  mb_rig_command(r, 30, MS_CMD_DISASSEMBLE, "m3");
  mb_rig_start(r, seed, NULL);
  uint64_t h = MS_HASH_INIT;
  for (int k = 0; k < HASH_STEPS; k++) {
    mb_rig_step(r);
    r->o.mode_name = NULL; /* a pointer into this run's model */
    h = ms_hash_bytes(h, &r->o, sizeof r->o);
  }
  assert_int_equal(r->o.mode, MS_MB_DISASSEMBLING);
  uint64_t w = ms_world_hash(r->w);
  mb_rig_free(r);
  *outputs = h;
  return w;
}

static void seeds(void **state) {
  (void)state;
  uint64_t o[3], h[3];
  const uint64_t seed[3] = {42, 42, 43};
  for (int j = 0; j < 3; j++) h[j] = hashed_run(seed[j], &o[j]);
  printf("MOB run hash %#llx (outputs %#llx); again %#llx (%#llx); seed 43: %#llx\n", (unsigned long long)h[0],
         (unsigned long long)o[0], (unsigned long long)h[1], (unsigned long long)o[1], (unsigned long long)h[2]);
  assert_true(h[0] == h[1] && o[0] == o[1]);
  assert_true(h[2] != h[0] && o[2] != o[0]);
  assert_true(h[0] == COMMITTED_MOB_HASH);
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(mid_disassembly), cmocka_unit_test(mid_approach),
                                     cmocka_unit_test(seeds)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
