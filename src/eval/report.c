/* The report of a results store (report.h, docs/report.md).
 *
 * Cases, metrics and series come through the store's read API. Two things that API
 * does not give are read here from the file itself, read-only: the designs in plan
 * order and each case's environment variant (the explicit case's name, or for a grid
 * variant its overrides from the `params` JSON) with its `record` flag. */
#include <mobshift/eval_capability.h>
#include <mobshift/eval_report.h>
#include <mobshift/eval_view.h>
#include <mobshift/mobile_base.h>

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <sqlite3.h>

#include "base/ms_math.h"

#define RP_LABEL_SIZE 256
#define RP_NAME_CAP0 64

static const char *const better_names[] = {
#define MS_X_(name, text) text,
    MS_REPORT_BETTER_LIST(MS_X_)
#undef MS_X_
};
static const char *const plot_names[] = {
#define MS_X_(name, text) text,
    MS_REPORT_PLOT_LIST(MS_X_)
#undef MS_X_
};

const char *ms_report_better_name(ms_report_better b) {
  return (unsigned)b < MS_REPORT_BETTER_COUNT ? better_names[b] : "?";
}
const char *ms_report_plot_kind_name(ms_report_plot_kind k) {
  return (unsigned)k < MS_REPORT_PLOT_COUNT ? plot_names[k] : "?";
}

static int ends_with(const char *s, const char *tail) {
  size_t n = strlen(s), m = strlen(tail);
  return n >= m && !strcmp(s + n - m, tail);
}

ms_report_better ms_report_better_of(const char *metric) {
  const char *dot = strrchr(metric, '.');
  const char *m = dot ? dot + 1 : metric;
  if (ends_with(m, "_uptime") || ends_with(m, "_fraction") || !strcmp(m, "criteria_met"))
    return MS_REPORT_BETTER_HIGHER;
  if (!strcmp(m, "samples") || !strcmp(m, "transit_samples") || !strncmp(m, "time_", 5))
    return MS_REPORT_BETTER_NONE;
  if (!strncmp(m, "event_", 6) && ends_with(m, "_time"))
    return MS_REPORT_BETTER_NONE; /* event_K_time, event_K_recovery_time (-1: never) */
  return MS_REPORT_BETTER_LOWER;
}

/* ----------------------------------------------------------------- text -- */

void ms_report_text_init(ms_report_text *t) { memset(t, 0, sizeof *t); }
void ms_report_text_free(ms_report_text *t) {
  if (!t) return;
  free(t->s);
  memset(t, 0, sizeof *t);
}

static int text_reserve(ms_report_text *t, size_t extra) {
  if (t->failed) return 0;
  if (t->len + extra + 1 <= t->cap) return 1;
  size_t cap = t->cap ? t->cap : 4096;
  while (cap < t->len + extra + 1) cap *= 2;
  char *s = realloc(t->s, cap);
  if (!s) return t->failed = 1, 0;
  t->s = s, t->cap = cap;
  return 1;
}

void ms_report_text_printf(ms_report_text *t, const char *fmt, ...) {
  char small[512];
  va_list ap;
  va_start(ap, fmt);
  int n = vsnprintf(small, sizeof small, fmt, ap);
  va_end(ap);
  if (n < 0 || !text_reserve(t, (size_t)n)) return;
  if ((size_t)n < sizeof small) {
    memcpy(t->s + t->len, small, (size_t)n + 1);
  } else {
    va_start(ap, fmt);
    vsnprintf(t->s + t->len, (size_t)n + 1, fmt, ap);
    va_end(ap);
  }
  t->len += (size_t)n;
}

static void text_put(ms_report_text *t, const char *s, size_t n) {
  if (!text_reserve(t, n)) return;
  memcpy(t->s + t->len, s, n);
  t->len += n;
  t->s[t->len] = '\0';
}

void ms_report_text_html(ms_report_text *t, const char *s) {
  for (; *s; s++) {
    switch (*s) {
      case '&':
        text_put(t, "&amp;", 5);
        break;
      case '<':
        text_put(t, "&lt;", 4);
        break;
      case '>':
        text_put(t, "&gt;", 4);
        break;
      case '"':
        text_put(t, "&quot;", 6);
        break;
      case '\'':
        text_put(t, "&#39;", 5);
        break;
      default:
        text_put(t, s, 1);
    }
  }
}

/* s inside a gnuplot single-quoted string: ' doubled, control characters as spaces. */
static void text_gp(ms_report_text *t, const char *s) {
  for (; *s; s++) {
    if (*s == '\'')
      text_put(t, "''", 2);
    else if ((unsigned char)*s < 0x20)
      text_put(t, " ", 1);
    else
      text_put(t, s, 1);
  }
}

/* --------------------------------------------------------------- report -- */

typedef struct rp_case {
  char id[MS_EVAL_ID_SIZE];
  int design, group, replicate, record;
  ms_eval_case_status status;
  char *reason; /* failed cases: owned */
} rp_case;

typedef struct rp_group {
  char scenario[MS_EVAL_NAME_SIZE], environment[MS_EVAL_NAME_SIZE];
  char variant[RP_LABEL_SIZE];
} rp_group;

typedef struct rp_name {
  char name[MS_EVAL_NAME_SIZE];
  char unit[8];
} rp_name;

typedef struct rp_acc {
  double sum; /* of the finite values [the metric's unit] */
  long n;
} rp_acc;

typedef struct rp_plot {
  ms_report_plot_kind kind;
  long c;      /* the case */
  int modules; /* in its series */
} rp_plot;

struct ms_report {
  ms_report_def def;
  char path[1024];
  ms_eval_store *store;
  char plan[MS_EVAL_NAME_SIZE];
  char designs[MS_EVAL_MAX_DESIGNS][MS_EVAL_NAME_SIZE];
  int n_designs;
  rp_case *cases;
  long n_cases, n_done, n_failed, n_recorded;
  rp_group *groups;
  int n_groups, cap_groups;
  int *group_order; /* groups sorted by scenario, environment, variant */
  int *group_rank;
  rp_name *names;
  int n_names, cap_names;
  rp_acc *acc; /* [group][design][cap_names] */
  rp_plot *plots;
  int n_plots;
  /* DP capability (Level 1, intact) of each design, computed from its files: cap[d]
   * valid when cap_ok[d], else cap_note[d] says why not */
  ms_cap_result *cap;
  int cap_ok[MS_EVAL_MAX_DESIGNS];
  char cap_note[MS_EVAL_MAX_DESIGNS][192];
  int n_cap; /* designs with a polar */
  /* the designs' files as the store names them (owned; NULL when not given) */
  char *dkind[MS_EVAL_MAX_DESIGNS], *dfile[MS_EVAL_MAX_DESIGNS], *ddp[MS_EVAL_MAX_DESIGNS],
      *dover[MS_EVAL_MAX_DESIGNS];
  char **views; /* [n_view_slots]: the animated view of plot k's case (footprints), or NULL */
  int n_view_slots, n_views;
};

ms_report_def ms_report_def_default(void) {
  ms_report_def d;
  memset(&d, 0, sizeof d);
  d.max_cases = 24;
  d.width = 560;
  d.height = 400;
  d.capability = 1;
  d.views = 1;
  return d;
}

void ms_report_free(ms_report *r) {
  if (!r) return;
  for (long i = 0; i < r->n_cases; i++) free(r->cases[i].reason);
  free(r->cases);
  free(r->groups);
  free(r->group_order);
  free(r->group_rank);
  free(r->names);
  free(r->acc);
  for (int k = 0; k < r->n_view_slots; k++) free(r->views[k]);
  free(r->views);
  for (int d = 0; d < MS_EVAL_MAX_DESIGNS; d++)
    free(r->dkind[d]), free(r->dfile[d]), free(r->ddp[d]), free(r->dover[d]);
  free(r->plots);
  free(r->cap);
  ms_eval_store_close(r->store);
  free(r);
}

/* What the read API lacks: designs in plan order, variant labels and record flags. */
typedef struct rp_label {
  char id[MS_EVAL_ID_SIZE];
  char variant[RP_LABEL_SIZE];
  int record;
} rp_label;

static ms_status sql_fail(sqlite3 *db, const char *path, ms_error *err) {
  return ms_error_set(err, MS_ERR_IO, "%s: %s", path, db ? sqlite3_errmsg(db) : "cannot open");
}

static ms_status read_labels(ms_report *r, rp_label **labels, long *n_labels, ms_error *err) {
  sqlite3 *db = NULL;
  sqlite3_stmt *q = NULL;
  ms_status st = MS_OK;
  long n = 0, cap = 0;
  rp_label *L = NULL;
  if (sqlite3_open_v2(r->path, &db, SQLITE_OPEN_READONLY, NULL) != SQLITE_OK) {
    st = sql_fail(db, r->path, err);
    goto done;
  }
  sqlite3_busy_timeout(db, 10000);
  if (sqlite3_prepare_v2(db, "SELECT name FROM designs ORDER BY rowid", -1, &q, NULL) !=
      SQLITE_OK) {
    st = sql_fail(db, r->path, err);
    goto done;
  }
  while (sqlite3_step(q) == SQLITE_ROW && r->n_designs < MS_EVAL_MAX_DESIGNS) {
    const unsigned char *t = sqlite3_column_text(q, 0);
    snprintf(r->designs[r->n_designs++], MS_EVAL_NAME_SIZE, "%s", t ? (const char *)t : "");
  }
  sqlite3_finalize(q);
  q = NULL;
  /* a grid variant is named by its overrides (the environment's fixed ones included) */
  static const char *const sql =
      "SELECT c.id, c.record, CASE WHEN coalesce(c.variant, '') <> '' THEN c.variant ELSE "
      "coalesce((SELECT group_concat(j.key || ' = ' || j.value, ', ') FROM "
      "json_each(c.params, '$.environment_overrides') AS j), '') END FROM cases c "
      "ORDER BY c.id";
  if (sqlite3_prepare_v2(db, sql, -1, &q, NULL) != SQLITE_OK) {
    st = sql_fail(db, r->path, err);
    goto done;
  }
  int rc;
  while ((rc = sqlite3_step(q)) == SQLITE_ROW) {
    if (n == cap) {
      long nc = cap ? 2 * cap : 256;
      rp_label *m = realloc(L, (size_t)nc * sizeof *m);
      if (!m) {
        st = ms_error_set(err, MS_ERR_NOMEM, "out of memory reading %s", r->path);
        goto done;
      }
      L = m, cap = nc;
    }
    const unsigned char *id = sqlite3_column_text(q, 0), *v = sqlite3_column_text(q, 2);
    memset(&L[n], 0, sizeof L[n]);
    snprintf(L[n].id, sizeof L[n].id, "%s", id ? (const char *)id : "");
    L[n].record = sqlite3_column_int(q, 1);
    snprintf(L[n].variant, sizeof L[n].variant, "%s", v ? (const char *)v : "");
    n++;
  }
  if (rc != SQLITE_DONE) st = sql_fail(db, r->path, err);
done:
  sqlite3_finalize(q);
  sqlite3_close(db);
  if (st != MS_OK) {
    free(L);
    L = NULL, n = 0;
  }
  *labels = L, *n_labels = n;
  return st;
}

static int find_design(ms_report *r, const char *name) {
  for (int d = 0; d < r->n_designs; d++)
    if (!strcmp(r->designs[d], name)) return d;
  if (r->n_designs == MS_EVAL_MAX_DESIGNS) return -1;
  snprintf(r->designs[r->n_designs], MS_EVAL_NAME_SIZE, "%s", name);
  return r->n_designs++;
}

static int find_group(ms_report *r, const char *sc, const char *env, const char *var) {
  for (int g = 0; g < r->n_groups; g++) {
    const rp_group *G = &r->groups[g];
    if (!strcmp(G->scenario, sc) && !strcmp(G->environment, env) && !strcmp(G->variant, var))
      return g;
  }
  if (r->n_groups == r->cap_groups) {
    int nc = r->cap_groups ? 2 * r->cap_groups : 16;
    rp_group *m = realloc(r->groups, (size_t)nc * sizeof *m);
    if (!m) return -1;
    r->groups = m, r->cap_groups = nc;
  }
  rp_group *G = &r->groups[r->n_groups];
  memset(G, 0, sizeof *G);
  snprintf(G->scenario, sizeof G->scenario, "%s", sc);
  snprintf(G->environment, sizeof G->environment, "%s", env);
  snprintf(G->variant, sizeof G->variant, "%s", var);
  return r->n_groups++;
}

typedef struct load_ctx {
  ms_report *r;
  const rp_label *labels;
  long n_labels, i;
  long cap;
  int bad; /* 1: out of memory, 2: the store changed while read, 3: too many designs */
} load_ctx;

static int take_case(const ms_eval_case_row *row, void *user) {
  load_ctx *L = user;
  ms_report *r = L->r;
  if (L->i >= L->n_labels || strcmp(L->labels[L->i].id, row->id)) return L->bad = 2, 1;
  const rp_label *lb = &L->labels[L->i++];
  if (r->n_cases == L->cap) {
    long nc = L->cap ? 2 * L->cap : 256;
    rp_case *m = realloc(r->cases, (size_t)nc * sizeof *m);
    if (!m) return L->bad = 1, 1;
    r->cases = m, L->cap = nc;
  }
  rp_case *c = &r->cases[r->n_cases];
  memset(c, 0, sizeof *c);
  snprintf(c->id, sizeof c->id, "%s", row->id);
  c->design = find_design(r, row->design);
  if (c->design < 0) return L->bad = 3, 1;
  c->group = find_group(r, row->scenario, row->environment, lb->variant);
  if (c->group < 0) return L->bad = 1, 1;
  c->replicate = row->replicate;
  c->status = row->status;
  c->record = lb->record;
  r->n_cases++;
  if (row->status == MS_EVAL_FAILED && !(c->reason = strdup(row->reason))) return L->bad = 1, 1;
  return 0;
}

static rp_acc *acc_at(const ms_report *r, int g, int d, int k) {
  return &r->acc[((size_t)g * (size_t)r->n_designs + (size_t)d) * (size_t)r->cap_names +
                 (size_t)k];
}

/* More room for metric names: the accumulators move to the new stride. */
static int grow_names(ms_report *r) {
  int nc = r->cap_names ? 2 * r->cap_names : RP_NAME_CAP0;
  rp_name *nm = realloc(r->names, (size_t)nc * sizeof *nm);
  if (!nm) return 0;
  r->names = nm;
  size_t cells = (size_t)r->n_groups * (size_t)r->n_designs;
  rp_acc *a = calloc(cells * (size_t)nc, sizeof *a);
  if (!a) return 0;
  for (size_t i = 0; i < cells && r->acc; i++)
    memcpy(a + i * (size_t)nc, r->acc + i * (size_t)r->cap_names,
           (size_t)r->cap_names * sizeof *a);
  free(r->acc);
  r->acc = a, r->cap_names = nc;
  return 1;
}

typedef struct metric_ctx {
  ms_report *r;
  const rp_case *c;
  int hint; /* the name after the last one found: a case's metrics come in name order */
  int bad;
} metric_ctx;

static int take_metric(const ms_eval_metric *m, void *user) {
  metric_ctx *M = user;
  ms_report *r = M->r;
  int k = -1;
  if (M->hint < r->n_names && !strcmp(r->names[M->hint].name, m->name)) k = M->hint;
  for (int i = 0; k < 0 && i < r->n_names; i++)
    if (!strcmp(r->names[i].name, m->name)) k = i;
  if (k < 0) {
    if (r->n_names == r->cap_names && !grow_names(r)) return M->bad = 1, 1;
    k = r->n_names++;
    snprintf(r->names[k].name, sizeof r->names[k].name, "%s", m->name);
    snprintf(r->names[k].unit, sizeof r->names[k].unit, "%s", m->unit);
  }
  M->hint = k + 1;
  if (isfinite(m->value)) {
    rp_acc *a = acc_at(r, M->c->group, M->c->design, k);
    a->sum += m->value;
    a->n++;
  }
  return 0;
}

/* Sort keys that carry what they compare (qsort has no user pointer). */
typedef struct group_key {
  const rp_group *G;
  int g;
} group_key;

/* Texts with their runs of digits compared as numbers ("wind.speed = 8" before
 * "wind.speed = 14"); digits after a point compare as text (1.25 before 1.5). */
static int cmp_natural(const char *a, const char *b) {
  char prev = '\0';
  while (*a && *b) {
    if (prev != '.' && *a >= '0' && *a <= '9' && *b >= '0' && *b <= '9') {
      while (*a == '0') a++;
      while (*b == '0') b++;
      size_t na = 0, nb = 0;
      while (a[na] >= '0' && a[na] <= '9') na++;
      while (b[nb] >= '0' && b[nb] <= '9') nb++;
      if (na != nb) return na < nb ? -1 : 1;
      int c = strncmp(a, b, na);
      if (c) return c;
      a += na, b += nb;
      prev = '0';
      continue;
    }
    if (*a != *b) return (unsigned char)*a < (unsigned char)*b ? -1 : 1;
    prev = *a;
    a++, b++;
  }
  return *a ? 1 : *b ? -1 : 0;
}

static int cmp_group(const void *a, const void *b) {
  const rp_group *x = ((const group_key *)a)->G, *y = ((const group_key *)b)->G;
  int c = strcmp(x->scenario, y->scenario);
  if (!c) c = strcmp(x->environment, y->environment);
  if (!c) c = cmp_natural(x->variant, y->variant);
  return c;
}

typedef struct case_key {
  int rank, design, replicate;
  const char *id;
  long c;
} case_key;

static int cmp_case(const void *a, const void *b) {
  const case_key *x = a, *y = b;
  if (x->rank != y->rank) return x->rank < y->rank ? -1 : 1;
  if (x->design != y->design) return x->design < y->design ? -1 : 1;
  if (x->replicate != y->replicate) return x->replicate < y->replicate ? -1 : 1;
  return strcmp(x->id, y->id);
}

/* A case's series, grown as read. */
typedef struct series_buf {
  ms_eval_sample *x;
  long n, cap;
  int bad;
} series_buf;

static int take_sample(const ms_eval_sample *x, void *user) {
  series_buf *S = user;
  if (S->n == S->cap) {
    long nc = S->cap ? 2 * S->cap : 1024;
    ms_eval_sample *m = realloc(S->x, (size_t)nc * sizeof *m);
    if (!m) return S->bad = 1, 1;
    S->x = m, S->cap = nc;
  }
  S->x[S->n++] = *x;
  return 0;
}

static ms_status read_series(ms_report *r, long c, series_buf *S, ms_error *err) {
  S->n = 0;
  S->bad = 0;
  ms_status st = ms_eval_store_series(r->store, r->cases[c].id, take_sample, S, err);
  if (S->bad) return ms_error_set(err, MS_ERR_NOMEM, "out of memory reading a series");
  return st;
}

static int series_modules(const series_buf *S) {
  int m = 0;
  for (long i = 0; i < S->n; i++)
    if (S->x[i].module + 1 > m) m = S->x[i].module + 1;
  return m;
}

/* Which cases to plot: replicate 0 of every group and design first, then replicate 1,
 * ... (a cap spreads over the groups), shown by group, design and replicate. */
static int cmp_pick(const void *a, const void *b) {
  const case_key *x = a, *y = b;
  if (x->replicate != y->replicate) return x->replicate < y->replicate ? -1 : 1;
  if (x->rank != y->rank) return x->rank < y->rank ? -1 : 1;
  if (x->design != y->design) return x->design < y->design ? -1 : 1;
  return strcmp(x->id, y->id);
}

static ms_status choose_plots(ms_report *r, ms_error *err) {
  case_key *idx = malloc((size_t)(r->n_cases ? r->n_cases : 1) * sizeof *idx);
  int *mods = malloc((size_t)(r->n_cases ? r->n_cases : 1) * sizeof *mods);
  if (!idx || !mods) {
    free(idx), free(mods);
    return ms_error_set(err, MS_ERR_NOMEM, "out of memory");
  }
  long n = 0;
  for (long i = 0; i < r->n_cases; i++) {
    const rp_case *c = &r->cases[i];
    if (c->record && c->status == MS_EVAL_DONE)
      idx[n++] = (case_key){r->group_rank[c->group], c->design, c->replicate, c->id, i};
  }
  r->n_recorded = n;
  qsort(idx, (size_t)n, sizeof *idx, cmp_pick);
  /* the chosen cases (with a series: marked record but nothing kept is passed over)
   * move to the front */
  ms_status st = MS_OK;
  series_buf S = {0};
  long take = 0;
  for (long i = 0; st == MS_OK && i < n && take < r->def.max_cases; i++) {
    if ((st = read_series(r, idx[i].c, &S, err)) != MS_OK) break;
    int m = series_modules(&S);
    if (m > 0) mods[idx[i].c] = m, idx[take++] = idx[i];
  }
  free(S.x);
  qsort(idx, (size_t)take, sizeof *idx, cmp_case);
  if (st == MS_OK && !(r->plots = malloc((size_t)(3 * take + 2) * sizeof *r->plots)))
    st = ms_error_set(err, MS_ERR_NOMEM, "out of memory");
  for (long i = 0; st == MS_OK && i < take; i++) {
    int m = mods[idx[i].c];
    for (int k = 0; k < MS_REPORT_PLOT_CAPABILITY; k++) {
      if (k == MS_REPORT_PLOT_BRIDGE && m < 2) continue;
      r->plots[r->n_plots++] = (rp_plot){(ms_report_plot_kind)k, idx[i].c, m};
    }
  }
  free(mods);
  free(idx);
  return st;
}

static ms_status load_metrics(ms_report *r, void (*progress)(long, long, void *), void *user,
                              ms_error *err) {
  if (!grow_names(r)) return ms_error_set(err, MS_ERR_NOMEM, "out of memory");
  for (long i = 0; i < r->n_cases; i++) {
    rp_case *c = &r->cases[i];
    if (c->status == MS_EVAL_DONE) {
      r->n_done++;
      metric_ctx M = {r, c, 0, 0};
      ms_status st = ms_eval_store_metrics(r->store, c->id, take_metric, &M, err);
      if (M.bad) return ms_error_set(err, MS_ERR_NOMEM, "out of memory reading metrics");
      if (st != MS_OK) return st;
    } else if (c->status == MS_EVAL_FAILED) {
      r->n_failed++;
    }
    if (progress) progress(i + 1, r->n_cases, user);
  }
  return MS_OK;
}

/* ------------------------------------------------------------- capability -- */

/* The overrides of a design (a JSON object of key: number or text, as the store keeps
 * them) applied to its DP definition; json_each parses them. */
static ms_status apply_overrides(const char *json, const char *base, ms_dp_def *dp,
                                 ms_error *err) {
  if (!json || !json[0]) return MS_OK;
  sqlite3 *db = NULL;
  sqlite3_stmt *q = NULL;
  ms_status st = MS_OK;
  if (sqlite3_open(":memory:", &db) != SQLITE_OK ||
      sqlite3_prepare_v2(db, "SELECT key, value, type FROM json_each(?1)", -1, &q, NULL) !=
          SQLITE_OK) {
    st = ms_error_set(err, MS_ERR_NOMEM, "report: sqlite: %s", sqlite3_errmsg(db));
    goto done;
  }
  sqlite3_bind_text(q, 1, json, -1, SQLITE_STATIC);
  int rc;
  while (st == MS_OK && (rc = sqlite3_step(q)) == SQLITE_ROW) {
    ms_eval_param prm;
    memset(&prm, 0, sizeof prm);
    const unsigned char *k = sqlite3_column_text(q, 0), *type = sqlite3_column_text(q, 2);
    snprintf(prm.key, sizeof prm.key, "%s", k ? (const char *)k : "");
    if (type &&
        (!strcmp((const char *)type, "integer") || !strcmp((const char *)type, "real"))) {
      prm.value.number = sqlite3_column_double(q, 1);
    } else {
      const unsigned char *v = sqlite3_column_text(q, 1);
      prm.value.is_text = 1;
      snprintf(prm.value.text, sizeof prm.value.text, "%s", v ? (const char *)v : "");
    }
    st = ms_eval_override_apply(&ms_dp_schema, dp, &prm, base, err);
  }
  if (st == MS_OK && rc != SQLITE_DONE)
    st =
        ms_error_set(err, MS_ERR_PARSE, "report: overrides '%s': %s", json, sqlite3_errmsg(db));
done:
  sqlite3_finalize(q);
  sqlite3_close(db);
  return st;
}

/* One design's polar from its module file, DP file (the design's, else the module's)
 * and overrides; the reason in note when it cannot be made. */
static int design_capability(const char *kind, const char *file, const char *dp_file,
                             const char *overrides, ms_cap_result *out, char *note,
                             size_t note_size) {
  if (!kind || strcmp(kind, "module")) {
    snprintf(note, note_size, "a MOB design: the polar is computed for one module");
    return 0;
  }
  ms_mob_module_def md = ms_mob_module_def_default();
  ms_dp_def *dp = malloc(sizeof *dp);
  ms_mob_module *mod = NULL;
  ms_error e;
  int ok = 0;
  if (!dp) {
    snprintf(note, note_size, "out of memory");
    return 0;
  }
  *dp = ms_dp_def_default();
  const char *dpf = dp_file && dp_file[0] ? dp_file : NULL;
  if (ms_mob_module_read(file, &md, NULL, &e) != MS_OK ||
      ms_dp_read(dpf ? dpf : md.dp, dp, NULL, &e) != MS_OK ||
      apply_overrides(overrides, file, dp, &e) != MS_OK ||
      ms_mob_module_create(&md, &mod, &e) != MS_OK) {
    snprintf(note, note_size, "not computed: %.170s", e.message);
  } else {
    ms_cap_def def = ms_cap_def_default();
    if (ms_cap_module(mod, dp, &def, out, &e) != MS_OK)
      snprintf(note, note_size, "not computed: %.170s", e.message);
    else
      ok = 1;
  }
  ms_mob_module_free(mod);
  free(dp);
  return ok;
}

static char *dup_text(const unsigned char *s) {
  if (!s) return NULL;
  size_t n = strlen((const char *)s) + 1;
  char *d = malloc(n);
  if (d) memcpy(d, s, n);
  return d;
}

/* The designs' kind, file, DP file and overrides, as the store's designs table names
 * them (what the capability polar and the views are made from). */
static ms_status read_design_files(ms_report *r, ms_error *err) {
  sqlite3 *db = NULL;
  sqlite3_stmt *q = NULL;
  ms_status st = MS_OK;
  if (sqlite3_open_v2(r->path, &db, SQLITE_OPEN_READONLY, NULL) != SQLITE_OK ||
      sqlite3_prepare_v2(db, "SELECT name, kind, file, dp, overrides FROM designs", -1, &q,
                         NULL) != SQLITE_OK) {
    st = sql_fail(db, r->path, err);
    goto done;
  }
  sqlite3_busy_timeout(db, 10000);
  while (st == MS_OK && sqlite3_step(q) == SQLITE_ROW) {
    const unsigned char *name = sqlite3_column_text(q, 0);
    int d = -1;
    for (int k = 0; name && k < r->n_designs; k++)
      if (!strcmp(r->designs[k], (const char *)name)) d = k;
    if (d < 0 || r->dfile[d]) continue;
    r->dkind[d] = dup_text(sqlite3_column_text(q, 1));
    r->dfile[d] = dup_text(sqlite3_column_text(q, 2));
    r->ddp[d] = dup_text(sqlite3_column_text(q, 3));
    r->dover[d] = dup_text(sqlite3_column_text(q, 4));
    if (!r->dkind[d] || !r->dfile[d])
      st = ms_error_set(err, MS_ERR_NOMEM, "out of memory reading the designs");
  }
done:
  sqlite3_finalize(q);
  sqlite3_close(db);
  return st;
}

/* Every design's Level 1 intact polar, from the files the store names. */
static ms_status load_capability(ms_report *r, ms_error *err) {
  if (!r->def.capability || r->n_designs == 0) return MS_OK;
  r->cap = calloc((size_t)r->n_designs, sizeof *r->cap);
  if (!r->cap) return ms_error_set(err, MS_ERR_NOMEM, "out of memory");
  for (int d = 0; d < r->n_designs; d++) {
    if (!r->dfile[d]) {
      snprintf(r->cap_note[d], sizeof r->cap_note[d], "not in the store's designs table");
      continue;
    }
    r->cap_ok[d] = design_capability(r->dkind[d], r->dfile[d], r->ddp[d], r->dover[d],
                                     &r->cap[d], r->cap_note[d], sizeof r->cap_note[d]);
    r->n_cap += r->cap_ok[d];
  }
  if (r->n_cap > 0) r->plots[r->n_plots++] = (rp_plot){MS_REPORT_PLOT_CAPABILITY, -1, 0};
  return MS_OK;
}

/* ------------------------------------------------------------------ views -- */

/* The module file of design d (a MOB's module file for a MOB design) read into md; 0
 * when it does not read (the view then draws markers, not outlines). */
static int design_module(const ms_report *r, int d, ms_mob_module_def *md) {
  if (!r->dfile[d] || !r->dkind[d]) return 0;
  const char *file = r->dfile[d];
  ms_mb_def *mb = NULL;
  ms_error e;
  if (!strcmp(r->dkind[d], "mob")) {
    if (!(mb = malloc(sizeof *mb))) return 0;
    *mb = ms_mb_def_default();
    if (ms_mb_read(file, mb, NULL, &e) != MS_OK) {
      free(mb);
      return 0;
    }
    file = mb->module;
  }
  *md = ms_mob_module_def_default();
  int ok = ms_mob_module_read(file, md, NULL, &e) == MS_OK;
  free(mb);
  return ok;
}

/* One module's recorded samples as a run table (t, x = north, y = east, psi,
 * error_radial: what the view draws). */
static ms_status module_table(const series_buf *S, int m, ms_run_table *T, ms_error *err) {
  static char *names[] = {"t[s]", "x[m]", "y[m]", "psi[rad]", "error_radial[m]"};
  long n = 0;
  for (long i = 0; i < S->n; i++) n += S->x[i].module == m;
  T->n_cols = 5, T->n_rows = n, T->names = names;
  T->data = malloc((size_t)(n ? n : 1) * 5 * sizeof *T->data);
  if (!T->data) return ms_error_set(err, MS_ERR_NOMEM, "out of memory for a view");
  double *p = T->data;
  for (long i = 0; i < S->n; i++) {
    const ms_eval_sample *x = &S->x[i];
    if (x->module != m) continue;
    *p++ = x->t, *p++ = x->north, *p++ = x->east, *p++ = x->heading, *p++ = x->radial_error;
  }
  return MS_OK;
}

/* The animated view (eval_view.h) of each footprint plot's case, from its recorded
 * series, with the design's module outline when its file reads. */
static ms_status load_views(ms_report *r, ms_error *err) {
  if (!r->def.views || r->n_plots == 0) return MS_OK;
  r->views = calloc((size_t)r->n_plots, sizeof *r->views);
  if (!r->views) return ms_error_set(err, MS_ERR_NOMEM, "out of memory");
  r->n_view_slots = r->n_plots;
  ms_mob_module_def *md = malloc(sizeof *md * MS_EVAL_MAX_DESIGNS);
  int have[MS_EVAL_MAX_DESIGNS] = {0}; /* 0 unread, 1 read, -1 does not read */
  if (!md) return ms_error_set(err, MS_ERR_NOMEM, "out of memory");
  series_buf S = {0};
  ms_status st = MS_OK;
  for (int k = 0; st == MS_OK && k < r->n_plots; k++) {
    const rp_plot *p = &r->plots[k];
    if (p->kind != MS_REPORT_PLOT_FOOTPRINT) continue;
    const rp_case *c = &r->cases[p->c];
    if ((st = read_series(r, p->c, &S, err)) != MS_OK) break;
    if (!have[c->design])
      have[c->design] = design_module(r, c->design, &md[c->design]) ? 1 : -1;
    ms_run_table T[MS_MB_MAX_MODULES];
    ms_view_module vm[MS_MB_MAX_MODULES];
    static const char *const mnames[MS_MB_MAX_MODULES] = {"m1", "m2", "m3", "m4", "m5"};
    int n = p->modules < MS_MB_MAX_MODULES ? p->modules : MS_MB_MAX_MODULES;
    int made = 0;
    for (; st == MS_OK && made < n; made++) {
      if ((st = module_table(&S, made, &T[made], err)) != MS_OK) break;
      vm[made] = (ms_view_module){n > 1 ? mnames[made] : "module", &T[made]};
    }
    ms_view_def vd = ms_view_def_default();
    char title[160];
    snprintf(title, sizeof title, "%s, replicate %d, case %s", r->designs[c->design],
             c->replicate, c->id);
    vd.title = title;
    vd.max_frames = 600;
    vd.module = have[c->design] > 0 ? &md[c->design] : NULL;
    ms_report_text t;
    ms_report_text_init(&t);
    if (st == MS_OK && ms_view_html(&vd, vm, n, NULL, 0, &t, NULL, err) == MS_OK && !t.failed) {
      r->views[k] = t.s, r->n_views++;
      t.s = NULL;
    }
    ms_report_text_free(&t);
    for (int i = 0; i < made; i++) free(T[i].data);
  }
  free(S.x);
  free(md);
  return st;
}

ms_status ms_report_load(const char *path, const ms_report_def *def,
                         void (*progress)(long done, long total, void *user), void *user,
                         ms_report **out, ms_error *err) {
  *out = NULL;
  ms_report_def d = def ? *def : ms_report_def_default();
  if (d.max_cases < 0 || d.max_cases > 100000)
    return ms_error_set(err, MS_ERR_ARG, "report: max_cases %d not in [0, 100000]",
                        d.max_cases);
  if (d.width < 200 || d.width > 4000 || d.height < 150 || d.height > 4000)
    return ms_error_set(err, MS_ERR_ARG,
                        "report: plot size %d x %d px not in [200, 4000] x [150, 4000]",
                        d.width, d.height);
  if (strlen(path) >= sizeof((ms_report *)0)->path)
    return ms_error_set(err, MS_ERR_LIMIT, "report: store path too long");
  ms_report *r = calloc(1, sizeof *r);
  if (!r) return ms_error_set(err, MS_ERR_NOMEM, "out of memory");
  r->def = d;
  snprintf(r->path, sizeof r->path, "%s", path);
  rp_label *labels = NULL;
  long n_labels = 0;
  ms_status st = ms_eval_store_open(path, MS_EVAL_STORE_READ, &r->store, err);
  ms_eval_store_counts counts;
  if (st == MS_OK && (st = ms_eval_store_counts_get(r->store, &counts, err)) == MS_OK)
    snprintf(r->plan, sizeof r->plan, "%s", counts.plan);
  if (st == MS_OK) st = read_labels(r, &labels, &n_labels, err);
  if (st == MS_OK) {
    load_ctx L = {r, labels, n_labels, 0, 0, 0};
    st = ms_eval_store_cases(r->store, take_case, &L, err);
    if (L.bad == 1) st = ms_error_set(err, MS_ERR_NOMEM, "out of memory reading cases");
    if (L.bad == 2)
      st = ms_error_set(err, MS_ERR_STATE, "%s: the cases changed while read; try again", path);
    if (L.bad == 3)
      st = ms_error_set(err, MS_ERR_LIMIT, "%s: more than %d designs", path,
                        MS_EVAL_MAX_DESIGNS);
  }
  free(labels);
  if (st == MS_OK) {
    r->group_order = malloc((size_t)(r->n_groups + 1) * sizeof *r->group_order);
    r->group_rank = malloc((size_t)(r->n_groups + 1) * sizeof *r->group_rank);
    if (!r->group_order || !r->group_rank)
      st = ms_error_set(err, MS_ERR_NOMEM, "out of memory");
  }
  if (st == MS_OK) {
    group_key *keys = malloc((size_t)(r->n_groups + 1) * sizeof *keys);
    if (!keys) st = ms_error_set(err, MS_ERR_NOMEM, "out of memory");
    for (int g = 0; keys && g < r->n_groups; g++) keys[g] = (group_key){&r->groups[g], g};
    if (keys) qsort(keys, (size_t)r->n_groups, sizeof *keys, cmp_group);
    for (int g = 0; keys && g < r->n_groups; g++)
      r->group_order[g] = keys[g].g, r->group_rank[keys[g].g] = g;
    free(keys);
    if (st == MS_OK) st = load_metrics(r, progress, user, err);
  }
  if (st == MS_OK) st = choose_plots(r, err);
  if (st == MS_OK && (r->def.capability || r->def.views)) st = read_design_files(r, err);
  if (st == MS_OK) st = load_views(r, err);
  if (st == MS_OK) st = load_capability(r, err);
  if (st != MS_OK) {
    ms_report_free(r);
    return st;
  }
  *out = r;
  return MS_OK;
}

void ms_report_info_get(const ms_report *r, ms_report_info *info) {
  memset(info, 0, sizeof *info);
  snprintf(info->plan, sizeof info->plan, "%s", r->plan);
  info->n_designs = r->n_designs;
  info->n_groups = r->n_groups;
  info->n_metrics = r->n_names;
  info->n_cases = r->n_cases;
  info->n_done = r->n_done;
  info->n_failed = r->n_failed;
  info->n_recorded = r->n_recorded;
  info->n_plots = r->n_plots;
  for (int k = 0; k < r->n_plots; k++)
    if (r->plots[k].modules > 1) info->has_mob = 1;
}

/* --------------------------------------------------------------- script -- */

static void group_title(ms_report_text *t, const rp_group *G, int html) {
  void (*put)(ms_report_text *, const char *) = html ? ms_report_text_html : text_gp;
  put(t, G->scenario);
  ms_report_text_printf(t, " / ");
  put(t, G->environment);
  if (G->variant[0]) {
    ms_report_text_printf(t, " / ");
    put(t, G->variant);
  }
}

static void plot_title(ms_report_text *t, const ms_report *r, const rp_plot *p) {
  const rp_case *c = &r->cases[p->c];
  ms_report_text_printf(t, "set title '%s: ", ms_report_plot_kind_name(p->kind));
  text_gp(t, r->designs[c->design]);
  ms_report_text_printf(t, ", replicate %d, case %s'\n", c->replicate, c->id);
}

/* Mean of a module's north or east (which 0/1) over its samples. */
static double module_mean(const series_buf *S, int m, int which) {
  double s = 0.0;
  long n = 0;
  for (long i = 0; i < S->n; i++)
    if (S->x[i].module == m && isfinite(which ? S->x[i].east : S->x[i].north))
      s += which ? S->x[i].east : S->x[i].north, n++;
  return n ? s / (double)n : 0.0;
}

static void script_footprint(ms_report_text *t, const ms_report *r, const rp_plot *p,
                             const series_buf *S, int k) {
  int rel = p->modules > 1; /* a MOB's modules are far apart: each about its mean */
  ms_report_text_printf(t, "$d%d << EOD\n", k);
  for (int m = 0; m < p->modules; m++) {
    double n0 = rel ? module_mean(S, m, 0) : 0.0, e0 = rel ? module_mean(S, m, 1) : 0.0;
    if (m) ms_report_text_printf(t, "\n\n");
    for (long i = 0; i < S->n; i++)
      if (S->x[i].module == m)
        ms_report_text_printf(t, "%.9g %.9g\n", S->x[i].east - e0, S->x[i].north - n0);
  }
  ms_report_text_printf(t, "EOD\n");
  plot_title(t, r, p);
  ms_report_text_printf(t,
                        "set xlabel 'east%s [m]'\nset ylabel 'north%s [m]'\n"
                        "set size ratio -1\nplot ",
                        rel ? " - mean" : "", rel ? " - mean" : "");
  for (int m = 0; m < p->modules; m++)
    ms_report_text_printf(t, "%s$d%d index %d with points pt 7 ps 0.5 title 'module %d'",
                          m ? ", " : "", k, m, m + 1);
  ms_report_text_printf(t, "\nset size noratio\n");
}

static void script_series(ms_report_text *t, const ms_report *r, const rp_plot *p,
                          const series_buf *S, int k) {
  ms_report_text_printf(t, "$d%d << EOD\n", k);
  for (int m = 0; m < p->modules; m++) {
    if (m) ms_report_text_printf(t, "\n\n");
    for (long i = 0; i < S->n; i++)
      if (S->x[i].module == m)
        ms_report_text_printf(t, "%.9g %.9g %.9g\n", S->x[i].t, S->x[i].radial_error,
                              S->x[i].heading_error / MS_DEG);
  }
  ms_report_text_printf(t, "EOD\n");
  plot_title(t, r, p);
  ms_report_text_printf(t,
                        "set xlabel 't [s]'\nset ylabel 'radial error [m]'\n"
                        "set y2label 'heading error [deg]'\nset ytics nomirror\n"
                        "set y2tics\nplot ");
  for (int m = 0; m < p->modules; m++)
    ms_report_text_printf(t,
                          "%s$d%d index %d using 1:2 with lines lw 1.5 title 'radial, "
                          "module %d', $d%d index %d using 1:3 axes x1y2 with lines dt 2 "
                          "title 'heading, module %d'",
                          m ? ", " : "", k, m, m + 1, k, m, m + 1);
  ms_report_text_printf(t, "\nunset y2tics\nunset y2label\nset ytics mirror\n");
}

/* Neighbours k and k+1 of a MOB: the change of their centres' distance and of their
 * relative heading about the case's means, against time (LF motion of the bridge's
 * ends; the bridges' own figures are the metrics bridge_K.*). */
static void script_bridge(ms_report_text *t, const ms_report *r, const rp_plot *p,
                          const series_buf *S, int k) {
  ms_report_text_printf(t, "$d%d << EOD\n", k);
  for (int b = 0; b + 1 < p->modules; b++) {
    if (b) ms_report_text_printf(t, "\n\n");
    long i0 = 0, j0 = 0;
    while (i0 < S->n && S->x[i0].module != b) i0++;
    while (j0 < S->n && S->x[j0].module != b + 1) j0++;
    double sd = 0.0, sp = 0.0;
    long n = 0;
    for (int pass = 0; pass < 2; pass++) {
      double md = n ? sd / (double)n : 0.0, mp = n ? sp / (double)n : 0.0;
      for (long i = i0, j = j0;
           i < S->n && j < S->n && S->x[i].module == b && S->x[j].module == b + 1; i++, j++) {
        double dn = S->x[j].north - S->x[i].north, de = S->x[j].east - S->x[i].east;
        double d = sqrt(dn * dn + de * de);
        double ps = ms_wrap_pi(S->x[j].heading - S->x[i].heading);
        if (!pass) {
          sd += d, sp += ps, n++;
        } else {
          ms_report_text_printf(t, "%.9g %.9g %.9g\n", S->x[i].t, d - md, (ps - mp) / MS_DEG);
        }
      }
    }
  }
  ms_report_text_printf(t, "EOD\n");
  plot_title(t, r, p);
  ms_report_text_printf(t,
                        "set xlabel 't [s]'\nset ylabel 'distance - mean [m]'\n"
                        "set y2label 'relative heading - mean [deg]'\nset ytics nomirror\n"
                        "set y2tics\nplot ");
  for (int b = 0; b + 1 < p->modules; b++)
    ms_report_text_printf(t,
                          "%s$d%d index %d using 1:2 with lines lw 1.5 title 'distance %d-%d', "
                          "$d%d index %d using 1:3 axes x1y2 with lines dt 2 title "
                          "'heading %d-%d'",
                          b ? ", " : "", k, b, b + 1, b + 2, k, b, b + 1, b + 2);
  ms_report_text_printf(t, "\nunset y2tics\nunset y2label\nset ytics mirror\n");
}

/* The designs' polars in one plot: the Beaufort number held against the direction the
 * weather comes from, 0 deg (ahead) at the top, clockwise; one dash type a design. */
static void script_capability(ms_report_text *t, const ms_report *r, const char *dir, int k) {
  int max_bf = 1;
  for (int d = 0; d < r->n_designs; d++)
    for (int i = 0; r->cap_ok[d] && i < r->cap[d].n; i++)
      if (r->cap[d].points[i].beaufort > max_bf) max_bf = r->cap[d].points[i].beaufort;
  ms_report_text_printf(t, "set output '");
  text_gp(t, dir);
  ms_report_text_printf(
      t,
      "/plot_%d.svg'\nset polar\nset angles degrees\nset theta top clockwise\n"
      "set size square\nunset border\nunset xtics\nunset ytics\n"
      "set grid polar 30\nset rrange [0:%d]\nset rtics 1\nset ttics 0,30\n"
      "set key below\nset title 'DP capability, Level 1 (static), intact: "
      "highest Beaufort number held [-] by direction from the bow [deg]'\n"
      "$cap%d << EOD\n",
      k, max_bf + 1, k);
  for (int i = 0; i <= MS_CAP_DIRECTIONS; i++) {
    ms_report_text_printf(t, "%g", 10.0 * (i % MS_CAP_DIRECTIONS));
    for (int d = 0; d < r->n_designs; d++) {
      if (!r->cap_ok[d]) continue;
      int b = r->cap[d].points[i % MS_CAP_DIRECTIONS].beaufort;
      ms_report_text_printf(t, " %d", b < 0 ? 0 : b);
    }
    ms_report_text_printf(t, "\n");
  }
  ms_report_text_printf(t, "EOD\nplot ");
  int col = 2;
  for (int d = 0; d < r->n_designs; d++) {
    if (!r->cap_ok[d]) continue;
    ms_report_text_printf(t, "%s$cap%d using 1:%d with linespoints lw 2 dt %d pt %d title '",
                          col > 2 ? ", " : "", k, col, col - 1, col + 4);
    text_gp(t, r->designs[d]);
    ms_report_text_printf(t, "'");
    col++;
  }
  ms_report_text_printf(t,
                        "\nunset polar\nset border\nset xtics\nset ytics\nset size "
                        "nosquare\nset grid nopolar\nset grid\nunset title\nunset output\n");
}

ms_status ms_report_script(ms_report *r, const char *dir, ms_report_text *out, ms_error *err) {
  for (const char *s = dir; *s; s++)
    if (*s == '\'' || *s == '\\' || (unsigned char)*s < 0x20)
      return ms_error_set(err, MS_ERR_ARG,
                          "report: plot directory '%s' holds a quote, a backslash or a "
                          "control character",
                          dir);
  ms_report_text_printf(out,
                        "# mobshift report: %d plots\n"
                        "set terminal svg size %d,%d noenhanced font 'sans,11' "
                        "background '#ffffff'\nset grid\nset key top right\n",
                        r->n_plots, r->def.width, r->def.height);
  series_buf S = {0};
  long have = -1;
  ms_status st = MS_OK;
  for (int k = 0; st == MS_OK && k < r->n_plots; k++) {
    const rp_plot *p = &r->plots[k];
    if (p->kind == MS_REPORT_PLOT_CAPABILITY) {
      script_capability(out, r, dir, k);
      continue;
    }
    if (p->c != have && (st = read_series(r, p->c, &S, err)) != MS_OK) break;
    have = p->c;
    ms_report_text_printf(out, "set output '");
    text_gp(out, dir);
    ms_report_text_printf(out, "/plot_%d.svg'\n", k);
    /* several modules: the legend below the plot, off the data */
    ms_report_text_printf(out, "set key %s\n", p->modules > 1 ? "below" : "top right");
    if (p->kind == MS_REPORT_PLOT_FOOTPRINT) script_footprint(out, r, p, &S, k);
    if (p->kind == MS_REPORT_PLOT_SERIES) script_series(out, r, p, &S, k);
    if (p->kind == MS_REPORT_PLOT_BRIDGE) script_bridge(out, r, p, &S, k);
    ms_report_text_printf(out, "unset output\n");
  }
  free(S.x);
  if (st == MS_OK && out->failed) st = ms_error_set(err, MS_ERR_NOMEM, "out of memory");
  return st;
}

/* ------------------------------------------------------------------ svg -- */

ms_status ms_report_svg_inline(const char *svg, int k, ms_report_text *out, ms_error *err) {
  const char *s = strstr(svg, "<svg");
  if (!s) return ms_error_set(err, MS_ERR_PARSE, "plot %d: no <svg element", k);
  static const char *const refs[] = {"id=\"", "href=\"#", "url(#"};
  while (*s) {
    int hit = -1;
    for (int i = 0; i < 3 && hit < 0; i++)
      if (!strncmp(s, refs[i], strlen(refs[i]))) hit = i;
    /* id=" must start an attribute (not the tail of another name, e.g. gid=") */
    if (hit == 0 && s > svg && s[-1] != ' ' && s[-1] != '\n' && s[-1] != '\t') hit = -1;
    if (hit < 0) {
      text_put(out, s, 1);
      s++;
      continue;
    }
    size_t n = strlen(refs[hit]);
    text_put(out, s, n);
    ms_report_text_printf(out, "p%d-", k);
    s += n;
  }
  if (out->failed) return ms_error_set(err, MS_ERR_NOMEM, "out of memory");
  return MS_OK;
}

/* ----------------------------------------------------------------- html -- */

static const char *const style =
    "body{font-family:sans-serif;margin:24px;color:#222;background:#fff}"
    "h1{font-size:22px}h2{font-size:18px;margin-top:32px;border-bottom:1px solid #ccc}"
    "h3{font-size:15px;margin-top:22px}"
    "table{border-collapse:collapse;margin:8px 0;font-size:13px}"
    "th,td{border:1px solid #bbb;padding:3px 8px}"
    "td{text-align:right;font-variant-numeric:tabular-nums}"
    "th{background:#eef1f5;text-align:left}"
    "td.best{background:#bfe5bf;font-weight:bold}"
    "caption{caption-side:bottom;text-align:left;font-size:12px;color:#555;padding-top:4px}"
    "div.group{display:inline-block;vertical-align:top;margin-right:18px}"
    "figure{display:inline-block;margin:6px;vertical-align:top}"
    "figcaption{font-size:12px;color:#444}"
    "p.note{font-size:13px;color:#444}";

static void html_head(ms_report_text *t, const ms_report *r) {
  ms_report_text_printf(
      t,
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
      "<title>mobshift report: ");
  ms_report_text_html(t, r->plan);
  ms_report_text_printf(t,
                        "</title>\n<style>%s</style>\n</head>\n<body>\n<h1>mobshift report: "
                        "plan ",
                        style);
  ms_report_text_html(t, r->plan);
  ms_report_text_printf(t, "</h1>\n<p class=\"note\">Store ");
  ms_report_text_html(t, r->path);
  ms_report_text_printf(t,
                        ": %ld cases, %ld done, %ld failed, %ld not finished; %d designs, "
                        "%d scenario / environment / variant groups.</p>\n",
                        r->n_cases, r->n_done, r->n_failed,
                        r->n_cases - r->n_done - r->n_failed, r->n_designs, r->n_groups);
}

static void html_cases(ms_report_text *t, const ms_report *r) {
  ms_report_text_printf(t,
                        "<h2>Cases</h2>\n<table class=\"cases\">\n<thead><tr><th>design</th>");
  for (int s = 0; s < MS_EVAL_CASE_STATUS_COUNT; s++)
    ms_report_text_printf(t, "<th>%s [cases]</th>",
                          ms_eval_case_status_name((ms_eval_case_status)s));
  ms_report_text_printf(t, "</tr></thead>\n<tbody>\n");
  for (int d = 0; d < r->n_designs; d++) {
    long n[MS_EVAL_CASE_STATUS_COUNT] = {0};
    for (long i = 0; i < r->n_cases; i++)
      if (r->cases[i].design == d && (unsigned)r->cases[i].status < MS_EVAL_CASE_STATUS_COUNT)
        n[r->cases[i].status]++;
    ms_report_text_printf(t, "<tr><th scope=\"row\">");
    ms_report_text_html(t, r->designs[d]);
    ms_report_text_printf(t, "</th>");
    for (int s = 0; s < MS_EVAL_CASE_STATUS_COUNT; s++)
      ms_report_text_printf(t, "<td>%ld</td>", n[s]);
    ms_report_text_printf(t, "</tr>\n");
  }
  ms_report_text_printf(t, "</tbody>\n</table>\n");
}

/* One metric row of group g: the means, the best of them marked. */
static void html_row(ms_report_text *t, const ms_report *r, int g, int k) {
  ms_report_better b = ms_report_better_of(r->names[k].name);
  double best = NAN, first = NAN;
  int n_values = 0, all_equal = 1;
  for (int d = 0; d < r->n_designs; d++) {
    const rp_acc *a = acc_at(r, g, d, k);
    if (!a->n) continue;
    double v = a->sum / (double)a->n;
    if (!n_values++) first = v;
    if (v != first) all_equal = 0;
    if (isnan(best) || (b == MS_REPORT_BETTER_LOWER && v < best) ||
        (b == MS_REPORT_BETTER_HIGHER && v > best))
      best = v;
  }
  if (!n_values) return;
  /* one value, or all the same: nothing to choose between */
  int rank = b != MS_REPORT_BETTER_NONE && n_values > 1 && !all_equal;
  if (b == MS_REPORT_BETTER_NONE)
    ms_report_text_printf(t, "<tr><th scope=\"row\" title=\"not ranked\">");
  else
    ms_report_text_printf(t, "<tr><th scope=\"row\" title=\"%s is better\">",
                          ms_report_better_name(b));
  ms_report_text_html(t, r->names[k].name);
  ms_report_text_printf(t, " [");
  ms_report_text_html(t, r->names[k].unit[0] ? r->names[k].unit : "-");
  ms_report_text_printf(t, "]</th>");
  for (int d = 0; d < r->n_designs; d++) {
    const rp_acc *a = acc_at(r, g, d, k);
    if (!a->n) {
      ms_report_text_printf(t, "<td>&ndash;</td>");
      continue;
    }
    double v = a->sum / (double)a->n;
    int mark = rank && v == best;
    ms_report_text_printf(t, "<td%s>%.5g</td>", mark ? " class=\"best\"" : "", v);
  }
  ms_report_text_printf(t, "</tr>\n");
}

static void html_tables(ms_report_text *t, const ms_report *r) {
  ms_report_text_printf(
      t,
      "<h2>Measures of effectiveness and performance</h2>\n<p class=\"note\">"
      "One table per scenario / environment / variant: each cell the mean "
      "over the design's done replicates; the best value of each row in "
      "green when the designs differ (lower is better, except uptimes, usable fractions and "
      "criteria met; counts and event times are not ranked).</p>\n");
  for (int gi = 0; gi < r->n_groups; gi++) {
    int g = r->group_order[gi];
    ms_report_text_printf(t, "<div class=\"group\">\n<h3 id=\"group-%d\">", gi);
    group_title(t, &r->groups[g], 1);
    ms_report_text_printf(t,
                          "</h3>\n<table class=\"moe\">\n<thead><tr><th>measure [unit]</th>");
    for (int d = 0; d < r->n_designs; d++) {
      long reps = 0;
      for (long i = 0; i < r->n_cases; i++)
        if (r->cases[i].group == g && r->cases[i].design == d &&
            r->cases[i].status == MS_EVAL_DONE)
          reps++;
      ms_report_text_printf(t, "<th>");
      ms_report_text_html(t, r->designs[d]);
      ms_report_text_printf(t, " (%ld done)</th>", reps);
    }
    ms_report_text_printf(t, "</tr></thead>\n<tbody>\n");
    for (int k = 0; k < r->n_names; k++) html_row(t, r, g, k);
    ms_report_text_printf(t, "</tbody>\n</table>\n</div>\n");
  }
}

static void html_plots(ms_report_text *t, const ms_report *r, const char *const *svgs,
                       int n_svgs) {
  ms_report_text_printf(t,
                        "<h2>Recorded cases</h2>\n<p class=\"note\">%ld done cases have a "
                        "recorded series; %s plotted (footprint: east/north of each "
                        "sample; series: radial and heading error; for a MOB, the "
                        "relative motion of neighbouring modules).</p>\n",
                        r->n_recorded,
                        r->n_recorded > r->def.max_cases
                            ? "replicate 0 of every group and design first, then the next "
                              "replicates, up to the limit, are"
                            : "all are");
  int last_group = -1;
  for (int k = 0; k < r->n_plots; k++) {
    const rp_plot *p = &r->plots[k];
    if (p->kind == MS_REPORT_PLOT_CAPABILITY) continue;
    const rp_case *c = &r->cases[p->c];
    if (c->group != last_group) {
      ms_report_text_printf(t, "<h3>");
      group_title(t, &r->groups[c->group], 1);
      ms_report_text_printf(t, "</h3>\n");
      last_group = c->group;
    }
    ms_report_text_printf(t, "<figure class=\"plot %s\">\n", ms_report_plot_kind_name(p->kind));
    if (k < n_svgs && svgs[k])
      text_put(t, svgs[k], strlen(svgs[k]));
    else
      ms_report_text_printf(t, "<p class=\"note\">(plot %d was not made)</p>", k);
    ms_report_text_printf(t, "\n<figcaption>%s: ", ms_report_plot_kind_name(p->kind));
    ms_report_text_html(t, r->designs[c->design]);
    ms_report_text_printf(t, ", replicate %d, case %s</figcaption>\n</figure>\n", c->replicate,
                          c->id);
    if (k < r->n_view_slots && r->views[k]) {
      /* the view's page (its own script) inside an iframe's srcdoc: the report itself
       * stays free of scripts, the page runs sandboxed in its frame */
      ms_report_text_printf(t,
                            "<details class=\"view\"><summary>animated view of case %s"
                            "</summary>\n<iframe class=\"view\" title=\"view of %s\" "
                            "sandbox=\"allow-scripts\" width=\"100%%\" height=\"640\" "
                            "srcdoc=\"",
                            c->id, c->id);
      ms_report_text_html(t, r->views[k]);
      ms_report_text_printf(t, "\"></iframe>\n</details>\n");
    }
  }
}

static void html_capability(ms_report_text *t, const ms_report *r, const char *const *svgs,
                            int n_svgs) {
  if (!r->cap) return;
  ms_report_text_printf(t,
                        "<h2>DP capability</h2>\n<p class=\"note\">Level 1 (static force "
                        "balance against each design's allocator, DNV-ST-0111's environment "
                        "table), intact, as <code>mobshift capability</code> computes it from "
                        "the design's files; the time-domain (Level 3) polar and failure "
                        "groups: <code>mobshift capability --level 3 --failure "
                        "...</code>.</p>\n");
  for (int k = 0; k < r->n_plots; k++) {
    if (r->plots[k].kind != MS_REPORT_PLOT_CAPABILITY) continue;
    ms_report_text_printf(t, "<figure class=\"plot capability\">\n");
    if (k < n_svgs && svgs[k])
      text_put(t, svgs[k], strlen(svgs[k]));
    else
      ms_report_text_printf(t, "<p class=\"note\">(plot %d was not made)</p>", k);
    ms_report_text_printf(t,
                          "\n<figcaption>capability polar of %d design%s</figcaption>\n"
                          "</figure>\n",
                          r->n_cap, r->n_cap == 1 ? "" : "s");
  }
  for (int d = 0; d < r->n_designs; d++) {
    if (r->cap_ok[d]) continue;
    ms_report_text_printf(t, "<p class=\"note\">");
    ms_report_text_html(t, r->designs[d]);
    ms_report_text_printf(t, ": ");
    ms_report_text_html(t, r->cap_note[d]);
    ms_report_text_printf(t, "</p>\n");
  }
}

static void html_failed(ms_report_text *t, const ms_report *r) {
  if (!r->n_failed) return;
  ms_report_text_printf(t,
                        "<h2>Failed cases</h2>\n<table class=\"failed\">\n<thead><tr>"
                        "<th>case</th><th>design</th><th>group</th><th>replicate [-]</th>"
                        "<th>reason</th></tr></thead>\n<tbody>\n");
  for (long i = 0; i < r->n_cases; i++) {
    const rp_case *c = &r->cases[i];
    if (c->status != MS_EVAL_FAILED) continue;
    ms_report_text_printf(t, "<tr><td>%s</td><td>", c->id);
    ms_report_text_html(t, r->designs[c->design]);
    ms_report_text_printf(t, "</td><td>");
    group_title(t, &r->groups[c->group], 1);
    ms_report_text_printf(t, "</td><td>%d</td><td>", c->replicate);
    ms_report_text_html(t, c->reason ? c->reason : "");
    ms_report_text_printf(t, "</td></tr>\n");
  }
  ms_report_text_printf(t, "</tbody>\n</table>\n");
}

ms_status ms_report_html(const ms_report *r, const char *const *svgs, int n_svgs,
                         ms_report_text *out, ms_error *err) {
  if (n_svgs < 0 || n_svgs > r->n_plots)
    return ms_error_set(err, MS_ERR_ARG, "report: %d plots given, the report has %d", n_svgs,
                        r->n_plots);
  html_head(out, r);
  html_cases(out, r);
  html_tables(out, r);
  html_plots(out, r, svgs, n_svgs);
  html_capability(out, r, svgs, n_svgs);
  html_failed(out, r);
  ms_report_text_printf(out, "</body>\n</html>\n");
  if (out->failed) return ms_error_set(err, MS_ERR_NOMEM, "out of memory");
  return MS_OK;
}
