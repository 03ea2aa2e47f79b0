/* mobshift plot RUN_DIR [-o DIR] [--format svg|png]: the standard figures of a run
 * (docs/plot.md). The script and the spectra come from the library
 * (include/mobshift/eval_plot.h); gnuplot runs here under a wall-clock limit
 * (ms_cli_run_helper) writing into a private temporary directory; each figure is then
 * copied into DIR under a temporary name and renamed (ms_cli_out), so DIR never holds
 * a half-written figure. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "see_internal.h"

static const char *const usage_text =
    "usage: mobshift plot RUN_DIR [-o DIR] [--format svg|png] [--model FILE] [--env FILE]\n"
    "                     [--warmup W] [--watch R1,R2] [--gnuplot PROG] [--timeout S]\n";

typedef struct plot_opts {
  const char *run, *out, *format, *model, *env, *gnuplot;
  double warmup, timeout, watch[2];
  int warmup_given;
} plot_opts;

static void plot_help(void) {
  printf("%s\n", usage_text);
  printf(
      "Draws the standard figures of a run of `mobshift run` (one module: timeseries.csv;\n"
      "a MOB: module_NAME.csv per module, bridge_K.csv per joint) with gnuplot, one file\n"
      "per figure in DIR (default RUN_DIR/plots), a module's prefixed by its name:\n"
      "  pose       north, east, heading and their reference against time\n"
      "  errors     position error north, east, radial against time\n"
      "  footprint  north error against east error, the watch circles (--watch, 3,5 m)\n"
      "  heading    heading error against time\n"
      "  forces     commanded, allocated and delivered thrust X, Y, N\n"
      "  thrust, azimuth, power   each thruster's (power: and the total)\n"
      "  buses      each switchboard's load\n"
      "  spectra    vertical motion spectra of the module's points (Welch, Hann window,\n"
      "             half overlap, after the warm-up) against |RAO|^2 S_zeta of the run's\n"
      "             sea (needs --model and --env: the files the run was made from)\n"
      "  bridge_K_motion  relative motions of a joint's ends with the bridge's\n"
      "             tolerances (from --model, a MOB file), and the connector's force\n"
      "Mode changes of transitions.jsonl are dotted lines on every time axis. DIR also\n"
      "gets ranges.csv (figure,column,min,max: what gnuplot read after the warm-up).\n"
      "\n"
      "options:\n"
      "  -o DIR           output directory (created; default RUN_DIR/plots)\n"
      "  --format F       svg (default) or png\n"
      "  --model FILE     the module or MOB file of the run (spectra, tolerances)\n"
      "  --env FILE       the environment file of the run (the spectral prediction)\n"
      "  --warmup W       start of the statistics (default: the run's, from summary.csv)\n"
      "  --watch R1,R2    the footprint's watch circles [m] (default 3,5)\n"
      "  --gnuplot PROG   gnuplot to run (default gnuplot)\n"
      "  --timeout S      wall-clock limit of gnuplot (default 120 s)\n"
      "  -h, --help       this help\n"
      "exit status: 0 ok; 1 a bad run or file, gnuplot missing or failed, a write error;\n"
      "2 usage. See docs/plot.md.\n");
}

static int parse_watch(const char *s, double w[2]) {
  char a[64], b[64];
  if (!s || sscanf(s, "%63[^,],%63s", a, b) != 2) {
    fprintf(stderr, "mobshift plot: --watch needs R1,R2 in metres, got '%s'\n", s ? s : "");
    return 0;
  }
  if (!ms_cli_parse_double("plot", "--watch", a, &w[0]) ||
      !ms_cli_parse_double("plot", "--watch", b, &w[1]))
    return 0;
  if (!(w[0] > 0 && w[1] > 0)) {
    fprintf(stderr, "mobshift plot: --watch radii must be positive, got '%s'\n", s);
    return 0;
  }
  return 1;
}

enum { P_OUT, P_FORMAT, P_MODEL, P_ENV, P_GNUPLOT, P_WARMUP, P_TIMEOUT, P_WATCH };
static const ms_cli_opt plot_opts_table[] = {{"--out", "-o", 1, P_OUT},
                                             {"--format", NULL, 1, P_FORMAT},
                                             {"--model", NULL, 1, P_MODEL},
                                             {"--env", NULL, 1, P_ENV},
                                             {"--gnuplot", NULL, 1, P_GNUPLOT},
                                             {"--warmup", NULL, 1, P_WARMUP},
                                             {"--timeout", NULL, 1, P_TIMEOUT},
                                             {"--watch", NULL, 1, P_WATCH},
                                             {NULL, NULL, 0, 0}};

/* One option's value into o; 0 after a message. */
static int plot_option(plot_opts *o, int id, const char *opt, const char *v) {
  switch (id) {
    case P_OUT:
      o->out = v;
      return ms_cli_out_dir_ok("plot", opt, v);
    case P_FORMAT:
      o->format = v;
      if (strcmp(v, "svg") && strcmp(v, "png"))
        return ms_cli_usage_error("plot", "--format svg or png, got '%s'", v), 0;
      return 1;
    case P_MODEL:
      return o->model = v, 1;
    case P_ENV:
      return o->env = v, 1;
    case P_GNUPLOT:
      return o->gnuplot = v, 1;
    case P_WARMUP:
      o->warmup_given = 1;
      return ms_cli_parse_duration("plot", opt, v, 0, &o->warmup);
    case P_TIMEOUT:
      return ms_cli_parse_duration("plot", opt, v, 1, &o->timeout);
    default:
      return parse_watch(v, o->watch);
  }
}

/* -1 to go on, else the exit status. */
static int parse_args(int argc, char **argv, plot_opts *o) {
  ms_cli_args a;
  ms_cli_args_init(&a, "plot", argc, argv, plot_opts_table);
  for (int id; (id = ms_cli_args_next(&a)) != MS_CLI_ARG_END;) {
    if (id == MS_CLI_ARG_HELP) return plot_help(), 0;
    if (id == MS_CLI_ARG_ERROR) return 2;
    if (id == MS_CLI_ARG_POSITIONAL) {
      if (o->run) return ms_cli_usage_error("plot", "one run directory only ('%s')", a.value);
      o->run = a.value;
    } else if (!plot_option(o, id, a.opt, a.value)) {
      return 2;
    }
  }
  if (!o->run) return fprintf(stderr, "%s", usage_text), 2;
  return -1;
}

/* A text into a file of the temporary directory; 0 with a message. */
static int write_tmp(const char *path, const ms_report_text *t) {
  FILE *f = fopen(path, "w");
  int ok = f && (t->len == 0 || fwrite(t->s, 1, t->len, f) == t->len);
  if (f && fclose(f) != 0) ok = 0;
  if (!ok) fprintf(stderr, "mobshift plot: cannot write %s: %s\n", path, strerror(errno));
  return ok;
}

/* The spectra data file of module k into the temporary directory (with the prediction
 * when the model and environment were given). 0 with a message. */
static int module_spectra(const see_run *r, int k, const ms_wf_prediction *pred,
                          const char *tmp, char *path, size_t n, ms_plot_module *m) {
  ms_report_text t;
  ms_report_text_init(&t);
  ms_error err;
  snprintf(path, n, "%s/spectra_%d.dat", tmp, k);
  int ok = 1;
  if (ms_plot_spectra_write(&r->modules[k], &r->md, pred, r->warmup, &t, m, &err) != MS_OK) {
    fprintf(stderr, "mobshift plot: %s: no spectra: %s\n", r->module_csv[k], err.message);
    m->n_spectra = 0; /* the other figures still drawn */
  } else if (m->n_spectra > 0) {
    ok = write_tmp(path, &t);
    m->spectra = path;
  }
  ms_report_text_free(&t);
  return ok;
}

/* Copies the file tmp/name to out/name through ms_cli_out; 0 with a message. */
static int copy_out(const char *tmp, const char *out, const char *name) {
  char src[MS_CLI_PATH_MAX + 64];
  snprintf(src, sizeof src, "%s/%s", tmp, name);
  FILE *in = fopen(src, "rb");
  if (!in) return fprintf(stderr, "mobshift plot: gnuplot wrote no %s\n", name), 0;
  ms_cli_out o;
  if (!ms_cli_out_open_in(&o, "plot", out, name)) return fclose(in), 0;
  char buf[65536];
  size_t got;
  while ((got = fread(buf, 1, sizeof buf, in)) > 0) fwrite(buf, 1, got, o.f);
  int ok = !ferror(in);
  fclose(in);
  if (!ok) fprintf(stderr, "mobshift plot: cannot read %s\n", src);
  if (!ok || !ms_cli_out_commit(&o, "plot")) {
    ms_cli_out_discard(&o);
    return 0;
  }
  return 1;
}

/* Every figure named in names (one a line) and ranges.csv into out; their count, or -1. */
static int copy_figures(const char *tmp, const char *out, char *names) {
  int n = 0;
  char *save = NULL;
  for (char *nm = strtok_r(names, "\n", &save); nm; nm = strtok_r(NULL, "\n", &save), n++)
    if (!copy_out(tmp, out, nm)) return -1;
  return copy_out(tmp, out, "ranges.csv") ? n : -1;
}

static int run_gnuplot(const plot_opts *o, const char *tmp) {
  char script[MS_CLI_PATH_MAX + 32], errp[MS_CLI_PATH_MAX + 32];
  snprintf(script, sizeof script, "%s/plots.gp", tmp);
  snprintf(errp, sizeof errp, "%s/gnuplot.err", tmp);
  int e = 0;
  int rc = ms_cli_run_helper("plot", o->gnuplot, script, -1, errp, o->timeout, &e);
  if (rc == MS_CLI_HELPER_MISSING) {
    fprintf(stderr,
            "mobshift plot: cannot run %s: %s (install gnuplot: the Debian package "
            "gnuplot-nox, scripts/deps.sh; or give --gnuplot PROG)\n",
            o->gnuplot, strerror(e));
    return 1;
  }
  return rc;
}

/* Paths of the data files gnuplot reads, in the temporary directory. */
typedef struct plot_paths {
  char module[SEE_MAX_MODULES][MS_CLI_PATH_MAX + 32];
  char spectra[SEE_MAX_MODULES][MS_CLI_PATH_MAX + 32];
  char bridge[SEE_MAX_BRIDGES][MS_CLI_PATH_MAX + 32];
} plot_paths;

/* The figures' inputs: the modules, their spectra, the bridges. */
static int plot_inputs(see_run *r, const char *tmp, ms_plot_module *mods, ms_plot_bridge *br,
                       plot_paths *p) {
  ms_wf_prediction *pred = NULL;
  ms_error err;
  if (r->has_model && r->has_env &&
      ms_wf_prediction_create(&r->md, &r->ed, &pred, &err) != MS_OK)
    fprintf(stderr, "mobshift plot: no spectral prediction: %s\n", err.message);
  int ok = 1;
  for (int k = 0; k < r->n_modules && ok; k++) {
    snprintf(p->module[k], sizeof p->module[k], "%s/module_%d.csv", tmp, k);
    mods[k] = (ms_plot_module){
        .name = r->module_name[k], .csv = p->module[k], .table = &r->modules[k]};
    if (r->has_model)
      ok = module_spectra(r, k, pred, tmp, p->spectra[k], sizeof p->spectra[k], &mods[k]);
  }
  ms_wf_prediction_free(pred);
  const ms_mb_bridge_def *b = &r->mb.bridge;
  for (int j = 0; j < r->n_bridges; j++) {
    snprintf(p->bridge[j], sizeof p->bridge[j], "%s/bridge_%d.csv", tmp, j);
    br[j] = (ms_plot_bridge){
        .name = r->bridge_name[j], .csv = p->bridge[j], .table = &r->bridges[j]};
    if (r->has_mb) {
      br[j].longitudinal = b->tol_longitudinal, br[j].lateral = b->tol_lateral;
      br[j].vertical = b->tol_vertical, br[j].heading_deg = b->tol_heading_deg;
      br[j].speed = b->tol_speed;
    }
  }
  return ok;
}

/* The columns the script reads of one table into path; 0 with a message. */
static int write_data(const ms_run_table *t, const ms_plot_columns *used, const char *path) {
  ms_report_text d;
  ms_report_text_init(&d);
  ms_error err;
  int ok = ms_plot_data_write(t, used, &d, &err) == MS_OK;
  if (!ok) fprintf(stderr, "mobshift plot: %s\n", err.message);
  ok = ok && write_tmp(path, &d);
  ms_report_text_free(&d);
  return ok;
}

/* A previous plot's figures in out (of these modules and bridges, either format) and its
 * ranges.csv removed, so that no old figure stays beside the new ones (docs/cli.md). */
static int remove_stale(const see_run *r, const char *out) {
  static const char *const formats[] = {"svg", "png"};
  char names[SEE_MAX_MODULES * 16 * 2 + SEE_MAX_BRIDGES * 2 + 1][96];
  const char *list[sizeof names / sizeof names[0]];
  int n = 0;
  for (int f = 0; f < 2; f++) {
    for (int k = 0; k < r->n_modules; k++)
      for (int i = 0; ms_plot_kind_name(i) && i < 16; i++)
        snprintf(names[n++], sizeof names[0], "%s%s%s.%s", r->module_name[k],
                 r->module_name[k][0] ? "_" : "", ms_plot_kind_name(i), formats[f]);
    for (int j = 0; j < r->n_bridges; j++)
      snprintf(names[n++], sizeof names[0], "%s_motion.%s", r->bridge_name[j], formats[f]);
  }
  snprintf(names[n++], sizeof names[0], "ranges.csv");
  for (int i = 0; i < n; i++) list[i] = names[i];
  return ms_cli_remove_stale("plot", out, list, n);
}

static int make_plots(see_run *r, const plot_opts *o, const char *out) {
  const char *tmp = getenv("TMPDIR");
  ms_plot_module mods[SEE_MAX_MODULES];
  ms_plot_bridge br[SEE_MAX_BRIDGES];
  plot_paths *paths = malloc(sizeof *paths);
  if (!paths) return fprintf(stderr, "mobshift plot: out of memory\n"), 1;
  int rc = 1;
  if (!remove_stale(r, out) || !plot_inputs(r, tmp, mods, br, paths)) goto done;
  ms_plot_def def = ms_plot_def_default();
  def.out_dir = tmp, def.format = o->format, def.warmup = r->warmup;
  def.watch[0] = o->watch[0], def.watch[1] = o->watch[1];
  def.events = r->events, def.n_events = r->n_events;
  ms_report_text script, names;
  ms_report_text_init(&script), ms_report_text_init(&names);
  ms_error err;
  char path[MS_CLI_PATH_MAX + 32];
  snprintf(path, sizeof path, "%s/plots.gp", tmp);
  int ok = ms_plot_script(&def, mods, r->n_modules, br, r->n_bridges, &script, &names, &err) ==
           MS_OK;
  if (!ok) fprintf(stderr, "mobshift plot: %s\n", err.message);
  for (int k = 0; ok && k < r->n_modules; k++)
    ok = write_data(mods[k].table, &mods[k].used, mods[k].csv);
  for (int j = 0; ok && j < r->n_bridges; j++)
    ok = write_data(br[j].table, &br[j].used, br[j].csv);
  if (ok && write_tmp(path, &script) && (rc = run_gnuplot(o, tmp)) == 0) {
    int n = copy_figures(tmp, out, names.s ? names.s : (char[]){""});
    if (n < 0)
      rc = 1;
    else
      fprintf(stderr, "mobshift plot: %d figures (%s) of %s -> %s\n", n, o->format, r->dir,
              out);
  }
  ms_report_text_free(&script), ms_report_text_free(&names);
done:
  free(paths);
  return rc;
}

int ms_cmd_plot(int argc, char **argv) {
  plot_opts o = {NULL, NULL, "svg", NULL, NULL, "gnuplot", 0, 120.0, {3.0, 5.0}, 0};
  int rc = parse_args(argc, argv, &o);
  if (rc >= 0) return rc;
  see_run *r = calloc(1, sizeof *r);
  if (!r) return fprintf(stderr, "mobshift plot: out of memory\n"), 1;
  char out[MS_CLI_PATH_MAX];
  rc = 1;
  if (!see_run_read("plot", o.run, r) || !see_model_read("plot", o.model, o.env, r)) goto done;
  if (o.warmup_given) r->warmup = o.warmup;
  if (o.out)
    snprintf(out, sizeof out, "%s", o.out);
  else if (!ms_cli_path_join("plot", out, sizeof out, o.run, "plots"))
    goto done;
  if (!ms_cli_make_dir("plot", out)) goto done;
  ms_cli_signals_install("plot", NULL);
  if (!ms_cli_tmpdir_make("plot")) goto done;
  rc = make_plots(r, &o, out);
  ms_cli_tmpdir_remove();
done:
  see_run_free(r);
  free(r);
  return rc;
}
