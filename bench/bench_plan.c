/* Plan benchmark (issue 11): 1000 cases of the default module on DP
 * (models/mob/module.yaml with its dp-8az.yaml, sea state 5 of models/mob/env-ss5.yaml:
 * 1000 replications, each its own seed), 1 simulated hour each at dt = 0.5 s, run by the
 * built CLI - `mobshift plan run PLAN --db DB -j 2`, the pool, workers and store every
 * plan uses - and timed on the wall clock. The one-worker figure is measured on the
 * first SUBSET cases of the same plan shape (`-j 1`) and scaled to 1000 (printed as
 * one_worker=subset). Prints
 *   plan cases=1000 workers=2 wall_s=... cases_per_s=... speedup_2v1=...
 *        overhead_ms_per_case=...
 * where the overhead is (workers x wall - the cases' own wall time as the store records
 * it) / cases: start-up, plan and file reading, forks, pipes, store transactions and
 * the idle tail. Then the shared phases, in this process through the library
 * (ms_eval_group_run against ms_eval_case_run one case at a time):
 *   plan shared=... groups=... speedup_vs_unshared=... same_bits=1
 * on the paper plan's three scenarios (models/plans/scenario-{intact,bus,drift}.yaml: the
 * failures at 20 min) of 30 min per (wind, replicate), the plan's own seeds (the seed
 * rule leaves the scenario out, so the three group): 20 min simulated once and 3 x 10 min
 * branched from a snapshot against 3 x 30 min (ideal 1.8; CPU time of this process, best
 * of three each). Usage: bench_plan [CASES [SUBSET]] (defaults 1000 and
 * 100); the CLI is found beside the build (../bin/mobshift from this program) or in $MOBSHIFT.
 */
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include <mobshift/eval.h>

#include "bench_clock.h"

static int fail(const char *what, const char *msg) {
  fprintf(stderr, "bench_plan: %s: %s\n", what, msg);
  return 1;
}

static int write_plan(const char *path, const char *name, int cases, const char *duration) {
  FILE *f = fopen(path, "w");
  if (!f) return -1;
  fprintf(f,
          "kind: plan\nname: %s\nseed: 11\nduration: %s\ndt: 0.5\nreplications: %d\n"
          "criteria: {warmup: 10min}\n"
          "designs: [{name: default, file: %s/models/mob/module.yaml}]\n"
          "environments: [{name: ss5, file: %s/models/mob/env-ss5.yaml}]\n",
          name, duration, cases, MS_SOURCE_DIR, MS_SOURCE_DIR);
  return fclose(f);
}

/* Runs the CLI on the plan with N workers; the wall time [s], or -1. */
static double run_cli(const char *cli, const char *plan, const char *db, int workers) {
  char j[16];
  snprintf(j, sizeof j, "%d", workers);
  double t0 = wall_now();
  pid_t pid = fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    execl(cli, cli, "plan", "run", plan, "--db", db, "-j", j, "--quiet", (char *)NULL);
    _exit(127);
  }
  int status = 0;
  if (waitpid(pid, &status, 0) < 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) return -1;
  return wall_now() - t0;
}

static int store_counts(const char *db, ms_eval_store_counts *c) {
  ms_eval_store *s = NULL;
  ms_error err;
  if (ms_eval_store_open(db, MS_EVAL_STORE_READ, &s, &err) != MS_OK)
    return fail(db, err.message);
  ms_status st = ms_eval_store_counts_get(s, c, &err);
  ms_eval_store_close(s);
  return st != MS_OK ? fail(db, err.message) : 0;
}

static int find_cli(char *out, size_t size, const char *argv0) {
  const char *env = getenv("MOBSHIFT");
  if (env && env[0]) return snprintf(out, size, "%s", env), 0;
  char self[PATH_MAX];
  ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
  if (n <= 0)
    snprintf(self, sizeof self, "%s", argv0);
  else
    self[n] = 0;
  char *slash = strrchr(self, '/');
  if (slash) *slash = 0;
  snprintf(out, size, "%s/../bin/mobshift", self);
  return access(out, X_OK) == 0 ? 0 : -1;
}

static int pool_figures(const char *cli, int cases, int subset) {
  char dir[] = "/tmp/bench_plan_XXXXXX";
  if (!mkdtemp(dir)) return fail("mkdtemp", "cannot make a directory");
  char plan2[300], plan1[300], db2[300], db1[300];
  snprintf(plan2, sizeof plan2, "%s/plan.yaml", dir);
  snprintf(plan1, sizeof plan1, "%s/plan1.yaml", dir);
  snprintf(db2, sizeof db2, "%s/two.db", dir);
  snprintf(db1, sizeof db1, "%s/one.db", dir);
  if (write_plan(plan2, "bench", cases, "1h") || write_plan(plan1, "bench1", subset, "1h"))
    return fail(dir, "cannot write the plans");
  double w2 = run_cli(cli, plan2, db2, 2);
  if (w2 < 0) return fail(cli, "plan run -j 2 failed");
  double w1 = run_cli(cli, plan1, db1, 1);
  if (w1 < 0) return fail(cli, "plan run -j 1 failed");
  ms_eval_store_counts c2, c1;
  if (store_counts(db2, &c2) || store_counts(db1, &c1)) return 1;
  if (c2.n[MS_EVAL_DONE] != cases || c1.n[MS_EVAL_DONE] != subset)
    return fail("plan", "not every case done");
  double per1 = w1 / subset, per2 = w2 / cases;
  printf(
      "plan cases=%d workers=2 wall_s=%.2f cases_per_s=%.2f speedup_2v1=%.3f "
      "overhead_ms_per_case=%.2f one_worker=subset_%d_scaled case_wall_s=%.4f "
      "overhead_1w_ms_per_case=%.2f\n",
      cases, w2, cases / w2, per1 / per2, 1e3 * (2 * w2 - c2.wall) / cases, subset,
      c2.wall / cases, 1e3 * (w1 - c1.wall) / subset);
  char cmd[400];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
  if (system(cmd) != 0) fprintf(stderr, "bench_plan: could not remove %s\n", dir);
  return 0;
}

static int same_bits(const ms_eval_result *a, const ms_eval_result *b) {
  if (a->n_metrics != b->n_metrics) return 0;
  for (int i = 0; i < a->n_metrics; i++)
    if (strcmp(a->metrics[i].name, b->metrics[i].name) ||
        memcmp(&a->metrics[i].value, &b->metrics[i].value, sizeof(double)))
      return 0;
  return 1;
}

#define SHARE_CASES 12

static int shared_figures(void) {
  const char *text =
      "kind: plan\nname: bench_shared\nseed: 3\nduration: 30min\ndt: 0.5\nreplications: 2\n"
      "criteria: {warmup: 10min}\n"
      "designs: [{name: default, file: ../mob/module.yaml}]\n"
      "scenarios: [{name: intact, file: scenario-intact.yaml},\n"
      "            {name: bus, file: scenario-bus.yaml}, {name: drift, file: scenario-drift.yaml}]\n"
      "environments: [{name: ss5, file: ../mob/env-ss5.yaml, grid: {wind.speed: [12, 16]}}]\n";
  ms_eval_plan *p = NULL;
  ms_eval_runner *r = NULL;
  ms_error err;
  if (ms_eval_plan_load_buffer(MS_SOURCE_DIR "/models/plans/bench-shared.yaml", text,
                               strlen(text), &p, NULL, &err) != MS_OK ||
      ms_eval_runner_create(p, &r, &err) != MS_OK)
    return fail("shared plan", err.message);
  int n = ms_eval_plan_case_count(p);
  if (n != SHARE_CASES) return fail("shared plan", "expected 12 cases");
  static ms_eval_case cs[SHARE_CASES];
  const ms_eval_case *ptr[SHARE_CASES];
  int group[SHARE_CASES], ng = 0;
  for (int i = 0; i < n; i++) cs[i] = *ms_eval_plan_case(p, i), ptr[i] = &cs[i];
  if (ms_eval_share_groups(r, ptr, n, group, &ng, &err) != MS_OK)
    return fail("groups", err.message);
  if (ng != 4) return fail("shared plan", "expected 4 groups of 3");
  static ms_eval_result alone[SHARE_CASES], shared[SHARE_CASES];
  ms_status st[SHARE_CASES];
  ms_error errs[SHARE_CASES];
  for (int i = 0; i < n; i++) ms_eval_result_init(&alone[i]), ms_eval_result_init(&shared[i]);
  /* best of three of each, alternating: other processes on a shared machine slow either */
  double t_alone = 1e30, t_shared = 1e30;
  for (int rep = 0; rep < 3; rep++) {
    double t0 = cpu_now();
    for (int i = 0; i < n; i++)
      if (ms_eval_case_run(r, &cs[i], &alone[i], &err) != MS_OK)
        return fail("case", err.message);
    double t1 = cpu_now();
    if (t1 - t0 < t_alone) t_alone = t1 - t0;
    for (int g = 0; g < ng; g++) {
      const ms_eval_case *members[SHARE_CASES];
      ms_eval_result outs[3];
      int m = 0, at[SHARE_CASES];
      for (int i = 0; i < n; i++)
        if (group[i] == g) at[m] = i, members[m++] = ptr[i];
      if (m > 3) return fail("shared plan", "a group larger than 3");
      for (int k = 0; k < m; k++) outs[k] = shared[at[k]];
      if (ms_eval_group_run(r, members, m, outs, st, errs, &err) != MS_OK)
        return fail("group", err.message);
      for (int k = 0; k < m; k++) shared[at[k]] = outs[k];
    }
    if (cpu_now() - t1 < t_shared) t_shared = cpu_now() - t1;
  }
  int same = 1;
  for (int i = 0; i < n; i++) same &= same_bits(&alone[i], &shared[i]);
  printf(
      "plan shared=%d groups=%d speedup_vs_unshared=%.3f same_bits=%d cpu_unshared_s=%.2f "
      "cpu_shared_s=%.2f (intact/bus/drift of 30 min parting at 20 min: ideal 1.800)\n",
      n, ng, t_alone / t_shared, same, t_alone, t_shared);
  for (int i = 0; i < n; i++) ms_eval_result_free(&alone[i]), ms_eval_result_free(&shared[i]);
  ms_eval_runner_free(r);
  ms_eval_plan_free(p);
  return same ? 0 : 1;
}

int main(int argc, char **argv) {
  int cases = argc > 1 ? atoi(argv[1]) : 1000, subset = argc > 2 ? atoi(argv[2]) : 100;
  if (cases < 1 || subset < 1 || subset > cases)
    return fail("usage", "bench_plan [CASES [SUBSET]]");
  char cli[PATH_MAX + 32];
  if (find_cli(cli, sizeof cli, argv[0]) != 0)
    return fail(cli, "no mobshift CLI (build the mobshift_cli target or set MOBSHIFT)");
  if (shared_figures() != 0) return 1;
  return pool_figures(cli, cases, subset);
}
