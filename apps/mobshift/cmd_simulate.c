/* mobshift simulate: one MOB module in one environment, free-floating or held by a
 * spring; writes a time series and a summary of statistics. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <mobshift/mob.h>

#include "commands.h"
#include "eval/session_internal.h"

static void simulate_usage(FILE *out) {
  fprintf(out,
          "usage: mobshift simulate MODULE.yaml --env ENV.yaml [--duration D] [--dt H]\n"
          "                         [--out DIR] [--spring KX,KY,KPSI] [--seed S]\n"
          "                         [--every N] [--quiet]\n"
          "\n"
          "Simulates one MOB module (a `kind: module` file) in an environment (a\n"
          "`kind: environment` file: wind, current, waves, solitons), free-floating or\n"
          "held by a linear horizontal spring to its set-point, with the kernel's RK4 at\n"
          "the fixed step H. Wind speed with gusts and the second-order wave drift are\n"
          "sampled at each step and held over it; wave-frequency motion is superposed on\n"
          "the outputs. See docs/mob.md.\n"
          "\n"
          "options:\n"
          "  --env FILE          environment file (required)\n"
          "  --duration D        simulated time: seconds or 3h, 10min, 1h30min (default 3h);\n"
          "                      a whole number of steps H (another is refused), at most\n"
          "                      1e9 steps\n"
          "  --dt H              integration and output step [s] (default 0.5)\n"
          "  --out DIR           write DIR/timeseries.csv and DIR/summary.csv (created; a\n"
          "                      previous run's files there are removed at the start)\n"
          "  --spring KX,KY,KPSI station-keeping spring [N/m, N/m, N m/rad] to the\n"
          "                      module file's set-point (replaces the file's spring)\n"
          "  --seed S            environment seed (replaces the file's seed)\n"
          "  --every N           write every N-th step to the time series (default 1);\n"
          "                      statistics use every step\n"
          "  --quiet             no progress on stderr\n"
          "  -h, --help          this help\n"
          "\n"
          "outputs (units in every CSV header): t[s]; LF pose x[m] (north), y[m] (east),\n"
          "psi[rad]; body velocities u, v [m/s], r [rad/s] and their derivatives; held wind\n"
          "speed [m/s]; current incl. solitons [m/s] (north, east); forces in body axes\n"
          "[N, N, N m]: wind, wave drift (held, mean + slow), mean drift, soliton (extra\n"
          "current drag), station keeping (spring + constant force); zeta[m], the wave\n"
          "elevation at the wave anchor point; WF motion at the reference point (surge,\n"
          "sway, heave [m], roll, pitch, yaw [rad]); for each named point its NED position\n"
          "[m], velocity [m/s] and acceleration [m/s^2], LF + WF.\n"
          "summary.csv: output,unit,mean,std,min,max over all steps (also printed).\n"
          "\n"
          "Outputs are written as NAME.part and renamed when complete; a run that fails\n"
          "(a bad file, a write error, a full disk) leaves none of them, nor a previous\n"
          "run's. SIGINT, SIGTERM or SIGHUP stop the run at the next step boundary: stderr\n"
          "says the simulated time and steps, timeseries.csv keeps every complete row up\n"
          "to then, summary.csv is not written; a second signal exits at once, leaving no\n"
          "file.\n"
          "exit status: 0 ok; 1 bad file, failed run or write error (file:line:col: message,\n"
          "or the file named); 2 usage; 128+N stopped by signal N (SIGHUP 129, SIGINT 130,\n"
          "SIGTERM 143).\n"
          "example: mobshift simulate models/mob/module.yaml --env models/mob/env-ss5.yaml \\\n"
          "           --duration 3h --dt 0.5 --spring 1.2e6,1.7e6,1.5e10 --out out\n");
}

#define SIM_MAX_COLS (64 + 9 * MS_MOB_MAX_POINTS)

typedef struct column {
  char name[48];
  char unit[16];
  double n, mean, m2, min, max; /* running statistics (Welford) */
} column;

typedef struct table {
  int n;
  column c[SIM_MAX_COLS];
  double row[SIM_MAX_COLS];
} table;

static void col_add(table *t, const char *name, const char *unit) {
  column *c = &t->c[t->n++];
  snprintf(c->name, sizeof c->name, "%s", name);
  snprintf(c->unit, sizeof c->unit, "%s", unit);
  c->n = 0, c->mean = 0, c->m2 = 0, c->min = INFINITY, c->max = -INFINITY;
}

/* The columns are the library's (sess_cols_simulate: the Python API's), each with its
 * running statistics. */
static void build_columns(table *t, const ms_mob_module_def *md, int has_wf) {
  static sess_cols c; /* 40 KB: off the stack */
  sess_cols_simulate(&c, md, has_wf);
  t->n = 0;
  for (int i = 0; i < c.n && i < SIM_MAX_COLS; i++) col_add(t, c.name[i], c.unit[i]);
}

static void fill_row(table *t, const ms_mob_output *o) {
  double *r = t->row;
  sess_row_simulate(r, o); /* the library's row: the Python API's table is the same */
  for (int i = 0; i < t->n; i++) {
    column *c = &t->c[i];
    double x = r[i];
    c->n += 1;
    double d = x - c->mean;
    c->mean += d / c->n;
    c->m2 += d * (x - c->mean);
    if (x < c->min) c->min = x;
    if (x > c->max) c->max = x;
  }
}

static void write_header(FILE *f, const table *t) {
  for (int i = 0; i < t->n; i++)
    fprintf(f, "%s%s[%s]", i ? "," : "", t->c[i].name, t->c[i].unit);
  fputc('\n', f);
}

static void write_row(FILE *f, const table *t) {
  for (int i = 0; i < t->n; i++) fprintf(f, "%s%.10g", i ? "," : "", t->row[i]);
  fputc('\n', f);
}

static double col_std(const column *c) { return c->n > 1 ? sqrt(c->m2 / (c->n - 1)) : 0.0; }

static void write_summary(FILE *f, const table *t, int csv) {
  if (csv)
    fprintf(f, "output,unit,mean,std,min,max\n");
  else
    fprintf(f, "%-22s %-8s %13s %13s %13s %13s\n", "output", "unit", "mean", "std", "min",
            "max");
  for (int i = 1; i < t->n; i++) {
    const column *c = &t->c[i];
    if (csv)
      fprintf(f, "%s,%s,%.10g,%.10g,%.10g,%.10g\n", c->name, c->unit, c->mean, col_std(c),
              c->min, c->max);
    else
      fprintf(f, "%-22s %-8s %13.5g %13.5g %13.5g %13.5g\n", c->name, c->unit, c->mean,
              col_std(c), c->min, c->max);
  }
}

/* The outputs in --out DIR (a previous run's are removed before a new one writes). */
static const char *const sim_outputs[] = {"timeseries.csv", "summary.csv"};

enum { SIM_ENV, SIM_OUT, SIM_DURATION, SIM_DT, SIM_SPRING, SIM_SEED, SIM_EVERY, SIM_QUIET };

static const ms_cli_opt sim_opts[] = {{"--env", NULL, 1, SIM_ENV},
                                      {"--out", NULL, 1, SIM_OUT},
                                      {"--duration", NULL, 1, SIM_DURATION},
                                      {"--dt", NULL, 1, SIM_DT},
                                      {"--spring", NULL, 1, SIM_SPRING},
                                      {"--seed", NULL, 1, SIM_SEED},
                                      {"--every", NULL, 1, SIM_EVERY},
                                      {"--quiet", NULL, 0, SIM_QUIET},
                                      {NULL, NULL, 0, 0}};

/* KX,KY,KPSI: three numbers >= 0; 0 with a message. */
static int parse_spring(const char *v, double spring[3]) {
  char buf[256];
  int ok = v && strlen(v) < sizeof buf;
  if (ok) snprintf(buf, sizeof buf, "%s", v);
  char *p = buf;
  for (int k = 0; k < 3 && ok; k++) {
    char *comma = strchr(p, ',');
    if ((k < 2) != (comma != NULL)) ok = 0;
    if (comma) *comma = '\0';
    if (ok && (!ms_cli_parse_double("simulate", "--spring", p, &spring[k]) || spring[k] < 0))
      ok = 0;
    if (comma) p = comma + 1;
  }
  if (!ok)
    fprintf(stderr, "mobshift simulate: --spring needs KX,KY,KPSI (three numbers >= 0)\n");
  return ok;
}

typedef struct sim_args {
  const char *module_path, *env_path, *out_dir;
  double duration, dt, spring[3];
  int have_spring, quiet;
  long seed, every;
} sim_args;

/* One option's value into s; 0 after a message (a usage error). */
static int sim_option(sim_args *s, int id, const char *opt, const char *v) {
  switch (id) {
    case SIM_ENV:
      s->env_path = v;
      return 1;
    case SIM_OUT:
      s->out_dir = v;
      return ms_cli_out_dir_ok("simulate", opt, v);
    case SIM_DURATION:
      return ms_cli_parse_duration("simulate", opt, v, 1, &s->duration);
    case SIM_DT:
      if (!ms_cli_parse_duration("simulate", opt, v, 1, &s->dt)) return 0;
      if (s->dt > 60)
        return fprintf(stderr, "mobshift simulate: --dt must be in (0, 60] s\n"), 0;
      return 1;
    case SIM_SPRING:
      return s->have_spring = parse_spring(v, s->spring);
    case SIM_SEED:
      return ms_cli_parse_long("simulate", opt, v, 0, 2147483647L, &s->seed);
    case SIM_EVERY:
      return ms_cli_parse_long("simulate", opt, v, 1, 2147483647L, &s->every);
    case SIM_QUIET:
      s->quiet = 1;
      return 1;
  }
  return 0;
}

/* The command line into s: 0 go on, else the exit status (0 after --help, 2 usage). */
static int sim_parse(int argc, char **argv, sim_args *s, int *exit_status) {
  *s = (sim_args){.duration = 3 * 3600.0, .dt = 0.5, .seed = -1, .every = 1};
  ms_cli_args a;
  ms_cli_args_init(&a, "simulate", argc, argv, sim_opts);
  for (int id; (id = ms_cli_args_next(&a)) != MS_CLI_ARG_END;) {
    if (id == MS_CLI_ARG_HELP) return simulate_usage(stdout), *exit_status = 0, 1;
    if (id == MS_CLI_ARG_ERROR) return *exit_status = 2, 1;
    if (id == MS_CLI_ARG_POSITIONAL) {
      if (s->module_path)
        return *exit_status =
                   ms_cli_usage_error("simulate", "one module file only ('%s')", a.value),
               1;
      s->module_path = a.value;
    } else if (!sim_option(s, id, a.opt, a.value)) {
      return *exit_status = 2, 1;
    }
  }
  if (!s->module_path || !s->env_path) return simulate_usage(stderr), *exit_status = 2, 1;
  return 0;
}

int ms_cmd_simulate(int argc, char **argv) {
  sim_args s;
  int status;
  if (sim_parse(argc, argv, &s, &status)) return status;
  const char *module_path = s.module_path, *env_path = s.env_path, *out_dir = s.out_dir;
  double duration = s.duration, dt = s.dt, *spring = s.spring;
  int have_spring = s.have_spring, quiet = s.quiet;
  long seed = s.seed, every = s.every;
  long n_steps;
  if (!ms_cli_step_count("simulate", duration, dt, &n_steps)) return 2;
  ms_cli_signals_install("simulate", NULL);

  int rc = 1;
  ms_error err;
  ms_error_clear(&err);
  ms_diags diags;
  ms_diags_init(&diags, 0);
  ms_mob_module_def md = ms_mob_module_def_default();
  ms_mob_env_def ed = ms_mob_env_def_default();
  ms_mob_module *mod = NULL;
  ms_mob_env *env = NULL;
  ms_mob_system *sys = NULL;
  ms_world *w = NULL;
  ms_cli_out ts, sf;
  memset(&ts, 0, sizeof ts);
  memset(&sf, 0, sizeof sf);
  table *tab = calloc(1, sizeof *tab);
  if (!tab) {
    fprintf(stderr, "mobshift simulate: out of memory\n");
    return 1;
  }
  /* from here on the run may fail: no previous run's file stays beside what it leaves */
  if (out_dir && !ms_cli_remove_stale("simulate", out_dir, sim_outputs, 2)) goto done;
  if (ms_mob_module_read(module_path, &md, &diags, &err) != MS_OK) {
    ms_cli_print_diags(&diags, &err);
    goto done;
  }
  ms_diags_free(&diags);
  if (ms_mob_env_read(env_path, &ed, &diags, &err) != MS_OK) {
    ms_cli_print_diags(&diags, &err);
    goto done;
  }
  if (have_spring) memcpy(md.station.spring, spring, sizeof md.station.spring);
  if (seed >= 0) ed.seed = (int)seed;
  if (ms_mob_module_create(&md, &mod, &err) || ms_mob_env_create(&ed, &env, &err) ||
      ms_mob_system_create(mod, env, dt, &sys, &err)) {
    fprintf(stderr, "%s\n", err.message); /* names its file or part */
    goto done;
  }
  ms_world_def wd = ms_mob_system_world_def(sys, (uint64_t)ed.seed);
  w = ms_world_create(ms_mob_system_model(sys), &wd, &err);
  ms_cid c;
  if (!w || ms_mob_system_add_module(sys, w, &c, &err) || ms_world_settle(w) != MS_OK) {
    fprintf(stderr, "mobshift simulate: %s\n",
            w && ms_world_status(w) ? ms_world_error(w) : err.message);
    goto done;
  }
  ms_mob_output o;
  ms_mob_system_output(sys, w, c, &o);
  build_columns(tab, &md, o.has_wf);
  if (out_dir) {
    if (!ms_cli_make_dir("simulate", out_dir) ||
        !ms_cli_out_open_in(&ts, "simulate", out_dir, "timeseries.csv"))
      goto done;
    write_header(ts.f, tab);
  }
  fill_row(tab, &o);
  if (ts.f) write_row(ts.f, tab);
  double cpu0 = ms_cli_cpu_now();
  int last_pct = 0;
  for (long k = 1; k <= n_steps; k++) {
    if (!ms_cli_out_ok(&ts, "simulate")) goto done;
    if (ms_cli_signal()) { /* at a step boundary: the complete rows kept, no summary */
      rc = ms_cli_stopped("simulate", ms_world_time(w), k - 1, n_steps);
      if (ms_cli_out_commit(&ts, "simulate") && out_dir)
        fprintf(stderr,
                "mobshift simulate: %s/timeseries.csv holds the run up to then; no "
                "summary.csv\n",
                out_dir);
      goto done;
    }
    if (ms_world_step(w) != MS_OK) {
      fprintf(stderr, "mobshift simulate: %s\n", ms_world_error(w));
      goto done;
    }
    if (ms_mob_system_output(sys, w, c, &o) != MS_OK) {
      fprintf(stderr, "mobshift simulate: non-finite output at t=%g s\n", ms_world_time(w));
      goto done;
    }
    fill_row(tab, &o);
    if (ts.f && k % every == 0) write_row(ts.f, tab);
    int pct = (int)(100 * k / n_steps);
    if (!quiet && pct / 10 > last_pct / 10) {
      fprintf(stderr, "simulate: %3d%%  t = %.0f s\n", pct, ms_world_time(w));
      last_pct = pct;
    }
  }
  double cpu = ms_cli_cpu_now() - cpu0;
  if (ts.f) {
    if (!ms_cli_out_commit(&ts, "simulate") ||
        !ms_cli_out_open_in(&sf, "simulate", out_dir, "summary.csv"))
      goto done;
    write_summary(sf.f, tab, 1);
    if (!ms_cli_out_commit(&sf, "simulate")) goto done;
  }
  printf(
      "%s in %s: %.0f s simulated, dt %g s, %ld steps, seed %d%s\n", md.name, ed.name,
      ms_world_time(w), dt, n_steps, ed.seed,
      md.station.spring[0] > 0 || md.station.spring[1] > 0 ? ", spring on" : ", free-floating");
  write_summary(stdout, tab, 0);
  /* the summary before the timing line when both go to one terminal */
  if (!ms_cli_stdout_close("simulate")) goto done;
  if (!quiet)
    fprintf(stderr, "simulate: %.3f s CPU, %.3g x real time\n", cpu,
            cpu > 0 ? ms_world_time(w) / cpu : INFINITY);
  rc = 0;
done:
  ms_cli_out_discard(&ts);
  ms_cli_out_discard(&sf);
  ms_world_free(w);
  ms_mob_system_free(sys);
  ms_mob_env_free(env);
  ms_mob_module_free(mod);
  ms_diags_free(&diags);
  free(tab);
  return rc;
}
