/* mobshift plot and mobshift view: what both read - a run directory (one module's
 * timeseries.csv, or a MOB run's module_NAME.csv and bridge_K.csv), its transition log
 * and summary, and optionally the model and environment files the run was made from. */
#ifndef MOBSHIFT_APP_SEE_INTERNAL_H
#define MOBSHIFT_APP_SEE_INTERNAL_H

#include <mobshift/dp.h>
#include <mobshift/eval_plot.h>
#include <mobshift/mob.h>
#include <mobshift/mobile_base.h>

#include "commands.h"

#define SEE_MAX_MODULES MS_MB_MAX_MODULES
#define SEE_MAX_BRIDGES MS_MB_MAX_JOINTS

typedef struct see_run {
  char dir[MS_CLI_PATH_MAX];
  int is_mob; /* module_NAME.csv files (a MOB run) rather than timeseries.csv */
  int n_modules, n_bridges;
  char module_name[SEE_MAX_MODULES][32];
  char module_csv[SEE_MAX_MODULES][MS_CLI_PATH_MAX];
  ms_run_table modules[SEE_MAX_MODULES];
  char bridge_name[SEE_MAX_BRIDGES][32];
  char bridge_csv[SEE_MAX_BRIDGES][MS_CLI_PATH_MAX];
  ms_run_table bridges[SEE_MAX_BRIDGES];
  ms_run_event *events;
  int n_events;
  double warmup; /* [s] from summary.csv (its warmup row, else its sample count), or 0 */
  /* The model (--model, --env): has_model 1 when a module or MOB file was read. */
  int has_model, has_env, has_mb;
  ms_mob_module_def md;
  ms_mob_env_def ed;
  ms_mb_def mb;
  ms_dp_def *dp; /* NULL without a model or a DP file */
} see_run;

/* Reads dir's tables, log and summary into r (cmd names the command in messages); 0
 * with a message (file:line:col for a bad file). */
int see_run_read(const char *cmd, const char *dir, see_run *r);
/* Reads the model (a `kind: module` or `kind: mob` file, its DP system) and the
 * environment (either may be NULL); 0 with the file's diagnostics printed. */
int see_model_read(const char *cmd, const char *model, const char *env, see_run *r);
void see_run_free(see_run *r);

#endif
