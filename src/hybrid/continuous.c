/* The continuous step: classical RK4 over the one state vector of all components, with
 * optional event location (the step is cut where a transition's indicator crosses
 * zero), invariant checks and non-finite detection. No allocation happens here. */
#include "hybrid/kernel.h"

#include <float.h>
#include <math.h>
#include <string.h>

/* Names the first component whose continuous values are not finite. */
static ms_status report_nonfinite(ms_world *w) {
  for (size_t i = 0; i < w->nactive; i++) {
    const hy_active *a = &w->active[i];
    if (!a->fn) continue; /* no flow: not integrated (destroyed, or a mode without one) */
    for (uint32_t j = 0; j < a->n; j++) {
      double v = w->x[a->xoff + j];
      if (isfinite(v)) continue;
      const hy_comp *p = &w->comps[a->slot];
      const char *name = "?";
      for (int k = 0; k < p->type->nvars; k++)
        if (p->type->vars[k].cat == HY_CAT_X && p->type->vars[k].slot == (int)j)
          name = p->type->vars[k].name;
      char lab[96];
      return hy_fail(w, MS_ERR_NONFINITE,
                     "non-finite value: '%s' of %s in mode %s became %g during the step from "
                     "t=%.17g",
                     name, hy_comp_label(w, a->slot, lab, sizeof lab),
                     p->type->modes[p->mode].name, v, w->t);
    }
  }
  return hy_fail(w, MS_ERR_NONFINITE, "non-finite value during the step from t=%.17g", w->t);
}

static ms_status flow_failed(ms_world *w, uint32_t slot, double t) {
  if (w->status != MS_OK) return w->status;
  char lab[96];
  const hy_comp *p = &w->comps[slot];
  return hy_fail(w, MS_ERR_CALLBACK, "flow of %s in mode %s failed at t=%.17g",
                 hy_comp_label(w, slot, lab, sizeof lab), p->type->modes[p->mode].name, t);
}

/* One RK4 stage s (0..3) over every component with a flow. Stage inputs and outputs
 * ping-pong between x (the state y), xa and xb, so a stage reads one consistent vector
 * while writing the next:  s0: y -> xa,  s1: xa -> xb,  s2: xb -> xa,  s3: xa -> y. */
static ms_status rk4_stage(ms_world *w, int s, double t0, double h) {
  static const double tfrac[4] = {0.0, 0.5, 0.5, 1.0};
  double *in = s == 0 ? w->x : (s == 2 ? w->xb : w->xa);
  double *out = s == 0 ? w->xa : (s == 1 ? w->xb : (s == 2 ? w->xa : w->x));
  const double *y = w->x;
  double *acc = w->acc, *restrict k = w->kbuf;
  const double half = 0.5 * h, sixth = h / 6.0;
  hy_bump_stamp(w);
  ms_eval ev;
  hy_eval_init(&ev, w, HY_PH_FLOW, in);
  ev.t = t0 + tfrac[s] * h;
  double chk = 0.0; /* stays 0 unless some value is infinite or NaN (v * 0 is NaN) */
  /* One loop per stage kind, so the update is not switched on inside the hot loop; the
   * common block of four values gets a loop of constant length the compiler unrolls.
   * The first four derivative slots are cleared without a call. */
#define HY_STAGE_LOOP(UPDATE)                                        \
  for (size_t i = 0; i < w->nactive; i++) {                          \
    const hy_active *a = &w->active[i];                              \
    if (!a->fn) continue;                                            \
    const uint32_t n = a->n, o = a->xoff;                            \
    k[0] = k[1] = k[2] = k[3] = 0.0;                                 \
    for (uint32_t j = 4; j < n; j++) k[j] = 0.0;                     \
    ev.self = a->slot;                                               \
    ev.own.x = in + o;                                               \
    ev.own.d = w->d + a->doff;                                       \
    if (a->fn(&ev, in + o, k, a->user) < 0 || w->status != MS_OK)    \
      return flow_failed(w, a->slot, ev.t);                          \
    if (n == 4) {                                                    \
      for (uint32_t j = 0; j < 4; j++) { UPDATE; }                   \
    } else {                                                         \
      for (uint32_t j = 0; j < n; j++) { UPDATE; }                   \
    }                                                                \
  }
  switch (s) {
    case 0: {
      double *restrict A = acc, *restrict X = out;
      HY_STAGE_LOOP(A[o + j] = k[j]; X[o + j] = y[o + j] + half * k[j])
      break;
    }
    case 1: {
      double *restrict A = acc, *restrict X = out;
      HY_STAGE_LOOP(A[o + j] += 2.0 * k[j]; X[o + j] = y[o + j] + half * k[j])
      break;
    }
    case 2: {
      double *restrict A = acc, *restrict X = out;
      HY_STAGE_LOOP(A[o + j] += 2.0 * k[j]; X[o + j] = y[o + j] + h * k[j])
      break;
    }
    default: {
      double *restrict Y = out; /* the state itself: y += h/6 (k1 + 2k2 + 2k3 + k4) */
      const double *restrict A = acc;
      HY_STAGE_LOOP(double v = Y[o + j] + sixth * (A[o + j] + k[j]); chk += v * 0.0;
                    Y[o + j] = v)
      break;
    }
  }
#undef HY_STAGE_LOOP
  const int bad = chk != 0.0 || chk != chk;
  if (bad) return report_nonfinite(w);
  return MS_OK;
}

/* Advances x by one RK4 step of size h from time t (w->t is not changed). */
static ms_status rk4(ms_world *w, double t, double h) {
  for (int s = 0; s < 4; s++)
    if (rk4_stage(w, s, t, h) != MS_OK) return w->status;
  hy_bump_stamp(w);
  return MS_OK;
}

/* ------------------------------------------------------- event location -- */

static ms_status indicator_value(ms_world *w, const hy_indicator *in, double t, double *out) {
  const hy_comp *p = &w->comps[in->slot];
  const hy_trans *tr = &p->type->trans[in->tr];
  ms_eval ev;
  hy_eval_init(&ev, w, HY_PH_GUARD, NULL);
  ev.t = t;
  hy_eval_own(&ev, in->slot);
  double v = 0.0;
  if (tr->ind(&ev, &v, tr->ind_user) < 0 || w->status != MS_OK) {
    if (w->status != MS_OK) return w->status;
    char lab[96];
    return hy_fail(w, MS_ERR_CALLBACK, "indicator of transition %d of %s failed at t=%.17g",
                   in->tr, hy_comp_label(w, in->slot, lab, sizeof lab), t);
  }
  *out = v;
  return MS_OK;
}

void hy_rebuild_indicators(ms_world *w) {
  w->ninds = 0;
  w->inds_dirty = false;
  if (!w->any_indicator) return;
  for (size_t i = 0; i < w->order.n; i++) {
    uint32_t slot = w->order.v[i];
    const hy_comp *p = &w->comps[slot];
    if (!p->alive || !p->type->has_indicator) continue;
    const hy_mode *md = &p->type->modes[p->mode];
    for (int k = 0; k < md->ntrans; k++) {
      const hy_trans *tr = &p->type->trans[md->trans[k]];
      if (!tr->ind) continue;
      if (hy_grow((void **)&w->inds, &w->capinds, w->ninds + 1, sizeof *w->inds)) {
        hy_fail(w, MS_ERR_NOMEM, "out of memory");
        return;
      }
      hy_indicator *in = &w->inds[w->ninds++];
      *in = (hy_indicator){slot, md->trans[k], 0.0, 0.0, true};
    }
  }
  hy_bump_stamp(w);
  for (size_t i = 0; i < w->ninds; i++)
    if (indicator_value(w, &w->inds[i], w->t, &w->inds[i].value) != MS_OK) return;
}

static int crossed(ms_crossing dir, double g0, double g1) {
  int falling = g0 > 0.0 && g1 <= 0.0, rising = g0 < 0.0 && g1 >= 0.0;
  if (dir == MS_CROSS_FALLING) return falling;
  if (dir == MS_CROSS_RISING) return rising;
  return falling || rising;
}

/* An indicator that can cross in its direction from value g. */
static int armed(ms_crossing dir, double g) {
  if (dir == MS_CROSS_FALLING) return g > 0.0;
  if (dir == MS_CROSS_RISING) return g < 0.0;
  return g != 0.0;
}

/* State at t + tau: x = RK4(y0, tau). */
static ms_status state_at(ms_world *w, double t, double tau) {
  memcpy(w->x, w->y0, w->used[HY_CAT_X] * sizeof(double));
  return rk4(w, t, tau);
}

/* Locates the crossing of indicator `in` inside (0, h] by the Illinois variant of
 * regula falsi on tau -> g(RK4(y0, tau)), bisecting when it stalls. Returns the upper
 * end of the final bracket, where the indicator has crossed. */
static ms_status locate(ms_world *w, const hy_indicator *in, double t, double h, double g0,
                        double g1, double *tau_out) {
  const ms_crossing dir = w->comps[in->slot].type->trans[in->tr].dir;
  const double tol = w->def.event_tolerance;
  double lo = in->tau0, hi = h, glo = g0, ghi = g1;
  int side = 0;
  for (int iter = 0; iter < 300 && hi - lo > tol; iter++) {
    double tm = 0.5 * (lo + hi);
    if (iter % 4 != 3 && glo != ghi) {
      double ts = lo + (hi - lo) * glo / (glo - ghi);
      if (ts > lo && ts < hi) tm = ts;
    }
    /* Keep the bracket shrinking by at least a fraction of the tolerance. */
    if (tm - lo < 0.25 * tol) tm = lo + 0.25 * tol;
    if (hi - tm < 0.25 * tol) tm = hi - 0.25 * tol;
    double gm;
    if (state_at(w, t, tm) != MS_OK || indicator_value(w, in, t + tm, &gm) != MS_OK)
      return w->status;
    if (crossed(dir, glo, gm)) {
      hi = tm;
      ghi = gm;
      if (side == -1) glo *= 0.5;
      side = -1;
    } else {
      lo = tm;
      glo = gm;
      if (side == 1) ghi *= 0.5;
      side = 1;
    }
  }
  *tau_out = hi;
  return MS_OK;
}

ms_status hy_continuous_step(ms_world *w, double h) {
  const double t0 = w->t;
  const bool locating = w->def.semantics == MS_SEM_LOCATED && w->ninds > 0;
  if (locating) {
    memcpy(w->y0, w->x, w->used[HY_CAT_X] * sizeof(double));
    /* Right after a transition an indicator often sits on zero on the wrong side (a
     * ball just bounced: x = -1e-16, rising). Its next crossing may come back inside
     * this very step, which end values alone would miss; so look at it a moment
     * later and bracket from there. */
    const double probe = h * 1e-9;
    bool probed = false;
    for (size_t i = 0; i < w->ninds; i++) {
      hy_indicator *in = &w->inds[i];
      in->tau0 = 0.0;
      if (!in->fresh) continue;
      in->fresh = false;
      if (armed(w->comps[in->slot].type->trans[in->tr].dir, in->value)) continue;
      if (!probed && state_at(w, t0, probe) != MS_OK) return w->status;
      probed = true;
      hy_bump_stamp(w);
      double g;
      if (indicator_value(w, in, t0 + probe, &g) != MS_OK) return w->status;
      in->value = g;
      in->tau0 = probe;
    }
    if (probed) memcpy(w->x, w->y0, w->used[HY_CAT_X] * sizeof(double));
  }
  if (rk4(w, t0, h) != MS_OK) return w->status;
  double tau = h;
  if (locating) {
    /* Values at the end of the full step; the earliest crossing wins. */
    int first = -1;
    const size_t nx = w->used[HY_CAT_X] * sizeof(double);
    bool kept = false;
    for (size_t i = 0; i < w->ninds; i++) {
      hy_indicator *in = &w->inds[i];
      double g1;
      if (indicator_value(w, in, t0 + h, &g1) != MS_OK) return w->status;
      if (!crossed(w->comps[in->slot].type->trans[in->tr].dir, in->value, g1)) continue;
      if (!kept) memcpy(w->x1, w->x, nx); /* the full step, to come back to */
      kept = true;
      double ti = h;
      if (locate(w, in, t0, h, in->value, g1, &ti) != MS_OK) return w->status;
      if (ti < tau || first < 0) {
        tau = ti;
        first = (int)i;
      }
      /* locate() moved x; back to the full step (what state_at(t0, h) recomputes: RK4
       * from the same start gives the same bits) for the remaining indicators. */
      memcpy(w->x, w->x1, nx);
      hy_bump_stamp(w);
    }
    if (first >= 0 && tau < h && state_at(w, t0, tau) != MS_OK) return w->status;
  }
  w->t = t0 + tau;
  if (locating) {
    hy_bump_stamp(w);
    for (size_t i = 0; i < w->ninds; i++)
      if (indicator_value(w, &w->inds[i], w->t, &w->inds[i].value) != MS_OK) return w->status;
  }
  return MS_OK;
}

ms_status hy_check_invariants(ms_world *w) {
  if (w->status != MS_OK) return w->status;
  if (!w->any_invariant) return MS_OK;
  hy_bump_stamp(w);
  ms_eval ev;
  hy_eval_init(&ev, w, HY_PH_GUARD, NULL);
  for (size_t i = 0; i < w->order.n; i++) {
    uint32_t slot = w->order.v[i];
    const hy_comp *p = &w->comps[slot];
    if (!p->alive || !p->type->has_invariant) continue;
    const hy_mode *md = &p->type->modes[p->mode];
    if (!md->inv) continue;
    hy_eval_own(&ev, slot);
    int r = md->inv(&ev, md->inv_user);
    if (w->status != MS_OK) return w->status;
    if (r < 0) {
      char lab[96];
      return hy_fail(w, MS_ERR_CALLBACK, "invariant of %s in mode %s failed at t=%.17g",
                     hy_comp_label(w, slot, lab, sizeof lab), md->name, w->t);
    }
    if (r == 0) {
      char lab[96];
      return hy_fail(w, MS_ERR_INVARIANT, "invariant violated: %s in mode %s at t=%.17g",
                     hy_comp_label(w, slot, lab, sizeof lab), md->name, w->t);
    }
  }
  return MS_OK;
}
