/* The SHIFT 1998 compatibility suite (tests/shift/compat/README.md): each program runs
 * in mobshift's 1998 order (MS_SWEEP_RESTART, SHIFT semantics) and its transition
 * trace, normalised as normalize.py does, must equal the committed trace of the 1998
 * run-time (compat/traces/NAME.txt, made by make_traces.sh with the 1998 tool chain)
 * collective transition for collective transition, in the same order: the same
 * members, modes and steps. The 1998 run ends its trace at step STEPS - 1, so mobshift
 * runs STEPS - 1 steps. bounce draws random(): mobshift's generator is not the 1998
 * one, so only its SV's transitions (which draw nothing) and the count of each kind
 * of transition of its SV are compared; its Balls' are not. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <mobshift/shift.h>

#define COMPAT MS_SOURCE_DIR "/tests/shift/compat"

typedef struct member {
  char type[32];
  long id;
  char from[32], to[32];
} member;

typedef struct collective {
  long step;
  member *m;
  size_t n, cap;
} collective;

typedef struct trace {
  collective *c;
  size_t n, cap;
} trace;

static void trace_free(trace *t) {
  for (size_t i = 0; i < t->n; i++) free(t->c[i].m);
  free(t->c);
}

/* The value after "key": in a JSON line of mobshift's trace (names need no escapes). */
static const char *field(const char *line, const char *key) {
  const char *p = strstr(line, key);
  assert_non_null(p);
  return p + strlen(key);
}

static void copy_string(char *dst, size_t n, const char *src) {
  size_t k = 0;
  while (src[k] && src[k] != '"' && k + 1 < n) {
    dst[k] = src[k];
    k++;
  }
  dst[k] = '\0';
}

/* Reads the trace mobshift wrote (one JSON object per component transition, "c" the
 * collective transition's number) into collective transitions. */
static trace read_trace(FILE *f, double h) {
  trace t = {0};
  char line[4096];
  long last = -1;
  rewind(f);
  while (fgets(line, sizeof line, f)) {
    long c = strtol(field(line, "\"c\":"), NULL, 10);
    if (c != last) {
      if (t.n == t.cap) {
        t.cap = t.cap ? 2 * t.cap : 256;
        t.c = realloc(t.c, t.cap * sizeof *t.c);
        assert_non_null(t.c);
      }
      t.c[t.n++] = (collective){lround(strtod(field(line, "\"t\":"), NULL) / h), NULL, 0, 0};
      last = c;
    }
    collective *k = &t.c[t.n - 1];
    if (k->n == k->cap) {
      k->cap = k->cap ? 2 * k->cap : 4;
      k->m = realloc(k->m, k->cap * sizeof *k->m);
      assert_non_null(k->m);
    }
    member *m = &k->m[k->n++];
    copy_string(m->type, sizeof m->type, field(line, "\"type\":\""));
    m->id = strtol(field(line, "\"id\":"), NULL, 10);
    copy_string(m->from, sizeof m->from, field(line, "\"from\":\""));
    copy_string(m->to, sizeof m->to, field(line, "\"to\":\""));
  }
  return t;
}

static int by_type_id(const void *a, const void *b) {
  const member *x = a, *y = b;
  int c = strcmp(x->type, y->type);
  return c ? c : (x->id > y->id) - (x->id < y->id);
}

/* One collective transition as normalize.py writes it: "STEP Type:a[-b]:from>to ...". */
static void normalise(collective *k, char *out, size_t cap) {
  qsort(k->m, k->n, sizeof *k->m, by_type_id);
  size_t len = (size_t)snprintf(out, cap, "%ld", k->step);
  for (size_t i = 0; i < k->n;) {
    size_t j = i;
    while (j + 1 < k->n && !strcmp(k->m[j + 1].type, k->m[i].type) &&
           k->m[j + 1].id == k->m[j].id + 1 && !strcmp(k->m[j + 1].from, k->m[i].from) &&
           !strcmp(k->m[j + 1].to, k->m[i].to))
      j++;
    char ids[48];
    if (j == i)
      snprintf(ids, sizeof ids, "%ld", k->m[i].id);
    else
      snprintf(ids, sizeof ids, "%ld-%ld", k->m[i].id, k->m[j].id);
    len += (size_t)snprintf(out + len, len < cap ? cap - len : 0, " %s:%s:%s>%s", k->m[i].type,
                            ids, k->m[i].from, k->m[i].to);
    i = j + 1;
  }
  assert_true(len < cap);
}

/* Runs path (define: a -D argument or NULL; lib: a shared object of external functions
 * or NULL) for steps - 1 steps of h and returns its trace. */
static trace run_program(const char *path, const char *define, const char *lib, double h,
                         long steps) {
  ms_shift_options opt = ms_shift_options_default();
  const char *defs[1] = {define};
  if (define) {
    opt.defines = defs;
    opt.n_defines = 1;
  }
  ms_shift_program *p = NULL;
  ms_error err;
  ms_error_clear(&err);
  ms_status st = ms_shift_parse_file(path, &opt, &p, &err);
  if (st != MS_OK)
    for (int i = 0; i < ms_shift_program_diag_count(p); i++)
      fprintf(stderr, "%s\n", ms_shift_program_diag(p, i)->text);
  assert_int_equal(st, MS_OK);
  ms_shift_lower_options lo = ms_shift_lower_options_default();
  const char *libs[1] = {lib};
  if (lib) {
    lo.libs = libs;
    lo.n_libs = 1;
  }
  ms_shift_model *sm = NULL;
  st = ms_shift_lower(p, &lo, &sm, &err);
  if (st != MS_OK) fprintf(stderr, "lower: %s\n", err.message);
  assert_int_equal(st, MS_OK);
  ms_world_def d = ms_world_def_default();
  d.semantics = MS_SEM_SHIFT;
  d.step = h;
  d.sweep = MS_SWEEP_RESTART;
  ms_world *w = ms_world_create(ms_shift_model_kernel(sm), &d, &err);
  assert_non_null(w);
  FILE *f = tmpfile();
  assert_non_null(f);
  ms_world_trace_transitions(w, f);
  st = ms_world_run_steps(w, steps - 1);
  if (st != MS_OK) fprintf(stderr, "%s\n", ms_world_error(w));
  assert_int_equal(st, MS_OK);
  fflush(f);
  trace t = read_trace(f, h);
  fclose(f);
  ms_world_free(w);
  ms_shift_model_free(sm);
  ms_shift_program_free(p);
  return t;
}

/* Compares with compat/traces/NAME.txt, line for line; only: a type whose lines alone
 * are compared (NULL: all). Returns the lines compared. */
static size_t compare(const char *name, trace *t, const char *only) {
  char path[512];
  snprintf(path, sizeof path, COMPAT "/traces/%s.txt", name);
  FILE *f = fopen(path, "r");
  assert_non_null(f);
  static char want[1 << 16], got[1 << 16];
  size_t i = 0, n = 0;
  while (fgets(want, sizeof want, f)) {
    want[strcspn(want, "\n")] = '\0';
    char prefix[40];
    if (only) {
      snprintf(prefix, sizeof prefix, " %s:", only);
      if (!strstr(want, prefix)) continue;
      while (i < t->n && (normalise(&t->c[i], got, sizeof got), !strstr(got, prefix))) i++;
    }
    if (i >= t->n) {
      fprintf(stderr, "%s: mobshift's trace ends before line '%s'\n", name, want);
      fail();
    }
    if (!only) normalise(&t->c[i], got, sizeof got);
    if (strcmp(want, got)) {
      fprintf(stderr,
              "%s: collective transition %zu differs\n  1998:     %.300s\n  mobshift: %.300s\n",
              name, i, want, got);
      fail();
    }
    i++;
    n++;
  }
  fclose(f);
  if (!only && i != t->n) {
    normalise(&t->c[i], got, sizeof got);
    fprintf(stderr, "%s: mobshift takes more: %.300s\n", name, got);
    fail();
  }
  return n;
}

static void check(const char *name, const char *file, const char *define, const char *lib,
                  double h) {
  char path[512];
  snprintf(path, sizeof path, COMPAT "/%s", file);
  trace t = run_program(path, define, lib, h, 2000);
  compare(name, &t, NULL);
  trace_free(&t);
}

/* The 1998 distribution's examples are another project's programs: they are not in
 * this repository. MS_SHIFT98_EXAMPLES names the examples folder of a checkout of the
 * public repository marcoxa/SHIFT; without it the example tests are skipped (their
 * 1998 traces stay committed), and the programs written here (road98, ball) run. */
static const char *examples_dir(void) {
  const char *d = getenv("MS_SHIFT98_EXAMPLES");
  return d && d[0] ? d : NULL;
}

static void check_example(const char *name, const char *lib) {
  const char *dir = examples_dir();
  if (!dir) {
    fprintf(stderr, "%s: skipped (set MS_SHIFT98_EXAMPLES to a checkout's examples/)\n", name);
    skip();
  }
  char path[1024];
  snprintf(path, sizeof path, "%s/%s.hs", dir, name);
  trace t = run_program(path, NULL, lib, 0.05, 2000);
  compare(name, &t, NULL);
  trace_free(&t);
}

#define EXAMPLE(n)              \
  static void n(void **state) { \
    (void)state;                \
    check_example(#n, NULL);    \
  }
EXAMPLE(linklist)
EXAMPLE(ljoin)
EXAMPLE(manySprings)
EXAMPLE(manySprings2)
EXAMPLE(manySprings3)
EXAMPLE(mutex)
EXAMPLE(particle)
EXAMPLE(precedence)
EXAMPLE(setupprec)

/* cfun.c built by CMake beside the test (tests/CMakeLists.txt builds shift_testfn;
 * cfunction's functions come from its own file, compiled here with the system cc). */
static void cfunction(void **state) {
  (void)state;
  const char *dir = examples_dir();
  if (!dir) {
    fprintf(stderr, "cfunction: skipped (set MS_SHIFT98_EXAMPLES)\n");
    skip();
  }
  char lib[512], cmd[2400];
  snprintf(lib, sizeof lib, "%s/compat98_cfun.so", MS_BINARY_DIR);
  snprintf(cmd, sizeof cmd, "cc -shared -fPIC -w -include stdio.h -o '%s' '%s/cfun.c'", lib,
           dir);
  if (system(cmd) != 0) skip();
  check_example("cfunction", lib);
}

/* Written here (tests/shift/programs/ball.hs): a ball bouncing ever faster, 1939
 * collective transitions in 2000 steps of 0.05 s under the 1998 run-time. */
static void ball(void **state) {
  (void)state;
  trace t = run_program(MS_SOURCE_DIR "/tests/shift/programs/ball.hs", NULL, NULL, 0.05, 2000);
  compare("ball", &t, NULL);
  trace_free(&t);
}

static void road98_100(void **state) {
  (void)state;
  check("road98-100", "road98.hs", "N=100", NULL, 0.01);
}

static void road98_1000(void **state) {
  (void)state;
  check("road98-1000", "road98.hs", "N=1000", NULL, 0.01);
}

/* random(): the SV's three creations (t = 1, 2, 3 s), compared line for line. */
static void bounce(void **state) {
  (void)state;
  const char *dir = examples_dir();
  if (!dir) {
    fprintf(stderr, "bounce: skipped (set MS_SHIFT98_EXAMPLES)\n");
    skip();
  }
  char path[1024];
  snprintf(path, sizeof path, "%s/bounce.hs", dir);
  trace t = run_program(path, NULL, NULL, 0.05, 2000);
  assert_int_equal(compare("bounce", &t, "SV"), 3);
  trace_free(&t);
}

/* The 1998 order's state (the potential transitions, the list order) is the world's:
 * a snapshot taken at step 700 of road98 (N = 100) and restored into another world
 * continues with the same transitions as the original. */
static void snapshot_continues(void **state) {
  (void)state;
  ms_shift_options opt = ms_shift_options_default();
  const char *defs[1] = {"N=100"};
  opt.defines = defs;
  opt.n_defines = 1;
  ms_shift_program *p = NULL;
  ms_error err;
  assert_int_equal(ms_shift_parse_file(COMPAT "/road98.hs", &opt, &p, &err), MS_OK);
  ms_shift_model *sm = NULL;
  assert_int_equal(ms_shift_lower(p, NULL, &sm, &err), MS_OK);
  ms_world_def d = ms_world_def_default();
  d.semantics = MS_SEM_SHIFT;
  d.step = 0.01;
  d.sweep = MS_SWEEP_RESTART;
  ms_world *a = ms_world_create(ms_shift_model_kernel(sm), &d, &err);
  ms_world *b = ms_world_create(ms_shift_model_kernel(sm), &d, &err);
  assert_non_null(a);
  assert_non_null(b);
  assert_int_equal(ms_world_run_steps(a, 700), MS_OK);
  ms_snapshot *snap = ms_world_snapshot(a, &err);
  assert_non_null(snap);
  assert_int_equal(ms_world_restore(b, snap, &err), MS_OK);
  FILE *fa = tmpfile(), *fb = tmpfile();
  ms_world_trace_transitions(a, fa);
  ms_world_trace_transitions(b, fb);
  assert_int_equal(ms_world_run_steps(a, 1000), MS_OK);
  assert_int_equal(ms_world_run_steps(b, 1000), MS_OK);
  trace ta = read_trace(fa, 0.01), tb = read_trace(fb, 0.01);
  assert_true(ta.n > 100);
  assert_int_equal(ta.n, tb.n);
  static char x[1 << 16], y[1 << 16];
  for (size_t i = 0; i < ta.n; i++) {
    normalise(&ta.c[i], x, sizeof x);
    normalise(&tb.c[i], y, sizeof y);
    assert_string_equal(x, y);
  }
  assert_int_equal(ms_world_hash(a), ms_world_hash(b));
  trace_free(&ta);
  trace_free(&tb);
  fclose(fa);
  fclose(fb);
  ms_snapshot_free(snap);
  ms_world_free(a);
  ms_world_free(b);
  ms_shift_model_free(sm);
  ms_shift_program_free(p);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(linklist),
      cmocka_unit_test(ljoin),
      cmocka_unit_test(manySprings),
      cmocka_unit_test(manySprings2),
      cmocka_unit_test(manySprings3),
      cmocka_unit_test(mutex),
      cmocka_unit_test(particle),
      cmocka_unit_test(precedence),
      cmocka_unit_test(setupprec),
      cmocka_unit_test(cfunction),
      cmocka_unit_test(road98_100),
      cmocka_unit_test(road98_1000),
      cmocka_unit_test(bounce),
      cmocka_unit_test(ball),
      cmocka_unit_test(snapshot_continues),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
