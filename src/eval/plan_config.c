/* The plan file (`kind: plan`) and its expansion into cases.
 *
 * The document is walked with the config layer's document API (config.h), so every
 * error carries the plan's file:line:col; overrides are checked against the schema of
 * their target (ms_dp_schema for a design's, ms_mob_env_schema for an environment's)
 * by applying them to a default definition. A case's id is a 64-bit FNV-1a hash of its
 * content - the design's name and overrides, the scenario's name and duration, the
 * environment's name and the variant's values sorted by key, dt, warm-up, replicate -
 * so the same plan gives the same ids, and adding, removing or reordering other
 * entries changes none of them. Its seed derives from (plan seed, design, environment
 * variant, dt, replicate) only (case_stream_hash): the scenarios and durations of one
 * design, variant and replicate share their random streams. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <mobshift/base.h>
#include <mobshift/dp.h>
#include <mobshift/mob.h>

#include "base/ms_math.h"
#include "eval/eval_internal.h"

/* ------------------------------------------------------------------ names -- */

static const char *const design_kind_names[] = {
#define MS_X_(name, text) text,
    MS_EVAL_DESIGN_KIND_LIST(MS_X_)
#undef MS_X_
};
static const char *const case_status_names[] = {
#define MS_X_(name, text) text,
    MS_EVAL_CASE_STATUS_LIST(MS_X_)
#undef MS_X_
};

const char *ms_eval_design_kind_name(ms_eval_design_kind k) {
  return k >= 0 && k < MS_EVAL_DESIGN_KIND_COUNT ? design_kind_names[k] : "?";
}
const char *ms_eval_case_status_name(ms_eval_case_status s) {
  return s >= 0 && s < MS_EVAL_CASE_STATUS_COUNT ? case_status_names[s] : "?";
}
int ms_eval_case_status_parse(const char *name) {
  for (int i = 0; i < MS_EVAL_CASE_STATUS_COUNT; i++)
    if (name && !strcmp(name, case_status_names[i])) return i;
  return -1;
}

const char *ms_eval_version(void) { return "0.1.0"; }

const char *ms_eval_build(void) {
#if defined(__clang__)
#define MS_EVAL_CC_ "clang " __clang_version__
#elif defined(__GNUC__)
#define MS_EVAL_CC_ "gcc " __VERSION__
#else
#define MS_EVAL_CC_ "cc"
#endif
#if defined(__OPTIMIZE__)
#define MS_EVAL_OPT_ ", optimised"
#else
#define MS_EVAL_OPT_ ", not optimised"
#endif
#if defined(__SANITIZE_ADDRESS__)
#define MS_EVAL_SAN_ ", AddressSanitizer"
#else
#define MS_EVAL_SAN_ ""
#endif
  return MS_EVAL_CC_ MS_EVAL_OPT_ MS_EVAL_SAN_;
}

/* ------------------------------------------------------------ text helpers -- */

void eval_value_text(const ms_eval_value *v, char *buf, size_t size) {
  if (v->is_text)
    snprintf(buf, size, "%s", v->text);
  else
    snprintf(buf, size, "%.17g", v->number);
}

static void append(char *buf, size_t size, size_t *len, const char *s) {
  size_t n = strlen(s);
  if (*len + n >= size) n = *len + 1 < size ? size - *len - 1 : 0;
  memcpy(buf + *len, s, n);
  *len += n;
  if (size) buf[*len < size ? *len : size - 1] = '\0';
}

void eval_json_string(char *buf, size_t size, size_t *len, const char *s) {
  append(buf, size, len, "\"");
  for (; *s; s++) {
    unsigned char c = (unsigned char)*s;
    char e[8];
    if (c == '"' || c == '\\')
      snprintf(e, sizeof e, "\\%c", c);
    else if (c < 0x20)
      snprintf(e, sizeof e, "\\u%04x", c);
    else
      e[0] = (char)c, e[1] = '\0';
    append(buf, size, len, e);
  }
  append(buf, size, len, "\"");
}

/* ---------------------------------------------------------------- reading -- */

typedef struct reader {
  const ms_yaml_doc *doc;
  ms_diags *diags;
  ms_error *err;
  int errors;
  const char *file;
} reader;

static void rd_error(reader *r, const ms_yaml_node *node, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

static void rd_error(reader *r, const ms_yaml_node *node, const char *fmt, ...) {
  char msg[MS_ERROR_MESSAGE_SIZE];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  int line = node ? ms_yaml_node_line(node) : 0, col = node ? ms_yaml_node_col(node) : 0;
  ms_diags_add(r->diags, MS_ERR_SCHEMA, r->file, line, col, "%s", msg);
  if (!r->errors) ms_error_set_at(r->err, MS_ERR_SCHEMA, r->file, line, col, "%s", msg);
  r->errors++;
}

/* Passes on an error of a scalar reader (its message carries the position). */
static void rd_pass(reader *r, const ms_error *e) {
  ms_diags_add(r->diags, e->status, NULL, -1, 0, "%s", e->message);
  if (!r->errors && r->err) *r->err = *e;
  r->errors++;
}

/* Reports and returns from a void reader function. */
#define RD_FAIL(...)       \
  do {                     \
    rd_error(__VA_ARGS__); \
    return;                \
  } while (0)
#define RD_PASS_FAIL(r_, e_) \
  do {                       \
    rd_pass(r_, e_);         \
    return;                  \
  } while (0)

static int is_scalar(const ms_yaml_node *n) { return ms_yaml_node_type(n) == MS_YAML_SCALAR; }

/* Checks that every key of the mapping m is one of the NULL-terminated keys. */
static int check_keys(reader *r, const ms_yaml_node *m, const char *what,
                      const char *const *keys) {
  if (ms_yaml_node_type(m) != MS_YAML_MAPPING) {
    rd_error(r, m, "%s: expected a mapping", what);
    return 0;
  }
  int ok = 1;
  for (size_t i = 0; i < ms_yaml_node_count(m); i++) {
    const ms_yaml_node *k = ms_yaml_node_key(m, i);
    const char *t = is_scalar(k) ? ms_yaml_node_text(k, NULL) : NULL;
    int found = 0;
    for (int j = 0; t && keys[j]; j++) found |= !strcmp(t, keys[j]);
    if (!found) {
      char list[512] = "";
      size_t len = 0;
      for (int j = 0; keys[j]; j++) {
        if (j) append(list, sizeof list, &len, ", ");
        append(list, sizeof list, &len, keys[j]);
      }
      rd_error(r, k, "%s: unknown key '%s' (expected one of %s)", what, t ? t : "?", list);
      ok = 0;
    }
  }
  return ok;
}

static void rd_name(reader *r, const ms_yaml_node *m, const char *what, char *out,
                    size_t size) {
  const ms_yaml_node *n = ms_yaml_node_lookup(m, "name");
  if (!n) {
    rd_error(r, m, "%s: missing key 'name'", what);
    return;
  }
  size_t len;
  const char *t = is_scalar(n) ? ms_yaml_node_text(n, &len) : NULL;
  if (!t || !len) {
    rd_error(r, n, "%s.name: expected a non-empty name", what);
    return;
  }
  if (len >= size || strchr(t, '\x1f')) {
    rd_error(r, n, "%s.name: longer than %zu characters", what, size - 1);
    return;
  }
  memcpy(out, t, len + 1);
}

static void rd_path(reader *r, const ms_yaml_node *m, const char *key, const char *what,
                    char *out, size_t size, int required) {
  const ms_yaml_node *n = ms_yaml_node_lookup(m, key);
  if (!n) {
    if (required) rd_error(r, m, "%s: missing key '%s'", what, key);
    return;
  }
  const char *t = is_scalar(n) ? ms_yaml_node_text(n, NULL) : NULL;
  ms_error e;
  if (!t || !*t) {
    rd_error(r, n, "%s.%s: expected a file name", what, key);
  } else if (ms_config_resolve_path(r->file, t, out, size, &e) != MS_OK) {
    rd_error(r, n, "%s.%s: %s", what, key, e.message);
  } else {
    FILE *f = NULL;
    if (ms_file_open_regular(out, MS_YAML_MAX_FILE_SIZE, "a YAML file", &f, &e) != MS_OK)
      rd_error(r, n, "%s.%s: %s", what, key, e.message);
    else
      fclose(f);
  }
}

static void rd_number(reader *r, const ms_yaml_node *m, const char *key, const char *what,
                      double *out, int duration, double lo, double hi) {
  const ms_yaml_node *n = ms_yaml_node_lookup(m, key);
  if (!n) return;
  ms_error e;
  char path[160];
  snprintf(path, sizeof path, "%s%s%s", what, *what ? "." : "", key);
  double x;
  ms_status st = duration ? ms_yaml_node_duration(r->doc, n, path, &x, &e)
                          : ms_yaml_node_number(r->doc, n, path, &x, &e);
  if (st != MS_OK) RD_PASS_FAIL(r, &e);
  if (!(x >= lo && x <= hi)) RD_FAIL(r, n, "%s: %g is out of range [%g, %g]", path, x, lo, hi);
  *out = x;
}

static void rd_bool(reader *r, const ms_yaml_node *m, const char *key, const char *what,
                    int *out) {
  const ms_yaml_node *n = ms_yaml_node_lookup(m, key);
  if (!n) return;
  ms_error e;
  bool b;
  if (ms_yaml_node_bool(r->doc, n, what, &b, &e) != MS_OK) RD_PASS_FAIL(r, &e);
  *out = b;
}

/* A scalar as an override value: an unquoted number is a number, anything else text. */
static int rd_value(reader *r, const ms_yaml_node *n, const char *what, ms_eval_value *v) {
  memset(v, 0, sizeof *v);
  if (!is_scalar(n)) {
    rd_error(r, n, "%s: expected a number or a text", what);
    return 0;
  }
  size_t len;
  const char *t = ms_yaml_node_text(n, &len);
  double x;
  if (!ms_yaml_node_quoted(n) && ms_yaml_node_number(r->doc, n, what, &x, NULL) == MS_OK) {
    if (!isfinite(x)) {
      rd_error(r, n, "%s: %g is not finite", what, x);
      return 0;
    }
    v->number = x;
    return 1;
  }
  if (len >= sizeof v->text) {
    rd_error(r, n, "%s: longer than %zu characters", what, sizeof v->text - 1);
    return 0;
  }
  v->is_text = 1;
  memcpy(v->text, t, len + 1);
  return 1;
}

static int rd_key(reader *r, const ms_yaml_node *k, const char *what, char *out) {
  size_t len;
  const char *t = is_scalar(k) ? ms_yaml_node_text(k, &len) : NULL;
  if (!t || !len || len >= MS_EVAL_KEY_SIZE) {
    rd_error(r, k, "%s: expected a key path (at most %d characters)", what,
             MS_EVAL_KEY_SIZE - 1);
    return 0;
  }
  memcpy(out, t, len + 1);
  return 1;
}

/* Checks one override against its target by applying it to a default definition. */
static void check_override(reader *r, const ms_yaml_node *at, const ms_config_schema *schema,
                           void *scratch, const ms_eval_param *p) {
  ms_error e;
  if (ms_eval_override_apply(schema, scratch, p, r->file, &e) != MS_OK)
    rd_error(r, at, "%s", e.message);
}

typedef struct targets {
  ms_dp_def *dp;
  ms_mob_env_def *env;
} targets;

static void rd_overrides(reader *r, const ms_yaml_node *m, const char *what,
                         const ms_config_schema *schema, void *scratch, ms_eval_param *out,
                         int *n, int cap) {
  if (!m) return;
  if (ms_yaml_node_type(m) != MS_YAML_MAPPING)
    RD_FAIL(r, m, "%s: expected a mapping of key: value", what);
  for (size_t i = 0; i < ms_yaml_node_count(m); i++) {
    if (*n >= cap) RD_FAIL(r, ms_yaml_node_key(m, i), "%s: more than %d overrides", what, cap);
    ms_eval_param *p = &out[*n];
    const ms_yaml_node *k = ms_yaml_node_key(m, i);
    if (!rd_key(r, k, what, p->key) || !rd_value(r, ms_yaml_node_value(m, i), what, &p->value))
      continue;
    for (int j = 0; j < *n; j++)
      if (!strcmp(out[j].key, p->key)) rd_error(r, k, "%s: '%s' given twice", what, p->key);
    check_override(r, k, schema, scratch, p);
    (*n)++;
  }
}

/* The `kind` of a design's file: module or mob. */
static void design_kind(reader *r, const ms_yaml_node *at, ms_eval_design_def *d) {
  ms_yaml_doc *doc = NULL;
  if (!d->file[0] || ms_yaml_doc_open_file(&doc, d->file, NULL, NULL) != MS_OK) {
    if (d->file[0]) rd_error(r, at, "designs.%s: %s cannot be read as YAML", d->name, d->file);
    return;
  }
  const ms_yaml_node *k = ms_yaml_node_lookup(ms_yaml_doc_root(doc), "kind");
  const char *t = is_scalar(k) ? ms_yaml_node_text(k, NULL) : "";
  d->kind = -1;
  for (int i = 0; i < MS_EVAL_DESIGN_KIND_COUNT; i++)
    if (!strcmp(t, design_kind_names[i])) d->kind = i;
  if (d->kind < 0)
    rd_error(r, at, "designs.%s: %s is a '%s' file, expected kind module or mob", d->name,
             d->file, t);
  ms_yaml_doc_close(doc);
}

static void rd_designs(reader *r, const ms_yaml_node *seq, ms_eval_plan_def *p, targets *t) {
  static const char *const keys[] = {"name", "file", "dp", "overrides", "record", NULL};
  if (!seq) RD_FAIL(r, ms_yaml_doc_root(r->doc), "plan: missing key 'designs'");
  if (ms_yaml_node_type(seq) != MS_YAML_SEQUENCE || !ms_yaml_node_count(seq))
    RD_FAIL(r, seq, "designs: expected a non-empty list");
  for (size_t i = 0; i < ms_yaml_node_count(seq); i++) {
    const ms_yaml_node *m = ms_yaml_node_item(seq, i);
    if (p->n_designs >= MS_EVAL_MAX_DESIGNS)
      RD_FAIL(r, m, "designs: more than %d", MS_EVAL_MAX_DESIGNS);
    ms_eval_design_def *d = &p->designs[p->n_designs++];
    if (!check_keys(r, m, "designs[]", keys)) continue;
    rd_name(r, m, "designs[]", d->name, sizeof d->name);
    rd_path(r, m, "file", "designs[]", d->file, sizeof d->file, 1);
    rd_path(r, m, "dp", "designs[]", d->dp, sizeof d->dp, 0);
    rd_bool(r, m, "record", "designs[].record", &d->record);
    *t->dp = ms_dp_def_default();
    rd_overrides(r, ms_yaml_node_lookup(m, "overrides"), "designs[].overrides", &ms_dp_schema,
                 t->dp, d->overrides, &d->n_overrides, MS_EVAL_MAX_OVERRIDES);
    design_kind(r, m, d);
  }
}

static void rd_scenarios(reader *r, const ms_yaml_node *seq, ms_eval_plan_def *p) {
  static const char *const keys[] = {"name", "file", "duration", "record", NULL};
  if (!seq) { /* one scenario: the default station keeping */
    snprintf(p->scenarios[0].name, sizeof p->scenarios[0].name, "station_keeping");
    p->n_scenarios = 1;
    return;
  }
  if (ms_yaml_node_type(seq) != MS_YAML_SEQUENCE || !ms_yaml_node_count(seq))
    RD_FAIL(r, seq, "scenarios: expected a non-empty list");
  for (size_t i = 0; i < ms_yaml_node_count(seq); i++) {
    const ms_yaml_node *m = ms_yaml_node_item(seq, i);
    if (p->n_scenarios >= MS_EVAL_MAX_SCENARIOS)
      RD_FAIL(r, m, "scenarios: more than %d", MS_EVAL_MAX_SCENARIOS);
    ms_eval_scenario_def *s = &p->scenarios[p->n_scenarios++];
    if (!check_keys(r, m, "scenarios[]", keys)) continue;
    rd_name(r, m, "scenarios[]", s->name, sizeof s->name);
    rd_path(r, m, "file", "scenarios[]", s->file, sizeof s->file, 0);
    rd_number(r, m, "duration", "scenarios[]", &s->duration, 1, 1e-9, 1e9);
    rd_bool(r, m, "record", "scenarios[].record", &s->record);
  }
}

/* One axis: a grid key with its list of numbers, or a zip's keys and rows. */
static void rd_grid(reader *r, const ms_yaml_node *m, ms_eval_env_def *e,
                    ms_mob_env_def *scratch) {
  if (ms_yaml_node_type(m) != MS_YAML_MAPPING)
    RD_FAIL(r, m, "grid: expected a mapping of key: [values]");
  for (size_t i = 0; i < ms_yaml_node_count(m); i++) {
    const ms_yaml_node *k = ms_yaml_node_key(m, i), *v = ms_yaml_node_value(m, i);
    if (e->n_axes >= MS_EVAL_MAX_AXES)
      RD_FAIL(r, k, "grid: more than %d axes and zips", MS_EVAL_MAX_AXES);
    ms_eval_axis *a = &e->axes[e->n_axes];
    memset(a, 0, sizeof *a);
    if (!rd_key(r, k, "grid", a->keys[0])) continue;
    a->n_keys = 1;
    size_t n = ms_yaml_node_count(v);
    if (ms_yaml_node_type(v) != MS_YAML_SEQUENCE || !n || n > MS_EVAL_MAX_AXIS_VALUES) {
      rd_error(r, v, "grid.%s: expected a list of 1 to %d numbers", a->keys[0],
               MS_EVAL_MAX_AXIS_VALUES);
      continue;
    }
    for (size_t j = 0; j < n; j++) {
      ms_error er;
      if (ms_yaml_node_number(r->doc, ms_yaml_node_item(v, j), a->keys[0], &a->values[j][0],
                              &er) != MS_OK)
        rd_pass(r, &er);
      ms_eval_param p = {.value = {.number = a->values[j][0]}};
      snprintf(p.key, sizeof p.key, "%s", a->keys[0]);
      check_override(r, ms_yaml_node_item(v, j), &ms_mob_env_schema, scratch, &p);
    }
    a->n_rows = (int)n;
    e->n_axes++;
  }
}

static void rd_zip(reader *r, const ms_yaml_node *m, ms_eval_env_def *e,
                   ms_mob_env_def *scratch) {
  static const char *const keys[] = {"keys", "rows", NULL};
  if (ms_yaml_node_type(m) == MS_YAML_SEQUENCE) { /* several zips */
    for (size_t i = 0; i < ms_yaml_node_count(m); i++)
      rd_zip(r, ms_yaml_node_item(m, i), e, scratch);
    return;
  }
  if (!check_keys(r, m, "zip", keys)) return;
  if (e->n_axes >= MS_EVAL_MAX_AXES)
    RD_FAIL(r, m, "zip: more than %d axes and zips", MS_EVAL_MAX_AXES);
  ms_eval_axis *a = &e->axes[e->n_axes];
  memset(a, 0, sizeof *a);
  const ms_yaml_node *ks = ms_yaml_node_lookup(m, "keys"),
                     *rows = ms_yaml_node_lookup(m, "rows");
  size_t nk = ms_yaml_node_count(ks), nr = ms_yaml_node_count(rows);
  if (!ks || ms_yaml_node_type(ks) != MS_YAML_SEQUENCE || !nk || nk > MS_EVAL_MAX_ZIP_KEYS)
    RD_FAIL(r, ks ? ks : m, "zip.keys: expected a list of 1 to %d key paths",
            MS_EVAL_MAX_ZIP_KEYS);
  if (!rows || ms_yaml_node_type(rows) != MS_YAML_SEQUENCE || !nr ||
      nr > MS_EVAL_MAX_AXIS_VALUES)
    RD_FAIL(r, rows ? rows : m, "zip.rows: expected a list of 1 to %d rows",
            MS_EVAL_MAX_AXIS_VALUES);
  for (size_t i = 0; i < nk; i++)
    if (!rd_key(r, ms_yaml_node_item(ks, i), "zip.keys", a->keys[i])) return;
  a->n_keys = (int)nk;
  for (size_t j = 0; j < nr; j++) {
    const ms_yaml_node *row = ms_yaml_node_item(rows, j);
    if (ms_yaml_node_type(row) != MS_YAML_SEQUENCE || ms_yaml_node_count(row) != nk) {
      rd_error(r, row, "zip.rows[%zu]: expected %zu numbers, one per key", j, nk);
      continue;
    }
    for (size_t i = 0; i < nk; i++) {
      ms_error er;
      if (ms_yaml_node_number(r->doc, ms_yaml_node_item(row, i), a->keys[i], &a->values[j][i],
                              &er) != MS_OK) {
        rd_pass(r, &er);
        continue;
      }
      ms_eval_param p = {.value = {.number = a->values[j][i]}};
      snprintf(p.key, sizeof p.key, "%s", a->keys[i]);
      check_override(r, ms_yaml_node_item(row, i), &ms_mob_env_schema, scratch, &p);
    }
  }
  a->n_rows = (int)nr;
  e->n_axes++;
}

static void rd_env_cases(reader *r, const ms_yaml_node *seq, ms_eval_env_def *e,
                         ms_mob_env_def *scratch) {
  if (ms_yaml_node_type(seq) != MS_YAML_SEQUENCE) RD_FAIL(r, seq, "cases: expected a list");
  for (size_t i = 0; i < ms_yaml_node_count(seq); i++) {
    const ms_yaml_node *m = ms_yaml_node_item(seq, i);
    if (e->n_cases >= MS_EVAL_MAX_ENV_CASES)
      RD_FAIL(r, m, "cases: more than %d", MS_EVAL_MAX_ENV_CASES);
    ms_eval_env_case_def *c = &e->cases[e->n_cases++];
    if (ms_yaml_node_type(m) != MS_YAML_MAPPING) {
      rd_error(r, m, "cases[]: expected a mapping (name and overrides)");
      continue;
    }
    rd_name(r, m, "cases[]", c->name, sizeof c->name);
    for (size_t j = 0; j < ms_yaml_node_count(m); j++) {
      const ms_yaml_node *k = ms_yaml_node_key(m, j);
      if (is_scalar(k) && !strcmp(ms_yaml_node_text(k, NULL), "name")) continue;
      if (c->n_params >= MS_EVAL_MAX_CASE_PARAMS) {
        rd_error(r, k, "cases[]: more than %d overrides", MS_EVAL_MAX_CASE_PARAMS);
        break;
      }
      ms_eval_param *p = &c->params[c->n_params];
      if (!rd_key(r, k, "cases[]", p->key) ||
          !rd_value(r, ms_yaml_node_value(m, j), "cases[]", &p->value))
        continue;
      check_override(r, k, &ms_mob_env_schema, scratch, p);
      c->n_params++;
    }
    for (int j = 0; j + 1 < e->n_cases; j++)
      if (!strcmp(e->cases[j].name, c->name))
        rd_error(r, m, "environments.%s.cases: the name '%s' is given twice", e->name, c->name);
  }
}

static void rd_environments(reader *r, const ms_yaml_node *seq, ms_eval_plan_def *p,
                            targets *t) {
  static const char *const keys[] = {"name", "file",  "overrides", "grid",
                                     "zip",  "cases", "record",    NULL};
  if (!seq) RD_FAIL(r, ms_yaml_doc_root(r->doc), "plan: missing key 'environments'");
  if (ms_yaml_node_type(seq) != MS_YAML_SEQUENCE || !ms_yaml_node_count(seq))
    RD_FAIL(r, seq, "environments: expected a non-empty list");
  for (size_t i = 0; i < ms_yaml_node_count(seq); i++) {
    const ms_yaml_node *m = ms_yaml_node_item(seq, i);
    if (p->n_environments >= MS_EVAL_MAX_ENVIRONMENTS)
      RD_FAIL(r, m, "environments: more than %d", MS_EVAL_MAX_ENVIRONMENTS);
    ms_eval_env_def *e = &p->environments[p->n_environments++];
    if (!check_keys(r, m, "environments[]", keys)) continue;
    rd_name(r, m, "environments[]", e->name, sizeof e->name);
    rd_path(r, m, "file", "environments[]", e->file, sizeof e->file, 1);
    rd_bool(r, m, "record", "environments[].record", &e->record);
    *t->env = ms_mob_env_def_default();
    rd_overrides(r, ms_yaml_node_lookup(m, "overrides"), "environments[].overrides",
                 &ms_mob_env_schema, t->env, e->overrides, &e->n_overrides,
                 MS_EVAL_MAX_OVERRIDES);
    const ms_yaml_node *g = ms_yaml_node_lookup(m, "grid"), *z = ms_yaml_node_lookup(m, "zip"),
                       *c = ms_yaml_node_lookup(m, "cases");
    if (g) rd_grid(r, g, e, t->env);
    if (z) rd_zip(r, z, e, t->env);
    if (c) rd_env_cases(r, c, e, t->env);
    /* a key varied twice (in two axes, or fixed and varied) has no single meaning */
    for (int a = 0; a < e->n_axes; a++)
      for (int k = 0; k < e->axes[a].n_keys; k++) {
        const char *key = e->axes[a].keys[k];
        for (int o = 0; o < e->n_overrides; o++)
          if (!strcmp(e->overrides[o].key, key))
            rd_error(r, m, "environments.%s: '%s' is both a fixed override and varied", e->name,
                     key);
        for (int b = a; b < e->n_axes; b++)
          for (int l = b == a ? k + 1 : 0; l < e->axes[b].n_keys; l++)
            if (!strcmp(e->axes[b].keys[l], key))
              rd_error(r, m, "environments.%s: '%s' is varied twice", e->name, key);
      }
  }
}

static void rd_criteria(reader *r, const ms_yaml_node *m, ms_eval_criteria_def *c) {
  static const char *const keys[] = {"warmup",         "measures",          "limits",
                                     "position_limit", "heading_limit_deg", NULL};
  if (!m || !check_keys(r, m, "criteria", keys)) return;
  rd_number(r, m, "warmup", "criteria", &c->warmup, 1, 0, 1e9);
  /* the operability's limits: > 0 (a zero limit would fail every sample but an exact
   * zero error, which says nothing) */
  rd_number(r, m, "position_limit", "criteria", &c->position_limit, 0, 1e-6, 1e9);
  if (ms_yaml_node_lookup(m, "heading_limit_deg")) {
    double deg = 0;
    rd_number(r, m, "heading_limit_deg", "criteria", &deg, 0, 1e-6, 180);
    c->heading_limit = deg * MS_DEG;
  }
  const ms_yaml_node *ms = ms_yaml_node_lookup(m, "measures");
  if (ms) {
    if (ms_yaml_node_type(ms) != MS_YAML_SEQUENCE ||
        ms_yaml_node_count(ms) > MS_EVAL_MAX_MEASURES)
      RD_FAIL(r, ms, "criteria.measures: expected a list of at most %d names",
              MS_EVAL_MAX_MEASURES);
    for (size_t i = 0; i < ms_yaml_node_count(ms); i++) {
      const ms_yaml_node *n = ms_yaml_node_item(ms, i);
      size_t len;
      const char *t = is_scalar(n) ? ms_yaml_node_text(n, &len) : NULL;
      if (!t || !len || len >= MS_EVAL_NAME_SIZE) {
        rd_error(r, n, "criteria.measures[%zu]: expected a measure's name", i);
        continue;
      }
      memcpy(c->measures[c->n_measures++], t, len + 1);
    }
  }
  const ms_yaml_node *ls = ms_yaml_node_lookup(m, "limits");
  if (!ls) return;
  if (ms_yaml_node_type(ls) != MS_YAML_MAPPING || ms_yaml_node_count(ls) > MS_EVAL_MAX_LIMITS)
    RD_FAIL(r, ls, "criteria.limits: expected a mapping of at most %d measure: {min, max}",
            MS_EVAL_MAX_LIMITS);
  static const char *const lkeys[] = {"min", "max", NULL};
  for (size_t i = 0; i < ms_yaml_node_count(ls); i++) {
    ms_eval_limit *l = &c->limits[c->n_limits];
    const ms_yaml_node *k = ms_yaml_node_key(ls, i), *v = ms_yaml_node_value(ls, i);
    size_t len;
    const char *t = is_scalar(k) ? ms_yaml_node_text(k, &len) : NULL;
    if (!t || !len || len >= MS_EVAL_NAME_SIZE) {
      rd_error(r, k, "criteria.limits: expected a measure's name");
      continue;
    }
    memcpy(l->measure, t, len + 1);
    if (!check_keys(r, v, "criteria.limits[]", lkeys)) continue;
    l->min = -INFINITY, l->max = INFINITY;
    l->has_min = ms_yaml_node_lookup(v, "min") != NULL;
    l->has_max = ms_yaml_node_lookup(v, "max") != NULL;
    rd_number(r, v, "min", l->measure, &l->min, 0, -1e300, 1e300);
    rd_number(r, v, "max", l->measure, &l->max, 0, -1e300, 1e300);
    if (!l->has_min && !l->has_max)
      rd_error(r, v, "criteria.limits.%s: give min, max or both", l->measure);
    c->n_limits++;
  }
}

static void check_unique(reader *r, const char *what, const char *a, const char *b) {
  if (a[0] && !strcmp(a, b)) rd_error(r, NULL, "%s: the name '%s' is given twice", what, a);
}

static void rd_plan(reader *r, ms_eval_plan_def *p, targets *t) {
  static const char *const keys[] = {"kind",     "name",         "seed",       "duration",
                                     "dt",       "replications", "wall_limit", "record_every",
                                     "criteria", "designs",      "scenarios",  "environments",
                                     NULL};
  const ms_yaml_node *root = ms_yaml_doc_root(r->doc);
  if (!check_keys(r, root, "plan", keys)) return;
  const ms_yaml_node *k = ms_yaml_node_lookup(root, "kind");
  if (!k || !is_scalar(k) || strcmp(ms_yaml_node_text(k, NULL), "plan"))
    RD_FAIL(r, k ? k : root, "plan: expected 'kind: plan'");
  rd_name(r, root, "plan", p->name, sizeof p->name);
  const ms_yaml_node *s = ms_yaml_node_lookup(root, "seed");
  rd_number(r, root, "seed", "", &p->seed, 0, 0, 9007199254740992.0);
  if (s && p->seed != floor(p->seed)) rd_error(r, s, "seed: expected an integer");
  if (!ms_yaml_node_lookup(root, "duration")) rd_error(r, root, "plan: missing key 'duration'");
  rd_number(r, root, "duration", "", &p->duration, 1, 1e-9, 1e9);
  rd_number(r, root, "dt", "", &p->dt, 1, 1e-6, 60);
  double reps = p->replications;
  rd_number(r, root, "replications", "", &reps, 0, 1, 10000);
  if (reps != floor(reps))
    rd_error(r, ms_yaml_node_lookup(root, "replications"), "replications: expected an integer");
  p->replications = (int)reps;
  rd_number(r, root, "wall_limit", "", &p->wall_limit, 1, 0, 1e7);
  rd_number(r, root, "record_every", "", &p->record_every, 1, 1e-6, 1e9);
  rd_criteria(r, ms_yaml_node_lookup(root, "criteria"), &p->criteria);
  rd_designs(r, ms_yaml_node_lookup(root, "designs"), p, t);
  rd_scenarios(r, ms_yaml_node_lookup(root, "scenarios"), p);
  rd_environments(r, ms_yaml_node_lookup(root, "environments"), p, t);
  for (int i = 0; i < p->n_designs; i++)
    for (int j = i + 1; j < p->n_designs; j++)
      check_unique(r, "designs", p->designs[i].name, p->designs[j].name);
  for (int i = 0; i < p->n_scenarios; i++)
    for (int j = i + 1; j < p->n_scenarios; j++)
      check_unique(r, "scenarios", p->scenarios[i].name, p->scenarios[j].name);
  for (int i = 0; i < p->n_environments; i++)
    for (int j = i + 1; j < p->n_environments; j++)
      check_unique(r, "environments", p->environments[i].name, p->environments[j].name);
  if (!r->errors && p->criteria.warmup >= p->duration)
    rd_error(r, root,
             "criteria.warmup (%g s) is not shorter than the duration (%g s): no sample "
             "would be counted",
             p->criteria.warmup, p->duration);
  for (int i = 0; !r->errors && i < p->n_scenarios; i++)
    if (p->scenarios[i].duration > 0 && p->criteria.warmup >= p->scenarios[i].duration)
      rd_error(r, root,
               "scenarios.%s: its duration (%g s) is not longer than the warm-up (%g s)",
               p->scenarios[i].name, p->scenarios[i].duration, p->criteria.warmup);
}

/* -------------------------------------------------------------- expansion -- */

static int param_cmp(const void *a, const void *b) {
  return strcmp(((const ms_eval_param *)a)->key, ((const ms_eval_param *)b)->key);
}

int ms_eval_case_params(const ms_eval_plan *p, const ms_eval_case *c, ms_eval_param *out) {
  const ms_eval_env_def *e = &p->def.environments[c->environment];
  int n = 0;
  for (int i = 0; i < e->n_overrides; i++) out[n++] = e->overrides[i];
  if (c->env_case >= 0) {
    const ms_eval_env_case_def *ec = &e->cases[c->env_case];
    for (int i = 0; i < ec->n_params; i++) out[n++] = ec->params[i];
  } else {
    for (int a = 0; a < e->n_axes; a++)
      for (int k = 0; k < e->axes[a].n_keys; k++) {
        memset(&out[n], 0, sizeof out[n]);
        snprintf(out[n].key, sizeof out[n].key, "%s", e->axes[a].keys[k]);
        out[n++].value.number = e->axes[a].values[c->rows[a]][k];
      }
  }
  return n;
}

static uint64_t hash_str(uint64_t h, const char *s) {
  h = ms_hash_bytes(h, s, strlen(s));
  return ms_hash_bytes(h, "\x1f", 1); /* a separator no name holds */
}

static uint64_t hash_params(uint64_t h, ms_eval_param *ps, int n) {
  qsort(ps, (size_t)n, sizeof *ps, param_cmp);
  for (int i = 0; i < n; i++) {
    char v[MS_EVAL_TEXT_SIZE + 8];
    eval_value_text(&ps[i].value, v, sizeof v);
    h = hash_str(hash_str(h, ps[i].key), v);
  }
  return h;
}

/* The hash of a case's content without its replicate: the case part of its id. */
static uint64_t case_content_hash(const ms_eval_plan *p, const ms_eval_case *c) {
  const ms_eval_plan_def *d = &p->def;
  const ms_eval_design_def *de = &d->designs[c->design];
  ms_eval_param ps[MS_EVAL_MAX_CASE_OVERRIDES];
  char num[96];
  uint64_t h = hash_str(MS_HASH_INIT, "mobshift case 1");
  h = hash_str(hash_str(h, "design"), de->name);
  memcpy(ps, de->overrides, sizeof(ms_eval_param) * (size_t)de->n_overrides);
  h = hash_params(h, ps, de->n_overrides);
  h = hash_str(hash_str(h, "scenario"), d->scenarios[c->scenario].name);
  h = hash_str(hash_str(h, "environment"), d->environments[c->environment].name);
  h = hash_str(hash_str(h, "variant"),
               c->env_case >= 0 ? d->environments[c->environment].cases[c->env_case].name : "");
  int n = ms_eval_case_params(p, c, ps);
  h = hash_params(h, ps, n);
  snprintf(num, sizeof num, "%.17g %.17g %.17g", c->duration, d->dt, d->criteria.warmup);
  return hash_str(h, num);
}

/* The hash of what a case's world is built from, its random streams' part of the seed:
 * the design (name, overrides), the environment and its variant (name, explicit case,
 * override values) and dt - not the scenario nor the duration, so the scenarios of one
 * (design, variant, replicate) draw the same streams (common random numbers) and share
 * a prefix up to their first different command. */
static uint64_t case_stream_hash(const ms_eval_plan *p, const ms_eval_case *c) {
  const ms_eval_plan_def *d = &p->def;
  const ms_eval_design_def *de = &d->designs[c->design];
  ms_eval_param ps[MS_EVAL_MAX_CASE_OVERRIDES];
  char num[48];
  uint64_t h = hash_str(MS_HASH_INIT, "mobshift streams 1");
  h = hash_str(hash_str(h, "design"), de->name);
  memcpy(ps, de->overrides, sizeof(ms_eval_param) * (size_t)de->n_overrides);
  h = hash_params(h, ps, de->n_overrides);
  h = hash_str(hash_str(h, "environment"), d->environments[c->environment].name);
  h = hash_str(hash_str(h, "variant"),
               c->env_case >= 0 ? d->environments[c->environment].cases[c->env_case].name : "");
  int n = ms_eval_case_params(p, c, ps);
  h = hash_params(h, ps, n);
  snprintf(num, sizeof num, "%.17g", d->dt);
  return hash_str(h, num);
}

/* The splitmix64 finaliser (Steele, Lea and Flood 2014; constants from Vigna's
 * splitmix64.c): FNV-1a's last bytes reach few high bits, so ids of replicates would
 * share their first digits; mixed, every bit depends on every byte. */
static uint64_t mix64(uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

static ms_status add_case(ms_eval_plan *p, const ms_eval_case *proto, int cap, ms_error *err) {
  const ms_eval_plan_def *d = &p->def;
  uint64_t content = case_content_hash(p, proto), streams = case_stream_hash(p, proto);
  for (int r = 0; r < d->replications; r++) {
    if (p->n_cases >= cap)
      return ms_error_set(err, MS_ERR_LIMIT, "%s: the plan has more than %d cases", d->source,
                          MS_EVAL_MAX_CASES);
    ms_eval_case *c = &p->cases[p->n_cases++];
    *c = *proto;
    c->replicate = r;
    char rep[32];
    snprintf(rep, sizeof rep, "replicate %d", r);
    uint64_t id = mix64(hash_str(content, rep));
    snprintf(c->id, sizeof c->id, "%016llx", (unsigned long long)id);
    c->seed = ms_seed_derive((uint64_t)d->seed, streams, (uint64_t)r, 0);
  }
  return MS_OK;
}

static int case_id_cmp(const void *a, const void *b) {
  return strcmp(((const ms_eval_case *)a)->id, ((const ms_eval_case *)b)->id);
}

static ms_status expand(ms_eval_plan *p, ms_error *err) {
  const ms_eval_plan_def *d = &p->def;
  /* count first: the product of every axis can be large */
  double n = 0;
  for (int e = 0; e < d->n_environments; e++) {
    const ms_eval_env_def *en = &d->environments[e];
    double v = 1;
    for (int a = 0; a < en->n_axes; a++) v *= en->axes[a].n_rows;
    if (en->n_axes == 0 && en->n_cases > 0) v = 0;
    n += v + en->n_cases;
  }
  n *= (double)d->n_designs * d->n_scenarios * d->replications;
  if (n > MS_EVAL_MAX_CASES)
    return ms_error_set(err, MS_ERR_LIMIT, "%s: the plan expands to %.0f cases, more than %d",
                        d->source, n, MS_EVAL_MAX_CASES);
  int cap = (int)n;
  p->cases = calloc((size_t)(cap ? cap : 1), sizeof *p->cases);
  if (!p->cases) return ms_error_set(err, MS_ERR_NOMEM, "out of memory for %d cases", cap);
  for (int de = 0; de < d->n_designs; de++)
    for (int s = 0; s < d->n_scenarios; s++)
      for (int e = 0; e < d->n_environments; e++) {
        const ms_eval_env_def *en = &d->environments[e];
        ms_eval_case proto;
        memset(&proto, 0, sizeof proto);
        proto.design = de, proto.scenario = s, proto.environment = e;
        proto.record = d->designs[de].record || d->scenarios[s].record || en->record;
        proto.duration = d->scenarios[s].duration > 0 ? d->scenarios[s].duration : d->duration;
        proto.env_case = -1;
        if (en->n_axes > 0 || en->n_cases == 0) {
          /* every combination of the axes' rows, the last axis fastest */
          for (;;) {
            ms_status st = add_case(p, &proto, cap, err);
            if (st != MS_OK) return st;
            int a = en->n_axes - 1;
            while (a >= 0 && ++proto.rows[a] == en->axes[a].n_rows) proto.rows[a--] = 0;
            if (a < 0) break;
          }
        }
        for (int k = 0; k < en->n_cases; k++) {
          proto.env_case = k;
          memset(proto.rows, 0, sizeof proto.rows);
          ms_status st = add_case(p, &proto, cap, err);
          if (st != MS_OK) return st;
        }
      }
  /* two cases of the same content (an explicit case equal to a grid variant of the same
   * name set) would share an id: refused */
  ms_eval_case *sorted = malloc(sizeof *sorted * (size_t)(p->n_cases ? p->n_cases : 1));
  if (!sorted) return ms_error_set(err, MS_ERR_NOMEM, "out of memory for %d cases", p->n_cases);
  memcpy(sorted, p->cases, sizeof *sorted * (size_t)p->n_cases);
  qsort(sorted, (size_t)p->n_cases, sizeof *sorted, case_id_cmp);
  ms_status st = MS_OK;
  uint64_t h = hash_str(MS_HASH_INIT, d->name);
  for (int i = 0; i < p->n_cases; i++) {
    if (i > 0 && !strcmp(sorted[i].id, sorted[i - 1].id)) {
      st = ms_error_set(err, MS_ERR_SCHEMA,
                        "%s: two cases have the same content (id %s): "
                        "environment '%s' lists a variant twice",
                        d->source, sorted[i].id, d->environments[sorted[i].environment].name);
      break;
    }
    h = hash_str(h, sorted[i].id);
  }
  p->hash = h;
  free(sorted);
  return st;
}

/* ------------------------------------------------------------------ entry -- */

static ms_status plan_from_doc(ms_yaml_doc *doc, const char *name, ms_eval_plan **out,
                               ms_diags *diags, ms_error *err) {
  ms_eval_plan *p = calloc(1, sizeof *p);
  targets t = {malloc(sizeof *t.dp), malloc(sizeof *t.env)};
  ms_status st = MS_OK;
  if (!p || !t.dp || !t.env) {
    st = ms_error_set(err, MS_ERR_NOMEM, "out of memory reading the plan %s", name);
    goto done;
  }
  ms_eval_plan_def *d = &p->def;
  d->dt = 0.5, d->replications = 1, d->record_every = 10.0, d->criteria.warmup = 600.0;
  d->criteria.position_limit = 5.0, d->criteria.heading_limit = 2.0 * MS_DEG;
  snprintf(d->source, sizeof d->source, "%s", name);
  reader r = {doc, diags, err, 0, name};
  rd_plan(&r, d, &t);
  if (r.errors) {
    st = MS_ERR_SCHEMA;
    goto done;
  }
  double steps = d->duration / d->dt;
  if (fabs(steps - floor(steps + 0.5)) > 1e-9 * fmax(1.0, steps)) {
    st = ms_error_set(err, MS_ERR_SCHEMA,
                      "%s: the duration (%g s) is not a whole number of "
                      "steps dt (%g s)",
                      name, d->duration, d->dt);
    ms_diags_add(diags, st, NULL, -1, 0, "%s", err ? err->message : "");
    goto done;
  }
  st = expand(p, err);
  if (st != MS_OK) ms_diags_add(diags, st, NULL, -1, 0, "%s", err ? err->message : "");
done:
  free(t.dp);
  free(t.env);
  if (st != MS_OK) {
    ms_eval_plan_free(p);
    p = NULL;
  }
  *out = p;
  return st;
}

ms_status ms_eval_plan_load(const char *path, ms_eval_plan **out, ms_diags *diags,
                            ms_error *err) {
  ms_yaml_doc *doc = NULL;
  *out = NULL;
  ms_status st = ms_yaml_doc_open_file(&doc, path, diags, err);
  if (st != MS_OK) return st;
  st = plan_from_doc(doc, path, out, diags, err);
  ms_yaml_doc_close(doc);
  return st;
}

ms_status ms_eval_plan_load_buffer(const char *name, const char *buf, size_t len,
                                   ms_eval_plan **out, ms_diags *diags, ms_error *err) {
  ms_yaml_doc *doc = NULL;
  *out = NULL;
  ms_status st = ms_yaml_doc_open_buffer(&doc, name, buf, len, diags, err);
  if (st != MS_OK) return st;
  st = plan_from_doc(doc, name, out, diags, err);
  ms_yaml_doc_close(doc);
  return st;
}

void ms_eval_plan_free(ms_eval_plan *p) {
  if (!p) return;
  free(p->cases);
  free(p);
}

const ms_eval_plan_def *ms_eval_plan_def_of(const ms_eval_plan *p) { return &p->def; }
int ms_eval_plan_case_count(const ms_eval_plan *p) { return p->n_cases; }
const ms_eval_case *ms_eval_plan_case(const ms_eval_plan *p, int i) {
  return i >= 0 && i < p->n_cases ? &p->cases[i] : NULL;
}
int ms_eval_plan_find(const ms_eval_plan *p, const char *id) {
  for (int i = 0; i < p->n_cases; i++)
    if (!strcmp(p->cases[i].id, id)) return i;
  return -1;
}
uint64_t ms_eval_plan_hash(const ms_eval_plan *p) { return p->hash; }

int ms_eval_case_json(const ms_eval_plan *p, const ms_eval_case *c, char *buf, size_t size) {
  const ms_eval_plan_def *d = &p->def;
  size_t len = 0;
  char num[96];
  if (size) buf[0] = '\0';
  append(buf, size, &len, "{\"design\":");
  eval_json_string(buf, size, &len, d->designs[c->design].name);
  append(buf, size, &len, ",\"scenario\":");
  eval_json_string(buf, size, &len, d->scenarios[c->scenario].name);
  append(buf, size, &len, ",\"environment\":");
  eval_json_string(buf, size, &len, d->environments[c->environment].name);
  append(buf, size, &len, ",\"variant\":");
  eval_json_string(
      buf, size, &len,
      c->env_case >= 0 ? d->environments[c->environment].cases[c->env_case].name : "");
  snprintf(num, sizeof num, ",\"replicate\":%d,\"seed\":%llu,\"duration\":%.17g,\"dt\":%.17g",
           c->replicate, (unsigned long long)c->seed, c->duration, d->dt);
  append(buf, size, &len, num);
  const ms_eval_design_def *de = &d->designs[c->design];
  ms_eval_param ps[MS_EVAL_MAX_CASE_OVERRIDES];
  for (int pass = 0; pass < 2; pass++) {
    int n = pass ? ms_eval_case_params(p, c, ps) : de->n_overrides;
    const ms_eval_param *src = pass ? ps : de->overrides;
    append(buf, size, &len, pass ? ",\"environment_overrides\":{" : ",\"design_overrides\":{");
    for (int i = 0; i < n; i++) {
      if (i) append(buf, size, &len, ",");
      eval_json_string(buf, size, &len, src[i].key);
      append(buf, size, &len, ":");
      if (src[i].value.is_text) {
        eval_json_string(buf, size, &len, src[i].value.text);
      } else {
        snprintf(num, sizeof num, "%.17g", src[i].value.number);
        append(buf, size, &len, num);
      }
    }
    append(buf, size, &len, "}");
  }
  append(buf, size, &len, "}");
  return (int)len;
}
