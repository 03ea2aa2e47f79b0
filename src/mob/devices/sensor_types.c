/* Native kernel types of the sensors: PosRef (DGPS, hydroacoustic), Gyro and
 * WindSensor. Each samples its model (devices/sensor.c) once per control step, after
 * the Module has sampled its outputs at this instant (its guard waits for the Module's
 * t_sample), reading the true value through its link to the Module: a position
 * reference the LF + WF position of its antenna (a named point of the module), a gyro
 * the heading, a wind sensor the wind. The sensor's state (noise streams, bias, clock,
 * failure) is its data block; its mode is its failure mode, entered by a synchronised
 * open event (repair, fail_frozen, fail_drift, ...: the Scenario's commands or a SHIFT
 * supervisor through a link). The failure's parameters are the sensor's variables
 * fault_rate, fault_direction, fault_offset, fault_factor (the requester writes them with
 * the event); the model takes the mode and the parameters at its next sample, which is
 * at the same instant. */
#include <stdio.h>
#include <string.h>

#include "base/ms_math.h"
#include "mob/dp_internal.h"

enum { SENS_POSREF = 0, SENS_GYRO, SENS_WIND };

typedef struct sensor_block {
  union {
    ms_posref_state p;
    ms_gyro_state g;
    ms_wind_sensor_state w;
  } u;
  int started; /* the model's state is initialised (at the first sample) */
  int pad_;
} sensor_block;

static const dp_sensor_vars *vars_of(const ms_dp_system *s, int kind) {
  return kind == SENS_POSREF ? &s->vpos : kind == SENS_GYRO ? &s->vgyro : &s->vwind;
}

/* The sensor's random streams: from the world's seed, its family, its index and its
 * unit (the module of a MOB it belongs to; 0 alone), so that two modules' sensors of
 * one DP design draw different noise. */
static uint64_t sensor_seed(ms_eval *ev, const dp_sensor_vars *v, int family, int index) {
  uint64_t seed = ms_world_def_of(ms_eval_world(ev))->seed;
  uint64_t unit = (uint64_t)ms_get_own(ev, v->unit);
  return ms_seed_derive(seed, 10 + (uint64_t)family, (uint64_t)index, unit);
}

static void start(ms_eval *ev, const ms_dp_system *s, int kind, int i, sensor_block *b) {
  double t = ms_time(ev);
  const dp_sensor_vars *v = vars_of(s, kind);
  if (kind == SENS_POSREF)
    ms_posref_state_init(&s->posref[i], &b->u.p, sensor_seed(ev, v, s->posref[i].kind, i), t);
  else if (kind == SENS_GYRO)
    ms_gyro_state_init(&s->gyro[i], &b->u.g, sensor_seed(ev, v, MS_SENSOR_GYRO, i), t);
  else
    ms_wind_sensor_state_init(&s->wind[i], &b->u.w, sensor_seed(ev, v, MS_SENSOR_WIND, i), t);
  b->started = 1;
}

static int tick_guard(ms_eval *ev, void *user) {
  const dp_user *u = user;
  const ms_dp_system *s = u->s;
  const dp_sensor_vars *v = vars_of(s, u->k);
  double t = ms_time(ev);
  if (ms_get_own(ev, v->t_tick) == t) return 0;
  /* every scenario command due now first (several at one instant take one sweep each),
   * so that the failures of this instant apply to this instant's samples */
  ms_cid sc = ms_get_link(ev, ms_self(ev), v->scenario);
  if (!ms_cid_is_nil(sc)) {
    if (dp_device_command_due(dp_prog_of(ev, sc), (int)ms_get(ev, sc, s->vsc.next), t)) return 0;
  }
  ms_cid mod = ms_get_link(ev, ms_self(ev), v->module);
  return ms_get(ev, mod, ms_mob_system_vars(s->mob)->t_sample) == t;
}

/* The model follows the mode: a changed mode (a failure or a repair) applies, with the
 * parameters the requester wrote, before the sample. */
static int apply_mode(ms_eval *ev, const ms_dp_system *s, int kind, sensor_block *b) {
  const dp_sensor_vars *v = vars_of(s, kind);
  int mode = ms_world_mode(ms_eval_world(ev), ms_self(ev));
  ms_sensor_failure_state *fs = kind == SENS_POSREF ? &b->u.p.failure
                                : kind == SENS_GYRO ? &b->u.g.failure
                                                    : &b->u.w.failure;
  if (fs->kind == mode) return 0;
  ms_sensor_failure_params p = ms_sensor_failure_params_default();
  p.rate = ms_get_own(ev, v->f_rate);
  p.direction = ms_get_own(ev, v->f_dir);
  p.offset = ms_get_own(ev, v->f_offset);
  p.factor = ms_get_own(ev, v->f_factor);
  ms_error err;
  double t = ms_time(ev);
  ms_status st;
  if (kind == SENS_POSREF)
    st = ms_posref_set_failure(&b->u.p, (ms_sensor_failure)mode, t, &p, &err);
  else if (kind == SENS_GYRO)
    st = ms_gyro_set_failure(&b->u.g, (ms_sensor_failure)mode, t, &p, &err);
  else
    st = ms_wind_sensor_set_failure(&b->u.w, (ms_sensor_failure)mode, t, &p, &err);
  return st == MS_OK ? 0 : ms_fail(ev, st, "%s", err.message);
}

/* Writes a value unless the variable already holds it, bit for bit: a write costs the
 * kernel several times a read, and between fresh samples (a reference at 1 Hz, the
 * control step 0.5 s) or while nothing fails most outputs hold. */
static void set_changed(ms_eval *ev, ms_cid c, int var, double x) {
  double old = ms_get(ev, c, var);
  if (memcmp(&old, &x, sizeof x) != 0) ms_set(ev, c, var, x);
}

static int tick_action(ms_eval *ev, void *user) {
  const dp_user *u = user;
  const ms_dp_system *s = u->s;
  const dp_sensor_vars *v = vars_of(s, u->k);
  const ms_mob_vars *mv = ms_mob_system_vars(s->mob);
  ms_cid self = ms_self(ev), mod = ms_get_link(ev, self, v->module);
  sensor_block *b = ms_data(ev);
  int i = (int)ms_get_own(ev, v->index);
  double t = ms_time(ev), m0, m1, sigma;
  int fresh, valid;
  if (!b->started) start(ev, s, u->k, i, b);
  if (apply_mode(ev, s, u->k, b) < 0) return -1;
  if (u->k == SENS_POSREF) {
    int q = s->posref_point[i];
    double ne[2] = {ms_get(ev, mod, mv->point[q][0]), ms_get(ev, mod, mv->point[q][1])};
    ms_posref_meas m;
    ms_posref_sample(&s->posref[i], &b->u.p, t, ne, &m);
    m0 = m.north, m1 = m.east, sigma = m.sigma, fresh = m.fresh, valid = m.valid;
  } else if (u->k == SENS_GYRO) {
    ms_gyro_meas m;
    ms_gyro_sample(&s->gyro[i], &b->u.g, t, ms_get(ev, mod, mv->psi), &m);
    m0 = m.heading, m1 = 0, sigma = m.sigma, fresh = m.fresh, valid = m.valid;
  } else {
    ms_wind_meas m;
    ms_wind_sensor_sample(&s->wind[i], &b->u.w, t, ms_get(ev, mod, mv->wind_speed),
                          s->env->wind.dir_from, &m);
    m0 = m.speed, m1 = m.dir_from, sigma = 0, fresh = m.fresh, valid = m.valid;
  }
  set_changed(ev, self, v->m0, m0);
  set_changed(ev, self, v->m1, m1);
  set_changed(ev, self, v->sigma, sigma);
  set_changed(ev, self, v->fresh, fresh);
  set_changed(ev, self, v->valid, valid);
  ms_set(ev, self, v->t_tick, t);
  return 0;
}

static ms_status build_sensor(ms_dp_system *s, int kind, const char *name, ms_type **out,
                              dp_sensor_vars *v, ms_error *err) {
  ms_type *t = *out = ms_model_add_type(s->model, name, NULL);
  if (!t) return dp_model_error(s, err, name);
  const char *u0 = kind == SENS_POSREF ? "m" : kind == SENS_GYRO ? "rad" : "m/s";
  const char *u1 = kind == SENS_POSREF ? "m" : "rad";
  v->index = dp_add_var(t, "index", MS_ROLE_STATE, 0, "", 0);
  v->unit = dp_add_var(t, "unit", MS_ROLE_STATE, 0, "", 0);
  v->f_rate = dp_add_var(t, "fault_rate", MS_ROLE_STATE, 0, "", 0);
  v->f_dir = dp_add_var(t, "fault_direction", MS_ROLE_STATE, 0, "rad", 0);
  v->f_offset = dp_add_var(t, "fault_offset", MS_ROLE_STATE, 0, "", 0);
  v->f_factor = dp_add_var(t, "fault_factor", MS_ROLE_STATE, 0, "", 10);
  v->t_tick = dp_add_var(t, "t_tick", MS_ROLE_STATE, 0, "s", -1);
  v->module = ms_type_add_var(t, "module", MS_VAR_LINK, MS_ROLE_STATE, 0);
  v->scenario = ms_type_add_var(t, "scenario", MS_VAR_LINK, MS_ROLE_STATE, 0);
  v->m0 = dp_add_var(t, kind == SENS_POSREF ? "north" : kind == SENS_GYRO ? "heading" : "speed",
                     MS_ROLE_OUTPUT, 0, u0, 0);
  v->m1 = dp_add_var(t, kind == SENS_POSREF ? "east" : kind == SENS_GYRO ? "unused" : "dir_from",
                     MS_ROLE_OUTPUT, 0, u1, 0);
  v->fresh = dp_add_var(t, "fresh", MS_ROLE_OUTPUT, 0, "", 0);
  v->valid = dp_add_var(t, "valid", MS_ROLE_OUTPUT, 0, "", 0);
  v->sigma = dp_add_var(t, "sigma", MS_ROLE_OUTPUT, 0, u0, 0);
  if (v->sigma < 0 || v->module < 0 || ms_type_set_var_target(t, v->module, s->t_mod) != MS_OK)
    return dp_model_error(s, err, name);
  ms_data_def dd = {.size = sizeof(sensor_block)};
  if (ms_type_set_data(t, &dd) != MS_OK) return dp_model_error(s, err, name);
  int ev[MS_SENSOR_FAILURE_COUNT];
  for (int m = 0; m < MS_SENSOR_FAILURE_COUNT; m++) {
    char evname[48];
    snprintf(evname, sizeof evname, m == 0 ? "repair" : "fail_%s",
             ms_sensor_failure_name((ms_sensor_failure)m));
    if (ms_type_add_mode(t, ms_sensor_failure_name((ms_sensor_failure)m)) != m ||
        (ev[m] = ms_type_add_event(t, evname, MS_EVENT_OPEN)) < 0)
      return dp_model_error(s, err, name);
  }
  for (int m = 0; m < MS_SENSOR_FAILURE_COUNT; m++) {
    int tick = ms_type_add_transition(t, m, m);
    int tr = ms_type_add_transition(t, MS_MODE_ANY, m);
    if (tick < 0 || tr < 0 || ms_trans_set_guard(t, tick, tick_guard, &s->sensor_tick[kind]) ||
        ms_trans_set_action(t, tick, tick_action, &s->sensor_tick[kind]) ||
        ms_trans_add_event(t, tr, ev[m]))
      return dp_model_error(s, err, name);
  }
  return MS_OK;
}

ms_status dp_build_sensors(ms_dp_system *s, ms_error *err) {
  for (int k = 0; k < 3; k++) s->sensor_tick[k] = (dp_user){s, k};
  ms_status st = build_sensor(s, SENS_POSREF, "PosRef", &s->t_posref, &s->vpos, err);
  if (st == MS_OK) st = build_sensor(s, SENS_GYRO, "Gyro", &s->t_gyro, &s->vgyro, err);
  if (st == MS_OK) st = build_sensor(s, SENS_WIND, "WindSensor", &s->t_wind, &s->vwind, err);
  return st;
}
