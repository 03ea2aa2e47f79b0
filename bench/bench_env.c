/* Environment benchmark: cost of one integrator stage of each evaluator, incremental
 * (phasor rotation) against direct cosines. One line per figure. */
#include <stdio.h>
#include <time.h>

#include <mobshift/environment.h>
#include "bench_clock.h"

int main(void) {
  ms_wave_spectrum_def sd;
  ms_wave_spectrum spec;
  ms_wave_spectrum_def_sea_state(6, MS_SPECTRUM_JONSWAP, &sd, NULL);
  ms_wave_spectrum_init(&spec, &sd, NULL);
  ms_seaway_def wd = ms_seaway_def_default();
  wd.n_omega = 200;
  wd.n_dir = 10;
  wd.spreading = MS_SPREAD_COS2;
  ms_seaway sw;
  if (ms_seaway_generate(&sw, &spec, &wd, NULL)) return 1;
  const double dt = 0.1;
  const int steps = 20000;
  ms_wave_eval ev;
  if (ms_wave_eval_init(&ev, &sw, 10.0, 20.0, 0.0, dt, NULL)) return 1;
  volatile double sink = 0;
  double t0 = wall_now();
  for (int i = 0; i < steps; i++) sink += ms_wave_eval_elevation(&ev, i * dt);
  double inc = (wall_now() - t0) / steps;
  const int dsteps = 2000;
  t0 = wall_now();
  for (int i = 0; i < dsteps; i++) sink += ms_seaway_elevation(&sw, 10.0, 20.0, i * dt);
  double dir = (wall_now() - t0) / dsteps;
  printf("env_wave_elevation n=%d incremental_ns_per_stage=%.0f direct_ns_per_stage=%.0f "
         "speedup=%.1f\n", sw.n, inc * 1e9, dir * 1e9, dir / inc);

  static const double om[2] = {0.1, 3.0}, be[2] = {0.0, 3.14159265358979};
  static const double co[12] = {1e4, 2e4, 3e5, -1e4, 1e4, -3e5, 1e4, 2e4, 3e5, -1e4, 1e4, -3e5};
  ms_drift_table tab = {2, 2, om, be, co};
  ms_drift dr;
  if (ms_drift_init(&dr, &tab, &sw, NULL)) return 1;
  t0 = wall_now();
  for (int i = 0; i < steps; i++) {
    double f[3];
    ms_drift_slow(&dr, &ev, (steps + i) * dt, 0.3, f);
    sink += f[0];
  }
  printf("env_drift_slow n=%d ns_per_stage=%.0f\n", sw.n, (wall_now() - t0) / steps * 1e9);

  ms_wind_def nd = ms_wind_def_default();
  ms_wind wind;
  ms_wind_eval wev;
  if (ms_wind_init(&wind, &nd, NULL) || ms_wind_eval_init(&wev, &wind, 0.0, dt, NULL)) return 1;
  t0 = wall_now();
  for (int i = 0; i < steps; i++) sink += ms_wind_eval_speed(&wev, i * dt);
  inc = (wall_now() - t0) / steps;
  t0 = wall_now();
  for (int i = 0; i < dsteps; i++) sink += ms_wind_speed(&wind, i * dt);
  dir = (wall_now() - t0) / dsteps;
  printf("env_wind_speed n=%d incremental_ns_per_stage=%.0f direct_ns_per_stage=%.0f "
         "speedup=%.1f\n", wind.n, inc * 1e9, dir * 1e9, dir / inc);
  (void)sink;
  ms_wind_eval_free(&wev);
  ms_wind_free(&wind);
  ms_drift_free(&dr);
  ms_wave_eval_free(&ev);
  ms_seaway_free(&sw);
  return 0;
}
