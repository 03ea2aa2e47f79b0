/* DP capability, Level 1 style (DNV-ST-0111's static method): for each environment
 * direction relative to the bow (0..350 deg in 10 deg steps) the highest row of the
 * DNV-ST-0111 environment table (Beaufort number -> wind, Hs, Tp, current) that the
 * module holds by static force balance. Wind, mean wave drift and current all come
 * from the one direction; their mean force and moment (X [N], Y [N], N [N m]) is
 * handed to the module's own thrust allocator (ms_alloc: thrust limits, azimuth
 * forbidden sectors, bus power) and the row holds when the allocation reproduces it
 * without slack. A failure group (a thruster or a bus out) is applied as the DP run
 * applies it: the thrusters it names unavailable, a bus's power 0.
 *
 * Level 3 style (ms_cap_module_td below): the same table and failure groups, each row
 * held or not by a time-domain simulation of the module on its whole DP system (the
 * observer, controller, allocator, thruster and power dynamics, gusts, first- and
 * second-order waves) against a position criterion; the rows are searched by bisection.
 *
 * Model and data: everything here is a pure function of its inputs; nothing is kept
 * between calls. Directions follow the wind file convention: the direction the
 * environment comes FROM, from the bow, clockwise (towards starboard); 90 deg = from
 * starboard. */
#ifndef MOBSHIFT_EVAL_CAPABILITY_H
#define MOBSHIFT_EVAL_CAPABILITY_H

#include <mobshift/dp.h>
#include <mobshift/mob.h>
#include <mobshift/status.h>

#ifdef __cplusplus
extern "C" {
#endif

#define MS_CAP_DIRECTIONS 36 /* 0, 10, ..., 350 deg */
#define MS_CAP_MAX_ROWS 16   /* rows of an environment table */

/* One row of an environment table. */
typedef struct ms_cap_env_row {
  int beaufort;   /* Beaufort number [-] */
  double wind;    /* mean wind speed at 10 m [m/s] */
  double hs;      /* significant wave height [m] (0: no waves) */
  double tp;      /* wave period, used as the JONSWAP peak period [s] */
  double current; /* current speed [m/s] */
} ms_cap_env_row;

/* The DNV-ST-0111 Level 1 table, Beaufort 0..11 (rows in ascending order); *n_rows
 * receives the count. */
const ms_cap_env_row *ms_cap_dnv_table(int *n_rows);

/* X(name, text): what a failure group takes out. */
#define MS_CAP_FAILURE_LIST(X)                                  \
  X(MS_CAP_FAILURE_NONE, "none")    /* intact */                \
  X(MS_CAP_FAILURE_THRUSTER, "thr") /* one thruster, by name */ \
  X(MS_CAP_FAILURE_BUS, "bus")      /* one bus and every thruster it feeds */

typedef enum ms_cap_failure_kind {
#define MS_X_(name, text) name,
  MS_CAP_FAILURE_LIST(MS_X_)
#undef MS_X_
      MS_CAP_FAILURE_COUNT
} ms_cap_failure_kind;

/* "none", "thr", "bus"; NULL outside the list. */
const char *ms_cap_failure_name(ms_cap_failure_kind k);

typedef struct ms_cap_def {
  ms_cap_failure_kind failure;
  char failure_device[32]; /* the thruster or bus name (failure thr, bus) */
  /* A row holds when |slack| <= tol * S in X and Y and tol * S * L in N, S the largest
   * thrust and L the largest lever arm of the layout (ms_alloc's scales) [-] */
  double slack_tol;
  int max_solves;       /* allocator calls per row (azimuths turn at most
                           180/polygon_sides deg per call) [-], >= 1 */
  double jonswap_gamma; /* peak enhancement of the wave spectrum [-], >= 1 */
  /* The table (NULL: ms_cap_dnv_table); rows ascending in severity. Borrowed. */
  const ms_cap_env_row *rows;
  int n_rows; /* 1..MS_CAP_MAX_ROWS when rows is given */
} ms_cap_def;

/* Intact, slack_tol 1e-6, 64 solves, gamma 3.3, the DNV table. */
ms_cap_def ms_cap_def_default(void);
/* Parses "bus:NAME" or "thr:NAME" (or "none") into def's failure fields; MS_ERR_ARG
 * naming the accepted forms otherwise. The name is checked by ms_cap_module. */
ms_status ms_cap_failure_parse(const char *s, ms_cap_def *def, ms_error *err);

/* The answer for one direction. */
typedef struct ms_cap_point {
  double direction_deg;         /* the environment comes from here, from the bow [deg] */
  int highest_row;              /* index of the last row of the unbroken run of rows held from
                                   row 0; -1 when even row 0 is not held */
  int beaufort;                 /* that row's Beaufort number (-1 when none) [-] */
  double wind, hs, tp, current; /* that row's values [m/s, m, s, m/s] (0 when none) */
  /* At that row: max over the thrusters of |T| / its limit, and over the buses of the
   * load / the power available [-] */
  double utilisation;
  double tau_env[3]; /* that row's environmental load [N, N, N m] */
} ms_cap_point;

typedef struct ms_cap_result {
  int n; /* MS_CAP_DIRECTIONS */
  ms_cap_point points[MS_CAP_DIRECTIONS];
  int n_rows; /* rows of the table used */
} ms_cap_result;

/* The environmental mean load [N, N, N m] in body axes of one row coming from
 * direction dir [rad, from the bow, clockwise]: wind by ms_wind_force (the module's
 * coefficients), mean wave drift by ms_drift_mean_quadrature over a long-crested
 * JONSWAP sea (no drift without drift data or with hs = 0) and current drag (linear
 * plus quadratic, the platform's own, on a module at rest). */
ms_status ms_cap_env_load(const ms_mob_module *mod, const ms_cap_env_row *row, double dir,
                          double gamma, double tau[3], ms_error *err);

/* The allocator's part, as a pure function (the module's loads computed elsewhere):
 * tau_rows[r] the load of row r, rows ascending. Fills *highest (the last row of the
 * unbroken run held from row 0, -1 when row 0 fails) and *utilisation at it (0 when
 * none). alloc is an ms_alloc (src/mob/devctl/allocation.h) with no azimuth rate limit
 * and each thruster's thrust rate its largest thrust per second: the solves set dt,
 * from 1 s (the whole range) shrinking to 0.01 s, to narrow the window over which the
 * allocator linearises the power. lim: availability and bus power (its dt unused). */
struct ms_alloc;
struct ms_alloc_limits;
ms_status ms_cap_highest_row(const struct ms_alloc *alloc, const struct ms_alloc_limits *lim,
                             int n_rows, const double (*tau_rows)[3], double slack_tol,
                             int max_solves, int *highest, double *utilisation, ms_error *err);

/* The whole polar of a module and its DP system: MS_ERR_ARG for a failure naming no
 * thruster or bus of dp, a bad definition or a failure that leaves no thruster. */
ms_status ms_cap_module(const ms_mob_module *mod, const ms_dp_def *dp, const ms_cap_def *def,
                        ms_cap_result *out, ms_error *err);

/* ------------------------------------------------------------ Level 3 -- */

/* The time-domain check of one row. The module starts at rest at the origin, heading 0,
 * on station keeping; the environment comes from the direction (wind from it with
 * gusts, waves long-crested travelling away from it, current flowing away from it),
 * ramped up over `ramp`; the failure group (thr: stopped, bus: blackout) acts from
 * t = 0. The row holds when, from `warmup` to `duration`, the true LF position stays
 * within radial_limit of the set point and the heading within heading_limit_deg, and
 * the run neither fails nor diverges. */
typedef struct ms_cap_td_def {
  double duration;          /* simulated time of each run [s] */
  double warmup;            /* the criterion starts here [s], < duration */
  double ramp;              /* the environment ramps up over this [s], <= warmup */
  double dt;                /* integration and control step [s] */
  double radial_limit;      /* [m], > 0 */
  double heading_limit_deg; /* [deg], > 0 */
  int seed;                 /* of the waves and gusts (every run the same) */
  int wave_frequencies;     /* components of the long-crested sea [-] */
} ms_cap_td_def;

/* 40 min runs, warm-up 10 min, ramp 5 min, dt 0.5 s, 10 m and 2 deg, seed 1,
 * 60 wave frequencies. */
ms_cap_td_def ms_cap_td_def_default(void);

/* One direction's Level 3 answer (the fields of ms_cap_point from highest_row on are
 * those of the row found; utilisation and tau_env are not filled). */
typedef struct ms_cap_td_point {
  ms_cap_point row;
  double max_radial;      /* at the row found: largest radial error after the warm-up [m] */
  double max_heading_deg; /* and largest |heading error| [deg] */
  int runs;               /* simulations the bisection made for this direction */
} ms_cap_td_point;

typedef struct ms_cap_td_result {
  int n; /* MS_CAP_DIRECTIONS */
  ms_cap_td_point points[MS_CAP_DIRECTIONS];
  int n_rows;
  long steps; /* integration steps simulated in all */
} ms_cap_td_result;

/* Called after each direction (progress), with the directions done and the total; a
 * non-zero return stops the search (MS_ERR_CALLBACK). May be NULL. */
typedef int (*ms_cap_td_progress)(void *user, int done, int total);

/* The Level 3 polar: for each direction the highest row of the table (def->rows or
 * the DNV table) held in simulation, searched by bisection between "calm" and the
 * last row (it takes the rows as ordered by severity: a row held above one that fails
 * is not looked for). def gives the failure group and the wave spectrum's gamma; its
 * allocator settings are the DP file's own here. MS_ERR_ARG for a bad definition or
 * failure name; a run that diverges counts as not held. */
ms_status ms_cap_module_td(const ms_mob_module *mod, const ms_dp_def *dp, const ms_cap_def *def,
                           const ms_cap_td_def *td, ms_cap_td_progress progress, void *user,
                           ms_cap_td_result *out, ms_error *err);

#ifdef __cplusplus
}
#endif
#endif /* MOBSHIFT_EVAL_CAPABILITY_H */
