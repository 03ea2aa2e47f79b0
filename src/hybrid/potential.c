/* SHIFT 1998's set of potential transitions, for the 1998 order of the discrete phase
 * (MS_SWEEP_RESTART, discrete.c; docs/kernel.md, "The 1998 order").
 *
 * The 1998 run-time remembered every (component, transition) whose guard it found
 * false, in a set whose elements iterate from the last inserted to the first (an
 * insertion goes to the head of the set's list, run-time/collection.c add_to_set; an
 * element already there keeps its place). At the next discrete phase it tries those
 * transitions first, in that order. Here the set is an array in insertion order, read
 * from its end; the "already there" test walks the component's own elements, chained
 * from its hy_comp (a component has a few: one per guarded edge of its mode, at most),
 * so that no index the size of the world is touched at random. Clearing bumps a stamp
 * that the chains' heads carry. */
#include "hybrid/kernel.h"

void hy_pot_clear(ms_world *w) {
  w->npot = 0;
  if (++w->pot_stamp == 0) { /* wrapped: no head may match a future stamp */
    for (uint32_t i = 0; i < w->ncomps; i++) w->comps[i].pot_at = 0;
    w->pot_stamp = 1;
  }
}

ms_status hy_pot_insert(ms_world *w, uint32_t slot, int tr) {
  hy_comp *p = &w->comps[slot];
  if (p->pot_at != w->pot_stamp) {
    p->pot_at = w->pot_stamp;
    p->pot_head = -1;
  }
  for (int32_t i = p->pot_head; i >= 0; i = w->pot[i].next)
    if (w->pot[i].tr == tr && !w->pot[i].removed) return MS_OK; /* keeps its place */
  if (hy_grow((void **)&w->pot, &w->cappot, w->npot + 1, sizeof *w->pot))
    return hy_fail(w, MS_ERR_NOMEM, "out of memory");
  w->pot[w->npot] = (hy_pot){slot, p->gen, tr, p->pot_head, false};
  p->pot_head = (int32_t)w->npot++;
  return MS_OK;
}

void hy_pot_remove(ms_world *w, size_t i) { w->pot[i].removed = true; }
