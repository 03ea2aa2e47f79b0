/* The flat binding API (include/mobshift/session.h):
 *
 *   simulate_bits     ms_session_simulate's columns equal, bit for bit, the outputs of a
 *                     world built and stepped by hand with the library's calls (those of
 *                     `mobshift simulate`), and its summary the Welford mean of them;
 *   run_bits          ms_session_run's DP table equals a hand-stepped DP world's outputs,
 *                     and its rows follow `every`;
 *   world_get_set     a world read and written by type, id and name; lookups that fail;
 *   shift_trace       a SHIFT world's trace is ms_world_trace_transitions' text;
 *   mob_run           a MOB run's tables (module_NAME, bridge_K), rows and summary;
 *   bad_file          a reader's error gives file, line, column and every diagnostic, a
 *                     SHIFT source error its first error's;
 *   bad_arguments     a step count, dt, warm-up or kind refused with MS_ERR_ARG. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <mobshift/dp.h>
#include <mobshift/mob.h>
#include <mobshift/session.h>
#include <mobshift/shift.h>
#include <mobshift/shift_dp.h>

#define MODULE MS_SOURCE_DIR "/models/mob/module.yaml"
#define ENV MS_SOURCE_DIR "/models/mob/env-test.yaml"
#define BALL MS_SOURCE_DIR "/tests/shift/programs/ball.hs"

static ms_session_file *read_ok(const char *path) {
  ms_session_error *err = ms_session_error_create();
  ms_session_file *f = NULL;
  assert_int_equal(ms_session_file_read(path, NULL, &f, err), MS_OK);
  ms_session_error_free(err);
  return f;
}

/* The column of r's table 0 named name. */
static const double *column(const ms_session_result *r, const char *name) {
  for (int j = 0; j < ms_session_result_col_count(r, 0); j++)
    if (!strcmp(ms_session_result_col_name(r, 0, j), name))
      return ms_session_result_col_data(r, 0, j);
  fail_msg("no column %s", name);
  return NULL;
}

static void simulate_bits(void **state) {
  (void)state;
  ms_session_file *m = read_ok(MODULE), *e = read_ok(ENV);
  ms_session_result *r = NULL;
  assert_int_equal(ms_session_simulate(m, e, 50, 0.5, 4, 1, NULL, &r, NULL), MS_OK);
  assert_int_equal(ms_session_result_table_rows(r, 0), 101);
  /* by hand: the calls of apps/mobshift/cmd_simulate.c */
  ms_mob_module_def md = ms_mob_module_def_default();
  ms_mob_env_def ed = ms_mob_env_def_default();
  ms_error err;
  assert_int_equal(ms_mob_module_read(MODULE, &md, NULL, &err), MS_OK);
  assert_int_equal(ms_mob_env_read(ENV, &ed, NULL, &err), MS_OK);
  ed.seed = 4;
  ms_mob_module *mod;
  ms_mob_env *env;
  ms_mob_system *sys;
  assert_int_equal(ms_mob_module_create(&md, &mod, &err), MS_OK);
  assert_int_equal(ms_mob_env_create(&ed, &env, &err), MS_OK);
  assert_int_equal(ms_mob_system_create(mod, env, 0.5, &sys, &err), MS_OK);
  ms_world_def wd = ms_mob_system_world_def(sys, 4);
  ms_world *w = ms_world_create(ms_mob_system_model(sys), &wd, &err);
  ms_cid c;
  assert_int_equal(ms_mob_system_add_module(sys, w, &c, &err), MS_OK);
  assert_int_equal(ms_world_settle(w), MS_OK);
  const double *x = column(r, "x"), *zeta = column(r, "zeta"), *t = column(r, "t");
  double sum = 0;
  for (int k = 0; k <= 100; k++) {
    if (k) assert_int_equal(ms_world_step(w), MS_OK);
    ms_mob_output o;
    assert_int_equal(ms_mob_system_output(sys, w, c, &o), MS_OK);
    assert_memory_equal(&x[k], &o.eta[0], sizeof(double));
    assert_memory_equal(&zeta[k], &o.zeta, sizeof(double));
    assert_true(t[k] == 0.5 * k);
    sum += o.eta[0];
  }
  /* the summary's first row is x: mean of 101 samples (Welford, so within rounding) */
  assert_string_equal(ms_session_result_summary_name(r, 0), "x");
  assert_string_equal(ms_session_result_summary_field(r, 0), "mean");
  assert_true(fabs(ms_session_result_summary_value(r, 0, 0) - sum / 101) < 1e-12);
  assert_string_equal(ms_session_result_transitions(r), "");
  assert_non_null(
      strstr(ms_session_result_report(r), "50 s simulated, dt 0.5 s, 100 steps, seed 4"));
  ms_world_free(w);
  ms_mob_system_free(sys);
  ms_mob_env_free(env);
  ms_mob_module_free(mod);
  ms_session_result_free(r);
  ms_session_file_free(m);
  ms_session_file_free(e);
}

static void run_bits(void **state) {
  (void)state;
  ms_session_file *m = read_ok(MODULE), *e = read_ok(ENV);
  ms_session_result *r = NULL;
  assert_int_equal(ms_session_run(m, e, NULL, NULL, NULL, 30, 0.5, 10, -1, 3, &r, NULL), MS_OK);
  assert_int_equal(ms_session_result_table_count(r), 1);
  assert_string_equal(ms_session_result_table_name(r, 0), "timeseries");
  assert_int_equal(ms_session_result_table_rows(r, 0), 60 / 3 + 1);
  /* by hand: the world of apps/mobshift/cmd_run.c, through the session's own world */
  ms_session_world *w = NULL;
  assert_int_equal(ms_session_world_run(m, e, NULL, NULL, NULL, 0.5, -1, &w, NULL), MS_OK);
  int n = ms_session_world_output_count(w);
  assert_int_equal(n, ms_session_result_col_count(r, 0));
  double *row = calloc((size_t)n, sizeof *row);
  for (int k = 0; k <= 60; k++) {
    if (k) assert_int_equal(ms_session_world_step(w, 1, NULL), MS_OK);
    assert_int_equal(ms_session_world_outputs(w, row, n, NULL), MS_OK);
    if (k % 3) continue;
    for (int j = 0; j < n; j++)
      assert_memory_equal(&ms_session_result_col_data(r, 0, j)[k / 3], &row[j], sizeof(double));
  }
  assert_string_equal(ms_session_result_summary_name(r, 0), "warmup");
  assert_true(ms_session_result_summary_value(r, 0, 0) == 10);
  free(row);
  ms_session_world_free(w);
  ms_session_result_free(r);
  ms_session_file_free(m);
  ms_session_file_free(e);
}

static void world_get_set(void **state) {
  (void)state;
  ms_session_file *m = read_ok(MODULE), *e = read_ok(ENV);
  ms_session_world *w = NULL;
  ms_session_error *err = ms_session_error_create();
  assert_int_equal(ms_session_world_simulate(m, e, 0.5, -1, NULL, &w, err), MS_OK);
  assert_int_equal(ms_session_world_count(w, "Module"), 1);
  assert_int_equal(ms_session_world_id(w, "Module", 0), 0);
  assert_int_equal(ms_session_world_count(w, "Boat"), -1);
  double x;
  assert_int_equal(ms_session_world_set(w, "Module", 0, "X_ext", 1e7, err), MS_OK);
  assert_int_equal(ms_session_world_step(w, 20, err), MS_OK);
  assert_int_equal(ms_session_world_get(w, "Module", 0, "x", &x, err), MS_OK);
  assert_true(x > 0.05); /* 1e7 N north for 10 s */
  assert_true(ms_session_world_time(w) == 10);
  assert_int_equal(ms_session_world_get(w, "Module", 1, "x", &x, err), MS_ERR_NOTFOUND);
  assert_string_equal(ms_session_error_message(err), "no live Module with id 1");
  assert_int_equal(ms_session_world_get(w, "Module", 0, "nope", &x, err), MS_ERR_NOTFOUND);
  assert_int_equal(ms_session_world_step(w, -1, err), MS_ERR_ARG);
  ms_session_world_free(w);
  ms_session_error_free(err);
  ms_session_file_free(m);
  ms_session_file_free(e);
}

static void shift_trace(void **state) {
  (void)state;
  ms_session_world *w = NULL;
  assert_int_equal(ms_session_world_shift(BALL, 0.01, 1, "located", NULL, "bytecode", 1, NULL,
                                          0, NULL, 0, NULL, 0, NULL, NULL, &w, NULL),
                   MS_OK);
  assert_int_equal(ms_session_world_trace(w, 1, NULL), MS_OK);
  assert_int_equal(ms_session_world_run_until(w, 3, NULL), MS_OK);
  char *got = strdup(ms_session_world_trace_text(w));
  /* by hand: the program lowered and run with the kernel's trace into a file */
  ms_shift_program *p;
  ms_shift_model *sm;
  ms_error err;
  assert_int_equal(ms_shift_parse_file(BALL, NULL, &p, &err), MS_OK);
  ms_shift_lower_options lo = ms_shift_lower_options_default();
  lo.semantics = MS_SEM_LOCATED;
  assert_int_equal(ms_shift_lower(p, &lo, &sm, &err), MS_OK);
  ms_world_def wd = ms_world_def_default();
  wd.step = 0.01, wd.seed = 1, wd.semantics = MS_SEM_LOCATED, wd.choice = MS_CHOICE_FIRST;
  wd.sweep = MS_SWEEP_RESTART;
  ms_world *k = ms_world_create(ms_shift_model_kernel(sm), &wd, &err);
  FILE *f = tmpfile();
  ms_world_trace_transitions(k, f);
  assert_int_equal(ms_world_run_until(k, 3), MS_OK);
  ms_world_trace_transitions(k, NULL);
  long n = ftell(f);
  char *want = calloc((size_t)n + 1, 1);
  rewind(f);
  assert_int_equal(fread(want, 1, (size_t)n, f), (size_t)n);
  assert_true(n > 100);
  assert_string_equal(got, want);
  assert_int_equal(ms_session_world_transitions(w), ms_world_transitions(k));
  fclose(f);
  free(want), free(got);
  ms_world_free(k);
  ms_shift_model_free(sm);
  ms_shift_program_free(p);
  ms_session_world_free(w);
}

static void mob_run(void **state) {
  (void)state;
  ms_session_file *m = read_ok(MS_SOURCE_DIR "/models/mob/mob-3.yaml"), *e = read_ok(ENV);
  ms_session_result *r = NULL;
  assert_int_equal(ms_session_run(m, e, NULL, NULL, NULL, 20, 0.5, 0, -1, 2, &r, NULL), MS_OK);
  static const char *const names[5] = {"module_m1", "module_m2", "module_m3", "bridge_1",
                                       "bridge_2"};
  assert_int_equal(ms_session_result_table_count(r), 5);
  for (int i = 0; i < 5; i++) {
    assert_string_equal(ms_session_result_table_name(r, i), names[i]);
    assert_int_equal(ms_session_result_table_rows(r, i), 40 / 2 + 1);
  }
  assert_string_equal(ms_session_result_col_name(r, 3, 0), "t");
  assert_true(ms_session_result_col_data(r, 3, 0)[20] == 20);
  int last = ms_session_result_summary_rows(r) - 1;
  assert_string_equal(ms_session_result_summary_name(r, last), "warmup");
  assert_string_equal(ms_session_result_summary_note(r, last), "excluded from every statistic");
  assert_non_null(
      strstr(ms_session_result_transitions(r), "\"type\":\"Supervisory_Controller\""));
  assert_non_null(strstr(ms_session_result_report(r), "3 modules on DP"));
  ms_session_result_free(r);
  ms_session_file_free(m);
  ms_session_file_free(e);
}

static void bad_file(void **state) {
  (void)state;
  char path[] = "/tmp/ms_session_bad_XXXXXX";
  int fd = mkstemp(path);
  assert_true(fd >= 0);
  FILE *f = fdopen(fd, "w");
  fputs("kind: environment\nname: e\nseed: x1\nwind: {speed: -3, colour: red}\n", f);
  fclose(f);
  ms_session_error *err = ms_session_error_create();
  ms_session_file *file = NULL;
  assert_true(ms_session_file_read(path, NULL, &file, err) < 0);
  assert_null(file);
  assert_string_equal(ms_session_error_file(err), path);
  assert_int_equal(ms_session_error_line(err), 3);
  assert_int_equal(ms_session_error_col(err), 7);
  assert_non_null(strstr(ms_session_error_message(err), "seed"));
  /* every diagnostic, one per line: the seed, then the wind's */
  assert_non_null(strchr(ms_session_error_text(err), '\n'));
  assert_non_null(strstr(ms_session_error_text(err), ":4:"));
  assert_int_equal(ms_session_file_read("/nonexistent.yaml", "module", &file, err), MS_ERR_IO);
  assert_string_equal(ms_session_error_file(err), "/nonexistent.yaml");
  remove(path);
  /* SHIFT: every diagnostic, the first error located */
  char hs[] = "/tmp/ms_session_bad_XXXXXX";
  fd = mkstemp(hs);
  assert_true(fd >= 0);
  f = fdopen(fd, "w");
  fputs("type Ball {\n  output number x;\n  flow default { x' = y; };\n}\n", f);
  fclose(f);
  ms_session_world *w = NULL;
  assert_true(ms_session_world_shift(hs, 0.05, 1, NULL, NULL, "bytecode", 0, NULL, 0, NULL, 0,
                                     NULL, 0, NULL, NULL, &w, err) < 0);
  assert_null(w);
  assert_string_equal(ms_session_error_file(err), hs);
  assert_int_equal(ms_session_error_line(err), 3);
  assert_int_equal(ms_session_error_col(err), 18);
  assert_non_null(strstr(ms_session_error_text(err), "undeclared identifier 'y'"));
  remove(hs);
  ms_session_error_free(err);
}

static void bad_arguments(void **state) {
  (void)state;
  ms_session_file *m = read_ok(MODULE), *e = read_ok(ENV);
  ms_session_error *err = ms_session_error_create();
  ms_session_result *r = NULL;
  assert_int_equal(ms_session_simulate(m, e, 10.2, 0.5, -1, 1, NULL, &r, err), MS_ERR_ARG);
  assert_non_null(strstr(ms_session_error_message(err), "give 10 s or 10.5 s"));
  assert_int_equal(ms_session_simulate(m, e, 10, 61, -1, 1, NULL, &r, err), MS_ERR_ARG);
  assert_int_equal(ms_session_simulate(m, e, 10, 0.5, -1, 0, NULL, &r, err), MS_ERR_ARG);
  assert_int_equal(ms_session_simulate(e, e, 10, 0.5, -1, 1, NULL, &r, err), MS_ERR_ARG);
  assert_int_equal(ms_session_run(m, e, NULL, NULL, NULL, 600, 0.5, 600, -1, 1, &r, err),
                   MS_ERR_ARG);
  assert_non_null(strstr(ms_session_error_message(err), "warm-up"));
  assert_int_equal(ms_session_run(m, e, NULL, NULL, "sup.hs", 60, 0.5, 0, -1, 1, &r, err),
                   MS_ERR_ARG);
  assert_null(r);
  ms_session_error_free(err);
  ms_session_file_free(m);
  ms_session_file_free(e);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(simulate_bits), cmocka_unit_test(run_bits),
      cmocka_unit_test(world_get_set), cmocka_unit_test(shift_trace),
      cmocka_unit_test(mob_run),       cmocka_unit_test(bad_file),
      cmocka_unit_test(bad_arguments),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
