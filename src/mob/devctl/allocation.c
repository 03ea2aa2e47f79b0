/* Thrust allocation: definitions, the per-step limits (rates, cones, power secants),
 * the three methods and the QP's construction. The solver is in allocation_qp.c; the
 * formulation and why each convexification is conservative are in docs/allocation.md. */
#include "mob/devctl/allocation.h"

#include <math.h>
#include <string.h>

#include "base/ms_math.h"

#define V MS_ALLOC_MAX_VARS
#define NT MS_ALLOC_MAX_THRUSTERS
#define AUX_WEIGHT 1e-4     /* weight of a magnitude variable, relative to its thruster */
#define ZERO_THRUST 1e-12   /* |u| below this (scaled) is zero thrust: direction free */
#define MIN_CONE 1e-9       /* narrower allowed arcs [rad] count as empty */
#define ROW_BUS (4 * NT)    /* row id of bus b: ROW_BUS + b */

/* ------------------------------------------------------------------------ names -- */

static const char *const kind_names[] = {
#define MS_X_(name, value, text) [value] = text,
    MS_ALLOC_KIND_LIST(MS_X_)
#undef MS_X_
};
static const char *const method_names[] = {
#define MS_X_(name, value, text) [value] = text,
    MS_ALLOC_METHOD_LIST(MS_X_)
#undef MS_X_
};
static const char *const qp_status_names[] = {
#define MS_X_(name, value, text) [value] = text,
    MS_ALLOC_QP_STATUS_LIST(MS_X_)
#undef MS_X_
};

const char *ms_alloc_kind_name(ms_alloc_kind k) {
  return (unsigned)k < MS_ALLOC_KIND_COUNT ? kind_names[k] : NULL;
}
const char *ms_alloc_method_name(ms_alloc_method m) {
  return (unsigned)m < MS_ALLOC_METHOD_COUNT ? method_names[m] : NULL;
}
const char *ms_alloc_qp_status_name(ms_alloc_qp_status s) {
  return (unsigned)s < MS_ALLOC_QP_STATUS_COUNT ? qp_status_names[s] : NULL;
}

ms_status ms_alloc_kind_parse(const char *s, ms_alloc_kind *out, ms_error *err) {
  for (int k = 0; s && k < MS_ALLOC_KIND_COUNT; k++)
    if (strcmp(s, kind_names[k]) == 0) return *out = (ms_alloc_kind)k, MS_OK;
  return ms_error_set(err, MS_ERR_SCHEMA,
                      "unknown thruster kind '%s' (expected azimuth, tunnel or fixed)",
                      s ? s : "(null)");
}

ms_status ms_alloc_method_parse(const char *s, ms_alloc_method *out, ms_error *err) {
  for (int k = 0; s && k < MS_ALLOC_METHOD_COUNT; k++)
    if (strcmp(s, method_names[k]) == 0) return *out = (ms_alloc_method)k, MS_OK;
  return ms_error_set(err, MS_ERR_SCHEMA,
                      "unknown allocation method '%s' (expected pseudo_inverse, extended or qp)",
                      s ? s : "(null)");
}

/* --------------------------------------------------------------------- defaults -- */

ms_alloc_thruster_def ms_alloc_thruster_def_default(void) {
  ms_alloc_thruster_def t;
  memset(&t, 0, sizeof t);
  t.kind = MS_ALLOC_AZIMUTH;
  t.t_max_pos = 1e6;
  t.t_max_neg = 0;
  t.rate_thrust = 1e5;
  t.rate_azimuth = 12 * MS_DEG;
  t.p_rated = 0;
  t.t_rated = 0;
  t.weight = 1;
  return t;
}

ms_alloc_def ms_alloc_def_default(void) {
  ms_alloc_def d;
  memset(&d, 0, sizeof d);
  d.n = 0;
  d.n_buses = 1;
  for (int i = 0; i < NT; i++) d.thrusters[i] = ms_alloc_thruster_def_default();
  d.method = MS_ALLOC_QP;
  d.slack_weight[0] = d.slack_weight[1] = d.slack_weight[2] = 1e4;
  d.polygon_sides = 16;
  d.max_iterations = 100;
  return d;
}

ms_alloc_def ms_alloc_def_mob_module(void) {
  /* Two azimuths at each pontoon end: x = +-135 m, y = +-84 m (inner) and +-99 m
   * (outer), inside pontoons spanning |y| = 78.5..104.5 m of the 209 m outer beam.
   * 2.0 MN bollard pull at 12.5 MW (0.16 kN/kW, DP azimuths 0.15-0.17 kN/kW). Buses:
   * each feeds one thruster at two diagonally opposite corners, so losing a bus (the
   * DP class 2/3 worst single failure, DNV-ST-0111) leaves one thruster per corner. */
  static const double xs[8] = {135, 135, 135, 135, -135, -135, -135, -135};
  static const double ys[8] = {-99, -84, 84, 99, -99, -84, 84, 99};
  static const int bus[8] = {0, 2, 3, 1, 1, 3, 2, 0};
  ms_alloc_def d = ms_alloc_def_default();
  d.n = 8;
  d.n_buses = 4;
  for (int i = 0; i < 8; i++) {
    ms_alloc_thruster_def *t = &d.thrusters[i];
    t->kind = MS_ALLOC_AZIMUTH;
    t->x = xs[i], t->y = ys[i];
    t->angle = 0;
    t->t_max_pos = 2.0e6;
    t->rate_thrust = 2.0e5;  /* 10 % of t_max per second */
    t->rate_azimuth = 0.21;  /* 12 deg/s */
    t->p_rated = 12.5e6;
    t->t_rated = 2.0e6;
    t->bus = bus[i];
    t->weight = 1;
    /* The neighbour on the same pontoon end is 15 m away athwartships: no thrust
     * within 15 deg of pointing away from it (its wash would hit it). Outer thrusters
     * (|y| = 99) have the neighbour inboard, inner ones outboard. */
    int outer = fabs(ys[i]) > 90, port = ys[i] < 0;
    double away = (outer == port) ? -MS_PI / 2 : MS_PI / 2;
    t->n_sectors = 1;
    t->sectors[0][0] = ms_wrap_pi(away - 15 * MS_DEG);
    t->sectors[0][1] = ms_wrap_pi(away + 15 * MS_DEG);
  }
  return d;
}

ms_alloc_limits ms_alloc_limits_default(void) {
  ms_alloc_limits l;
  memset(&l, 0, sizeof l);
  for (int i = 0; i < NT; i++) l.available[i] = 1;
  for (int b = 0; b < MS_ALLOC_MAX_BUSES; b++) l.p_available[b] = INFINITY;
  l.dt = 0.5;
  return l;
}

/* ---------------------------------------------------------------------- compile -- */

static int pos_or_inf(double v) { return v > 0 && !isnan(v); }

static ms_status check_thruster(const ms_alloc_def *d, int i, ms_error *err) {
  const ms_alloc_thruster_def *t = &d->thrusters[i];
#define BAD(...) ms_error_set(err, MS_ERR_SCHEMA, "allocation: thruster " __VA_ARGS__)
  if ((unsigned)t->kind >= MS_ALLOC_KIND_COUNT)
    return BAD("%d: unknown kind %d", i, (int)t->kind);
  if (!isfinite(t->x) || !isfinite(t->y) || !isfinite(t->angle))
    return BAD("%d: position and angle must be finite (x %g, y %g, angle %g)", i, t->x, t->y,
               t->angle);
  if (!(t->t_max_pos > 0) || !isfinite(t->t_max_pos))
    return BAD("%d: t_max_pos must be > 0 and finite (got %g N)", i, t->t_max_pos);
  if (!(t->t_max_neg >= 0) || !isfinite(t->t_max_neg))
    return BAD("%d: t_max_neg must be >= 0 and finite (got %g N)", i, t->t_max_neg);
  if (!pos_or_inf(t->rate_thrust))
    return BAD("%d: rate_thrust must be > 0 or infinite (got %g N/s)", i, t->rate_thrust);
  if (!pos_or_inf(t->rate_azimuth))
    return BAD("%d: rate_azimuth must be > 0 or infinite (got %g rad/s)", i, t->rate_azimuth);
  if (t->n_sectors < 0 || t->n_sectors > MS_ALLOC_MAX_SECTORS)
    return BAD("%d: n_sectors must be 0..%d (got %d)", i, MS_ALLOC_MAX_SECTORS, t->n_sectors);
  if (t->n_sectors > 0 && t->kind != MS_ALLOC_AZIMUTH)
    return BAD("%d: forbidden sectors apply to azimuth thrusters only", i);
  for (int k = 0; k < t->n_sectors; k++)
    if (!isfinite(t->sectors[k][0]) || !isfinite(t->sectors[k][1]))
      return BAD("%d: sector %d must have finite angles", i, k);
  if (!(t->p_rated >= 0) || !isfinite(t->p_rated))
    return BAD("%d: p_rated must be >= 0 and finite (got %g W)", i, t->p_rated);
  if (!(t->t_rated >= 0) || !isfinite(t->t_rated))
    return BAD("%d: t_rated must be >= 0 and finite (got %g N)", i, t->t_rated);
  if (t->bus < 0 || t->bus >= d->n_buses)
    return BAD("%d: bus %d out of range 0..%d", i, t->bus, d->n_buses - 1);
  if (!(t->weight > 0) || !isfinite(t->weight))
    return BAD("%d: weight must be > 0 and finite (got %g)", i, t->weight);
#undef BAD
  return MS_OK;
}

static void compile_starts(ms_alloc *a);

ms_status ms_alloc_compile(const ms_alloc_def *def, ms_alloc *a, ms_error *err) {
  if (!def || !a) return ms_error_set(err, MS_ERR_ARG, "allocation: NULL definition or output");
  if (def->n < 1 || def->n > NT)
    return ms_error_set(err, MS_ERR_SCHEMA, "allocation: n must be 1..%d thrusters (got %d)", NT,
                        def->n);
  if (def->n_buses < 1 || def->n_buses > MS_ALLOC_MAX_BUSES)
    return ms_error_set(err, MS_ERR_SCHEMA, "allocation: n_buses must be 1..%d (got %d)",
                        MS_ALLOC_MAX_BUSES, def->n_buses);
  if ((unsigned)def->method >= MS_ALLOC_METHOD_COUNT)
    return ms_error_set(err, MS_ERR_SCHEMA, "allocation: unknown method %d", (int)def->method);
  for (int k = 0; k < 3; k++)
    if (!(def->slack_weight[k] > 0) || !isfinite(def->slack_weight[k]))
      return ms_error_set(err, MS_ERR_SCHEMA,
                          "allocation: slack_weight[%d] must be > 0 and finite (got %g)", k,
                          def->slack_weight[k]);
  if (def->polygon_sides < 4 || def->polygon_sides > MS_ALLOC_MAX_POLYGON)
    return ms_error_set(err, MS_ERR_SCHEMA, "allocation: polygon_sides must be 4..%d (got %d)",
                        MS_ALLOC_MAX_POLYGON, def->polygon_sides);
  if (def->max_iterations < 1)
    return ms_error_set(err, MS_ERR_SCHEMA, "allocation: max_iterations must be >= 1 (got %d)",
                        def->max_iterations);
  for (int i = 0; i < def->n; i++) {
    ms_status st = check_thruster(def, i, err);
    if (st) return st;
  }
  memset(a, 0, sizeof *a);
  a->def = *def;
  a->t_scale = 0, a->l_scale = 1;
  for (int i = 0; i < def->n; i++) {
    const ms_alloc_thruster_def *t = &def->thrusters[i];
    a->t_scale = fmax(a->t_scale, t->t_max_pos);
    a->l_scale = fmax(a->l_scale, fmax(fabs(t->x), fabs(t->y)));
  }
  for (int i = 0; i < def->n; i++) {
    const ms_alloc_thruster_def *t = &def->thrusters[i];
    double tr = t->t_rated > 0 ? t->t_rated : t->t_max_pos;
    /* P = k |T|^(3/2): momentum theory's ideal power T^(3/2)/sqrt(2 rho A), with the
     * efficiency folded into k by the rated point. */
    a->k_power[i] = t->p_rated / (tr * sqrt(tr));
    double r = a->t_scale / t->t_max_pos;
    a->w_scaled[i] = t->weight * r * r;
    a->cos_a[i] = cos(t->angle), a->sin_a[i] = sin(t->angle);
    for (int k = 0; k < t->n_sectors; k++)
      a->sector_w[i][k] = ms_wrap_2pi(t->sectors[k][1] - t->sectors[k][0]);
    a->n_vars_full += t->kind == MS_ALLOC_AZIMUTH ? 2 : 1;
  }
  a->h_max = MS_PI / def->polygon_sides;
  compile_starts(a);
  ms_error_clear(err);
  return MS_OK;
}

void ms_alloc_state_init(const ms_alloc *a, ms_alloc_state *s, const double *azimuth0) {
  memset(s, 0, sizeof *s);
  for (int i = 0; i < a->def.n; i++) {
    const ms_alloc_thruster_def *t = &a->def.thrusters[i];
    double ang = (azimuth0 && t->kind == MS_ALLOC_AZIMUTH) ? azimuth0[i] : t->angle;
    s->azimuth[i] = ms_wrap_pi(ang);
  }
}

/* ------------------------------------------------------------ per-step limits -- */

typedef struct th_plan {
  int avail;      /* available this step */
  int use;        /* has variables (available and, for an azimuth, a non-empty cone) */
  int var, aux;   /* first variable; magnitude variable or -1 */
  double th1, th2;   /* azimuth cone [th1, th2] (absolute) [rad] */
  double nc[2], h;   /* cone centre direction, half-width [rad] */
  double ch, sh;     /* cos h, sin h */
  double lo, hi;     /* azimuth: magnitude [L, U]; else signed thrust interval [N] */
  double pa, pb;     /* power secant P <= pa + pb m on the magnitude range [W], [W/N] */
  int sign;          /* tunnel/fixed: +1 lo >= 0, -1 hi <= 0, 0 straddles zero */
} th_plan;

typedef struct plan {
  th_plan t[NT];
  int n_vars;
  int bus_limited[MS_ALLOC_MAX_BUSES]; /* finite power and a row in the QP */
  unsigned relaxed;                    /* bit i: thruster i's ramp-down lifted */
  double p_bus[MS_ALLOC_MAX_BUSES];    /* available power [W] */
} plan;

/* Allowed arc of an azimuth within reach r of a0, minus its sectors, as a cone of
 * half-width <= h_max; *lo, *hi relative to a0. 0 when nothing is allowed. */
static int azimuth_cone(const ms_alloc_thruster_def *t, const double *sector_w, double a0,
                        double r, double h_max, double *lo, double *hi) {
  double pl[1 + 3 * MS_ALLOC_MAX_SECTORS * 2][2];
  int np = 1;
  r = fmin(r, MS_PI);
  pl[0][0] = -r, pl[0][1] = r;
  for (int k = 0; k < t->n_sectors; k++) {
    double f = ms_wrap_pi(t->sectors[k][0] - a0);
    double w = sector_w[k];
    if (!(w > 0)) continue;
    for (int c = -1; c <= 1; c++) {
      double s0 = f + c * MS_TWO_PI, s1 = s0 + w; /* open forbidden interval (s0, s1) */
      /* Every piece lies in [-r, r]: a shift that misses it leaves them all. */
      if (s1 <= -r || s0 >= r) continue;
      int m = 0;
      double out[sizeof pl / sizeof pl[0]][2];
      for (int j = 0; j < np; j++) {
        double p0 = pl[j][0], p1 = pl[j][1];
        if (s1 <= p0 || s0 >= p1) {
          out[m][0] = p0, out[m][1] = p1, m++;
          continue;
        }
        if (s0 > p0) out[m][0] = p0, out[m][1] = s0, m++;
        if (s1 < p1) out[m][0] = s1, out[m][1] = p1, m++;
      }
      np = m;
      memcpy(pl, out, sizeof(double) * 2 * (size_t)m);
    }
  }
  int best = -1;
  double bd = INFINITY;
  for (int j = 0; j < np; j++) {
    if (pl[j][1] - pl[j][0] < MIN_CONE) continue;
    double dist = pl[j][0] > 0 ? pl[j][0] : (pl[j][1] < 0 ? -pl[j][1] : 0);
    if (dist < bd) bd = dist, best = j;
  }
  if (best < 0) return 0;
  double p0 = pl[best][0], p1 = pl[best][1];
  if (p0 <= 0 && p1 >= 0) {
    *lo = fmax(p0, -h_max), *hi = fmin(p1, h_max);
  } else if (p0 > 0) {
    *lo = p0, *hi = fmin(p1, p0 + 2 * h_max);
  } else {
    *lo = fmax(p0, p1 - 2 * h_max), *hi = p1;
  }
  return *hi - *lo >= MIN_CONE;
}

/* P <= pa + pb m for m in [m1, m2]: the secant of k m^(3/2), written without
 * cancellation: pb = k (m1 + sqrt(m1 m2) + m2)/(sqrt m1 + sqrt m2),
 * pa = -k m1 m2/(sqrt m1 + sqrt m2). */
static void secant(double k, double m1, double m2, double *pa, double *pb) {
  double r1 = sqrt(fmax(m1, 0)), r2 = sqrt(fmax(m2, 0)), rs = r1 + r2;
  if (!(rs > 0) || k == 0) {
    *pa = 0, *pb = 0;
    return;
  }
  *pb = k * (m1 + r1 * r2 + m2) / rs;
  *pa = -k * m1 * m2 / rs;
}

/* Cone, magnitude range and secant of azimuth i (lower = allow the lower rate bound). */
static void plan_azimuth(const ms_alloc *a, const ms_alloc_state *s, const ms_alloc_limits *l,
                         int i, int lower, th_plan *p) {
  const ms_alloc_thruster_def *t = &a->def.thrusters[i];
  double a0 = s->azimuth[i], m0 = s->thrust[i], dm = t->rate_thrust * l->dt;
  double U = fmin(t->t_max_pos, m0 + dm), L = lower ? m0 - dm : 0;
  if (!(L > 0)) L = 0;
  double lo, hi;
  p->use = azimuth_cone(t, a->sector_w[i], a0, t->rate_azimuth * l->dt, a->h_max, &lo, &hi);
  /* L / U clearly below 1 - x^2/2 <= cos x, x the cone's wider side: acos(L / U)
   * (decreasing, accurate to an ulp) exceeds x and narrows nothing; not computed. */
  if (p->use && L > 0 && !(L / U < (1 - 0.5 * fmax(-lo, hi) * fmax(-lo, hi)) * (1 - 1e-12))) {
    /* Keep L <= U cos h, so that L along the centre is inside the magnitude facet. */
    double hl = acos(fmin(L / U, 1.0));
    double nlo = fmax(lo, -hl), nhi = fmin(hi, hl);
    if (nhi - nlo >= MIN_CONE) lo = nlo, hi = nhi;
    else L = 0;
  }
  if (!p->use) L = 0, U = 0, lo = hi = 0;
  p->th1 = a0 + lo, p->th2 = a0 + hi;
  p->h = 0.5 * (hi - lo);
  /* The state's memo holds cos and sin of the last half-width and of the last angle
   * (the cone's centre whenever the cone is not clipped): the same values, computed
   * once. Zero is never taken from it (sin(-0) is -0). */
  if (p->h != 0 && p->h == s->h_memo[i]) p->ch = s->h_cs[i][0], p->sh = s->h_cs[i][1];
  else p->ch = cos(p->h), p->sh = sin(p->h);
  double c = a0 + 0.5 * (lo + hi);
  if (c != 0 && c == s->az_memo[i]) p->nc[0] = s->az_cs[i][0], p->nc[1] = s->az_cs[i][1];
  else p->nc[0] = cos(c), p->nc[1] = sin(c);
  p->lo = L, p->hi = U;
  secant(a->k_power[i], L, U, &p->pa, &p->pb);
}

static void plan_line(const ms_alloc *a, const ms_alloc_state *s, const ms_alloc_limits *l,
                      int i, int lower, th_plan *p) {
  const ms_alloc_thruster_def *t = &a->def.thrusters[i];
  double t0 = s->thrust[i], dt = t->rate_thrust * l->dt;
  double lo = fmax(-t->t_max_neg, t0 - dt), hi = fmin(t->t_max_pos, t0 + dt);
  if (!lower) lo = fmin(lo, 0), hi = fmax(hi, 0);
  p->use = 1;
  p->lo = lo, p->hi = hi;
  if (lo >= 0) {
    p->sign = 1;
    secant(a->k_power[i], lo, hi, &p->pa, &p->pb);
  } else if (hi <= 0) {
    p->sign = -1;
    secant(a->k_power[i], -hi, -lo, &p->pa, &p->pb);
  } else {
    p->sign = 0;
    secant(a->k_power[i], 0, fmax(-lo, hi), &p->pa, &p->pb);
  }
}

static void plan_thruster(const ms_alloc *a, const ms_alloc_state *s, const ms_alloc_limits *l,
                          int i, int lower, th_plan *p) {
  memset(p, 0, sizeof *p);
  p->aux = -1;
  p->avail = l->available[i] != 0;
  if (!p->avail) return;
  if (a->def.thrusters[i].kind == MS_ALLOC_AZIMUTH) plan_azimuth(a, s, l, i, lower, p);
  else plan_line(a, s, l, i, lower, p);
}

/* The smallest linearised power of thruster i's step range [W]. */
static double min_linear_power(const ms_alloc *a, int i, const th_plan *p) {
  if (!p->use || a->k_power[i] == 0) return 0;
  if (a->def.thrusters[i].kind == MS_ALLOC_AZIMUTH) return p->pa + p->pb * p->lo / p->ch;
  if (p->sign > 0) return p->pa + p->pb * p->lo;
  if (p->sign < 0) return p->pa - p->pb * p->hi;
  return 0;
}

static void plan_build(const ms_alloc *a, const ms_alloc_state *s, const ms_alloc_limits *l,
                       plan *pl) {
  const ms_alloc_def *d = &a->def;
  pl->relaxed = 0;
  for (int i = 0; i < d->n; i++) plan_thruster(a, s, l, i, 1, &pl->t[i]);
  for (int b = 0; b < d->n_buses; b++) {
    pl->bus_limited[b] = 0;
    pl->p_bus[b] = l->p_available[b];
    if (!isfinite(l->p_available[b])) continue;
    double need = 0;
    int draws = 0;
    for (int i = 0; i < d->n; i++)
      if (d->thrusters[i].bus == b && pl->t[i].use && a->k_power[i] > 0)
        need += min_linear_power(a, i, &pl->t[i]), draws = 1;
    pl->bus_limited[b] = draws;
    /* The bus cannot feed even the slowest ramp-down: power wins over the rate
     * limit towards zero for its thrusters. */
    if (need > l->p_available[b])
      for (int i = 0; i < d->n; i++)
        if (d->thrusters[i].bus == b) {
          plan_thruster(a, s, l, i, 0, &pl->t[i]);
          pl->relaxed |= 1u << i;
        }
  }
  int nv = 0;
  for (int i = 0; i < d->n; i++) {
    th_plan *p = &pl->t[i];
    if (!p->use) continue;
    p->var = nv;
    nv += d->thrusters[i].kind == MS_ALLOC_AZIMUTH ? 2 : 1;
  }
  /* Magnitude variables for tunnels straddling zero on a power-limited bus. */
  for (int i = 0; i < d->n; i++) {
    th_plan *p = &pl->t[i];
    if (p->use && d->thrusters[i].kind != MS_ALLOC_AZIMUTH && p->sign == 0 &&
        pl->bus_limited[d->thrusters[i].bus] && a->k_power[i] > 0)
      p->aux = nv++;
  }
  pl->n_vars = nv;
}

/* ------------------------------------------------------------------ QP build -- */

/* Scaled force columns of variable(s) of thruster i: col[k][r] for its 1 or 2 vars. */
static int force_columns(const ms_alloc *a, int i, double col[2][3]) {
  const ms_alloc_thruster_def *t = &a->def.thrusters[i];
  double lr = a->l_scale;
  if (t->kind == MS_ALLOC_AZIMUTH) {
    col[0][0] = 1, col[0][1] = 0, col[0][2] = -t->y / lr;
    col[1][0] = 0, col[1][1] = 1, col[1][2] = t->x / lr;
    return 2;
  }
  double c = a->cos_a[i], s = a->sin_a[i];
  col[0][0] = c, col[0][1] = s, col[0][2] = (t->x * s - t->y * c) / lr;
  return 1;
}

static void scaled_tau(const ms_alloc *a, const double tau[3], double ts[3]) {
  ts[0] = tau[0] / a->t_scale, ts[1] = tau[1] / a->t_scale;
  ts[2] = tau[2] / (a->t_scale * a->l_scale);
}

/* Normalises row (coefficients c, c'x >= b) to unit norm: the factor 1/|c|, 0 for a
 * row with no coefficients (dropped). The sum runs over ascending variables. */
static double row_scale(const double *c, int nc) {
  double nn = 0;
  for (int j = 0; j < nc; j++) nn += c[j] * c[j];
  return nn > 0 ? 1.0 / sqrt(nn) : 0;
}

/* Appends a local row on block k (coefficients c on its variables); unit: (c0, c1)
 * is a unit vector already (cos, sin of one angle), to rounding. */
static void add_local_scaled(ms_alloc_bqp *q, int k, double c0, double c1, double b, int id,
                             int unit) {
  double c[2] = {c0, c1};
  double r = unit ? 1.0 : row_scale(c, q->bn[k]);
  if (r == 0) return;
  int m = q->m++;
  q->blk[m] = (int8_t)k, q->gix[m] = -1;
  q->c[m][0] = c0 * r, q->c[m][1] = q->bn[k] == 2 ? c1 * r : 0;
  q->b[m] = b * r;
  q->id[m] = (int16_t)id;
}

static void add_local(ms_alloc_bqp *q, int k, double c0, double c1, double b, int id) {
  add_local_scaled(q, k, c0, c1, b, id, 0);
}

/* Appends a global row (dense coefficients row over the n variables). */
static void add_global(ms_alloc_bqp *q, const double *row, double b, int id) {
  int n = q->n;
  double r = row_scale(row, n);
  if (r == 0) return;
  int m = q->m++, g = q->ng++, nz = 0;
  q->blk[m] = -1, q->gix[m] = (int8_t)g;
  for (int j = 0; j < n; j++) {
    q->gA[g][j] = row[j] * r;
    if (row[j] != 0) q->gnzi[g][nz++] = (unsigned char)j;
  }
  q->gnz[g] = nz;
  q->b[m] = b * r;
  q->id[m] = (int16_t)id;
}

/* The same for a row with non-zeros only at idx (ascending), of values val (each may
 * still be zero): the same row, norm and lists (the zeros left out add nothing to the
 * norm's sum, which runs over ascending variables as row_scale's). */
static void add_global_sparse(ms_alloc_bqp *q, const int *idx, const double *val, int nnz,
                              double b, int id) {
  double nn = 0;
  for (int e = 0; e < nnz; e++) nn += val[e] * val[e];
  double r = nn > 0 ? 1.0 / sqrt(nn) : 0;
  if (r == 0) return;
  int m = q->m++, g = q->ng++, nz = 0;
  q->blk[m] = -1, q->gix[m] = (int8_t)g;
  memset(q->gA[g], 0, sizeof(double) * (size_t)q->n);
  for (int e = 0; e < nnz; e++) {
    q->gA[g][idx[e]] = val[e] * r;
    if (val[e] != 0) q->gnzi[g][nz++] = (unsigned char)idx[e];
  }
  q->gnz[g] = nz;
  q->b[m] = b * r;
  q->id[m] = (int16_t)id;
}

static int add_block(ms_alloc_bqp *q, int v0, int v1) {
  int k = q->nb++;
  q->bn[k] = v1 >= 0 ? 2 : 1;
  q->bv[k][0] = v0, q->bv[k][1] = v1 >= 0 ? v1 : v0;
  return k;
}

/* Builds the phase-1 (exact: B u = tau) or phase-2 (slack: B u - s = tau, with the
 * force errors s as three more variables) QP in block form; G is diagonal. Returns 0
 * in phase 1 when a force row has no thruster but a non-zero demand. */
static int qp_build_blocks(const ms_alloc *a, const plan *pl, const double tau[3], int phase,
                           ms_alloc_bqp *qp) {
  const ms_alloc_def *d = &a->def;
  int nu = pl->n_vars, n = nu + (phase == 2 ? 3 : 0);
  double Bs[3][V], ts[3];
  int tb[NT], any[3] = {0, 0, 0};
  for (int r = 0; r < 3; r++) memset(Bs[r], 0, sizeof(double) * (size_t)n);
  scaled_tau(a, tau, ts);
  qp->n = n, qp->m = 0, qp->n_eq = 0, qp->nb = 0, qp->ng = 0;
  qp->f_bound = 0;
  for (int i = 0; i < d->n; i++) {
    const th_plan *p = &pl->t[i];
    tb[i] = -1;
    if (!p->use) continue;
    double col[2][3];
    int nc = force_columns(a, i, col);
    for (int k = 0; k < nc; k++) {
      for (int r = 0; r < 3; r++) Bs[r][p->var + k] = col[k][r], any[r] |= col[k][r] != 0;
      qp->w[p->var + k] = a->w_scaled[i];
    }
    if (p->aux >= 0) qp->w[p->aux] = AUX_WEIGHT * a->w_scaled[i];
    tb[i] = add_block(qp, p->var, nc == 2 ? p->var + 1 : p->aux);
  }
  if (phase == 2)
    for (int r = 0; r < 3; r++) {
      Bs[r][nu + r] = -1, any[r] = 1;
      qp->w[nu + r] = d->slack_weight[r];
      add_block(qp, nu + r, -1);
    }
  for (int r = 0; r < 3; r++) {
    if (!any[r] && ts[r] != 0) return 0;
    add_global(qp, Bs[r], ts[r], -1);
  }
  qp->n_eq = qp->m;
  double S = a->t_scale;
  /* Per-thruster rows; ids 4 i + 0..3. */
  for (int i = 0; i < d->n; i++) {
    const th_plan *p = &pl->t[i];
    if (!p->use) continue;
    int k = tb[i];
    if (d->thrusters[i].kind == MS_ALLOC_AZIMUTH) {
      /* angle >= th1: cross(d1, T) >= 0; angle <= th2: cross(T, d2) >= 0. */
      /* The edge directions th1,2 = centre -+ h by the angle-sum formulas. */
      double cc = p->nc[0], sc = p->nc[1];
      double s1 = sc * p->ch - cc * p->sh, c1 = cc * p->ch + sc * p->sh;
      double s2 = sc * p->ch + cc * p->sh, c2 = cc * p->ch - sc * p->sh;
      add_local_scaled(qp, k, -s1, c1, 0, 4 * i + 0, 1);
      add_local_scaled(qp, k, s2, -c2, 0, 4 * i + 1, 1);
      /* Magnitude facet: the chord of the cone's arc at radius U. */
      add_local_scaled(qp, k, -p->nc[0], -p->nc[1], -p->hi * p->ch / S, 4 * i + 2, 1);
      if (p->lo > 0) add_local_scaled(qp, k, p->nc[0], p->nc[1], p->lo / S, 4 * i + 3, 1);
    } else {
      add_local(qp, k, 1, 0, p->lo / S, 4 * i + 0);
      add_local(qp, k, -1, 0, -p->hi / S, 4 * i + 1);
      if (p->aux >= 0) {
        add_local(qp, k, -1, 1, 0, 4 * i + 2);
        add_local(qp, k, 1, 1, 0, 4 * i + 3);
      }
    }
  }
  /* Bus rows: sum pa + pb l(T) <= P, as -sum pb l(T) >= sum pa - P (in W/S). */
  for (int b = 0; b < d->n_buses; b++) {
    if (!pl->bus_limited[b]) continue;
    /* Its non-zeros, ascending: the thrusters' own variables, then the magnitude
     * variables (numbered after every thruster's). */
    int idx[V], nnz = 0, naux = 0, aux_i[NT];
    double val[V], rhs = 0;
    for (int i = 0; i < d->n; i++) {
      const th_plan *p = &pl->t[i];
      if (d->thrusters[i].bus != b || !p->use || a->k_power[i] == 0) continue;
      int v = p->var;
      rhs += p->pa;
      if (d->thrusters[i].kind == MS_ALLOC_AZIMUTH) {
        double f = p->pb / p->ch;
        idx[nnz] = v, val[nnz++] = 0.0 - f * p->nc[0];
        idx[nnz] = v + 1, val[nnz++] = 0.0 - f * p->nc[1];
      } else if (p->aux >= 0) {
        aux_i[naux++] = i;
      } else {
        idx[nnz] = v, val[nnz++] = 0.0 - p->sign * p->pb;
      }
    }
    for (int k = 0; k < naux; k++) idx[nnz] = pl->t[aux_i[k]].aux, val[nnz++] = 0.0 - pl->t[aux_i[k]].pb;
    /* Coefficients in W per scaled unit. */
    for (int e = 0; e < nnz; e++) val[e] *= S;
    add_global_sparse(qp, idx, val, nnz, rhs - pl->p_bus[b], ROW_BUS + b);
  }
  return 1;
}

/* The same QP in dense form (the reference solver, the KKT check). */
static int qp_build(const ms_alloc *a, const plan *pl, const double tau[3], int phase,
                    ms_alloc_qp *qp) {
  ms_alloc_bqp bq;
  if (!qp_build_blocks(a, pl, tau, phase, &bq)) return 0;
  ms_alloc_bqp_dense(&bq, qp);
  return 1;
}

/* The solver factors of the two phases with every thruster in use (equality rows
 * only, tau = 0). */
static void compile_starts(ms_alloc *a) {
  plan pl;
  ms_alloc_qp qp;
  const double zero[3] = {0, 0, 0};
  memset(&pl, 0, sizeof pl);
  int nv = 0;
  for (int i = 0; i < a->def.n; i++) {
    pl.t[i].use = pl.t[i].avail = 1, pl.t[i].aux = -1, pl.t[i].var = nv;
    nv += a->def.thrusters[i].kind == MS_ALLOC_AZIMUTH ? 2 : 1;
  }
  pl.n_vars = nv;
  for (int ph = 1; ph <= 2; ph++) {
    qp_build(a, &pl, zero, ph, &qp);
    qp.m = qp.n_eq;
    a->start_ok[ph - 1] = ms_alloc_qp_factor(&qp, &a->start[ph - 1]);
  }
}

/* A point satisfying every row: each thruster at the smallest magnitude of its step
 * range (the bus check in plan_build made that affordable); in phase 2 the force
 * errors that point leaves. */
static void feasible_point(const ms_alloc *a, const plan *pl, const double tau[3], double *x) {
  const ms_alloc_def *d = &a->def;
  double err[3], ts[3];
  scaled_tau(a, tau, ts);
  for (int k = 0; k < 3; k++) err[k] = -ts[k];
  for (int j = 0; j < pl->n_vars; j++) x[j] = 0;
  for (int i = 0; i < d->n; i++) {
    const th_plan *p = &pl->t[i];
    if (!p->use) continue;
    double col[2][3], u[2];
    int nc = force_columns(a, i, col);
    if (d->thrusters[i].kind == MS_ALLOC_AZIMUTH) {
      u[0] = p->lo * p->nc[0] / a->t_scale, u[1] = p->lo * p->nc[1] / a->t_scale;
    } else {
      double t = p->sign > 0 ? p->lo : (p->sign < 0 ? p->hi : 0);
      u[0] = t / a->t_scale;
      if (p->aux >= 0) x[p->aux] = fabs(u[0]);
    }
    for (int k = 0; k < nc; k++) {
      x[p->var + k] = u[k];
      for (int r = 0; r < 3; r++) err[r] += col[k][r] * u[k];
    }
  }
  for (int r = 0; r < 3; r++) x[pl->n_vars + r] = err[r];
}

/* ------------------------------------------------------- pseudo-inverse core -- */

/* u = W^-1 B' (B W^-1 B' + delta I)^-1 tau_s over nc columns (scaled units); delta =
 * 1e-13 trace keeps a rank-deficient layout finite and changes nothing measurable on a
 * regular one. */
static void wpinv(int nc, double cols[][3], const double *w, const double ts[3], double *u) {
  double m[9] = {0}, inv[9], y[3];
  for (int k = 0; k < nc; k++)
    for (int r = 0; r < 3; r++)
      for (int c = 0; c < 3; c++) m[r * 3 + c] += cols[k][r] * cols[k][c] / w[k];
  double tr = m[0] + m[4] + m[8], delta = 1e-13 * tr;
  m[0] += delta, m[4] += delta, m[8] += delta;
  if (!(tr > 0) || !ms_mat3_inv(m, inv)) {
    for (int k = 0; k < nc; k++) u[k] = 0;
    return;
  }
  ms_mat3_vec(inv, ts, y);
  for (int k = 0; k < nc; k++)
    u[k] = (cols[k][0] * y[0] + cols[k][1] * y[1] + cols[k][2] * y[2]) / w[k];
}

/* The extended (Tx, Ty per azimuth) unconstrained answer over the available
 * thrusters: vec[i] = (Tx, Ty) [N] for an azimuth, (T, 0) otherwise. */
static void extended_answer(const ms_alloc *a, const plan *pl, const double tau[3],
                            double vec[NT][2]) {
  double cols[V][3], w[V] = {0}, u[V], ts[3];
  int owner[V], nc = 0;
  scaled_tau(a, tau, ts);
  for (int i = 0; i < a->def.n; i++) {
    vec[i][0] = vec[i][1] = 0;
    if (!pl->t[i].avail) continue;
    double col[2][3];
    int k = force_columns(a, i, col);
    for (int j = 0; j < k; j++) {
      memcpy(cols[nc], col[j], sizeof col[j]);
      w[nc] = a->w_scaled[i], owner[nc] = i;
      nc++;
    }
  }
  wpinv(nc, cols, w, ts, u);
  for (int c = 0; c < nc; c++) {
    int i = owner[c], second = c > 0 && owner[c - 1] == i;
    vec[i][second] = u[c] * a->t_scale;
  }
}

/* -------------------------------------------------------------- commands -- */

typedef struct cmd {
  double thrust[NT]; /* [N] */
  double angle[NT];  /* [rad] */
  int free_turn[NT]; /* zero thrust: the azimuth may turn towards target */
  double target[NT]; /* [rad] */
} cmd;

/* Moves angle phi out of thruster t's forbidden sectors, to the nearer edge. */
static double leave_sectors(const ms_alloc_thruster_def *t, double phi) {
  for (int pass = 0; pass <= t->n_sectors; pass++) {
    int moved = 0;
    for (int k = 0; k < t->n_sectors; k++) {
      double w = ms_wrap_2pi(t->sectors[k][1] - t->sectors[k][0]);
      double rel = ms_wrap_2pi(phi - t->sectors[k][0]);
      if (w > 0 && rel > 0 && rel < w) {
        phi = rel < 0.5 * w ? t->sectors[k][0] : t->sectors[k][1];
        moved = 1;
      }
    }
    if (!moved) break;
  }
  return ms_wrap_pi(phi);
}

/* Limits each bus to its available power by moving its thrusters from their step
 * range's smallest magnitude towards the wanted command by the largest fraction
 * (bisection on the true power k |T|^1.5) that fits. */
static void limit_bus_power(const ms_alloc *a, const plan *pl, const ms_alloc_limits *l,
                            cmd *c) {
  const ms_alloc_def *d = &a->def;
  for (int b = 0; b < d->n_buses; b++) {
    if (!isfinite(l->p_available[b])) continue;
    double lo_t[NT], p_full = 0;
    for (int i = 0; i < d->n; i++) {
      lo_t[i] = 0;
      const th_plan *p = &pl->t[i];
      if (d->thrusters[i].bus != b || !p->use) continue;
      if (d->thrusters[i].kind == MS_ALLOC_AZIMUTH) lo_t[i] = p->lo;
      else lo_t[i] = p->sign > 0 ? p->lo : (p->sign < 0 ? p->hi : 0);
      p_full += a->k_power[i] * fabs(c->thrust[i]) * sqrt(fabs(c->thrust[i]));
    }
    if (p_full <= l->p_available[b]) continue;
    double f0 = 0, f1 = 1;
    for (int it = 0; it < 60; it++) {
      double f = 0.5 * (f0 + f1), pw = 0;
      for (int i = 0; i < d->n; i++)
        if (d->thrusters[i].bus == b && pl->t[i].use)
        {
          double m = fabs(lo_t[i] + f * (c->thrust[i] - lo_t[i]));
          pw += a->k_power[i] * m * sqrt(m);
        }
      if (pw <= l->p_available[b]) f0 = f;
      else f1 = f;
    }
    for (int i = 0; i < d->n; i++)
      if (d->thrusters[i].bus == b && pl->t[i].use)
        c->thrust[i] = lo_t[i] + f0 * (c->thrust[i] - lo_t[i]);
  }
}

/* Saturation of a wanted command (vec as in extended_answer) into the step's limits:
 * tunnel/fixed thrust clamped to its interval; an azimuth's direction clamped into its
 * cone (the magnitude then the wanted vector's projection on the chosen direction)
 * and the magnitude into [L, U]; a wanted direction more than 90 deg outside the cone
 * gives the smallest magnitude and, at zero, a free turn towards it. */
static void saturate(const ms_alloc *a, const plan *pl, const ms_alloc_state *s,
                     double vec[NT][2], cmd *c) {
  const ms_alloc_def *d = &a->def;
  for (int i = 0; i < d->n; i++) {
    const th_plan *p = &pl->t[i];
    const ms_alloc_thruster_def *t = &d->thrusters[i];
    c->free_turn[i] = 0;
    c->angle[i] = t->kind == MS_ALLOC_AZIMUTH ? s->azimuth[i] : t->angle;
    c->thrust[i] = 0;
    if (!p->avail) continue;
    if (t->kind != MS_ALLOC_AZIMUTH) {
      c->thrust[i] = ms_clamp(vec[i][0], p->lo, p->hi);
      continue;
    }
    double m = hypot(vec[i][0], vec[i][1]);
    double phi = m > 0 ? atan2(vec[i][1], vec[i][0]) : s->azimuth[i];
    if (!p->use) {
      c->free_turn[i] = m > 0, c->target[i] = phi;
      continue;
    }
    double rel = ms_wrap_pi(phi - s->azimuth[i]);
    double r1 = p->th1 - s->azimuth[i], r2 = p->th2 - s->azimuth[i];
    double e = rel < r1 ? r1 : (rel > r2 ? r2 : rel);
    double proj = m * cos(rel - e);
    if (proj <= 0 && p->lo == 0) {
      c->free_turn[i] = m > 0, c->target[i] = phi;
      continue;
    }
    c->angle[i] = ms_wrap_pi(s->azimuth[i] + e);
    c->thrust[i] = ms_clamp(proj, p->lo, p->hi);
  }
}

/* --------------------------------------------------------------------- solve -- */

static ms_status check_inputs(const ms_alloc *a, const ms_alloc_state *s, const double tau[3],
                              const ms_alloc_limits *l, ms_error *err) {
  if (!a || !s || !tau || !l) return ms_error_set(err, MS_ERR_ARG, "allocation: NULL argument");
  for (int k = 0; k < 3; k++)
    if (!isfinite(tau[k]))
      return ms_error_set(err, MS_ERR_NONFINITE, "allocation: tau[%d] is not finite (%g)", k,
                          tau[k]);
  if (!(l->dt > 0) || !isfinite(l->dt))
    return ms_error_set(err, MS_ERR_ARG, "allocation: dt must be > 0 and finite (got %g s)", l->dt);
  for (int b = 0; b < a->def.n_buses; b++)
    if (!(l->p_available[b] >= 0))
      return ms_error_set(err, MS_ERR_ARG,
                          "allocation: p_available[%d] must be >= 0 or INFINITY (got %g W)", b,
                          l->p_available[b]);
  return MS_OK;
}

/* Result and new state from commands c. */
static void emit(const ms_alloc *a, ms_alloc_state *s, const plan *pl, const double tau[3],
                 const ms_alloc_limits *l, cmd *c, ms_alloc_result *res) {
  const ms_alloc_def *d = &a->def;
  memset(res->bus_power, 0, sizeof res->bus_power);
  for (int k = 0; k < 3; k++) res->tau_achieved[k] = 0;
  for (int i = 0; i < d->n; i++) {
    const ms_alloc_thruster_def *t = &d->thrusters[i];
    if (t->kind == MS_ALLOC_AZIMUTH && c->free_turn[i] && c->thrust[i] == 0) {
      double goal = leave_sectors(t, c->target[i]);
      double step = t->rate_azimuth * l->dt;
      double dlt = ms_clamp(ms_wrap_pi(goal - s->azimuth[i]), -step, step);
      c->angle[i] = ms_wrap_pi(s->azimuth[i] + dlt);
    }
    if (!pl->t[i].avail) c->thrust[i] = 0;
    double T = c->thrust[i], ang = c->angle[i], ca = cos(ang), sa = sin(ang);
    double X = T * ca, Y = T * sa;
    s->az_memo[i] = ang, s->az_cs[i][0] = ca, s->az_cs[i][1] = sa;
    res->thrust[i] = T, res->azimuth[i] = ang;
    res->tau_achieved[0] += X, res->tau_achieved[1] += Y;
    res->tau_achieved[2] += t->x * Y - t->y * X;
    res->power[i] = a->k_power[i] * fabs(T) * sqrt(fabs(T));
    res->bus_power[t->bus] += res->power[i];
    s->thrust[i] = T, s->azimuth[i] = ang;
  }
  for (int k = 0; k < 3; k++) res->slack[k] = res->tau_achieved[k] - tau[k];
  s->calls++;
}

/* Thruster commands from the QP's scaled variables. */
static void qp_commands(const ms_alloc *a, const plan *pl, const ms_alloc_state *s,
                        const double tau[3], const double *x, cmd *c) {
  const ms_alloc_def *d = &a->def;
  double vec[NT][2];
  int have_vec = 0;
  for (int i = 0; i < d->n; i++) {
    const th_plan *p = &pl->t[i];
    const ms_alloc_thruster_def *t = &d->thrusters[i];
    c->free_turn[i] = 0, c->thrust[i] = 0;
    c->angle[i] = t->kind == MS_ALLOC_AZIMUTH ? s->azimuth[i] : t->angle;
    if (!p->avail) continue;
    if (t->kind != MS_ALLOC_AZIMUTH) {
      c->thrust[i] = ms_clamp(x[p->var] * a->t_scale, p->lo, p->hi);
      continue;
    }
    double ux = p->use ? x[p->var] : 0, uy = p->use ? x[p->var + 1] : 0;
    double mag = hypot(ux, uy);
    if (mag > ZERO_THRUST) {
      /* Into the cone: the rows hold to the solver's tolerance in force, which for a
       * small thrust is a wide tolerance in angle. */
      double rel = ms_wrap_pi(atan2(uy, ux) - s->azimuth[i]);
      rel = ms_clamp(rel, p->th1 - s->azimuth[i], p->th2 - s->azimuth[i]);
      c->thrust[i] = ms_clamp(mag * a->t_scale, p->lo, p->hi);
      c->angle[i] = ms_wrap_pi(s->azimuth[i] + rel);
      continue;
    }
    /* Zero thrust: the direction is free; turn towards the unconstrained answer. */
    if (!have_vec) extended_answer(a, pl, tau, vec), have_vec = 1;
    if (vec[i][0] != 0 || vec[i][1] != 0)
      c->free_turn[i] = 1, c->target[i] = atan2(vec[i][1], vec[i][0]);
  }
}

/* Every thruster has its variables and none a magnitude variable: the layout the
 * stored factors were made for. */
static int full_layout(const ms_alloc *a, const plan *pl) {
  if (!a->start_ok[0] || !a->start_ok[1]) return 0;
  for (int i = 0; i < a->def.n; i++)
    if (!pl->t[i].use || pl->t[i].aux >= 0) return 0;
  return 1;
}

/* The largest 1/2 u'Wu any point within the step's thrust ranges can have. */
static double cost_bound(const ms_alloc *a, const plan *pl) {
  double j = 0;
  for (int i = 0; i < a->def.n; i++) {
    const th_plan *p = &pl->t[i];
    if (!p->use) continue;
    double m = (a->def.thrusters[i].kind == MS_ALLOC_AZIMUTH ? p->hi : fmax(-p->lo, p->hi)) /
               a->t_scale;
    j += 0.5 * a->w_scaled[i] * (p->aux >= 0 ? 1 + AUX_WEIGHT : 1) * m * m;
  }
  return j;
}

static double objective(const ms_alloc_bqp *qp, const double *x) {
  double j = 0;
  for (int i = 0; i < qp->n; i++) j += 0.5 * qp->w[i] * x[i] * x[i];
  return j;
}

/* Whether the phase-2 optimum proves phase 1 infeasible. Any exact answer u1 costs at
 * most J = cost_bound. (i) (u1, s = 0) is a phase-2 point, so a phase-2 optimum above J
 * proves it. (ii) Weak duality of phase 1 (min 1/2 u'Wu, A u >= b, rows with b): with
 * the phase-2 multipliers (lambda, mu >= 0), stationarity in u gives
 * B'lambda + A'mu = W u2, so the phase-1 dual along t (lambda, mu) is
 * t l - t^2 u2'W u2 / 2 with l = lambda'b; its maximum l^2 / (2 u2'W u2) (l > 0) is a
 * lower bound on any exact answer's cost: above J, none exists. */
static int exact_infeasible(const ms_alloc *a, const plan *pl, const ms_alloc_bqp *qp,
                            const ms_alloc_qp_solution *sol) {
  double jmax = cost_bound(a, pl) * (1 + 1e-9);
  if (objective(qp, sol->x) > jmax) return 1;
  double l = 0, c = 0;
  for (int i = 0; i < qp->m; i++) l += sol->lambda[i] * qp->b[i];
  for (int j = 0; j < pl->n_vars; j++) c += qp->w[j] * sol->x[j] * sol->x[j];
  if (!(l > 0)) return 0;
  return c == 0 || l * l / (2 * c) > jmax;
}

static void save_warm(const ms_alloc_bqp *qp, const ms_alloc_qp_solution *sol,
                      ms_alloc_warm *w) {
  w->n = 0;
  for (int k = 0; k < sol->n_active; k++)
    if (sol->active[k] >= qp->n_eq) w->id[w->n++] = qp->id[sol->active[k]];
}

/* The dense solver on the block QP's dense form, from the stored factor when the
 * layout is the full one. */
static void dense_solve(const ms_alloc *a, int full, int phase, const ms_alloc_bqp *bq,
                        const ms_alloc_warm *warm, const double *xf,
                        ms_alloc_qp_solution *sol) {
  ms_alloc_qp qp; /* 30 kB on the stack: the reference and the rare fallback */
  ms_alloc_bqp_dense(bq, &qp);
  qp.start = full ? &a->start[phase - 1] : NULL;
  ms_alloc_qp_solve(&qp, warm, a->def.max_iterations, xf, sol);
}

/* One phase's QP: the block solver (falling back to the dense one on the rare answer
 * it cannot vouch for), or (reference) the dense solver alone. */
static void phase_solve(const ms_alloc *a, const plan *pl, int reference, int full, int phase,
                        const ms_alloc_bqp *bq, const ms_alloc_warm *warm, const double *xf,
                        ms_alloc_qp_solution *sol) {
  if (!reference) {
    ms_alloc_bqp_solve(bq, warm, a->def.max_iterations, xf, sol);
    /* The rare answer the block solver cannot vouch for, an iteration budget spent
     * (the dense method may prove infeasibility sooner) or phase 2 (always feasible:
     * the slack) found infeasible: the dense solver. */
    ms_alloc_qp_status st = sol->status;
    if (st == MS_ALLOC_QP_OPTIMAL || (st == MS_ALLOC_QP_INFEASIBLE && phase == 1)) return;
    int iters = sol->iterations, forced = sol->forced;
    dense_solve(a, full_layout(a, pl), phase, bq, warm, xf, sol);
    sol->iterations += iters, sol->forced += forced;
    return;
  }
  dense_solve(a, full, phase, bq, warm, xf, sol);
}

/* Phase 1 (exact) first, phase 2 (slack) when it is infeasible. After a saturated
 * call phase 2 goes first: if its optimum costs more than any exact answer could
 * (cost_bound: an exact answer u1 would make (u1, s = 0) a phase-2 point of cost
 * <= the bound), phase 1 is infeasible and is skipped. */
static ms_alloc_qp_status solve_qp(const ms_alloc *a, ms_alloc_state *s, const plan *pl,
                                   const double tau[3], int reference, ms_alloc_result *res,
                                   cmd *c) {
  ms_alloc_bqp qp1, qp2;
  ms_alloc_qp_solution sol1, sol2;
  /* Read before a solve sets them: a phase whose QP was not built is not optimal. */
  sol1.status = sol2.status = MS_ALLOC_QP_OPTIMAL;
  sol1.n_active = sol2.n_active = 0;
  sol1.iterations = sol2.iterations = sol1.forced = sol2.forced = 0;
  double xf[V] = {0};
  int iters = 0, forced = 0, have2 = 0, use = 0;
  res->phase = 0;
  if (pl->n_vars == 0) {
    qp_commands(a, pl, s, tau, xf, c);
    res->n_vars = res->n_rows = 0;
    s->last_phase = 0;
    return MS_ALLOC_QP_OPTIMAL;
  }
  int full = reference && full_layout(a, pl), have_xf = 0;
  /* Phase 2 starts from the last saturated answer's active set when there is one
   * (saturated stretches come back with much the same active thrust limits), else
   * from the last answer's. */
  const ms_alloc_warm *warm2 = s->warm_sat.n > 0 ? &s->warm_sat : &s->warm;
  if (s->last_phase == 2) {
    qp_build_blocks(a, pl, tau, 2, &qp2);
    feasible_point(a, pl, tau, xf), have_xf = 1; /* phase 1 has no use for it */
    phase_solve(a, pl, reference, full, 2, &qp2, warm2, xf, &sol2);
    iters += sol2.iterations, forced += sol2.forced, have2 = 1;
    if (sol2.status == MS_ALLOC_QP_OPTIMAL) {
      if (exact_infeasible(a, pl, &qp2, &sol2)) use = 2;
      else save_warm(&qp2, &sol2, &s->warm); /* phase 1 starts from this active set */
    }
  }
  if (use == 0 && qp_build_blocks(a, pl, tau, 1, &qp1)) {
    /* An exact answer costs at most cost_bound: a phase-1 iterate above it ends the
     * (then futile) phase 1 early. */
    qp1.f_bound = cost_bound(a, pl) * (1 + 1e-9);
    phase_solve(a, pl, reference, full, 1, &qp1, &s->warm, NULL, &sol1);
    iters += sol1.iterations, forced += sol1.forced;
    if (sol1.status == MS_ALLOC_QP_OPTIMAL) use = 1;
  }
  if (use == 0) {
    if (!have2) {
      qp_build_blocks(a, pl, tau, 2, &qp2);
      /* After a phase 1 found infeasible, the rows it had active when it gave up. */
      ms_alloc_warm w1;
      if (sol1.status == MS_ALLOC_QP_INFEASIBLE && sol1.n_active > qp1.n_eq) {
        save_warm(&qp1, &sol1, &w1);
        warm2 = &w1;
      }
      feasible_point(a, pl, tau, xf), have_xf = 1;
      phase_solve(a, pl, reference, full, 2, &qp2, warm2, xf, &sol2);
      iters += sol2.iterations, forced += sol2.forced;
    }
    if (sol2.status != MS_ALLOC_QP_OPTIMAL && sol2.status != MS_ALLOC_QP_MAX_ITER) {
      if (!have_xf) feasible_point(a, pl, tau, xf);
      memcpy(sol2.x, xf, sizeof xf);
    }
    use = 2;
  }
  const ms_alloc_bqp *qp = use == 1 ? &qp1 : &qp2;
  const ms_alloc_qp_solution *sol = use == 1 ? &sol1 : &sol2;
  if (sol->status == MS_ALLOC_QP_OPTIMAL) {
    save_warm(qp, sol, &s->warm);
    if (use == 2) s->warm_sat = s->warm;
  }
  res->phase = use;
  s->last_phase = use;
  res->iterations = iters, res->warm_rows = forced;
  res->n_vars = qp->n, res->n_rows = qp->m;
  memcpy(res->qp_x, sol->x, sizeof(double) * (size_t)qp->n);
  memcpy(res->qp_lambda, sol->lambda, sizeof(double) * (size_t)qp->m);
  qp_commands(a, pl, s, tau, sol->x, c);
  return sol->status;
}

/* Pseudo-inverse with every thruster at a fixed angle (azimuths at their current
 * angle, used only when that angle is inside the step's cone). */
static void solve_fixed_angles(const ms_alloc *a, const plan *pl, const ms_alloc_state *s,
                               const double tau[3], double vec[NT][2]) {
  const ms_alloc_def *d = &a->def;
  double cols[NT][3], w[NT] = {0}, u[NT], ts[3];
  int owner[NT], nc = 0;
  scaled_tau(a, tau, ts);
  for (int i = 0; i < d->n; i++) {
    const th_plan *p = &pl->t[i];
    const ms_alloc_thruster_def *t = &d->thrusters[i];
    vec[i][0] = vec[i][1] = 0;
    if (!p->use) continue;
    double ang = t->kind == MS_ALLOC_AZIMUTH ? s->azimuth[i] : t->angle;
    if (t->kind == MS_ALLOC_AZIMUTH &&
        (ang < p->th1 - 1e-12 || ang > p->th2 + 1e-12))
      continue;
    double cs = cos(ang), sn = sin(ang);
    cols[nc][0] = cs, cols[nc][1] = sn, cols[nc][2] = (t->x * sn - t->y * cs) / a->l_scale;
    w[nc] = a->w_scaled[i], owner[nc] = i;
    nc++;
  }
  wpinv(nc, cols, w, ts, u);
  for (int k = 0; k < nc; k++) {
    int i = owner[k];
    double T = u[k] * a->t_scale;
    if (d->thrusters[i].kind == MS_ALLOC_AZIMUTH) {
      /* Along the current angle; a negative answer is clamped to the smallest
       * magnitude in saturate (the azimuth does not turn in this method). */
      double m = fmax(T, 0);
      vec[i][0] = m * cos(s->azimuth[i]), vec[i][1] = m * sin(s->azimuth[i]);
    } else {
      vec[i][0] = T;
    }
  }
}

static ms_status alloc_solve(const ms_alloc *a, ms_alloc_state *s, const double tau[3],
                             const ms_alloc_limits *l, int reference, ms_alloc_result *res,
                             ms_error *err) {
  ms_status st = check_inputs(a, s, tau, l, err);
  if (st) return st;
  if (!res) return ms_error_set(err, MS_ERR_ARG, "allocation: NULL result");
  plan pl;
  cmd c;
  plan_build(a, s, l, &pl);
  for (int i = 0; i < a->def.n; i++)
    if (pl.t[i].h != 0)
      s->h_memo[i] = pl.t[i].h, s->h_cs[i][0] = pl.t[i].ch, s->h_cs[i][1] = pl.t[i].sh;
  res->iterations = 0, res->warm_rows = 0, res->phase = 0, res->n_vars = res->n_rows = 0;
  res->rate_relaxed = pl.relaxed;
  res->qp_status = MS_ALLOC_QP_OPTIMAL;
  double vec[NT][2];
  switch (a->def.method) {
    case MS_ALLOC_PSEUDO_INVERSE:
      solve_fixed_angles(a, &pl, s, tau, vec);
      saturate(a, &pl, s, vec, &c);
      for (int i = 0; i < a->def.n; i++) c.free_turn[i] = 0;
      limit_bus_power(a, &pl, l, &c);
      break;
    case MS_ALLOC_EXTENDED:
      extended_answer(a, &pl, tau, vec);
      saturate(a, &pl, s, vec, &c);
      limit_bus_power(a, &pl, l, &c);
      break;
    default:
      res->qp_status = solve_qp(a, s, &pl, tau, reference, res, &c);
      break;
  }
  emit(a, s, &pl, tau, l, &c, res);
  if (a->def.method == MS_ALLOC_QP) {
    res->saturated = res->phase != 1;
    if (pl.n_vars == 0) res->saturated = tau[0] != 0 || tau[1] != 0 || tau[2] != 0;
  } else {
    double e = 0, sc = 0;
    for (int k = 0; k < 3; k++) {
      double f = k == 2 ? a->l_scale : 1;
      e = fmax(e, fabs(res->slack[k]) / f), sc = fmax(sc, fabs(tau[k]) / f);
    }
    res->saturated = e > 1e-9 * fmax(sc, a->t_scale * 1e-9);
  }
  ms_error_clear(err);
  return MS_OK;
}

ms_status ms_alloc_solve(const ms_alloc *a, ms_alloc_state *s, const double tau[3],
                         const ms_alloc_limits *l, ms_alloc_result *res, ms_error *err) {
  return alloc_solve(a, s, tau, l, 0, res, err);
}

ms_status ms_alloc_solve_reference(const ms_alloc *a, ms_alloc_state *s, const double tau[3],
                                   const ms_alloc_limits *l, ms_alloc_result *res,
                                   ms_error *err) {
  return alloc_solve(a, s, tau, l, 1, res, err);
}

ms_status ms_alloc_kkt(const ms_alloc *a, const ms_alloc_state *before, const double tau[3],
                       const ms_alloc_limits *l, const ms_alloc_result *res,
                       ms_alloc_kkt_residuals *out, ms_error *err) {
  ms_status st = check_inputs(a, before, tau, l, err);
  if (st) return st;
  if (!res || !out) return ms_error_set(err, MS_ERR_ARG, "allocation: NULL result");
  if (a->def.method != MS_ALLOC_QP || (res->phase != 1 && res->phase != 2) ||
      res->qp_status != MS_ALLOC_QP_OPTIMAL)
    return ms_error_set(err, MS_ERR_STATE,
                        "allocation: KKT check needs an optimal qp-method result (phase %d, %s)",
                        res->phase, ms_alloc_qp_status_name(res->qp_status));
  plan pl;
  ms_alloc_qp qp;
  plan_build(a, before, l, &pl);
  qp_build(a, &pl, tau, res->phase, &qp);
  if (qp.n != res->n_vars || qp.m != res->n_rows)
    return ms_error_set(err, MS_ERR_STATE,
                        "allocation: the result does not match this state and limits");
  ms_alloc_qp_kkt(&qp, res->qp_x, res->qp_lambda, out);
  ms_error_clear(err);
  return MS_OK;
}
