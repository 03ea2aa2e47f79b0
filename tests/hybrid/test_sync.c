/* SHIFT's synchronisation rules (reference manual, language.tex, "Synchronization
 * rules"; /work/shared/SHIFT-NOTES.md): `one` and `all` over sets, open and closed
 * events, nil links, event ties, links reassigned in actions, random choice.
 *
 * Every model here is small and discrete in spirit (timers t' = 1), so each known answer
 * follows from the rules by hand; the reasoning is given beside each assertion. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <mobshift/hybrid.h>

#define MAXC 64 /* component transitions recorded per collective */

/* --------------------------------------------------- collective recorder -- */

/* The before_transition hook is called once per component transition of a collective
 * transition, all before any action; collective_size says how many to expect. The
 * recorder groups the calls back into collectives and hands each to a checker. */
typedef struct entry {
  ms_cid c;
  const ms_type *type;
  int tr;
  int from, to;
} entry;

typedef struct recorder {
  entry e[MAXC];
  int n, size;
  double t;
  void (*check)(struct recorder *r, void *user);
  void *user;
  int ncollectives;
  int after_n; /* after_transition calls of this collective */
  void (*after_collective)(ms_world *w, void *user);
  int (*after_step)(ms_world *w, void *user);
  ms_world *w;
} recorder;

static int rec_before(ms_world *w, const ms_transition_info *info, void *user) {
  recorder *r = user;
  (void)w;
  if (r->n == 0) {
    r->size = info->collective_size;
    r->t = info->t;
  }
  assert_int_equal(info->collective_size, r->size);
  /* Collectives larger than MAXC are counted, their first MAXC entries kept. */
  if (r->n < MAXC)
    r->e[r->n] =
        (entry){info->component, info->type, info->transition, info->from_mode, info->to_mode};
  r->n++;
  if (r->n == r->size) {
    r->ncollectives++;
    if (r->check) r->check(r, r->user);
    r->n = 0;
  }
  return 0;
}

static int rec_after(ms_world *w, const ms_transition_info *info, void *user) {
  recorder *r = user;
  if (++r->after_n == info->collective_size) {
    r->after_n = 0;
    if (r->after_collective) r->after_collective(w, r->user);
  }
  return 0;
}

static int rec_after_step(ms_world *w, void *user) {
  recorder *r = user;
  return r->after_step ? r->after_step(w, r->user) : 0;
}

static void rec_install(recorder *r, ms_world *w) {
  ms_hooks h;
  memset(&h, 0, sizeof h);
  h.before_transition = rec_before;
  h.after_transition = rec_after;
  h.after_step = rec_after_step;
  h.user = r;
  r->w = w;
  ms_world_set_hooks(w, &h);
}

static const entry *rec_find(const recorder *r, const ms_type *t, int tr) {
  for (int i = 0; i < r->n && i < MAXC; i++)
    if (r->e[i].type == t && (tr < 0 || r->e[i].tr == tr)) return &r->e[i];
  return NULL;
}

static ms_world *new_world(const ms_model *m, double h, ms_choice choice, uint64_t seed) {
  ms_world_def d = ms_world_def_default();
  d.step = h;
  d.semantics = MS_SEM_SHIFT;
  d.choice = choice;
  d.seed = seed;
  ms_error err;
  ms_world *w = ms_world_create(m, &d, &err);
  assert_non_null(w);
  return w;
}

/* A timer: every continuous variable listed in user (an int slot array ending in -1)
 * has derivative 1. Flows get the slot of the timer directly. */
static int timer_flow(ms_eval *ev, const double *x, double *dx, void *user) {
  (void)ev;
  (void)x;
  dx[*(const int *)user] = 1.0;
  return 0;
}

/* ----------------------------------------------------------------- mutex -- */

typedef struct mutex {
  ms_model *m;
  ms_type *res, *req;
  int demand, current, u; /* Resource */
  int t;                  /* Request */
  int get, release;
  int free_, busy, waiting, using_, resting;
  int tr_grant, tr_free, tr_get, tr_rel, tr_wait;
  int uslot, tslot;
  double hold, rest; /* [s] */
  ms_cid reqs[3], resource;
  int grants[512];
  int ngrants;
  int max_using;
  int bad;
  int reverse; /* demand holds the Requests in reverse creation order */
} mutex;

static mutex MX;

static int serial_of_req(const mutex *x, ms_cid c) {
  for (int i = 0; i < 3; i++)
    if (ms_cid_eq(x->reqs[i], c)) return i;
  return -1;
}

static int mx_grant(ms_eval *ev, void *user) {
  mutex *x = user;
  ms_cid c = ms_get_temp(ev, 0);
  assert_false(ms_cid_is_nil(c));
  if (x->ngrants < 512) x->grants[x->ngrants] = serial_of_req(x, c);
  x->ngrants++;
  ms_set_link(ev, ms_self(ev), x->current, c);
  ms_set(ev, ms_self(ev), x->u, 0.0);
  return 0;
}

static int mx_free_guard(ms_eval *ev, void *user) {
  mutex *x = user;
  return ms_get(ev, ms_self(ev), x->u) >= x->hold;
}

static int mx_free(ms_eval *ev, void *user) {
  mutex *x = user;
  return ms_set_link(ev, ms_self(ev), x->current, MS_NIL) == MS_OK ? 0 : -1;
}

static int mx_reset_t(ms_eval *ev, void *user) {
  mutex *x = user;
  return ms_set(ev, ms_self(ev), x->t, 0.0) == MS_OK ? 0 : -1;
}

static int mx_rested(ms_eval *ev, void *user) {
  mutex *x = user;
  return ms_get(ev, ms_self(ev), x->t) >= x->rest;
}

static mutex *make_mutex(double rest) {
  mutex *x = &MX;
  memset(x, 0, sizeof *x);
  x->hold = 0.5;
  x->rest = rest;
  x->m = ms_model_create();
  x->res = ms_model_add_type(x->m, "Resource", NULL);
  x->req = ms_model_add_type(x->m, "Request", NULL);
  /* Request: export open get, closed release; timer t. */
  x->t = ms_type_add_var(x->req, "t", MS_VAR_NUMBER, MS_ROLE_STATE, MS_VAR_CONTINUOUS);
  x->get = ms_type_add_event(x->req, "get", MS_EVENT_OPEN);
  x->release = ms_type_add_event(x->req, "release", MS_EVENT_CLOSED);
  x->waiting = ms_type_add_mode(x->req, "waiting");
  x->using_ = ms_type_add_mode(x->req, "using");
  x->resting = ms_type_add_mode(x->req, "resting");
  for (int k = 0; k < 3; k++) ms_mode_set_flow(x->req, k, timer_flow, &x->tslot);
  x->tr_get = ms_type_add_transition(x->req, x->waiting, x->using_);
  ms_trans_add_event(x->req, x->tr_get, x->get);
  ms_trans_set_action(x->req, x->tr_get, mx_reset_t, x);
  x->tr_rel = ms_type_add_transition(x->req, x->using_, x->resting);
  ms_trans_add_event(x->req, x->tr_rel, x->release);
  ms_trans_set_action(x->req, x->tr_rel, mx_reset_t, x);
  x->tr_wait = ms_type_add_transition(x->req, x->resting, x->waiting);
  ms_trans_set_guard(x->req, x->tr_wait, mx_rested, x);
  /* Resource: set(Request) demand; link current; timer u. */
  x->demand = ms_type_add_var(x->res, "demand", MS_VAR_SET, MS_ROLE_STATE, 0);
  x->current = ms_type_add_var(x->res, "current", MS_VAR_LINK, MS_ROLE_STATE, 0);
  x->u = ms_type_add_var(x->res, "u", MS_VAR_NUMBER, MS_ROLE_STATE, MS_VAR_CONTINUOUS);
  ms_type_set_var_target(x->res, x->demand, x->req);
  ms_type_set_var_target(x->res, x->current, x->req);
  x->free_ = ms_type_add_mode(x->res, "free");
  x->busy = ms_type_add_mode(x->res, "busy");
  ms_mode_set_flow(x->res, x->free_, timer_flow, &x->uslot);
  ms_mode_set_flow(x->res, x->busy, timer_flow, &x->uslot);
  x->tr_grant = ms_type_add_transition(x->res, x->free_, x->busy);
  ms_trans_add_sync_set(x->res, x->tr_grant, x->demand, x->get, MS_SYNC_ONE, 0);
  ms_trans_set_action(x->res, x->tr_grant, mx_grant, x);
  x->tr_free = ms_type_add_transition(x->res, x->busy, x->free_);
  ms_trans_add_sync_link(x->res, x->tr_free, x->current, x->release);
  ms_trans_set_guard(x->res, x->tr_free, mx_free_guard, x);
  ms_trans_set_action(x->res, x->tr_free, mx_free, x);
  ms_error err;
  assert_int_equal(ms_model_finalize(x->m, &err), MS_OK);
  x->uslot = ms_type_var_slot(x->res, x->u);
  x->tslot = ms_type_var_slot(x->req, x->t);
  return x;
}

static void mx_populate(mutex *x, ms_world *w) {
  assert_int_equal(ms_world_create_component(w, x->res, &x->resource), MS_OK);
  for (int i = 0; i < 3; i++)
    assert_int_equal(ms_world_create_component(w, x->req, &x->reqs[i]), MS_OK);
  for (int i = 0; i < 3; i++)
    assert_int_equal(
        ms_world_set_add(w, x->resource, x->demand, x->reqs[x->reverse ? 2 - i : i]), MS_OK);
}

static int mx_count_using(mutex *x, ms_world *w) {
  int n = 0;
  for (int i = 0; i < 3; i++) n += ms_world_mode(w, x->reqs[i]) == x->using_;
  return n;
}

/* Every collective of the mutex is either a grant (Resource free->busy with exactly one
 * Request waiting->using) or a release (Resource busy->free with the Request it holds)
 * or a lone Request resting->waiting. */
static void mx_check(recorder *r, void *user) {
  mutex *x = user;
  const entry *grant = rec_find(r, x->res, x->tr_grant), *rel = rec_find(r, x->res, x->tr_free);
  const entry *get = rec_find(r, x->req, x->tr_get), *gone = rec_find(r, x->req, x->tr_rel);
  if (get || grant) {
    /* the open event get never fires without the Resource, and only one at a time */
    if (!(get && grant && r->size == 2)) x->bad++;
  } else if (gone || rel) {
    if (!(gone && rel && r->size == 2)) x->bad++;
  } else {
    const entry *w = rec_find(r, x->req, x->tr_wait);
    if (!(w && r->size == 1)) x->bad++;
  }
}

static void mx_after_collective(ms_world *w, void *user) {
  mutex *x = user;
  int n = mx_count_using(x, w);
  if (n > x->max_using) x->max_using = n;
}

static int mx_after_step(ms_world *w, void *user) {
  mutex *x = user;
  int n = mx_count_using(x, w);
  if (n > x->max_using) x->max_using = n;
  /* The Resource is busy exactly when some Request uses it. */
  if ((ms_world_mode(w, x->resource) == x->busy) != (n == 1)) x->bad++;
  return 0;
}

static void mx_run(mutex *x, ms_world *w, recorder *r, double t_end) {
  memset(r, 0, sizeof *r);
  r->check = mx_check;
  r->after_collective = mx_after_collective;
  r->after_step = mx_after_step;
  r->user = x;
  rec_install(r, w);
  mx_populate(x, w);
  assert_int_equal(ms_world_run_until(w, t_end), MS_OK);
}

/* Hold 0.5 s, rest 0.9 s, three Requests. Known answer, by hand: at t = 0 the Resource
 * (swept first) binds the first member of demand able to take get: Request 0. Each
 * release comes 0.5 s after its grant; the releasing Request rests 0.9 s, so at a
 * release at T the previous holder (released at T - 0.5) still rests until T + 0.4 and
 * the one before it (released at T - 1.0) has waited since T - 0.1: exactly one Request
 * waits at every release after the first two, and grants rotate 0, 1, 2, 0, 1, 2, ...
 * About 60 grants in 30 s (one per 0.5 s, plus at most a step of lag each). */
static void mutex_round_robin(void **state) {
  (void)state;
  mutex *x = make_mutex(0.9);
  ms_world *w = new_world(x->m, 0.01, MS_CHOICE_FIRST, 1);
  recorder r;
  mx_run(x, w, &r, 30.0);
  assert_int_equal(x->bad, 0);
  assert_int_equal(x->max_using, 1);
  assert_true(x->ngrants >= 55 && x->ngrants <= 61);
  int count[3] = {0, 0, 0};
  for (int i = 0; i < x->ngrants; i++) {
    assert_int_equal(x->grants[i], i % 3);
    count[x->grants[i]]++;
  }
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) assert_true(abs(count[i] - count[j]) <= 1);
  ms_world_free(w);
  ms_model_free(x->m);
}

/* Rest 0.2 s: two Requests wait at every release. With MS_CHOICE_FIRST the lowest in
 * set order that waits wins: 0, 1, 0, 1, ... and Request 2 starves (the behaviour of
 * SHIFT 1998's mutex example, SHIFT-NOTES.md). With MS_CHOICE_RANDOM every Request is
 * served, one at a time, and a seed gives one sequence and one final state. */
static void mutex_first_starves_request_2(void **state) {
  (void)state;
  mutex *x = make_mutex(0.2);
  ms_world *w = new_world(x->m, 0.01, MS_CHOICE_FIRST, 1);
  recorder r;
  mx_run(x, w, &r, 30.0);
  assert_int_equal(x->bad, 0);
  assert_int_equal(x->max_using, 1);
  assert_true(x->ngrants >= 55);
  for (int i = 0; i < x->ngrants; i++) assert_int_equal(x->grants[i], i % 2);
  ms_world_free(w);
  ms_model_free(x->m);
  /* `one` tries members in set order, not in creation (sweep) order: with demand =
   * {R2, R1, R0} the grants go 2, 1, 2, 1, ... and Request 0 starves. */
  x = make_mutex(0.2);
  x->reverse = 1;
  w = new_world(x->m, 0.01, MS_CHOICE_FIRST, 1);
  mx_run(x, w, &r, 30.0);
  assert_int_equal(x->bad, 0);
  assert_true(x->ngrants >= 55);
  for (int i = 0; i < x->ngrants; i++) assert_int_equal(x->grants[i], 2 - i % 2);
  ms_world_free(w);
  ms_model_free(x->m);
}

typedef struct random_run {
  int grants[512];
  int ngrants;
  uint64_t hash;
} random_run;

static void random_run_once(uint64_t seed, random_run *out) {
  mutex *x = make_mutex(0.2);
  ms_world *w = new_world(x->m, 0.01, MS_CHOICE_RANDOM, seed);
  recorder r;
  mx_run(x, w, &r, 30.0);
  assert_int_equal(x->bad, 0);
  assert_int_equal(x->max_using, 1); /* `one` still grants one at a time */
  assert_true(x->ngrants >= 55 && x->ngrants <= 512);
  out->ngrants = x->ngrants;
  memcpy(out->grants, x->grants, sizeof out->grants);
  out->hash = ms_world_hash(w);
  ms_world_free(w);
  ms_model_free(x->m);
}

static void mutex_random_choice(void **state) {
  (void)state;
  static random_run a, b, c;
  random_run_once(7, &a);
  random_run_once(7, &b);
  assert_int_equal(a.ngrants, b.ngrants);
  assert_memory_equal(a.grants, b.grants, sizeof a.grants);
  assert_true(a.hash == b.hash);
  /* Every Request is served (Request 2 starves under MS_CHOICE_FIRST). */
  int count[3] = {0, 0, 0};
  for (int i = 0; i < a.ngrants; i++) count[a.grants[i]]++;
  for (int i = 0; i < 3; i++) assert_true(count[i] >= 5);
  /* Another seed, another sequence (and state). */
  random_run_once(8, &c);
  assert_true(memcmp(a.grants, c.grants, sizeof a.grants) != 0);
  assert_true(a.hash != c.hash);
}

/* --------------------------------------------------------------- springs -- */

typedef struct springs {
  ms_model *m;
  ms_type *obs, *spring, *obs_one, *spring2, *spring3;
  int once;
  int set, c, set1, c1; /* Observer, ObserverOne */
  int x, v, flip;       /* Spring */
  int a, b;
  int tr_watch, tr_ab, tr_ba, tr_one;
  int cslot, c1slot, xslot, vslot;
  ms_cid o, s[8];
  int ns;
  int flips[8];
  int bad, mixed;
  double flip_t[64];
  int nflip_t;
} springs;

static springs SP;

static int spring_flow(ms_eval *ev, const double *x, double *dx, void *user) {
  (void)ev;
  springs *s = user;
  dx[s->xslot] = x[s->vslot];
  dx[s->vslot] = -x[s->xslot];
  return 0;
}

static int spring_once_guard(ms_eval *ev, void *user) {
  springs *s = user;
  return ms_get(ev, ms_self(ev), s->once) == 0.0;
}

static int spring_once_action(ms_eval *ev, void *user) {
  springs *s = user;
  return ms_set(ev, ms_self(ev), s->once, 1.0) == MS_OK ? 0 : -1;
}

static int obs_guard(ms_eval *ev, void *user) {
  springs *s = user;
  return ms_get(ev, ms_self(ev), s->c) >= 1.0;
}

static int obs_action(ms_eval *ev, void *user) {
  springs *s = user;
  if (s->nflip_t < 64) s->flip_t[s->nflip_t] = ms_time(ev);
  s->nflip_t++;
  return ms_set(ev, ms_self(ev), s->c, 0.0) == MS_OK ? 0 : -1;
}

static int obs1_guard(ms_eval *ev, void *user) {
  springs *s = user;
  return ms_get(ev, ms_self(ev), s->c1) >= 1.0;
}

static int obs1_action(ms_eval *ev, void *user) {
  springs *s = user;
  return ms_set(ev, ms_self(ev), s->c1, 0.0) == MS_OK ? 0 : -1;
}

static springs *make_springs(void) {
  springs *s = &SP;
  memset(s, 0, sizeof *s);
  s->m = ms_model_create();
  s->spring = ms_model_add_type(s->m, "Spring", NULL);
  s->x = ms_type_add_var(s->spring, "x", MS_VAR_NUMBER, MS_ROLE_OUTPUT, MS_VAR_CONTINUOUS);
  s->v = ms_type_add_var(s->spring, "v", MS_VAR_NUMBER, MS_ROLE_OUTPUT, MS_VAR_CONTINUOUS);
  ms_type_set_var_default(s->spring, s->x, 1.0);
  s->flip = ms_type_add_event(s->spring, "flip", MS_EVENT_CLOSED);
  s->a = ms_type_add_mode(s->spring, "a");
  s->b = ms_type_add_mode(s->spring, "b");
  ms_mode_set_flow(s->spring, s->a, spring_flow, s);
  ms_mode_set_flow(s->spring, s->b, spring_flow, s);
  s->tr_ab = ms_type_add_transition(s->spring, s->a, s->b);
  ms_trans_add_event(s->spring, s->tr_ab, s->flip);
  s->tr_ba = ms_type_add_transition(s->spring, s->b, s->a);
  ms_trans_add_event(s->spring, s->tr_ba, s->flip);

  /* A subtype: inherits x, v and flip (same indices), has modes of its own. */
  s->spring2 = ms_model_add_type(s->m, "HeavySpring", s->spring);
  int p = ms_type_add_mode(s->spring2, "p"), q = ms_type_add_mode(s->spring2, "q");
  int r = ms_type_add_mode(s->spring2, "r");
  ms_mode_set_flow(s->spring2, p, spring_flow, s);
  ms_mode_set_flow(s->spring2, q, spring_flow, s);
  ms_mode_set_flow(s->spring2, r, spring_flow, s);
  int tr = ms_type_add_transition(s->spring2, p, q);
  ms_trans_add_event(s->spring2, tr, s->flip);
  tr = ms_type_add_transition(s->spring2, q, r);
  ms_trans_add_event(s->spring2, tr, s->flip);
  tr = ms_type_add_transition(s->spring2, r, p);
  ms_trans_add_event(s->spring2, tr, s->flip);

  /* A subtype with one lone edge taken once (once := 1), from outside any sync. */
  s->spring3 = ms_model_add_type(s->m, "OnceSpring", s->spring);
  s->once = ms_type_add_var(s->spring3, "once", MS_VAR_NUMBER, MS_ROLE_STATE, 0);
  int a3 = ms_type_add_mode(s->spring3, "a"), b3 = ms_type_add_mode(s->spring3, "b");
  ms_mode_set_flow(s->spring3, a3, spring_flow, s);
  ms_mode_set_flow(s->spring3, b3, spring_flow, s);
  tr = ms_type_add_transition(s->spring3, a3, b3);
  ms_trans_add_event(s->spring3, tr, s->flip);
  tr = ms_type_add_transition(s->spring3, b3, a3);
  ms_trans_add_event(s->spring3, tr, s->flip);
  tr = ms_type_add_transition(s->spring3, a3, a3);
  ms_trans_set_guard(s->spring3, tr, spring_once_guard, s);
  ms_trans_set_action(s->spring3, tr, spring_once_action, s);

  s->obs = ms_model_add_type(s->m, "Observer", NULL);
  s->set = ms_type_add_var(s->obs, "springs", MS_VAR_SET, MS_ROLE_STATE, 0);
  ms_type_set_var_target(s->obs, s->set, s->spring);
  s->c = ms_type_add_var(s->obs, "c", MS_VAR_NUMBER, MS_ROLE_STATE, MS_VAR_CONTINUOUS);
  int watch = ms_type_add_mode(s->obs, "watch");
  ms_mode_set_flow(s->obs, watch, timer_flow, &s->cslot);
  s->tr_watch = ms_type_add_transition(s->obs, watch, watch);
  ms_trans_add_sync_set(s->obs, s->tr_watch, s->set, s->flip, MS_SYNC_ALL, -1);
  ms_trans_set_guard(s->obs, s->tr_watch, obs_guard, s);
  ms_trans_set_action(s->obs, s->tr_watch, obs_action, s);

  /* The same observer with `one`, for the empty-set rule. */
  s->obs_one = ms_model_add_type(s->m, "ObserverOne", NULL);
  s->set1 = ms_type_add_var(s->obs_one, "springs", MS_VAR_SET, MS_ROLE_STATE, 0);
  ms_type_set_var_target(s->obs_one, s->set1, s->spring);
  s->c1 = ms_type_add_var(s->obs_one, "c", MS_VAR_NUMBER, MS_ROLE_STATE, MS_VAR_CONTINUOUS);
  int w1 = ms_type_add_mode(s->obs_one, "watch");
  ms_mode_set_flow(s->obs_one, w1, timer_flow, &s->c1slot);
  s->tr_one = ms_type_add_transition(s->obs_one, w1, w1);
  ms_trans_add_sync_set(s->obs_one, s->tr_one, s->set1, s->flip, MS_SYNC_ONE, 0);
  ms_trans_set_guard(s->obs_one, s->tr_one, obs1_guard, s);
  ms_trans_set_action(s->obs_one, s->tr_one, obs1_action, s);

  assert_int_equal(ms_model_finalize(s->m, NULL), MS_OK);
  s->cslot = ms_type_var_slot(s->obs, s->c);
  s->c1slot = ms_type_var_slot(s->obs_one, s->c1);
  s->xslot = ms_type_var_slot(s->spring, s->x);
  s->vslot = ms_type_var_slot(s->spring, s->v);
  return s;
}

static void sp_check(recorder *r, void *user) {
  springs *s = user;
  int nspring = 0;
  assert_true(r->n <= MAXC);
  for (int i = 0; i < r->n; i++)
    if (r->e[i].type == s->spring) {
      nspring++;
      for (int k = 0; k < s->ns; k++)
        if (ms_cid_eq(r->e[i].c, s->s[k])) s->flips[k]++;
    }
  /* A spring never flips alone: only with the observer and every other spring. */
  if (nspring && !(rec_find(r, s->obs, s->tr_watch) && r->size == 1 + s->ns)) s->bad++;
  if (rec_find(r, s->obs, s->tr_watch) && nspring != s->ns) s->bad++;
}

static void sp_same_mode(ms_world *w, void *user) {
  springs *s = user;
  for (int k = 1; k < s->ns; k++)
    if (ms_world_mode(w, s->s[k]) != ms_world_mode(w, s->s[0])) s->mixed++;
}

static int sp_after_step(ms_world *w, void *user) {
  sp_same_mode(w, user);
  return 0;
}

/* Three springs under an observer whose `springs:flip(all)` edge fires when c >= 1.
 * Known answer: the springs' unguarded flip edges are closed events referenced by the
 * observer, so they wait for it; at each observer edge (c reaches 1 at t = 1, 2, ...,
 * to rounding) all three flip together with it (collective size 4). In 10.05 s:
 * 10 collectives, 10 flips per spring, modes always equal. The continuous state is
 * untouched by the flips: x(t) = cos t for x(0) = 1, v(0) = 0 (RK4, h = 0.05: error
 * about h^4 t / 120 < 1e-6). */
static void all_flips_together(void **state) {
  (void)state;
  springs *s = make_springs();
  ms_world *w = new_world(s->m, 0.05, MS_CHOICE_FIRST, 1);
  recorder r;
  memset(&r, 0, sizeof r);
  r.check = sp_check;
  r.after_collective = sp_same_mode;
  r.after_step = sp_after_step;
  r.user = s;
  rec_install(&r, w);
  assert_int_equal(ms_world_create_component(w, s->obs, &s->o), MS_OK);
  s->ns = 3;
  for (int k = 0; k < s->ns; k++) {
    assert_int_equal(ms_world_create_component(w, s->spring, &s->s[k]), MS_OK);
    assert_int_equal(ms_world_set_add(w, s->o, s->set, s->s[k]), MS_OK);
  }
  assert_int_equal(ms_world_run_until(w, 10.05), MS_OK);
  assert_int_equal(s->bad, 0);
  assert_int_equal(s->mixed, 0);
  assert_int_equal(r.ncollectives, 10);
  for (int k = 0; k < s->ns; k++) assert_int_equal(s->flips[k], 10);
  for (int i = 0; i < 10; i++)
    assert_true(fabs(s->flip_t[i] - (i + 1)) < 0.05 * (i + 1) + 1e-9);
  assert_int_equal(ms_world_transitions(w), 40);
  assert_true(fabs(ms_world_get(w, s->s[0], s->x) - cos(10.05)) < 1e-6);
  ms_world_free(w);
  ms_model_free(s->m);
}

static void sub_check(recorder *r, void *user) {
  springs *s = user;
  if (r->size != 3 || !rec_find(r, s->obs, s->tr_watch) || !rec_find(r, s->spring, -1) ||
      !rec_find(r, s->spring2, -1))
    s->bad++;
}

/* The set holds a Spring and a HeavySpring (subtype of Spring, three modes p -> q ->
 * r -> p on flip): `all` takes both with the observer, collective size 3, every
 * second. In 10.05 s: 10 collectives; the Spring ends in mode a (10 flips, even), the
 * HeavySpring in mode q (10 mod 3 = 1 step past p). */
static void all_over_subtypes(void **state) {
  (void)state;
  springs *s = make_springs();
  ms_world *w = new_world(s->m, 0.05, MS_CHOICE_FIRST, 1);
  recorder r;
  memset(&r, 0, sizeof r);
  r.check = sub_check;
  r.user = s;
  rec_install(&r, w);
  ms_cid a, b;
  assert_int_equal(ms_world_create_component(w, s->obs, &s->o), MS_OK);
  assert_int_equal(ms_world_create_component(w, s->spring, &a), MS_OK);
  assert_int_equal(ms_world_create_component(w, s->spring2, &b), MS_OK);
  assert_int_equal(ms_world_set_add(w, s->o, s->set, a), MS_OK);
  assert_int_equal(ms_world_set_add(w, s->o, s->set, b), MS_OK);
  assert_int_equal(ms_world_run_until(w, 10.05), MS_OK);
  assert_int_equal(s->bad, 0);
  assert_int_equal(r.ncollectives, 10);
  assert_int_equal(ms_world_mode(w, a), s->a);
  assert_int_equal(ms_world_mode(w, b), ms_type_find_mode(s->spring2, "q"));
  /* The inherited continuous state flows like the parent's: x = cos t. */
  assert_true(fabs(ms_world_get(w, b, s->x) - cos(10.05)) < 1e-6);
  ms_world_free(w);
  ms_model_free(s->m);
}

/* An observer's `all` over 1500 springs (SHIFT-NOTES' fleet benchmark has 1000
 * vehicles under one clock) with the default limits: each second is one collective
 * transition of 1501 component transitions, and at t = 0 every spring also takes a
 * lone edge (1500 independent transitions in one phase). Neither is a loop at one
 * instant: no component transitions more than twice per instant. Known answer: 3
 * collectives of size 1501 in 3.05 s, MS_OK. While a loop of one component (SHIFT's
 * tank_monit, tested in test_numerics.c) must still stop the world. */
typedef struct big {
  int n1501;
} big;

static void big_check(recorder *r, void *user) {
  big *b = user;
  b->n1501 += r->size == 1501;
}

static void all_over_1500_members(void **state) {
  (void)state;
  springs *s = make_springs();
  ms_world *w = new_world(s->m, 0.05, MS_CHOICE_FIRST, 1);
  static big b;
  memset(&b, 0, sizeof b);
  recorder r;
  memset(&r, 0, sizeof r);
  r.check = big_check;
  r.user = &b;
  rec_install(&r, w);
  assert_int_equal(ms_world_create_component(w, s->obs, &s->o), MS_OK);
  for (int k = 0; k < 1500; k++) {
    ms_cid c;
    assert_int_equal(ms_world_create_component(w, s->spring3, &c), MS_OK);
    assert_int_equal(ms_world_set_add(w, s->o, s->set, c), MS_OK);
  }
  assert_int_equal(ms_world_run_until(w, 3.05), MS_OK);
  assert_int_equal(b.n1501, 3);
  assert_int_equal(ms_world_transitions(w), 1500 + 3 * 1501);
  ms_world_free(w);
  ms_model_free(s->m);
}

/* An empty set allows `all` (the observer alone fires every second: 10 times in
 * 10.05 s, collective size 1) and blocks `one` (never fires). */
static void empty_set_all_allows_one_blocks(void **state) {
  (void)state;
  springs *s = make_springs();
  ms_world *w = new_world(s->m, 0.05, MS_CHOICE_FIRST, 1);
  recorder r;
  memset(&r, 0, sizeof r);
  rec_install(&r, w);
  ms_cid o1;
  assert_int_equal(ms_world_create_component(w, s->obs, &s->o), MS_OK);
  assert_int_equal(ms_world_create_component(w, s->obs_one, &o1), MS_OK);
  assert_int_equal(ms_world_run_until(w, 10.05), MS_OK);
  assert_int_equal(s->nflip_t, 10);
  assert_int_equal(r.ncollectives, 10);
  assert_int_equal(ms_world_transitions(w), 10);
  /* ObserverOne's timer was never reset: it ran the whole 10.05 s. */
  assert_true(fabs(ms_world_get(w, o1, s->c1) - 10.05) < 1e-9);
  ms_world_free(w);
  ms_model_free(s->m);
}

/* ------------------------------------------------- all with a lame member -- */

typedef struct lame {
  ms_model *m;
  ms_type *twin, *lame, *obs, *mute;
  int flip, ack, peer, set, set1, c, lc, cs, lcs;
  int a, fixed;
  int bad;
} lame;

static lame LM;

static int lame_c_flow(ms_eval *ev, const double *x, double *dx, void *user) {
  (void)ev;
  (void)x;
  dx[((lame *)user)->lcs] = 1.0;
  return 0;
}

static int lame_obs_flow(ms_eval *ev, const double *x, double *dx, void *user) {
  (void)ev;
  (void)x;
  dx[((lame *)user)->cs] = 1.0;
  return 0;
}

static int lame_fix_guard(ms_eval *ev, void *user) {
  return ms_get(ev, ms_self(ev), ((lame *)user)->lc) >= 2.0;
}

static int lame_obs_guard(ms_eval *ev, void *user) {
  return ms_get(ev, ms_self(ev), ((lame *)user)->c) >= 1.0;
}

static int lame_obs_reset(ms_eval *ev, void *user) {
  return ms_set(ev, ms_self(ev), ((lame *)user)->c, 0.0) == MS_OK ? 0 : -1;
}

static void lame_check(recorder *r, void *user) {
  lame *L = user;
  if (rec_find(r, L->obs, -1) ? r->size != 26 : !(r->size == 1 && rec_find(r, L->lame, -1)))
    L->bad++;
}

/* An Observer's {s:flip(all)} edge (guard c >= 1, c := 0) over 24 Twins and one Lame
 * (a subtype of Twin). Each Twin has two flip edges from mode a: a -> b {flip,
 * peer:ack} first, whose peer (a Mute) has no ack edge, and a -> a {flip}. The Lame has
 * no flip edge until its timer reaches 2 (lame -> fixed; fixed -> fixed {flip}).
 * Known answer, from the rules: the observer is blocked until t = 2 (not an error:
 * MS_OK), then fires at t = 2, 3, 4 (to a step) with all 25 members, collective size
 * 26, every Twin taking a -> a (its first edge cannot complete), so all stay in a.
 * A search that retries every combination of the Twins' two edges before giving up on
 * the Lame explores 2^24 alternatives and stops the world with MS_ERR_LIMIT. */
static void lame_run(int with_one) {
  lame *L = &LM;
  memset(L, 0, sizeof *L);
  L->m = ms_model_create();
  L->mute = ms_model_add_type(L->m, "Mute", NULL);
  L->ack = ms_type_add_event(L->mute, "ack", MS_EVENT_CLOSED);
  ms_type_add_mode(L->mute, "silent");
  L->twin = ms_model_add_type(L->m, "Twin", NULL);
  L->flip = ms_type_add_event(L->twin, "flip", MS_EVENT_CLOSED);
  L->peer = ms_type_add_var(L->twin, "peer", MS_VAR_LINK, MS_ROLE_STATE, 0);
  ms_type_set_var_target(L->twin, L->peer, L->mute);
  L->a = ms_type_add_mode(L->twin, "a");
  int b = ms_type_add_mode(L->twin, "b");
  int t = ms_type_add_transition(L->twin, L->a, b);
  ms_trans_add_event(L->twin, t, L->flip);
  ms_trans_add_sync_link(L->twin, t, L->peer, L->ack);
  t = ms_type_add_transition(L->twin, L->a, L->a);
  ms_trans_add_event(L->twin, t, L->flip);
  t = ms_type_add_transition(L->twin, b, L->a);
  ms_trans_add_event(L->twin, t, L->flip);
  L->lame = ms_model_add_type(L->m, "Lame", L->twin);
  L->lc = ms_type_add_var(L->lame, "c", MS_VAR_NUMBER, MS_ROLE_STATE, MS_VAR_CONTINUOUS);
  int lm = ms_type_add_mode(L->lame, "lame");
  L->fixed = ms_type_add_mode(L->lame, "fixed");
  ms_mode_set_flow(L->lame, lm, lame_c_flow, L);
  ms_mode_set_flow(L->lame, L->fixed, lame_c_flow, L);
  t = ms_type_add_transition(L->lame, lm, L->fixed);
  ms_trans_set_guard(L->lame, t, lame_fix_guard, L);
  t = ms_type_add_transition(L->lame, L->fixed, L->fixed);
  ms_trans_add_event(L->lame, t, L->flip);
  L->obs = ms_model_add_type(L->m, "Observer", NULL);
  L->set = ms_type_add_var(L->obs, "s", MS_VAR_SET, MS_ROLE_STATE, 0);
  ms_type_set_var_target(L->obs, L->set, L->twin);
  L->c = ms_type_add_var(L->obs, "c", MS_VAR_NUMBER, MS_ROLE_STATE, MS_VAR_CONTINUOUS);
  int om = ms_type_add_mode(L->obs, "w");
  ms_mode_set_flow(L->obs, om, lame_obs_flow, L);
  t = ms_type_add_transition(L->obs, om, om);
  ms_trans_add_sync_set(L->obs, t, L->set, L->flip, MS_SYNC_ALL, -1);
  if (with_one) {
    L->set1 = ms_type_add_var(L->obs, "q", MS_VAR_SET, MS_ROLE_STATE, 0);
    ms_type_set_var_target(L->obs, L->set1, L->twin);
    ms_trans_add_sync_set(L->obs, t, L->set1, L->flip, MS_SYNC_ONE, 0);
  }
  ms_trans_set_guard(L->obs, t, lame_obs_guard, L);
  ms_trans_set_action(L->obs, t, lame_obs_reset, L);
  assert_int_equal(ms_model_finalize(L->m, NULL), MS_OK);
  L->cs = ms_type_var_slot(L->obs, L->c);
  L->lcs = ms_type_var_slot(L->lame, L->lc);

  ms_world *w = new_world(L->m, 0.05, MS_CHOICE_FIRST, 1);
  recorder r;
  memset(&r, 0, sizeof r);
  r.check = lame_check;
  r.user = L;
  rec_install(&r, w);
  ms_cid o, mute, tw[24], lc;
  assert_int_equal(ms_world_create_component(w, L->obs, &o), MS_OK);
  assert_int_equal(ms_world_create_component(w, L->mute, &mute), MS_OK);
  for (int i = 0; i < 24; i++) {
    assert_int_equal(ms_world_create_component(w, L->twin, &tw[i]), MS_OK);
    assert_int_equal(ms_world_set_link(w, tw[i], L->peer, mute), MS_OK);
    assert_int_equal(ms_world_set_add(w, o, L->set, tw[i]), MS_OK);
  }
  assert_int_equal(ms_world_create_component(w, L->lame, &lc), MS_OK);
  assert_int_equal(ms_world_set_add(w, o, with_one ? L->set1 : L->set, lc), MS_OK);
  ms_cid lc2 = lc;
  if (with_one) {
    assert_int_equal(ms_world_create_component(w, L->lame, &lc2), MS_OK);
    assert_int_equal(ms_world_set_add(w, o, L->set1, lc2), MS_OK);
  }
  assert_int_equal(ms_world_run_until(w, 1.9), MS_OK);
  assert_int_equal(ms_world_transitions(w), 0);
  assert_int_equal(ms_world_run_until(w, 4.3), MS_OK);
  assert_int_equal(L->bad, 0);
  /* lame -> fixed (once per Lame), then three flips */
  assert_int_equal(r.ncollectives, (with_one ? 2 : 1) + 3);
  for (int i = 0; i < 24; i++) assert_int_equal(ms_world_mode(w, tw[i]), L->a);
  assert_int_equal(ms_world_mode(w, lc), L->fixed);
  assert_int_equal(ms_world_mode(w, lc2), L->fixed);
  ms_world_free(w);
  ms_model_free(L->m);
}

static void all_blocked_by_one_member(void **state) {
  (void)state;
  lame_run(0);
}

/* The same observer with a second item {q:flip(one:p)} over two Lames (the `all` set
 * holds the 24 Twins only): blocked until t = 2 while no member of q has a flip edge,
 * then fires with one of them (collective size 1 + 24 + 1 = 26). Without giving up on
 * a `one` whose every member lacks an edge, the search retries 2^24 combinations of
 * the Twins first. */
static void all_then_one_blocked(void **state) {
  (void)state;
  lame_run(1);
}

/* ------------------------------------------------------- blocked syncs -- */

typedef struct pingm {
  ms_model *m;
  ms_type *target, *pinger, *lonely;
  int tt, ping; /* Target */
  int quiet, loud, done;
  int tr_loud, tr_ping;
  int b; /* Pinger link */
  int tr_pinger;
  int tr_lonely;
  int ttslot;
} pingm;

static pingm PM;

static int loud_guard(ms_eval *ev, void *user) {
  pingm *p = user;
  return ms_get(ev, ms_self(ev), p->tt) >= 1.0;
}

static pingm *make_ping(void) {
  pingm *p = &PM;
  memset(p, 0, sizeof *p);
  p->m = ms_model_create();
  p->target = ms_model_add_type(p->m, "Target", NULL);
  p->tt = ms_type_add_var(p->target, "t", MS_VAR_NUMBER, MS_ROLE_STATE, MS_VAR_CONTINUOUS);
  p->ping = ms_type_add_event(p->target, "ping", MS_EVENT_OPEN);
  p->quiet = ms_type_add_mode(p->target, "quiet");
  p->loud = ms_type_add_mode(p->target, "loud");
  p->done = ms_type_add_mode(p->target, "done");
  for (int k = 0; k < 3; k++) ms_mode_set_flow(p->target, k, timer_flow, &p->ttslot);
  p->tr_loud = ms_type_add_transition(p->target, p->quiet, p->loud);
  ms_trans_set_guard(p->target, p->tr_loud, loud_guard, p);
  p->tr_ping = ms_type_add_transition(p->target, p->loud, p->done);
  ms_trans_add_event(p->target, p->tr_ping, p->ping);

  p->pinger = ms_model_add_type(p->m, "Pinger", NULL);
  p->b = ms_type_add_var(p->pinger, "b", MS_VAR_LINK, MS_ROLE_STATE, 0);
  ms_type_set_var_target(p->pinger, p->b, p->target);
  int idle = ms_type_add_mode(p->pinger, "idle");
  int pdone = ms_type_add_mode(p->pinger, "done");
  p->tr_pinger = ms_type_add_transition(p->pinger, idle, pdone);
  ms_trans_add_sync_link(p->pinger, p->tr_pinger, p->b, p->ping);

  /* An open event nobody synchronises with. */
  p->lonely = ms_model_add_type(p->m, "Lonely", NULL);
  int e = ms_type_add_event(p->lonely, "e", MS_EVENT_OPEN);
  int l0 = ms_type_add_mode(p->lonely, "l0");
  int l1 = ms_type_add_mode(p->lonely, "l1");
  p->tr_lonely = ms_type_add_transition(p->lonely, l0, l1);
  ms_trans_add_event(p->lonely, p->tr_lonely, e);
  assert_int_equal(ms_model_finalize(p->m, NULL), MS_OK);
  p->ttslot = ms_type_var_slot(p->target, p->tt);
  return p;
}

typedef struct ping_log {
  pingm *p;
  double t_loud, t_ping;
  int ping_size;
  int n;
} ping_log;

static void ping_check(recorder *r, void *user) {
  ping_log *g = user;
  pingm *p = g->p;
  g->n++;
  if (rec_find(r, p->target, p->tr_loud)) g->t_loud = r->t;
  if (rec_find(r, p->pinger, -1)) {
    g->t_ping = r->t;
    g->ping_size = r->size;
    assert_non_null(rec_find(r, p->target, p->tr_ping));
  }
}

/* Target T has a ping edge only in mode loud, entered when its timer reaches 1 (at
 * t = 1 to rounding, h = 0.05). Pinger P0 (b = T) has an unguarded {b:ping} edge:
 * it cannot complete while T is quiet, and fires with T's loud -> done as soon as T is
 * loud, at the same instant (collective size 2). Pinger P1 has b = nil: blocked for
 * ever. Lonely's edge labelled with its open event e has no partner: never fires. So
 * exactly 3 component transitions in 2 s, none before t = 1. */
static void blocked_synchronisations(void **state) {
  (void)state;
  pingm *p = make_ping();
  ms_world *w = new_world(p->m, 0.05, MS_CHOICE_FIRST, 1);
  ping_log g = {p, -1, -1, 0, 0};
  recorder r;
  memset(&r, 0, sizeof r);
  r.check = ping_check;
  r.user = &g;
  rec_install(&r, w);
  ms_cid t0, p0, p1, lo;
  assert_int_equal(ms_world_create_component(w, p->target, &t0), MS_OK);
  assert_int_equal(ms_world_create_component(w, p->pinger, &p0), MS_OK);
  assert_int_equal(ms_world_create_component(w, p->pinger, &p1), MS_OK);
  assert_int_equal(ms_world_create_component(w, p->lonely, &lo), MS_OK);
  assert_int_equal(ms_world_set_link(w, p0, p->b, t0), MS_OK);
  assert_int_equal(ms_world_run_until(w, 0.9), MS_OK);
  assert_int_equal(ms_world_transitions(w), 0);
  assert_int_equal(ms_world_run_until(w, 2.0), MS_OK);
  assert_int_equal(ms_world_transitions(w), 3);
  assert_int_equal(g.n, 2);
  assert_true(g.t_loud >= 1.0 - 1e-9 && g.t_loud <= 1.05 + 1e-9);
  assert_true(g.t_ping == g.t_loud);
  assert_int_equal(g.ping_size, 2);
  assert_int_equal(ms_world_mode(w, p0), 1);
  assert_int_equal(ms_world_mode(w, p1), 0);
  assert_int_equal(ms_world_mode(w, lo), 0);
  assert_int_equal(ms_world_mode(w, t0), p->done);
  ms_world_free(w);
  ms_model_free(p->m);
}

/* ------------------------------------------------------------ event ties -- */

typedef struct tiem {
  ms_model *m;
  ms_type *A, *B, *binder;
  int e, f, c, cslot;
  int tr_a, tr_b;
  int ba, bb; /* Binder links */
  double t_a, t_b, c_at_b;
  int size_a, size_b;
} tiem;

static tiem TM;

static int b_guard(ms_eval *ev, void *user) {
  tiem *x = user;
  return ms_get(ev, ms_self(ev), x->c) >= 0.5;
}

static int b_action(ms_eval *ev, void *user) {
  tiem *x = user;
  x->c_at_b = ms_get(ev, ms_self(ev), x->c);
  return 0;
}

/* Binder's setup: creates A and B and ties A:e <-> B:f (SHIFT's connect clause). */
static int binder_setup(ms_eval *ev, void *user) {
  tiem *x = user;
  ms_cid a, b;
  if (ms_create(ev, x->A, &a) || ms_create(ev, x->B, &b)) return -1;
  ms_set_link(ev, ms_self(ev), x->ba, a);
  ms_set_link(ev, ms_self(ev), x->bb, b);
  return ms_tie_events(ev, a, x->e, b, x->f) == MS_OK ? 0 : -1;
}

static tiem *make_tie(void) {
  tiem *x = &TM;
  memset(x, 0, sizeof *x);
  x->m = ms_model_create();
  x->A = ms_model_add_type(x->m, "A", NULL);
  x->e = ms_type_add_event(x->A, "e", MS_EVENT_CLOSED);
  int a0 = ms_type_add_mode(x->A, "a0"), a1 = ms_type_add_mode(x->A, "a1");
  x->tr_a = ms_type_add_transition(x->A, a0, a1);
  ms_trans_add_event(x->A, x->tr_a, x->e);
  x->B = ms_model_add_type(x->m, "B", NULL);
  x->c = ms_type_add_var(x->B, "c", MS_VAR_NUMBER, MS_ROLE_STATE, MS_VAR_CONTINUOUS);
  x->f = ms_type_add_event(x->B, "f", MS_EVENT_CLOSED);
  int b0 = ms_type_add_mode(x->B, "b0"), b1 = ms_type_add_mode(x->B, "b1");
  ms_mode_set_flow(x->B, b0, timer_flow, &x->cslot);
  ms_mode_set_flow(x->B, b1, timer_flow, &x->cslot);
  x->tr_b = ms_type_add_transition(x->B, b0, b1);
  ms_trans_add_event(x->B, x->tr_b, x->f);
  ms_trans_set_guard(x->B, x->tr_b, b_guard, x);
  ms_trans_set_action(x->B, x->tr_b, b_action, x);
  x->binder = ms_model_add_type(x->m, "Binder", NULL);
  x->ba = ms_type_add_var(x->binder, "a", MS_VAR_LINK, MS_ROLE_STATE, 0);
  x->bb = ms_type_add_var(x->binder, "b", MS_VAR_LINK, MS_ROLE_STATE, 0);
  ms_type_set_setup(x->binder, binder_setup, x);
  assert_int_equal(ms_model_finalize(x->m, NULL), MS_OK);
  x->cslot = ms_type_var_slot(x->B, x->c);
  return x;
}

static void tie_check(recorder *r, void *user) {
  tiem *x = user;
  if (rec_find(r, x->A, x->tr_a)) {
    x->t_a = r->t;
    x->size_a = r->size;
  }
  if (rec_find(r, x->B, x->tr_b)) {
    x->t_b = r->t;
    x->size_b = r->size;
  }
}

static void tie_run(tiem *x, int how, ms_cid *a, ms_cid *b) {
  ms_world *w = new_world(x->m, 0.05, MS_CHOICE_FIRST, 1);
  recorder r;
  memset(&r, 0, sizeof r);
  r.check = tie_check;
  r.user = x;
  rec_install(&r, w);
  x->t_a = x->t_b = -1;
  x->size_a = x->size_b = 0;
  if (how == 2) {
    ms_cid bd;
    assert_int_equal(ms_world_create_component(w, x->binder, &bd), MS_OK);
    *a = ms_world_get_link(w, bd, x->ba);
    *b = ms_world_get_link(w, bd, x->bb);
    assert_true(ms_world_is_alive(w, *a) && ms_world_is_alive(w, *b));
  } else {
    assert_int_equal(ms_world_create_component(w, x->A, a), MS_OK);
    assert_int_equal(ms_world_create_component(w, x->B, b), MS_OK);
    if (how == 1) assert_int_equal(ms_world_tie_events(w, *a, x->e, *b, x->f), MS_OK);
  }
  assert_int_equal(ms_world_run_until(w, 1.0), MS_OK);
  assert_int_equal(ms_world_mode(w, *a), 1);
  assert_int_equal(ms_world_mode(w, *b), 1);
  ms_world_free(w);
}

/* A's unguarded {e} edge and B's {f} edge, guarded by c >= 0.5 (timer), both closed.
 * Untied, A goes at t = 0 and B alone at its guard time. Tied (e <-> f, from outside
 * with ms_world_tie_events or from a setup with ms_tie_events) A waits for B: both fire
 * in one collective of size 2 at B's guard time, the first step end with c >= 0.5
 * (t in [0.5, 0.55], and c one step earlier below 0.5). */
static void event_ties(void **state) {
  (void)state;
  tiem *x = make_tie();
  ms_cid a, b;
  tie_run(x, 0, &a, &b);
  assert_true(x->t_a == 0.0);
  assert_int_equal(x->size_a, 1);
  assert_int_equal(x->size_b, 1);
  assert_true(x->t_b >= 0.5 - 1e-9 && x->t_b <= 0.55 + 1e-9);
  for (int how = 1; how <= 2; how++) {
    tie_run(x, how, &a, &b);
    assert_true(x->t_a == x->t_b);
    assert_int_equal(x->size_a, 2);
    assert_int_equal(x->size_b, 2);
    assert_true(x->t_b >= 0.5 - 1e-9 && x->t_b <= 0.55 + 1e-9);
    assert_true(x->c_at_b >= 0.5 && x->c_at_b - 0.05 < 0.5);
  }
  ms_model_free(x->m);
}

/* --------------------------------------------------------------- platoon -- */

typedef struct platoon {
  ms_model *m;
  ms_type *veh;
  int ahead, leader, follower, behind, c, join_at;
  int cslot;
  int L, F;
  int tr_join, tr_accL, tr_accF;
  double join_t[4];
  int njoin;
} platoon;

static platoon PL;

static int join_guard(ms_eval *ev, void *user) {
  platoon *p = user;
  ms_cid s = ms_self(ev);
  return ms_get(ev, s, p->c) >= ms_get(ev, s, p->join_at);
}

/* leader := if leader(ahead) = nil then ahead else leader(ahead) */
static int join_action(ms_eval *ev, void *user) {
  platoon *p = user;
  ms_cid s = ms_self(ev);
  ms_cid ah = ms_get_link(ev, s, p->ahead);
  ms_cid la = ms_get_link(ev, ah, p->leader);
  if (p->njoin < 4) p->join_t[p->njoin] = ms_time(ev);
  p->njoin++;
  return ms_set_link(ev, s, p->leader, ms_cid_is_nil(la) ? ah : la) == MS_OK ? 0 : -1;
}

static int accept_action(ms_eval *ev, void *user) {
  platoon *p = user;
  ms_cid x = ms_get_temp(ev, 0);
  if (ms_cid_is_nil(x)) return ms_fail(ev, MS_ERR_NIL, "no joiner bound");
  return ms_set_link(ev, ms_self(ev), p->follower, x) == MS_OK ? 0 : -1;
}

static platoon *make_platoon(void) {
  platoon *p = &PL;
  memset(p, 0, sizeof *p);
  p->m = ms_model_create();
  ms_type *v = p->veh = ms_model_add_type(p->m, "Vehicle", NULL);
  p->ahead = ms_type_add_var(v, "ahead", MS_VAR_LINK, MS_ROLE_STATE, 0);
  p->leader = ms_type_add_var(v, "leader", MS_VAR_LINK, MS_ROLE_STATE, 0);
  p->follower = ms_type_add_var(v, "follower", MS_VAR_LINK, MS_ROLE_STATE, 0);
  p->behind = ms_type_add_var(v, "behind", MS_VAR_SET, MS_ROLE_STATE, 0);
  p->c = ms_type_add_var(v, "c", MS_VAR_NUMBER, MS_ROLE_STATE, MS_VAR_CONTINUOUS);
  p->join_at = ms_type_add_var(v, "join_at", MS_VAR_NUMBER, MS_ROLE_STATE, 0);
  ms_type_set_var_default(v, p->join_at, 1e9);
  ms_type_set_var_target(v, p->ahead, v);
  ms_type_set_var_target(v, p->leader, v);
  ms_type_set_var_target(v, p->follower, v);
  ms_type_set_var_target(v, p->behind, v);
  int join = ms_type_add_event(v, "join", MS_EVENT_OPEN);
  p->L = ms_type_add_mode(v, "Leader");
  p->F = ms_type_add_mode(v, "Follower");
  ms_mode_set_flow(v, p->L, timer_flow, &p->cslot);
  ms_mode_set_flow(v, p->F, timer_flow, &p->cslot);
  p->tr_join = ms_type_add_transition(v, p->L, p->F);
  ms_trans_add_event(v, p->tr_join, join);
  ms_trans_set_guard(v, p->tr_join, join_guard, p);
  ms_trans_set_action(v, p->tr_join, join_action, p);
  p->tr_accL = ms_type_add_transition(v, p->L, p->L);
  ms_trans_add_sync_set(v, p->tr_accL, p->behind, join, MS_SYNC_ONE, 0);
  ms_trans_set_action(v, p->tr_accL, accept_action, p);
  p->tr_accF = ms_type_add_transition(v, p->F, p->F);
  ms_trans_add_sync_set(v, p->tr_accF, p->behind, join, MS_SYNC_ONE, 0);
  ms_trans_set_action(v, p->tr_accF, accept_action, p);
  assert_int_equal(ms_model_finalize(p->m, NULL), MS_OK);
  p->cslot = ms_type_var_slot(v, p->c);
  return p;
}

/* V1 behind V0, V2 behind V1. V1's join (open) needs a partner: V0's accepting edge
 * {behind:join(one:x)}, whose set holds V1; V1 becomes Follower with leader = V0
 * (leader(V0) is nil) and V0.follower = V1, at the first step end with c >= 0.5.
 * Then V2 joins at c >= 1.0 with V1 (now Follower, accepting from Follower): V2.leader
 * = leader(V1) = V0, V1.follower = V2. Two collectives of two component transitions
 * each: 4 transitions, none after t = 1.05; V0 never joins (join_at = 1e9). */
static void platoon_join(void **state) {
  (void)state;
  platoon *p = make_platoon();
  ms_world *w = new_world(p->m, 0.05, MS_CHOICE_FIRST, 1);
  recorder r;
  memset(&r, 0, sizeof r);
  rec_install(&r, w);
  ms_cid v[3];
  for (int i = 0; i < 3; i++)
    assert_int_equal(ms_world_create_component(w, p->veh, &v[i]), MS_OK);
  for (int i = 1; i < 3; i++) {
    assert_int_equal(ms_world_set_link(w, v[i], p->ahead, v[i - 1]), MS_OK);
    assert_int_equal(ms_world_set_add(w, v[i - 1], p->behind, v[i]), MS_OK);
  }
  assert_int_equal(ms_world_set(w, v[1], p->join_at, 0.5), MS_OK);
  assert_int_equal(ms_world_set(w, v[2], p->join_at, 1.0), MS_OK);
  assert_int_equal(ms_world_run_until(w, 3.0), MS_OK);
  assert_int_equal(ms_world_mode(w, v[0]), p->L);
  assert_int_equal(ms_world_mode(w, v[1]), p->F);
  assert_int_equal(ms_world_mode(w, v[2]), p->F);
  assert_true(ms_cid_is_nil(ms_world_get_link(w, v[0], p->leader)));
  assert_true(ms_cid_eq(ms_world_get_link(w, v[0], p->follower), v[1]));
  assert_true(ms_cid_eq(ms_world_get_link(w, v[1], p->leader), v[0]));
  assert_true(ms_cid_eq(ms_world_get_link(w, v[1], p->follower), v[2]));
  assert_true(ms_cid_eq(ms_world_get_link(w, v[2], p->leader), v[0]));
  assert_true(ms_cid_is_nil(ms_world_get_link(w, v[2], p->follower)));
  assert_int_equal(ms_world_transitions(w), 4);
  assert_int_equal(r.ncollectives, 2);
  assert_int_equal(p->njoin, 2);
  assert_true(p->join_t[0] >= 0.5 - 1e-9 && p->join_t[0] <= 0.55 + 1e-9);
  assert_true(p->join_t[1] >= 1.0 - 1e-9 && p->join_t[1] <= 1.05 + 1e-9);
  ms_world_free(w);
  ms_model_free(p->m);
}

/* ----------------------------------------------------------- exists binds -- */

typedef struct exm {
  int near, front, v, slow;
} exm;

/* when exists c in near : v(c) < 5  (binds c to temporary 0 for the action) */
static int ex_guard(ms_eval *ev, void *user) {
  exm *x = user;
  ms_cid me = ms_self(ev);
  for (size_t i = 0; i < ms_set_size(ev, me, x->near); i++) {
    ms_cid c = ms_set_member(ev, me, x->near, i);
    if (ms_get(ev, c, x->v) < 5.0) return ms_bind_temp(ev, 0, c) == MS_OK;
  }
  return 0;
}

/* do front := c, slow := v(c) */
static int ex_action(ms_eval *ev, void *user) {
  exm *x = user;
  ms_cid me = ms_self(ev), c = ms_get_temp(ev, 0);
  if (ms_cid_is_nil(c)) return ms_fail(ev, MS_ERR_NIL, "exists did not bind");
  ms_set_link(ev, me, x->front, c);
  return ms_set(ev, me, x->slow, ms_get(ev, c, x->v)) == MS_OK ? 0 : -1;
}

/* SHIFT's `follow -> cruise {} when exists c in near : v(c) < 5 do front := c`: the
 * guard binds the witness, the action sees it. near = {car v = 9, car v = 3, car
 * v = 1}: the first witness in set order is the car with v = 3. */
static void exists_binds_for_the_action(void **state) {
  (void)state;
  static exm x;
  ms_model *m = ms_model_create();
  ms_type *car = ms_model_add_type(m, "Car", NULL);
  x.near = ms_type_add_var(car, "near", MS_VAR_SET, MS_ROLE_STATE, 0);
  x.front = ms_type_add_var(car, "front", MS_VAR_LINK, MS_ROLE_STATE, 0);
  x.v = ms_type_add_var(car, "v", MS_VAR_NUMBER, MS_ROLE_OUTPUT, 0);
  x.slow = ms_type_add_var(car, "slow", MS_VAR_NUMBER, MS_ROLE_STATE, 0);
  ms_type_set_var_default(car, x.v, 20.0);
  ms_type_set_var_target(car, x.near, car);
  ms_type_set_var_target(car, x.front, car);
  int follow = ms_type_add_mode(car, "follow"), cruise = ms_type_add_mode(car, "cruise");
  int t = ms_type_add_transition(car, follow, cruise);
  ms_trans_set_temps(car, t, 1);
  ms_trans_set_guard(car, t, ex_guard, &x);
  ms_trans_set_action(car, t, ex_action, &x);
  assert_int_equal(ms_model_finalize(m, NULL), MS_OK);
  ms_world *w = new_world(m, 0.05, MS_CHOICE_FIRST, 1);
  ms_cid me, o[3];
  const double v[3] = {9.0, 3.0, 1.0};
  assert_int_equal(ms_world_create_component(w, car, &me), MS_OK);
  for (int i = 0; i < 3; i++) {
    assert_int_equal(ms_world_create_component(w, car, &o[i]), MS_OK);
    assert_int_equal(ms_world_set(w, o[i], x.v, v[i]), MS_OK);
    assert_int_equal(ms_world_set_add(w, me, x.near, o[i]), MS_OK);
  }
  assert_int_equal(ms_world_settle(w), MS_OK);
  assert_int_equal(ms_world_mode(w, me), cruise);
  assert_true(ms_cid_eq(ms_world_get_link(w, me, x.front), o[1]));
  assert_true(ms_world_get(w, me, x.slow) == 3.0);
  for (int i = 0; i < 3; i++) assert_int_equal(ms_world_mode(w, o[i]), follow);
  ms_world_free(w);
  ms_model_free(m);
}

/* ----------------------------------------- history-free choice of partners -- */

/* Z's closed event e (edge wait -> done, when go) is referenced by X through a link L and
 * a set S, and by Y through a link. X has two edges out of m0, k0 synchronising through
 * S (one) and k1 through L; both can join Z, and the search takes the alternatives in
 * the order of its reference index. That order must not depend on the history of the
 * world (whether the index was rebuilt between the writes, here by a step): the same
 * state must make the same choice. The expected choice is the one of an index built in
 * one go (k1: x ends in viaL), as in a world restored from a snapshot. */
typedef struct hist {
  ms_model *m;
  ms_type *x, *y, *z;
  int go, l, s, ym;
} hist;

static int go_guard(ms_eval *ev, void *user) { return ms_get_own(ev, *(const int *)user) > 0.5; }

static int hist_run(const hist *H, int step_between) {
  ms_error err;
  ms_world *w = ms_world_create(H->m, NULL, &err);
  assert_non_null(w);
  ms_cid x, y, z;
  assert_int_equal(ms_world_create_component(w, H->y, &y), MS_OK);
  assert_int_equal(ms_world_create_component(w, H->z, &z), MS_OK);
  assert_int_equal(ms_world_create_component(w, H->x, &x), MS_OK);
  ms_world_set_link(w, x, H->l, z);
  ms_world_set_link(w, y, H->ym, z);
  if (step_between) assert_int_equal(ms_world_step(w), MS_OK);
  assert_int_equal(ms_world_set_add(w, x, H->s, z), MS_OK);
  ms_world_set(w, z, H->go, 1.0);
  assert_int_equal(ms_world_step(w), MS_OK);
  assert_int_equal(ms_world_step(w), MS_OK);
  int mode = ms_world_mode(w, x);
  assert_int_equal(ms_world_mode(w, z), 1); /* z took e */
  ms_world_free(w);
  return mode;
}

static void partner_choice_free_of_history(void **state) {
  (void)state;
  hist H;
  H.m = ms_model_create();
  H.z = ms_model_add_type(H.m, "Z", NULL);
  H.go = ms_type_add_var(H.z, "go", MS_VAR_NUMBER, MS_ROLE_STATE, 0);
  int e = ms_type_add_event(H.z, "e", MS_EVENT_CLOSED);
  ms_type_add_mode(H.z, "wait");
  ms_type_add_mode(H.z, "done");
  int tz = ms_type_add_transition(H.z, 0, 1);
  ms_trans_add_event(H.z, tz, e);
  ms_trans_set_guard(H.z, tz, go_guard, &H.go);
  H.x = ms_model_add_type(H.m, "X", NULL);
  H.l = ms_type_add_var(H.x, "L", MS_VAR_LINK, MS_ROLE_STATE, 0);
  ms_type_set_var_target(H.x, H.l, H.z);
  H.s = ms_type_add_var(H.x, "S", MS_VAR_SET, MS_ROLE_STATE, 0);
  ms_type_set_var_target(H.x, H.s, H.z);
  ms_type_add_mode(H.x, "m0");
  ms_type_add_mode(H.x, "viaS");
  ms_type_add_mode(H.x, "viaL");
  int k0 = ms_type_add_transition(H.x, 0, 1);
  ms_trans_add_sync_set(H.x, k0, H.s, e, MS_SYNC_ONE, -1);
  int k1 = ms_type_add_transition(H.x, 0, 2);
  ms_trans_add_sync_link(H.x, k1, H.l, e);
  H.y = ms_model_add_type(H.m, "Y", NULL);
  H.ym = ms_type_add_var(H.y, "M", MS_VAR_LINK, MS_ROLE_STATE, 0);
  ms_type_set_var_target(H.y, H.ym, H.z);
  ms_type_add_mode(H.y, "a");
  ms_type_add_mode(H.y, "b");
  int ky = ms_type_add_transition(H.y, 0, 1);
  ms_trans_add_sync_link(H.y, ky, H.ym, e);
  ms_error err;
  assert_int_equal(ms_model_finalize(H.m, &err), MS_OK);
  assert_int_equal(hist_run(&H, 0), 2);
  assert_int_equal(hist_run(&H, 1), 2);
  ms_model_free(H.m);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(partner_choice_free_of_history),
      cmocka_unit_test(mutex_round_robin),
      cmocka_unit_test(mutex_first_starves_request_2),
      cmocka_unit_test(mutex_random_choice),
      cmocka_unit_test(all_flips_together),
      cmocka_unit_test(all_over_subtypes),
      cmocka_unit_test(all_over_1500_members),
      cmocka_unit_test(empty_set_all_allows_one_blocks),
      cmocka_unit_test(all_blocked_by_one_member),
      cmocka_unit_test(all_then_one_blocked),
      cmocka_unit_test(blocked_synchronisations),
      cmocka_unit_test(event_ties),
      cmocka_unit_test(platoon_join),
      cmocka_unit_test(exists_binds_for_the_action),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
