/* DP capability, Level 3 style: each row of the environment table held or not by a
 * time-domain simulation of the module on its whole DP system, rows searched by
 * bisection direction by direction (eval_capability.h, docs/capability.md). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <mobshift/eval_capability.h>

#include "base/ms_math.h"

ms_cap_td_def ms_cap_td_def_default(void) {
  ms_cap_td_def d;
  memset(&d, 0, sizeof d);
  d.duration = 2400.0;
  d.warmup = 600.0;
  d.ramp = 300.0;
  d.dt = 0.5;
  d.radial_limit = 10.0;
  d.heading_limit_deg = 2.0;
  d.seed = 1;
  d.wave_frequencies = 60;
  return d;
}

static ms_status check_td(const ms_cap_td_def *td, ms_error *err) {
  if (!(td->dt > 0) || !isfinite(td->dt))
    return ms_error_set(err, MS_ERR_ARG, "capability: dt must be > 0 s, got %g", td->dt);
  if (!(td->ramp >= 0) || !(td->warmup >= td->ramp) || !(td->duration > td->warmup) ||
      !isfinite(td->duration))
    return ms_error_set(err, MS_ERR_ARG,
                        "capability: need 0 <= ramp (%g s) <= warm-up (%g s) < duration (%g s)",
                        td->ramp, td->warmup, td->duration);
  if (td->duration / td->dt > 1e8)
    return ms_error_set(err, MS_ERR_ARG, "capability: %g s at dt %g s is too many steps",
                        td->duration, td->dt);
  if (!(td->radial_limit > 0) || !(td->heading_limit_deg > 0) || !isfinite(td->radial_limit) ||
      !isfinite(td->heading_limit_deg))
    return ms_error_set(err, MS_ERR_ARG,
                        "capability: the radial (%g m) and heading (%g deg) limits must be > 0",
                        td->radial_limit, td->heading_limit_deg);
  if (td->wave_frequencies < 2 || td->wave_frequencies > 1000)
    return ms_error_set(err, MS_ERR_ARG, "capability: %d wave frequencies (2..1000)",
                        td->wave_frequencies);
  return MS_OK;
}

/* The failure group as the scenario's one command at t = 0. */
static ms_status failure_command(const ms_dp_def *dp, const ms_cap_def *def,
                                 ms_scenario_def *sc, ms_error *err) {
  if (def->failure == MS_CAP_FAILURE_NONE) return MS_OK;
  int found = 0;
  if (def->failure == MS_CAP_FAILURE_BUS)
    for (int b = 0; b < dp->n_buses; b++)
      found |= !strcmp(dp->buses[b].name, def->failure_device);
  else
    for (int i = 0; i < dp->n_thrusters; i++)
      found |= !strcmp(dp->thrusters[i].name, def->failure_device);
  if (!found)
    return ms_error_set(err, MS_ERR_ARG, "capability: failure %s:%s: %s has no such %s",
                        ms_cap_failure_name(def->failure), def->failure_device, dp->source,
                        def->failure == MS_CAP_FAILURE_BUS ? "bus" : "thruster");
  ms_scen_command_def *c = &sc->commands[0];
  memset(c, 0, sizeof *c);
  c->at = 0.0;
  c->command = MS_CMD_FAIL;
  c->failure = def->failure == MS_CAP_FAILURE_BUS ? MS_FAIL_BLACKOUT : MS_FAIL_STOPPED;
  memcpy(c->target, def->failure_device, sizeof c->target);
  c->target[sizeof c->target - 1] = 0;
  sc->n_commands = 1;
  return MS_OK;
}

/* The environment of one row coming from dir_deg (from the bow = from north, the
 * module heading north): wind from there with Davenport gusts, a long-crested JONSWAP
 * sea and the current both going away from there. */
static ms_mob_env_def row_env(const ms_cap_env_row *row, double dir_deg, double gamma,
                              const ms_cap_td_def *td) {
  ms_mob_env_def e = ms_mob_env_def_default();
  snprintf(e.name, sizeof e.name, "Beaufort %d from %.0f deg", row->beaufort, dir_deg);
  e.seed = td->seed;
  double away = fmod(dir_deg + 180.0, 360.0);
  e.wind.speed = row->wind;
  e.wind.direction_deg = dir_deg;
  e.current.speed = row->current;
  e.current.direction_deg = away;
  e.waves.sea_state = 0;
  e.waves.hs = row->hs;
  e.waves.tp = row->hs > 0 ? row->tp : 10.0;
  e.waves.gamma = gamma;
  e.waves.spectrum = MS_SPECTRUM_JONSWAP;
  e.waves.direction_deg = away;
  e.waves.spreading = MS_SPREAD_NONE;
  e.waves.frequencies = td->wave_frequencies;
  e.waves.directions = 1;
  return e;
}

typedef struct td_run {
  int held;
  double max_radial, max_heading; /* [m], [rad] */
  long steps;
} td_run;

/* One simulation: stops early once the criterion is broken. Errors of the run itself
 * (a divergence) make the row not held; errors building it are returned. */
static ms_status simulate_row(const ms_mob_module *mod, const ms_dp_def *dp,
                              const ms_scenario_def *sc, const ms_mob_env_def *ed,
                              const ms_cap_td_def *td, td_run *run, ms_error *err) {
  memset(run, 0, sizeof *run);
  ms_mob_env *env = NULL;
  ms_dp_system *sys = NULL;
  ms_world *w = NULL;
  ms_status st = ms_mob_env_create(ed, &env, err);
  if (st == MS_OK) st = ms_dp_system_create(mod, env, dp, sc, td->dt, &sys, err);
  if (st == MS_OK) {
    ms_world_def wd = ms_dp_system_world_def(sys, (uint64_t)td->seed);
    w = ms_world_create(ms_dp_system_model(sys), &wd, err);
    if (!w) st = err->status != MS_OK ? err->status : MS_ERR_NOMEM;
  }
  ms_dp_handles h;
  if (st == MS_OK) st = ms_dp_system_add(sys, w, &h, err);
  if (st == MS_OK && ms_world_settle(w) != MS_OK)
    st = ms_error_set(err, MS_ERR_RUNTIME, "capability: %s", ms_world_error(w));
  if (st == MS_OK) {
    const long n = (long)floor(td->duration / td->dt + 0.5);
    const double hlim = td->heading_limit_deg * MS_DEG;
    run->held = 1;
    ms_dp_output o;
    for (long k = 1; k <= n && run->held; k++) {
      run->steps++;
      if (ms_world_step(w) != MS_OK || ms_dp_system_output(sys, w, &h, &o) != MS_OK ||
          !isfinite(o.radial_error) || !isfinite(o.heading_error)) {
        run->held = 0; /* diverged or failed: not held */
        break;
      }
      if (ms_world_time(w) < td->warmup - 1e-9 * td->dt) continue;
      run->max_radial = fmax(run->max_radial, o.radial_error);
      run->max_heading = fmax(run->max_heading, fabs(o.heading_error));
      run->held = run->max_radial <= td->radial_limit && run->max_heading <= hlim;
    }
  }
  ms_world_free(w);
  ms_dp_system_free(sys);
  ms_mob_env_free(env);
  return st;
}

static void fill_row(ms_cap_td_point *p, const ms_cap_env_row *rows, int r, const td_run *run) {
  p->row.highest_row = r;
  p->row.beaufort = -1;
  if (r < 0) return;
  const ms_cap_env_row *row = &rows[r];
  p->row.beaufort = row->beaufort;
  p->row.wind = row->wind, p->row.hs = row->hs, p->row.tp = row->tp;
  p->row.current = row->current;
  p->max_radial = run->max_radial;
  p->max_heading_deg = run->max_heading / MS_DEG;
}

/* Bisection over the rows for one direction: lo is held (-1: nothing yet), hi fails
 * (n_rows: beyond the table). */
static ms_status search_direction(const ms_mob_module *mod, const ms_dp_def *dp,
                                  const ms_cap_def *def, const ms_cap_td_def *td,
                                  const ms_cap_env_row *rows, int n_rows,
                                  const ms_scenario_def *sc, ms_cap_td_point *p, long *steps,
                                  ms_error *err) {
  int lo = -1, hi = n_rows;
  td_run best = {0};
  while (hi - lo > 1) {
    int mid = lo + (hi - lo) / 2;
    ms_mob_env_def ed = row_env(&rows[mid], p->row.direction_deg, def->jonswap_gamma, td);
    td_run run;
    ms_status st = simulate_row(mod, dp, sc, &ed, td, &run, err);
    p->runs++;
    *steps += run.steps;
    if (st != MS_OK) return st;
    if (run.held)
      lo = mid, best = run;
    else
      hi = mid;
  }
  fill_row(p, rows, lo, &best);
  return MS_OK;
}

ms_status ms_cap_module_td(const ms_mob_module *mod, const ms_dp_def *dp, const ms_cap_def *def,
                           const ms_cap_td_def *td, ms_cap_td_progress progress, void *user,
                           ms_cap_td_result *out, ms_error *err) {
  if (!mod || !dp || !def || !td || !out)
    return ms_error_set(err, MS_ERR_ARG, "capability: NULL argument");
  ms_status st = check_td(td, err);
  if (st != MS_OK) return st;
  if (def->failure < 0 || def->failure >= MS_CAP_FAILURE_COUNT)
    return ms_error_set(err, MS_ERR_ARG, "capability: failure kind %d out of range",
                        (int)def->failure);
  if (!(def->jonswap_gamma >= 1) || !isfinite(def->jonswap_gamma))
    return ms_error_set(err, MS_ERR_ARG, "capability: jonswap_gamma must be >= 1, got %g",
                        def->jonswap_gamma);
  int n_rows = def->n_rows;
  const ms_cap_env_row *rows = def->rows ? def->rows : ms_cap_dnv_table(&n_rows);
  if (n_rows < 1 || n_rows > MS_CAP_MAX_ROWS)
    return ms_error_set(err, MS_ERR_ARG, "capability: %d table rows (1..%d)", n_rows,
                        MS_CAP_MAX_ROWS);
  ms_scenario_def *sc = malloc(sizeof *sc);
  if (!sc) return ms_error_set(err, MS_ERR_NOMEM, "capability: out of memory");
  *sc = ms_scenario_def_default();
  snprintf(sc->name, sizeof sc->name, "capability, failure %s%s%s",
           ms_cap_failure_name(def->failure), def->failure_device[0] ? ":" : "",
           def->failure_device);
  sc->ramp = td->ramp;
  st = failure_command(dp, def, sc, err);
  memset(out, 0, sizeof *out);
  out->n = MS_CAP_DIRECTIONS, out->n_rows = n_rows;
  for (int d = 0; d < MS_CAP_DIRECTIONS && st == MS_OK; d++) {
    ms_cap_td_point *p = &out->points[d];
    p->row.direction_deg = 10.0 * d;
    st = search_direction(mod, dp, def, td, rows, n_rows, sc, p, &out->steps, err);
    if (st == MS_OK && progress && progress(user, d + 1, MS_CAP_DIRECTIONS))
      st = ms_error_set(err, MS_ERR_CALLBACK, "capability: stopped after %d directions", d + 1);
  }
  free(sc);
  return st;
}
