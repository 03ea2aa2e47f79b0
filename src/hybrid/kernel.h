/* Private data structures of the hybrid kernel (src/hybrid). Shared by its files:
 * model.c (types), world.c (storage and life cycle), eval.c (reads and buffered
 * writes), continuous.c (RK4 and event location), discrete.c (synchronisation),
 * trace.c, snapshot.c. */
#ifndef MS_HYBRID_KERNEL_H
#define MS_HYBRID_KERNEL_H

#include <mobshift/base.h>
#include <mobshift/hybrid.h>

#include <stdbool.h>

/* Storage category of a variable inside a world's pools. */
enum { HY_CAT_X = 0, HY_CAT_D, HY_CAT_L, HY_CAT_S, HY_CAT_A, HY_NCAT };
/* Size of one value of each category's pool (world.c). */
extern const size_t hy_cat_size[HY_NCAT];

enum { HY_SYNC_LINK = 0, HY_SYNC_SET };

/* Read descriptor of a variable: its category, its slot, and whether a read must take
 * the slow path (an input that may be connected, a variable some mode defines
 * algebraically). */
#define HY_RD_SLOW 0x80000000u
#define HY_RD_CONN 0x40000000u /* with SLOW: an input with a connection and no algebraic definition */
#define HY_RD_CAT_SHIFT 24
#define HY_RD_SLOT_MASK 0x00ffffffu

#define HY_MAX_TEMPS 16
/* Depth of creations by setups from one creation: a component whose setup creates one
 * whose setup creates one ... this deep is an error (a setup creating its own type
 * creates without end). As many as wanted may be created at each depth. */
#define HY_MAX_SETUP_DEPTH 100000

/* Names of a type's variables, events or modes (or of a model's types) to their index:
 * open addressing on the FNV-1a hash, keys pointing at the names the arrays own. Filled
 * as the items are added, before finalisation; read-only after it. */
typedef struct hy_names {
  const char **keys;
  int *vals;
  uint32_t cap, n; /* cap 0 or a power of two */
} hy_names;

typedef struct hy_var {
  char *name;
  char *unit;
  ms_var_kind kind;
  ms_var_role role;
  unsigned flags;
  const ms_type *target;
  double def;
  int cat;  /* HY_CAT_* */
  int slot; /* index inside the component's block of that category */
  int conn; /* number inputs: index of the connection slot, else -1 */
} hy_var;

typedef struct hy_event {
  char *name;
  ms_event_kind kind;
} hy_event;

typedef struct hy_alg {
  int var;
  ms_alg_fn fn;
  void *user;
  /* A group (ms_mode_add_algebraic_group): one callback defines the variables of the
   * entries first .. first + n - 1 of the mode; fn is NULL then. */
  ms_alg_group_fn gfn;
  int group_first, group_n;
} hy_alg;

typedef struct hy_mode {
  char *name;
  ms_flow_fn flow;
  void *flow_user;
  hy_alg *alg;
  int nalg, capalg;
  int *alg_of_xslot; /* per continuous slot: index into alg, or -1 (after finalize) */
  ms_guard_fn inv;
  void *inv_user;
  int *trans; /* transitions leaving this mode (MS_MODE_ANY ones included) */
  int ntrans;
} hy_mode;

typedef struct hy_sync {
  int kind; /* HY_SYNC_LINK or HY_SYNC_SET */
  int var;
  int event; /* event index in the target type */
  ms_sync_rule rule;
  int temp;
} hy_sync;

typedef struct hy_trans {
  int from, to;
  int *events;
  int nevents;
  hy_sync *sync;
  int nsync;
  int ntemps;
  ms_guard_fn guard;
  void *guard_user;
  ms_action_fn action;
  void *action_user;
  ms_indicator_fn ind;
  void *ind_user;
  ms_crossing dir;
} hy_trans;

struct ms_type {
  ms_model *model;
  int id;
  char *name;
  const ms_type *parent;
  hy_var *vars;
  int nvars, capvars;
  hy_event *events;
  int nevents, capevents;
  hy_mode *modes;
  int nmodes, capmodes;
  hy_trans *trans;
  int ntrans, captrans;
  hy_names var_ix, event_ix, mode_ix; /* name lookups in O(1) (100 000 modes) */
  ms_action_fn setup;
  void *setup_user;
  ms_data_def data; /* data block (after finalize: the inherited one when not own) */
  bool data_own;     /* ms_type_set_data was called on this type */
  /* layout (finalize) */
  uint32_t *rd; /* per variable: read descriptor (HY_RD_*), for the fast read path */
  int ncat[HY_NCAT];
  int nconn;
  bool has_ext_sync;   /* some transition synchronises with other components */
  bool has_indicator;  /* some transition carries an indicator */
  bool has_invariant;
};

struct ms_model {
  ms_type **types;
  int ntypes, captypes;
  ms_type *global;
  hy_names type_ix;
  char **symbols; /* symbols[id - 1] */
  int nsymbols, capsymbols;
  hy_names symbol_ix; /* symbol name -> id - 1 */
  bool finalized;
  char error[MS_ERROR_MESSAGE_SIZE];
};

/* ------------------------------------------------------------------ world -- */

typedef struct hy_set {
  ms_cid *v;
  uint32_t n, cap;
} hy_set;

typedef struct hy_arr {
  double *v;
  uint32_t n, cap;
} hy_arr;

typedef struct hy_conn {
  ms_cid src;
  int32_t var;
} hy_conn;

typedef struct hy_comp {
  ms_type *type; /* NULL for a free slot */
  uint32_t gen;
  int32_t mode;
  long serial;
  uint32_t off[HY_NCAT]; /* offsets of the component's blocks in the pools */
  uint32_t coff;         /* connection block */
  int32_t act;           /* index in the active flow list, or -1 */
  bool alive;
  bool pending_setup;
  uint32_t skip_epoch; /* refs_epoch for which skip_mask holds */
  int32_t skip_mode;   /* mode for which skip_mask holds */
  uint32_t skip_mask;  /* bit k: edge k of the mode cannot start a search */
  uint32_t zeno_pos; /* ring position in the Zeno time ring */
  uint32_t zeno_n;
  int32_t instant_n; /* transitions in the current discrete phase (0 between phases) */
  uint32_t ninsets;  /* insertions into sets so far: 0 means it is in none (no scan) */
  uint64_t seq;      /* creation number in the world: the order of `order` */
  uint32_t creator98; /* slot of the component whose creation created it, or 0 (the
                         1998 order's sweep position, discrete.c) */
  /* The 1998 sweep's memory of this component's last visit (discrete.c, sweep98). */
  uint32_t pos98;           /* its index in order98 */
  uint32_t visit98;         /* stamp of its last visit in this sweep (0: none) */
  uint32_t rec_off, rec_n;  /* the potential transitions that visit found (rec98) */
  int32_t dep_head[2];      /* visits that depend on it (dep98), weak and strong, when
                               dep_stamp holds */
  uint32_t dep_stamp;
  bool inheap98;
  uint32_t pot_at;  /* w->pot_stamp for which pot_head holds */
  int32_t pot_head; /* its last element in w->pot (potential.c) */
} hy_comp;

/* One component whose mode has a flow: the hot loop of the continuous step. */
typedef struct hy_active {
  ms_flow_fn fn;
  void *user;
  uint32_t xoff;
  uint32_t n;
  uint32_t slot;
  uint32_t doff; /* its discrete block (ms_eval_own), kept here: the hot loop then
                    touches no hy_comp */
} hy_active;

typedef struct hy_tie {
  ms_cid a, b;
  int ea, eb;
} hy_tie;

typedef struct hy_indicator {
  uint32_t slot;
  int tr;
  double value; /* at the start of the current step (or at tau0, see below) */
  double tau0;  /* offset into the step where `value` holds (a probe after a reset) */
  bool fresh;   /* value computed after a discrete change: may sit on zero */
} hy_indicator;

/* A buffered write of an action. */
enum {
  HY_W_NUM = 0,
  HY_W_LINK,
  HY_W_SET_ADD,
  HY_W_SET_REMOVE,
  HY_W_SET_CLEAR,
  HY_W_ARRAY,
  HY_W_CONNECT,
  HY_W_TIE
};
typedef struct hy_write {
  int op;
  ms_cid c;
  int var;
  double value;
  ms_cid other;
  int other_var;
  size_t arr_off, arr_n; /* HY_W_ARRAY: values in w->wvals */
} hy_write;

/* One component transition inside a collective transition being built. */
#define HY_MAX_SYNC 16

typedef struct hy_entry {
  uint32_t slot;
  int tr;
  int from; /* mode before the transition (set while it is taken) */
  ms_cid temps[HY_MAX_TEMPS];
  ms_cid one[HY_MAX_SYNC]; /* member chosen for each `one` item (nil: not yet) */
} hy_entry;

/* The last component transitions, for messages about loops at one instant. */
typedef struct hy_recent {
  uint32_t slot;
  int from, to;
} hy_recent;

typedef struct hy_list {
  uint32_t *v;
  size_t n, cap;
} hy_list;

/* Referencers of a component: transitions of other components (from their current
 * modes) whose sync items point at it. Rebuilt lazily when links, sets or modes of
 * synchronising components change. */
typedef struct hy_ref {
  uint32_t xslot;
  uint32_t xgen;  /* the referencing component's generation: dead or recycled = stale */
  uint64_t xseq;  /* its creation number: chains are kept in the order build_refs gives */
  int tr;
  int item;
  int32_t next;
} hy_ref;

/* A visit of x (stamp visit) of the 1998 sweep found its outcome from the state of the
 * component whose list holds this (weak: a false guard of it; strong: more). */
typedef struct hy_dep98 {
  uint32_t x, visit;
  int32_t next;
} hy_dep98;

/* One element of SHIFT 1998's set of potential transitions (potential.c). */
typedef struct hy_pot {
  uint32_t slot, gen;
  int tr;
  int32_t next; /* the component's previous element, or -1 */
  bool removed;
} hy_pot;

typedef struct hy_csv {
  FILE *out;
  const ms_type *type;
  int *vars;
  int nvars;
} hy_csv;

struct ms_eval {
  ms_eval_own own;  /* first: ms_eval_own_of (hybrid.h); set by hy_eval_own */
  ms_world *w;
  double t;
  double *xs;       /* continuous values of the stage being evaluated (all components) */
  uint32_t stamp;   /* memo stamp of algebraic values for this stage */
  uint32_t self;    /* slot of the running component */
  hy_entry *entry;  /* running transition (temps), or NULL */
  int phase;        /* HY_PH_* */
  int depth;        /* nesting of connection reads (loop detection) */
  bool *foreign;    /* non-NULL: set when the evaluation reads more than its own plain
                       numbers (other components, links, sets, random(), ...) */
};

/* The evaluation read something other than its component's own plain values. */
#define HY_FOREIGN(ev)                  \
  do {                                  \
    if ((ev)->foreign) *(ev)->foreign = true; \
  } while (0)

enum { HY_PH_OUTSIDE = 0, HY_PH_FLOW, HY_PH_GUARD, HY_PH_ACTION };

struct ms_world {
  const ms_model *model;
  uint64_t id; /* ms_world_id */
  ms_world_def def;
  ms_rng rng;
  double t;
  ms_status status;
  char error[MS_ERROR_MESSAGE_SIZE];
  bool started; /* first discrete phase done */

  /* components */
  hy_comp *comps; /* by slot; slot 0 is never used (nil) */
  uint32_t ncomps, capcomps;
  uint32_t *free_slots;
  uint32_t nfree;
  size_t capfree;
  void **blocks;      /* by slot: data block (ms_type_set_data) or NULL; allocated
                         only once a type with a block has a component */
  size_t capblocks;
  hy_list order;      /* live slots in creation order (pool order) */
  hy_list *by_type;   /* per type id: slots in creation order */
  long *serials;      /* per type id: next serial */
  uint32_t global_slot;
  size_t nlive;
  long ntransitions;
  long ncollective; /* collective transitions taken (the trace's "c") */
  bool structure_dirty; /* creations or destructions: rebuild active list, compact */
  bool need_compact;

  /* pools */
  double *x;          /* continuous values (the state y) */
  double *d;          /* discrete numbers, symbols, logicals, inputs */
  ms_cid *l;          /* links */
  hy_set *s;          /* sets */
  hy_arr *a;          /* arrays */
  hy_conn *cn;        /* input connections */
  size_t used[HY_NCAT], cap[HY_NCAT];
  size_t cn_used, cn_cap;

  /* integrator buffers, sized cap[HY_CAT_X] */
  double *xa, *xb, *acc, *y0;
  double *x1;         /* event location: the state at the end of the full step */
  uint32_t *xstamp;   /* algebraic memo: 2*stamp (done) or 2*stamp+1 (in progress) */
  size_t xbuf_cap;
  uint32_t stamp;
  hy_active *active;
  size_t nactive, capactive;
  double *kbuf; /* derivatives of one component */
  size_t kcap;
  bool stage_sync_all; /* copy x to xa/xb before the next step */
  hy_list stage_dirty; /* slots whose x changed at a discrete phase */
  hy_indicator *inds;
  size_t ninds, capinds;
  bool inds_dirty;
  bool any_invariant;
  bool any_indicator; /* some type of the model carries an indicator */

  /* synchronisation */
  hy_tie *ties;
  size_t nties, capties;
  hy_ref *refs;
  size_t nrefs, caprefs;
  size_t nrefs_built; /* references after the last rebuild (stale ones accumulate) */
  int32_t *ref_head; /* by slot */
  size_t ref_head_cap;
  size_t ndead;      /* destroyed components whose blocks compaction has not reclaimed */
  uint64_t next_seq; /* creation number of the next component (hy_comp.seq) */
  bool refs_dirty;   /* the index must be rebuilt (links changed, members removed, ...) */
  bool sets_stale;   /* sets may hold destroyed members (purged before the next read) */
  uint32_t refs_epoch; /* counts rebuilds of the reference index */
  hy_entry *P;       /* collective transition being built */
  size_t nP, capP;
  uint32_t *pmark;   /* by slot: search stamp when the slot is in P */
  int32_t *pindex;   /* by slot: index into P */
  size_t pmark_cap;
  uint32_t pstamp;
  long search_nodes;
  void *sstack; /* choice stack of the search, kept for reuse */
  size_t sstack_cap;

  hy_recent recent[8];
  unsigned nrecent;
  long instant_count;      /* component transitions in the current discrete phase */
  size_t instant_live;     /* most components live at once in the phase (its bound) */
  hy_list instant_touched; /* slots with instant_n > 0, reset when the phase ends */
  uint32_t instant_over;   /* slot past max_transitions_per_instant, or 0 */

  /* The 1998 order (MS_SWEEP_RESTART, discrete.c): the potential transitions, in
   * insertion order (iterated from the last), each chained from its component (potential.c). */
  hy_pot *pot;
  size_t npot, cappot;
  uint32_t pot_stamp; /* hy_comp.pot_head holds when its pot_at equals it */
  bool pot_valid;   /* pot holds the last sweep's potential transitions */
  bool in_sweep98;  /* guards found false in searches join pot */
  hy_list order98;  /* live slots in the 1998 run-time's list order, oldest first */
  uint64_t link98_seq; /* components with seq below it are in order98 */
  bool order98_dead;   /* order98 may hold destroyed components */
  uint32_t *link98_scratch; /* settle98's child lists, by position */
  size_t link98_cap;
  /* sweep98's work list: visits to repeat, newest position first (a binary heap), the
   * visits that read other components' state (repeated after every transition), the
   * potential transitions each visit found and who depends on whom */
  uint32_t *heap98;
  size_t nheap98, capheap98;
  hy_list foreign98;
  hy_pot *rec98;
  size_t nrec98, caprec98;
  struct hy_dep98 *dep98;
  size_t ndep98, capdep98;
  uint32_t sweep98_stamp, visit98_count;
  long next98;          /* the sweep's next position to visit (-1: done) */
  uint32_t visiting98;  /* slot being visited, or 0 */
  bool visit_foreign98; /* the visit read more than plain own values */
  bool sweeping98;
  size_t *pot_tried; /* scratch of phase98: elements whose guard held */
  size_t cappot_tried;

  /* buffered writes */
  hy_write *wq;
  size_t nwq, capwq;
  double *wvals;
  size_t nwvals, capwvals;
  hy_list created;   /* components created by the running collective transition */

  /* zeno ring: zeno_count times per slot */
  double *zeno_times;
  size_t zeno_cap; /* slots */

  /* hooks and traces */
  ms_hooks hooks;
  bool has_hooks;
  FILE *trace;
  hy_csv *csv;
  int ncsv;
};

/* ---------------------------------------------------- shared inside layer -- */

/* model.c */
/* Inline: on every read and write of the run (a call each was ~5 % of a DP step). */
static inline const hy_var *hy_var_of(const ms_type *t, int var) {
  return (t && var >= 0 && var < t->nvars) ? &t->vars[var] : NULL;
}

/* world.c */
ms_status hy_fail(ms_world *w, ms_status st, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;
/* NULL when nil or stale. */
static inline hy_comp *hy_comp_of(const ms_world *w, ms_cid c) {
  if (c.gen == 0 || c.index == 0 || c.index >= w->ncomps) return NULL;
  hy_comp *p = &w->comps[c.index];
  return (p->alive && p->gen == c.gen) ? p : NULL;
}
ms_cid hy_cid_of(const ms_world *w, uint32_t slot);
ms_status hy_comp_create(ms_world *w, const ms_type *t, uint32_t *slot_out);
void hy_comp_destroy(ms_world *w, uint32_t slot);
/* Frees the data block of slot (its type's free callback first), if it has one. */
void hy_data_free(ms_world *w, uint32_t slot);
void hy_purge_sets(ms_world *w);
/* A new process-unique world id (ms_world_id). */
uint64_t hy_next_world_id(void);
/* Purges the sets if a destruction left them stale (hy_purge_sets). */
static inline void hy_sets_fresh(ms_world *w) {
  if (w->sets_stale) hy_purge_sets(w);
}
/* Keeps the reference index valid (discrete.c) without a rebuild: a component created
 * in slot (no one references it yet), member added to set `var` of owner. */
void hy_refs_created(ms_world *w, uint32_t slot);
void hy_refs_set_added(ms_world *w, uint32_t owner, int var, ms_cid member);
/* member left set `var` of owner: its references through that set go. */
void hy_refs_set_removed(ms_world *w, uint32_t owner, int var, ms_cid member);
ms_status hy_xbuffers_ensure(ms_world *w);
void hy_world_free_contents(ms_world *w);
ms_status hy_list_push(hy_list *l, uint32_t v);
ms_status hy_structure_update(ms_world *w);
/* Adds live component c to set s unless it is a member (keeping order). */
ms_status hy_set_insert(ms_world *w, hy_set *s, ms_cid c);
void hy_set_erase(hy_set *s, ms_cid c);
void hy_mark_stage_dirty(ms_world *w, uint32_t slot);
const char *hy_comp_label(const ms_world *w, uint32_t slot, char *buf, size_t n);
ms_status hy_grow(void **p, size_t *cap, size_t need, size_t elem);

/* eval.c */
void hy_eval_init(ms_eval *ev, ms_world *w, int phase, double *xs);
/* Makes slot the running component and points ev->own at its values (flows, guards,
 * invariants, indicators: no storage moves while they run). */
void hy_eval_own(ms_eval *ev, uint32_t slot);
double hy_read_num(ms_eval *ev, uint32_t slot, int var);
ms_status hy_apply_writes(ms_world *w);
void hy_bump_stamp(ms_world *w);

/* continuous.c */
ms_status hy_continuous_step(ms_world *w, double h);
ms_status hy_check_invariants(ms_world *w);
void hy_rebuild_indicators(ms_world *w);

/* discrete.c */
ms_status hy_discrete_phase(ms_world *w);
ms_status hy_run_setup(ms_world *w, uint32_t slot);

/* potential.c: SHIFT 1998's set of potential transitions */
void hy_pot_clear(ms_world *w);
/* Adds (slot, tr) at the head of the set unless it is there. */
ms_status hy_pot_insert(ms_world *w, uint32_t slot, int tr);
/* Takes element i out of the set (a later insertion puts it back at the head). */
void hy_pot_remove(ms_world *w, size_t i);

/* trace.c */
void hy_trace_transition(ms_world *w, const hy_entry *e, int from, int to);
void hy_trace_csv_rows(ms_world *w);

#endif /* MS_HYBRID_KERNEL_H */
