/* World storage and life cycle: component slots and generations, the value pools,
 * creation, destruction and compaction, reads and writes from outside steps, the
 * step drivers and the state hash. */
#include "hybrid/kernel.h"

#include <math.h>
#include <stdatomic.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

const size_t hy_cat_size[HY_NCAT] = {sizeof(double), sizeof(double), sizeof(ms_cid),
                                         sizeof(hy_set), sizeof(hy_arr)};

ms_world_def ms_world_def_default(void) {
  ms_world_def d;
  memset(&d, 0, sizeof d);
  d.seed = 0;
  d.step = 0.05;
  d.semantics = MS_SEM_LOCATED;
  d.choice = MS_CHOICE_FIRST;
  d.max_transitions_per_instant = 1000;
  d.zeno_count = 32;
  d.zeno_window = 0.0;
  d.event_tolerance = 1e-12;
  d.search_limit = 1000000;
  return d;
}

ms_status hy_fail(ms_world *w, ms_status st, const char *fmt, ...) {
  if (w->status != MS_OK) return w->status; /* keep the first error */
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(w->error, sizeof w->error, fmt, ap);
  va_end(ap);
  w->status = st;
  return st;
}

ms_status hy_grow(void **p, size_t *cap, size_t need, size_t elem) {
  if (need <= *cap) return MS_OK;
  size_t nc = *cap ? *cap : 16;
  while (nc < need) nc *= 2;
  void *q = realloc(*p, nc * elem);
  if (!q) return MS_ERR_NOMEM;
  memset((char *)q + *cap * elem, 0, (nc - *cap) * elem);
  *p = q;
  *cap = nc;
  return MS_OK;
}

ms_status hy_list_push(hy_list *l, uint32_t v) {
  if (hy_grow((void **)&l->v, &l->cap, l->n + 1, sizeof *l->v)) return MS_ERR_NOMEM;
  l->v[l->n++] = v;
  return MS_OK;
}

ms_cid hy_cid_of(const ms_world *w, uint32_t slot) {
  return (ms_cid){slot, w->comps[slot].gen};
}

const char *hy_comp_label(const ms_world *w, uint32_t slot, char *buf, size_t n) {
  const hy_comp *p = &w->comps[slot];
  snprintf(buf, n, "%s %ld", p->type ? p->type->name : "?", p->serial);
  return buf;
}

void hy_mark_stage_dirty(ms_world *w, uint32_t slot) {
  if (w->stage_sync_all) return;
  if (hy_list_push(&w->stage_dirty, slot) != MS_OK) w->stage_sync_all = true;
}

ms_status hy_set_insert(ms_world *w, hy_set *s, ms_cid c) {
  /* A component never inserted anywhere is in no set: no membership scan (new
   * components joining a large set every step would cost its size each). */
  hy_comp *m = &w->comps[c.index];
  if (m->ninsets)
    for (uint32_t i = 0; i < s->n; i++)
      if (ms_cid_eq(s->v[i], c)) return MS_OK;
  if (s->n == s->cap) {
    uint32_t nc = s->cap ? s->cap * 2 : 4;
    ms_cid *v = realloc(s->v, nc * sizeof *v);
    if (!v) return MS_ERR_NOMEM;
    s->v = v;
    s->cap = nc;
  }
  s->v[s->n++] = c;
  m->ninsets++;
  return MS_OK;
}

void hy_set_erase(hy_set *s, ms_cid c) {
  /* Keeps the order of the remaining members (determinism of `one`). */
  for (uint32_t i = 0; i < s->n; i++)
    if (ms_cid_eq(s->v[i], c)) {
      memmove(s->v + i, s->v + i + 1, (s->n - i - 1) * sizeof *s->v);
      s->n--;
      return;
    }
}

/* Makes every integrator buffer at least as long as the continuous pool. */
ms_status hy_xbuffers_ensure(ms_world *w) {
  size_t need = w->cap[HY_CAT_X];
  if (need <= w->xbuf_cap) return MS_OK;
  double **bufs[] = {&w->xa, &w->xb, &w->acc, &w->y0, &w->x1};
  for (size_t i = 0; i < sizeof bufs / sizeof bufs[0]; i++) {
    double *q = realloc(*bufs[i], need * sizeof(double));
    if (!q) return MS_ERR_NOMEM;
    *bufs[i] = q;
  }
  uint32_t *st = realloc(w->xstamp, need * sizeof *st);
  if (!st) return MS_ERR_NOMEM;
  memset(st + w->xbuf_cap, 0, (need - w->xbuf_cap) * sizeof *st);
  w->xstamp = st;
  w->xbuf_cap = need;
  w->stage_sync_all = true;
  return MS_OK;
}

static ms_status grow_pools(ms_world *w, const ms_type *t) {
  void **pools[HY_NCAT] = {(void **)&w->x, (void **)&w->d, (void **)&w->l, (void **)&w->s,
                           (void **)&w->a};
  for (int c = 0; c < HY_NCAT; c++)
    if (hy_grow(pools[c], &w->cap[c], w->used[c] + (size_t)t->ncat[c] + 1, hy_cat_size[c]))
      return MS_ERR_NOMEM;
  if (hy_grow((void **)&w->cn, &w->cn_cap, w->cn_used + (size_t)t->nconn + 1, sizeof *w->cn))
    return MS_ERR_NOMEM;
  return hy_xbuffers_ensure(w);
}

static ms_status take_slot(ms_world *w, uint32_t *slot) {
  if (w->nfree > 0) {
    *slot = w->free_slots[--w->nfree];
    return MS_OK;
  }
  size_t cap = w->capcomps;
  if (hy_grow((void **)&w->comps, &cap, (size_t)w->ncomps + 1, sizeof *w->comps))
    return MS_ERR_NOMEM;
  w->capcomps = (uint32_t)cap;
  *slot = w->ncomps++;
  size_t zc = w->zeno_cap;
  if (hy_grow((void **)&w->zeno_times, &zc, (size_t)w->capcomps * (size_t)w->def.zeno_count,
              sizeof(double)))
    return MS_ERR_NOMEM;
  w->zeno_cap = zc;
  return MS_OK;
}

/* Appends a new component to the active flow list (its storage follows the others'),
 * unless the list is to be rebuilt anyway. */
static void active_append(ms_world *w, uint32_t slot) {
  hy_comp *p = &w->comps[slot];
  size_t nx = (size_t)p->type->ncat[HY_CAT_X];
  if (w->structure_dirty || nx == 0) return;
  if (hy_grow((void **)&w->active, &w->capactive, w->nactive + 1, sizeof *w->active) ||
      hy_grow((void **)&w->kbuf, &w->kcap, nx > 4 ? nx : 4, sizeof *w->kbuf)) {
    w->structure_dirty = true; /* rebuilt before the next step, or fails there */
    return;
  }
  const hy_mode *md = &p->type->modes[p->mode];
  p->act = (int32_t)w->nactive;
  w->active[w->nactive++] = (hy_active){md->flow, md->flow_user, p->off[HY_CAT_X], (uint32_t)nx,
                                        slot, p->off[HY_CAT_D]};
}

static ms_status data_create(ms_world *w, uint32_t slot);

ms_status hy_comp_create(ms_world *w, const ms_type *tc, uint32_t *slot_out) {
  ms_type *t = (ms_type *)tc;
  if (grow_pools(w, t)) return hy_fail(w, MS_ERR_NOMEM, "out of memory creating %s", t->name);
  uint32_t slot;
  if (take_slot(w, &slot)) return hy_fail(w, MS_ERR_NOMEM, "out of memory creating %s", t->name);
  hy_comp *p = &w->comps[slot];
  uint32_t gen = p->gen + 1;
  if (gen == 0) gen = 1;
  memset(p, 0, sizeof *p);
  p->type = t;
  p->gen = gen;
  p->mode = 0;
  p->serial = w->serials[t->id]++;
  p->seq = w->next_seq++;
  p->alive = true;
  p->pending_setup = true;
  p->act = -1;
  p->skip_mode = -1; /* no cached skip mask yet */
  for (int c = 0; c < HY_NCAT; c++) {
    p->off[c] = (uint32_t)w->used[c];
    w->used[c] += (size_t)t->ncat[c];
  }
  p->coff = (uint32_t)w->cn_used;
  w->cn_used += (size_t)t->nconn;
  for (int i = 0; i < t->nvars; i++) {
    const hy_var *v = &t->vars[i];
    size_t o = p->off[v->cat] + (size_t)v->slot;
    switch (v->cat) {
      case HY_CAT_X: w->x[o] = v->def; break;
      case HY_CAT_D: w->d[o] = v->def; break;
      case HY_CAT_L: w->l[o] = MS_NIL; break;
      case HY_CAT_S: w->s[o] = (hy_set){0}; break;
      case HY_CAT_A: w->a[o] = (hy_arr){0}; break;
    }
    if (v->conn >= 0) w->cn[p->coff + (size_t)v->conn] = (hy_conn){MS_NIL, -1};
  }
  for (int k = 0; k < t->ncat[HY_CAT_X]; k++) w->xstamp[p->off[HY_CAT_X] + (size_t)k] = 0;
  if (hy_list_push(&w->order, slot) || hy_list_push(&w->by_type[t->id], slot))
    return hy_fail(w, MS_ERR_NOMEM, "out of memory creating %s", t->name);
  w->nlive++;
  active_append(w, slot);
  hy_refs_created(w, slot);
  w->inds_dirty = true;
  hy_mark_stage_dirty(w, slot);
  if (t->data.size && data_create(w, slot) != MS_OK) {
    hy_comp_destroy(w, slot); /* its slot and pool entries are reclaimed as any dead one's */
    return w->status;
  }
  *slot_out = slot;
  return MS_OK;
}

/* Allocates, zeroes and initialises the data block of a new component in slot. */
static ms_status data_create(ms_world *w, uint32_t slot) {
  const ms_type *t = w->comps[slot].type;
  if (slot >= w->capblocks &&
      hy_grow((void **)&w->blocks, &w->capblocks, (size_t)w->capcomps, sizeof *w->blocks))
    return hy_fail(w, MS_ERR_NOMEM, "out of memory creating %s", t->name);
  void *b = calloc(1, t->data.size);
  if (!b) return hy_fail(w, MS_ERR_NOMEM, "out of memory creating the data block of %s", t->name);
  if (t->data.init && t->data.init(b, w, hy_cid_of(w, slot), t->data.user) < 0) {
    free(b);
    char lab[96];
    return hy_fail(w, MS_ERR_CALLBACK, "data block init of %s failed at t=%.17g",
                   hy_comp_label(w, slot, lab, sizeof lab), w->t);
  }
  w->blocks[slot] = b;
  return MS_OK;
}

void hy_data_free(ms_world *w, uint32_t slot) {
  if (slot >= w->capblocks || !w->blocks[slot]) return;
  const ms_type *t = w->comps[slot].type;
  if (t->data.free) t->data.free(w->blocks[slot], t->data.user);
  free(w->blocks[slot]);
  w->blocks[slot] = NULL;
}

void *ms_world_data(ms_world *w, ms_cid c) {
  if (!w || !hy_comp_of(w, c) || c.index >= w->capblocks) return NULL;
  return w->blocks[c.index];
}

void hy_comp_destroy(ms_world *w, uint32_t slot) {
  hy_comp *p = &w->comps[slot];
  if (!p->alive) return;
  p->alive = false;
  w->nlive--;
  hy_data_free(w, slot);
  /* Its flow stops at once; its blocks are reclaimed (compaction, a rebuild of the
   * active list and of the stage buffers, all O(N)) only once the dead are an eighth of
   * the world: exits every step would otherwise cost the world's size every step. */
  if (p->act >= 0) w->active[p->act].fn = NULL;
  if (++w->ndead > w->nlive / 8) {
    w->need_compact = true;
    w->structure_dirty = true;
  }
  /* The reference index stays valid: its readers skip references from dead
   * components. A dead referencer may change which edges of others can start a
   * search: the cached skip masks are dropped (refs_epoch). */
  if (p->type->has_ext_sync && ++w->refs_epoch == 0) w->refs_epoch = 1;
  w->sets_stale = true;
  w->inds_dirty = true;
}

/* Removes members that are no longer alive from every set. */
static _Atomic uint64_t world_ids;

uint64_t hy_next_world_id(void) { return ++world_ids; }

uint64_t ms_world_id(const ms_world *w) { return w ? w->id : 0; }

void hy_purge_sets(ms_world *w) {
  w->sets_stale = false;
  for (int ti = 0; ti < w->model->ntypes; ti++) { /* only the types that have sets */
    const hy_list *l = &w->by_type[ti];
    if (!l->n || !w->model->types[ti]->ncat[HY_CAT_S]) continue;
    for (size_t i = 0; i < l->n; i++) {
      hy_comp *p = &w->comps[l->v[i]];
      if (!p->alive) continue;
      for (int k = 0; k < p->type->ncat[HY_CAT_S]; k++) {
        hy_set *s = &w->s[p->off[HY_CAT_S] + (size_t)k];
        uint32_t n = 0;
        for (uint32_t j = 0; j < s->n; j++)
          if (hy_comp_of(w, s->v[j])) s->v[n++] = s->v[j];
        s->n = n;
      }
    }
  }
}

/* Moves the blocks of live components down over those of destroyed ones, keeping
 * creation order, and recycles the slots. Runs only at discrete steps. */
static ms_status compact(ms_world *w) {
  hy_sets_fresh(w);
  /* References carry their referencer's generation, so recycled slots leave them
   * valid; those of dead components are rebuilt away once they outnumber the rest. */
  if (w->nrefs > 2 * w->nrefs_built + 64) w->refs_dirty = true;
  size_t used[HY_NCAT] = {0};
  size_t cn_used = 0;
  size_t n = 0;
  for (size_t i = 0; i < w->order.n; i++) {
    uint32_t slot = w->order.v[i];
    hy_comp *p = &w->comps[slot];
    const ms_type *t = p->type;
    if (!p->alive) {
      for (int k = 0; k < t->ncat[HY_CAT_S]; k++) free(w->s[p->off[HY_CAT_S] + (size_t)k].v);
      for (int k = 0; k < t->ncat[HY_CAT_A]; k++) free(w->a[p->off[HY_CAT_A] + (size_t)k].v);
      p->type = NULL;
      if (hy_grow((void **)&w->free_slots, &w->capfree, (size_t)w->nfree + 1,
                  sizeof *w->free_slots) == MS_OK)
        w->free_slots[w->nfree++] = slot;
      continue;
    }
    char *pools[HY_NCAT] = {(char *)w->x, (char *)w->d, (char *)w->l, (char *)w->s,
                            (char *)w->a};
    for (int c = 0; c < HY_NCAT; c++) {
      size_t len = (size_t)t->ncat[c];
      if (p->off[c] != used[c] && len)
        memmove(pools[c] + used[c] * hy_cat_size[c], pools[c] + p->off[c] * hy_cat_size[c],
                len * hy_cat_size[c]);
      if (c == HY_CAT_X && p->off[c] != used[c] && len)
        memmove(w->xstamp + used[c], w->xstamp + p->off[c], len * sizeof *w->xstamp);
      p->off[c] = (uint32_t)used[c];
      used[c] += len;
    }
    if (p->coff != cn_used && t->nconn)
      memmove(w->cn + cn_used, w->cn + p->coff, (size_t)t->nconn * sizeof *w->cn);
    p->coff = (uint32_t)cn_used;
    cn_used += (size_t)t->nconn;
    w->order.v[n++] = slot;
  }
  w->order.n = n;
  memcpy(w->used, used, sizeof used);
  w->cn_used = cn_used;
  for (int ti = 0; ti < w->model->ntypes; ti++) {
    hy_list *l = &w->by_type[ti];
    size_t m = 0;
    for (size_t i = 0; i < l->n; i++)
      if (w->comps[l->v[i]].type && w->comps[l->v[i]].alive) l->v[m++] = l->v[i];
    l->n = m;
  }
  w->need_compact = false;
  w->ndead = 0;
  w->stage_sync_all = true;
  return MS_OK;
}

static ms_status rebuild_active(ms_world *w) {
  if (hy_grow((void **)&w->active, &w->capactive, w->order.n + 1, sizeof *w->active))
    return hy_fail(w, MS_ERR_NOMEM, "out of memory");
  size_t n = 0, maxn = 4; /* rk4_stage clears the first four slots unconditionally */
  for (size_t i = 0; i < w->order.n; i++) {
    uint32_t slot = w->order.v[i];
    hy_comp *p = &w->comps[slot];
    p->act = -1;
    if (p->alive && (size_t)p->type->ncat[HY_CAT_X] > maxn) maxn = (size_t)p->type->ncat[HY_CAT_X];
    if (!p->alive || p->type->ncat[HY_CAT_X] == 0) continue;
    const hy_mode *md = &p->type->modes[p->mode];
    p->act = (int32_t)n;
    w->active[n++] = (hy_active){md->flow, md->flow_user, p->off[HY_CAT_X],
                                 (uint32_t)p->type->ncat[HY_CAT_X], slot, p->off[HY_CAT_D]};
  }
  w->nactive = n;
  if (hy_grow((void **)&w->kbuf, &w->kcap, maxn, sizeof *w->kbuf))
    return hy_fail(w, MS_ERR_NOMEM, "out of memory");
  return MS_OK;
}

/* Brings derived structures up to date after a discrete phase changed the world:
 * compaction, the active flow list, stage buffers of changed components, indicators. */
ms_status hy_structure_update(ms_world *w) {
  if (w->need_compact && compact(w) != MS_OK) return w->status;
  if (w->structure_dirty) {
    if (rebuild_active(w) != MS_OK) return w->status;
    w->structure_dirty = false;
  }
  if (w->stage_sync_all) {
    size_t n = w->used[HY_CAT_X];
    if (n) {
      memcpy(w->xa, w->x, n * sizeof(double));
      memcpy(w->xb, w->x, n * sizeof(double));
    }
    w->stage_sync_all = false;
    w->stage_dirty.n = 0;
  } else {
    for (size_t i = 0; i < w->stage_dirty.n; i++) {
      const hy_comp *p = &w->comps[w->stage_dirty.v[i]];
      if (!p->alive) continue;
      size_t o = p->off[HY_CAT_X], len = (size_t)p->type->ncat[HY_CAT_X];
      memcpy(w->xa + o, w->x + o, len * sizeof(double));
      memcpy(w->xb + o, w->x + o, len * sizeof(double));
    }
    w->stage_dirty.n = 0;
  }
  if (w->inds_dirty) hy_rebuild_indicators(w);
  return MS_OK;
}

/* Every algebraic definition of every component, in its mode, evaluated once when the
 * run starts, so that one that cannot be evaluated (a division by zero, a nil link) or
 * gives no finite number fails the world's creation instead of leaving a value never
 * computed, whose fate depends on whether something reads it. The world is left as it
 * was: values, memo stamps and the PRNG (random() in a definition) are restored. Types
 * with data blocks are left out: their callbacks may fill caches in the blocks, which
 * are state. */
static ms_status check_algebraic(ms_world *w) {
  bool any = false;
  for (int i = 0; i < w->model->ntypes && !any; i++) {
    const ms_type *t = w->model->types[i];
    if (t->data.size) continue;
    for (int m = 0; m < t->nmodes && !any; m++) any = t->modes[m].nalg > 0;
  }
  const size_t nx = w->used[HY_CAT_X];
  if (!any || nx == 0) return MS_OK;
  if (hy_xbuffers_ensure(w) != MS_OK) return w->status;
  double *xs = malloc(nx * sizeof *xs);
  uint32_t *ss = malloc(nx * sizeof *ss);
  if (!xs || !ss) {
    free(xs);
    free(ss);
    return hy_fail(w, MS_ERR_NOMEM, "out of memory");
  }
  memcpy(xs, w->x, nx * sizeof *xs);
  memcpy(ss, w->xstamp, nx * sizeof *ss);
  const ms_rng rng = w->rng;
  const uint32_t stamp = w->stamp;
  hy_bump_stamp(w);
  ms_eval ev;
  hy_eval_init(&ev, w, HY_PH_OUTSIDE, NULL);
  for (size_t i = 0; i < w->order.n && w->status == MS_OK; i++) {
    const uint32_t slot = w->order.v[i];
    const hy_comp *p = &w->comps[slot];
    if (!p->alive || p->type->data.size) continue;
    const hy_mode *md = &p->type->modes[p->mode];
    for (int a = 0; a < md->nalg && w->status == MS_OK; a++) {
      const int var = md->alg[a].var;
      double v = hy_read_num(&ev, slot, var);
      if (w->status == MS_OK && !isfinite(v)) {
        char lab[96];
        hy_fail(w, MS_ERR_NONFINITE,
                "the algebraic definition of '%s' of %s in mode %s gives %g (not a finite "
                "number) at t=%.17g",
                p->type->vars[var].name, hy_comp_label(w, slot, lab, sizeof lab), md->name, v,
                w->t);
      }
    }
  }
  memcpy(w->x, xs, nx * sizeof *xs);
  memcpy(w->xstamp, ss, nx * sizeof *ss);
  w->rng = rng;
  w->stamp = stamp;
  free(xs);
  free(ss);
  return w->status;
}

/* ------------------------------------------------------------ world API -- */

ms_world *ms_world_create(const ms_model *m, const ms_world_def *def, ms_error *err) {
  if (!m || !m->finalized) {
    ms_error_set(err, MS_ERR_STATE, "ms_world_create: the model is not finalised");
    return NULL;
  }
  ms_world_def d = def ? *def : ms_world_def_default();
  if (!(d.step > 0.0) || !isfinite(d.step)) {
    ms_error_set(err, MS_ERR_ARG, "ms_world_create: step must be a positive number (got %g)",
                 d.step);
    return NULL;
  }
  if (d.max_transitions_per_instant <= 0) d.max_transitions_per_instant = 1000;
  if (d.zeno_count < 2) d.zeno_count = 2;
  if (!(d.zeno_window > 0.0)) d.zeno_window = d.step * 1e-2;
  if (!(d.event_tolerance > 0.0)) d.event_tolerance = 1e-12;
  if (d.search_limit <= 0) d.search_limit = 1000000;
  ms_world *w = calloc(1, sizeof *w);
  if (!w) {
    ms_error_set(err, MS_ERR_NOMEM, "out of memory");
    return NULL;
  }
  w->model = m;
  w->id = hy_next_world_id();
  w->def = d;
  for (int i = 0; i < m->ntypes; i++) {
    w->any_indicator |= m->types[i]->has_indicator;
    w->any_invariant |= m->types[i]->has_invariant;
  }
  ms_rng_seed(&w->rng, d.seed);
  w->by_type = calloc((size_t)m->ntypes, sizeof *w->by_type);
  w->serials = calloc((size_t)m->ntypes, sizeof *w->serials);
  w->ncomps = 1; /* slot 0 is nil */
  w->capcomps = 0;
  if (!w->by_type || !w->serials) {
    ms_world_free(w);
    ms_error_set(err, MS_ERR_NOMEM, "out of memory");
    return NULL;
  }
  size_t cap = 0;
  if (hy_grow((void **)&w->comps, &cap, 16, sizeof *w->comps)) {
    ms_world_free(w);
    ms_error_set(err, MS_ERR_NOMEM, "out of memory");
    return NULL;
  }
  w->capcomps = (uint32_t)cap;
  uint32_t gslot = 0;
  if (hy_comp_create(w, m->global, &gslot) == MS_OK) w->global_slot = gslot;
  /* ms_world_global() is valid inside the global setup already. */
  if (w->status != MS_OK || hy_run_setup(w, gslot) != MS_OK || hy_structure_update(w) != MS_OK ||
      check_algebraic(w) != MS_OK) {
    ms_error_set(err, w->status ? w->status : MS_ERR_RUNTIME, "%s", w->error);
    ms_world_free(w);
    return NULL;
  }
  return w;
}

void hy_world_free_contents(ms_world *w) {
  for (size_t i = 0; w->comps && i < w->order.n; i++) {
    hy_comp *p = &w->comps[w->order.v[i]];
    if (!p->type) continue;
    hy_data_free(w, w->order.v[i]);
    for (int k = 0; w->s && k < p->type->ncat[HY_CAT_S]; k++)
      free(w->s[p->off[HY_CAT_S] + (size_t)k].v);
    for (int k = 0; w->a && k < p->type->ncat[HY_CAT_A]; k++)
      free(w->a[p->off[HY_CAT_A] + (size_t)k].v);
  }
  if (w->by_type)
    for (int i = 0; i < w->model->ntypes; i++) free(w->by_type[i].v);
  free(w->blocks);
  free(w->by_type);
  free(w->serials);
  free(w->comps);
  free(w->free_slots);
  free(w->order.v);
  free(w->x);
  free(w->d);
  free(w->l);
  free(w->s);
  free(w->a);
  free(w->cn);
  free(w->xa);
  free(w->xb);
  free(w->acc);
  free(w->y0);
  free(w->x1);
  free(w->xstamp);
  free(w->active);
  free(w->kbuf);
  free(w->stage_dirty.v);
  free(w->inds);
  free(w->ties);
  free(w->pot);
  free(w->pot_tried);
  free(w->order98.v);
  free(w->link98_scratch);
  free(w->heap98);
  free(w->foreign98.v);
  free(w->rec98);
  free(w->dep98);
  free(w->refs);
  free(w->ref_head);
  free(w->P);
  free(w->sstack);
  free(w->pmark);
  free(w->pindex);
  free(w->wq);
  free(w->wvals);
  free(w->created.v);
  free(w->instant_touched.v);
  free(w->zeno_times);
  for (int i = 0; i < w->ncsv; i++) free(w->csv[i].vars);
  free(w->csv);
}

void ms_world_free(ms_world *w) {
  if (!w) return;
  hy_world_free_contents(w);
  free(w);
}

const ms_model *ms_world_model(const ms_world *w) { return w ? w->model : NULL; }
const ms_world_def *ms_world_def_of(const ms_world *w) { return w ? &w->def : NULL; }
ms_status ms_world_status(const ms_world *w) { return w ? w->status : MS_ERR_ARG; }
const char *ms_world_error(const ms_world *w) { return w ? w->error : "no world"; }
double ms_world_time(const ms_world *w) { return w ? w->t : 0.0; }
long ms_world_transitions(const ms_world *w) { return w ? w->ntransitions : 0; }
size_t ms_world_total(const ms_world *w) { return w ? w->nlive : 0; }
ms_cid ms_world_global(const ms_world *w) { return hy_cid_of(w, w->global_slot); }

ms_status ms_world_settle(ms_world *w) {
  if (!w) return MS_ERR_ARG;
  if (w->status != MS_OK) return w->status;
  ms_status st = hy_discrete_phase(w);
  if (st == MS_OK) st = hy_structure_update(w);
  if (st == MS_OK) st = hy_check_invariants(w);
  w->started = true;
  return st;
}

static ms_status step_by(ms_world *w, double h) {
  if (w->status != MS_OK) return w->status;
  if (!w->started && ms_world_settle(w) != MS_OK) return w->status;
  /* Changes made from outside (creations, writes) are folded in once, here. */
  if (hy_structure_update(w) != MS_OK) return w->status;
  if (w->has_hooks && w->hooks.before_step && w->hooks.before_step(w, w->hooks.user) < 0)
    return hy_fail(w, MS_ERR_CALLBACK, "before_step hook stopped the run at t=%.17g", w->t);
  if (hy_continuous_step(w, h) != MS_OK) return w->status;
  if (w->ncsv) hy_trace_csv_rows(w);
  if (w->has_hooks && w->hooks.after_step && w->hooks.after_step(w, w->hooks.user) < 0)
    return hy_fail(w, MS_ERR_CALLBACK, "after_step hook stopped the run at t=%.17g", w->t);
  /* Invariants are checked once the instant's transitions are taken: a guard that
   * leaves a mode at its invariant's boundary (T >= 22 out of heat, invariant T <= 22)
   * is seen only at a state just past it (step-end overshoot, or the far side of a
   * located crossing), which is legal as long as the transition leaves. */
  if (hy_discrete_phase(w) != MS_OK) return w->status;
  if (hy_structure_update(w) != MS_OK) return w->status;
  return hy_check_invariants(w);
}

ms_status ms_world_step(ms_world *w) {
  if (!w) return MS_ERR_ARG;
  return step_by(w, w->def.step);
}

ms_status ms_world_run_steps(ms_world *w, long n) {
  if (!w) return MS_ERR_ARG;
  for (long i = 0; i < n; i++)
    if (step_by(w, w->def.step) != MS_OK) return w->status;
  return w->status;
}

ms_status ms_world_run_until(ms_world *w, double t_end) {
  if (!w) return MS_ERR_ARG;
  if (!w->started && ms_world_settle(w) != MS_OK) return w->status;
  const double h = w->def.step;
  while (w->status == MS_OK && w->t < t_end) {
    double left = t_end - w->t;
    /* The last step ends exactly at t_end; a remainder below a millionth of a step is
     * rounding, not a step. So a step that would leave such a remainder (steps of 0.1
     * sum to 0.9999999999999999) is stretched to t_end instead. t + (t_end - t) is
     * exactly t_end here, the subtraction being exact for t >= t_end / 2 (Sterbenz). */
    if (left < h * 1e-6) break;
    if (step_by(w, left < h * (1.0 + 1e-6) ? left : h) != MS_OK) break;
  }
  return w->status;
}

ms_status ms_world_create_component(ms_world *w, const ms_type *t, ms_cid *out) {
  if (!w || !t || t->model != w->model) return MS_ERR_ARG;
  if (w->status != MS_OK) return w->status;
  uint32_t slot;
  if (hy_comp_create(w, t, &slot) != MS_OK) return w->status;
  if (hy_run_setup(w, slot) != MS_OK) return w->status;
  if (out) *out = hy_cid_of(w, slot);
  return MS_OK;
}

int ms_world_is_alive(const ms_world *w, ms_cid c) { return w && hy_comp_of(w, c) != NULL; }

const ms_type *ms_world_type_of(const ms_world *w, ms_cid c) {
  const hy_comp *p = w ? hy_comp_of(w, c) : NULL;
  return p ? p->type : NULL;
}

long ms_world_serial(const ms_world *w, ms_cid c) {
  const hy_comp *p = w ? hy_comp_of(w, c) : NULL;
  return p ? p->serial : -1;
}

int ms_world_mode(const ms_world *w, ms_cid c) {
  const hy_comp *p = w ? hy_comp_of(w, c) : NULL;
  return p ? p->mode : MS_ERR_STALE;
}

size_t ms_world_count(const ms_world *w, const ms_type *t) {
  if (!w || !t || t->id >= w->model->ntypes) return 0;
  const hy_list *l = &w->by_type[t->id];
  size_t n = 0;
  for (size_t i = 0; i < l->n; i++) n += w->comps[l->v[i]].alive;
  return n;
}

size_t ms_world_components(const ms_world *w, const ms_type *t, ms_cid *out, size_t cap) {
  if (!w || !t || t->id >= w->model->ntypes) return 0;
  const hy_list *l = &w->by_type[t->id];
  size_t n = 0;
  for (size_t k = 0; k < l->n; k++) {
    if (!w->comps[l->v[k]].alive) continue;
    if (n < cap) out[n] = hy_cid_of(w, l->v[k]);
    n++;
  }
  return n;
}

ms_cid ms_world_component_at(const ms_world *w, const ms_type *t, size_t i) {
  if (!w || !t || t->id >= w->model->ntypes) return MS_NIL;
  const hy_list *l = &w->by_type[t->id];
  for (size_t k = 0; k < l->n; k++) {
    if (!w->comps[l->v[k]].alive) continue;
    if (i-- == 0) return hy_cid_of(w, l->v[k]);
  }
  return MS_NIL;
}

double ms_world_get(ms_world *w, ms_cid c, int var) {
  if (!w) return 0.0;
  const hy_comp *q = hy_comp_of(w, c);
  if (!q) return 0.0;
  /* A state or output kept as it is (no connection, no algebraic definition in any
   * mode) is read in place: only the other reads evaluate, and need a fresh memo. */
  if ((unsigned)var < (unsigned)q->type->nvars) {
    const uint32_t rd = q->type->rd[var];
    if (!(rd & HY_RD_SLOW)) {
      const uint32_t cat = rd >> HY_RD_CAT_SHIFT, s = rd & HY_RD_SLOT_MASK;
      if (cat == HY_CAT_X) return w->x[q->off[HY_CAT_X] + s];
      if (cat == HY_CAT_D) return w->d[q->off[HY_CAT_D] + s];
    }
  }
  ms_eval ev;
  hy_bump_stamp(w);
  hy_eval_init(&ev, w, HY_PH_OUTSIDE, NULL);
  const hy_comp *p = hy_comp_of(w, c);
  if (!p) return 0.0;
  return hy_read_num(&ev, c.index, var);
}

static const hy_var *var_in(const ms_world *w, ms_cid c, int var, int cat, const hy_comp **pp) {
  const hy_comp *p = hy_comp_of(w, c);
  if (!p) return NULL;
  const hy_var *v = hy_var_of(p->type, var);
  if (!v || v->cat != cat) return NULL;
  *pp = p;
  return v;
}

ms_cid ms_world_get_link(const ms_world *w, ms_cid c, int var) {
  const hy_comp *p;
  const hy_var *v = w ? var_in(w, c, var, HY_CAT_L, &p) : NULL;
  if (!v) return MS_NIL;
  ms_cid r = w->l[p->off[HY_CAT_L] + (size_t)v->slot];
  return hy_comp_of(w, r) ? r : MS_NIL;
}

size_t ms_world_set_size(const ms_world *w, ms_cid c, int var) {
  const hy_comp *p;
  const hy_var *v = w ? var_in(w, c, var, HY_CAT_S, &p) : NULL;
  return v ? w->s[p->off[HY_CAT_S] + (size_t)v->slot].n : 0;
}

ms_cid ms_world_set_member(const ms_world *w, ms_cid c, int var, size_t i) {
  const hy_comp *p;
  const hy_var *v = w ? var_in(w, c, var, HY_CAT_S, &p) : NULL;
  if (!v) return MS_NIL;
  const hy_set *s = &w->s[p->off[HY_CAT_S] + (size_t)v->slot];
  return i < s->n ? s->v[i] : MS_NIL;
}

size_t ms_world_array_size(const ms_world *w, ms_cid c, int var) {
  const hy_comp *p;
  const hy_var *v = w ? var_in(w, c, var, HY_CAT_A, &p) : NULL;
  return v ? w->a[p->off[HY_CAT_A] + (size_t)v->slot].n : 0;
}

double ms_world_array_get(const ms_world *w, ms_cid c, int var, size_t i) {
  const hy_comp *p;
  const hy_var *v = w ? var_in(w, c, var, HY_CAT_A, &p) : NULL;
  if (!v) return 0.0;
  const hy_arr *a = &w->a[p->off[HY_CAT_A] + (size_t)v->slot];
  return i < a->n ? a->v[i] : 0.0;
}

ms_status ms_world_set(ms_world *w, ms_cid c, int var, double value) {
  if (!w) return MS_ERR_ARG;
  const hy_comp *p = hy_comp_of(w, c);
  if (!p) return MS_ERR_STALE;
  const hy_var *v = hy_var_of(p->type, var);
  if (!v) return MS_ERR_ARG;
  if (v->cat == HY_CAT_X) {
    w->x[p->off[HY_CAT_X] + (size_t)v->slot] = value;
    hy_mark_stage_dirty(w, c.index); /* stage buffers follow before the next step */
  } else if (v->cat == HY_CAT_D) {
    w->d[p->off[HY_CAT_D] + (size_t)v->slot] = value;
  } else {
    return MS_ERR_TYPE;
  }
  w->inds_dirty = true;
  hy_bump_stamp(w);
  return MS_OK;
}

ms_status ms_world_set_link(ms_world *w, ms_cid c, int var, ms_cid target) {
  const hy_comp *p;
  const hy_var *v = w ? var_in(w, c, var, HY_CAT_L, &p) : NULL;
  if (!v) return MS_ERR_ARG;
  w->l[p->off[HY_CAT_L] + (size_t)v->slot] = target;
  if (p->type->has_ext_sync) w->refs_dirty = true;
  return MS_OK;
}

ms_status ms_world_set_add(ms_world *w, ms_cid c, int var, ms_cid member) {
  const hy_comp *p;
  const hy_var *v = w ? var_in(w, c, var, HY_CAT_S, &p) : NULL;
  if (!v || !hy_comp_of(w, member)) return MS_ERR_ARG;
  hy_sets_fresh(w);
  hy_set *s = &w->s[p->off[HY_CAT_S] + (size_t)v->slot];
  uint32_t n = s->n;
  ms_status st = hy_set_insert(w, s, member);
  if (st == MS_OK && s->n > n) hy_refs_set_added(w, c.index, var, member);
  return st;
}

ms_status ms_world_connect(ms_world *w, ms_cid dst, int input_var, ms_cid src, int src_var) {
  if (!w) return MS_ERR_ARG;
  const hy_comp *p = hy_comp_of(w, dst), *q = hy_comp_of(w, src);
  if (!p || !q) return MS_ERR_STALE;
  const hy_var *v = hy_var_of(p->type, input_var), *sv = hy_var_of(q->type, src_var);
  if (!v || v->conn < 0 || !sv || (sv->cat != HY_CAT_X && sv->cat != HY_CAT_D))
    return MS_ERR_TYPE;
  w->cn[p->coff + (size_t)v->conn] = (hy_conn){src, src_var};
  hy_bump_stamp(w);
  return MS_OK;
}

ms_status ms_world_tie_events(ms_world *w, ms_cid a, int ea, ms_cid b, int eb) {
  if (!w) return MS_ERR_ARG;
  const hy_comp *p = hy_comp_of(w, a), *q = hy_comp_of(w, b);
  if (!p || !q) return MS_ERR_STALE;
  if (ea < 0 || ea >= p->type->nevents || eb < 0 || eb >= q->type->nevents) return MS_ERR_ARG;
  if (hy_grow((void **)&w->ties, &w->capties, w->nties + 1, sizeof *w->ties)) return MS_ERR_NOMEM;
  w->ties[w->nties++] = (hy_tie){a, b, ea, eb};
  return MS_OK;
}

/* A link or set member by what it designates: (type id, serial), or -1 for nil. */
static uint64_t hash_target(uint64_t h, const ms_world *w, ms_cid c) {
  const hy_comp *q = hy_comp_of(w, c);
  long v[2] = {q ? q->type->id : -1, q ? q->serial : -1};
  return ms_hash_bytes(h, v, sizeof v);
}

uint64_t ms_world_hash(const ms_world *w) {
  if (!w) return 0;
  uint64_t h = ms_hash_double(MS_HASH_INIT, w->t);
  h = ms_hash_bytes(h, &w->rng, sizeof w->rng);
  for (size_t i = 0; i < w->order.n; i++) {
    const hy_comp *p = &w->comps[w->order.v[i]];
    if (!p->alive) continue;
    const ms_type *t = p->type;
    h = ms_hash_bytes(h, &t->id, sizeof t->id);
    h = ms_hash_bytes(h, &p->mode, sizeof p->mode);
    h = ms_hash_bytes(h, &p->serial, sizeof p->serial);
    for (int k = 0; k < t->ncat[HY_CAT_X]; k++)
      h = ms_hash_double(h, w->x[p->off[HY_CAT_X] + (size_t)k]);
    for (int k = 0; k < t->ncat[HY_CAT_D]; k++)
      h = ms_hash_double(h, w->d[p->off[HY_CAT_D] + (size_t)k]);
    for (int k = 0; k < t->ncat[HY_CAT_L]; k++) {
      h = hash_target(h, w, w->l[p->off[HY_CAT_L] + (size_t)k]);
    }
    for (int k = 0; k < t->ncat[HY_CAT_S]; k++) {
      const hy_set *s = &w->s[p->off[HY_CAT_S] + (size_t)k];
      h = ms_hash_bytes(h, &s->n, sizeof s->n);
      for (uint32_t j = 0; j < s->n; j++) h = hash_target(h, w, s->v[j]);
    }
    for (int k = 0; k < t->ncat[HY_CAT_A]; k++) {
      const hy_arr *a = &w->a[p->off[HY_CAT_A] + (size_t)k];
      h = ms_hash_bytes(h, &a->n, sizeof a->n); /* else [1],[] and [],[1] collide */
      for (uint32_t j = 0; j < a->n; j++) h = ms_hash_double(h, a->v[j]);
    }
    const uint32_t slot = w->order.v[i];
    if (t->data.size && slot < w->capblocks && w->blocks[slot]) {
      const void *b = w->blocks[slot];
      h = t->data.hash ? t->data.hash(h, b, t->data.user) : ms_hash_bytes(h, b, t->data.size);
    }
  }
  return h;
}

double ms_world_bytes_per_component(const ms_world *w) {
  if (!w || w->nlive == 0) return 0.0;
  /* Per live component: its pool entries, the integrator buffers, its slot record and
   * its entry in the active list and the order and type lists. */
  double bytes = 0.0;
  for (int c = 0; c < HY_NCAT; c++) bytes += (double)w->used[c] * (double)hy_cat_size[c];
  bytes += (double)w->used[HY_CAT_X] * (4.0 * sizeof(double) + sizeof(uint32_t));
  bytes += (double)w->cn_used * sizeof(hy_conn);
  bytes += (double)w->nlive * (sizeof(hy_comp) + 2.0 * sizeof(uint32_t));
  bytes += (double)w->nactive * sizeof(hy_active);
  return bytes / (double)w->nlive;
}

void ms_world_set_hooks(ms_world *w, const ms_hooks *hooks) {
  if (!w) return;
  if (hooks) {
    w->hooks = *hooks;
    w->has_hooks = true;
  } else {
    memset(&w->hooks, 0, sizeof w->hooks);
    w->has_hooks = false;
  }
}
