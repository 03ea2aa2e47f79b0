/* The binding API's error records, file handles and results (session.h). */
#include <ctype.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#include "session_internal.h"

/* ------------------------------------------------------------------ errors -- */

ms_session_error *ms_session_error_create(void) { return calloc(1, sizeof(ms_session_error)); }
void ms_session_error_free(ms_session_error *err) { free(err); }
ms_status ms_session_error_status(const ms_session_error *err) { return err->status; }
const char *ms_session_error_file(const ms_session_error *err) { return err->file; }
int ms_session_error_line(const ms_session_error *err) { return err->line; }
int ms_session_error_col(const ms_session_error *err) { return err->col; }
const char *ms_session_error_message(const ms_session_error *err) { return err->message; }
const char *ms_session_error_text(const ms_session_error *err) { return err->text; }

void sess_error_clear(ms_session_error *err) {
  if (!err) return;
  err->status = MS_OK, err->line = err->col = 0;
  err->file[0] = err->message[0] = err->text[0] = '\0';
}

/* Reads "DIGITS:" or "DIGITS: " at *p; the number, or -1. */
static long read_number(const char **p) {
  const char *s = *p;
  if (!isdigit((unsigned char)*s)) return -1;
  long v = 0;
  while (isdigit((unsigned char)*s) && v < 100000000L) v = v * 10 + (*s++ - '0');
  *p = s;
  return v;
}

/* The first ":LINE:COL: " in msg: file before it, message after it. */
static int locate(ms_session_error *err, const char *msg) {
  for (const char *c = strchr(msg, ':'); c; c = strchr(c + 1, ':')) {
    const char *p = c + 1;
    long line = read_number(&p);
    if (line < 0 || *p != ':') continue;
    p++;
    long col = read_number(&p);
    if (col < 0 || p[0] != ':' || p[1] != ' ') continue;
    size_t n = (size_t)(c - msg);
    if (n == 0 || n >= sizeof err->file) continue;
    memcpy(err->file, msg, n);
    err->file[n] = '\0';
    err->line = (int)line, err->col = (int)col;
    snprintf(err->message, sizeof err->message, "%s", p + 2);
    return 1;
  }
  return 0;
}

/* Sets the position and message from one diagnostic's text. */
static void set_first(ms_session_error *err, const char *msg, const char *path_hint) {
  err->file[0] = '\0', err->line = err->col = 0;
  if (locate(err, msg)) return;
  size_t n = path_hint ? strlen(path_hint) : 0;
  if (n && !strncmp(msg, path_hint, n) && msg[n] == ':' && msg[n + 1] == ' ') {
    snprintf(err->file, sizeof err->file, "%s", path_hint);
    snprintf(err->message, sizeof err->message, "%s", msg + n + 2);
  } else {
    snprintf(err->message, sizeof err->message, "%s", msg);
  }
}

ms_status sess_error_set(ms_session_error *err, ms_status status, const char *path_hint,
                         const char *fmt, ...) {
  if (!err) return status;
  char msg[MS_ERROR_MESSAGE_SIZE];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  err->status = status;
  set_first(err, msg, path_hint);
  snprintf(err->text, sizeof err->text, "%s", msg);
  return status;
}

ms_status sess_error_from_diags(ms_session_error *err, const ms_diags *d, const ms_error *e,
                                const char *path) {
  ms_status st = e->status != MS_OK ? e->status : MS_ERR_SCHEMA;
  if (!err) return st;
  if (!d || d->count == 0) return sess_error_set(err, st, path, "%s", e->message);
  err->status = st;
  set_first(err, d->items[0].message, path);
  size_t len = 0;
  err->text[0] = '\0';
  for (int i = 0; i < d->count && len + 1 < sizeof err->text; i++) {
    int n = snprintf(err->text + len, sizeof err->text - len, "%s%s", i ? "\n" : "",
                     d->items[i].message);
    if (n > 0) len += (size_t)n;
  }
  if (d->total > d->count && len + 1 < sizeof err->text) /* as ms_diags_print says it */
    snprintf(err->text + len, sizeof err->text - len, "\n... %d more error%s not shown",
             d->total - d->count, d->total - d->count == 1 ? "" : "s");
  return st;
}

/* ------------------------------------------------------------------- files -- */

/* Allocates the definition of f's kind with its defaults and reads it. */
static ms_status file_load(ms_session_file *f, ms_diags *d, ms_error *e) {
  const char *k = f->kind, *p = f->path;
#define LOAD(field, def_default, reader)                             \
  do {                                                               \
    if (!(f->field = malloc(sizeof *f->field))) return MS_ERR_NOMEM; \
    *f->field = def_default();                                       \
    return reader(p, f->field, d, e);                                \
  } while (0)
  if (!strcmp(k, "module")) LOAD(module, ms_mob_module_def_default, ms_mob_module_read);
  if (!strcmp(k, "environment")) LOAD(env, ms_mob_env_def_default, ms_mob_env_read);
  if (!strcmp(k, "scenario")) LOAD(scenario, ms_scenario_def_default, ms_scenario_read);
  if (!strcmp(k, "dp_system")) LOAD(dp, ms_dp_def_default, ms_dp_read);
  if (!strcmp(k, "mob")) LOAD(mob, ms_mb_def_default, ms_mb_read);
#undef LOAD
  return ms_error_set(e, MS_ERR_ARG,
                      "%s: kind '%s' is not module, environment, scenario, "
                      "dp_system or mob",
                      p, k);
}

ms_status ms_session_file_read(const char *path, const char *kind, ms_session_file **out,
                               ms_session_error *err) {
  sess_error_clear(err);
  *out = NULL;
  if (!path) return sess_error_set(err, MS_ERR_ARG, NULL, "no file given");
  ms_session_file *f = calloc(1, sizeof *f);
  if (!f) return sess_error_set(err, MS_ERR_NOMEM, NULL, "out of memory");
  snprintf(f->path, sizeof f->path, "%s", path);
  if (kind)
    snprintf(f->kind, sizeof f->kind, "%s", kind);
  else
    ms_yaml_file_kind(path, f->kind, sizeof f->kind);
  if (!f->kind[0]) snprintf(f->kind, sizeof f->kind, "module"); /* its reader says why */
  ms_diags d;
  ms_diags_init(&d, 0);
  ms_error e;
  ms_error_clear(&e);
  ms_status st = file_load(f, &d, &e);
  if (st == MS_ERR_NOMEM && !e.message[0]) ms_error_set(&e, st, "out of memory");
  if (st != MS_OK) {
    sess_error_from_diags(err, &d, &e, path);
    ms_session_file_free(f);
    f = NULL;
  }
  ms_diags_free(&d);
  *out = f;
  return st;
}

void ms_session_file_free(ms_session_file *f) {
  if (!f) return;
  free(f->module), free(f->env), free(f->scenario), free(f->dp), free(f->mob);
  free(f);
}

const char *ms_session_file_kind(const ms_session_file *f) { return f->kind; }
const char *ms_session_file_path(const ms_session_file *f) { return f->path; }

const char *ms_session_file_name(const ms_session_file *f) {
  if (f->module) return f->module->name;
  if (f->env) return f->env->name;
  if (f->scenario) return f->scenario->name;
  if (f->dp) return f->dp->name;
  return f->mob ? f->mob->name : "";
}

long ms_session_file_seed(const ms_session_file *f) { return f->env ? f->env->seed : 0; }

/* ----------------------------------------------------------------- results -- */

sess_table *sess_result_table(ms_session_result *r, const char *name, sess_cols *cols,
                              long rows) {
  if (r->n_tables >= SESS_MAX_TABLES) return free(cols), NULL;
  sess_table *t = &r->tables[r->n_tables];
  memset(t, 0, sizeof *t);
  snprintf(t->name, sizeof t->name, "%s", name);
  t->cols = cols;
  t->cap_rows = rows > 0 ? rows : 1;
  t->data = malloc((size_t)t->cap_rows * (size_t)(cols->n ? cols->n : 1) * sizeof(double));
  if (!t->data) return free(cols), NULL;
  r->n_tables++;
  return t;
}

void sess_table_append(sess_table *t, const double *row) {
  if (t->n_rows >= t->cap_rows) return;
  for (int j = 0; j < t->cols->n; j++)
    t->data[(size_t)j * (size_t)t->cap_rows + t->n_rows] = row[j];
  t->n_rows++;
}

ms_status sess_result_summary(ms_session_result *r, const char *name, const char *unit,
                              const char *note, const double *v) {
  if (r->n_summary == r->cap_summary) {
    int cap = r->cap_summary ? 2 * r->cap_summary : 64;
    sess_summary_row *s = realloc(r->summary, (size_t)cap * sizeof *s);
    if (!s) return MS_ERR_NOMEM;
    r->summary = s, r->cap_summary = cap;
  }
  sess_summary_row *row = &r->summary[r->n_summary++];
  snprintf(row->name, sizeof row->name, "%s", name);
  snprintf(row->unit, sizeof row->unit, "%s", unit);
  snprintf(row->note, sizeof row->note, "%s", note ? note : "");
  for (int i = 0; i < 4; i++) row->v[i] = i < r->n_fields ? v[i] : NAN;
  return MS_OK;
}

void ms_session_result_free(ms_session_result *r) {
  if (!r) return;
  for (int i = 0; i < r->n_tables; i++) free(r->tables[i].cols), free(r->tables[i].data);
  free(r->summary), free(r->transitions), free(r->report);
  free(r);
}

static const sess_table *table_at(const ms_session_result *r, int i) {
  return i >= 0 && i < r->n_tables ? &r->tables[i] : NULL;
}

int ms_session_result_table_count(const ms_session_result *r) { return r->n_tables; }

const char *ms_session_result_table_name(const ms_session_result *r, int table) {
  const sess_table *t = table_at(r, table);
  return t ? t->name : NULL;
}

long ms_session_result_table_rows(const ms_session_result *r, int table) {
  const sess_table *t = table_at(r, table);
  return t ? t->n_rows : 0;
}

int ms_session_result_col_count(const ms_session_result *r, int table) {
  const sess_table *t = table_at(r, table);
  return t ? t->cols->n : 0;
}

const char *ms_session_result_col_name(const ms_session_result *r, int table, int col) {
  const sess_table *t = table_at(r, table);
  return t && col >= 0 && col < t->cols->n ? t->cols->name[col] : NULL;
}

const char *ms_session_result_col_unit(const ms_session_result *r, int table, int col) {
  const sess_table *t = table_at(r, table);
  return t && col >= 0 && col < t->cols->n ? t->cols->unit[col] : NULL;
}

const double *ms_session_result_col_data(const ms_session_result *r, int table, int col) {
  const sess_table *t = table_at(r, table);
  if (!t || col < 0 || col >= t->cols->n) return NULL;
  return t->data + (size_t)col * (size_t)t->cap_rows;
}

static const sess_summary_row *summary_at(const ms_session_result *r, int row) {
  return row >= 0 && row < r->n_summary ? &r->summary[row] : NULL;
}

int ms_session_result_summary_rows(const ms_session_result *r) { return r->n_summary; }
int ms_session_result_summary_fields(const ms_session_result *r) { return r->n_fields; }

const char *ms_session_result_summary_field(const ms_session_result *r, int field) {
  return field >= 0 && field < r->n_fields ? r->fields[field] : NULL;
}

const char *ms_session_result_summary_name(const ms_session_result *r, int row) {
  const sess_summary_row *s = summary_at(r, row);
  return s ? s->name : NULL;
}

const char *ms_session_result_summary_unit(const ms_session_result *r, int row) {
  const sess_summary_row *s = summary_at(r, row);
  return s ? s->unit : NULL;
}

const char *ms_session_result_summary_note(const ms_session_result *r, int row) {
  const sess_summary_row *s = summary_at(r, row);
  return s ? s->note : NULL;
}

double ms_session_result_summary_value(const ms_session_result *r, int row, int field) {
  const sess_summary_row *s = summary_at(r, row);
  return s && field >= 0 && field < r->n_fields ? s->v[field] : NAN;
}

const char *ms_session_result_transitions(const ms_session_result *r) { return r->transitions; }
const char *ms_session_result_report(const ms_session_result *r) { return r->report; }
double ms_session_result_time(const ms_session_result *r) { return r->time; }
long ms_session_result_steps(const ms_session_result *r) { return r->steps; }
long ms_session_result_seed(const ms_session_result *r) { return r->seed; }
double ms_session_result_cpu(const ms_session_result *r) { return r->cpu; }

/* -------------------------------------------------------------------- text -- */

int sess_text_open(sess_text *t) {
  t->buf = NULL, t->len = 0;
  t->f = open_memstream(&t->buf, &t->len);
  return t->f != NULL;
}

char *sess_text_take(sess_text *t) {
  char *s = NULL;
  if (t->f) {
    int bad = fclose(t->f) != 0;
    t->f = NULL;
    if (!bad) s = t->buf, t->buf = NULL;
  }
  free(t->buf);
  t->buf = NULL, t->len = 0;
  if (!s) s = calloc(1, 1);
  return s;
}

void sess_text_discard(sess_text *t) { free(sess_text_take(t)); }
