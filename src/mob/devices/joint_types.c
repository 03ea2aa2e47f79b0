/* Native kernel types of the joints between MOB modules (models in joint.c):
 *   RelSensor     the pose of the module astern in the axes of the one ahead, sampled
 *                 once per step after both modules sampled; failure modes as modes
 *                 (open events repair, fail_frozen, fail_drift, fail_dropout, fail_jump)
 *   Connector     spring-damper between the ends, its loads algebraic (every RK4 stage);
 *                 modes released, connected, broken: open events connect and release,
 *                 the closed event broken when |F| exceeds the breaking load (checked at
 *                 every discrete phase: the break is found to one step)
 *   ConnectorSum  per module: the loads of its connectors (the Module's X_ext ...)
 *   Bridge        drawbridge: stowed, raised, lowered; open events deploy and stow, the
 *                 closed events lower (inside the tolerances for the hold time) and
 *                 raise (out of them), from the ends' LF + WF motion of this instant
 * Every open event is accepted in every mode (a self-loop where it changes nothing), so
 * a supervisor's synchronisation never waits on a device's state. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "base/ms_math.h"
#include "mob/mb_internal.h"

ms_status mb_model_error(const ms_mb_system *s, ms_error *err, const char *what) {
  return ms_error_set(err, MS_ERR_STATE, "mob: %s: %s", what, ms_model_error(s->model));
}

static const ms_mob_vars *module_vars(const ms_mb_system *s) {
  return ms_mob_system_vars(ms_dp_system_mob(s->dps));
}

static void module_state(ms_eval *ev, const ms_mb_system *s, ms_cid m, double eta[3], double nu[3]) {
  const ms_mob_vars *v = module_vars(s);
  eta[0] = ms_get(ev, m, v->n), eta[1] = ms_get(ev, m, v->e), eta[2] = ms_get(ev, m, v->psi);
  if (nu) nu[0] = ms_get(ev, m, v->u), nu[1] = ms_get(ev, m, v->v), nu[2] = ms_get(ev, m, v->r);
}

/* Both modules have sampled their outputs at this instant. */
static int modules_sampled(ms_eval *ev, const ms_mb_system *s, int link_a, int link_b) {
  double t = ms_time(ev);
  int ts = module_vars(s)->t_sample;
  ms_cid self = ms_self(ev);
  return ms_get(ev, ms_get_link(ev, self, link_a), ts) == t &&
         ms_get(ev, ms_get_link(ev, self, link_b), ts) == t;
}

/* --------------------------------------------------------------- RelSensor -- */

typedef struct rel_block {
  ms_relsensor_state st;
  ms_relsensor_fault fault;
  int started, pad_;
} rel_block;

static const char *const rel_mode_names[MS_REL_MODES] = {"ok", "frozen", "drift", "dropout", "jump"};
static const char *const rel_events[MS_REL_MODES] = {"repair", "fail_frozen", "fail_drift",
                                                     "fail_dropout", "fail_jump"};

int mb_rel_failure_event(int failure, char *event, size_t n) {
  int mode = failure == -1                  ? MS_REL_OK
             : failure == MS_FAIL_FROZEN    ? MS_REL_FROZEN
             : failure == MS_FAIL_DRIFT     ? MS_REL_DRIFT
             : failure == MS_FAIL_DROPOUT   ? MS_REL_DROPOUT
             : failure == MS_FAIL_JUMP      ? MS_REL_JUMP
                                            : -1;
  if (mode < 0) return 0;
  snprintf(event, n, "%s", rel_events[mode]);
  return 1;
}

void mb_rel_writes(const ms_mb_system *s, ms_eval *ev, const dp_command *c, ms_cid target) {
  const ms_scen_command_def *d = c->def;
  if (d->command != MS_CMD_FAIL) return;
  ms_set(ev, target, s->vr.f_rate, d->rate);
  ms_set(ev, target, s->vr.f_dir, d->direction_deg * MS_DEG);
  ms_set(ev, target, s->vr.f_offset, d->magnitude);
}

static int rel_guard(ms_eval *ev, void *user) {
  const ms_mb_system *s = ((const mb_user *)user)->s;
  const ms_dp_system *dps = s->dps;
  double t = ms_time(ev);
  if (ms_get_own(ev, s->vr.t_tick) == t) return 0;
  ms_cid sc = ms_get_link(ev, ms_self(ev), s->vr.scenario); /* its commands go first */
  if (dp_device_command_due(dp_prog_of(ev, sc), (int)ms_get(ev, sc, dps->vsc.next), t)) return 0;
  return modules_sampled(ev, s, s->vr.ahead, s->vr.astern);
}

static int rel_action(ms_eval *ev, void *user) {
  const ms_mb_system *s = ((const mb_user *)user)->s;
  const mb_rel_vars *v = &s->vr;
  rel_block *b = ms_data(ev);
  ms_cid self = ms_self(ev);
  double t = ms_time(ev);
  if (!b->started) {
    uint64_t seed = ms_seed_derive(ms_world_def_of(ms_eval_world(ev))->seed, 40,
                                   (uint64_t)ms_get_own(ev, v->index), 0);
    ms_relsensor_init(&s->rel, &b->st, seed, t);
    b->started = 1;
  }
  int mode = ms_world_mode(ms_eval_world(ev), self);
  if (mode != b->fault.mode) { /* a failure or a repair, with the requester's parameters */
    b->fault.mode = mode, b->fault.t0 = t;
    b->fault.rate = ms_get_own(ev, v->f_rate);
    b->fault.direction = ms_get_own(ev, v->f_dir);
    b->fault.offset = ms_get_own(ev, v->f_offset);
  }
  double ea[3], eb[3], truth[3], out[3];
  module_state(ev, s, ms_get_link(ev, self, v->ahead), ea, NULL);
  module_state(ev, s, ms_get_link(ev, self, v->astern), eb, NULL);
  ms_relsensor_truth(ea, eb, truth);
  int valid = ms_relsensor_sample(&s->rel, &b->st, &b->fault, t, truth, out);
  ms_set(ev, self, v->x, out[0]);
  ms_set(ev, self, v->y, out[1]);
  ms_set(ev, self, v->psi, out[2]);
  ms_set(ev, self, v->valid, valid);
  ms_set(ev, self, v->t_tick, t);
  return 0;
}

static ms_status build_relsensor(ms_mb_system *s, ms_error *err) {
  ms_type *t = s->t_rel = ms_model_add_type(s->model, "RelSensor", NULL);
  if (!t) return mb_model_error(s, err, "RelSensor");
  mb_rel_vars *v = &s->vr;
  v->ahead = ms_type_add_var(t, "ahead", MS_VAR_LINK, MS_ROLE_STATE, 0);
  v->astern = ms_type_add_var(t, "astern", MS_VAR_LINK, MS_ROLE_STATE, 0);
  v->scenario = ms_type_add_var(t, "scenario", MS_VAR_LINK, MS_ROLE_STATE, 0);
  v->index = dp_add_var(t, "index", MS_ROLE_STATE, 0, "", 0);
  v->t_tick = dp_add_var(t, "t_tick", MS_ROLE_STATE, 0, "s", -1);
  v->f_rate = dp_add_var(t, "fault_rate", MS_ROLE_STATE, 0, "m/s", 0);
  v->f_dir = dp_add_var(t, "fault_direction", MS_ROLE_STATE, 0, "rad", 0);
  v->f_offset = dp_add_var(t, "fault_offset", MS_ROLE_STATE, 0, "m", 0);
  v->x = dp_add_var(t, "x_rel", MS_ROLE_OUTPUT, 0, "m", 0);
  v->y = dp_add_var(t, "y_rel", MS_ROLE_OUTPUT, 0, "m", 0);
  v->psi = dp_add_var(t, "psi_rel", MS_ROLE_OUTPUT, 0, "rad", 0);
  v->valid = dp_add_var(t, "valid", MS_ROLE_OUTPUT, 0, "", 0);
  const ms_type *tm = ms_mob_system_module_type(ms_dp_system_mob(s->dps));
  if (v->valid < 0 || ms_type_set_var_target(t, v->ahead, tm) ||
      ms_type_set_var_target(t, v->astern, tm) ||
      ms_type_set_var_target(t, v->scenario, s->dps->t_scen))
    return mb_model_error(s, err, "RelSensor variables");
  ms_data_def dd = {.size = sizeof(rel_block)};
  if (ms_type_set_data(t, &dd) != MS_OK) return mb_model_error(s, err, "RelSensor");
  int ev[MS_REL_MODES];
  for (int m = 0; m < MS_REL_MODES; m++)
    if (ms_type_add_mode(t, rel_mode_names[m]) != m ||
        (ev[m] = ms_type_add_event(t, rel_events[m], MS_EVENT_OPEN)) < 0)
      return mb_model_error(s, err, "RelSensor modes");
  for (int m = 0; m < MS_REL_MODES; m++) {
    s->rel_mode[m] = (mb_user){s, m};
    int tick = ms_type_add_transition(t, m, m), tr = ms_type_add_transition(t, MS_MODE_ANY, m);
    if (tick < 0 || tr < 0 || ms_trans_set_guard(t, tick, rel_guard, &s->rel_mode[m]) ||
        ms_trans_set_action(t, tick, rel_action, &s->rel_mode[m]) || ms_trans_add_event(t, tr, ev[m]))
      return mb_model_error(s, err, "RelSensor transitions");
  }
  return MS_OK;
}

/* --------------------------------------------------------------- Connector -- */

static int connector_loads(ms_eval *ev, double *values, void *user) {
  const ms_mb_system *s = ((const mb_user *)user)->s;
  ms_cid self = ms_self(ev);
  double ea[3], na[3], eb[3], nb[3];
  module_state(ev, s, ms_get_link(ev, self, s->vn.ahead), ea, na);
  module_state(ev, s, ms_get_link(ev, self, s->vn.astern), eb, nb);
  ms_connector_load l;
  ms_connector_load_of(&s->con, ea, na, eb, nb, &l);
  memcpy(values, l.on_ahead, sizeof l.on_ahead);
  memcpy(values + 3, l.on_astern, sizeof l.on_astern);
  values[6] = l.force;
  return 0;
}

static int no_loads(ms_eval *ev, double *values, void *user) {
  (void)ev, (void)user;
  memset(values, 0, 7 * sizeof *values);
  return 0;
}

static int break_guard(ms_eval *ev, void *user) {
  const ms_mb_system *s = ((const mb_user *)user)->s;
  return ms_get_own(ev, s->vn.out[6]) > s->con.breaking_load;
}

static ms_status build_connector(ms_mb_system *s, ms_error *err) {
  ms_type *t = s->t_con = ms_model_add_type(s->model, "Connector", NULL);
  if (!t) return mb_model_error(s, err, "Connector");
  mb_con_vars *v = &s->vn;
  v->ahead = ms_type_add_var(t, "ahead", MS_VAR_LINK, MS_ROLE_STATE, 0);
  v->astern = ms_type_add_var(t, "astern", MS_VAR_LINK, MS_ROLE_STATE, 0);
  static const char *const names[7] = {"X_ahead", "Y_ahead", "N_ahead", "X_astern",
                                       "Y_astern", "N_astern", "force"};
  static const char *const units[7] = {"N", "N", "N m", "N", "N", "N m", "N"};
  for (int i = 0; i < 7; i++) v->out[i] = dp_add_var(t, names[i], MS_ROLE_OUTPUT, 0, units[i], 0);
  const ms_type *tm = ms_mob_system_module_type(ms_dp_system_mob(s->dps));
  if (v->out[6] < 0 || ms_type_set_var_target(t, v->ahead, tm) ||
      ms_type_set_var_target(t, v->astern, tm))
    return mb_model_error(s, err, "Connector variables");
  static const char *const modes[3] = {"released", "connected", "broken"};
  for (int m = 0; m < 3; m++)
    if (ms_type_add_mode(t, modes[m]) != m ||
        ms_mode_add_algebraic_group(t, m, v->out, 7, m == MS_CONNECTOR_CONNECTED ? connector_loads : no_loads,
                                    &s->self) != MS_OK)
      return mb_model_error(s, err, "Connector modes");
  int e_con = ms_type_add_event(t, "connect", MS_EVENT_OPEN);
  int e_rel = ms_type_add_event(t, "release", MS_EVENT_OPEN);
  int e_brk = ms_type_add_event(t, "broken", MS_EVENT_CLOSED);
  /* connect: released -> connected, else unchanged; release: connected -> released,
   * else unchanged (a broken connector stays broken) */
  const int edges[6][3] = {{MS_CONNECTOR_RELEASED, MS_CONNECTOR_CONNECTED, 0},
                           {MS_CONNECTOR_CONNECTED, MS_CONNECTOR_CONNECTED, 0},
                           {MS_CONNECTOR_BROKEN, MS_CONNECTOR_BROKEN, 0},
                           {MS_CONNECTOR_CONNECTED, MS_CONNECTOR_RELEASED, 1},
                           {MS_CONNECTOR_RELEASED, MS_CONNECTOR_RELEASED, 1},
                           {MS_CONNECTOR_BROKEN, MS_CONNECTOR_BROKEN, 1}};
  if (e_con < 0 || e_rel < 0 || e_brk < 0) return mb_model_error(s, err, "Connector events");
  for (int i = 0; i < 6; i++) {
    int tr = ms_type_add_transition(t, edges[i][0], edges[i][1]);
    if (tr < 0 || ms_trans_add_event(t, tr, edges[i][2] ? e_rel : e_con))
      return mb_model_error(s, err, "Connector transitions");
  }
  int tr = ms_type_add_transition(t, MS_CONNECTOR_CONNECTED, MS_CONNECTOR_BROKEN);
  if (tr < 0 || ms_trans_add_event(t, tr, e_brk) || ms_trans_set_guard(t, tr, break_guard, &s->self))
    return mb_model_error(s, err, "Connector transitions");
  return MS_OK;
}

static int csum_loads(ms_eval *ev, double *values, void *user) {
  const ms_mb_system *s = ((const mb_user *)user)->s;
  ms_cid self = ms_self(ev);
  values[0] = values[1] = values[2] = 0;
  for (int side = 0; side < 2; side++) {
    int set = side ? s->vcs.as_astern : s->vcs.as_ahead;
    size_t n = ms_set_size(ev, self, set);
    for (size_t i = 0; i < n; i++) {
      ms_cid c = ms_set_member(ev, self, set, i);
      for (int j = 0; j < 3; j++) values[j] += ms_get(ev, c, s->vn.out[3 * side + j]);
    }
  }
  return 0;
}

static ms_status build_connector_sum(ms_mb_system *s, ms_error *err) {
  ms_type *t = s->t_csum = ms_model_add_type(s->model, "ConnectorSum", NULL);
  if (!t) return mb_model_error(s, err, "ConnectorSum");
  mb_csum_vars *v = &s->vcs;
  v->as_ahead = ms_type_add_var(t, "as_ahead", MS_VAR_SET, MS_ROLE_STATE, 0);
  v->as_astern = ms_type_add_var(t, "as_astern", MS_VAR_SET, MS_ROLE_STATE, 0);
  v->x = dp_add_var(t, "X", MS_ROLE_OUTPUT, 0, "N", 0);
  v->y = dp_add_var(t, "Y", MS_ROLE_OUTPUT, 0, "N", 0);
  v->n = dp_add_var(t, "N", MS_ROLE_OUTPUT, 0, "N m", 0);
  int mode = ms_type_add_mode(t, "summing");
  const int out[3] = {v->x, v->y, v->n};
  if (v->n < 0 || mode < 0 || ms_type_set_var_target(t, v->as_ahead, s->t_con) ||
      ms_type_set_var_target(t, v->as_astern, s->t_con) ||
      ms_mode_add_algebraic_group(t, mode, out, 3, csum_loads, &s->self) != MS_OK)
    return mb_model_error(s, err, "ConnectorSum");
  return MS_OK;
}

/* ------------------------------------------------------------------ Bridge -- */

static int bridge_tick_guard(ms_eval *ev, void *user) {
  const ms_mb_system *s = ((const mb_user *)user)->s;
  return ms_get_own(ev, s->vb.t_tick) != ms_time(ev) &&
         modules_sampled(ev, s, s->vb.ahead, s->vb.astern);
}

/* The held LF + WF position and velocity of point q of module m. */
static void point_of(ms_eval *ev, const ms_mb_system *s, ms_cid m, int q, double p[3], double v[3]) {
  const ms_mob_vars *mv = module_vars(s);
  for (int i = 0; i < 3; i++) {
    p[i] = ms_get(ev, m, mv->point[q][MS_MOB_POINT_X + i]);
    v[i] = ms_get(ev, m, mv->point[q][MS_MOB_POINT_VX + i]);
  }
}

static int bridge_tick(ms_eval *ev, void *user) {
  const ms_mb_system *s = ((const mb_user *)user)->s;
  const mb_bridge_vars *v = &s->vb;
  ms_cid self = ms_self(ev);
  ms_cid a = ms_get_link(ev, self, v->ahead), b = ms_get_link(ev, self, v->astern);
  double pa[3], va[3], pb[3], vb[3];
  point_of(ev, s, a, s->p_aft, pa, va);
  point_of(ev, s, b, s->p_fore, pb, vb);
  const int psi = module_vars(s)->psi;
  ms_bridge_motion m;
  ms_bridge_motion_of(&s->bridge, pa, va, ms_get(ev, a, psi), pb, vb, ms_get(ev, b, psi), &m);
  double t = ms_time(ev);
  int within = ms_bridge_within(&s->bridge, &m);
  double t_in = ms_get_own(ev, v->t_in);
  /* the hold time counts from the deployment: a stowed bridge is inside no tolerance */
  int stowed = ms_world_mode(ms_eval_world(ev), self) == MS_BRIDGE_STOWED;
  ms_set(ev, self, v->t_in, !within || stowed ? -1.0 : t_in < 0 ? t : t_in);
  for (int i = 0; i < 3; i++) ms_set(ev, self, v->rel[i], m.rel[i]);
  ms_set(ev, self, v->rel_psi, m.rel_heading);
  ms_set(ev, self, v->rel_speed, m.rel_speed);
  ms_set(ev, self, v->within, within);
  ms_set(ev, self, v->t_tick, t);
  return 0;
}

/* After this instant's tick: lower (k 1) or raise (k 0). */
static int bridge_rule(ms_eval *ev, void *user) {
  const mb_user *u = user;
  const ms_mb_system *s = u->s;
  double t = ms_time(ev);
  if (ms_get_own(ev, s->vb.t_tick) != t) return 0;
  int within = ms_get_own(ev, s->vb.within) != 0;
  int usable = ms_bridge_usable_next(&s->bridge, !u->k ? 1 : 0, within, ms_get_own(ev, s->vb.t_in), t);
  return u->k ? usable : !usable;
}

static ms_status build_bridge(ms_mb_system *s, ms_error *err) {
  ms_type *t = s->t_bridge = ms_model_add_type(s->model, "Bridge", NULL);
  if (!t) return mb_model_error(s, err, "Bridge");
  mb_bridge_vars *v = &s->vb;
  v->ahead = ms_type_add_var(t, "ahead", MS_VAR_LINK, MS_ROLE_STATE, 0);
  v->astern = ms_type_add_var(t, "astern", MS_VAR_LINK, MS_ROLE_STATE, 0);
  v->t_tick = dp_add_var(t, "t_tick", MS_ROLE_STATE, 0, "s", -1);
  v->t_in = dp_add_var(t, "t_inside", MS_ROLE_STATE, 0, "s", -1);
  static const char *const rel[3] = {"rel_longitudinal", "rel_lateral", "rel_vertical"};
  for (int i = 0; i < 3; i++) v->rel[i] = dp_add_var(t, rel[i], MS_ROLE_OUTPUT, 0, "m", 0);
  v->rel_psi = dp_add_var(t, "rel_heading", MS_ROLE_OUTPUT, 0, "rad", 0);
  v->rel_speed = dp_add_var(t, "rel_speed", MS_ROLE_OUTPUT, 0, "m/s", 0);
  v->within = dp_add_var(t, "within", MS_ROLE_OUTPUT, 0, "", 0);
  const ms_type *tm = ms_mob_system_module_type(ms_dp_system_mob(s->dps));
  if (v->within < 0 || ms_type_set_var_target(t, v->ahead, tm) ||
      ms_type_set_var_target(t, v->astern, tm))
    return mb_model_error(s, err, "Bridge variables");
  static const char *const modes[3] = {"stowed", "raised", "lowered"};
  for (int m = 0; m < 3; m++)
    if (ms_type_add_mode(t, modes[m]) != m) return mb_model_error(s, err, "Bridge modes");
  int e_dep = ms_type_add_event(t, "deploy", MS_EVENT_OPEN);
  int e_stow = ms_type_add_event(t, "stow", MS_EVENT_OPEN);
  int e_low = ms_type_add_event(t, "lower", MS_EVENT_CLOSED);
  int e_raise = ms_type_add_event(t, "raise", MS_EVENT_CLOSED);
  if (e_dep < 0 || e_stow < 0 || e_low < 0 || e_raise < 0)
    return mb_model_error(s, err, "Bridge events");
  s->bridge_rule[0] = (mb_user){s, 0}, s->bridge_rule[1] = (mb_user){s, 1};
  ms_status e = MS_OK;
#define BR_TRY(call) \
  if (e == MS_OK) e = (call)
  for (int m = 0; m < 3; m++) {
    int tick = ms_type_add_transition(t, m, m);
    BR_TRY(tick < 0 ? MS_ERR_STATE : ms_trans_set_guard(t, tick, bridge_tick_guard, &s->self));
    BR_TRY(ms_trans_set_action(t, tick, bridge_tick, &s->self));
    int stow = ms_type_add_transition(t, m, MS_BRIDGE_STOWED);
    BR_TRY(stow < 0 ? MS_ERR_STATE : ms_trans_add_event(t, stow, e_stow));
    int dep = ms_type_add_transition(t, m, m == MS_BRIDGE_STOWED ? MS_BRIDGE_RAISED : m);
    BR_TRY(dep < 0 ? MS_ERR_STATE : ms_trans_add_event(t, dep, e_dep));
  }
  int low = ms_type_add_transition(t, MS_BRIDGE_RAISED, MS_BRIDGE_LOWERED);
  int up = ms_type_add_transition(t, MS_BRIDGE_LOWERED, MS_BRIDGE_RAISED);
  BR_TRY(low < 0 || up < 0 ? MS_ERR_STATE : ms_trans_add_event(t, low, e_low));
  BR_TRY(ms_trans_add_event(t, up, e_raise));
  BR_TRY(ms_trans_set_guard(t, low, bridge_rule, &s->bridge_rule[1]));
  BR_TRY(ms_trans_set_guard(t, up, bridge_rule, &s->bridge_rule[0]));
#undef BR_TRY
  return e == MS_OK ? MS_OK : mb_model_error(s, err, "Bridge transitions");
}

ms_status mb_build_joints(ms_mb_system *s, ms_error *err) {
  ms_status st;
  if ((st = build_relsensor(s, err)) || (st = build_connector(s, err)) ||
      (st = build_connector_sum(s, err)) || (st = build_bridge(s, err)))
    return st;
  return MS_OK;
}
