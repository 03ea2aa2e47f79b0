/* mobshift run: what the one-module run (cmd_run.c) shares with the MOB run
 * (cmd_run_mob.c): the options, the time-series table of one DP module, the summary rows,
 * the transition log's names. */
#ifndef MOBSHIFT_APP_RUN_INTERNAL_H
#define MOBSHIFT_APP_RUN_INTERNAL_H

#include <stdio.h>

#include <mobshift/dp.h>
#include <mobshift/mob.h>

#define RUN_MAX_COLS 320

typedef struct table {
  int n;
  char name[RUN_MAX_COLS][112];
  double row[RUN_MAX_COLS];
} table;

void run_col(table *t, const char *name, const char *unit);
void run_col3(table *t, const char *a, const char *b, const char *c, const char *suffix,
              const char *u01, const char *u2);
/* The columns of one DP module's outputs; fill_row writes them in the same order. */
void run_build_columns(table *t, const ms_dp_def *dp, const ms_mob_module_def *md);
void run_fill_row(table *t, const ms_dp_output *o);
void run_write_header(FILE *f, const table *t);
void run_write_row(FILE *f, const table *t);

typedef struct metric {
  char name[64];
  const char *unit;
  char unit_buf[8];
  double value;
  char note[96]; /* the event's description; empty for the other rows */
} metric;

/* The summary rows of one module's statistics; returns their count (at most cap). */
int run_summary_metrics(const ms_dp_summary *s, metric *m, int cap);
void run_csv_field(FILE *f, const char *s);
/* Marks the scenario's failures up to t_end as events of the statistics m; module:
 * only the commands for that module of a MOB (NULL: every command). */
void run_mark_events(const ms_scenario_def *sc, const ms_dp_def *dp, double t_end,
                     ms_dp_metrics *m, const char *module);

typedef struct run_opts {
  const char *module, *env, *scenario, *dp, *out;
  const char *supervisor; /* a MOB run: a SHIFT supervisor file */
  double duration, dt, warmup;
  long seed, every;
  long n_steps; /* duration / dt, a whole number */
  int quiet;
  int warmup_given; /* --warmup was on the command line */
} run_opts;

/* Parses the options; -1 to go on, else the exit status. */
int run_parse_args(int argc, char **argv, run_opts *o);
/* Progress on stderr every 10 % (what: an extra word, NULL none); the CPU time at the end. */
void run_progress(long k, long n_steps, double t, const char *what, int *last_pct);
void run_cpu_line(double cpu0, double t);
/* mobshift run MOB.yaml: the MOB of several modules (cmd_run_mob.c). */
int run_mob(const run_opts *o);

#endif
