/* mobshift — the hybrid-automata kernel: dynamic networks of hybrid automata with the
 * semantics of the SHIFT language (Deshpande, Göllü, Semenzato, UC Berkeley PATH).
 *
 * A model (ms_model) holds component types, built at run time through this API and then
 * finalised: immutable, shareable by many worlds. A world (ms_world) holds the state of
 * one simulation: components, their continuous and discrete values, links, sets,
 * connections, the PRNG and time. Worlds alternate a discrete phase (time stops; every
 * enabled transition is taken, synchronised by SHIFT's rules, until none is enabled)
 * and a continuous step (classical RK4 of the flows of every component's mode).
 *
 * User code is called through one callback shape: fn(ms_eval *ev, ..., void *user),
 * returning 0 (or 1 for a true guard) on success and a negative value on failure, with
 * a message set by ms_fail(). The eval context gives reads of any component's values
 * (algebraic definitions are evaluated on demand, through links, with cycle detection)
 * and, in actions, buffered writes: every right-hand side sees the old values, then all
 * writes are applied together, as SHIFT requires.
 *
 * Components are named by handles (slot index, generation): a handle to a destroyed
 * component is stale; reading a link to it gives nil and sets drop it. */
#ifndef MOBSHIFT_HYBRID_H
#define MOBSHIFT_HYBRID_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include <mobshift/status.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------- handles -- */

/* A component handle; {0, 0} is nil. */
typedef struct ms_cid {
  uint32_t index;
  uint32_t gen;
} ms_cid;

#define MS_NIL ((ms_cid){0u, 0u})
static inline int ms_cid_is_nil(ms_cid c) { return c.gen == 0u; }
static inline int ms_cid_eq(ms_cid a, ms_cid b) { return a.index == b.index && a.gen == b.gen; }

typedef struct ms_model ms_model;
typedef struct ms_type ms_type;
typedef struct ms_world ms_world;
typedef struct ms_eval ms_eval;
typedef struct ms_snapshot ms_snapshot;

/* ------------------------------------------------------------- callbacks -- */

/* Flow of a mode: writes the derivatives of the component's continuous variables.
 * x is the component's continuous block at this integrator stage (index = the var's
 * continuous slot, see ms_type_var_slot), dxdt the matching derivative block, zeroed
 * before the call. Read inputs, links and algebraic values through ms_get(). */
typedef int (*ms_flow_fn)(ms_eval *ev, const double *x, double *dxdt, void *user);
/* Algebraic definition y = g(...) of one variable: stores the value in *value. */
typedef int (*ms_alg_fn)(ms_eval *ev, double *value, void *user);
/* Algebraic definitions of several variables at once (ms_mode_add_algebraic_group):
 * stores their values in values[0 .. n-1]. */
typedef int (*ms_alg_group_fn)(ms_eval *ev, double *values, void *user);
/* Guard or invariant: returns 1 (true), 0 (false) or negative (error). */
typedef int (*ms_guard_fn)(ms_eval *ev, void *user);
/* Indicator of a transition for event location: its sign change inside a step marks
 * the instant the guard becomes true. */
typedef int (*ms_indicator_fn)(ms_eval *ev, double *value, void *user);
/* Actions of a transition, or a type's setup: reads see old values; writes through
 * ms_set*() are buffered and applied after every action of the collective transition. */
typedef int (*ms_action_fn)(ms_eval *ev, void *user);

/* ----------------------------------------------------------------- model -- */

typedef enum ms_var_kind {
  MS_VAR_NUMBER = 0, /* real number (continuous or discrete) */
  MS_VAR_SYMBOL,     /* symbolic constant, held as its id (see ms_model_symbol) */
  MS_VAR_LOGICAL,    /* 0 or 1 */
  MS_VAR_LINK,       /* handle to a component of a type (or of its subtypes) */
  MS_VAR_SET,        /* set of handles */
  MS_VAR_ARRAY       /* array of numbers */
} ms_var_kind;

typedef enum ms_var_role { MS_ROLE_STATE = 0, MS_ROLE_INPUT, MS_ROLE_OUTPUT } ms_var_role;

#define MS_VAR_CONTINUOUS 1u /* flag: a number that flows may define */

typedef enum ms_event_kind { MS_EVENT_CLOSED = 0, MS_EVENT_OPEN } ms_event_kind;
typedef enum ms_sync_rule { MS_SYNC_ONE = 0, MS_SYNC_ALL } ms_sync_rule;
typedef enum ms_crossing {
  MS_CROSS_FALLING = 0, /* indicator goes from > 0 to <= 0 */
  MS_CROSS_RISING,      /* from < 0 to >= 0 */
  MS_CROSS_EITHER
} ms_crossing;

#define MS_MODE_ANY (-1)  /* transition source: every mode ("all" in SHIFT) */
#define MS_MODE_EXIT (-2) /* transition target: destroy the component ("exit") */

ms_model *ms_model_create(void);
void ms_model_free(ms_model *m);
/* Message of the last failed model call. */
const char *ms_model_error(const ms_model *m);

/* Adds a type; parent may be NULL. A subtype starts with its parent's variables and
 * exported events, at the same indices, so links typed by the parent accept it. */
ms_type *ms_model_add_type(ms_model *m, const char *name, const ms_type *parent);
ms_type *ms_model_find_type(const ms_model *m, const char *name);
int ms_model_type_count(const ms_model *m);
ms_type *ms_model_type_at(const ms_model *m, int i);
/* The global type: one instance exists in every world (global variables and setup). */
ms_type *ms_model_global_type(ms_model *m);
/* Interns a symbol name ("$GO" or "GO"), returning its id (>= 1). */
int ms_model_symbol(ms_model *m, const char *name);
const char *ms_model_symbol_name(const ms_model *m, int id);
/* Checks every type and computes storage layouts. After this the model is immutable;
 * worlds may be created from it. */
ms_status ms_model_finalize(ms_model *m, ms_error *err);
/* 1 once ms_model_finalize succeeded (no type may be added or changed then). */
int ms_model_is_finalized(const ms_model *m);

const char *ms_type_name(const ms_type *t);
int ms_type_id(const ms_type *t);
const ms_type *ms_type_parent(const ms_type *t);
/* 1 when t is sub or equal to base. */
int ms_type_is_a(const ms_type *t, const ms_type *base);

/* Adds a variable; returns its index (>= 0) or a negative ms_status. */
int ms_type_add_var(ms_type *t, const char *name, ms_var_kind kind, ms_var_role role,
                    unsigned flags);
/* Element type of a link or set variable (NULL: any type). */
ms_status ms_type_set_var_target(ms_type *t, int var, const ms_type *target);
/* Initial value of a number, symbol or logical variable (default 0). */
ms_status ms_type_set_var_default(ms_type *t, int var, double value);
/* Unit string for traces, e.g. "m/s" (column "v[m/s]"). */
ms_status ms_type_set_var_unit(ms_type *t, int var, const char *unit);
/* The variable's unit string ("" when it has none or var is not a variable). */
const char *ms_type_var_unit(const ms_type *t, int var);
int ms_type_find_var(const ms_type *t, const char *name);
int ms_type_var_count(const ms_type *t);
const char *ms_type_var_name(const ms_type *t, int var);
ms_var_kind ms_type_var_kind(const ms_type *t, int var);
/* Index of a continuous variable inside the component's continuous block (the x and
 * dxdt arrays of flows), or -1. Valid after ms_model_finalize. */
int ms_type_var_slot(const ms_type *t, int var);
/* Read-only description of a variable (front ends that expose C-built types, e.g. the
 * SHIFT native types): its role (MS_ROLE_STATE for a bad index), its flags
 * (MS_VAR_CONTINUOUS, 0 for a bad index) and the element type of a link or set (NULL:
 * any type, or not a link). */
ms_var_role ms_type_var_role(const ms_type *t, int var);
unsigned ms_type_var_flags(const ms_type *t, int var);
const ms_type *ms_type_var_target(const ms_type *t, int var);
int ms_type_continuous_count(const ms_type *t);

int ms_type_add_event(ms_type *t, const char *name, ms_event_kind kind);
int ms_type_find_event(const ms_type *t, const char *name);
/* Exported events: count, name (NULL for a bad index), kind (closed for a bad index). */
int ms_type_event_count(const ms_type *t);
const char *ms_type_event_name(const ms_type *t, int event);
ms_event_kind ms_type_event_kind(const ms_type *t, int event);

/* Modes: the first added is the initial mode.
 * Callbacks (flows, algebraic definitions, invariants, guards, actions, indicators) are
 * set while the model is built; after ms_model_finalize one that is set may still be
 * replaced by another of the same kind (not added or removed; an indicator keeps its
 * direction, an algebraic definition its variable), before any world is created from
 * the model: the SHIFT lowering swaps its interpreted callbacks for compiled ones so. */
int ms_type_add_mode(ms_type *t, const char *name);
int ms_type_find_mode(const ms_type *t, const char *name);
const char *ms_type_mode_name(const ms_type *t, int mode);
int ms_type_mode_count(const ms_type *t);
ms_status ms_mode_set_flow(ms_type *t, int mode, ms_flow_fn fn, void *user);
ms_status ms_mode_add_algebraic(ms_type *t, int mode, int var, ms_alg_fn fn, void *user);
/* Several algebraic definitions computed together (a summation unit's X, Y and N): fn
 * writes values[0 .. n-1] of vars[0 .. n-1]; a read of any of them evaluates fn once
 * per stage for all of them. n is 1..MS_ALG_GROUP_MAX; the variables are not otherwise
 * defined in the mode. */
#define MS_ALG_GROUP_MAX 16
ms_status ms_mode_add_algebraic_group(ms_type *t, int mode, const int *vars, int n,
                                      ms_alg_group_fn fn, void *user);
ms_status ms_mode_set_invariant(ms_type *t, int mode, ms_guard_fn fn, void *user);

/* Transitions: from a mode (or MS_MODE_ANY) to a mode (or MS_MODE_EXIT). Returns the
 * transition's index or a negative status. */
int ms_type_add_transition(ms_type *t, int from_mode, int to_mode);
/* Labels the transition with one of the type's own exported events. */
ms_status ms_trans_add_event(ms_type *t, int tr, int event);
/* Synchronises with the component a link points to: it must take an edge labelled
 * with its event `event` (an event index of the link's target type). */
ms_status ms_trans_add_sync_link(ms_type *t, int tr, int link_var, int event);
/* Synchronises with the members of a set: one (binding the member chosen to temporary
 * link `temp`, or -1) or all. An empty set blocks `one` and allows `all`. */
ms_status ms_trans_add_sync_set(ms_type *t, int tr, int set_var, int event,
                                ms_sync_rule rule, int temp);
/* Number of temporary links the transition's guard and actions use (ms_get_temp). */
ms_status ms_trans_set_temps(ms_type *t, int tr, int n);
ms_status ms_trans_set_guard(ms_type *t, int tr, ms_guard_fn fn, void *user);
ms_status ms_trans_set_action(ms_type *t, int tr, ms_action_fn fn, void *user);
/* Event location: in MS_SEM_LOCATED worlds the step is cut where the indicator crosses
 * zero in the given direction, and the transition is tried at that instant. */
ms_status ms_trans_set_indicator(ms_type *t, int tr, ms_indicator_fn fn, void *user,
                                 ms_crossing direction);
int ms_type_transition_count(const ms_type *t);

/* Setup actions, run after the transition that created the component (or at world
 * creation for the global type). Writes are buffered like actions. */
ms_status ms_type_set_setup(ms_type *t, ms_action_fn fn, void *user);

/* ------------------------------------------------------------ data blocks -- */

/* A per-component data block: state a type implemented in C keeps beside its variables
 * (controller integrators, observer estimates, warm starts, evaluator caches). The world
 * allocates one block of `size` bytes for every component of the type when the
 * component is created (a discrete step or ms_world_create_component, never inside the
 * continuous step), zeroes it and calls init; it calls free when the component is
 * destroyed and when the world is freed; ms_world_snapshot and ms_world_restore copy
 * it with copy; ms_world_hash hashes it with hash. Callbacks get `user`.
 * Plain data (no pointers) needs no callback: NULL init leaves the zeroed block, NULL
 * copy is memcpy, NULL free does nothing, NULL hash hashes the bytes (so the block must
 * have no uninitialised padding: the world zeroes it first). A block holding pointers
 * sets copy (a deep copy: the future of a restored world must be bit-identical, so
 * the copy holds what the source holds) and free; a cache derived from the state may
 * hash nothing (a hash that returns h). init and copy return 0, or negative on failure:
 * a failing init fails the creation (the world stops with the message; the block is
 * released, free is not called), a failing copy fails the snapshot or restore (copy
 * must release what it allocated before failing; the kernel frees the bytes). */
typedef struct ms_data_def {
  size_t size; /* bytes per component; 0 = no block */
  int (*init)(void *block, ms_world *w, ms_cid c, void *user); /* NULL: zeroed */
  int (*copy)(void *dst, const void *src, void *user); /* dst zeroed; NULL: memcpy */
  void (*free)(void *block, void *user);                /* NULL: nothing */
  uint64_t (*hash)(uint64_t h, const void *block, void *user); /* NULL: the bytes */
  void *user;
} ms_data_def;

/* Sets the type's data block (before ms_model_finalize; def copied). A subtype inherits
 * its parent's unless it sets its own (size 0 then means none). */
ms_status ms_type_set_data(ms_type *t, const ms_data_def *def);
/* The type's data block definition (its own, or after ms_model_finalize the inherited
 * one), or NULL when it has none. */
const ms_data_def *ms_type_data(const ms_type *t);

/* ----------------------------------------------------------------- world -- */

typedef enum ms_semantics {
  MS_SEM_LOCATED = 0, /* event location on transitions with an indicator */
  MS_SEM_SHIFT        /* SHIFT 1998: guards tested at step ends only */
} ms_semantics;

typedef enum ms_choice {
  MS_CHOICE_FIRST = 0, /* `one` tries members in set order (SHIFT 1998) */
  MS_CHOICE_RANDOM     /* `one` starts at a member drawn from the world's PRNG */
} ms_choice;

typedef enum ms_sweep {
  MS_SWEEP_CONTINUE = 0, /* after a collective transition the sweep goes on with the
                            next component (linear in the number of components) */
  MS_SWEEP_RESTART       /* the 1998 run-time's order (docs/kernel.md, "The 1998
                            order"): newest component first, a mode's edges last
                            declared first, starting again from the newest after
                            every collective transition; the transitions whose guards
                            were false are tried first at the next phase */
} ms_sweep;

typedef struct ms_world_def {
  uint64_t seed;               /* PRNG seed (SHIFT's random()) */
  double step;                 /* integration step h [s]; SHIFT's default 0.05 */
  ms_semantics semantics;
  ms_choice choice;
  ms_sweep sweep;
  int max_transitions_per_instant; /* transitions of one component in one discrete
                                       phase (and this many per live component in
                                       all): more is Zeno */
  int zeno_count;              /* this many transitions of one component ... */
  double zeno_window;          /* ... within this time [s] (<= 0: step / 100) is Zeno */
  double event_tolerance;      /* event location: crossing time to this [s] */
  long search_limit;           /* nodes explored looking for one collective transition */
} ms_world_def;

ms_world_def ms_world_def_default(void);

/* Creates a world from a finalised model: the global component is created and its
 * setup run at t = 0. The first discrete phase runs at the first step (or
 * ms_world_settle). Returns NULL on error with the reason in err. */
ms_world *ms_world_create(const ms_model *m, const ms_world_def *def, ms_error *err);
void ms_world_free(ms_world *w);
const ms_model *ms_world_model(const ms_world *w);
const ms_world_def *ms_world_def_of(const ms_world *w);

/* Status and message of the error that stopped the world (MS_OK while running). */
ms_status ms_world_status(const ms_world *w);
const char *ms_world_error(const ms_world *w);

double ms_world_time(const ms_world *w);
/* Runs the pending discrete phase (transitions enabled now) without advancing time. */
ms_status ms_world_settle(ms_world *w);
/* One continuous step (cut at a located event) followed by its discrete phase. */
ms_status ms_world_step(ms_world *w);
/* Steps until time >= t_end (the last step is shortened to end at t_end). */
ms_status ms_world_run_until(ms_world *w, double t_end);
ms_status ms_world_run_steps(ms_world *w, long n);

/* Creates a component from outside a step (initial values from the type's defaults;
 * its setup runs now). */
ms_status ms_world_create_component(ms_world *w, const ms_type *t, ms_cid *out);
/* The global component. */
ms_cid ms_world_global(const ms_world *w);
int ms_world_is_alive(const ms_world *w, ms_cid c);
const ms_type *ms_world_type_of(const ms_world *w, ms_cid c);
/* Per-type serial number of a component (SHIFT's ids count from 0 per type). */
long ms_world_serial(const ms_world *w, ms_cid c);
int ms_world_mode(const ms_world *w, ms_cid c);
/* Components of exactly type t, in creation order. */
size_t ms_world_count(const ms_world *w, const ms_type *t);
ms_cid ms_world_component_at(const ms_world *w, const ms_type *t, size_t i);
/* The live components of exactly type t in creation order, in one pass
 * (ms_world_component_at scans per call): writes the first min(count, cap), returns the
 * count. */
size_t ms_world_components(const ms_world *w, const ms_type *t, ms_cid *out, size_t cap);
/* Live components of all types. */
size_t ms_world_total(const ms_world *w);
/* Component transitions taken so far. */
long ms_world_transitions(const ms_world *w);

/* Reads from outside callbacks (algebraic values evaluated now). */
double ms_world_get(ms_world *w, ms_cid c, int var);
ms_cid ms_world_get_link(const ms_world *w, ms_cid c, int var);
size_t ms_world_set_size(const ms_world *w, ms_cid c, int var);
ms_cid ms_world_set_member(const ms_world *w, ms_cid c, int var, size_t i);
size_t ms_world_array_size(const ms_world *w, ms_cid c, int var);
double ms_world_array_get(const ms_world *w, ms_cid c, int var, size_t i);
/* Writes from outside callbacks, applied at once (between steps). */
ms_status ms_world_set(ms_world *w, ms_cid c, int var, double value);
ms_status ms_world_set_link(ms_world *w, ms_cid c, int var, ms_cid target);
ms_status ms_world_set_add(ms_world *w, ms_cid c, int var, ms_cid member);
ms_status ms_world_connect(ms_world *w, ms_cid dst, int input_var, ms_cid src, int src_var);
/* Static event tie (SHIFT's `a:e <-> b:f`): the two may only occur together. */
ms_status ms_world_tie_events(ms_world *w, ms_cid a, int event_a, ms_cid b, int event_b);

/* A value summarising the whole state (time, modes, every value, links, sets) bit for
 * bit: equal hashes mean identical states (for determinism tests). */
uint64_t ms_world_hash(const ms_world *w);
/* A number no other world of the process has had (a new one after ms_world_restore);
 * for messages and traces (state a library keeps per component belongs in a data
 * block, ms_type_set_data). 0 for NULL. */
uint64_t ms_world_id(const ms_world *w);
/* The data block of component c (ms_type_set_data), for use between steps (outputs,
 * set-up before the first step): NULL when c is nil, dead or its type has none. Inside
 * the callbacks of w use ms_data and ms_data_of; a block reached here from a callback
 * may be written only as a workspace (contents no later call depends on). */
void *ms_world_data(ms_world *w, ms_cid c);
/* Bytes of world storage per live component (pools, excluding type descriptors). */
double ms_world_bytes_per_component(const ms_world *w);

/* ----------------------------------------------------------------- hooks -- */

typedef struct ms_transition_info {
  double t;
  ms_cid component;
  const ms_type *type;
  long serial;
  int transition;
  int from_mode, to_mode;  /* to_mode MS_MODE_EXIT for a destruction */
  int collective_size;     /* component transitions in this collective transition */
} ms_transition_info;

typedef struct ms_hooks {
  int (*before_step)(ms_world *w, void *user);
  int (*after_step)(ms_world *w, void *user);
  int (*before_transition)(ms_world *w, const ms_transition_info *info, void *user);
  int (*after_transition)(ms_world *w, const ms_transition_info *info, void *user);
  void *user;
} ms_hooks;

/* Installs hooks (copied); NULL removes them. A hook returning negative stops the world. */
void ms_world_set_hooks(ms_world *w, const ms_hooks *hooks);

/* ----------------------------------------------------------------- trace -- */

/* Transition trace: one JSON object per line and component transition:
 * {"t":1.25,"type":"Ball","id":0,"from":"fall","to":"fall","events":["bounce"]}.
 * The stream stays owned by the caller; NULL stops tracing. */
void ms_world_trace_transitions(ms_world *w, FILE *out);
/* Continuous values as CSV: header "t[s],type,id,<var>[unit],...", then after every
 * step one row per live component of type t. vars lists variable indices (n of them;
 * n = 0 means every number variable). Several CSV traces may be active. */
ms_status ms_world_trace_csv(ms_world *w, FILE *out, const ms_type *t, const int *vars,
                             int n);

/* -------------------------------------------------------------- snapshot -- */

/* Deep copy of the world's state (components, values, links, sets, connections, ties,
 * data blocks through their copy callbacks, PRNG, time); the model is shared. Restoring
 * into any world made from the same model makes its future bit-identical to the
 * original's. Hooks and traces are not part of the state. A failing data block copy
 * fails the call with MS_ERR_CALLBACK (ms_world_restore then leaves w as it was). */
ms_snapshot *ms_world_snapshot(const ms_world *w, ms_error *err);
ms_status ms_world_restore(ms_world *w, const ms_snapshot *s, ms_error *err);
void ms_snapshot_free(ms_snapshot *s);
size_t ms_snapshot_bytes(const ms_snapshot *s);

/* ---------------------------------------------------------- eval context -- */

ms_world *ms_eval_world(ms_eval *ev);
/* The component whose callback runs. */
ms_cid ms_self(const ms_eval *ev);
double ms_time(const ms_eval *ev);
/* Reads a number, symbol or logical variable of c (nil: sets MS_ERR_NIL, returns 0). */
double ms_get(ms_eval *ev, ms_cid c, int var);
/* The same for the running component itself (no handle check: the fast path of
 * flows and guards reading their own variables). */
double ms_get_own(ms_eval *ev, int var);
/* Direct reads, for generated code (the SHIFT lowering's native code): inside a flow,
 * guard, invariant or indicator, the running component's own values are at
 * ms_eval_own_of(ev)->x[slot] (continuous, at the stage being evaluated) and ->d[slot]
 * (discrete numbers), for the variables ms_type_var_direct reports; elsewhere (actions,
 * setups, algebraic definitions) both pointers may be NULL or stale: use ms_get_own. */
typedef struct ms_eval_own {
  const double *x;
  const double *d;
} ms_eval_own;
static inline const ms_eval_own *ms_eval_own_of(const ms_eval *ev) {
  return (const ms_eval_own *)(const void *)ev; /* the first member of every ms_eval */
}
/* After finalisation: 1 when var is read at ms_eval_own_of(ev)->x[*slot], 2 at ->d[*slot],
 * 0 when it must be read with ms_get_own (inputs, algebraic definitions, non-numbers). */
int ms_type_var_direct(const ms_type *t, int var, int *slot);
ms_cid ms_get_link(ms_eval *ev, ms_cid c, int var);
size_t ms_set_size(ms_eval *ev, ms_cid c, int var);
ms_cid ms_set_member(ms_eval *ev, ms_cid c, int var, size_t i);
int ms_set_contains(ms_eval *ev, ms_cid c, int var, ms_cid member);
size_t ms_array_size(ms_eval *ev, ms_cid c, int var);
double ms_array_get(ms_eval *ev, ms_cid c, int var, size_t i);
/* Live components of type t and its subtypes (SHIFT's components(T)). */
size_t ms_components_count(ms_eval *ev, const ms_type *t);
ms_cid ms_components_at(ms_eval *ev, const ms_type *t, size_t i);
/* The same components in one pass (ms_components_at is a scan per call): writes the
 * first min(count, cap) handles, in the order of ms_components_at, and returns the
 * count. */
size_t ms_components_list(ms_eval *ev, const ms_type *t, ms_cid *out, size_t cap);
/* Temporary links of the running transition (`one:x` bindings, exists in guards). */
ms_cid ms_get_temp(ms_eval *ev, int slot);
ms_status ms_bind_temp(ms_eval *ev, int slot, ms_cid c);
/* SHIFT's random(): uniform in [0, 1) from the world's PRNG (guards, actions, setup). */
double ms_random(ms_eval *ev);
/* The running component's data block (NULL when its type has none): writable in
 * actions and setups, read-only in flows, guards, invariants, indicators and algebraic
 * definitions (they run at every RK4 stage and must not change state). Changes made in
 * an action take effect at once, not buffered like ms_set: an action that reads the
 * block sees its own changes. */
void *ms_data(ms_eval *ev);
/* Another component's block, read-only (NULL when it has none; nil or dead: NULL and
 * MS_ERR_NIL, as ms_get). */
const void *ms_data_of(ms_eval *ev, ms_cid c);

/* Buffered writes (actions and setup only). */
ms_status ms_set(ms_eval *ev, ms_cid c, int var, double value);
ms_status ms_set_link(ms_eval *ev, ms_cid c, int var, ms_cid target);
ms_status ms_set_add(ms_eval *ev, ms_cid c, int var, ms_cid member);
ms_status ms_set_remove(ms_eval *ev, ms_cid c, int var, ms_cid member);
ms_status ms_set_clear(ms_eval *ev, ms_cid c, int var);
ms_status ms_array_assign(ms_eval *ev, ms_cid c, int var, const double *values, size_t n);
ms_status ms_connect(ms_eval *ev, ms_cid dst, int input_var, ms_cid src, int src_var);
ms_status ms_tie_events(ms_eval *ev, ms_cid a, int event_a, ms_cid b, int event_b);
/* Creates a component now (actions and setup): it exists for later reads of this
 * action; its initial values are set with ms_set, its setup runs after the transition. */
ms_status ms_create(ms_eval *ev, const ms_type *t, ms_cid *out);
/* The 1998 order (MS_SWEEP_RESTART) sweeps a component after every component created
 * while its own creation was under way (SHIFT 1998 put a component into its live list
 * only once its initial values and its setup had run). A front end that evaluates a
 * new component's initial values in an action brackets that evaluation: begin returns
 * a mark, end(c, mark) makes c the creator of the components created in between that
 * have none yet. Setups are bracketed by the kernel itself. */
uint64_t ms_create_scope_begin(const ms_eval *ev);
void ms_create_scope_end(ms_eval *ev, ms_cid c, uint64_t mark);

/* Fails the running callback with a message; returns a negative value to return. */
int ms_fail(ms_eval *ev, ms_status status, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

#ifdef __cplusplus
}
#endif
#endif /* MOBSHIFT_HYBRID_H */
