/* The gnuplot script of a run's standard figures (docs/plot.md). gnuplot reads the
 * run's CSV files itself, by column number (the header is skipped); the script writes
 * each figure to OUT/[MODULE_]KIND.FORMAT and, by gnuplot's stats, what it read after
 * the warm-up to OUT/ranges.csv, so a test compares the plotted data with the summary.
 * Readable in black and white: every line has its own dash type as well as its colour. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <mobshift/eval_plot.h>

static const double PI = 3.14159265358979323846;

static const char *const kinds[] = {"pose",   "errors", "footprint", "heading",
                                    "forces", "loads",  "thrust",    "azimuth",
                                    "power",  "buses",  "spectra"};

const char *ms_plot_kind_name(int i) {
  return i >= 0 && i < (int)(sizeof kinds / sizeof kinds[0]) ? kinds[i] : NULL;
}

ms_plot_def ms_plot_def_default(void) {
  ms_plot_def d;
  memset(&d, 0, sizeof d);
  d.out_dir = ".";
  d.format = "svg";
  d.watch[0] = 3.0, d.watch[1] = 5.0;
  d.max_points = 5000;
  return d;
}

typedef struct fig_ctx {
  const ms_plot_def *def;
  ms_report_text *t, *names;
  ms_plot_columns *used; /* the columns of the table being drawn that the script reads */
  long step;             /* rows drawn: every step-th */
} fig_ctx;

/* Every k-th row drawn so that a line has at most max_points points. */
static long draw_step(const ms_plot_def *def, long rows) {
  long max = def->max_points > 1 ? def->max_points : 1;
  return rows > max ? (rows + max - 1) / max : 1;
}

/* The data file's column number (from 1) of the table's column col: its place among the
 * columns used so far, added at the end when new (the time is always the first). */
static int slot(fig_ctx *c, int col) {
  ms_plot_columns *u = c->used;
  for (int i = 0; i < u->n; i++)
    if (u->col[i] == col) return i + 1;
  if (u->n == MS_PLOT_MAX_USED) return 1; /* never with the figures here (< 64 columns) */
  u->col[u->n++] = col;
  return u->n;
}

/* s inside a single-quoted gnuplot string ('' is a quote). */
static void gp_str(ms_report_text *t, const char *s) {
  for (; *s; s++) ms_report_text_printf(t, *s == '\'' ? "''" : "%c", *s);
}

/* s as enhanced text inside a single-quoted string: _ ^ { } @ & ~ stand for
 * themselves (the names of devices and points hold underscores). */
static void gp_text(ms_report_text *t, const char *s) {
  for (; *s; s++) {
    if (strchr("_^{}@&~", *s)) ms_report_text_printf(t, "\\");
    ms_report_text_printf(t, *s == '\'' ? "''" : "%c", *s);
  }
}

/* Starts a figure: its output, title, and the mode-change lines on time axes. */
static void fig_begin(fig_ctx *c, const char *prefix, const char *kind, const char *title,
                      int time_axis) {
  ms_report_text *t = c->t;
  ms_report_text_printf(t,
                        "\n# --- %s%s\nreset\nset datafile separator ','\n"
                        "set grid lc rgb '#dddddd'\nset key top right box opaque\n",
                        prefix, kind);
  ms_report_text_printf(t, "set output '");
  gp_str(t, c->def->out_dir);
  ms_report_text_printf(t, "/%s%s.%s'\n", prefix, kind, c->def->format);
  ms_report_text_printf(c->names, "%s%s.%s\n", prefix, kind, c->def->format);
  ms_report_text_printf(t, "set title '");
  gp_text(t, title);
  ms_report_text_printf(t, "'\n");
  if (!time_axis) return;
  int k = 0;
  for (int i = 0; i < c->def->n_events; i++)
    if (c->def->events[i].t > 0)
      ms_report_text_printf(t,
                            "set arrow %d from %.10g, graph 0 to %.10g, graph 1 nohead "
                            "dt 3 lc rgb '#888888' back\n",
                            ++k, c->def->events[i].t, c->def->events[i].t);
  ms_report_text_printf(t, "set xlabel 'time t [s]'\n");
}

/* The plot clause of the mode-change key entry (none without events after 0). */
static void mode_key(fig_ctx *c) {
  for (int i = 0; i < c->def->n_events; i++)
    if (c->def->events[i].t > 0) {
      ms_report_text_printf(c->t, ", NaN with lines dt 3 lc rgb '#888888' title 'mode change'");
      return;
    }
}

/* The data file's reference with the header skipped; draw: every step-th row only (the
 * statistics read every row). */
static void data(fig_ctx *c, const char *csv, int draw) {
  ms_report_text_printf(c->t, "'");
  gp_str(c->t, csv);
  ms_report_text_printf(c->t, "' every %ld::1", draw ? c->step : 1L);
}

/* gnuplot's stats of column col (scaled) after the warm-up into ranges.csv. */
static void range(fig_ctx *c, const char *fig, const char *csv, int col, const char *label,
                  double scale) {
  ms_report_text_printf(c->t, "stats ");
  data(c, csv, 0);
  ms_report_text_printf(c->t,
                        " using (column(1) >= %.10g ? column(%d) * %.10g : NaN) nooutput\n"
                        "print sprintf('%s,%s,%%.10g,%%.10g', STATS_min, STATS_max)\n",
                        c->def->warmup, slot(c, col), scale, fig, label);
}

/* One series against time: csv column col times scale, line type lt. */
static void series(fig_ctx *c, const char *csv, int col, double scale, int lt,
                   const char *title, int first) {
  ms_report_text_printf(c->t, "%s", first ? "plot " : ", ");
  data(c, csv, 1);
  ms_report_text_printf(c->t, " using 1:(column(%d) * %.10g) with lines lt %d title '",
                        slot(c, col), scale, lt);
  gp_text(c->t, title);
  ms_report_text_printf(c->t, "'");
}

static int col(const ms_run_table *t, const char *name) { return ms_run_table_col(t, name); }

static void pose_figure(fig_ctx *c, const ms_plot_module *m, const char *p) {
  const ms_run_table *T = m->table;
  const char *q[3] = {"x", "y", "psi"},
             *label[3] = {"north x [m]", "east y [m]", "heading [deg]"};
  for (int i = 0; i < 3; i++)
    if (col(T, q[i]) < 0) return;
  fig_begin(c, p, "pose", "pose and reference against time", 1);
  ms_report_text_printf(c->t, "set multiplot layout 3,1 title '%s pose'\nunset title\n",
                        m->name[0] ? m->name : "module");
  for (int i = 0; i < 3; i++) {
    char ref[16];
    double s = i == 2 ? 180.0 / PI : 1.0;
    snprintf(ref, sizeof ref, "%s_ref", q[i]);
    ms_report_text_printf(c->t, "set ylabel '%s'\n", label[i]);
    series(c, m->csv, col(T, q[i]), s, 1, "true (LF)", 1);
    if (col(T, ref) >= 0) series(c, m->csv, col(T, ref), s, 2, "reference", 0);
    mode_key(c);
    ms_report_text_printf(c->t, "\n");
  }
  ms_report_text_printf(c->t, "unset multiplot\n");
}

static void errors_figure(fig_ctx *c, const ms_plot_module *m, const char *p) {
  const ms_run_table *T = m->table;
  int cn = col(T, "error_north"), ce = col(T, "error_east"), cr = col(T, "error_radial");
  if (cn < 0 || ce < 0 || cr < 0) return;
  char fig[96];
  snprintf(fig, sizeof fig, "%serrors", p);
  fig_begin(c, p, "errors", "position error (true LF minus reference)", 1);
  ms_report_text_printf(c->t, "set ylabel 'error [m]'\n");
  series(c, m->csv, cn, 1, 1, "north", 1);
  series(c, m->csv, ce, 1, 2, "east", 0);
  series(c, m->csv, cr, 1, 3, "radial", 0);
  mode_key(c);
  ms_report_text_printf(c->t, "\n");
  range(c, fig, m->csv, cr, "error_radial[m]", 1.0);
}

static void footprint_figure(fig_ctx *c, const ms_plot_module *m, const char *p) {
  const ms_run_table *T = m->table;
  int cn = col(T, "error_north"), ce = col(T, "error_east");
  if (cn < 0 || ce < 0) return;
  char fig[96];
  snprintf(fig, sizeof fig, "%sfootprint", p);
  fig_begin(c, p, "footprint", "footprint: position error, north against east", 0);
  ms_report_text_printf(c->t,
                        "set xlabel 'east error [m]'\nset ylabel 'north error [m]'\n"
                        "set size ratio -1\nset parametric\nset trange [0:2*pi]\n"
                        "plot ");
  data(c, m->csv, 1);
  ms_report_text_printf(c->t, " using %d:%d with lines lt 1 title 'trace'", slot(c, ce),
                        slot(c, cn));
  for (int k = 0; k < 2; k++)
    ms_report_text_printf(c->t,
                          ", %.6g*sin(t), %.6g*cos(t) with lines lt %d lc rgb 'black' lw %d "
                          "title 'watch circle %.6g m'",
                          c->def->watch[k], c->def->watch[k], k ? 1 : 2, k ? 2 : 1,
                          c->def->watch[k]);
  ms_report_text_printf(c->t, "\nunset parametric\n");
  range(c, fig, m->csv, cn, "error_north[m]", 1.0);
  range(c, fig, m->csv, ce, "error_east[m]", 1.0);
}

static void heading_figure(fig_ctx *c, const ms_plot_module *m, const char *p) {
  int ch = col(m->table, "error_heading");
  if (ch < 0) return;
  char fig[96];
  snprintf(fig, sizeof fig, "%sheading", p);
  fig_begin(c, p, "heading", "heading error (true LF minus reference)", 1);
  ms_report_text_printf(c->t, "set ylabel 'heading error [deg]'\n");
  series(c, m->csv, ch, 180.0 / PI, 1, "heading error", 1);
  mode_key(c);
  ms_report_text_printf(c->t, "\n");
  range(c, fig, m->csv, ch, "error_heading[deg]", 180.0 / PI);
}

static void forces_figure(fig_ctx *c, const ms_plot_module *m, const char *p) {
  const ms_run_table *T = m->table;
  const char *axis[3] = {"X", "Y", "N"},
             *unit[3] = {"surge X [MN]", "sway Y [MN]", "yaw N [MN m]"};
  for (int i = 0; i < 3; i++) {
    char a[16], b[16];
    snprintf(a, sizeof a, "%s_cmd", axis[i]), snprintf(b, sizeof b, "%s_thr", axis[i]);
    if (col(T, a) < 0 || col(T, b) < 0) return;
  }
  fig_begin(c, p, "forces", "commanded and achieved force, body axes", 1);
  ms_report_text_printf(c->t,
                        "set multiplot layout 3,1 title 'commanded against delivered "
                        "thrust (body axes)'\nunset title\n");
  for (int i = 0; i < 3; i++) {
    char a[16], b[16], d[16];
    snprintf(a, sizeof a, "%s_cmd", axis[i]), snprintf(b, sizeof b, "%s_thr", axis[i]);
    snprintf(d, sizeof d, "%s_alloc", axis[i]);
    ms_report_text_printf(c->t, "set ylabel '%s'\n", unit[i]);
    series(c, m->csv, col(T, a), 1e-6, 1, "commanded", 1);
    if (col(T, d) >= 0) series(c, m->csv, col(T, d), 1e-6, 3, "allocated", 0);
    series(c, m->csv, col(T, b), 1e-6, 2, "delivered", 0);
    mode_key(c);
    ms_report_text_printf(c->t, "\n");
  }
  ms_report_text_printf(c->t, "unset multiplot\n");
}

/* The environmental and other loads on the hull, body axes: every one the table has. */
static void loads_figure(fig_ctx *c, const ms_plot_module *m, const char *p) {
  const ms_run_table *T = m->table;
  static const char *const kind[] = {"wind", "drift", "current", "soliton", "station", "ext"};
  const char *axis[3] = {"X", "Y", "N"},
             *unit[3] = {"surge X [MN]", "sway Y [MN]", "yaw N [MN m]"};
  int n = 0;
  for (int k = 0; k < 6; k++) {
    char a[32];
    snprintf(a, sizeof a, "X_%s", kind[k]);
    n += col(T, a) >= 0;
  }
  if (n == 0) return;
  fig_begin(c, p, "loads", "loads on the hull, body axes", 1);
  ms_report_text_printf(c->t,
                        "set multiplot layout 3,1 title 'environmental and other loads "
                        "(body axes)'\nunset title\nset key outside right\n");
  for (int i = 0; i < 3; i++) {
    ms_report_text_printf(c->t, "set ylabel '%s'\n", unit[i]);
    int first = 1;
    for (int k = 0; k < 6; k++) {
      char a[32];
      snprintf(a, sizeof a, "%s_%s", axis[i], kind[k]);
      if (col(T, a) < 0) continue;
      series(c, m->csv, col(T, a), 1e-6, 1 + k, kind[k], first);
      first = 0;
    }
    mode_key(c);
    ms_report_text_printf(c->t, "\n");
  }
  ms_report_text_printf(c->t, "unset multiplot\n");
}

/* Columns named NAME_suffix for every NAME: their indices into idx (at most max). */
static int suffixed(const ms_run_table *T, const char *suffix, const char *prefix, int *idx,
                    int max) {
  int n = 0;
  size_t ls = strlen(suffix), lp = strlen(prefix);
  for (int k = 0; k < T->n_cols && n < max; k++) {
    const char *h = T->names[k], *br = strchr(h, '[');
    size_t len = br ? (size_t)(br - h) : strlen(h);
    if (len > ls + lp && !strncmp(h + len - ls, suffix, ls) && !strncmp(h, prefix, lp) &&
        (lp || strncmp(h, "bus_", 4)))
      idx[n++] = k;
  }
  return n;
}

/* One line per device column (the name before the suffix as its title). */
static void device_figure(fig_ctx *c, const ms_plot_module *m, const char *p, const char *kind,
                          const char *title, const char *prefix, const char *suffix,
                          const char *ylabel, double scale) {
  int idx[64], n = suffixed(m->table, suffix, prefix, idx, 64);
  if (n == 0) return;
  fig_begin(c, p, kind, title, 1);
  ms_report_text_printf(c->t, "set ylabel '%s'\nset key outside right\n", ylabel);
  for (int i = 0; i < n; i++) {
    const char *h = m->table->names[idx[i]];
    char name[64];
    snprintf(name, sizeof name, "%.*s", (int)(strstr(h, suffix) - h), h);
    series(c, m->csv, idx[i], scale, 1 + i % 8, name, i == 0);
  }
  int ct = col(m->table, "power_total");
  if (!strcmp(kind, "power") && ct >= 0) {
    series(c, m->csv, ct, scale, 9, "total", 0);
    mode_key(c);
    ms_report_text_printf(c->t, "\n");
    char fig[96];
    snprintf(fig, sizeof fig, "%spower", p);
    range(c, fig, m->csv, ct, "power_total[W]", 1.0);
    return;
  }
  mode_key(c);
  ms_report_text_printf(c->t, "\n");
}

static void spectra_figure(fig_ctx *c, const ms_plot_module *m, const char *p) {
  if (!m->spectra || m->n_spectra == 0) return;
  fig_begin(c, p, "spectra", "vertical wave-frequency motion: spectra", 0);
  ms_report_text_printf(c->t,
                        "set multiplot layout %d,1 title 'vertical motion spectra: Welch "
                        "(Hann, 50 %%%% overlap) against |RAO|^2 S_{/Symbol z}'\nunset title\n"
                        "set xlabel 'frequency {/Symbol w} [rad/s]'\nset xrange [0:1.5]\n"
                        "set datafile separator whitespace\n",
                        m->n_spectra);
  for (int i = 0; i < m->n_spectra; i++) {
    ms_report_text_printf(c->t, "set ylabel 'S_z [m^2 s/rad]'\nset label 1 '");
    gp_text(c->t, m->spectra_names[i]);
    ms_report_text_printf(c->t, " z' at graph 0.02, graph 0.9\nplot '");
    gp_str(c->t, m->spectra);
    ms_report_text_printf(c->t,
                          "' index %d using 1:2 with linespoints lt 1 pt 7 ps 0.4 title "
                          "'run (Welch)'",
                          i);
    if (m->has_prediction)
      ms_report_text_printf(c->t,
                            ", '' index %d using 1:3 with lines lt 2 lw 2 title "
                            "'RAO prediction'",
                            i);
    ms_report_text_printf(c->t, "\n");
  }
  ms_report_text_printf(c->t, "unset multiplot\n");
}

static void bridge_figure(fig_ctx *c, ms_plot_bridge *b) {
  const ms_run_table *T = b->table;
  b->used.n = 0;
  c->used = &b->used;
  c->step = draw_step(c->def, T->n_rows);
  slot(c, 0);
  struct {
    const char *col, *label;
    double scale, tol;
  } panel[6] = {{"rel_longitudinal", "longitudinal [m]", 1, b->longitudinal},
                {"rel_lateral", "lateral [m]", 1, b->lateral},
                {"rel_vertical", "vertical [m]", 1, b->vertical},
                {"rel_heading", "heading [deg]", 180.0 / PI, b->heading_deg},
                {"rel_speed", "speed [m/s]", 1, b->speed},
                {"connector_force", "connector [MN]", 1e-6, 0}};
  for (int i = 0; i < 6; i++)
    if (col(T, panel[i].col) < 0) return;
  char prefix[80], title[96];
  snprintf(prefix, sizeof prefix, "%s_", b->name);
  snprintf(title, sizeof title, "%s: relative motion of the ends", b->name);
  fig_begin(c, prefix, "motion", title, 1);
  ms_report_text_printf(c->t, "set multiplot layout 3,2 title '");
  gp_text(c->t, title);
  ms_report_text_printf(c->t, " (tolerances dashed)'\nunset title\nset key font ',8'\n");
  for (int i = 0; i < 6; i++) {
    ms_report_text_printf(c->t, "set ylabel '%s'\n", panel[i].label);
    series(c, b->csv, col(T, panel[i].col), panel[i].scale, 1, panel[i].col, 1);
    if (panel[i].tol > 0)
      ms_report_text_printf(c->t,
                            ", %.6g with lines lt 2 lc rgb 'black' title 'tolerance', "
                            "%.6g with lines lt 2 lc rgb 'black' notitle",
                            panel[i].tol, -panel[i].tol);
    mode_key(c);
    ms_report_text_printf(c->t, "\n");
  }
  ms_report_text_printf(c->t, "unset multiplot\n");
  char fig[96];
  snprintf(fig, sizeof fig, "%s_motion", b->name);
  range(c, fig, b->csv, col(T, "rel_vertical"), "rel_vertical[m]", 1.0);
}

/* Terminal and line types: one colour and one dash type per line type. */
static void setup(fig_ctx *c) {
  static const char *const colour[9] = {"#1b5e9b", "#c0392b", "#27864a", "#7d3c98", "#b9770e",
                                        "#117a8b", "#555555", "#a93226", "#000000"};
  static const char *const dash[9] = {
      "1", "2", "4", "5", "(10,4,2,4)", "(2,3)", "(12,6)", "(6,3,2,3,2,3)", "1"};
  ms_report_text *t = c->t;
  int png = !strcmp(c->def->format, "png");
  ms_report_text_printf(t, "# mobshift plot: the standard figures of a run (docs/plot.md)\n");
  ms_report_text_printf(t, png ? "set terminal pngcairo size 1000,700 enhanced font 'Sans,10'\n"
                               : "set terminal svg size 1000,700 enhanced font 'Sans,11' "
                                 "background '#ffffff'\n");
  for (int k = 0; k < 9; k++)
    ms_report_text_printf(t, "set linetype %d lc rgb '%s' dt %s lw %s\n", k + 1, colour[k],
                          dash[k], k == 8 ? "2" : "1.3");
  ms_report_text_printf(t, "set print '");
  gp_str(t, c->def->out_dir);
  ms_report_text_printf(t, "/ranges.csv'\nprint 'figure,column,min,max'\n");
}

static void module_figures(fig_ctx *c, ms_plot_module *m) {
  m->used.n = 0;
  c->used = &m->used;
  c->step = draw_step(c->def, m->table->n_rows);
  slot(c, 0);
  char p[80];
  snprintf(p, sizeof p, "%s%s", m->name, m->name[0] ? "_" : "");
  pose_figure(c, m, p);
  errors_figure(c, m, p);
  footprint_figure(c, m, p);
  heading_figure(c, m, p);
  forces_figure(c, m, p);
  loads_figure(c, m, p);
  device_figure(c, m, p, "thrust", "thrust of each thruster", "", "_T", "thrust [MN]", 1e-6);
  device_figure(c, m, p, "azimuth", "azimuth of each thruster", "", "_alpha", "azimuth [deg]",
                180.0 / PI);
  device_figure(c, m, p, "power", "power of each thruster and in all", "", "_P", "power [MW]",
                1e-6);
  device_figure(c, m, p, "buses", "load of each switchboard", "bus_", "_load", "load [MW]",
                1e-6);
  spectra_figure(c, m, p);
}

ms_status ms_plot_script(const ms_plot_def *def, ms_plot_module *mods, int n_mods,
                         ms_plot_bridge *bridges, int n_bridges, ms_report_text *script,
                         ms_report_text *names, ms_error *err) {
  if (strcmp(def->format, "svg") && strcmp(def->format, "png"))
    return ms_error_set(err, MS_ERR_ARG, "plot: format '%s' (svg or png)", def->format);
  fig_ctx c = {def, script, names, NULL, 1};
  setup(&c);
  for (int i = 0; i < n_mods; i++) module_figures(&c, &mods[i]);
  for (int j = 0; j < n_bridges; j++) bridge_figure(&c, &bridges[j]);
  ms_report_text_printf(script, "\nunset print\n");
  if (script->failed || names->failed)
    return ms_error_set(err, MS_ERR_NOMEM, "plot: out of memory");
  return MS_OK;
}

ms_status ms_plot_data_write(const ms_run_table *t, const ms_plot_columns *used,
                             ms_report_text *out, ms_error *err) {
  for (int i = 0; i < used->n; i++)
    ms_report_text_printf(out, "%s%s", i ? "," : "", t->names[used->col[i]]);
  ms_report_text_printf(out, "\n");
  for (long r = 0; r < t->n_rows; r++)
    for (int i = 0; i < used->n; i++)
      ms_report_text_printf(out, "%.10g%s", ms_run_table_at(t, r, used->col[i]),
                            i + 1 < used->n ? "," : "\n");
  if (out->failed) return ms_error_set(err, MS_ERR_NOMEM, "plot: out of memory");
  return MS_OK;
}
