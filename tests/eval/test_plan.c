/* Test plans: expansion into cases (grids as cartesian products, zips row by row,
 * explicit cases; counts checked against hand counts), stable ids (the same plan twice,
 * entries reordered, an unrelated entry added), seeds (distinct, reproducible, from the
 * plan seed), overrides against their target's schema, and errors with the plan's
 * file:line:col. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <mobshift/base.h>
#include <mobshift/eval.h>

/* The plan's name places it in models/plans: relative files resolve from there. */
#define PLAN_NAME MS_SOURCE_DIR "/models/plans/test-plan.yaml"

static ms_eval_plan *load(const char *text, ms_error *err) {
  ms_eval_plan *p = NULL;
  ms_status st = ms_eval_plan_load_buffer(PLAN_NAME, text, strlen(text), &p, NULL, err);
  if (st != MS_OK) return NULL;
  return p;
}

static ms_eval_plan *load_ok(const char *text) {
  ms_error err;
  ms_eval_plan *p = load(text, &err);
  if (!p) fail_msg("plan refused: %s", err.message);
  return p;
}

/* Two designs, one scenario, an environment with a 2 x 3 grid and a 4-row zip, and one
 * with two explicit cases; 2 replications. */
static const char *const plan_a =
    "kind: plan\n"
    "name: expansion\n"
    "seed: 11\n"
    "duration: 2min\n"
    "dt: 0.5\n"
    "replications: 2\n"
    "criteria: {warmup: 30s}\n"
    "designs:\n"
    "  - {name: slow, file: ../mob/module.yaml, overrides: {\"controller.natural_period[0]\": "
    "150}}\n"
    "  - {name: fast, file: ../mob/module.yaml, overrides: {\"controller.natural_period[0]\": "
    "80}}\n"
    "scenarios:\n"
    "  - {name: sk}\n"
    "environments:\n"
    "  - name: table\n"
    "    file: ../mob/env-test.yaml\n"
    "    overrides: {current.speed: 0.2}\n"
    "    grid: {wind.direction_deg: [0, 90], waves.direction_deg: [0, 45, 90]}\n"
    "    zip:\n"
    "      keys: [wind.speed, waves.hs, waves.tp]\n"
    "      rows: [[5, 1, 6], [10, 2, 7.5], [15, 3.5, 9], [20, 5, 10.5]]\n"
    "  - name: named\n"
    "    file: ../mob/env-test.yaml\n"
    "    cases:\n"
    "      - {name: calm, wind.speed: 0, waves.hs: 0.5}\n"
    "      - {name: spectrum, waves.spectrum: jonswap}\n";

/* The same plan with the designs and environments in another order, other spacing, and
 * an unrelated environment added. */
static const char *const plan_b =
    "kind: plan\n"
    "name: expansion\n"
    "seed: 11\n"
    "replications: 2\n"
    "dt: 0.5\n"
    "duration: 120\n"
    "criteria: {warmup: 30}\n"
    "designs:\n"
    "  - {name: fast, file: ../mob/module.yaml, overrides: {\"controller.natural_period[0]\": "
    "80}}\n"
    "  - {name: slow, file: ../mob/module.yaml, overrides: {\"controller.natural_period[0]\": "
    "150}}\n"
    "scenarios:\n"
    "  - {name: sk}\n"
    "environments:\n"
    "  - name: extra\n"
    "    file: ../mob/env-calm.yaml\n"
    "  - name: named\n"
    "    file: ../mob/env-test.yaml\n"
    "    cases:\n"
    "      - {name: spectrum, waves.spectrum: jonswap}\n"
    "      - {name: calm, waves.hs: 0.5, wind.speed: 0}\n"
    "  - name: table\n"
    "    file: ../mob/env-test.yaml\n"
    "    zip:\n"
    "      keys: [wind.speed, waves.hs, waves.tp]\n"
    "      rows: [[5, 1, 6], [10, 2, 7.5], [15, 3.5, 9], [20, 5, 10.5]]\n"
    "    grid: {waves.direction_deg: [0, 45, 90], wind.direction_deg: [0, 90]}\n"
    "    overrides: {current.speed: 0.2}\n";

/* A key for a case that does not depend on ids: design, environment, variant, sorted
 * parameters, replicate. */
static void case_key(const ms_eval_plan *p, const ms_eval_case *c, char *buf, size_t n) {
  const ms_eval_plan_def *d = ms_eval_plan_def_of(p);
  ms_eval_param ps[MS_EVAL_MAX_CASE_OVERRIDES];
  int np = ms_eval_case_params(p, c, ps);
  char params[2048] = "";
  for (int pass = 0; pass < np; pass++) { /* selection sort by key: few entries */
    int best = -1;
    for (int i = 0; i < np; i++)
      if (ps[i].key[0] && (best < 0 || strcmp(ps[i].key, ps[best].key) < 0)) best = i;
    char v[MS_EVAL_KEY_SIZE + MS_EVAL_TEXT_SIZE + 32];
    snprintf(v, sizeof v, "%s=%s%.17g;", ps[best].key,
             ps[best].value.is_text ? ps[best].value.text : "",
             ps[best].value.is_text ? 0.0 : ps[best].value.number);
    strncat(params, v, sizeof params - strlen(params) - 1);
    ps[best].key[0] = '\0';
  }
  snprintf(buf, n, "%s|%s|%s|%s|%d", d->designs[c->design].name,
           d->environments[c->environment].name,
           c->env_case >= 0 ? d->environments[c->environment].cases[c->env_case].name : "",
           params, c->replicate);
}

static const ms_eval_param *param(const ms_eval_param *ps, int n, const char *key) {
  for (int i = 0; i < n; i++)
    if (!strcmp(ps[i].key, key)) return &ps[i];
  return NULL;
}

static void counts_by_hand(void **state) {
  (void)state;
  ms_eval_plan *p = load_ok(plan_a);
  /* designs 2 x scenarios 1 x (table: grid 2 x 3 x zip 4 = 24 + named: 2 cases) x 2
   * replications = 2 x 26 x 2 = 104 */
  assert_int_equal(ms_eval_plan_case_count(p), 104);
  int table = 0, named = 0, calm = 0;
  for (int i = 0; i < ms_eval_plan_case_count(p); i++) {
    const ms_eval_case *c = ms_eval_plan_case(p, i);
    ms_eval_param ps[MS_EVAL_MAX_CASE_OVERRIDES];
    int n = ms_eval_case_params(p, c, ps);
    if (c->environment == 0) {
      table++;
      assert_int_equal(n, 1 + 2 + 3); /* the fixed current, two grid keys, three zip keys */
      assert_true(param(ps, n, "current.speed")->value.number == 0.2);
      /* the zip's keys vary together: one row of the table */
      double u = param(ps, n, "wind.speed")->value.number,
             hs = param(ps, n, "waves.hs")->value.number,
             tp = param(ps, n, "waves.tp")->value.number;
      const double rows[4][3] = {{5, 1, 6}, {10, 2, 7.5}, {15, 3.5, 9}, {20, 5, 10.5}};
      int found = 0;
      for (int r = 0; r < 4; r++)
        found += rows[r][0] == u && rows[r][1] == hs && rows[r][2] == tp;
      assert_int_equal(found, 1);
      assert_int_equal(c->env_case, -1);
    } else {
      named++;
      assert_true(c->env_case >= 0);
      if (!strcmp(ms_eval_plan_def_of(p)->environments[1].cases[c->env_case].name, "calm")) {
        calm++;
        assert_int_equal(n, 2);
        assert_true(param(ps, n, "wind.speed")->value.number == 0);
      }
    }
    assert_true(c->duration == 120.0);
  }
  assert_int_equal(table, 2 * 24 * 2);
  assert_int_equal(named, 2 * 2 * 2);
  assert_int_equal(calm, 2 * 2);
  /* every (wind direction, wave direction, zip row) combination once per design and
   * replicate: 2 x 3 x 4 = 24 distinct triples */
  int seen[2][3][4] = {{{0}}};
  for (int i = 0; i < ms_eval_plan_case_count(p); i++) {
    const ms_eval_case *c = ms_eval_plan_case(p, i);
    if (c->environment == 0 && c->design == 0 && c->replicate == 0)
      seen[c->rows[0]][c->rows[1]][c->rows[2]]++;
  }
  for (int a = 0; a < 2; a++)
    for (int b = 0; b < 3; b++)
      for (int z = 0; z < 4; z++) assert_int_equal(seen[a][b][z], 1);
  ms_eval_plan_free(p);
}

static void ids_stable(void **state) {
  (void)state;
  ms_eval_plan *a = load_ok(plan_a), *a2 = load_ok(plan_a), *b = load_ok(plan_b);
  int n = ms_eval_plan_case_count(a);
  assert_int_equal(ms_eval_plan_case_count(a2), n);
  /* plan_b has the extra environment: 2 designs x 1 variant x 2 replicates more */
  assert_int_equal(ms_eval_plan_case_count(b), n + 4);
  char ka[2300], kb[2300];
  int matched = 0;
  for (int i = 0; i < n; i++) {
    const ms_eval_case *c = ms_eval_plan_case(a, i);
    assert_string_equal(c->id, ms_eval_plan_case(a2, i)->id);
    assert_int_equal(strlen(c->id), 16);
    assert_true(c->seed == ms_eval_plan_case(a2, i)->seed);
    int j = ms_eval_plan_find(b, c->id);
    assert_true(j >= 0);
    case_key(a, c, ka, sizeof ka);
    case_key(b, ms_eval_plan_case(b, j), kb, sizeof kb);
    assert_string_equal(ka, kb); /* the same content behind the same id */
    assert_true(c->seed == ms_eval_plan_case(b, j)->seed);
    matched++;
  }
  assert_int_equal(matched, n);
  ms_eval_plan_free(a);
  ms_eval_plan_free(a2);
  ms_eval_plan_free(b);
}

static int u64_cmp(const void *x, const void *y) {
  uint64_t a = *(const uint64_t *)x, b = *(const uint64_t *)y;
  return a < b ? -1 : a > b;
}

/* The seed rule: (plan seed, design, environment variant, dt, replicate); the scenario and
 * the duration change the id, not the seed (common random numbers across scenarios). */
static void seeds_shared_across_scenarios(void **state) {
  (void)state;
  static const char *const text =
      "kind: plan\nname: crn\nseed: 5\nduration: 2min\ndt: 0.5\nreplications: 2\n"
      "criteria: {warmup: 30s}\n"
      "designs:\n  - {name: a, file: ../mob/module.yaml}\n"
      "scenarios:\n  - {name: s1}\n  - {name: s2, duration: 3min}\n"
      "environments:\n  - {name: e, file: ../mob/env-test.yaml, grid: {wind.speed: [5, 9]}}\n";
  ms_eval_plan *p = load_ok(text);
  int n = ms_eval_plan_case_count(p);
  assert_int_equal(n, 8);
  int same = 0;
  for (int i = 0; i < n; i++)
    for (int j = i + 1; j < n; j++) {
      const ms_eval_case *a = ms_eval_plan_case(p, i), *b = ms_eval_plan_case(p, j);
      assert_string_not_equal(a->id, b->id);
      int twins = a->replicate == b->replicate && a->rows[0] == b->rows[0];
      assert_int_equal(a->seed == b->seed, twins); /* only the scenario differs */
      same += twins;
    }
  assert_int_equal(same, 4);
  /* dt is part of the streams' hash */
  char *other = strdup(text);
  memcpy(strstr(other, "dt: 0.5"), "dt: 0.4", 7);
  ms_eval_plan *q = load_ok(other);
  for (int i = 0; i < n; i++)
    assert_true(ms_eval_plan_case(p, i)->seed != ms_eval_plan_case(q, i)->seed);
  ms_eval_plan_free(q);
  free(other);
  ms_eval_plan_free(p);
}

static void seeds_distinct_and_derived(void **state) {
  (void)state;
  ms_eval_plan *p = load_ok(plan_a);
  int n = ms_eval_plan_case_count(p);
  uint64_t *s = malloc(sizeof *s * (size_t)n);
  for (int i = 0; i < n; i++) s[i] = ms_eval_plan_case(p, i)->seed;
  qsort(s, (size_t)n, sizeof *s, u64_cmp);
  for (int i = 1; i < n; i++) assert_true(s[i] != s[i - 1]);
  /* the replicates of one case: ms_seed_derive(plan seed, content, replicate, 0) with the
   * same content, so their seeds differ only through the replicate index */
  const ms_eval_case *c0 = NULL, *c1 = NULL;
  for (int i = 0; i < n && !c1; i++) {
    const ms_eval_case *c = ms_eval_plan_case(p, i);
    if (c->replicate == 0 && !c0)
      c0 = c;
    else if (c0 && c->replicate == 1 && c->design == c0->design &&
             c->environment == c0->environment && c->env_case == c0->env_case &&
             !memcmp(c->rows, c0->rows, sizeof c->rows))
      c1 = c;
  }
  assert_non_null(c1);
  assert_true(c0->seed != c1->seed);
  assert_string_not_equal(c0->id, c1->id);
  /* another plan seed: every seed changes, no id does */
  char *other = strdup(plan_a);
  memcpy(strstr(other, "seed: 11"), "seed: 12", 8);
  ms_eval_plan *q = load_ok(other);
  for (int i = 0; i < n; i++) {
    assert_string_equal(ms_eval_plan_case(p, i)->id, ms_eval_plan_case(q, i)->id);
    assert_true(ms_eval_plan_case(p, i)->seed != ms_eval_plan_case(q, i)->seed);
  }
  ms_eval_plan_free(q);
  free(other);
  free(s);
  ms_eval_plan_free(p);
}

/* Overrides land at their schema paths; bad keys and values are refused. */
static void overrides_on_definitions(void **state) {
  (void)state;
  ms_mob_env_def e = ms_mob_env_def_default();
  ms_error err;
  ms_eval_param p = {.key = "wind.speed", .value = {.number = 17.5}};
  assert_int_equal(ms_eval_override_apply(&ms_mob_env_schema, &e, &p, NULL, &err), MS_OK);
  assert_true(e.wind.speed == 17.5);
  ms_eval_param sp = {.key = "waves.spectrum", .value = {.is_text = 1, .text = "jonswap"}};
  assert_int_equal(ms_eval_override_apply(&ms_mob_env_schema, &e, &sp, NULL, &err), MS_OK);
  assert_int_equal(e.waves.spectrum, 3); /* bretschneider, pierson_moskowitz, ittc, jonswap */
  ms_dp_def d = ms_dp_def_default();
  ms_eval_param np = {.key = "controller.natural_period[2]", .value = {.number = 222}};
  assert_int_equal(ms_eval_override_apply(&ms_dp_schema, &d, &np, NULL, &err), MS_OK);
  assert_true(d.controller.natural_period[2] == 222);
  ms_eval_param kind = {.key = "controller.kind", .value = {.is_text = 1, .text = "plugin"}};
  assert_int_equal(ms_eval_override_apply(&ms_dp_schema, &d, &kind, NULL, &err), MS_OK);
  assert_int_equal(d.controller.kind, MS_DP_CONTROLLER_PLUGIN);
  /* a named list item: the plug-in's parameter kp */
  d.controller.n_params = 1;
  snprintf(d.controller.params[0].name, sizeof d.controller.params[0].name, "kp");
  ms_eval_param kp = {.key = "controller.parameters.kp.value", .value = {.number = 3.25}};
  assert_int_equal(ms_eval_override_apply(&ms_dp_schema, &d, &kp, NULL, &err), MS_OK);
  assert_true(d.controller.params[0].value == 3.25);
  const struct {
    const char *key;
    double v;
    const char *text;
    const char *msg;
  } bad[] = {
      {"wind.sped", 1, NULL, "'sped' is not a key"},
      {"wind.speed", -1, NULL, "out of range"},
      {"wind.speed", NAN, NULL, "not finite"},
      {"wind", 1, NULL, "is a mapping"},
      {"waves.spectrum", 0, "jonswop", "is not one of"},
      {"wind.speed[1]", 1, NULL, "not a list"},
      {"wind..speed", 1, NULL, "malformed"},
  };
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    ms_eval_param b = {.value = {.number = bad[i].v}};
    snprintf(b.key, sizeof b.key, "%s", bad[i].key);
    if (bad[i].text)
      b.value.is_text = 1, snprintf(b.value.text, sizeof b.value.text, "%s", bad[i].text);
    assert_int_equal(ms_eval_override_apply(&ms_mob_env_schema, &e, &b, NULL, &err),
                     MS_ERR_SCHEMA);
    if (!strstr(err.message, bad[i].msg)) fail_msg("%s: '%s'", bad[i].key, err.message);
  }
  ms_eval_param arr = {.key = "controller.natural_period[3]", .value = {.number = 1}};
  assert_int_equal(ms_eval_override_apply(&ms_dp_schema, &d, &arr, NULL, &err), MS_ERR_SCHEMA);
  assert_non_null(strstr(err.message, "3 elements"));
}

/* Each bad plan gives its error at the plan's line and column. */
static void errors_with_positions(void **state) {
  (void)state;
  const struct {
    const char *text;
    const char *where; /* ":line:col:" */
    const char *msg;
  } bad[] = {
      {"kind: plan\nname: x\nduration: 1min\ndesigns: [{name: a, file: ../mob/module.yaml}]\n"
       "environments:\n  - {name: e, file: ../mob/env-test.yaml, grid: {wind.sped: [1, 2]}}\n",
       ":6:", "'sped' is not a key"},
      {"kind: plan\nname: x\nduration: 1min\ndesigns: [{name: a, file: ../mob/module.yaml}]\n"
       "environments:\n  - name: e\n    file: ../mob/env-test.yaml\n    zip: {keys: "
       "[wind.speed, waves.hs], rows: [[1, 2], [3]]}\n",
       ":8:", "expected 2 numbers"},
      {"kind: plan\nname: x\nduration: 1min\ndesigns:\n  - {name: a, file: "
       "../mob/module.yaml}\n"
       "  - {name: a, file: ../mob/module.yaml}\nenvironments: [{name: e, file: "
       "../mob/env-test.yaml}]\n",
       "", "given twice"},
      {"kind: plan\nname: x\nduration: 1min\ndesigns: [{name: a, file: ../mob/env-test.yaml}]\n"
       "environments: [{name: e, file: ../mob/env-test.yaml}]\n",
       ":4:", "expected kind module or mob"},
      {"kind: plan\nname: x\nduration: 1min\ndesigns: [{name: a, file: ../mob/nothere.yaml}]\n"
       "environments: [{name: e, file: ../mob/env-test.yaml}]\n",
       ":4:", "nothere.yaml"},
      {"kind: plan\nname: x\nduration: 1min\nreplications: 0\ndesigns: [{name: a, file: "
       "../mob/module.yaml}]\n"
       "environments: [{name: e, file: ../mob/env-test.yaml}]\n",
       ":4:", "out of range"},
      {"kind: plan\nname: x\nduration: 1min\ncolour: red\ndesigns: [{name: a, file: "
       "../mob/module.yaml}]\n"
       "environments: [{name: e, file: ../mob/env-test.yaml}]\n",
       ":4:1:", "unknown key 'colour'"},
      {"kind: plan\nname: x\nduration: 1min\ndesigns: [{name: a, file: ../mob/module.yaml, "
       "overrides: {\"controller.natural_period[0]\": -5}}]\nenvironments: [{name: e, file: "
       "../mob/env-test.yaml}]\n",
       ":4:", "out of range"},
      {"kind: plan\nname: x\nduration: 1min\ncriteria: {warmup: 2min}\ndesigns: [{name: a, "
       "file: ../mob/module.yaml}]\n"
       "environments: [{name: e, file: ../mob/env-test.yaml}]\n",
       "", "not shorter than the duration"},
      {"kind: plan\nname: x\nduration: 1min\ndesigns: [{name: a, file: ../mob/module.yaml}]\n"
       "environments:\n  - {name: e, file: ../mob/env-test.yaml, overrides: {wind.speed: 3}, "
       "grid: {wind.speed: [1, 2]}}\n",
       "", "both a fixed override and varied"},
      {"kind: module\nname: x\n", ":1:", "expected 'kind: plan'"},
  };
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    ms_error err;
    ms_diags diags;
    ms_diags_init(&diags, 0);
    ms_eval_plan *p = NULL;
    ms_status st =
        ms_eval_plan_load_buffer(PLAN_NAME, bad[i].text, strlen(bad[i].text), &p, &diags, &err);
    if (st == MS_OK) fail_msg("plan %zu accepted", i);
    assert_null(p);
    if (!strstr(err.message, bad[i].msg) || !strstr(err.message, bad[i].where) ||
        !strstr(err.message, "test-plan.yaml"))
      fail_msg("plan %zu: '%s'", i, err.message);
    assert_true(diags.total >= 1);
    ms_diags_free(&diags);
  }
}

/* The shipped small plan loads and expands to its documented count. */
static void shipped_small_plan(void **state) {
  (void)state;
  ms_eval_plan *p = NULL;
  ms_error err;
  ms_status st = ms_eval_plan_load(MS_SOURCE_DIR "/models/plans/small.yaml", &p, NULL, &err);
  if (st != MS_OK) fail_msg("%s", err.message);
  /* 2 designs x 1 scenario x (2 x 2 grid + 1 explicit case) x 2 replications = 20 */
  assert_int_equal(ms_eval_plan_case_count(p), 20);
  char json[4096];
  int n = ms_eval_case_json(p, ms_eval_plan_case(p, 0), json, sizeof json);
  assert_true(n > 0 && (size_t)n < sizeof json);
  assert_non_null(strstr(json, "\"design\":\"builtin\""));
  ms_eval_plan_free(p);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(counts_by_hand),
      cmocka_unit_test(ids_stable),
      cmocka_unit_test(seeds_distinct_and_derived),
      cmocka_unit_test(seeds_shared_across_scenarios),
      cmocka_unit_test(overrides_on_definitions),
      cmocka_unit_test(errors_with_positions),
      cmocka_unit_test(shipped_small_plan),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
