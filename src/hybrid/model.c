/* Model building: types, variables, events, modes, flows, transitions; finalisation
 * computes each type's storage layout and checks references. */
#include "hybrid/kernel.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static char *dup_str(const char *s) {
  if (!s) return NULL;
  size_t n = strlen(s) + 1;
  char *p = malloc(n);
  if (p) memcpy(p, s, n);
  return p;
}

static int model_fail(ms_model *m, ms_status st, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(m->error, sizeof m->error, fmt, ap);
  va_end(ap);
  return st;
}

/* Grows an array of elem-sized items so that index n fits. */
static int grow_items(void **p, int *cap, int n, size_t elem) {
  if (n < *cap) return 0;
  int nc = *cap ? *cap * 2 : 8;
  while (nc <= n) nc *= 2;
  void *q = realloc(*p, (size_t)nc * elem);
  if (!q) return -1;
  memset((char *)q + (size_t)*cap * elem, 0, (size_t)(nc - *cap) * elem);
  *p = q;
  *cap = nc;
  return 0;
}

/* ---- name index (hy_names) ---- */

static uint32_t names_hash(const char *k) {
  uint64_t h = ms_hash_bytes(MS_HASH_INIT, k, strlen(k));
  return (uint32_t)(h ^ (h >> 32));
}

static int names_find(const hy_names *x, const char *key) {
  if (!x->cap) return -1;
  uint32_t mask = x->cap - 1;
  for (uint32_t i = names_hash(key) & mask;; i = (i + 1) & mask) {
    if (!x->keys[i]) return -1;
    if (!strcmp(x->keys[i], key)) return x->vals[i];
  }
}

static void names_place(hy_names *x, const char *key, int val) {
  uint32_t mask = x->cap - 1, i = names_hash(key) & mask;
  while (x->keys[i]) i = (i + 1) & mask;
  x->keys[i] = key;
  x->vals[i] = val;
  x->n++;
}

/* Adds key (not present; owned by the caller's array) -> val; -1 out of memory. */
static int names_add(hy_names *x, const char *key, int val) {
  if (2 * (x->n + 1) > x->cap) {
    uint32_t cap = x->cap ? 2 * x->cap : 16;
    hy_names bigger = {calloc(cap, sizeof *x->keys), calloc(cap, sizeof *x->vals), cap, 0};
    if (!bigger.keys || !bigger.vals) {
      free(bigger.keys);
      free(bigger.vals);
      return -1;
    }
    for (uint32_t i = 0; i < x->cap; i++)
      if (x->keys[i]) names_place(&bigger, x->keys[i], x->vals[i]);
    free(x->keys);
    free(x->vals);
    *x = bigger;
  }
  names_place(x, key, val);
  return 0;
}

static void names_free(hy_names *x) {
  free(x->keys);
  free(x->vals);
  memset(x, 0, sizeof *x);
}

ms_model *ms_model_create(void) {
  ms_model *m = calloc(1, sizeof *m);
  if (!m) return NULL;
  m->global = ms_model_add_type(m, "global", NULL);
  if (!m->global) {
    ms_model_free(m);
    return NULL;
  }
  return m;
}

static void free_type(ms_type *t) {
  if (!t) return;
  free(t->name);
  for (int i = 0; i < t->nvars; i++) {
    free(t->vars[i].name);
    free(t->vars[i].unit);
  }
  free(t->vars);
  for (int i = 0; i < t->nevents; i++) free(t->events[i].name);
  free(t->events);
  for (int i = 0; i < t->nmodes; i++) {
    free(t->modes[i].name);
    free(t->modes[i].alg);
    free(t->modes[i].alg_of_xslot);
    free(t->modes[i].trans);
  }
  free(t->modes);
  for (int i = 0; i < t->ntrans; i++) {
    free(t->trans[i].events);
    free(t->trans[i].sync);
  }
  free(t->trans);
  free(t->rd);
  names_free(&t->var_ix);
  names_free(&t->event_ix);
  names_free(&t->mode_ix);
  free(t);
}

void ms_model_free(ms_model *m) {
  if (!m) return;
  for (int i = 0; i < m->ntypes; i++) free_type(m->types[i]);
  free(m->types);
  for (int i = 0; i < m->nsymbols; i++) free(m->symbols[i]);
  free(m->symbols);
  names_free(&m->type_ix);
  names_free(&m->symbol_ix);
  free(m);
}

const char *ms_model_error(const ms_model *m) { return m ? m->error : "no model"; }

ms_type *ms_model_add_type(ms_model *m, const char *name, const ms_type *parent) {
  if (!m || !name || m->finalized) return NULL;
  if (ms_model_find_type(m, name)) {
    model_fail(m, MS_ERR_ARG, "type '%s' defined twice", name);
    return NULL;
  }
  if (grow_items((void **)&m->types, &m->captypes, m->ntypes, sizeof *m->types)) return NULL;
  ms_type *t = calloc(1, sizeof *t);
  if (!t) return NULL;
  t->model = m;
  t->id = m->ntypes;
  t->name = dup_str(name);
  t->parent = parent;
  if (!t->name || names_add(&m->type_ix, t->name, m->ntypes)) {
    free_type(t);
    return NULL;
  }
  m->types[m->ntypes++] = t;
  /* A subtype starts with its parent's variables and events at the same indices. */
  if (parent) {
    for (int i = 0; i < parent->nvars; i++) {
      const hy_var *pv = &parent->vars[i];
      int v = ms_type_add_var(t, pv->name, pv->kind, pv->role, pv->flags);
      if (v < 0) return NULL;
      t->vars[v].target = pv->target;
      t->vars[v].def = pv->def;
      if (pv->unit) ms_type_set_var_unit(t, v, pv->unit);
    }
    for (int i = 0; i < parent->nevents; i++)
      if (ms_type_add_event(t, parent->events[i].name, parent->events[i].kind) < 0) return NULL;
  }
  return t;
}

ms_type *ms_model_find_type(const ms_model *m, const char *name) {
  if (!m || !name) return NULL;
  int i = names_find(&m->type_ix, name);
  return i >= 0 ? m->types[i] : NULL;
}

int ms_model_type_count(const ms_model *m) { return m ? m->ntypes : 0; }
ms_type *ms_model_type_at(const ms_model *m, int i) {
  return (m && i >= 0 && i < m->ntypes) ? m->types[i] : NULL;
}
ms_type *ms_model_global_type(ms_model *m) { return m ? m->global : NULL; }

int ms_model_symbol(ms_model *m, const char *name) {
  if (!m || !name) return MS_ERR_ARG;
  if (name[0] == '$') name++;
  int i = names_find(&m->symbol_ix, name);
  if (i >= 0) return i + 1;
  if (grow_items((void **)&m->symbols, &m->capsymbols, m->nsymbols, sizeof *m->symbols))
    return MS_ERR_NOMEM;
  m->symbols[m->nsymbols] = dup_str(name);
  if (!m->symbols[m->nsymbols]) return MS_ERR_NOMEM;
  if (names_add(&m->symbol_ix, m->symbols[m->nsymbols], m->nsymbols)) {
    free(m->symbols[m->nsymbols]);
    m->symbols[m->nsymbols] = NULL;
    return MS_ERR_NOMEM;
  }
  return ++m->nsymbols;
}

const char *ms_model_symbol_name(const ms_model *m, int id) {
  if (!m || id < 1 || id > m->nsymbols) return NULL;
  return m->symbols[id - 1];
}

const char *ms_type_name(const ms_type *t) { return t ? t->name : "nil"; }
int ms_type_id(const ms_type *t) { return t ? t->id : -1; }
const ms_type *ms_type_parent(const ms_type *t) { return t ? t->parent : NULL; }
int ms_type_is_a(const ms_type *t, const ms_type *base) {
  for (; t; t = t->parent)
    if (t == base) return 1;
  return 0;
}

static bool editable(ms_type *t) { return t && !t->model->finalized; }

int ms_type_add_var(ms_type *t, const char *name, ms_var_kind kind, ms_var_role role,
                    unsigned flags) {
  if (!editable(t) || !name || kind > MS_VAR_ARRAY || role > MS_ROLE_OUTPUT) return MS_ERR_ARG;
  if (ms_type_find_var(t, name) >= 0)
    return model_fail(t->model, MS_ERR_ARG, "type %s: variable '%s' declared twice", t->name,
                      name);
  if ((flags & MS_VAR_CONTINUOUS) && kind != MS_VAR_NUMBER)
    return model_fail(t->model, MS_ERR_TYPE, "type %s: only numbers can be continuous (%s)",
                      t->name, name);
  if (grow_items((void **)&t->vars, &t->capvars, t->nvars, sizeof *t->vars)) return MS_ERR_NOMEM;
  hy_var *v = &t->vars[t->nvars];
  memset(v, 0, sizeof *v);
  v->name = dup_str(name);
  if (!v->name) return MS_ERR_NOMEM;
  if (names_add(&t->var_ix, v->name, t->nvars)) {
    free(v->name);
    v->name = NULL;
    return MS_ERR_NOMEM;
  }
  v->kind = kind;
  v->role = role;
  v->flags = flags;
  v->conn = -1;
  v->slot = -1;
  return t->nvars++;
}

ms_status ms_type_set_var_target(ms_type *t, int var, const ms_type *target) {
  if (!editable(t) || var < 0 || var >= t->nvars) return MS_ERR_ARG;
  if (t->vars[var].kind != MS_VAR_LINK && t->vars[var].kind != MS_VAR_SET) return MS_ERR_TYPE;
  t->vars[var].target = target;
  return MS_OK;
}

ms_status ms_type_set_var_default(ms_type *t, int var, double value) {
  if (!editable(t) || var < 0 || var >= t->nvars) return MS_ERR_ARG;
  ms_var_kind k = t->vars[var].kind;
  if (k != MS_VAR_NUMBER && k != MS_VAR_SYMBOL && k != MS_VAR_LOGICAL) return MS_ERR_TYPE;
  t->vars[var].def = value;
  return MS_OK;
}

ms_status ms_type_set_var_unit(ms_type *t, int var, const char *unit) {
  if (!editable(t) || var < 0 || var >= t->nvars) return MS_ERR_ARG;
  free(t->vars[var].unit);
  t->vars[var].unit = dup_str(unit);
  return (unit && !t->vars[var].unit) ? MS_ERR_NOMEM : MS_OK;
}

int ms_type_find_var(const ms_type *t, const char *name) {
  if (!t || !name) return MS_ERR_ARG;
  int i = names_find(&t->var_ix, name);
  return i >= 0 ? i : MS_ERR_NOTFOUND;
}

int ms_type_var_count(const ms_type *t) { return t ? t->nvars : 0; }
const char *ms_type_var_name(const ms_type *t, int var) {
  const hy_var *v = hy_var_of(t, var);
  return v ? v->name : NULL;
}
const char *ms_type_var_unit(const ms_type *t, int var) {
  const hy_var *v = hy_var_of(t, var);
  return v && v->unit ? v->unit : "";
}
ms_var_kind ms_type_var_kind(const ms_type *t, int var) {
  const hy_var *v = hy_var_of(t, var);
  return v ? v->kind : MS_VAR_NUMBER;
}
int ms_type_var_slot(const ms_type *t, int var) {
  const hy_var *v = hy_var_of(t, var);
  return (v && v->cat == HY_CAT_X && t->model->finalized) ? v->slot : -1;
}
int ms_type_continuous_count(const ms_type *t) { return t ? t->ncat[HY_CAT_X] : 0; }
ms_var_role ms_type_var_role(const ms_type *t, int var) {
  const hy_var *v = hy_var_of(t, var);
  return v ? v->role : MS_ROLE_STATE;
}
unsigned ms_type_var_flags(const ms_type *t, int var) {
  const hy_var *v = hy_var_of(t, var);
  return v ? v->flags : 0u;
}
const ms_type *ms_type_var_target(const ms_type *t, int var) {
  const hy_var *v = hy_var_of(t, var);
  return v ? v->target : NULL;
}

int ms_type_add_event(ms_type *t, const char *name, ms_event_kind kind) {
  if (!editable(t) || !name) return MS_ERR_ARG;
  if (ms_type_find_event(t, name) >= 0)
    return model_fail(t->model, MS_ERR_ARG, "type %s: event '%s' exported twice", t->name, name);
  if (grow_items((void **)&t->events, &t->capevents, t->nevents, sizeof *t->events))
    return MS_ERR_NOMEM;
  t->events[t->nevents].name = dup_str(name);
  t->events[t->nevents].kind = kind;
  if (!t->events[t->nevents].name) return MS_ERR_NOMEM;
  if (names_add(&t->event_ix, t->events[t->nevents].name, t->nevents)) {
    free(t->events[t->nevents].name);
    t->events[t->nevents].name = NULL;
    return MS_ERR_NOMEM;
  }
  return t->nevents++;
}

int ms_type_find_event(const ms_type *t, const char *name) {
  if (!t || !name) return MS_ERR_ARG;
  int i = names_find(&t->event_ix, name);
  return i >= 0 ? i : MS_ERR_NOTFOUND;
}

int ms_type_event_count(const ms_type *t) { return t ? t->nevents : 0; }
const char *ms_type_event_name(const ms_type *t, int event) {
  return (t && event >= 0 && event < t->nevents) ? t->events[event].name : NULL;
}
ms_event_kind ms_type_event_kind(const ms_type *t, int event) {
  return (t && event >= 0 && event < t->nevents) ? t->events[event].kind : MS_EVENT_CLOSED;
}

int ms_type_add_mode(ms_type *t, const char *name) {
  if (!editable(t) || !name) return MS_ERR_ARG;
  if (ms_type_find_mode(t, name) >= 0)
    return model_fail(t->model, MS_ERR_ARG, "type %s: mode '%s' defined twice", t->name, name);
  if (grow_items((void **)&t->modes, &t->capmodes, t->nmodes, sizeof *t->modes))
    return MS_ERR_NOMEM;
  hy_mode *md = &t->modes[t->nmodes];
  memset(md, 0, sizeof *md);
  md->name = dup_str(name);
  if (!md->name) return MS_ERR_NOMEM;
  if (names_add(&t->mode_ix, md->name, t->nmodes)) {
    free(md->name);
    md->name = NULL;
    return MS_ERR_NOMEM;
  }
  return t->nmodes++;
}

int ms_type_find_mode(const ms_type *t, const char *name) {
  if (!t || !name) return MS_ERR_ARG;
  if (!strcmp(name, "exit")) return MS_MODE_EXIT;
  int i = names_find(&t->mode_ix, name);
  return i >= 0 ? i : MS_ERR_NOTFOUND;
}

const char *ms_type_mode_name(const ms_type *t, int mode) {
  if (mode == MS_MODE_EXIT) return "exit";
  if (!t || mode < 0 || mode >= t->nmodes) return "?";
  return t->modes[mode].name;
}
int ms_type_mode_count(const ms_type *t) { return t ? t->nmodes : 0; }

static hy_mode *mode_of(ms_type *t, int mode) {
  if (!editable(t) || mode < 0 || mode >= t->nmodes) return NULL;
  return &t->modes[mode];
}

/* A finalised type's callback may be replaced by another (not added or removed): the
 * structure finalisation derived stays valid. had/has: the old and new are set. */
static int swappable(const ms_type *t, int had, int has) {
  return t && t->model->finalized && had && has;
}

static hy_mode *mode_cb(ms_type *t, int mode, int which, int has) {
  if (!t || mode < 0 || mode >= t->nmodes) return NULL;
  hy_mode *md = &t->modes[mode];
  int had = which == 0 ? md->flow != NULL : md->inv != NULL;
  return editable(t) || swappable(t, had, has) ? md : NULL;
}

static hy_trans *trans_cb(ms_type *t, int tr, int which, int has) {
  if (!t || tr < 0 || tr >= t->ntrans) return NULL;
  hy_trans *x = &t->trans[tr];
  int had = which == 0 ? x->guard != NULL : which == 1 ? x->action != NULL : x->ind != NULL;
  return editable(t) || swappable(t, had, has) ? x : NULL;
}

ms_status ms_mode_set_flow(ms_type *t, int mode, ms_flow_fn fn, void *user) {
  hy_mode *md = mode_cb(t, mode, 0, fn != NULL);
  if (!md) return MS_ERR_ARG;
  md->flow = fn;
  md->flow_user = user;
  return MS_OK;
}

ms_status ms_mode_add_algebraic(ms_type *t, int mode, int var, ms_alg_fn fn, void *user) {
  if (!t || !fn || mode < 0 || mode >= t->nmodes) return MS_ERR_ARG;
  hy_mode *m = &t->modes[mode];
  for (int i = 0; i < m->nalg; i++)
    if (m->alg[i].var == var) { /* SHIFT: the last definition wins (also once finalised) */
      m->alg[i].fn = fn;
      m->alg[i].user = user;
      return MS_OK;
    }
  hy_mode *md = mode_of(t, mode); /* a new definition: the model must be editable */
  if (!md || var < 0 || var >= t->nvars) return MS_ERR_ARG;
  if (t->vars[var].kind != MS_VAR_NUMBER)
    return model_fail(t->model, MS_ERR_TYPE, "type %s: algebraic definition of non-number '%s'",
                      t->name, t->vars[var].name);
  if (t->vars[var].role == MS_ROLE_INPUT)
    return model_fail(t->model, MS_ERR_TYPE, "type %s: input '%s' cannot be defined by a flow",
                      t->name, t->vars[var].name);
  if (grow_items((void **)&md->alg, &md->capalg, md->nalg, sizeof *md->alg)) return MS_ERR_NOMEM;
  md->alg[md->nalg++] = (hy_alg){var, fn, user, NULL, 0, 0};
  /* A variable defined algebraically lives with the continuous values. */
  t->vars[var].flags |= MS_VAR_CONTINUOUS;
  return MS_OK;
}

ms_status ms_mode_add_algebraic_group(ms_type *t, int mode, const int *vars, int n,
                                      ms_alg_group_fn fn, void *user) {
  if (!t || !fn || !vars || n < 1 || n > MS_ALG_GROUP_MAX) return MS_ERR_ARG;
  hy_mode *md = mode_of(t, mode);
  if (!md) return MS_ERR_ARG;
  for (int j = 0; j < n; j++) {
    int var = vars[j];
    if (var < 0 || var >= t->nvars || t->vars[var].kind != MS_VAR_NUMBER ||
        t->vars[var].role == MS_ROLE_INPUT)
      return model_fail(t->model, MS_ERR_TYPE,
                        "type %s: a group algebraic definition needs non-input numbers", t->name);
    int twice = 0;
    for (int i = 0; i < md->nalg; i++) twice |= md->alg[i].var == var;
    for (int i = 0; i < j; i++) twice |= vars[i] == var;
    if (twice)
      return model_fail(t->model, MS_ERR_ARG, "type %s: '%s' is already defined in mode %s",
                        t->name, t->vars[var].name, md->name);
  }
  int first = md->nalg;
  for (int j = 0; j < n; j++) {
    if (grow_items((void **)&md->alg, &md->capalg, md->nalg, sizeof *md->alg)) return MS_ERR_NOMEM;
    md->alg[md->nalg++] = (hy_alg){vars[j], NULL, user, fn, first, n};
    t->vars[vars[j]].flags |= MS_VAR_CONTINUOUS;
  }
  return MS_OK;
}

ms_status ms_mode_set_invariant(ms_type *t, int mode, ms_guard_fn fn, void *user) {
  hy_mode *md = mode_cb(t, mode, 1, fn != NULL);
  if (!md) return MS_ERR_ARG;
  md->inv = fn;
  md->inv_user = user;
  return MS_OK;
}

int ms_type_add_transition(ms_type *t, int from_mode, int to_mode) {
  if (!editable(t)) return MS_ERR_ARG;
  if (from_mode != MS_MODE_ANY && (from_mode < 0 || from_mode >= t->nmodes)) return MS_ERR_ARG;
  if (to_mode != MS_MODE_EXIT && (to_mode < 0 || to_mode >= t->nmodes)) return MS_ERR_ARG;
  if (grow_items((void **)&t->trans, &t->captrans, t->ntrans, sizeof *t->trans))
    return MS_ERR_NOMEM;
  hy_trans *tr = &t->trans[t->ntrans];
  memset(tr, 0, sizeof *tr);
  tr->from = from_mode;
  tr->to = to_mode;
  return t->ntrans++;
}

static hy_trans *trans_of(ms_type *t, int tr) {
  if (!editable(t) || tr < 0 || tr >= t->ntrans) return NULL;
  return &t->trans[tr];
}

ms_status ms_trans_add_event(ms_type *t, int tr, int event) {
  hy_trans *x = trans_of(t, tr);
  if (!x || event < 0 || event >= t->nevents) return MS_ERR_ARG;
  int *e = realloc(x->events, (size_t)(x->nevents + 1) * sizeof *e);
  if (!e) return MS_ERR_NOMEM;
  x->events = e;
  e[x->nevents++] = event;
  return MS_OK;
}

static ms_status add_sync(ms_type *t, int tr, hy_sync s) {
  hy_trans *x = trans_of(t, tr);
  if (!x) return MS_ERR_ARG;
  if (x->nsync >= HY_MAX_SYNC)
    return model_fail(t->model, MS_ERR_LIMIT, "type %s: more than %d synchronisation items",
                      t->name, HY_MAX_SYNC);
  hy_sync *p = realloc(x->sync, (size_t)(x->nsync + 1) * sizeof *p);
  if (!p) return MS_ERR_NOMEM;
  x->sync = p;
  p[x->nsync++] = s;
  return MS_OK;
}

ms_status ms_trans_add_sync_link(ms_type *t, int tr, int link_var, int event) {
  if (!t || link_var < 0 || link_var >= t->nvars || t->vars[link_var].kind != MS_VAR_LINK)
    return MS_ERR_ARG;
  return add_sync(t, tr, (hy_sync){HY_SYNC_LINK, link_var, event, MS_SYNC_ONE, -1});
}

ms_status ms_trans_add_sync_set(ms_type *t, int tr, int set_var, int event, ms_sync_rule rule,
                                int temp) {
  if (!t || set_var < 0 || set_var >= t->nvars || t->vars[set_var].kind != MS_VAR_SET)
    return MS_ERR_ARG;
  if (temp >= HY_MAX_TEMPS || (rule == MS_SYNC_ALL && temp >= 0)) return MS_ERR_ARG;
  ms_status st = add_sync(t, tr, (hy_sync){HY_SYNC_SET, set_var, event, rule, temp});
  if (st == MS_OK && temp >= 0 && t->trans[tr].ntemps <= temp) t->trans[tr].ntemps = temp + 1;
  return st;
}

ms_status ms_trans_set_temps(ms_type *t, int tr, int n) {
  hy_trans *x = trans_of(t, tr);
  if (!x || n < 0 || n > HY_MAX_TEMPS) return MS_ERR_ARG;
  if (n > x->ntemps) x->ntemps = n;
  return MS_OK;
}

ms_status ms_trans_set_guard(ms_type *t, int tr, ms_guard_fn fn, void *user) {
  hy_trans *x = trans_cb(t, tr, 0, fn != NULL);
  if (!x) return MS_ERR_ARG;
  x->guard = fn;
  x->guard_user = user;
  return MS_OK;
}

ms_status ms_trans_set_action(ms_type *t, int tr, ms_action_fn fn, void *user) {
  hy_trans *x = trans_cb(t, tr, 1, fn != NULL);
  if (!x) return MS_ERR_ARG;
  x->action = fn;
  x->action_user = user;
  return MS_OK;
}

ms_status ms_trans_set_indicator(ms_type *t, int tr, ms_indicator_fn fn, void *user,
                                 ms_crossing direction) {
  hy_trans *x = trans_cb(t, tr, 2, fn != NULL);
  if (!x || direction > MS_CROSS_EITHER) return MS_ERR_ARG;
  if (!editable(t) && direction != x->dir) return MS_ERR_ARG;
  x->ind = fn;
  x->ind_user = user;
  x->dir = direction;
  return MS_OK;
}

int ms_type_transition_count(const ms_type *t) { return t ? t->ntrans : 0; }

ms_status ms_type_set_setup(ms_type *t, ms_action_fn fn, void *user) {
  if (!editable(t)) return MS_ERR_ARG;
  t->setup = fn;
  t->setup_user = user;
  return MS_OK;
}

ms_status ms_type_set_data(ms_type *t, const ms_data_def *def) {
  if (!editable(t) || !def) return MS_ERR_ARG;
  if (def->size > ((size_t)1 << 30)) {
    model_fail(t->model, MS_ERR_ARG, "type '%s': data block of %zu bytes is too large", t->name,
               def->size);
    return MS_ERR_ARG;
  }
  t->data = *def;
  t->data_own = true;
  return MS_OK;
}

const ms_data_def *ms_type_data(const ms_type *t) {
  if (!t) return NULL;
  if (t->data.size) return &t->data;
  /* before finalisation the inherited block is the nearest ancestor's own */
  for (const ms_type *p = t->data_own ? NULL : t->parent; p; p = p->data_own ? NULL : p->parent)
    if (p->data_own && p->data.size) return &p->data;
  return NULL;
}

/* ------------------------------------------------------------ finalize -- */

static ms_status layout_type(ms_type *t, ms_error *err) {
  /* Every component is in some mode; a type declared without one gets "default". */
  if (t->nmodes == 0 && ms_type_add_mode(t, "default") < 0) return MS_ERR_NOMEM;
  memset(t->ncat, 0, sizeof t->ncat);
  t->nconn = 0;
  for (int i = 0; i < t->nvars; i++) {
    hy_var *v = &t->vars[i];
    switch (v->kind) {
      case MS_VAR_NUMBER:
      case MS_VAR_SYMBOL:
      case MS_VAR_LOGICAL:
        v->cat = (v->kind == MS_VAR_NUMBER && (v->flags & MS_VAR_CONTINUOUS) &&
                  v->role != MS_ROLE_INPUT)
                     ? HY_CAT_X
                     : HY_CAT_D;
        if (v->role == MS_ROLE_INPUT) v->conn = t->nconn++;
        break;
      case MS_VAR_LINK: v->cat = HY_CAT_L; break;
      case MS_VAR_SET: v->cat = HY_CAT_S; break;
      case MS_VAR_ARRAY: v->cat = HY_CAT_A; break;
    }
    v->slot = t->ncat[v->cat]++;
  }
  /* Transitions leaving each mode, in declaration order: counted, then placed (one pass
   * over the transitions, not one per mode); `any` transitions go to every mode. */
  int nany = 0;
  int *count = calloc((size_t)t->nmodes + 1, sizeof *count);
  bool *alg = calloc((size_t)t->nvars + 1, sizeof *alg);
  if (!count || !alg) {
    free(count);
    free(alg);
    return MS_ERR_NOMEM;
  }
  for (int k = 0; k < t->ntrans; k++) {
    if (t->trans[k].from == MS_MODE_ANY) nany++;
    else count[t->trans[k].from]++;
  }
  for (int m = 0; m < t->nmodes; m++) {
    hy_mode *md = &t->modes[m];
    free(md->alg_of_xslot);
    md->alg_of_xslot = NULL;
    /* only modes with algebraic definitions get the map (readers check nalg first) */
    if (md->nalg) {
      md->alg_of_xslot = malloc(sizeof(int) * (size_t)(t->ncat[HY_CAT_X] + 1));
      if (!md->alg_of_xslot) goto nomem;
      for (int s = 0; s < t->ncat[HY_CAT_X]; s++) md->alg_of_xslot[s] = -1;
      for (int a = 0; a < md->nalg; a++) {
        md->alg_of_xslot[t->vars[md->alg[a].var].slot] = a;
        alg[md->alg[a].var] = true;
      }
    }
    if (md->inv) t->has_invariant = true;
    free(md->trans);
    md->trans = malloc(sizeof(int) * (size_t)(count[m] + nany + 1));
    if (!md->trans) goto nomem;
    md->ntrans = 0;
  }
  for (int k = 0; k < t->ntrans; k++) {
    int from = t->trans[k].from;
    if (from != MS_MODE_ANY) {
      hy_mode *md = &t->modes[from];
      md->trans[md->ntrans++] = k;
    } else {
      for (int m = 0; m < t->nmodes; m++) t->modes[m].trans[t->modes[m].ntrans++] = k;
    }
  }
  free(count);
  free(t->rd);
  t->rd = malloc(sizeof *t->rd * (size_t)(t->nvars + 1));
  if (!t->rd) {
    free(alg);
    return MS_ERR_NOMEM;
  }
  for (int i = 0; i < t->nvars; i++) {
    const hy_var *v = &t->vars[i];
    if (v->slot > (int)HY_RD_SLOT_MASK) {
      free(alg);
      return ms_error_set(err, MS_ERR_LIMIT, "type %s: too many variables", t->name);
    }
    t->rd[i] = ((uint32_t)v->cat << HY_RD_CAT_SHIFT) | (uint32_t)v->slot |
               ((alg[i] || v->conn >= 0) ? HY_RD_SLOW : 0u) |
               ((!alg[i] && v->conn >= 0) ? HY_RD_CONN : 0u);
  }
  free(alg);
  for (int k = 0; k < t->ntrans; k++) {
    hy_trans *tr = &t->trans[k];
    if (tr->ind) t->has_indicator = true;
    for (int s = 0; s < tr->nsync; s++) {
      hy_sync *sy = &tr->sync[s];
      const ms_type *target = t->vars[sy->var].target;
      t->has_ext_sync = true;
      if (target && (sy->event < 0 || sy->event >= target->nevents))
        return ms_error_set(err, MS_ERR_NOTFOUND,
                            "type %s: transition %d synchronises on event %d, which type %s "
                            "does not export",
                            t->name, k, sy->event, target->name);
      if (!target)
        return ms_error_set(err, MS_ERR_TYPE,
                            "type %s: transition %d synchronises through '%s', which has no "
                            "target type (ms_type_set_var_target)",
                            t->name, k, t->vars[sy->var].name);
    }
  }
  return MS_OK;
nomem:
  free(count);
  free(alg);
  return MS_ERR_NOMEM;
}

int ms_model_is_finalized(const ms_model *m) { return m && m->finalized ? 1 : 0; }

ms_status ms_model_finalize(ms_model *m, ms_error *err) {
  if (!m) return ms_error_set(err, MS_ERR_ARG, "no model");
  if (m->finalized) return MS_OK;
  /* Data blocks are inherited: a parent is added before its subtypes, so one pass in
   * order sees every parent resolved first. */
  for (int i = 0; i < m->ntypes; i++) {
    ms_type *t = m->types[i];
    if (!t->data_own && t->parent) t->data = t->parent->data;
  }
  for (int i = 0; i < m->ntypes; i++) {
    ms_status st = layout_type(m->types[i], err);
    if (st != MS_OK) return st;
  }
  m->finalized = true;
  return MS_OK;
}
