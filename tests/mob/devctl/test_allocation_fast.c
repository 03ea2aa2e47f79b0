/* The QP allocation's block solver (allocation_bqp.c) against the general dense solver
 * (ms_alloc_solve_reference): the same answer to 1e-9 on random feasible and saturated
 * demands with sectors, power limits and failed thrusters; the block solver's own
 * solution checked on the pure QP level; the caller's state surviving a snapshot
 * (memcpy) with bit-identical following calls; and its trigonometry memo changing no
 * bit. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <mobshift/base.h>

#include "base/ms_math.h"
#include "mob/devctl/allocation.h"

static double uni(ms_rng *r, double a, double b) { return a + (b - a) * ms_rng_uniform(r); }

/* A random layout: azimuths (with up to two forbidden sectors), tunnels and mains on
 * up to four buses. */
static ms_alloc_def random_def(ms_rng *g) {
  ms_alloc_def d = ms_alloc_def_default();
  d.n = 3 + (int)(ms_rng_uniform(g) * 8);
  d.n_buses = 1 + (int)(ms_rng_uniform(g) * 4);
  d.polygon_sides = 8 + (int)(ms_rng_uniform(g) * 25);
  d.slack_weight[2] = uni(g, 1, 1e4);
  for (int i = 0; i < d.n; i++) {
    ms_alloc_thruster_def *t = &d.thrusters[i];
    double u = ms_rng_uniform(g);
    t->kind = u < 0.6 ? MS_ALLOC_AZIMUTH : (u < 0.8 ? MS_ALLOC_TUNNEL : MS_ALLOC_FIXED);
    t->x = uni(g, -150, 150), t->y = uni(g, -100, 100);
    t->t_max_pos = uni(g, 2e5, 2e6);
    t->angle = uni(g, -MS_PI, MS_PI);
    if (t->kind == MS_ALLOC_TUNNEL) t->angle = MS_PI / 2, t->t_max_neg = t->t_max_pos * uni(g, 0.6, 1);
    if (t->kind == MS_ALLOC_FIXED) t->angle = 0, t->t_max_neg = t->t_max_pos * uni(g, 0.3, 0.7);
    t->rate_thrust = ms_rng_uniform(g) < 0.1 ? INFINITY : t->t_max_pos * uni(g, 0.05, 0.5);
    t->rate_azimuth = ms_rng_uniform(g) < 0.1 ? INFINITY : uni(g, 0.05, 0.5);
    if (t->kind == MS_ALLOC_AZIMUTH) {
      t->n_sectors = (int)(ms_rng_uniform(g) * 3);
      for (int k = 0; k < t->n_sectors; k++) {
        t->sectors[k][0] = uni(g, -MS_PI, MS_PI);
        t->sectors[k][1] = ms_wrap_pi(t->sectors[k][0] + uni(g, 10, 60) * MS_DEG);
      }
    }
    t->p_rated = ms_rng_uniform(g) < 0.1 ? 0 : t->t_max_pos * 6.25;
    t->bus = (int)(ms_rng_uniform(g) * d.n_buses);
    t->weight = uni(g, 0.5, 2);
  }
  return d;
}

static void random_limits(ms_rng *g, const ms_alloc *a, ms_alloc_limits *l) {
  *l = ms_alloc_limits_default();
  l->dt = uni(g, 0.1, 1.0);
  for (int i = 0; i < a->def.n; i++) l->available[i] = ms_rng_uniform(g) < 0.85;
  for (int b = 0; b < a->def.n_buses; b++) {
    double rated = 0, u = ms_rng_uniform(g);
    for (int i = 0; i < a->def.n; i++)
      if (a->def.thrusters[i].bus == b) rated += a->def.thrusters[i].p_rated;
    l->p_available[b] = u < 0.4 ? INFINITY : (u < 0.9 ? rated * uni(g, 0.05, 1.0) : 0);
  }
}

typedef struct tally {
  long steps, exact, saturated, worst_iter;
  double dx, dthrust, dangle;
} tally;

/* One step from the same state by both solvers: same phase, same QP solution and
 * commands to 1e-9 (relative to the largest entry and to t_max). */
static void compare_step(const ms_alloc *a, ms_alloc_state *s, const double tau[3],
                         const ms_alloc_limits *l, tally *ty) {
  ms_alloc_state sr, s0;
  ms_alloc_result rf, rr;
  ms_error err;
  memcpy(&sr, s, sizeof sr);
  memcpy(&s0, s, sizeof s0);
  assert_int_equal(ms_alloc_solve_reference(a, &sr, tau, l, &rr, &err), MS_OK);
  assert_int_equal(ms_alloc_solve(a, s, tau, l, &rf, &err), MS_OK);
  if (rf.phase != rr.phase || rf.qp_status != rr.qp_status) {
    ms_alloc_kkt_residuals k;
    printf("phase %d/%d status %s/%s iterations %d/%d last phase %d\n", rf.phase, rr.phase,
           ms_alloc_qp_status_name(rf.qp_status), ms_alloc_qp_status_name(rr.qp_status),
           rf.iterations, rr.iterations, s0.last_phase);
    if (ms_alloc_kkt(a, &s0, tau, l, &rf, &k, &err) == MS_OK)
      printf("fast KKT %.3e %.3e %.3e %.3e\n", k.stationarity, k.primal, k.dual, k.complementarity);
    if (ms_alloc_kkt(a, &s0, tau, l, &rr, &k, &err) == MS_OK)
      printf("ref KKT %.3e %.3e %.3e %.3e\n", k.stationarity, k.primal, k.dual, k.complementarity);
  }
  assert_int_equal(rf.phase, rr.phase);
  assert_int_equal(rf.qp_status, rr.qp_status);
  assert_int_equal(rf.n_vars, rr.n_vars);
  assert_int_equal(rf.n_rows, rr.n_rows);
  double xs = 1, dx = 0;
  for (int j = 0; j < rr.n_vars; j++) xs = fmax(xs, fabs(rr.qp_x[j]));
  for (int j = 0; j < rr.n_vars; j++) dx = fmax(dx, fabs(rf.qp_x[j] - rr.qp_x[j]) / xs);
  double tmax = 0, dt = 0, da = 0;
  for (int i = 0; i < a->def.n; i++) tmax = fmax(tmax, a->def.thrusters[i].t_max_pos);
  for (int i = 0; i < a->def.n; i++) {
    dt = fmax(dt, fabs(rf.thrust[i] - rr.thrust[i]) / tmax);
    /* An angle matters in proportion to its thrust (at zero thrust it is free). */
    double w = fmax(rr.thrust[i], rf.thrust[i]) / tmax;
    da = fmax(da, w * fabs(ms_wrap_pi(rf.azimuth[i] - rr.azimuth[i])));
  }
  if (dx > 1e-9 || dt > 1e-9 || da > 1e-9)
    printf("mismatch: x %.3e thrust %.3e angle %.3e (phase %d)\n", dx, dt, da, rr.phase);
  assert_true(dx <= 1e-9 && dt <= 1e-9 && da <= 1e-9);
  ty->dx = fmax(ty->dx, dx), ty->dthrust = fmax(ty->dthrust, dt), ty->dangle = fmax(ty->dangle, da);
  ty->steps++;
  ty->exact += rf.phase == 1, ty->saturated += rf.phase == 2;
  if (rf.iterations > ty->worst_iter) ty->worst_iter = rf.iterations;
}

/* 300 random layouts x 8 steps: demands from 1 % to 120 % of half the total thrust
 * (so both exact and saturated answers), limits redrawn now and then (thrusters
 * failing, buses losing power). The run continues from the block solver's state. */
static void block_solver_matches_reference(void **state) {
  (void)state;
  ms_rng g;
  ms_rng_seed(&g, 4242);
  tally ty;
  memset(&ty, 0, sizeof ty);
  for (int c = 0; c < 300; c++) {
    ms_alloc_def d = random_def(&g);
    ms_alloc a;
    ms_error err;
    assert_int_equal(ms_alloc_compile(&d, &a, &err), MS_OK);
    ms_alloc_state s;
    double az0[MS_ALLOC_MAX_THRUSTERS];
    for (int i = 0; i < d.n; i++) az0[i] = uni(&g, -MS_PI, MS_PI);
    ms_alloc_state_init(&a, &s, az0);
    double tsum = 0;
    for (int i = 0; i < d.n; i++) tsum += d.thrusters[i].t_max_pos;
    ms_alloc_limits l;
    random_limits(&g, &a, &l);
    for (int k = 0; k < 8; k++) {
      if (ms_rng_uniform(&g) < 0.2) random_limits(&g, &a, &l);
      /* Half the demands small (mostly exact), half up to beyond reach. */
      double mag = (ms_rng_uniform(&g) < 0.5 ? uni(&g, 0.01, 0.15) : uni(&g, 0.05, 1.2)) * tsum / 2;
      double tau[3] = {mag * uni(&g, -1, 1), mag * uni(&g, -1, 1),
                       mag * a.l_scale * uni(&g, -0.3, 0.3)};
      compare_step(&a, &s, tau, &l, &ty);
    }
  }
  printf("block vs dense: %ld steps (%ld exact, %ld saturated), worst x %.2e thrust %.2e "
         "angle %.2e, most iterations %ld\n",
         ty.steps, ty.exact, ty.saturated, ty.dx, ty.dthrust, ty.dangle, ty.worst_iter);
  assert_true(ty.exact > 300 && ty.saturated > 300);
}

/* The shipped module on a station-keeping sequence with storms, a thruster failure and
 * a bus power cut, as the benchmark runs it. */
static void module_sequence_matches_reference(void **state) {
  (void)state;
  ms_alloc_def d = ms_alloc_def_mob_module();
  ms_alloc a;
  ms_error err;
  assert_int_equal(ms_alloc_compile(&d, &a, &err), MS_OK);
  ms_alloc_state s;
  ms_alloc_state_init(&a, &s, NULL);
  ms_alloc_limits l = ms_alloc_limits_default();
  for (int b = 0; b < 4; b++) l.p_available[b] = 20e6;
  ms_rng g;
  ms_rng_seed(&g, 77);
  double f[3] = {0, 0, 0};
  const double mean[3] = {3.0e6, 1.5e6, 5.0e7}, sigma[3] = {2.0e6, 2.0e6, 1.5e8};
  const double phi = exp(-0.5 / 20.0), kq = sqrt(1 - phi * phi);
  tally ty;
  memset(&ty, 0, sizeof ty);
  for (int k = 0; k < 1200; k++) {
    if (k == 600) l.available[5] = 0;
    if (k == 900) l.p_available[2] = 8e6;
    double gain = (k / 100) % 3 == 2 ? 2.2 : 1.0, tau[3];
    for (int j = 0; j < 3; j++) {
      f[j] = phi * f[j] + kq * sigma[j] * ms_rng_normal(&g);
      tau[j] = gain * (mean[j] + f[j]);
    }
    compare_step(&a, &s, tau, &l, &ty);
  }
  printf("module: %ld steps (%ld exact, %ld saturated), worst x %.2e thrust %.2e\n", ty.steps,
         ty.exact, ty.saturated, ty.dx, ty.dthrust);
  assert_true(ty.exact > 100 && ty.saturated > 100);
}

/* Random block QPs straight to the solver, and the block form's dense image to the
 * dense solver: the same x to 1e-9, KKT residuals below 1e-9 on the dense form. Blocks
 * of one and two variables, box and random local rows, three equalities and two
 * global inequalities. */
static void block_qp_against_dense(void **state) {
  (void)state;
  ms_rng g;
  ms_rng_seed(&g, 11);
  static ms_alloc_bqp bq;
  static ms_alloc_qp dq;
  int optimal = 0;
  for (int c = 0; c < 300; c++) {
    memset(&bq, 0, sizeof bq);
    int nv = 0;
    bq.nb = 2 + (int)(ms_rng_uniform(&g) * 10);
    for (int k = 0; k < bq.nb; k++) {
      bq.bn[k] = ms_rng_uniform(&g) < 0.7 ? 2 : 1;
      bq.bv[k][0] = nv, bq.bv[k][1] = bq.bn[k] == 2 ? nv + 1 : nv;
      for (int j = 0; j < bq.bn[k]; j++) bq.w[nv + j] = uni(&g, 0.2, 3);
      nv += bq.bn[k];
    }
    bq.n = nv;
    double row[MS_ALLOC_MAX_VARS];
    for (int e = 0; e < 5; e++) {
      double nn = 0;
      for (int j = 0; j < nv; j++) row[j] = uni(&g, -1, 1), nn += row[j] * row[j];
      int m = bq.m++, gi = bq.ng++;
      bq.blk[m] = -1, bq.gix[m] = (int8_t)gi, bq.id[m] = (int16_t)(e < 3 ? -1 : 100 + e);
      for (int j = 0; j < nv; j++) {
        bq.gA[gi][j] = row[j] / sqrt(nn);
        bq.gnzi[gi][bq.gnz[gi]++] = (unsigned char)j;
      }
      bq.b[m] = e < 3 ? uni(&g, -0.3, 0.3) : uni(&g, -1, -0.2);
      if (e == 2) bq.n_eq = 3;
    }
    for (int k = 0; k < bq.nb; k++) {
      int nr = bq.bn[k] == 2 ? 4 : 2;
      for (int r = 0; r < nr; r++) {
        double c0, c1;
        if (bq.bn[k] == 1) c0 = r ? -1 : 1, c1 = 0;
        else {
          double ang = uni(&g, -MS_PI, MS_PI);
          c0 = cos(ang), c1 = sin(ang);
        }
        int m = bq.m++;
        bq.blk[m] = (int8_t)k, bq.gix[m] = -1, bq.id[m] = (int16_t)m;
        bq.c[m][0] = c0, bq.c[m][1] = c1;
        bq.b[m] = uni(&g, -1, -0.05); /* the origin satisfies it */
      }
    }
    ms_alloc_qp_solution sf, sd;
    ms_alloc_bqp_solve(&bq, NULL, 200, NULL, &sf);
    ms_alloc_bqp_dense(&bq, &dq);
    ms_alloc_qp_solve(&dq, NULL, 200, NULL, &sd);
    assert_int_equal(sf.status, sd.status);
    if (sd.status != MS_ALLOC_QP_OPTIMAL) continue;
    optimal++;
    for (int j = 0; j < nv; j++) assert_true(fabs(sf.x[j] - sd.x[j]) < 1e-9);
    ms_alloc_kkt_residuals r;
    ms_alloc_qp_kkt(&dq, sf.x, sf.lambda, &r);
    assert_true(r.stationarity < 1e-9 && r.primal < 1e-9 && r.dual < 1e-9 &&
                r.complementarity < 1e-9);
    /* Warm-started from its own active set: the same answer at once. */
    ms_alloc_warm w = {0};
    for (int k = 0; k < sf.n_active; k++)
      if (sf.active[k] >= bq.n_eq) w.id[w.n++] = bq.id[sf.active[k]];
    ms_alloc_qp_solution s2;
    ms_alloc_bqp_solve(&bq, &w, 200, NULL, &s2);
    assert_int_equal(s2.status, MS_ALLOC_QP_OPTIMAL);
    assert_int_equal(s2.iterations, 0);
    for (int j = 0; j < nv; j++) assert_true(fabs(s2.x[j] - sf.x[j]) < 1e-12);
  }
  printf("random block QPs: %d of 300 optimal\n", optimal);
  assert_true(optimal >= 200);
}

/* The state is plain data: a memcpy taken mid-run (after a failure, under a power
 * limit, warm active set in it) and restored gives bit-identical following calls. */
static void state_survives_snapshot(void **state) {
  (void)state;
  ms_alloc_def d = ms_alloc_def_mob_module();
  ms_alloc a;
  ms_error err;
  assert_int_equal(ms_alloc_compile(&d, &a, &err), MS_OK);
  ms_alloc_state s, snap;
  ms_alloc_state_init(&a, &s, NULL);
  ms_alloc_limits l = ms_alloc_limits_default();
  for (int b = 0; b < 4; b++) l.p_available[b] = 12e6;
  ms_rng g;
  ms_rng_seed(&g, 9);
  double taus[200][3];
  for (int k = 0; k < 200; k++)
    taus[k][0] = uni(&g, -8e6, 8e6), taus[k][1] = uni(&g, -8e6, 8e6), taus[k][2] = uni(&g, -6e8, 6e8);
  ms_alloc_result r;
  for (int k = 0; k < 100; k++) {
    if (k == 40) l.available[1] = 0;
    assert_int_equal(ms_alloc_solve(&a, &s, taus[k], &l, &r, &err), MS_OK);
  }
  assert_true(s.warm.n > 0);
  memcpy(&snap, &s, sizeof snap);
  uint64_t h[2];
  ms_alloc_state after[2];
  for (int run = 0; run < 2; run++) {
    if (run == 1) memcpy(&s, &snap, sizeof s);
    uint64_t hh = MS_HASH_INIT;
    for (int k = 100; k < 200; k++) {
      memset(&r, 0, sizeof r);
      assert_int_equal(ms_alloc_solve(&a, &s, taus[k], &l, &r, &err), MS_OK);
      hh = ms_hash_bytes(hh, &r, sizeof r);
    }
    h[run] = hh;
    memcpy(&after[run], &s, sizeof s);
  }
  assert_true(h[0] == h[1]);
  assert_memory_equal(&after[0], &after[1], sizeof after[0]);
}

static void clear_memo(ms_alloc_state *s) {
  memset(s->az_memo, 0, sizeof s->az_memo), memset(s->az_cs, 0, sizeof s->az_cs);
  memset(s->h_memo, 0, sizeof s->h_memo), memset(s->h_cs, 0, sizeof s->h_cs);
}

/* The state's trigonometry memo (cos, sin of the last angle and cone half-width) only
 * saves work: with it cleared before every call, and with an angle edited by hand
 * behind its back, every method gives the same bits (result and the rest of the
 * state) on the module's sequence with storms, a failure and a power cut, and on
 * random layouts with sectors and varying dt. */
static void memo_changes_nothing(void **state) {
  (void)state;
  ms_rng g;
  ms_rng_seed(&g, 31);
  long calls = 0;
  for (int layout = 0; layout < 13; layout++) {
    ms_alloc_def d = layout == 0 ? ms_alloc_def_mob_module() : random_def(&g);
    for (int m = 0; m < MS_ALLOC_METHOD_COUNT; m++) {
      d.method = (ms_alloc_method)m;
      ms_alloc a;
      ms_error err;
      assert_int_equal(ms_alloc_compile(&d, &a, &err), MS_OK);
      ms_alloc_state s[2];
      ms_alloc_state_init(&a, &s[0], NULL), ms_alloc_state_init(&a, &s[1], NULL);
      ms_alloc_limits l = ms_alloc_limits_default();
      if (layout == 0)
        for (int b = 0; b < 4; b++) l.p_available[b] = 20e6;
      ms_rng gt;
      ms_rng_seed(&gt, 5 + (uint64_t)layout);
      double f[3] = {0, 0, 0};
      const double mean[3] = {3.0e6, 1.5e6, 5.0e7}, sigma[3] = {2.0e6, 2.0e6, 1.5e8};
      for (int k = 0; k < 400; k++) {
        if (layout == 0 && k == 200) l.available[5] = 0;
        if (layout == 0 && k == 300) l.p_available[2] = 8e6;
        if (layout > 0 && k % 50 == 0) random_limits(&gt, &a, &l);
        double gain = (k / 40) % 3 == 2 ? 2.2 : 1.0, tau[3];
        for (int j = 0; j < 3; j++) {
          f[j] = 0.98 * f[j] + 0.2 * sigma[j] * ms_rng_normal(&gt);
          tau[j] = gain * (mean[j] + f[j]) * (layout == 0 ? 1 : 0.3);
        }
        if (k == 123)
          for (int i = 0; i < 2; i++) s[i].azimuth[0] = ms_wrap_pi(s[i].azimuth[0] + 0.1);
        clear_memo(&s[1]);
        ms_alloc_result r[2];
        for (int i = 0; i < 2; i++) {
          memset(&r[i], 0, sizeof r[i]);
          assert_int_equal(ms_alloc_solve(&a, &s[i], tau, &l, &r[i], &err), MS_OK);
        }
        assert_memory_equal(&r[0], &r[1], sizeof r[0]);
        ms_alloc_state t0 = s[0], t1 = s[1];
        clear_memo(&t0), clear_memo(&t1);
        assert_memory_equal(&t0, &t1, sizeof t0);
        calls++;
      }
    }
  }
  printf("memo: %ld calls bit for bit the same\n", calls);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(block_solver_matches_reference),
      cmocka_unit_test(module_sequence_matches_reference),
      cmocka_unit_test(block_qp_against_dense),
      cmocka_unit_test(state_survives_snapshot),
      cmocka_unit_test(memo_changes_nothing),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
