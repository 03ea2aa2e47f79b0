/* The DP system of one module: compiles the DP system file and the scenario into the
 * devices', device control's and controller's descriptions, builds their native types
 * into one kernel model beside the Module, and creates and wires the components of a
 * world (dp.h has the picture). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/ms_math.h"
#include "mob/dp_internal.h"
#include "mob/platform/platform_internal.h"

int dp_add_var(ms_type *t, const char *name, ms_var_role role, unsigned flags, const char *unit,
               double def) {
  int i = ms_type_add_var(t, name, MS_VAR_NUMBER, role, flags);
  if (i >= 0) {
    ms_type_set_var_unit(t, i, unit);
    ms_type_set_var_default(t, i, def);
  }
  return i;
}

ms_status dp_model_error(const ms_dp_system *s, ms_error *err, const char *what) {
  return ms_error_set(err, MS_ERR_STATE, "dp system: %s: %s", what, ms_model_error(s->model));
}

/* ------------------------------------------------------------- compilation -- */

static int bus_index(const ms_dp_def *dp, const char *name) {
  for (int b = 0; b < dp->n_buses; b++)
    if (!strcmp(dp->buses[b].name, name)) return b;
  return -1;
}

static ms_status compile_devices(ms_dp_system *s, ms_error *err) {
  const ms_dp_def *dp = s->dp;
  ms_status st;
  s->n_thr = dp->n_thrusters;
  for (int i = 0; i < s->n_thr; i++) {
    const ms_dp_thruster_def *f = &dp->thrusters[i];
    ms_thruster_def *d = &s->thr[i];
    *d = ms_thruster_def_default();
    d->kind = (ms_thruster_kind)f->kind;
    snprintf(d->name, sizeof d->name, "%s", f->name);
    d->x = f->position[0], d->y = f->position[1], d->z = f->position[2];
    d->angle = ms_wrap_pi(f->angle_deg * MS_DEG);
    d->t_max_pos = f->t_max, d->t_max_neg = f->t_max_neg;
    d->tau = f->time_constant;
    d->rate = f->rate_deg * MS_DEG;
    d->k_azimuth = f->k_azimuth;
    d->n_sectors = f->n_sectors;
    for (int k = 0; k < f->n_sectors; k++) {
      d->sectors[k].from = ms_wrap_pi(f->sectors[k].from_deg * MS_DEG);
      d->sectors[k].to = ms_wrap_pi(f->sectors[k].to_deg * MS_DEG);
    }
    d->loss = f->loss;
    d->p_rated = f->p_rated;
    d->t_rated = f->t_rated > 0 ? f->t_rated : f->t_max;
    d->p_idle = f->p_idle;
    d->bus = bus_index(dp, f->bus);
    if ((st = ms_thruster_check(d, err)) != MS_OK)
      return ms_error_set(err, st, "%s: thrusters[%d]: %s", dp->source, i, err->message);
  }
  s->power.n_buses = dp->n_buses;
  for (int b = 0; b < dp->n_buses; b++) {
    ms_bus_def *d = &s->power.bus[b];
    snprintf(d->name, sizeof d->name, "%s", dp->buses[b].name);
    d->n_generators = dp->buses[b].n_generators;
    memcpy(d->capacity, dp->buses[b].generators, sizeof d->capacity);
    d->base_load = dp->buses[b].base_load;
  }
  if ((st = ms_power_check(&s->power, err)) != MS_OK)
    return ms_error_set(err, st, "%s: buses: %s", dp->source, err->message);
  return MS_OK;
}

/* The position references' antennas are named points of the module. */
static int module_point(const ms_mob_module_def *md, const char *name) {
  for (int q = 0; q < md->n_points; q++)
    if (!strcmp(md->points[q].name, name)) return q;
  return -1;
}

static ms_status compile_sensors(ms_dp_system *s, ms_error *err) {
  const ms_dp_def *dp = s->dp;
  const ms_mob_module_def *md = ms_mob_module_def_of(s->mod);
  ms_status st;
  s->n_posref = dp->n_posrefs, s->n_gyro = dp->n_gyros, s->n_wind = dp->n_wind_sensors;
  for (int i = 0; i < s->n_posref; i++) {
    const ms_dp_posref_def *f = &dp->posrefs[i];
    ms_posref_def *d = &s->posref[i];
    *d = ms_posref_def_default();
    d->kind = (ms_posref_kind)f->kind;
    snprintf(d->name, sizeof d->name, "%s", f->name);
    d->sigma = f->sigma, d->bias_sigma = f->bias_sigma, d->bias_tau = f->bias_time;
    d->period = f->period;
    d->dropout_rate = f->dropout_rate, d->dropout_duration = f->dropout_duration;
    int q = s->posref_point[i] = module_point(md, f->point);
    if (q < 0)
      return ms_error_set_at(err, MS_ERR_SCHEMA, dp->source, f->point_line, f->point_col,
                             "position_references[%d].point: no point named '%s' in the "
                             "module file %s (its points: the antennas)",
                             i, f->point, md->source);
    memcpy(d->point, md->points[q].position, sizeof d->point);
    if ((st = ms_posref_check(d, err)) != MS_OK)
      return ms_error_set(err, st, "%s: position_references[%d]: %s", dp->source, i,
                          err->message);
  }
  for (int i = 0; i < s->n_gyro; i++) {
    const ms_dp_gyro_def *f = &dp->gyros[i];
    ms_gyro_def *d = &s->gyro[i];
    *d = ms_gyro_def_default();
    snprintf(d->name, sizeof d->name, "%s", f->name);
    d->sigma = f->sigma_deg * MS_DEG, d->bias_sigma = f->bias_sigma_deg * MS_DEG;
    d->bias_tau = f->bias_time, d->period = f->period;
    d->dropout_rate = f->dropout_rate, d->dropout_duration = f->dropout_duration;
    if ((st = ms_gyro_check(d, err)) != MS_OK)
      return ms_error_set(err, st, "%s: gyros[%d]: %s", dp->source, i, err->message);
  }
  for (int i = 0; i < s->n_wind; i++) {
    const ms_dp_wind_sensor_def *f = &dp->wind_sensors[i];
    ms_wind_sensor_def *d = &s->wind[i];
    *d = ms_wind_sensor_def_default();
    snprintf(d->name, sizeof d->name, "%s", f->name);
    d->speed_sigma = f->speed_sigma, d->dir_sigma = f->dir_sigma_deg * MS_DEG;
    d->period = f->period;
    d->dropout_rate = f->dropout_rate, d->dropout_duration = f->dropout_duration;
    memcpy(d->point, f->point, sizeof d->point);
    if ((st = ms_wind_sensor_check(d, err)) != MS_OK)
      return ms_error_set(err, st, "%s: wind_sensors[%d]: %s", dp->source, i, err->message);
  }
  return MS_OK;
}

/* Voting, observer and allocation from the file (the module's M and D for the
 * observer's model). */
static ms_status compile_devctl(ms_dp_system *s, ms_error *err) {
  const ms_dp_def *dp = s->dp;
  ms_status st;
  ms_vote_def *v = &s->vote;
  *v = ms_vote_def_default();
  const ms_dp_voting_def *fv = &dp->voting;
  v->hold_time = fv->hold_time, v->reentry_samples = fv->reentry_samples;
  v->stale_time = fv->stale_time, v->frozen_samples = fv->frozen_samples;
  v->jump_k = fv->jump_k, v->jump_min = fv->jump_min;
  v->drift_window = fv->drift_window, v->drift_threshold = fv->drift_threshold;
  v->noise_window = fv->noise_window, v->noise_k = fv->noise_k;
  v->gyro_threshold = fv->gyro_threshold_deg * MS_DEG;
  if ((st = ms_vote_def_check(v, err)) != MS_OK)
    return ms_error_set(err, st, "%s: voting: %s", dp->source, err->message);

  const ms_dp_observer_def *fo = &dp->observer;
  ms_observer_def od = ms_observer_def_default();
  od.kind = fo->kind == MS_DP_OBSERVER_EKF ? MS_OBSERVER_EKF : MS_OBSERVER_PASSIVE;
  memcpy(od.m, s->m, sizeof od.m);
  memcpy(od.d, s->d, sizeof od.d);
  for (int i = 0; i < 3; i++) {
    od.omega0[i] = MS_TWO_PI / fo->wave_period[i];
    od.zeta[i] = fo->wave_zeta[i];
    od.zeta_n[i] = fo->notch_zeta[i];
    od.omega_c[i] = MS_TWO_PI / fo->cutoff_period[i];
    od.t_b[i] = fo->bias_time[i];
    od.q_bias[i] = fo->bias_force_sigma[i] * fo->bias_force_sigma[i];
  }
  od.r[0] = od.r[1] = fo->position_sigma * fo->position_sigma;
  od.r[2] = pow(fo->heading_sigma_deg * MS_DEG, 2);
  od.h_max = fo->max_substep;
  if ((st = ms_observer_compile(&od, &s->obs, err)) != MS_OK)
    return ms_error_set(err, st, "%s: observer: %s", dp->source, err->message);

  ms_alloc_def ad;
  dp_alloc_def(dp, &ad);
  if ((st = ms_alloc_compile(&ad, &s->alloc, err)) != MS_OK)
    return ms_error_set(err, st, "%s: allocation: %s", dp->source, err->message);
  return MS_OK;
}

/* The allocation works in force on the hull: thrust limits and rates times the loss. */
void dp_alloc_def(const ms_dp_def *dp, ms_alloc_def *ad) {
  *ad = ms_alloc_def_default();
  ad->n = dp->n_thrusters;
  ad->n_buses = dp->n_buses;
  ad->method = dp->allocation.method == MS_DP_ALLOC_PSEUDO_INVERSE ? MS_ALLOC_PSEUDO_INVERSE
               : dp->allocation.method == MS_DP_ALLOC_EXTENDED   ? MS_ALLOC_EXTENDED
                                                                 : MS_ALLOC_QP;
  memcpy(ad->slack_weight, dp->allocation.slack_weight, sizeof ad->slack_weight);
  ad->polygon_sides = dp->allocation.polygon_sides;
  ad->max_iterations = dp->allocation.max_iterations;
  for (int i = 0; i < dp->n_thrusters; i++) {
    const ms_dp_thruster_def *f = &dp->thrusters[i];
    ms_alloc_thruster_def *a = &ad->thrusters[i];
    *a = ms_alloc_thruster_def_default();
    a->kind = f->kind == MS_THRUSTER_AZIMUTH  ? MS_ALLOC_AZIMUTH
              : f->kind == MS_THRUSTER_TUNNEL ? MS_ALLOC_TUNNEL
                                              : MS_ALLOC_FIXED;
    a->x = f->position[0], a->y = f->position[1];
    a->angle = ms_wrap_pi(f->angle_deg * MS_DEG);
    a->t_max_pos = f->loss * f->t_max, a->t_max_neg = f->loss * f->t_max_neg;
    a->rate_thrust = f->loss * (f->rate_thrust > 0 ? f->rate_thrust : f->t_max / f->time_constant);
    a->rate_azimuth = f->kind == MS_THRUSTER_AZIMUTH ? f->rate_deg * MS_DEG : INFINITY;
    a->n_sectors = f->n_sectors;
    for (int k = 0; k < f->n_sectors; k++) {
      a->sectors[k][0] = ms_wrap_pi(f->sectors[k].from_deg * MS_DEG);
      a->sectors[k][1] = ms_wrap_pi(f->sectors[k].to_deg * MS_DEG);
    }
    a->p_rated = f->p_rated;
    a->t_rated = f->loss * (f->t_rated > 0 ? f->t_rated : f->t_max);
    a->bus = bus_index(dp, f->bus);
    a->weight = f->weight;
  }
}

/* The reference model for set points (index 0) and one per move command (1 + k). */
static ms_status compile_refmodel(const ms_dp_system *s, const ms_scenario_def *scen,
                                  const ms_scen_command_def *move, ms_refmodel *out,
                                  ms_error *err) {
  const ms_dp_manoeuvre_def *f = &s->dp->controller.manoeuvring;
  ms_refmodel_def d = ms_refmodel_def_default();
  for (int i = 0; i < 3; i++) {
    d.omega[i] = MS_TWO_PI / f->filter_period[i];
    d.zeta[i] = f->filter_zeta[i];
  }
  d.speed_max = move && move->speed > 0 ? move->speed : f->speed;
  /* set points after a transit start from its speed: the reference must be able to */
  for (int k = 0; !move && k < scen->n_commands; k++)
    if (scen->commands[k].command == MS_CMD_TRANSIT && scen->commands[k].speed > d.speed_max)
      d.speed_max = scen->commands[k].speed;
  d.accel_max = f->acceleration;
  d.rate_max = f->turn_rate_deg * MS_DEG;
  d.yaw_accel_max = f->turn_accel_deg * MS_DEG;
  d.radius = f->radius;
  d.heading_tol = f->heading_tolerance_deg * MS_DEG;
  if (move) {
    d.n_waypoints = move->n_waypoints;
    for (int k = 0; k < move->n_waypoints; k++) {
      d.waypoints[k][0] = move->waypoints[k].north;
      d.waypoints[k][1] = move->waypoints[k].east;
      d.waypoints[k][2] = ms_wrap_pi(move->waypoints[k].heading_deg * MS_DEG);
    }
  }
  return ms_refmodel_compile(&d, out, err);
}

static ms_status compile_control(ms_dp_system *s, ms_error *err) {
  const ms_dp_controller_def *f = &s->dp->controller;
  const char *src = s->dp->source;
  ms_status st;
  ms_pid_def pd = ms_pid_def_default();
  for (int i = 0; i < 3; i++) {
    pd.t_n[i] = f->natural_period[i];
    pd.zeta[i] = f->damping[i];
    pd.integral_limit[i] = f->integral_limit[i];
  }
  pd.ki_factor = f->ki_factor;
  pd.wind_ff = f->wind_feedforward;
  if ((st = ms_pid_compile(&pd, s->m, s->d, &s->pid, err)) != MS_OK)
    return ms_error_set(err, st, "%s: controller: %s", src, err->message);
  ms_transit_def td = ms_transit_def_default();
  for (int i = 0; i < 3; i++) {
    td.t_n[i] = f->transit.natural_period[i];
    td.zeta[i] = f->transit.damping[i];
    td.integral_limit[i] = f->integral_limit[i];
  }
  td.wind_ff = f->wind_feedforward;
  if ((st = ms_transit_compile(&td, s->m, s->d, &s->transit, err)) != MS_OK)
    return ms_error_set(err, st, "%s: controller.transit: %s", src, err->message);
  if (f->kind == MS_DP_CONTROLLER_PLUGIN) {
    const char *names[MS_DP_MAX_PARAMS];
    double values[MS_DP_MAX_PARAMS];
    for (int i = 0; i < f->n_params; i++) names[i] = f->params[i].name, values[i] = f->params[i].value;
    ms_controller_params p;
    memset(&p, 0, sizeof p);
    p.n = f->n_params, p.names = names, p.values = values, p.dt = s->dt;
    memcpy(p.M, s->m, sizeof p.M);
    memcpy(p.D, s->d, sizeof p.D);
    if ((st = ms_controller_plugin_load(f->plugin, &p, &s->plugin, err)) != MS_OK) return st;
  }
  return MS_OK;
}

/* The open event of a controller mode, a thruster failure, a sensor failure. */
static const char *const thruster_event[] = {"repair", "fail_stopped", "fail_stuck",
                                             "fail_runaway", "fail_azimuth_stuck"};

static const char *device_kind_name(int device) {
  return device == DP_DEV_THRUSTER ? "thruster"
         : device == DP_DEV_BUS    ? "bus"
         : device == DP_DEV_WIND   ? "wind sensor"
                                   : "sensor";
}

/* The device a command names. */
static void find_device(const ms_dp_def *dp, const char *name, dp_command *r) {
  for (int i = 0; i < dp->n_thrusters; i++)
    if (!strcmp(dp->thrusters[i].name, name)) r->device = DP_DEV_THRUSTER, r->index = i;
  for (int i = 0; i < dp->n_buses; i++)
    if (!strcmp(dp->buses[i].name, name)) r->device = DP_DEV_BUS, r->index = i;
  for (int i = 0; i < dp->n_posrefs; i++)
    if (!strcmp(dp->posrefs[i].name, name)) r->device = DP_DEV_POSREF, r->index = i;
  for (int i = 0; i < dp->n_gyros; i++)
    if (!strcmp(dp->gyros[i].name, name)) r->device = DP_DEV_GYRO, r->index = i;
  for (int i = 0; i < dp->n_wind_sensors; i++)
    if (!strcmp(dp->wind_sensors[i].name, name)) r->device = DP_DEV_WIND, r->index = i;
}

/* The event a failure of a device synchronises with; 0 if the device cannot fail so. */
static int failure_event(int device, int f, char *event, size_t n) {
  if (device == DP_DEV_THRUSTER) {
    if (f < MS_FAIL_STOPPED || f > MS_FAIL_AZIMUTH_STUCK) return 0;
    snprintf(event, n, "%s", thruster_event[1 + f - MS_FAIL_STOPPED]);
    return 1;
  }
  if (device == DP_DEV_BUS) return f == MS_FAIL_BLACKOUT && snprintf(event, n, "blackout") > 0;
  int ok = f >= MS_FAIL_FROZEN && f <= MS_FAIL_JUMP;
  if (device == DP_DEV_WIND) ok = f == MS_FAIL_FROZEN || f == MS_FAIL_DROPOUT || f == MS_FAIL_DRIFT;
  if (ok) snprintf(event, n, "fail_%s", ms_failure_name((ms_failure_kind)f));
  return ok;
}

/* Command k of the scenario: its target and event, checked against the DP system.
 * tripped[] follows the generators the commands trip, so the trip of a bus's last
 * generator blacks the bus out. */
static ms_status resolve_command(const ms_dp_system *s, const ms_scenario_def *scen, int k,
                                 unsigned tripped[], dp_command *r, ms_error *err) {
  const ms_scen_command_def *c = &scen->commands[k];
  const ms_dp_def *dp = s->dp;
  const char *src = scen->source;
  const dp_mob_hook *hook = s->hook;
  r->def = c, r->device = DP_DEV_NONE, r->index = k, r->module = 0, r->mob_kind = 0;
  r->event[0] = '\0';
  if (c->module[0]) {
    r->module = hook ? hook->module_index(hook->ctx, c->module) : -1;
    if (r->module < 0)
      return ms_error_set_at(err, MS_ERR_SCHEMA, src, c->line, c->col,
                             hook ? "commands[%d].module: no module named '%s' in the MOB"
                                  : "commands[%d].module: '%s': modules are named in a MOB "
                                    "run only (kind: mob)",
                             k, c->module);
  }
  switch ((ms_scen_command)c->command) {
  case MS_CMD_ASSEMBLE:
  case MS_CMD_HOLD:
  case MS_CMD_DISASSEMBLE:
  case MS_CMD_REJOIN:
    if (!hook)
      return ms_error_set_at(err, MS_ERR_SCHEMA, src, c->line, c->col,
                             "commands[%d]: %s is a command of a MOB run (kind: mob)", k,
                             ms_scen_command_name((ms_scen_command)c->command));
    r->device = DP_DEV_SCENARIO;
    if (c->command == MS_CMD_ASSEMBLE || c->command == MS_CMD_HOLD)
      snprintf(r->event, sizeof r->event, "%s", ms_scen_command_name((ms_scen_command)c->command));
    else
      snprintf(r->event, sizeof r->event, "%s_%d",
               ms_scen_command_name((ms_scen_command)c->command), r->module + 1);
    return MS_OK;
  case MS_CMD_SET_POINT:
  case MS_CMD_HEADING: snprintf(r->event, sizeof r->event, "station_keeping"); return MS_OK;
  case MS_CMD_MOVE: snprintf(r->event, sizeof r->event, "manoeuvring"); return MS_OK;
  case MS_CMD_TRANSIT: snprintf(r->event, sizeof r->event, "transit"); return MS_OK;
  case MS_CMD_MODE:
    snprintf(r->event, sizeof r->event, "%s", ms_controller_mode_name((ms_controller_mode)c->mode));
    if (c->mode == MS_CONTROL_PLUGIN && !s->plugin)
      return ms_error_set_at(err, MS_ERR_SCHEMA, src, c->line, c->col,
                             "commands[%d]: mode plugin, but %s has no controller plug-in", k,
                             dp->source);
    return MS_OK;
  default: break;
  }
  find_device(dp, c->target, r);
  if (r->device == DP_DEV_NONE && hook &&
      (r->mob_kind = hook->device(hook->ctx, c->target, &r->index)) > 0) {
    r->device = DP_DEV_MOB;
    int f = c->command == MS_CMD_REPAIR ? -1 : c->command == MS_CMD_FAIL ? c->failure : -2;
    if (f == -2 || !hook->failure_event(hook->ctx, r->mob_kind, f, r->event, sizeof r->event))
      return ms_error_set_at(err, MS_ERR_SCHEMA, src, c->line, c->col,
                             "commands[%d]: '%s' cannot take this command%s%s", k, c->target,
                             c->command == MS_CMD_FAIL ? " with failure " : "",
                             c->command == MS_CMD_FAIL ? ms_failure_name((ms_failure_kind)c->failure) : "");
    return MS_OK;
  }
  if (r->device == DP_DEV_NONE)
    return ms_error_set_at(err, MS_ERR_SCHEMA, src, c->line, c->col,
                           "commands[%d].target: no device named '%s' in %s", k, c->target,
                           dp->source);
  if (c->command == MS_CMD_GENERATOR_TRIP) {
    if (r->device != DP_DEV_BUS || c->generator >= dp->buses[r->index].n_generators)
      return ms_error_set_at(err, MS_ERR_SCHEMA, src, c->line, c->col,
                             "commands[%d]: generator_trip needs a bus and one of its "
                             "generators (0..%d)",
                             k, r->device == DP_DEV_BUS ? dp->buses[r->index].n_generators - 1 : 0);
    unsigned all = (1u << dp->buses[r->index].n_generators) - 1u;
    tripped[r->index] |= 1u << c->generator;
    if ((tripped[r->index] & all) == all) snprintf(r->event, sizeof r->event, "blackout");
    return MS_OK;
  }
  if (c->command == MS_CMD_REPAIR) {
    if (r->device == DP_DEV_BUS) tripped[r->index] = 0;
    snprintf(r->event, sizeof r->event, "%s", r->device == DP_DEV_BUS ? "restore" : "repair");
    return MS_OK;
  }
  if (!failure_event(r->device, c->failure, r->event, sizeof r->event))
    return ms_error_set_at(err, MS_ERR_SCHEMA, src, c->line, c->col,
                           "commands[%d].failure: a %s cannot fail '%s'", k,
                           device_kind_name(r->device), ms_failure_name((ms_failure_kind)c->failure));
  return MS_OK;
}

/* The scenario's commands, after an implicit first mode command when the scenario
 * starts the controller in a mode other than station keeping, and its reference
 * models (set points; each move's path). */
ms_status dp_prog_compile(const ms_dp_system *s, const ms_scenario_def *scen, dp_scen_prog *p,
                          ms_error *err) {
  unsigned tripped[MS_DP_MAX_BUSES] = {0};
  const char *src = s->dp->source;
  ms_status st;
  p->sys = s, p->scen = scen, p->n_cmd = 0;
  if (scen->n_commands < 0 || scen->n_commands > MS_DP_MAX_COMMANDS)
    return ms_error_set(err, MS_ERR_ARG, "dp system: %d scenario commands (0..%d)",
                        scen->n_commands, MS_DP_MAX_COMMANDS);
  if (scen->initial_mode != MS_CONTROL_STATION_KEEPING) {
    ms_scen_command_def *c = &p->initial_mode;
    memset(c, 0, sizeof *c);
    c->command = MS_CMD_MODE, c->mode = scen->initial_mode;
    dp_command *r = &p->cmd[p->n_cmd++];
    r->def = c, r->device = DP_DEV_NONE, r->index = -1;
    snprintf(r->event, sizeof r->event, "%s", ms_controller_mode_name((ms_controller_mode)c->mode));
    if (c->mode == MS_CONTROL_PLUGIN && !s->plugin)
      return ms_error_set(err, MS_ERR_SCHEMA, "%s: mode plugin, but %s has no controller plug-in",
                          scen->source, s->dp->source);
  }
  for (int k = 0; k < scen->n_commands; k++)
    if ((st = resolve_command(s, scen, k, tripped, &p->cmd[p->n_cmd++], err)) != MS_OK) return st;
  if ((st = compile_refmodel(s, scen, NULL, &p->ref[0], err)) != MS_OK)
    return ms_error_set(err, st, "%s: controller.manoeuvring: %s", src, err->message);
  for (int k = 0; k < scen->n_commands; k++) {
    const ms_scen_command_def *c = &scen->commands[k];
    if (c->command != MS_CMD_MOVE) continue;
    if (c->n_waypoints < 1 || c->n_waypoints > MS_DP_MAX_WAYPOINTS)
      return ms_error_set(err, MS_ERR_ARG, "dp system: scenario commands[%d]: %d waypoints", k,
                          c->n_waypoints);
    if ((st = compile_refmodel(s, scen, c, &p->ref[1 + k], err)) != MS_OK)
      return ms_error_set_at(err, st, scen->source, c->line, c->col, "commands[%d]: %s", k,
                             err->message);
  }
  return MS_OK;
}

/* The counts of a definition filled in C (a file's are bounded by its schema). */
static ms_status check_counts(const ms_dp_def *dp, const ms_scenario_def *sc, ms_error *err) {
  const struct {
    const char *what;
    int n, lo, hi;
  } c[] = {
      {"thrusters", dp->n_thrusters, 1, MS_DP_MAX_THRUSTERS},
      {"buses", dp->n_buses, 1, MS_DP_MAX_BUSES},
      {"position_references", dp->n_posrefs, 1, MS_DP_MAX_POSREFS},
      {"gyros", dp->n_gyros, 1, MS_DP_MAX_GYROS},
      {"wind_sensors", dp->n_wind_sensors, 0, MS_DP_MAX_WIND_SENSORS},
      {"controller.parameters", dp->controller.n_params, 0, MS_DP_MAX_PARAMS},
      {"scenario commands", sc->n_commands, 0, MS_DP_MAX_COMMANDS},
  };
  for (size_t i = 0; i < sizeof c / sizeof c[0]; i++)
    if (c[i].n < c[i].lo || c[i].n > c[i].hi)
      return ms_error_set(err, MS_ERR_ARG, "dp system: %d %s (%d..%d)", c[i].n, c[i].what,
                          c[i].lo, c[i].hi);
  for (int i = 0; i < dp->n_thrusters; i++)
    if (dp->thrusters[i].n_sectors < 0 || dp->thrusters[i].n_sectors > MS_DP_MAX_SECTORS)
      return ms_error_set(err, MS_ERR_ARG, "dp system: thrusters[%d]: %d forbidden sectors (0..%d)",
                          i, dp->thrusters[i].n_sectors, MS_DP_MAX_SECTORS);
  for (int b = 0; b < dp->n_buses; b++)
    if (dp->buses[b].n_generators < 1 || dp->buses[b].n_generators > MS_DP_MAX_GENERATORS)
      return ms_error_set(err, MS_ERR_ARG, "dp system: buses[%d]: %d generators (1..%d)", b,
                          dp->buses[b].n_generators, MS_DP_MAX_GENERATORS);
  for (int k = 0; k < sc->n_commands; k++)
    if (sc->commands[k].n_waypoints < 0 || sc->commands[k].n_waypoints > MS_DP_MAX_WAYPOINTS ||
        (sc->commands[k].command == MS_CMD_MOVE && sc->commands[k].n_waypoints < 1))
      return ms_error_set(err, MS_ERR_ARG, "dp system: scenario commands[%d]: %d waypoints", k,
                          sc->commands[k].n_waypoints);
  return MS_OK;
}

/* ------------------------------------------------------------------ system -- */

ms_status ms_dp_system_create(const ms_mob_module *mod, const ms_mob_env *env,
                              const ms_dp_def *dp, const ms_scenario_def *scen, double dt,
                              ms_dp_system **out, ms_error *err) {
  return ms_dp_system_create_ext(mod, env, dp, scen, dt, NULL, out, err);
}

/* Compiles the definitions and builds the types into model (s->model); the Scenario's
 * type too unless a MOB builds it later. */
static ms_status system_build(ms_dp_system *s, ms_model *model, int with_scenario,
                              ms_error *err) {
  const ms_platform *p = ms_mob_module_platform(s->mod);
  s->self = (dp_user){s, 0};
  memcpy(s->m, p->m, sizeof s->m);
  memcpy(s->d, p->dl, sizeof s->d);
  ms_status st;
  if (!(s->prog = calloc(1, sizeof *s->prog)))
    return ms_error_set(err, MS_ERR_NOMEM, "dp system: out of memory");
  if ((st = check_counts(s->dp, s->scen, err)) || (st = compile_devices(s, err)) ||
      (st = compile_sensors(s, err)) || (st = compile_devctl(s, err)) ||
      (st = compile_control(s, err)) || (st = dp_prog_compile(s, s->scen, s->prog, err)))
    return st;
  s->model = model;
  if ((st = ms_mob_system_create_in(s->model, s->mod, s->env, s->dt, &s->mob, err)) != MS_OK)
    return st;
  s->t_mod = ms_mob_system_module_type(s->mob);
  if ((st = dp_build_devices(s, err)) || (st = dp_build_sensors(s, err)) ||
      (st = dp_build_devctl(s, err)) || (st = dp_build_controller(s, err)))
    return st;
  return with_scenario ? dp_build_scenario(s, err) : MS_OK;
}

ms_status ms_dp_system_create_ext(const ms_mob_module *mod, const ms_mob_env *env,
                                  const ms_dp_def *dp, const ms_scenario_def *scen, double dt,
                                  const ms_dp_controller_builder *builder, ms_dp_system **out,
                                  ms_error *err) {
  ms_dp_system *s = NULL;
  if (mod && env && dp && scen && out) s = calloc(1, sizeof *s);
  if (!s && builder && builder->release) builder->release(builder->ctx);
  if (!mod || !env || !dp || !scen || !out)
    return ms_error_set(err, MS_ERR_ARG, "dp system: NULL argument");
  *out = NULL;
  if (!s) return ms_error_set(err, MS_ERR_NOMEM, "dp system: out of memory");
  if (builder) s->ext.builder = *builder; /* released by ms_dp_system_free */
  s->mod = mod, s->env = env, s->dp = dp, s->scen = scen, s->dt = dt;
  s->owns_model = 1;
  ms_model *model = ms_model_create();
  ms_status st;
  if (!model) {
    st = ms_error_set(err, MS_ERR_NOMEM, "dp system: out of memory");
    goto fail;
  }
  s->model = model;
  if ((st = system_build(s, model, 1, err)) || (st = dp_ext_finalize(s, err))) goto fail;
  *out = s;
  ms_error_clear(err);
  return MS_OK;
fail:
  ms_dp_system_free(s);
  return st;
}

ms_status dp_system_create_in(ms_model *model, const ms_mob_module *mod, const ms_mob_env *env,
                              const ms_dp_def *dp, const ms_scenario_def *scen, double dt,
                              const dp_mob_hook *hook, ms_dp_system **out, ms_error *err) {
  if (!model || !mod || !env || !dp || !scen || !out)
    return ms_error_set(err, MS_ERR_ARG, "dp system: NULL argument");
  *out = NULL;
  if (dp->controller.kind == MS_DP_CONTROLLER_SHIFT)
    return ms_error_set(err, MS_ERR_SCHEMA,
                        "%s: controller.kind: shift: a MOB's modules take builtin or plugin "
                        "controllers (a SHIFT supervisor may command them)",
                        dp->source);
  ms_dp_system *s = calloc(1, sizeof *s);
  if (!s) return ms_error_set(err, MS_ERR_NOMEM, "dp system: out of memory");
  s->mod = mod, s->env = env, s->dp = dp, s->scen = scen, s->dt = dt, s->hook = hook;
  ms_status st = system_build(s, model, 0, err);
  s->vo.t_ctl = s->vc.t_ctl;
  memcpy(s->vo.tau, s->vc.tau, sizeof s->vo.tau);
  if (st != MS_OK) {
    ms_dp_system_free(s);
    return st;
  }
  *out = s;
  ms_error_clear(err);
  return MS_OK;
}

void ms_dp_system_free(ms_dp_system *s) {
  if (!s) return;
  ms_mob_system_free(s->mob);
  dp_ext_release(s); /* the SHIFT program goes before the model it was lowered into */
  if (s->owns_model) ms_model_free(s->model);
  ms_controller_plugin_unload(s->plugin);
  free(s->prog);
  free(s);
}

const ms_model *ms_dp_system_model(const ms_dp_system *s) { return s->model; }
const ms_mob_system *ms_dp_system_mob(const ms_dp_system *s) { return s->mob; }

ms_world_def ms_dp_system_world_def(const ms_dp_system *s, uint64_t seed) {
  ms_world_def d = ms_mob_system_world_def(s->mob, seed);
  d.sweep = MS_SWEEP_CONTINUE; /* components tick in creation order: the data flow */
  return d;
}

static ms_status world_error(ms_world *w, ms_status st, ms_error *err) {
  return ms_error_set(err, st, "dp system: %s", ms_world_error(w)[0] ? ms_world_error(w) : ms_status_text(st));
}

/* Creates a component of t; its `index` variable (when idx_var >= 0) set to i. */
static ms_status make(ms_world *w, const ms_type *t, int idx_var, int i, ms_cid *out,
                      ms_error *err) {
  ms_status st = ms_world_create_component(w, t, out);
  if (st == MS_OK && idx_var >= 0) st = ms_world_set(w, *out, idx_var, i);
  return st == MS_OK ? MS_OK : world_error(w, st, err);
}

ms_status dp_add_parts(const ms_dp_system *s, ms_world *w, ms_cid scenario, int unit,
                       ms_dp_handles *h, ms_error *err) {
  memset(h, 0, sizeof *h);
  h->scenario = scenario;
  const ms_mob_vars *mv = ms_mob_system_vars(s->mob);
  ms_status st;
  /* creation order is the data flow: module, devices, sensors, control */
  if ((st = ms_mob_system_add_module(s->mob, w, &h->module, err)) ||
      (st = make(w, s->t_sum, -1, 0, &h->thrust_sum, err)))
    return st;
  for (int b = 0; b < s->power.n_buses; b++)
    if ((st = make(w, s->t_bus, s->vb.index, b, &h->bus[b], err))) return st;
  for (int i = 0; i < s->n_thr; i++) {
    if ((st = make(w, s->t_thr, s->vt.index, i, &h->thruster[i], err))) return st;
    if ((st = ms_world_set(w, h->thruster[i], s->vt.azimuth, s->thr[i].angle)) != MS_OK)
      return world_error(w, st, err);
  }
  for (int i = 0; i < s->n_posref; i++)
    if ((st = make(w, s->t_posref, s->vpos.index, i, &h->posref[i], err))) return st;
  for (int i = 0; i < s->n_gyro; i++)
    if ((st = make(w, s->t_gyro, s->vgyro.index, i, &h->gyro[i], err))) return st;
  for (int i = 0; i < s->n_wind; i++)
    if ((st = make(w, s->t_wind, s->vwind.index, i, &h->wind[i], err))) return st;
  if ((st = make(w, s->t_devctl, -1, 0, &h->devctl, err)) ||
      (st = make(w, s->t_ctl, -1, 0, &h->controller, err)))
    return st;
  if ((st = dp_ext_add(s, w, h)) != MS_OK) return world_error(w, st, err);

  /* links, sets and connections */
  const dp_devctl_vars *vd = &s->vd;
  ms_status e = MS_OK;
#define DP_TRY(call) \
  if (e == MS_OK) e = (call)
  DP_TRY(ms_world_connect(w, h->module, mv->x_thr, h->thrust_sum, s->vs.x));
  DP_TRY(ms_world_connect(w, h->module, mv->y_thr, h->thrust_sum, s->vs.y));
  DP_TRY(ms_world_connect(w, h->module, mv->n_thr, h->thrust_sum, s->vs.n));
  DP_TRY(ms_world_connect(w, h->module, mv->env_scale, scenario, s->vsc.ramp));
  DP_TRY(ms_world_set_link(w, h->devctl, vd->module, h->module));
  DP_TRY(ms_world_set_link(w, h->devctl, vd->controller,
                           s->ext.type ? h->controller_ext : h->controller));
  DP_TRY(ms_world_set_link(w, h->devctl, vd->thrust_sum, h->thrust_sum));
  DP_TRY(ms_world_set_link(w, h->controller, s->vc.devctl, h->devctl));
  DP_TRY(ms_world_set_link(w, h->controller, s->vc.module, h->module));
  DP_TRY(ms_world_set_link(w, h->controller, s->vc.scenario, scenario));
  for (int b = 0; b < s->power.n_buses; b++)
    DP_TRY(ms_world_set_add(w, h->devctl, vd->buses, h->bus[b]));
  for (int i = 0; i < s->n_thr; i++) {
    ms_cid t = h->thruster[i];
    DP_TRY(ms_world_set_add(w, h->thrust_sum, s->vs.thrusters, t));
    DP_TRY(ms_world_set_add(w, h->devctl, vd->thrusters, t));
    /* the thruster's inputs T_cmd, alpha_cmd, scale are written by the allocation at
     * each control step (SHIFT's in(link) := value), not connected: read at every RK4
     * stage, they then cost no connection lookup */
    DP_TRY(ms_world_set(w, t, s->vt.a_cmd, s->thr[i].angle));
  }
  const struct {
    int n;
    const ms_cid *c;
    int devctl_set, link, scen_link, unit;
  } sensors[3] = {
      {s->n_posref, h->posref, vd->posrefs, s->vpos.module, s->vpos.scenario, s->vpos.unit},
      {s->n_gyro, h->gyro, vd->gyros, s->vgyro.module, s->vgyro.scenario, s->vgyro.unit},
      {s->n_wind, h->wind, vd->winds, s->vwind.module, s->vwind.scenario, s->vwind.unit}};
  for (int k = 0; k < 3; k++)
    for (int i = 0; i < sensors[k].n; i++) {
      DP_TRY(ms_world_set_link(w, sensors[k].c[i], sensors[k].link, h->module));
      DP_TRY(ms_world_set_link(w, sensors[k].c[i], sensors[k].scen_link, scenario));
      DP_TRY(ms_world_set_add(w, h->devctl, sensors[k].devctl_set, sensors[k].c[i]));
      DP_TRY(ms_world_set(w, sensors[k].c[i], sensors[k].unit, unit));
    }
  /* the scenario's initial set point */
  const double sp[3] = {s->scen->set_point[0], s->scen->set_point[1],
                        ms_wrap_pi(s->scen->heading_deg * MS_DEG)};
  for (int i = 0; i < 3; i++) DP_TRY(ms_world_set(w, h->controller, s->vc.sp[i], sp[i]));
  DP_TRY(dp_devctl_start(s, w, h->devctl));
  DP_TRY(dp_controller_start(s, w, h->controller));
#undef DP_TRY
  if (e != MS_OK) return world_error(w, e, err);
  ms_error_clear(err);
  return MS_OK;
}

ms_cid dp_command_target(const dp_scen_prog *p, const ms_dp_handles *h, int k) {
  const dp_command *c = &p->cmd[k];
  int i = c->index;
  switch (c->device) {
  case DP_DEV_THRUSTER: return h->thruster[i];
  case DP_DEV_BUS: return h->bus[i];
  case DP_DEV_POSREF: return h->posref[i];
  case DP_DEV_GYRO: return h->gyro[i];
  case DP_DEV_WIND: return h->wind[i];
  case DP_DEV_NONE: return h->controller;
  default: return MS_NIL;
  }
}

static ms_status use_scenario(const ms_dp_system *s, ms_world *w, const ms_dp_handles *h,
                              const dp_scen_prog *p, ms_error *err);

ms_status ms_dp_system_add(const ms_dp_system *s, ms_world *w, ms_dp_handles *h,
                           ms_error *err) {
  if (!s || !w || !h) return ms_error_set(err, MS_ERR_ARG, "dp system: NULL argument");
  memset(h, 0, sizeof *h);
  if (s->hook) return ms_error_set(err, MS_ERR_ARG, "dp system: a MOB's: add it with ms_mb_system_add");
  ms_cid scenario;
  ms_status st = make(w, s->t_scen, -1, 0, &scenario, err);
  if (st == MS_OK) st = dp_add_parts(s, w, scenario, 0, h, err);
  if (st != MS_OK) return st;
  return use_scenario(s, w, h, s->prog, err);
}

/* ---------------------------------------------------------------- scenarios -- */

/* Each command's target in w: its device, or the controller. */
static ms_status use_scenario(const ms_dp_system *s, ms_world *w, const ms_dp_handles *h,
                              const dp_scen_prog *p, ms_error *err) {
  ms_cid target[MS_DP_MAX_COMMANDS + 1];
  for (int k = 0; k < p->n_cmd; k++) target[k] = dp_command_target(p, h, k);
  return dp_prog_use(s, w, h->scenario, p, target, err);
}

ms_status ms_dp_scenario_compile(const ms_dp_system *s, const ms_scenario_def *scen,
                                 ms_dp_scenario **out, ms_error *err) {
  if (!s || !scen || !out) return ms_error_set(err, MS_ERR_ARG, "dp scenario: NULL argument");
  *out = NULL;
  if (s->hook) return ms_error_set(err, MS_ERR_ARG, "dp scenario: a MOB's DP system");
  dp_scen_prog *p = calloc(1, sizeof *p);
  if (!p) return ms_error_set(err, MS_ERR_NOMEM, "dp scenario: out of memory");
  ms_status st = dp_prog_compile(s, scen, p, err);
  if (st == MS_OK) st = dp_prog_bind(s, p, err);
  if (st != MS_OK) {
    free(p);
    return st;
  }
  *out = p;
  return MS_OK;
}

void ms_dp_scenario_free(ms_dp_scenario *p) { free(p); }

const ms_dp_scenario *ms_dp_system_scenario(const ms_dp_system *s) { return s ? s->prog : NULL; }

ms_status ms_dp_system_set_scenario(const ms_dp_system *s, ms_world *w, const ms_dp_handles *h,
                                    const ms_dp_scenario *p, ms_error *err) {
  if (!s || !w || !h || !p) return ms_error_set(err, MS_ERR_ARG, "dp system: NULL argument");
  if (p->sys != s) return ms_error_set(err, MS_ERR_ARG, "dp system: a scenario of another system");
  return use_scenario(s, w, h, p, err);
}

static int same_waypoints(const ms_scen_command_def *a, const ms_scen_command_def *b) {
  if (a->n_waypoints != b->n_waypoints) return 0;
  for (int k = 0; k < a->n_waypoints; k++)
    if (a->waypoints[k].north != b->waypoints[k].north ||
        a->waypoints[k].east != b->waypoints[k].east ||
        a->waypoints[k].heading_deg != b->waypoints[k].heading_deg)
      return 0;
  return 1;
}

/* What the DP system compiles of a command (not its file position). */
static int same_command(const ms_scen_command_def *a, const ms_scen_command_def *b) {
  return a->at == b->at && a->command == b->command && !strcmp(a->target, b->target) &&
         !strcmp(a->module, b->module) && a->failure == b->failure && a->mode == b->mode &&
         a->position[0] == b->position[0] && a->position[1] == b->position[1] &&
         a->heading_deg == b->heading_deg && a->has_position == b->has_position &&
         a->has_heading == b->has_heading && a->speed == b->speed && a->rate == b->rate &&
         a->direction_deg == b->direction_deg && a->magnitude == b->magnitude &&
         a->factor == b->factor && a->generator == b->generator && same_waypoints(a, b);
}

/* The fastest transit: it shapes the set-point reference model from the start. */
static double transit_speed(const ms_scenario_def *s) {
  double v = 0;
  for (int k = 0; k < s->n_commands; k++)
    if (s->commands[k].command == MS_CMD_TRANSIT && s->commands[k].speed > v)
      v = s->commands[k].speed;
  return v;
}

double ms_dp_scenario_common(const ms_scenario_def *a, const ms_scenario_def *b) {
  if (a == b) return INFINITY;
  if (a->ramp != b->ramp || a->set_point[0] != b->set_point[0] ||
      a->set_point[1] != b->set_point[1] || a->heading_deg != b->heading_deg ||
      a->initial_mode != b->initial_mode || transit_speed(a) != transit_speed(b))
    return -1;
  int n = a->n_commands < b->n_commands ? a->n_commands : b->n_commands;
  for (int k = 0; k < n; k++)
    if (!same_command(&a->commands[k], &b->commands[k]))
      return a->commands[k].at < b->commands[k].at ? a->commands[k].at : b->commands[k].at;
  if (a->n_commands == b->n_commands) return INFINITY;
  return a->n_commands > n ? a->commands[n].at : b->commands[n].at;
}

/* ------------------------------------------------------------------ output -- */

ms_status ms_dp_system_output(const ms_dp_system *s, ms_world *w, const ms_dp_handles *h,
                              ms_dp_output *o) {
  memset(o, 0, sizeof *o);
  ms_status st = ms_mob_system_output(s->mob, w, h->module, &o->mob);
  if (st != MS_OK) return st;
  const dp_devctl_vars *vd = &s->vd;
  const dp_controller_vars *vc = &s->vc;
  ms_cid ctl = s->ext.type ? h->controller_ext : h->controller; /* whose force is allocated */
  for (int i = 0; i < 3; i++) {
    o->eta_ref[i] = ms_world_get(w, h->controller, vc->eta_ref[i]);
    o->set_point[i] = ms_world_get(w, h->controller, vc->sp[i]);
    o->eta_hat[i] = ms_world_get(w, h->devctl, vd->eta_hat[i]);
    o->nu_hat[i] = ms_world_get(w, h->devctl, vd->nu_hat[i]);
    o->b_hat[i] = ms_world_get(w, h->devctl, vd->b_hat[i]);
    o->tau_cmd[i] = ms_world_get(w, ctl, s->vo.tau[i]);
    o->tau_alloc[i] = ms_world_get(w, h->devctl, vd->tau_alloc[i]);
  }
  /* the Module's thrust input is the ThrustSum's output (connected): its value as the
   * Module's output holds it, without evaluating the sum three times more */
  for (int i = 0; i < 3; i++) o->tau_thr[i] = o->mob.tau_thr[i];
  o->pos_error[0] = o->mob.eta[0] - o->eta_ref[0];
  o->pos_error[1] = o->mob.eta[1] - o->eta_ref[1];
  o->radial_error = hypot(o->pos_error[0], o->pos_error[1]);
  o->heading_error = ms_wrap_pi(o->mob.eta[2] - o->eta_ref[2]);
  o->n_thrusters = s->n_thr;
  double t_sum = 0, t_max = 0;
  for (int i = 0; i < s->n_thr; i++) {
    ms_cid c = h->thruster[i];
    o->thrust[i] = ms_world_get(w, c, s->vt.thrust);
    o->azimuth[i] = ms_wrap_pi(ms_world_get(w, c, s->vt.azimuth));
    o->thrust_cmd[i] = ms_world_get(w, c, s->vt.t_cmd);
    int bus_on = ms_world_mode(w, h->bus[s->thr[i].bus]) == MS_BUS_ONLINE;
    o->power[i] = bus_on ? ms_thruster_power(&s->thr[i], o->thrust[i]) : 0.0; /* a dead bus feeds nothing */
    o->thruster_mode[i] = ms_world_mode(w, c);
    o->power_total += o->power[i];
    if (o->thruster_mode[i] == MS_THRUSTER_RUNNING && bus_on) {
      t_sum += fabs(o->thrust[i]);
      t_max += o->thrust[i] >= 0 ? s->thr[i].t_max_pos : s->thr[i].t_max_neg;
    }
  }
  o->thrust_utilisation = t_max > 0 ? t_sum / t_max : 0.0;
  o->n_buses = s->power.n_buses;
  for (int b = 0; b < s->power.n_buses; b++) {
    o->bus_load[b] = ms_world_get(w, h->bus[b], s->vb.load);
    o->bus_available[b] = ms_world_get(w, h->bus[b], s->vb.available);
    o->bus_mode[b] = ms_world_mode(w, h->bus[b]);
  }
  o->n_posrefs = s->n_posref;
  for (int i = 0; i < s->n_posref; i++) {
    o->posref_meas[i][0] = ms_world_get(w, h->posref[i], s->vpos.m0);
    o->posref_meas[i][1] = ms_world_get(w, h->posref[i], s->vpos.m1);
    o->posref_mode[i] = ms_world_mode(w, h->posref[i]);
    o->posref_status[i] = dp_devctl_ref_status(w, h->devctl, i);
  }
  o->controller_mode = ms_world_mode(w, h->controller);
  o->dead_reckoning = (int)ms_world_get(w, h->devctl, vd->dead_reckoning);
  return MS_OK;
}

const char *ms_dp_plugin_running(void) { return ms_controller_plugin_running(); }
