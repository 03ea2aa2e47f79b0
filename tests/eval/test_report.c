/* The report (src/eval/report.c): metric directions, HTML escaping, gnuplot's SVG made
 * fit to sit inline (ids renamed), and a store built by hand from the small plan - two
 * designs, two replicates of the calm variant with known metrics, a grid case, a failed
 * case, one recorded two-module series - whose tables hold the hand-computed means with
 * the right cells marked best, and whose script has the hand-computed relative motion of
 * the two modules. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <mobshift/eval.h>

#include <mobshift/eval_report.h>

#define SMALL MS_SOURCE_DIR "/models/plans/small.yaml"

static char db_path[512];

static void remove_db(void) {
  const char *sfx[] = {"", "-wal", "-shm", ".lock"};
  for (int i = 0; i < 4; i++) {
    char p[600];
    snprintf(p, sizeof p, "%s%s", db_path, sfx[i]);
    unlink(p);
  }
}

static void directions(void **state) {
  (void)state;
  static const struct {
    const char *name;
    ms_report_better b;
  } table[] = {
      {"radial_error_p95", MS_REPORT_BETTER_LOWER},
      {"m2.heading_error_max", MS_REPORT_BETTER_LOWER},
      {"power_mean", MS_REPORT_BETTER_LOWER},
      {"bridge_1.rel_vertical_max", MS_REPORT_BETTER_LOWER},
      {"connector_2.broken", MS_REPORT_BETTER_LOWER},
      {"event_1_peak_error", MS_REPORT_BETTER_LOWER},
      {"criteria_failed", MS_REPORT_BETTER_LOWER},
      {"mob.air_ops_uptime", MS_REPORT_BETTER_HIGHER},
      {"bridge_1.usable_fraction", MS_REPORT_BETTER_HIGHER},
      {"mob.assembled_fraction", MS_REPORT_BETTER_HIGHER},
      {"criteria_met", MS_REPORT_BETTER_HIGHER},
      {"samples", MS_REPORT_BETTER_NONE},
      {"m1.transit_samples", MS_REPORT_BETTER_NONE},
      {"mob.time_assembled", MS_REPORT_BETTER_NONE},
      {"event_1_time", MS_REPORT_BETTER_NONE},
      {"event_2_recovery_time", MS_REPORT_BETTER_NONE},
  };
  for (size_t i = 0; i < sizeof table / sizeof table[0]; i++)
    assert_int_equal(ms_report_better_of(table[i].name), table[i].b);
  assert_string_equal(ms_report_better_name(MS_REPORT_BETTER_HIGHER), "higher");
  assert_string_equal(ms_report_plot_kind_name(MS_REPORT_PLOT_BRIDGE), "bridge");
}

static void escaping(void **state) {
  (void)state;
  ms_report_text t;
  ms_report_text_init(&t);
  ms_report_text_html(&t, "a<b & \"c\" 'd'>");
  assert_string_equal(t.s, "a&lt;b &amp; &quot;c&quot; &#39;d&#39;&gt;");
  /* a long printf goes past the small buffer */
  char big[3000];
  memset(big, 'x', sizeof big - 1);
  big[sizeof big - 1] = '\0';
  ms_report_text_printf(&t, "[%s]", big);
  assert_int_equal(t.len, strlen("a&lt;b &amp; &quot;c&quot; &#39;d&#39;&gt;") + 3001);
  assert_int_equal(t.s[t.len - 1], ']');
  assert_int_equal(t.failed, 0);
  ms_report_text_free(&t);
}

static void svg_inline(void **state) {
  (void)state;
  /* the shape of gnuplot 5.4's svg terminal output: a declaration, a doctype, ids used
   * by <use> and url() */
  const char *in =
      "<?xml version=\"1.0\" encoding=\"utf-8\"  standalone=\"no\"?>\n"
      "<!DOCTYPE svg>\n<svg id=\"gnuplot_canvas\" width=\"10\">\n"
      "<defs><g id=\"gpPt0\"/></defs><use xlink:href=\"#gpPt0\"/>"
      "<rect gid=\"x\" fill=\"url(#grad)\"/><a href=\"#gpPt0\"/></svg>\n";
  const char *want =
      "<svg id=\"p3-gnuplot_canvas\" width=\"10\">\n"
      "<defs><g id=\"p3-gpPt0\"/></defs><use xlink:href=\"#p3-gpPt0\"/>"
      "<rect gid=\"x\" fill=\"url(#p3-grad)\"/><a href=\"#p3-gpPt0\"/></svg>\n";
  ms_report_text t;
  ms_report_text_init(&t);
  ms_error err;
  assert_int_equal(ms_report_svg_inline(in, 3, &t, &err), MS_OK);
  assert_string_equal(t.s, want);
  ms_report_text_free(&t);
  ms_report_text_init(&t);
  assert_int_equal(ms_report_svg_inline("<html>no plot</html>", 0, &t, &err), MS_ERR_PARSE);
  assert_non_null(strstr(err.message, "no <svg"));
  ms_report_text_free(&t);
}

static void put_metric(ms_eval_result *r, const char *name, const char *unit, double v) {
  ms_eval_metric *m = &r->metrics[r->n_metrics++];
  memset(m, 0, sizeof *m);
  snprintf(m->name, sizeof m->name, "%s", name);
  snprintf(m->unit, sizeof m->unit, "%s", unit);
  m->value = v;
}

/* Finishes case c with radial_error_p95 = rad, mob.air_ops_uptime = up, samples = 481. */
static void finish(ms_eval_store *s, const ms_eval_case *c, double rad, double up,
                   ms_eval_sample *xs, long n) {
  ms_eval_result *r = calloc(1, sizeof *r);
  assert_non_null(r);
  ms_eval_result_init(r);
  put_metric(r, "mob.air_ops_uptime", "-", up);
  put_metric(r, "radial_error_p95", "m", rad);
  put_metric(r, "samples", "-", 481);
  r->samples = xs, r->n_samples = n, r->sim_time = 300;
  ms_error err;
  assert_int_equal(ms_eval_store_mark_running(s, c->id, 1, &err), MS_OK);
  ms_eval_outcome o;
  memset(&o, 0, sizeof o);
  o.status = MS_EVAL_DONE;
  assert_int_equal(ms_eval_store_finish(s, c->id, &o, r, &err), MS_OK);
  free(r);
}

static void on_progress(long done, long total, void *user) {
  long *calls = user;
  assert_int_equal(done, ++*calls);
  assert_int_equal(total, 20);
}

static int count(const char *s, const char *what) {
  int n = 0;
  for (const char *p = strstr(s, what); p; p = strstr(p + 1, what)) n++;
  return n;
}

static void store_report(void **state) {
  (void)state;
  snprintf(db_path, sizeof db_path, "%s/tests/eval_report_%ld.db", MS_BINARY_DIR,
           (long)getpid());
  remove_db();
  ms_eval_plan *p = NULL;
  ms_error err;
  if (ms_eval_plan_load(SMALL, &p, NULL, &err) != MS_OK) fail_msg("%s", err.message);
  ms_eval_store *s = NULL;
  assert_int_equal(ms_eval_store_open(db_path, MS_EVAL_STORE_RUNNER, &s, &err), MS_OK);
  assert_int_equal(ms_eval_store_put_plan(s, p, &err), MS_OK);
  /* the calm variant (the explicit case) of each design and replicate, one grid case */
  const ms_eval_case *calm[2][2] = {{NULL, NULL}, {NULL, NULL}}, *grid = NULL, *bad = NULL;
  for (int i = 0; i < ms_eval_plan_case_count(p); i++) {
    const ms_eval_case *c = ms_eval_plan_case(p, i);
    if (c->env_case >= 0)
      calm[c->design][c->replicate] = c;
    else if (!grid && c->design == 0 && c->replicate == 0)
      grid = c;
    else if (!bad && c->design == 1)
      bad = c;
  }
  assert_non_null(calm[1][1]);
  assert_non_null(grid);
  assert_non_null(bad);
  /* two modules 100 m apart north, the second's distance +-1 m and heading +-0.01 rad
   * about it, alternating: deviations from the means +-1 m and +-0.01 rad =
   * +-0.572957795 deg (0.01 * 180 / pi) */
  ms_eval_sample xs[8];
  memset(xs, 0, sizeof xs);
  for (int i = 0; i < 4; i++) {
    double sgn = i % 2 ? 1.0 : -1.0;
    xs[i].module = 0, xs[i].t = 5.0 * i;
    xs[4 + i].module = 1, xs[4 + i].t = 5.0 * i;
    xs[4 + i].north = 100.0 + sgn, xs[4 + i].heading = 0.01 * sgn;
  }
  /* builtin: radial 1 and 3 (mean 2), uptime 0.5 and 0.7 (0.6); soft: 4 and 6 (5),
   * 0.9 and 0.9 (0.9): builtin best on radial (lower), soft on uptime (higher); samples
   * equal in both: no mark */
  finish(s, calm[0][0], 1.0, 0.5, xs, 8);
  finish(s, calm[0][1], 3.0, 0.7, NULL, 0);
  finish(s, calm[1][0], 4.0, 0.9, NULL, 0);
  /* one-module series of two more cases (a position only: their plots' data is not
   * checked here) */
  ms_eval_sample one[2];
  memset(one, 0, sizeof one);
  one[1].t = 5.0;
  finish(s, calm[1][1], 6.0, 0.9, one, 2);
  finish(s, grid, 10.0, 0.1, one, 2);
  assert_int_equal(ms_eval_store_mark_running(s, bad->id, 2, &err), MS_OK);
  ms_eval_outcome o;
  memset(&o, 0, sizeof o);
  o.status = MS_EVAL_FAILED;
  snprintf(o.reason, sizeof o.reason, "boom <at> step 3");
  assert_int_equal(ms_eval_store_finish(s, bad->id, &o, NULL, &err), MS_OK);
  ms_eval_store_close(s);

  ms_report *r = NULL;
  long calls = 0;
  assert_int_equal(ms_report_load(db_path, NULL, on_progress, &calls, &r, &err), MS_OK);
  assert_int_equal(calls, 20); /* once per case */
  ms_report_info info;
  ms_report_info_get(r, &info);
  assert_string_equal(info.plan, "small");
  assert_int_equal(info.n_cases, 20);
  assert_int_equal(info.n_done, 5);
  assert_int_equal(info.n_failed, 1);
  assert_int_equal(info.n_designs, 2);
  assert_int_equal(info.n_groups, 5); /* calm and the 2 x 2 grid */
  assert_int_equal(info.n_metrics, 3);
  assert_int_equal(info.n_recorded, 5); /* the environment is `record: true` */
  /* three cases have a series: 2 modules (and a bridge) in one, 1 in the others; then
   * the designs' capability polar (both designs' files read: one plot) */
  assert_int_equal(info.n_plots, 3 + 2 + 2 + 1);
  assert_int_equal(info.has_mob, 1);

  ms_report_text t;
  ms_report_text_init(&t);
  assert_int_equal(ms_report_script(r, "/tmp/d'x", &t, &err), MS_ERR_ARG);
  assert_int_equal(ms_report_script(r, "/tmp/plots", &t, &err), MS_OK);
  assert_int_equal(count(t.s, "set output '/tmp/plots/plot_"), 8);
  /* the polar: both designs (the overrides touch the controller only, so the same
   * allocator: the same Beaufort numbers in both columns, as mobshift capability gives
   * for the shipped module: 11 from ahead, 10 on the beam - docs/capability.md) */
  assert_non_null(strstr(t.s, "set output '/tmp/plots/plot_7.svg'\nset polar"));
  assert_non_null(strstr(t.s, "$cap7 << EOD\n0 11 11\n10 11 11\n"));
  assert_non_null(strstr(t.s, "\n90 10 10\n"));
  assert_non_null(strstr(t.s, "title 'builtin', $cap7 using 1:3"));
  /* shown by group (calm first), design, replicate */
  const char *a = strstr(t.s, calm[0][0]->id), *b = strstr(t.s, calm[1][1]->id),
             *g = strstr(t.s, grid->id);
  assert_true(a && b && g && a < b && b < g);
  assert_non_null(strstr(t.s, "set terminal svg size 560,400"));
  /* the bridge plot's data: t, distance - mean [m], relative heading - mean [deg] */
  assert_non_null(strstr(t.s,
                         "$d2 << EOD\n0 -1 -0.572957795\n5 1 0.572957795\n"
                         "10 -1 -0.572957795\n15 1 0.572957795\nEOD\n"));
  /* the footprint of two modules about their means: module 2 at north +-1 */
  assert_non_null(strstr(t.s, "$d0 << EOD\n0 0\n0 0\n0 0\n0 0\n\n\n0 -1\n0 1\n0 -1\n0 1\n"));
  ms_report_text_free(&t);

  const char *svgs[3] = {"<svg id=\"p0-a\"></svg>", NULL, "<svg id=\"p2-a\"></svg>"};
  ms_report_text_init(&t);
  assert_int_equal(ms_report_html(r, svgs, 9, &t, &err), MS_ERR_ARG); /* 8 plots */
  assert_int_equal(ms_report_html(r, svgs, 3, &t, &err), MS_OK);
  const char *h = t.s;
  assert_true(!strncmp(h, "<!DOCTYPE html>", 15));
  assert_non_null(strstr(h, "<th>builtin (2 done)</th><th>soft (2 done)</th>"));
  assert_non_null(strstr(h, "radial_error_p95 [m]</th><td class=\"best\">2</td><td>5</td>"));
  assert_non_null(
      strstr(h, "mob.air_ops_uptime [-]</th><td>0.6</td><td class=\"best\">0.9</td>"));
  assert_non_null(strstr(h, "samples [-]</th><td>481</td><td>481</td>"));
  /* the grid case's table: builtin alone, no mark */
  assert_non_null(strstr(h, "radial_error_p95 [m]</th><td>10</td><td>&ndash;</td>"));
  assert_int_equal(count(h, "<table class=\"moe\">"), 5);
  assert_int_equal(count(h, "class=\"best\""), 2);
  assert_int_equal(count(h, "<svg"), 2);
  assert_non_null(strstr(h, "(plot 1 was not made)"));
  assert_non_null(strstr(h, "<h2>DP capability</h2>"));
  /* each plotted case's animated view under its footprint, its page escaped into an
   * iframe's srcdoc: the report's own markup holds no script */
  assert_int_equal(count(h, "<iframe class=\"view\""), 3);
  assert_int_equal(count(h, "<details class=\"view\"><summary>animated view of case "), 3);
  assert_null(strstr(h, "<script"));
  assert_non_null(strstr(h, "srcdoc=\"&lt;!DOCTYPE html&gt;"));
  assert_non_null(strstr(h, "(plot 7 was not made)"));
  assert_non_null(strstr(h, "boom &lt;at&gt; step 3"));
  assert_non_null(strstr(h, "fp1_stop / test_sea / calm"));
  /* designs' done counts per status: builtin 3 done, soft 2 done and 1 failed */
  assert_non_null(strstr(h, "builtin</th><td>7</td><td>0</td><td>3</td><td>0</td>"));
  assert_non_null(strstr(h, "soft</th><td>7</td><td>0</td><td>2</td><td>1</td>"));
  assert_true(!strcmp(h + t.len - 8, "</html>\n"));
  ms_report_text_free(&t);
  ms_report_free(r);

  /* refusals */
  ms_report_def d = ms_report_def_default();
  d.max_cases = -1;
  assert_int_equal(ms_report_load(db_path, &d, NULL, NULL, &r, &err), MS_ERR_ARG);
  assert_null(r);
  d = ms_report_def_default();
  d.width = 10;
  assert_int_equal(ms_report_load(db_path, &d, NULL, NULL, &r, &err), MS_ERR_ARG);
  /* max_cases 2: replicate 0 of each group and design first - the calm builtin case and
   * the grid case, not the calm soft case of replicate 1 */
  d = ms_report_def_default();
  d.max_cases = 2;
  assert_int_equal(ms_report_load(db_path, &d, NULL, NULL, &r, &err), MS_OK);
  ms_report_info_get(r, &info);
  assert_int_equal(info.n_plots, 3 + 2 + 1);
  assert_int_equal(info.n_recorded, 5);
  ms_report_text_init(&t);
  assert_int_equal(ms_report_script(r, "/tmp/plots", &t, &err), MS_OK);
  assert_non_null(strstr(t.s, calm[0][0]->id));
  assert_non_null(strstr(t.s, grid->id));
  assert_null(strstr(t.s, calm[1][1]->id));
  ms_report_text_free(&t);
  ms_report_free(r);
  /* max_cases 0 and no capability: nothing plotted */
  d = ms_report_def_default();
  d.max_cases = 0, d.capability = 0, d.views = 0;
  assert_int_equal(ms_report_load(db_path, &d, NULL, NULL, &r, &err), MS_OK);
  ms_report_info_get(r, &info);
  assert_int_equal(info.n_plots, 0);
  ms_report_text_init(&t);
  assert_int_equal(ms_report_html(r, NULL, 0, &t, &err), MS_OK);
  assert_null(strstr(t.s, "DP capability"));
  ms_report_text_free(&t);
  ms_report_free(r);
  assert_int_equal(ms_report_load("/nonexistent/x.db", NULL, NULL, NULL, &r, &err),
                   MS_ERR_NOTFOUND);
  ms_eval_plan_free(p);
  remove_db();
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(directions),
      cmocka_unit_test(escaping),
      cmocka_unit_test(svg_inline),
      cmocka_unit_test(store_report),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
