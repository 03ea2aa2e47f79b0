/* The Module component type: LF dynamics as a kernel flow, slowly varying loads sampled
 * at every discrete phase and held over the next step, outputs with WF motion. */
#include <mobshift/mob.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "mob/mob_internal.h"
#include "mob/platform/platform_internal.h"

struct ms_mob_system {
  const ms_mob_module *mod;
  const ms_mob_env *env;
  double dt;
  ms_model *model;
  int owns_model;    /* 0: built into a caller's model (ms_mob_system_create_in) */
  int layout_checked;
  ms_type *type;
  ms_mob_vars v;
  /* Evaluator caches: they seek by time, so they never hold state a world needs. The
   * wind (a function of time alone) is shared; the wave field at a module's anchor, its
   * drift coefficients and its WF phasors are per module (mob_cache). */
  int has_waves, has_drift, has_wf;
  ms_wind_eval wind;
  int n_wf; /* seaway components in the WF sum */
  struct mob_cache **caches;
  int ncaches, capcaches;
  struct mob_cache *spare; /* made when the system is built (checking the data), handed
                              to the first module that needs caches */
};

/* The caches of one module of one world (ms_world_id, handle), made when the module
 * first samples or is output. */
typedef struct mob_cache {
  uint64_t world;
  ms_cid cid;
  ms_wave_eval wave;
  ms_drift drift;
  ms_platform_wf *wf;
  int n_wf; /* seaway components in its WF sum */
  int has_wave, has_drift;
} mob_cache;

/* Caches of worlds other than the asking one are dropped beyond this many modules
 * (runs of a campaign make one world after another from one system). */
#define MOB_MAX_CACHES 64

/* The slow drift's coefficients are taken at the heading rounded to this grid [rad]
 * (0.057 deg, far below the 10 deg of the WAMIT headings), so ms_drift_slow reuses them
 * while the heading stays in one cell; a function of psi alone, so deterministic. */
#define MOB_DRIFT_PSI_STEP 1e-3

/* Held (sampled) values the flow reads. */
typedef struct held {
  double wind_speed; /* [m/s] */
  double drift[3];   /* [N, N, N m] */
} held;

/* Current (with solitons) at the module and the loads that depend on the stage state. */
static void module_loads(const ms_mob_system *s, double t, const double x[6], const held *h,
                         double cur[2], double sol[2], double tau_wind[3], double tau[3]) {
  const ms_mob_env *e = s->env;
  ms_current_velocity(&e->current, t, cur);
  sol[0] = sol[1] = 0.0;
  for (int i = 0; i < e->n_solitons; i++) {
    double v[2];
    ms_soliton_current(&e->solitons[i], x[0], x[1], t, v);
    sol[0] += v[0], sol[1] += v[1];
  }
  cur[0] += sol[0], cur[1] += sol[1];
  double c = cos(x[2]), sn = sin(x[2]);
  double v_ned[2] = {c * x[3] - sn * x[4], sn * x[3] + c * x[4]};
  ms_wind_force(&s->mod->wind_body, h->wind_speed, e->wind.dir_from, x[2], v_ned, tau_wind,
                NULL);
  for (int k = 0; k < 3; k++) tau[k] = tau_wind[k] + h->drift[k];
}

static int module_flow(ms_eval *ev, const double *x, double *dxdt, void *user) {
  ms_mob_system *s = user;
  ms_cid self = ms_self(ev);
  held h;
  h.wind_speed = ms_get(ev, self, s->v.wind_speed);
  h.drift[0] = ms_get(ev, self, s->v.drift_x);
  h.drift[1] = ms_get(ev, self, s->v.drift_y);
  h.drift[2] = ms_get(ev, self, s->v.drift_n);
  double cur[2], sol[2], tw[3], tau[3];
  double t = ms_time(ev);
  module_loads(s, t, x, &h, cur, sol, tw, tau);
  if (ms_platform_rhs(s->mod->platform, t, x, cur, tau, dxdt) != MS_OK)
    return ms_fail(ev, MS_ERR_NONFINITE, "module dynamics: non-finite derivative at t=%.17g",
                   t);
  return 0;
}

static void cache_free(mob_cache *c) {
  if (!c) return;
  ms_platform_wf_destroy(c->wf);
  if (c->has_drift) ms_drift_free(&c->drift);
  if (c->has_wave) ms_wave_eval_free(&c->wave);
  free(c);
}

static ms_status wf_create(const ms_mob_system *s, ms_platform_wf **out, int *n_out,
                           ms_error *err);

static mob_cache *cache_new(const ms_mob_system *s, uint64_t world, ms_cid cid,
                            ms_error *err) {
  mob_cache *c = calloc(1, sizeof *c);
  if (!c) {
    ms_error_set(err, MS_ERR_NOMEM, "mob system: out of memory");
    return NULL;
  }
  c->world = world, c->cid = cid;
  const ms_mob_env *env = s->env;
  if (env->has_waves) {
    if (ms_wave_eval_init(&c->wave, &env->seaway, 0.0, 0.0, 0.0, s->dt, err) != MS_OK) goto fail;
    c->has_wave = 1;
    const ms_drift_table *tab = ms_mob_module_drift_table(s->mod);
    if (tab) {
      if (ms_drift_init(&c->drift, tab, &env->seaway, err) != MS_OK) goto fail;
      c->has_drift = 1;
    }
    if (s->mod->has_wf && wf_create(s, &c->wf, &c->n_wf, err) != MS_OK) goto fail;
  }
  return c;
fail:
  cache_free(c);
  return NULL;
}

/* The caches of module cid in world `world`, made on first use. */
static mob_cache *cache_of(ms_mob_system *s, uint64_t world, ms_cid cid, ms_error *err) {
  for (int i = 0; i < s->ncaches; i++)
    if (s->caches[i]->world == world && ms_cid_eq(s->caches[i]->cid, cid)) return s->caches[i];
  if (s->ncaches >= MOB_MAX_CACHES) {
    int n = 0;
    for (int i = 0; i < s->ncaches; i++) {
      if (s->caches[i]->world == world) s->caches[n++] = s->caches[i];
      else cache_free(s->caches[i]);
    }
    s->ncaches = n;
  }
  if (s->ncaches == s->capcaches) {
    int cap = s->capcaches ? 2 * s->capcaches : 8;
    mob_cache **nc = realloc(s->caches, (size_t)cap * sizeof *nc);
    if (!nc) {
      ms_error_set(err, MS_ERR_NOMEM, "mob system: out of memory");
      return NULL;
    }
    s->caches = nc, s->capcaches = cap;
  }
  mob_cache *c = s->spare;
  if (c) {
    s->spare = NULL;
    c->world = world, c->cid = cid;
  } else {
    c = cache_new(s, world, cid, err);
  }
  if (c) s->caches[s->ncaches++] = c;
  return c;
}

static int sample_guard(ms_eval *ev, void *user) {
  ms_mob_system *s = user;
  return ms_get(ev, ms_self(ev), s->v.t_sample) != ms_time(ev);
}

/* Samples wind speed, wave drift and elevation at this instant (held over the step). */
static int sample_action(ms_eval *ev, void *user) {
  ms_mob_system *s = user;
  ms_cid self = ms_self(ev);
  double t = ms_time(ev);
  double n = ms_get(ev, self, s->v.n), e = ms_get(ev, self, s->v.e);
  double psi = ms_get(ev, self, s->v.psi);
  double an = ms_get(ev, self, s->v.anchor_n), ae = ms_get(ev, self, s->v.anchor_e);
  if (hypot(n - an, e - ae) > s->mod->def.anchor_tolerance) {
    an = n, ae = e;
    ms_set(ev, self, s->v.anchor_n, an);
    ms_set(ev, self, s->v.anchor_e, ae);
  }
  double zeta = 0.0, drift[3] = {0, 0, 0};
  if (s->has_waves) {
    ms_error err;
    mob_cache *mc = cache_of(s, ms_world_id(ms_eval_world(ev)), self, &err);
    if (!mc) return ms_fail(ev, err.status, "%s", err.message);
    if (mc->wave.x != an || mc->wave.y != ae) ms_wave_eval_set_point(&mc->wave, an, ae);
    if (s->has_drift && s->mod->def.slow_drift) {
      double psi_q = MOB_DRIFT_PSI_STEP * nearbyint(psi / MOB_DRIFT_PSI_STEP);
      ms_drift_slow_elevation(&mc->drift, &mc->wave, t, psi_q, drift, &zeta);
    } else {
      zeta = ms_wave_eval_elevation(&mc->wave, t);
      if (s->has_drift) ms_drift_mean(&mc->drift, psi, drift);
    }
  }
  double u = ms_wind_eval_speed(&s->wind, t);
  ms_set(ev, self, s->v.t_sample, t);
  ms_set(ev, self, s->v.wind_speed, u > 0 ? u : 0.0);
  ms_set(ev, self, s->v.drift_x, drift[0]);
  ms_set(ev, self, s->v.drift_y, drift[1]);
  ms_set(ev, self, s->v.drift_n, drift[2]);
  ms_set(ev, self, s->v.zeta, zeta);
  return 0;
}

/* WF motion over the components inside the hull data's RAO table only: above its
 * highest frequency the data says nothing, and holding the last value (what
 * ms_platform_wf_eval does for a frequency off the table) would give a large hull a
 * response to short waves that it does not have (the semisub's RAOs fall to 2-5 % of
 * their long-wave values at the table's end, 0.864 rad/s at full scale). */
static ms_status wf_create(const ms_mob_system *s, ms_platform_wf **out, int *n_out,
                           ms_error *err) {
  *out = NULL;
  *n_out = 0;
  const ms_seaway *sw = &s->env->seaway;
  const ms_hydro *h = &s->mod->hydro;
  double wmax = h->n_freq > 0 ? h->omega[h->n_freq - 1] : 0.0;
  int n = 0;
  for (int c = 0; c < sw->n; c++) n += sw->omega[c] <= wmax;
  if (n == 0) return MS_OK;
  ms_seaway sub;
  ms_status st = ms_seaway_alloc(&sub, n, err);
  if (st != MS_OK) return st;
  int j = 0;
  for (int c = 0; c < sw->n; c++)
    if (sw->omega[c] <= wmax) {
      sub.amp[j] = sw->amp[c], sub.omega[j] = sw->omega[c], sub.k[j] = sw->k[c];
      sub.dir[j] = sw->dir[c], sub.phase[j] = sw->phase[c];
      j++;
    }
  st = ms_platform_wf_create(s->mod->platform, &sub, s->dt, out, err);
  ms_seaway_free(&sub);
  if (st == MS_OK) *n_out = n;
  return st;
}

int ms_mob_system_wf_components(const ms_mob_system *s) { return s->has_wf ? s->n_wf : 0; }

static int add_var(ms_type *t, const char *name, unsigned flags, ms_var_role role,
                   const char *unit, double def) {
  int i = ms_type_add_var(t, name, MS_VAR_NUMBER, role, flags);
  if (i >= 0) {
    ms_type_set_var_unit(t, i, unit);
    ms_type_set_var_default(t, i, def);
  }
  return i;
}

/* The continuous variables must be the block's slots 0..5, in this order: the flow
 * reads them as the platform state. Checked once the model is finalised. */
static ms_status check_layout(ms_mob_system *s, ms_error *err) {
  if (s->layout_checked) return MS_OK;
  const ms_mob_vars *v = &s->v;
  const int cont[6] = {v->n, v->e, v->psi, v->u, v->v, v->r};
  for (int i = 0; i < 6; i++)
    if (ms_type_var_slot(s->type, cont[i]) != i)
      return ms_error_set(err, MS_ERR_STATE, "mob system: unexpected continuous layout");
  s->layout_checked = 1;
  return MS_OK;
}

/* Builds the system's type into model (which it then finalises when owns). */
static ms_status system_build(ms_model *model, int owns, const ms_mob_module *mod,
                              const ms_mob_env *env, double dt, ms_mob_system **out,
                              ms_error *err) {
  if (!mod || !env || !out) return ms_error_set(err, MS_ERR_ARG, "mob system: NULL argument");
  *out = NULL;
  if (!(dt > 0) || !isfinite(dt))
    return ms_error_set(err, MS_ERR_ARG, "mob system: step %g must be positive", dt);
  ms_mob_system *s = calloc(1, sizeof *s);
  if (!s) return ms_error_set(err, MS_ERR_NOMEM, "mob system: out of memory");
  s->mod = mod, s->env = env, s->dt = dt;
  ms_status st = MS_OK;

  s->model = model ? model : ms_model_create();
  s->owns_model = owns;
  if (!s->model) {
    st = ms_error_set(err, MS_ERR_NOMEM, "mob system: out of memory");
    goto fail;
  }
  ms_type *t = s->type = ms_model_add_type(s->model, "Module", NULL);
  if (!t) {
    st = ms_error_set(err, MS_ERR_STATE, "mob system: %s", ms_model_error(s->model));
    goto fail;
  }
  const unsigned C = MS_VAR_CONTINUOUS;
  ms_mob_vars *v = &s->v;
  v->n = add_var(t, "x", C, MS_ROLE_OUTPUT, "m", 0);
  v->e = add_var(t, "y", C, MS_ROLE_OUTPUT, "m", 0);
  v->psi = add_var(t, "psi", C, MS_ROLE_OUTPUT, "rad", 0);
  v->u = add_var(t, "u", C, MS_ROLE_OUTPUT, "m/s", 0);
  v->v = add_var(t, "v", C, MS_ROLE_OUTPUT, "m/s", 0);
  v->r = add_var(t, "r", C, MS_ROLE_OUTPUT, "rad/s", 0);
  v->t_sample = add_var(t, "t_sample", 0, MS_ROLE_STATE, "s", -1.0);
  v->anchor_n = add_var(t, "anchor_x", 0, MS_ROLE_STATE, "m", 0);
  v->anchor_e = add_var(t, "anchor_y", 0, MS_ROLE_STATE, "m", 0);
  v->wind_speed = add_var(t, "wind_speed", 0, MS_ROLE_OUTPUT, "m/s", 0);
  v->drift_x = add_var(t, "X_drift", 0, MS_ROLE_OUTPUT, "N", 0);
  v->drift_y = add_var(t, "Y_drift", 0, MS_ROLE_OUTPUT, "N", 0);
  v->drift_n = add_var(t, "N_drift", 0, MS_ROLE_OUTPUT, "N m", 0);
  v->zeta = add_var(t, "zeta", 0, MS_ROLE_OUTPUT, "m", 0);
  int mode = ms_type_add_mode(t, "floating");
  int tr = ms_type_add_transition(t, mode, mode);
  if (v->zeta < 0 || mode < 0 || tr < 0 || ms_mode_set_flow(t, mode, module_flow, s) ||
      ms_trans_set_guard(t, tr, sample_guard, s) ||
      ms_trans_set_action(t, tr, sample_action, s)) {
    st = ms_error_set(err, MS_ERR_STATE, "mob system: %s", ms_model_error(s->model));
    goto fail;
  }
  if (owns && ((st = ms_model_finalize(s->model, err)) != MS_OK ||
               (st = check_layout(s, err)) != MS_OK))
    goto fail;

  if ((st = ms_wind_eval_init(&s->wind, &env->wind, 0.0, dt, err)) != MS_OK) goto fail;
  if (env->has_waves) {
    s->has_waves = 1;
    s->has_drift = ms_mob_module_drift_table(mod) != NULL;
    /* a first set of module caches checks the data here, not at the first step */
    s->spare = cache_new(s, 0, MS_NIL, err);
    if (!s->spare) {
      st = err ? err->status : MS_ERR_NOMEM;
      goto fail;
    }
    s->has_wf = s->spare->wf != NULL;
    s->n_wf = s->spare->n_wf;
  }
  *out = s;
  ms_error_clear(err);
  return MS_OK;
fail:
  ms_mob_system_free(s);
  return st;
}

ms_status ms_mob_system_create(const ms_mob_module *mod, const ms_mob_env *env, double dt,
                               ms_mob_system **out, ms_error *err) {
  return system_build(NULL, 1, mod, env, dt, out, err);
}

ms_status ms_mob_system_create_in(ms_model *model, const ms_mob_module *mod,
                                  const ms_mob_env *env, double dt, ms_mob_system **out,
                                  ms_error *err) {
  if (!model || ms_model_is_finalized(model)) {
    if (out) *out = NULL;
    return ms_error_set(err, MS_ERR_ARG, "mob system: the model must exist and not be finalised");
  }
  return system_build(model, 0, mod, env, dt, out, err);
}

void ms_mob_system_free(ms_mob_system *s) {
  if (!s) return;
  for (int i = 0; i < s->ncaches; i++) cache_free(s->caches[i]);
  cache_free(s->spare);
  free(s->caches);
  ms_wind_eval_free(&s->wind);
  if (s->owns_model) ms_model_free(s->model);
  free(s);
}

const ms_model *ms_mob_system_model(const ms_mob_system *s) { return s->model; }
const ms_type *ms_mob_system_module_type(const ms_mob_system *s) { return s->type; }
const ms_mob_vars *ms_mob_system_vars(const ms_mob_system *s) { return &s->v; }

ms_world_def ms_mob_system_world_def(const ms_mob_system *s, uint64_t seed) {
  ms_world_def d = ms_world_def_default();
  d.step = s->dt;
  d.semantics = MS_SEM_SHIFT;
  d.seed = seed;
  return d;
}

ms_status ms_mob_system_add_module(ms_mob_system *s, ms_world *w, ms_cid *out, ms_error *err) {
  if (!s || !w) return ms_error_set(err, MS_ERR_ARG, "mob system: NULL argument");
  ms_status lst = check_layout(s, err);
  if (lst != MS_OK) return lst;
  ms_cid c;
  ms_status st = ms_world_create_component(w, s->type, &c);
  if (st != MS_OK) return ms_error_set(err, st, "mob system: %s", ms_world_error(w));
  const ms_mob_initial_def *in = &s->mod->def.initial;
  const int vars[6] = {s->v.n, s->v.e, s->v.psi, s->v.u, s->v.v, s->v.r};
  for (int i = 0; i < 3; i++) {
    ms_world_set(w, c, vars[i], in->pose[i]);
    ms_world_set(w, c, vars[3 + i], in->velocity[i]);
  }
  ms_world_set(w, c, s->v.anchor_n, in->pose[0]);
  ms_world_set(w, c, s->v.anchor_e, in->pose[1]);
  if (out) *out = c;
  ms_error_clear(err);
  return MS_OK;
}

ms_status ms_mob_system_output(ms_mob_system *s, ms_world *w, ms_cid c, ms_mob_output *out) {
  const ms_platform *p = s->mod->platform;
  const ms_mob_vars *v = &s->v;
  memset(out, 0, sizeof *out);
  double x[6];
  const int vars[6] = {v->n, v->e, v->psi, v->u, v->v, v->r};
  for (int i = 0; i < 6; i++) x[i] = ms_world_get(w, c, vars[i]);
  held h;
  h.wind_speed = ms_world_get(w, c, v->wind_speed);
  h.drift[0] = ms_world_get(w, c, v->drift_x);
  h.drift[1] = ms_world_get(w, c, v->drift_y);
  h.drift[2] = ms_world_get(w, c, v->drift_n);
  double t = ms_world_time(w), tau[3], dx[6];
  out->t = t;
  module_loads(s, t, x, &h, out->current_ned, out->soliton_ned, out->tau_wind, tau);
  ms_status st = ms_platform_rhs(p, t, x, out->current_ned, tau, dx);
  for (int i = 0; i < 3; i++) {
    out->eta[i] = x[i];
    out->nu[i] = x[3 + i];
    out->nu_dot[i] = dx[3 + i];
    out->tau_drift[i] = h.drift[i];
  }
  out->wind_speed = h.wind_speed;
  out->zeta = ms_world_get(w, c, v->zeta);
  mob_cache *mc = NULL;
  if (s->has_waves) {
    ms_error err;
    mc = cache_of(s, ms_world_id(w), c, &err);
    if (!mc) return err.status;
  }
  if (s->has_drift) ms_drift_mean(&mc->drift, x[2], out->tau_drift_mean);

  /* Soliton load: the damping of the flow relative to the current with the soliton minus
   * without it (linear and quadratic parts). */
  double cs = cos(x[2]), sn = sin(x[2]);
  double cb[2] = {out->current_ned[0] - out->soliton_ned[0],
                  out->current_ned[1] - out->soliton_ned[1]};
  double nr_all[3] = {x[3] - (cs * out->current_ned[0] + sn * out->current_ned[1]),
                      x[4] - (-sn * out->current_ned[0] + cs * out->current_ned[1]), x[5]};
  double nr_bg[3] = {x[3] - (cs * cb[0] + sn * cb[1]), x[4] - (-sn * cb[0] + cs * cb[1]), x[5]};
  double fa[3], fb[3];
  ms_platform_quadratic_drag(p, nr_all, fa);
  ms_platform_quadratic_drag(p, nr_bg, fb);
  for (int i = 0; i < 3; i++) {
    double lin = 0;
    for (int j = 0; j < 3; j++) lin -= p->dl[3 * i + j] * (nr_all[j] - nr_bg[j]);
    out->tau_soliton[i] = fa[i] - fb[i] + lin;
  }
  /* Station keeping: the spring in NED rotated into body axes, plus the constant force. */
  double fn = -p->spring_k[0] * (x[0] - p->set_point[0]);
  double fe = -p->spring_k[1] * (x[1] - p->set_point[1]);
  out->tau_station[0] = cs * fn + sn * fe + p->force_const[0];
  out->tau_station[1] = -sn * fn + cs * fe + p->force_const[1];
  out->tau_station[2] =
      -p->spring_k[2] * ms_platform_wrap_angle(x[2] - p->set_point[2]) + p->force_const[2];

  const ms_platform_wf_motion *wm = NULL;
  if (s->has_wf) {
    /* The wave field at the anchor point, as for zeta and the drift: the phasors then
     * only rotate between anchor moves (exact within anchor_tolerance of the module). */
    double eta_wf[3] = {ms_world_get(w, c, v->anchor_n), ms_world_get(w, c, v->anchor_e), x[2]};
    ms_status sw = ms_platform_wf_eval(p, mc->wf, t, eta_wf, &out->wf);
    if (sw != MS_OK) return sw;
    out->has_wf = 1;
    wm = &out->wf;
  }
  const ms_mob_module_def *d = &s->mod->def;
  out->n_points = d->n_points;
  for (int q = 0; q < d->n_points; q++)
    ms_platform_point_motion(x, out->nu_dot, wm, d->points[q].position, out->point_pos[q],
                             out->point_vel[q], out->point_acc[q]);
  return st;
}
