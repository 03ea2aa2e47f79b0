/* The Evaluation Toolbox's private pieces shared by its files. */
#ifndef MOBSHIFT_EVAL_INTERNAL_H
#define MOBSHIFT_EVAL_INTERNAL_H

#include <mobshift/eval.h>

struct ms_eval_plan {
  ms_eval_plan_def def;
  ms_eval_case *cases;
  int n_cases;
  uint64_t hash;
};

/* The text of a value as it enters ids and JSON: %.17g for numbers. */
void eval_value_text(const ms_eval_value *v, char *buf, size_t size);
/* A JSON string (quotes, backslashes and control characters escaped) appended at
 * buf + *len, never past size. */
void eval_json_string(char *buf, size_t size, size_t *len, const char *s);

/* Runs the cases of one group (src/eval/share.c: same design, environment variant, seed
 * and scenario) in one world stepped to the longest case's end, each case taking the
 * outputs up to its own end: outs[i], status[i] and errs[i] per case; returns the first
 * failure's status (MS_ERR_ARG for n outside 1..MS_EVAL_MAX_GROUP). runner.c. */
ms_status eval_group_run(ms_eval_runner *r, const ms_eval_case *const *cases, int n,
                         ms_eval_result *outs, ms_status *status, ms_error *errs);
/* The runner's plan and scenario i (runner.c). */
const ms_eval_plan *eval_runner_plan(const ms_eval_runner *r);
const ms_scenario_def *eval_runner_scenario(const ms_eval_runner *r, int i);
/* share.c: 1 when the two cases' scenarios are the same in every command (and header);
 * the time the group's scenarios part [s]: INFINITY when they are all the same. */
int eval_same_scenario(const ms_eval_runner *r, const ms_eval_case *a, const ms_eval_case *b);
double eval_share_time(const ms_eval_runner *r, const ms_eval_case *const *cases, int n);

#endif
