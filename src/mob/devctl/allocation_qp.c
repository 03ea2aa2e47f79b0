/* The allocator's dense QP solver: the dual active-set method of Goldfarb and Idnani
 * ("A numerically stable dual method for solving strictly convex quadratic programs",
 * Math. Programming 27:1-33, 1983), in its product form: J = L^-T Q with G = L L', so
 * that J J' = G^-1, and J' N = [R; 0] for the active normals N (R upper triangular).
 * Adding a row rotates J's trailing columns (Givens) onto one; dropping one restores R
 * to triangular form by Givens on its rows. Every iterate minimises the objective on
 * the active rows with non-negative multipliers (dual feasible); the method adds the
 * most violated row until none is violated. Sizes are compile-time maximums: all the
 * work arrays are on the stack. */
#include <math.h>
#include <string.h>

#include "mob/devctl/allocation.h"

#define V MS_ALLOC_MAX_VARS
#define FEAS_TOL 1e-12 /* a row is violated below -FEAS_TOL (scaled units) */
#define DEP_TOL 1e-22  /* |z|^2 below this: the row depends on the active ones */

typedef struct gi {
  int n, q, qe; /* variables, active rows, of which equalities */
  double J[V * V]; /* row-major, column k = J[i*V + k] */
  double R[V * V]; /* upper triangular, R[i*V + k] */
  double x[V];
  double d[V], z[V], r[V];
  double u[MS_ALLOC_MAX_ROWS]; /* multipliers by position in the active list */
  int act[MS_ALLOC_MAX_ROWS];  /* row index by position */
  /* Rows are sparse (a thruster's rows touch its one or two variables): the non-zero
   * columns of each row. */
  int nnz[MS_ALLOC_MAX_ROWS];
  unsigned char nzi[MS_ALLOC_MAX_ROWS][V];
} gi;

static void gi_sparsity(gi *w, const ms_alloc_qp *qp) {
  for (int r = 0; r < qp->m; r++) {
    const double *a = qp->A + (size_t)r * qp->n;
    int k = 0;
    for (int j = 0; j < qp->n; j++)
      if (a[j] != 0) w->nzi[r][k++] = (unsigned char)j;
    w->nnz[r] = k;
  }
}

static int is_diagonal(const ms_alloc_qp *qp) {
  for (int i = 0; i < qp->n; i++)
    for (int j = 0; j < qp->n; j++)
      if (i != j && qp->G[i * qp->n + j] != 0) return 0;
  return 1;
}

/* Cholesky G = L L' and J = L^-T (diagonal G: J = G^-1/2 at once); x = -G^-1 g.
 * 0 when G is not positive definite. */
static int gi_start(gi *w, const ms_alloc_qp *qp, int diagonal) {
  int n = qp->n;
  for (int i = 0; i < n; i++) memset(w->J + i * V, 0, sizeof(double) * (size_t)n);
  w->n = n, w->q = 0, w->qe = 0;
  if (diagonal) {
    for (int i = 0; i < n; i++) {
      double gii = qp->G[i * n + i];
      if (!(gii > 0) || !isfinite(gii)) return 0;
      w->J[i * V + i] = 1.0 / sqrt(gii);
      w->x[i] = -qp->g[i] / gii;
    }
    return 1;
  }
  double L[V * V];
  for (int i = 0; i < n; i++)
    for (int j = 0; j <= i; j++) {
      double s = qp->G[i * n + j];
      for (int k = 0; k < j; k++) s -= L[i * V + k] * L[j * V + k];
      if (i == j) {
        if (!(s > 0) || !isfinite(s)) return 0;
        L[i * V + i] = sqrt(s);
      } else {
        L[i * V + j] = s / L[j * V + j];
      }
    }
  /* J = L^-T: upper triangular; column k solves L' J_k = e_k. */
  for (int k = 0; k < n; k++)
    for (int i = k; i >= 0; i--) {
      double s = (i == k) ? 1.0 : 0.0;
      for (int j = i + 1; j <= k; j++) s -= L[j * V + i] * w->J[j * V + k];
      w->J[i * V + k] = s / L[i * V + i];
    }
  double t[V];
  for (int k = 0; k < n; k++) {
    double s = 0;
    for (int i = 0; i <= k; i++) s += w->J[i * V + k] * qp->g[i];
    t[k] = s;
  }
  for (int i = 0; i < n; i++) {
    double s = 0;
    for (int k = i; k < n; k++) s += w->J[i * V + k] * t[k];
    w->x[i] = -s;
  }
  return 1;
}

/* The state after the equalities from a stored factor: y = R^-T b, x = J1 y,
 * u = R^-1 y. */
static void gi_from_start(gi *w, const ms_alloc_qp *qp) {
  const ms_alloc_qp_start *st = qp->start;
  int n = qp->n, q = st->q;
  double y[3];
  for (int i = 0; i < n; i++) memcpy(w->J + i * V, st->J + i * V, sizeof(double) * (size_t)n);
  for (int i = 0; i < q; i++) memcpy(w->R + i * V, st->R + i * V, sizeof(double) * (size_t)q);
  for (int i = 0; i < q; i++) {
    double s = qp->b[i];
    for (int k = 0; k < i; k++) s -= st->R[k * V + i] * y[k];
    y[i] = s / st->R[i * V + i];
  }
  for (int i = q - 1; i >= 0; i--) {
    double s = y[i];
    for (int k = i + 1; k < q; k++) s -= st->R[i * V + k] * w->u[k];
    w->u[i] = s / st->R[i * V + i];
    w->act[i] = i;
  }
  for (int i = 0; i < n; i++) {
    double s = 0;
    for (int k = 0; k < q; k++) s += w->J[i * V + k] * y[k];
    w->x[i] = s;
  }
  w->n = n, w->q = q, w->qe = q;
}

/* For row p (coefficients a): d = J' a, z = J2 d2 (primal step), r = R^-1 d1 (dual
 * step); returns |z|^2 = z'a. */
static double gi_directions(gi *w, const double *a, int p) {
  int n = w->n, q = w->q, nz = w->nnz[p];
  const unsigned char *ix = w->nzi[p];
  for (int k = 0; k < n; k++) w->d[k] = 0;
  for (int e = 0; e < nz; e++) {
    int i = ix[e];
    double ai = a[i];
    const double *Ji = w->J + i * V;
    for (int k = 0; k < n; k++) w->d[k] += Ji[k] * ai;
  }
  double zz = 0;
  for (int k = q; k < n; k++) zz += w->d[k] * w->d[k];
  for (int i = 0; i < n; i++) {
    const double *Ji = w->J + i * V;
    double s = 0;
    for (int k = q; k < n; k++) s += Ji[k] * w->d[k];
    w->z[i] = s;
  }
  for (int i = q - 1; i >= 0; i--) {
    double s = w->d[i];
    for (int k = i + 1; k < q; k++) s -= w->R[i * V + k] * w->r[k];
    w->r[i] = s / w->R[i * V + i];
  }
  return zz;
}

/* Rotates (a, b) columns of J by the Givens pair (c, s). */
static void rot_cols(gi *w, int j0, int j1, double c, double s) {
  for (int i = 0; i < w->n; i++) {
    double a = w->J[i * V + j0], b = w->J[i * V + j1];
    w->J[i * V + j0] = c * a + s * b;
    w->J[i * V + j1] = -s * a + c * b;
  }
}

/* Appends row p (whose d = J'a is in w->d) to the active set with multiplier u. */
static void gi_add(gi *w, int p, double u) {
  int n = w->n, q = w->q;
  for (int j = n - 1; j > q; j--) {
    double a = w->d[j - 1], b = w->d[j];
    if (b == 0) continue;
    double h = sqrt(a * a + b * b), c = a / h, s = b / h;
    w->d[j - 1] = h, w->d[j] = 0;
    rot_cols(w, j - 1, j, c, s);
  }
  for (int i = 0; i <= q; i++) w->R[i * V + q] = w->d[i];
  w->act[q] = p, w->u[q] = u;
  w->q = q + 1;
}

/* Removes the active row at position k. */
static void gi_drop(gi *w, int k) {
  int q = w->q;
  for (int c = k; c < q - 1; c++) {
    for (int i = 0; i <= c + 1; i++) w->R[i * V + c] = w->R[i * V + c + 1];
    w->act[c] = w->act[c + 1], w->u[c] = w->u[c + 1];
  }
  for (int j = k; j < q - 1; j++) {
    double a = w->R[j * V + j], b = w->R[(j + 1) * V + j];
    if (b == 0) continue;
    double h = sqrt(a * a + b * b), c = a / h, s = b / h;
    for (int col = j; col < q - 1; col++) {
      double ra = w->R[j * V + col], rb = w->R[(j + 1) * V + col];
      w->R[j * V + col] = c * ra + s * rb;
      w->R[(j + 1) * V + col] = -s * ra + c * rb;
    }
    w->R[(j + 1) * V + j] = 0;
    rot_cols(w, j, j + 1, c, s);
  }
  w->q = q - 1;
}

static double row_dot_sp(const gi *w, const ms_alloc_qp *qp, int i, const double *x) {
  const double *a = qp->A + (size_t)i * qp->n;
  double s = 0;
  for (int e = 0; e < w->nnz[i]; e++) s += a[w->nzi[i][e]] * x[w->nzi[i][e]];
  return s;
}

static double row_dot(const ms_alloc_qp *qp, int i, const double *x) {
  const double *a = qp->A + (size_t)i * qp->n;
  double s = 0;
  for (int j = 0; j < qp->n; j++) s += a[j] * x[j];
  return s;
}

/* Makes row p active whatever its current slack (equalities, warm start): a full step
 * onto a'x = b, possibly with a negative multiplier. Returns 0 when p depends on the
 * active rows. */
static int gi_force(gi *w, const ms_alloc_qp *qp, int p) {
  const double *a = qp->A + (size_t)p * qp->n;
  double zz = gi_directions(w, a, p);
  if (!(zz > DEP_TOL)) return 0;
  double t = (qp->b[p] - row_dot_sp(w, qp, p, w->x)) / zz;
  for (int i = 0; i < w->n; i++) w->x[i] += t * w->z[i];
  for (int k = 0; k < w->q; k++) w->u[k] -= t * w->r[k];
  gi_add(w, p, t);
  return 1;
}

/* Sets the equalities active; 0 when they are inconsistent. */
static int gi_equalities(gi *w, const ms_alloc_qp *qp, int *iters) {
  for (int p = 0; p < qp->n_eq; p++) {
    ++*iters;
    if (!gi_force(w, qp, p)) {
      if (fabs(qp->b[p] - row_dot_sp(w, qp, p, w->x)) > FEAS_TOL) return 0;
    }
  }
  w->qe = w->q;
  return 1;
}

/* Sets the warm rows active, then releases those left with a negative multiplier one
 * at a time (most negative first), each time moving x to the minimiser on the smaller
 * manifold: with z, r the directions of the released row a_k after the drop,
 * G z = a_k - N r, so x - u_k z with multipliers u + u_k r keeps stationarity without
 * the u_k a_k term. Leaves a dual-feasible state for the main loop. */
static void gi_warm(gi *w, const ms_alloc_qp *qp, const ms_alloc_warm *warm, int *forced) {
  for (int k = 0; k < warm->n; k++) {
    int p = -1;
    for (int i = qp->n_eq; i < qp->m; i++)
      if (qp->id[i] == warm->id[k]) {
        p = i;
        break;
      }
    if (p < 0) continue; /* that row is gone (failed thruster, power now unlimited) */
    ++*forced;
    gi_force(w, qp, p);
  }
  for (;;) {
    int worst = -1;
    double um = 0;
    for (int k = w->qe; k < w->q; k++)
      if (w->u[k] < um) um = w->u[k], worst = k;
    if (worst < 0) return;
    int row = w->act[worst];
    gi_drop(w, worst);
    gi_directions(w, qp->A + (size_t)row * qp->n, row);
    for (int i = 0; i < w->n; i++) w->x[i] -= um * w->z[i];
    for (int k = 0; k < w->q; k++) w->u[k] += um * w->r[k];
    ++*forced;
  }
}

/* The point on the segment from xf (feasible) to x that is farthest along and still
 * satisfies every row. */
static void clip_to_feasible(const ms_alloc_qp *qp, const double *xf, double *x) {
  double t = 1.0, dx[V];
  for (int j = 0; j < qp->n; j++) dx[j] = x[j] - xf[j];
  for (int i = qp->n_eq; i < qp->m; i++) {
    double s0 = row_dot(qp, i, xf) - qp->b[i], ds = row_dot(qp, i, dx);
    if (ds < 0 && s0 + t * ds < 0) t = s0 > 0 ? s0 / -ds : 0;
  }
  for (int j = 0; j < qp->n; j++) x[j] = xf[j] + t * dx[j];
}

static void finish(const gi *w, const ms_alloc_qp *qp, ms_alloc_qp_solution *sol) {
  memcpy(sol->x, w->x, sizeof(double) * (size_t)qp->n);
  memset(sol->lambda, 0, sizeof(double) * (size_t)qp->m);
  sol->n_active = w->q;
  for (int k = 0; k < w->q; k++) {
    sol->active[k] = w->act[k];
    sol->lambda[w->act[k]] = w->u[k];
  }
}

void ms_alloc_qp_solve(const ms_alloc_qp *qp, const ms_alloc_warm *warm, int max_iter,
                       const double *x_feasible, ms_alloc_qp_solution *sol) {
  gi w;
  int iters = 0, updates = 0, diagonal = is_diagonal(qp);
  sol->iterations = 0;
  gi_sparsity(&w, qp);
  if (qp->start && qp->start->n == qp->n && qp->start->q == qp->n_eq) {
    gi_from_start(&w, qp);
  } else if (!gi_start(&w, qp, diagonal)) {
    sol->status = MS_ALLOC_QP_NOT_PD;
    sol->forced = 0;
    memset(sol->x, 0, sizeof sol->x);
    memset(sol->lambda, 0, sizeof sol->lambda);
    sol->n_active = 0;
    return;
  }
  if (w.q == 0 && !gi_equalities(&w, qp, &updates)) goto infeasible;
  if (warm && warm->n > 0) gi_warm(&w, qp, warm, &updates);
  for (;;) {
    /* Most violated inequality. */
    int p = -1;
    double worst = -FEAS_TOL;
    for (int i = qp->n_eq; i < qp->m; i++) {
      double s = row_dot_sp(&w, qp, i, w.x) - qp->b[i];
      if (s < worst) worst = s, p = i;
    }
    if (p < 0) {
      sol->status = MS_ALLOC_QP_OPTIMAL;
      break;
    }
    const double *a = qp->A + (size_t)p * qp->n;
    double up = 0;
    for (;;) {
      if (iters >= max_iter) goto max_iterations;
      ++iters;
      double zz = gi_directions(&w, a, p);
      /* Partial step: the first active inequality whose multiplier reaches zero. */
      int l = -1;
      double t1 = INFINITY;
      for (int k = w.qe; k < w.q; k++)
        if (w.r[k] > 0) {
          double t = w.u[k] / w.r[k];
          if (t < t1) t1 = t, l = k;
        }
      double slack = qp->b[p] - row_dot_sp(&w, qp, p, w.x);
      double t2 = zz > DEP_TOL ? slack / zz : INFINITY;
      if (t1 == INFINITY && t2 == INFINITY) goto infeasible;
      double t = t1 < t2 ? t1 : t2;
      if (t2 < INFINITY)
        for (int i = 0; i < w.n; i++) w.x[i] += t * w.z[i];
      for (int k = 0; k < w.q; k++) w.u[k] -= t * w.r[k];
      up += t;
      if (t2 <= t1) {
        gi_add(&w, p, up);
        break;
      }
      gi_drop(&w, l);
    }
  }
  sol->iterations = iters, sol->forced = updates;
  finish(&w, qp, sol);
  return;
max_iterations:
  sol->status = MS_ALLOC_QP_MAX_ITER;
  sol->iterations = iters, sol->forced = updates;
  finish(&w, qp, sol);
  if (x_feasible) clip_to_feasible(qp, x_feasible, sol->x);
  memset(sol->lambda, 0, sizeof(double) * (size_t)qp->m);
  sol->n_active = 0;
  return;
infeasible:
  sol->status = MS_ALLOC_QP_INFEASIBLE;
  sol->iterations = iters, sol->forced = updates;
  finish(&w, qp, sol);
}

int ms_alloc_qp_factor(const ms_alloc_qp *qp, ms_alloc_qp_start *st) {
  gi w;
  int forced = 0;
  if (qp->n_eq > 3 || qp->n > V) return 0;
  for (int j = 0; j < qp->n; j++)
    if (qp->g[j] != 0) return 0;
  gi_sparsity(&w, qp);
  if (!gi_start(&w, qp, is_diagonal(qp)) || !gi_equalities(&w, qp, &forced) || w.q != qp->n_eq)
    return 0;
  memset(st, 0, sizeof *st);
  st->n = qp->n, st->q = w.q;
  for (int i = 0; i < qp->n; i++) memcpy(st->J + i * V, w.J + i * V, sizeof(double) * (size_t)qp->n);
  for (int i = 0; i < w.q; i++) memcpy(st->R + i * V, w.R + i * V, sizeof(double) * (size_t)w.q);
  return 1;
}

static double absmax(const double *v, int n) {
  double m = 0;
  for (int i = 0; i < n; i++)
    if (fabs(v[i]) > m) m = fabs(v[i]);
  return m;
}

void ms_alloc_qp_kkt(const ms_alloc_qp *qp, const double *x, const double *lambda,
                     ms_alloc_kkt_residuals *out) {
  int n = qp->n, m = qp->m;
  double gx[V], atl[V], res[V];
  for (int i = 0; i < n; i++) {
    double s = 0;
    for (int j = 0; j < n; j++) s += qp->G[i * n + j] * x[j];
    gx[i] = s;
    atl[i] = 0;
  }
  for (int r = 0; r < m; r++)
    for (int j = 0; j < n; j++) atl[j] += qp->A[r * n + j] * lambda[r];
  for (int i = 0; i < n; i++) res[i] = gx[i] + qp->g[i] - atl[i];
  double sc = fmax(1.0, fmax(absmax(qp->g, n), fmax(absmax(gx, n), absmax(atl, n))));
  out->stationarity = absmax(res, n) / sc;
  double bs = fmax(1.0, absmax(qp->b, m)), ls = fmax(1.0, absmax(lambda, m));
  double pr = 0, du = 0, co = 0;
  for (int r = 0; r < m; r++) {
    double s = row_dot(qp, r, x) - qp->b[r];
    if (r < qp->n_eq) {
      pr = fmax(pr, fabs(s));
    } else {
      pr = fmax(pr, -s);
      du = fmax(du, -lambda[r]);
      co = fmax(co, fabs(lambda[r] * s));
    }
  }
  out->primal = pr / bs;
  out->dual = du / ls;
  out->complementarity = co / (ls * bs);
}
