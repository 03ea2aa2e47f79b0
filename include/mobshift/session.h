/* mobshift — a flat C API for language bindings (the Python package python/mobshift,
 * ctypes): opaque handles, plain arrays of doubles, strings owned by the handle they came
 * from, and errors as a status plus an error record with the file, line, column and
 * message of the first diagnostic.
 *
 * What it runs is what the CLI runs, with the same defaults and the same outputs:
 *   ms_session_simulate   `mobshift simulate MODULE --env ENV`: the time series (every
 *                         output of ms_mob_system_output, in the CLI's column order,
 *                         names and units) and the summary (mean, std, min, max of every
 *                         output over every step);
 *   ms_session_run        `mobshift run MODULE|MOB --env ENV [--scenario S] [--dp D]`:
 *                         one module on DP (table "timeseries") or a MOB (tables
 *                         "module_NAME" and "bridge_K"), the transition log (the JSON
 *                         lines of transitions.jsonl) and the summary (the rows of
 *                         summary.csv: metric, unit, value, note);
 *   ms_session_world_*    a world of either (or of a SHIFT program) stepped by the
 *                         caller, its variables read and written by type, component id
 *                         and name, its transitions traced as `mobshift shift --trace`
 *                         writes them.
 * Tables are named as the CLI names its files without ".csv" ("timeseries",
 * "module_m1", "bridge_1"); column k of a table holds one double per written row.
 *
 * Every function that can fail returns an ms_status (MS_OK = 0, errors negative) and
 * fills the caller's ms_session_error (which may be NULL). Nothing here prints, exits or
 * handles signals. Handles are independent: two worlds may be stepped on two threads,
 * except worlds of SHIFT code (shift.h: one world of a lowered program at a time). */
#ifndef MOBSHIFT_SESSION_H
#define MOBSHIFT_SESSION_H

#include <stddef.h>
#include <stdint.h>

#include <mobshift/status.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ------------------------------------------------------------------ errors -- */

/* An error record: the status, the first diagnostic's position and message, and every
 * diagnostic as the CLI prints it. Opaque; made by ms_session_error_create. */
typedef struct ms_session_error ms_session_error;

/* A new, cleared record (NULL when memory runs out). */
ms_session_error *ms_session_error_create(void);
/* Frees a record; err may be NULL. */
void ms_session_error_free(ms_session_error *err);
/* The status of the last failed call (MS_OK after a success). */
ms_status ms_session_error_status(const ms_session_error *err);
/* The file of the first diagnostic ("" when the message names no file). */
const char *ms_session_error_file(const ms_session_error *err);
/* Its 1-based line and column (0 when unknown). */
int ms_session_error_line(const ms_session_error *err);
int ms_session_error_col(const ms_session_error *err);
/* Its message without the "file:line:col: " prefix. */
const char *ms_session_error_message(const ms_session_error *err);
/* Every diagnostic, one per line: for a bad file or program exactly what the CLI prints
 * on stderr (the first one "file:line:col: message" when it has a position); for a bad
 * argument or a failed run the CLI's message without its "mobshift CMD: " prefix. */
const char *ms_session_error_text(const ms_session_error *err);

/* ------------------------------------------------------------------- files -- */

/* A configuration file read and checked: a module, environment, scenario, DP system or
 * MOB file. Immutable; it may serve many runs. */
typedef struct ms_session_file ms_session_file;

/* Reads the file at path as kind ("module", "environment", "scenario", "dp_system" or
 * "mob"); kind NULL: the file's own `kind:` key decides. Errors as the readers give
 * them ("file:line:col: key.path: message", several collected). */
ms_status ms_session_file_read(const char *path, const char *kind, ms_session_file **out,
                               ms_session_error *err);
/* Frees a file handle; f may be NULL. */
void ms_session_file_free(ms_session_file *f);
/* Its kind ("module", ...), the path it was read from and its `name:`. */
const char *ms_session_file_kind(const ms_session_file *f);
const char *ms_session_file_path(const ms_session_file *f);
const char *ms_session_file_name(const ms_session_file *f);
/* Its seed: the environment file's `seed` (0 for other kinds). */
long ms_session_file_seed(const ms_session_file *f);

/* -------------------------------------------------------------------- runs -- */

/* The outputs of one run: tables of columns, summary rows, the transition log. */
typedef struct ms_session_result ms_session_result;

/* `mobshift simulate`: module (kind module) in env (kind environment) for duration [s]
 * at the fixed step dt [s] (in (0, 60]; the duration a whole number of steps, at most
 * 1e9 of them). seed >= 0 replaces the environment's seed (-1: the file's); every >= 1
 * keeps every N-th step in the table (statistics use every step); spring (NULL: the
 * file's) is kx, ky [N/m], kpsi [N m/rad], each >= 0. The CLI's defaults: duration
 * 10800, dt 0.5, seed -1, every 1. One table "timeseries"; summary fields mean, std,
 * min, max per output. */
ms_status ms_session_simulate(const ms_session_file *module, const ms_session_file *env,
                              double duration, double dt, long seed, long every,
                              const double *spring, ms_session_result **out,
                              ms_session_error *err);

/* `mobshift run`: model is a module file (on DP with its DP system: dp, else the file's
 * `dp` key) or a MOB file (its modules on DP under its supervisor; supervisor, a SHIFT
 * file, replaces the file's when not NULL); scenario NULL: station keeping at the origin.
 * warmup [s] is excluded from the statistics and must be shorter than the duration. The
 * CLI's defaults: duration 10800, dt 0.5, warmup 600, seed -1, every 1. Summary field
 * value per metric, with a unit and a note. The CPU time of the time loop is in
 * ms_session_result_cpu. */
ms_status ms_session_run(const ms_session_file *model, const ms_session_file *env,
                         const ms_session_file *scenario, const ms_session_file *dp,
                         const char *supervisor, double duration, double dt, double warmup,
                         long seed, long every, ms_session_result **out, ms_session_error *err);

/* Frees a result; r may be NULL. */
void ms_session_result_free(ms_session_result *r);
/* Tables: their number, names ("timeseries", "module_m1", "bridge_1") and rows. */
int ms_session_result_table_count(const ms_session_result *r);
const char *ms_session_result_table_name(const ms_session_result *r, int table);
long ms_session_result_table_rows(const ms_session_result *r, int table);
/* Columns of a table: their number, names ("x"), units ("m") and values (rows doubles,
 * owned by r; NULL for an index out of range). */
int ms_session_result_col_count(const ms_session_result *r, int table);
const char *ms_session_result_col_name(const ms_session_result *r, int table, int col);
const char *ms_session_result_col_unit(const ms_session_result *r, int table, int col);
const double *ms_session_result_col_data(const ms_session_result *r, int table, int col);
/* Summary: rows (name, unit, note) and fields (value names: "mean", "std", "min", "max"
 * for simulate; "value" for run), value of field f in row k (NaN out of range). */
int ms_session_result_summary_rows(const ms_session_result *r);
int ms_session_result_summary_fields(const ms_session_result *r);
const char *ms_session_result_summary_field(const ms_session_result *r, int field);
const char *ms_session_result_summary_name(const ms_session_result *r, int row);
const char *ms_session_result_summary_unit(const ms_session_result *r, int row);
const char *ms_session_result_summary_note(const ms_session_result *r, int row);
double ms_session_result_summary_value(const ms_session_result *r, int row, int field);
/* The transition log as the CLI's transitions.jsonl holds it ("" for simulate). */
const char *ms_session_result_transitions(const ms_session_result *r);
/* What the CLI prints on standard output for this run, byte for byte. */
const char *ms_session_result_report(const ms_session_result *r);
/* Simulated time [s], steps taken, the seed used, CPU time of the time loop [s]. */
double ms_session_result_time(const ms_session_result *r);
long ms_session_result_steps(const ms_session_result *r);
long ms_session_result_seed(const ms_session_result *r);
double ms_session_result_cpu(const ms_session_result *r);

/* ------------------------------------------------------------------ worlds -- */

/* A world stepped by the caller, with what it was built from. */
typedef struct ms_session_world ms_session_world;

/* The world `mobshift simulate` steps (one component of type Module, id 0), settled at
 * t = 0; arguments as ms_session_simulate. */
ms_status ms_session_world_simulate(const ms_session_file *module, const ms_session_file *env,
                                    double dt, long seed, const double *spring,
                                    ms_session_world **out, ms_session_error *err);
/* The world `mobshift run` steps (a module on DP, or a MOB), settled at t = 0;
 * arguments as ms_session_run. */
ms_status ms_session_world_run(const ms_session_file *model, const ms_session_file *env,
                               const ms_session_file *scenario, const ms_session_file *dp,
                               const char *supervisor, double dt, long seed,
                               ms_session_world **out, ms_session_error *err);
/* The world `mobshift shift PATH` runs, created at t = 0 (global setup done): step [s]
 * (> 0; the CLI's 0.05), seed of random() (the CLI's 1), semantics "shift" (NULL) or
 * "located", sweep "restart" (NULL) or "continue", code "auto" (NULL), "native" or
 * "bytecode"; preprocess 1 runs cpp with the -D defines and -I include_dirs; libs are
 * shared objects with external functions; module and env (both or neither) make the MOB
 * type Module native, as --module and --env. Source errors come as "file:line:col:
 * message", all of them in the record's text. */
ms_status ms_session_world_shift(const char *path, double step, long seed,
                                 const char *semantics, const char *sweep, const char *code,
                                 int preprocess, const char *const *defines, int n_defines,
                                 const char *const *include_dirs, int n_include_dirs,
                                 const char *const *libs, int n_libs,
                                 const ms_session_file *module, const ms_session_file *env,
                                 ms_session_world **out, ms_session_error *err);
/* Frees a world and what it owns; w may be NULL. */
void ms_session_world_free(ms_session_world *w);

/* n steps (n >= 0); a run-time error of the model stops the world with its message. */
ms_status ms_session_world_step(ms_session_world *w, long n, ms_session_error *err);
/* Steps until time t [s] (the last step shortened to end at t, as `shift --until`). */
ms_status ms_session_world_run_until(ms_session_world *w, double t, ms_session_error *err);
/* Time [s], component transitions taken so far, the state's hash (ms_world_hash). */
double ms_session_world_time(const ms_session_world *w);
long ms_session_world_transitions(const ms_session_world *w);
uint64_t ms_session_world_hash(const ms_session_world *w);

/* The model's types: their number and names (the global type included). */
int ms_session_world_type_count(const ms_session_world *w);
const char *ms_session_world_type_name(const ms_session_world *w, int i);
/* Live components of a type (-1: no such type) and the id (per-type serial, as traces
 * and `shift --final` name it) of the i-th in creation order (-1 out of range). */
long ms_session_world_count(const ms_session_world *w, const char *type);
long ms_session_world_id(const ms_session_world *w, const char *type, long i);
/* Variables of a type: their number (-1: no such type) and names. */
int ms_session_world_var_count(const ms_session_world *w, const char *type);
const char *ms_session_world_var_name(const ms_session_world *w, const char *type, int var);
/* Reads variable var of component (type, id): a number, logical or symbol (its id);
 * algebraic values are evaluated now. */
ms_status ms_session_world_get(ms_session_world *w, const char *type, long id, const char *var,
                               double *value, ms_session_error *err);
/* Writes it (between steps, applied at once). An algebraic variable is refused
 * (MS_ERR_TYPE); a connected input keeps reading its source (its own value is hidden). */
ms_status ms_session_world_set(ms_session_world *w, const char *type, long id, const char *var,
                               double value, ms_session_error *err);
/* The mode of component (type, id), or NULL when there is none. */
const char *ms_session_world_mode(const ms_session_world *w, const char *type, long id);

/* Transition tracing on (1) or off (0): from now on every component transition is kept
 * as one JSON line, as `mobshift shift --trace` writes them. */
ms_status ms_session_world_trace(ms_session_world *w, int on, ms_session_error *err);
/* The trace so far ("" before any), owned by w and valid until its next call. */
const char *ms_session_world_trace_text(ms_session_world *w);

/* The outputs of a simulate or one-module run world at its time, as one row of the
 * run's table: their number (0 for a MOB or a SHIFT world), names, units, values
 * (n doubles written, n at most the count). */
int ms_session_world_output_count(const ms_session_world *w);
const char *ms_session_world_output_name(const ms_session_world *w, int i);
const char *ms_session_world_output_unit(const ms_session_world *w, int i);
ms_status ms_session_world_outputs(ms_session_world *w, double *values, int n,
                                   ms_session_error *err);

#ifdef __cplusplus
}
#endif
#endif /* MOBSHIFT_SESSION_H */
