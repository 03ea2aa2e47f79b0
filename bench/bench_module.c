/* Module benchmark (issue #4): one MOB module (models/mob/module.yaml plus a fourth
 * point), 50 frequencies x 12 directions of sea state 5, wind gusts with 200 harmonics,
 * slow drift on, WF motion at 4 points, held by a spring; 3 hours at dt = 0.5 s through
 * the kernel, with the full output record (WF motion and points) every step and no
 * file output. Prints
 *   module realtime_factor=... wall_s=... us_per_step=... cpu_s=... allocs_in_steps=...
 * and the same run without the WF motion as module_no_wf (for the cost breakdown).
 * realtime_factor and us_per_step are per CPU second of this process. */
#include <stdio.h>
#include <string.h>
#include <time.h>

#include <mobshift/mob.h>

#include "alloc_count.h"
#include "bench_clock.h"

/* One 3-hour run; wf = 0 leaves out the wave-frequency motion (LF and points only). */
static int run(int wf) {
  ms_error err;
  ms_mob_module_def md = ms_mob_module_def_default();
  ms_mob_env_def ed = ms_mob_env_def_default();
  if (ms_mob_module_read(MS_SOURCE_DIR "/models/mob/module.yaml", &md, NULL, &err) ||
      ms_mob_env_read(MS_SOURCE_DIR "/models/mob/env-ss5.yaml", &ed, NULL, &err)) {
    fprintf(stderr, "bench_module: %s\n", err.message);
    return 1;
  }
  md.n_points = 4;
  snprintf(md.points[3].name, sizeof md.points[3].name, "runway_end");
  md.points[3].position[0] = 140, md.points[3].position[1] = 90;
  md.points[3].position[2] = -30;
  md.station.spring[0] = 1.2e6, md.station.spring[1] = 1.7e6, md.station.spring[2] = 1.5e10;
  md.slow_drift = 1, md.wave_frequency = wf;
  ed.waves.frequencies = 50, ed.waves.directions = 12, ed.wind.harmonics = 200;

  ms_mob_module *mod = NULL;
  ms_mob_env *env = NULL;
  ms_mob_system *sys = NULL;
  if (ms_mob_module_create(&md, &mod, &err) || ms_mob_env_create(&ed, &env, &err) ||
      ms_mob_system_create(mod, env, 0.5, &sys, &err)) {
    fprintf(stderr, "bench_module: %s\n", err.message);
    return 1;
  }
  ms_world_def wd = ms_mob_system_world_def(sys, 1);
  ms_world *w = ms_world_create(ms_mob_system_model(sys), &wd, &err);
  ms_cid c;
  if (!w || ms_mob_system_add_module(sys, w, &c, &err) || ms_world_settle(w)) {
    fprintf(stderr, "bench_module: setup failed\n");
    return 1;
  }
  const long steps = 21600; /* 3 h at 0.5 s */
  ms_mob_output o;
  double sink = 0;
  long a0 = ms_bench_allocs;
  ms_bench_counting = 1;
  double c0 = cpu_now(), t0 = wall_now();
  for (long k = 0; k < steps; k++) {
    if (ms_world_step(w) != MS_OK) {
      fprintf(stderr, "bench_module: %s\n", ms_world_error(w));
      return 1;
    }
    ms_mob_system_output(sys, w, c, &o);
    sink += o.point_pos[3][2] + o.zeta;
  }
  double cpu = cpu_now() - c0, wall = wall_now() - t0;
  ms_bench_counting = 0;
  long allocs = ms_bench_allocs - a0;
  printf(
      "%s realtime_factor=%.3g wall_s=%.3f us_per_step=%.2f cpu_s=%.3f "
      "components=%d wf_components=%d harmonics=%d points=%d allocs_in_steps=%ld "
      "checksum=%.6e\n",
      wf ? "module" : "module_no_wf", ms_world_time(w) / cpu, wall, cpu / (double)steps * 1e6,
      cpu, env->seaway.n, ms_mob_system_wf_components(sys), env->wind.n, md.n_points, allocs,
      sink);
  ms_world_free(w);
  ms_mob_system_free(sys);
  ms_mob_env_free(env);
  ms_mob_module_free(mod);
  return 0;
}

int main(void) {
  if (run(1)) return 1;
  return run(0);
}
