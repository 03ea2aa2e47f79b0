/* Distributed plan runs: which cases a shard takes, and the merge of shard stores.
 *
 * Shards go by the rank of a case's id among the plan's ids, not by the plan's order of
 * expansion nor by the id's value mod N: ids are content hashes, so the rank is the same
 * on every machine and for every way of writing the same plan, and rank mod N splits
 * the plan into shards whose sizes differ by one at most (the value mod N would leave
 * them to chance: 7 and 13 of 20 cases are as likely as 10 and 10). A changed plan is a
 * new plan (its hash changes), so shard stores of two versions are not merged anyway.
 *
 * The merge copies with SQL (ATTACH each input, INSERT ... SELECT): rows go over as
 * SQLite stores them, REAL values bit for bit, NULLs as NULLs. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <mobshift/eval_dist.h>

#include "eval/eval_internal.h"
#include "eval/store_db.h"

/* ---------------------------------------------------------------- shards -- */

static int parse_int(const char **s, long max, long *out) {
  const char *p = *s;
  long v = 0;
  if (*p < '0' || *p > '9') return 0;
  for (; *p >= '0' && *p <= '9'; p++) {
    v = v * 10 + (*p - '0');
    if (v > max) return 0;
  }
  *s = p, *out = v;
  return 1;
}

ms_status ms_eval_shard_parse(const char *text, int *shard, int *n_shards, ms_error *err) {
  const char *p = text ? text : "";
  long i = -1, n = 0;
  int ok = parse_int(&p, MS_EVAL_MAX_SHARDS, &i) && *p++ == '/' &&
           parse_int(&p, MS_EVAL_MAX_SHARDS, &n) && *p == '\0' && n >= 1 && i < n;
  if (!ok)
    return ms_error_set(err, MS_ERR_ARG,
                        "shard '%s': expected I/N with 0 <= I < N <= %d (e.g. 0/4: the "
                        "first of 4 shards)",
                        text ? text : "", MS_EVAL_MAX_SHARDS);
  *shard = (int)i, *n_shards = (int)n;
  return MS_OK;
}

typedef struct id_rank {
  const char *id;
  int index;
} id_rank;

static int by_id(const void *a, const void *b) {
  return strcmp(((const id_rank *)a)->id, ((const id_rank *)b)->id);
}
static int by_int(const void *a, const void *b) {
  int x = *(const int *)a, y = *(const int *)b;
  return (x > y) - (x < y);
}

int ms_eval_shard_cases(const ms_eval_plan *p, int shard, int n_shards, int *out) {
  if (!p || !out || n_shards < 1 || shard < 0 || shard >= n_shards) return -1;
  int n = ms_eval_plan_case_count(p);
  id_rank *r = malloc(sizeof *r * (size_t)(n ? n : 1));
  if (!r) return -1;
  for (int i = 0; i < n; i++) r[i].id = ms_eval_plan_case(p, i)->id, r[i].index = i;
  qsort(r, (size_t)n, sizeof *r, by_id);
  int k = 0;
  for (int i = shard; i < n; i += n_shards) out[k++] = r[i].index;
  free(r);
  qsort(out, (size_t)k, sizeof *out, by_int);
  return k;
}

/* ----------------------------------------------------------------- merge -- */

typedef struct plan_id {
  char name[MS_EVAL_NAME_SIZE];
  char hash[32];
  long n_cases;
} plan_id;

/* The plan an input store holds; MS_ERR_STATE when it holds none. */
static ms_status read_plan_id(const char *path, plan_id *id, ms_error *err) {
  ms_eval_store *s = NULL;
  ms_status st = ms_eval_store_open(path, MS_EVAL_STORE_READ, &s, err);
  if (st != MS_OK) return st;
  sqlite3_stmt *q = NULL;
  memset(id, 0, sizeof *id);
  if (sqlite3_prepare_v2(eval_store_db(s), "SELECT name, hash, n_cases FROM plan WHERE id = 1",
                         -1, &q, NULL) != SQLITE_OK)
    st = ms_error_set(err, MS_ERR_IO, "%s: %s", path, sqlite3_errmsg(eval_store_db(s)));
  else if (sqlite3_step(q) != SQLITE_ROW)
    st = ms_error_set(err, MS_ERR_STATE, "%s holds no plan (a store never run)", path);
  else {
    const unsigned char *name = sqlite3_column_text(q, 0), *hash = sqlite3_column_text(q, 1);
    snprintf(id->name, sizeof id->name, "%s", name ? (const char *)name : "");
    snprintf(id->hash, sizeof id->hash, "%s", hash ? (const char *)hash : "");
    id->n_cases = (long)sqlite3_column_int64(q, 2);
  }
  sqlite3_finalize(q);
  ms_eval_store_close(s);
  return st;
}

static ms_status sql_error(sqlite3 *db, const char *path, const char *what, ms_error *err) {
  int code = sqlite3_errcode(db);
  return ms_error_set(err, code == SQLITE_NOMEM ? MS_ERR_NOMEM : MS_ERR_IO, "%s: %s: %s", path,
                      what, sqlite3_errmsg(db));
}

static ms_status run(sqlite3 *db, const char *path, const char *sql, ms_error *err) {
  if (sqlite3_exec(db, sql, NULL, NULL, NULL) != SQLITE_OK)
    return sql_error(db, path, sql, err);
  return MS_OK;
}

/* The first column of the first row of sql, an integer. */
static ms_status count(sqlite3 *db, const char *path, const char *sql, long *out,
                       ms_error *err) {
  sqlite3_stmt *q = NULL;
  *out = 0;
  if (sqlite3_prepare_v2(db, sql, -1, &q, NULL) != SQLITE_OK)
    return sql_error(db, path, sql, err);
  int rc = sqlite3_step(q);
  if (rc == SQLITE_ROW) *out = (long)sqlite3_column_int64(q, 0);
  sqlite3_finalize(q);
  return rc == SQLITE_ROW || rc == SQLITE_DONE ? MS_OK : sql_error(db, path, sql, err);
}

#define RANK(t) "(CASE " t ".status WHEN 'done' THEN 3 WHEN 'failed' THEN 2 ELSE 1 END)"

/* The case rows of src that go into main: new ones, and those whose status is better
 * than main's (done > failed > running = pending; among equals the earlier input's). */
static const char *const take_sql =
    "DELETE FROM temp.taken;\n"
    "INSERT INTO temp.taken SELECT s.id FROM src.cases s LEFT JOIN main.cases m ON "
    "m.id = s.id WHERE m.id IS NULL OR " RANK("s") " > " RANK("m") ";\n";

static const char *const copy_sql =
    "DELETE FROM main.metrics WHERE case_id IN (SELECT id FROM temp.taken);\n"
    "DELETE FROM main.series WHERE case_id IN (SELECT id FROM temp.taken);\n"
    "INSERT OR REPLACE INTO main.cases SELECT * FROM src.cases WHERE id IN "
    "(SELECT id FROM temp.taken);\n"
    "INSERT INTO main.metrics SELECT * FROM src.metrics WHERE case_id IN "
    "(SELECT id FROM temp.taken);\n"
    "INSERT INTO main.series SELECT * FROM src.series WHERE case_id IN "
    "(SELECT id FROM temp.taken);\n"
    "INSERT OR IGNORE INTO main.designs SELECT * FROM src.designs;\n";

/* The shared-phase rows of the cases taken (an input written before the table: none). */
static const char *const copy_shared_sql =
    "DELETE FROM main.shared WHERE case_id IN (SELECT id FROM temp.taken);\n"
    "INSERT INTO main.shared SELECT * FROM src.shared WHERE case_id IN "
    "(SELECT id FROM temp.taken);\n";

/* Cases done in both with different metrics (name, unit or value; NULLs equal). */
static const char *const disagree_sql =
    "SELECT count(*) FROM src.cases s JOIN main.cases m ON m.id = s.id WHERE s.status = "
    "'done' AND m.status = 'done' AND (EXISTS (SELECT name, unit, value FROM src.metrics "
    "WHERE case_id = s.id EXCEPT SELECT name, unit, value FROM main.metrics WHERE case_id "
    "= s.id) OR EXISTS (SELECT name, unit, value FROM main.metrics WHERE case_id = s.id "
    "EXCEPT SELECT name, unit, value FROM src.metrics WHERE case_id = s.id))";

/* Copies one attached input (`src`) into main, in one transaction. */
static ms_status merge_one(sqlite3 *db, const char *out, int first, ms_eval_merge_stats *m,
                           ms_error *err) {
  ms_status st = run(db, out, "BEGIN IMMEDIATE", err);
  if (st != MS_OK) return st;
  long dup = 0, dis = 0, rep = 0;
  if (first)
    st = run(db, out,
             "INSERT OR REPLACE INTO main.plan SELECT * FROM src.plan;\n"
             "INSERT OR IGNORE INTO main.meta SELECT * FROM src.meta WHERE key NOT IN "
             "('schema_version', 'shard');",
             err);
  if (st == MS_OK)
    st =
        count(db, out, "SELECT count(*) FROM src.cases WHERE id IN (SELECT id FROM main.cases)",
              &dup, err);
  if (st == MS_OK) st = count(db, out, disagree_sql, &dis, err);
  if (st == MS_OK) st = run(db, out, take_sql, err);
  if (st == MS_OK)
    st = count(db, out,
               "SELECT count(*) FROM temp.taken WHERE id IN (SELECT id FROM main.cases)", &rep,
               err);
  if (st == MS_OK) st = run(db, out, copy_sql, err);
  long has_shared = 0;
  if (st == MS_OK)
    st = count(db, out, "SELECT count(*) FROM src.sqlite_master WHERE name = 'shared'",
               &has_shared, err);
  if (st == MS_OK && has_shared) st = run(db, out, copy_shared_sql, err);
  if (st == MS_OK && (st = run(db, out, "COMMIT", err)) == MS_OK) {
    m->duplicates += dup, m->disagreeing += dis, m->replaced += rep;
    return MS_OK;
  }
  sqlite3_exec(db, "ROLLBACK", NULL, NULL, NULL);
  return st;
}

static ms_status attach(sqlite3 *db, const char *out, const char *in, ms_error *err) {
  sqlite3_stmt *q = NULL;
  if (sqlite3_prepare_v2(db, "ATTACH DATABASE ?1 AS src", -1, &q, NULL) != SQLITE_OK)
    return sql_error(db, out, "attach", err);
  sqlite3_bind_text(q, 1, in, -1, SQLITE_TRANSIENT);
  int rc = sqlite3_step(q);
  sqlite3_finalize(q);
  if (rc != SQLITE_DONE) return ms_error_set(err, MS_ERR_IO, "%s: %s", in, sqlite3_errmsg(db));
  return MS_OK;
}

static ms_status final_counts(sqlite3 *db, const char *out, ms_eval_merge_stats *m,
                              ms_error *err) {
  ms_status st =
      run(db, out, "UPDATE cases SET status = 'pending' WHERE status = 'running'", err);
  if (st == MS_OK) st = count(db, out, "SELECT count(*) FROM cases", &m->n_cases, err);
  for (int k = 0; st == MS_OK && k < MS_EVAL_CASE_STATUS_COUNT; k++) {
    char sql[128];
    snprintf(sql, sizeof sql, "SELECT count(*) FROM cases WHERE status = '%s'",
             ms_eval_case_status_name((ms_eval_case_status)k));
    st = count(db, out, sql, &m->n[k], err);
  }
  return st;
}

static void remove_store(const char *path) {
  const char *sfx[] = {"-wal", "-shm", "", ".lock"};
  char p[1100];
  for (int i = 0; i < 4; i++) {
    snprintf(p, sizeof p, "%s%s", path, sfx[i]);
    unlink(p);
  }
}

ms_status ms_eval_store_merge(const char *out, const char *const *inputs, int n,
                              ms_eval_merge_stats *stats, ms_error *err) {
  ms_eval_merge_stats m;
  memset(&m, 0, sizeof m);
  if (stats) *stats = m;
  if (!out || !inputs || n < 1 || n > MS_EVAL_MAX_MERGE_INPUTS)
    return ms_error_set(err, MS_ERR_ARG, "merge: 1 to %d input stores and an output",
                        MS_EVAL_MAX_MERGE_INPUTS);
  struct stat sb;
  if (stat(out, &sb) == 0)
    return ms_error_set(err, MS_ERR_STATE,
                        "%s exists: the merge writes a new store (remove it, or name "
                        "another)",
                        out);
  /* every input is a store of the same plan before anything is written */
  plan_id first, id;
  for (int i = 0; i < n; i++) {
    ms_status st = read_plan_id(inputs[i], i ? &id : &first, err);
    if (st != MS_OK) return st;
    if (i && (strcmp(id.name, first.name) || strcmp(id.hash, first.hash)))
      return ms_error_set(err, MS_ERR_STATE,
                          "%s holds plan '%s' (hash %s), %s plan '%s' (hash %s): stores of "
                          "different plans are not merged",
                          inputs[i], id.name, id.hash, inputs[0], first.name, first.hash);
  }
  ms_eval_store *s = NULL;
  ms_status st = ms_eval_store_open(out, MS_EVAL_STORE_RUNNER, &s, err);
  if (st != MS_OK) return st;
  sqlite3 *db = eval_store_db(s);
  st = run(db, out, "CREATE TEMP TABLE taken(id TEXT PRIMARY KEY)", err);
  for (int i = 0; st == MS_OK && i < n; i++) {
    if ((st = attach(db, out, inputs[i], err)) != MS_OK) break;
    st = merge_one(db, out, i == 0, &m, err);
    if (sqlite3_exec(db, "DETACH DATABASE src", NULL, NULL, NULL) != SQLITE_OK && st == MS_OK)
      st = sql_error(db, out, "detach", err);
  }
  if (st == MS_OK) st = final_counts(db, out, &m, err);
  ms_eval_store_close(s);
  if (st != MS_OK) {
    remove_store(out);
    return st;
  }
  snprintf(m.plan, sizeof m.plan, "%s", first.name);
  m.n_cases_plan = first.n_cases;
  if (stats) *stats = m;
  return MS_OK;
}
