/* The native kernel type Scenario: the scenario's clock. Its output `ramp` (an
 * algebraic function of time, connected to the Module's env_scale) ramps the
 * environmental loads up smoothly at the start. The commands are data: the component's
 * data block points to the compiled scenario the world runs (dp_scen_prog), so one
 * model serves every scenario and a restored world may continue under another. Each
 * command is taken at the discrete phase where it falls due (and the one before it was
 * taken) by the transition of its channel: a failure, a repair, a blackout or a
 * controller mode is a synchronisation with the device's or the controller's open
 * exported event through the Scenario's link for that kind of target (`thruster`,
 * `bus`, ...), which points at the next command's target, as a SHIFT supervisor would
 * do it (`thr:fail_stuck`); set points, paths, transit orders and a sensor failure's
 * parameters are written in the same transition. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <mobshift/base.h>

#include "base/ms_math.h"
#include "mob/dp_internal.h"

/* 0 -> 1 over the ramp time as (1 - cos(pi t / T)) / 2: no jump in the load nor in its
 * rate at either end. */
static int ramp_value(ms_eval *ev, double *value, void *user) {
  (void)user;
  const dp_scen_block *b = ms_data(ev);
  double T = b->prog->scen->ramp, t = ms_time(ev);
  *value = !(T > 0) || t >= T ? 1.0 : t <= 0 ? 0.0 : 0.5 * (1.0 - cos(MS_PI * t / T));
  return 0;
}

/* The next command is due (the previous ones are done and its time has come) and is of
 * this channel (u->k). */
static int due_guard(ms_eval *ev, void *user) {
  const dp_user *u = user;
  const dp_scen_block *b = ms_data(ev);
  int next = (int)ms_get_own(ev, u->s->vsc.next);
  const dp_scen_prog *p = b->prog;
  return next < p->n_cmd && p->cmd[next].channel == u->k && p->cmd[next].def->at <= ms_time(ev);
}

/* A sensor failure's parameters, in the sensor's units (gyros take degrees). */
static void sensor_parameters(ms_eval *ev, const ms_dp_system *s, const dp_command *c, ms_cid dev) {
  const ms_scen_command_def *d = c->def;
  const dp_sensor_vars *v = c->device == DP_DEV_POSREF ? &s->vpos
                            : c->device == DP_DEV_GYRO ? &s->vgyro
                                                       : &s->vwind;
  double angle = c->device == DP_DEV_GYRO ? MS_DEG : 1.0;
  ms_set(ev, dev, v->f_rate, d->rate * angle);
  ms_set(ev, dev, v->f_dir, d->direction_deg * MS_DEG);
  ms_set(ev, dev, v->f_offset, d->magnitude * angle);
  ms_set(ev, dev, v->f_factor, d->factor);
}

/* What the command writes besides its synchronisation. */
static void command_writes(ms_eval *ev, const ms_dp_system *s, const dp_command *c, ms_cid target) {
  const ms_scen_command_def *d = c->def;
  const dp_controller_vars *v = &s->vc;
  switch ((ms_scen_command)d->command) {
  case MS_CMD_SET_POINT:
  case MS_CMD_HEADING:
    if (d->has_position) {
      ms_set(ev, target, v->sp[0], d->position[0]);
      ms_set(ev, target, v->sp[1], d->position[1]);
    }
    if (d->has_heading) ms_set(ev, target, v->sp[2], ms_wrap_pi(d->heading_deg * MS_DEG));
    break;
  case MS_CMD_MOVE: {
    const ms_scen_waypoint *last = &d->waypoints[d->n_waypoints - 1];
    ms_set(ev, target, v->move_cmd, c->index);
    ms_set(ev, target, v->sp[0], last->north);
    ms_set(ev, target, v->sp[1], last->east);
    ms_set(ev, target, v->sp[2], ms_wrap_pi(last->heading_deg * MS_DEG));
    break;
  }
  case MS_CMD_TRANSIT:
    ms_set(ev, target, v->speed, d->speed);
    ms_set(ev, target, v->heading_cmd, ms_wrap_pi(d->heading_deg * MS_DEG));
    break;
  case MS_CMD_FAIL:
    if (c->device >= DP_DEV_POSREF) sensor_parameters(ev, s, c, target);
    break;
  case MS_CMD_REPAIR:
    if (c->device == DP_DEV_BUS) ms_set(ev, target, s->vb.tripped, 0);
    break;
  case MS_CMD_GENERATOR_TRIP: {
    unsigned tripped = (unsigned)ms_get(ev, target, s->vb.tripped) | 1u << d->generator;
    ms_set(ev, target, s->vb.tripped, tripped);
    break;
  }
  default: break;
  }
}

/* Takes the next command and points its kind's link at the target of the one after. */
static int command_action(ms_eval *ev, void *user) {
  const dp_user *u = user;
  const ms_dp_system *s = u->s;
  const dp_scen_block *b = ms_data(ev);
  const dp_scen_prog *p = b->prog;
  ms_cid self = ms_self(ev);
  int k = (int)ms_get_own(ev, s->vsc.next);
  const dp_command *c = &p->cmd[k];
  if (c->device == DP_DEV_MOB)
    s->hook->writes(s->hook->ctx, ev, c, ms_get_link(ev, self, s->chan[c->channel].var));
  else if (c->device != DP_DEV_SCENARIO)
    command_writes(ev, s, c, ms_get_link(ev, self, s->chan[c->channel].var));
  ms_set(ev, self, s->vsc.next, k + 1);
  if (!s->vsc.per_command && k + 1 < p->n_cmd && p->cmd[k + 1].link >= 0)
    ms_set_link(ev, self, s->chan[p->cmd[k + 1].channel].var, b->target[k + 1]);
  return 0;
}

/* The type a link kind points to (NULL: none in this model). */
static const ms_type *link_type(const ms_dp_system *s, int link) {
  switch (link) {
  case DP_LINK_THRUSTER: return s->t_thr;
  case DP_LINK_BUS: return s->t_bus;
  case DP_LINK_POSREF: return s->t_posref;
  case DP_LINK_GYRO: return s->t_gyro;
  case DP_LINK_WIND: return s->t_wind;
  case DP_LINK_CONTROLLER: return s->t_ctl;
  default:
    return s->hook && link - DP_LINK_MOB < s->hook->n_kinds
               ? s->hook->device_type(s->hook->ctx, 1 + link - DP_LINK_MOB)
               : NULL;
  }
}

static const char *const link_names[DP_LINK_COUNT] = {
    "thruster", "bus", "posref", "gyro", "wind_sensor", "controller",
    "mob_device_1", "mob_device_2", "mob_device_3"};

static int add_channel(ms_dp_system *s, ms_type *t, int mode, int var, int link, int event,
                       int own) {
  if (s->n_chan >= DP_MAX_CHANNELS) return -1;
  int j = s->n_chan++;
  s->chan[j] = (dp_channel){var, link, event, own};
  s->chan_user[j] = (dp_user){s, j};
  int tr = ms_type_add_transition(t, mode, mode);
  if (tr < 0 || ms_trans_set_guard(t, tr, due_guard, &s->chan_user[j]) != MS_OK ||
      ms_trans_set_action(t, tr, command_action, &s->chan_user[j]) != MS_OK)
    return -1;
  if (own >= 0) return ms_trans_add_event(t, tr, own) == MS_OK ? 0 : -1;
  if (event >= 0) return ms_trans_add_sync_link(t, tr, var, event) == MS_OK ? 0 : -1;
  return 0;
}

/* Each command's link kind and channel: the transition its kind of target and event
 * take. */
ms_status dp_prog_bind(const ms_dp_system *s, dp_scen_prog *p, ms_error *err) {
  for (int k = 0; k < p->n_cmd; k++) {
    dp_command *c = &p->cmd[k];
    int own = -1, event = -1;
    c->channel = -1;
    c->link = c->device == DP_DEV_SCENARIO ? -1
              : c->device == DP_DEV_MOB    ? DP_LINK_MOB + c->mob_kind - 1
              : c->device == DP_DEV_NONE   ? DP_LINK_CONTROLLER
                                           : c->device - DP_DEV_THRUSTER;
    if (c->device == DP_DEV_SCENARIO)
      own = ms_type_find_event(s->t_scen, c->event);
    else if (c->event[0])
      event = ms_type_find_event(link_type(s, c->link), c->event);
    if (s->vsc.per_command)
      c->channel = p == s->prog ? k : -1;
    for (int j = 0; !s->vsc.per_command && j < s->n_chan && c->channel < 0; j++)
      if (s->chan[j].own == own && (own >= 0 || (s->chan[j].link == c->link && s->chan[j].event == event)))
        c->channel = j;
    if (c->channel < 0 || (c->event[0] && own < 0 && event < 0))
      return ms_error_set(err, MS_ERR_STATE, "dp system: scenario command %d: no transition "
                          "for its event '%s'", k, c->event);
  }
  return MS_OK;
}

/* A MOB's commands for its supervisor, as the Scenario's closed exported events: taken
 * when due, together with the supervisor's transitions labelled scenario:EVENT (the
 * command then waits while the supervisor has such a transition whose guard is false). */
static ms_status add_mob_events(const ms_dp_system *s, ms_type *t) {
  if (ms_type_add_event(t, "assemble", MS_EVENT_CLOSED) < 0 ||
      ms_type_add_event(t, "hold", MS_EVENT_CLOSED) < 0)
    return MS_ERR_STATE;
  for (int m = 1; m <= s->hook->n_modules; m++) {
    char name[32];
    snprintf(name, sizeof name, "disassemble_%d", m);
    if (ms_type_add_event(t, name, MS_EVENT_CLOSED) < 0) return MS_ERR_STATE;
    snprintf(name, sizeof name, "rejoin_%d", m);
    if (ms_type_add_event(t, name, MS_EVENT_CLOSED) < 0) return MS_ERR_STATE;
  }
  return MS_OK;
}

/* One model for every scenario: a link per kind of target and a channel per (kind,
 * open event of its type), and one for a bus without a synchronisation (a generator
 * trip that leaves a generator): 30 for the shipped DP file. The kernel's discrete phase
 * keeps a 32-bit mask per mode of the edges that cannot start a search (discrete.c,
 * skip_mask; an edge past 32 would read another's bit), so more are refused. */
static ms_status per_kind_channels(ms_dp_system *s, ms_type *t, int mode, ms_error *err) {
  for (int l = 0; l < DP_LINK_COUNT; l++) {
    const ms_type *tt = link_type(s, l);
    if (!tt) continue;
    int link = s->vsc.link[l] = ms_type_add_var(t, link_names[l], MS_VAR_LINK, MS_ROLE_STATE, 0);
    /* without a synchronisation: only a bus's generator trip that leaves a generator */
    if (link < 0 || ms_type_set_var_target(t, link, tt) != MS_OK ||
        (l == DP_LINK_BUS && add_channel(s, t, mode, link, l, -1, -1) < 0))
      return dp_model_error(s, err, "Scenario commands");
    for (int e = 0; e < ms_type_event_count(tt); e++)
      if (ms_type_event_kind(tt, e) == MS_EVENT_OPEN && add_channel(s, t, mode, link, l, e, -1) < 0)
        return dp_model_error(s, err, "Scenario commands");
  }
  if (s->n_chan > 32)
    return ms_error_set(err, MS_ERR_LIMIT, "dp system: the Scenario needs %d transitions; the "
                        "kernel's discrete phase takes 32 edges in one mode", s->n_chan);
  return MS_OK;
}

/* A MOB's Scenario: its own events for the supervisor are passive edges, and with the
 * kinds' channels they would pass the 32 edges that cache holds (an edge past 32 reads
 * another's bit: a command would wait forever, or the supervisor's events would start
 * their searches elsewhere, which changes the order of an instant's writes). So, as before the commands became data, one transition and one link
 * (`target_k`) per command of the MOB's scenario, in command order; the world's
 * scenario cannot be switched (ms_dp_scenario_compile refuses a MOB's system). */
static ms_status per_command_channels(ms_dp_system *s, ms_type *t, int mode, ms_error *err) {
  dp_scen_prog *p = s->prog;
  for (int k = 0; k < p->n_cmd; k++) {
    dp_command *c = &p->cmd[k];
    c->link = c->device == DP_DEV_SCENARIO ? -1
              : c->device == DP_DEV_MOB    ? DP_LINK_MOB + c->mob_kind - 1
              : c->device == DP_DEV_NONE   ? DP_LINK_CONTROLLER
                                           : c->device - DP_DEV_THRUSTER;
    if (c->device == DP_DEV_SCENARIO) {
      if (add_channel(s, t, mode, -1, -1, -1, ms_type_find_event(t, c->event)) < 0)
        return dp_model_error(s, err, "Scenario commands");
      continue;
    }
    const ms_type *tt = link_type(s, c->link);
    char name[32];
    snprintf(name, sizeof name, "target_%d", k);
    int link = ms_type_add_var(t, name, MS_VAR_LINK, MS_ROLE_STATE, 0);
    if (link < 0 || !tt || ms_type_set_var_target(t, link, tt) != MS_OK)
      return dp_model_error(s, err, "Scenario commands");
    int e = c->event[0] ? ms_type_find_event(tt, c->event) : -1;
    if ((c->event[0] && e < 0) || add_channel(s, t, mode, link, c->link, e, -1) < 0)
      return dp_model_error(s, err, "Scenario synchronisation");
  }
  return MS_OK;
}

/* A new Scenario runs the system's own scenario until told otherwise (dp_prog_use). */
static int scen_init(void *block, ms_world *w, ms_cid c, void *user) {
  (void)w, (void)c;
  dp_scen_block *b = block;
  b->prog = ((const ms_dp_system *)user)->prog;
  for (int k = 0; k <= MS_DP_MAX_COMMANDS; k++) b->target[k] = MS_NIL;
  return 0;
}

/* The compiled scenario is shared and immutable: its pointer is not state to hash (a
 * world's hash must not depend on where it lies in memory); the targets are. */
static uint64_t scen_hash(uint64_t h, const void *block, void *user) {
  (void)user;
  const dp_scen_block *b = block;
  return ms_hash_bytes(h, b->target, sizeof b->target);
}

ms_status dp_prog_use(const ms_dp_system *s, ms_world *w, ms_cid sc, const dp_scen_prog *p,
                      const ms_cid *target, ms_error *err) {
  dp_scen_block *b = ms_world_data(w, sc);
  if (!b) return ms_error_set(err, MS_ERR_ARG, "dp system: no Scenario component");
  int next = (int)ms_world_get(w, sc, s->vsc.next);
  if (next > p->n_cmd)
    return ms_error_set(err, MS_ERR_ARG, "dp system: the world took %d commands, the "
                        "scenario has %d", next, p->n_cmd);
  b->prog = p;
  for (int k = 0; k <= MS_DP_MAX_COMMANDS; k++) b->target[k] = k < p->n_cmd ? target[k] : MS_NIL;
  /* per command: every command's own link; else the next command's kind's */
  for (int k = s->vsc.per_command ? 0 : next; k < p->n_cmd; k++) {
    if (p->cmd[k].link >= 0) {
      ms_status st = ms_world_set_link(w, sc, s->chan[p->cmd[k].channel].var, b->target[k]);
      if (st != MS_OK) return ms_error_set(err, st, "dp system: %s", ms_world_error(w));
    }
    if (!s->vsc.per_command) break;
  }
  return MS_OK;
}

ms_status dp_build_scenario(ms_dp_system *s, ms_error *err) {
  ms_type *t = s->t_scen = ms_model_add_type(s->model, "Scenario", NULL);
  if (!t) return dp_model_error(s, err, "Scenario");
  s->vsc.next = dp_add_var(t, "next", MS_ROLE_STATE, 0, "", 0);
  s->vsc.ramp = dp_add_var(t, "ramp", MS_ROLE_OUTPUT, 0, "", 1);
  int mode = ms_type_add_mode(t, "running");
  const ms_data_def dd = {.size = sizeof(dp_scen_block), .init = scen_init, .hash = scen_hash,
                         .user = s};
  if (s->vsc.ramp < 0 || mode < 0 || ms_type_set_data(t, &dd) != MS_OK ||
      ms_mode_add_algebraic(t, mode, s->vsc.ramp, ramp_value, &s->self) != MS_OK)
    return dp_model_error(s, err, "Scenario");
  if (s->hook && add_mob_events(s, t) != MS_OK) return dp_model_error(s, err, "Scenario events");
  s->n_chan = 0;
  for (int l = 0; l < DP_LINK_COUNT; l++) s->vsc.link[l] = -1;
  s->vsc.per_command = s->hook != NULL;
  ms_status st = s->vsc.per_command ? per_command_channels(s, t, mode, err)
                                    : per_kind_channels(s, t, mode, err);
  if (st != MS_OK) return st;
  return dp_prog_bind(s, s->prog, err);
}
