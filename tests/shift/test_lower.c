/* SHIFT lowering: programs run on the kernel with asserted outcomes (final values,
 * modes, links, transition counts and instants). Expected values come from closed forms
 * (cited per test) or from the semantics in language.tex as summarised in docs/shift.md.
 * The whole group runs twice: with the bytecode interpreter, then with native code
 * (ms_shift_lower_options.native), which must meet every assertion alike. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdlib.h>
#include <cmocka.h>

#include "shift_test_util.h"

static int g_native; /* the group's second run: native code */

typedef struct rec {
  double t;
  char type[32];
  long id;
  int from, to, size;
} rec;

typedef struct run {
  ms_shift_program *p;
  ms_shift_model *sm;
  ms_world *w;
  rec log[4096];
  int n;
} run;

static int after_tr(ms_world *w, const ms_transition_info *in, void *user) {
  (void)w;
  run *r = user;
  if (r->n < 4096) {
    rec *e = &r->log[r->n++];
    e->t = in->t;
    snprintf(e->type, sizeof e->type, "%s", ms_type_name(in->type));
    e->id = in->serial;
    e->from = in->from_mode;
    e->to = in->to_mode;
    e->size = in->collective_size;
  }
  return 0;
}

/* Parses, lowers and creates a world (heap: the log is large). */
static run *start_lib(const char *src, ms_semantics sem, double step, const char *lib) {
  run *r = calloc(1, sizeof *r);
  assert_non_null(r);
  ms_status st;
  r->p = parse_src(src, &st);
  if (st != MS_OK) dump_diags(r->p);
  assert_int_equal(st, MS_OK);
  ms_shift_lower_options lo = ms_shift_lower_options_default();
  lo.semantics = sem;
  lo.native = g_native;
  const char *libs[1] = {lib};
  if (lib) {
    lo.libs = libs;
    lo.n_libs = 1;
  }
  ms_error err;
  ms_error_clear(&err);
  st = ms_shift_lower(r->p, &lo, &r->sm, &err);
  if (st != MS_OK) fprintf(stderr, "lower: %s\n", err.message);
  assert_int_equal(st, MS_OK);
  ms_world_def d = ms_world_def_default();
  d.semantics = sem;
  d.step = step;
  d.choice = MS_CHOICE_FIRST;
  r->w = ms_world_create(ms_shift_model_kernel(r->sm), &d, &err);
  if (!r->w) fprintf(stderr, "world: %s\n", err.message);
  assert_non_null(r->w);
  ms_hooks h = {0};
  h.after_transition = after_tr;
  h.user = r;
  ms_world_set_hooks(r->w, &h);
  return r;
}

static run *start(const char *src, ms_semantics sem, double step) {
  return start_lib(src, sem, step, NULL);
}

static void stop(run *r) {
  ms_world_free(r->w);
  ms_shift_model_free(r->sm);
  ms_shift_program_free(r->p);
  free(r);
}

static const ms_type *T(run *r, const char *name) {
  const ms_type *t = ms_shift_model_type(r->sm, name);
  assert_non_null(t);
  return t;
}

static ms_cid C(run *r, const char *type, size_t i) {
  const ms_type *t = T(r, type);
  assert_true(i < ms_world_count(r->w, t));
  return ms_world_component_at(r->w, t, i);
}

static int V(run *r, const char *type, const char *var) {
  int v = ms_type_find_var(T(r, type), var);
  assert_true(v >= 0);
  return v;
}

static double num(run *r, const char *type, size_t i, const char *var) {
  return ms_world_get(r->w, C(r, type, i), V(r, type, var));
}

static double gnum(run *r, const char *var) {
  const ms_type *g = ms_world_type_of(r->w, ms_world_global(r->w));
  int v = ms_type_find_var(g, var);
  assert_true(v >= 0);
  return ms_world_get(r->w, ms_world_global(r->w), v);
}

static const char *mode(run *r, const char *type, size_t i) {
  return ms_type_mode_name(T(r, type), ms_world_mode(r->w, C(r, type, i)));
}

/* ------------------------------------------------------------------ ball -- */

static const char *ball_src =
    "type Ball {\n"
    "  output continuous number x := 1, v := 0;\n"
    "  state number bounces := 0;\n"
    "  discrete fall { x' = v; v' = -9.81 };\n"
    "  transition fall -> fall {} when x <= 0 and v < 0\n"
    "    do { v := -0.8 * v; bounces := bounces + 1; };\n"
    "}\n"
    "global Ball b := create(Ball);\n";

/* Impact instants of a ball dropped from h = 1 m (g = 9.81 m/s^2, restitution e = 0.8):
 * t1 = sqrt(2h/g), t(k+1) = t(k) + 2 e^k v1 / g with v1 = sqrt(2 g h) (closed form of
 * free fall). RK4 is exact on this quadratic; event location to 1e-12 s. */
static void ball_located(void **state) {
  (void)state;
  run *r = start(ball_src, MS_SEM_LOCATED, 0.01);
  assert_int_equal(ms_world_run_until(r->w, 3.0), MS_OK);
  double g = 9.81, v1 = sqrt(2 * g), t = sqrt(2 / g);
  assert_true(r->n >= 4);
  for (int k = 0; k < 4; k++) {
    assert_true(fabs(r->log[k].t - t) < 1e-8);
    assert_string_equal(r->log[k].type, "Ball");
    t += 2 * pow(0.8, k + 1) * v1 / g;
  }
  assert_int_equal((int)num(r, "Ball", 0, "bounces"), r->n);
  stop(r);
}

/* Located: the indicator is the first comparison reading a continuous value (x >= 1,
 * not n < 1): with x' = 1 from 0 the crossing is at t = 1 exactly, inside a step of
 * 0.3 s (SHIFT semantics would see it at the step end 1.2). */
static void located_crossing(void **state) {
  (void)state;
  run *r = start("global Q q := create(Q);\n"
                 "type Q { output continuous number x := 0; state number n := 0;\n"
                 "  discrete s { x' = 1 };\n"
                 "  transition s -> s {} when n < 1 and x >= 1 do { n := n + 1; }; }\n",
                 MS_SEM_LOCATED, 0.3);
  assert_int_equal(ms_world_run_until(r->w, 2.0), MS_OK);
  assert_int_equal(r->n, 1);
  assert_true(fabs(r->log[0].t - 1.0) < 1e-9);
  stop(r);
}

/* SHIFT semantics: the guard is seen at the first step end after the impact, so the
 * first bounce is at the step end following t1 = 0.4515 s: 0.46 with h = 0.01. */
static void ball_shift(void **state) {
  (void)state;
  run *r = start(ball_src, MS_SEM_SHIFT, 0.01);
  assert_int_equal(ms_world_run_until(r->w, 1.0), MS_OK);
  assert_true(r->n >= 1);
  assert_true(fabs(r->log[0].t - 0.46) < 1e-9);
  stop(r);
}

/* The same ball against the C API: identical trajectory and transition instants. */
typedef struct cball {
  int x, v, n;
} cball;

static int cb_flow(ms_eval *ev, const double *x, double *dx, void *u) {
  (void)ev, (void)u;
  dx[0] = x[1];
  dx[1] = -9.81;
  return 0;
}
static int cb_guard(ms_eval *ev, void *u) {
  const cball *b = u;
  ms_cid s = ms_self(ev);
  return ms_get(ev, s, b->x) <= 0 && ms_get(ev, s, b->v) < 0;
}
static int cb_ind(ms_eval *ev, double *val, void *u) {
  const cball *b = u;
  *val = ms_get(ev, ms_self(ev), b->x) - 0.0;
  return 0;
}
static int cb_act(ms_eval *ev, void *u) {
  const cball *b = u;
  ms_cid s = ms_self(ev);
  ms_set(ev, s, b->v, -0.8 * ms_get(ev, s, b->v));
  ms_set(ev, s, b->n, ms_get(ev, s, b->n) + 1);
  return 0;
}

static void ball_equivalence(void **state) {
  (void)state;
  char *buf1 = NULL, *buf2 = NULL;
  size_t len1 = 0, len2 = 0;
  run *r = start(ball_src, MS_SEM_LOCATED, 0.01);
  FILE *f1 = open_memstream(&buf1, &len1);
  ms_world_trace_transitions(r->w, f1);
  assert_int_equal(ms_world_run_until(r->w, 4.0), MS_OK);
  ms_world_trace_transitions(r->w, NULL);
  fclose(f1);

  ms_model *m = ms_model_create();
  ms_type *ball = ms_model_add_type(m, "Ball", NULL);
  cball cb;
  cb.x = ms_type_add_var(ball, "x", MS_VAR_NUMBER, MS_ROLE_OUTPUT, MS_VAR_CONTINUOUS);
  cb.v = ms_type_add_var(ball, "v", MS_VAR_NUMBER, MS_ROLE_OUTPUT, MS_VAR_CONTINUOUS);
  cb.n = ms_type_add_var(ball, "bounces", MS_VAR_NUMBER, MS_ROLE_STATE, 0);
  ms_type_set_var_default(ball, cb.x, 1.0);
  int fall = ms_type_add_mode(ball, "fall");
  ms_mode_set_flow(ball, fall, cb_flow, NULL);
  int tr = ms_type_add_transition(ball, fall, fall);
  ms_trans_set_guard(ball, tr, cb_guard, &cb);
  ms_trans_set_action(ball, tr, cb_act, &cb);
  ms_trans_set_indicator(ball, tr, cb_ind, &cb, MS_CROSS_FALLING);
  assert_int_equal(ms_model_finalize(m, NULL), MS_OK);
  ms_world_def d = ms_world_def_default();
  d.step = 0.01;
  ms_world *w = ms_world_create(m, &d, NULL);
  ms_cid c;
  assert_int_equal(ms_world_create_component(w, ball, &c), MS_OK);
  FILE *f2 = open_memstream(&buf2, &len2);
  ms_world_trace_transitions(w, f2);
  assert_int_equal(ms_world_run_until(w, 4.0), MS_OK);
  ms_world_trace_transitions(w, NULL);
  fclose(f2);

  assert_true(len1 > 100);
  assert_string_equal(buf1, buf2);
  /* bit for bit: same operations in the same order */
  assert_true(num(r, "Ball", 0, "x") == ms_world_get(w, c, cb.x));
  assert_true(num(r, "Ball", 0, "v") == ms_world_get(w, c, cb.v));
  ms_world_free(w);
  ms_model_free(m);
  free(buf1);
  free(buf2);
  stop(r);
}

/* ------------------------------------------------------------ precedence -- */

/* default < create argument < setup (language.tex, "Component creation"). */
static void precedence(void **state) {
  (void)state;
  run *r = start("global A a := create(A, k := 2);\n"
                 "global B b := create(B, k := 2);\n"
                 "global C c := create(C);\n"
                 "type A { input number k := 3.1; setup do { k := 5; } }\n"
                 "type B { input number k := 3.1; }\n"
                 "type C { input number k := 3.1; }\n",
                 MS_SEM_SHIFT, 0.05);
  assert_true(num(r, "A", 0, "k") == 5.0);
  assert_true(num(r, "B", 0, "k") == 2.0);
  assert_true(num(r, "C", 0, "k") == 3.1);
  stop(r);
}

/* define runs in order; every right-hand side of do sees the old values. */
static void defines_old_values(void **state) {
  (void)state;
  run *r = start("global P p := create(P);\n"
                 "type P {\n"
                 "  state number a := 1, b := 2, c := 0, d := 0;\n"
                 "  discrete s0, s1;\n"
                 "  transition s0 -> s1 {} define { number t := a + 10; number u := t * 2; }\n"
                 "    do { a := b; b := a; c := t; d := u + a; };\n"
                 "}\n",
                 MS_SEM_SHIFT, 0.05);
  assert_int_equal(ms_world_run_steps(r->w, 2), MS_OK);
  assert_string_equal(mode(r, "P", 0), "s1");
  assert_true(num(r, "P", 0, "a") == 2.0);
  assert_true(num(r, "P", 0, "b") == 1.0);
  assert_true(num(r, "P", 0, "c") == 11.0);
  assert_true(num(r, "P", 0, "d") == 23.0);
  assert_int_equal(r->n, 1);
  stop(r);
}

/* ------------------------------------------------------------------ sync -- */

/* `one`: with open `get` a request can only start together with the resource, so at
 * most one request is ever active; FIRST choice starves request 2 (as SHIFT 1998). */
static void one_mutex(void **state) {
  (void)state;
  run *r = start("global Res res := create(Res);\n"
                 "type Req { state continuous number t; export open get, ack;\n"
                 "  discrete start, act { t' = 1 }, done;\n"
                 "  transition start -> act {get} do { t := 0; },\n"
                 "             act -> done {ack} when t > 0.5, done -> start {}; }\n"
                 "type Res { state set(Req) demand := {create(Req), create(Req), create(Req)};\n"
                 "  Req cur; discrete idle, busy;\n"
                 "  transition idle -> busy {demand:get(one:c)} do { cur := c; },\n"
                 "             busy -> idle {cur:ack}; }\n",
                 MS_SEM_SHIFT, 0.05);
  assert_int_equal(ms_world_run_until(r->w, 20.0), MS_OK);
  int grants[3] = {0, 0, 0}, active = 0, max_active = 0;
  const ms_type *req = T(r, "Req");
  int act = ms_type_find_mode(req, "act");
  for (int i = 0; i < r->n; i++) {
    const rec *e = &r->log[i];
    if (strcmp(e->type, "Req")) continue;
    if (e->to == act) {
      grants[e->id]++;
      active++;
      assert_int_equal(e->size, 2); /* with the resource */
    } else if (e->from == act) {
      active--;
    }
    if (active > max_active) max_active = active;
  }
  assert_int_equal(max_active, 1);
  int res_grants = 0;
  for (int i = 0; i < r->n; i++)
    if (!strcmp(r->log[i].type, "Res") && r->log[i].to == ms_type_find_mode(T(r, "Res"), "busy"))
      res_grants++;
  /* each grant is one request starting, every 0.55 s (t > 0.5 seen at the 11th step) */
  assert_int_equal(grants[0] + grants[1] + grants[2], res_grants);
  assert_int_equal(res_grants, 37); /* t = 0, 0.55, ..., 19.8: 20 / 0.55 = 36.4 -> 37 */
  stop(r);
}

/* `all`: the observer's edge needs every spring's e-edge (x > 0.7) at once; springs
 * x' = v, v' = -f x from x = -1 never all exceed 0.7 together before t = 3 with these
 * frequencies except at the instants found, each a collective transition of 4. */
static void all_springs(void **state) {
  (void)state;
  run *r = start("global Obs m := create(Obs);\n"
                 "global set(Spring) S := {create(Spring, f := 1), create(Spring, f := 1),\n"
                 "                         create(Spring, f := 1)};\n"
                 "type Obs { state number n := 0; discrete s;\n"
                 "  transition s -> s {S:e(all)} do { n := n + 1; }; }\n"
                 "type Spring { output continuous number x := -1, v := 0, f;\n"
                 "  discrete s { x' = v; v' = -x * f }; export e;\n"
                 "  transition s -> s {e} when x > 0.7 do { x := -x; }; }\n",
                 MS_SEM_SHIFT, 0.05);
  assert_int_equal(ms_world_run_until(r->w, 10.0), MS_OK);
  /* identical springs (omega = 1): x = -cos t first exceeds 0.7 at t = pi - acos(0.7)
   * = 2.3462 s, seen at the step end 2.35; after x := -x each is at -x again. */
  assert_true(r->n > 0 && r->n % 4 == 0);
  for (int i = 0; i < r->n; i++) assert_int_equal(r->log[i].size, 4);
  assert_true(fabs(r->log[0].t - 2.35) < 1e-9);
  assert_true(gnum(r, "S") == 0.0); /* a set reads as 0 through ms_world_get */
  assert_int_equal((int)num(r, "Obs", 0, "n"), r->n / 4);
  stop(r);
}

/* S:e(one:p) binds p for the actions; the observer counts, the bound spring is
 * written through the temporary link. */
static void one_binding(void **state) {
  (void)state;
  run *r = start("global Obs m := create(Obs);\n"
                 "type Obs { state set(Spring) S := {create(Spring), create(Spring)};\n"
                 "  Spring last; discrete s;\n"
                 "  transition s -> s {S:e(one:p)} do { last := p; hits(p) := hits(p) + 1; }; }\n"
                 "type Spring { input number hits := 0; output continuous number x := 0;\n"
                 "  discrete s { x' = 1 }; export e;\n"
                 "  transition s -> s {e} when x > 1 do { x := 0; }; }\n",
                 MS_SEM_SHIFT, 0.05);
  assert_int_equal(ms_world_run_until(r->w, 2.0), MS_OK);
  /* both springs reach x > 1 at the same step end (x = 1.0000000000000002 at step 20,
   * SHIFT-NOTES); one collective transition each, first member first */
  assert_int_equal(r->n, 4);
  assert_true(num(r, "Spring", 0, "hits") == 1.0);
  assert_true(num(r, "Spring", 1, "hits") == 1.0);
  ms_cid last = ms_world_get_link(r->w, C(r, "Obs", 0), V(r, "Obs", "last"));
  assert_true(ms_cid_eq(last, C(r, "Spring", 1)));
  stop(r);
}

/* Event ties (connect a:e <-> b:f): B's unguarded edge waits for A's guarded one. */
static void event_tie(void **state) {
  (void)state;
  run *r = start("global Top top := create(Top);\n"
                 "type Top { state A a := create(A); B b := create(B);\n"
                 "  setup connect { a:go <-> b:go; } }\n"
                 "type A { output continuous number t := 0; export go;\n"
                 "  discrete s { t' = 1 }; transition s -> s {go} when t > 1 do { t := 0; }; }\n"
                 "type B { state number n := 0; export go; discrete s;\n"
                 "  transition s -> s {go} do { n := n + 1; }; }\n",
                 MS_SEM_SHIFT, 0.05);
  assert_int_equal(ms_world_run_until(r->w, 3.0), MS_OK);
  /* A fires at 1.05 and 2.10 (t > 1 first seen 0.05 after 1: x reaches
   * 1.0000000000000002 at step 20 only when summed from 0; here t=0 restarts at 1.05) */
  assert_true(r->n >= 2 && r->n % 2 == 0);
  for (int i = 0; i < r->n; i += 2) {
    assert_true(r->log[i].t == r->log[i + 1].t);
    assert_int_equal(r->log[i].size, 2);
  }
  assert_true(num(r, "B", 0, "n") == r->n / 2);
  stop(r);
}

/* ------------------------------------------------------ creation and exit -- */

static void create_exit_sets(void **state) {
  (void)state;
  run *r = start("global Src src := create(Src);\n"
                 "global set(P) live := {};\n"
                 "type Src { state continuous number c := 0; number made := 0;\n"
                 "  discrete s { c' = 1 };\n"
                 "  transition s -> s {} when c >= 1\n"
                 "    do { c := 0; made := made + 1; live := live + {create(P, id := made)}; }; }\n"
                 "type P { state continuous number x := 0; number id;\n"
                 "  discrete go { x' = 1 };\n"
                 "  transition go -> exit {} when x >= 2.5 do { live := live - {self}; }; }\n",
                 MS_SEM_SHIFT, 0.05);
  assert_int_equal(ms_world_run_until(r->w, 10.0), MS_OK);
  /* a P is created at about 1, 2, ..., 10 (one per second, 9 or 10 depending on the
   * float accumulation of c) and lives 2.5 s + one step: 2 or 3 alive at any time */
  const ms_type *p = T(r, "P");
  size_t alive = ms_world_count(r->w, p);
  assert_true(alive >= 2 && alive <= 3);
  ms_cid g = ms_world_global(r->w);
  int live = ms_type_find_var(ms_world_type_of(r->w, g), "live");
  assert_int_equal(ms_world_set_size(r->w, g, live), alive);
  int exits = 0;
  for (int i = 0; i < r->n; i++)
    if (!strcmp(r->log[i].type, "P") && r->log[i].to == MS_MODE_EXIT) exits++;
  double made = num(r, "Src", 0, "made");
  assert_true(made >= 9);
  assert_int_equal((int)made - exits, (int)alive);
  /* the create argument reached the component; it was evaluated with the old value
   * of made (every right-hand side sees the old values) */
  assert_true(num(r, "P", alive - 1, "id") == made - 1);
  stop(r);
}

/* ------------------------------------------------------------- failures -- */

static void expect_error(const char *src, ms_status want, const char *needle) {
  run *r = start(src, MS_SEM_SHIFT, 0.05);
  ms_status st = ms_world_run_until(r->w, 5.0);
  if (st != want) fprintf(stderr, "got %d: %s\n", st, ms_world_error(r->w));
  assert_int_equal(st, want);
  if (!strstr(ms_world_error(r->w), needle)) fprintf(stderr, "message: %s\n", ms_world_error(r->w));
  assert_non_null(strstr(ms_world_error(r->w), needle));
  stop(r);
}

static void invariant_violation(void **state) {
  (void)state;
  expect_error("global H h := create(H);\n"
               "type H { output continuous number x := 0; discrete up { x' = 1 } invariant x < 1; }\n",
               MS_ERR_INVARIANT, "H 0");
}

static void nil_dereference(void **state) {
  (void)state;
  expect_error("global F f := create(F);\n"
               "type G { output number y := 1; }\n"
               "type F { state G g; number z; discrete s0, s1;\n"
               "  transition s0 -> s1 {} do { z := y(g); }; }\n",
               MS_ERR_NIL, "nil link dereferenced reading 'y' in transition s0 -> s1");
}

static void division_by_zero(void **state) {
  (void)state;
  expect_error("global F f := create(F);\n"
               "type F { state number a := 1, b := 0; discrete s0, s1;\n"
               "  transition s0 -> s1 {} do { a := a / b; }; }\n",
               MS_ERR_RUNTIME, "division by zero in transition s0 -> s1");
}

static void zeno_loop(void **state) {
  (void)state;
  expect_error("global Z z := create(Z);\n"
               "type Z { discrete a, b; transition a -> b {}, b -> a {}; }\n",
               MS_ERR_ZENO, "Z 0");
}

/* ------------------------------------------------------------ expressions -- */

static void expressions(void **state) {
  (void)state;
  run *r = start(
      "global E e := create(E);\n"
      "global set(K) ks := {create(K, w := 3), create(K, w := 1), create(K, w := 2)};\n"
      "type K { output number w; }\n"
      "type E {\n"
      "  state number a, b, c, d, f, g, h, i, j, k2, l, m, n, o, q, sy;\n"
      "        logical t1, t2, t3; symbol s := $ON; K lo, hi, fd;\n"
      "  setup do {\n"
      "    a := count {x : x in [1 .. 10] | x > 7};\n"              /* 3 */
      "    b := size({1, 2} + {2, 3});\n"                            /* 3 */
      "    c := size({1, 2, 3} * {2, 3, 4});\n"                       /* 2 */
      "    d := size({1, 2, 3} - {2});\n"                             /* 2 */
      "    t1 := 2 in {1, 2};\n"                                      /* true */
      "    t2 := exists x in [1 .. 5 : by 2] : x = 4;\n"              /* false (1,3,5) */
      "    t3 := (true xor false) and not (1 /= 1);\n"                /* true */
      "    f := if 3 > 2 then 10 else 20;\n"                          /* 10 */
      "    g := [5, 6, 7][2];\n"                                      /* 7 */
      "    h := max(1, 4, 2) + min(3, -1) + abs(-2) + floor(2.7);\n"  /* 4 - 1 + 2 + 2 = 7 */
      "    i := size(components(K));\n"                               /* 3 */
      "    lo := minel x in components(K) : w(x);\n"
      "    hi := maxel x in components(K) : w(x);\n"
      "    fd := find {x : x in components(K) | w(x) = 2};\n"
      "    j := sqrt(16) + exp(0) + sin(0) + cos(0);\n"               /* 6 */
      "    k2 := size([x * 2 : x in [1 .. 4] | x /= 2]);\n"           /* 3 */
      "    l := size(ks);\n"                                          /* 3 */
      "    m := pow(2, 10);\n"                                        /* 1024 */
      "    n := [x : x in [1 .. 3 : descending]][0];\n"               /* 3 */
      "    o := count {x : x in components(K) | w(x) >= 2};\n"        /* 2 */
      "    q := -(3 - 5) * 2 / 4;\n"                                  /* 1 */
      "    sy := if s = $ON then 1 else 0;\n"                         /* 1 */
      "  };\n"
      "}\n",
      MS_SEM_SHIFT, 0.05);
  static const struct {
    const char *v;
    double x;
  } want[] = {{"a", 3},  {"b", 3},  {"c", 2},  {"d", 2}, {"t1", 1}, {"t2", 0},
              {"t3", 1}, {"f", 10}, {"g", 7},  {"h", 7}, {"i", 3},  {"j", 6},
              {"k2", 3}, {"l", 3},  {"m", 1024}, {"n", 3}, {"o", 2}, {"q", 1}, {"sy", 1}};
  for (size_t k = 0; k < sizeof want / sizeof want[0]; k++) {
    double got = num(r, "E", 0, want[k].v);
    if (got != want[k].x) fprintf(stderr, "%s = %g, want %g\n", want[k].v, got, want[k].x);
    assert_true(got == want[k].x);
  }
  ms_cid e = C(r, "E", 0);
  const ms_type *K = T(r, "K");
  int w = ms_type_find_var(K, "w");
  assert_true(ms_world_get(r->w, ms_world_get_link(r->w, e, V(r, "E", "lo")), w) == 1.0);
  assert_true(ms_world_get(r->w, ms_world_get_link(r->w, e, V(r, "E", "hi")), w) == 3.0);
  assert_true(ms_world_get(r->w, ms_world_get_link(r->w, e, V(r, "E", "fd")), w) == 2.0);
  /* the set literal was built last element first: K 0 is the one with w = 2 */
  assert_true(num(r, "K", 0, "w") == 2.0);
  assert_true(num(r, "K", 2, "w") == 3.0);
  stop(r);
}

/* exists in a guard binds its variable for the actions; algebraic definitions are
 * read through links. */
static void exists_binding_algebraic(void **state) {
  (void)state;
  run *r = start("global W w := create(W);\n"
                 "type Pt { output continuous number x, y; discrete s { x' = 1; y = 2 * x }; }\n"
                 "type W { state set(Pt) ps := {create(Pt, x := 5), create(Pt, x := 0)};\n"
                 "  Pt found; number yv;\n"
                 "  discrete s0, s1;\n"
                 "  transition s0 -> s1 {} when exists p in ps : x(p) > 3\n"
                 "    do { found := p; yv := y(p); }; }\n",
                 MS_SEM_SHIFT, 0.05);
  assert_int_equal(ms_world_run_steps(r->w, 1), MS_OK);
  assert_string_equal(mode(r, "W", 0), "s1");
  /* set literal built last first: Pt 0 has x = 0, Pt 1 has x = 5 */
  ms_cid f = ms_world_get_link(r->w, C(r, "W", 0), V(r, "W", "found"));
  assert_true(ms_cid_eq(f, C(r, "Pt", 1)));
  assert_true(num(r, "W", 0, "yv") == 10.0);
  stop(r);
}

/* An external C function from a shared object built by the tests (testfn.c). */
static void external_function(void **state) {
  (void)state;
  run *r = start_lib("function lin(number a; number b) -> number;\n"
                     "global F f := create(F);\n"
                     "type F { output continuous number x := 0; state number y;\n"
                     "  discrete s { x' = lin(x, 1) };\n"
                     "  transition s -> s {} when x > 1 and y = 0 do { y := lin(10, 2); }; }\n",
                     MS_SEM_SHIFT, 0.05, MS_BINARY_DIR "/tests/shift/libshift_testfn.so");
  assert_int_equal(ms_world_run_until(r->w, 1.0), MS_OK);
  /* lin(a, b) = 2a + b: x' = 2x + 1, x(0) = 0 -> x(t) = (e^(2t) - 1) / 2; RK4 with
   * h = 0.05 to about 1e-7 relative at t = 1 */
  double exact = (exp(2.0) - 1) / 2;
  assert_true(fabs(num(r, "F", 0, "x") - exact) < 1e-5 * exact);
  assert_true(num(r, "F", 0, "y") == 22.0);
  stop(r);
}

/* Set resets +:= and -:=, link resets, array element and whole-array resets, choose. */
static void resets(void **state) {
  (void)state;
  run *r = start("global M m := create(M);\n"
                 "type N { output number w; }\n"
                 "type M { state set(N) s := {}; N l; array(number) arr := [1, 2, 3];\n"
                 "  number c1, a1, cz;\n"
                 "  discrete s0, s1, s2;\n"
                 "  transition s0 -> s1 {}\n"
                 "    define { N n1 := create(N, w := 1); N n2 := create(N, w := 2); }\n"
                 "    do { s +:= {n1, n2}; l := n2; arr[1] := 20; },\n"
                 "  s1 -> s2 {} do { s -:= l; l := nil; c1 := size(s); a1 := arr[1];\n"
                 "    arr := [7, 8]; cz := choose {x : x in [5 .. 5]} default {0}; };\n"
                 "}\n",
                 MS_SEM_SHIFT, 0.05);
  assert_int_equal(ms_world_run_steps(r->w, 2), MS_OK);
  assert_string_equal(mode(r, "M", 0), "s2");
  ms_cid c = C(r, "M", 0);
  assert_int_equal(ms_world_set_size(r->w, c, V(r, "M", "s")), 1);
  assert_true(ms_cid_eq(ms_world_set_member(r->w, c, V(r, "M", "s"), 0), C(r, "N", 0)));
  assert_true(ms_cid_is_nil(ms_world_get_link(r->w, c, V(r, "M", "l"))));
  assert_true(num(r, "M", 0, "c1") == 2.0); /* old value of s */
  assert_true(num(r, "M", 0, "a1") == 20.0);
  assert_true(num(r, "M", 0, "cz") == 5.0);
  int arr = V(r, "M", "arr");
  assert_int_equal(ms_world_array_size(r->w, c, arr), 2);
  assert_true(ms_world_array_get(r->w, c, arr, 1) == 8.0);
  stop(r);
}

/* Array arguments: (const double *, size_t) per array (docs/shift.md). */
static void external_arrays(void **state) {
  (void)state;
  run *r = start_lib("function sum(array(number) v) -> number;\n"
                     "function dotp(number k; array(number) a; array(number) b) -> number;\n"
                     "function fill(number k; array(number) out v) -> number;\n"
                     "global F f := create(F);\n"
                     "type F { state array(number) w := [1, 2, 3], o := [0, 0, 0, 0];\n"
                     "  number s, d, n;\n"
                     "  setup do { s := sum(w) + sum([]); d := dotp(2, w, [4, 5, 6]);\n"
                     "             n := fill(3, o); }; }\n",
                     MS_SEM_SHIFT, 0.05, MS_BINARY_DIR "/tests/shift/libshift_testfn.so");
  assert_true(num(r, "F", 0, "s") == 6.0);
  assert_true(num(r, "F", 0, "d") == 64.0); /* 2 * (4 + 10 + 18) */
  assert_true(num(r, "F", 0, "n") == 4.0);
  ms_cid c = C(r, "F", 0);
  int o = V(r, "F", "o");
  assert_int_equal(ms_world_array_size(r->w, c, o), 4);
  assert_true(ms_world_array_get(r->w, c, o, 3) == 9.0); /* copied out: 3 * 3 */
  stop(r);
}

/* A referencer's death frees its referents (language.tex, Synchronization rules: every
 * component that could synchronise with z's closed event must take part): R holds a
 * link to Z with an edge on Z's e whose guard never holds, so Z cannot take e while R
 * lives; R exits at t = 2.5 (seen at the step end 2.55 with h = 0.05). Z then fires at
 * every t >= 1 of its clock, from 2.55 on, and each firing creates a Q; the first Q
 * takes R's recycled slot and must not be mistaken for R (it references nothing). */
static void dead_referencer_recycled_slot(void **state) {
  (void)state;
  run *r = start("global Z z := create(Z);\n"
                 "global R rr := create(R, l := z);\n"
                 "type Q { state number n := 1; }\n"
                 "type Z { export closed e; state number fired := 0; set(Q) qs;\n"
                 "  output continuous number t := 0; discrete s { t' = 1 };\n"
                 "  transition s -> s {e} when t >= 1 do {\n"
                 "    fired := fired + 1; t := 0; qs +:= {create(Q)}; }; }\n"
                 "type R { state Z l; output continuous number a := 0; discrete w { a' = 1 };\n"
                 "  transition w -> w {l:e} when a < 0, w -> exit {} when a >= 2.5; }\n",
                 MS_SEM_SHIFT, 0.05);
  assert_int_equal(ms_world_run_until(r->w, 10.0 + 1e-9), MS_OK);
  int first = -1;
  for (int i = 0; i < r->n && first < 0; i++)
    if (!strcmp(r->log[i].type, "Z")) first = i;
  assert_true(first >= 0);
  assert_true(fabs(r->log[first].t - 2.55) < 1e-9); /* blocked until R's exit */
  /* then every 1 s of its clock (one step of 0.05 s is lost at each reset of t) */
  assert_true(num(r, "Z", 0, "fired") >= 7);
  assert_int_equal((int)ms_world_count(r->w, T(r, "Q")), (int)num(r, "Z", 0, "fired"));
  stop(r);
}

/* Sets past the size where membership goes through an index (vm.c, VM_INDEX_MIN = 32):
 * formers with duplicates, union, difference, intersection, `in` and equality give the
 * counts of the closed forms. a = {k mod 50 : k in 0..199} has the 50 values 0..49;
 * b = {25..124} (100); a + b = 0..124 (125), a * b = 25..49 (25), a - b = 0..24 (25). */
static void large_sets(void **state) {
  (void)state;
  run *r = start("global Q q := create(Q);\n"
                 "type Q { state number n1, n2, n3, n4; logical e1, e2, e3;\n"
                 "  discrete s0, s1;\n"
                 "  transition s0 -> s1 {} define {\n"
                 "      set(number) a := {k - 50 * floor(k / 50) : k in [0 .. 199]};\n"
                 "      set(number) b := {k : k in [25 .. 124]}; }\n"
                 "    do { n1 := size(a); n2 := size(a + b); n3 := size(a * b);\n"
                 "         n4 := size(a - b); e1 := 49 in a and not (50 in a);\n"
                 "         e2 := a + b = {k : k in [0 .. 124]};\n"
                 "         e3 := a - b = {k : k in [0 .. 24]}; }; }\n",
                 MS_SEM_SHIFT, 0.1);
  assert_int_equal(ms_world_run_steps(r->w, 2), MS_OK);
  assert_true(num(r, "Q", 0, "n1") == 50);
  assert_true(num(r, "Q", 0, "n2") == 125);
  assert_true(num(r, "Q", 0, "n3") == 25);
  assert_true(num(r, "Q", 0, "n4") == 25);
  assert_true(num(r, "Q", 0, "e1") == 1);
  assert_true(num(r, "Q", 0, "e2") == 1);
  assert_true(num(r, "Q", 0, "e3") == 1);
  stop(r);
}

/* Lowering errors: located, never a crash. */
static void lower_error(const char *src, const char *needle) {
  ms_status st;
  ms_shift_program *p = parse_src(src, &st);
  if (st != MS_OK) dump_diags(p);
  assert_int_equal(st, MS_OK);
  ms_shift_model *sm = NULL;
  ms_error err;
  ms_error_clear(&err);
  st = ms_shift_lower(p, NULL, &sm, &err);
  assert_int_not_equal(st, MS_OK);
  assert_null(sm);
  if (!strstr(err.message, needle)) fprintf(stderr, "message: %s\n", err.message);
  assert_non_null(strstr(err.message, needle));
  ms_shift_program_free(p);
}

static void lowering_errors(void **state) {
  (void)state;
  lower_error("function nosuch(number a) -> number;\n"
              "global number g := nosuch(1);\n",
              "t.hs:1:10: external function 'nosuch' not found in the shared objects");
  lower_error("type A { input number u; output number v; }\n"
              "type B { state A a := create(A);\n"
              "  setup connect { u(a) <- 2 * v(a); }; }\n",
              "t.hs:3:29: connect: mobshift connects an input to a variable");
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(ball_located),      cmocka_unit_test(ball_shift),
      cmocka_unit_test(located_crossing),
      cmocka_unit_test(ball_equivalence),  cmocka_unit_test(precedence),
      cmocka_unit_test(defines_old_values), cmocka_unit_test(one_mutex),
      cmocka_unit_test(all_springs),       cmocka_unit_test(one_binding),
      cmocka_unit_test(event_tie),         cmocka_unit_test(create_exit_sets),
      cmocka_unit_test(invariant_violation), cmocka_unit_test(nil_dereference),
      cmocka_unit_test(division_by_zero),  cmocka_unit_test(zeno_loop),
      cmocka_unit_test(expressions),       cmocka_unit_test(exists_binding_algebraic),
      cmocka_unit_test(external_function), cmocka_unit_test(external_arrays),
      cmocka_unit_test(resets),            cmocka_unit_test(lowering_errors),
      cmocka_unit_test(dead_referencer_recycled_slot), cmocka_unit_test(large_sets),
  };
  int failed = cmocka_run_group_tests_name("bytecode", tests, NULL, NULL);
  g_native = 1;
  return failed + cmocka_run_group_tests_name("native code", tests, NULL, NULL);
}
