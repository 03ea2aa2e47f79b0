/* mobshift view RUN_DIR -o view.html: one self-contained HTML page animating a run
 * (docs/view.md). The page and its data come from the library
 * (include/mobshift/eval_view.h); here the run and its model are read and the page is
 * written whole or not at all (ms_cli_out). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <mobshift/eval_view.h>

#include "see_internal.h"

static const char *const usage_text =
    "usage: mobshift view RUN_DIR -o VIEW.html [--model FILE] [--env FILE] [--frames N]\n";

typedef struct view_opts {
  const char *run, *out, *model, *env;
  long frames;
} view_opts;

static void view_help(void) {
  printf("%s\n", usage_text);
  printf(
      "Writes one self-contained HTML file (its script, style and data inline; no server,\n"
      "no network) animating a run of `mobshift run` (one module: timeseries.csv; a MOB:\n"
      "module_NAME.csv, bridge_K.csv): a top view to scale, north up, of each module (its\n"
      "deck from the module file's main dimensions, its thrusters with their thrust\n"
      "vectors), the bridges coloured by usable or not and the connectors by load, wind,\n"
      "current and mean wave direction arrows, each module's trail; play/pause, speed and\n"
      "a time slider; a time-series strip whose cursor follows the animation (click it to\n"
      "jump); the mode changes and failures of transitions.jsonl as a list that jumps to\n"
      "their time. VIEW.html#t=SECONDS opens at that time.\n"
      "\n"
      "options:\n"
      "  -o, --out FILE   the page (\"-\": standard output), written whole or not at all\n"
      "  --model FILE     the run's module or MOB file: outlines, thrusters, bridges\n"
      "                   (without it each module is a marker and its trail)\n"
      "  --env FILE       the run's environment file: the arrows\n"
      "  --frames N       time steps kept, every k-th row (default 2000; 2..1000000)\n"
      "  -h, --help       this help\n"
      "exit status: 0 ok; 1 a bad run or file, a write error; 2 usage. See docs/view.md.\n");
}

enum { V_OUT, V_MODEL, V_ENV, V_FRAMES };
static const ms_cli_opt view_opts_table[] = {{"--out", "-o", 1, V_OUT},
                                             {"--model", NULL, 1, V_MODEL},
                                             {"--env", NULL, 1, V_ENV},
                                             {"--frames", NULL, 1, V_FRAMES},
                                             {NULL, NULL, 0, 0}};

/* -1 to go on, else the exit status. */
static int parse_args(int argc, char **argv, view_opts *o) {
  ms_cli_args a;
  ms_cli_args_init(&a, "view", argc, argv, view_opts_table);
  for (int id; (id = ms_cli_args_next(&a)) != MS_CLI_ARG_END;) {
    if (id == MS_CLI_ARG_HELP) return view_help(), 0;
    if (id == MS_CLI_ARG_ERROR) return 2;
    if (id == MS_CLI_ARG_POSITIONAL) {
      if (o->run) return ms_cli_usage_error("view", "one run directory only ('%s')", a.value);
      o->run = a.value;
    } else if (id == V_OUT) {
      o->out = a.value;
    } else if (id == V_MODEL) {
      o->model = a.value;
    } else if (id == V_ENV) {
      o->env = a.value;
    } else if (!ms_cli_parse_long("view", a.opt, a.value, 2, 1000000, &o->frames)) {
      return 2;
    }
  }
  if (!o->run || !o->out) return fprintf(stderr, "%s", usage_text), 2;
  return -1;
}

/* The page of run r into text; 0 with a message. */
static int build_page(const see_run *r, const view_opts *o, ms_report_text *text,
                      ms_view_info *info) {
  ms_view_module mods[SEE_MAX_MODULES];
  ms_view_bridge br[SEE_MAX_BRIDGES];
  for (int k = 0; k < r->n_modules; k++)
    mods[k] = (ms_view_module){r->module_name[k], &r->modules[k]};
  for (int j = 0; j < r->n_bridges; j++)
    br[j] = (ms_view_bridge){r->bridge_name[j], &r->bridges[j], j,
                             r->has_mb ? r->mb.connector.breaking_load : 0.0};
  ms_view_def def = ms_view_def_default();
  char title[192];
  const char *what = r->has_model ? (r->has_mb ? r->mb.name : r->md.name) : "run";
  snprintf(title, sizeof title, "%.64s%s%.64s", what, r->has_env ? " in " : "",
           r->has_env ? r->ed.name : "");
  def.title = title;
  def.max_frames = (int)o->frames;
  def.module = r->has_model ? &r->md : NULL;
  def.dp = r->dp;
  def.env = r->has_env ? &r->ed : NULL;
  if (r->has_mb)
    def.fore_point = r->mb.bridge.fore_point, def.aft_point = r->mb.bridge.aft_point;
  def.events = r->events, def.n_events = r->n_events;
  ms_error err;
  int n_br = r->n_bridges < r->n_modules ? r->n_bridges : r->n_modules - 1;
  if (ms_view_html(&def, mods, r->n_modules, br, n_br, text, info, &err) != MS_OK)
    return fprintf(stderr, "mobshift view: %s\n", err.message), 0;
  return 1;
}

int ms_cmd_view(int argc, char **argv) {
  view_opts o = {NULL, NULL, NULL, NULL, 2000};
  int rc = parse_args(argc, argv, &o);
  if (rc >= 0) return rc;
  see_run *r = calloc(1, sizeof *r);
  if (!r) return fprintf(stderr, "mobshift view: out of memory\n"), 1;
  ms_report_text text;
  ms_report_text_init(&text);
  ms_cli_out f;
  memset(&f, 0, sizeof f);
  ms_view_info info;
  rc = 1;
  if (!see_run_read("view", o.run, r) || !see_model_read("view", o.model, o.env, r)) goto done;
  if (!build_page(r, &o, &text, &info)) goto done;
  ms_cli_signals_install("view", NULL);
  if (!ms_cli_out_open(&f, "view", o.out)) goto done;
  fwrite(text.s, 1, text.len, f.f);
  if (!ms_cli_out_ok(&f, "view") || !ms_cli_out_commit(&f, "view")) goto done;
  fprintf(stderr,
          "mobshift view: %d module%s, %d bridge%s, %d frames (%ld rows, one frame every "
          "%.6g s), %zu bytes of data, %zu in all -> %s\n",
          r->n_modules, r->n_modules > 1 ? "s" : "", r->n_bridges, r->n_bridges == 1 ? "" : "s",
          info.frames, info.rows, info.frame_dt, info.data_bytes, text.len, o.out);
  rc = 0;
done:
  ms_cli_out_discard(&f);
  ms_report_text_free(&text);
  see_run_free(r);
  free(r);
  return rc;
}
