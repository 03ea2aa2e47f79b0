/* Snapshot and restore: a deep copy of a world's state (components, values, links,
 * sets, arrays, connections, ties, PRNG, time, Zeno history). Buffers derived from the
 * state (stage vectors, active list, indicators, reference index, memo stamps) are not
 * copied but rebuilt, so a restored world continues bit for bit like the original. */
#include "hybrid/kernel.h"

#include <stdlib.h>
#include <string.h>

struct ms_snapshot {
  ms_world *w; /* state only: no hooks, traces or derived buffers */
  size_t bytes;
};

static void *dup_mem(const void *p, size_t n, size_t *bytes, bool *fail) {
  if (n == 0) return NULL;
  void *q = malloc(n);
  if (!q) {
    *fail = true;
    return NULL;
  }
  memcpy(q, p, n);
  *bytes += n;
  return q;
}

/* Copies the state of src into a new world shell. */
static ms_world *clone_state(const ms_world *src, size_t *bytes_out) {
  ms_world *w = calloc(1, sizeof *w);
  if (!w) return NULL;
  size_t bytes = sizeof *w;
  bool fail = false;
  w->model = src->model;
  w->def = src->def;
  w->rng = src->rng;
  w->t = src->t;
  w->status = src->status;
  memcpy(w->error, src->error, sizeof w->error);
  w->started = src->started;
  w->any_indicator = src->any_indicator;
  w->any_invariant = src->any_invariant;
  w->ncomps = src->ncomps;
  w->capcomps = src->ncomps;
  w->global_slot = src->global_slot;
  w->next_seq = src->next_seq;
  w->nlive = src->nlive;
  w->ndead = src->ndead;
  w->ntransitions = src->ntransitions;
  w->stamp = 1;
  const int nt = src->model->ntypes;
  w->comps = dup_mem(src->comps, sizeof *w->comps * src->ncomps, &bytes, &fail);
  for (uint32_t i = 0; w->comps && i < w->ncomps; i++) w->comps[i].skip_mode = -1;
  w->nfree = src->nfree;
  w->capfree = src->nfree;
  w->free_slots = dup_mem(src->free_slots, sizeof *w->free_slots * src->nfree, &bytes, &fail);
  w->order.n = w->order.cap = src->order.n;
  w->order.v = dup_mem(src->order.v, sizeof *w->order.v * src->order.n, &bytes, &fail);
  w->by_type = calloc((size_t)nt, sizeof *w->by_type);
  w->serials = dup_mem(src->serials, sizeof *w->serials * (size_t)nt, &bytes, &fail);
  if (!w->by_type) fail = true;
  for (int i = 0; !fail && i < nt; i++) {
    w->by_type[i].n = w->by_type[i].cap = src->by_type[i].n;
    w->by_type[i].v =
        dup_mem(src->by_type[i].v, sizeof(uint32_t) * src->by_type[i].n, &bytes, &fail);
  }
  const void *srcp[HY_NCAT] = {src->x, src->d, src->l, src->s, src->a};
  void **dstp[HY_NCAT] = {(void **)&w->x, (void **)&w->d, (void **)&w->l, (void **)&w->s,
                          (void **)&w->a};
  for (int c = 0; c < HY_NCAT; c++) {
    w->used[c] = src->used[c];
    w->cap[c] = src->used[c];
    *dstp[c] = dup_mem(srcp[c], hy_cat_size[c] * src->used[c], &bytes, &fail);
  }
  /* Sets and arrays own their element storage: copy it (and forget it on failure). */
  for (size_t i = 0; i < w->used[HY_CAT_S]; i++) {
    hy_set *s = &w->s[i];
    if (fail) {
      *s = (hy_set){0};
      continue;
    }
    s->v = dup_mem(src->s[i].v, sizeof *s->v * src->s[i].n, &bytes, &fail);
    s->cap = s->n;
  }
  for (size_t i = 0; i < w->used[HY_CAT_A]; i++) {
    hy_arr *a = &w->a[i];
    if (fail) {
      *a = (hy_arr){0};
      continue;
    }
    a->v = dup_mem(src->a[i].v, sizeof *a->v * src->a[i].n, &bytes, &fail);
    a->cap = a->n;
  }
  w->cn_used = w->cn_cap = src->cn_used;
  w->cn = dup_mem(src->cn, sizeof *w->cn * src->cn_used, &bytes, &fail);
  w->nties = w->capties = src->nties;
  w->ties = dup_mem(src->ties, sizeof *w->ties * src->nties, &bytes, &fail);
  w->zeno_cap = (size_t)src->ncomps * (size_t)src->def.zeno_count;
  w->zeno_times = dup_mem(src->zeno_times, sizeof(double) * w->zeno_cap, &bytes, &fail);
  w->structure_dirty = w->stage_sync_all = w->inds_dirty = w->refs_dirty = true;
  if (fail) {
    ms_world_free(w);
    return NULL;
  }
  if (bytes_out) *bytes_out = bytes;
  return w;
}

ms_snapshot *ms_world_snapshot(const ms_world *w, ms_error *err) {
  if (!w) {
    ms_error_set(err, MS_ERR_ARG, "ms_world_snapshot: no world");
    return NULL;
  }
  ms_snapshot *s = calloc(1, sizeof *s);
  if (s) s->w = clone_state(w, &s->bytes);
  if (!s || !s->w) {
    free(s);
    ms_error_set(err, MS_ERR_NOMEM, "out of memory taking a snapshot");
    return NULL;
  }
  return s;
}

ms_status ms_world_restore(ms_world *w, const ms_snapshot *s, ms_error *err) {
  if (!w || !s) return ms_error_set(err, MS_ERR_ARG, "ms_world_restore: no world or snapshot");
  if (w->model != s->w->model)
    return ms_error_set(err, MS_ERR_ARG, "ms_world_restore: snapshot of another model");
  ms_world *n = clone_state(s->w, NULL);
  if (!n) return ms_error_set(err, MS_ERR_NOMEM, "out of memory restoring a snapshot");
  /* Hooks and traces belong to the world, not to its state. */
  ms_hooks hooks = w->hooks;
  bool has_hooks = w->has_hooks;
  FILE *trace = w->trace;
  hy_csv *csv = w->csv;
  int ncsv = w->ncsv;
  w->csv = NULL;
  w->ncsv = 0;
  hy_world_free_contents(w);
  *w = *n;
  free(n);
  w->id = hy_next_world_id(); /* another history: caches keyed by world start anew */
  w->hooks = hooks;
  w->has_hooks = has_hooks;
  w->trace = trace;
  w->csv = csv;
  w->ncsv = ncsv;
  if (hy_xbuffers_ensure(w) != MS_OK)
    return ms_error_set(err, MS_ERR_NOMEM, "out of memory restoring a snapshot");
  memset(w->xstamp, 0, w->xbuf_cap * sizeof *w->xstamp);
  if (hy_structure_update(w) != MS_OK) return ms_error_set(err, w->status, "%s", w->error);
  return MS_OK;
}

void ms_snapshot_free(ms_snapshot *s) {
  if (!s) return;
  ms_world_free(s->w);
  free(s);
}

size_t ms_snapshot_bytes(const ms_snapshot *s) { return s ? s->bytes : 0; }
