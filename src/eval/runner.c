/* The case runner: one case of a plan, from its start, in this process.
 *
 * The runner reads every file of the plan once (module files compiled, DP systems with
 * their design's overrides, scenarios, environments); a case copies its environment's
 * definition, applies the case's overrides and seed, builds the DP system (or the MOB)
 * and a world, steps it for the case's duration and summarises it: the station-keeping
 * statistics of ms_dp_metrics per module and, for a MOB, the supervisor's, bridges'
 * and connectors' figures (ms_eval_mob_stats), then the measures library's MOE and MOPs
 * (moe.*, mop.*: operability, footprint, fuel, mode transitions, recovery and drive-off
 * after each scenario failure, for a MOB the air-operations uptime and the assembly
 * times; docs/eval.md). Nothing of one case survives into the
 * next but the read-only definitions, so a case gives the same bits alone or after
 * others, in any worker. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <mobshift/controller.h>
#include <mobshift/dp.h>
#include <mobshift/eval_measures.h>
#include <mobshift/hybrid.h>
#include <mobshift/mob.h>
#include <mobshift/mobile_base.h>
#include <mobshift/shift_dp.h>

#include "base/ms_math.h"
#include "eval/eval_internal.h"

/* What the runner read for one design. */
typedef struct design_data {
  ms_mob_module_def md;
  ms_mb_def mb;       /* MOB designs */
  ms_dp_def dp;       /* with the design's overrides */
  ms_mob_module *mod; /* compiled once */
} design_data;

struct ms_eval_runner {
  const ms_eval_plan *plan;
  design_data *designs;
  ms_scenario_def *scenarios;
  ms_mob_env_def *envs;
  int (*stop)(void *user);
  void *stop_user;
};

void ms_eval_result_init(ms_eval_result *r) { memset(r, 0, sizeof *r); }

void ms_eval_result_free(ms_eval_result *r) {
  if (!r) return;
  free(r->samples);
  ms_eval_result_init(r);
}

void ms_eval_runner_set_stop(ms_eval_runner *r, int (*stop)(void *user), void *user) {
  r->stop = stop, r->stop_user = user;
}

const ms_eval_plan *eval_runner_plan(const ms_eval_runner *r) { return r->plan; }

const ms_scenario_def *eval_runner_scenario(const ms_eval_runner *r, int i) {
  return &r->scenarios[i];
}

void ms_eval_runner_free(ms_eval_runner *r) {
  if (!r) return;
  if (r->designs)
    for (int i = 0; i < r->plan->def.n_designs; i++) ms_mob_module_free(r->designs[i].mod);
  free(r->designs);
  free(r->scenarios);
  free(r->envs);
  free(r);
}

/* The first diagnostic (or err) of a failed read, prefixed by what the plan calls it. */
static ms_status read_failed(ms_error *err, const ms_diags *d, const ms_error *e,
                             const char *what) {
  const char *msg = d->count > 0 ? d->items[0].message : e->message;
  return ms_error_set(err, e->status ? e->status : MS_ERR_SCHEMA, "%s: %s", what, msg);
}

static ms_status read_design(const ms_eval_plan_def *p, int i, design_data *dd, ms_error *err) {
  const ms_eval_design_def *d = &p->designs[i];
  ms_diags diags;
  ms_error e;
  char what[128];
  ms_status st = MS_OK;
  ms_diags_init(&diags, 1);
  snprintf(what, sizeof what, "design '%s'", d->name);
  dd->md = ms_mob_module_def_default();
  dd->mb = ms_mb_def_default();
  dd->dp = ms_dp_def_default();
  const char *module_file = d->file;
  if (d->kind == MS_EVAL_DESIGN_MOB) {
    if (ms_mb_read(d->file, &dd->mb, &diags, &e) != MS_OK) {
      st = read_failed(err, &diags, &e, what);
      goto done;
    }
    if (dd->mb.supervisor[0]) {
      st = ms_error_set(err, MS_ERR_SCHEMA,
                        "%s: %s names a SHIFT supervisor, which plans do "
                        "not run yet (the default supervisor only)",
                        what, d->file);
      goto done;
    }
    module_file = dd->mb.module;
  }
  ms_diags_free(&diags);
  if (ms_mob_module_read(module_file, &dd->md, &diags, &e) != MS_OK) {
    st = read_failed(err, &diags, &e, what);
    goto done;
  }
  const char *dp = d->dp[0] ? d->dp : dd->mb.dp[0] ? dd->mb.dp : dd->md.dp;
  if (!dp[0]) {
    st = ms_error_set(err, MS_ERR_SCHEMA,
                      "%s: %s has no DP system (no `dp` key; give the "
                      "design a dp file)",
                      what, module_file);
    goto done;
  }
  ms_diags_free(&diags);
  if (ms_dp_read(dp, &dd->dp, &diags, &e) != MS_OK) {
    st = read_failed(err, &diags, &e, what);
    goto done;
  }
  for (int k = 0; k < d->n_overrides; k++)
    if (ms_eval_override_apply(&ms_dp_schema, &dd->dp, &d->overrides[k], p->source, &e) !=
        MS_OK) {
      st = ms_error_set(err, MS_ERR_SCHEMA, "%s: %s", what, e.message);
      goto done;
    }
  if (ms_mob_module_create(&dd->md, &dd->mod, &e) != MS_OK)
    st = ms_error_set(err, e.status, "%s: %s", what, e.message);
done:
  ms_diags_free(&diags);
  return st;
}

ms_status ms_eval_runner_create(const ms_eval_plan *plan, ms_eval_runner **out, ms_error *err) {
  const ms_eval_plan_def *p = &plan->def;
  ms_eval_runner *r = calloc(1, sizeof *r);
  *out = NULL;
  if (!r) return ms_error_set(err, MS_ERR_NOMEM, "out of memory for the runner");
  r->plan = plan;
  r->designs = calloc((size_t)p->n_designs, sizeof *r->designs);
  r->scenarios = calloc((size_t)p->n_scenarios, sizeof *r->scenarios);
  r->envs = calloc((size_t)p->n_environments, sizeof *r->envs);
  ms_status st = MS_OK;
  if (!r->designs || !r->scenarios || !r->envs) {
    st = ms_error_set(err, MS_ERR_NOMEM, "out of memory for the runner");
    goto done;
  }
  for (int i = 0; i < p->n_designs && st == MS_OK; i++)
    st = read_design(p, i, &r->designs[i], err);
  for (int i = 0; i < p->n_scenarios && st == MS_OK; i++) {
    ms_diags diags;
    ms_error e;
    ms_diags_init(&diags, 1);
    r->scenarios[i] = ms_scenario_def_default();
    if (p->scenarios[i].file[0] &&
        ms_scenario_read(p->scenarios[i].file, &r->scenarios[i], &diags, &e) != MS_OK) {
      char what[128];
      snprintf(what, sizeof what, "scenario '%s'", p->scenarios[i].name);
      st = read_failed(err, &diags, &e, what);
    }
    ms_diags_free(&diags);
  }
  for (int i = 0; i < p->n_environments && st == MS_OK; i++) {
    ms_diags diags;
    ms_error e;
    ms_diags_init(&diags, 1);
    r->envs[i] = ms_mob_env_def_default();
    if (ms_mob_env_read(p->environments[i].file, &r->envs[i], &diags, &e) != MS_OK) {
      char what[128];
      snprintf(what, sizeof what, "environment '%s'", p->environments[i].name);
      st = read_failed(err, &diags, &e, what);
    }
    ms_diags_free(&diags);
  }
done:
  if (st != MS_OK) {
    ms_eval_runner_free(r);
    return st;
  }
  *out = r;
  return MS_OK;
}

/* ------------------------------------------------------------- metrics -- */

static void put(ms_eval_result *out, const char *prefix, const char *name, const char *unit,
                double value) {
  if (out->n_metrics >= MS_EVAL_MAX_METRICS) return;
  ms_eval_metric *m = &out->metrics[out->n_metrics++];
  char full[160];
  snprintf(full, sizeof full, "%s%s%s", prefix ? prefix : "", prefix ? "." : "", name);
  snprintf(m->name, sizeof m->name, "%.63s", full);
  snprintf(m->unit, sizeof m->unit, "%.7s", unit);
  m->value = value;
}

void ms_eval_summary_metrics(const ms_dp_summary *s, const char *prefix, ms_eval_result *out) {
  put(out, prefix, "samples", "-", (double)s->samples);
  put(out, prefix, "transit_samples", "-", (double)s->transit_samples);
  put(out, prefix, "radial_error_rms", "m", s->radial_rms);
  put(out, prefix, "radial_error_p95", "m", s->radial_p95);
  put(out, prefix, "radial_error_max", "m", s->radial_max);
  put(out, prefix, "heading_error_rms", "deg", s->heading_rms / MS_DEG);
  put(out, prefix, "heading_error_p95", "deg", s->heading_p95 / MS_DEG);
  put(out, prefix, "heading_error_max", "deg", s->heading_max / MS_DEG);
  put(out, prefix, "thrust_utilisation_mean", "-", s->utilisation_mean);
  put(out, prefix, "thrust_utilisation_max", "-", s->utilisation_max);
  put(out, prefix, "power_mean", "W", s->power_mean);
  put(out, prefix, "power_max", "W", s->power_max);
  put(out, prefix, "bus_load_max", "-", s->bus_load_max);
  put(out, prefix, "drive_off", "m", s->drive_off);
  for (int k = 0; k < s->n_events; k++) {
    char b[64];
    snprintf(b, sizeof b, "event_%d_time", k + 1);
    put(out, prefix, b, "s", s->events[k].t);
    snprintf(b, sizeof b, "event_%d_peak_error", k + 1);
    put(out, prefix, b, "m", s->events[k].peak_error);
    snprintf(b, sizeof b, "event_%d_recovery_time", k + 1);
    put(out, prefix, b, "s", s->events[k].recovery);
  }
}

static int is_posref(const ms_dp_def *dp, const char *name) {
  for (int i = 0; i < dp->n_posrefs; i++)
    if (!strcmp(dp->posrefs[i].name, name)) return 1;
  return 0;
}

/* One failure of a scenario, as ms_dp_metrics and the measures take it. */
typedef struct scen_event {
  double t; /* [s] */
  char what[96];
  int posref;   /* a drift, jump or frozen failure of this position reference; -1 */
  int has_end;  /* repaired ... */
  double t_end; /* ... at [s] */
} scen_event;

/* The next failure (fail or generator trip) of the scenario from command *k on, up to
 * t_end, for module (NULL: any); 0 when there is none. */
static int next_event(const ms_scenario_def *sc, const ms_dp_def *dp, double t_end,
                      const char *module, int *k, scen_event *ev) {
  for (; *k < sc->n_commands; (*k)++) {
    const ms_scen_command_def *c = &sc->commands[*k];
    if (c->command != MS_CMD_FAIL && c->command != MS_CMD_GENERATOR_TRIP) continue;
    if (module && strcmp(c->module, module) != 0) continue;
    if (c->at > t_end) continue;
    ev->t = c->at;
    if (c->command == MS_CMD_FAIL)
      snprintf(ev->what, sizeof ev->what, "fail %.32s %s", c->target,
               ms_failure_name((ms_failure_kind)c->failure));
    else
      snprintf(ev->what, sizeof ev->what, "generator_trip %.32s %d", c->target, c->generator);
    int reference = c->command == MS_CMD_FAIL && is_posref(dp, c->target) &&
                    (c->failure == MS_FAIL_DRIFT || c->failure == MS_FAIL_JUMP ||
                     c->failure == MS_FAIL_FROZEN);
    ev->posref = -1;
    for (int i = 0; reference && i < dp->n_posrefs; i++)
      if (!strcmp(dp->posrefs[i].name, c->target)) ev->posref = i;
    ev->has_end = 0, ev->t_end = 0;
    for (int j = *k + 1; j < sc->n_commands; j++)
      if (sc->commands[j].command == MS_CMD_REPAIR &&
          !strcmp(sc->commands[j].target, c->target) &&
          !strcmp(sc->commands[j].module, c->module)) {
        ev->has_end = 1, ev->t_end = sc->commands[j].at;
        break;
      }
    (*k)++;
    return 1;
  }
  return 0;
}

ms_status ms_eval_mark_events(const ms_scenario_def *sc, const ms_dp_def *dp, double t_end,
                              ms_dp_metrics *m, const char *module) {
  scen_event ev;
  for (int k = 0; next_event(sc, dp, t_end, module, &k, &ev);) {
    ms_status st = ms_dp_metrics_event(m, ev.t, ev.what, ev.posref >= 0);
    if (st != MS_OK) return st;
    if (ev.has_end) ms_dp_metrics_event_end(m, ev.t_end);
  }
  return MS_OK;
}

void ms_eval_mob_stats_init(ms_eval_mob_stats *s, int n_modules, double warmup, double dt) {
  memset(s, 0, sizeof *s);
  s->n = n_modules, s->warmup = warmup, s->dt = dt;
}

void ms_eval_mob_stats_add(ms_eval_mob_stats *s, const ms_mb_output *o, double t) {
  if (t < s->warmup) return;
  s->samples++;
  s->air_ops += o->air_ops;
  s->assembled += o->mode == MS_MB_ASSEMBLED || o->mode == MS_MB_DEGRADED;
  if (o->mode >= 0 && o->mode < MS_MB_MODE_COUNT) s->mode_time[o->mode] += s->dt;
  for (int k = 1; k < s->n; k++) {
    if (!o->in_mob[k] || o->platform_mode[k] != MS_PLATFORM_FOLLOW) continue;
    double e = hypot(o->rel_error[k][0], o->rel_error[k][1]);
    s->rel_n[k]++, s->rel_ss[k] += e * e;
    s->rel_max[k] = fmax(s->rel_max[k], e);
    s->rel_psi_max[k] = fmax(s->rel_psi_max[k], fabs(o->rel_error[k][2]));
  }
  for (int j = 0; j + 1 < s->n; j++) {
    const ms_mb_bridge_output *b = &o->bridge[j];
    s->usable[j] += b->usable;
    if (b->mode != MS_BRIDGE_STOWED) {
      const double m[5] = {fabs(b->rel[0]), fabs(b->rel[1]), fabs(b->rel[2]),
                           fabs(b->rel_heading), b->rel_speed};
      for (int i = 0; i < 5; i++) s->bridge_max[j][i] = fmax(s->bridge_max[j][i], m[i]);
    }
    s->force_max[j] = fmax(s->force_max[j], o->connector[j].force);
    s->broken[j] |= o->connector[j].mode == MS_CONNECTOR_BROKEN;
  }
}

void ms_eval_mob_stats_metrics(const ms_eval_mob_stats *s, const ms_mb_def *mb,
                               ms_eval_result *out) {
  double n = s->samples > 0 ? (double)s->samples : 1.0;
  char b[64];
  put(out, "mob", "air_ops_uptime", "-", (double)s->air_ops / n);
  put(out, "mob", "assembled_fraction", "-", (double)s->assembled / n);
  for (int m = 0; m < MS_MB_MODE_COUNT; m++) {
    snprintf(b, sizeof b, "time_%s", ms_mb_mode_name((ms_mb_mode)m));
    put(out, "mob", b, "s", s->mode_time[m]);
  }
  for (int k = 1; k < s->n; k++) {
    const char *nm = mb->modules[k].name;
    put(out, nm, "rel_error_rms", "m",
        s->rel_n[k] ? sqrt(s->rel_ss[k] / (double)s->rel_n[k]) : 0.0);
    put(out, nm, "rel_error_max", "m", s->rel_max[k]);
    put(out, nm, "rel_heading_error_max", "deg", s->rel_psi_max[k] / MS_DEG);
  }
  static const char *const rel[5] = {"rel_longitudinal_max", "rel_lateral_max",
                                     "rel_vertical_max", "rel_heading_max", "rel_speed_max"};
  static const char *const units[5] = {"m", "m", "m", "deg", "m/s"};
  for (int j = 0; j + 1 < s->n; j++) {
    char br[32], co[32];
    snprintf(br, sizeof br, "bridge_%d", j + 1);
    snprintf(co, sizeof co, "connector_%d", j + 1);
    put(out, br, "usable_fraction", "-", (double)s->usable[j] / n);
    for (int i = 0; i < 5; i++)
      put(out, br, rel[i], units[i],
          i == 3 ? s->bridge_max[j][i] / MS_DEG : s->bridge_max[j][i]);
    put(out, co, "force_max", "N", s->force_max[j]);
    put(out, co, "broken", "-", s->broken[j]);
  }
}

/* --------------------------------------------------------------- a case -- */

static void record(ms_eval_result *out, int module, const ms_dp_output *o) {
  if (out->n_samples >= out->cap_samples) {
    long cap = out->cap_samples ? 2 * out->cap_samples : 256;
    ms_eval_sample *s = realloc(out->samples, sizeof *s * (size_t)cap);
    if (!s) return; /* the series is a convenience: a full memory shortens it */
    out->samples = s, out->cap_samples = cap;
  }
  ms_eval_sample *x = &out->samples[out->n_samples++];
  memset(x, 0, sizeof *x);
  x->module = module, x->t = o->mob.t;
  x->north = o->mob.eta[0], x->east = o->mob.eta[1], x->heading = o->mob.eta[2];
  x->radial_error = o->radial_error, x->heading_error = o->heading_error;
  x->utilisation = o->thrust_utilisation, x->power = o->power_total;
}

/* ------------------------------------------------------------ measures -- */

#define N_CTL_MODES 4 /* MS_CONTROLLER_MODE_LIST's values 0..3 */

static const char *const ctl_mode_names[N_CTL_MODES] = {
#define MS_X_(name, value, text) [value] = text,
    MS_CONTROLLER_MODE_LIST(MS_X_)
#undef MS_X_
};

/* Recovery (and, after a position reference's failure, drive-off) after one event. */
typedef struct meas_event {
  ms_meas_recovery rec;
  ms_meas_driveoff drive;
  int posref; /* the failed reference, -1: no drive-off */
} meas_event;

/* One member's measures-library state (plain data, one calloc per member: a MOB's is
 * tens of kB, too much for 64 members on the stack). A MOB's module bundles are inside
 * its ms_meas_mob. */
typedef struct member_meas {
  ms_meas_dp dp;                        /* one module */
  ms_meas_mob mob;                      /* a MOB */
  ms_meas_modes ctl[MS_MB_MAX_MODULES]; /* each module's controller mode */
  meas_event ev[MS_MB_MAX_MODULES][MS_DP_MAX_EVENTS];
  int n_ev[MS_MB_MAX_MODULES];
} member_meas;

/* The index of the MOB's runway point in the module's points, -1 if none. */
static int runway_point(const design_data *dd) {
  for (int q = 0; q < dd->md.n_points; q++)
    if (!strcmp(dd->md.points[q].name, dd->mb.runway.point)) return q;
  return -1;
}

/* The definitions from the plan's criteria, the accumulators, and every scenario
 * failure up to t_end started in its recovery (and drive-off) accumulator. */
static ms_status meas_init(member_meas *mm, const ms_eval_criteria_def *cr,
                           const design_data *dd, int is_mob, int n_modules,
                           const ms_scenario_def *sc, double t_end, ms_error *err) {
  ms_status st;
  memset(mm, 0, sizeof *mm);
  ms_meas_dp_def dd_def = ms_meas_dp_def_default();
  dd_def.warmup = cr->warmup;
  dd_def.limits.position_limit = cr->position_limit;
  dd_def.limits.heading_limit = cr->heading_limit;
  if (is_mob) {
    ms_meas_mob_def md = ms_meas_mob_def_default();
    md.warmup = cr->warmup;
    md.module = dd_def;
    /* the runway as the MOB file gives it (its point, heave and acceleration limits) */
    md.limits.heave_limit = dd->mb.runway.heave_limit;
    md.limits.accel_limit = dd->mb.runway.accel_limit;
    md.limits.runway_point = runway_point(dd);
    md.limits.runway_z =
        md.limits.runway_point >= 0 ? dd->md.points[md.limits.runway_point].position[2] : 0.0;
    if ((st = ms_meas_mob_init(&mm->mob, &md, err)) != MS_OK) return st;
  } else if ((st = ms_meas_dp_init(&mm->dp, &dd_def, err)) != MS_OK) {
    return st;
  }
  ms_meas_recovery_def rd = ms_meas_recovery_def_default();
  rd.warmup = cr->warmup;
  for (int m = 0; m < n_modules; m++) {
    if ((st = ms_meas_modes_init(&mm->ctl[m], N_CTL_MODES, cr->warmup, err)) != MS_OK)
      return st;
    scen_event e;
    for (int k = 0;
         mm->n_ev[m] < MS_DP_MAX_EVENTS &&
         next_event(sc, &dd->dp, t_end, is_mob ? dd->mb.modules[m].name : NULL, &k, &e);) {
      meas_event *me = &mm->ev[m][mm->n_ev[m]++];
      me->posref = e.posref;
      if ((st = ms_meas_recovery_init(&me->rec, &rd, err)) != MS_OK ||
          (st = ms_meas_recovery_start(&me->rec, e.t, err)) != MS_OK ||
          (st = ms_meas_driveoff_init(&me->drive, cr->warmup, err)) != MS_OK)
        return st;
      if (e.posref >= 0 && (st = ms_meas_driveoff_start(&me->drive, e.t, err)) != MS_OK)
        return st;
    }
  }
  return MS_OK;
}

/* One step's outputs. The events' accumulators take station-keeping samples only (as
 * ms_dp_metrics' event windows and the module bundle do). */
static ms_status meas_add(member_meas *mm, const ms_dp_output *o1, const ms_mb_output *mo,
                          int n_modules, ms_error *err) {
  ms_status st = mo ? ms_meas_mob_add(&mm->mob, mo, err) : ms_meas_dp_add(&mm->dp, o1, err);
  for (int m = 0; st == MS_OK && m < n_modules; m++) {
    const ms_dp_output *o = mo ? &mo->module[m] : o1;
    double t = o->mob.t;
    if (o->controller_mode >= 0 && o->controller_mode < N_CTL_MODES)
      st = ms_meas_modes_add(&mm->ctl[m], t, o->controller_mode, err);
    if (o->controller_mode == MS_CONTROL_TRANSIT) continue;
    for (int k = 0; st == MS_OK && k < mm->n_ev[m]; k++) {
      meas_event *me = &mm->ev[m][k];
      st = ms_meas_recovery_add(&me->rec, t, o->radial_error, err);
      if (st == MS_OK && me->posref >= 0)
        st = ms_meas_driveoff_add(&me->drive, t, o->radial_error,
                                  ms_meas_driveoff_detected(o, me->posref), err);
    }
  }
  return st;
}

/* A module's MOE and MOPs, names prefixed by "PREFIX." when prefix is not NULL. */
static void module_meas_metrics(const ms_meas_dp_result *d, const ms_meas_modes *ctl,
                                const meas_event *ev, int n_ev, const char *prefix,
                                ms_eval_result *out) {
  char b[64];
  put(out, prefix, "moe.operability", "-", d->oper.fraction);
  put(out, prefix, "moe.evaluated_time", "s", d->oper.duration);
  put(out, prefix, "moe.fail_position", "-", d->oper.fraction_fail[MS_MEAS_CAUSE_POSITION]);
  put(out, prefix, "moe.fail_heading", "-", d->oper.fraction_fail[MS_MEAS_CAUSE_HEADING]);
  put(out, prefix, "mop.footprint_area", "m^2", d->footprint.area);
  put(out, prefix, "mop.footprint_north_extent", "m", d->footprint.north_extent);
  put(out, prefix, "mop.footprint_east_extent", "m", d->footprint.east_extent);
  put(out, prefix, "mop.footprint_width_max", "m", d->footprint.width_max);
  put(out, prefix, "mop.fuel", "kg", d->fuel.fuel);
  put(out, prefix, "mop.fuel_sfoc_mean", "g/kWh", d->fuel.mean_sfoc);
  put(out, prefix, "mop.energy", "J", d->fuel.energy);
  put(out, prefix, "mop.mode_transitions", "-", (double)ctl->transitions);
  for (int i = 0; i < N_CTL_MODES; i++) {
    snprintf(b, sizeof b, "mop.time_in_%s", ctl_mode_names[i]);
    put(out, prefix, b, "s", ctl->time_in[i]);
  }
  for (int k = 0; k < n_ev; k++) {
    ms_meas_recovery_result rr;
    ms_meas_recovery_result_of(&ev[k].rec, &rr);
    snprintf(b, sizeof b, "mop.recovery_%d_time", k + 1);
    put(out, prefix, b, "s", rr.recovery);
    snprintf(b, sizeof b, "mop.recovery_%d_peak_error", k + 1);
    put(out, prefix, b, "m", rr.peak);
    if (ev[k].posref < 0) continue;
    ms_meas_driveoff_result dr;
    ms_meas_driveoff_result_of(&ev[k].drive, &dr);
    snprintf(b, sizeof b, "mop.driveoff_%d_distance", k + 1);
    put(out, prefix, b, "m", dr.distance);
    snprintf(b, sizeof b, "mop.driveoff_%d_detection_time", k + 1);
    put(out, prefix, b, "s", dr.detection_time);
  }
}

/* The MOB's MOE (air operations) and MOPs (supervisor transitions, assembly times,
 * bridges within their tolerances). */
static void mob_meas_metrics(const ms_meas_mob_result *r, int n_modules, ms_eval_result *out) {
  char b[64];
  put(out, "mob", "moe.air_ops_operability", "-", r->oper.fraction);
  for (int c = MS_MEAS_CAUSE_ASSEMBLY; c < MS_MEAS_CAUSE_COUNT; c++) {
    snprintf(b, sizeof b, "moe.air_ops_fail_%s", ms_meas_cause_name((ms_meas_cause)c));
    put(out, "mob", b, "-", r->oper.fraction_fail[c]);
  }
  put(out, "mob", "mop.supervisor_transitions", "-", (double)r->transitions);
  put(out, "mob", "mop.assemble_count", "-", (double)r->assembly.n_assemble);
  put(out, "mob", "mop.assemble_time_mean", "s", r->assembly.assemble_mean);
  put(out, "mob", "mop.assemble_time_max", "s", r->assembly.assemble_max);
  put(out, "mob", "mop.disassemble_count", "-", (double)r->assembly.n_disassemble);
  put(out, "mob", "mop.disassemble_time_mean", "s", r->assembly.disassemble_mean);
  put(out, "mob", "mop.disassemble_time_max", "s", r->assembly.disassemble_max);
  for (int j = 0; j + 1 < n_modules; j++) {
    snprintf(b, sizeof b, "bridge_%d", j + 1);
    put(out, b, "mop.within_fraction", "-", r->bridge[j].within_fraction);
  }
}

/* Everything a case holds, freed in one place. A group of cases sharing their world
 * (src/eval/share.c) holds one world and one set of statistics per member. */
typedef struct case_member {
  const ms_eval_case *cs;
  ms_eval_result *out;
  ms_dp_metrics *metrics[MS_MB_MAX_MODULES];
  ms_eval_mob_stats mstats;
  member_meas *meas; /* the measures library's accumulators */
  long n_steps;
  int failed;
} case_member;

typedef struct case_run {
  ms_mob_env_def ed;
  ms_mob_env *env;
  ms_dp_system *dp_sys;
  ms_mb_system *mb_sys;
  ms_world *w;
  ms_mb_output *mo;
  int n_modules;
  case_member *mem;
  int n_mem;
} case_run;

static void case_free(case_run *c) {
  ms_world_free(c->w);
  ms_dp_system_free(c->dp_sys);
  ms_mb_system_free(c->mb_sys);
  ms_mob_env_free(c->env);
  for (int i = 0; i < c->n_mem; i++) {
    for (int k = 0; k < MS_MB_MAX_MODULES; k++) ms_dp_metrics_free(c->mem[i].metrics[k]);
    free(c->mem[i].meas);
  }
  free(c->mo);
}

/* Keeps only the measures the criteria name (none named: all), then checks limits. */
static ms_status apply_criteria(const ms_eval_criteria_def *cr, ms_eval_result *out,
                                ms_error *err) {
  int failed = 0;
  for (int l = 0; l < cr->n_limits; l++) {
    const ms_eval_limit *lim = &cr->limits[l];
    int found = 0;
    for (int i = 0; i < out->n_metrics; i++) {
      const char *nm = out->metrics[i].name, *dot = strrchr(nm, '.');
      if (strcmp(nm, lim->measure) && !(dot && !strcmp(dot + 1, lim->measure))) continue;
      found = 1;
      double v = out->metrics[i].value;
      failed += (lim->has_min && !(v >= lim->min)) || (lim->has_max && !(v <= lim->max));
    }
    if (!found)
      return ms_error_set(err, MS_ERR_NOTFOUND,
                          "criteria.limits: this case has no measure "
                          "named '%s'",
                          lim->measure);
  }
  if (cr->n_measures > 0) {
    int n = 0;
    for (int i = 0; i < out->n_metrics; i++) {
      const char *nm = out->metrics[i].name, *dot = strrchr(nm, '.');
      int keep = 0;
      for (int k = 0; k < cr->n_measures && !keep; k++)
        keep = !strcmp(nm, cr->measures[k]) || (dot && !strcmp(dot + 1, cr->measures[k]));
      if (keep) out->metrics[n++] = out->metrics[i];
    }
    out->n_metrics = n;
  }
  if (cr->n_limits > 0) {
    put(out, NULL, "criteria_met", "-", failed == 0);
    put(out, NULL, "criteria_failed", "-", failed);
  }
  return MS_OK;
}

/* Steps the world through steps k0 .. k1 (k0 = 0: from the world as set up; else the world
 * is at step k0 - 1); the members marked in active take the outputs up to their own
 * end. A failure at step k fails the active members not finished by then (failed = 1). */
static ms_status step_loop(ms_eval_runner *r, case_run *c, const ms_dp_handles *dh,
                           const ms_mb_handles *mh, long k0, long k1, const int *active,
                           ms_error *err) {
  const ms_eval_plan_def *p = &r->plan->def;
  long every = (long)floor(p->record_every / p->dt + 0.5);
  if (every < 1) every = 1;
  ms_dp_output o1;
  ms_status st = MS_OK;
  long k = k0;
  for (; k <= k1; k++) {
    if (k > 0 && ms_world_step(c->w) != MS_OK) {
      st = ms_error_set(err, MS_ERR_RUNTIME, "at t=%.1f s: %s", ms_world_time(c->w),
                        ms_world_error(c->w));
      break;
    }
    double t = ms_world_time(c->w);
    const ms_dp_output *o = &o1;
    if (c->mb_sys ? ms_mb_system_output(c->mb_sys, c->w, mh, c->mo) != MS_OK
                  : ms_dp_system_output(c->dp_sys, c->w, dh, &o1) != MS_OK) {
      st = ms_error_set(err, MS_ERR_NONFINITE, "non-finite output at t=%g s (diverged)", t);
      break;
    }
    for (int i = 0; i < c->n_mem; i++) {
      case_member *mb = &c->mem[i];
      if (!active[i] || k > mb->n_steps) continue;
      if (c->mb_sys) ms_eval_mob_stats_add(&mb->mstats, c->mo, t);
      for (int m = 0; m < c->n_modules; m++) {
        if (c->mb_sys) o = &c->mo->module[m];
        if (st == MS_OK && ms_dp_metrics_add(mb->metrics[m], o) != MS_OK)
          st = ms_error_set(err, MS_ERR_NOMEM, "out of memory for the statistics at t=%.1f s",
                            t);
        if (mb->cs->record && k % every == 0) record(mb->out, m, o);
      }
      ms_error me;
      if (st == MS_OK &&
          meas_add(mb->meas, &o1, c->mb_sys ? c->mo : NULL, c->n_modules, &me) != MS_OK)
        st = ms_error_set(err, me.status, "the measures at t=%.1f s: %s", t, me.message);
      if (k == mb->n_steps) mb->out->sim_time = t, mb->out->steps = mb->n_steps;
    }
    if (st != MS_OK) {
      k = 0; /* statistics short of memory or refused: no case of the group is whole */
      break;
    }
    if ((k & 255) == 255 && r->stop && r->stop(r->stop_user)) {
      st = ms_error_set(err, MS_ERR_CALLBACK, "stopped at t=%.1f s", t);
      break;
    }
  }
  for (int i = 0; st != MS_OK && i < c->n_mem; i++)
    if (active[i] && c->mem[i].n_steps >= k) c->mem[i].failed = 1;
  return st;
}

/* The last step before the group's scenarios part (eval_share_time) [steps]: the world
 * there has taken only the commands they have in common. */
static long branch_step(const ms_eval_runner *r, const ms_eval_case *const *cases, int n) {
  double T = eval_share_time(r, cases, n), dt = r->plan->def.dt;
  if (!isfinite(T)) return -1;
  long k = (long)ceil(T / dt) - 1;
  while (k >= 0 && (double)k * dt >= T) k--;
  while ((double)(k + 1) * dt < T) k++;
  return k;
}

/* Runs the members: one world to the longest end when they have one scenario; else the
 * common prefix once, a snapshot, and each scenario's members from it (the world
 * restored and switched to that scenario). */
static ms_status run_members(ms_eval_runner *r, case_run *c, const ms_dp_handles *dh,
                             const ms_mb_handles *mh, ms_error *err) {
  const ms_eval_case *cases[MS_EVAL_MAX_GROUP];
  int active[MS_EVAL_MAX_GROUP], branch[MS_EVAL_MAX_GROUP], n = c->n_mem;
  long n_max = 0;
  for (int i = 0; i < n; i++) {
    cases[i] = c->mem[i].cs, active[i] = 1;
    n_max = c->mem[i].n_steps > n_max ? c->mem[i].n_steps : n_max;
  }
  long kb = c->dp_sys ? branch_step(r, cases, n) : -1;
  if (kb < 0 || kb >= n_max) return step_loop(r, c, dh, mh, 0, n_max, active, err);
  /* the members' scenarios: branch[i] = the first member of i's scenario */
  for (int i = 0; i < n; i++) {
    branch[i] = i;
    for (int j = 0; j < i && branch[i] == i; j++)
      if (eval_same_scenario(r, cases[i], cases[j])) branch[i] = branch[j];
  }
  ms_status st = step_loop(r, c, dh, mh, 0, kb, active, err);
  if (st != MS_OK) return st;
  ms_snapshot *snap = ms_world_snapshot(c->w, err);
  if (!snap) {
    for (int i = 0; i < n; i++) c->mem[i].failed = c->mem[i].n_steps > kb;
    return err->status;
  }
  ms_status worst = MS_OK;
  for (int b = 0; b < n; b++) {
    if (branch[b] != b) continue;
    long end = 0;
    for (int i = 0; i < n; i++) {
      active[i] = branch[i] == b && c->mem[i].n_steps > kb;
      if (active[i] && c->mem[i].n_steps > end) end = c->mem[i].n_steps;
    }
    if (end <= kb) continue;
    ms_dp_scenario *sc = NULL;
    ms_error e;
    ms_error_clear(&e);
    const ms_scenario_def *def = eval_runner_scenario(r, cases[b]->scenario);
    st = ms_world_restore(c->w, snap, &e);
    if (st == MS_OK) st = ms_dp_scenario_compile(c->dp_sys, def, &sc, &e);
    if (st == MS_OK) st = ms_dp_system_set_scenario(c->dp_sys, c->w, dh, sc, &e);
    if (st == MS_OK) st = step_loop(r, c, dh, mh, kb + 1, end, active, &e);
    else
      for (int i = 0; i < n; i++)
        if (active[i]) c->mem[i].failed = 1;
    ms_dp_scenario_free(sc);
    if (st != MS_OK && worst == MS_OK) {
      worst = st;
      ms_error_set(err, st, "%s", e.message);
    }
  }
  ms_snapshot_free(snap);
  return worst;
}

/* The group's world (made from its first case: the members have the same design,
 * environment variant and seed, and scenarios alike up to the branch time) and every
 * member's statistics. */
static ms_status group_setup(ms_eval_runner *r, case_run *c, ms_dp_handles *dh,
                             ms_mb_handles *mh, ms_error *e, ms_error *err) {
  const ms_eval_plan_def *p = &r->plan->def;
  const ms_eval_case *cs = c->mem[0].cs;
  const design_data *dd = &r->designs[cs->design];
  const ms_scenario_def *scen = &r->scenarios[cs->scenario];
  int is_mob = p->designs[cs->design].kind == MS_EVAL_DESIGN_MOB;
  ms_status st;
  c->ed = r->envs[cs->environment];
  ms_eval_param ps[MS_EVAL_MAX_CASE_OVERRIDES];
  int np = ms_eval_case_params(r->plan, cs, ps);
  for (int i = 0; i < np; i++)
    if ((st = ms_eval_override_apply(&ms_mob_env_schema, &c->ed, &ps[i], p->source, err)) !=
        MS_OK)
      return st;
  /* the environment's streams (waves, gusts) and the world's from the case's seed */
  c->ed.seed = (int)(cs->seed & 0x7fffffff);
  c->n_modules = is_mob ? dd->mb.n_modules : 1;
  ms_dp_metrics_def mdef = ms_dp_metrics_def_default();
  mdef.warmup = p->criteria.warmup;
  if ((st = ms_mob_env_create(&c->ed, &c->env, e)) != MS_OK) return st;
  for (int i = 0; i < c->n_mem; i++) {
    case_member *mb = &c->mem[i];
    mb->n_steps = (long)floor(mb->cs->duration / p->dt + 0.5);
    const ms_scenario_def *sc = &r->scenarios[mb->cs->scenario];
    if (is_mob) ms_eval_mob_stats_init(&mb->mstats, c->n_modules, p->criteria.warmup, p->dt);
    for (int m = 0; m < c->n_modules; m++) {
      if ((st = ms_dp_metrics_create(&mdef, &mb->metrics[m], e)) != MS_OK) return st;
      ms_eval_mark_events(sc, &dd->dp, (double)mb->n_steps * p->dt, mb->metrics[m],
                          is_mob ? dd->mb.modules[m].name : NULL);
    }
    if (!(mb->meas = malloc(sizeof *mb->meas)))
      return ms_error_set(e, MS_ERR_NOMEM, "out of memory for the measures");
    if ((st = meas_init(mb->meas, &p->criteria, dd, is_mob, c->n_modules, sc,
                        (double)mb->n_steps * p->dt, e)) != MS_OK)
      return st;
  }
  ms_world_def wd;
  if (is_mob) {
    c->mo = calloc(1, sizeof *c->mo);
    if (!c->mo) return ms_error_set(e, MS_ERR_NOMEM, "out of memory");
    if ((st = ms_mb_system_create(&dd->mb, dd->mod, c->env, &dd->dp, scen, p->dt, NULL,
                                  &c->mb_sys, e)) != MS_OK)
      return st;
    wd = ms_mb_system_world_def(c->mb_sys, cs->seed);
    c->w = ms_world_create(ms_mb_system_model(c->mb_sys), &wd, e);
    if (!c->w) return e->status ? e->status : MS_ERR_RUNTIME;
    if ((st = ms_mb_system_add(c->mb_sys, c->w, mh, e)) != MS_OK) return st;
  } else {
    if ((st = ms_shift_dp_system_create(dd->mod, c->env, &dd->dp, scen, p->dt, &c->dp_sys,
                                        e)) != MS_OK)
      return st;
    wd = ms_dp_system_world_def(c->dp_sys, cs->seed);
    c->w = ms_world_create(ms_dp_system_model(c->dp_sys), &wd, e);
    if (!c->w) return e->status ? e->status : MS_ERR_RUNTIME;
    if ((st = ms_dp_system_add(c->dp_sys, c->w, dh, e)) != MS_OK) return st;
  }
  if (ms_world_settle(c->w) != MS_OK)
    return ms_error_set(e, MS_ERR_RUNTIME, "at t=0: %s", ms_world_error(c->w));
  return MS_OK;
}

/* A member's metrics from its statistics, then the criteria. */
static ms_status member_finish(ms_eval_runner *r, const case_run *c, case_member *mb,
                               ms_error *e) {
  const ms_eval_plan_def *p = &r->plan->def;
  const design_data *dd = &r->designs[mb->cs->design];
  int is_mob = c->mb_sys != NULL;
  for (int m = 0; m < c->n_modules; m++) {
    ms_dp_summary sum;
    ms_dp_metrics_summary(mb->metrics[m], &sum);
    ms_eval_summary_metrics(&sum, is_mob ? dd->mb.modules[m].name : NULL, mb->out);
  }
  if (is_mob) ms_eval_mob_stats_metrics(&mb->mstats, &dd->mb, mb->out);
  const member_meas *mm = mb->meas;
  if (is_mob) {
    ms_meas_mob_result *mr = malloc(sizeof *mr);
    if (!mr) return ms_error_set(e, MS_ERR_NOMEM, "out of memory for the measures' results");
    ms_meas_mob_result_of(&mm->mob, mr);
    for (int m = 0; m < c->n_modules; m++)
      module_meas_metrics(&mr->module[m], &mm->ctl[m], mm->ev[m], mm->n_ev[m],
                          dd->mb.modules[m].name, mb->out);
    mob_meas_metrics(mr, c->n_modules, mb->out);
    free(mr);
  } else {
    ms_meas_dp_result dr;
    ms_meas_dp_result_of(&mm->dp, &dr);
    module_meas_metrics(&dr, &mm->ctl[0], mm->ev[0], mm->n_ev[0], NULL, mb->out);
  }
  return apply_criteria(&p->criteria, mb->out, e);
}

ms_status eval_group_run(ms_eval_runner *r, const ms_eval_case *const *cases, int n,
                         ms_eval_result *outs, ms_status *status, ms_error *errs) {
  case_member mem[MS_EVAL_MAX_GROUP];
  case_run c;
  ms_error e;
  ms_dp_handles dh;
  ms_mb_handles mh;
  if (n < 1 || n > MS_EVAL_MAX_GROUP) return MS_ERR_ARG;
  memset(&c, 0, sizeof c);
  memset(mem, 0, sizeof mem);
  ms_error_clear(&e);
  c.mem = mem, c.n_mem = n;
  for (int i = 0; i < n; i++) {
    mem[i].cs = cases[i], mem[i].out = &outs[i], mem[i].failed = 1;
    outs[i].n_metrics = 0, outs[i].n_samples = 0, outs[i].sim_time = 0, outs[i].steps = 0;
  }
  ms_status st = group_setup(r, &c, &dh, &mh, &e, &e);
  if (st == MS_OK) {
    for (int i = 0; i < n; i++) mem[i].failed = 0;
    st = run_members(r, &c, &dh, &mh, &e);
  }
  ms_status worst = MS_OK;
  for (int i = 0; i < n; i++) {
    ms_status si = mem[i].failed ? (st != MS_OK ? st : MS_ERR_RUNTIME) : MS_OK;
    ms_error ei;
    ms_error_clear(&ei);
    if (si == MS_OK && (si = member_finish(r, &c, &mem[i], &ei)) != MS_OK)
      ms_error_set(&errs[i], si, "%s", ei.message);
    else if (si != MS_OK)
      ms_error_set(&errs[i], si, "%s", e.message);
    status[i] = si;
    if (si != MS_OK && worst == MS_OK) worst = si;
  }
  case_free(&c);
  return worst;
}

ms_status ms_eval_case_run(ms_eval_runner *r, const ms_eval_case *cs, ms_eval_result *out,
                           ms_error *err) {
  ms_status st = MS_OK;
  ms_error e;
  ms_error_clear(&e);
  eval_group_run(r, &cs, 1, out, &st, &e);
  if (st != MS_OK) ms_error_set(err, st, "%s", e.message);
  return st;
}
