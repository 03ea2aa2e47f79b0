/* Thrust allocation (the Device_Control_Layer's T_Allocation): from a commanded body
 * force tau = (X [N], Y [N], N [N m]) to per-thruster thrust and azimuth commands, once
 * per control step. Library with no kernel dependence; docs/allocation.md has the
 * formulation, each convexification and a worked example.
 *
 * Axes (Fossen 2011): body x forward, y starboard, z down. A thruster at (x, y) with
 * thrust T at angle a (from the bow, clockwise seen from above, i.e. towards starboard)
 * gives X = T cos a, Y = T sin a, N = x Y - y X. The angle is the direction of the force
 * on the hull; forbidden sectors are given in the same angle.
 *
 * Model/data split: ms_alloc_compile() checks an ms_alloc_def and fills an immutable
 * ms_alloc (plain data, no pointers, shareable read-only across threads); everything
 * that changes in time (last command, azimuths, warm-start active sets) is in
 * ms_alloc_state, plain fixed-size data owned by the caller (memcpy-able, hashable:
 * ms_alloc_state_init memsets it first). ms_alloc_solve allocates nothing.
 *
 * Methods (MS_ALLOC_METHOD_LIST):
 *   pseudo_inverse  every thruster at a fixed angle (azimuths at their current angle),
 *                   weighted pseudo-inverse, then saturation;
 *   extended        (Tx, Ty) per azimuth + one variable per tunnel/fixed thruster,
 *                   weighted pseudo-inverse, then saturation;
 *   qp              min u'Wu + s'Qs, B u = tau + s, subject to linear inequalities that
 *                   guarantee the thrust bounds, thrust and azimuth rates, forbidden
 *                   sectors and bus power; the dual active-set method (Goldfarb and
 *                   Idnani 1983) on the problem's block structure (allocation_bqp.c),
 *                   warm-started from the previous active set, with the general dense
 *                   solver (allocation_qp.c) as its reference and rare fallback. */
#ifndef MS_MOB_DEVCTL_ALLOCATION_H
#define MS_MOB_DEVCTL_ALLOCATION_H

#include <stdint.h>

#include <mobshift/status.h>

#ifdef __cplusplus
extern "C" {
#endif

#define MS_ALLOC_MAX_THRUSTERS 16
#define MS_ALLOC_MAX_BUSES 8
#define MS_ALLOC_MAX_SECTORS 4
#define MS_ALLOC_MAX_POLYGON 64 /* largest polygon_sides */
/* QP sizes: at most two variables per thruster (Tx, Ty; or T and its magnitude) plus
 * the three force errors, four inequality rows per thruster, one per bus, plus the
 * three force rows. */
#define MS_ALLOC_MAX_VARS (2 * MS_ALLOC_MAX_THRUSTERS + 3)
#define MS_ALLOC_MAX_ROWS (4 * MS_ALLOC_MAX_THRUSTERS + MS_ALLOC_MAX_BUSES + 3)

/* X(name, value, file name): thruster kinds. */
#define MS_ALLOC_KIND_LIST(X)                                                        \
  X(MS_ALLOC_AZIMUTH, 0, "azimuth") /* free angle (rate-limited); thrust >= 0 */     \
  X(MS_ALLOC_TUNNEL, 1, "tunnel")   /* fixed angle, thrust both ways */              \
  X(MS_ALLOC_FIXED, 2, "fixed")     /* main propeller at a fixed angle, ahead/astern */

typedef enum ms_alloc_kind {
#define MS_X_(name, value, text) name = value,
  MS_ALLOC_KIND_LIST(MS_X_)
#undef MS_X_
  MS_ALLOC_KIND_COUNT
} ms_alloc_kind;

/* X(name, value, file name): allocation methods. */
#define MS_ALLOC_METHOD_LIST(X)                 \
  X(MS_ALLOC_PSEUDO_INVERSE, 0, "pseudo_inverse") \
  X(MS_ALLOC_EXTENDED, 1, "extended")             \
  X(MS_ALLOC_QP, 2, "qp")

typedef enum ms_alloc_method {
#define MS_X_(name, value, text) name = value,
  MS_ALLOC_METHOD_LIST(MS_X_)
#undef MS_X_
  MS_ALLOC_METHOD_COUNT
} ms_alloc_method;

/* Names ("azimuth", "qp"), or NULL for a value outside the list. */
const char *ms_alloc_kind_name(ms_alloc_kind k);
const char *ms_alloc_method_name(ms_alloc_method m);
/* Parse a file name; MS_ERR_SCHEMA naming the accepted values when unknown. */
ms_status ms_alloc_kind_parse(const char *s, ms_alloc_kind *out, ms_error *err);
ms_status ms_alloc_method_parse(const char *s, ms_alloc_method *out, ms_error *err);

typedef struct ms_alloc_thruster_def {
  ms_alloc_kind kind;
  double x, y;         /* position in body axes [m] */
  double angle;        /* tunnel/fixed: thrust angle; azimuth: initial angle [rad] */
  double t_max_pos;    /* largest thrust [N] (azimuth: magnitude; fixed: ahead) */
  double t_max_neg;    /* largest reverse thrust, >= 0 [N] (tunnel, fixed astern) */
  double rate_thrust;  /* thrust rate limit [N/s], > 0, INFINITY for none */
  double rate_azimuth; /* azimuth slew rate [rad/s], > 0, INFINITY for none */
  int n_sectors;       /* forbidden sectors of an azimuth, 0..MS_ALLOC_MAX_SECTORS */
  /* Forbidden thrust directions [from, to] [rad]: the arc swept clockwise (increasing
   * angle) from `from` to `to`, edges allowed. */
  double sectors[MS_ALLOC_MAX_SECTORS][2];
  double p_rated;      /* shaft power at t_rated [W], >= 0 (0: draws no power) */
  double t_rated;      /* thrust at p_rated [N], > 0; 0 means t_max_pos */
  int bus;             /* switchboard feeding it, 0..n_buses-1 */
  double weight;       /* cost weight [-], > 0: W_i = weight / t_max_pos^2 */
} ms_alloc_thruster_def;

typedef struct ms_alloc_def {
  int n;                /* thrusters, 1..MS_ALLOC_MAX_THRUSTERS */
  int n_buses;          /* 1..MS_ALLOC_MAX_BUSES */
  ms_alloc_thruster_def thrusters[MS_ALLOC_MAX_THRUSTERS];
  ms_alloc_method method;
  /* Weight of the force error (X, Y, N) [-], > 0, in the units scaled by the largest
   * t_max_pos (forces) and that times the largest lever arm (moment). */
  double slack_weight[3];
  int polygon_sides;    /* N >= 4: an azimuth's allowed cone spans at most 2 pi/N */
  int max_iterations;   /* active-set steps per QP, >= 1 */
} ms_alloc_def;

/* A thruster with defaults (azimuth at the origin, 1 MN, 10 %/s, 12 deg/s, bus 0). */
ms_alloc_thruster_def ms_alloc_thruster_def_default(void);
/* An empty definition (n = 0) with the solver defaults (qp, slack 1e4, N = 16, 100). */
ms_alloc_def ms_alloc_def_default(void);
/* The shipped layout of one 300 m MOB module: eight azimuths on four buses
 * (docs/allocation.md, "Default layout"). */
ms_alloc_def ms_alloc_def_mob_module(void);

/* The solver's state once the equalities are active, for a QP with g = 0 and a given
 * G and equality rows (ms_alloc_qp_factor): J (V x V stride) and R (q x q, V stride).
 * Then x = J1 R^-T b_e and the multipliers R^-1 R^-T b_e for any b_e. */
typedef struct ms_alloc_qp_start {
  int n, q;
  double J[MS_ALLOC_MAX_VARS * MS_ALLOC_MAX_VARS];
  double R[3 * MS_ALLOC_MAX_VARS];
} ms_alloc_qp_start;

/* The compiled description: plain, immutable after ms_alloc_compile. */
typedef struct ms_alloc {
  ms_alloc_def def;
  int n_vars_full;                         /* variables with every thruster available */
  double t_scale;                          /* force scale S: largest t_max_pos [N] */
  double l_scale;                          /* lever scale: largest |x|, |y|, >= 1 [m] */
  double k_power[MS_ALLOC_MAX_THRUSTERS];  /* P = k |T|^1.5 [W/N^1.5] */
  double w_scaled[MS_ALLOC_MAX_THRUSTERS]; /* W_i in scaled units [-] */
  double cos_a[MS_ALLOC_MAX_THRUSTERS];    /* tunnel/fixed direction */
  double sin_a[MS_ALLOC_MAX_THRUSTERS];
  double h_max;                            /* cone half-width cap pi/N [rad] */
  /* Width of each forbidden sector, swept clockwise from its `from` [rad]. */
  double sector_w[MS_ALLOC_MAX_THRUSTERS][MS_ALLOC_MAX_SECTORS];
  /* Solver factors with every thruster in use (phase 1 exact, phase 2 slack): the
   * usual case starts from them instead of factorising each call. ok = 0: none. */
  int start_ok[2];
  ms_alloc_qp_start start[2];
} ms_alloc;

/* Checks def and fills *a. MS_ERR_SCHEMA with a message naming the thruster and field
 * on any bad value (NaN, out of range, bus index, sector, weight ...). */
ms_status ms_alloc_compile(const ms_alloc_def *def, ms_alloc *a, ms_error *err);

/* Warm-start record of one QP phase: the ids of its active inequalities. */
typedef struct ms_alloc_warm {
  int n;
  int16_t id[MS_ALLOC_MAX_ROWS];
} ms_alloc_warm;

typedef struct ms_alloc_state {
  double thrust[MS_ALLOC_MAX_THRUSTERS];  /* last command [N] (azimuth: magnitude) */
  double azimuth[MS_ALLOC_MAX_THRUSTERS]; /* last angle [rad], in (-pi, pi] */
  ms_alloc_warm warm;                     /* active inequalities of the last answer */
  ms_alloc_warm warm_sat;                 /* and of the last saturated (phase 2) one */
  int last_phase;                         /* QP phase of the last answer (0: none) */
  int64_t calls;                          /* solves since init */
  /* Memo of the step's trigonometry, the same values as computing them afresh:
   * cos and sin of az_memo[i] (the last command's angle), and of h_memo[i] (thruster
   * i's last cone half-width) [rad, -]. Zero (init): none. */
  double az_memo[MS_ALLOC_MAX_THRUSTERS], az_cs[MS_ALLOC_MAX_THRUSTERS][2];
  double h_memo[MS_ALLOC_MAX_THRUSTERS], h_cs[MS_ALLOC_MAX_THRUSTERS][2];
} ms_alloc_state;

/* Zero thrust; azimuths from azimuth0 (NULL: the definition's angles). */
void ms_alloc_state_init(const ms_alloc *a, ms_alloc_state *s, const double *azimuth0);

typedef struct ms_alloc_limits {
  int available[MS_ALLOC_MAX_THRUSTERS];  /* 0: failed or blacked out -> exactly 0 */
  double p_available[MS_ALLOC_MAX_BUSES]; /* power a bus can give [W], >= 0, INFINITY */
  double dt;                              /* time since the last command [s], > 0 */
} ms_alloc_limits;

/* Every thruster available, unlimited power, dt = 0.5 s. */
ms_alloc_limits ms_alloc_limits_default(void);

/* How the QP call ended. */
#define MS_ALLOC_QP_STATUS_LIST(X)                                                   \
  X(MS_ALLOC_QP_OPTIMAL, 0, "optimal")                                               \
  X(MS_ALLOC_QP_INFEASIBLE, 1, "infeasible")                                         \
  X(MS_ALLOC_QP_MAX_ITER, 2, "max_iterations") /* best feasible point returned */    \
  X(MS_ALLOC_QP_NOT_PD, 3, "hessian_not_positive_definite")                          \
  /* the block solver's answer failed its final check (an active set too near      \
   * dependence); the allocator then solves that phase with the dense solver */      \
  X(MS_ALLOC_QP_INACCURATE, 4, "inaccurate")

typedef enum ms_alloc_qp_status {
#define MS_X_(name, value, text) name = value,
  MS_ALLOC_QP_STATUS_LIST(MS_X_)
#undef MS_X_
  MS_ALLOC_QP_STATUS_COUNT
} ms_alloc_qp_status;
const char *ms_alloc_qp_status_name(ms_alloc_qp_status s);

typedef struct ms_alloc_result {
  double thrust[MS_ALLOC_MAX_THRUSTERS];  /* [N], signed (tunnel/fixed), >= 0 (azimuth) */
  double azimuth[MS_ALLOC_MAX_THRUSTERS]; /* [rad] (tunnel/fixed: their fixed angle) */
  double tau_achieved[3];                 /* B(thrust, azimuth) [N, N, N m] */
  double slack[3];                        /* tau_achieved - tau [N, N, N m] */
  double power[MS_ALLOC_MAX_THRUSTERS];   /* k |T|^1.5 [W] */
  double bus_power[MS_ALLOC_MAX_BUSES];   /* [W] */
  int iterations;                         /* active-set changes, both phases */
  int warm_rows;                          /* rows set active from the warm start etc. */
  unsigned rate_relaxed;                  /* bit i: thruster i's ramp-down limit lifted
                                             because its bus could not feed it */
  int saturated;                          /* 1: tau not reproduced (slack used) */
  int phase;                              /* qp: 1 exact, 2 with slack; else 0 */
  ms_alloc_qp_status qp_status;           /* of the phase that gave the answer */
  /* The QP solution of that phase, for ms_alloc_kkt: scaled variables and the
   * multipliers of its rows (equalities first). */
  int n_vars, n_rows;
  double qp_x[MS_ALLOC_MAX_VARS];
  double qp_lambda[MS_ALLOC_MAX_ROWS];
} ms_alloc_result;

/* One control step: commands for tau under lim; updates *s (last command, azimuths,
 * warm start). MS_ERR_ARG / MS_ERR_NONFINITE with a message on bad input (the state is
 * then untouched). */
ms_status ms_alloc_solve(const ms_alloc *a, ms_alloc_state *s, const double tau[3],
                         const ms_alloc_limits *lim, ms_alloc_result *res, ms_error *err);

/* ------------------------------------------------------------------ QP and KKT -- */

/* A dense convex QP in scaled units:
 *   min 1/2 x'Gx + g'x  s.t.  A_i x = b_i (i < n_eq),  A_i x >= b_i (n_eq <= i < m).
 * G symmetric positive definite (row-major n x n); A row-major m x n, rows of unit
 * Euclidean norm as built by the allocator (the solver does not require it). */
typedef struct ms_alloc_qp {
  int n, n_eq, m;
  /* Optional: the factor of this G and these equality rows (g must be 0), skipping
   * the Cholesky and the equality steps. NULL: computed here. */
  const ms_alloc_qp_start *start;
  double G[MS_ALLOC_MAX_VARS * MS_ALLOC_MAX_VARS];
  double g[MS_ALLOC_MAX_VARS];
  double A[MS_ALLOC_MAX_ROWS * MS_ALLOC_MAX_VARS];
  double b[MS_ALLOC_MAX_ROWS];
  int16_t id[MS_ALLOC_MAX_ROWS]; /* stable row ids for warm starts (-1: none) */
} ms_alloc_qp;

typedef struct ms_alloc_qp_solution {
  ms_alloc_qp_status status;
  int iterations; /* active-set changes of the dual method (rows added or dropped) */
  int forced;     /* rows set active first: equalities and warm-start rows */
  double x[MS_ALLOC_MAX_VARS];
  double lambda[MS_ALLOC_MAX_ROWS]; /* >= 0 for inequalities, 0 when inactive */
  int n_active;
  int active[MS_ALLOC_MAX_ROWS];    /* row indices, equalities first */
} ms_alloc_qp_solution;

/* Goldfarb-Idnani dual active set. warm: row ids tried as the initial active set
 * (ignored when they give a negative multiplier); x_feasible (or NULL): a point known
 * to satisfy every row, returned (moved towards the last iterate as far as stays
 * feasible) when max_iter is reached. Deterministic; no allocation. */
void ms_alloc_qp_solve(const ms_alloc_qp *qp, const ms_alloc_warm *warm, int max_iter,
                       const double *x_feasible, ms_alloc_qp_solution *sol);
/* Fills st for qp's G and equality rows (at most 3, independent); 0 when G is not
 * positive definite or the rows are dependent. */
int ms_alloc_qp_factor(const ms_alloc_qp *qp, ms_alloc_qp_start *st);

/* The same QP in block form, as the allocator builds it for its own solver. G is
 * diagonal; the variables fall into blocks of one or two (an azimuth's Tx, Ty; a
 * tunnel's T and its magnitude variable; each force error alone). A local row touches
 * the variables of one block only (cone edges, magnitude facets, thrust bounds); a
 * global row may touch every block (the force equalities, first, and the bus rows).
 * Rows are numbered as in the dense form (ms_alloc_bqp_dense), each of unit norm (to
 * rounding). */
#define MS_ALLOC_MAX_BLOCKS (MS_ALLOC_MAX_THRUSTERS + 3)
#define MS_ALLOC_MAX_GLOBAL (3 + MS_ALLOC_MAX_BUSES)
typedef struct ms_alloc_bqp {
  int n, n_eq, m;                     /* variables, equalities, rows */
  int nb, ng;                         /* blocks, global rows */
  double w[MS_ALLOC_MAX_VARS];        /* diagonal of G */
  int bn[MS_ALLOC_MAX_BLOCKS];        /* variables of a block, 1 or 2 */
  int bv[MS_ALLOC_MAX_BLOCKS][2];     /* their indices (first < second; a one-variable
                                         block repeats its index, with c[.][1] = 0) */
  int16_t id[MS_ALLOC_MAX_ROWS];      /* stable row ids for warm starts (-1: none) */
  int8_t blk[MS_ALLOC_MAX_ROWS];      /* block of a local row; -1: global */
  int8_t gix[MS_ALLOC_MAX_ROWS];      /* global row: its index in gA */
  double c[MS_ALLOC_MAX_ROWS][2];     /* local row: coefficients on its block's variables */
  double b[MS_ALLOC_MAX_ROWS];        /* right-hand side, every row */
  double gA[MS_ALLOC_MAX_GLOBAL][MS_ALLOC_MAX_VARS]; /* global rows, dense */
  int gnz[MS_ALLOC_MAX_GLOBAL];       /* their non-zero columns, ascending */
  unsigned char gnzi[MS_ALLOC_MAX_GLOBAL][MS_ALLOC_MAX_VARS];
  /* > 0: no feasible point costs more (1/2 x'Gx); the dual method's cost only grows
   * towards the optimum, so an iterate above it proves the QP infeasible at once.
   * 0: none. */
  double f_bound;
} ms_alloc_bqp;

/* The dual active-set method of ms_alloc_qp_solve on the block form (same steps,
 * warm start, iteration count and statuses; g = 0): each step's directions come from
 * eliminating every block's active local rows in closed form, which leaves the Schur
 * complement of the active global rows (3 x 3, plus one per active bus row) to factor,
 * instead of updating an n x n factor. The answer is then recomputed directly on the
 * final active set and checked against every row: MS_ALLOC_QP_INACCURATE when it
 * fails (S is formed from sums, like normal equations, and cannot resolve an active
 * set within ~1e-10 of dependence the way the dense method's orthogonal factor can).
 * Deterministic; no allocation. */
void ms_alloc_bqp_solve(const ms_alloc_bqp *qp, const ms_alloc_warm *warm, int max_iter,
                        const double *x_feasible, ms_alloc_qp_solution *sol);
/* The dense form of a block QP (g = 0, no stored factor). */
void ms_alloc_bqp_dense(const ms_alloc_bqp *bq, ms_alloc_qp *qp);

/* KKT residuals, each normalised to be scale-free (docs/allocation.md, "KKT check"):
 *   stationarity   |G x + g - A' lambda|_inf / max(1, |g|, |G x|, |A' lambda|)
 *   primal         max(|A_e x - b_e|, (b_i - A_i x)+) / max(1, |b|)
 *   dual           max (-lambda_i)+ / max(1, |lambda|)
 *   complementarity max |lambda_i (A_i x - b_i)| / (max(1, |lambda|) max(1, |b|)) */
typedef struct ms_alloc_kkt_residuals {
  double stationarity, primal, dual, complementarity;
} ms_alloc_kkt_residuals;

void ms_alloc_qp_kkt(const ms_alloc_qp *qp, const double *x, const double *lambda,
                     ms_alloc_kkt_residuals *out);

/* ms_alloc_solve with the QP solved by the general dense solver (ms_alloc_qp_solve on
 * ms_alloc_bqp_dense of the same problem): the reference the block solver is tested
 * against. Slower; same contract. */
ms_status ms_alloc_solve_reference(const ms_alloc *a, ms_alloc_state *s, const double tau[3],
                                   const ms_alloc_limits *lim, ms_alloc_result *res,
                                   ms_error *err);

/* Rebuilds the QP that ms_alloc_solve solved from the state BEFORE the call and checks
 * res's solution. MS_ERR_STATE when res is not a qp-method result. */
ms_status ms_alloc_kkt(const ms_alloc *a, const ms_alloc_state *before, const double tau[3],
                       const ms_alloc_limits *lim, const ms_alloc_result *res,
                       ms_alloc_kkt_residuals *out, ms_error *err);

#ifdef __cplusplus
}
#endif
#endif /* MS_MOB_DEVCTL_ALLOCATION_H */
