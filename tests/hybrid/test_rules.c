/* Synchronisation rules as the 1998 run-time applied them (run-time/discrete.c,
 * recompute_backpointers and push_sync_requirements), which decide SHIFT's ljoin and
 * mutex examples:
 *  - a closed event is referenced by every component having an edge, in ANY of its
 *    modes, whose item points at it; the referenced edge then needs EVERY such
 *    component to take, at the same instant, an edge from its current mode pointing
 *    at it (so a referencing component in another mode blocks it);
 *  - MS_SWEEP_RESTART (the 1998 order: newest component first, again from the newest
 *    after every collective transition, the guards found false tried first at the
 *    next phase); with `one` choosing in set order, mutex grants alternate between
 *    requests 0 and 1 and request 2 starves (the 1998 trace of mutex.hs,
 *    tests/shift/compat/traces/mutex.txt). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>
#include <string.h>

#include <mobshift/hybrid.h>

/* ---- two referencers, one in the wrong mode ---- */

static struct {
  ms_type *a, *b;
  int a_link, a_go, a_clock, b_e;
} R;

static int a_clock_flow(ms_eval *ev, const double *x, double *dx, void *user) {
  (void)ev;
  (void)x;
  (void)user;
  dx[ms_type_var_slot(R.a, R.a_clock)] = 1.0;
  return 0;
}

/* A leaves `wait` for `ready` at its go time. */
static int a_due(ms_eval *ev, void *user) {
  (void)user;
  ms_cid s = ms_self(ev);
  return ms_get(ev, s, R.a_clock) >= ms_get(ev, s, R.a_go);
}

static ms_model *referencers_model(void) {
  ms_model *m = ms_model_create();
  R.b = ms_model_add_type(m, "B", NULL);
  R.b_e = ms_type_add_event(R.b, "e", MS_EVENT_CLOSED);
  int b0 = ms_type_add_mode(R.b, "b0"), b1 = ms_type_add_mode(R.b, "b1");
  int t = ms_type_add_transition(R.b, b0, b1);
  ms_trans_add_event(R.b, t, R.b_e);

  R.a = ms_model_add_type(m, "A", NULL);
  R.a_link = ms_type_add_var(R.a, "b", MS_VAR_LINK, MS_ROLE_STATE, 0);
  ms_type_set_var_target(R.a, R.a_link, R.b);
  R.a_clock = ms_type_add_var(R.a, "c", MS_VAR_NUMBER, MS_ROLE_STATE, MS_VAR_CONTINUOUS);
  R.a_go = ms_type_add_var(R.a, "go", MS_VAR_NUMBER, MS_ROLE_STATE, 0);
  int wait = ms_type_add_mode(R.a, "wait"), ready = ms_type_add_mode(R.a, "ready");
  int done = ms_type_add_mode(R.a, "done");
  ms_mode_set_flow(R.a, wait, a_clock_flow, NULL);
  t = ms_type_add_transition(R.a, wait, ready);
  ms_trans_set_guard(R.a, t, a_due, NULL);
  t = ms_type_add_transition(R.a, ready, done); /* the only edge pointing at b:e */
  ms_trans_add_sync_link(R.a, t, R.a_link, R.b_e);
  assert_int_equal(ms_model_finalize(m, NULL), MS_OK);
  return m;
}

/* B's closed e is referenced by A1 and A2 (links, edges from `ready` only). A1 is
 * ready at t = 0, A2 only at t = 1: B may not take e alone, nor with A1 alone, until
 * A2 is ready too; then all three go together at t = 1. */
static void every_referencer_must_join(void **state) {
  (void)state;
  ms_model *m = referencers_model();
  ms_world_def d = ms_world_def_default();
  d.step = 0.25;
  ms_world *w = ms_world_create(m, &d, NULL);
  ms_cid b, a1, a2;
  assert_int_equal(ms_world_create_component(w, R.b, &b), MS_OK);
  assert_int_equal(ms_world_create_component(w, R.a, &a1), MS_OK);
  assert_int_equal(ms_world_create_component(w, R.a, &a2), MS_OK);
  ms_world_set_link(w, a1, R.a_link, b);
  ms_world_set_link(w, a2, R.a_link, b);
  ms_world_set(w, a2, R.a_go, 1.0);
  assert_int_equal(ms_world_run_until(w, 0.75), MS_OK);
  /* A1 is ready, A2 still waits in a mode with no edge pointing at b: blocked. */
  assert_string_equal(ms_type_mode_name(R.a, ms_world_mode(w, a1)), "ready");
  assert_string_equal(ms_type_mode_name(R.b, ms_world_mode(w, b)), "b0");
  assert_int_equal(ms_world_transitions(w), 1);
  assert_int_equal(ms_world_run_until(w, 1.5), MS_OK);
  assert_string_equal(ms_type_mode_name(R.b, ms_world_mode(w, b)), "b1");
  assert_string_equal(ms_type_mode_name(R.a, ms_world_mode(w, a1)), "done");
  assert_string_equal(ms_type_mode_name(R.a, ms_world_mode(w, a2)), "done");
  assert_int_equal(ms_world_transitions(w), 5); /* A1 wait->ready, A2 too, then 3 at once */
  ms_world_free(w);
  ms_model_free(m);
}

/* ---- mutex, SHIFT's example in the C API ---- */

static struct {
  ms_type *req, *res;
  int q_t, q_get, q_ack;
  int r_demand, r_current;
  long grants[3];
  int order[64], norder;
} X;

static int q_clock(ms_eval *ev, const double *x, double *dx, void *user) {
  (void)ev;
  (void)x;
  (void)user;
  dx[ms_type_var_slot(X.req, X.q_t)] = 1.0;
  return 0;
}

static int q_reset(ms_eval *ev, void *user) {
  (void)user;
  long id = ms_world_serial(ms_eval_world(ev), ms_self(ev));
  X.grants[id]++;
  if (X.norder < 64) X.order[X.norder++] = (int)id;
  return ms_set(ev, ms_self(ev), X.q_t, 0.0);
}

static int q_finished(ms_eval *ev, void *user) {
  (void)user;
  return ms_get(ev, ms_self(ev), X.q_t) > 0.5;
}

static int r_grant(ms_eval *ev, void *user) {
  (void)user;
  return ms_set_link(ev, ms_self(ev), X.r_current, ms_get_temp(ev, 0));
}

static ms_model *mutex_model(void) {
  ms_model *m = ms_model_create();
  X.req = ms_model_add_type(m, "Request", NULL);
  X.q_t = ms_type_add_var(X.req, "t", MS_VAR_NUMBER, MS_ROLE_STATE, MS_VAR_CONTINUOUS);
  X.q_get = ms_type_add_event(X.req, "get", MS_EVENT_CLOSED);
  X.q_ack = ms_type_add_event(X.req, "ack", MS_EVENT_CLOSED);
  int start = ms_type_add_mode(X.req, "start"), act = ms_type_add_mode(X.req, "act");
  int done = ms_type_add_mode(X.req, "done");
  ms_mode_set_flow(X.req, act, q_clock, NULL);
  int t = ms_type_add_transition(X.req, start, act);
  ms_trans_add_event(X.req, t, X.q_get);
  ms_trans_set_action(X.req, t, q_reset, NULL);
  t = ms_type_add_transition(X.req, act, done);
  ms_trans_add_event(X.req, t, X.q_ack);
  ms_trans_set_guard(X.req, t, q_finished, NULL);
  ms_type_add_transition(X.req, done, start);

  X.res = ms_model_add_type(m, "Resource", NULL);
  X.r_demand = ms_type_add_var(X.res, "demand", MS_VAR_SET, MS_ROLE_STATE, 0);
  ms_type_set_var_target(X.res, X.r_demand, X.req);
  X.r_current = ms_type_add_var(X.res, "current", MS_VAR_LINK, MS_ROLE_STATE, 0);
  ms_type_set_var_target(X.res, X.r_current, X.req);
  int idle = ms_type_add_mode(X.res, "idle"), busy = ms_type_add_mode(X.res, "busy");
  t = ms_type_add_transition(X.res, idle, busy);
  ms_trans_add_sync_set(X.res, t, X.r_demand, X.q_get, MS_SYNC_ONE, 0);
  ms_trans_set_action(X.res, t, r_grant, NULL);
  t = ms_type_add_transition(X.res, busy, idle);
  ms_trans_add_sync_link(X.res, t, X.r_current, X.q_ack);
  assert_int_equal(ms_model_finalize(m, NULL), MS_OK);
  return m;
}

static void run_mutex(ms_sweep sweep) {
  memset(X.grants, 0, sizeof X.grants);
  X.norder = 0;
  ms_model *m = mutex_model();
  ms_world_def d = ms_world_def_default();
  d.semantics = MS_SEM_SHIFT;
  d.sweep = sweep;
  ms_world *w = ms_world_create(m, &d, NULL);
  /* As in SHIFT's mutex.hs, whose Resource creates its requests in its initial
   * values: the requests come first, the Resource after them (newest). */
  ms_cid res, q[3];
  for (int i = 0; i < 3; i++)
    assert_int_equal(ms_world_create_component(w, X.req, &q[i]), MS_OK);
  assert_int_equal(ms_world_create_component(w, X.res, &res), MS_OK);
  for (int i = 0; i < 3; i++) ms_world_set_add(w, res, X.r_demand, q[i]);
  assert_int_equal(ms_world_run_until(w, 100.0), MS_OK);
  ms_world_free(w);
  ms_model_free(m);
}

/* The 1998 order: 0, 1, 0, 1, ...; 91 grants each in t < 100 (SHIFT-NOTES.md). A
 * request's closed `get` is referenced by the Resource in every mode, so no request
 * starts while the Resource is busy. */
static void mutex_restart_alternates(void **state) {
  (void)state;
  run_mutex(MS_SWEEP_RESTART);
  for (int i = 0; i < X.norder; i++) assert_int_equal(X.order[i], i % 2);
  assert_int_equal(X.grants[0], 91);
  assert_int_equal(X.grants[1], 91);
  assert_int_equal(X.grants[2], 0);
}

/* Going on with the sweep, request 0 is back in `start` before the Resource is tried
 * again: it gets every grant. Still one request at a time. */
static void mutex_continue_serves_first(void **state) {
  (void)state;
  run_mutex(MS_SWEEP_CONTINUE);
  assert_int_equal(X.grants[0], 182);
  assert_int_equal(X.grants[1] + X.grants[2], 0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(every_referencer_must_join),
      cmocka_unit_test(mutex_restart_alternates),
      cmocka_unit_test(mutex_continue_serves_first),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
