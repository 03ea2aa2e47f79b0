/* The results store: one SQLite file (with merge.c, which copies stores through
 * eval_store_db, the only source files of mobshift that include <sqlite3.h>). Schema in
 * docs/eval.md; readable with plain sqlite3.
 *
 * WAL journal, synchronous NORMAL: a committed transaction survives the death of the
 * process (kill -9) - only a power cut may lose the last ones - and readers (plan
 * status, export, sqlite3) read while the runner writes. Each finished case is one
 * transaction (BEGIN IMMEDIATE ... COMMIT), so a killed runner loses at most the cases
 * in flight, which it had marked running and the next runner puts back to pending.
 *
 * One runner at a time: a runner holds a POSIX record lock (fcntl F_SETLK) on PATH.lock
 * for its whole life. The kernel drops it when the process ends in any way, so there is
 * no stale lock to clean after a crash; a second runner is refused at once with the
 * holder's pid. (SQLite's own locks last one transaction only: two runners would
 * interleave their cases, each believing it owned the plan.) */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <sqlite3.h>

#include <mobshift/eval_dist.h>

#include "eval/eval_internal.h"
#include "eval/store_db.h"

#define STORE_SCHEMA_VERSION "1"

struct ms_eval_store {
  sqlite3 *db;
  int lock_fd; /* runner: the locked PATH.lock; -1 otherwise */
  char path[1024];
  sqlite3_stmt *upd_case, *del_metrics, *ins_metric, *del_series, *ins_sample, *mark;
};

static const char *const schema_sql =
    "CREATE TABLE IF NOT EXISTS meta(key TEXT PRIMARY KEY, value TEXT);\n"
    "CREATE TABLE IF NOT EXISTS plan(\n"
    "  id INTEGER PRIMARY KEY CHECK (id = 1), name TEXT NOT NULL, file TEXT, hash TEXT,\n"
    "  seed TEXT, duration_s REAL, dt_s REAL, warmup_s REAL, replications INTEGER,\n"
    "  n_cases INTEGER, text TEXT);\n"
    "CREATE TABLE IF NOT EXISTS designs(\n"
    "  name TEXT PRIMARY KEY, kind TEXT NOT NULL, file TEXT, dp TEXT, overrides TEXT);\n"
    "CREATE TABLE IF NOT EXISTS cases(\n"
    "  id TEXT PRIMARY KEY, design TEXT NOT NULL, scenario TEXT NOT NULL,\n"
    "  environment TEXT NOT NULL, variant TEXT, replicate INTEGER NOT NULL,\n"
    "  seed TEXT NOT NULL, params TEXT NOT NULL, record INTEGER NOT NULL DEFAULT 0,\n"
    "  status TEXT NOT NULL DEFAULT 'pending'\n"
    "    CHECK (status IN ('pending', 'running', 'done', 'failed')),\n"
    "  reason TEXT, runs INTEGER NOT NULL DEFAULT 0, worker INTEGER,\n"
    "  wall_s REAL, cpu_s REAL, sim_s REAL, version TEXT, build TEXT);\n"
    "CREATE INDEX IF NOT EXISTS cases_status ON cases(status);\n"
    "CREATE TABLE IF NOT EXISTS metrics(\n"
    "  case_id TEXT NOT NULL REFERENCES cases(id), name TEXT NOT NULL, unit TEXT,\n"
    "  value REAL, PRIMARY KEY (case_id, name)) WITHOUT ROWID;\n"
    "CREATE TABLE IF NOT EXISTS series(\n"
    "  case_id TEXT NOT NULL REFERENCES cases(id), module INTEGER NOT NULL, t REAL NOT NULL,\n"
    "  north REAL, east REAL, heading REAL, radial_error REAL, heading_error REAL,\n"
    "  utilisation REAL, power REAL, PRIMARY KEY (case_id, module, t)) WITHOUT ROWID;\n"
    "CREATE TABLE IF NOT EXISTS shared(\n"
    "  case_id TEXT PRIMARY KEY REFERENCES cases(id), group_id TEXT NOT NULL,\n"
    "  prefix_s REAL NOT NULL, n_cases INTEGER NOT NULL);\n"
    "INSERT OR IGNORE INTO meta VALUES ('schema_version', '" STORE_SCHEMA_VERSION "');\n";

static ms_status db_error(ms_eval_store *s, ms_error *err, const char *what) {
  int code = sqlite3_errcode(s->db);
  ms_status st = code == SQLITE_NOMEM                           ? MS_ERR_NOMEM
                 : code == SQLITE_BUSY || code == SQLITE_LOCKED ? MS_ERR_STATE
                                                                : MS_ERR_IO;
  return ms_error_set(err, st, "%s: %s: %s", s->path, what, sqlite3_errmsg(s->db));
}

static ms_status exec(ms_eval_store *s, const char *sql, ms_error *err) {
  if (sqlite3_exec(s->db, sql, NULL, NULL, NULL) != SQLITE_OK) return db_error(s, err, sql);
  return MS_OK;
}

static ms_status prepare(ms_eval_store *s, sqlite3_stmt **st, const char *sql, ms_error *err) {
  if (sqlite3_prepare_v2(s->db, sql, -1, st, NULL) != SQLITE_OK)
    return db_error(s, err, "prepare");
  return MS_OK;
}

/* Takes the runner lock on PATH.lock: MS_ERR_STATE naming the holder when another
 * process has it. */
static ms_status take_lock(ms_eval_store *s, ms_error *err) {
  char lp[1100];
  snprintf(lp, sizeof lp, "%s.lock", s->path);
  s->lock_fd = open(lp, O_RDWR | O_CREAT, 0644);
  if (s->lock_fd < 0)
    return ms_error_set(err, MS_ERR_IO, "%s: cannot open the runner lock: %s", lp,
                        strerror(errno));
  (void)fcntl(s->lock_fd, F_SETFD, FD_CLOEXEC);
  struct flock fl;
  memset(&fl, 0, sizeof fl);
  fl.l_type = F_WRLCK, fl.l_whence = SEEK_SET;
  if (fcntl(s->lock_fd, F_SETLK, &fl) == 0) return MS_OK;
  int e = errno;
  struct flock who;
  memset(&who, 0, sizeof who);
  who.l_type = F_WRLCK, who.l_whence = SEEK_SET;
  long pid =
      fcntl(s->lock_fd, F_GETLK, &who) == 0 && who.l_type != F_UNLCK ? (long)who.l_pid : -1;
  close(s->lock_fd);
  s->lock_fd = -1;
  if (e == EACCES || e == EAGAIN)
    return ms_error_set(err, MS_ERR_STATE,
                        "%s is in use by another runner (pid %ld): one runner "
                        "per store; wait for it to finish or stop it",
                        s->path, pid);
  return ms_error_set(err, MS_ERR_IO, "%s: cannot lock: %s", lp, strerror(e));
}

void ms_eval_store_close(ms_eval_store *s) {
  if (!s) return;
  sqlite3_stmt *sts[] = {s->upd_case,   s->del_metrics, s->ins_metric,
                         s->del_series, s->ins_sample,  s->mark};
  for (size_t i = 0; i < sizeof sts / sizeof sts[0]; i++) sqlite3_finalize(sts[i]);
  sqlite3_close(s->db);
  if (s->lock_fd >= 0) close(s->lock_fd); /* the lock goes with the descriptor */
  free(s);
}

ms_status ms_eval_store_open(const char *path, ms_eval_store_mode mode, ms_eval_store **out,
                             ms_error *err) {
  *out = NULL;
  ms_eval_store *s = calloc(1, sizeof *s);
  if (!s) return ms_error_set(err, MS_ERR_NOMEM, "out of memory opening %s", path);
  s->lock_fd = -1;
  if (strlen(path) >= sizeof s->path) {
    free(s);
    return ms_error_set(err, MS_ERR_LIMIT, "store path longer than %zu characters",
                        sizeof s->path - 1);
  }
  snprintf(s->path, sizeof s->path, "%s", path);
  ms_status st = MS_OK;
  struct stat sb;
  if (mode == MS_EVAL_STORE_READ && stat(path, &sb) != 0) {
    st = ms_error_set(err, MS_ERR_NOTFOUND, "%s: no such store", path);
    goto done;
  }
  if (mode == MS_EVAL_STORE_RUNNER && (st = take_lock(s, err)) != MS_OK) goto done;
  int flags = SQLITE_OPEN_READWRITE | (mode == MS_EVAL_STORE_RUNNER ? SQLITE_OPEN_CREATE : 0);
  if (sqlite3_open_v2(path, &s->db, flags, NULL) != SQLITE_OK) {
    st = s->db ? db_error(s, err, "open")
               : ms_error_set(err, MS_ERR_NOMEM, "%s: out of memory", path);
    goto done;
  }
  sqlite3_busy_timeout(s->db, 10000);
  if (mode == MS_EVAL_STORE_RUNNER) {
    if ((st = exec(s, "PRAGMA journal_mode=WAL", err)) != MS_OK) goto done;
    if ((st = exec(s, "PRAGMA synchronous=NORMAL", err)) != MS_OK) goto done;
    if ((st = exec(s, schema_sql, err)) != MS_OK) goto done;
  }
  /* a file that is not a store of this schema is refused before anything is written */
  sqlite3_stmt *q = NULL;
  if (sqlite3_prepare_v2(s->db, "SELECT value FROM meta WHERE key = 'schema_version'", -1, &q,
                         NULL) != SQLITE_OK ||
      sqlite3_step(q) != SQLITE_ROW ||
      strcmp((const char *)sqlite3_column_text(q, 0), STORE_SCHEMA_VERSION) != 0) {
    st = ms_error_set(err, MS_ERR_SCHEMA, "%s is not a mobshift results store (schema %s)",
                      path, STORE_SCHEMA_VERSION);
    sqlite3_finalize(q);
    goto done;
  }
  sqlite3_finalize(q);
  if (mode == MS_EVAL_STORE_RUNNER &&
      ((st = exec(s, "PRAGMA foreign_keys=ON", err)) != MS_OK ||
       (st = prepare(s, &s->upd_case,
                     "UPDATE cases SET status = ?2, reason = ?3, wall_s = ?4, cpu_s = ?5, "
                     "sim_s = ?6, version = ?7, build = ?8 WHERE id = ?1",
                     err)) != MS_OK ||
       (st = prepare(s, &s->del_metrics, "DELETE FROM metrics WHERE case_id = ?1", err)) !=
           MS_OK ||
       (st = prepare(s, &s->ins_metric, "INSERT INTO metrics VALUES (?1, ?2, ?3, ?4)", err)) !=
           MS_OK ||
       (st = prepare(s, &s->del_series, "DELETE FROM series WHERE case_id = ?1", err)) !=
           MS_OK ||
       (st = prepare(
            s, &s->ins_sample,
            "INSERT OR REPLACE INTO series VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10)",
            err)) != MS_OK ||
       (st = prepare(s, &s->mark,
                     "UPDATE cases SET status = 'running', runs = runs + 1, worker = ?2, "
                     "reason = NULL WHERE id = ?1",
                     err)) != MS_OK))
    goto done;
done:
  if (st != MS_OK) {
    ms_eval_store_close(s);
    return st;
  }
  *out = s;
  return MS_OK;
}

/* ------------------------------------------------------------- writing -- */

static char *read_text(const char *path) {
  FILE *f = NULL;
  if (ms_file_open_regular(path, MS_YAML_MAX_FILE_SIZE, "a YAML file", &f, NULL) != MS_OK)
    return NULL;
  char *buf = malloc(MS_YAML_MAX_FILE_SIZE + 1);
  size_t n = buf ? fread(buf, 1, MS_YAML_MAX_FILE_SIZE, f) : 0;
  fclose(f);
  if (buf) buf[n] = '\0';
  return buf;
}

static const char *col_text(sqlite3_stmt *q, int i);

static ms_status step_done(ms_eval_store *s, sqlite3_stmt *q, ms_error *err, const char *what) {
  int rc = sqlite3_step(q);
  sqlite3_reset(q);
  sqlite3_clear_bindings(q);
  if (rc != SQLITE_DONE) return db_error(s, err, what);
  return MS_OK;
}

sqlite3 *eval_store_db(ms_eval_store *s) { return s->db; }
const char *eval_store_path(const ms_eval_store *s) { return s->path; }

/* The plan's cases, or only those with in[i] set (in not NULL: one shard's). */
static ms_status put_cases(ms_eval_store *s, const ms_eval_plan *p, const char *in,
                           ms_error *err) {
  const ms_eval_plan_def *d = ms_eval_plan_def_of(p);
  sqlite3_stmt *q = NULL;
  ms_status st =
      prepare(s, &q,
              "INSERT OR IGNORE INTO cases(id, design, scenario, environment, "
              "variant, replicate, seed, params, record) VALUES (?1, ?2, ?3, ?4, ?5, "
              "?6, ?7, ?8, ?9)",
              err);
  char json[4096], seed[32];
  for (int i = 0; st == MS_OK && i < ms_eval_plan_case_count(p); i++) {
    if (in && !in[i]) continue;
    const ms_eval_case *c = ms_eval_plan_case(p, i);
    ms_eval_case_json(p, c, json, sizeof json);
    snprintf(seed, sizeof seed, "%llu", (unsigned long long)c->seed);
    sqlite3_bind_text(q, 1, c->id, -1, SQLITE_STATIC);
    sqlite3_bind_text(q, 2, d->designs[c->design].name, -1, SQLITE_STATIC);
    sqlite3_bind_text(q, 3, d->scenarios[c->scenario].name, -1, SQLITE_STATIC);
    sqlite3_bind_text(q, 4, d->environments[c->environment].name, -1, SQLITE_STATIC);
    sqlite3_bind_text(
        q, 5, c->env_case >= 0 ? d->environments[c->environment].cases[c->env_case].name : "",
        -1, SQLITE_STATIC);
    sqlite3_bind_int(q, 6, c->replicate);
    sqlite3_bind_text(q, 7, seed, -1, SQLITE_TRANSIENT);
    sqlite3_bind_text(q, 8, json, -1, SQLITE_TRANSIENT);
    sqlite3_bind_int(q, 9, c->record);
    st = step_done(s, q, err, "insert case");
  }
  sqlite3_finalize(q);
  return st;
}

static ms_status put_designs(ms_eval_store *s, const ms_eval_plan *p, ms_error *err) {
  const ms_eval_plan_def *d = ms_eval_plan_def_of(p);
  sqlite3_stmt *q = NULL;
  ms_status st =
      prepare(s, &q, "INSERT OR REPLACE INTO designs VALUES (?1, ?2, ?3, ?4, ?5)", err);
  for (int i = 0; st == MS_OK && i < d->n_designs; i++) {
    const ms_eval_design_def *de = &d->designs[i];
    char json[4096];
    size_t len = 1;
    snprintf(json, sizeof json, "{");
    for (int k = 0; k < de->n_overrides; k++) {
      char v[MS_EVAL_TEXT_SIZE + 8];
      if (k) json[len++] = ',', json[len] = '\0';
      eval_json_string(json, sizeof json, &len, de->overrides[k].key);
      if (len + 2 < sizeof json) json[len++] = ':', json[len] = '\0';
      if (de->overrides[k].value.is_text) {
        eval_json_string(json, sizeof json, &len, de->overrides[k].value.text);
      } else {
        eval_value_text(&de->overrides[k].value, v, sizeof v);
        len += (size_t)snprintf(json + len, sizeof json - len, "%s", v);
      }
      if (len >= sizeof json - 2) break;
    }
    if (len < sizeof json - 1) json[len++] = '}', json[len] = '\0';
    sqlite3_bind_text(q, 1, de->name, -1, SQLITE_STATIC);
    sqlite3_bind_text(q, 2, ms_eval_design_kind_name((ms_eval_design_kind)de->kind), -1,
                      SQLITE_STATIC);
    sqlite3_bind_text(q, 3, de->file, -1, SQLITE_STATIC);
    sqlite3_bind_text(q, 4, de->dp, -1, SQLITE_STATIC);
    sqlite3_bind_text(q, 5, json, -1, SQLITE_TRANSIENT);
    st = step_done(s, q, err, "insert design");
  }
  sqlite3_finalize(q);
  return st;
}

/* The shard this store remembers (meta key `shard`, "I/N"; "" for a whole store) and
 * whether it holds any case, read inside put_plan's transaction. A shard's store takes
 * that shard only; a whole store stays whole. */
static ms_status shard_check(ms_eval_store *s, int shard, int n_shards, int *remember,
                             ms_error *err) {
  sqlite3_stmt *q = NULL;
  char have[64] = "", want[64];
  snprintf(want, sizeof want, "%d/%d", shard, n_shards);
  ms_status st = prepare(s, &q, "SELECT value FROM meta WHERE key = 'shard'", err);
  if (st != MS_OK) return st;
  if (sqlite3_step(q) == SQLITE_ROW) snprintf(have, sizeof have, "%s", col_text(q, 0));
  sqlite3_finalize(q);
  if ((st = prepare(s, &q, "SELECT count(*) FROM cases", err)) != MS_OK) return st;
  long n_have = sqlite3_step(q) == SQLITE_ROW ? (long)sqlite3_column_int64(q, 0) : 0;
  sqlite3_finalize(q);
  *remember = 0;
  if (n_shards == 1) return exec(s, "DELETE FROM meta WHERE key = 'shard'", err);
  if (have[0] && strcmp(have, want))
    return ms_error_set(err, MS_ERR_STATE,
                        "%s holds shard %s of its plan, not %s (one shard per store: run "
                        "it with --shard %s, or use another store)",
                        s->path, have, want, have);
  *remember = !have[0] && n_have == 0;
  return MS_OK;
}

ms_status ms_eval_store_put_plan(ms_eval_store *s, const ms_eval_plan *p, ms_error *err) {
  return ms_eval_store_put_plan_shard(s, p, 0, 1, err);
}

ms_status ms_eval_store_put_plan_shard(ms_eval_store *s, const ms_eval_plan *p, int shard,
                                       int n_shards, ms_error *err) {
  const ms_eval_plan_def *d = ms_eval_plan_def_of(p);
  if (n_shards < 1 || shard < 0 || shard >= n_shards)
    return ms_error_set(err, MS_ERR_ARG, "shard %d/%d: need 0 <= shard < count", shard,
                        n_shards);
  int n = ms_eval_plan_case_count(p), remember = 0;
  char *in = NULL;
  if (n_shards > 1) {
    int *idx = malloc(sizeof *idx * (size_t)(n ? n : 1));
    in = calloc((size_t)(n ? n : 1), 1);
    int k = idx && in ? ms_eval_shard_cases(p, shard, n_shards, idx) : -1;
    for (int i = 0; i < k; i++) in[idx[i]] = 1;
    free(idx);
    if (k < 0) {
      free(in);
      return ms_error_set(err, MS_ERR_NOMEM, "out of memory for the shard's cases");
    }
  }
  ms_status st = exec(s, "BEGIN IMMEDIATE", err);
  if (st != MS_OK) {
    free(in);
    return st;
  }
  sqlite3_stmt *q = NULL;
  if ((st = prepare(s, &q, "SELECT name FROM plan WHERE id = 1", err)) != MS_OK) goto done;
  if (sqlite3_step(q) == SQLITE_ROW &&
      strcmp((const char *)sqlite3_column_text(q, 0), d->name)) {
    st = ms_error_set(err, MS_ERR_STATE,
                      "%s holds the results of plan '%s', not '%s' (one plan "
                      "per store)",
                      s->path, (const char *)sqlite3_column_text(q, 0), d->name);
    goto done;
  }
  sqlite3_finalize(q);
  q = NULL;
  if ((st = prepare(
           s, &q,
           "INSERT OR REPLACE INTO plan VALUES (1, ?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10)",
           err)) != MS_OK)
    goto done;
  char hash[32], seed[32];
  snprintf(hash, sizeof hash, "%016llx", (unsigned long long)ms_eval_plan_hash(p));
  snprintf(seed, sizeof seed, "%.0f", d->seed);
  char *text = read_text(d->source);
  sqlite3_bind_text(q, 1, d->name, -1, SQLITE_STATIC);
  sqlite3_bind_text(q, 2, d->source, -1, SQLITE_STATIC);
  sqlite3_bind_text(q, 3, hash, -1, SQLITE_TRANSIENT);
  sqlite3_bind_text(q, 4, seed, -1, SQLITE_TRANSIENT);
  sqlite3_bind_double(q, 5, d->duration);
  sqlite3_bind_double(q, 6, d->dt);
  sqlite3_bind_double(q, 7, d->criteria.warmup);
  sqlite3_bind_int(q, 8, d->replications);
  sqlite3_bind_int(q, 9, ms_eval_plan_case_count(p));
  if (text)
    sqlite3_bind_text(q, 10, text, -1, free);
  else
    sqlite3_bind_null(q, 10);
  st = step_done(s, q, err, "insert plan");
  if (st == MS_OK) st = put_designs(s, p, err);
  if (st == MS_OK) st = shard_check(s, shard, n_shards, &remember, err);
  if (st == MS_OK && remember) {
    char v[96];
    snprintf(v, sizeof v, "INSERT OR REPLACE INTO meta VALUES ('shard', '%d/%d')", shard,
             n_shards);
    st = exec(s, v, err);
  }
  if (st == MS_OK) st = put_cases(s, p, in, err);
  /* a case a dead runner had handed out was not finished */
  if (st == MS_OK)
    st = exec(s, "UPDATE cases SET status = 'pending' WHERE status = 'running'", err);
done:
  sqlite3_finalize(q);
  free(in);
  if (st == MS_OK) return exec(s, "COMMIT", err);
  sqlite3_exec(s->db, "ROLLBACK", NULL, NULL, NULL);
  return st;
}

ms_status ms_eval_store_mark_running(ms_eval_store *s, const char *id, int worker,
                                     ms_error *err) {
  if (!s->mark) return ms_error_set(err, MS_ERR_STATE, "%s: opened for reading", s->path);
  sqlite3_bind_text(s->mark, 1, id, -1, SQLITE_TRANSIENT);
  sqlite3_bind_int(s->mark, 2, worker);
  ms_status st = step_done(s, s->mark, err, "mark running");
  if (st == MS_OK && sqlite3_changes(s->db) != 1)
    return ms_error_set(err, MS_ERR_NOTFOUND, "%s: no case %s", s->path, id);
  return st;
}

static void bind_real(sqlite3_stmt *q, int i, double x) {
  if (isnan(x))
    sqlite3_bind_null(q, i); /* SQLite has no NaN: NULL */
  else
    sqlite3_bind_double(q, i, x);
}

ms_status ms_eval_store_finish(ms_eval_store *s, const char *id, const ms_eval_outcome *o,
                               const ms_eval_result *r, ms_error *err) {
  if (!s->upd_case) return ms_error_set(err, MS_ERR_STATE, "%s: opened for reading", s->path);
  ms_status st = exec(s, "BEGIN IMMEDIATE", err);
  if (st != MS_OK) return st;
  sqlite3_stmt *q = s->upd_case;
  sqlite3_bind_text(q, 1, id, -1, SQLITE_TRANSIENT);
  sqlite3_bind_text(q, 2, ms_eval_case_status_name(o->status), -1, SQLITE_STATIC);
  if (o->status == MS_EVAL_FAILED)
    sqlite3_bind_text(q, 3, o->reason, -1, SQLITE_TRANSIENT);
  else
    sqlite3_bind_null(q, 3);
  bind_real(q, 4, o->wall);
  bind_real(q, 5, o->cpu);
  bind_real(q, 6, r ? r->sim_time : NAN);
  sqlite3_bind_text(q, 7, ms_eval_version(), -1, SQLITE_STATIC);
  sqlite3_bind_text(q, 8, ms_eval_build(), -1, SQLITE_STATIC);
  st = step_done(s, q, err, "update case");
  if (st == MS_OK && sqlite3_changes(s->db) != 1)
    st = ms_error_set(err, MS_ERR_NOTFOUND, "%s: no case %s", s->path, id);
  sqlite3_stmt *dels[2] = {s->del_metrics, s->del_series};
  for (int i = 0; st == MS_OK && i < 2; i++) {
    sqlite3_bind_text(dels[i], 1, id, -1, SQLITE_TRANSIENT);
    st = step_done(s, dels[i], err, "delete old results");
  }
  for (int i = 0; r && st == MS_OK && i < r->n_metrics; i++) {
    q = s->ins_metric;
    sqlite3_bind_text(q, 1, id, -1, SQLITE_TRANSIENT);
    sqlite3_bind_text(q, 2, r->metrics[i].name, -1, SQLITE_TRANSIENT);
    sqlite3_bind_text(q, 3, r->metrics[i].unit, -1, SQLITE_TRANSIENT);
    bind_real(q, 4, r->metrics[i].value);
    st = step_done(s, q, err, "insert metric");
  }
  for (long i = 0; r && st == MS_OK && i < r->n_samples; i++) {
    const ms_eval_sample *x = &r->samples[i];
    q = s->ins_sample;
    sqlite3_bind_text(q, 1, id, -1, SQLITE_TRANSIENT);
    sqlite3_bind_int(q, 2, x->module);
    const double v[8] = {x->t,           x->north,        x->east,
                         x->heading,     x->radial_error, x->heading_error,
                         x->utilisation, x->power};
    for (int k = 0; k < 8; k++) bind_real(q, 3 + k, v[k]);
    st = step_done(s, q, err, "insert sample");
  }
  if (st == MS_OK) return exec(s, "COMMIT", err);
  sqlite3_exec(s->db, "ROLLBACK", NULL, NULL, NULL);
  return st;
}

/* ------------------------------------------------------------- reading -- */

static const char *col_text(sqlite3_stmt *q, int i) {
  const unsigned char *t = sqlite3_column_text(q, i);
  return t ? (const char *)t : "";
}
static double col_real(sqlite3_stmt *q, int i) {
  return sqlite3_column_type(q, i) == SQLITE_NULL ? NAN : sqlite3_column_double(q, i);
}

ms_status ms_eval_store_case_status(ms_eval_store *s, const char *id,
                                    ms_eval_case_status *status, ms_error *err) {
  sqlite3_stmt *q = NULL;
  ms_status st = prepare(s, &q, "SELECT status FROM cases WHERE id = ?1", err);
  if (st != MS_OK) return st;
  sqlite3_bind_text(q, 1, id, -1, SQLITE_TRANSIENT);
  int rc = sqlite3_step(q);
  if (rc == SQLITE_ROW)
    *status = (ms_eval_case_status)ms_eval_case_status_parse(col_text(q, 0));
  else if (rc == SQLITE_DONE)
    st = ms_error_set(err, MS_ERR_NOTFOUND, "%s: no case %s", s->path, id);
  else
    st = db_error(s, err, "case status");
  sqlite3_finalize(q);
  return st;
}

ms_status ms_eval_store_put_shared(ms_eval_store *s, const char *id, const char *group_id,
                                   double prefix, int n_cases, ms_error *err) {
  if (!s->mark) return ms_error_set(err, MS_ERR_STATE, "%s: opened for reading", s->path);
  sqlite3_stmt *q = NULL;
  ms_status st = prepare(s, &q, "INSERT OR REPLACE INTO shared VALUES (?, ?, ?, ?)", err);
  if (st != MS_OK) return st;
  sqlite3_bind_text(q, 1, id, -1, SQLITE_TRANSIENT);
  sqlite3_bind_text(q, 2, group_id, -1, SQLITE_TRANSIENT);
  sqlite3_bind_double(q, 3, prefix);
  sqlite3_bind_int(q, 4, n_cases);
  st = step_done(s, q, err, "shared");
  sqlite3_finalize(q);
  return st;
}

ms_status ms_eval_store_counts_get(ms_eval_store *s, ms_eval_store_counts *c, ms_error *err) {
  memset(c, 0, sizeof *c);
  sqlite3_stmt *q = NULL;
  ms_status st = prepare(s, &q, "SELECT name FROM plan WHERE id = 1", err);
  if (st != MS_OK) return st;
  if (sqlite3_step(q) == SQLITE_ROW) snprintf(c->plan, sizeof c->plan, "%s", col_text(q, 0));
  sqlite3_finalize(q);
  if ((st = prepare(s, &q,
                    "SELECT status, count(*), total(wall_s), total(cpu_s) FROM cases "
                    "GROUP BY status",
                    err)) != MS_OK)
    return st;
  int rc;
  while ((rc = sqlite3_step(q)) == SQLITE_ROW) {
    int k = ms_eval_case_status_parse(col_text(q, 0));
    long n = (long)sqlite3_column_int64(q, 1);
    if (k >= 0) c->n[k] = n;
    c->total += n;
    if (k == MS_EVAL_DONE || k == MS_EVAL_FAILED)
      c->wall += col_real(q, 2), c->cpu += col_real(q, 3);
  }
  sqlite3_finalize(q);
  if (rc != SQLITE_DONE) return db_error(s, err, "counts");
  if ((st = prepare(s, &q,
                    "SELECT count(*), total(m.value = 1) FROM metrics m JOIN cases c ON "
                    "c.id = m.case_id WHERE m.name = 'criteria_met' AND c.status = 'done'",
                    err)) != MS_OK)
    return st;
  if (sqlite3_step(q) == SQLITE_ROW) {
    c->criteria_checked = (long)sqlite3_column_int64(q, 0);
    c->criteria_met = (long)col_real(q, 1);
  }
  sqlite3_finalize(q);
  /* a store written before the shared table: none shared */
  if (sqlite3_prepare_v2(s->db,
                         "SELECT count(*), total(prefix_s) FROM shared WHERE prefix_s > 0",
                         -1, &q, NULL) == SQLITE_OK) {
    if (sqlite3_step(q) == SQLITE_ROW) {
      c->shared = (long)sqlite3_column_int64(q, 0);
      c->shared_s = col_real(q, 1);
    }
    sqlite3_finalize(q);
  }
  return MS_OK;
}

ms_status ms_eval_store_cases(ms_eval_store *s,
                              int (*fn)(const ms_eval_case_row *row, void *user), void *user,
                              ms_error *err) {
  sqlite3_stmt *q = NULL;
  ms_status st = prepare(s, &q,
                         "SELECT id, design, scenario, environment, replicate, seed, status, "
                         "reason, runs, wall_s, cpu_s FROM cases ORDER BY id",
                         err);
  if (st != MS_OK) return st;
  int rc;
  ms_eval_case_row row;
  while ((rc = sqlite3_step(q)) == SQLITE_ROW) {
    memset(&row, 0, sizeof row);
    snprintf(row.id, sizeof row.id, "%s", col_text(q, 0));
    snprintf(row.design, sizeof row.design, "%s", col_text(q, 1));
    snprintf(row.scenario, sizeof row.scenario, "%s", col_text(q, 2));
    snprintf(row.environment, sizeof row.environment, "%s", col_text(q, 3));
    row.replicate = sqlite3_column_int(q, 4);
    row.seed = strtoull(col_text(q, 5), NULL, 10);
    row.status = (ms_eval_case_status)ms_eval_case_status_parse(col_text(q, 6));
    snprintf(row.reason, sizeof row.reason, "%s", col_text(q, 7));
    row.runs = sqlite3_column_int(q, 8);
    row.wall = col_real(q, 9), row.cpu = col_real(q, 10);
    if (fn(&row, user)) {
      st = ms_error_set(err, MS_ERR_CALLBACK, "stopped by the caller");
      break;
    }
  }
  if (st == MS_OK && rc != SQLITE_DONE) st = db_error(s, err, "cases");
  sqlite3_finalize(q);
  return st;
}

static ms_status case_exists(ms_eval_store *s, const char *id, ms_error *err) {
  ms_eval_case_status status;
  return ms_eval_store_case_status(s, id, &status, err);
}

ms_status ms_eval_store_metrics(ms_eval_store *s, const char *id,
                                int (*fn)(const ms_eval_metric *m, void *user), void *user,
                                ms_error *err) {
  ms_status st = case_exists(s, id, err);
  sqlite3_stmt *q = NULL;
  if (st != MS_OK || (st = prepare(s, &q,
                                   "SELECT name, unit, value FROM metrics WHERE case_id = ?1 "
                                   "ORDER BY name",
                                   err)) != MS_OK)
    return st;
  sqlite3_bind_text(q, 1, id, -1, SQLITE_TRANSIENT);
  int rc;
  ms_eval_metric m;
  while ((rc = sqlite3_step(q)) == SQLITE_ROW) {
    memset(&m, 0, sizeof m);
    snprintf(m.name, sizeof m.name, "%s", col_text(q, 0));
    snprintf(m.unit, sizeof m.unit, "%s", col_text(q, 1));
    m.value = col_real(q, 2);
    if (fn(&m, user)) {
      st = ms_error_set(err, MS_ERR_CALLBACK, "stopped by the caller");
      break;
    }
  }
  if (st == MS_OK && rc != SQLITE_DONE) st = db_error(s, err, "metrics");
  sqlite3_finalize(q);
  return st;
}

ms_status ms_eval_store_series(ms_eval_store *s, const char *id,
                               int (*fn)(const ms_eval_sample *x, void *user), void *user,
                               ms_error *err) {
  ms_status st = case_exists(s, id, err);
  sqlite3_stmt *q = NULL;
  if (st != MS_OK ||
      (st = prepare(s, &q,
                    "SELECT module, t, north, east, heading, radial_error, "
                    "heading_error, utilisation, power FROM series WHERE case_id "
                    "= ?1 ORDER BY module, t",
                    err)) != MS_OK)
    return st;
  sqlite3_bind_text(q, 1, id, -1, SQLITE_TRANSIENT);
  int rc;
  ms_eval_sample x;
  while ((rc = sqlite3_step(q)) == SQLITE_ROW) {
    memset(&x, 0, sizeof x);
    x.module = sqlite3_column_int(q, 0);
    x.t = col_real(q, 1), x.north = col_real(q, 2), x.east = col_real(q, 3);
    x.heading = col_real(q, 4), x.radial_error = col_real(q, 5),
    x.heading_error = col_real(q, 6);
    x.utilisation = col_real(q, 7), x.power = col_real(q, 8);
    if (fn(&x, user)) {
      st = ms_error_set(err, MS_ERR_CALLBACK, "stopped by the caller");
      break;
    }
  }
  if (st == MS_OK && rc != SQLITE_DONE) st = db_error(s, err, "series");
  sqlite3_finalize(q);
  return st;
}
