/* Seeing a run, the library part: Welch's spectral estimate against series of known
 * spectra (white noise, an AR(1) process, a sinusoid), the RAO x sea-spectrum prediction
 * against the variance of the WF motion the platform model simulates, the run-table and
 * transition-log readers (good files and errors with positions), the gnuplot script's
 * figures and its data file, and the view page (its data in place of the mark). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <mobshift/eval_plot.h>
#include <mobshift/eval_view.h>

static const double PI = 3.14159265358979323846;

/* A small deterministic Gaussian source (xorshift64* and Box-Muller). */
static uint64_t rng_state = 88172645463325252ULL;
static double uniform01(void) {
  rng_state ^= rng_state >> 12, rng_state ^= rng_state << 25, rng_state ^= rng_state >> 27;
  return ((rng_state * 2685821657736338717ULL) >> 11) * (1.0 / 9007199254740992.0);
}
static double gauss(void) {
  double u = uniform01(), v = uniform01();
  return sqrt(-2.0 * log(u > 1e-300 ? u : 1e-300)) * cos(2.0 * PI * v);
}

enum { N = 131072, SEG = 256, NB = SEG / 2 + 1 };
static double x[N], w[NB], s[NB];

/* White noise of variance sigma^2 sampled every dt: the one-sided density per rad/s is
 * flat, sigma^2 dt / pi (the two-sided sigma^2 dt / (2 pi) folded onto omega > 0). */
static void test_welch_white_noise(void **state) {
  (void)state;
  const double sigma = 1.5, dt = 0.5;
  for (long i = 0; i < N; i++) x[i] = sigma * gauss();
  ms_error err;
  assert_int_equal(ms_psd_welch(x, N, dt, SEG, w, s, &err), MS_OK);
  double expect = sigma * sigma * dt / PI, mean = 0;
  assert_true(fabs(w[1] - 2.0 * PI / (SEG * dt)) < 1e-12);
  for (int k = 1; k < NB - 1; k++) {
    assert_true(fabs(s[k] / expect - 1.0) < 0.2); /* 1023 segments: each bin within 20 % */
    mean += s[k] / (NB - 2);
  }
  assert_true(fabs(mean / expect - 1.0) < 0.02);
}

/* AR(1) x_k = a x_{k-1} + e_k, e of variance s2: its spectral density (Priestley 1981,
 * Spectral Analysis and Time Series, eq. 4.12.57, here one-sided per rad/s) is
 * S(omega) = s2 dt / (pi (1 - 2 a cos(omega dt) + a^2)). */
static void test_welch_ar1(void **state) {
  (void)state;
  const double a = 0.9, dt = 0.5, s2 = 0.25;
  double prev = 0;
  for (long i = 0; i < N; i++) x[i] = prev = a * prev + sqrt(s2) * gauss();
  ms_error err;
  assert_int_equal(ms_psd_welch(x, N, dt, SEG, w, s, &err), MS_OK);
  for (int k = 2; k < NB - 1; k++) {
    double e = s2 * dt / (PI * (1.0 - 2.0 * a * cos(w[k] * dt) + a * a));
    assert_true(fabs(s[k] / e - 1.0) < 0.2);
  }
}

/* A sinusoid of amplitude A: the estimate's area is its variance A^2 / 2 (Parseval), all
 * of it within a few bins of its frequency (the Hann window's main lobe is 4 bins). */
static void test_welch_sinusoid(void **state) {
  (void)state;
  const double A = 2.0, dt = 0.5, omega0 = 2.0 * PI * 20.0 / (SEG * dt); /* bin 20 */
  for (long i = 0; i < 8192; i++) x[i] = A * cos(omega0 * i * dt + 0.3);
  ms_error err;
  assert_int_equal(ms_psd_welch(x, 8192, dt, SEG, w, s, &err), MS_OK);
  double area = 0, near = 0, dw = w[1];
  for (int k = 0; k < NB; k++) {
    area += s[k] * dw;
    if (abs(k - 20) <= 2) near += s[k] * dw;
  }
  assert_true(fabs(area / (A * A / 2) - 1.0) < 0.01);
  assert_true(near / area > 0.999);
  assert_int_equal(ms_psd_welch(x, 8192, dt, 255, w, s, &err), MS_ERR_ARG);
  assert_int_equal(ms_psd_welch(x, 100, dt, 256, w, s, &err), MS_ERR_ARG);
}

/* The prediction against the WF model: the heave the platform simulates (the shipped
 * module in the shipped sea state 5, its 30 x 12 components) has, over a long record, the
 * variance the integral of the predicted spectrum says. */
static void test_prediction_matches_wf_model(void **state) {
  (void)state;
  ms_mob_module_def md = ms_mob_module_def_default();
  ms_mob_env_def ed = ms_mob_env_def_default();
  ms_error err;
  assert_int_equal(ms_mob_module_read(MS_SOURCE_DIR "/models/mob/module.yaml", &md, NULL, &err),
                   MS_OK);
  assert_int_equal(ms_mob_env_read(MS_SOURCE_DIR "/models/mob/env-ss5.yaml", &ed, NULL, &err),
                   MS_OK);
  ms_wf_prediction *pred = NULL;
  assert_int_equal(ms_wf_prediction_create(&md, &ed, &pred, &err), MS_OK);
  ms_mob_module *mod = NULL;
  ms_mob_env *env = NULL;
  assert_int_equal(ms_mob_module_create(&md, &mod, &err), MS_OK);
  assert_int_equal(ms_mob_env_create(&ed, &env, &err), MS_OK);
  const ms_platform *p = ms_mob_module_platform(mod);
  ms_platform_wf *wf = NULL;
  assert_int_equal(ms_platform_wf_create(p, &env->seaway, 0.0, &wf, &err), MS_OK);
  /* the predicted variance of heave, and of a bridge end's vertical motion (pitch) */
  const double r0[3] = {0, 0, -30}, r1[3] = {150, 0, -30};
  enum { NW = 2000 };
  static double om[NW], s0[NW], s1[NW];
  for (int i = 0; i < NW; i++) om[i] = 0.001 * (i + 0.5);
  ms_wf_prediction_vertical(pred, 0.0, r0, om, NW, s0);
  ms_wf_prediction_vertical(pred, 0.0, r1, om, NW, s1);
  double m0 = 0, m1 = 0;
  for (int i = 0; i < NW; i++) m0 += 0.001 * s0[i], m1 += 0.001 * s1[i];
  assert_true(s0[NW - 1] == 0.0 && s0[0] == 0.0); /* above the RAOs' table, below the band */
  /* the simulated record: 6 h at 1 s (the components are not periodic: jittered) */
  double v0 = 0, v1 = 0, e0 = 0, e1 = 0;
  const long n = 6 * 3600;
  for (long k = 0; k < n; k++) {
    ms_platform_wf_motion mo;
    double eta[3] = {0, 0, 0}, pos[3], lf[6] = {0, 0, 0, 0, 0, 0};
    assert_int_equal(ms_platform_wf_eval(p, wf, (double)k, eta, &mo), MS_OK);
    ms_platform_point_motion(lf, NULL, &mo, r0, pos, NULL, NULL);
    e0 += pos[2] + 30, v0 += (pos[2] + 30) * (pos[2] + 30);
    ms_platform_point_motion(lf, NULL, &mo, r1, pos, NULL, NULL);
    e1 += pos[2] + 30, v1 += (pos[2] + 30) * (pos[2] + 30);
  }
  v0 = v0 / n - (e0 / n) * (e0 / n), v1 = v1 / n - (e1 / n) * (e1 / n);
  print_message("heave variance: simulated %.5g, predicted %.5g; bridge end %.5g, %.5g m^2\n",
                v0, m0, v1, m1);
  assert_true(m0 > 0 && fabs(v0 / m0 - 1.0) < 0.1);
  assert_true(m1 > 0 && fabs(v1 / m1 - 1.0) < 0.1);
  ms_platform_wf_destroy(wf);
  ms_mob_env_free(env);
  ms_mob_module_free(mod);
  ms_wf_prediction_free(pred);
}

static const char *write_file(const char *name, const char *text) {
  static char path[512];
  snprintf(path, sizeof path, "%s/%s", getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp", name);
  FILE *f = fopen(path, "w");
  assert_non_null(f);
  fputs(text, f);
  fclose(f);
  return path;
}

static void test_run_table(void **state) {
  (void)state;
  ms_run_table t;
  ms_error err;
  const char *p = write_file("ms_test_plot_ok.csv", "t[s],x[m],psi[rad]\n0,1,2\n0.5,3,4\n");
  assert_int_equal(ms_run_table_read(p, &t, &err), MS_OK);
  assert_int_equal(t.n_cols, 3);
  assert_int_equal(t.n_rows, 2);
  assert_int_equal(ms_run_table_col(&t, "x"), 1);
  assert_int_equal(ms_run_table_col(&t, "ps"), -1);
  assert_true(ms_run_table_at(&t, 1, 2) == 4.0);
  char unit[16];
  ms_run_table_unit(&t, 2, unit, sizeof unit);
  assert_string_equal(unit, "rad");
  ms_run_table_free(&t);
  p = write_file("ms_test_plot_bad.csv", "t[s],x[m]\n0,1\n0.5,abc\n");
  assert_int_equal(ms_run_table_read(p, &t, &err), MS_ERR_PARSE);
  assert_non_null(
      strstr(err.message, "ms_test_plot_bad.csv:3:5: field 2 (x[m]) is not a number"));
  p = write_file("ms_test_plot_short.csv", "t[s],x[m]\n0,1\n0.5\n");
  assert_int_equal(ms_run_table_read(p, &t, &err), MS_ERR_PARSE);
  assert_non_null(strstr(err.message, ":3:4: 1 fields, the header has 2"));
  p = write_file("ms_test_plot_long.csv", "t[s],x[m]\n0,1,2\n");
  assert_int_equal(ms_run_table_read(p, &t, &err), MS_ERR_PARSE);
  assert_non_null(strstr(err.message, ":2:4: more fields than the header's 2"));
  assert_int_equal(ms_run_table_read("/nonexistent/x.csv", &t, &err), MS_ERR_IO);
}

static void test_run_events(void **state) {
  (void)state;
  const char *p = write_file("ms_test_plot.jsonl",
                             "{\"t\":0,\"type\":\"Supervisory_Controller\",\"id\":0,\"from\":"
                             "\"unassembled\",\"to\":\"assembled\"}\n"
                             "{\"t\":3600.5,\"type\":\"Thruster\",\"id\":3,\"name\":\"fp1\","
                             "\"from\":\"running\",\"to\":\"stopped\"}\n");
  ms_run_event *ev = NULL;
  int n = 0;
  ms_error err;
  assert_int_equal(ms_run_events_read(p, &ev, &n, &err), MS_OK);
  assert_int_equal(n, 2);
  assert_string_equal(ev[0].name, "");
  assert_string_equal(ev[1].name, "fp1");
  assert_string_equal(ev[1].to, "stopped");
  assert_int_equal(ev[1].id, 3);
  assert_true(ev[1].t == 3600.5);
  free(ev);
  p = write_file("ms_test_plot_bad.jsonl", "{\"t\":1}\n{\"type\":\"x\"}\n");
  assert_int_equal(ms_run_events_read(p, &ev, &n, &err), MS_ERR_PARSE);
  assert_non_null(strstr(err.message, ":2:1: no numeric \"t\""));
}

/* A small module table: the figures its columns allow, and their data file. */
static void test_script_and_view(void **state) {
  (void)state;
  const char *p = write_file("ms_test_plot_mod.csv",
                             "t[s],x[m],y[m],psi[rad],error_north[m],error_east[m],"
                             "error_radial[m],error_heading[rad],fp1_T[N],fp1_alpha[rad]\n"
                             "0,1,2,0.1,1,2,2.2,0.01,1e5,0\n1,2,3,0.2,1,2,2.2,0.02,2e5,1\n"
                             "2,3,4,0.3,1,2,2.2,0.03,3e5,2\n");
  ms_run_table t;
  ms_error err;
  assert_int_equal(ms_run_table_read(p, &t, &err), MS_OK);
  ms_plot_module m = {.name = "", .csv = "data.csv", .table = &t};
  ms_plot_def def = ms_plot_def_default();
  ms_run_event ev = {
      .t = 1.5, .type = "Thruster", .name = "fp1", .from = "running", .to = "stuck"};
  def.events = &ev, def.n_events = 1;
  ms_report_text script, names, data;
  ms_report_text_init(&script), ms_report_text_init(&names), ms_report_text_init(&data);
  assert_int_equal(ms_plot_script(&def, &m, 1, NULL, 0, &script, &names, &err), MS_OK);
  /* pose needs the references' absence only; forces, buses and power need more */
  assert_string_equal(names.s,
                      "pose.svg\nerrors.svg\nfootprint.svg\nheading.svg\nthrust.svg\n"
                      "azimuth.svg\n");
  assert_non_null(strstr(script.s, "set arrow 1 from 1.5, graph 0"));
  assert_non_null(strstr(script.s, "with lines lt 1 title 'fp1'"));
  assert_non_null(strstr(script.s, "title 'heading error (true LF minus reference)'"));
  assert_int_equal(ms_plot_data_write(&t, &m.used, &data, &err), MS_OK);
  assert_int_equal(m.used.col[0], 0);
  assert_true(strncmp(data.s, "t[s],x[m],y[m],psi[rad]", 23) == 0);
  /* the view: the template around one JSON object */
  ms_view_module vm = {"m1", &t};
  ms_view_def vd = ms_view_def_default();
  vd.events = &ev, vd.n_events = 1;
  ms_report_text html;
  ms_report_text_init(&html);
  ms_view_info info;
  assert_int_equal(ms_view_html(&vd, &vm, 1, NULL, 0, &html, &info, &err), MS_OK);
  assert_true(strncmp(html.s, "<!DOCTYPE html>", 15) == 0);
  assert_null(strstr(html.s, "/*@MOBSHIFT_DATA@*/"));
  assert_non_null(strstr(html.s, "\"t\":[0,1,2]"));
  assert_non_null(strstr(html.s, "\"failure\":true"));
  assert_int_equal(info.frames, 3);
  vd.max_frames = 2; /* every second row and the last */
  ms_report_text_free(&html);
  assert_int_equal(ms_view_html(&vd, &vm, 1, NULL, 0, &html, &info, &err), MS_OK);
  assert_non_null(strstr(html.s, "\"t\":[0,2]"));
  ms_report_text_free(&html), ms_report_text_free(&script), ms_report_text_free(&names);
  ms_report_text_free(&data);
  ms_run_table_free(&t);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_welch_white_noise),
      cmocka_unit_test(test_welch_ar1),
      cmocka_unit_test(test_welch_sinusoid),
      cmocka_unit_test(test_prediction_matches_wf_model),
      cmocka_unit_test(test_run_table),
      cmocka_unit_test(test_run_events),
      cmocka_unit_test(test_script_and_view),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
