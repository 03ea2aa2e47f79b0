/* A mode with more edges than the discrete phase's skip mask holds (32): an edge past
 * the 32nd is tried like any other (it used to shift 1u by 32 or more, undefined
 * behaviour that UBSan reports), in both sweeps. Forty edges from `wait`, the first 39
 * guarded false; the 40th goes to `done` at t >= 1 s, and a closed event on the type
 * (so the mask is built) that no edge of `wait` carries. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include <mobshift/hybrid.h>

#define EDGES 40

static int never(ms_eval *ev, void *user) {
  (void)ev, (void)user;
  return 0;
}

static int after_one_second(ms_eval *ev, void *user) {
  (void)user;
  return ms_time(ev) >= 1.0;
}

static void run(ms_sweep sweep) {
  ms_model *m = ms_model_create();
  ms_type *t = ms_model_add_type(m, "Many", NULL);
  int e = ms_type_add_event(t, "e", MS_EVENT_CLOSED);
  int wait = ms_type_add_mode(t, "wait"), done = ms_type_add_mode(t, "done");
  for (int k = 0; k < EDGES; k++) {
    int tr = ms_type_add_transition(t, wait, done);
    ms_trans_set_guard(t, tr, k == EDGES - 1 ? after_one_second : never, NULL);
  }
  int back = ms_type_add_transition(t, done, done); /* the event's edge, never taken */
  ms_trans_add_event(t, back, e);
  ms_trans_set_guard(t, back, never, NULL);
  assert_int_equal(ms_model_finalize(m, NULL), MS_OK);
  ms_world_def d = ms_world_def_default();
  d.step = 0.25;
  d.sweep = sweep;
  ms_world *w = ms_world_create(m, &d, NULL);
  assert_non_null(w);
  ms_cid c;
  assert_int_equal(ms_world_create_component(w, t, &c), MS_OK);
  assert_int_equal(ms_world_run_until(w, 0.75), MS_OK);
  assert_string_equal(ms_type_mode_name(t, ms_world_mode(w, c)), "wait");
  assert_int_equal(ms_world_run_until(w, 1.5), MS_OK);
  assert_string_equal(ms_type_mode_name(t, ms_world_mode(w, c)), "done");
  assert_int_equal(ms_world_transitions(w), 1);
  ms_world_free(w);
  ms_model_free(m);
}

static void continue_sweep(void **state) {
  (void)state;
  run(MS_SWEEP_CONTINUE);
}

static void restart_sweep(void **state) {
  (void)state;
  run(MS_SWEEP_RESTART);
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(continue_sweep),
                                     cmocka_unit_test(restart_sweep)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
