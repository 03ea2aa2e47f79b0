/* The native kernel type Controller (the paper's Control_Layer: a set of
 * Platf_Controller, one per mode). Its mode chooses the law: station_keeping (PID on
 * the observer's estimate towards a set point reached through the reference model),
 * manoeuvring (the same PID tracking the reference model along a scenario's path),
 * transit (surge speed and heading), plugin (a shared object, controller.h). A mode is
 * entered through the open exported event of its name (station_keeping, manoeuvring,
 * transit, plugin), taken with the Scenario's commands or a SHIFT supervisor; the new
 * law starts with a bumpless transfer from the last force. One control step per world step, after the
 * device control's estimate at this instant. The laws' states are the data block. */
#include <math.h>
#include <stddef.h>
#include <string.h>

#include "base/ms_math.h"
#include "mob/dp_internal.h"

#define CTL_MODES 4

typedef struct controller_block {
  ms_pid_state pid;
  ms_transit_state transit;
  ms_refmodel_state ref;
  double sp_last[3];  /* set point the reference model was sent to [m, m, rad] */
  double tau_last[3]; /* last commanded force [N, N, N m] */
  int ref_index;      /* reference model in use: 0 set points, 1 + k command k's path */
  int mode_last;      /* mode of the last step (-1 before the first) */
  int started;
  int pad_;
  /* the plug-in's state follows, at an offset that is a multiple of 16 */
} controller_block;

#define PLUGIN_OFFSET ((sizeof(controller_block) + 15u) / 16u * 16u)

static int control_guard(ms_eval *ev, void *user) {
  const ms_dp_system *s = ((const dp_user *)user)->s;
  double t = ms_time(ev);
  if (ms_get_own(ev, s->vc.t_ctl) == t) return 0;
  /* a MOB's Platform writes the set point of a following module at each step first */
  if (ms_get_own(ev, s->vc.sp_wait) != 0 && ms_get_own(ev, s->vc.t_sp) != t) return 0;
  ms_cid d = ms_get_link(ev, ms_self(ev), s->vc.devctl);
  return ms_get(ev, d, s->vd.t_est) == t;
}

/* What the laws see: the estimate, the wind feed-forward, the saturation flag. */
static void control_input(ms_eval *ev, const ms_dp_system *s, int mode, ms_controller_input *in) {
  memset(in, 0, sizeof *in);
  ms_cid d = ms_get_link(ev, ms_self(ev), s->vc.devctl);
  in->t = ms_time(ev);
  in->dt = s->dt;
  for (int i = 0; i < 3; i++) {
    in->eta_hat[i] = ms_get(ev, d, s->vd.eta_hat[i]);
    in->nu_hat[i] = ms_get(ev, d, s->vd.nu_hat[i]);
    in->b_hat[i] = ms_get(ev, d, s->vd.b_hat[i]);
    in->eta_meas[i] = in->eta_hat[i];
  }
  if (s->dp->controller.wind_feedforward && s->n_wind > 0) {
    /* the wind force on the module as the hull feels it: during the load ramp-up the
     * Module scales its wind force by env_scale, and so does the feed-forward */
    double v_ned[2] = {0, 0};
    ms_wind_force(ms_mob_module_wind_body(s->mod), ms_get(ev, d, s->vd.wind_speed),
                  ms_get(ev, d, s->vd.wind_dir), in->eta_hat[2], v_ned, in->tau_wind_ff, NULL);
    ms_cid mod = ms_get_link(ev, ms_self(ev), s->vc.module);
    double k = ms_get(ev, mod, ms_mob_system_vars(s->mob)->env_scale);
    for (int i = 0; i < 3; i++) in->tau_wind_ff[i] *= k;
  }
  in->saturated = (int)ms_get(ev, d, s->vd.saturated);
  in->mode = mode;
}

/* The reference model of the mode: set points (index 0) or a move's path (1 + k);
 * a change of model starts the new one at rest at the current reference. */
/* The scenario the world runs (its reference models), through the Scenario link. */
static const dp_scen_prog *scenario_of(ms_eval *ev, const ms_dp_system *s) {
  ms_cid sc = ms_get_link(ev, ms_self(ev), s->vc.scenario);
  return ms_cid_is_nil(sc) ? s->prog : dp_prog_of(ev, sc);
}

static void reference(ms_eval *ev, const ms_dp_system *s, controller_block *b, int mode,
                      const double sp[3], ms_controller_input *in) {
  const dp_controller_vars *v = &s->vc;
  const dp_scen_prog *p = scenario_of(ev, s);
  int want = 0;
  if (mode == MS_CONTROL_MANOEUVRING) {
    int k = (int)ms_get_own(ev, v->move_cmd); /* a scenario command's index */
    if (k >= 0 && k < p->scen->n_commands && p->scen->commands[k].command == MS_CMD_MOVE)
      want = 1 + k;
  }
  if (want != b->ref_index) {
    double eta0[3] = {b->ref.x[0], b->ref.x[1], b->ref.x[2]};
    ms_refmodel_state_init(&p->ref[want], &b->ref, eta0);
    b->ref_index = want;
    if (want == 0) ms_refmodel_set_target(&p->ref[0], &b->ref, b->sp_last);
  }
  if (want == 0 && memcmp(sp, b->sp_last, sizeof b->sp_last) != 0) {
    ms_refmodel_set_target(&p->ref[0], &b->ref, sp);
    memcpy(b->sp_last, sp, sizeof b->sp_last);
  }
  ms_refmodel_step(&p->ref[want], &b->ref, s->dt);
  ms_refmodel_output(&b->ref, in->eta_hat[2], in->eta_ref, in->nu_ref, in->a_ref);
}

/* Out of transit the old set point may be kilometres away: the reference starts where
 * the module is, moving as it moves, and heads for a set point commanded at this
 * instant, or else for where it can stop at the reference model's deceleration,
 * v^2 / (2 a_max) ahead, and holds there (the new set point is written back). */
static void leave_transit(ms_eval *ev, const ms_dp_system *s, controller_block *b,
                          const ms_controller_input *in, double sp[3]) {
  const dp_controller_vars *v = &s->vc;
  const dp_scen_prog *p = scenario_of(ev, s);
  int commanded = memcmp(sp, b->sp_last, sizeof b->sp_last) != 0;
  ms_refmodel_state_init(&p->ref[0], &b->ref, in->eta_hat);
  ms_refmodel_state_set_velocity(&p->ref[0], &b->ref, in->eta_hat[2], in->nu_hat);
  b->ref_index = 0;
  if (!commanded) {
    double c = cos(in->eta_hat[2]), sn = sin(in->eta_hat[2]);
    double vn = c * in->nu_hat[0] - sn * in->nu_hat[1], ve = sn * in->nu_hat[0] + c * in->nu_hat[1];
    double speed = hypot(vn, ve), ahead = speed / (2.0 * p->ref[0].accel_max);
    sp[0] = in->eta_hat[0] + vn * ahead, sp[1] = in->eta_hat[1] + ve * ahead;
    sp[2] = in->eta_hat[2];
    for (int i = 0; i < 3; i++) ms_set(ev, ms_self(ev), v->sp[i], sp[i]);
  }
  memcpy(b->sp_last, sp, sizeof b->sp_last);
  ms_refmodel_set_target(&p->ref[0], &b->ref, sp);
}

static void *plugin_state(controller_block *b) { return (unsigned char *)b + PLUGIN_OFFSET; }

/* Restarts the law of `mode` so that its force continues from tau_last. */
static ms_status bumpless(ms_eval *ev, const ms_dp_system *s, controller_block *b, int mode,
                          const ms_controller_input *in, ms_error *err) {
  const dp_controller_vars *v = &s->vc;
  switch (mode) {
  case MS_CONTROL_TRANSIT:
    ms_transit_reset_bumpless(&s->transit, &b->transit, in, ms_get_own(ev, v->speed),
                              ms_get_own(ev, v->heading_cmd), b->tau_last);
    return MS_OK;
  case MS_CONTROL_PLUGIN:
    return s->plugin ? ms_controller_plugin_reset(s->plugin, plugin_state(b), in, b->tau_last, err)
                     : MS_OK;
  default:
    ms_pid_reset_bumpless(&s->pid, &b->pid, in, b->tau_last);
    return MS_OK;
  }
}

static int control_action(ms_eval *ev, void *user) {
  const dp_user *u = user;
  const ms_dp_system *s = u->s;
  const dp_controller_vars *v = &s->vc;
  controller_block *b = ms_data(ev);
  ms_cid self = ms_self(ev);
  int mode = u->k;
  ms_controller_input in;
  ms_error err;
  control_input(ev, s, mode, &in);
  if (!b->started) {
    /* the reference starts at the set point: an initial offset is a step for the law */
    double sp[3] = {ms_get_own(ev, v->sp[0]), ms_get_own(ev, v->sp[1]), ms_get_own(ev, v->sp[2])};
    ms_refmodel_state_init(&scenario_of(ev, s)->ref[0], &b->ref, sp);
    memcpy(b->sp_last, sp, sizeof sp);
    b->started = 1;
    if (s->plugin && ms_controller_plugin_start(s->plugin, plugin_state(b), &in, &err) != MS_OK)
      return ms_fail(ev, MS_ERR_PLUGIN, "%s", err.message);
  }
  double sp[3] = {ms_get_own(ev, v->sp[0]), ms_get_own(ev, v->sp[1]), ms_get_own(ev, v->sp[2])};
  if (b->mode_last == MS_CONTROL_TRANSIT && mode != MS_CONTROL_TRANSIT)
    leave_transit(ev, s, b, &in, sp);
  if (ms_get_own(ev, v->sp_wait) != 0 && mode == MS_CONTROL_STATION_KEEPING) {
    /* a MOB's follower: its Platform's set point moves with the leader at every step and
     * is the reference itself (a reference model would only add lag to the tracking) */
    ms_refmodel_state_init(&scenario_of(ev, s)->ref[0], &b->ref, sp);
    memcpy(b->sp_last, sp, sizeof b->sp_last);
    b->ref_index = 0;
  }
  reference(ev, s, b, mode, sp, &in);
  if (b->mode_last >= 0 && b->mode_last != mode && bumpless(ev, s, b, mode, &in, &err) != MS_OK)
    return ms_fail(ev, MS_ERR_PLUGIN, "%s", err.message);
  double tau[3];
  switch (mode) {
  case MS_CONTROL_TRANSIT:
    ms_transit_compute_to(&s->transit, &b->transit, &in, ms_get_own(ev, v->speed),
                          ms_get_own(ev, v->heading_cmd), tau);
    break;
  case MS_CONTROL_PLUGIN:
    if (!s->plugin)
      return ms_fail(ev, MS_ERR_STATE, "controller: mode plugin but no plug-in is configured");
    if (ms_controller_plugin_compute(s->plugin, plugin_state(b), &in, tau, &err) != MS_OK)
      return ms_fail(ev, err.status, "%s", err.message);
    break;
  default:
    ms_pid_compute(&s->pid, &b->pid, &in, tau);
  }
  for (int i = 0; i < 3; i++) {
    if (!isfinite(tau[i]))
      return ms_fail(ev, MS_ERR_NONFINITE, "controller (%s): non-finite force at t=%.17g s",
                     ms_controller_mode_name((ms_controller_mode)mode), in.t);
    ms_set(ev, self, v->tau[i], tau[i]);
    ms_set(ev, self, v->eta_ref[i], in.eta_ref[i]);
    b->tau_last[i] = tau[i];
  }
  b->mode_last = mode;
  ms_set(ev, self, v->t_ctl, in.t);
  return 0;
}

static int block_init(void *block, ms_world *w, ms_cid c, void *user) {
  (void)w, (void)c, (void)user;
  controller_block *b = block;
  b->mode_last = -1;
  return 0;
}

ms_status dp_build_controller(ms_dp_system *s, ms_error *err) {
  ms_type *t = s->t_ctl = ms_model_add_type(s->model, "Controller", NULL);
  if (!t) return dp_model_error(s, err, "Controller");
  dp_controller_vars *v = &s->vc;
  v->devctl = ms_type_add_var(t, "devctl", MS_VAR_LINK, MS_ROLE_STATE, 0);
  v->module = ms_type_add_var(t, "module", MS_VAR_LINK, MS_ROLE_STATE, 0);
  v->scenario = ms_type_add_var(t, "scenario", MS_VAR_LINK, MS_ROLE_STATE, 0);
  v->t_ctl = dp_add_var(t, "t_control", MS_ROLE_STATE, 0, "s", -1);
  static const char *const sp[3] = {"x_sp", "y_sp", "psi_sp"};
  static const char *const tau[3] = {"X_cmd", "Y_cmd", "N_cmd"};
  static const char *const ref[3] = {"x_ref", "y_ref", "psi_ref"};
  static const char *const u_eta[3] = {"m", "m", "rad"}, *const u_f[3] = {"N", "N", "N m"};
  for (int i = 0; i < 3; i++) {
    v->sp[i] = dp_add_var(t, sp[i], MS_ROLE_STATE, 0, u_eta[i], 0);
    v->tau[i] = dp_add_var(t, tau[i], MS_ROLE_OUTPUT, 0, u_f[i], 0);
    v->eta_ref[i] = dp_add_var(t, ref[i], MS_ROLE_OUTPUT, 0, u_eta[i], 0);
  }
  v->move_cmd = dp_add_var(t, "move_cmd", MS_ROLE_STATE, 0, "", -1);
  v->speed = dp_add_var(t, "speed_cmd", MS_ROLE_STATE, 0, "m/s", 0);
  v->heading_cmd = dp_add_var(t, "heading_cmd", MS_ROLE_STATE, 0, "rad", 0);
  v->sp_wait = dp_add_var(t, "sp_wait", MS_ROLE_STATE, 0, "", 0);
  v->t_sp = dp_add_var(t, "t_sp", MS_ROLE_STATE, 0, "s", -1);
  if (v->t_sp < 0 || ms_type_set_var_target(t, v->devctl, s->t_devctl) != MS_OK ||
      ms_type_set_var_target(t, v->module, s->t_mod) != MS_OK)
    return dp_model_error(s, err, "Controller variables");
  size_t extra = s->plugin ? ms_controller_plugin_state_size(s->plugin) : 0;
  ms_data_def dd = {.size = PLUGIN_OFFSET + extra, .init = block_init};
  if (ms_type_set_data(t, &dd) != MS_OK) return dp_model_error(s, err, "Controller");
  int ev[CTL_MODES];
  for (int m = 0; m < CTL_MODES; m++) {
    s->ctl_mode[m] = (dp_user){s, m};
    const char *name = ms_controller_mode_name((ms_controller_mode)m);
    if (ms_type_add_mode(t, name) != m || (ev[m] = ms_type_add_event(t, name, MS_EVENT_OPEN)) < 0)
      return dp_model_error(s, err, "Controller modes");
  }
  for (int m = 0; m < CTL_MODES; m++) {
    int step = ms_type_add_transition(t, m, m);
    int tr = ms_type_add_transition(t, MS_MODE_ANY, m);
    if (step < 0 || tr < 0 || ms_trans_set_guard(t, step, control_guard, &s->ctl_mode[m]) ||
        ms_trans_set_action(t, step, control_action, &s->ctl_mode[m]) ||
        ms_trans_add_event(t, tr, ev[m]))
      return dp_model_error(s, err, "Controller transitions");
  }
  return MS_OK;
}

ms_status dp_controller_start(const ms_dp_system *s, ms_world *w, ms_cid c) {
  (void)s;
  controller_block *b = ms_world_data(w, c);
  if (!b) return MS_ERR_STATE;
  ms_pid_state_init(&b->pid);
  ms_transit_state_init(&b->transit);
  b->mode_last = -1;
  return MS_OK;
}
