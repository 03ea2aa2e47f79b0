/* mobshift check: validates configuration files against the schema of their `kind:`,
 * and prints schemas as documentation. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <mobshift/config.h>
#include <mobshift/dp.h>
#include <mobshift/eval.h>
#include <mobshift/mob.h>
#include <mobshift/mobile_base.h>
#include <mobshift/shift_mob.h>
#include <mobshift/shift_dp.h>

#include "commands.h"
#include "schemas.h"

static void check_usage(FILE *out) {
  fprintf(out,
          "usage: mobshift check [--max-errors N] FILE...\n"
          "       mobshift check --schema KIND\n"
          "       mobshift check --list\n\n"
          "Validates configuration files. Each file's top-level `kind:` key selects its\n"
          "schema; every error is printed as FILE:LINE:COL: key.path: message. Each file\n"
          "gets every check `simulate` and `run` would make of it (a module's hull data and\n"
          "DP system, a MOB built whole). A scenario given beside a module, a DP system or\n"
          "a MOB is also checked against it, as `run` would take the two together (the\n"
          "devices, modules and commands it names): one-module scenarios against module\n"
          "and DP files, MOB scenarios against MOB files.\n"
          "What a file refers to is checked too, with the referring key's FILE:LINE:COL:\n"
          "a module's hull data (it exists and reads) and DP system, a DP system's\n"
          "controller plug-in or SHIFT program, a MOB's module, DP system and supervisor,\n"
          "and a test plan's (`kind: plan`) design, scenario and environment files, each\n"
          "checked as that file alone, then read as `plan run` reads them.\n\n"
          "options:\n"
          "  --max-errors N  errors shown per file (default %d)\n"
          "  --schema KIND   print the schema of KIND as Markdown documentation\n"
          "  --list          list the known kinds\n"
          "  -h, --help      this help\n\n"
          "Every option also as --opt=value.\n"
          "exit status: 0 all files valid; 1 a file has errors; 2 usage error.\n",
          MS_DIAGS_DEFAULT_LIMIT);
}

static void kinds_list(char *buf, size_t n) {
  size_t k = 0;
  buf[0] = '\0';
  for (int i = 0; i < ms_cli_n_schemas && k + 1 < n; i++) {
    int w = snprintf(buf + k, n - k, "%s%s", i ? ", " : "", ms_cli_schemas[i].kind);
    if (w < 0) break;
    k += (size_t)w;
  }
  if (k + 1 < n) snprintf(buf + k, n - k, ", plan"); /* read by the evaluation toolbox */
}

/* ------------------------------------------------------------ references -- */

/* Why path cannot be read as a file (what: "a YAML file"), into why; 0 when it can. The
 * words are the readers' (ms_yaml_doc_open_file), so a message reads the same wherever
 * the file is refused. */
static int unreadable(const char *path, const char *what, char *why, size_t n) {
  struct stat st;
  const char *is = NULL;
  if (stat(path, &st) != 0) return snprintf(why, n, "cannot open: %s", strerror(errno)), 1;
  if (S_ISDIR(st.st_mode))
    is = "a directory";
  else if (S_ISFIFO(st.st_mode))
    is = "a FIFO (named pipe)";
  else if (S_ISCHR(st.st_mode))
    is = "a character device";
  else if (!S_ISREG(st.st_mode))
    is = "not a regular file";
  if (is) return snprintf(why, n, "is %s, expected %s", is, what), 1;
  if (access(path, R_OK) != 0) return snprintf(why, n, "cannot open: %s", strerror(errno)), 1;
  return 0;
}

/* The file that key (a path from the root: "dp", "designs[1].file") of file names must
 * exist and read: else a diagnostic at the key's value, "FILE:LINE:COL: key: TARGET:
 * cannot open: why", and 1. The readers resolve target against file already. */
static int check_reference(ms_diags *d, const char *file, const char *key, const char *target,
                           const char *what) {
  char why[256];
  if (!unreadable(target, what, why, sizeof why)) return 0;
  ms_yaml_doc *doc = NULL;
  int line = 0, col = 0;
  if (ms_yaml_doc_open_file(&doc, file, NULL, NULL) == MS_OK) {
    const ms_yaml_node *n = ms_yaml_node_get(ms_yaml_doc_root(doc), key);
    if (n) line = ms_yaml_node_line(n), col = ms_yaml_node_col(n);
  }
  ms_yaml_doc_close(doc);
  ms_diags_add(d, MS_ERR_SCHEMA, file, line, col, "%s: %s: %s", key, target, why);
  return 1;
}

/* The DP system compiled as `mobshift run` compiles it (its default step, a calm sea
 * and the default scenario): the devices' own checks, the observer and controller from
 * the module's M and D, the allocation, a plug-in loaded or a SHIFT program lowered.
 * Returns 1 on an error. */
static int compile_dp(const ms_mob_module_def *md, const ms_dp_def *dp,
                      const ms_scenario_def *scen, ms_diags *d) {
  ms_error err;
  ms_error_clear(&err);
  ms_mob_env_def ed = ms_mob_env_def_default();
  ms_scenario_def *sc = malloc(sizeof *sc);
  if (!sc) return ms_diags_add(d, MS_ERR_NOMEM, dp->source, 0, 0, "out of memory"), 1;
  *sc = scen ? *scen : ms_scenario_def_default();
  ms_mob_module *mod = NULL;
  ms_mob_env *env = NULL;
  ms_dp_system *sys = NULL;
  int bad = 0;
  if (ms_mob_module_create(md, &mod, &err) != MS_OK ||
      ms_mob_env_create(&ed, &env, &err) != MS_OK ||
      ms_shift_dp_system_create(mod, env, dp, sc, 0.5, &sys, &err) != MS_OK) {
    ms_diags_add(d, err.status, NULL, -1, 0, "%s", err.message);
    bad = 1;
  }
  ms_dp_system_free(sys);
  ms_mob_env_free(env);
  ms_mob_module_free(mod);
  free(sc);
  return bad;
}

/* A DP file checked alone is compiled against a stand-in module (no hull: 1e8 kg, yaw
 * inertia 1e11 kg m^2, light damping) holding the points its position references name;
 * the module's own M, D and points are checked when the module file is (its `dp` key).
 * Returns 1 on an error. */
static int compile_dp_alone(const ms_dp_def *dp, const ms_scenario_def *scen, ms_diags *d) {
  ms_mob_module_def *md = malloc(sizeof *md);
  if (!md) return ms_diags_add(d, MS_ERR_NOMEM, dp->source, 0, 0, "out of memory"), 1;
  *md = ms_mob_module_def_default();
  snprintf(md->name, sizeof md->name, "stand-in module");
  snprintf(md->source, sizeof md->source, "(stand-in module of mobshift check)");
  md->mass = 1e8, md->inertia_z = 1e11;
  md->damping[0] = 1e5, md->damping[4] = 1e5, md->damping[8] = 1e9;
  md->wind.area_frontal = 1000, md->wind.area_lateral = 1000, md->wind.length = 100;
  md->wind.n_coef = 2;
  md->wind.coef[1].angle_deg = 180;
  for (int i = 0; i < dp->n_posrefs; i++) {
    int known = 0;
    for (int q = 0; q < md->n_points; q++)
      known |= !strcmp(md->points[q].name, dp->posrefs[i].point);
    if (!known && md->n_points < MS_MOB_MAX_POINTS)
      snprintf(md->points[md->n_points++].name, sizeof md->points[0].name, "%s",
               dp->posrefs[i].point);
  }
  int bad = compile_dp(md, dp, scen, d);
  free(md);
  return bad;
}

/* The module's DP system file (its `dp` key), read and compiled as `mobshift run` does
 * it (the position references' points looked up in the module). Returns 1 on an error. */
static int check_module_dp(const ms_mob_module_def *md, const ms_scenario_def *scen,
                           ms_diags *d) {
  ms_error err;
  ms_dp_def *dp = malloc(sizeof *dp);
  if (!dp) return ms_diags_add(d, MS_ERR_NOMEM, md->source, 0, 0, "out of memory"), 1;
  *dp = ms_dp_def_default();
  int bad = check_reference(d, md->source, "dp", md->dp, "a YAML file") ||
            ms_dp_read(md->dp, dp, d, &err) != MS_OK;
  if (!bad) bad = compile_dp(md, dp, scen, d);
  free(dp);
  return bad;
}

/* A MOB file built as `mobshift run` builds it (calm sea, the default scenario, its
 * supervisor): the module file and its DP system read and compiled, the points the
 * bridges and the runway name, the joints' definitions. Returns 1 on an error. */
static int check_mob(const char *path, const ms_scenario_def *scen, ms_diags *d) {
  ms_error err;
  ms_error_clear(&err);
  ms_mb_def *mb = malloc(sizeof *mb);
  ms_mob_module_def *md = malloc(sizeof *md);
  ms_dp_def *dp = malloc(sizeof *dp);
  ms_scenario_def *sc = malloc(sizeof *sc);
  int bad = 1;
  ms_mob_module *mod = NULL;
  ms_mob_env *env = NULL;
  ms_mb_system *sys = NULL;
  if (!mb || !md || !dp || !sc) {
    ms_diags_add(d, MS_ERR_NOMEM, path, 0, 0, "out of memory");
    goto done;
  }
  *mb = ms_mb_def_default(), *md = ms_mob_module_def_default(), *dp = ms_dp_def_default();
  *sc = scen ? *scen : ms_scenario_def_default();
  ms_mob_env_def ed = ms_mob_env_def_default();
  if (ms_mb_read(path, mb, d, &err) != MS_OK ||
      check_reference(d, path, "module", mb->module, "a YAML file") ||
      (mb->supervisor[0] &&
       check_reference(d, path, "supervisor", mb->supervisor, "a SHIFT file")) ||
      ms_mob_module_read(mb->module, md, d, &err) != MS_OK)
    goto done;
  const char *dp_path = mb->dp[0] ? mb->dp : md->dp;
  if (!dp_path[0]) {
    ms_diags_add(d, MS_ERR_SCHEMA, path, 0, 0, "no DP system: neither the MOB file nor its module has a `dp` key");
    goto done;
  }
  if (check_reference(d, mb->dp[0] ? path : md->source, "dp", dp_path, "a YAML file") ||
      ms_dp_read(dp_path, dp, d, &err) != MS_OK)
    goto done;
  if (ms_mob_module_create(md, &mod, &err) != MS_OK || ms_mob_env_create(&ed, &env, &err) != MS_OK ||
      ms_shift_mb_system_create(mb, mod, env, dp, sc, 0.5, &sys, &err) != MS_OK) {
    ms_diags_add(d, err.status, NULL, -1, 0, "%s", err.message);
    goto done;
  }
  bad = 0;
done:
  ms_mb_system_free(sys);
  ms_mob_env_free(env);
  ms_mob_module_free(mod);
  free(mb), free(md), free(dp), free(sc);
  return bad;
}

/* Every kind runs its whole reader after the schema pass, so that check accepts exactly
 * what simulate and run accept: the semantic and physical checks with positions (module:
 * points, mass and damping matrices, the hull data loaded as the module will load it;
 * environment: sea state, current table, solitons; dp_system: unique device names,
 * buses, the plug-in; scenario: commands in time order), then the compile step that
 * simulate and run call next (ms_mob_module_create, ms_mob_env_create), and for a module
 * its DP system file. Returns 1 on an error. */
static int check_semantics(const char *path, const ms_cli_schema *row, ms_diags *d) {
  ms_error err;
  ms_error_clear(&err);
  int bad = 0;
  if (row->schema == &ms_dp_schema) {
    ms_dp_def *def = malloc(sizeof *def);
    if (!def) return ms_diags_add(d, MS_ERR_NOMEM, path, 0, 0, "out of memory"), 1;
    *def = ms_dp_def_default();
    bad = ms_dp_read(path, def, d, &err) != MS_OK;
    if (!bad) bad = compile_dp_alone(def, NULL, d);
    free(def);
  } else if (row->schema == &ms_scenario_schema) {
    ms_scenario_def *def = malloc(sizeof *def);
    if (!def) return ms_diags_add(d, MS_ERR_NOMEM, path, 0, 0, "out of memory"), 1;
    *def = ms_scenario_def_default();
    bad = ms_scenario_read(path, def, d, &err) != MS_OK;
    free(def);
  } else if (row->schema == &ms_mob_module_schema) {
    ms_mob_module_def *def = malloc(sizeof *def);
    if (!def) return ms_diags_add(d, MS_ERR_NOMEM, path, 0, 0, "out of memory"), 1;
    *def = ms_mob_module_def_default();
    bad = ms_mob_module_read(path, def, d, &err) != MS_OK;
    ms_mob_module *m = NULL;
    if (!bad && ms_mob_module_create(def, &m, &err) != MS_OK) {
      ms_diags_add(d, err.status, NULL, -1, 0, "%s", err.message);
      bad = 1;
    }
    ms_mob_module_free(m);
    if (!bad && def->dp[0]) bad = check_module_dp(def, NULL, d);
    free(def);
  } else if (row->schema == &ms_mb_schema) {
    bad = check_mob(path, NULL, d);
  } else if (row->schema == &ms_mob_env_schema) {
    ms_mob_env_def *def = malloc(sizeof *def);
    if (!def) return ms_diags_add(d, MS_ERR_NOMEM, path, 0, 0, "out of memory"), 1;
    *def = ms_mob_env_def_default();
    bad = ms_mob_env_read(path, def, d, &err) != MS_OK;
    ms_mob_env *e = NULL;
    if (!bad && ms_mob_env_create(def, &e, &err) != MS_OK) {
      ms_diags_add(d, err.status, NULL, -1, 0, "%s", err.message);
      bad = 1;
    }
    ms_mob_env_free(e);
    free(def);
  }
  return bad;
}

static int check_file(const char *path, int max_errors, int quiet_ok);

/* A file a plan names, at key (designs[0].file, ...): it must exist (the plan's reader
 * said so already) and pass its own checks, said above; else a diagnostic at the key
 * that points at them. A file named twice is checked once. Returns 1 on an error. */
static int check_plan_file(ms_diags *d, const char *plan, const char *key, const char *file,
                           char (*seen)[512], int *n_seen, int max_errors) {
  if (!file[0]) return 0; /* a scenario "": station keeping at the origin */
  for (int i = 0; i < *n_seen; i++)
    if (!strcmp(seen[i], file)) return 0;
  snprintf(seen[(*n_seen)++], 512, "%s", file);
  if (check_reference(d, plan, key, file, "a YAML file")) return 1;
  if (!check_file(file, max_errors, 1)) return 0;
  ms_yaml_doc *doc = NULL;
  int line = 0, col = 0;
  if (ms_yaml_doc_open_file(&doc, plan, NULL, NULL) == MS_OK) {
    const ms_yaml_node *n = ms_yaml_node_get(ms_yaml_doc_root(doc), key);
    if (n) line = ms_yaml_node_line(n), col = ms_yaml_node_col(n);
  }
  ms_yaml_doc_close(doc);
  ms_diags_add(d, MS_ERR_SCHEMA, plan, line, col, "%s: %s has errors (above)", key, file);
  return 1;
}

/* A test plan: its own checks (names, kinds of the files, overrides, grids), then every
 * file it names checked as that file alone, then every file read as the runner reads it
 * (the overrides applied), as `mobshift plan run` would before its first case. */
static int check_plan(const char *path, ms_diags *d, int max_errors) {
  ms_eval_plan *plan = NULL;
  ms_error err;
  ms_error_clear(&err);
  if (ms_eval_plan_load(path, &plan, d, &err) != MS_OK) {
    if (d->count == 0) ms_diags_add(d, err.status, NULL, -1, 0, "%s", err.message);
    return 1;
  }
  const ms_eval_plan_def *def = ms_eval_plan_def_of(plan);
  enum {
    MAX_FILES = 2 * MS_EVAL_MAX_DESIGNS + MS_EVAL_MAX_SCENARIOS + MS_EVAL_MAX_ENVIRONMENTS
  };
  char(*seen)[512] = calloc(MAX_FILES, sizeof *seen);
  int n_seen = 0, bad = 0;
  char key[64];
  for (int i = 0; seen && i < def->n_designs; i++) {
    snprintf(key, sizeof key, "designs[%d].file", i);
    bad |= check_plan_file(d, path, key, def->designs[i].file, seen, &n_seen, max_errors);
    snprintf(key, sizeof key, "designs[%d].dp", i);
    bad |= check_plan_file(d, path, key, def->designs[i].dp, seen, &n_seen, max_errors);
  }
  for (int i = 0; seen && i < def->n_scenarios; i++) {
    snprintf(key, sizeof key, "scenarios[%d].file", i);
    bad |= check_plan_file(d, path, key, def->scenarios[i].file, seen, &n_seen, max_errors);
  }
  for (int i = 0; seen && i < def->n_environments; i++) {
    snprintf(key, sizeof key, "environments[%d].file", i);
    bad |= check_plan_file(d, path, key, def->environments[i].file, seen, &n_seen, max_errors);
  }
  if (!seen) bad = 1, ms_diags_add(d, MS_ERR_NOMEM, path, 0, 0, "out of memory");
  free(seen);
  ms_eval_runner *runner = NULL;
  if (!bad && ms_eval_runner_create(plan, &runner, &err) != MS_OK) {
    ms_diags_add(d, err.status, NULL, -1, 0, "%s", err.message);
    bad = 1;
  }
  ms_eval_runner_free(runner);
  ms_eval_plan_free(plan);
  return bad;
}

/* Checks one file; returns 0 if valid, 1 otherwise. Diagnostics go to stderr, "FILE: ok"
 * to stdout unless quiet_ok. */
static int check_file(const char *path, int max_errors, int quiet_ok) {
  ms_diags d;
  ms_diags_init(&d, max_errors);
  ms_yaml_doc *doc = NULL;
  int bad = 1;
  if (ms_yaml_doc_open_file(&doc, path, &d, NULL) != MS_OK) goto done;

  const ms_yaml_node *root = ms_yaml_doc_root(doc);
  char kinds[512];
  kinds_list(kinds, sizeof kinds);
  if (ms_yaml_node_type(root) != MS_YAML_MAPPING) {
    ms_diags_add(&d, MS_ERR_SCHEMA, path, ms_yaml_node_line(root), ms_yaml_node_col(root),
                 "expected a mapping with a top-level key 'kind' (one of %s)", kinds);
    goto done;
  }
  const ms_yaml_node *kn = ms_yaml_node_lookup(root, "kind");
  const char *kind =
      ms_yaml_node_type(kn) == MS_YAML_SCALAR ? ms_yaml_node_text(kn, NULL) : NULL;
  if (!kn) {
    ms_diags_add(&d, MS_ERR_SCHEMA, path, ms_yaml_node_line(root), ms_yaml_node_col(root),
                 "missing top-level key 'kind' (one of %s)", kinds);
    goto done;
  }
  if (kind && !strcmp(kind, "plan")) {
    bad = check_plan(path, &d, max_errors);
    goto done;
  }
  const ms_cli_schema *row = ms_cli_schema_find(kind);
  if (!row) {
    ms_diags_add(&d, MS_ERR_SCHEMA, path, ms_yaml_node_line(kn), ms_yaml_node_col(kn),
                 "kind: unknown kind '%.60s' (one of %s)", kind ? kind : "", kinds);
    goto done;
  }
  void *obj = calloc(1, row->schema->size);
  if (!obj) {
    ms_diags_add(&d, MS_ERR_NOMEM, path, 0, 0, "out of memory");
    goto done;
  }
  if (ms_config_read_doc(row->schema, doc, obj, &d, NULL) == MS_OK) bad = 0;
  ms_config_free(row->schema, obj);
  free(obj);
  if (!bad) bad = check_semantics(path, row, &d);

done:
  if (bad) {
    ms_diags_print(&d, stderr);
    fprintf(stderr, "%s: %d error%s\n", path, d.total, d.total == 1 ? "" : "s");
  } else if (!quiet_ok) {
    printf("%s: ok\n", path);
  }
  ms_diags_free(&d);
  ms_yaml_doc_close(doc);
  return bad;
}

/* Scenarios checked beside the files of a system (a module with its DP system, a DP
 * system, a MOB) are checked against each of them as `mobshift run` would take them
 * together: the devices, modules and commands they name. Returns 1 on an error. */
static int cross_check(char **files, int n, int max_errors) {
  char(*kinds)[32] = calloc((size_t)n, sizeof *kinds);
  if (!kinds) return 1;
  for (int i = 0; i < n; i++) ms_yaml_file_kind(files[i], kinds[i], sizeof kinds[i]);
  int bad = 0;
  for (int i = 0; i < n; i++) {
    if (strcmp(kinds[i], "scenario")) continue;
    ms_scenario_def *sc = malloc(sizeof *sc);
    if (!sc) {
      free(kinds);
      return 1;
    }
    *sc = ms_scenario_def_default();
    ms_error err;
    ms_error_clear(&err);
    if (ms_scenario_read(files[i], sc, NULL, &err) != MS_OK) {
      free(sc);
      continue; /* already said */
    }
    for (int j = 0; j < n; j++) {
      const char *kj = kinds[j];
      int mob = !strcmp(kj, "mob"), module = !strcmp(kj, "module"), dp = !strcmp(kj, "dp_system");
      if (!mob && !module && !dp) continue;
      /* a one-module system takes no MOB scenario, a MOB no one-module one: the pair is
       * checked only when the scenario names modules exactly when the system is a MOB */
      int names_modules = 0;
      for (int k = 0; k < sc->n_commands; k++)
        names_modules |= sc->commands[k].module[0] || sc->commands[k].command >= MS_CMD_ASSEMBLE;
      if (names_modules != mob) continue;
      ms_diags d;
      ms_diags_init(&d, max_errors);
      int e = 0;
      if (mob) {
        e = check_mob(files[j], sc, &d);
      } else if (module) {
        ms_mob_module_def *md = malloc(sizeof *md);
        if (md) {
          *md = ms_mob_module_def_default();
          e = ms_mob_module_read(files[j], md, &d, &err) != MS_OK ||
              (md->dp[0] && check_module_dp(md, sc, &d));
          free(md);
        }
      } else {
        ms_dp_def *def = malloc(sizeof *def);
        if (def) {
          *def = ms_dp_def_default();
          e = ms_dp_read(files[j], def, &d, &err) != MS_OK || compile_dp_alone(def, sc, &d);
          free(def);
        }
      }
      if (e) {
        fprintf(stderr, "%s: checked with %s:\n", files[i], files[j]);
        ms_cli_print_diags(&d, &err);
        bad = 1;
      }
      ms_diags_free(&d);
    }
    free(sc);
  }
  free(kinds);
  return bad;
}

enum { CHECK_LIST, CHECK_SCHEMA, CHECK_MAX_ERRORS };

static const ms_cli_opt check_opts[] = {{"--list", NULL, 0, CHECK_LIST},
                                        {"--schema", NULL, 1, CHECK_SCHEMA},
                                        {"--max-errors", NULL, 1, CHECK_MAX_ERRORS},
                                        {NULL, NULL, 0, 0}};

static int print_list(void) {
  for (int k = 0; k < ms_cli_n_schemas; k++)
    printf("%-14s %s\n", ms_cli_schemas[k].kind, ms_cli_schemas[k].description);
  printf("%-14s %s\n", "plan",
         "a test plan: designs x scenarios x environments x replications (docs/eval.md)");
  return 0;
}

static int print_schema(const char *kind) {
  const ms_cli_schema *row = ms_cli_schema_find(kind);
  if (!row && !strcmp(kind, "plan"))
    return ms_cli_usage_error("check",
                              "--schema plan: a plan's keys are in docs/eval.md "
                              "(check reads plans, it has no schema to print)");
  if (!row) {
    char kinds[512];
    kinds_list(kinds, sizeof kinds);
    return ms_cli_usage_error("check", "unknown kind '%s' (one of %s)", kind, kinds);
  }
  char *doc = ms_config_schema_doc(row->schema);
  if (!doc) return fprintf(stderr, "mobshift check: out of memory\n"), 1;
  fputs(doc, stdout);
  free(doc);
  return 0;
}

int ms_cmd_check(int argc, char **argv) {
  long max_errors = MS_DIAGS_DEFAULT_LIMIT;
  int n_files = 0;
  char **files = calloc((size_t)(argc > 0 ? argc : 1), sizeof *files);
  if (!files) {
    fprintf(stderr, "mobshift check: out of memory\n");
    return 1;
  }
  int status = -1;
  ms_cli_args a;
  ms_cli_args_init(&a, "check", argc, argv, check_opts);
  for (int id; status < 0 && (id = ms_cli_args_next(&a)) != MS_CLI_ARG_END;) {
    switch (id) {
      case MS_CLI_ARG_HELP:
        check_usage(stdout), status = 0;
        break;
      case MS_CLI_ARG_ERROR:
        status = 2;
        break;
      case MS_CLI_ARG_POSITIONAL:
        files[n_files++] = (char *)a.value;
        break;
      case CHECK_LIST:
        status = print_list();
        break;
      case CHECK_SCHEMA:
        status = print_schema(a.value);
        break;
      case CHECK_MAX_ERRORS:
        if (!ms_cli_parse_long("check", a.opt, a.value, 1, 100000, &max_errors)) status = 2;
        break;
    }
  }
  if (status < 0 && n_files == 0) check_usage(stderr), status = 2;
  if (status >= 0) {
    free(files);
    return status;
  }
  status = 0;
  for (int i = 0; i < n_files; i++)
    if (check_file(files[i], (int)max_errors, 0)) status = 1;
  if (status == 0 && cross_check(files, n_files, (int)max_errors)) status = 1;
  free(files);
  return status;
}
