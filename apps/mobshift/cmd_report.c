/* mobshift report DB -o FILE.html: one self-contained HTML report of a results store
 * (docs/report.md). The tables and the gnuplot script come from the library
 * (src/eval/report.c); here gnuplot runs as a child process, in a process group of its
 * own under a wall-clock limit (ms_cli_run_helper), writing its SVG files into a
 * private temporary directory; they go inline into the HTML, written whole or not at
 * all (ms_cli_out). */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <time.h>
#include <unistd.h>

#include <mobshift/eval.h>

#include "commands.h"
#include <mobshift/eval_report.h>

#define REPORT_MAX_SVG (64L * 1024 * 1024) /* [bytes] one plot, at most */

static const char *const usage_text =
    "usage: mobshift report RESULTS.db -o REPORT.html [--max-cases N] [--gnuplot PROG]\n"
    "                       [--timeout T] [--quiet]\n";

static double now_s(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

typedef struct progress_ctx {
  double t0, last; /* [s] */
  int quiet;
} progress_ctx;

/* A line every 2 s while a large store is read. */
static void progress(long done, long total, void *user) {
  progress_ctx *p = user;
  if (p->quiet) return;
  double t = now_s();
  if (t - p->last < 2.0 && done < total) return;
  if (t - p->t0 < 2.0) return; /* a small store says nothing */
  p->last = t;
  fprintf(stderr, "mobshift report: read %ld/%ld cases\n", done, total);
}

/* gnuplot on the script, its output and errors into err_path (ms_cli_run_helper). */
static int run_gnuplot(const char *prog, const char *script, const char *err_path,
                       double wall_s) {
  int e = 0;
  int rc = ms_cli_run_helper("report", prog, script, -1, err_path, wall_s, &e);
  if (rc == MS_CLI_HELPER_MISSING) {
    fprintf(stderr,
            "mobshift report: cannot run %s: %s (install gnuplot: the Debian package "
            "gnuplot-nox, scripts/deps.sh; or give --gnuplot PROG)\n",
            prog, strerror(e));
    return 1;
  }
  if (rc == 1 && ms_cli_signal() == 0)
    fprintf(stderr, "mobshift report: (a longer limit: --timeout SECONDS)\n");
  return rc;
}

/* The text of a file (at most REPORT_MAX_SVG bytes), NULL with a message. */
static char *read_file(const char *path) {
  FILE *f = fopen(path, "rb");
  if (!f) return fprintf(stderr, "mobshift report: %s: %s\n", path, strerror(errno)), NULL;
  char *buf = NULL;
  size_t n = 0, cap = 0;
  for (;;) {
    if (n + 65536 + 1 > cap) {
      cap = cap ? 2 * cap : 262144;
      char *m = realloc(buf, cap);
      if (!m || cap > (size_t)REPORT_MAX_SVG) {
        free(m ? m : buf);
        fclose(f);
        return fprintf(stderr, "mobshift report: %s: too large or out of memory\n", path), NULL;
      }
      buf = m;
    }
    size_t r = fread(buf + n, 1, 65536, f);
    n += r;
    if (r < 65536) break;
  }
  int bad = ferror(f);
  fclose(f);
  if (bad) {
    free(buf);
    return fprintf(stderr, "mobshift report: cannot read %s\n", path), NULL;
  }
  buf[n] = '\0';
  return buf;
}

typedef struct report_opts {
  const char *db, *out, *gnuplot;
  long max_cases;
  double timeout; /* [s] */
  int quiet;      /* no progress or closing line on stderr */
} report_opts;

enum { REP_OUTPUT, REP_GNUPLOT, REP_MAX_CASES, REP_TIMEOUT, REP_QUIET };

static const ms_cli_opt report_opts_table[] = {
    {"--output", "-o", 1, REP_OUTPUT},       {"--gnuplot", NULL, 1, REP_GNUPLOT},
    {"--max-cases", NULL, 1, REP_MAX_CASES}, {"--timeout", NULL, 1, REP_TIMEOUT},
    {"--quiet", NULL, 0, REP_QUIET},         {NULL, NULL, 0, 0}};

/* 0 ok, else the exit status (2: usage). */
static int parse_args(int argc, char **argv, report_opts *o, int *help) {
  *help = 0;
  ms_cli_args a;
  ms_cli_args_init(&a, "report", argc, argv, report_opts_table);
  for (int id; (id = ms_cli_args_next(&a)) != MS_CLI_ARG_END;) {
    switch (id) {
      case MS_CLI_ARG_HELP:
        *help = 1;
        return 0;
      case MS_CLI_ARG_ERROR:
        return 2;
      case MS_CLI_ARG_POSITIONAL:
        if (o->db) return ms_cli_usage_error("report", "one store only ('%s')", a.value);
        o->db = a.value;
        break;
      case REP_OUTPUT:
        o->out = a.value;
        break;
      case REP_GNUPLOT:
        o->gnuplot = a.value;
        break;
      case REP_QUIET:
        o->quiet = 1;
        break;
      case REP_MAX_CASES:
        if (!ms_cli_parse_long("report", a.opt, a.value, 0, 100000, &o->max_cases)) return 2;
        break;
      case REP_TIMEOUT:
        if (!ms_cli_parse_duration("report", a.opt, a.value, 1, &o->timeout)) return 2;
        break;
    }
  }
  if (!o->db || !o->out) return fprintf(stderr, "%s", usage_text), 2;
  return 0;
}

/* The plots: the script into the temporary directory, gnuplot, the SVGs read back and
 * made inline. 0 ok, else the exit status. */
static int make_plots(ms_report *r, const report_opts *o, int n, char **svgs) {
  const char *dir = getenv("TMPDIR");
  char script[MS_CLI_PATH_MAX + 32], errp[MS_CLI_PATH_MAX + 32];
  snprintf(script, sizeof script, "%s/plots.gp", dir);
  snprintf(errp, sizeof errp, "%s/gnuplot.err", dir);
  ms_report_text t;
  ms_report_text_init(&t);
  ms_error err;
  if (ms_report_script(r, dir, &t, &err) != MS_OK) {
    ms_report_text_free(&t);
    return fprintf(stderr, "mobshift report: %s\n", err.message), 1;
  }
  FILE *f = fopen(script, "w");
  int ok = f && fwrite(t.s, 1, t.len, f) == t.len;
  if (f && fclose(f) != 0) ok = 0;
  ms_report_text_free(&t);
  if (!ok) return fprintf(stderr, "mobshift report: cannot write %s\n", script), 1;
  if (!o->quiet) fprintf(stderr, "mobshift report: %d plots by %s\n", n, o->gnuplot);
  int rc = run_gnuplot(o->gnuplot, script, errp, o->timeout);
  for (int k = 0; rc == 0 && k < n; k++) {
    char path[MS_CLI_PATH_MAX + 32];
    snprintf(path, sizeof path, "%s/plot_%d.svg", dir, k);
    char *raw = read_file(path);
    if (!raw) return 1;
    ms_report_text_init(&t);
    if (ms_report_svg_inline(raw, k, &t, &err) != MS_OK) {
      fprintf(stderr, "mobshift report: %s: %s\n", path, err.message);
      rc = 1;
    }
    free(raw);
    svgs[k] = t.s; /* owned by the caller now */
    remove(path);
  }
  return rc;
}

int ms_cmd_report(int argc, char **argv) {
  report_opts o = {NULL, NULL, "gnuplot", 24, 120.0, 0};
  int help = 0, rc = parse_args(argc, argv, &o, &help);
  if (help) {
    printf(
        "%s\n"
        "Writes one self-contained HTML file (style and plots inline, no script, no\n"
        "network) from a results store of `mobshift plan run`: the cases per design and\n"
        "status; per scenario / environment / variant a table of every metric's mean over\n"
        "the done replicates, designs side by side, the best of each row highlighted;\n"
        "for recorded cases (at most --max-cases, default 24) a footprint (east/north),\n"
        "the errors against time and, for a MOB, the neighbours' relative motion; the\n"
        "failed cases with their reasons. Plots by gnuplot (--gnuplot PROG, default\n"
        "gnuplot, under a wall-clock limit --timeout, default 120 s). -o FILE (\"-\":\n"
        "standard output) is written whole or not at all. docs/report.md.\n\n"
        "options:\n"
        "  -o, --output FILE  the HTML report (required; '-': standard output)\n"
        "  --max-cases N      recorded cases plotted, at most (default 24)\n"
        "  --gnuplot PROG     gnuplot for the plots (default gnuplot)\n"
        "  --timeout T        gnuplot's wall-clock limit: seconds or 90s, 5min (default\n"
        "                     120)\n"
        "  --quiet            no progress or closing line on stderr\n"
        "  -h, --help         this help\n\n"
        "Every option also as --opt=value.\n"
        "exit status: 0 ok; 1 a bad store, a failed plot or a write error; 2 usage; 128+N\n"
        "stopped by signal N.\n",
        usage_text);
    return 0;
  }
  if (rc) return rc;
  ms_report_def def = ms_report_def_default();
  def.max_cases = (int)o.max_cases;
  ms_report *r = NULL;
  ms_error err;
  progress_ctx pc = {now_s(), 0.0, o.quiet};
  if (ms_report_load(o.db, &def, progress, &pc, &r, &err) != MS_OK)
    return fprintf(stderr, "mobshift report: %s\n", err.message), 1;
  ms_report_info info;
  ms_report_info_get(r, &info);
  ms_cli_signals_install("report", NULL);
  char **svgs = calloc((size_t)info.n_plots + 1, sizeof *svgs);
  ms_report_text html;
  ms_report_text_init(&html);
  ms_cli_out f;
  memset(&f, 0, sizeof f);
  rc = 1;
  if (!svgs) {
    fprintf(stderr, "mobshift report: out of memory\n");
    goto done;
  }
  if (info.n_plots > 0) {
    if (!ms_cli_tmpdir_make("report")) goto done;
    rc = make_plots(r, &o, info.n_plots, svgs);
    ms_cli_tmpdir_remove();
    if (rc) goto done;
    rc = 1;
  }
  if (ms_report_html(r, (const char *const *)svgs, info.n_plots, &html, &err) != MS_OK) {
    fprintf(stderr, "mobshift report: %s\n", err.message);
    goto done;
  }
  if (!ms_cli_out_open(&f, "report", o.out)) goto done;
  fwrite(html.s, 1, html.len, f.f);
  if (!ms_cli_out_ok(&f, "report") || !ms_cli_out_commit(&f, "report")) goto done;
  if (!o.quiet)
    fprintf(
        stderr,
        "mobshift report: plan %s: %ld cases (%ld done, %ld failed), %d designs, %d tables, "
        "%d plots -> %s\n",
        info.plan, info.n_cases, info.n_done, info.n_failed, info.n_designs, info.n_groups,
        info.n_plots, o.out);
  rc = 0;
done:
  ms_cli_out_discard(&f);
  for (int k = 0; svgs && k < info.n_plots; k++) free(svgs[k]);
  free(svgs);
  ms_report_text_free(&html);
  ms_report_free(r);
  return rc;
}
