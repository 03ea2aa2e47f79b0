/* mobshift plot and view: reading a run directory and the model it was made from. */
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "see_internal.h"

static int is_file(const char *path) {
  struct stat st;
  return stat(path, &st) == 0 && S_ISREG(st.st_mode);
}

static int by_name(const void *a, const void *b) {
  return strcmp(*(char *const *)a, *(char *const *)b);
}

/* The names NAME of dir's files prefixNAME.csv, sorted (bridge_10 after bridge_9 is not
 * needed: at most 4 joints), into names; their count. */
static int list_csv(const char *dir, const char *prefix, char names[][32], int max) {
  DIR *d = opendir(dir);
  if (!d) return 0;
  char *found[16];
  int n = 0;
  size_t lp = strlen(prefix);
  struct dirent *e;
  while ((e = readdir(d)) && n < 16) {
    size_t len = strlen(e->d_name);
    if (len > lp + 4 && !strncmp(e->d_name, prefix, lp) &&
        !strcmp(e->d_name + len - 4, ".csv") && len - lp - 4 < 32)
      found[n++] = strdup(e->d_name);
  }
  closedir(d);
  qsort(found, (size_t)n, sizeof found[0], by_name);
  int k = 0;
  for (int i = 0; i < n; i++) {
    if (found[i] && k < max) {
      size_t len = strlen(found[i]);
      snprintf(names[k++], 32, "%.*s", (int)(len - lp - 4), found[i] + lp);
    }
    free(found[i]);
  }
  return k;
}

static int read_table(const char *cmd, const char *path, ms_run_table *t) {
  ms_error err;
  if (ms_run_table_read(path, t, &err) == MS_OK) {
    if (ms_run_table_col(t, "t") == 0 && t->n_rows >= 2) return 1;
    ms_run_table_free(t);
    fprintf(stderr, "%s:1:1: no time column t[s] first, or fewer than 2 rows\n", path);
    return 0;
  }
  (void)cmd;
  fprintf(stderr, "%s\n", err.message);
  return 0;
}

/* The warm-up the summary's statistics start after: its warmup row, else the last time
 * less the samples it counted (a MOB's summary has no warmup row). */
static double summary_warmup(const char *dir, const ms_run_table *t) {
  char path[MS_CLI_PATH_MAX + 16], line[512];
  snprintf(path, sizeof path, "%s/summary.csv", dir);
  FILE *f = fopen(path, "r");
  if (!f) return 0.0;
  double warmup = -1, samples = -1, transit = 0;
  while (fgets(line, sizeof line, f)) {
    char name[128], unit[16];
    double v;
    if (sscanf(line, "%127[^,],%15[^,],%lf", name, unit, &v) != 3) continue;
    const char *dot = strrchr(name, '.');
    const char *base = dot ? dot + 1 : name;
    if (!strcmp(name, "warmup")) warmup = v;
    if (!strcmp(base, "samples") && samples < 0) samples = v;
    if (!strcmp(base, "transit_samples") && transit == 0) transit = v;
  }
  fclose(f);
  if (warmup >= 0) return warmup;
  if (samples < 1) return 0.0;
  double t0 = ms_run_table_at(t, 0, 0), dt = ms_run_table_at(t, 1, 0) - t0;
  double t_end = ms_run_table_at(t, t->n_rows - 1, 0);
  double w = t_end - (samples + transit - 1) * dt;
  return w > 0 ? w : 0.0;
}

int see_run_read(const char *cmd, const char *dir, see_run *r) {
  snprintf(r->dir, sizeof r->dir, "%s", dir);
  char path[MS_CLI_PATH_MAX];
  if (!ms_cli_path_join(cmd, path, sizeof path, dir, "timeseries.csv")) return 0;
  if (is_file(path)) {
    r->n_modules = 1;
    snprintf(r->module_csv[0], sizeof r->module_csv[0], "%s", path);
  } else {
    r->is_mob = 1;
    r->n_modules = list_csv(dir, "module_", r->module_name, SEE_MAX_MODULES);
    r->n_bridges = list_csv(dir, "bridge_", r->bridge_name, SEE_MAX_BRIDGES);
    for (int k = 0; k < r->n_modules; k++)
      snprintf(r->module_csv[k], sizeof r->module_csv[k], "%s/module_%s.csv", dir,
               r->module_name[k]);
    for (int j = 0; j < r->n_bridges; j++) {
      snprintf(r->bridge_csv[j], sizeof r->bridge_csv[j], "%s/bridge_%s.csv", dir,
               r->bridge_name[j]);
      char n[32];
      snprintf(n, sizeof n, "bridge_%.24s", r->bridge_name[j]);
      memcpy(r->bridge_name[j], n, sizeof n);
    }
  }
  if (r->n_modules == 0) {
    fprintf(stderr, "mobshift %s: %s holds no run (no timeseries.csv, no module_NAME.csv)\n",
            cmd, dir);
    return 0;
  }
  for (int k = 0; k < r->n_modules; k++)
    if (!read_table(cmd, r->module_csv[k], &r->modules[k])) return 0;
  for (int j = 0; j < r->n_bridges; j++)
    if (!read_table(cmd, r->bridge_csv[j], &r->bridges[j])) return 0;
  if (!ms_cli_path_join(cmd, path, sizeof path, dir, "transitions.jsonl")) return 0;
  ms_error err;
  if (is_file(path) && ms_run_events_read(path, &r->events, &r->n_events, &err) != MS_OK) {
    fprintf(stderr, "%s\n", err.message);
    return 0;
  }
  r->warmup = summary_warmup(dir, &r->modules[0]);
  return 1;
}

/* A MOB file's module order replaces the sorted one (m10 after m9). */
static void order_modules(see_run *r) {
  for (int i = 0; i < r->mb.n_modules && i < r->n_modules; i++)
    for (int k = i; k < r->n_modules; k++)
      if (!strcmp(r->module_name[k], r->mb.modules[i].name) && k != i) {
        char n[32], c[MS_CLI_PATH_MAX];
        ms_run_table t = r->modules[i];
        memcpy(n, r->module_name[i], 32), memcpy(c, r->module_csv[i], sizeof c);
        memcpy(r->module_name[i], r->module_name[k], 32);
        memcpy(r->module_csv[i], r->module_csv[k], sizeof c);
        r->modules[i] = r->modules[k];
        memcpy(r->module_name[k], n, 32), memcpy(r->module_csv[k], c, sizeof c);
        r->modules[k] = t;
      }
}

static int read_model(const char *model, see_run *r, ms_diags *diags, ms_error *err) {
  char kind[32];
  ms_yaml_file_kind(model, kind, sizeof kind);
  const char *module = model, *dp = NULL;
  if (!strcmp(kind, "mob")) {
    r->mb = ms_mb_def_default();
    if (ms_mb_read(model, &r->mb, diags, err) != MS_OK) return 0;
    r->has_mb = 1;
    module = r->mb.module;
    if (r->mb.dp[0]) dp = r->mb.dp;
    order_modules(r);
  }
  r->md = ms_mob_module_def_default();
  ms_diags_free(diags);
  if (ms_mob_module_read(module, &r->md, diags, err) != MS_OK) return 0;
  if (!dp && r->md.dp[0]) dp = r->md.dp;
  r->has_model = 1;
  if (!dp) return 1;
  r->dp = malloc(sizeof *r->dp);
  if (!r->dp) return snprintf(err->message, sizeof err->message, "out of memory"), 0;
  *r->dp = ms_dp_def_default();
  ms_diags_free(diags);
  return ms_dp_read(dp, r->dp, diags, err) == MS_OK;
}

int see_model_read(const char *cmd, const char *model, const char *env, see_run *r) {
  ms_diags diags;
  ms_error err;
  ms_diags_init(&diags, 0);
  memset(&err, 0, sizeof err);
  int ok = 1;
  if (model && !(ok = read_model(model, r, &diags, &err))) ms_cli_print_diags(&diags, &err);
  ms_diags_free(&diags);
  if (ok && env) {
    r->ed = ms_mob_env_def_default();
    if (ms_mob_env_read(env, &r->ed, &diags, &err) != MS_OK) {
      ms_cli_print_diags(&diags, &err);
      ok = 0;
    } else {
      r->has_env = 1;
    }
    ms_diags_free(&diags);
  }
  (void)cmd;
  return ok;
}

void see_run_free(see_run *r) {
  if (!r) return;
  for (int k = 0; k < SEE_MAX_MODULES; k++) ms_run_table_free(&r->modules[k]);
  for (int j = 0; j < SEE_MAX_BRIDGES; j++) ms_run_table_free(&r->bridges[j]);
  free(r->events);
  free(r->dp);
}
