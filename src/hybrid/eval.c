/* The eval context of callbacks: reads (with algebraic definitions evaluated on demand
 * and memoised per integrator stage, through links and input connections, with cycle
 * detection) and the buffered writes of actions, applied together afterwards. */
#include "hybrid/kernel.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void hy_bump_stamp(ms_world *w) {
  /* Stamps are stored doubled (bit 0 = in progress); on wrap-around every memo is
   * cleared so an old stamp can never look current. */
  if (++w->stamp >= 0x7fffffffu) {
    w->stamp = 1;
    if (w->xstamp) memset(w->xstamp, 0, w->xbuf_cap * sizeof *w->xstamp);
  }
}

void hy_eval_init(ms_eval *ev, ms_world *w, int phase, double *xs) {
  ev->own.x = NULL;
  ev->own.d = NULL;
  ev->w = w;
  ev->t = w->t;
  ev->xs = xs;
  ev->stamp = w->stamp;
  ev->self = 0;
  ev->entry = NULL;
  ev->phase = phase;
  ev->depth = 0;
  ev->foreign = NULL;
}

static inline double *ev_x(const ms_eval *ev) { return ev->xs ? ev->xs : ev->w->x; }

void hy_eval_own(ms_eval *ev, uint32_t slot) {
  const hy_comp *p = &ev->w->comps[slot];
  ev->self = slot;
  ev->own.x = ev_x(ev) + p->off[HY_CAT_X];
  ev->own.d = ev->w->d + p->off[HY_CAT_D];
}

int ms_type_var_direct(const ms_type *t, int var, int *slot) {
  if (!t || !t->rd || var < 0 || var >= t->nvars || (t->rd[var] & HY_RD_SLOW)) return 0;
  const uint32_t cat = t->rd[var] >> HY_RD_CAT_SHIFT;
  if (cat != HY_CAT_X && cat != HY_CAT_D) return 0;
  if (slot) *slot = (int)(t->rd[var] & HY_RD_SLOT_MASK);
  return cat == HY_CAT_X ? 1 : 2;
}

static double eval_fail(ms_eval *ev, ms_status st, uint32_t slot, int var) {
  char a[96], b[96];
  const hy_comp *p = &ev->w->comps[slot];
  hy_fail(ev->w, st, "%s: %s, reading '%s' (called from %s) at t=%.17g", ms_status_text(st),
          hy_comp_label(ev->w, slot, a, sizeof a),
          (p->type && var >= 0 && var < p->type->nvars) ? p->type->vars[var].name : "?",
          ev->self ? hy_comp_label(ev->w, ev->self, b, sizeof b) : "outside", ev->t);
  return 0.0;
}

/* A group of algebraic definitions (ms_mode_add_algebraic_group): one evaluation per
 * stage stores every member's value; returns entry a's, at offset o. */
static double read_algebraic_group(ms_eval *ev, uint32_t slot, const hy_mode *md, int a,
                                   size_t o) {
  ms_world *w = ev->w;
  const hy_comp *p = &w->comps[slot];
  const hy_alg *g = &md->alg[md->alg[a].group_first];
  const int n = md->alg[a].group_n;
  uint32_t done = ev->stamp * 2u, busy = done + 1u;
  size_t off[MS_ALG_GROUP_MAX];
  for (int j = 0; j < n; j++) {
    off[j] = p->off[HY_CAT_X] + (size_t)p->type->vars[g[j].var].slot;
    w->xstamp[off[j]] = busy;
  }
  uint32_t saved = ev->self;
  ev->self = slot;
  double values[MS_ALG_GROUP_MAX] = {0};
  int rc = g->gfn(ev, values, g->user);
  ev->self = saved;
  if (rc < 0) {
    char lab[96];
    hy_fail(w, MS_ERR_CALLBACK, "algebraic definition of '%s' of %s failed at t=%.17g",
            p->type->vars[md->alg[a].var].name, hy_comp_label(w, slot, lab, sizeof lab), ev->t);
  }
  double *x = ev_x(ev);
  double value = 0.0;
  for (int j = 0; j < n; j++) {
    x[off[j]] = values[j];
    w->xstamp[off[j]] = done;
    if (off[j] == o) value = values[j];
  }
  return value;
}

/* Value of an algebraically defined variable: evaluated once per stage. */
static double read_algebraic(ms_eval *ev, uint32_t slot, const hy_mode *md, int a, size_t o) {
  ms_world *w = ev->w;
  uint32_t done = ev->stamp * 2u, busy = done + 1u;
  double *x = ev_x(ev);
  if (w->xstamp[o] == done) return x[o];
  if (w->xstamp[o] == busy) {
    const hy_comp *p = &w->comps[slot];
    char lab[96];
    hy_fail(w, MS_ERR_CYCLE,
            "algebraic loop: the definition of '%s' of %s in mode %s depends on itself at "
            "t=%.17g",
            p->type->vars[md->alg[a].var].name, hy_comp_label(w, slot, lab, sizeof lab),
            md->name, ev->t);
    return 0.0;
  }
  if (md->alg[a].gfn) return read_algebraic_group(ev, slot, md, a, o);
  w->xstamp[o] = busy;
  uint32_t saved = ev->self;
  ev->self = slot;
  double value = 0.0;
  int rc = md->alg[a].fn(ev, &value, md->alg[a].user);
  ev->self = saved;
  if (rc < 0) {
    char lab[96];
    hy_fail(w, MS_ERR_CALLBACK, "algebraic definition of '%s' of %s failed at t=%.17g",
            w->comps[slot].type->vars[md->alg[a].var].name, hy_comp_label(w, slot, lab, sizeof lab),
            ev->t);
  }
  x = ev_x(ev);
  x[o] = value;
  w->xstamp[o] = done;
  return value;
}

#if defined(__GNUC__)
#define HY_NOINLINE __attribute__((noinline))
#else
#define HY_NOINLINE
#endif

static double read_num_slow(ms_eval *ev, uint32_t slot, int var);

double hy_read_num(ms_eval *ev, uint32_t slot, int var) {
  ms_world *w = ev->w;
  const hy_comp *p = &w->comps[slot];
  /* Fast path, kept small so it inlines into callers: a state or output kept as it is
   * (no connection, no algebraic definition in any mode). */
  if ((unsigned)var < (unsigned)p->type->nvars) {
    const uint32_t rd = p->type->rd[var];
    if (!(rd & HY_RD_SLOW)) {
      const uint32_t cat = rd >> HY_RD_CAT_SHIFT, s = rd & HY_RD_SLOT_MASK;
      if (cat == HY_CAT_X) return ev_x(ev)[p->off[HY_CAT_X] + s];
      if (cat == HY_CAT_D) return w->d[p->off[HY_CAT_D] + s];
    } else if (rd & HY_RD_CONN) {
      /* An input not connected (its own value: written by others), or connected to a
       * live component's plain state or output: read in place. Anything else (a dead
       * source, one that is itself connected or defined) takes the slow path, which
       * also detects loops. */
      const hy_conn *c = &w->cn[p->coff + (size_t)p->type->vars[var].conn];
      if (!c->src.gen) {
        HY_FOREIGN(ev);
        const uint32_t cat = rd >> HY_RD_CAT_SHIFT & 0x3fu, s = rd & HY_RD_SLOT_MASK;
        if (cat == HY_CAT_X) return ev_x(ev)[p->off[HY_CAT_X] + s];
        if (cat == HY_CAT_D) return w->d[p->off[HY_CAT_D] + s];
      }
      const hy_comp *q = hy_comp_of(w, c->src);
      if (q && (unsigned)c->var < (unsigned)q->type->nvars) {
        const uint32_t r2 = q->type->rd[c->var];
        if (!(r2 & HY_RD_SLOW)) {
          HY_FOREIGN(ev);
          const uint32_t cat = r2 >> HY_RD_CAT_SHIFT, s = r2 & HY_RD_SLOT_MASK;
          if (cat == HY_CAT_X) return ev_x(ev)[q->off[HY_CAT_X] + s];
          if (cat == HY_CAT_D) return w->d[q->off[HY_CAT_D] + s];
        }
      }
    }
  }
  return read_num_slow(ev, slot, var);
}

/* Inputs (connections), algebraic definitions, errors. */
static HY_NOINLINE double read_num_slow(ms_eval *ev, uint32_t slot, int var) {
  ms_world *w = ev->w;
  HY_FOREIGN(ev); /* a connection or an algebraic definition (whose memo hides its reads) */
  const hy_comp *p = &w->comps[slot];
  const hy_var *v = hy_var_of(p->type, var);
  if (!v || (v->cat != HY_CAT_X && v->cat != HY_CAT_D))
    return eval_fail(ev, MS_ERR_TYPE, slot, var);
  if (v->conn >= 0) {
    const hy_conn *c = &w->cn[p->coff + (size_t)v->conn];
    if (c->src.gen && hy_comp_of(w, c->src)) {
      /* Follow the connection; a chain of connections deeper than this is a loop. */
      if (ev->depth > 4096) {
        char lab[96];
        hy_fail(w, MS_ERR_CYCLE, "input '%s' of %s is connected in a loop", v->name,
                hy_comp_label(w, slot, lab, sizeof lab));
        return 0.0;
      }
      ev->depth++;
      double value = hy_read_num(ev, c->src.index, c->var);
      ev->depth--;
      return value;
    }
  }
  if (v->cat == HY_CAT_D) return w->d[p->off[HY_CAT_D] + (size_t)v->slot];
  size_t o = p->off[HY_CAT_X] + (size_t)v->slot;
  const hy_mode *md = &p->type->modes[p->mode];
  int a = md->nalg ? md->alg_of_xslot[v->slot] : -1;
  if (a >= 0) return read_algebraic(ev, slot, md, a, o);
  return ev_x(ev)[o];
}

/* ------------------------------------------------------------------ reads -- */

ms_world *ms_eval_world(ms_eval *ev) { return ev ? ev->w : NULL; }
ms_cid ms_self(const ms_eval *ev) { return hy_cid_of(ev->w, ev->self); }
double ms_time(const ms_eval *ev) { return ev->t; }

static HY_NOINLINE void nil_read(ms_eval *ev, int var) {
  char b[96];
  hy_fail(ev->w, MS_ERR_NIL,
          "nil link dereferenced: variable %d read through a nil or dead link by %s at "
          "t=%.17g",
          var, ev->self ? hy_comp_label(ev->w, ev->self, b, sizeof b) : "outside", ev->t);
}

static const hy_comp *live(ms_eval *ev, ms_cid c, int var) {
  const hy_comp *p = hy_comp_of(ev->w, c);
  if (!p) nil_read(ev, var);
  return p;
}

double ms_get_own(ms_eval *ev, int var) { return hy_read_num(ev, ev->self, var); }

void *ms_data(ms_eval *ev) {
  HY_FOREIGN(ev);
  const ms_world *w = ev->w;
  return ev->self < w->capblocks ? w->blocks[ev->self] : NULL;
}

const void *ms_data_of(ms_eval *ev, ms_cid c) {
  HY_FOREIGN(ev);
  ms_world *w = ev->w;
  if (!hy_comp_of(w, c)) {
    char b[96];
    hy_fail(w, MS_ERR_NIL, "nil link dereferenced: data block read through a nil or dead link "
            "by %s at t=%.17g",
            ev->self ? hy_comp_label(w, ev->self, b, sizeof b) : "outside", ev->t);
    return NULL;
  }
  return c.index < w->capblocks ? w->blocks[c.index] : NULL;
}

double ms_get(ms_eval *ev, ms_cid c, int var) {
  HY_FOREIGN(ev);
  if (!live(ev, c, var)) return 0.0;
  return hy_read_num(ev, c.index, var);
}

static const hy_var *cat_var(ms_eval *ev, ms_cid c, int var, int cat, const hy_comp **pp) {
  const hy_comp *p = live(ev, c, var);
  if (!p) return NULL;
  const hy_var *v = hy_var_of(p->type, var);
  if (!v || v->cat != cat) {
    eval_fail(ev, MS_ERR_TYPE, c.index, var);
    return NULL;
  }
  *pp = p;
  return v;
}

ms_cid ms_get_link(ms_eval *ev, ms_cid c, int var) {
  HY_FOREIGN(ev);
  const hy_comp *p;
  const hy_var *v = cat_var(ev, c, var, HY_CAT_L, &p);
  if (!v) return MS_NIL;
  ms_cid r = ev->w->l[p->off[HY_CAT_L] + (size_t)v->slot];
  return hy_comp_of(ev->w, r) ? r : MS_NIL;
}

static const hy_set *set_of(ms_eval *ev, ms_cid c, int var) {
  hy_sets_fresh(ev->w);
  const hy_comp *p;
  const hy_var *v = cat_var(ev, c, var, HY_CAT_S, &p);
  return v ? &ev->w->s[p->off[HY_CAT_S] + (size_t)v->slot] : NULL;
}

size_t ms_set_size(ms_eval *ev, ms_cid c, int var) {
  HY_FOREIGN(ev);
  const hy_set *s = set_of(ev, c, var);
  return s ? s->n : 0;
}

ms_cid ms_set_member(ms_eval *ev, ms_cid c, int var, size_t i) {
  HY_FOREIGN(ev);
  const hy_set *s = set_of(ev, c, var);
  return (s && i < s->n) ? s->v[i] : MS_NIL;
}

int ms_set_contains(ms_eval *ev, ms_cid c, int var, ms_cid member) {
  HY_FOREIGN(ev);
  const hy_set *s = set_of(ev, c, var);
  if (!s) return 0;
  for (uint32_t i = 0; i < s->n; i++)
    if (ms_cid_eq(s->v[i], member)) return 1;
  return 0;
}

static const hy_arr *arr_of(ms_eval *ev, ms_cid c, int var) {
  const hy_comp *p;
  const hy_var *v = cat_var(ev, c, var, HY_CAT_A, &p);
  return v ? &ev->w->a[p->off[HY_CAT_A] + (size_t)v->slot] : NULL;
}

size_t ms_array_size(ms_eval *ev, ms_cid c, int var) {
  HY_FOREIGN(ev);
  const hy_arr *a = arr_of(ev, c, var);
  return a ? a->n : 0;
}

double ms_array_get(ms_eval *ev, ms_cid c, int var, size_t i) {
  HY_FOREIGN(ev);
  const hy_arr *a = arr_of(ev, c, var);
  if (!a) return 0.0;
  if (i >= a->n) {
    char b[96];
    hy_fail(ev->w, MS_ERR_RUNTIME, "array index %zu out of range (size %u) in %s at t=%.17g", i,
            a->n, hy_comp_label(ev->w, ev->self, b, sizeof b), ev->t);
    return 0.0;
  }
  return a->v[i];
}

size_t ms_components_count(ms_eval *ev, const ms_type *t) {
  HY_FOREIGN(ev);
  size_t n = 0;
  for (int i = 0; i < ev->w->model->ntypes; i++)
    if (ms_type_is_a(ev->w->model->types[i], t)) n += ms_world_count(ev->w, ev->w->model->types[i]);
  return n;
}

size_t ms_components_list(ms_eval *ev, const ms_type *t, ms_cid *out, size_t cap) {
  HY_FOREIGN(ev);
  const ms_world *w = ev->w;
  size_t n = 0;
  for (int i = 0; i < w->model->ntypes; i++) {
    const ms_type *ti = w->model->types[i];
    if (ms_type_is_a(ti, t))
      n += ms_world_components(w, ti, n < cap ? out + n : NULL, n < cap ? cap - n : 0);
  }
  return n;
}

ms_cid ms_components_at(ms_eval *ev, const ms_type *t, size_t k) {
  HY_FOREIGN(ev);
  for (int i = 0; i < ev->w->model->ntypes; i++) {
    const ms_type *ti = ev->w->model->types[i];
    if (!ms_type_is_a(ti, t)) continue;
    size_t n = ms_world_count(ev->w, ti);
    if (k < n) return ms_world_component_at(ev->w, ti, k);
    k -= n;
  }
  return MS_NIL;
}

ms_cid ms_get_temp(ms_eval *ev, int slot) {
  HY_FOREIGN(ev);
  if (!ev->entry || slot < 0 || slot >= HY_MAX_TEMPS) return MS_NIL;
  ms_cid c = ev->entry->temps[slot];
  return hy_comp_of(ev->w, c) ? c : MS_NIL;
}

ms_status ms_bind_temp(ms_eval *ev, int slot, ms_cid c) {
  if (!ev->entry || slot < 0 || slot >= HY_MAX_TEMPS) return MS_ERR_STATE;
  ev->entry->temps[slot] = c;
  return MS_OK;
}

double ms_random(ms_eval *ev) {
  HY_FOREIGN(ev);
  return ms_rng_uniform(&ev->w->rng);
}

int ms_fail(ms_eval *ev, ms_status status, const char *fmt, ...) {
  char msg[MS_ERROR_MESSAGE_SIZE / 2], lab[96];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  if (status >= 0) status = MS_ERR_CALLBACK;
  hy_fail(ev->w, status, "%s (in %s at t=%.17g)", msg,
          ev->self ? hy_comp_label(ev->w, ev->self, lab, sizeof lab) : "outside", ev->t);
  return -1;
}

/* ----------------------------------------------------------------- writes -- */

static ms_status queue(ms_eval *ev, hy_write wr) {
  ms_world *w = ev->w;
  if (ev->phase != HY_PH_ACTION) {
    ms_fail(ev, MS_ERR_STATE, "writes are only allowed in actions and setup");
    return MS_ERR_STATE;
  }
  if (w->nwq >= w->capwq && hy_grow((void **)&w->wq, &w->capwq, w->nwq + 1, sizeof *w->wq))
    return hy_fail(w, MS_ERR_NOMEM, "out of memory");
  w->wq[w->nwq++] = wr;
  return MS_OK;
}

static ms_status check_var(ms_eval *ev, ms_cid c, int var, int cat1, int cat2) {
  const hy_comp *p = live(ev, c, var);
  if (!p) return MS_ERR_NIL;
  const hy_var *v = hy_var_of(p->type, var);
  if (!v || (v->cat != cat1 && v->cat != cat2)) {
    eval_fail(ev, MS_ERR_TYPE, c.index, var);
    return MS_ERR_TYPE;
  }
  return MS_OK;
}

ms_status ms_set(ms_eval *ev, ms_cid c, int var, double value) {
  ms_status st = check_var(ev, c, var, HY_CAT_X, HY_CAT_D);
  if (st) return st;
  return queue(ev, (hy_write){.op = HY_W_NUM, .c = c, .var = var, .value = value});
}

ms_status ms_set_link(ms_eval *ev, ms_cid c, int var, ms_cid target) {
  ms_status st = check_var(ev, c, var, HY_CAT_L, HY_CAT_L);
  if (st) return st;
  return queue(ev, (hy_write){.op = HY_W_LINK, .c = c, .var = var, .other = target});
}

ms_status ms_set_add(ms_eval *ev, ms_cid c, int var, ms_cid member) {
  ms_status st = check_var(ev, c, var, HY_CAT_S, HY_CAT_S);
  if (st) return st;
  return queue(ev, (hy_write){.op = HY_W_SET_ADD, .c = c, .var = var, .other = member});
}

ms_status ms_set_remove(ms_eval *ev, ms_cid c, int var, ms_cid member) {
  ms_status st = check_var(ev, c, var, HY_CAT_S, HY_CAT_S);
  if (st) return st;
  return queue(ev, (hy_write){.op = HY_W_SET_REMOVE, .c = c, .var = var, .other = member});
}

ms_status ms_set_clear(ms_eval *ev, ms_cid c, int var) {
  ms_status st = check_var(ev, c, var, HY_CAT_S, HY_CAT_S);
  if (st) return st;
  return queue(ev, (hy_write){.op = HY_W_SET_CLEAR, .c = c, .var = var});
}

ms_status ms_array_assign(ms_eval *ev, ms_cid c, int var, const double *values, size_t n) {
  ms_status st = check_var(ev, c, var, HY_CAT_A, HY_CAT_A);
  if (st) return st;
  ms_world *w = ev->w;
  if (hy_grow((void **)&w->wvals, &w->capwvals, w->nwvals + n + 1, sizeof *w->wvals))
    return hy_fail(w, MS_ERR_NOMEM, "out of memory");
  if (n) memcpy(w->wvals + w->nwvals, values, n * sizeof *values);
  hy_write wr = {.op = HY_W_ARRAY, .c = c, .var = var, .arr_off = w->nwvals, .arr_n = n};
  w->nwvals += n;
  return queue(ev, wr);
}

ms_status ms_connect(ms_eval *ev, ms_cid dst, int input_var, ms_cid src, int src_var) {
  const hy_comp *p = live(ev, dst, input_var), *q = live(ev, src, src_var);
  if (!p || !q) return MS_ERR_NIL;
  const hy_var *v = hy_var_of(p->type, input_var), *sv = hy_var_of(q->type, src_var);
  if (!v || v->conn < 0 || !sv || (sv->cat != HY_CAT_X && sv->cat != HY_CAT_D)) {
    ms_fail(ev, MS_ERR_TYPE, "connect: '%s' is not a number input or the source not a number",
            v ? v->name : "?");
    return MS_ERR_TYPE;
  }
  return queue(ev, (hy_write){.op = HY_W_CONNECT, .c = dst, .var = input_var, .other = src,
                              .other_var = src_var});
}

ms_status ms_tie_events(ms_eval *ev, ms_cid a, int ea, ms_cid b, int eb) {
  if (!live(ev, a, -1) || !live(ev, b, -1)) return MS_ERR_NIL;
  return queue(ev, (hy_write){.op = HY_W_TIE, .c = a, .var = ea, .other = b, .other_var = eb});
}

ms_status ms_create(ms_eval *ev, const ms_type *t, ms_cid *out) {
  ms_world *w = ev->w;
  if (ev->phase != HY_PH_ACTION) {
    ms_fail(ev, MS_ERR_STATE, "components can only be created in actions and setup");
    return MS_ERR_STATE;
  }
  if (!t || t->model != w->model || t == w->model->global) {
    ms_fail(ev, MS_ERR_ARG, "create: not a component type of this model");
    return MS_ERR_ARG;
  }
  uint32_t slot;
  ms_status st = hy_comp_create(w, t, &slot);
  if (st != MS_OK) return st;
  if (hy_list_push(&w->created, slot)) return hy_fail(w, MS_ERR_NOMEM, "out of memory");
  if (out) *out = hy_cid_of(w, slot);
  return MS_OK;
}

/* Applies the buffered writes in the order they were made (a later write to the same
 * place wins), then clears the buffer. Resets of variables defined algebraically in the
 * component's mode have no effect (SHIFT). */
ms_status hy_apply_writes(ms_world *w) {
  for (size_t i = 0; i < w->nwq; i++) {
    const hy_write *wr = &w->wq[i];
    hy_comp *p = hy_comp_of(w, wr->c);
    if (!p) continue; /* destroyed meanwhile */
    const hy_var *v = hy_var_of(p->type, wr->var);
    switch (wr->op) {
      case HY_W_NUM: {
        if (v->cat == HY_CAT_D) {
          w->d[p->off[HY_CAT_D] + (size_t)v->slot] = wr->value;
        } else {
          const hy_mode *md = &p->type->modes[p->mode];
          if (md->nalg && md->alg_of_xslot[v->slot] >= 0) break;
          w->x[p->off[HY_CAT_X] + (size_t)v->slot] = wr->value;
          hy_mark_stage_dirty(w, wr->c.index);
        }
        break;
      }
      case HY_W_LINK:
        w->l[p->off[HY_CAT_L] + (size_t)v->slot] = wr->other;
        if (p->type->has_ext_sync) w->refs_dirty = true;
        break;
      case HY_W_SET_ADD: {
        if (!hy_comp_of(w, wr->other)) break;
        hy_set *s = &w->s[p->off[HY_CAT_S] + (size_t)v->slot];
        uint32_t n = s->n;
        if (hy_set_insert(w, s, wr->other)) return hy_fail(w, MS_ERR_NOMEM, "out of memory");
        if (s->n > n) hy_refs_set_added(w, wr->c.index, wr->var, wr->other);
        break;
      }
      case HY_W_SET_REMOVE:
        hy_set_erase(&w->s[p->off[HY_CAT_S] + (size_t)v->slot], wr->other);
        if (p->type->has_ext_sync) hy_refs_set_removed(w, wr->c.index, wr->var, wr->other);
        break;
      case HY_W_SET_CLEAR:
        w->s[p->off[HY_CAT_S] + (size_t)v->slot].n = 0;
        if (p->type->has_ext_sync) w->refs_dirty = true;
        break;
      case HY_W_ARRAY: {
        hy_arr *a = &w->a[p->off[HY_CAT_A] + (size_t)v->slot];
        if (wr->arr_n > a->cap) {
          double *q = realloc(a->v, wr->arr_n * sizeof *q);
          if (!q) return hy_fail(w, MS_ERR_NOMEM, "out of memory");
          a->v = q;
          a->cap = (uint32_t)wr->arr_n;
        }
        if (wr->arr_n) memcpy(a->v, w->wvals + wr->arr_off, wr->arr_n * sizeof *a->v);
        a->n = (uint32_t)wr->arr_n;
        break;
      }
      case HY_W_CONNECT:
        w->cn[p->coff + (size_t)v->conn] = (hy_conn){wr->other, wr->other_var};
        break;
      case HY_W_TIE:
        if (ms_world_tie_events(w, wr->c, wr->var, wr->other, wr->other_var) != MS_OK)
          return hy_fail(w, MS_ERR_ARG, "bad event tie");
        break;
    }
  }
  w->nwq = 0;
  w->nwvals = 0;
  w->inds_dirty = true;
  hy_bump_stamp(w);
  return MS_OK;
}
