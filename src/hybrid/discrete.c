/* The discrete phase: time stops and every enabled transition is taken, synchronised
 * by SHIFT's rules (language.tex, "Synchronization rules"), until none is enabled.
 *
 * The phase sweeps the components in creation order. For each transition leaving a
 * component's mode it tries to build a collective transition starting there: a set P
 * of component transitions that satisfies every rule:
 *   - an edge labelled l:e needs the component l points at to take an edge labelled e
 *     (nil blocks it); S:e(all) needs every member to (an empty set allows it);
 *     S:e(one) needs exactly the member it binds to (an empty set blocks it);
 *   - an edge labelled with the component's own event e must be taken together with an
 *     edge of some other component whose item points at it (a link to it, a set that
 *     contains it), when there is such an edge in its current mode: always for open
 *     events, and for closed events whenever one exists (else it may go alone);
 *   - event ties a:e <-> b:f (connect) make e and f go together.
 * The search is a depth-first search with an explicit choice stack: requirements are
 * generated in the order of P, each resolved by trying alternatives in a deterministic
 * order (or from a seeded random start for `one`), backtracking on conflicts.
 * A collective transition found is taken at once (actions see old values; writes
 * applied together; modes set; exits destroyed; setups of created components run), and
 * the sweep goes on; sweeps repeat until one takes nothing. */
#include "hybrid/kernel.h"

#include <stdlib.h>
#include <string.h>

enum { REQ_ADD = 1, REQ_ONE, REQ_REF };

typedef struct req {
  int kind;
  uint32_t z; /* REQ_ADD: the component that must join; REQ_REF: the one needing a partner */
  int event;  /* event it must take (ADD) or that needs a partner (REF) */
  uint32_t entry; /* REQ_ONE: the entry whose item chooses; REQ_REF: the referencing
                     component's slot */
  int item;
} req;

typedef struct cursor {
  uint32_t e; /* entry of P */
  int stage;  /* 0: synchronisation items, 1: own labels */
  int item;
  uint32_t m; /* member of an `all` set */
} cursor;

typedef struct choice {
  cursor c;
  size_t nP;
  int alt;
  req r;
  int32_t set_entry; /* entry whose `one` choice the last alternative set, or -1 */
  int set_item;
  uint32_t start;  /* random start of a `one` choice */
  bool pushed;     /* REQ_ADD: some alternative passed push_entry (structure and guard) */
  bool cond;       /* REQ_ONE: a member was skipped for what P holds */
  int tried, dead; /* REQ_ONE: members tried; of them, failed for want of a usable edge */
} choice;

typedef struct search {
  ms_world *w;
  choice *stack;
  size_t n, cap;
} search;

static const hy_trans *trans_of(const ms_world *w, uint32_t slot, int tr) {
  return &w->comps[slot].type->trans[tr];
}

static bool in_P(const ms_world *w, uint32_t slot) {
  /* Marks of the last search stay behind it: check the entry they name too. */
  return slot < w->pmark_cap && w->pmark[slot] == w->pstamp &&
         (size_t)w->pindex[slot] < w->nP && w->P[w->pindex[slot]].slot == slot;
}

static bool has_label(const hy_trans *tr, int event) {
  for (int i = 0; i < tr->nevents; i++)
    if (tr->events[i] == event) return true;
  return false;
}

static bool entry_has_label(const ms_world *w, uint32_t slot, int event) {
  const hy_entry *e = &w->P[w->pindex[slot]];
  return has_label(trans_of(w, slot, e->tr), event);
}

static const hy_set *set_var(const ms_world *w, uint32_t slot, int var) {
  const hy_comp *p = &w->comps[slot];
  return &w->s[p->off[HY_CAT_S] + (size_t)p->type->vars[var].slot];
}

/* Has s a live member? (Destroyed ones stay until the sets are purged.) */
static bool set_live(const ms_world *w, const hy_set *s) {
  for (uint32_t m = 0; m < s->n; m++)
    if (hy_comp_of(w, s->v[m])) return true;
  return false;
}

static ms_cid link_var(const ms_world *w, uint32_t slot, int var) {
  const hy_comp *p = &w->comps[slot];
  ms_cid c = w->l[p->off[HY_CAT_L] + (size_t)p->type->vars[var].slot];
  return hy_comp_of(w, c) ? c : MS_NIL;
}

/* ------------------------------------------------------------ references -- */

static ms_status add_ref(ms_world *w, uint32_t target, uint32_t xslot, int tr, int item) {
  if (hy_grow((void **)&w->refs, &w->caprefs, w->nrefs + 1, sizeof *w->refs))
    return hy_fail(w, MS_ERR_NOMEM, "out of memory");
  const hy_comp *x = &w->comps[xslot];
  w->refs[w->nrefs] = (hy_ref){xslot, x->gen, x->seq, tr, item, w->ref_head[target]};
  w->ref_head[target] = (int32_t)w->nrefs++;
  return MS_OK;
}

/* Is reference a later in a chain than (seq, tr, item)? build_refs walks the components
 * in creation order, their edges and items in order, and puts each reference first in
 * its target's chain: chains run from the last (seq, tr, item) to the first. */
static bool ref_before(const hy_ref *a, uint64_t seq, int tr, int item) {
  if (a->xseq != seq) return a->xseq > seq;
  if (a->tr != tr) return a->tr > tr;
  return a->item > item;
}

/* add_ref at the place build_refs would give it: the search tries alternatives and
 * referencers in chain order, so the order decides which collective transition fires. */
static ms_status insert_ref(ms_world *w, uint32_t target, uint32_t xslot, int tr, int item) {
  if (add_ref(w, target, xslot, tr, item) != MS_OK) return w->status;
  int32_t r = w->ref_head[target];
  hy_ref *n = &w->refs[r];
  const uint64_t seq = n->xseq;
  int32_t prev = -1, cur = n->next;
  while (cur >= 0 && ref_before(&w->refs[cur], seq, tr, item)) {
    prev = cur;
    cur = w->refs[cur].next;
  }
  if (prev < 0) return MS_OK; /* the head is its place */
  w->ref_head[target] = n->next;
  n->next = cur;
  w->refs[prev].next = r;
  return MS_OK;
}

void hy_refs_created(ms_world *w, uint32_t slot) {
  if (w->refs_dirty) return;
  if (hy_grow((void **)&w->ref_head, &w->ref_head_cap, (size_t)slot + 1, sizeof *w->ref_head)) {
    w->refs_dirty = true;
    return;
  }
  w->ref_head[slot] = -1;
}

void hy_refs_set_added(ms_world *w, uint32_t owner, int var, ms_cid member) {
  if (w->refs_dirty) return;
  const hy_comp *p = &w->comps[owner];
  if (!p->type->has_ext_sync || member.index >= w->ref_head_cap) {
    w->refs_dirty = p->type->has_ext_sync;
    return;
  }
  /* the references build_refs makes for this member of this set, in its order */
  for (int k = 0; k < p->type->ntrans; k++) {
    const hy_trans *tr = &p->type->trans[k];
    for (int j = 0; j < tr->nsync; j++)
      if (tr->sync[j].kind == HY_SYNC_SET && tr->sync[j].var == var &&
          insert_ref(w, member.index, owner, k, j) != MS_OK) {
        w->refs_dirty = true;
        return;
      }
  }
  w->comps[member.index].skip_mode = -1; /* its skip mask depends on its referencers */
}

void hy_refs_set_removed(ms_world *w, uint32_t owner, int var, ms_cid member) {
  if (w->refs_dirty || !hy_comp_of(w, member) || member.index >= w->ref_head_cap) return;
  const hy_comp *po = &w->comps[owner];
  int32_t *link = &w->ref_head[member.index];
  while (*link >= 0) {
    hy_ref *r = &w->refs[*link];
    bool drop = r->xslot == owner && r->xgen == po->gen &&
                po->type->trans[r->tr].sync[r->item].kind == HY_SYNC_SET &&
                po->type->trans[r->tr].sync[r->item].var == var;
    if (drop)
      *link = r->next; /* the entry stays in the array, unreachable */
    else
      link = &r->next;
  }
  w->comps[member.index].skip_mode = -1; /* its skip mask depends on its referencers */
}

/* Who points at whom: for every component, the edges of other components (in any of
 * their modes) whose synchronisation items designate it. Kept up to date without a
 * rebuild for creations, destructions (readers skip dead referencers) and set
 * additions; rebuilt after other changes of links and sets, and after compaction. */
static ms_status build_refs(ms_world *w) {
  hy_sets_fresh(w);
  if (hy_grow((void **)&w->ref_head, &w->ref_head_cap, w->ncomps + 1, sizeof *w->ref_head))
    return hy_fail(w, MS_ERR_NOMEM, "out of memory");
  for (uint32_t i = 0; i < w->ncomps; i++) w->ref_head[i] = -1;
  w->nrefs = 0;
  for (size_t i = 0; i < w->order.n; i++) {
    uint32_t x = w->order.v[i];
    const hy_comp *p = &w->comps[x];
    if (!p->alive || !p->type->has_ext_sync) continue;
    /* Every edge of the type counts, whatever the component's current mode: a
     * component that could synchronise with z's event in some mode must take part
     * (the 1998 run-time's back-pointers, recompute_backpointers). */
    for (int k = 0; k < p->type->ntrans; k++) {
      const hy_trans *tr = &p->type->trans[k];
      for (int j = 0; j < tr->nsync; j++) {
        const hy_sync *sy = &tr->sync[j];
        if (sy->kind == HY_SYNC_LINK) {
          ms_cid z = link_var(w, x, sy->var);
          if (hy_comp_of(w, z) && add_ref(w, z.index, x, k, j)) return w->status;
        } else {
          const hy_set *s = set_var(w, x, sy->var);
          for (uint32_t m = 0; m < s->n; m++)
            if (hy_comp_of(w, s->v[m]) && add_ref(w, s->v[m].index, x, k, j)) return w->status;
        }
      }
    }
  }
  w->refs_dirty = false;
  w->nrefs_built = w->nrefs;
  if (++w->refs_epoch == 0) w->refs_epoch = 1;
  return MS_OK;
}

/* A reference whose referencing component is still the one that made it. */
static bool ref_live(const ms_world *w, const hy_ref *r) {
  const hy_comp *p = &w->comps[r->xslot];
  return p->alive && p->gen == r->xgen;
}

static int ref_event(const ms_world *w, const hy_ref *r) {
  return trans_of(w, r->xslot, r->tr)->sync[r->item].event;
}

/* ---------------------------------------------------------------- search -- */

static ms_status too_big(ms_world *w, uint32_t slot) {
  char lab[96];
  return hy_fail(w, MS_ERR_LIMIT,
                 "synchronisation search from %s explored more than %ld alternatives at "
                 "t=%.17g (raise search_limit)",
                 hy_comp_label(w, slot, lab, sizeof lab), w->def.search_limit, w->t);
}

static void pop_entries(ms_world *w, size_t n) {
  while (w->nP > n) w->pmark[w->P[--w->nP].slot] = 0;
}

/* Guard of edge tr_index of slot, with the entry's temporaries (exists may bind them):
 * 1 true, 0 false, negative error. */
static int eval_guard(ms_world *w, uint32_t slot, int tr_index, hy_entry *entry,
                      bool *foreign) {
  const hy_trans *tr = trans_of(w, slot, tr_index);
  ms_eval ev;
  hy_eval_init(&ev, w, HY_PH_GUARD, NULL);
  hy_eval_own(&ev, slot);
  ev.entry = entry;
  ev.foreign = foreign;
  int r = tr->guard(&ev, tr->guard_user);
  if (w->status != MS_OK) return w->status;
  if (r < 0) {
    char lab[96];
    return hy_fail(w, MS_ERR_CALLBACK, "guard of transition %s -> %s of %s failed at t=%.17g",
                   ms_type_mode_name(w->comps[slot].type, tr->from),
                   ms_type_mode_name(w->comps[slot].type, tr->to),
                   hy_comp_label(w, slot, lab, sizeof lab), w->t);
  }
  return r != 0;
}

/* A potential transition found: into the record of the component being visited by
 * the 1998 sweep (sweep98 puts the records together at its end), else straight into
 * the set (a search from the set's own iteration, phase98). */
static ms_status pot98(ms_world *w, uint32_t slot, int tr) {
  if (!w->visiting98) return hy_pot_insert(w, slot, tr);
  if (hy_grow((void **)&w->rec98, &w->caprec98, w->nrec98 + 1, sizeof *w->rec98))
    return hy_fail(w, MS_ERR_NOMEM, "out of memory");
  w->rec98[w->nrec98++] = (hy_pot){slot, w->comps[slot].gen, tr, -1, false};
  return MS_OK;
}

/* The visit under way looked at y's state: a change of y repeats it (strong: any
 * change; else a false guard of y: its numbers or its mode). */
static ms_status dep98(ms_world *w, uint32_t y, bool strong) {
  const uint32_t x = w->visiting98;
  if (!x || y == x) return MS_OK;
  hy_comp *p = &w->comps[y];
  if (p->dep_stamp != w->sweep98_stamp) {
    p->dep_stamp = w->sweep98_stamp;
    p->dep_head[0] = p->dep_head[1] = -1;
  }
  const uint32_t visit = w->comps[x].visit98;
  const int32_t head = p->dep_head[strong];
  if (head >= 0 && w->dep98[head].x == x && w->dep98[head].visit == visit) return MS_OK;
  if (hy_grow((void **)&w->dep98, &w->capdep98, w->ndep98 + 1, sizeof *w->dep98))
    return hy_fail(w, MS_ERR_NOMEM, "out of memory");
  w->dep98[w->ndep98] = (hy_dep98){x, visit, head};
  p->dep_head[strong] = (int32_t)w->ndep98++;
  return MS_OK;
}

/* Adds (slot, tr) to P if its structure allows and its guard holds: 1 added, 0 not,
 * negative on error. In the 1998 order a guard found false joins the potential
 * transitions, as the 1998 search's find_transition and find_backlink_transition did
 * (run-time/discrete.c). */
static int push_entry_guarded(ms_world *w, uint32_t slot, int tr_index, const hy_entry *known) {
  const hy_trans *tr = trans_of(w, slot, tr_index);
  for (int j = 0; j < tr->nsync; j++) {
    const hy_sync *sy = &tr->sync[j];
    if ((sy->kind == HY_SYNC_LINK && !link_var(w, slot, sy->var).gen) ||
        (sy->kind == HY_SYNC_SET && sy->rule == MS_SYNC_ONE &&
         !set_live(w, set_var(w, slot, sy->var)))) {
      if (dep98(w, slot, true) != MS_OK) return w->status;
      return 0;
    }
  }
  if (hy_grow((void **)&w->P, &w->capP, w->nP + 1, sizeof *w->P))
    return hy_fail(w, MS_ERR_NOMEM, "out of memory");
  size_t idx = w->nP++;
  hy_entry *e = &w->P[idx];
  for (int j = 0; j < tr->ntemps; j++) e->temps[j] = MS_NIL;
  for (int j = 0; j < tr->nsync; j++) e->one[j] = MS_NIL;
  e->slot = slot;
  e->tr = tr_index;
  w->pmark[slot] = w->pstamp;
  w->pindex[slot] = (int32_t)idx;
  if (known) { /* its guard held, binding these temporaries */
    for (int j = 0; j < tr->ntemps; j++) e->temps[j] = known->temps[j];
  } else if (tr->guard) {
    int r = eval_guard(w, slot, tr_index, e, w->visiting98 ? &w->visit_foreign98 : NULL);
    if (r < 0) return r;
    if (r == 0) {
      pop_entries(w, idx);
      if (w->in_sweep98 &&
          (pot98(w, slot, tr_index) != MS_OK || dep98(w, slot, false) != MS_OK))
        return w->status;
      return 0;
    }
  }
  if (dep98(w, slot, true) != MS_OK) return w->status;
  return 1;
}

static int push_entry(ms_world *w, uint32_t slot, int tr_index) {
  return push_entry_guarded(w, slot, tr_index, NULL);
}

/* The order in which a mode's edges are tried: declaration order, or in the 1998
 * order the reverse (the 1998 compiler listed a mode's outgoing transitions so,
 * compute_outgoing_transitions in compiler/generate.c, and the run-time tried them in
 * that list's order). */
static int mode_edge(const ms_world *w, const hy_mode *md, int k) {
  return w->def.sweep == MS_SWEEP_RESTART ? md->trans[md->ntrans - 1 - k] : md->trans[k];
}

/* Does referencing component x, as it stands in P, take an edge that points at z's
 * event (bound to z, for a `one` item)? */
static bool covers(const ms_world *w, uint32_t x, uint32_t z, int event) {
  if (!in_P(w, x)) return false;
  const hy_entry *e = &w->P[w->pindex[x]];
  ms_cid zc = hy_cid_of(w, z);
  for (int32_t r = w->ref_head[z]; r >= 0; r = w->refs[r].next) {
    const hy_ref *ref = &w->refs[r];
    if (ref->xslot != x || !ref_live(w, ref) || ref->tr != e->tr || ref_event(w, ref) != event)
      continue;
    const hy_sync *sy = &trans_of(w, x, ref->tr)->sync[ref->item];
    if (sy->kind == HY_SYNC_SET && sy->rule == MS_SYNC_ONE && !ms_cid_eq(e->one[ref->item], zc))
      continue;
    return true;
  }
  return false;
}

/* z's own event needs every component that references it (in any of its modes) to
 * take, at the same time, an edge pointing at it (language.tex, Synchronization rules;
 * the 1998 run-time's back-links). Returns the first referencing component not yet
 * doing so (*x_out), or 0 when all do; *any_ref says whether there is any. */
static bool uncovered_referencer(const ms_world *w, uint32_t z, int event, bool *any_ref,
                                 uint32_t *x_out) {
  *any_ref = false;
  if (z >= w->ref_head_cap) return false;
  for (int32_t r = w->ref_head[z]; r >= 0; r = w->refs[r].next) {
    const hy_ref *ref = &w->refs[r];
    if (!ref_live(w, ref) || ref_event(w, ref) != event || ref->xslot == z) continue;
    *any_ref = true;
    if (!covers(w, ref->xslot, z, event)) {
      *x_out = ref->xslot;
      return true;
    }
  }
  return false;
}

/* z must take an edge labelled `event`: 0 satisfied, 1 requirement, -1 conflict. */
static int need_label(ms_world *w, uint32_t z, int event, req *r) {
  if (in_P(w, z)) return entry_has_label(w, z, event) ? 0 : -1;
  *r = (req){REQ_ADD, z, event, 0, 0};
  return 1;
}

/* Advances the cursor over satisfied requirements: 0 all satisfied, 1 a requirement
 * (cursor on it), -1 a conflict. */
static int next_requirement(ms_world *w, cursor *c, req *r) {
  while (c->e < w->nP) {
    const hy_entry *E = &w->P[c->e];
    const uint32_t x = E->slot;
    const hy_trans *tr = trans_of(w, x, E->tr);
    if (c->stage == 0) {
      for (; c->item < tr->nsync; c->item++, c->m = 0) {
        const hy_sync *sy = &tr->sync[c->item];
        if (sy->kind == HY_SYNC_LINK) {
          ms_cid z = link_var(w, x, sy->var);
          if (!z.gen) return -1;
          int k = need_label(w, z.index, sy->event, r);
          if (k) return k;
        } else if (sy->rule == MS_SYNC_ALL) {
          const hy_set *s = set_var(w, x, sy->var);
          for (; c->m < s->n; c->m++) {
            if (!hy_comp_of(w, s->v[c->m])) continue;
            int k = need_label(w, s->v[c->m].index, sy->event, r);
            if (k) return k;
          }
        } else {
          if (!set_live(w, set_var(w, x, sy->var))) return -1;
          ms_cid ch = E->one[c->item];
          if (!ch.gen) {
            *r = (req){REQ_ONE, 0, sy->event, c->e, c->item};
            return 1;
          }
          int k = need_label(w, ch.index, sy->event, r);
          if (k) return k;
        }
      }
      c->stage = 1;
      c->item = 0;
    }
    ms_cid xc = hy_cid_of(w, x);
    for (; c->item < tr->nevents; c->item++) {
      int e = tr->events[c->item];
      for (size_t i = 0; i < w->nties; i++) {
        const hy_tie *t = &w->ties[i];
        ms_cid other;
        int oe;
        if (ms_cid_eq(t->a, xc) && t->ea == e) {
          other = t->b;
          oe = t->eb;
        } else if (ms_cid_eq(t->b, xc) && t->eb == e) {
          other = t->a;
          oe = t->ea;
        } else {
          continue;
        }
        if (!hy_comp_of(w, other)) return -1;
        int k = need_label(w, other.index, oe, r);
        if (k) return k;
      }
      bool any_ref;
      uint32_t xr = 0;
      if (uncovered_referencer(w, x, e, &any_ref, &xr)) {
        *r = (req){REQ_REF, x, e, xr, 0}; /* entry: the referencing component's slot */
        return 1;
      }
      if (!any_ref && w->comps[x].type->events[e].kind == MS_EVENT_OPEN) return -1;
    }
    c->e++;
    c->stage = 0;
    c->item = 0;
    c->m = 0;
  }
  return 0;
}

/* Tries the next alternative of choice point cp: 1 applied, 0 exhausted, <0 error. */
static int next_alternative(ms_world *w, choice *cp) {
  const req *r = &cp->r;
  if (++w->search_nodes > w->def.search_limit) return too_big(w, w->P[0].slot);
  cp->set_entry = -1;
  if (r->kind == REQ_ADD) {
    if (dep98(w, r->z, true) != MS_OK) return w->status;
    const hy_comp *p = &w->comps[r->z];
    const hy_mode *md = &p->type->modes[p->mode];
    while (cp->alt < md->ntrans) {
      int tr = mode_edge(w, md, cp->alt++);
      if (!has_label(&p->type->trans[tr], r->event)) continue;
      int k = push_entry(w, r->z, tr);
      if (k > 0) cp->pushed = true;
      if (k) return k;
    }
    return 0;
  }
  if (r->kind == REQ_ONE) {
    hy_entry *E = &w->P[r->entry];
    const hy_sync *sy = &trans_of(w, E->slot, E->tr)->sync[r->item];
    const hy_set *s = set_var(w, E->slot, sy->var);
    while ((uint32_t)cp->alt < s->n) {
      ms_cid m = s->v[(cp->start + (uint32_t)cp->alt++) % s->n];
      if (!hy_comp_of(w, m) || m.index == E->slot) continue;
      if (in_P(w, m.index) && !entry_has_label(w, m.index, sy->event)) {
        cp->cond = true;
        continue;
      }
      cp->tried++;
      E->one[r->item] = m;
      cp->set_entry = (int32_t)r->entry;
      cp->set_item = r->item;
      return 1;
    }
    return 0;
  }
  /* REQ_REF: referencing component r->entry must take an edge, from its current mode,
   * that points at z's event. */
  ms_cid zc = hy_cid_of(w, r->z);
  const uint32_t x = r->entry;
  if (dep98(w, x, true) != MS_OK || dep98(w, r->z, true) != MS_OK) return w->status;
  const hy_comp *px = &w->comps[x];
  int idx = 0;
  for (int32_t q = w->ref_head[r->z]; q >= 0; q = w->refs[q].next) {
    const hy_ref *ref = &w->refs[q];
    if (ref->xslot != x || !ref_live(w, ref) || ref_event(w, ref) != r->event) continue;
    const hy_trans *tr = trans_of(w, x, ref->tr);
    if (tr->from != px->mode && tr->from != MS_MODE_ANY) continue;
    if (idx++ < cp->alt) continue;
    cp->alt++;
    const hy_sync *sy = &tr->sync[ref->item];
    bool one = sy->kind == HY_SYNC_SET && sy->rule == MS_SYNC_ONE;
    if (in_P(w, x)) {
      hy_entry *E = &w->P[w->pindex[x]];
      if (E->tr != ref->tr || !one || E->one[ref->item].gen) continue;
      E->one[ref->item] = zc;
      cp->set_entry = w->pindex[x];
      cp->set_item = ref->item;
      return 1;
    }
    int k = push_entry(w, x, ref->tr);
    if (k < 0) return k;
    if (k == 0) continue;
    if (one) w->P[w->nP - 1].one[ref->item] = zc;
    return 1;
  }
  return 0;
}

static void undo_to(ms_world *w, choice *cp) {
  pop_entries(w, cp->nP);
  if (cp->set_entry >= 0 && (size_t)cp->set_entry < w->nP)
    w->P[cp->set_entry].one[cp->set_item] = MS_NIL;
  cp->set_entry = -1;
}

/* An edge with only its own labels cannot start a collective transition when one of
 * its labels needs a partner (a referencing edge, which has a synchronisation item
 * and so starts the search itself when the sweep reaches it) or is open with no
 * possible partner. Skipping it changes nothing taken, and saves a search per member
 * of every synchronised set at every step. Event ties are not references: an edge
 * whose labels are tied still starts its own search. */
static bool passive_follows(const ms_world *w, uint32_t slot, const hy_trans *tr) {
  for (int i = 0; i < tr->nevents; i++) {
    int e = tr->events[i];
    bool any_ref;
    uint32_t x;
    uncovered_referencer(w, slot, e, &any_ref, &x);
    if (any_ref) return true;
    if (w->comps[slot].type->events[e].kind == MS_EVENT_OPEN) return true;
  }
  return false;
}

/* Does the requirement made at cursor c hold whatever the later choices are? Items
 * through a link or over an `all` set, and event ties, name their component from the
 * state alone; a `one` item names the member its own choice picked. */
static bool unconditional(const ms_world *w, const cursor *c) {
  if (c->stage != 0) return true; /* an event tie */
  const hy_entry *E = &w->P[c->e];
  const hy_sync *sy = &trans_of(w, E->slot, E->tr)->sync[c->item];
  return sy->kind == HY_SYNC_LINK || sy->rule == MS_SYNC_ALL;
}

/* Builds a collective transition starting with (slot, tr): 1 found (in w->P), 0 none.
 * known: NULL, or the entry with which the caller found its guard true (it is not
 * evaluated again; its temporaries are taken). */
static int find_collective(ms_world *w, search *S, uint32_t slot, int tr,
                           const hy_entry *known) {
  if (++w->pstamp == 0) {
    memset(w->pmark, 0, w->pmark_cap * sizeof *w->pmark);
    w->pstamp = 1;
  }
  w->nP = 0;
  w->search_nodes = 0;
  /* The search skips destroyed members (set_live, the loops over members): purging
   * every set after each exit would cost the world's size per exit. A random `one`
   * draws its start among the members, dead ones included, so it needs them gone. */
  if (w->def.choice == MS_CHOICE_RANDOM) hy_sets_fresh(w);
  /* lone edges (no labels, no items) never come here: hy_discrete_phase takes them */
  if (w->refs_dirty && build_refs(w) != MS_OK) return w->status;
  int k = push_entry_guarded(w, slot, tr, known);
  if (k <= 0) return k;
  S->n = 0;
  cursor c = {0, 0, 0, 0};
  for (;;) {
    req r;
    int rc = next_requirement(w, &c, &r);
    if (rc == 0) return 1;
    if (rc == 1) {
      if (hy_grow((void **)&S->stack, &S->cap, S->n + 1, sizeof *S->stack))
        return hy_fail(w, MS_ERR_NOMEM, "out of memory");
      choice *cp = &S->stack[S->n++];
      *cp = (choice){c, w->nP, 0, r, -1, 0, 0, false, false, 0, 0};
      if (r.kind == REQ_ONE && w->def.choice == MS_CHOICE_RANDOM) {
        const hy_entry *E = &w->P[r.entry];
        const hy_sync *sy = &trans_of(w, E->slot, E->tr)->sync[r.item];
        uint32_t n = set_var(w, E->slot, sy->var)->n;
        cp->start = n ? (uint32_t)(ms_rng_next(&w->rng) % n) : 0;
      }
    }
    /* Try the next alternative of the newest choice point, backtracking as needed. */
    for (;;) {
      if (S->n == 0) return 0;
      choice *cp = &S->stack[S->n - 1];
      undo_to(w, cp);
      c = cp->c;
      int a = next_alternative(w, cp);
      if (a < 0) return a;
      if (a > 0) break;
      S->n--;
      /* Backjump: a component that must take an edge labelled e but has none that
       * passes its structure and guard fails the requirement whatever was chosen after
       * the entry making it joined P (entries are never changed by later choices, and
       * no later choice can put that component in P with such an edge). Retrying those
       * choices would only repeat the failure: with n members of an `all` set having
       * two edges each and one member without any, 2^n times. The same holds for a
       * `one` item none of whose members has a usable edge (each such member's
       * requirement is the direct child of the choice that picked it). */
      bool dead = false;
      size_t made_by = 0;
      if (cp->r.kind == REQ_ADD && !cp->pushed) {
        if (unconditional(w, &cp->c)) {
          dead = true;
          made_by = cp->c.e;
        } else if (S->n > 0) {
          choice *up = &S->stack[S->n - 1];
          if (up->r.kind == REQ_ONE && up->r.entry == cp->c.e && up->r.item == cp->c.item)
            up->dead++;
        }
      } else if (cp->r.kind == REQ_ONE && !cp->cond && cp->dead == cp->tried) {
        dead = true;
        made_by = cp->r.entry;
      }
      if (dead)
        while (S->n > 0 && S->stack[S->n - 1].nP > made_by) undo_to(w, &S->stack[--S->n]);
    }
  }
}

/* ---------------------------------------------------------------- taking -- */

static ms_status zeno_record(ms_world *w, uint32_t slot) {
  hy_comp *p = &w->comps[slot];
  const uint32_t K = (uint32_t)w->def.zeno_count;
  double *ring = w->zeno_times + (size_t)slot * K;
  ring[p->zeno_pos] = w->t;
  p->zeno_pos = (p->zeno_pos + 1) % K;
  if (p->zeno_n < K) p->zeno_n++;
  if (p->zeno_n < K) return MS_OK;
  double oldest = ring[p->zeno_pos];
  double span = w->t - oldest;
  /* Transitions accumulating in time: many within an interval far shorter than the
   * step, but not all at one instant (that is the per-instant limit's business). */
  if (span > 0.0 && span < w->def.zeno_window) {
    char lab[96];
    return hy_fail(w, MS_ERR_ZENO,
                   "Zeno behaviour: %s took %u transitions within %.3g s (last %s -> %s), "
                   "ending at t=%.17g; the transitions accumulate in time",
                   hy_comp_label(w, slot, lab, sizeof lab), K, span,
                   ms_type_mode_name(p->type, w->recent[(w->nrecent + 7) % 8].from),
                   ms_type_mode_name(p->type, w->recent[(w->nrecent + 7) % 8].to), w->t);
  }
  return MS_OK;
}

static ms_status instant_limit(ms_world *w) {
  char msg[MS_ERROR_MESSAGE_SIZE / 2];
  size_t n = 0;
  msg[0] = '\0';
  unsigned k = w->nrecent < 8 ? w->nrecent : 8;
  for (unsigned i = 0; i < k; i++) {
    const hy_recent *r = &w->recent[(w->nrecent - k + i) % 8];
    char lab[96];
    if (!w->comps[r->slot].type) continue;
    n += (size_t)snprintf(msg + n, n < sizeof msg ? sizeof msg - n : 0, "%s%s %s -> %s",
                          i ? ", " : "", hy_comp_label(w, r->slot, lab, sizeof lab),
                          ms_type_mode_name(w->comps[r->slot].type, r->from),
                          ms_type_mode_name(w->comps[r->slot].type, r->to));
    if (n >= sizeof msg) break;
  }
  if (w->instant_over) {
    char lab[96];
    return hy_fail(w, MS_ERR_ZENO,
                   "Zeno behaviour: %s took more than %d transitions at t=%.17g without time "
                   "passing; the last: %s",
                   hy_comp_label(w, w->instant_over, lab, sizeof lab),
                   w->def.max_transitions_per_instant, w->t, msg);
  }
  return hy_fail(w, MS_ERR_ZENO,
                 "Zeno behaviour: more than %ld transitions (%d per component live) at "
                 "t=%.17g without time passing; the last: %s",
                 w->instant_count, w->def.max_transitions_per_instant, w->t, msg);
}

/* The limit at one instant is per component: a loop at one instant is some component
 * transitioning again and again (SHIFT's tank_monit), while one collective transition
 * of a thousand components, or a thousand components each switching once, is not.
 * A cascade of creations, each new component transitioning once, is caught by the
 * total: max_transitions_per_instant per component, counting the most components live
 * at once in the phase (not those live at its end: 100 000 components each taking two
 * edges into `exit` are no Zeno; a chain exiting and creating its successor is). */
static ms_status count_instant(ms_world *w, uint32_t slot) {
  hy_comp *p = &w->comps[slot];
  if (p->instant_n++ == 0 && hy_list_push(&w->instant_touched, slot))
    return hy_fail(w, MS_ERR_NOMEM, "out of memory");
  if (p->instant_n > w->def.max_transitions_per_instant && !w->instant_over)
    w->instant_over = slot;
  return MS_OK;
}

static bool over_instant_limit(ms_world *w) {
  if (w->nlive > w->instant_live) w->instant_live = w->nlive;
  return w->instant_over ||
         (double)w->instant_count >
             (double)w->def.max_transitions_per_instant * (double)(w->instant_live + 1);
}

static void claim_created(ms_world *w, uint32_t creator, uint64_t mark);
static ms_status note_writes98(ms_world *w);
static ms_status note_members98(ms_world *w);

ms_status hy_run_setup(ms_world *w, uint32_t slot) {
  size_t base = w->created.n;
  if (hy_list_push(&w->created, slot)) return hy_fail(w, MS_ERR_NOMEM, "out of memory");
  /* Setups run in creation order; components created by a setup join the queue. The
   * queue is read level by level: [level_end, created.n) at the start of a level are
   * the components the previous level's setups created. */
  size_t level_end = base + 1;
  long depth = 0;
  for (size_t i = base; i < w->created.n; i++) {
    if (i == level_end) {
      level_end = w->created.n;
      if (++depth > HY_MAX_SETUP_DEPTH) {
        char lab[96];
        return hy_fail(w, MS_ERR_LIMIT,
                       "setups create components more than %d deep from one creation at "
                       "t=%.17g (the last created: %s): a setup creating its own type "
                       "without end?",
                       HY_MAX_SETUP_DEPTH, w->t,
                       hy_comp_label(w, w->created.v[i], lab, sizeof lab));
      }
    }
    uint32_t s = w->created.v[i];
    hy_comp *p = &w->comps[s];
    if (!p->alive || !p->pending_setup) continue;
    p->pending_setup = false;
    if (!p->type->setup) continue;
    hy_entry scratch;
    memset(&scratch, 0, sizeof scratch);
    scratch.slot = s;
    ms_eval ev;
    hy_eval_init(&ev, w, HY_PH_ACTION, NULL);
    ev.self = s;
    ev.entry = &scratch;
    const uint64_t mark = w->next_seq;
    int r = p->type->setup(&ev, p->type->setup_user);
    claim_created(w, s, mark); /* what the setup created came before it in 1998 */
    if (w->status != MS_OK) return w->status;
    if (r < 0) {
      char lab[96];
      return hy_fail(w, MS_ERR_CALLBACK, "setup of %s failed at t=%.17g",
                     hy_comp_label(w, s, lab, sizeof lab), w->t);
    }
    if (note_writes98(w) != MS_OK || hy_apply_writes(w) != MS_OK) return w->status;
  }
  w->created.n = base;
  return MS_OK;
}

/* What the transition hooks are told about entry e (from: its mode before). */
static void fill_info(const ms_world *w, const hy_entry *e, int from,
                      ms_transition_info *info) {
  const hy_comp *p = &w->comps[e->slot];
  info->component = hy_cid_of(w, e->slot);
  info->type = p->type;
  info->serial = p->serial;
  info->transition = e->tr;
  info->from_mode = from;
  info->to_mode = p->type->trans[e->tr].to;
}

static ms_status take_collective(ms_world *w) {
  const size_t n = w->nP;
  ms_transition_info info;
  memset(&info, 0, sizeof info);
  info.t = w->t;
  info.collective_size = (int)n;
  for (size_t i = 0; i < n; i++) {
    const hy_entry *e = &w->P[i];
    const hy_trans *tr = trans_of(w, e->slot, e->tr);
    for (int j = 0; j < tr->nsync; j++)
      if (tr->sync[j].kind == HY_SYNC_SET && tr->sync[j].temp >= 0)
        w->P[i].temps[tr->sync[j].temp] = e->one[j];
    if (w->has_hooks && w->hooks.before_transition) {
      fill_info(w, e, w->comps[e->slot].mode, &info);
      if (w->hooks.before_transition(w, &info, w->hooks.user) < 0)
        return hy_fail(w, MS_ERR_CALLBACK, "before_transition hook stopped the run at t=%.17g",
                       w->t);
    }
  }
  size_t base = w->created.n;
  for (size_t i = 0; i < n; i++) {
    hy_entry *e = &w->P[i];
    const hy_trans *tr = trans_of(w, e->slot, e->tr);
    if (!tr->action) continue;
    ms_eval ev;
    hy_eval_init(&ev, w, HY_PH_ACTION, NULL);
    ev.self = e->slot;
    ev.entry = e;
    int r = tr->action(&ev, tr->action_user);
    if (w->status != MS_OK) return w->status;
    if (r < 0) {
      char lab[96];
      return hy_fail(w, MS_ERR_CALLBACK, "action of %s -> %s of %s failed at t=%.17g",
                     ms_type_mode_name(w->comps[e->slot].type, tr->from),
                     ms_type_mode_name(w->comps[e->slot].type, tr->to),
                     hy_comp_label(w, e->slot, lab, sizeof lab), w->t);
    }
  }
  if (note_writes98(w) != MS_OK || note_members98(w) != MS_OK) return w->status;
  /* Resets have no effect on variables defined algebraically in the *final* mode of
   * the transition (language.tex, Resets): the writes are applied in the target modes. */
  for (size_t i = 0; i < n; i++) {
    hy_entry *e = &w->P[i];
    hy_comp *p = &w->comps[e->slot];
    int to = p->type->trans[e->tr].to;
    e->from = p->mode;
    if (to != MS_MODE_EXIT) p->mode = to;
  }
  if (hy_apply_writes(w) != MS_OK) return w->status;
  bool destroyed = false;
  for (size_t i = 0; i < n; i++) {
    const hy_entry *e = &w->P[i];
    hy_comp *p = &w->comps[e->slot];
    const hy_trans *tr = &p->type->trans[e->tr];
    int from = e->from;
    w->recent[w->nrecent++ % 8] = (hy_recent){e->slot, from, tr->to};
    if (count_instant(w, e->slot) != MS_OK) return w->status;
    if (w->trace) hy_trace_transition(w, e, from, tr->to);
    if (tr->to == MS_MODE_EXIT) {
      hy_comp_destroy(w, e->slot);
      destroyed = true;
      w->order98_dead = true;
    } else if (tr->to != from) {
      if (p->act >= 0) {
        const hy_mode *md = &p->type->modes[p->mode];
        w->active[p->act].fn = md->flow;
        w->active[p->act].user = md->flow_user;
      }
      if (p->type->has_indicator) w->inds_dirty = true;
    }
    if (w->has_hooks && w->hooks.after_transition) {
      fill_info(w, e, from, &info);
      if (w->hooks.after_transition(w, &info, w->hooks.user) < 0)
        return hy_fail(w, MS_ERR_CALLBACK, "after_transition hook stopped the run at t=%.17g",
                       w->t);
    }
    if (tr->to != MS_MODE_EXIT && zeno_record(w, e->slot) != MS_OK) return w->status;
  }
  w->ntransitions += (long)n;
  w->ncollective++;
  w->instant_count += (long)n;
  /* Destroyed members leave the sets before anything reads them (hy_sets_fresh), not
   * after every transition: a set of N with exits every step would cost N each. Hooks
   * see the world as it is. */
  if (destroyed && w->has_hooks && w->hooks.after_transition) hy_purge_sets(w);
  /* Setups of the components this transition created, in creation order (each
   * hy_run_setup leaves the list as it found it). */
  for (size_t i = base; i < w->created.n; i++)
    if (hy_run_setup(w, w->created.v[i]) != MS_OK) return w->status;
  w->created.n = base;
  hy_bump_stamp(w);
  return MS_OK;
}

static ms_status ensure_marks(ms_world *w) {
  size_t old = w->pmark_cap;
  if (w->ncomps + 1 <= old) return MS_OK;
  size_t cap = old;
  if (hy_grow((void **)&w->pmark, &cap, w->ncomps + 1, sizeof *w->pmark))
    return hy_fail(w, MS_ERR_NOMEM, "out of memory");
  cap = old;
  if (hy_grow((void **)&w->pindex, &cap, w->ncomps + 1, sizeof *w->pindex))
    return hy_fail(w, MS_ERR_NOMEM, "out of memory");
  w->pmark_cap = cap;
  return MS_OK;
}

/* Which edges of the component's mode cannot start a search (passive_follows), cached
 * until the reference index or the mode changes. */
static uint32_t skip_mask(ms_world *w, uint32_t slot) {
  hy_comp *p = &w->comps[slot];
  if (p->skip_epoch == w->refs_epoch && p->skip_mode == p->mode) return p->skip_mask;
  const hy_mode *md = &p->type->modes[p->mode];
  uint32_t mask = 0;
  for (int k = 0; k < md->ntrans && k < 32; k++) {
    const hy_trans *tr = &p->type->trans[md->trans[k]];
    if (tr->nsync == 0 && tr->nevents > 0 && passive_follows(w, slot, tr)) mask |= 1u << k;
  }
  p->skip_epoch = w->refs_epoch;
  p->skip_mode = p->mode;
  p->skip_mask = mask;
  return mask;
}

/* Guard of an edge with no labels and no synchronisation items, evaluated without
 * building a collective transition: 1 true, 0 false, negative error. */
static int lone_guard(ms_world *w, uint32_t slot, int tr_index, hy_entry *scratch,
                      bool *foreign) {
  const hy_trans *tr = trans_of(w, slot, tr_index);
  for (int j = 0; j < tr->ntemps; j++) scratch->temps[j] = MS_NIL;
  scratch->slot = slot;
  scratch->tr = tr_index;
  if (!tr->guard) return 1;
  return eval_guard(w, slot, tr_index, scratch, foreign);
}

/* ------------------------------------------------------- the 1998 order -- */

uint64_t ms_create_scope_begin(const ms_eval *ev) { return ev->w->next_seq; }

/* Components created since mark (the tail of `order`, in creation order) without a
 * creator get c: the innermost scope ends first, so nested creations keep theirs. */
static void claim_created(ms_world *w, uint32_t creator, uint64_t mark) {
  for (size_t i = w->order.n; i-- > 0;) {
    hy_comp *p = &w->comps[w->order.v[i]];
    if (p->seq < mark) break;
    if (!p->creator98 && w->order.v[i] != creator) p->creator98 = creator;
  }
}

void ms_create_scope_end(ms_eval *ev, ms_cid c, uint64_t mark) {
  ms_world *w = ev->w;
  if (hy_comp_of(w, c)) claim_created(w, c.index, mark);
}

/* Puts the components created since the last call into order98 where the 1998
 * run-time's live list had them: a component was linked in at the end of its own
 * creation, after its initial values and its setup had created (and linked) theirs
 * (the create functions shic emits, compiler/generate.c), so the list is the
 * post-order of the creation tree, roots in creation order. */
static ms_status settle98(ms_world *w) {
  if (w->link98_seq == w->next_seq) return MS_OK;
  size_t j = w->order.n;
  while (j > 0 && w->comps[w->order.v[j - 1]].seq >= w->link98_seq) j--;
  const size_t n = w->order.n - j;
  /* per position k: first child, next sibling, last child (UINT32_MAX: none) */
  if (hy_grow((void **)&w->link98_scratch, &w->link98_cap, 3 * n + 1, sizeof(uint32_t)))
    return hy_fail(w, MS_ERR_NOMEM, "out of memory");
  uint32_t *first = w->link98_scratch, *next = first + n, *last = next + n;
  for (size_t k = 0; k < n; k++) first[k] = next[k] = last[k] = UINT32_MAX;
  /* Positions of the new components by slot: pindex is free between searches. */
  if (ensure_marks(w) != MS_OK) return w->status;
  for (size_t k = 0; k < n; k++) w->pindex[w->order.v[j + k]] = (int32_t)k;
  for (size_t k = 0; k < n; k++) {
    const hy_comp *p = &w->comps[w->order.v[j + k]];
    const uint32_t c = p->creator98;
    if (!c || !w->comps[c].alive || w->comps[c].seq < w->link98_seq) continue;
    const uint32_t pk = (uint32_t)w->pindex[c];
    if (last[pk] == UINT32_MAX)
      first[pk] = (uint32_t)k;
    else
      next[last[pk]] = (uint32_t)k;
    last[pk] = (uint32_t)k;
  }
  /* Post-order without recursion: `last` becomes the cursor over each node's children. */
  for (size_t r = 0; r < n; r++) {
    const hy_comp *p = &w->comps[w->order.v[j + r]];
    const uint32_t c = p->creator98;
    if (c && w->comps[c].alive && w->comps[c].seq >= w->link98_seq) continue; /* not a root */
    uint32_t k = (uint32_t)r;
    last[k] = first[k];
    for (;;) {
      if (last[k] != UINT32_MAX) { /* descend into the next child */
        uint32_t ch = last[k];
        last[k] = next[ch];
        last[ch] = first[ch];
        next[ch] = k; /* the way back up */
        k = ch;
        continue;
      }
      w->comps[w->order.v[j + k]].pos98 = (uint32_t)w->order98.n;
      if (hy_list_push(&w->order98, w->order.v[j + k]))
        return hy_fail(w, MS_ERR_NOMEM, "out of memory");
      if (k == (uint32_t)r) break;
      k = next[k];
    }
  }
  w->link98_seq = w->next_seq;
  return MS_OK;
}

/* Drops destroyed components from order98 before their slots are recycled. */
static void prune98(ms_world *w) {
  if (!w->order98_dead) return;
  size_t n = 0;
  for (size_t i = 0; i < w->order98.n; i++)
    if (w->comps[w->order98.v[i]].alive) {
      w->comps[w->order98.v[i]].pos98 = (uint32_t)n;
      w->order98.v[n++] = w->order98.v[i];
    }
  w->order98.n = n;
  w->order98_dead = false;
}

/* Takes the collective transition in P and applies the per-instant limit: 0 taken,
 * negative on error. */
static int take98(ms_world *w) {
  if (take_collective(w) != MS_OK) return w->status;
  if (over_instant_limit(w)) return instant_limit(w);
  return 0;
}

/* Tries (slot, tr), whose guard held with the temporaries of `known`, as the 1998
 * attempt_transition: a lone edge is taken as it is; any other starts a search.
 * 1 taken, 0 not, negative on error. */
static int attempt98(ms_world *w, search *S, uint32_t slot, int tr_index,
                     const hy_entry *known) {
  const hy_trans *tr = trans_of(w, slot, tr_index);
  int found;
  if (tr->nsync == 0 && tr->nevents == 0) {
    if (++w->pstamp == 0) w->pstamp = 1;
    if (hy_grow((void **)&w->P, &w->capP, 1, sizeof *w->P))
      return hy_fail(w, MS_ERR_NOMEM, "out of memory");
    w->P[0] = *known;
    w->nP = 1;
    found = 1;
  } else {
    found = find_collective(w, S, slot, tr_index, known);
  }
  if (found <= 0 || w->status != MS_OK)
    return found < 0 ? found : w->status != MS_OK ? w->status : 0;
  int r = take98(w);
  return r < 0 ? r : 1;
}

/* One component's turn in the 1998 sweep (check_live_components in run-time/
 * discrete.c): its mode's edges in the 1998 order; a guard found false is a potential
 * transition; the first edge that can be taken is. What the visit found (its potential
 * transitions, whose state it read) is kept, so that the sweep need not repeat it
 * while that state stays. 1 taken, 0 not, <0 error. */
static int visit98(ms_world *w, search *S, uint32_t slot) {
  hy_comp *p = &w->comps[slot];
  if (!p->alive || p->pending_setup) return 0;
  if (ensure_marks(w) != MS_OK) return w->status; /* creations may have added slots */
  if (p->type->nevents && w->refs_dirty && build_refs(w) != MS_OK) return w->status;
  p->visit98 = ++w->visit98_count;
  p->rec_off = (uint32_t)w->nrec98;
  w->visiting98 = slot;
  w->visit_foreign98 = false;
  const hy_mode *md = &p->type->modes[p->mode];
  int r = 0;
  for (int k = 0; k < md->ntrans && !r; k++) {
    const int tr = mode_edge(w, md, k);
    hy_entry scratch;
    int g = lone_guard(w, slot, tr, &scratch, &w->visit_foreign98);
    if (g < 0) {
      r = g;
    } else if (g == 0) {
      if (pot98(w, slot, tr) != MS_OK) r = w->status;
    } else {
      r = attempt98(w, S, slot, tr, &scratch);
    }
  }
  w->visiting98 = 0;
  p = &w->comps[slot];
  p->rec_n = (uint32_t)w->nrec98 - p->rec_off;
  if (r == 0 && w->visit_foreign98 && hy_list_push(&w->foreign98, slot))
    return hy_fail(w, MS_ERR_NOMEM, "out of memory");
  return r;
}

static bool heap98_less(const ms_world *w, uint32_t a, uint32_t b) {
  return w->comps[a].pos98 < w->comps[b].pos98;
}

/* The sweep visits slot again (it was visited before in this sweep; those not yet
 * reached will be anyway). The heap pops the newest position first. */
static ms_status touch98(ms_world *w, uint32_t slot) {
  hy_comp *p = &w->comps[slot];
  if (!w->sweeping98 || !p->alive || !p->visit98 || p->inheap98 || (long)p->pos98 <= w->next98)
    return MS_OK;
  if (hy_grow((void **)&w->heap98, &w->capheap98, w->nheap98 + 1, sizeof *w->heap98))
    return hy_fail(w, MS_ERR_NOMEM, "out of memory");
  size_t i = w->nheap98++;
  while (i > 0 && heap98_less(w, w->heap98[(i - 1) / 2], slot)) {
    w->heap98[i] = w->heap98[(i - 1) / 2];
    i = (i - 1) / 2;
  }
  w->heap98[i] = slot;
  p->inheap98 = true;
  return MS_OK;
}

static uint32_t heap98_pop(ms_world *w) {
  uint32_t top = w->heap98[0], last = w->heap98[--w->nheap98];
  size_t i = 0, n = w->nheap98;
  for (;;) {
    size_t c = 2 * i + 1;
    if (c >= n) break;
    if (c + 1 < n && heap98_less(w, w->heap98[c], w->heap98[c + 1])) c++;
    if (!heap98_less(w, last, w->heap98[c])) break;
    w->heap98[i] = w->heap98[c];
    i = c;
  }
  if (n) w->heap98[i] = last;
  w->comps[top].inheap98 = false;
  return top;
}

/* y changed: the visits that read its state are repeated (strong_only: only those
 * that read more than a false guard of it). */
static ms_status touch_deps98(ms_world *w, uint32_t y, bool strong_only) {
  hy_comp *p = &w->comps[y];
  if (!w->sweeping98 || p->dep_stamp != w->sweep98_stamp) return MS_OK;
  for (int k = strong_only ? 1 : 0; k < 2; k++) {
    for (int32_t d = p->dep_head[k]; d >= 0; d = w->dep98[d].next) {
      const hy_dep98 *e = &w->dep98[d];
      if (w->comps[e->x].visit98 == e->visit && touch98(w, e->x) != MS_OK) return w->status;
    }
    p->dep_head[k] = -1; /* the visits repeated record theirs again */
  }
  return MS_OK;
}

/* Is set variable var of type t read by the structure test of some edge (a `one` item
 * needs a member)? */
static bool set_var_tested(const ms_type *t, int var) {
  for (int k = 0; k < t->ntrans; k++)
    for (int j = 0; j < t->trans[k].nsync; j++)
      if (t->trans[k].sync[j].var == var && t->trans[k].sync[j].rule == MS_SYNC_ONE)
        return true;
  return false;
}

/* The buffered writes about to be applied: whose visits they make stale. */
static ms_status note_writes98(ms_world *w) {
  if (!w->sweeping98) return MS_OK;
  for (size_t i = 0; i < w->nwq; i++) {
    const hy_write *wr = &w->wq[i];
    const hy_comp *p = hy_comp_of(w, wr->c);
    if (!p) continue;
    bool deps = true;
    if (wr->op == HY_W_SET_ADD || wr->op == HY_W_SET_REMOVE) {
      deps = set_var_tested(p->type, wr->var);
      if (hy_comp_of(w, wr->other) && (touch98(w, wr->other.index) != MS_OK ||
                                       touch_deps98(w, wr->other.index, false) != MS_OK))
        return w->status;
    }
    if (touch98(w, wr->c.index) != MS_OK || touch_deps98(w, wr->c.index, !deps) != MS_OK)
      return w->status;
  }
  return MS_OK;
}

/* The members of the collective transition in P change modes (or go). */
static ms_status note_members98(ms_world *w) {
  if (!w->sweeping98) return MS_OK;
  for (size_t i = 0; i < w->nP; i++)
    if (touch98(w, w->P[i].slot) != MS_OK || touch_deps98(w, w->P[i].slot, false) != MS_OK)
      return w->status;
  return MS_OK;
}

/* After a collective transition taken in the sweep: the new components join it (at
 * the head: they are the newest), the visits that read other components' state are
 * repeated; a change of links or ties (the reference index rebuilt) repeats all. */
static ms_status after_take98(ms_world *w) {
  const size_t n0 = w->order98.n;
  if (settle98(w) != MS_OK) return w->status;
  /* Transition hooks may change the world unseen: then every visit is repeated. */
  const bool hooks = w->has_hooks && (w->hooks.before_transition || w->hooks.after_transition);
  if (w->refs_dirty || hooks) {
    if (w->refs_dirty && build_refs(w) != MS_OK) return w->status;
    for (size_t i = 0; i < w->nheap98; i++) w->comps[w->heap98[i]].inheap98 = false;
    w->nheap98 = 0;
    w->foreign98.n = 0;
    w->next98 = (long)w->order98.n - 1;
    return MS_OK;
  }
  for (size_t i = n0; i < w->order98.n; i++) { /* never visited: queued as they are */
    hy_comp *p = &w->comps[w->order98.v[i]];
    p->visit98 = UINT32_MAX;
    if (touch98(w, w->order98.v[i]) != MS_OK) return w->status;
    w->comps[w->order98.v[i]].visit98 = 0;
  }
  for (size_t i = 0; i < w->foreign98.n; i++)
    if (touch98(w, w->foreign98.v[i]) != MS_OK) return w->status;
  w->foreign98.n = 0;
  return MS_OK;
}

/* The 1998 sweep: components newest first (the 1998 run-time put each new component
 * at the head of its live list), starting again from the newest after every
 * collective transition taken, until a sweep takes nothing; the potential
 * transitions are those the last sweep found. Starting again is not repeating: a
 * visit whose outcome depends only on state no transition has changed since would
 * find what it found, so only the visits made stale are repeated (newest first, from
 * a heap), then the sweep goes on where it was. The potential transitions are put
 * together at the end from each component's last visit, newest first, as the last
 * full sweep of 1998 would have found them. */
static ms_status sweep98(ms_world *w, search *S) {
  if (settle98(w) != MS_OK) return w->status;
  if (++w->sweep98_stamp == 0) w->sweep98_stamp = 1;
  w->nrec98 = w->ndep98 = 0;
  w->foreign98.n = 0;
  for (size_t i = 0; i < w->order98.n; i++) {
    hy_comp *p = &w->comps[w->order98.v[i]];
    p->visit98 = 0;
    p->inheap98 = false;
  }
  w->nheap98 = 0;
  w->next98 = (long)w->order98.n - 1;
  w->sweeping98 = true;
  for (;;) {
    uint32_t slot;
    if (w->nheap98)
      slot = heap98_pop(w);
    else if (w->next98 >= 0)
      slot = w->order98.v[w->next98--];
    else
      break;
    int took = visit98(w, S, slot);
    if (took < 0) break;
    if (took && after_take98(w) != MS_OK) break;
  }
  w->sweeping98 = false;
  if (w->status != MS_OK) return w->status;
  hy_pot_clear(w);
  for (size_t i = w->order98.n; i-- > 0;) {
    const hy_comp *p = &w->comps[w->order98.v[i]];
    if (!p->alive || !p->visit98) continue;
    for (uint32_t k = p->rec_off; k < p->rec_off + p->rec_n; k++)
      if (hy_pot_insert(w, w->rec98[k].slot, w->rec98[k].tr) != MS_OK) return w->status;
  }
  w->pot_valid = true;
  return MS_OK;
}

/* The 1998 discrete step (discrete_step in run-time/discrete.c): the potential
 * transitions are tried first, from the last found to the first; the first whose
 * guard holds and that can be taken is taken, and a sweep follows. When none can, the
 * phase ends there (no sweep), and those whose guard held leave the set. The first
 * phase is a sweep. */
static ms_status phase98(ms_world *w, search *S) {
  if (settle98(w) != MS_OK) return w->status;
  if (!w->pot_valid) return sweep98(w, S);
  const size_t n0 = w->npot;
  size_t ntried = 0;
  for (size_t i = n0; i-- > 0;) {
    const hy_pot q = w->pot[i];
    if (q.removed) continue;
    const hy_comp *p = &w->comps[q.slot];
    if (!p->alive || p->gen != q.gen || p->pending_setup) continue;
    const hy_trans *tr = trans_of(w, q.slot, q.tr);
    if (tr->from != p->mode && tr->from != MS_MODE_ANY) continue;
    if (ensure_marks(w) != MS_OK) return w->status;
    if (p->type->nevents && w->refs_dirty && build_refs(w) != MS_OK) return w->status;
    hy_entry scratch;
    int g = lone_guard(w, q.slot, q.tr, &scratch, NULL);
    if (g < 0) return w->status;
    if (g == 0) continue;
    /* tried: marked by its index's top bit until the loop ends */
    if (hy_grow((void **)&w->pot_tried, &w->cappot_tried, ntried + 1, sizeof *w->pot_tried))
      return hy_fail(w, MS_ERR_NOMEM, "out of memory");
    w->pot_tried[ntried++] = i;
    int r = attempt98(w, S, q.slot, q.tr, &scratch);
    if (r < 0) return w->status;
    if (r > 0) return sweep98(w, S);
  }
  for (size_t k = 0; k < ntried; k++) hy_pot_remove(w, w->pot_tried[k]);
  return MS_OK;
}

/* The discrete phase: in the 1998 order (MS_SWEEP_RESTART, phase98), or sweeping in
 * creation order and going on with the next component after each collective transition
 * (MS_SWEEP_CONTINUE, linear anyway), sweeps repeating until one takes nothing. */
ms_status hy_discrete_phase(ms_world *w) {
  if (w->status != MS_OK) return w->status;
  search S = {w, w->sstack, 0, w->sstack_cap};
  w->instant_count = 0;
  w->instant_live = w->nlive; /* the most live at once: those exiting still count */
  hy_bump_stamp(w);
  if (w->def.sweep == MS_SWEEP_RESTART) {
    w->in_sweep98 = true;
    phase98(w, &S);
    w->in_sweep98 = false;
    prune98(w);
    goto out;
  }
  for (;;) {
    bool any = false;
    for (size_t i = 0; i < w->order.n; i++) {
      uint32_t slot = w->order.v[i];
      const hy_comp *p = &w->comps[slot];
      if (!p->alive || p->pending_setup) continue;
      const hy_mode *md = &p->type->modes[p->mode];
      if (ensure_marks(w) != MS_OK) goto out; /* creations may have added slots */
      if (p->type->nevents && w->refs_dirty && build_refs(w) != MS_OK) goto out;
      const uint32_t skip = p->type->nevents ? skip_mask(w, slot) : 0u;
      for (int k = 0; k < md->ntrans; k++) {
        if (k < 32 && (skip & (1u << k))) continue; /* the mask holds the first 32 */
        const hy_trans *tr = &p->type->trans[md->trans[k]];
        int found;
        if (tr->nsync == 0 && tr->nevents == 0) {
          hy_entry scratch;
          found = lone_guard(w, slot, md->trans[k], &scratch, NULL);
          if (found > 0) {
            if (++w->pstamp == 0) w->pstamp = 1;
            w->nP = 0;
            if (hy_grow((void **)&w->P, &w->capP, 1, sizeof *w->P)) {
              hy_fail(w, MS_ERR_NOMEM, "out of memory");
              goto out;
            }
            w->P[0] = scratch;
            w->nP = 1;
          }
        } else {
          found = find_collective(w, &S, slot, md->trans[k], NULL);
        }
        if (found < 0 || w->status != MS_OK) goto out;
        if (!found) continue;
        if (take_collective(w) != MS_OK) goto out;
        any = true;
        if (over_instant_limit(w)) {
          instant_limit(w);
          goto out;
        }
        break; /* this component's mode changed: go on with the next one */
      }
    }
    if (!any) break;
  }
out:
  hy_sets_fresh(w); /* outside the discrete phase, sets hold live members only */
  for (size_t i = 0; i < w->instant_touched.n; i++)
    w->comps[w->instant_touched.v[i]].instant_n = 0;
  w->instant_touched.n = 0;
  w->instant_over = 0;
  w->sstack = S.stack;
  w->sstack_cap = S.cap;
  w->nP = 0;
  return w->status;
}
