/* A program outside mobshift that links the installed library (docs/install.md): reads
 * a module file and an environment file, builds the module's kernel system, steps it
 * and prints its low-frequency position at the end, in the format and columns of
 * `mobshift simulate`'s timeseries.csv (t[s], x[m], y[m], psi[rad]), so the two can be
 * compared line for line.
 *
 *   link_demo MODULE.yaml ENV.yaml [STEPS [DT]]     (default 20 steps of 0.5 s)
 *
 * Exit status: 0 ok, 1 a bad file or a failed step (file:line:col: message), 2 usage. */
#include <stdio.h>
#include <stdlib.h>

#include <mobshift/config.h>
#include <mobshift/mob.h>

typedef struct demo {
  ms_mob_module *mod;
  ms_mob_env *env;
  ms_mob_system *sys;
  ms_world *w;
  ms_cid c;
} demo;

static void demo_free(demo *d) {
  ms_world_free(d->w);
  ms_mob_system_free(d->sys);
  ms_mob_env_free(d->env);
  ms_mob_module_free(d->mod);
}

/* Reads both files; their diagnostics (file:line:col: message) on stderr. */
static int read_files(const char *module, const char *env, ms_mob_module_def *md,
                      ms_mob_env_def *ed) {
  ms_diags diags;
  ms_error err;
  ms_diags_init(&diags, 20);
  *md = ms_mob_module_def_default();
  *ed = ms_mob_env_def_default();
  int ok = ms_mob_module_read(module, md, &diags, &err) == MS_OK &&
           ms_mob_env_read(env, ed, &diags, &err) == MS_OK;
  if (!ok) {
    if (diags.count)
      ms_diags_print(&diags, stderr);
    else
      fprintf(stderr, "link_demo: %s\n", err.message);
  }
  ms_diags_free(&diags);
  return ok;
}

/* Compiles the definitions and makes a world holding one module at its initial state. */
static int build(demo *d, const ms_mob_module_def *md, const ms_mob_env_def *ed, double dt) {
  ms_error err;
  if (ms_mob_module_create(md, &d->mod, &err) || ms_mob_env_create(ed, &d->env, &err) ||
      ms_mob_system_create(d->mod, d->env, dt, &d->sys, &err)) {
    fprintf(stderr, "link_demo: %s\n", err.message);
    return 0;
  }
  ms_world_def wd = ms_mob_system_world_def(d->sys, (uint64_t)ed->seed);
  d->w = ms_world_create(ms_mob_system_model(d->sys), &wd, &err);
  if (!d->w || ms_mob_system_add_module(d->sys, d->w, &d->c, &err) ||
      ms_world_settle(d->w) != MS_OK) {
    fprintf(stderr, "link_demo: %s\n", d->w ? ms_world_error(d->w) : err.message);
    return 0;
  }
  return 1;
}

int main(int argc, char **argv) {
  if (argc < 3 || argc > 5) {
    fprintf(stderr, "usage: link_demo MODULE.yaml ENV.yaml [STEPS [DT]]\n");
    return 2;
  }
  long steps = argc > 3 ? strtol(argv[3], NULL, 10) : 20;
  double dt = argc > 4 ? strtod(argv[4], NULL) : 0.5;
  if (steps < 0 || !(dt > 0)) {
    fprintf(stderr, "link_demo: STEPS must be >= 0 and DT > 0\n");
    return 2;
  }
  ms_mob_module_def md;
  ms_mob_env_def ed;
  if (!read_files(argv[1], argv[2], &md, &ed)) return 1;
  demo d = {0};
  int ok = build(&d, &md, &ed, dt);
  for (long k = 0; ok && k < steps; k++)
    if (ms_world_step(d.w) != MS_OK) {
      fprintf(stderr, "link_demo: %s\n", ms_world_error(d.w));
      ok = 0;
    }
  ms_mob_output o;
  if (ok && ms_mob_system_output(d.sys, d.w, d.c, &o) == MS_OK)
    printf("t[s],x[m],y[m],psi[rad]\n%.10g,%.10g,%.10g,%.10g\n", o.t, o.eta[0], o.eta[1],
           o.eta[2]);
  else
    ok = 0;
  demo_free(&d);
  return ok ? 0 : 1;
}
