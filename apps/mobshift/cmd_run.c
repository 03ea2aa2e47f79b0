/* mobshift run: one module on DP (its DP system: thrusters, power, sensors, observer,
 * allocation, controller) in an environment under a scenario of commands and failures;
 * writes a time series, the transition log and a station-keeping summary. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <mobshift/dp.h>
#include <mobshift/eval.h>
#include <mobshift/shift_dp.h>

#include "commands.h"
#include "run_internal.h"
#include "eval/session_internal.h"

static void run_usage(FILE *out) {
  fprintf(
      out,
      "usage: mobshift run MODULE.yaml --env ENV.yaml [--scenario SCEN.yaml] [--dp DP.yaml]\n"
      "                    [--duration D] [--dt H] [--warmup W] [--out DIR] [--seed S]\n"
      "                    [--every N] [--quiet]\n"
      "       mobshift run MOB.yaml --env ENV.yaml [--scenario SCEN.yaml]\n"
      "                    [--supervisor SUP.hs] [the same options]\n"
      "\n"
      "Puts one MOB module on dynamic positioning: its DP system (the module file's `dp`\n"
      "key, a `kind: dp_system` file: thrusters, switchboards, position references,\n"
      "gyros, wind sensors, voting, observer, thrust allocation, controller) keeps it on\n"
      "station in the environment (wind, current, waves, solitons) while the scenario\n"
      "(a `kind: scenario` file: load ramp-up, set points, manoeuvres, modes, device\n"
      "failures by name) runs. One control step per integration step H. See docs/dp.md.\n"
      "A MOB file (`kind: mob`) runs its modules, each on its DP system, end to end with\n"
      "drawbridges, connectors and relative sensors between them under a supervisor\n"
      "(the default, or --supervisor: a SHIFT file replacing the MOB file's); it writes\n"
      "DIR/module_NAME.csv per module, DIR/bridge_K.csv per joint, the transition log\n"
      "and a summary per module, per bridge and for the MOB. See docs/mob-base.md.\n"
      "\n");
  fprintf(
      out,
      "options:\n"
      "  --env FILE       environment file (required)\n"
      "  --scenario FILE  scenario file (default: station keeping at the origin, heading\n"
      "                   0, loads ramped up over 5 min, no failures)\n"
      "  --dp FILE        DP system file (replaces the module file's `dp`)\n"
      "  --duration D     simulated time: seconds or 3h, 10min, 1h30min (default 3h);\n"
      "                   a whole number of steps H (another is refused: the run would\n"
      "                   end past it), at most 1e9 steps\n"
      "  --dt H           integration and control step [s] (default 0.5)\n"
      "  --warmup W       start-up excluded from every statistic (default 10min); must\n"
      "                   be shorter than the duration\n"
      "  --out DIR        write DIR/timeseries.csv, DIR/transitions.jsonl and\n"
      "                   DIR/summary.csv (DIR is created; a previous run's files\n"
      "                   there are removed when the run starts)\n"
      "  --seed S         seed of every random stream: waves, gusts, sensors (replaces\n"
      "                   the environment file's seed)\n"
      "  --every N        write every N-th step to the time series (default 1); the\n"
      "                   statistics use every step\n"
      "  --supervisor F   MOB runs: a SHIFT file holding the supervisor (replaces the\n"
      "                   MOB file's; docs/mob-supervisor.md)\n"
      "  --quiet          no progress on stderr\n"
      "  -h, --help       this help\n"
      "\n"
      "timeseries.csv (units in every header): t[s]; the true LF pose x, y [m], psi [rad]\n"
      "and velocities; the reference; the observer's estimate and bias; the position\n"
      "error (true LF minus reference) north, east, radial [m] and heading error [rad];\n"
      "forces in body axes [N, N, N m]: commanded, allocated, delivered by the\n"
      "thrusters, wind, wave drift, current and damping, soliton, the inertial terms\n"
      "(X/Y/N_coriolis: with them the loads sum to M nu'), the external force\n"
      "(X/Y/N_ext: a MOB's connectors; 0 alone); env_scale (the ramp);\n"
      "per thruster its thrust, azimuth, command, power and mode; per bus its load,\n"
      "available power and mode; per position reference its measurement, mode and\n"
      "voting status; the controller mode, dead reckoning, thrust utilisation, total\n"
      "power; the named points' NED positions (LF + WF). Mode codes: docs/dp.md.\n"
      "transitions.jsonl: every mode change (a failure, repair, controller mode, bus\n"
      "blackout), one JSON object a line:\n"
      "{\"t\":3600,\"type\":\"Thruster\",\"id\":0,\"name\":\"fp1\",\"from\":...,\"to\":...}.\n"
      "summary.csv: metric,unit,value,note - after the warm-up: RMS, 95th percentile and\n"
      "maximum of the radial position and heading errors (samples in transit mode left\n"
      "out), thrust utilisation, power, bus load; after each failure (note: what failed):\n"
      "peak error and time to recover; the drive-off.\n"
      "\n");
  fprintf(out,
          "Outputs are written as NAME.part and renamed when complete; a run that fails\n"
          "(a bad file, a write error, a full disk) leaves none of them, nor a previous\n"
          "run's. SIGINT, SIGTERM or SIGHUP stop the run at the next step boundary: stderr\n"
          "says the simulated time and steps, timeseries.csv and transitions.jsonl keep\n"
          "every complete record up to then, summary.csv is not written; a second signal\n"
          "exits at once, leaving no file.\n"
          "exit status: 0 ok; 1 bad file, failed run or write error (file:line:col: message,\n"
          "or the file named); 2 usage; 128+N stopped by signal N (SIGHUP 129, SIGINT 130,\n"
          "SIGTERM 143).\n"
          "example: mobshift run models/mob/module.yaml --env models/mob/env-ss5.yaml \\\n"
          "           --scenario models/mob/scenario-thruster-failure.yaml --out out\n");
}

/* ------------------------------------------------------------------ table -- */

void run_col(table *t, const char *name, const char *unit) {
  if (t->n < RUN_MAX_COLS) snprintf(t->name[t->n++], sizeof t->name[0], "%s[%s]", name, unit);
}

void run_col3(table *t, const char *a, const char *b, const char *c, const char *suffix,
              const char *u01, const char *u2) {
  char s[64];
  snprintf(s, sizeof s, "%s%s", a, suffix), run_col(t, s, u01);
  snprintf(s, sizeof s, "%s%s", b, suffix), run_col(t, s, u01);
  snprintf(s, sizeof s, "%s%s", c, suffix), run_col(t, s, u2);
}

/* The columns are the library's (sess_cols_dp, what the Python API's tables name), headed
 * NAME[UNIT]. */
void run_build_columns(table *t, const ms_dp_def *dp, const ms_mob_module_def *md) {
  static sess_cols c; /* 40 KB: off the stack; the CLI builds one table at a time */
  sess_cols_dp(&c, dp, md);
  t->n = 0;
  for (int i = 0; i < c.n; i++) run_col(t, c.name[i], c.unit[i]);
}

/* The row is the library's (session_internal.h: the Python API writes the same
 * columns), so the CLI's CSV and the Python tables cannot drift apart. */
void run_fill_row(table *t, const ms_dp_output *o) { sess_row_dp(t->row, o); }

/* ---------------------------------------------------------------- output files -- */

/* The outputs of a run in --out DIR; a previous run's are removed before a new run
 * writes, so none is left beside a failed or interrupted run's. */
static const char *const run_outputs[] = {"timeseries.csv", "transitions.jsonl", "summary.csv"};

void run_write_header(FILE *f, const table *t) {
  for (int i = 0; i < t->n; i++) fprintf(f, "%s%s", i ? "," : "", t->name[i]);
  fputc('\n', f);
}

void run_write_row(FILE *f, const table *t) {
  for (int i = 0; i < t->n; i++) fprintf(f, "%s%.10g", i ? "," : "", t->row[i]);
  fputc('\n', f);
}

/* ---------------------------------------------------------------- summary -- */

int run_summary_metrics(const ms_dp_summary *s, metric *m, int cap) {
  /* the figures are the evaluation library's (the same names in a plan's store); the
   * CLI adds the warm-up row and each event's description as its note */
  static ms_eval_result res;
  res.n_metrics = 0;
  ms_eval_summary_metrics(s, NULL, &res);
  int n = 0;
  if (n < cap) {
    snprintf(m[n].name, sizeof m[n].name, "warmup");
    m[n].unit = "s", m[n].value = s->warmup, m[n].note[0] = '\0', n++;
  }
  for (int i = 0; i < res.n_metrics && n < cap; i++, n++) {
    const ms_eval_metric *x = &res.metrics[i];
    snprintf(m[n].name, sizeof m[n].name, "%s", x->name);
    snprintf(m[n].unit_buf, sizeof m[n].unit_buf, "%s", x->unit);
    m[n].unit = m[n].unit_buf, m[n].value = x->value, m[n].note[0] = '\0';
    for (int k = 0; k < s->n_events; k++) {
      char ev[32];
      snprintf(ev, sizeof ev, "event_%d_time", k + 1);
      if (!strcmp(x->name, ev)) snprintf(m[n].note, sizeof m[n].note, "%s", s->events[k].what);
    }
  }
  return n;
}

typedef struct run run;

/* ---------------------------------------------------------------- command -- */

enum {
  RUN_ENV,
  RUN_SCENARIO,
  RUN_DP,
  RUN_OUT,
  RUN_DURATION,
  RUN_DT,
  RUN_WARMUP,
  RUN_SEED,
  RUN_EVERY,
  RUN_SUPERVISOR,
  RUN_QUIET
};

static const ms_cli_opt run_opts_table[] = {{"--env", NULL, 1, RUN_ENV},
                                            {"--scenario", NULL, 1, RUN_SCENARIO},
                                            {"--dp", NULL, 1, RUN_DP},
                                            {"--out", NULL, 1, RUN_OUT},
                                            {"--duration", NULL, 1, RUN_DURATION},
                                            {"--dt", NULL, 1, RUN_DT},
                                            {"--warmup", NULL, 1, RUN_WARMUP},
                                            {"--seed", NULL, 1, RUN_SEED},
                                            {"--every", NULL, 1, RUN_EVERY},
                                            {"--supervisor", NULL, 1, RUN_SUPERVISOR},
                                            {"--quiet", NULL, 0, RUN_QUIET},
                                            {NULL, NULL, 0, 0}};

/* One option's value into o; 0 after a message (a usage error). */
static int run_option(run_opts *o, int id, const char *opt, const char *v) {
  switch (id) {
    case RUN_ENV:
      o->env = v;
      return 1;
    case RUN_SCENARIO:
      o->scenario = v;
      return 1;
    case RUN_DP:
      o->dp = v;
      return 1;
    case RUN_OUT:
      o->out = v;
      return ms_cli_out_dir_ok("run", opt, v);
    case RUN_SUPERVISOR:
      o->supervisor = v;
      return 1;
    case RUN_DURATION:
      return ms_cli_parse_duration("run", opt, v, 1, &o->duration);
    case RUN_DT:
      if (!ms_cli_parse_duration("run", opt, v, 1, &o->dt)) return 0;
      if (o->dt > 60) return fprintf(stderr, "mobshift run: --dt must be in (0, 60] s\n"), 0;
      return 1;
    case RUN_WARMUP:
      o->warmup_given = 1;
      return ms_cli_parse_duration("run", opt, v, 0, &o->warmup);
    case RUN_SEED:
      return ms_cli_parse_long("run", opt, v, 0, 2147483647L, &o->seed);
    case RUN_EVERY:
      return ms_cli_parse_long("run", opt, v, 1, 2147483647L, &o->every);
    case RUN_QUIET:
      o->quiet = 1;
      return 1;
  }
  return 0;
}

int run_parse_args(int argc, char **argv, run_opts *o) {
  memset(o, 0, sizeof *o);
  o->duration = 3 * 3600.0, o->dt = 0.5, o->warmup = 600.0, o->seed = -1, o->every = 1;
  ms_cli_args a;
  ms_cli_args_init(&a, "run", argc, argv, run_opts_table);
  for (int id; (id = ms_cli_args_next(&a)) != MS_CLI_ARG_END;) {
    if (id == MS_CLI_ARG_HELP) return run_usage(stdout), 0;
    if (id == MS_CLI_ARG_ERROR) return 2;
    if (id == MS_CLI_ARG_POSITIONAL) {
      if (o->module) return ms_cli_usage_error("run", "one module file only ('%s')", a.value);
      o->module = a.value;
    } else if (!run_option(o, id, a.opt, a.value)) {
      return 2;
    }
  }
  if (!o->module || !o->env) {
    run_usage(stderr);
    return 2;
  }
  if (!ms_cli_step_count("run", o->duration, o->dt, &o->n_steps)) return 2;
  return -1; /* go on */
}

/* Everything a run holds, freed in one place. */
struct run {
  ms_mob_module_def md;
  ms_mob_env_def ed;
  ms_dp_def *dp;
  ms_scenario_def *scen;
  ms_mob_module *mod;
  ms_mob_env *env;
  ms_dp_system *sys;
  ms_world *w;
  ms_dp_metrics *metrics;
  table *tab;
  ms_cli_out ts, tr;
  sess_log log; /* the transition log's writer (the library's: the Python API's too) */
};

static void run_free(run *r) {
  ms_cli_out_discard(&r->ts);
  ms_cli_out_discard(&r->tr);
  ms_world_free(r->w);
  ms_dp_system_free(r->sys);
  ms_mob_env_free(r->env);
  ms_mob_module_free(r->mod);
  ms_dp_metrics_free(r->metrics);
  free(r->dp);
  free(r->scen);
  free(r->tab);
}

/* Reads the four files; 0 with the messages printed on any error. */
static int read_inputs(const run_opts *o, run *r) {
  ms_error err;
  ms_diags diags;
  ms_diags_init(&diags, 0);
  int ok = 0;
  r->md = ms_mob_module_def_default();
  r->ed = ms_mob_env_def_default();
  *r->dp = ms_dp_def_default();
  *r->scen = ms_scenario_def_default();
  if (ms_mob_module_read(o->module, &r->md, &diags, &err) != MS_OK) goto done;
  const char *dp_path = o->dp ? o->dp : r->md.dp;
  if (!dp_path[0]) {
    fprintf(stderr, "%s: no `dp` key: the module has no DP system (give --dp FILE)\n",
            o->module);
    ms_diags_free(&diags);
    return 0;
  }
  ms_diags_free(&diags);
  if (ms_dp_read(dp_path, r->dp, &diags, &err) != MS_OK) goto done;
  ms_diags_free(&diags);
  if (ms_mob_env_read(o->env, &r->ed, &diags, &err) != MS_OK) goto done;
  ms_diags_free(&diags);
  if (o->scenario && ms_scenario_read(o->scenario, r->scen, &diags, &err) != MS_OK) goto done;
  ok = 1;
done:
  if (!ok) ms_cli_print_diags(&diags, &err);
  ms_diags_free(&diags);
  return ok;
}

void run_mark_events(const ms_scenario_def *sc, const ms_dp_def *dp, double t_end,
                     ms_dp_metrics *m, const char *module) {
  if (ms_eval_mark_events(sc, dp, t_end, m, module) != MS_OK)
    fprintf(stderr, "mobshift run: only the first %d failures get statistics of their own\n",
            MS_DP_MAX_EVENTS);
}

/* A CSV field: quoted when not empty, inner quotes doubled. */
void run_csv_field(FILE *f, const char *s) {
  if (!*s) return;
  fputc('"', f);
  for (; *s; s++) {
    if (*s == '"') fputc('"', f);
    fputc(*s, f);
  }
  fputc('"', f);
}

static int write_summary(const run_opts *o, const run *r, const ms_dp_summary *s) {
  metric m[16 + 3 * MS_DP_MAX_EVENTS];
  int n = run_summary_metrics(s, m, (int)(sizeof m / sizeof m[0]));
  printf("%s on DP in %s, scenario '%s': %.0f s simulated, dt %g s, seed %d\n", r->md.name,
         r->ed.name, r->scen->name, ms_world_time(r->w), o->dt, r->ed.seed);
  printf("statistics after a warm-up of %.0f s (excluded):\n", s->warmup);
  if (s->transit_samples > 0)
    printf(
        "position and heading errors without the %ld samples in transit mode (no station "
        "keeping)\n",
        s->transit_samples);
  for (int i = 0; i < n; i++) {
    printf("  %-26s %-4s %12.5g", m[i].name, m[i].unit, m[i].value);
    printf(m[i].note[0] ? "  %s\n" : "\n", m[i].note);
  }
  if (!o->out) return 1;
  ms_cli_out f;
  if (!ms_cli_out_open_in(&f, "run", o->out, "summary.csv")) return 0;
  fprintf(f.f, "metric,unit,value,note\n");
  for (int i = 0; i < n; i++) {
    fprintf(f.f, "%s,%s,%.10g,", m[i].name, m[i].unit, m[i].value);
    run_csv_field(f.f, m[i].note);
    fputc('\n', f.f);
  }
  return ms_cli_out_commit(&f, "run");
}

/* The time loop: step, output, statistics, time series; progress every 10 %. A signal
 * stops it at a step boundary (128 + N), a write error at once (1). */
static int simulate(const run_opts *o, run *r, ms_dp_handles *h) {
  long n_steps = o->n_steps;
  ms_dp_output out;
  int last_pct = 0;
  double cpu0 = ms_cli_cpu_now();
  for (long k = 0; k <= n_steps; k++) {
    if (k > 0 && ms_world_step(r->w) != MS_OK) {
      fprintf(stderr, "mobshift run: at t=%.1f s: %s\n", ms_world_time(r->w),
              ms_world_error(r->w));
      return 1;
    }
    if (ms_dp_system_output(r->sys, r->w, h, &out) != MS_OK) {
      fprintf(stderr, "mobshift run: non-finite output at t=%g s\n", ms_world_time(r->w));
      return 1;
    }
    if (ms_dp_metrics_add(r->metrics, &out) != MS_OK) {
      fprintf(stderr, "mobshift run: out of memory for the statistics at t=%.1f s\n",
              ms_world_time(r->w));
      return 1;
    }
    if (r->ts.f && k % o->every == 0) {
      run_fill_row(r->tab, &out);
      run_write_row(r->ts.f, r->tab);
    }
    if (!ms_cli_out_ok(&r->ts, "run") || !ms_cli_out_ok(&r->tr, "run")) return 1;
    if (ms_cli_signal()) return ms_cli_stopped("run", ms_world_time(r->w), k, n_steps);
    if (!o->quiet) run_progress(k, n_steps, ms_world_time(r->w), NULL, &last_pct);
  }
  if (!o->quiet) run_cpu_line(cpu0, ms_world_time(r->w));
  return 0;
}

void run_progress(long k, long n_steps, double t, const char *what, int *last_pct) {
  int pct = (int)(100 * k / (n_steps ? n_steps : 1));
  if (pct / 10 <= *last_pct / 10) return;
  fprintf(stderr, "run: %3d%%  t = %.0f s%s%s\n", pct, t, what ? "  " : "", what ? what : "");
  *last_pct = pct;
}

void run_cpu_line(double cpu0, double t) {
  double cpu = ms_cli_cpu_now() - cpu0;
  fprintf(stderr, "run: %.3f s CPU, %.3g x real time\n", cpu, cpu > 0 ? t / cpu : INFINITY);
}

int ms_cmd_run(int argc, char **argv) {
  run_opts o;
  int rc = run_parse_args(argc, argv, &o);
  if (rc >= 0) return rc;
  char kind[32];
  ms_yaml_file_kind(o.module, kind, sizeof kind);
  if (!strcmp(kind, "mob")) return run_mob(&o);
  if (o.supervisor) {
    fprintf(stderr, "mobshift run: --supervisor: %s is not a MOB file (kind: mob)\n", o.module);
    return 2;
  }
  ms_cli_signals_install("run", ms_dp_plugin_running);
  run r;
  memset(&r, 0, sizeof r);
  r.dp = malloc(sizeof *r.dp);
  r.scen = malloc(sizeof *r.scen);
  r.tab = calloc(1, sizeof *r.tab);
  rc = 1;
  ms_error err;
  /* from here on the run may fail: no previous run's file stays beside what it leaves */
  if (o.out && !ms_cli_remove_stale("run", o.out, run_outputs, 3)) goto done;
  if (!r.dp || !r.scen || !r.tab) {
    fprintf(stderr, "mobshift run: out of memory\n");
    goto done;
  }
  if (!read_inputs(&o, &r)) goto done;
  if (o.seed >= 0) r.ed.seed = (int)o.seed;
  ms_dp_metrics_def mdef = ms_dp_metrics_def_default();
  mdef.warmup = o.warmup;
  if (ms_mob_module_create(&r.md, &r.mod, &err) || ms_mob_env_create(&r.ed, &r.env, &err) ||
      ms_shift_dp_system_create(r.mod, r.env, r.dp, r.scen, o.dt, &r.sys, &err) ||
      ms_dp_metrics_create(&mdef, &r.metrics, &err)) {
    fprintf(stderr, "%s\n", err.message);
    goto done;
  }
  /* a warm-up as long as the run would count no sample: a summary of zeros that looks
   * perfect (checked after the files, whose errors come first) */
  if (!(o.warmup < o.duration)) {
    fprintf(stderr,
            "mobshift run: the warm-up (%g s%s) is not shorter than --duration (%g s): no "
            "sample would be counted (give a shorter --warmup, 0 counts every step)\n",
            o.warmup, o.warmup_given ? "" : ", the default", o.duration);
    rc = 2;
    goto done;
  }
  run_mark_events(r.scen, r.dp, (double)o.n_steps * o.dt, r.metrics, NULL);
  ms_world_def wd = ms_dp_system_world_def(r.sys, (uint64_t)r.ed.seed);
  r.w = ms_world_create(ms_dp_system_model(r.sys), &wd, &err);
  ms_dp_handles h;
  if (!r.w) {
    fprintf(stderr, "mobshift run: %s\n", err.message);
    goto done;
  }
  if (ms_dp_system_add(r.sys, r.w, &h, &err) != MS_OK) {
    fprintf(stderr, "mobshift run: %s\n", err.message);
    goto done;
  }
  if (o.out) {
    if (!ms_cli_make_dir("run", o.out) ||
        !ms_cli_out_open_in(&r.ts, "run", o.out, "timeseries.csv") ||
        !ms_cli_out_open_in(&r.tr, "run", o.out, "transitions.jsonl"))
      goto done;
    run_build_columns(r.tab, r.dp, &r.md);
    run_write_header(r.ts.f, r.tab);
    r.log = (sess_log){r.tr.f, r.dp, NULL};
    ms_hooks hooks = {.after_transition = sess_log_mode_change, .user = &r.log};
    ms_world_set_hooks(r.w, &hooks);
  }
  if (ms_world_settle(r.w) != MS_OK) {
    fprintf(stderr, "mobshift run: at t=0: %s\n", ms_world_error(r.w));
    goto done;
  }
  rc = simulate(&o, &r, &h);
  ms_world_set_hooks(r.w, NULL);
  if (rc > 128) { /* interrupted: the complete records are kept, no summary */
    if (ms_cli_out_commit(&r.ts, "run") && ms_cli_out_commit(&r.tr, "run") && o.out)
      fprintf(stderr,
              "mobshift run: %s/timeseries.csv and transitions.jsonl hold the run up to "
              "then; no summary.csv\n",
              o.out);
    goto done;
  }
  if (rc != 0) goto done;
  rc = 1;
  if (!ms_cli_out_commit(&r.ts, "run") || !ms_cli_out_commit(&r.tr, "run")) goto done;
  ms_dp_summary sum;
  ms_dp_metrics_summary(r.metrics, &sum);
  if (!write_summary(&o, &r, &sum) || !ms_cli_stdout_close("run")) goto done;
  rc = 0;
done:
  run_free(&r);
  return rc;
}
