/* Snapshot and restore: a deep copy of a world's state (components, values, links,
 * sets, arrays, connections, ties, data blocks, PRNG, time, Zeno history). Buffers derived from the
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

/* Copies the data blocks of src's live components into w (whose block pointers are
 * cleared first, so a failure leaves nothing of src's to free). */
static bool clone_blocks(ms_world *w, const ms_world *src, size_t *bytes, bool *copy_failed) {
  w->blocks = NULL;
  w->capblocks = 0;
  if (!src->capblocks) return true;
  w->blocks = calloc(src->capblocks, sizeof *w->blocks);
  if (!w->blocks) return false;
  w->capblocks = src->capblocks;
  for (size_t i = 0; i < src->order.n; i++) {
    uint32_t slot = src->order.v[i];
    const hy_comp *p = &src->comps[slot];
    if (!p->alive || slot >= src->capblocks || !src->blocks[slot]) continue;
    const ms_data_def *d = &p->type->data;
    void *b = calloc(1, d->size);
    if (!b) return false;
    if (d->copy) {
      if (d->copy(b, src->blocks[slot], d->user) < 0) {
        free(b); /* copy released what it made */
        *copy_failed = true;
        return false;
      }
    } else {
      memcpy(b, src->blocks[slot], d->size);
    }
    w->blocks[slot] = b;
    *bytes += d->size;
  }
  return true;
}

/* Copies the state of src into a new world shell. The shell starts as a copy of the
 * whole struct, so every scalar of the state (time, PRNG, counters, flags, error) comes
 * along without being named here; then every pointer is replaced: the state's arrays by
 * deep copies, the derived buffers (stage vectors, active list, indicators, reference
 * index, search and write buffers) by nothing, to be rebuilt, and what belongs to the
 * world rather than its state (hooks, traces) is cleared. A pointer field added to
 * ms_world must be added here (the snapshot tests run under ASan catch a shared one). */
static ms_world *clone_state(const ms_world *src, size_t *bytes_out, bool *copy_failed) {
  *copy_failed = false;
  ms_world *w = malloc(sizeof *w);
  if (!w) return NULL;
  *w = *src;
  size_t bytes = sizeof *w;
  bool fail = false;
  const int nt = src->model->ntypes;
  /* Everything that points: first cleared, so that a failure frees only copies. */
  w->comps = NULL;
  w->free_slots = NULL;
  w->blocks = NULL;
  w->capblocks = 0;
  w->order = (hy_list){0};
  w->by_type = NULL;
  w->serials = NULL;
  w->x = NULL, w->d = NULL, w->l = NULL, w->s = NULL, w->a = NULL;
  w->cn = NULL;
  w->xa = w->xb = w->acc = w->y0 = w->x1 = NULL;
  w->xstamp = NULL;
  w->xbuf_cap = 0;
  w->active = NULL;
  w->nactive = w->capactive = 0;
  w->kbuf = NULL;
  w->kcap = 0;
  w->stage_dirty = (hy_list){0};
  w->inds = NULL;
  w->ninds = w->capinds = 0;
  w->ties = NULL;
  w->pot = NULL;
  w->cappot = 0;
  w->pot_tried = NULL;
  w->cappot_tried = 0;
  w->order98 = (hy_list){0};
  w->link98_scratch = NULL;
  w->link98_cap = 0;
  w->heap98 = NULL;
  w->nheap98 = w->capheap98 = 0;
  w->foreign98 = (hy_list){0};
  w->rec98 = NULL;
  w->nrec98 = w->caprec98 = 0;
  w->dep98 = NULL;
  w->ndep98 = w->capdep98 = 0;
  w->refs = NULL;
  w->nrefs = w->caprefs = w->nrefs_built = 0;
  w->ref_head = NULL;
  w->ref_head_cap = 0;
  w->P = NULL;
  w->nP = w->capP = 0;
  w->pmark = NULL;
  w->pindex = NULL;
  w->pmark_cap = 0;
  w->sstack = NULL;
  w->sstack_cap = 0;
  w->instant_touched = (hy_list){0};
  w->wq = NULL;
  w->nwq = w->capwq = 0;
  w->wvals = NULL;
  w->nwvals = w->capwvals = 0;
  w->created = (hy_list){0};
  w->zeno_times = NULL;
  w->zeno_cap = 0;
  memset(&w->hooks, 0, sizeof w->hooks);
  w->has_hooks = false;
  w->trace = NULL;
  w->csv = NULL;
  w->ncsv = 0;
  /* The state's arrays: deep copies. */
  w->capcomps = src->ncomps;
  w->comps = dup_mem(src->comps, sizeof *w->comps * src->ncomps, &bytes, &fail);
  for (uint32_t i = 0; w->comps && i < w->ncomps; i++) w->comps[i].skip_mode = -1;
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
    w->cap[c] = src->used[c];
    *dstp[c] = dup_mem(srcp[c], hy_cat_size[c] * src->used[c], &bytes, &fail);
  }
  /* Sets and arrays own their element storage: copy it (and forget it on failure). */
  for (size_t i = 0; w->s && i < w->used[HY_CAT_S]; i++) {
    hy_set *s = &w->s[i];
    if (fail) {
      *s = (hy_set){0};
      continue;
    }
    s->v = dup_mem(src->s[i].v, sizeof *s->v * src->s[i].n, &bytes, &fail);
    s->cap = s->n;
  }
  for (size_t i = 0; w->a && i < w->used[HY_CAT_A]; i++) {
    hy_arr *a = &w->a[i];
    if (fail) {
      *a = (hy_arr){0};
      continue;
    }
    a->v = dup_mem(src->a[i].v, sizeof *a->v * src->a[i].n, &bytes, &fail);
    a->cap = a->n;
  }
  w->cn_cap = src->cn_used;
  w->cn = dup_mem(src->cn, sizeof *w->cn * src->cn_used, &bytes, &fail);
  w->capties = src->nties;
  w->ties = dup_mem(src->ties, sizeof *w->ties * src->nties, &bytes, &fail);
  /* The 1998 order's potential transitions are state (they decide the next phase's
   * first transition), chained from the components copied above. */
  w->cappot = src->npot;
  w->pot = dup_mem(src->pot, sizeof *w->pot * src->npot, &bytes, &fail);
  w->order98.n = w->order98.cap = src->order98.n;
  w->order98.v = dup_mem(src->order98.v, sizeof *w->order98.v * src->order98.n, &bytes, &fail);
  w->zeno_cap = (size_t)src->ncomps * (size_t)src->def.zeno_count;
  w->zeno_times = dup_mem(src->zeno_times, sizeof(double) * w->zeno_cap, &bytes, &fail);
  if (!fail && !clone_blocks(w, src, &bytes, copy_failed)) fail = true;
  /* Derived state: rebuilt before the next step. */
  w->id = hy_next_world_id();
  w->stamp = 1;
  w->structure_dirty = w->stage_sync_all = w->inds_dirty = w->refs_dirty = true;
  if (fail) {
    if (!w->order.v) w->order.n = 0; /* the free below walks the copied lists only */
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
  bool copy_failed = false;
  if (s) s->w = clone_state(w, &s->bytes, &copy_failed);
  if (!s || !s->w) {
    free(s);
    if (copy_failed)
      ms_error_set(err, MS_ERR_CALLBACK, "taking a snapshot: a data block's copy failed");
    else
      ms_error_set(err, MS_ERR_NOMEM, "out of memory taking a snapshot");
    return NULL;
  }
  return s;
}

ms_status ms_world_restore(ms_world *w, const ms_snapshot *s, ms_error *err) {
  if (!w || !s) return ms_error_set(err, MS_ERR_ARG, "ms_world_restore: no world or snapshot");
  if (w->model != s->w->model)
    return ms_error_set(err, MS_ERR_ARG, "ms_world_restore: snapshot of another model");
  bool copy_failed = false;
  ms_world *n = clone_state(s->w, NULL, &copy_failed);
  if (!n) /* w untouched */
    return copy_failed ? ms_error_set(err, MS_ERR_CALLBACK,
                                      "restoring a snapshot: a data block's copy failed")
                       : ms_error_set(err, MS_ERR_NOMEM, "out of memory restoring a snapshot");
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
  w->id = hy_next_world_id(); /* another history (ms_world_id) */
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
