/* mobshift run MOB.yaml: the Mobile Offshore Base of several modules, each on its DP
 * system, with drawbridges, connectors and relative sensors between neighbours, under a
 * supervisor (the default or a SHIFT one). Writes a time series per module and per joint,
 * the transition log and a summary per module, per bridge and for the MOB (its
 * air-operations uptime). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <mobshift/eval.h>
#include <mobshift/mobile_base.h>
#include <mobshift/shift_mob.h>

#include "commands.h"
#include "run_internal.h"
#include "eval/session_internal.h"

typedef struct mob_run {
  ms_mb_def mb;
  ms_mob_module_def md;
  ms_mob_env_def ed;
  ms_dp_def *dp;
  ms_scenario_def *scen;
  ms_mob_module *mod;
  ms_mob_env *env;
  ms_mb_system *sys;
  ms_world *w;
  ms_mb_handles h;
  ms_mb_output *o;
  sess_log log; /* the transition log's writer (the library's: the Python API's too) */
  int n;
  ms_dp_metrics *metrics[MS_MB_MAX_MODULES];
  table *tab;
  ms_cli_out mod_out[MS_MB_MAX_MODULES], joint_out[MS_MB_MAX_JOINTS], tr;
  ms_eval_mob_stats stats; /* the MOB's figures after the warm-up (the evaluation library's) */
  ms_eval_result *res;
} mob_run;

static void mob_free(mob_run *r) {
  for (int k = 0; k < MS_MB_MAX_MODULES; k++) {
    ms_cli_out_discard(&r->mod_out[k]);
    ms_dp_metrics_free(r->metrics[k]);
  }
  for (int j = 0; j < MS_MB_MAX_JOINTS; j++) ms_cli_out_discard(&r->joint_out[j]);
  ms_cli_out_discard(&r->tr);
  ms_world_free(r->w);
  ms_mb_system_free(r->sys);
  ms_mob_env_free(r->env);
  ms_mob_module_free(r->mod);
  free(r->dp);
  free(r->scen);
  free(r->tab);
  free(r->o);
  free(r->res);
}

/* The MOB file, its module file, the DP system, the environment and the scenario; 0 with
 * the messages printed on any error. */
static int read_inputs(const run_opts *o, mob_run *r) {
  ms_error err;
  ms_diags diags;
  ms_diags_init(&diags, 0);
  int ok = 0;
  r->mb = ms_mb_def_default();
  r->md = ms_mob_module_def_default();
  r->ed = ms_mob_env_def_default();
  *r->dp = ms_dp_def_default();
  *r->scen = ms_scenario_def_default();
  if (ms_mb_read(o->module, &r->mb, &diags, &err) != MS_OK) goto done;
  ms_diags_free(&diags);
  if (ms_mob_module_read(r->mb.module, &r->md, &diags, &err) != MS_OK) goto done;
  ms_diags_free(&diags);
  const char *dp_path = o->dp ? o->dp : r->mb.dp[0] ? r->mb.dp : r->md.dp;
  if (!dp_path[0]) {
    fprintf(stderr,
            "%s: no DP system: neither the MOB file nor its module %s has a `dp` key "
            "(give --dp FILE)\n",
            o->module, r->mb.module);
    ms_diags_free(&diags);
    return 0;
  }
  if (ms_dp_read(dp_path, r->dp, &diags, &err) != MS_OK) goto done;
  ms_diags_free(&diags);
  if (ms_mob_env_read(o->env, &r->ed, &diags, &err) != MS_OK) goto done;
  ms_diags_free(&diags);
  if (o->scenario && ms_scenario_read(o->scenario, r->scen, &diags, &err) != MS_OK) goto done;
  if (o->supervisor) {
    if (strlen(o->supervisor) >= sizeof r->mb.supervisor) {
      fprintf(stderr, "mobshift run: --supervisor: the path is longer than %zu characters\n",
              sizeof r->mb.supervisor - 1);
      ms_diags_free(&diags);
      return 0;
    }
    snprintf(r->mb.supervisor, sizeof r->mb.supervisor, "%s", o->supervisor);
  }
  ok = 1;
done:
  if (!ok) ms_cli_print_diags(&diags, &err);
  ms_diags_free(&diags);
  return ok;
}

/* ------------------------------------------------------------ files -- */

static void module_columns(table *t, const mob_run *r) {
  run_build_columns(t, r->dp, &r->md);
  run_col(t, "platform_mode", "-"), run_col(t, "in_mob", "-"), run_col(t, "arrived", "-");
  run_col3(t, "rel_error_x", "rel_error_y", "rel_error_psi", "", "m", "rad");
}

static void module_row(table *t, const ms_mb_output *o, int k) {
  run_fill_row(t, &o->module[k]);
  int n = t->n - 6;
  t->row[n++] = o->platform_mode[k], t->row[n++] = o->in_mob[k], t->row[n++] = o->arrived[k];
  for (int i = 0; i < 3; i++) t->row[n++] = o->rel_error[k][i];
}

static const char *const joint_header =
    "t[s],supervisor_mode[-],bridge_mode[-],usable[-],within[-],rel_longitudinal[m],"
    "rel_lateral[m],rel_vertical[m],rel_heading[rad],rel_speed[m/s],connector_mode[-],"
    "connector_force[N],connector_north[N],connector_east[N],extension_north[m],"
    "extension_east[m],relpos_x[m],relpos_y[m],relpos_psi[rad],relpos_valid[-]\n";

static void joint_row(FILE *f, const ms_mb_output *o, int j, double t) {
  const ms_mb_bridge_output *b = &o->bridge[j];
  const ms_mb_connector_output *c = &o->connector[j];
  fprintf(f,
          "%.10g,%d,%d,%d,%d,%.10g,%.10g,%.10g,%.10g,%.10g,%d,%.10g,%.10g,%.10g,%.10g,%.10g,"
          "%.10g,%.10g,%.10g,%d\n",
          t, o->mode, b->mode, b->usable, b->within, b->rel[0], b->rel[1], b->rel[2],
          b->rel_heading, b->rel_speed, c->mode, c->force, c->force_ned[0], c->force_ned[1],
          c->extension[0], c->extension[1], o->rel_meas[j][0], o->rel_meas[j][1],
          o->rel_meas[j][2], o->rel_valid[j]);
}

/* Every output this run may write in DIR (for the removal of a previous run's). */
static int output_names(const mob_run *r, char names[][48]) {
  int n = 0;
  for (int k = 0; k < r->n; k++)
    snprintf(names[n++], 48, "module_%s.csv", r->mb.modules[k].name);
  for (int j = 1; j <= MS_MB_MAX_JOINTS; j++) snprintf(names[n++], 48, "bridge_%d.csv", j);
  snprintf(names[n++], 48, "transitions.jsonl");
  snprintf(names[n++], 48, "summary.csv");
  return n;
}

static int open_outputs(const run_opts *o, mob_run *r) {
  char names[MS_MB_MAX_MODULES + MS_MB_MAX_JOINTS + 2][48];
  const char *list[MS_MB_MAX_MODULES + MS_MB_MAX_JOINTS + 2];
  int n = output_names(r, names);
  for (int i = 0; i < n; i++) list[i] = names[i];
  if (!ms_cli_make_dir("run", o->out) || !ms_cli_remove_stale("run", o->out, list, n)) return 0;
  module_columns(r->tab, r);
  for (int k = 0; k < r->n; k++) {
    char file[48];
    snprintf(file, sizeof file, "module_%s.csv", r->mb.modules[k].name);
    if (!ms_cli_out_open_in(&r->mod_out[k], "run", o->out, file)) return 0;
    run_write_header(r->mod_out[k].f, r->tab);
  }
  for (int j = 0; j + 1 < r->n; j++) {
    char file[48];
    snprintf(file, sizeof file, "bridge_%d.csv", j + 1);
    if (!ms_cli_out_open_in(&r->joint_out[j], "run", o->out, file)) return 0;
    fputs(joint_header, r->joint_out[j].f);
  }
  return ms_cli_out_open_in(&r->tr, "run", o->out, "transitions.jsonl");
}

static int outputs_ok(mob_run *r) {
  for (int k = 0; k < r->n; k++)
    if (r->mod_out[k].f && !ms_cli_out_ok(&r->mod_out[k], "run")) return 0;
  for (int j = 0; j + 1 < r->n; j++)
    if (r->joint_out[j].f && !ms_cli_out_ok(&r->joint_out[j], "run")) return 0;
  return !r->tr.f || ms_cli_out_ok(&r->tr, "run");
}

static int commit_outputs(mob_run *r) {
  for (int k = 0; k < r->n; k++)
    if (!ms_cli_out_commit(&r->mod_out[k], "run")) return 0;
  for (int j = 0; j + 1 < r->n; j++)
    if (!ms_cli_out_commit(&r->joint_out[j], "run")) return 0;
  return ms_cli_out_commit(&r->tr, "run");
}

/* --------------------------------------------------------- statistics -- */

static int write_summary(const run_opts *o, mob_run *r) {
  printf("%s: %d modules on DP in %s, scenario '%s': %.0f s simulated, dt %g s, seed %d\n",
         r->mb.name, r->n, r->ed.name, r->scen->name, ms_world_time(r->w), o->dt, r->ed.seed);
  printf("statistics after a warm-up of %.0f s (excluded)\n", o->warmup);
  ms_cli_out f;
  memset(&f, 0, sizeof f);
  if (o->out) {
    if (!ms_cli_out_open_in(&f, "run", o->out, "summary.csv")) return 0;
    fprintf(f.f, "metric,unit,value,note\n");
  }
  r->res->n_metrics = 0;
  ms_eval_mob_stats_metrics(&r->stats, &r->mb, r->res);
  for (int i = 0; i < r->res->n_metrics; i++) {
    const ms_eval_metric *m = &r->res->metrics[i];
    const char *note = sess_mob_note(m->name);
    printf("  %-34s %-4s %12.5g", m->name, m->unit, m->value);
    printf(note[0] ? "  %s\n" : "\n", note);
    if (f.f) {
      fprintf(f.f, "%s,%s,%.10g,", m->name, m->unit, m->value);
      run_csv_field(f.f, note);
      fputc('\n', f.f);
    }
  }
  for (int k = 0; k < r->n; k++) {
    ms_dp_summary sum;
    ms_dp_metrics_summary(r->metrics[k], &sum);
    metric m[16 + 3 * MS_DP_MAX_EVENTS];
    int nm = run_summary_metrics(&sum, m, (int)(sizeof m / sizeof m[0]));
    printf("module %s:\n", r->mb.modules[k].name);
    for (int i = 0; i < nm; i++) {
      if (!strcmp(m[i].name, "warmup")) continue;
      printf("  %-34s %-4s %12.5g", m[i].name, m[i].unit, m[i].value);
      printf(m[i].note[0] ? "  %s\n" : "\n", m[i].note);
      if (f.f) {
        fprintf(f.f, "%s.%s,%s,%.10g,", r->mb.modules[k].name, m[i].name, m[i].unit,
                m[i].value);
        run_csv_field(f.f, m[i].note);
        fputc('\n', f.f);
      }
    }
  }
  if (f.f) {
    fprintf(f.f, "warmup,s,%.10g,excluded from every statistic\n", o->warmup);
    return ms_cli_out_commit(&f, "run");
  }
  return 1;
}

/* ------------------------------------------------------------ the run -- */

static int time_loop(const run_opts *o, mob_run *r) {
  int last_pct = 0;
  double cpu0 = ms_cli_cpu_now();
  for (long k = 0; k <= o->n_steps; k++) {
    if (k > 0 && ms_world_step(r->w) != MS_OK) {
      fprintf(stderr, "mobshift run: at t=%.1f s: %s\n", ms_world_time(r->w),
              ms_world_error(r->w));
      return 1;
    }
    if (ms_mb_system_output(r->sys, r->w, &r->h, r->o) != MS_OK) {
      fprintf(stderr, "mobshift run: non-finite output at t=%g s\n", ms_world_time(r->w));
      return 1;
    }
    double t = ms_world_time(r->w);
    for (int m = 0; m < r->n; m++)
      if (ms_dp_metrics_add(r->metrics[m], &r->o->module[m]) != MS_OK) {
        fprintf(stderr, "mobshift run: out of memory for the statistics at t=%.1f s\n", t);
        return 1;
      }
    ms_eval_mob_stats_add(&r->stats, r->o, t);
    if (o->out && k % o->every == 0) {
      for (int m = 0; m < r->n; m++) {
        module_row(r->tab, r->o, m);
        run_write_row(r->mod_out[m].f, r->tab);
      }
      for (int j = 0; j + 1 < r->n; j++) joint_row(r->joint_out[j].f, r->o, j, t);
      if (!outputs_ok(r)) return 1;
    }
    if (ms_cli_signal()) return ms_cli_stopped("run", t, k, o->n_steps);
    if (!o->quiet)
      run_progress(k, o->n_steps, t, r->o->mode_name ? r->o->mode_name : "?", &last_pct);
  }
  if (!o->quiet) run_cpu_line(cpu0, ms_world_time(r->w));
  return 0;
}

int run_mob(const run_opts *o) {
  mob_run r;
  memset(&r, 0, sizeof r);
  r.dp = malloc(sizeof *r.dp);
  r.scen = malloc(sizeof *r.scen);
  r.tab = calloc(1, sizeof *r.tab);
  r.o = calloc(1, sizeof *r.o);
  r.res = calloc(1, sizeof *r.res);
  int rc = 1;
  ms_error err;
  if (!r.dp || !r.scen || !r.tab || !r.o || !r.res) {
    fprintf(stderr, "mobshift run: out of memory\n");
    goto done;
  }
  if (!read_inputs(o, &r)) goto done;
  r.n = r.mb.n_modules;
  ms_eval_mob_stats_init(&r.stats, r.n, o->warmup, o->dt);
  if (o->seed >= 0) r.ed.seed = (int)o->seed;
  if (!(o->warmup < o->duration)) {
    fprintf(stderr,
            "mobshift run: the warm-up (%g s) is not shorter than --duration (%g s): "
            "no sample would be counted\n",
            o->warmup, o->duration);
    rc = 2;
    goto done;
  }
  ms_dp_metrics_def mdef = ms_dp_metrics_def_default();
  mdef.warmup = o->warmup;
  if (ms_mob_module_create(&r.md, &r.mod, &err) || ms_mob_env_create(&r.ed, &r.env, &err) ||
      ms_shift_mb_system_create(&r.mb, r.mod, r.env, r.dp, r.scen, o->dt, &r.sys, &err)) {
    fprintf(stderr, "%s\n", err.message);
    goto done;
  }
  for (int k = 0; k < r.n; k++) {
    if (ms_dp_metrics_create(&mdef, &r.metrics[k], &err) != MS_OK) {
      fprintf(stderr, "%s\n", err.message);
      goto done;
    }
    run_mark_events(r.scen, r.dp, (double)o->n_steps * o->dt, r.metrics[k],
                    r.mb.modules[k].name);
  }
  ms_world_def wd = ms_mb_system_world_def(r.sys, (uint64_t)r.ed.seed);
  r.w = ms_world_create(ms_mb_system_model(r.sys), &wd, &err);
  if (!r.w || ms_mb_system_add(r.sys, r.w, &r.h, &err) != MS_OK) {
    fprintf(stderr, "mobshift run: %s\n", err.message);
    goto done;
  }
  if (o->out) {
    if (!open_outputs(o, &r)) goto done;
    r.log = (sess_log){r.tr.f, r.dp, &r.mb};
    ms_hooks hooks = {.after_transition = sess_log_mode_change, .user = &r.log};
    ms_world_set_hooks(r.w, &hooks);
  }
  if (ms_world_settle(r.w) != MS_OK) {
    fprintf(stderr, "mobshift run: at t=0: %s\n", ms_world_error(r.w));
    goto done;
  }
  rc = time_loop(o, &r);
  if (rc != 0) {
    if (rc > 128) commit_outputs(&r); /* a signal: the complete records stay */
    goto done;
  }
  ms_world_set_hooks(r.w, NULL);
  rc = 1;
  if (o->out && !commit_outputs(&r)) goto done;
  if (!write_summary(o, &r)) goto done;
  rc = 0;
done:
  mob_free(&r);
  return rc;
}
