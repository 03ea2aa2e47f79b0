/* A run's outputs read back: the numeric CSV tables (units in the header) and the
 * transition log (one flat JSON object a line), for the plots and the view. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <mobshift/eval_plot.h>

void ms_run_table_free(ms_run_table *t) {
  if (!t) return;
  for (int i = 0; t->names && i < t->n_cols; i++) free(t->names[i]);
  free(t->names);
  free(t->data);
  memset(t, 0, sizeof *t);
}

static void chomp(char *s) {
  size_t n = strlen(s);
  while (n && (s[n - 1] == '\n' || s[n - 1] == '\r')) s[--n] = '\0';
}

/* The header's fields into t->names. */
static ms_status read_header(ms_run_table *t, char *line, const char *path, ms_error *err) {
  int n = 1;
  for (char *p = line; *p; p++) n += *p == ',';
  t->names = calloc((size_t)n, sizeof *t->names);
  if (!t->names) return ms_error_set(err, MS_ERR_NOMEM, "%s: out of memory", path);
  char *save = NULL;
  for (char *f = strtok_r(line, ",", &save); f; f = strtok_r(NULL, ",", &save)) {
    if (!(t->names[t->n_cols++] = strdup(f)))
      return ms_error_set(err, MS_ERR_NOMEM, "%s: out of memory", path);
  }
  if (t->n_cols != n || n == 0)
    return ms_error_set(err, MS_ERR_PARSE, "%s:1:1: an empty field in the header", path);
  return MS_OK;
}

static ms_status grow_rows(ms_run_table *t, long *cap, const char *path, ms_error *err) {
  if (t->n_rows < *cap) return MS_OK;
  long c = *cap ? 2 * *cap : 1024;
  double *d = realloc(t->data, (size_t)c * (size_t)t->n_cols * sizeof *d);
  if (!d) return ms_error_set(err, MS_ERR_NOMEM, "%s: out of memory", path);
  t->data = d, *cap = c;
  return MS_OK;
}

/* One data line into the next row. */
static ms_status read_row(ms_run_table *t, const char *line, long lineno, const char *path,
                          ms_error *err) {
  double *row = t->data + t->n_rows * t->n_cols;
  const char *p = line;
  for (int c = 0; c < t->n_cols; c++) {
    char *end;
    errno = 0;
    double v = strtod(p, &end);
    if (end == p || (*end != ',' && *end != '\0'))
      return ms_error_set(err, MS_ERR_PARSE, "%s:%ld:%ld: field %d (%s) is not a number", path,
                          lineno, (long)(p - line) + 1, c + 1, t->names[c]);
    row[c] = v;
    if (*end == '\0' && c + 1 < t->n_cols)
      return ms_error_set(err, MS_ERR_PARSE, "%s:%ld:%ld: %d fields, the header has %d", path,
                          lineno, (long)(end - line) + 1, c + 1, t->n_cols);
    if (*end == ',' && c + 1 == t->n_cols)
      return ms_error_set(err, MS_ERR_PARSE, "%s:%ld:%ld: more fields than the header's %d",
                          path, lineno, (long)(end - line) + 1, t->n_cols);
    p = end + 1;
  }
  t->n_rows++;
  return MS_OK;
}

ms_status ms_run_table_read(const char *path, ms_run_table *t, ms_error *err) {
  memset(t, 0, sizeof *t);
  FILE *f = fopen(path, "r");
  if (!f) return ms_error_set(err, MS_ERR_IO, "%s: %s", path, strerror(errno));
  char *line = NULL;
  size_t cap = 0;
  long lineno = 0, rows_cap = 0;
  ms_status st = MS_OK;
  while (st == MS_OK && getline(&line, &cap, f) >= 0) {
    lineno++;
    chomp(line);
    if (lineno == 1) {
      st = read_header(t, line, path, err);
    } else if (line[0] != '\0') {
      st = grow_rows(t, &rows_cap, path, err);
      if (st == MS_OK) st = read_row(t, line, lineno, path, err);
    }
  }
  if (st == MS_OK && ferror(f)) st = ms_error_set(err, MS_ERR_IO, "%s: read error", path);
  if (st == MS_OK && lineno == 0)
    st = ms_error_set(err, MS_ERR_PARSE, "%s:1:1: empty file (no header)", path);
  free(line);
  fclose(f);
  if (st != MS_OK) ms_run_table_free(t);
  return st;
}

int ms_run_table_col(const ms_run_table *t, const char *name) {
  size_t n = strlen(name);
  for (int c = 0; c < t->n_cols; c++) {
    const char *h = t->names[c];
    if (!strncmp(h, name, n) && (h[n] == '[' || h[n] == '\0')) return c;
  }
  return -1;
}

double ms_run_table_at(const ms_run_table *t, long row, int col) {
  return t->data[row * t->n_cols + col];
}

void ms_run_table_unit(const ms_run_table *t, int col, char *buf, size_t n) {
  const char *h = strchr(t->names[col], '[');
  const char *e = h ? strchr(h, ']') : NULL;
  if (!h || !e) {
    snprintf(buf, n, "%s", "");
    return;
  }
  snprintf(buf, n, "%.*s", (int)(e - h - 1), h + 1);
}

/* ------------------------------------------------------------- the events -- */

/* The value of "key": a string into s (size n), or a number into *v; 1 when found. */
static int json_field(const char *line, const char *key, char *s, size_t n, double *v) {
  char pat[64];
  snprintf(pat, sizeof pat, "\"%s\":", key);
  const char *p = strstr(line, pat);
  if (!p) return 0;
  p += strlen(pat);
  while (*p == ' ') p++;
  if (*p == '"' && s) {
    size_t k = 0;
    for (p++; *p && *p != '"' && k + 1 < n; p++) {
      if (*p == '\\' && p[1]) p++;
      s[k++] = *p;
    }
    s[k] = '\0';
    return *p == '"';
  }
  if (*p != '"' && v) {
    char *end;
    *v = strtod(p, &end);
    return end != p && isfinite(*v);
  }
  return 0;
}

static ms_status parse_event(const char *line, ms_run_event *e, long lineno, const char *path,
                             ms_error *err) {
  memset(e, 0, sizeof *e);
  size_t n = strlen(line);
  if (line[0] != '{' || n < 2 || line[n - 1] != '}')
    return ms_error_set(err, MS_ERR_PARSE, "%s:%ld:1: not a JSON object", path, lineno);
  double id = 0;
  if (!json_field(line, "t", NULL, 0, &e->t))
    return ms_error_set(err, MS_ERR_PARSE, "%s:%ld:1: no numeric \"t\"", path, lineno);
  json_field(line, "type", e->type, sizeof e->type, NULL);
  json_field(line, "name", e->name, sizeof e->name, NULL);
  json_field(line, "from", e->from, sizeof e->from, NULL);
  json_field(line, "to", e->to, sizeof e->to, NULL);
  if (json_field(line, "id", NULL, 0, &id)) e->id = (int)id;
  return MS_OK;
}

ms_status ms_run_events_read(const char *path, ms_run_event **ev, int *n, ms_error *err) {
  *ev = NULL, *n = 0;
  FILE *f = fopen(path, "r");
  if (!f) return ms_error_set(err, MS_ERR_IO, "%s: %s", path, strerror(errno));
  char *line = NULL;
  size_t cap = 0;
  long lineno = 0;
  int ecap = 0;
  ms_status st = MS_OK;
  while (st == MS_OK && getline(&line, &cap, f) >= 0) {
    lineno++;
    chomp(line);
    if (!line[0]) continue;
    if (*n == ecap) {
      ecap = ecap ? 2 * ecap : 64;
      ms_run_event *m = realloc(*ev, (size_t)ecap * sizeof *m);
      if (!m) {
        st = ms_error_set(err, MS_ERR_NOMEM, "%s: out of memory", path);
        break;
      }
      *ev = m;
    }
    st = parse_event(line, &(*ev)[*n], lineno, path, err);
    if (st == MS_OK) (*n)++;
  }
  free(line);
  fclose(f);
  if (st != MS_OK) free(*ev), *ev = NULL, *n = 0;
  return st;
}
