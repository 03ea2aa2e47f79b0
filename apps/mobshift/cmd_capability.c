/* mobshift capability MODULE.yaml [--dp DP.yaml] [--failure NAME] [--level 1|3]
 * [--out DIR]: the DP capability polar, Level 1 style (static force balance against the
 * module's own allocator, DNV-ST-0111's environment table) and, with --level 3, also
 * Level 3 style (time-domain simulation on the whole DP system, bisection over the
 * table; docs/capability.md). A table on standard output; with --out,
 * DIR/capability.csv and, by gnuplot, DIR/capability.svg. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <mobshift/eval_capability.h>

#include "commands.h"

static const char usage_text[] =
    "usage: mobshift capability MODULE.yaml [--dp DP.yaml] [--failure NAME] [--out DIR]\n"
    "                           [--level 1|3] [--duration D] [--warmup W] [--dt H]\n"
    "                           [--radial-limit M] [--heading-limit DEG] [--seed S]\n"
    "                           [--gnuplot PROG] [--quiet]\n";

static const char *const cap_outputs[] = {"capability.csv", "capability.svg"};

typedef struct cap_opts {
  const char *module, *dp, *failure, *out, *gnuplot;
  int quiet, td_given;
  long level;       /* 1, or 3: Level 1 and Level 3 */
  ms_cap_td_def td; /* Level 3's runs */
} cap_opts;

enum {
  CAP_DP,
  CAP_FAILURE,
  CAP_OUT,
  CAP_GNUPLOT,
  CAP_QUIET,
  CAP_LEVEL,
  CAP_DURATION,
  CAP_WARMUP,
  CAP_DT,
  CAP_RADIAL,
  CAP_HEADING,
  CAP_SEED
};

static const ms_cli_opt cap_opts_table[] = {{"--dp", NULL, 1, CAP_DP},
                                            {"--failure", NULL, 1, CAP_FAILURE},
                                            {"--out", NULL, 1, CAP_OUT},
                                            {"--gnuplot", NULL, 1, CAP_GNUPLOT},
                                            {"--quiet", NULL, 0, CAP_QUIET},
                                            {"--level", NULL, 1, CAP_LEVEL},
                                            {"--duration", NULL, 1, CAP_DURATION},
                                            {"--warmup", NULL, 1, CAP_WARMUP},
                                            {"--dt", NULL, 1, CAP_DT},
                                            {"--radial-limit", NULL, 1, CAP_RADIAL},
                                            {"--heading-limit", NULL, 1, CAP_HEADING},
                                            {"--seed", NULL, 1, CAP_SEED},
                                            {NULL, NULL, 0, 0}};

/* A Level 3 option into o->td (parse_args refuses them without --level 3, where they
 * would be silently unused). */
static int td_option(cap_opts *o, const ms_cli_args *a, int id) {
  ms_cap_td_def *td = &o->td;
  long seed = 0;
  switch (id) {
    case CAP_DURATION:
      return ms_cli_parse_duration("capability", a->opt, a->value, 1, &td->duration);
    case CAP_WARMUP:
      return ms_cli_parse_duration("capability", a->opt, a->value, 0, &td->warmup);
    case CAP_DT:
      return ms_cli_parse_duration("capability", a->opt, a->value, 1, &td->dt);
    case CAP_RADIAL:
      return ms_cli_parse_double("capability", a->opt, a->value, &td->radial_limit);
    case CAP_HEADING:
      return ms_cli_parse_double("capability", a->opt, a->value, &td->heading_limit_deg);
    case CAP_SEED:
      if (!ms_cli_parse_long("capability", a->opt, a->value, 0, 2147483647L, &seed)) return 0;
      td->seed = (int)seed;
      return 1;
  }
  return 0;
}

/* 0 ok, 2 usage, -1 help. */
static int parse_args(int argc, char **argv, cap_opts *o) {
  ms_cli_args a;
  ms_cli_args_init(&a, "capability", argc, argv, cap_opts_table);
  for (int id; (id = ms_cli_args_next(&a)) != MS_CLI_ARG_END;) {
    switch (id) {
      case MS_CLI_ARG_HELP:
        return -1;
      case MS_CLI_ARG_ERROR:
        return 2;
      case MS_CLI_ARG_POSITIONAL:
        if (o->module)
          return ms_cli_usage_error("capability", "one module file only ('%s')", a.value);
        o->module = a.value;
        break;
      case CAP_DP:
        o->dp = a.value;
        break;
      case CAP_FAILURE:
        o->failure = a.value;
        break;
      case CAP_OUT:
        if (!ms_cli_out_dir_ok("capability", a.opt, a.value)) return 2;
        o->out = a.value;
        break;
      case CAP_GNUPLOT:
        o->gnuplot = a.value;
        break;
      case CAP_QUIET:
        o->quiet = 1;
        break;
      case CAP_LEVEL:
        if (!ms_cli_parse_long("capability", a.opt, a.value, 1, 3, &o->level) || o->level == 2)
          return ms_cli_usage_error("capability", "--level: 1 or 3, not '%s'", a.value);
        break;
      default:
        if (!td_option(o, &a, id)) return 2;
        o->td_given = 1;
        break;
    }
  }
  if (!o->module) return fprintf(stderr, "%s", usage_text), 2;
  if (o->td_given && o->level != 3)
    return ms_cli_usage_error("capability",
                              "--duration, --warmup, --dt, --radial-limit, "
                              "--heading-limit and --seed are for --level 3");
  if (o->level == 3) {
    /* the ramp is part of the warm-up: a short warm-up takes a short ramp */
    if (o->td.ramp > o->td.warmup) o->td.ramp = o->td.warmup;
    if (o->td.warmup >= o->td.duration)
      return ms_cli_usage_error("capability",
                                "the warm-up (%g s) must be shorter than the duration (%g s)",
                                o->td.warmup, o->td.duration);
    long n;
    if (!ms_cli_step_count("capability", o->td.duration, o->td.dt, &n)) return 2;
  }
  return 0;
}

static void print_help(void) {
  printf(
      "%s\n"
      "For each environment direction (0..350 deg from the bow, clockwise, in 10 deg\n"
      "steps: where wind, waves and current all come from) the highest row of the\n"
      "DNV-ST-0111 Level 1 table (Beaufort 0..11: wind, Hs, Tp, current) that the module\n"
      "holds by static force balance: the mean wind, wave drift and current load\n"
      "allocated by the DP file's allocator (thrust limits, forbidden sectors, bus\n"
      "power) with no slack (1e-6 of the largest thrust). With --level 3, also the\n"
      "highest row held in time-domain simulation (Level 3 style): the module on its\n"
      "whole DP system from rest, the row's wind (Davenport gusts), long-crested\n"
      "JONSWAP sea and current from the direction, ramped up over 5 min, the failure\n"
      "from t = 0; the row holds when after the warm-up the position stays within the\n"
      "radial limit and the heading within the heading limit. Rows are searched by\n"
      "bisection (about 4 runs a direction; progress on stderr). The table goes to\n"
      "standard output; a closing line on stderr says when the polar is done.\n\n"
      "options:\n"
      "  --dp FILE       the DP system (default: the module's `dp` key)\n"
      "  --failure NAME  bus:NAME (a bus and its thrusters out) or thr:NAME\n"
      "  --out DIR       also DIR/capability.csv and DIR/capability.svg (polar plot)\n"
      "  --level L       1 (default): static only; 3: also time-domain\n"
      "  --duration D    Level 3: each run's simulated time (default 40min)\n"
      "  --warmup W      Level 3: the criterion starts here (default 10min)\n"
      "  --dt H          Level 3: integration and control step (default 0.5s)\n"
      "  --radial-limit M   Level 3: position criterion [m] (default 10)\n"
      "  --heading-limit A  Level 3: heading criterion [deg] (default 2)\n"
      "  --seed S        Level 3: seed of the waves and gusts (default 1)\n"
      "  --gnuplot PROG  gnuplot for the plot (default gnuplot; missing: no plot)\n"
      "  --quiet         no closing line on stderr\n"
      "  -h, --help      this help\n\n"
      "Every option also as --opt=value.\n"
      "exit status: 0 ok; 1 a bad file or a write error; 2 a usage error.\n",
      usage_text);
}

static int write_table(FILE *f, const ms_cap_result *r, const ms_cap_td_result *td) {
  fprintf(f, "%14s %11s %9s %6s %6s %12s %12s", "direction[deg]", "beaufort[-]", "wind[m/s]",
          "hs[m]", "tp[s]", "current[m/s]", "utilisation");
  if (td)
    fprintf(f, " %14s %16s %19s %7s", "l3_beaufort[-]", "l3_max_radial[m]",
            "l3_max_heading[deg]", "l3_runs");
  fputc('\n', f);
  for (int i = 0; i < r->n; i++) {
    const ms_cap_point *p = &r->points[i];
    fprintf(f, "%14.0f %11d %9.1f %6.1f %6.1f %12.2f %12.4f", p->direction_deg, p->beaufort,
            p->wind, p->hs, p->tp, p->current, p->utilisation);
    if (td) {
      const ms_cap_td_point *q = &td->points[i];
      fprintf(f, " %14d %16.3f %19.3f %7d", q->row.beaufort, q->max_radial, q->max_heading_deg,
              q->runs);
    }
    fputc('\n', f);
  }
  return !ferror(f);
}

static void write_csv(FILE *f, const ms_cap_result *r, const ms_cap_td_result *td) {
  fprintf(f, "direction[deg],highest_row[-],wind[m/s],hs[m],tp[s],current[m/s],utilisation[-]");
  if (td)
    fprintf(f,
            ",l3_highest_row[-],l3_beaufort[-],l3_max_radial[m],l3_max_heading[deg],"
            "l3_runs[-]");
  fputc('\n', f);
  for (int i = 0; i < r->n; i++) {
    const ms_cap_point *p = &r->points[i];
    fprintf(f, "%.17g,%d,%.17g,%.17g,%.17g,%.17g,%.17g", p->direction_deg, p->highest_row,
            p->wind, p->hs, p->tp, p->current, p->utilisation);
    if (td) {
      const ms_cap_td_point *q = &td->points[i];
      fprintf(f, ",%d,%d,%.17g,%.17g,%d", q->row.highest_row, q->row.beaufort, q->max_radial,
              q->max_heading_deg, q->runs);
    }
    fputc('\n', f);
  }
}

/* The polar plot's script: the Beaufort number held against the direction, 0 deg (from
 * ahead) at the top, clockwise as seen from above. */
static void write_script(FILE *f, const ms_cap_result *r, const ms_cap_td_result *td,
                         const char *title, int max_bf) {
  fprintf(f,
          "set terminal svg size 640,640 dynamic font 'sans,11'\n"
          "set polar\nset angles degrees\nset theta top clockwise\n"
          "set size square\nunset border\nunset xtics\nunset ytics\n"
          "set grid polar 30\nset rrange [0:%d]\nset rtics 1\nset ttics 0,30\n"
          "set key bmargin center horizontal\nset title \"",
          max_bf);
  for (const char *c = title; *c; c++)
    if (*c != '"' && *c != '\\' && *c != '\n') fputc(*c, f);
  fprintf(f, "\"\n$cap << EOD\n");
  for (int i = 0; i <= r->n; i++) {
    const ms_cap_point *p = &r->points[i % r->n];
    int b3 = td ? td->points[i % r->n].row.beaufort : 0;
    fprintf(f, "%.17g %d %d\n", p->direction_deg, p->beaufort < 0 ? 0 : p->beaufort,
            b3 < 0 ? 0 : b3);
  }
  fprintf(f,
          "EOD\nplot $cap using 1:2 with linespoints lw 2 pt 7 ps 0.6 "
          "title '%s'",
          td ? "Level 1 (static balance)" : "highest Beaufort number held");
  if (td)
    fprintf(f,
            ", $cap using 1:3 with linespoints lw 2 dt 2 pt 6 ps 0.8 "
            "title 'Level 3 (time domain)'");
  fputc('\n', f);
}

static int write_outputs(const cap_opts *o, const ms_cap_result *r, const ms_cap_td_result *td,
                         const char *title) {
  if (!ms_cli_make_dir("capability", o->out)) return 0;
  ms_cli_out csv;
  if (!ms_cli_out_open_in(&csv, "capability", o->out, "capability.csv")) return 0;
  write_csv(csv.f, r, td);
  if (!ms_cli_out_commit(&csv, "capability")) return 0;
  int max_bf = 1;
  for (int i = 0; i < r->n; i++)
    if (r->points[i].beaufort > max_bf) max_bf = r->points[i].beaufort;
  for (int i = 0; td && i < td->n; i++)
    if (td->points[i].row.beaufort > max_bf) max_bf = td->points[i].row.beaufort;
  /* gnuplot reads the script from a temporary file beside the outputs (removed, as every
   * .part, by the signal handlers too) and writes the SVG into svg's temporary */
  ms_cli_out gp, svg;
  if (!ms_cli_out_open_in(&gp, "capability", o->out, "capability.gp")) return 0;
  write_script(gp.f, r, td, title, max_bf + 1);
  if (fflush(gp.f) != 0 || !ms_cli_out_ok(&gp, "capability")) {
    ms_cli_out_discard(&gp);
    return 0;
  }
  if (!ms_cli_out_open_in(&svg, "capability", o->out, "capability.svg")) {
    ms_cli_out_discard(&gp);
    return 0;
  }
  const char *prog = o->gnuplot ? o->gnuplot : "gnuplot";
  int e = 0;
  int g = ms_cli_run_helper("capability", prog, gp.tmp, fileno(svg.f), NULL, 60.0, &e);
  ms_cli_out_discard(&gp);
  if (g == MS_CLI_HELPER_MISSING && e == ENOENT) {
    ms_cli_out_discard(&svg);
    fprintf(stderr,
            "mobshift capability: %s not found: no capability.svg (install gnuplot-nox)\n",
            prog);
    return 1;
  }
  if (g != 0) {
    if (g == MS_CLI_HELPER_MISSING)
      fprintf(stderr, "mobshift capability: cannot run %s: %s\n", prog, strerror(e));
    ms_cli_out_discard(&svg);
    return 0;
  }
  return ms_cli_out_commit(&svg, "capability");
}

/* Level 3's progress on stderr; a signal stops the search. */
static int td_progress(void *user, int done, int total) {
  const cap_opts *o = user;
  if (!o->quiet) {
    fprintf(stderr, "\rcapability: Level 3 %3d%%  %d/%d directions", 100 * done / total, done,
            total);
    if (done == total) fputc('\n', stderr);
  }
  return ms_cli_signal() != 0;
}

int ms_cmd_capability(int argc, char **argv) {
  cap_opts o = {0};
  o.level = 1;
  o.td = ms_cap_td_def_default();
  int rc = parse_args(argc, argv, &o);
  if (rc < 0) return print_help(), ms_cli_stdout_close("capability") ? 0 : 1;
  if (rc) return rc;
  ms_error err;
  ms_cap_def def = ms_cap_def_default();
  if (o.failure && ms_cap_failure_parse(o.failure, &def, &err) != MS_OK)
    return fprintf(stderr, "mobshift %s\n", err.message), 2;
  ms_cli_signals_install("capability", NULL);
  double cpu0 = ms_cli_cpu_now();
  if (o.out && !ms_cli_remove_stale("capability", o.out, cap_outputs, 2)) return 1;
  ms_mob_module_def md = ms_mob_module_def_default();
  ms_diags diags;
  ms_diags_init(&diags, 0);
  ms_dp_def *dp = malloc(sizeof *dp);
  ms_cap_result *res = malloc(sizeof *res);
  ms_cap_td_result *td = o.level == 3 ? malloc(sizeof *td) : NULL;
  ms_mob_module *mod = NULL;
  rc = 1;
  if (!dp || !res || (o.level == 3 && !td)) {
    fprintf(stderr, "mobshift capability: out of memory\n");
    goto done;
  }
  *dp = ms_dp_def_default();
  if (ms_mob_module_read(o.module, &md, &diags, &err) != MS_OK) {
    ms_cli_print_diags(&diags, &err);
    goto done;
  }
  const char *dp_path = o.dp ? o.dp : md.dp;
  if (!dp_path[0]) {
    fprintf(stderr, "%s: no `dp` key: the module has no DP system (give --dp FILE)\n",
            o.module);
    goto done;
  }
  ms_diags_free(&diags);
  ms_diags_init(&diags, 0);
  if (ms_dp_read(dp_path, dp, &diags, &err) != MS_OK) {
    ms_cli_print_diags(&diags, &err);
    goto done;
  }
  if (ms_mob_module_create(&md, &mod, &err) != MS_OK ||
      ms_cap_module(mod, dp, &def, res, &err) != MS_OK) {
    fprintf(stderr, "mobshift %s\n", err.message);
    goto done;
  }
  if (td && ms_cap_module_td(mod, dp, &def, &o.td, td_progress, &o, td, &err) != MS_OK) {
    fprintf(stderr, "mobshift %s\n", err.message);
    goto done;
  }
  char title[256];
  snprintf(title, sizeof title, "%s, %s, failure %s%s%s", md.name, dp->name,
           ms_cap_failure_name(def.failure), def.failure_device[0] ? ":" : "",
           def.failure_device);
  printf("# DP capability (Level 1, static%s; DNV-ST-0111 table): %s\n",
         td ? "; Level 3, time domain" : "", title);
  if (td)
    printf(
        "# Level 3: %g s runs, criterion after %g s: radial <= %g m, heading <= %g deg; "
        "%ld steps simulated\n",
        o.td.duration, o.td.warmup, o.td.radial_limit, o.td.heading_limit_deg, td->steps);
  if (!write_table(stdout, res, td) || !ms_cli_stdout_close("capability")) goto done;
  if (o.out && !write_outputs(&o, res, td, title)) goto done;
  if (!o.quiet)
    fprintf(stderr, "capability: 100%%  %d directions done in %.2f s CPU\n", res->n,
            ms_cli_cpu_now() - cpu0);
  rc = 0;
done:
  ms_diags_free(&diags);
  ms_mob_module_free(mod);
  free(dp);
  free(res);
  free(td);
  return rc;
}
