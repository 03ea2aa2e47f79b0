/* Shared phases: cases of one group run in one world give, case by case, the same bits
 * as each run alone from its start (every metric, every recorded sample); groups form
 * only of cases whose world is built from the same things (design, environment variant,
 * seed) and whose scenarios start alike; scenarios that part at 20 min run the warm-up
 * once and branch from a snapshot; a world stopped mid-way fails only the cases not
 * finished; the paper plan's expansion and groups. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <mobshift/eval.h>

#define SMALL MS_SOURCE_DIR "/models/plans/small.yaml"

/* The small plan's design and environment with three scenarios: the small scenario under
 * two names (equal content), and station keeping without commands. */
static const char two_scenarios[] =
    "kind: plan\nname: share\nseed: 7\nduration: 5min\ndt: 0.5\nrecord_every: 10s\n"
    "criteria: {warmup: 1min, limits: {radial_error_max: {max: 10}}}\n"
    "designs: [{name: builtin, file: ../mob/module.yaml}]\n"
    "scenarios:\n"
    "  - {name: a, file: scenario-small.yaml}\n"
    "  - {name: a_again, file: scenario-small.yaml, duration: 4min}\n"
    "  - {name: quiet}\n"
    "environments: [{name: sea, file: ../mob/env-test.yaml, grid: {wind.speed: [8, 14]}}]\n";

static ms_eval_plan *load_text(const char *text) {
  ms_eval_plan *p = NULL;
  ms_error err;
  if (ms_eval_plan_load_buffer(MS_SOURCE_DIR "/models/plans/share-test.yaml", text,
                               strlen(text), &p, NULL, &err) != MS_OK)
    fail_msg("%s", err.message);
  return p;
}

static ms_eval_runner *runner(const ms_eval_plan *p) {
  ms_eval_runner *r = NULL;
  ms_error err;
  if (ms_eval_runner_create(p, &r, &err) != MS_OK) fail_msg("%s", err.message);
  return r;
}

static const ms_eval_metric *metric(const ms_eval_result *r, const char *name) {
  for (int i = 0; i < r->n_metrics; i++)
    if (!strcmp(r->metrics[i].name, name)) return &r->metrics[i];
  return NULL;
}

static void same_bits(const ms_eval_result *a, const ms_eval_result *b) {
  assert_int_equal(a->n_metrics, b->n_metrics);
  for (int i = 0; i < a->n_metrics; i++) {
    assert_string_equal(a->metrics[i].name, b->metrics[i].name);
    assert_memory_equal(&a->metrics[i].value, &b->metrics[i].value, sizeof(double));
  }
  assert_true(a->sim_time == b->sim_time && a->steps == b->steps);
  assert_int_equal(a->n_samples, b->n_samples);
  if (a->n_samples)
    assert_memory_equal(a->samples, b->samples, sizeof *a->samples * (size_t)a->n_samples);
}

/* The first case of the small plan at 120 s (the failure's instant: its event kept),
 * 200 s recorded, and its own 300 s not recorded: one world of 300 s. Each equals its
 * run alone bit for bit. Known answers: dt 0.5 s, warm-up 60 s, so a case of T seconds
 * has (T - 60) / 0.5 + 1 counted samples (121, 281, 481); recorded every 5 s, 200 s
 * keeps 41 samples. */
static void group_equals_unshared(void **state) {
  (void)state;
  ms_eval_plan *p = NULL;
  ms_error err;
  if (ms_eval_plan_load(SMALL, &p, NULL, &err) != MS_OK) fail_msg("%s", err.message);
  ms_eval_runner *r = runner(p);
  ms_eval_case c[3];
  c[0] = c[1] = c[2] = *ms_eval_plan_case(p, 0);
  c[0].duration = 120, c[0].record = 0;
  c[1].duration = 200, c[1].record = 1;
  c[2].duration = 300, c[2].record = 0;
  const ms_eval_case *g[3] = {&c[1], &c[0], &c[2]}; /* any order */
  ms_eval_result shared[3], alone[3];
  ms_status st[3];
  ms_error errs[3];
  for (int i = 0; i < 3; i++) ms_eval_result_init(&shared[i]), ms_eval_result_init(&alone[i]);
  if (ms_eval_group_run(r, g, 3, shared, st, errs, &err) != MS_OK) fail_msg("%s", err.message);
  for (int i = 0; i < 3; i++) {
    assert_int_equal(st[i], MS_OK);
    if (ms_eval_case_run(r, g[i], &alone[i], &err) != MS_OK) fail_msg("%s", err.message);
    same_bits(&shared[i], &alone[i]);
  }
  assert_true(metric(&shared[1], "samples")->value == 121);
  assert_true(metric(&shared[0], "samples")->value == 281);
  assert_true(metric(&shared[2], "samples")->value == 481);
  assert_true(metric(&shared[1], "event_1_time")->value == 120.0);
  assert_int_equal(shared[0].n_samples, 41);
  assert_int_equal(shared[1].n_samples, 0);
  assert_true(shared[2].sim_time == 300.0 && shared[2].steps == 600);
  /* the longer case saw more: its statistics differ from the shorter ones' */
  assert_true(metric(&shared[2], "radial_error_rms")->value !=
              metric(&shared[0], "radial_error_rms")->value);
  /* shared time: each case's duration, the longest the next longest's */
  assert_true(ms_eval_share_prefix(g, 3, 0) == 200 && ms_eval_share_prefix(g, 3, 1) == 120 &&
              ms_eval_share_prefix(g, 3, 2) == 200 && ms_eval_share_prefix(g, 1, 0) == 0);
  printf("120/200/300 s in one world: radial rms %.6f / %.6f / %.6f m, the same bits alone\n",
         metric(&shared[1], "radial_error_rms")->value,
         metric(&shared[0], "radial_error_rms")->value,
         metric(&shared[2], "radial_error_rms")->value);
  for (int i = 0; i < 3; i++) ms_eval_result_free(&shared[i]), ms_eval_result_free(&alone[i]);
  ms_eval_runner_free(r);
  ms_eval_plan_free(p);
}

/* Which cases group. The plan's own cases: the seed leaves the scenario and duration out,
 * so per variant a and a_again (equal content, other name and duration) group; quiet
 * (another ramp: the worlds differ from the start) and the other wind speed do not:
 * 4 groups. With the seeds made equal the same. */
static void grouping(void **state) {
  (void)state;
  ms_eval_plan *p = load_text(two_scenarios);
  ms_eval_runner *r = runner(p);
  int n = ms_eval_plan_case_count(p);
  assert_int_equal(n, 6);
  const ms_eval_case *idx[6];
  int group[6], ng = -1;
  ms_error err;
  for (int i = 0; i < n; i++) idx[i] = ms_eval_plan_case(p, i);
  assert_int_equal(ms_eval_share_groups(r, idx, n, group, &ng, &err), MS_OK);
  assert_int_equal(ng, 4);
  /* the same seed everywhere: copies of the plan's cases */
  ms_eval_plan *q = load_text(two_scenarios);
  const ms_eval_plan_def *d = ms_eval_plan_def_of(q);
  ms_eval_case cs[6];
  for (int i = 0; i < n; i++) cs[i] = *ms_eval_plan_case(q, i), cs[i].seed = 12345;
  for (int i = 0; i < n; i++) idx[i] = &cs[i];
  ms_eval_runner *rq = runner(q);
  assert_int_equal(ms_eval_share_groups(rq, idx, n, group, &ng, &err), MS_OK);
  assert_int_equal(ng, 4);
  for (int i = 0; i < n; i++)
    for (int j = 0; j < n; j++) {
      const char *si = d->scenarios[cs[i].scenario].name,
                 *sj = d->scenarios[cs[j].scenario].name;
      int same_sc = !strcmp(si, sj) || (strncmp(si, "a", 1) == 0 && strncmp(sj, "a", 1) == 0);
      int expect = cs[i].rows[0] == cs[j].rows[0] && same_sc;
      assert_int_equal(group[i] == group[j], expect);
      assert_int_equal(ms_eval_cases_shareable(rq, &cs[i], &cs[j]), expect);
    }
  /* a group's cases, run together, equal their runs alone (4 min and 5 min) */
  int a = -1, b = -1;
  for (int i = 0; i < n; i++)
    for (int j = 0; j < n; j++)
      if (i != j && group[i] == group[j] && cs[i].duration < cs[j].duration) a = i, b = j;
  assert_true(a >= 0 && cs[a].duration == 240 && cs[b].duration == 300);
  const ms_eval_case *g[2] = {&cs[a], &cs[b]};
  ms_eval_result sh[2], al[2];
  ms_status st[2];
  ms_error errs[2];
  for (int i = 0; i < 2; i++) ms_eval_result_init(&sh[i]), ms_eval_result_init(&al[i]);
  if (ms_eval_group_run(rq, g, 2, sh, st, errs, &err) != MS_OK) fail_msg("%s", err.message);
  for (int i = 0; i < 2; i++) {
    if (ms_eval_case_run(rq, g[i], &al[i], &err) != MS_OK) fail_msg("%s", err.message);
    same_bits(&sh[i], &al[i]);
  }
  assert_non_null(metric(&sh[0], "criteria_met"));
  /* cases that do not share are refused before anything runs */
  const ms_eval_case *bad[2] = {&cs[a], &cs[(a + 1) % n]};
  if (ms_eval_cases_shareable(rq, bad[0], bad[1])) bad[1] = &cs[(a + 2) % n];
  assert_false(ms_eval_cases_shareable(rq, bad[0], bad[1]));
  assert_int_equal(ms_eval_group_run(rq, bad, 2, sh, st, errs, &err), MS_ERR_ARG);
  assert_non_null(strstr(err.message, "do not share"));
  assert_int_equal(ms_eval_group_run(rq, bad, 0, sh, st, errs, &err), MS_ERR_ARG);
  ms_eval_case foreign = cs[0];
  foreign.environment = 1; /* the plan has one */
  const ms_eval_case *fp = &foreign;
  assert_int_equal(ms_eval_share_groups(rq, &fp, 1, group, &ng, &err), MS_ERR_ARG);
  for (int i = 0; i < 2; i++) ms_eval_result_free(&sh[i]), ms_eval_result_free(&al[i]);
  ms_eval_runner_free(r), ms_eval_runner_free(rq);
  ms_eval_plan_free(p), ms_eval_plan_free(q);
}

/* Many cases group quickly, at most MS_EVAL_MAX_GROUP to a group: 2000 copies of one
 * case (one seed) make ceil(2000 / 64) = 32 groups, 64 cases each but the last (16);
 * 100 000 cases of distinct seeds make 100 000 groups. */
static void large_groups(void **state) {
  (void)state;
  ms_eval_plan *q = load_text(two_scenarios);
  ms_eval_runner *rq = runner(q);
  enum { N = 2000 };
  static const ms_eval_case *idx[N];
  static int group[N], count[N];
  ms_eval_case c0 = *ms_eval_plan_case(q, 0);
  for (int i = 0; i < N; i++) idx[i] = &c0; /* case 0 again and again */
  int ng = 0;
  ms_error err;
  assert_int_equal(ms_eval_share_groups(rq, idx, N, group, &ng, &err), MS_OK);
  assert_int_equal(ng, 32);
  memset(count, 0, sizeof count);
  for (int i = 0; i < N; i++) count[group[i]]++;
  for (int k = 0; k < 31; k++) assert_int_equal(count[k], 64);
  assert_int_equal(count[31], 16);
  assert_true(group[0] == 0 && group[64] == 1 && group[N - 1] == 31);
  /* 100 000 cases of distinct seeds (the plan limit): as many groups, in input order */
  enum { M = MS_EVAL_MAX_CASES };
  static ms_eval_case many[M];
  static const ms_eval_case *mp[M];
  static int mg[M];
  for (int i = 0; i < M; i++) many[i] = c0, many[i].seed = 1000 + (uint64_t)i, mp[i] = &many[i];
  assert_int_equal(ms_eval_share_groups(rq, mp, M, mg, &ng, &err), MS_OK);
  assert_int_equal(ng, M);
  for (int i = 0; i < M; i++) assert_int_equal(mg[i], i);
  ms_eval_runner_free(rq);
  ms_eval_plan_free(q);
}

/* A MOB design's group: the modules' statistics and the MOB's figures (uptime, bridges,
 * time per supervisor mode) of a 60 s and a 90 s case in one world equal their runs
 * alone; the MOB figures count (T - 30) / 0.5 + 1 samples after the 30 s warm-up, so
 * mob.time_* sum to 61 x 0.5 = 30.5 s and 121 x 0.5 = 60.5 s. */
static void mob_group(void **state) {
  (void)state;
  ms_eval_plan *p = load_text(
      "kind: plan\nname: mob\nduration: 90s\ndt: 0.5\ncriteria: {warmup: 30s}\n"
      "designs: [{name: mob3, file: ../mob/mob-3.yaml}]\n"
      "environments: [{name: calm, file: ../mob/env-calm.yaml}]\n");
  ms_eval_runner *r = runner(p);
  ms_eval_case c[2];
  c[0] = c[1] = *ms_eval_plan_case(p, 0);
  c[0].duration = 60;
  const ms_eval_case *g[2] = {&c[0], &c[1]};
  ms_eval_result sh[2], al[2];
  ms_status st[2];
  ms_error errs[2], err;
  for (int i = 0; i < 2; i++) ms_eval_result_init(&sh[i]), ms_eval_result_init(&al[i]);
  if (ms_eval_group_run(r, g, 2, sh, st, errs, &err) != MS_OK) fail_msg("%s", err.message);
  for (int i = 0; i < 2; i++) {
    if (ms_eval_case_run(r, g[i], &al[i], &err) != MS_OK) fail_msg("%s", err.message);
    same_bits(&sh[i], &al[i]);
    double mode_time = 0;
    for (int k = 0; k < sh[i].n_metrics; k++)
      if (!strncmp(sh[i].metrics[k].name, "mob.time_", 9)) mode_time += sh[i].metrics[k].value;
    assert_true(mode_time == (i == 0 ? 30.5 : 60.5));
  }
  assert_non_null(metric(&sh[0], "bridge_2.usable_fraction"));
  for (int i = 0; i < 2; i++) ms_eval_result_free(&sh[i]), ms_eval_result_free(&al[i]);
  ms_eval_runner_free(r);
  ms_eval_plan_free(p);
}

/* A world stopped at 127.5 s (the stop check every 256 steps) fails the cases that had
 * not ended; the 120 s case is done and equals its run alone. */
static int stop_now(void *user) {
  (void)user;
  return 1;
}

static void stopped_group(void **state) {
  (void)state;
  ms_eval_plan *p = NULL;
  ms_error err;
  if (ms_eval_plan_load(SMALL, &p, NULL, &err) != MS_OK) fail_msg("%s", err.message);
  ms_eval_runner *r = runner(p);
  ms_eval_case c[2];
  c[0] = c[1] = *ms_eval_plan_case(p, 0);
  c[0].duration = 120, c[1].duration = 300;
  const ms_eval_case *g[2] = {&c[0], &c[1]};
  ms_eval_result sh[2], al;
  ms_status st[2];
  ms_error errs[2];
  ms_eval_result_init(&sh[0]), ms_eval_result_init(&sh[1]), ms_eval_result_init(&al);
  if (ms_eval_case_run(r, &c[0], &al, &err) != MS_OK) fail_msg("%s", err.message);
  ms_eval_runner_set_stop(r, stop_now, NULL);
  assert_int_equal(ms_eval_group_run(r, g, 2, sh, st, errs, &err), MS_ERR_CALLBACK);
  assert_int_equal(st[0], MS_OK);
  assert_int_equal(st[1], MS_ERR_CALLBACK);
  assert_non_null(strstr(errs[1].message, "stopped at t=127.5 s"));
  assert_non_null(strstr(err.message, c[1].id));
  same_bits(&sh[0], &al);
  ms_eval_result_free(&sh[0]), ms_eval_result_free(&sh[1]), ms_eval_result_free(&al);
  ms_eval_runner_free(r);
  ms_eval_plan_free(p);
}

/* The paper's scenarios after one shared warm-up: intact, bus A blackout at 20 min and
 * dgps1 drifting at 20 min (models/plans/scenario-*.yaml), 25 min each: one group that
 * runs 20 min once (the branch step at 1199.5 s, the last before the failures) and 5 min
 * per scenario; each case equals its run from the start bit for bit, every metric and
 * every recorded sample. The failures change the outcome (the intact case has no
 * event_1_time; the radial error rms differs). */
static const char three_scenarios[] =
    "kind: plan\nname: branches\nseed: 3\nduration: 25min\ndt: 0.5\nrecord_every: 30s\n"
    "criteria: {warmup: 15min}\n"
    "designs: [{name: builtin, file: ../mob/module.yaml, record: true}]\n"
    "scenarios:\n  - {name: intact, file: scenario-intact.yaml}\n"
    "  - {name: bus, file: scenario-bus.yaml}\n  - {name: drift, file: scenario-drift.yaml}\n"
    "environments: [{name: sea, file: ../mob/env-test.yaml}]\n";

static void prefix_branches(void **state) {
  (void)state;
  ms_eval_plan *p = load_text(three_scenarios);
  ms_eval_runner *r = runner(p);
  assert_int_equal(ms_eval_plan_case_count(p), 3);
  const ms_eval_case *g[3];
  for (int i = 0; i < 3; i++) g[i] = ms_eval_plan_case(p, i);
  int group[3], ng = 0;
  ms_error err;
  assert_int_equal(ms_eval_share_groups(r, g, 3, group, &ng, &err), MS_OK);
  assert_int_equal(ng, 1);
  for (int i = 0; i < 3; i++) assert_true(ms_eval_group_prefix(r, g, 3, i) == 1199.5);
  ms_eval_result sh[3], al[3];
  ms_status st[3];
  ms_error errs[3];
  for (int i = 0; i < 3; i++) ms_eval_result_init(&sh[i]), ms_eval_result_init(&al[i]);
  if (ms_eval_group_run(r, g, 3, sh, st, errs, &err) != MS_OK) fail_msg("%s", err.message);
  for (int i = 0; i < 3; i++) {
    if (ms_eval_case_run(r, g[i], &al[i], &err) != MS_OK) fail_msg("%s", err.message);
    same_bits(&sh[i], &al[i]);
    assert_int_equal(sh[i].n_samples, 51); /* 25 min every 30 s, and t = 0 */
  }
  const ms_eval_plan_def *d = ms_eval_plan_def_of(p);
  for (int i = 0; i < 3; i++) {
    int intact = !strcmp(d->scenarios[g[i]->scenario].name, "intact");
    assert_int_equal(metric(&sh[i], "event_1_time") != NULL, !intact);
    if (!intact) assert_true(metric(&sh[i], "event_1_time")->value == 1200);
    printf("%s: radial_error_rms %.6f m\n", d->scenarios[g[i]->scenario].name,
           metric(&sh[i], "radial_error_rms")->value);
  }
  assert_true(metric(&sh[0], "radial_error_rms")->value !=
                  metric(&sh[1], "radial_error_rms")->value &&
              metric(&sh[1], "radial_error_rms")->value !=
                  metric(&sh[2], "radial_error_rms")->value);
  for (int i = 0; i < 3; i++) ms_eval_result_free(&sh[i]), ms_eval_result_free(&al[i]);
  ms_eval_runner_free(r);
  ms_eval_plan_free(p);
}

/* models/plans/paper.yaml expanded (nothing run): 2 designs x 3 sea states x 3 scenarios
 * x 5 replications = 90 cases, ids unique and the same on a second load, and 30 groups
 * of 3 - one per (design, sea state, replicate), its three scenarios sharing the 20-min
 * warm-up (1199.5 s each). */
static void paper_plan(void **state) {
  (void)state;
  ms_eval_plan *p = NULL, *q = NULL;
  ms_error err;
  if (ms_eval_plan_load(MS_SOURCE_DIR "/models/plans/paper.yaml", &p, NULL, &err) != MS_OK ||
      ms_eval_plan_load(MS_SOURCE_DIR "/models/plans/paper.yaml", &q, NULL, &err) != MS_OK)
    fail_msg("%s", err.message);
  enum { N = 90 };
  assert_int_equal(ms_eval_plan_case_count(p), N);
  ms_eval_runner *r = runner(p);
  const ms_eval_case *idx[N];
  int group[N], ng = 0, size[N] = {0};
  for (int i = 0; i < N; i++) {
    idx[i] = ms_eval_plan_case(p, i);
    assert_string_equal(idx[i]->id, ms_eval_plan_case(q, i)->id);
    for (int j = 0; j < i; j++) assert_string_not_equal(idx[i]->id, idx[j]->id);
  }
  assert_int_equal(ms_eval_share_groups(r, idx, N, group, &ng, &err), MS_OK);
  assert_int_equal(ng, 30);
  for (int i = 0; i < N; i++) size[group[i]]++;
  for (int k = 0; k < ng; k++) assert_int_equal(size[k], 3);
  for (int i = 0; i < N; i++)
    for (int j = 0; j < N; j++) {
      const ms_eval_case *a = idx[i], *b = idx[j];
      int expect = a->design == b->design && a->environment == b->environment &&
                   a->replicate == b->replicate;
      assert_int_equal(group[i] == group[j], expect);
    }
  const ms_eval_case *g[3];
  int m = 0;
  for (int i = 0; i < N && m < 3; i++)
    if (group[i] == 0) g[m++] = idx[i];
  for (int i = 0; i < 3; i++) assert_true(ms_eval_group_prefix(r, g, 3, i) == 1199.5);
  ms_eval_runner_free(r);
  ms_eval_plan_free(p), ms_eval_plan_free(q);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(group_equals_unshared), cmocka_unit_test(grouping),
      cmocka_unit_test(large_groups),          cmocka_unit_test(mob_group),
      cmocka_unit_test(stopped_group),         cmocka_unit_test(prefix_branches),
      cmocka_unit_test(paper_plan),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
