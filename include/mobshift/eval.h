/* mobshift — the Evaluation Toolbox's core (issue 11): test plans, the case runner and
 * the results store.
 *
 *   plan      a `kind: plan` file: designs under test (module or MOB files, DP file
 *             overrides, controller variants as parameter overrides) x scenarios x
 *             environments (a file, plus overrides as grids, zipped lists and explicit
 *             cases) x replications, the evaluation criteria, duration, dt, a seed.
 *             Expanded into cases, each with a stable id (a hash of its content: names
 *             and override values, never its position) and a seed derived from (plan
 *             seed, design, environment variant, dt, replicate) by ms_seed_derive - not
 *             the scenario, so a case's scenarios share their streams and a prefix.
 *   runner    runs one case in this process: the case's files (read once per runner),
 *             its overrides, its world, its metrics (the station-keeping summary of
 *             ms_dp_metrics per module; for a MOB the supervisor's, bridges' and
 *             connectors' figures too) and, for a recorded case, a decimated series.
 *             A case's result depends only on (plan, case): the same bits in any
 *             process, in any order, alone or after other cases.
 *   store     the SQLite file of results: plan, designs, cases (status pending,
 *             running, done, failed), metrics, series. One runner at a time (a lock
 *             held for the runner's life), one transaction per finished case.
 *
 * The process pool (fork, pipes, crash and time-limit isolation) is the CLI's
 * (apps/mobshift/cmd_plan.c): the library never forks, prints or exits. docs/eval.md
 * has the plan format, the schema of the store and how shared phases, MPI and shards
 * plug into these pieces. Units SI; durations in plan files also as "10min", "3h". */
#ifndef MOBSHIFT_EVAL_H
#define MOBSHIFT_EVAL_H

#include <stdint.h>

#include <mobshift/config.h>
#include <mobshift/dp.h>
#include <mobshift/mobile_base.h>
#include <mobshift/status.h>

#ifdef __cplusplus
extern "C" {
#endif

#define MS_EVAL_MAX_DESIGNS 16
#define MS_EVAL_MAX_SCENARIOS 16
#define MS_EVAL_MAX_ENVIRONMENTS 16
#define MS_EVAL_MAX_OVERRIDES 16    /* fixed overrides of one design or environment */
#define MS_EVAL_MAX_AXES 4          /* grid axes and zips of one environment */
#define MS_EVAL_MAX_ZIP_KEYS 4      /* keys that vary together in one zip */
#define MS_EVAL_MAX_AXIS_VALUES 32  /* values of one grid axis, rows of one zip */
#define MS_EVAL_MAX_ENV_CASES 16    /* explicit cases of one environment */
#define MS_EVAL_MAX_CASE_PARAMS 8   /* overrides set by one explicit case */
#define MS_EVAL_MAX_CASES 100000    /* cases of one plan */
#define MS_EVAL_MAX_MEASURES 32
#define MS_EVAL_MAX_LIMITS 16
#define MS_EVAL_MAX_METRICS 512     /* metrics of one case */
#define MS_EVAL_KEY_SIZE 96
#define MS_EVAL_TEXT_SIZE 128
#define MS_EVAL_NAME_SIZE 64
#define MS_EVAL_ID_SIZE 17          /* 16 hexadecimal digits and the NUL */

/* X(name, file name): what a design's file is. */
#define MS_EVAL_DESIGN_KIND_LIST(X)                                         \
  X(MS_EVAL_DESIGN_MODULE, "module") /* one module on DP (`kind: module`) */ \
  X(MS_EVAL_DESIGN_MOB, "mob")       /* a MOB of several modules (`kind: mob`) */

typedef enum ms_eval_design_kind {
#define MS_X_(name, text) name,
  MS_EVAL_DESIGN_KIND_LIST(MS_X_)
#undef MS_X_
  MS_EVAL_DESIGN_KIND_COUNT
} ms_eval_design_kind;

/* X(name, text): the status of a case in the store. */
#define MS_EVAL_CASE_STATUS_LIST(X)                                   \
  X(MS_EVAL_PENDING, "pending") /* not run yet (or its runner died) */ \
  X(MS_EVAL_RUNNING, "running") /* handed to a worker */               \
  X(MS_EVAL_DONE, "done")       /* finished, its metrics stored */     \
  X(MS_EVAL_FAILED, "failed")   /* crashed, diverged or timed out: the reason stored */

typedef enum ms_eval_case_status {
#define MS_X_(name, text) name,
  MS_EVAL_CASE_STATUS_LIST(MS_X_)
#undef MS_X_
  MS_EVAL_CASE_STATUS_COUNT
} ms_eval_case_status;

const char *ms_eval_design_kind_name(ms_eval_design_kind k);
const char *ms_eval_case_status_name(ms_eval_case_status s);
/* The status of a name, -1 if none. */
int ms_eval_case_status_parse(const char *name);

/* mobshift's version ("0.1.0") and a description of this build (compiler, optimised or
 * not, sanitizers): stored with every case. */
const char *ms_eval_version(void);
const char *ms_eval_build(void);

/* ---------------------------------------------------------------- plan file -- */

/* A value of an override: a number, or a text (enum names, strings, paths). */
typedef struct ms_eval_value {
  int is_text;
  double number;
  char text[MS_EVAL_TEXT_SIZE];
} ms_eval_value;

/* key = a path of the target file's schema: "controller.natural_period[2]",
 * "controller.parameters.kp" (the list item named kp), "wind.speed", "waves.hs". */
typedef struct ms_eval_param {
  char key[MS_EVAL_KEY_SIZE];
  ms_eval_value value;
} ms_eval_param;

typedef struct ms_eval_design_def {
  char name[MS_EVAL_NAME_SIZE];
  int kind;                /* ms_eval_design_kind (from the file's `kind`) */
  char file[512];          /* module or MOB file, resolved against the plan */
  char dp[512];            /* DP system file instead of the module's ("" = its own) */
  ms_eval_param overrides[MS_EVAL_MAX_OVERRIDES]; /* on the DP system definition */
  int n_overrides;
  int record;              /* its cases keep a decimated time series */
} ms_eval_design_def;

typedef struct ms_eval_scenario_def {
  char name[MS_EVAL_NAME_SIZE];
  char file[512];          /* scenario file; "" = station keeping at the origin */
  double duration;         /* [s]; 0 = the plan's */
  int record;
} ms_eval_scenario_def;

/* A grid axis (one key) or a zip (several keys varying together): n_rows rows of
 * n_keys numbers. */
typedef struct ms_eval_axis {
  int n_keys;
  char keys[MS_EVAL_MAX_ZIP_KEYS][MS_EVAL_KEY_SIZE];
  int n_rows;
  double values[MS_EVAL_MAX_AXIS_VALUES][MS_EVAL_MAX_ZIP_KEYS]; /* in the keys' units */
} ms_eval_axis;

typedef struct ms_eval_env_case_def {
  char name[MS_EVAL_NAME_SIZE];
  ms_eval_param params[MS_EVAL_MAX_CASE_PARAMS];
  int n_params;
} ms_eval_env_case_def;

typedef struct ms_eval_env_def {
  char name[MS_EVAL_NAME_SIZE];
  char file[512];          /* environment file, resolved against the plan */
  ms_eval_param overrides[MS_EVAL_MAX_OVERRIDES]; /* applied to every variant */
  int n_overrides;
  ms_eval_axis axes[MS_EVAL_MAX_AXES]; /* the variants: their cartesian product */
  int n_axes;
  ms_eval_env_case_def cases[MS_EVAL_MAX_ENV_CASES]; /* and these explicit ones */
  int n_cases;
  int record;
} ms_eval_env_def;

typedef struct ms_eval_limit {
  char measure[MS_EVAL_NAME_SIZE];
  int has_min, has_max;
  double min, max;         /* in the measure's unit */
} ms_eval_limit;

typedef struct ms_eval_criteria_def {
  double warmup;           /* excluded from every statistic [s] */
  char measures[MS_EVAL_MAX_MEASURES][MS_EVAL_NAME_SIZE]; /* stored; none = all */
  int n_measures;
  ms_eval_limit limits[MS_EVAL_MAX_LIMITS]; /* a case meets the criteria inside them */
  int n_limits;
  /* The operability (moe.operability) of a module: the fraction of evaluated time with
   * the radial position error and |heading error| within these (docs/measures.md). */
  double position_limit;   /* [m] (key position_limit, default 5) */
  double heading_limit;    /* [rad] (key heading_limit_deg in degrees, default 2 deg) */
} ms_eval_criteria_def;

/* What a plan file holds (`kind: plan`, docs/eval.md). */
typedef struct ms_eval_plan_def {
  char name[MS_EVAL_NAME_SIZE];
  double seed;             /* plan seed: an integer in [0, 2^53] */
  double duration;         /* simulated time of a case [s] */
  double dt;               /* step [s] */
  int replications;        /* seeds per case [-] */
  double wall_limit;       /* wall-clock limit of one case [s]; 0 = none */
  double record_every;     /* decimation of recorded series [s] */
  ms_eval_criteria_def criteria;
  ms_eval_design_def designs[MS_EVAL_MAX_DESIGNS];
  int n_designs;
  ms_eval_scenario_def scenarios[MS_EVAL_MAX_SCENARIOS];
  int n_scenarios;
  ms_eval_env_def environments[MS_EVAL_MAX_ENVIRONMENTS];
  int n_environments;
  char source[512];        /* the plan file */
} ms_eval_plan_def;

/* One case of the plan: indices into the plan's lists, its variant and its seed (a few
 * dozen bytes, so that 100 000 cases are cheap; the overrides come from
 * ms_eval_case_params). */
typedef struct ms_eval_case {
  char id[MS_EVAL_ID_SIZE];      /* stable: a hash of the case's names and values */
  int design, scenario, environment; /* indices into the plan's lists */
  int replicate;                 /* 0 .. replications - 1 */
  int env_case;                  /* the environment's explicit case, -1: a grid variant */
  int rows[MS_EVAL_MAX_AXES];    /* grid variant: the row of each axis */
  uint64_t seed;                 /* ms_seed_derive(plan seed, hash of design, environment
                                    variant and dt, replicate, 0): not of the scenario */
  int record;                    /* keeps a decimated series */
  double duration;               /* simulated [s] */
} ms_eval_case;

/* Most overrides of one case's environment. */
#define MS_EVAL_MAX_CASE_OVERRIDES \
  (MS_EVAL_MAX_OVERRIDES + MS_EVAL_MAX_CASE_PARAMS + MS_EVAL_MAX_AXES * MS_EVAL_MAX_ZIP_KEYS)

typedef struct ms_eval_plan ms_eval_plan;

/* Reads a plan file, checks it (names unique, files of the right kind, overrides that
 * name a key of their target, grid and zip shapes) with "file:line:col: message"
 * diagnostics, and expands it into its cases. diags and err may be NULL. */
ms_status ms_eval_plan_load(const char *path, ms_eval_plan **out, ms_diags *diags,
                            ms_error *err);
/* As ms_eval_plan_load from a buffer; name is used in messages and to resolve paths. */
ms_status ms_eval_plan_load_buffer(const char *name, const char *buf, size_t len,
                                   ms_eval_plan **out, ms_diags *diags, ms_error *err);
void ms_eval_plan_free(ms_eval_plan *p);
const ms_eval_plan_def *ms_eval_plan_def_of(const ms_eval_plan *p);
int ms_eval_plan_case_count(const ms_eval_plan *p);
/* Case i (0 <= i < count), NULL out of range. */
const ms_eval_case *ms_eval_plan_case(const ms_eval_plan *p, int i);
/* The index of the case with this id, -1 if none. */
int ms_eval_plan_find(const ms_eval_plan *p, const char *id);
/* A hash of the plan's content (every case id, the duration, dt, criteria): the store
 * records it. */
uint64_t ms_eval_plan_hash(const ms_eval_plan *p);
/* The environment overrides of a case in the order applied (the environment's fixed
 * ones, then its variant's); returns their count (at most MS_EVAL_MAX_CASE_OVERRIDES). */
int ms_eval_case_params(const ms_eval_plan *p, const ms_eval_case *c, ms_eval_param *out);
/* The case's parameters as one JSON object (design, scenario, environment, variant,
 * replicate, seed, duration, dt, the design's and the environment's overrides); returns
 * the length written (a buffer too small truncates it: 4096 bytes hold any case). */
int ms_eval_case_json(const ms_eval_plan *p, const ms_eval_case *c, char *buf, size_t size);

/* Applies one override to a definition described by schema: key is a path of the
 * schema's keys ("a.b[2]", "list.NAME.field" for the item whose `name` is NAME);
 * numbers are checked against the field's range, texts against enum names. base
 * resolves relative paths. MS_ERR_SCHEMA with the key in err on a bad key or value. */
ms_status ms_eval_override_apply(const ms_config_schema *schema, void *obj,
                                 const ms_eval_param *p, const char *base, ms_error *err);

/* ------------------------------------------------------------------ runner -- */

typedef struct ms_eval_metric {
  char name[MS_EVAL_NAME_SIZE]; /* "radial_error_p95", "m2.radial_error_p95" (a MOB's module) */
  char unit[8];
  double value;
} ms_eval_metric;

/* One sample of a recorded series. */
typedef struct ms_eval_sample {
  int module;              /* 0-based module of the design */
  double t;                /* [s] */
  double north, east;      /* true LF position [m] */
  double heading;          /* [rad] */
  double radial_error;     /* [m] */
  double heading_error;    /* [rad] */
  double utilisation;      /* thrust utilisation [-] */
  double power;            /* [W] */
} ms_eval_sample;

typedef struct ms_eval_result {
  int n_metrics;
  ms_eval_metric metrics[MS_EVAL_MAX_METRICS];
  long n_samples;          /* recorded series (cases marked record) */
  long cap_samples;
  ms_eval_sample *samples; /* owned: ms_eval_result_free */
  double sim_time;         /* simulated [s] */
  long steps;
} ms_eval_result;

void ms_eval_result_init(ms_eval_result *r);
void ms_eval_result_free(ms_eval_result *r);

/* The station-keeping summary of one module as metrics (radial_error_rms [m],
 * heading_error_p95 [deg], thrust_utilisation_mean [-], power_max [W], drive_off [m],
 * event_K_time / _peak_error / _recovery_time, ...), each name prefixed by "PREFIX."
 * when prefix is not NULL; appended to out (at most MS_EVAL_MAX_METRICS). */
void ms_eval_summary_metrics(const ms_dp_summary *s, const char *prefix, ms_eval_result *out);
/* Marks the scenario's failures up to t_end as events of m (a drift, jump or frozen
 * failure of a position reference counted in the drive-off; the window closes at the
 * device's repair); module: only the commands for that module of a MOB (NULL: all). */
ms_status ms_eval_mark_events(const ms_scenario_def *sc, const ms_dp_def *dp, double t_end,
                              ms_dp_metrics *m, const char *module);

/* The MOB's figures over a run after the warm-up: air-operations uptime, time per
 * supervisor mode, followers' relative errors, bridges' usable fraction and largest
 * relative motions while deployed, connectors' peak force and breaks. Plain data. */
typedef struct ms_eval_mob_stats {
  int n;                   /* modules */
  double warmup, dt;       /* [s] */
  long samples, air_ops, assembled;
  double mode_time[MS_MB_MODE_COUNT];       /* [s] */
  long rel_n[MS_MB_MAX_MODULES];
  double rel_ss[MS_MB_MAX_MODULES];         /* sum of squared relative errors [m^2] */
  double rel_max[MS_MB_MAX_MODULES];        /* [m] */
  double rel_psi_max[MS_MB_MAX_MODULES];    /* [rad] */
  long usable[MS_MB_MAX_JOINTS];
  double bridge_max[MS_MB_MAX_JOINTS][5];   /* |longitudinal|, |lateral|, |vertical| [m],
                                               |heading| [rad], speed [m/s] */
  double force_max[MS_MB_MAX_JOINTS];       /* [N] */
  int broken[MS_MB_MAX_JOINTS];
} ms_eval_mob_stats;

void ms_eval_mob_stats_init(ms_eval_mob_stats *s, int n_modules, double warmup, double dt);
/* One sample at time t (samples before the warm-up are not counted). */
void ms_eval_mob_stats_add(ms_eval_mob_stats *s, const ms_mb_output *o, double t);
/* mob.air_ops_uptime, mob.assembled_fraction, mob.time_MODE [s], NAME.rel_error_rms,
 * bridge_K.usable_fraction, bridge_K.rel_*_max, connector_K.force_max, .broken. */
void ms_eval_mob_stats_metrics(const ms_eval_mob_stats *s, const ms_mb_def *mb,
                               ms_eval_result *out);

typedef struct ms_eval_runner ms_eval_runner;

/* Reads every file the plan names (modules compiled once, DP systems, scenarios,
 * environments), so a bad file fails here, before any case runs. The plan must outlive
 * the runner. */
ms_status ms_eval_runner_create(const ms_eval_plan *p, ms_eval_runner **out, ms_error *err);
void ms_eval_runner_free(ms_eval_runner *r);
/* Checked every 256 steps: non-zero stops the case with MS_ERR_CALLBACK. May be NULL. */
void ms_eval_runner_set_stop(ms_eval_runner *r, int (*stop)(void *user), void *user);
/* Runs one case from its start; out is filled (its previous samples dropped). A failure
 * (the world's error, a non-finite output, a plug-in's) gives its status and the reason
 * in err. */
ms_status ms_eval_case_run(ms_eval_runner *r, const ms_eval_case *c, ms_eval_result *out,
                           ms_error *err);

/* ----------------------------------------------------------- shared phases -- */

#define MS_EVAL_MAX_GROUP 64 /* cases sharing one world */

/* Shared phases (src/eval/share.c, docs/eval.md). Two cases share their world up to a
 * time when what the world is built from is equal - design, environment and variant (so
 * its overrides), seed - and their scenarios agree up to that time
 * (ms_dp_scenario_common: the same start, the same commands before it). A group runs the
 * common prefix once, snapshots the world at the last step before its scenarios part,
 * and continues each scenario's members from the snapshot with the world switched to
 * their scenario (ms_dp_system_set_scenario); members of one scenario differ in
 * duration and recording only and take the outputs up to their own end. Each case gets
 * the same bits as its run from the start. A MOB design's cases group only with the same
 * scenario. The plan's seed rule leaves the scenario and duration out of the seed, so
 * the scenarios of one (design, variant, replicate) group. */
int ms_eval_cases_shareable(const ms_eval_runner *r, const ms_eval_case *a,
                            const ms_eval_case *b);
/* Groups the cases cases[0..n-1] (of the runner's plan, or copies of them): group[i]
 * is the group of cases[i], numbered 0, 1, ... in the order of each group's first case;
 * at most MS_EVAL_MAX_GROUP cases a group; *n_groups their count. O(n log n). */
ms_status ms_eval_share_groups(const ms_eval_runner *r, const ms_eval_case *const *cases,
                               int n, int *group, int *n_groups, ms_error *err);
/* Runs one group (cases pairwise shareable, 1..MS_EVAL_MAX_GROUP of them): outs[i],
 * status[i], errs[i] per case as ms_eval_case_run gives them; returns the first
 * failure's status (a world failing at t fails the cases not finished by t). A group
 * of unshareable cases is refused with MS_ERR_ARG before anything runs. */
ms_status ms_eval_group_run(ms_eval_runner *r, const ms_eval_case *const *cases, int n,
                            ms_eval_result *outs, ms_status *status, ms_error *errs,
                            ms_error *err);
/* The simulated time case i of a group shares with another case of it [s]: its
 * duration or the longest other's, whichever is shorter (0 alone); durations only (one
 * scenario: ms_eval_group_prefix for groups of several). */
double ms_eval_share_prefix(const ms_eval_case *const *cases, int n, int i);
/* The same for a group of several scenarios: another scenario's case shares up to the
 * group's branch step (the last step before the first command in which their scenarios
 * differ) [s]. */
double ms_eval_group_prefix(const ms_eval_runner *r, const ms_eval_case *const *cases, int n,
                            int i);

/* ------------------------------------------------------------------- store -- */

typedef struct ms_eval_store ms_eval_store;

/* X(name, text): how a store is opened. */
#define MS_EVAL_STORE_MODE_LIST(X)                                              \
  X(MS_EVAL_STORE_READ, "read")     /* queries only; a runner may be writing */   \
  X(MS_EVAL_STORE_RUNNER, "runner") /* the one writer: takes the runner lock */

typedef enum ms_eval_store_mode {
#define MS_X_(name, text) name,
  MS_EVAL_STORE_MODE_LIST(MS_X_)
#undef MS_X_
  MS_EVAL_STORE_MODE_COUNT
} ms_eval_store_mode;

/* Opens (a runner: creates) the store at path. A runner holds an exclusive lock on
 * PATH.lock (flock: the kernel drops it when the process dies, kill -9 included) for
 * the store's life; a second runner gets MS_ERR_STATE "PATH is in use by another runner
 * (pid N)". A reader of a missing file gets MS_ERR_NOTFOUND. */
ms_status ms_eval_store_open(const char *path, ms_eval_store_mode mode, ms_eval_store **out,
                             ms_error *err);
/* Closes; the lock is released. s may be NULL. */
void ms_eval_store_close(ms_eval_store *s);

/* Records the plan (its name, file, hash, text), its designs and every case as pending
 * (cases already there keep their status; cases left running by a dead runner go back
 * to pending), in one transaction. A store of another plan's name is refused. */
ms_status ms_eval_store_put_plan(ms_eval_store *s, const ms_eval_plan *p, ms_error *err);
/* The status of the case id (MS_ERR_NOTFOUND if not in the store). */
ms_status ms_eval_store_case_status(ms_eval_store *s, const char *id,
                                    ms_eval_case_status *status, ms_error *err);
/* Marks a case running (one transaction; its run count goes up). */
ms_status ms_eval_store_mark_running(ms_eval_store *s, const char *id, int worker,
                                     ms_error *err);

/* How a case ended. */
typedef struct ms_eval_outcome {
  ms_eval_case_status status; /* done or failed */
  char reason[512];           /* failed: why */
  double wall;                /* [s] */
  double cpu;                 /* [s] */
} ms_eval_outcome;

/* Stores a finished case in one transaction: its status, reason, timings, version and
 * build, and (result not NULL) its metrics (replacing any earlier) and series. */
ms_status ms_eval_store_finish(ms_eval_store *s, const char *id, const ms_eval_outcome *o,
                               const ms_eval_result *result, ms_error *err);

/* Records that case id ran in the group group_id (the id of the group's first case in
 * id order) of n_cases cases, sharing its first prefix seconds of simulated time with
 * another (ms_eval_group_prefix) (table shared; replaces an earlier row). */
ms_status ms_eval_store_put_shared(ms_eval_store *s, const char *id, const char *group_id,
                                   double prefix, int n_cases, ms_error *err);

typedef struct ms_eval_store_counts {
  char plan[MS_EVAL_NAME_SIZE];
  long n[MS_EVAL_CASE_STATUS_COUNT]; /* cases per status */
  long total;
  double wall;                       /* summed over finished cases [s] */
  double cpu;                        /* [s] */
  long criteria_met;                 /* done cases with criteria_met = 1 */
  long criteria_checked;             /* done cases with a criteria_met metric */
  long shared;                       /* cases that shared a prefix with another (table shared) */
  double shared_s;                   /* the simulated time they shared, summed [s] */
} ms_eval_store_counts;

ms_status ms_eval_store_counts_get(ms_eval_store *s, ms_eval_store_counts *c, ms_error *err);

/* One row of the cases table. */
typedef struct ms_eval_case_row {
  char id[MS_EVAL_ID_SIZE];
  char design[MS_EVAL_NAME_SIZE], scenario[MS_EVAL_NAME_SIZE], environment[MS_EVAL_NAME_SIZE];
  int replicate;
  uint64_t seed;
  ms_eval_case_status status;
  char reason[512];
  int runs;                /* times handed to a worker */
  double wall, cpu;        /* [s] */
} ms_eval_case_row;

/* Calls fn on each case (in id order); a non-zero return stops with MS_ERR_CALLBACK. */
ms_status ms_eval_store_cases(ms_eval_store *s, int (*fn)(const ms_eval_case_row *row, void *user),
                              void *user, ms_error *err);
/* Calls fn on each metric of the case (in name order). */
ms_status ms_eval_store_metrics(ms_eval_store *s, const char *id,
                                int (*fn)(const ms_eval_metric *m, void *user), void *user,
                                ms_error *err);
/* Calls fn on each recorded sample of the case (by module, then time). MS_ERR_NOTFOUND
 * when the case is not in the store. */
ms_status ms_eval_store_series(ms_eval_store *s, const char *id,
                               int (*fn)(const ms_eval_sample *x, void *user), void *user,
                               ms_error *err);

#ifdef __cplusplus
}
#endif
#endif /* MOBSHIFT_EVAL_H */
