/* The animated view of a run (docs/view.md): the run's tables decimated to at most
 * max_frames rows and written as one JSON object into the page template
 * (share/view/view.html.in, embedded at build time as ms_view_template by
 * cmake/ms_embed.cmake). The page's script draws everything; this file only chooses
 * and formats the data. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <mobshift/eval_view.h>

extern const char ms_view_template[];

static const double PI = 3.14159265358979323846;
static const char *const MARK = "/*@MOBSHIFT_DATA@*/null";

ms_view_def ms_view_def_default(void) {
  ms_view_def d;
  memset(&d, 0, sizeof d);
  d.title = "run";
  d.max_frames = 2000;
  return d;
}

typedef struct view_ctx {
  ms_report_text *t;
  const ms_run_table *T; /* the table being written */
  long n_rows, step;     /* rows kept: 0, step, 2 step, ... and the last */
} view_ctx;

/* A JSON string, safe inside a <script> element (no "</", no raw control characters). */
static void json_str(ms_report_text *t, const char *s) {
  ms_report_text_printf(t, "\"");
  for (const unsigned char *p = (const unsigned char *)s; *p; p++) {
    if (*p == '"' || *p == '\\')
      ms_report_text_printf(t, "\\%c", *p);
    else if (*p < 0x20 || *p == '<' || *p == '>' || *p == '&')
      ms_report_text_printf(t, "\\u%04x", *p);
    else
      ms_report_text_printf(t, "%c", *p);
  }
  ms_report_text_printf(t, "\"");
}

static long row_of(const view_ctx *c, long i) {
  long r = i * c->step;
  return r < c->n_rows ? r : c->n_rows - 1;
}

static long frame_count(const view_ctx *c) {
  return (c->n_rows - 1 + c->step - 1) / c->step + 1; /* the last row always kept */
}

/* Column col of the current table at every frame, times scale, in fmt ("%.2f"). */
static void json_column(view_ctx *c, int col, double scale, const char *fmt) {
  ms_report_text_printf(c->t, "[");
  long n = frame_count(c);
  for (long i = 0; i < n; i++) {
    double v = col >= 0 ? ms_run_table_at(c->T, row_of(c, i), col) * scale : 0.0;
    if (!isfinite(v)) v = 0.0; /* JSON has no NaN */
    if (i) ms_report_text_printf(c->t, ",");
    ms_report_text_printf(c->t, fmt, v);
  }
  ms_report_text_printf(c->t, "]");
}

static int col_of(const ms_run_table *T, const char *fmt, const char *name) {
  char buf[96];
  snprintf(buf, sizeof buf, fmt, name);
  return ms_run_table_col(T, buf);
}

static void module_json(view_ctx *c, const ms_view_def *d, const ms_view_module *m) {
  const ms_run_table *T = c->T = m->table;
  ms_report_text_printf(c->t, "{\"name\":");
  json_str(c->t, m->name[0] ? m->name : "module");
  ms_report_text_printf(c->t, ",\"x\":");
  json_column(c, ms_run_table_col(T, "x"), 1, "%.2f");
  ms_report_text_printf(c->t, ",\"y\":");
  json_column(c, ms_run_table_col(T, "y"), 1, "%.2f");
  ms_report_text_printf(c->t, ",\"psi\":");
  json_column(c, ms_run_table_col(T, "psi"), 1, "%.5f");
  int n_thr = d->dp ? d->dp->n_thrusters : 0;
  if (n_thr > 0 && col_of(T, "%s_T", d->dp->thrusters[0].name) >= 0) {
    ms_report_text_printf(c->t, ",\"T\":[");
    for (int k = 0; k < n_thr; k++) { /* thrust over the rated (t_max), 0..1 */
      double tmax = d->dp->thrusters[k].t_max > 0 ? d->dp->thrusters[k].t_max : 1.0;
      ms_report_text_printf(c->t, k ? "," : "");
      json_column(c, col_of(T, "%s_T", d->dp->thrusters[k].name), 1.0 / tmax, "%.3f");
    }
    ms_report_text_printf(c->t, "],\"A\":[");
    for (int k = 0; k < n_thr; k++) {
      ms_report_text_printf(c->t, k ? "," : "");
      json_column(c, col_of(T, "%s_alpha", d->dp->thrusters[k].name), 180.0 / PI, "%.1f");
    }
    ms_report_text_printf(c->t, "]");
  }
  ms_report_text_printf(c->t, "}");
}

/* The deck box from the module file's main dimensions: length from the wind areas'
 * length, beam = frontal area x length / lateral area (one deck height). */
static void hull_json(ms_report_text *t, const ms_mob_module_def *md) {
  const ms_mob_wind_area_def *w = &md->wind;
  double L = w->length > 0 ? w->length : md->drag.length;
  double B = w->area_lateral > 0 && L > 0 ? w->area_frontal * L / w->area_lateral : 0.6 * L;
  if (!(L > 0)) {
    ms_report_text_printf(t, "null");
    return;
  }
  ms_report_text_printf(t, "{\"length\":%.4g,\"beam\":%.4g,\"pontoons\":[]}", L, B);
}

static void thrusters_json(ms_report_text *t, const ms_dp_def *dp) {
  ms_report_text_printf(t, "[");
  for (int k = 0; dp && k < dp->n_thrusters; k++) {
    ms_report_text_printf(t, "%s{\"name\":", k ? "," : "");
    json_str(t, dp->thrusters[k].name);
    ms_report_text_printf(t, ",\"x\":%.4g,\"y\":%.4g}", dp->thrusters[k].position[0],
                          dp->thrusters[k].position[1]);
  }
  ms_report_text_printf(t, "]");
}

static void env_json(ms_report_text *t, const ms_mob_env_def *e) {
  if (!e) {
    ms_report_text_printf(t, "null");
    return;
  }
  double hs = e->waves.hs;
  ms_sea_state ss;
  ms_error err;
  if (e->waves.sea_state > 0 && ms_sea_state_bales(e->waves.sea_state, &ss, &err) == MS_OK)
    hs = ss.hs;
  ms_report_text_printf(t,
                        "{\"wind_from_deg\":%.4g,\"wind_speed\":%.4g,\"current_to_deg\":%.4g,"
                        "\"current_speed\":%.4g,\"waves_to_deg\":%.4g,\"hs\":%.4g}",
                        e->wind.direction_deg, e->wind.speed, e->current.direction_deg,
                        e->current.speed, e->waves.direction_deg, hs);
}

/* A failure rather than a change of operating mode: its new mode's name says so. */
static int is_failure(const ms_run_event *e) {
  static const char *const words[] = {"fail",  "stuck", "stop", "black", "broke", "frozen",
                                      "drift", "jump",  "lost", "dead",  "trip"};
  for (size_t i = 0; i < sizeof words / sizeof words[0]; i++)
    if (strstr(e->to, words[i])) return 1;
  return 0;
}

static void events_json(ms_report_text *t, const ms_view_def *d) {
  ms_report_text_printf(t, "[");
  for (int i = 0; i < d->n_events; i++) {
    const ms_run_event *e = &d->events[i];
    char text[256];
    snprintf(text, sizeof text, "%s%s%s: %s \xe2\x86\x92 %s", e->type, e->name[0] ? " " : "",
             e->name, e->from, e->to);
    ms_report_text_printf(t, "%s{\"t\":%.10g,\"failure\":%s,\"text\":", i ? "," : "", e->t,
                          is_failure(e) ? "true" : "false");
    json_str(t, text);
    ms_report_text_printf(t, "}");
  }
  ms_report_text_printf(t, "]");
}

/* One bridge: its ends (the module ahead's aft point, the module astern's fore point),
 * its mode, usable flag, the connector's mode (0 released, 1 connected, 2 broken:
 * src/mob/devices/joint_types.c) and force. */
static void bridge_json(view_ctx *c, const ms_view_def *d, const ms_view_module *mods,
                        const ms_view_bridge *b) {
  const char *fore = d->fore_point ? d->fore_point : "bridge_fore";
  const char *aft = d->aft_point ? d->aft_point : "bridge_aft";
  ms_report_text_printf(c->t, "{\"name\":");
  json_str(c->t, b->name);
  const ms_run_table *A = mods[b->ahead].table, *S = mods[b->ahead + 1].table;
  c->T = A;
  ms_report_text_printf(c->t, ",\"p\":[");
  json_column(c, col_of(A, "%s_x", aft), 1, "%.2f");
  ms_report_text_printf(c->t, ",");
  json_column(c, col_of(A, "%s_y", aft), 1, "%.2f");
  c->T = S;
  ms_report_text_printf(c->t, "],\"q\":[");
  json_column(c, col_of(S, "%s_x", fore), 1, "%.2f");
  ms_report_text_printf(c->t, ",");
  json_column(c, col_of(S, "%s_y", fore), 1, "%.2f");
  c->T = b->table;
  ms_report_text_printf(c->t, "],\"mode\":");
  json_column(c, ms_run_table_col(b->table, "bridge_mode"), 1, "%.0f");
  ms_report_text_printf(c->t, ",\"usable\":");
  json_column(c, ms_run_table_col(b->table, "usable"), 1, "%.0f");
  ms_report_text_printf(c->t, ",\"cmode\":");
  json_column(c, ms_run_table_col(b->table, "connector_mode"), 1, "%.0f");
  ms_report_text_printf(c->t, ",\"force\":");
  json_column(c, ms_run_table_col(b->table, "connector_force"), 1, "%.4g");
  ms_report_text_printf(c->t, ",\"breaking\":%.6g}", b->breaking_load);
}

/* One strip series: label, unit, values. */
static void strip_json(view_ctx *c, const ms_run_table *T, int col, const char *who,
                       const char *what, const char *unit, double scale, int *first) {
  if (col < 0) return;
  c->T = T;
  ms_report_text_printf(c->t, "%s{\"label\":", *first ? "" : ",");
  char label[160];
  snprintf(label, sizeof label, "%s%s%s", who, who[0] ? " " : "", what);
  json_str(c->t, label);
  ms_report_text_printf(c->t, ",\"unit\":\"%s\",\"v\":", unit);
  json_column(c, col, scale, "%.5g");
  ms_report_text_printf(c->t, "}");
  *first = 0;
}

static void strips_json(view_ctx *c, const ms_view_module *mods, int n_mods,
                        const ms_view_bridge *br, int n_br) {
  int first = 1;
  ms_report_text_printf(c->t, "[");
  for (int k = 0; k < n_mods; k++)
    strip_json(c, mods[k].table, ms_run_table_col(mods[k].table, "error_radial"), mods[k].name,
               "radial position error", "m", 1, &first);
  for (int k = 0; k < n_mods; k++) {
    const ms_run_table *T = mods[k].table;
    strip_json(c, T, ms_run_table_col(T, "error_heading"), mods[k].name, "heading error", "deg",
               180.0 / PI, &first);
    strip_json(c, T, ms_run_table_col(T, "power_total"), mods[k].name, "power", "MW", 1e-6,
               &first);
    strip_json(c, T, ms_run_table_col(T, "thrust_utilisation"), mods[k].name,
               "thrust utilisation", "-", 1, &first);
  }
  for (int j = 0; j < n_br; j++) {
    strip_json(c, br[j].table, ms_run_table_col(br[j].table, "connector_force"), br[j].name,
               "connector force", "MN", 1e-6, &first);
    strip_json(c, br[j].table, ms_run_table_col(br[j].table, "rel_vertical"), br[j].name,
               "relative vertical", "m", 1, &first);
  }
  if (first) strip_json(c, mods[0].table, 1, mods[0].name, "north x", "m", 1, &first);
  ms_report_text_printf(c->t, "]");
}

static ms_status check_tables(const ms_view_module *mods, int n_mods, const ms_view_bridge *br,
                              int n_br, long *rows, ms_error *err) {
  static const char *const need[] = {"t", "x", "y", "psi"};
  if (n_mods < 1) return ms_error_set(err, MS_ERR_ARG, "view: no module");
  *rows = mods[0].table->n_rows;
  for (int k = 0; k < n_mods; k++) {
    for (int i = 0; i < 4; i++)
      if (ms_run_table_col(mods[k].table, need[i]) < 0)
        return ms_error_set(err, MS_ERR_ARG, "view: module %s has no column %s", mods[k].name,
                            need[i]);
    if (mods[k].table->n_rows < *rows) *rows = mods[k].table->n_rows;
  }
  for (int j = 0; j < n_br; j++) {
    if (br[j].ahead < 0 || br[j].ahead + 1 >= n_mods)
      return ms_error_set(err, MS_ERR_ARG, "view: %s joins no two modules", br[j].name);
    if (br[j].table->n_rows < *rows) *rows = br[j].table->n_rows;
  }
  if (*rows < 1) return ms_error_set(err, MS_ERR_ARG, "view: an empty time series");
  return MS_OK;
}

ms_status ms_view_html(const ms_view_def *d, const ms_view_module *mods, int n_mods,
                       const ms_view_bridge *br, int n_br, ms_report_text *out,
                       ms_view_info *info, ms_error *err) {
  long rows = 0;
  ms_status st = check_tables(mods, n_mods, br, n_br, &rows, err);
  if (st != MS_OK) return st;
  int max = d->max_frames >= 2 ? d->max_frames : 2;
  view_ctx c = {out, mods[0].table, rows, (rows + max - 2) / (max - 1)};
  if (c.step < 1) c.step = 1;
  const char *mark = strstr(ms_view_template, MARK);
  if (!mark) return ms_error_set(err, MS_ERR_STATE, "view: the template has no data mark");
  ms_report_text_printf(out, "%.*s", (int)(mark - ms_view_template), ms_view_template);
  size_t data0 = out->len;
  ms_report_text_printf(out, "{\"title\":");
  json_str(out, d->title);
  char line[256];
  long n_frames = frame_count(&c);
  double t0 = ms_run_table_at(mods[0].table, 0, 0);
  double t1 = ms_run_table_at(mods[0].table, rows - 1, 0);
  snprintf(line, sizeof line,
           "%d module%s, %.10g s to %.10g s; %ld of %ld rows shown (every %ld)", n_mods,
           n_mods > 1 ? "s" : "", t0, t1, n_frames, rows, c.step);
  ms_report_text_printf(out, ",\"info\":");
  json_str(out, line);
  ms_report_text_printf(out, ",\"t\":");
  json_column(&c, ms_run_table_col(mods[0].table, "t"), 1, "%.10g");
  ms_report_text_printf(out, ",\"modules\":[");
  for (int k = 0; k < n_mods; k++) {
    if (k) ms_report_text_printf(out, ",");
    module_json(&c, d, &mods[k]);
  }
  ms_report_text_printf(out, "],\"hull\":");
  if (d->module)
    hull_json(out, d->module);
  else
    ms_report_text_printf(out, "null");
  ms_report_text_printf(out, ",\"thrusters\":");
  thrusters_json(out, d->dp);
  ms_report_text_printf(out, ",\"env\":");
  env_json(out, d->env);
  ms_report_text_printf(out, ",\"events\":");
  events_json(out, d);
  ms_report_text_printf(out, ",\"bridges\":[");
  for (int j = 0; j < n_br; j++) {
    if (j) ms_report_text_printf(out, ",");
    bridge_json(&c, d, mods, &br[j]);
  }
  ms_report_text_printf(out, "],\"strips\":");
  strips_json(&c, mods, n_mods, br, n_br);
  ms_report_text_printf(out, "}");
  size_t data_bytes = out->len - data0;
  ms_report_text_printf(out, "%s", mark + strlen(MARK));
  if (out->failed) return ms_error_set(err, MS_ERR_NOMEM, "view: out of memory");
  if (info) {
    info->frames = (int)n_frames, info->rows = rows, info->data_bytes = data_bytes;
    info->frame_dt = rows > 1 ? (t1 - t0) / (double)(rows - 1) * (double)c.step : 0.0;
  }
  return MS_OK;
}
