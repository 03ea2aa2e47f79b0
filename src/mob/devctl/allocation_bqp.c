/* The allocator's QP solver on the block form (ms_alloc_bqp): the dual active-set
 * method of Goldfarb and Idnani (Math. Programming 27:1-33, 1983), as in
 * allocation_qp.c, with its two directions for a row a (primal z = H a, dual r = N* a)
 * taken from the KKT system of the active set instead of an n x n product-form factor:
 *
 *   G z + N r = a,   N' z = 0      (G diagonal, N the active normals).
 *
 * G is diagonal and every inequality but the bus rows touches one block of at most two
 * variables, so block i's active local rows C_i eliminate in closed form: with
 * W_i = G's block, M_i = C_i W_i^-1 C_i' and the weighted projector
 * P_i = W_i^-1 - W_i^-1 C_i' M_i^-1 C_i W_i^-1 (zero when C_i is square),
 *
 *   z_i = P_i (a_i - D_i' r_g),   S r_g = sum_i D_i P_i a_i,   S = sum_i D_i P_i D_i',
 *
 * for the active global rows D (force equalities and bus rows): S is 3 x 3 plus one
 * row per active bus row, rebuilt and Cholesky-factored whenever the active set
 * changes. The local multipliers follow per block: C_i' r_i = a_i - D_i' r_g - W_i z_i.
 * The solution on an active set (the warm start, the final answer) is the same
 * elimination with the right-hand sides b. */
#include <math.h>
#include <string.h>

#include "mob/devctl/allocation.h"

#define V MS_ALLOC_MAX_VARS
#define NB MS_ALLOC_MAX_BLOCKS
#define NG MS_ALLOC_MAX_GLOBAL
#define NR MS_ALLOC_MAX_ROWS
#define MAP_IDS 128 /* ids looked up through a table (the allocator's are < 72) */
#define FEAS_TOL 1e-12 /* as allocation_qp.c: violated below -FEAS_TOL (scaled units) */
#define DEP_TOL 1e-22  /* as allocation_qp.c: |z|^2 below this, the row is dependent */
/* ... or below this fraction of a'G^-1 a: S is factored from its sums (as normal
 * equations are), so a row closer than that to the active ones would leave S
 * indefinite to rounding. */
#define DEP_REL 1e-13
/* A new row's z'G z must also exceed this fraction of its a'G^-1 a: a row nearer than
 * that to the active ones is taken as dependent (S, built from sums, cannot resolve
 * it), so S's own test above rarely has to catch one. */
#define DEP_ZZ 1e-10
/* KKT residuals (scaled units) below which the answer is not refined. */
#define REFINE_TOL 1e-14
/* The final answer's check: rows met to this (scaled units, times max(1, |b|)). */
#define CHECK_TOL 1e-9

typedef struct blk {
  int k;         /* active local rows, 0..bn */
  int row[2];    /* their indices */
  int pz;        /* P = 0 (k = bn): no term in S, E unused */
  double p[3];   /* P: p00, p01, p11 */
  double wc[2];  /* k = 1 (two variables): W^-1 c */
  double cwc;    /* and c' W^-1 c */
  double ci[4];  /* k = bn: C^-1 (row-major bn x bn) */
  double E[2][NG]; /* P D' over the active global rows */
  double D[NG][2]; /* D_i: the active global rows' coefficients on the block (0 for a
                      one-variable block's second) */
} blk;

typedef struct bw {
  const ms_alloc_bqp *qp;
  double x[V], z[V];
  double u[NR], r[NR]; /* multipliers and dual step by row index (active rows) */
  int on[NR];          /* row is active */
  int q, act[NR];      /* active rows in the order they were added (equalities first) */
  int kg, ga[NG];      /* active global rows, the order of S */
  const double *gd[NG]; /* their coefficients (dense over the variables) */
  double gs[NG];        /* their a' G^-1 a: the scale of S's diagonal */
  blk b[NB];
  double S[NG * NG];   /* S, lower triangle (row-major, NG stride), kept up to date */
  double L[NG * NG];   /* its Cholesky factor */
  int16_t row_of[MAP_IDS]; /* inequality row of an id below MAP_IDS, -1 none */
} bw;

/* P, W^-1 c and C^-1 of block i from its active local rows. */
static void blk_update(bw *w, int i) {
  const ms_alloc_bqp *qp = w->qp;
  blk *B = &w->b[i];
  int n = qp->bn[i];
  double w0 = qp->w[qp->bv[i][0]], w1 = n == 2 ? qp->w[qp->bv[i][1]] : 1;
  B->pz = B->k == n;
  if (B->k == 0) {
    B->p[0] = 1 / w0, B->p[1] = 0, B->p[2] = n == 2 ? 1 / w1 : 0;
  } else if (B->k < n) {
    const double *c = qp->c[B->row[0]];
    B->wc[0] = c[0] / w0, B->wc[1] = c[1] / w1;
    B->cwc = c[0] * B->wc[0] + c[1] * B->wc[1];
    B->p[0] = 1 / w0 - B->wc[0] * B->wc[0] / B->cwc;
    B->p[1] = -B->wc[0] * B->wc[1] / B->cwc;
    B->p[2] = 1 / w1 - B->wc[1] * B->wc[1] / B->cwc;
  } else {
    B->p[0] = B->p[1] = B->p[2] = 0;
    if (n == 1) {
      B->ci[0] = 1 / qp->c[B->row[0]][0];
    } else {
      const double *c0 = qp->c[B->row[0]], *c1 = qp->c[B->row[1]];
      double det = c0[0] * c1[1] - c0[1] * c1[0];
      B->ci[0] = c1[1] / det, B->ci[1] = -c0[1] / det;
      B->ci[2] = -c1[0] / det, B->ci[3] = c0[0] / det;
    }
  }
}

/* Block i's E_i = P_i D_i' over the active global rows. */
static void blk_E(bw *w, int i) {
  blk *B = &w->b[i];
  if (B->pz) return;
  for (int g = 0; g < w->kg; g++) {
    double d0 = B->D[g][0], d1 = B->D[g][1];
    B->E[0][g] = B->p[0] * d0 + B->p[1] * d1;
    B->E[1][g] = B->p[1] * d0 + B->p[2] * d1;
  }
}

/* S += sign D_i E_i (block i's term of S). */
static void blk_S(bw *w, int i, double sign) {
  const blk *B = &w->b[i];
  if (B->pz) return;
  for (int g = 0; g < w->kg; g++) {
    double d0 = sign * B->D[g][0], d1 = sign * B->D[g][1];
    for (int h = 0; h <= g; h++) w->S[g * NG + h] += d0 * B->E[0][h] + d1 * B->E[1][h];
  }
}

/* Cholesky factor of S; 0 when S is not numerically positive definite: a pivot at or
 * below DEP_REL of its row's scale (S is updated by adding and removing block terms,
 * so a singular S is zero only to that rounding). */
static int schur_factor(bw *w) {
  int kg = w->kg;
  for (int g = 0; g < kg; g++)
    for (int h = 0; h <= g; h++) {
      double s = w->S[g * NG + h];
      for (int k = 0; k < h; k++) s -= w->L[g * NG + k] * w->L[h * NG + k];
      if (g == h) {
        if (!(s > DEP_REL * w->gs[g])) return 0;
        w->L[g * NG + g] = sqrt(s);
      } else {
        w->L[g * NG + h] = s / w->L[h * NG + h];
      }
    }
  return 1;
}

/* Block i's active local rows changed (apply after the change): its P, E and term of
 * S, taking the old term off first. */
static void blk_changed(bw *w, int i) {
  blk_S(w, i, -1);
  blk_update(w, i);
  blk_E(w, i);
  blk_S(w, i, 1);
}

/* A global row joins S at the end: E columns and S's last row. */
/* The global row joins the list of S's rows (S itself not updated). */
static int global_register(bw *w, int p) {
  const ms_alloc_bqp *qp = w->qp;
  int g = w->kg++;
  w->ga[g] = p;
  w->gd[g] = qp->gA[qp->gix[p]];
  w->gs[g] = 0;
  for (int e = 0; e < qp->gnz[qp->gix[p]]; e++) {
    int j = qp->gnzi[qp->gix[p]][e];
    w->gs[g] += w->gd[g][j] * w->gd[g][j] / qp->w[j];
  }
  for (int i = 0; i < qp->nb; i++) {
    w->b[i].D[g][0] = w->gd[g][qp->bv[i][0]];
    w->b[i].D[g][1] = qp->bn[i] == 2 ? w->gd[g][qp->bv[i][1]] : 0;
  }
  return g;
}

static void global_append(bw *w, int p) {
  const ms_alloc_bqp *qp = w->qp;
  int g = global_register(w, p);
  for (int h = 0; h <= g; h++) w->S[g * NG + h] = 0;
  for (int i = 0; i < qp->nb; i++) {
    blk *B = &w->b[i];
    if (B->pz) continue;
    double d0 = B->D[g][0], d1 = B->D[g][1];
    B->E[0][g] = B->p[0] * d0 + B->p[1] * d1;
    B->E[1][g] = B->p[1] * d0 + B->p[2] * d1;
    for (int h = 0; h <= g; h++) w->S[g * NG + h] += d0 * B->E[0][h] + d1 * B->E[1][h];
  }
}

/* The global row at position g leaves S. */
static void global_remove(bw *w, int g) {
  const ms_alloc_bqp *qp = w->qp;
  int kg = w->kg;
  for (int a = g; a < kg - 1; a++)
    w->ga[a] = w->ga[a + 1], w->gd[a] = w->gd[a + 1], w->gs[a] = w->gs[a + 1];
  /* Drop row and column g of the lower triangle. */
  for (int a = 0; a < kg; a++) {
    if (a == g) continue;
    int ra = a < g ? a : a - 1;
    for (int c = 0; c <= a; c++) {
      if (c == g) continue;
      int rc = c < g ? c : c - 1;
      w->S[ra * NG + rc] = w->S[a * NG + c];
    }
  }
  for (int i = 0; i < qp->nb; i++) {
    blk *B = &w->b[i];
    for (int a = g; a < kg - 1; a++) B->D[a][0] = B->D[a + 1][0], B->D[a][1] = B->D[a + 1][1];
    if (B->pz) continue;
    for (int a = g; a < kg - 1; a++) B->E[0][a] = B->E[0][a + 1], B->E[1][a] = B->E[1][a + 1];
  }
  w->kg = kg - 1;
}

static void schur_solve(const bw *w, double *y) {
  int kg = w->kg;
  for (int g = 0; g < kg; g++) {
    double s = y[g];
    for (int k = 0; k < g; k++) s -= w->L[g * NG + k] * y[k];
    y[g] = s / w->L[g * NG + g];
  }
  for (int g = kg - 1; g >= 0; g--) {
    double s = y[g];
    for (int k = g + 1; k < kg; k++) s -= w->L[k * NG + g] * y[k];
    y[g] = s / w->L[g * NG + g];
  }
}

/* Row p's coefficients on block i: a[0], a[1]; 0 when it does not touch the block. */
static int row_on_block(const ms_alloc_bqp *qp, int p, int i, double a[2]) {
  if (qp->blk[p] >= 0) {
    if (qp->blk[p] != i) return 0;
    a[0] = qp->c[p][0], a[1] = qp->c[p][1];
    return 1;
  }
  const double *d = qp->gA[qp->gix[p]];
  a[0] = d[qp->bv[i][0]], a[1] = qp->bn[i] == 2 ? d[qp->bv[i][1]] : 0;
  return a[0] != 0 || a[1] != 0;
}

/* Block i's local multipliers y from t = a_i - D_i' y_g (directions; W_i z_i is left
 * out: with one row of two, c'z = 0 removes it, and a square C has z_i = 0) or
 * t = W_i x_i - f_i - D_i' y_g (solve_kkt, square C); writes y by row into out. */
static void local_multipliers(const bw *w, int i, const double t[2], double *out) {
  const ms_alloc_bqp *qp = w->qp;
  const blk *B = &w->b[i];
  if (B->k == 0) return;
  if (B->k < qp->bn[i]) {
    /* c' W^-1 (t - W z) with c' z = 0: c' W^-1 t / c' W^-1 c. */
    out[B->row[0]] = (B->wc[0] * t[0] + B->wc[1] * t[1]) / B->cwc;
    return;
  }
  if (qp->bn[i] == 1) {
    out[B->row[0]] = B->ci[0] * t[0];
    return;
  }
  /* C' y = t: y = C^-T t. */
  out[B->row[0]] = B->ci[0] * t[0] + B->ci[2] * t[1];
  out[B->row[1]] = B->ci[1] * t[0] + B->ci[3] * t[1];
}

/* z = H a_p and r = N* a_p for row p; returns z'a_p, computed as z'G z (equal, since
 * G z = a_p - N r and N'z = 0): a sum of squares, which for a row that depends on the
 * active ones is rounding squared (as the dense method's |J2'a|^2), not rounding. */
static double directions(bw *w, int p, double *aa) {
  const ms_alloc_bqp *qp = w->qp;
  int kg = w->kg;
  double rg[NG], y[NB][2], ab[NB][2];
  int touch[NB];
  for (int g = 0; g < kg; g++) rg[g] = 0;
  *aa = 0;
  /* A local row touches its own block only. */
  int i0 = qp->blk[p] >= 0 ? qp->blk[p] : 0, i1 = qp->blk[p] >= 0 ? i0 + 1 : qp->nb;
  for (int i = 0; i < qp->nb; i++) touch[i] = 0;
  for (int i = i0; i < i1; i++) {
    double *a = ab[i];
    const blk *B = &w->b[i];
    touch[i] = row_on_block(qp, p, i, a);
    if (!touch[i]) continue;
    *aa += a[0] * a[0] / qp->w[qp->bv[i][0]] +
           (qp->bn[i] == 2 ? a[1] * a[1] / qp->w[qp->bv[i][1]] : 0);
    y[i][0] = B->p[0] * a[0] + B->p[1] * a[1];
    y[i][1] = B->p[1] * a[0] + B->p[2] * a[1];
    if (B->k == qp->bn[i]) continue;
    for (int g = 0; g < kg; g++) rg[g] += B->D[g][0] * y[i][0] + B->D[g][1] * y[i][1];
  }
  if (kg > 0) schur_solve(w, rg);
  double zz = 0;
  for (int i = 0; i < qp->nb; i++) {
    const blk *B = &w->b[i];
    int v0 = qp->bv[i][0], v1 = qp->bv[i][1], two = qp->bn[i] == 2;
    double zi[2] = {0, 0}, t[2] = {0, 0}, a[2] = {0, 0};
    if (touch[i]) {
      zi[0] = y[i][0], zi[1] = y[i][1];
      a[0] = ab[i][0], a[1] = ab[i][1];
      t[0] = a[0], t[1] = a[1];
    }
    if (B->k < qp->bn[i])
      for (int g = 0; g < kg; g++) zi[0] -= B->E[0][g] * rg[g], zi[1] -= B->E[1][g] * rg[g];
    w->z[v0] = zi[0];
    if (two) w->z[v1] = zi[1];
    zz += qp->w[v0] * zi[0] * zi[0] + (two ? qp->w[v1] * zi[1] * zi[1] : 0);
    if (B->k > 0) {
      for (int g = 0; g < kg; g++) t[0] -= B->D[g][0] * rg[g], t[1] -= B->D[g][1] * rg[g];
      local_multipliers(w, i, t, w->r);
    }
  }
  for (int g = 0; g < kg; g++) w->r[w->ga[g]] = rg[g];
  return zz;
}

/* Row p's directions; 1 when it is independent of the active rows. */
static int independent(bw *w, int p, double *zz) {
  double aa;
  *zz = directions(w, p, &aa);
  return w->q < w->qp->n && *zz > DEP_TOL && *zz > DEP_ZZ * aa;
}

/* The KKT system of the active set, G x - N lam = f (f NULL: 0), N'x = b (b by row):
 * x_i = P_i (f_i + D_i' lam_g) + q_i with q_i = W_i^-1 C_i' M_i^-1 b_i,
 * S lam_g = b_g - sum D_i (P_i f_i + q_i), then C_i' lam_i = W_i x_i - f_i - D_i' lam_g.
 * Writes x (every variable) and lam (active rows). */
static void solve_kkt(const bw *w, const double *f, const double *b, double *x, double *lam) {
  const ms_alloc_bqp *qp = w->qp;
  int kg = w->kg;
  double qv[NB][2], lg[NG];
  for (int g = 0; g < kg; g++) lg[g] = b[w->ga[g]];
  for (int i = 0; i < qp->nb; i++) {
    const blk *B = &w->b[i];
    int v0 = qp->bv[i][0], v1 = qp->bv[i][1], two = qp->bn[i] == 2;
    double f0 = f ? f[v0] : 0, f1 = f && two ? f[v1] : 0;
    qv[i][0] = B->p[0] * f0 + B->p[1] * f1;
    qv[i][1] = B->p[1] * f0 + B->p[2] * f1;
    if (B->k == 0) {
      /* q = 0 */
    } else if (B->k < qp->bn[i]) {
      double h = b[B->row[0]] / B->cwc;
      qv[i][0] += B->wc[0] * h, qv[i][1] += B->wc[1] * h;
    } else if (!two) {
      qv[i][0] = B->ci[0] * b[B->row[0]];
    } else {
      double b0 = b[B->row[0]], b1 = b[B->row[1]];
      qv[i][0] = B->ci[0] * b0 + B->ci[1] * b1;
      qv[i][1] = B->ci[2] * b0 + B->ci[3] * b1;
    }
    if (qv[i][0] == 0 && qv[i][1] == 0) continue;
    for (int g = 0; g < kg; g++) lg[g] -= B->D[g][0] * qv[i][0] + B->D[g][1] * qv[i][1];
  }
  if (kg > 0) schur_solve(w, lg);
  for (int i = 0; i < qp->nb; i++) {
    const blk *B = &w->b[i];
    int v0 = qp->bv[i][0], v1 = qp->bv[i][1], two = qp->bn[i] == 2;
    double xi[2] = {qv[i][0], qv[i][1]};
    if (B->k < qp->bn[i])
      for (int g = 0; g < kg; g++) xi[0] += B->E[0][g] * lg[g], xi[1] += B->E[1][g] * lg[g];
    x[v0] = xi[0];
    if (two) x[v1] = xi[1];
    if (B->k == 0) continue;
    double dl[2] = {0, 0};
    for (int g = 0; g < kg; g++) dl[0] += B->D[g][0] * lg[g], dl[1] += B->D[g][1] * lg[g];
    double f0 = f ? f[v0] : 0, f1 = f && two ? f[v1] : 0;
    if (B->k < qp->bn[i]) {
      /* k = 1 of 2: c' x = b gives lam = (b - c' W^-1 (f + D' lam_g)) / c' W^-1 c. */
      lam[B->row[0]] = (b[B->row[0]] - B->wc[0] * (f0 + dl[0]) - B->wc[1] * (f1 + dl[1])) / B->cwc;
    } else {
      double t[2] = {qp->w[v0] * xi[0] - f0 - dl[0], two ? qp->w[v1] * xi[1] - f1 - dl[1] : 0};
      local_multipliers(w, i, t, lam);
    }
  }
  for (int g = 0; g < kg; g++) lam[w->ga[g]] = lg[g];
}

static inline double row_dot(const ms_alloc_bqp *qp, int p, const double *x);

/* The minimiser on the active set and its multipliers (direct: x and u hold the
 * direct solve of this set already), with one step of iterative
 * refinement on the KKT residuals when they are above REFINE_TOL (S is factored from
 * sums, like normal equations: the step takes the answer from cond(S) eps to rounding
 * level). */
static void solve_active(bw *w, int direct) {
  const ms_alloc_bqp *qp = w->qp;
  double f[V], rb[NR], dx[V], dl[NR];
  memset(f, 0, sizeof f);
  memset(rb, 0, sizeof(double) * (size_t)qp->m);
  if (!direct) solve_kkt(w, NULL, qp->b, w->x, w->u); /* else x, u are that already */
  /* f = N lam - G x, rb = b - N'x on the active rows. */
  for (int j = 0; j < qp->n; j++) f[j] = -qp->w[j] * w->x[j];
  for (int k = 0; k < w->q; k++) {
    int p = w->act[k], i = qp->blk[p];
    double l = w->u[p];
    rb[p] = qp->b[p] - row_dot(qp, p, w->x);
    if (i >= 0) {
      f[qp->bv[i][0]] += qp->c[p][0] * l;
      if (qp->bn[i] == 2) f[qp->bv[i][1]] += qp->c[p][1] * l;
    } else {
      int g = qp->gix[p];
      for (int e = 0; e < qp->gnz[g]; e++) f[qp->gnzi[g][e]] += qp->gA[g][qp->gnzi[g][e]] * l;
    }
  }
  /* Residuals at rounding level already (the usual, well-conditioned case): done. */
  double r = 0;
  for (int j = 0; j < qp->n; j++) r = fabs(f[j]) > r ? fabs(f[j]) : r;
  for (int k = 0; k < w->q; k++) r = fabs(rb[w->act[k]]) > r ? fabs(rb[w->act[k]]) : r;
  if (r <= REFINE_TOL) return;
  solve_kkt(w, f, rb, dx, dl);
  for (int j = 0; j < qp->n; j++) w->x[j] += dx[j];
  for (int k = 0; k < w->q; k++) w->u[w->act[k]] += dl[w->act[k]];
}

static inline double row_dot(const ms_alloc_bqp *qp, int p, const double *x) {
  int i = qp->blk[p];
  if (i >= 0) /* a one-variable block repeats its variable with coefficient 0 */
    return qp->c[p][0] * x[qp->bv[i][0]] + qp->c[p][1] * x[qp->bv[i][1]];
  int g = qp->gix[p];
  double s = 0;
  for (int e = 0; e < qp->gnz[g]; e++) s += qp->gA[g][qp->gnzi[g][e]] * x[qp->gnzi[g][e]];
  return s;
}

static inline double max1(double v) { return v > 1 ? v : 1; }

/* Adds row p to the active set (multiplier u) and refactors; 0 when S then fails. */
static int add_row(bw *w, int p, double u) {
  const ms_alloc_bqp *qp = w->qp;
  w->on[p] = 1, w->u[p] = u;
  w->act[w->q++] = p;
  if (qp->blk[p] >= 0) {
    blk *B = &w->b[qp->blk[p]];
    B->row[B->k++] = p;
    blk_changed(w, qp->blk[p]);
  } else {
    global_append(w, p);
  }
  return schur_factor(w);
}

/* Removes the active row at position k of act, S updated but not refactored. */
static void drop_row_lazy(bw *w, int k) {
  const ms_alloc_bqp *qp = w->qp;
  int p = w->act[k];
  for (int j = k; j < w->q - 1; j++) w->act[j] = w->act[j + 1];
  w->q--;
  w->on[p] = 0, w->u[p] = 0;
  if (qp->blk[p] >= 0) {
    blk *B = &w->b[qp->blk[p]];
    if (B->row[0] == p) B->row[0] = B->row[1];
    B->k--;
    blk_changed(w, qp->blk[p]);
  } else {
    int g = 0;
    while (w->ga[g] != p) g++;
    global_remove(w, g);
  }
}

/* A subset of a positive definite set's S stays so. */
static void refactor(bw *w) { (void)schur_factor(w); }

/* Removes the active row at position k of act. */
static void drop_row(bw *w, int k) {
  drop_row_lazy(w, k);
  refactor(w);
}

static void clip_to_feasible(const ms_alloc_bqp *qp, const double *xf, double *x) {
  double t = 1.0, dx[V];
  for (int j = 0; j < qp->n; j++) dx[j] = x[j] - xf[j];
  for (int i = qp->n_eq; i < qp->m; i++) {
    double s0 = row_dot(qp, i, xf) - qp->b[i], ds = row_dot(qp, i, dx);
    if (ds < 0 && s0 + t * ds < 0) t = s0 > 0 ? s0 / -ds : 0;
  }
  for (int j = 0; j < qp->n; j++) x[j] = xf[j] + t * dx[j];
}

static void finish(const bw *w, ms_alloc_qp_solution *sol) {
  const ms_alloc_bqp *qp = w->qp;
  memcpy(sol->x, w->x, sizeof(double) * (size_t)qp->n);
  memset(sol->lambda, 0, sizeof(double) * (size_t)qp->m);
  sol->n_active = w->q;
  for (int k = 0; k < w->q; k++) {
    sol->active[k] = w->act[k];
    sol->lambda[w->act[k]] = w->u[w->act[k]];
  }
}

/* Row of warm id, or -1 when the row is gone (failed thruster, power unlimited). */
static int warm_row(const bw *w, int id) {
  const ms_alloc_bqp *qp = w->qp;
  if (id >= 0 && id < MAP_IDS) return w->row_of[id];
  for (int i = qp->n_eq; i < qp->m; i++)
    if (qp->id[i] == id) return i;
  return -1;
}

/* Whether local row p may join its block: not when the block is fixed already, nor
 * when it is (nearly) parallel to the block's one active row (z'G z of the second row
 * is sin^2 of their angle over the weight). */
static int local_fits(const bw *w, int p) {
  const ms_alloc_bqp *qp = w->qp;
  int b = qp->blk[p];
  if (w->b[b].k == qp->bn[b]) return 0;
  if (w->b[b].k == 1) {
    const double *c0 = qp->c[w->b[b].row[0]], *c1 = qp->c[p];
    double det = c0[0] * c1[1] - c0[1] * c1[0];
    if (!(det * det > DEP_REL)) return 0;
  }
  return 1;
}

/* Equalities, then the warm rows, one at a time (each checked against those before
 * it). Returns the number of equalities left out as dependent (in skipped). */
static int start_rows_one_by_one(bw *w, const ms_alloc_warm *warm, int *forced,
                                 int skipped[3]) {
  const ms_alloc_bqp *qp = w->qp;
  int ns = 0;
  /* A row that depends on those before it leaves S singular (its pivot is its z'G z). */
  for (int p = 0; p < qp->n_eq; p++) {
    ++*forced;
    if (add_row(w, p, 0)) continue;
    drop_row(w, w->q - 1);
    skipped[ns++] = p;
  }
  if (warm)
    for (int k = 0; k < warm->n; k++) {
      int p = warm_row(w, warm->id[k]);
      if (p < 0 || w->on[p]) continue;
      ++*forced;
      if (qp->blk[p] >= 0 && !local_fits(w, p)) continue;
      if (!add_row(w, p, 0)) drop_row(w, w->q - 1);
    }
  return ns;
}

/* The same set at once: every row into its block, S built and factored once. 0 when
 * that S is not positive definite (some row depends on the others: then one by one). */
static int start_rows_at_once(bw *w, const ms_alloc_warm *warm, int *forced) {
  const ms_alloc_bqp *qp = w->qp;
  for (int p = 0; p < qp->n_eq; p++) {
    ++*forced;
    w->on[p] = 1, w->act[w->q++] = p;
    global_register(w, p);
  }
  if (warm)
    for (int k = 0; k < warm->n; k++) {
      int p = warm_row(w, warm->id[k]);
      if (p < 0 || w->on[p]) continue;
      ++*forced;
      int b = qp->blk[p];
      if (b >= 0) {
        if (!local_fits(w, p)) continue;
        w->b[b].row[w->b[b].k++] = p;
      } else {
        global_register(w, p);
      }
      w->on[p] = 1, w->act[w->q++] = p;
    }
  /* S afresh with every block's final P. */
  for (int g = 0; g < w->kg; g++)
    for (int h = 0; h <= g; h++) w->S[g * NG + h] = 0;
  for (int i = 0; i < qp->nb; i++) {
    if (w->b[i].k > 0) blk_update(w, i);
    blk_E(w, i);
    blk_S(w, i, 1);
  }
  return schur_factor(w);
}

/* Equalities, then the warm rows, solved directly on that set; then the inequality
 * with the most negative multiplier released until none is (each time the minimiser
 * on the smaller set). Returns 0 when the equalities are inconsistent. */
static int start(bw *w, const ms_alloc_warm *warm, int *forced) {
  const ms_alloc_bqp *qp = w->qp;
  int skipped[3], ns = 0, forced0 = *forced;
  if (!start_rows_at_once(w, warm, forced)) {
    for (int k = 0; k < w->q; k++) w->on[w->act[k]] = 0;
    for (int i = 0; i < qp->nb; i++) w->b[i].k = 0, blk_update(w, i);
    w->q = 0, w->kg = 0, *forced = forced0;
    ns = start_rows_one_by_one(w, warm, forced, skipped);
  }
  int qe = 0;
  while (qe < w->q && w->act[qe] < qp->n_eq) qe++;
  solve_kkt(w, NULL, qp->b, w->x, w->u);
  for (int k = 0; k < ns; k++)
    if (fabs(qp->b[skipped[k]] - row_dot(qp, skipped[k], w->x)) > FEAS_TOL) return 0;
  /* Release the rows left with a negative multiplier (all of one round at once, the
   * last first so positions stay valid), then the minimiser of the smaller set, until
   * none is left: a dual-feasible start for the main loop. (One at a time, most
   * negative first, releases fewer rows but re-solves more often: 5 % more
   * instructions on the benchmark's sequence.) */
  for (;;) {
    int any = 0;
    for (int k = w->q - 1; k >= qe; k--)
      if (w->u[w->act[k]] < 0) drop_row_lazy(w, k), any = 1, ++*forced;
    if (!any) return 1;
    refactor(w);
    solve_kkt(w, NULL, qp->b, w->x, w->u);
  }
}

void ms_alloc_bqp_solve(const ms_alloc_bqp *qp, const ms_alloc_warm *warm, int max_iter,
                        const double *x_feasible, ms_alloc_qp_solution *sol) {
  bw w;
  int iters = 0, forced = 0;
  w.qp = qp;
  w.q = 0, w.kg = 0;
  memset(w.on, 0, sizeof(int) * (size_t)qp->m);
  if (warm && warm->n > 0) {
    memset(w.row_of, 0xff, sizeof w.row_of);
    for (int i = qp->m - 1; i >= qp->n_eq; i--) /* the first of equal ids wins */
      if (qp->id[i] >= 0 && qp->id[i] < MAP_IDS) w.row_of[qp->id[i]] = (int16_t)i;
  }
  for (int i = 0; i < qp->nb; i++) w.b[i].k = 0, blk_update(&w, i);
  for (int j = 0; j < qp->n; j++) {
    if (!(qp->w[j] > 0) || !isfinite(qp->w[j])) {
      sol->status = MS_ALLOC_QP_NOT_PD;
      sol->iterations = 0, sol->forced = 0;
      memset(sol->x, 0, sizeof sol->x);
      memset(sol->lambda, 0, sizeof sol->lambda);
      sol->n_active = 0;
      return;
    }
  }
  if (!start(&w, warm, &forced)) goto infeasible;
  int qe = 0;
  while (qe < w.q && w.act[qe] < qp->n_eq) qe++;
  /* exact: x was just recomputed on the active set with refinement (not moved by
   * steps since); direct: x, u are start's direct solve of the current set. */
  int exact = 0, direct = 1;
  for (;;) {
    if (qp->f_bound > 0) {
      /* Every iterate costs at most the optimum (the dual method only adds cost). */
      double f = 0;
      for (int j = 0; j < qp->n; j++) f += 0.5 * qp->w[j] * w.x[j] * w.x[j];
      if (f > qp->f_bound) goto infeasible;
    }
    int p = -1;
    double worst = -FEAS_TOL;
    for (int i = qp->n_eq; i < qp->m; i++) {
      if (w.on[i]) continue;
      double s = row_dot(qp, i, w.x) - qp->b[i];
      if (s < worst) worst = s, p = i;
    }
    if (p < 0) {
      sol->status = MS_ALLOC_QP_OPTIMAL;
      break;
    }
    double up = 0;
    for (;;) {
      if (iters >= max_iter) goto max_iterations;
      ++iters;
      double zz;
      int indep = independent(&w, p, &zz);
      if (!indep && !exact && up == 0) {
        /* A violated row that depends on the active ones: first make sure the
         * violation is not the steps' rounding (x recomputed on the active set). */
        solve_active(&w, direct);
        exact = 1, direct = 0;
        break;
      }
      int l = -1;
      double t1 = INFINITY;
      for (int k = qe; k < w.q; k++) {
        int row = w.act[k];
        if (w.r[row] > 0) {
          double t = w.u[row] / w.r[row];
          if (t < t1) t1 = t, l = k;
        }
      }
      double slack = qp->b[p] - row_dot(qp, p, w.x);
      double t2 = indep ? slack / zz : INFINITY;
      if (t1 == INFINITY && t2 == INFINITY) {
        /* A dependent row that no release can make room for. */
        goto infeasible;
      }
      double t = t1 < t2 ? t1 : t2;
      if (t2 < INFINITY)
        for (int j = 0; j < qp->n; j++) w.x[j] += t * w.z[j];
      for (int k = 0; k < w.q; k++) w.u[w.act[k]] -= t * w.r[w.act[k]];
      up += t;
      exact = 0, direct = 0;
      if (t2 <= t1) {
        if (!add_row(&w, p, up)) goto inaccurate; /* S lost definiteness to rounding */
        break;
      }
      drop_row(&w, l);
    }
  }
  if (!exact) solve_active(&w, direct);
  /* The answer recomputed on the final active set must meet every row (and keep its
   * multipliers' signs): otherwise that set was too near dependence for S. */
  for (int i = 0; i < qp->m; i++) {
    double s = row_dot(qp, i, w.x) - qp->b[i], tol = CHECK_TOL * max1(fabs(qp->b[i]));
    if (i < qp->n_eq ? fabs(s) > tol : s < -tol) goto inaccurate;
    if (i >= qp->n_eq && w.on[i] && w.u[i] < -CHECK_TOL * max1(fabs(w.u[i]))) goto inaccurate;
  }
  sol->iterations = iters, sol->forced = forced;
  finish(&w, sol);
  return;
inaccurate:
  sol->status = MS_ALLOC_QP_INACCURATE;
  sol->iterations = iters, sol->forced = forced;
  finish(&w, sol);
  return;
max_iterations:
  sol->status = MS_ALLOC_QP_MAX_ITER;
  sol->iterations = iters, sol->forced = forced;
  finish(&w, sol);
  if (x_feasible) clip_to_feasible(qp, x_feasible, sol->x);
  memset(sol->lambda, 0, sizeof(double) * (size_t)qp->m);
  sol->n_active = 0;
  return;
infeasible:
  sol->status = MS_ALLOC_QP_INFEASIBLE;
  sol->iterations = iters, sol->forced = forced;
  finish(&w, sol);
}

void ms_alloc_bqp_dense(const ms_alloc_bqp *bq, ms_alloc_qp *qp) {
  int n = bq->n;
  qp->n = n, qp->n_eq = bq->n_eq, qp->m = bq->m;
  qp->start = NULL;
  memset(qp->G, 0, sizeof(double) * (size_t)n * (size_t)n);
  for (int j = 0; j < n; j++) qp->G[j * n + j] = bq->w[j], qp->g[j] = 0;
  for (int p = 0; p < bq->m; p++) {
    double *row = qp->A + (size_t)p * (size_t)n;
    int i = bq->blk[p];
    if (i >= 0) {
      memset(row, 0, sizeof(double) * (size_t)n);
      row[bq->bv[i][0]] = bq->c[p][0];
      if (bq->bn[i] == 2) row[bq->bv[i][1]] = bq->c[p][1];
    } else {
      memcpy(row, bq->gA[bq->gix[p]], sizeof(double) * (size_t)n);
    }
    qp->b[p] = bq->b[p];
    qp->id[p] = bq->id[p];
  }
}
