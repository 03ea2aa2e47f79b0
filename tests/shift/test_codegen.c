/* SHIFT native code (ms_shift_lower_options.native): the bytecode translated to C and
 * built by the system compiler must compute the same bits as the interpreter. Each
 * program runs once with each; the state hashes, transition counts and error messages
 * must be equal, and the code objects expected to be translated must be. The known
 * answer is the interpreter itself, whose outcomes test_lower.c asserts (that group
 * also runs with native code). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <cmocka.h>

#include "shift_test_util.h"

typedef struct outcome {
  uint64_t hash;
  long transitions;
  ms_status status;
  char error[512];
  int codes, native;
} outcome;

/* src: the program, or "@PATH" a file under the source tree, preprocessed with -DN=40. */
static outcome run_prog(const char *src, int native, ms_semantics sem, double step, long steps) {
  outcome o;
  memset(&o, 0, sizeof o);
  ms_status st;
  ms_shift_program *p = NULL;
  if (src[0] == '@') {
    char path[512];
    snprintf(path, sizeof path, "%s/%s", MS_SOURCE_DIR, src + 1);
    const char *defs[1] = {"N=40"};
    ms_shift_options so = ms_shift_options_default();
    so.defines = defs;
    so.n_defines = 1;
    ms_error perr;
    st = ms_shift_parse_file(path, &so, &p, &perr);
  } else {
    p = parse_src(src, &st);
  }
  if (st != MS_OK) dump_diags(p);
  assert_int_equal(st, MS_OK);
  ms_shift_lower_options lo = ms_shift_lower_options_default();
  lo.semantics = sem;
  lo.native = native;
  ms_shift_model *sm = NULL;
  ms_error err;
  ms_error_clear(&err);
  st = ms_shift_lower(p, &lo, &sm, &err);
  if (st != MS_OK) fprintf(stderr, "lower: %s\n", err.message);
  assert_int_equal(st, MS_OK);
  o.codes = ms_shift_model_code_count(sm, &o.native, NULL);
  ms_world_def d = ms_world_def_default();
  d.semantics = sem;
  d.step = step;
  d.seed = 7;
  ms_world *w = ms_world_create(ms_shift_model_kernel(sm), &d, &err);
  assert_non_null(w);
  o.status = ms_world_run_steps(w, steps);
  if (o.status != MS_OK) snprintf(o.error, sizeof o.error, "%s", ms_world_error(w));
  o.hash = ms_world_hash(w);
  o.transitions = ms_world_transitions(w);
  ms_world_free(w);
  ms_shift_model_free(sm);
  ms_shift_program_free(p);
  return o;
}

/* Runs src both ways; returns the native outcome after asserting equality. */
static outcome same(const char *src, ms_semantics sem, double step, long steps) {
  outcome b = run_prog(src, 0, sem, step, steps), n = run_prog(src, 1, sem, step, steps);
  assert_int_equal(b.native, 0);
  assert_int_equal(n.codes, b.codes);
  assert_true(n.native > 0);
  assert_int_equal(n.status, b.status);
  assert_string_equal(n.error, b.error);
  assert_int_equal(n.transitions, b.transitions);
  if (n.hash != b.hash)
    fprintf(stderr, "hash native %016llx bytecode %016llx\n", (unsigned long long)n.hash,
            (unsigned long long)b.hash);
  assert_true(n.hash == b.hash);
  return n;
}

/* The benchmark's road with 40 vehicles: guarded lane changes, a set synchronised
 * with a controller, exits creating successors. */
static const char road[] = "@models/shift/road.hs";

static void road_same_bits(void **state) {
  (void)state;
  outcome n = same(road, MS_SEM_SHIFT, 0.01, 6000);
  assert_true(n.transitions > 100);
  /* everything but the set-valued setup and the exit action (a set former) */
  assert_int_equal(n.native, n.codes - 2);
  n = same(road, MS_SEM_LOCATED, 0.05, 1000);
  assert_true(n.transitions > 100);
}

/* Reads that must not take the direct path: an input connected to another component's
 * output, an algebraic definition, a link read, all in guards and flows; builtins,
 * random(), comparisons of components, if-then-else, logical operators; a creation in
 * an action (storage grows while the action runs). */
static const char mixed[] =
    "global Src s := create(Src);\n"
    "global Snk k := create(Snk, src := s);\n"
    "type Src { output continuous number y := 0; state number n := 0;\n"
    "  discrete go { y' = cos(y) + 0.5 };\n"
    "  transition go -> go {} when y >= n + 1 do { n := n + 1; }; }\n"
    "type Kid { state number born; }\n"
    "type Snk { input number u; state Src src; number cnt := 0, r := 0; Kid last;\n"
    "  output continuous number z := 0, a;\n"
    "  setup connect { u(self) <- y(src); };\n"
    "  discrete on { a = 2 * u + z; z' = -0.3 * z + a / (1 + abs(u)) + y(src) * 0.01 },\n"
    "           off { a = u - z; z' = 0.2 * sin(a) - max(z, 0.1) };\n"
    "  transition\n"
    "    on -> off {} when a > 4 * (cnt + 1) and not (src = nil) do {\n"
    "      cnt := cnt + 1; r := random(); last := create(Kid, born := z); },\n"
    "    off -> on {} when z < 0.5 or (u > 50 and cnt > 3) do { r := r + floor(z * 10); }; }\n";

static void mixed_same_bits(void **state) {
  (void)state;
  outcome n = same(mixed, MS_SEM_SHIFT, 0.01, 4000);
  assert_true(n.transitions > 10);
  n = same(mixed, MS_SEM_LOCATED, 0.02, 2000);
  assert_true(n.transitions > 10);
}

/* Synchronisation with `one:x` bindings read in the action, `all` over a set, and
 * quantifier guards (these stay in the interpreter) beside translated flows. */
static const char sync_prog[] =
    "global Ctl ctl := create(Ctl);\n"
    "type W { export grant; state number got := 0; output continuous number q := 0;\n"
    "  discrete idle { q' = 1 }, busy { q' = -2 };\n"
    "  transition idle -> busy {grant} do { got := got + 1; },\n"
    "             busy -> idle {} when q <= 0; }\n"
    "type Ctl { state set(W) ws := {create(W, q := k / 10) : k in [0 .. 4]};\n"
    "  state number served := 0; W who; output continuous number c := 0;\n"
    "  discrete run { c' = 1 };\n"
    "  transition run -> run {ws:grant(one:x)} when c >= 0.7 and exists w in ws : q(w) > 0.3\n"
    "    do { c := 0; served := served + 1; who := x; }; }\n";

static void sync_same_bits(void **state) {
  (void)state;
  outcome n = same(sync_prog, MS_SEM_SHIFT, 0.01, 3000);
  assert_true(n.transitions > 10);
}

/* Run-time errors give the interpreter's messages. */
static void errors_same(void **state) {
  (void)state;
  outcome n = same("global F f := create(F);\n"
                   "type F { state number a := 1, b := 0; output continuous number x := 0;\n"
                   "  discrete s0 { x' = 1 }, s1;\n"
                   "  transition s0 -> s1 {} when a / b > x do { a := 2; }; }\n",
                   MS_SEM_SHIFT, 0.1, 10);
  assert_int_equal(n.status, MS_ERR_RUNTIME);
  assert_non_null(strstr(n.error, "division by zero in guard of transition s0 -> s1"));
  n = same("global F f := create(F);\n"
           "type G { output number y := 1; }\n"
           "type F { state G g; output continuous number x := 0; discrete s0 { x' = y(g) }; }\n",
           MS_SEM_SHIFT, 0.1, 10);
  assert_int_not_equal(n.status, MS_OK);
  assert_non_null(strstr(n.error, "nil link dereferenced reading 'y' in flow of mode s0"));
}

/* A missing or failing compiler fails the lowering with a clear message. */
static void compiler_errors(void **state) {
  (void)state;
  ms_status st;
  ms_shift_program *p = parse_src("type A { output continuous number x := 0;\n"
                                  "  discrete s { x' = 1 }; }\n", &st);
  assert_int_equal(st, MS_OK);
  ms_shift_lower_options lo = ms_shift_lower_options_default();
  lo.native = 1;
  lo.cc = "/nonexistent/mobshift-cc";
  ms_shift_model *sm = NULL;
  ms_error err;
  ms_error_clear(&err);
  assert_int_equal(ms_shift_lower(p, &lo, &sm, &err), MS_ERR_IO);
  assert_null(sm);
  assert_non_null(strstr(err.message, "native code: '/nonexistent/mobshift-cc' could not be run"));
  lo.cc = "false";
  ms_error_clear(&err);
  assert_int_equal(ms_shift_lower(p, &lo, &sm, &err), MS_ERR_IO);
  assert_non_null(strstr(err.message, "native code: 'false' failed"));
  /* the same program lowers to bytecode afterwards */
  lo.native = 0;
  assert_int_equal(ms_shift_lower(p, &lo, &sm, &err), MS_OK);
  ms_shift_model_free(sm);
  ms_shift_program_free(p);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(road_same_bits), cmocka_unit_test(mixed_same_bits),
      cmocka_unit_test(sync_same_bits), cmocka_unit_test(errors_same),
      cmocka_unit_test(compiler_errors),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
