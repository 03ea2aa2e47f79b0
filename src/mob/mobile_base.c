/* The MOB of several modules (mobile_base.h): compiles the MOB file over one module
 * description and one DP system description shared by every module, builds the joints'
 * and platforms' native types, the Scenario (with the MOB's commands as its events) and
 * the supervisor into one kernel model, and creates and wires a world's components. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/ms_math.h"
#include "mob/mb_internal.h"

/* ------------------------------------------------------------ the hook -- */

static int hook_module(const void *ctx, const char *name) {
  const ms_mb_system *s = ctx;
  for (int k = 0; k < s->n; k++)
    if (!strcmp(s->mb->modules[k].name, name)) return k;
  return -1;
}

/* relpos_K, connector_K, bridge_K for the joint K = 1 .. n-1 */
static int hook_device(const void *ctx, const char *name, int *index) {
  const ms_mb_system *s = ctx;
  static const struct {
    const char *prefix;
    int kind;
  } kinds[3] = {{"relpos_", MB_DEV_RELSENSOR}, {"connector_", MB_DEV_CONNECTOR}, {"bridge_", MB_DEV_BRIDGE}};
  for (int i = 0; i < 3; i++) {
    size_t n = strlen(kinds[i].prefix);
    if (strncmp(name, kinds[i].prefix, n) != 0) continue;
    char *end;
    long j = strtol(name + n, &end, 10);
    if (*end || end == name + n || j < 1 || j >= s->n) return 0;
    *index = (int)j - 1;
    return kinds[i].kind;
  }
  return 0;
}

static int hook_failure(const void *ctx, int kind, int failure, char *event, size_t n) {
  (void)ctx;
  return kind == MB_DEV_RELSENSOR && mb_rel_failure_event(failure, event, n);
}

static const ms_type *hook_type(const void *ctx, int kind) {
  const ms_mb_system *s = ctx;
  return kind == MB_DEV_RELSENSOR ? s->t_rel : kind == MB_DEV_CONNECTOR ? s->t_con : s->t_bridge;
}

static void hook_writes(const void *ctx, ms_eval *ev, const dp_command *c, ms_cid target) {
  if (c->mob_kind == MB_DEV_RELSENSOR) mb_rel_writes(ctx, ev, c, target);
}

/* ------------------------------------------------------------- compile -- */

static int point_index(const ms_mob_module_def *md, const char *name) {
  for (int q = 0; q < md->n_points; q++)
    if (!strcmp(md->points[q].name, name)) return q;
  return -1;
}

static ms_status compile(ms_mb_system *s, ms_error *err) {
  const ms_mb_def *mb = s->mb;
  const ms_mob_module_def *md = ms_mob_module_def_of(s->mod);
  if (mb->n_modules < 2 || mb->n_modules > MS_MB_MAX_MODULES)
    return ms_error_set(err, MS_ERR_ARG, "%s: %d modules (2..%d)", mb->source, mb->n_modules,
                        MS_MB_MAX_MODULES);
  s->n = mb->n_modules;
  const struct {
    const char *key, *name;
    int *out;
  } pts[3] = {{"bridge.fore_point", mb->bridge.fore_point, &s->p_fore},
              {"bridge.aft_point", mb->bridge.aft_point, &s->p_aft},
              {"runway.point", mb->runway.point, &s->p_runway}};
  for (int i = 0; i < 3; i++)
    if ((*pts[i].out = point_index(md, pts[i].name)) < 0)
      return ms_error_set(err, MS_ERR_SCHEMA, "%s: %s: no point '%s' in the module file %s",
                          mb->source, pts[i].key, pts[i].name, md->source);
  const double *rf = md->points[s->p_fore].position, *ra = md->points[s->p_aft].position;
  if (!(rf[0] > ra[0]))
    return ms_error_set(err, MS_ERR_SCHEMA, "%s: bridge: the fore point '%s' must lie ahead of "
                        "the aft point '%s' (x %g <= %g m)", mb->source, mb->bridge.fore_point,
                        mb->bridge.aft_point, rf[0], ra[0]);
  s->spacing = rf[0] - ra[0] + mb->gap;
  for (int k = 0; k < s->n; k++) s->slot[k] = -k * s->spacing;
  s->psi0 = ms_wrap_pi(mb->heading_deg * MS_DEG);
  s->con = (ms_connector_def){{ra[0], ra[1]}, {rf[0], rf[1]}, mb->gap, mb->connector.stiffness,
                              mb->connector.damping, mb->connector.breaking_load};
  const ms_mb_bridge_def *b = &mb->bridge;
  s->bridge = (ms_bridge_def){b->tol_longitudinal, b->tol_lateral, b->tol_vertical,
                              b->tol_heading_deg * MS_DEG, b->tol_speed, b->hold_time, mb->gap};
  const ms_mb_relsensor_def *r = &mb->relsensor;
  s->rel = (ms_relsensor_def){r->sigma, r->heading_sigma_deg * MS_DEG, r->bias_sigma,
                              r->bias_time, r->period};
  s->capture = mb->capture_distance, s->capture_psi = mb->capture_heading_deg * MS_DEG;
  ms_status st;
  if ((st = ms_connector_check(&s->con, err)) || (st = ms_bridge_check(&s->bridge, err)) ||
      (st = ms_relsensor_check(&s->rel, err)))
    return st;
  /* the default supervisor keeps the first module (the leader) in the MOB */
  for (int k = 0; k < s->scen->n_commands && !s->sup.build; k++) {
    const ms_scen_command_def *c = &s->scen->commands[k];
    if ((c->command == MS_CMD_DISASSEMBLE || c->command == MS_CMD_REJOIN) &&
        hook_module(s, c->module) == 0)
      return ms_error_set_at(err, MS_ERR_SCHEMA, s->scen->source, c->line, c->col,
                             "commands[%d]: the default supervisor keeps the first module "
                             "'%s' (the MOB's leader) in the MOB",
                             k, c->module);
  }
  return MS_OK;
}

/* The variables of a supervisor's type by the names docs/mob-base.md gives (a SHIFT
 * type may lack some: -1). */
static void supervisor_vars(ms_mb_system *s) {
  const ms_type *t = s->t_sup;
  mb_sup_vars *v = &s->vs;
  v->scenario = ms_type_find_var(t, "scenario");
  for (int k = 0; k < s->n; k++) {
    char name[32];
    snprintf(name, sizeof name, "platform_%d", k + 1);
    v->platform[k] = ms_type_find_var(t, name);
    if (k + 1 < s->n) {
      snprintf(name, sizeof name, "connector_%d", k + 1);
      v->connector[k] = ms_type_find_var(t, name);
      snprintf(name, sizeof name, "bridge_%d", k + 1);
      v->bridge[k] = ms_type_find_var(t, name);
    }
  }
  v->module = ms_type_find_var(t, "module");
}

ms_status ms_mb_system_create(const ms_mb_def *mb, const ms_mob_module *mod, const ms_mob_env *env,
                              const ms_dp_def *dp, const ms_scenario_def *scen, double dt,
                              const ms_mb_supervisor_builder *sup, ms_mb_system **out,
                              ms_error *err) {
  ms_mb_system *s = NULL;
  if (mb && mod && env && dp && scen && out) s = calloc(1, sizeof *s);
  if (!s && sup && sup->release) sup->release(sup->ctx);
  if (!mb || !mod || !env || !dp || !scen || !out)
    return ms_error_set(err, MS_ERR_ARG, "mob: NULL argument");
  *out = NULL;
  if (!s) return ms_error_set(err, MS_ERR_NOMEM, "mob: out of memory");
  if (sup) s->sup = *sup;
  s->mb = mb, s->mod = mod, s->env = env, s->dp = dp, s->scen = scen, s->dt = dt;
  s->self = (mb_user){s, 0};
  s->hook = (dp_mob_hook){.ctx = s, .n_modules = mb->n_modules, .module_index = hook_module,
                          .device = hook_device, .failure_event = hook_failure, .n_kinds = 3,
                          .device_type = hook_type, .writes = hook_writes};
  ms_status st;
  if (!s->sup.build && mb->supervisor[0]) {
    st = ms_error_set(err, MS_ERR_ARG, "%s: supervisor: a SHIFT supervisor is built by "
                      "ms_shift_mb_system_create (mobshift/shift_mob.h)", mb->source);
    goto fail;
  }
  if ((st = compile(s, err)) != MS_OK) goto fail;
  if (!(s->model = ms_model_create())) {
    st = ms_error_set(err, MS_ERR_NOMEM, "mob: out of memory");
    goto fail;
  }
  if ((st = dp_system_create_in(s->model, mod, env, dp, scen, dt, &s->hook, &s->dps, err)) ||
      (st = mb_build_joints(s, err)) || (st = mb_build_platform(s, err)) ||
      (st = dp_build_scenario(s->dps, err)))
    goto fail;
  if (!s->sup.build) {
    if ((st = mb_build_supervisor(s, err)) || (st = ms_model_finalize(s->model, err))) goto fail;
  } else {
    const ms_type *t = NULL;
    if ((st = s->sup.build(s->sup.ctx, s->model, mb, &t, err)) != MS_OK) goto fail;
    if (!t) {
      st = ms_error_set(err, MS_ERR_STATE, "%s: supervisor: the builder gave no type", mb->source);
      goto fail;
    }
    s->t_sup = t;
    if (!ms_model_is_finalized(s->model) && (st = ms_model_finalize(s->model, err))) goto fail;
    supervisor_vars(s);
  }
  *out = s;
  ms_error_clear(err);
  return MS_OK;
fail:
  ms_mb_system_free(s);
  return st;
}

void ms_mb_system_free(ms_mb_system *s) {
  if (!s) return;
  ms_dp_system_free(s->dps);
  if (s->sup.release) s->sup.release(s->sup.ctx); /* the SHIFT program before its model */
  ms_model_free(s->model);
  free(s);
}

const ms_model *ms_mb_system_model(const ms_mb_system *s) { return s->model; }
const ms_dp_system *ms_mb_system_dp(const ms_mb_system *s) { return s->dps; }

ms_world_def ms_mb_system_world_def(const ms_mb_system *s, uint64_t seed) {
  return ms_dp_system_world_def(s->dps, seed);
}

/* ----------------------------------------------------------------- add -- */

static ms_status world_error(ms_world *w, ms_status st, ms_error *err) {
  return ms_error_set(err, st, "mob: %s", ms_world_error(w)[0] ? ms_world_error(w) : ms_status_text(st));
}

/* Where module k starts: its slot, apart by k standoffs unless assembled. */
static void start_pose(const ms_mb_system *s, int k, double eta[3]) {
  double x = s->slot[k] - (s->mb->start_assembled ? 0.0 : k * s->mb->standoff);
  double c = cos(s->psi0), sn = sin(s->psi0);
  eta[0] = s->mb->position[0] + c * x;
  eta[1] = s->mb->position[1] + sn * x;
  eta[2] = s->psi0;
}

static ms_status add_module(const ms_mb_system *s, ms_world *w, ms_mb_handles *h, int k, ms_error *err) {
  const ms_dp_system *dps = s->dps;
  ms_dp_handles *m = &h->module[k];
  ms_status st = dp_add_parts(dps, w, h->scenario, k + 1, m, err);
  if (st != MS_OK) return st;
  const ms_mob_vars *mv = ms_mob_system_vars(ms_dp_system_mob(dps));
  double eta[3];
  start_pose(s, k, eta);
  ms_status e = MS_OK;
#define MB_TRY(call) \
  if (e == MS_OK) e = (call)
  MB_TRY(ms_world_set(w, m->module, mv->n, eta[0]));
  MB_TRY(ms_world_set(w, m->module, mv->e, eta[1]));
  MB_TRY(ms_world_set(w, m->module, mv->psi, eta[2]));
  MB_TRY(ms_world_set(w, m->module, mv->anchor_n, eta[0]));
  MB_TRY(ms_world_set(w, m->module, mv->anchor_e, eta[1]));
  for (int i = 0; i < 3; i++) MB_TRY(ms_world_set(w, m->controller, dps->vc.sp[i], eta[i]));
  MB_TRY(ms_world_create_component(w, s->t_csum, &h->connector_sum[k]));
  MB_TRY(ms_world_connect(w, m->module, mv->x_ext, h->connector_sum[k], s->vcs.x));
  MB_TRY(ms_world_connect(w, m->module, mv->y_ext, h->connector_sum[k], s->vcs.y));
  MB_TRY(ms_world_connect(w, m->module, mv->n_ext, h->connector_sum[k], s->vcs.n));
  MB_TRY(ms_world_create_component(w, s->t_plat, &h->platform[k]));
  ms_cid p = h->platform[k];
  MB_TRY(ms_world_set_link(w, p, s->vp.module, m->module));
  MB_TRY(ms_world_set_link(w, p, s->vp.devctl, m->devctl));
  MB_TRY(ms_world_set_link(w, p, s->vp.controller, m->controller));
  MB_TRY(ms_world_set(w, p, s->vp.slot, s->slot[k]));
  MB_TRY(ms_world_set(w, p, s->vp.in_mob, 1));
  if (k > 0) {
    MB_TRY(ms_world_set_link(w, p, s->vp.leader, h->platform[k - 1]));
    MB_TRY(ms_world_set_link(w, p, s->vp.upstream, h->platform[k - 1]));
  }
#undef MB_TRY
  return e == MS_OK ? MS_OK : world_error(w, e, err);
}

static ms_status add_joint(const ms_mb_system *s, ms_world *w, ms_mb_handles *h, int j, ms_error *err) {
  ms_cid a = h->module[j].module, b = h->module[j + 1].module;
  ms_status e = MS_OK;
#define MB_TRY(call) \
  if (e == MS_OK) e = (call)
  MB_TRY(ms_world_create_component(w, s->t_rel, &h->relsensor[j]));
  MB_TRY(ms_world_set_link(w, h->relsensor[j], s->vr.ahead, a));
  MB_TRY(ms_world_set_link(w, h->relsensor[j], s->vr.astern, b));
  MB_TRY(ms_world_set_link(w, h->relsensor[j], s->vr.scenario, h->scenario));
  MB_TRY(ms_world_set(w, h->relsensor[j], s->vr.index, j));
  MB_TRY(ms_world_set_link(w, h->platform[j + 1], s->vp.relsensor, h->relsensor[j]));
  MB_TRY(ms_world_create_component(w, s->t_con, &h->connector[j]));
  MB_TRY(ms_world_set_link(w, h->connector[j], s->vn.ahead, a));
  MB_TRY(ms_world_set_link(w, h->connector[j], s->vn.astern, b));
  MB_TRY(ms_world_set_add(w, h->connector_sum[j], s->vcs.as_ahead, h->connector[j]));
  MB_TRY(ms_world_set_add(w, h->connector_sum[j + 1], s->vcs.as_astern, h->connector[j]));
  MB_TRY(ms_world_create_component(w, s->t_bridge, &h->bridge[j]));
  MB_TRY(ms_world_set_link(w, h->bridge[j], s->vb.ahead, a));
  MB_TRY(ms_world_set_link(w, h->bridge[j], s->vb.astern, b));
#undef MB_TRY
  return e == MS_OK ? MS_OK : world_error(w, e, err);
}

static ms_status link_supervisor(const ms_mb_system *s, ms_world *w, ms_mb_handles *h, ms_error *err) {
  ms_status e = ms_world_create_component(w, s->t_sup, &h->supervisor);
  const mb_sup_vars *v = &s->vs;
  ms_cid c = h->supervisor;
  if (e == MS_OK && v->scenario >= 0) e = ms_world_set_link(w, c, v->scenario, h->scenario);
  for (int k = 0; k < s->n && e == MS_OK; k++) {
    if (v->platform[k] >= 0) e = ms_world_set_link(w, c, v->platform[k], h->platform[k]);
    if (k + 1 < s->n && e == MS_OK && v->connector[k] >= 0)
      e = ms_world_set_link(w, c, v->connector[k], h->connector[k]);
    if (k + 1 < s->n && e == MS_OK && v->bridge[k] >= 0)
      e = ms_world_set_link(w, c, v->bridge[k], h->bridge[k]);
  }
  return e == MS_OK ? MS_OK : world_error(w, e, err);
}

/* Each command's link: a module's device or controller, or a joint's device. */
static ms_status link_commands(const ms_mb_system *s, ms_world *w, const ms_mb_handles *h,
                               ms_error *err) {
  const ms_dp_system *dps = s->dps;
  const dp_scen_prog *p = dps->prog;
  ms_cid target[MS_DP_MAX_COMMANDS + 1];
  for (int k = 0; k < p->n_cmd; k++) {
    const dp_command *c = &p->cmd[k];
    target[k] = c->device == DP_DEV_SCENARIO            ? MS_NIL
                : c->device != DP_DEV_MOB               ? dp_command_target(p, &h->module[c->module], k)
                : c->mob_kind == MB_DEV_RELSENSOR ? h->relsensor[c->index]
                : c->mob_kind == MB_DEV_CONNECTOR ? h->connector[c->index]
                                                  : h->bridge[c->index];
  }
  return dp_prog_use(dps, w, h->scenario, p, target, err);
}

ms_status ms_mb_system_add(const ms_mb_system *s, ms_world *w, ms_mb_handles *h, ms_error *err) {
  if (!s || !w || !h) return ms_error_set(err, MS_ERR_ARG, "mob: NULL argument");
  memset(h, 0, sizeof *h);
  h->n_modules = s->n;
  ms_status st = ms_world_create_component(w, s->dps->t_scen, &h->scenario);
  if (st != MS_OK) return world_error(w, st, err);
  for (int k = 0; k < s->n; k++)
    if ((st = add_module(s, w, h, k, err)) != MS_OK) return st;
  for (int j = 0; j + 1 < s->n; j++)
    if ((st = add_joint(s, w, h, j, err)) != MS_OK) return st;
  if ((st = link_supervisor(s, w, h, err)) || (st = link_commands(s, w, h, err))) return st;
  ms_error_clear(err);
  return MS_OK;
}

/* -------------------------------------------------------------- output -- */

ms_status ms_mb_system_output(const ms_mb_system *s, ms_world *w, const ms_mb_handles *h,
                              ms_mb_output *o) {
  memset(o, 0, sizeof *o);
  o->n_modules = s->n;
  const ms_mob_vars *mv = ms_mob_system_vars(ms_dp_system_mob(s->dps));
  int runway_ok = 1;
  for (int k = 0; k < s->n; k++) {
    ms_status st = ms_dp_system_output(s->dps, w, &h->module[k], &o->module[k]);
    if (st != MS_OK) return st;
    ms_cid p = h->platform[k];
    o->platform_mode[k] = ms_world_mode(w, p);
    o->in_mob[k] = ms_world_get(w, p, s->vp.in_mob) != 0;
    o->arrived[k] = ms_world_get(w, p, s->vp.arrived) != 0;
    if (o->platform_mode[k] == MS_PLATFORM_FOLLOW && k > 0) {
      /* the truth: this module's pose in its leader's axes against the offset */
      ms_cid lp = ms_world_get_link(w, p, s->vp.leader);
      ms_cid lm = ms_world_get_link(w, lp, s->vp.module);
      double ea[3] = {ms_world_get(w, lm, mv->n), ms_world_get(w, lm, mv->e), ms_world_get(w, lm, mv->psi)};
      double rel[3];
      ms_relsensor_truth(ea, o->module[k].mob.eta, rel);
      o->rel_error[k][0] = rel[0] - ms_world_get(w, p, s->vp.off[0]);
      o->rel_error[k][1] = rel[1] - ms_world_get(w, p, s->vp.off[1]);
      o->rel_error[k][2] = rel[2];
    }
    if (o->in_mob[k]) {
      const int q = s->p_runway;
      /* the WF heave of the runway point: its NED z (the LF model keeps z at the body
       * point's height, so the difference from it is the wave motion) */
      double z = o->module[k].mob.point_pos[q][2] - ms_mob_module_def_of(s->mod)->points[q].position[2];
      double az = o->module[k].mob.point_acc[q][2];
      if (fabs(z) > s->mb->runway.heave_limit || fabs(az) > s->mb->runway.accel_limit) runway_ok = 0;
    }
  }
  for (int j = 0; j + 1 < s->n; j++) {
    ms_cid r = h->relsensor[j], b = h->bridge[j], c = h->connector[j];
    o->rel_meas[j][0] = ms_world_get(w, r, s->vr.x);
    o->rel_meas[j][1] = ms_world_get(w, r, s->vr.y);
    o->rel_meas[j][2] = ms_world_get(w, r, s->vr.psi);
    o->rel_valid[j] = ms_world_get(w, r, s->vr.valid) != 0;
    ms_mb_bridge_output *bo = &o->bridge[j];
    bo->mode = ms_world_mode(w, b);
    bo->usable = bo->mode == MS_BRIDGE_LOWERED;
    bo->within = ms_world_get(w, b, s->vb.within) != 0;
    for (int i = 0; i < 3; i++) bo->rel[i] = ms_world_get(w, b, s->vb.rel[i]);
    bo->rel_heading = ms_world_get(w, b, s->vb.rel_psi);
    bo->rel_speed = ms_world_get(w, b, s->vb.rel_speed);
    ms_mb_connector_output *co = &o->connector[j];
    co->mode = ms_world_mode(w, c);
    co->force = ms_world_get(w, c, s->vn.out[6]);
    /* the force on the module astern, back from its body axes to NED */
    double psi_b = o->module[j + 1].mob.eta[2], cb = cos(psi_b), sb = sin(psi_b);
    double fx = ms_world_get(w, c, s->vn.out[3]), fy = ms_world_get(w, c, s->vn.out[4]);
    co->force_ned[0] = cb * fx - sb * fy;
    co->force_ned[1] = sb * fx + cb * fy;
    ms_connector_load l;
    ms_connector_load_of(&s->con, o->module[j].mob.eta, o->module[j].mob.nu, o->module[j + 1].mob.eta,
                         o->module[j + 1].mob.nu, &l);
    co->extension[0] = l.extension[0], co->extension[1] = l.extension[1];
  }
  int m = ms_world_mode(w, h->supervisor);
  o->mode_name = ms_type_mode_name(s->t_sup, m);
  o->mode = -1;
  for (int i = 0; i < MS_MB_MODE_COUNT && o->mode_name; i++)
    if (!strcmp(o->mode_name, ms_mb_mode_name((ms_mb_mode)i))) o->mode = i;
  o->runway_ok = runway_ok;
  int bridges = 1;
  for (int j = 0; j + 1 < s->n; j++)
    if (o->in_mob[j] && o->in_mob[j + 1] && !o->bridge[j].usable) bridges = 0;
  o->air_ops = runway_ok && bridges && (o->mode == MS_MB_ASSEMBLED || o->mode == MS_MB_DEGRADED);
  return MS_OK;
}
