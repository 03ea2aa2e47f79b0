/* The runs of the binding API (session.h): `mobshift simulate` and `mobshift run` (one
 * module on DP, or a MOB) with their tables, summaries, transition logs and standard
 * output. The CLI's loops live in apps/mobshift/cmd_simulate.c, cmd_run.c and
 * cmd_run_mob.c, out of the library's reach: the same calls in the same order are made
 * here, so the results are the same bits (tests/python/test_cli_equal.py). */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <mobshift/eval.h>

#include "session_internal.h"

static double cpu_now(void) { return (double)clock() / CLOCKS_PER_SEC; }

static ms_session_result *result_new(void) {
  ms_session_result *r = calloc(1, sizeof *r);
  return r;
}

/* Rows a table keeps of steps 0..n at every: step 0 and each multiple of every. */
static long kept_rows(long n_steps, long every) { return n_steps / every + 1; }

/* Hands the texts over; MS_ERR_NOMEM when one could not be made. */
static ms_status finish_texts(ms_session_result *r, sess_text *report, sess_text *log,
                              ms_session_error *err) {
  r->report = sess_text_take(report);
  r->transitions = log ? sess_text_take(log) : calloc(1, 1);
  if (!r->report || !r->transitions)
    return sess_error_set(err, MS_ERR_NOMEM, NULL, "out of memory");
  return MS_OK;
}

/* ---------------------------------------------------------------- simulate -- */

/* Running statistics of one column (Welford), as cmd_simulate.c keeps them. */
typedef struct welford {
  double n, mean, m2, min, max;
} welford;

static void welford_add(welford *c, int n, const double *row) {
  for (int i = 0; i < n; i++) {
    double x = row[i];
    c[i].n += 1;
    double d = x - c[i].mean;
    c[i].mean += d / c[i].n;
    c[i].m2 += d * (x - c[i].mean);
    if (x < c[i].min) c[i].min = x;
    if (x > c[i].max) c[i].max = x;
  }
}

static double welford_std(const welford *c) {
  return c->n > 1 ? sqrt(c->m2 / (c->n - 1)) : 0.0;
}

/* The summary rows (every output but t) and what `simulate` prints. */
static ms_status simulate_summary(ms_session_result *r, const ms_session_world *s,
                                  const sess_cols *cols, const welford *st, FILE *out) {
  r->n_fields = 4;
  r->fields[0] = "mean", r->fields[1] = "std", r->fields[2] = "min", r->fields[3] = "max";
  const ms_mob_module_def *md = &s->md;
  fprintf(out, "%s in %s: %.0f s simulated, dt %g s, %ld steps, seed %d%s\n", md->name,
          s->ed.name, r->time, s->dt, r->steps, s->ed.seed,
          md->station.spring[0] > 0 || md->station.spring[1] > 0 ? ", spring on"
                                                                 : ", free-floating");
  fprintf(out, "%-22s %-8s %13s %13s %13s %13s\n", "output", "unit", "mean", "std", "min",
          "max");
  for (int i = 1; i < cols->n; i++) {
    const double v[4] = {st[i].mean, welford_std(&st[i]), st[i].min, st[i].max};
    fprintf(out, "%-22s %-8s %13.5g %13.5g %13.5g %13.5g\n", cols->name[i], cols->unit[i], v[0],
            v[1], v[2], v[3]);
    if (sess_result_summary(r, cols->name[i], cols->unit[i], NULL, v) != MS_OK)
      return MS_ERR_NOMEM;
  }
  return MS_OK;
}

/* The time loop of `simulate`: row 0 at t = 0, then one per step; rows kept at every. */
static ms_status simulate_loop(ms_session_world *s, sess_table *t, welford *st, long n_steps,
                               long every, ms_session_error *err) {
  double row[SESS_MAX_COLS];
  ms_mob_output o;
  int n = t->cols->n;
  for (long k = 0; k <= n_steps; k++) {
    if (k > 0 && ms_world_step(s->w) != MS_OK)
      return sess_error_set(err, ms_world_status(s->w), NULL, "%s", ms_world_error(s->w));
    if (ms_mob_system_output(s->sim, s->w, s->module, &o) != MS_OK)
      return sess_error_set(err, MS_ERR_NONFINITE, NULL, "non-finite output at t=%g s",
                            ms_world_time(s->w));
    sess_row_simulate(row, &o);
    welford_add(st, n, row);
    if (k % every == 0) sess_table_append(t, row);
  }
  return MS_OK;
}

ms_status ms_session_simulate(const ms_session_file *module, const ms_session_file *env,
                              double duration, double dt, long seed, long every,
                              const double *spring, ms_session_result **out,
                              ms_session_error *err) {
  sess_error_clear(err);
  *out = NULL;
  long n_steps;
  ms_status st;
  if ((st = sess_check_args(dt, seed, every, err)) ||
      (st = sess_step_count(duration, dt, &n_steps, err)))
    return st;
  ms_session_world *s = NULL;
  if ((st = sess_world_simulate(module, env, dt, seed, spring, &s, err))) return st;
  ms_session_result *r = result_new();
  sess_cols *cols = malloc(sizeof *cols);
  welford *stats = calloc(SESS_MAX_COLS, sizeof *stats);
  sess_table *t = NULL;
  sess_text report = {0};
  if (r && cols && stats) {
    ms_mob_output o;
    ms_mob_system_output(s->sim, s->w, s->module, &o);
    sess_cols_simulate(cols, &s->md, o.has_wf);
    t = sess_result_table(r, "timeseries", cols, kept_rows(n_steps, every));
    cols = NULL; /* the table's now, or freed */
  }
  if (!t || !sess_text_open(&report)) {
    st = sess_error_set(err, MS_ERR_NOMEM, NULL, "out of memory");
    goto done;
  }
  for (int i = 0; i < SESS_MAX_COLS; i++) stats[i].min = INFINITY, stats[i].max = -INFINITY;
  double cpu0 = cpu_now();
  if ((st = simulate_loop(s, t, stats, n_steps, every, err))) goto done;
  r->cpu = cpu_now() - cpu0;
  r->time = ms_world_time(s->w), r->steps = n_steps, r->seed = s->ed.seed;
  if (simulate_summary(r, s, t->cols, stats, report.f) != MS_OK) {
    st = sess_error_set(err, MS_ERR_NOMEM, NULL, "out of memory");
    goto done;
  }
  st = finish_texts(r, &report, NULL, err);
done:
  sess_text_discard(&report);
  free(cols), free(stats);
  ms_session_world_free(s);
  if (st != MS_OK) ms_session_result_free(r), r = NULL;
  *out = r;
  return st;
}

/* ----------------------------------------------------------- transition log -- */

/* A JSON string, as the CLI writes it: quotes, backslashes, control characters escaped. */
static void json_string(FILE *f, const char *s) {
  fputc('"', f);
  for (; *s; s++) {
    unsigned char c = (unsigned char)*s;
    if (c == '"' || c == '\\')
      fprintf(f, "\\%c", c);
    else if (c < 0x20)
      fprintf(f, "\\u%04x", c);
    else
      fputc(c, f);
  }
  fputc('"', f);
}

/* The DP file's name of a device by type and index in its list (cmd_run.c). */
static const char *device_name(const ms_dp_def *dp, const char *type, long i) {
  if (i < 0) return NULL;
  if (!strcmp(type, "Thruster")) return i < dp->n_thrusters ? dp->thrusters[i].name : NULL;
  if (!strcmp(type, "Bus")) return i < dp->n_buses ? dp->buses[i].name : NULL;
  if (!strcmp(type, "PosRef")) return i < dp->n_posrefs ? dp->posrefs[i].name : NULL;
  if (!strcmp(type, "Gyro")) return i < dp->n_gyros ? dp->gyros[i].name : NULL;
  if (!strcmp(type, "WindSensor"))
    return i < dp->n_wind_sensors ? dp->wind_sensors[i].name : NULL;
  return NULL;
}

/* A MOB's name of a component: MODULE.DEVICE, MODULE, bridge_K, connector_K, relpos_K
 * (cmd_run_mob.c: each module's devices are made module after module). */
static void mob_name(const sess_log *lg, const char *type, long serial, char *name, size_t n) {
  static const struct {
    const char *type;
    int per_module; /* 0: one per module; else the index of the DP file's count */
  } devices[] = {{"Thruster", 1}, {"Bus", 2},        {"PosRef", 3},
                 {"Gyro", 4},     {"WindSensor", 5}, {"Module", 0},
                 {"Platform", 0}, {"Controller", 0}, {"DeviceControl", 0}};
  const ms_dp_def *dp = lg->dp;
  const int counts[6] = {1,           dp->n_thrusters,   dp->n_buses, dp->n_posrefs,
                         dp->n_gyros, dp->n_wind_sensors};
  name[0] = '\0';
  for (size_t i = 0; i < sizeof devices / sizeof devices[0]; i++) {
    if (strcmp(type, devices[i].type)) continue;
    long per = counts[devices[i].per_module];
    if (per <= 0 || serial < 0) break;
    long m = serial / per, idx = serial % per;
    if (m >= lg->mb->n_modules) break;
    const char *dev = devices[i].per_module ? device_name(dp, type, idx) : NULL;
    snprintf(name, n, "%s%s%s", lg->mb->modules[m].name, dev ? "." : "", dev ? dev : "");
  }
  if (!strcmp(type, "Bridge") || !strcmp(type, "Connector") || !strcmp(type, "RelSensor"))
    snprintf(name, n, "%s_%ld",
             !strcmp(type, "Bridge")      ? "bridge"
             : !strcmp(type, "Connector") ? "connector"
                                          : "relpos",
             serial + 1);
}

/* Every change of mode, one JSON line as transitions.jsonl holds it; self-loops left out. */
int sess_log_mode_change(ms_world *w, const ms_transition_info *info, void *user) {
  const sess_log *lg = user;
  FILE *f = lg->f;
  (void)w;
  if (info->from_mode == info->to_mode) return 0;
  const char *from = ms_type_mode_name(info->type, info->from_mode);
  const char *to =
      info->to_mode == MS_MODE_EXIT ? "exit" : ms_type_mode_name(info->type, info->to_mode);
  const char *type = ms_type_name(info->type);
  if (!lg->mb) { /* one module: cmd_run.c's format */
    const char *name = device_name(lg->dp, type, info->serial);
    fprintf(f, "{\"t\":%.17g,\"type\":\"%s\",\"id\":%ld", info->t, type, info->serial);
    if (name) fputs(",\"name\":", f), json_string(f, name);
    fprintf(f, ",\"from\":\"%s\",\"to\":\"%s\"}\n", from ? from : "?", to ? to : "?");
    return 0;
  }
  char name[96];
  mob_name(lg, type, info->serial, name, sizeof name);
  fprintf(f, "{\"t\":%.17g,\"type\":", info->t);
  json_string(f, type);
  fprintf(f, ",\"id\":%ld", info->serial);
  if (name[0]) fputs(",\"name\":", f), json_string(f, name);
  fputs(",\"from\":", f), json_string(f, from ? from : "?");
  fputs(",\"to\":", f), json_string(f, to ? to : "?");
  fputs("}\n", f);
  return 0;
}

/* ------------------------------------------------------------- DP summary -- */

/* One module's metrics (the evaluation library's, cmd_run.c's run_summary_metrics):
 * "warmup" first unless prefix is given, each event's description as its note; the name
 * prefixed "PREFIX." and every row printed with the given width when out is not NULL. */
static ms_status dp_summary(ms_session_result *r, const ms_dp_summary *s, const char *prefix,
                            FILE *out, int width) {
  ms_eval_result *res = calloc(1, sizeof *res);
  if (!res) return MS_ERR_NOMEM;
  ms_eval_summary_metrics(s, NULL, res);
  ms_status st = MS_OK;
  if (!prefix) {
    double v = s->warmup;
    fprintf(out, "  %-*s %-4s %12.5g\n", width, "warmup", "s", v);
    st = sess_result_summary(r, "warmup", "s", NULL, &v);
  }
  for (int i = 0; i < res->n_metrics && st == MS_OK; i++) {
    const ms_eval_metric *x = &res->metrics[i];
    const char *note = "";
    for (int k = 0; k < s->n_events; k++) {
      char ev[32];
      snprintf(ev, sizeof ev, "event_%d_time", k + 1);
      if (!strcmp(x->name, ev)) note = s->events[k].what;
    }
    char unit[8], name[SESS_NAME_SIZE];
    snprintf(unit, sizeof unit, "%s", x->unit);
    fprintf(out, "  %-*s %-4s %12.5g", width, x->name, unit, x->value);
    fprintf(out, note[0] ? "  %s\n" : "\n", note);
    snprintf(name, sizeof name, "%s%s%s", prefix ? prefix : "", prefix ? "." : "", x->name);
    st = sess_result_summary(r, name, unit, note, &x->value);
  }
  free(res);
  return st;
}

/* `run`'s standard output and summary of one module (cmd_run.c's write_summary). */
static ms_status module_summary(ms_session_result *r, const ms_session_world *s,
                                const ms_dp_metrics *m, FILE *out) {
  ms_dp_summary sum;
  ms_dp_metrics_summary(m, &sum);
  fprintf(out, "%s on DP in %s, scenario '%s': %.0f s simulated, dt %g s, seed %d\n",
          s->md.name, s->ed.name, s->scen->name, r->time, s->dt, s->ed.seed);
  fprintf(out, "statistics after a warm-up of %.0f s (excluded):\n", sum.warmup);
  if (sum.transit_samples > 0)
    fprintf(out,
            "position and heading errors without the %ld samples in transit mode (no "
            "station keeping)\n",
            sum.transit_samples);
  return dp_summary(r, &sum, NULL, out, 26);
}

const char *sess_mob_note(const char *name) {
  static const struct {
    const char *suffix, *note;
  } notes[] = {
      {"air_ops_uptime",
       "every bridge between modules in the MOB usable and the runway within its limits"},
      {"assembled_fraction", "supervisor assembled or degraded"},
      {"usable_fraction", "lowered (usable) over the whole time"},
      {"rel_error_rms", "true pose in its leader's axes minus its slot, while in the MOB"},
      {"rel_error_max", "true pose in its leader's axes minus its slot, while in the MOB"},
      {"rel_heading_error_max",
       "true pose in its leader's axes minus its slot, while in the MOB"},
      {"broken", "1: it broke"},
  };
  size_t n = strlen(name);
  for (size_t i = 0; i < sizeof notes / sizeof notes[0]; i++) {
    size_t k = strlen(notes[i].suffix);
    if (n >= k && !strcmp(name + n - k, notes[i].suffix)) return notes[i].note;
  }
  return strncmp(name, "bridge_", 7) == 0 && strstr(name, "_max") ? "while deployed" : "";
}

/* A MOB run's standard output and summary (cmd_run_mob.c's write_summary). */
static ms_status mob_summary(ms_session_result *r, const ms_session_world *s,
                             ms_dp_metrics *const *metrics, const ms_eval_mob_stats *stats,
                             double warmup, FILE *out) {
  const ms_mb_def *mb = s->mb;
  fprintf(out,
          "%s: %d modules on DP in %s, scenario '%s': %.0f s simulated, dt %g s, seed %d\n",
          mb->name, mb->n_modules, s->ed.name, s->scen->name, r->time, s->dt, s->ed.seed);
  fprintf(out, "statistics after a warm-up of %.0f s (excluded)\n", warmup);
  ms_eval_result *res = calloc(1, sizeof *res);
  if (!res) return MS_ERR_NOMEM;
  ms_eval_mob_stats_metrics(stats, mb, res);
  ms_status st = MS_OK;
  for (int i = 0; i < res->n_metrics && st == MS_OK; i++) {
    const ms_eval_metric *m = &res->metrics[i];
    const char *note = sess_mob_note(m->name);
    fprintf(out, "  %-34s %-4s %12.5g", m->name, m->unit, m->value);
    fprintf(out, note[0] ? "  %s\n" : "\n", note);
    st = sess_result_summary(r, m->name, m->unit, note, &m->value);
  }
  free(res);
  for (int k = 0; k < mb->n_modules && st == MS_OK; k++) {
    ms_dp_summary sum;
    ms_dp_metrics_summary(metrics[k], &sum);
    fprintf(out, "module %s:\n", mb->modules[k].name);
    st = dp_summary(r, &sum, mb->modules[k].name, out, 34);
  }
  if (st == MS_OK)
    st = sess_result_summary(r, "warmup", "s", "excluded from every statistic", &warmup);
  return st;
}

/* --------------------------------------------------------------------- run -- */

/* What one run holds besides the world. */
typedef struct run_state {
  ms_session_result *r;
  ms_dp_metrics *metrics[MS_MB_MAX_MODULES];
  ms_eval_mob_stats stats;
  ms_mb_output *mo;
  sess_table *tab[SESS_MAX_TABLES];
  long n_steps, every;
  double warmup;
} run_state;

/* The tables of a run: "timeseries", or a MOB's "module_NAME" and "bridge_K". */
static ms_status run_tables(run_state *rs, const ms_session_world *s) {
  long rows = kept_rows(rs->n_steps, rs->every);
  int n = s->kind == SESS_MOB ? s->mb->n_modules : 1;
  for (int k = 0; k < n; k++) {
    sess_cols *c = malloc(sizeof *c);
    if (!c) return MS_ERR_NOMEM;
    char name[64];
    if (s->kind == SESS_MOB) {
      sess_cols_mob_module(c, s->dp, &s->md);
      snprintf(name, sizeof name, "module_%s", s->mb->modules[k].name);
    } else {
      sess_cols_dp(c, s->dp, &s->md);
      snprintf(name, sizeof name, "timeseries");
    }
    if (!(rs->tab[k] = sess_result_table(rs->r, name, c, rows))) return MS_ERR_NOMEM;
  }
  for (int j = 0; s->kind == SESS_MOB && j + 1 < n; j++) {
    sess_cols *c = malloc(sizeof *c);
    if (!c) return MS_ERR_NOMEM;
    sess_cols_joint(c);
    char name[64];
    snprintf(name, sizeof name, "bridge_%d", j + 1);
    if (!(rs->tab[n + j] = sess_result_table(rs->r, name, c, rows))) return MS_ERR_NOMEM;
  }
  return MS_OK;
}

/* One step's outputs into the statistics and (at every) the tables. */
static ms_status run_sample(run_state *rs, ms_session_world *s, long k, ms_session_error *err) {
  double row[SESS_MAX_COLS], t = ms_world_time(s->w);
  if (s->kind == SESS_DP) {
    ms_dp_output *o = &rs->mo->module[0];
    if (ms_dp_system_output(s->dps, s->w, &s->dph, o) != MS_OK)
      return sess_error_set(err, MS_ERR_NONFINITE, NULL, "non-finite output at t=%g s", t);
    if (ms_dp_metrics_add(rs->metrics[0], o) != MS_OK)
      return sess_error_set(err, MS_ERR_NOMEM, NULL,
                            "out of memory for the statistics at t=%.1f s", t);
    if (k % rs->every == 0) sess_row_dp(row, o), sess_table_append(rs->tab[0], row);
    return MS_OK;
  }
  int n = s->mb->n_modules;
  if (ms_mb_system_output(s->mbs, s->w, &s->mbh, rs->mo) != MS_OK)
    return sess_error_set(err, MS_ERR_NONFINITE, NULL, "non-finite output at t=%g s", t);
  for (int m = 0; m < n; m++)
    if (ms_dp_metrics_add(rs->metrics[m], &rs->mo->module[m]) != MS_OK)
      return sess_error_set(err, MS_ERR_NOMEM, NULL,
                            "out of memory for the statistics at t=%.1f s", t);
  ms_eval_mob_stats_add(&rs->stats, rs->mo, t);
  if (k % rs->every) return MS_OK;
  for (int m = 0; m < n; m++)
    sess_row_mob_module(row, rs->mo, m), sess_table_append(rs->tab[m], row);
  for (int j = 0; j + 1 < n; j++)
    sess_row_joint(row, rs->mo, j, t), sess_table_append(rs->tab[n + j], row);
  return MS_OK;
}

static ms_status run_loop(run_state *rs, ms_session_world *s, ms_session_error *err) {
  for (long k = 0; k <= rs->n_steps; k++) {
    if (k > 0 && ms_world_step(s->w) != MS_OK)
      return sess_error_set(err, ms_world_status(s->w), NULL, "at t=%.1f s: %s",
                            ms_world_time(s->w), ms_world_error(s->w));
    ms_status st = run_sample(rs, s, k, err);
    if (st != MS_OK) return st;
  }
  return MS_OK;
}

/* The statistics of every module, their events marked from the scenario. */
static ms_status run_metrics(run_state *rs, const ms_session_world *s, ms_session_error *err) {
  ms_dp_metrics_def mdef = ms_dp_metrics_def_default();
  mdef.warmup = rs->warmup;
  int n = s->kind == SESS_MOB ? s->mb->n_modules : 1;
  ms_error e;
  ms_error_clear(&e);
  for (int k = 0; k < n; k++) {
    if (ms_dp_metrics_create(&mdef, &rs->metrics[k], &e) != MS_OK)
      return sess_error_set(err, e.status, NULL, "%s", e.message);
    /* more failures than MS_DP_MAX_EVENTS: the first ones get statistics (the CLI warns) */
    ms_eval_mark_events(s->scen, s->dp, (double)rs->n_steps * s->dt, rs->metrics[k],
                        s->kind == SESS_MOB ? s->mb->modules[k].name : NULL);
  }
  if (s->kind == SESS_MOB) ms_eval_mob_stats_init(&rs->stats, n, rs->warmup, s->dt);
  return MS_OK;
}

static void run_state_free(run_state *rs) {
  for (int k = 0; k < MS_MB_MAX_MODULES; k++) ms_dp_metrics_free(rs->metrics[k]);
  free(rs->mo);
}

ms_status ms_session_run(const ms_session_file *model, const ms_session_file *env,
                         const ms_session_file *scenario, const ms_session_file *dp,
                         const char *supervisor, double duration, double dt, double warmup,
                         long seed, long every, ms_session_result **out,
                         ms_session_error *err) {
  sess_error_clear(err);
  *out = NULL;
  run_state rs;
  memset(&rs, 0, sizeof rs);
  rs.every = every, rs.warmup = warmup;
  ms_status st;
  if ((st = sess_check_args(dt, seed, every, err)) ||
      (st = sess_step_count(duration, dt, &rs.n_steps, err)))
    return st;
  if (!(warmup >= 0) || !(warmup < duration))
    return sess_error_set(
        err, MS_ERR_ARG, NULL,
        "the warm-up (%g s) is not shorter than the duration (%g s): "
        "no sample would be counted (give a shorter warmup, 0 counts every step)",
        warmup, duration);
  sess_text log = {0}, report = {0};
  sess_log lg = {NULL, NULL, NULL};
  ms_session_world *s = NULL;
  rs.r = result_new();
  rs.mo = calloc(1, sizeof *rs.mo);
  if (!rs.r || !rs.mo || !sess_text_open(&log) || !sess_text_open(&report)) {
    st = sess_error_set(err, MS_ERR_NOMEM, NULL, "out of memory");
    goto done;
  }
  lg.f = log.f;
  if ((st = sess_world_run(model, env, scenario, dp, supervisor, dt, seed, &lg, &s, err)) !=
      MS_OK)
    goto done;
  if ((st = run_metrics(&rs, s, err)) != MS_OK) goto done;
  if (run_tables(&rs, s) != MS_OK) {
    st = sess_error_set(err, MS_ERR_NOMEM, NULL, "out of memory for the tables");
    goto done;
  }
  double cpu0 = cpu_now();
  if ((st = run_loop(&rs, s, err)) != MS_OK) goto done;
  rs.r->cpu = cpu_now() - cpu0;
  ms_world_set_hooks(s->w, NULL);
  rs.r->time = ms_world_time(s->w), rs.r->steps = rs.n_steps, rs.r->seed = s->ed.seed;
  rs.r->n_fields = 1, rs.r->fields[0] = "value";
  st = s->kind == SESS_MOB ? mob_summary(rs.r, s, rs.metrics, &rs.stats, warmup, report.f)
                           : module_summary(rs.r, s, rs.metrics[0], report.f);
  if (st != MS_OK) {
    st = sess_error_set(err, MS_ERR_NOMEM, NULL, "out of memory for the summary");
    goto done;
  }
  st = finish_texts(rs.r, &report, &log, err);
done:
  sess_text_discard(&log);
  sess_text_discard(&report);
  run_state_free(&rs);
  ms_session_world_free(s);
  if (st != MS_OK) ms_session_result_free(rs.r), rs.r = NULL;
  *out = rs.r;
  return st;
}
