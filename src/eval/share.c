/* Shared phases: cases whose worlds agree up to a time run that prefix once.
 *
 * What a DP world is built from: the design (module, DP system with its overrides), the
 * environment with the case's variant, the seed (the world's PRNG and, low 31 bits, the
 * environment's streams) and dt; the scenario's commands are data the world runs
 * (ms_dp_scenario, dp.h). Cases equal in the former whose scenarios start alike (ramp,
 * set point, mode, the set-point reference model) share their world up to the first
 * command in which their scenarios differ (ms_dp_scenario_common; first differences are
 * an ultrametric, so a group's members agree pairwise up to the group's branch time).
 * A group runs that prefix once, is snapshotted at the last step before it, and each
 * scenario's members continue from the snapshot with the world switched to their
 * scenario; members of one scenario differ only in duration and what they record and
 * take the outputs up to their own end (runner.c). A case's statistics see exactly the
 * outputs its own run would, in the same order, so its metrics are the same bits. A
 * MOB's world cannot switch scenarios: its groups hold one scenario. Grouping is by a
 * hash of the key, confirmed by the full comparison, so 100 000 cases group in
 * O(n log n). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <mobshift/base.h>
#include <mobshift/dp.h>

#include "eval/eval_internal.h"

static int is_mob(const ms_eval_runner *r, const ms_eval_case *c) {
  return eval_runner_plan(r)->def.designs[c->design].kind == MS_EVAL_DESIGN_MOB;
}

int eval_same_scenario(const ms_eval_runner *r, const ms_eval_case *a, const ms_eval_case *b) {
  return isinf(ms_dp_scenario_common(eval_runner_scenario(r, a->scenario),
                                     eval_runner_scenario(r, b->scenario)));
}

/* The time up to which two cases' scenarios run alike [s] (INFINITY: the same). */
static double common_time(const ms_eval_runner *r, const ms_eval_case *a, const ms_eval_case *b) {
  return ms_dp_scenario_common(eval_runner_scenario(r, a->scenario),
                               eval_runner_scenario(r, b->scenario));
}

double eval_share_time(const ms_eval_runner *r, const ms_eval_case *const *cases, int n) {
  double T = INFINITY;
  for (int i = 1; i < n; i++) { /* first differences are an ultrametric: the first case's suffice */
    double t = common_time(r, cases[0], cases[i]);
    if (t < T) T = t;
  }
  return T;
}

int ms_eval_cases_shareable(const ms_eval_runner *r, const ms_eval_case *a,
                            const ms_eval_case *b) {
  const ms_eval_plan_def *p = &eval_runner_plan(r)->def;
  if (a->design != b->design || a->environment != b->environment ||
      a->env_case != b->env_case || a->seed != b->seed)
    return 0;
  if (a->env_case < 0)
    for (int k = 0; k < p->environments[a->environment].n_axes; k++)
      if (a->rows[k] != b->rows[k]) return 0;
  double t = common_time(r, a, b);
  /* a MOB's world runs the scenario it was built with: the same scenario only */
  return is_mob(r, a) ? isinf(t) : t > 0;
}

/* A hash of what shareable compares (equal cases, equal hashes): for a module the
 * scenario's start (ramp, set point, mode, its first command's time), for a MOB its
 * commands' times. */
static uint64_t share_hash(const ms_eval_runner *r, const ms_eval_case *c) {
  const ms_eval_plan_def *p = &eval_runner_plan(r)->def;
  const ms_scenario_def *s = eval_runner_scenario(r, c->scenario);
  int key[4 + MS_EVAL_MAX_AXES];
  memset(key, 0, sizeof key);
  key[0] = c->design, key[1] = c->environment, key[2] = c->env_case;
  key[3] = is_mob(r, c) ? s->n_commands : s->initial_mode;
  if (c->env_case < 0)
    for (int k = 0; k < p->environments[c->environment].n_axes; k++) key[4 + k] = c->rows[k];
  uint64_t h = ms_hash_bytes(MS_HASH_INIT, key, sizeof key);
  h = ms_hash_bytes(h, &c->seed, sizeof c->seed);
  h = ms_hash_bytes(h, s->set_point, sizeof s->set_point);
  h = ms_hash_bytes(h, &s->heading_deg, sizeof s->heading_deg);
  for (int k = 0; is_mob(r, c) && k < s->n_commands; k++)
    h = ms_hash_bytes(h, &s->commands[k].at, sizeof(double));
  return ms_hash_bytes(h, &s->ramp, sizeof s->ramp);
}

typedef struct keyed {
  uint64_t h;
  int i; /* position in the caller's list */
} keyed;

static int keyed_cmp(const void *a, const void *b) {
  const keyed *x = a, *y = b;
  if (x->h != y->h) return x->h < y->h ? -1 : 1;
  return (x->i > y->i) - (x->i < y->i);
}

ms_status ms_eval_share_groups(const ms_eval_runner *r, const ms_eval_case *const *cases, int n,
                               int *group, int *n_groups, ms_error *err) {
  const ms_eval_plan_def *p = &eval_runner_plan(r)->def;
  *n_groups = 0;
  if (n <= 0) return MS_OK;
  keyed *k = malloc(sizeof *k * (size_t)n);
  int *leader = malloc(sizeof *leader * (size_t)n), *size = calloc((size_t)n, sizeof *size);
  if (!k || !leader || !size) {
    free(k), free(leader), free(size);
    return ms_error_set(err, MS_ERR_NOMEM, "out of memory grouping %d cases", n);
  }
  for (int i = 0; i < n; i++) {
    const ms_eval_case *c = cases[i];
    if (!c || c->design < 0 || c->design >= p->n_designs || c->scenario < 0 ||
        c->scenario >= p->n_scenarios || c->environment < 0 ||
        c->environment >= p->n_environments) {
      free(k), free(leader), free(size);
      return ms_error_set(err, MS_ERR_ARG, "ms_eval_share_groups: case %d is not of the plan",
                          i);
    }
    k[i].h = share_hash(r, c), k[i].i = i;
    leader[i] = -1;
  }
  qsort(k, (size_t)n, sizeof *k, keyed_cmp);
  /* within a run of equal hashes: each case joins the first earlier case it can share
   * with whose group is not full (positions ascending, so leaders come first) */
  for (int a = 0; a < n;) {
    int b = a;
    while (b < n && k[b].h == k[a].h) b++;
    for (int x = a; x < b; x++) {
      int i = k[x].i;
      leader[i] = i;
      for (int y = a; y < x; y++) {
        int j = k[y].i;
        if (leader[j] != j || size[j] >= MS_EVAL_MAX_GROUP) continue;
        if (ms_eval_cases_shareable(r, cases[i], cases[j])) {
          leader[i] = j;
          break;
        }
      }
      size[leader[i]]++;
    }
    a = b;
  }
  /* groups numbered in the order of their first case */
  int *num = size; /* reused: the group number of each leader */
  for (int i = 0; i < n; i++) num[i] = -1;
  for (int i = 0; i < n; i++) {
    if (leader[i] == i) num[i] = (*n_groups)++;
    group[i] = num[leader[i]];
  }
  free(k), free(leader), free(size);
  return MS_OK;
}

ms_status ms_eval_group_run(ms_eval_runner *r, const ms_eval_case *const *cases, int n,
                            ms_eval_result *outs, ms_status *status, ms_error *errs,
                            ms_error *err) {
  if (n < 1 || n > MS_EVAL_MAX_GROUP)
    return ms_error_set(err, MS_ERR_ARG, "ms_eval_group_run: %d cases (1 to %d)", n,
                        MS_EVAL_MAX_GROUP);
  for (int i = 1; i < n; i++)
    if (!ms_eval_cases_shareable(r, cases[0], cases[i]))
      return ms_error_set(err, MS_ERR_ARG,
                          "ms_eval_group_run: cases %s and %s do not share their world "
                          "(design, environment variant, seed or the scenario's start differ)",
                          cases[0]->id, cases[i]->id);
  ms_status st = eval_group_run(r, cases, n, outs, status, errs);
  for (int i = 0; st != MS_OK && i < n; i++)
    if (status[i] != MS_OK)
      return ms_error_set(err, st, "case %s: %s", cases[i]->id, errs[i].message);
  return st;
}

double ms_eval_group_prefix(const ms_eval_runner *r, const ms_eval_case *const *cases, int n,
                            int i) {
  double dt = eval_runner_plan(r)->def.dt, T = eval_share_time(r, cases, n), tb = INFINITY;
  if (isfinite(T)) { /* the branch step's time, as the runner takes it */
    long k = (long)ceil(T / dt) - 1;
    while (k >= 0 && (double)k * dt >= T) k--;
    while ((double)(k + 1) * dt < T) k++;
    tb = (double)k * dt;
  }
  double other = 0;
  for (int j = 0; j < n; j++) {
    if (j == i) continue;
    double sj = cases[j]->duration;
    if (!eval_same_scenario(r, cases[i], cases[j]) && tb < sj) sj = tb;
    if (sj > other) other = sj;
  }
  return cases[i]->duration < other ? cases[i]->duration : other;
}

double ms_eval_share_prefix(const ms_eval_case *const *cases, int n, int i) {
  double other = 0;
  for (int j = 0; j < n; j++)
    if (j != i && cases[j]->duration > other) other = cases[j]->duration;
  return cases[i]->duration < other ? cases[i]->duration : other;
}
