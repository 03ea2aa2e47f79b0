/* Worlds of the binding API (session.h): the world `mobshift simulate` steps, the one
 * `mobshift run` steps (one module on DP, or a MOB) and the one `mobshift shift` runs,
 * each built by the call sequence of its command (apps/mobshift/cmd_*.c) through the
 * library, then stepped, read and written by type, id and variable name. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <mobshift/shift_dp.h>
#include <mobshift/shift_mob.h>

#include "session_internal.h"

/* ------------------------------------------------------------- arguments -- */

ms_status sess_check_args(double dt, long seed, long every, ms_session_error *err) {
  if (!(dt > 0) || dt > 60)
    return sess_error_set(err, MS_ERR_ARG, NULL, "dt must be in (0, 60] s, got %g", dt);
  if (seed < -1 || seed > 2147483647L)
    return sess_error_set(err, MS_ERR_ARG, NULL,
                          "seed must be -1 (the file's) or in [0, 2147483647], got %ld", seed);
  if (every < 1)
    return sess_error_set(err, MS_ERR_ARG, NULL, "every must be at least 1, got %ld", every);
  return MS_OK;
}

/* As the CLI's step count (apps/mobshift/cli_util.c, ms_cli_step_count): at most 1e9
 * steps, a whole number of them up to rounding in the decimal inputs. */
ms_status sess_step_count(double duration, double dt, long *n, ms_session_error *err) {
  double k = duration / dt;
  if (!(k <= 1e9))
    return sess_error_set(err, MS_ERR_ARG, NULL,
                          "%.10g s at a step of %.10g s is %.3g steps, more "
                          "than the 1000000000 a run may take",
                          duration, dt, k);
  double r = nearbyint(k);
  if (!(r >= 1))
    return sess_error_set(err, MS_ERR_ARG, NULL,
                          "the duration %.10g s is shorter than one step of %.10g s", duration,
                          dt);
  if (!(fabs(k - r) <= 1e-9 * r))
    return sess_error_set(err, MS_ERR_ARG, NULL,
                          "the duration %.10g s is not a whole number of steps of "
                          "%.10g s (%.6g steps): give %.10g s or %.10g s",
                          duration, dt, k, floor(k) * dt, ceil(k) * dt);
  *n = (long)r;
  return MS_OK;
}

static ms_status need_kind(const ms_session_file *f, const char *kind, const char *what,
                           ms_session_error *err) {
  if (!f) return sess_error_set(err, MS_ERR_ARG, NULL, "no %s file given", what);
  if (strcmp(f->kind, kind))
    return sess_error_set(err, MS_ERR_ARG, f->path,
                          "%s: a %s file is needed here (kind: %s), this is "
                          "kind: %s",
                          f->path, what, kind, f->kind);
  return MS_OK;
}

/* ----------------------------------------------------------------- build -- */

static ms_session_world *world_new(sess_world_kind kind, double dt, long seed) {
  ms_session_world *s = calloc(1, sizeof *s);
  if (!s) return NULL;
  s->kind = kind, s->dt = dt, s->seed = seed;
  return s;
}

/* The message of a failed create: it names its file or part, as the CLI prints it. */
static ms_status fail_create(ms_session_error *err, const ms_error *e) {
  return sess_error_set(err, e->status ? e->status : MS_ERR_STATE, NULL, "%s", e->message);
}

/* The world of s's model, with hooks, its components added by add, settled at t = 0. */
static ms_status world_start(ms_session_world *s, const ms_model *m, const ms_world_def *wd,
                             sess_log *log, ms_session_error *err) {
  ms_error e;
  ms_error_clear(&e);
  s->w = ms_world_create(m, wd, &e);
  if (!s->w) return fail_create(err, &e);
  ms_status st = MS_OK;
  if (s->kind == SESS_SIM) st = ms_mob_system_add_module(s->sim, s->w, &s->module, &e);
  if (s->kind == SESS_DP) st = ms_dp_system_add(s->dps, s->w, &s->dph, &e);
  if (s->kind == SESS_MOB) st = ms_mb_system_add(s->mbs, s->w, &s->mbh, &e);
  if (st != MS_OK) return fail_create(err, &e);
  if (log) {
    log->dp = s->dp, log->mb = s->mb;
    ms_hooks hooks = {.after_transition = sess_log_mode_change, .user = log};
    ms_world_set_hooks(s->w, &hooks);
  }
  if (ms_world_settle(s->w) != MS_OK)
    return sess_error_set(err, ms_world_status(s->w), NULL, "at t=0: %s", ms_world_error(s->w));
  return MS_OK;
}

ms_status sess_world_simulate(const ms_session_file *module, const ms_session_file *env,
                              double dt, long seed, const double *spring,
                              ms_session_world **out, ms_session_error *err) {
  *out = NULL;
  ms_status st;
  if ((st = need_kind(module, "module", "module", err)) ||
      (st = need_kind(env, "environment", "environment", err)) ||
      (st = sess_check_args(dt, seed, 1, err)))
    return st;
  for (int i = 0; spring && i < 3; i++)
    if (!(spring[i] >= 0) || !isfinite(spring[i]))
      return sess_error_set(err, MS_ERR_ARG, NULL,
                            "spring needs KX,KY,KPSI (three numbers >= 0)");
  ms_session_world *s = world_new(SESS_SIM, dt, seed);
  if (!s) return sess_error_set(err, MS_ERR_NOMEM, NULL, "out of memory");
  s->md = *module->module, s->ed = *env->env;
  if (spring) memcpy(s->md.station.spring, spring, sizeof s->md.station.spring);
  if (seed >= 0) s->ed.seed = (int)seed;
  ms_error e;
  ms_error_clear(&e);
  if (ms_mob_module_create(&s->md, &s->mod, &e) || ms_mob_env_create(&s->ed, &s->env, &e) ||
      ms_mob_system_create(s->mod, s->env, dt, &s->sim, &e)) {
    st = fail_create(err, &e);
  } else {
    ms_world_def wd = ms_mob_system_world_def(s->sim, (uint64_t)s->ed.seed);
    st = world_start(s, ms_mob_system_model(s->sim), &wd, NULL, err);
  }
  if (st != MS_OK) return ms_session_world_free(s), st;
  *out = s;
  return MS_OK;
}

/* The definitions of a run: the module (a MOB's from its `module` key), the DP system
 * (dp, else the MOB's, else the module's `dp` key), the scenario; as the CLI reads them. */
static ms_status run_defs(ms_session_world *s, const ms_session_file *model,
                          const ms_session_file *scenario, const ms_session_file *dp,
                          const char *supervisor, ms_session_error *err) {
  ms_diags d;
  ms_diags_init(&d, 0);
  ms_error e;
  ms_error_clear(&e);
  ms_status st = MS_OK;
  const char *dp_path = NULL;
  if (s->kind == SESS_MOB) {
    *s->mb = *model->mob;
    s->md = ms_mob_module_def_default();
    st = ms_mob_module_read(s->mb->module, &s->md, &d, &e);
    if (st != MS_OK)
      return st = sess_error_from_diags(err, &d, &e, s->mb->module), ms_diags_free(&d), st;
    dp_path = s->mb->dp[0] ? s->mb->dp : s->md.dp;
    if (supervisor) {
      if (strlen(supervisor) >= sizeof s->mb->supervisor)
        return sess_error_set(err, MS_ERR_ARG, NULL,
                              "supervisor: the path is longer than %zu characters",
                              sizeof s->mb->supervisor - 1);
      snprintf(s->mb->supervisor, sizeof s->mb->supervisor, "%s", supervisor);
    }
  } else {
    s->md = *model->module;
    dp_path = s->md.dp;
  }
  if (dp) {
    *s->dp = *dp->dp;
  } else if (!dp_path[0]) {
    return sess_error_set(err, MS_ERR_ARG, model->path,
                          s->kind == SESS_MOB
                              ? "%s: no DP system: neither the MOB file nor its module "
                                "has a `dp` key (give a DP file)"
                              : "%s: no `dp` key: the module has no DP system (give a "
                                "DP file)",
                          model->path);
  } else {
    *s->dp = ms_dp_def_default();
    if (ms_dp_read(dp_path, s->dp, &d, &e) != MS_OK)
      return st = sess_error_from_diags(err, &d, &e, dp_path), ms_diags_free(&d), st;
  }
  ms_diags_free(&d);
  *s->scen = scenario ? *scenario->scenario : ms_scenario_def_default();
  return MS_OK;
}

static ms_status run_check_files(const ms_session_file *model, const ms_session_file *env,
                                 const ms_session_file *scenario, const ms_session_file *dp,
                                 const char *supervisor, ms_session_error *err) {
  ms_status st;
  if (!model) return sess_error_set(err, MS_ERR_ARG, NULL, "no module or MOB file given");
  if (strcmp(model->kind, "module") && strcmp(model->kind, "mob"))
    return sess_error_set(err, MS_ERR_ARG, model->path,
                          "%s: a module or MOB file is needed here, this "
                          "is kind: %s",
                          model->path, model->kind);
  if (supervisor && strcmp(model->kind, "mob"))
    return sess_error_set(err, MS_ERR_ARG, model->path,
                          "supervisor: %s is not a MOB file (kind: mob)", model->path);
  if ((st = need_kind(env, "environment", "environment", err))) return st;
  if (scenario && (st = need_kind(scenario, "scenario", "scenario", err))) return st;
  if (dp && (st = need_kind(dp, "dp_system", "DP system", err))) return st;
  return MS_OK;
}

ms_status sess_world_run(const ms_session_file *model, const ms_session_file *env,
                         const ms_session_file *scenario, const ms_session_file *dp,
                         const char *supervisor, double dt, long seed, sess_log *log,
                         ms_session_world **out, ms_session_error *err) {
  *out = NULL;
  ms_status st;
  if ((st = run_check_files(model, env, scenario, dp, supervisor, err)) ||
      (st = sess_check_args(dt, seed, 1, err)))
    return st;
  int mob = !strcmp(model->kind, "mob");
  ms_session_world *s = world_new(mob ? SESS_MOB : SESS_DP, dt, seed);
  if (s) {
    s->dp = malloc(sizeof *s->dp), s->scen = malloc(sizeof *s->scen);
    s->mb = mob ? malloc(sizeof *s->mb) : NULL;
  }
  if (!s || !s->dp || !s->scen || (mob && !s->mb))
    return ms_session_world_free(s), sess_error_set(err, MS_ERR_NOMEM, NULL, "out of memory");
  st = run_defs(s, model, scenario, dp, supervisor, err);
  s->ed = *env->env;
  if (seed >= 0) s->ed.seed = (int)seed;
  ms_error e;
  ms_error_clear(&e);
  if (st == MS_OK &&
      (ms_mob_module_create(&s->md, &s->mod, &e) || ms_mob_env_create(&s->ed, &s->env, &e) ||
       (mob ? ms_shift_mb_system_create(s->mb, s->mod, s->env, s->dp, s->scen, dt, &s->mbs, &e)
            : ms_shift_dp_system_create(s->mod, s->env, s->dp, s->scen, dt, &s->dps, &e))))
    st = fail_create(err, &e);
  if (st == MS_OK) {
    ms_world_def wd = mob ? ms_mb_system_world_def(s->mbs, (uint64_t)s->ed.seed)
                          : ms_dp_system_world_def(s->dps, (uint64_t)s->ed.seed);
    st = world_start(s, mob ? ms_mb_system_model(s->mbs) : ms_dp_system_model(s->dps), &wd, log,
                     err);
  }
  if (st != MS_OK) return ms_session_world_free(s), st;
  *out = s;
  return MS_OK;
}

ms_status ms_session_world_simulate(const ms_session_file *module, const ms_session_file *env,
                                    double dt, long seed, const double *spring,
                                    ms_session_world **out, ms_session_error *err) {
  sess_error_clear(err);
  return sess_world_simulate(module, env, dt, seed, spring, out, err);
}

ms_status ms_session_world_run(const ms_session_file *model, const ms_session_file *env,
                               const ms_session_file *scenario, const ms_session_file *dp,
                               const char *supervisor, double dt, long seed,
                               ms_session_world **out, ms_session_error *err) {
  sess_error_clear(err);
  return sess_world_run(model, env, scenario, dp, supervisor, dt, seed, NULL, out, err);
}

/* ------------------------------------------------------------------ SHIFT -- */

static int pick(const char *v, const char *a, const char *b, int va, int vb, int *out) {
  if (!v || !strcmp(v, a)) return *out = va, 1;
  if (!strcmp(v, b)) return *out = vb, 1;
  return 0;
}

/* The program's diagnostics as the CLI prints them, the first error's position. */
static ms_status shift_diags(ms_session_error *err, const ms_shift_program *p, ms_status st,
                             const ms_error *e) {
  int n = ms_shift_program_diag_count(p);
  if (!err) return st;
  if (n == 0) return sess_error_set(err, st, NULL, "%s", e->message);
  err->status = st;
  size_t len = 0;
  err->text[0] = '\0';
  const ms_shift_diag *first = NULL;
  for (int i = 0; i < n; i++) {
    const ms_shift_diag *dg = ms_shift_program_diag(p, i);
    if (!first && dg->severity == MS_SHIFT_ERROR) first = dg;
    if (len + 1 < sizeof err->text) {
      int k =
          snprintf(err->text + len, sizeof err->text - len, "%s%s", i ? "\n" : "", dg->text);
      if (k > 0) len += (size_t)k;
    }
  }
  if (!first) first = ms_shift_program_diag(p, 0);
  snprintf(err->file, sizeof err->file, "%s", first->file ? first->file : "");
  err->line = first->line, err->col = first->col;
  snprintf(err->message, sizeof err->message, "%s", first->message);
  return st;
}

/* --module and --env: the MOB type Module built into a new model the program sees. */
static ms_status shift_natives(ms_session_world *s, const ms_session_file *module,
                               const ms_session_file *env, double step, ms_session_error *err) {
  ms_status st;
  if (!module && !env) return MS_OK;
  if ((st = need_kind(module, "module", "module", err)) ||
      (st = need_kind(env, "environment", "environment", err)))
    return st;
  s->md = *module->module, s->ed = *env->env;
  ms_error e;
  ms_error_clear(&e);
  if (ms_mob_module_create(&s->md, &s->mod, &e) || ms_mob_env_create(&s->ed, &s->env, &e))
    return fail_create(err, &e);
  if (!(s->natives = ms_model_create()))
    return sess_error_set(err, MS_ERR_NOMEM, NULL, "out of memory");
  if (ms_mob_system_create_in(s->natives, s->mod, s->env, step, &s->sim, &e))
    return fail_create(err, &e);
  return MS_OK;
}

ms_status ms_session_world_shift(const char *path, double step, long seed,
                                 const char *semantics, const char *sweep, const char *code,
                                 int preprocess, const char *const *defines, int n_defines,
                                 const char *const *include_dirs, int n_include_dirs,
                                 const char *const *libs, int n_libs,
                                 const ms_session_file *module, const ms_session_file *env,
                                 ms_session_world **out, ms_session_error *err) {
  sess_error_clear(err);
  *out = NULL;
  int sem, swp, native = MS_SHIFT_NATIVE_AUTO;
  if (!path) return sess_error_set(err, MS_ERR_ARG, NULL, "no SHIFT file given");
  if (!(step > 0) || !isfinite(step))
    return sess_error_set(err, MS_ERR_ARG, NULL, "step must be positive");
  if (seed < 0)
    return sess_error_set(err, MS_ERR_ARG, NULL, "seed must be >= 0, got %ld", seed);
  if (!pick(semantics, "shift", "located", MS_SEM_SHIFT, MS_SEM_LOCATED, &sem))
    return sess_error_set(err, MS_ERR_ARG, NULL, "semantics is shift or located, got '%s'",
                          semantics);
  if (!pick(sweep, "restart", "continue", MS_SWEEP_RESTART, MS_SWEEP_CONTINUE, &swp))
    return sess_error_set(err, MS_ERR_ARG, NULL, "sweep is restart or continue, got '%s'",
                          sweep);
  if (code && strcmp(code, "auto") &&
      !pick(code, "native", "bytecode", MS_SHIFT_NATIVE_ON, MS_SHIFT_NATIVE_OFF, &native))
    return sess_error_set(err, MS_ERR_ARG, NULL, "code is auto, native or bytecode, got '%s'",
                          code);
  ms_session_world *s = world_new(SESS_SHIFT, step, seed);
  if (!s) return sess_error_set(err, MS_ERR_NOMEM, NULL, "out of memory");
  ms_status st = shift_natives(s, module, env, step, err);
  if (st != MS_OK) return ms_session_world_free(s), st;
  ms_shift_options opt = ms_shift_options_default();
  opt.preprocess = preprocess;
  opt.defines = defines, opt.n_defines = n_defines;
  opt.include_dirs = include_dirs, opt.n_include_dirs = n_include_dirs;
  opt.natives = s->natives;
  ms_error e;
  ms_error_clear(&e);
  st = ms_shift_parse_file(path, &opt, &s->program, &e);
  if (st != MS_OK) {
    st = s->program ? shift_diags(err, s->program, st, &e)
                    : sess_error_set(err, st, path, "%s", e.message);
    return ms_session_world_free(s), st;
  }
  ms_shift_lower_options lo = ms_shift_lower_options_default();
  lo.libs = libs, lo.n_libs = n_libs;
  lo.semantics = (ms_semantics)sem;
  lo.natives = s->natives;
  lo.native = native;
  if ((st = ms_shift_lower(s->program, &lo, &s->shift, &e)) != MS_OK)
    return ms_session_world_free(s), sess_error_set(err, st, path, "%s", e.message);
  /* the CLI's world: its step, seed, semantics and sweep, `one` in set order */
  ms_world_def wd = ms_world_def_default();
  wd.step = step, wd.seed = (uint64_t)seed, wd.semantics = (ms_semantics)sem;
  wd.choice = MS_CHOICE_FIRST, wd.sweep = (ms_sweep)swp;
  if (!(s->w = ms_world_create(ms_shift_model_kernel(s->shift), &wd, &e)))
    return ms_session_world_free(s), fail_create(err, &e);
  *out = s;
  return MS_OK;
}

void ms_session_world_free(ms_session_world *s) {
  if (!s) return;
  if (s->w) ms_world_trace_transitions(s->w, NULL);
  sess_text_discard(&s->trace);
  free(s->trace_text);
  ms_world_free(s->w);
  ms_shift_model_free(s->shift);
  ms_shift_program_free(s->program);
  ms_mb_system_free(s->mbs);
  ms_dp_system_free(s->dps);
  ms_mob_system_free(s->sim);
  ms_model_free(s->natives);
  ms_mob_env_free(s->env);
  ms_mob_module_free(s->mod);
  free(s->dp), free(s->scen), free(s->mb), free(s->out_cols);
  free(s);
}

/* ------------------------------------------------------------------- step -- */

static ms_status world_failed(ms_session_world *s, ms_session_error *err) {
  return sess_error_set(err, ms_world_status(s->w), NULL, "at t=%.10g s: %s",
                        ms_world_time(s->w), ms_world_error(s->w));
}

ms_status ms_session_world_step(ms_session_world *s, long n, ms_session_error *err) {
  sess_error_clear(err);
  if (n < 0) return sess_error_set(err, MS_ERR_ARG, NULL, "steps must be >= 0, got %ld", n);
  if (ms_world_run_steps(s->w, n) != MS_OK) return world_failed(s, err);
  return MS_OK;
}

ms_status ms_session_world_run_until(ms_session_world *s, double t, ms_session_error *err) {
  sess_error_clear(err);
  if (!isfinite(t)) return sess_error_set(err, MS_ERR_ARG, NULL, "the end time must be finite");
  if (ms_world_run_until(s->w, t) != MS_OK) return world_failed(s, err);
  return MS_OK;
}

double ms_session_world_time(const ms_session_world *s) { return ms_world_time(s->w); }
long ms_session_world_transitions(const ms_session_world *s) {
  return ms_world_transitions(s->w);
}
uint64_t ms_session_world_hash(const ms_session_world *s) { return ms_world_hash(s->w); }

/* --------------------------------------------------------------- variables -- */

static const ms_model *model_of(const ms_session_world *s) { return ms_world_model(s->w); }

int ms_session_world_type_count(const ms_session_world *s) {
  return ms_model_type_count(model_of(s));
}

const char *ms_session_world_type_name(const ms_session_world *s, int i) {
  if (i < 0 || i >= ms_model_type_count(model_of(s))) return NULL;
  return ms_type_name(ms_model_type_at((ms_model *)model_of(s), i));
}

static const ms_type *type_named(const ms_session_world *s, const char *name) {
  return name ? ms_model_find_type(model_of(s), name) : NULL;
}

long ms_session_world_count(const ms_session_world *s, const char *type) {
  const ms_type *t = type_named(s, type);
  return t ? (long)ms_world_count(s->w, t) : -1;
}

long ms_session_world_id(const ms_session_world *s, const char *type, long i) {
  const ms_type *t = type_named(s, type);
  if (!t || i < 0 || (size_t)i >= ms_world_count(s->w, t)) return -1;
  return ms_world_serial(s->w, ms_world_component_at(s->w, t, (size_t)i));
}

int ms_session_world_var_count(const ms_session_world *s, const char *type) {
  const ms_type *t = type_named(s, type);
  return t ? ms_type_var_count(t) : -1;
}

const char *ms_session_world_var_name(const ms_session_world *s, const char *type, int var) {
  const ms_type *t = type_named(s, type);
  if (!t || var < 0 || var >= ms_type_var_count(t)) return NULL;
  return ms_type_var_name(t, var);
}

/* The live component of type with that id. */
static ms_cid find_component(const ms_session_world *s, const ms_type *t, long id) {
  size_t n = ms_world_count(s->w, t);
  for (size_t i = 0; i < n; i++) {
    ms_cid c = ms_world_component_at(s->w, t, i);
    if (ms_world_serial(s->w, c) == id) return c;
  }
  return MS_NIL;
}

/* The component and variable index of (type, id, var), or an error naming what is not. */
static ms_status resolve(const ms_session_world *s, const char *type, long id, const char *var,
                         ms_cid *c, int *v, ms_session_error *err) {
  const ms_type *t = type_named(s, type);
  if (!t) return sess_error_set(err, MS_ERR_NOTFOUND, NULL, "no type '%s'", type ? type : "");
  *c = find_component(s, t, id);
  if (ms_cid_is_nil(*c))
    return sess_error_set(err, MS_ERR_NOTFOUND, NULL, "no live %s with id %ld", type, id);
  *v = var ? ms_type_find_var(t, var) : -1;
  if (*v < 0)
    return sess_error_set(err, MS_ERR_NOTFOUND, NULL, "type %s has no variable '%s'", type,
                          var ? var : "");
  ms_var_kind k = ms_type_var_kind(t, *v);
  if (k != MS_VAR_NUMBER && k != MS_VAR_LOGICAL && k != MS_VAR_SYMBOL)
    return sess_error_set(err, MS_ERR_TYPE, NULL, "%s.%s is a link, set or array, not a number",
                          type, var);
  return MS_OK;
}

ms_status ms_session_world_get(ms_session_world *s, const char *type, long id, const char *var,
                               double *value, ms_session_error *err) {
  sess_error_clear(err);
  ms_cid c;
  int v;
  ms_status st = resolve(s, type, id, var, &c, &v, err);
  if (st != MS_OK) return st;
  *value = ms_world_get(s->w, c, v);
  return MS_OK;
}

ms_status ms_session_world_set(ms_session_world *s, const char *type, long id, const char *var,
                               double value, ms_session_error *err) {
  sess_error_clear(err);
  ms_cid c;
  int v;
  ms_status st = resolve(s, type, id, var, &c, &v, err);
  if (st != MS_OK) return st;
  if ((st = ms_world_set(s->w, c, v, value)) != MS_OK)
    return sess_error_set(err, st, NULL, "%s %ld: %s cannot be set (%s)", type, id, var,
                          ms_status_text(st));
  return MS_OK;
}

const char *ms_session_world_mode(const ms_session_world *s, const char *type, long id) {
  const ms_type *t = type_named(s, type);
  if (!t) return NULL;
  ms_cid c = find_component(s, t, id);
  return ms_cid_is_nil(c) ? NULL : ms_type_mode_name(t, ms_world_mode(s->w, c));
}

/* ------------------------------------------------------------------ trace -- */

ms_status ms_session_world_trace(ms_session_world *s, int on, ms_session_error *err) {
  sess_error_clear(err);
  if (!on) {
    ms_world_trace_transitions(s->w, NULL);
    return MS_OK;
  }
  if (!s->trace.f && !sess_text_open(&s->trace))
    return sess_error_set(err, MS_ERR_NOMEM, NULL, "out of memory for the trace");
  ms_world_trace_transitions(s->w, s->trace.f);
  return MS_OK;
}

const char *ms_session_world_trace_text(ms_session_world *s) {
  free(s->trace_text);
  s->trace_text = NULL;
  if (s->trace.f && fflush(s->trace.f) == 0 && s->trace.buf) {
    s->trace_text = malloc(s->trace.len + 1);
    if (s->trace_text)
      memcpy(s->trace_text, s->trace.buf, s->trace.len), s->trace_text[s->trace.len] = '\0';
  }
  return s->trace_text ? s->trace_text : "";
}

/* ---------------------------------------------------------------- outputs -- */

/* The columns of the world's table, made on first use (NULL for a MOB or SHIFT world). */
static const sess_cols *out_cols(ms_session_world *s) {
  if (s->out_cols || (s->kind != SESS_SIM && s->kind != SESS_DP)) return s->out_cols;
  if (!(s->out_cols = malloc(sizeof *s->out_cols))) return NULL;
  if (s->kind == SESS_DP) {
    sess_cols_dp(s->out_cols, s->dp, &s->md);
  } else {
    ms_mob_output o;
    ms_mob_system_output(s->sim, s->w, s->module, &o);
    sess_cols_simulate(s->out_cols, &s->md, o.has_wf);
  }
  return s->out_cols;
}

int ms_session_world_output_count(const ms_session_world *s) {
  const sess_cols *c = out_cols((ms_session_world *)s);
  return c ? c->n : 0;
}

const char *ms_session_world_output_name(const ms_session_world *s, int i) {
  const sess_cols *c = out_cols((ms_session_world *)s);
  return c && i >= 0 && i < c->n ? c->name[i] : NULL;
}

const char *ms_session_world_output_unit(const ms_session_world *s, int i) {
  const sess_cols *c = out_cols((ms_session_world *)s);
  return c && i >= 0 && i < c->n ? c->unit[i] : NULL;
}

ms_status ms_session_world_outputs(ms_session_world *s, double *values, int n,
                                   ms_session_error *err) {
  sess_error_clear(err);
  const sess_cols *c = out_cols(s);
  if (!c)
    return sess_error_set(err, MS_ERR_ARG, NULL,
                          "this world has no output table (a MOB or SHIFT world)");
  double row[SESS_MAX_COLS];
  ms_status st;
  if (s->kind == SESS_DP) {
    ms_dp_output o;
    st = ms_dp_system_output(s->dps, s->w, &s->dph, &o);
    if (st == MS_OK) sess_row_dp(row, &o);
  } else {
    ms_mob_output o;
    st = ms_mob_system_output(s->sim, s->w, s->module, &o);
    if (st == MS_OK) sess_row_simulate(row, &o);
  }
  if (st != MS_OK)
    return sess_error_set(err, st, NULL, "non-finite output at t=%g s", ms_world_time(s->w));
  memcpy(values, row, (size_t)(n < c->n ? (n > 0 ? n : 0) : c->n) * sizeof *values);
  return MS_OK;
}
