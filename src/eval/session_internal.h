/* The flat binding API (include/mobshift/session.h): the handles' contents, shared by
 * session.c (errors, files, results), session_columns.c (the CLI's tables),
 * session_world.c (building and stepping worlds) and session_run.c (the runs). */
#ifndef MOBSHIFT_EVAL_SESSION_INTERNAL_H
#define MOBSHIFT_EVAL_SESSION_INTERNAL_H

#include <stdio.h>

#include <mobshift/dp.h>
#include <mobshift/mob.h>
#include <mobshift/mobile_base.h>
#include <mobshift/session.h>
#include <mobshift/shift.h>

#define SESS_MAX_COLS 320 /* the CLI's RUN_MAX_COLS; simulate has fewer */
#define SESS_NAME_SIZE 112
#define SESS_UNIT_SIZE 16
#define SESS_TEXT_SIZE 32768
#define SESS_MAX_TABLES (1 + MS_MB_MAX_MODULES + MS_MB_MAX_JOINTS)

struct ms_session_error {
  ms_status status;
  int line, col;
  char file[1024];
  char message[MS_ERROR_MESSAGE_SIZE];
  char text[SESS_TEXT_SIZE];
};

/* Clears err; sets it from one message (its position parsed from a "file:line:col: "
 * prefix; path_hint names the file of a message that starts "PATH: "). Returns status. */
void sess_error_clear(ms_session_error *err);
ms_status sess_error_set(ms_session_error *err, ms_status status, const char *path_hint,
                         const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;
/* From a reader's diagnostics (every one in the text, the first located) or, without
 * any, from its ms_error. */
ms_status sess_error_from_diags(ms_session_error *err, const ms_diags *d, const ms_error *e,
                                const char *path);

struct ms_session_file {
  char kind[16];
  char path[1024];
  ms_mob_module_def *module;
  ms_mob_env_def *env;
  ms_scenario_def *scenario;
  ms_dp_def *dp;
  ms_mb_def *mob;
};

/* Column names and units of a table (the CLI's header, split at '['). */
typedef struct sess_cols {
  int n;
  char name[SESS_MAX_COLS][SESS_NAME_SIZE];
  char unit[SESS_MAX_COLS][SESS_UNIT_SIZE];
} sess_cols;

void sess_cols_simulate(sess_cols *c, const ms_mob_module_def *md, int has_wf);
void sess_cols_dp(sess_cols *c, const ms_dp_def *dp, const ms_mob_module_def *md);
void sess_cols_mob_module(sess_cols *c, const ms_dp_def *dp, const ms_mob_module_def *md);
void sess_cols_joint(sess_cols *c);
/* One row of each, in the columns' order; return the values written. */
int sess_row_simulate(double *row, const ms_mob_output *o);
int sess_row_dp(double *row, const ms_dp_output *o);
int sess_row_mob_module(double *row, const ms_mb_output *o, int k);
int sess_row_joint(double *row, const ms_mb_output *o, int j, double t);

typedef struct sess_table {
  char name[64];
  sess_cols *cols;
  long n_rows, cap_rows;
  double *data; /* column-major: column j at data + j * cap_rows */
} sess_table;

typedef struct sess_summary_row {
  char name[SESS_NAME_SIZE];
  char unit[SESS_UNIT_SIZE];
  char note[128];
  double v[4];
} sess_summary_row;

struct ms_session_result {
  int n_tables;
  sess_table tables[SESS_MAX_TABLES];
  int n_summary, cap_summary, n_fields;
  const char *fields[4];
  sess_summary_row *summary;
  char *transitions, *report; /* NUL-terminated, never NULL once made */
  double time, cpu;
  long steps, seed;
};

/* Adds a table of cols (taken over) with room for rows; NULL when memory runs out. */
sess_table *sess_result_table(ms_session_result *r, const char *name, sess_cols *cols,
                              long rows);
/* Appends one row (cols->n values) to t (within its room). */
void sess_table_append(sess_table *t, const double *row);
/* Appends a summary row; MS_ERR_NOMEM. */
ms_status sess_result_summary(ms_session_result *r, const char *name, const char *unit,
                              const char *note, const double *v);

/* A text written through a FILE (open_memstream). */
typedef struct sess_text {
  FILE *f;
  char *buf;
  size_t len;
} sess_text;

int sess_text_open(sess_text *t);
/* Closes the stream and hands the text over (never NULL: "" when empty or failed). */
char *sess_text_take(sess_text *t);
void sess_text_discard(sess_text *t);

typedef enum sess_world_kind { SESS_SIM, SESS_DP, SESS_MOB, SESS_SHIFT } sess_world_kind;

struct ms_session_world {
  sess_world_kind kind;
  ms_world *w;
  /* copies of the definitions the systems keep pointers to */
  ms_mob_module_def md;
  ms_mob_env_def ed;
  ms_dp_def *dp;
  ms_scenario_def *scen;
  ms_mb_def *mb;
  ms_mob_module *mod;
  ms_mob_env *env;
  ms_mob_system *sim;
  ms_dp_system *dps;
  ms_mb_system *mbs;
  ms_cid module; /* SESS_SIM */
  ms_dp_handles dph;
  ms_mb_handles mbh;
  /* SESS_SHIFT */
  ms_shift_program *program;
  ms_shift_model *shift;
  ms_model *natives;
  /* tracing and outputs */
  sess_text trace;
  char *trace_text;
  sess_cols *out_cols;
  double dt;
  long seed;
};

/* The transition log of a run (transitions.jsonl): the stream and, set when the world
 * is built, the DP file (device names) and a MOB's file (NULL for one module). */
typedef struct sess_log {
  FILE *f;
  const ms_dp_def *dp;
  const ms_mb_def *mb;
} sess_log;

/* The note the summary gives a MOB metric, by the end of its name ("" for none). */
const char *sess_mob_note(const char *name);
/* The after-transition hook writing log (user): every change of mode, one JSON line. */
int sess_log_mode_change(ms_world *w, const ms_transition_info *info, void *user);

/* Builds a simulate, DP or MOB world; log (may be NULL) is given the world's definitions
 * and its hook installed before the world settles at t = 0, so transitions at t = 0 are
 * in it. */
ms_status sess_world_simulate(const ms_session_file *module, const ms_session_file *env,
                              double dt, long seed, const double *spring,
                              ms_session_world **out, ms_session_error *err);
ms_status sess_world_run(const ms_session_file *model, const ms_session_file *env,
                         const ms_session_file *scenario, const ms_session_file *dp,
                         const char *supervisor, double dt, long seed, sess_log *log,
                         ms_session_world **out, ms_session_error *err);
/* The step count of duration at dt, checked as the CLI checks it (MS_ERR_ARG). */
ms_status sess_step_count(double duration, double dt, long *n, ms_session_error *err);
/* dt in (0, 60], seed -1 or in [0, 2^31 - 1], every >= 1 (MS_ERR_ARG). */
ms_status sess_check_args(double dt, long seed, long every, ms_session_error *err);

#endif
