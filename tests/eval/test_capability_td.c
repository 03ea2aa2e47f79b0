/* DP capability, Level 3 (time domain, bisection over the table) on the shipped module:
 * tables whose answer is known by construction (a mild row every direction holds and a
 * row no DP system can hold: a 5 m/s current, ten times the design current, on a 400 m
 * hull), limits no run can break (the last row everywhere, in ceil(log2(n + 1)) runs),
 * the bisection's run count, a failure group, bad definitions, and the same answer twice
 * (determinism). Runs are short (a few minutes simulated) to keep the test quick. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <mobshift/eval_capability.h>

typedef struct fixture {
  ms_mob_module *mod;
  ms_dp_def dp;
} fixture;

static int setup(void **state) {
  fixture *f = calloc(1, sizeof *f);
  ms_mob_module_def md = ms_mob_module_def_default();
  ms_error err;
  if (!f || ms_mob_module_read(MS_SOURCE_DIR "/models/mob/module.yaml", &md, NULL, &err) ||
      ms_mob_module_create(&md, &f->mod, &err))
    return -1;
  f->dp = ms_dp_def_default();
  if (ms_dp_read(MS_SOURCE_DIR "/models/mob/dp-8az.yaml", &f->dp, NULL, &err)) return -1;
  *state = f;
  return 0;
}

static int teardown(void **state) {
  fixture *f = *state;
  ms_mob_module_free(f->mod);
  free(f);
  return 0;
}

static ms_cap_td_def short_runs(void) {
  ms_cap_td_def td = ms_cap_td_def_default();
  td.duration = 150.0, td.warmup = 75.0, td.ramp = 40.0, td.dt = 1.0;
  td.wave_frequencies = 20;
  return td;
}

/* calm, mild (Beaufort 3 of DNV-ST-0111 with half its current), impossible */
static const ms_cap_env_row known_rows[] = {
    {0, 0.0, 0.0, 0.0, 0.0}, {3, 5.4, 0.8, 5.5, 0.4}, {12, 40.0, 0.0, 0.0, 5.0}};

static void known_table_everywhere_the_mild_row(void **state) {
  fixture *f = *state;
  ms_cap_def def = ms_cap_def_default();
  def.rows = known_rows, def.n_rows = 3;
  ms_cap_td_def td = short_runs();
  ms_cap_td_result *r = malloc(sizeof *r);
  ms_error err;
  assert_int_equal(ms_cap_module_td(f->mod, &f->dp, &def, &td, NULL, NULL, r, &err), MS_OK);
  assert_int_equal(r->n, MS_CAP_DIRECTIONS);
  for (int d = 0; d < r->n; d++) {
    const ms_cap_td_point *p = &r->points[d];
    assert_true(p->row.direction_deg == 10.0 * d);
    assert_int_equal(p->row.highest_row, 1);
    assert_int_equal(p->row.beaufort, 3);
    /* bisection over 3 rows from (-1, 3): the mild row, then the impossible one */
    assert_int_equal(p->runs, 2);
    assert_true(p->max_radial > 0 && p->max_radial <= td.radial_limit);
    assert_true(p->max_heading_deg >= 0 && p->max_heading_deg <= td.heading_limit_deg);
  }
  /* the impossible row stops early: fewer steps than two whole runs a direction */
  assert_true(r->steps < 2L * MS_CAP_DIRECTIONS * 150L);
  free(r);
}

static void unbreakable_limits_hold_the_last_row(void **state) {
  fixture *f = *state;
  ms_cap_def def = ms_cap_def_default(); /* the DNV table, 12 rows */
  ms_cap_td_def td = short_runs();
  td.duration = 60.0, td.warmup = 30.0, td.ramp = 15.0;
  td.radial_limit = 1e9, td.heading_limit_deg = 360.0;
  ms_cap_td_result *r = malloc(sizeof *r);
  ms_error err;
  assert_int_equal(ms_cap_module_td(f->mod, &f->dp, &def, &td, NULL, NULL, r, &err), MS_OK);
  for (int d = 0; d < r->n; d += 9) {
    assert_int_equal(r->points[d].row.highest_row, 11);
    assert_int_equal(r->points[d].row.beaufort, 11);
    assert_int_equal(r->points[d].runs, 4); /* ceil(log2(13)) */
  }
  assert_int_equal(r->steps, (long)r->n * 4 * 60);
  free(r);
}

static int count_calls(void *user, int done, int total) {
  int *n = user;
  (*n)++;
  return done == 2 && total == MS_CAP_DIRECTIONS; /* stop after two directions */
}

static void failure_group_and_progress(void **state) {
  fixture *f = *state;
  ms_cap_def def = ms_cap_def_default();
  def.rows = known_rows, def.n_rows = 3;
  ms_error err;
  assert_int_equal(ms_cap_failure_parse("bus:A", &def, &err), MS_OK);
  ms_cap_td_def td = short_runs();
  ms_cap_td_result *r = malloc(sizeof *r);
  int calls = 0;
  assert_int_equal(ms_cap_module_td(f->mod, &f->dp, &def, &td, count_calls, &calls, r, &err),
                   MS_ERR_CALLBACK);
  assert_int_equal(calls, 2);
  /* a bus out of four leaves six thrusters: the mild row still holds */
  assert_int_equal(r->points[0].row.highest_row, 1);
  assert_int_equal(r->points[1].row.highest_row, 1);
  assert_int_equal(ms_cap_failure_parse("bus:Z", &def, &err), MS_OK);
  assert_int_equal(ms_cap_module_td(f->mod, &f->dp, &def, &td, NULL, NULL, r, &err),
                   MS_ERR_ARG);
  assert_non_null(strstr(err.message, "no such bus"));
  free(r);
}

static void bad_definitions(void **state) {
  fixture *f = *state;
  ms_cap_def def = ms_cap_def_default();
  ms_cap_td_result *r = malloc(sizeof *r);
  ms_error err;
  ms_cap_td_def td = short_runs();
  td.warmup = td.duration;
  assert_int_equal(ms_cap_module_td(f->mod, &f->dp, &def, &td, NULL, NULL, r, &err),
                   MS_ERR_ARG);
  td = short_runs();
  td.radial_limit = 0;
  assert_int_equal(ms_cap_module_td(f->mod, &f->dp, &def, &td, NULL, NULL, r, &err),
                   MS_ERR_ARG);
  td = short_runs();
  td.dt = NAN;
  assert_int_equal(ms_cap_module_td(f->mod, &f->dp, &def, &td, NULL, NULL, r, &err),
                   MS_ERR_ARG);
  td = short_runs();
  def.n_rows = 0, def.rows = known_rows;
  assert_int_equal(ms_cap_module_td(f->mod, &f->dp, &def, &td, NULL, NULL, r, &err),
                   MS_ERR_ARG);
  assert_int_equal(ms_cap_module_td(NULL, &f->dp, &def, &td, NULL, NULL, r, &err), MS_ERR_ARG);
  free(r);
}

static int first_two(void *user, int done, int total) {
  (void)user, (void)total;
  return done == 2;
}

static void same_answer_twice(void **state) {
  fixture *f = *state;
  ms_cap_def def = ms_cap_def_default();
  ms_cap_td_def td = short_runs();
  ms_cap_td_result *a = calloc(1, sizeof *a), *b = calloc(1, sizeof *b);
  ms_error err;
  assert_int_equal(ms_cap_module_td(f->mod, &f->dp, &def, &td, first_two, NULL, a, &err),
                   MS_ERR_CALLBACK);
  assert_int_equal(ms_cap_module_td(f->mod, &f->dp, &def, &td, first_two, NULL, b, &err),
                   MS_ERR_CALLBACK);
  assert_memory_equal(a->points, b->points, 2 * sizeof a->points[0]);
  assert_int_equal(a->steps, b->steps);
  free(a);
  free(b);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(known_table_everywhere_the_mild_row),
      cmocka_unit_test(unbreakable_limits_hold_the_last_row),
      cmocka_unit_test(failure_group_and_progress),
      cmocka_unit_test(bad_definitions),
      cmocka_unit_test(same_answer_twice),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
