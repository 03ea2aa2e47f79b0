/* Bouncing ball: event location against the closed form, SHIFT semantics within one
 * step, and the Zeno limit reported instead of a hang.
 *
 * Closed form (ball dropped from h0 with restitution e under gravity g):
 *   t1 = sqrt(2 h0 / g),  t_n = t1 (1 + 2 e (1 - e^(n-1)) / (1 - e)),
 *   Zeno limit t_inf = t1 (1 + 2e / (1 - e)).
 * h0 = 1 m, g = 9.81 m/s^2, e = 0.8: 0.4515236, 1.1739615, 1.7519117, 2.2142719,
 * 2.5841601, 2.8800706 s; t_inf = 4.0637128 s (issue #2). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <mobshift/hybrid.h>

#define G 9.81
#define E 0.8

typedef struct ball {
  ms_model *m;
  ms_type *t;
  int x, v, fall, bounce;
  double impacts[256];
  int nimpacts;
  double v_before[256], x_before[256];
} ball;

static ball *B; /* the model under test; callbacks get it through user pointers */

static int flow(ms_eval *ev, const double *x, double *dx, void *user) {
  (void)ev;
  ball *b = user;
  dx[ms_type_var_slot(b->t, b->x)] = x[ms_type_var_slot(b->t, b->v)];
  dx[ms_type_var_slot(b->t, b->v)] = -G;
  return 0;
}

static int guard(ms_eval *ev, void *user) {
  ball *b = user;
  ms_cid s = ms_self(ev);
  return ms_get(ev, s, b->x) <= 0.0 && ms_get(ev, s, b->v) < 0.0;
}

static int indicator(ms_eval *ev, double *value, void *user) {
  ball *b = user;
  *value = ms_get(ev, ms_self(ev), b->x);
  return 0;
}

static int action(ms_eval *ev, void *user) {
  ball *b = user;
  ms_cid s = ms_self(ev);
  double v = ms_get(ev, s, b->v);
  if (b->nimpacts < 256) {
    b->v_before[b->nimpacts] = v;
    b->x_before[b->nimpacts] = ms_get(ev, s, b->x);
    b->impacts[b->nimpacts] = ms_time(ev);
  }
  b->nimpacts++;
  return ms_set(ev, s, b->v, -E * v) == MS_OK ? 0 : -1;
}

static ball *make_ball(void) {
  static ball b;
  memset(&b, 0, sizeof b);
  b.m = ms_model_create();
  b.t = ms_model_add_type(b.m, "Ball", NULL);
  b.x = ms_type_add_var(b.t, "x", MS_VAR_NUMBER, MS_ROLE_OUTPUT, MS_VAR_CONTINUOUS);
  b.v = ms_type_add_var(b.t, "v", MS_VAR_NUMBER, MS_ROLE_OUTPUT, MS_VAR_CONTINUOUS);
  ms_type_set_var_default(b.t, b.x, 1.0);
  ms_type_set_var_unit(b.t, b.x, "m");
  ms_type_set_var_unit(b.t, b.v, "m/s");
  b.fall = ms_type_add_mode(b.t, "fall");
  ms_mode_set_flow(b.t, b.fall, flow, &b);
  b.bounce = ms_type_add_transition(b.t, b.fall, b.fall);
  ms_trans_set_guard(b.t, b.bounce, guard, &b);
  ms_trans_set_action(b.t, b.bounce, action, &b);
  ms_trans_set_indicator(b.t, b.bounce, indicator, &b, MS_CROSS_FALLING);
  assert_int_equal(ms_model_finalize(b.m, NULL), MS_OK);
  B = &b;
  return &b;
}

static double closed_form(int n) {
  double t1 = sqrt(2.0 * 1.0 / G);
  return t1 * (1.0 + 2.0 * E * (1.0 - pow(E, n - 1)) / (1.0 - E));
}

static ms_world *make_world(ball *b, ms_semantics sem, double h) {
  ms_world_def d = ms_world_def_default();
  d.step = h;
  d.semantics = sem;
  ms_error err;
  ms_world *w = ms_world_create(b->m, &d, &err);
  assert_non_null(w);
  assert_int_equal(ms_world_create_component(w, b->t, NULL), MS_OK);
  return w;
}

static void closed_form_values(void **state) {
  (void)state;
  static const double expect[6] = {0.4515236, 1.1739615, 1.7519117,
                                   2.2142719, 2.5841601, 2.8800706};
  for (int n = 1; n <= 6; n++) assert_true(fabs(closed_form(n) - expect[n - 1]) < 1e-7);
}

static void located_impacts_within_1e8(void **state) {
  (void)state;
  ball *b = make_ball();
  ms_world *w = make_world(b, MS_SEM_LOCATED, 0.01);
  assert_int_equal(ms_world_run_until(w, 3.0), MS_OK);
  assert_int_equal(b->nimpacts, 6);
  for (int n = 1; n <= 6; n++) {
    double err = fabs(b->impacts[n - 1] - closed_form(n));
    assert_true(err < 1e-8);
  }
  /* The transition is taken where the crossing is, not at a step end. */
  assert_true(fabs(b->x_before[0]) < 1e-9);
  ms_world_free(w);
  ms_model_free(b->m);
}

/* SHIFT semantics: the guard is tested at step ends, so each impact is seen at the
 * first step end after the simulated trajectory crosses zero: never early, at most one
 * step late. The crossing of the simulated trajectory after a bounce at (x0, v0) is
 * the root of x0 + v0 s - g s^2 / 2 = 0 (RK4 is exact on this quadratic). */
static void shift_semantics_within_one_step(void **state) {
  (void)state;
  ball *b = make_ball();
  const double h = 0.05;
  ms_world *w = make_world(b, MS_SEM_SHIFT, h);
  assert_int_equal(ms_world_run_until(w, 3.0), MS_OK);
  assert_true(b->nimpacts >= 5);
  double first = b->impacts[0];
  assert_true(first >= closed_form(1) && first <= closed_form(1) + h + 1e-12);
  for (int n = 1; n < 5; n++) {
    double x0 = b->x_before[n - 1], v0 = -E * b->v_before[n - 1];
    double s = (v0 + sqrt(v0 * v0 + 2.0 * G * x0)) / G; /* x0 <= 0, v0 > 0 */
    double crossing = b->impacts[n - 1] + s;
    assert_true(b->impacts[n] >= crossing - 1e-9);
    assert_true(b->impacts[n] <= crossing + h + 1e-9);
  }
  ms_world_free(w);
  ms_model_free(b->m);
}

static void zeno_limit_is_reported(void **state) {
  (void)state;
  ball *b = make_ball();
  ms_world *w = make_world(b, MS_SEM_LOCATED, 0.01);
  ms_status st = ms_world_run_until(w, 5.0);
  assert_int_equal(st, MS_ERR_ZENO);
  const double limit = sqrt(2.0 / G) * (1.0 + 2.0 * E / (1.0 - E));
  assert_true(fabs(limit - 4.0637128) < 1e-7);
  double t = ms_world_time(w);
  assert_true(t <= limit + 1e-9 && t > limit - 1e-4);
  assert_non_null(strstr(ms_world_error(w), "Zeno"));
  assert_non_null(strstr(ms_world_error(w), "Ball 0"));
  /* Impacts accumulate geometrically: the gap shrinks by e each time. */
  int n = b->nimpacts;
  assert_true(n > 50);
  double g1 = b->impacts[20] - b->impacts[19], g2 = b->impacts[21] - b->impacts[20];
  assert_true(fabs(g2 / g1 - E) < 1e-6);
  ms_world_free(w);
  ms_model_free(b->m);
}

static void trace_writes_json_and_csv(void **state) {
  (void)state;
  ball *b = make_ball();
  ms_world *w = make_world(b, MS_SEM_LOCATED, 0.1);
  char *tbuf = NULL, *cbuf = NULL;
  size_t tn = 0, cn = 0;
  FILE *tf = open_memstream(&tbuf, &tn), *cf = open_memstream(&cbuf, &cn);
  ms_world_trace_transitions(w, tf);
  assert_int_equal(ms_world_trace_csv(w, cf, b->t, NULL, 0), MS_OK);
  assert_int_equal(ms_world_run_until(w, 0.5), MS_OK);
  fclose(tf);
  fclose(cf);
  assert_non_null(strstr(tbuf, "{\"t\":0.4515236"));
  assert_non_null(strstr(tbuf, "\"type\":\"Ball\",\"id\":0,\"from\":\"fall\",\"to\":\"fall\",\"events\":[],\"c\":"));
  assert_true(strncmp(cbuf, "t[s],type,id,x[m],v[m/s]\n", 25) == 0);
  assert_non_null(strstr(cbuf, "\n0.10000000000000001,Ball,0,"));
  free(tbuf);
  free(cbuf);
  ms_world_free(w);
  ms_model_free(b->m);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(closed_form_values),
      cmocka_unit_test(located_impacts_within_1e8),
      cmocka_unit_test(shift_semantics_within_one_step),
      cmocka_unit_test(zeno_limit_is_reported),
      cmocka_unit_test(trace_writes_json_and_csv),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
