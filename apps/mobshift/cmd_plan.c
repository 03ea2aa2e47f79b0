/* mobshift plan: run a test plan on a pool of worker processes into a results store;
 * mobshift plan status: summarise a store; mobshift export: a recorded case's series.
 *
 * The pool: the parent reads the plan and every file it names (ms_eval_runner), opens
 * the store as its only writer, groups the cases to run (ms_eval_share_groups: those
 * of one design, variant and seed whose scenarios start alike share a prefix), then
 * forks N workers. Each worker reads a group (a count and case indices) from its
 * command pipe, runs it (ms_eval_case_run for one case, ms_eval_group_run for several:
 * the prefix once, branches from a snapshot) and writes one result per case back on
 * its result pipe; the parent stores each in one transaction (a group's cases also in
 * the table shared) and hands the worker the next group when its last result is in. A worker that dies (a plug-in's segfault: its crash handler first sends
 * the reason) or passes the case's wall-clock limit (SIGKILL) fails that case alone,
 * with the reason stored (a group's cases not yet received with it; a group's limit is
 * the sum of its cases'), and is replaced by a fresh fork. Workers die with the parent
 * (PR_SET_PDEATHSIG), so kill -9 of the runner leaves no orphan; the store keeps every
 * case finished before it, and the next run puts the ones in flight back to pending. */
#include <errno.h>
#include <math.h>
#include <poll.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/prctl.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <mobshift/dp.h>
#include <mobshift/eval.h>
#include <mobshift/eval_dist.h>

#include "commands.h"
#include "plan_msg.h"

#define PLAN_MAX_WORKERS 256

/* ------------------------------------------------------------- options -- */

typedef struct plan_opts {
  const char *plan, *db, *case_id;
  long workers;
  double wall_limit; /* [s]; < 0: the plan's */
  int quiet, retry_failed;
  int shard, n_shards; /* --shard I/N; 0/1 the whole plan */
} plan_opts;

static void plan_usage(FILE *out) {
  fprintf(out,
          "usage: mobshift plan run PLAN.yaml --db RESULTS.db [-j N] [--wall-limit T]\n"
          "                         [--shard I/N] [--retry-failed] [--quiet]\n"
          "       mobshift plan run PLAN.yaml --case ID [--db RESULTS.db]\n"
          "       mobshift plan status RESULTS.db [--cases] [--case ID]\n"
          "       mobshift plan list PLAN.yaml\n"
          "       mobshift plan merge A.db B.db ... -o ALL.db\n"
          "       mpirun -n K mobshift plan run PLAN.yaml --db RESULTS.db (built with MPI)\n"
          "\n"
          "Runs a test plan (a `kind: plan` file: designs x scenarios x environments x\n"
          "replications, docs/eval.md) on N worker processes into an SQLite store. Every\n"
          "finished case is committed at once: run again and the cases done are skipped\n"
          "(kill -9 loses nothing finished). A case that crashes, diverges or passes its\n"
          "wall-clock limit fails alone with its reason stored; the plan goes on. One runner\n"
          "per store: a second is refused.\n"
          "\n"
          "options:\n"
          "  --db FILE        the results store (created if missing)\n"
          "  -j, --jobs N     worker processes (default 1, at most %d)\n"
          "  --wall-limit T   wall-clock limit of one case: seconds or 90s, 10min, 1h\n"
          "                   (default: the plan's wall_limit; 0: none); a case past it is\n"
          "                   killed and fails\n"
          "  --shard I/N      only shard I of N (0 <= I < N): the cases whose rank in id\n"
          "                   order is I mod N, into a store of that shard alone (a job\n"
          "                   array); plan merge joins the shards' stores\n"
          "  --retry-failed   run the failed cases again too\n"
          "  --case ID        run this case alone in this process and print its metrics\n"
          "                   (name,unit,value; the same bits as in the plan's run); with\n"
          "                   --db also store it\n"
          "  --quiet          no progress line (else one every few seconds and a last one\n"
          "                   when the run ends)\n"
          "  -o, --output F   plan merge: the new store\n"
          "  -h, --help       this help\n"
          "Every option also as --opt=value.\n"
          "plan status prints the counts per status, the criteria met, the time spent;\n"
          "--cases one line per case (id, status, runs, wall time, names, reason); --case ID\n"
          "its stored metrics in the format of run --case. plan list prints each case's id,\n"
          "seed and parameters (JSON). plan merge writes a new store with every case of\n"
          "stores of one plan (a case in several: done over failed over pending, then the\n"
          "first store named). Under mpirun (K >= 2 ranks) rank 0 stores and hands out\n"
          "the cases, ranks 1..K-1 run them (-j and the wall-clock limit do not apply).\n"
          "exit status: 0 every case done; 1 a bad file or a case failed; 2 usage;\n"
          "128+N stopped by signal N (run again to resume).\n",
          PLAN_MAX_WORKERS);
#ifdef MS_WITH_MPI
  fputs("this mobshift is built with MPI (mpirun -n K: K - 1 worker ranks)\n", out);
#endif
}

enum { PR_DB, PR_CASE, PR_SHARD, PR_JOBS, PR_WALL_LIMIT, PR_RETRY_FAILED, PR_QUIET };

static const ms_cli_opt plan_run_opts[] = {{"--db", NULL, 1, PR_DB},
                                           {"--case", NULL, 1, PR_CASE},
                                           {"--shard", NULL, 1, PR_SHARD},
                                           {"-j", "--jobs", 1, PR_JOBS},
                                           {"--wall-limit", NULL, 1, PR_WALL_LIMIT},
                                           {"--retry-failed", NULL, 0, PR_RETRY_FAILED},
                                           {"--quiet", NULL, 0, PR_QUIET},
                                           {NULL, NULL, 0, 0}};

/* A results store given to opt: an SQLite file, never standard output; 0 with a message. */
static int store_path_ok(const char *cmd, const char *opt, const char *v) {
  if (strcmp(v, "-") && v[0]) return 1;
  ms_cli_usage_error(cmd, "%s names a results store (an SQLite file), not '%s'", opt, v);
  return 0;
}

/* One option of plan run into o; 0 after a message (a usage error). */
static int plan_run_option(plan_opts *o, int id, const char *opt, const char *v) {
  ms_error err;
  switch (id) {
    case PR_DB:
      o->db = v;
      return store_path_ok("plan", opt, v);
    case PR_CASE:
      o->case_id = v;
      return 1;
    case PR_SHARD:
      if (ms_eval_shard_parse(v, &o->shard, &o->n_shards, &err) == MS_OK) return 1;
      return fprintf(stderr, "mobshift plan: %s\n", err.message), 0;
    case PR_JOBS:
      return ms_cli_parse_long("plan", opt, v, 1, PLAN_MAX_WORKERS, &o->workers);
    case PR_WALL_LIMIT:
      return ms_cli_parse_duration("plan", opt, v, 0, &o->wall_limit);
    case PR_RETRY_FAILED:
      o->retry_failed = 1;
      return 1;
    case PR_QUIET:
      o->quiet = 1;
      return 1;
  }
  return 0;
}

static int parse_run(int argc, char **argv, plan_opts *o) {
  memset(o, 0, sizeof *o);
  o->workers = 1, o->wall_limit = -1, o->n_shards = 1;
  ms_cli_args a;
  ms_cli_args_init(&a, "plan", argc - 1, argv + 1, plan_run_opts); /* argv[1] is "run" */
  for (int id; (id = ms_cli_args_next(&a)) != MS_CLI_ARG_END;) {
    if (id == MS_CLI_ARG_HELP) return plan_usage(stdout), 0;
    if (id == MS_CLI_ARG_ERROR) return 2;
    if (id == MS_CLI_ARG_POSITIONAL) {
      if (o->plan) return ms_cli_usage_error("plan", "one plan file only ('%s')", a.value);
      o->plan = a.value;
    } else if (!plan_run_option(o, id, a.opt, a.value)) {
      return 2;
    }
  }
  if (!o->plan || (!o->db && !o->case_id)) {
    plan_usage(stderr);
    return 2;
  }
  if (o->case_id && o->n_shards > 1)
    return fprintf(stderr, "mobshift plan: --shard and --case exclude each other\n"), 2;
  return -1;
}

/* ---------------------------------------------------------------- time -- */

static double now_mono(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static double now_cpu(void) {
  struct timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* --------------------------------------------------------------- pipes -- */

static int write_full(int fd, const void *buf, size_t n) {
  const char *p = buf;
  while (n > 0) {
    ssize_t w = write(fd, p, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return 0;
    p += w, n -= (size_t)w;
  }
  return 1;
}

/* 1 read, 0 end of file before n bytes, -1 error. */
static int read_full(int fd, void *buf, size_t n) {
  char *p = buf;
  while (n > 0) {
    ssize_t r = read(fd, p, n);
    if (r < 0 && errno == EINTR) continue;
    if (r < 0) return -1;
    if (r == 0) return 0;
    p += r, n -= (size_t)r;
  }
  return 1;
}

/* -------------------------------------------------------------- worker -- */

static int worker_result_fd = -1;
static int worker_case = -1;

/* A crash inside a case: the reason to the parent (async-signal-safe calls only), then
 * death by the signal, which the parent sees. */
static void worker_on_crash(int sig) {
  msg_head h;
  memset(&h, 0, sizeof h);
  h.magic = MSG_MAGIC, h.kind = 2, h.case_index = worker_case;
  const char *what = sig == SIGSEGV   ? "segmentation fault"
                     : sig == SIGFPE  ? "arithmetic exception"
                     : sig == SIGBUS  ? "bus error"
                     : sig == SIGABRT ? "abort"
                                      : "illegal instruction";
  const char *p = ms_dp_plugin_running();
  size_t n = 0;
  const char *parts[3] = {what, p ? " inside controller plug-in " : "", p ? p : ""};
  for (int i = 0; i < 3; i++)
    for (const char *s = parts[i]; *s && n + 1 < sizeof h.reason; s++) h.reason[n++] = *s;
  if (worker_result_fd >= 0) write_full(worker_result_fd, &h, sizeof h);
  signal(sig, SIG_DFL);
  raise(sig);
}

static int stop_never(void *user) {
  (void)user;
  return 0;
}

void plan_case_message(ms_eval_runner *runner, const ms_eval_plan *plan, int idx,
                       ms_eval_result *res, msg_head *h) {
  memset(h, 0, sizeof *h);
  h->magic = MSG_MAGIC, h->kind = 1, h->case_index = idx;
  double w0 = now_mono(), c0 = now_cpu();
  ms_error err;
  ms_error_clear(&err);
  h->status = ms_eval_case_run(runner, ms_eval_plan_case(plan, idx), res, &err);
  h->wall = now_mono() - w0, h->cpu = now_cpu() - c0;
  if (h->status != MS_OK) {
    snprintf(h->reason, sizeof h->reason, "%.511s", err.message);
    res->n_metrics = 0, res->n_samples = 0;
  }
  h->sim_time = res->sim_time, h->steps = res->steps;
  h->n_metrics = res->n_metrics, h->n_samples = res->n_samples;
}

static int send_result(int fd, const msg_head *h, const ms_eval_result *res) {
  return write_full(fd, h, sizeof *h) &&
         write_full(fd, res->metrics, sizeof res->metrics[0] * (size_t)res->n_metrics) &&
         (!res->n_samples ||
          write_full(fd, res->samples, sizeof res->samples[0] * (size_t)res->n_samples));
}

/* A group of cases sharing a prefix (ms_eval_group_run): one result message per case,
 * in the order given; each case's wall and CPU time is the group's over its cases. */
static int run_group(ms_eval_runner *runner, const ms_eval_plan *plan, const int32_t *idx,
                     int n, int fd) {
  const ms_eval_case *cs[MS_EVAL_MAX_GROUP];
  static ms_eval_result outs[MS_EVAL_MAX_GROUP];
  static int inited;
  ms_status st[MS_EVAL_MAX_GROUP];
  ms_error errs[MS_EVAL_MAX_GROUP], err;
  if (!inited)
    for (int i = 0; i < MS_EVAL_MAX_GROUP; i++) ms_eval_result_init(&outs[i]);
  inited = 1;
  for (int i = 0; i < n; i++) cs[i] = ms_eval_plan_case(plan, idx[i]), ms_error_clear(&errs[i]);
  double w0 = now_mono(), c0 = now_cpu();
  ms_error_clear(&err);
  ms_eval_group_run(runner, cs, n, outs, st, errs, &err);
  double wall = (now_mono() - w0) / n, cpu = (now_cpu() - c0) / n;
  int ok = 1;
  for (int i = 0; i < n && ok; i++) {
    msg_head h;
    ms_eval_result *res = &outs[i];
    memset(&h, 0, sizeof h);
    h.magic = MSG_MAGIC, h.kind = 1, h.case_index = idx[i];
    h.status = st[i], h.wall = wall, h.cpu = cpu;
    if (st[i] != MS_OK) {
      snprintf(h.reason, sizeof h.reason, "%.511s", errs[i].message);
      res->n_metrics = 0, res->n_samples = 0;
    }
    h.sim_time = res->sim_time, h.steps = res->steps;
    h.n_metrics = res->n_metrics, h.n_samples = res->n_samples;
    ok = send_result(fd, &h, res);
  }
  return ok;
}

/* The worker's loop: never returns. */
static void worker_main(ms_eval_runner *runner, const ms_eval_plan *plan, int cmd_fd,
                        int res_fd) {
  worker_result_fd = res_fd;
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = SIG_IGN; /* the parent decides: it stops and kills the workers */
  sigaction(SIGINT, &sa, NULL);
  sigaction(SIGTERM, &sa, NULL);
  sigaction(SIGHUP, &sa, NULL);
  sa.sa_handler = worker_on_crash;
  sigaction(SIGSEGV, &sa, NULL);
  sigaction(SIGFPE, &sa, NULL);
  sigaction(SIGBUS, &sa, NULL);
  sigaction(SIGILL, &sa, NULL);
  sigaction(SIGABRT, &sa, NULL);
  ms_eval_runner_set_stop(runner, stop_never, NULL);
  ms_eval_result *res = malloc(sizeof *res);
  if (!res) _exit(3);
  ms_eval_result_init(res);
  for (;;) {
    int32_t n, idx[MS_EVAL_MAX_GROUP];
    if (read_full(cmd_fd, &n, sizeof n) != 1 || n < 1 || n > MS_EVAL_MAX_GROUP) _exit(0);
    if (read_full(cmd_fd, idx, sizeof idx[0] * (size_t)n) != 1) _exit(0);
    for (int i = 0; i < n; i++)
      if (!ms_eval_plan_case(plan, idx[i])) _exit(4);
    worker_case = idx[0];
    if (n == 1) {
      msg_head h;
      plan_case_message(runner, plan, idx[0], res, &h);
      if (!send_result(res_fd, &h, res)) _exit(5);
    } else if (!run_group(runner, plan, idx, n, res_fd)) {
      _exit(5);
    }
    worker_case = -1;
  }
}

/* -------------------------------------------------------------- parent -- */

typedef struct worker {
  pid_t pid; /* 0: none */
  int cmd_fd, res_fd;
  int busy;        /* the case index it runs (of its group: the next result's), -1 idle */
  int group[MS_EVAL_MAX_GROUP], n_group, n_recv; /* the group it runs, results received */
  double started;  /* [s], monotonic */
  char crash[512]; /* the crash notice it sent, if any */
} worker;

struct pool {
  const ms_eval_plan *plan;
  ms_eval_runner *runner;
  ms_eval_store *store;
  worker w[PLAN_MAX_WORKERS];
  int n;
  double limit; /* [s]; 0 none */
  int *todo;
  int n_todo, next;
  int *gstart;   /* the fork pool's groups: todo[gstart[g] .. gstart[g + 1]) */
  int n_groups, gnext;
  long shared;   /* cases run in a group of several */
  long done, failed, total_to_run;
  double t0, last_progress;
  int quiet, tty;
  ms_eval_result res; /* a received result */
};

static void close_fd(int *fd) {
  if (*fd >= 0) close(*fd);
  *fd = -1;
}

/* Forks worker k; 0 with a message. */
static int spawn(pool *p, int k) {
  int cmd[2], res[2];
  if (pipe(cmd) != 0) return fprintf(stderr, "mobshift plan: pipe: %s\n", strerror(errno)), 0;
  if (pipe(res) != 0) {
    close(cmd[0]), close(cmd[1]);
    return fprintf(stderr, "mobshift plan: pipe: %s\n", strerror(errno)), 0;
  }
  pid_t parent = getpid();
  fflush(NULL);
  pid_t pid = fork();
  if (pid < 0) {
    close(cmd[0]), close(cmd[1]), close(res[0]), close(res[1]);
    return fprintf(stderr, "mobshift plan: fork: %s\n", strerror(errno)), 0;
  }
  if (pid == 0) {
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != parent) _exit(0); /* the parent died before the line above */
    for (int i = 0; i < p->n;
         i++) /* the other workers' pipes: their EOFs must not wait on us */
      if (i != k && p->w[i].pid > 0) close(p->w[i].cmd_fd), close(p->w[i].res_fd);
    close(cmd[1]), close(res[0]);
    worker_main(p->runner, p->plan, cmd[0], res[1]);
  }
  close(cmd[0]), close(res[1]);
  worker *w = &p->w[k];
  memset(w, 0, sizeof *w);
  w->pid = pid, w->cmd_fd = cmd[1], w->res_fd = res[0], w->busy = -1;
  return 1;
}

/* Reaps worker k (killed first when kill_it) and says how it ended. */
static void reap(pool *p, int k, int kill_it, char *how, size_t size) {
  worker *w = &p->w[k];
  if (kill_it) kill(w->pid, SIGKILL);
  int ws = 0;
  while (waitpid(w->pid, &ws, 0) < 0 && errno == EINTR) {
  }
  if (how) {
    if (WIFSIGNALED(ws))
      snprintf(how, size, "the worker died of signal %d (%s)", WTERMSIG(ws),
               strsignal(WTERMSIG(ws)));
    else
      snprintf(how, size, "the worker exited with status %d", WEXITSTATUS(ws));
  }
  close_fd(&w->cmd_fd);
  close_fd(&w->res_fd);
  w->pid = 0;
}

static void progress(pool *p, int final) {
  if (p->quiet) return;
  double t = now_mono();
  if (!final && t - p->last_progress < (p->tty ? 0.2 : 5.0)) return;
  p->last_progress = t;
  double el = t - p->t0, rate = el > 0 ? (double)(p->done + p->failed) / el : 0;
  long left = p->total_to_run - p->done - p->failed;
  char eta[32];
  if (rate > 0)
    snprintf(eta, sizeof eta, "%.0f s", (double)left / rate);
  else
    snprintf(eta, sizeof eta, "?");
  fprintf(stderr, "%splan: %ld/%ld done, %ld failed, %.3g cases/s, ETA %s%s",
          p->tty ? "\r" : "", p->done, p->total_to_run, p->failed, rate, eta,
          p->tty && !final ? "   " : "\n");
  fflush(stderr);
}

/* Stores case idx's outcome; 0 on a store error (said). */
static int store_outcome(pool *p, int idx, const ms_eval_outcome *o, const ms_eval_result *r) {
  ms_error err;
  const ms_eval_case *c = ms_eval_plan_case(p->plan, idx);
  if (ms_eval_store_finish(p->store, c->id, o, r, &err) != MS_OK) {
    fprintf(stderr, "%smobshift plan: %s\n", p->tty ? "\n" : "", err.message);
    return 0;
  }
  if (o->status == MS_EVAL_DONE)
    p->done++;
  else
    p->failed++;
  progress(p, 0);
  return 1;
}

static int fail_case(pool *p, int idx, const char *reason, double wall) {
  ms_eval_outcome o;
  memset(&o, 0, sizeof o);
  o.status = MS_EVAL_FAILED, o.wall = wall, o.cpu = NAN;
  snprintf(o.reason, sizeof o.reason, "%.511s", reason);
  return store_outcome(p, idx, &o, NULL);
}

int plan_pool_next(pool *p, int w) {
  if (p->next >= p->n_todo) return -1;
  int idx = p->todo[p->next++];
  ms_error err;
  if (ms_eval_store_mark_running(p->store, ms_eval_plan_case(p->plan, idx)->id, w, &err) !=
      MS_OK) {
    fprintf(stderr, "mobshift plan: %s\n", err.message);
    return -2;
  }
  return idx;
}

int plan_pool_store(pool *p, int idx, const msg_head *h, ms_eval_result *res) {
  res->sim_time = h->sim_time, res->steps = (long)h->steps;
  ms_eval_outcome o;
  memset(&o, 0, sizeof o);
  o.status = h->status == MS_OK ? MS_EVAL_DONE : MS_EVAL_FAILED;
  o.wall = h->wall, o.cpu = h->cpu;
  snprintf(o.reason, sizeof o.reason, "%.*s", (int)sizeof h->reason - 1, h->reason);
  return store_outcome(p, idx, &o, h->status == MS_OK ? res : NULL);
}

ms_eval_result *plan_pool_result(pool *p) { return &p->res; }

/* The fork pool's groups of the cases to run (ms_eval_share_groups: the cases of one
 * design, variant and seed whose scenarios start alike share their prefix), in the
 * order of their first case; todo reordered group by group. 0 with a message. */
static int pool_groups(pool *p) {
  int n = p->n_todo;
  const ms_eval_case **cs = malloc(sizeof *cs * (size_t)(n ? n : 1));
  int *group = malloc(sizeof *group * (size_t)(n ? n : 1));
  int *order = malloc(sizeof *order * (size_t)(n ? n : 1));
  p->gstart = malloc(sizeof *p->gstart * (size_t)(n + 1));
  ms_error err;
  int ng = 0, ok = cs && group && order && p->gstart;
  for (int i = 0; ok && i < n; i++) cs[i] = ms_eval_plan_case(p->plan, p->todo[i]);
  if (ok && n > 0 && ms_eval_share_groups(p->runner, cs, n, group, &ng, &err) != MS_OK) {
    fprintf(stderr, "mobshift plan: %s\n", err.message);
    ok = 0;
  } else if (!ok) {
    fprintf(stderr, "mobshift plan: out of memory\n");
  }
  if (ok) { /* a counting sort by group keeps the id order within each */
    for (int g = 0; g <= ng; g++) p->gstart[g] = 0;
    for (int i = 0; i < n; i++) p->gstart[group[i] + 1]++;
    for (int g = 0; g < ng; g++) p->gstart[g + 1] += p->gstart[g];
    int *at = calloc((size_t)(ng ? ng : 1), sizeof *at);
    if (!at) ok = 0;
    for (int i = 0; ok && i < n; i++) order[p->gstart[group[i]] + at[group[i]]++] = p->todo[i];
    free(at);
    if (ok) memcpy(p->todo, order, sizeof *order * (size_t)n);
    p->n_groups = ng, p->gnext = 0;
  }
  free(cs), free(group), free(order);
  return ok;
}

/* Hands worker k the next group of cases (marked running); 1 if it got one, -1 on a
 * store error. */
static int dispatch(pool *p, int k) {
  worker *w = &p->w[k];
  if (p->gnext >= p->n_groups) return 0;
  int g = p->gnext++, n = p->gstart[g + 1] - p->gstart[g];
  int32_t msg[1 + MS_EVAL_MAX_GROUP];
  msg[0] = n;
  ms_error err;
  for (int i = 0; i < n; i++) {
    int idx = w->group[i] = msg[1 + i] = p->todo[p->gstart[g] + i];
    if (ms_eval_store_mark_running(p->store, ms_eval_plan_case(p->plan, idx)->id, k + 1, &err) !=
        MS_OK)
      return fprintf(stderr, "mobshift plan: %s\n", err.message), -1;
  }
  w->n_group = n, w->n_recv = 0;
  w->busy = w->group[0], w->started = now_mono(), w->crash[0] = '\0';
  /* a worker gone already: its death is read on its result pipe */
  (void)write_full(w->cmd_fd, msg, sizeof msg[0] * (size_t)(1 + n));
  return 1;
}

/* The table `shared` for a case of a group of several (ms_eval_group_prefix). */
static int store_shared(pool *p, const worker *w, int idx) {
  if (w->n_group < 2) return 1;
  const ms_eval_case *cs[MS_EVAL_MAX_GROUP];
  const char *gid = NULL;
  int self = 0;
  for (int i = 0; i < w->n_group; i++) {
    cs[i] = ms_eval_plan_case(p->plan, w->group[i]);
    if (!gid || strcmp(cs[i]->id, gid) < 0) gid = cs[i]->id;
    if (w->group[i] == idx) self = i;
  }
  ms_error err;
  double prefix = ms_eval_group_prefix(p->runner, cs, w->n_group, self);
  if (ms_eval_store_put_shared(p->store, cs[self]->id, gid, prefix, w->n_group, &err) != MS_OK)
    return fprintf(stderr, "mobshift plan: %s\n", err.message), 0;
  p->shared++;
  return 1;
}

/* Reads one message of worker k. 1 a result stored, 0 the worker died (its case failed,
 * the worker reaped), -1 a store error. */
static int receive(pool *p, int k) {
  worker *w = &p->w[k];
  msg_head h;
  for (;;) {
    int r = read_full(w->res_fd, &h, sizeof h);
    if (r == 1 && h.magic == MSG_MAGIC && h.kind == 2) { /* a crash notice, then death */
      snprintf(w->crash, sizeof w->crash, "%s", h.reason);
      continue;
    }
    if (r == 1 && h.magic == MSG_MAGIC && h.kind == 1 && h.case_index == w->busy &&
        h.n_metrics >= 0 && h.n_metrics <= MS_EVAL_MAX_METRICS && h.n_samples >= 0) {
      ms_eval_result *res = &p->res;
      res->n_metrics = h.n_metrics, res->n_samples = 0;
      int ok =
          read_full(w->res_fd, res->metrics, sizeof res->metrics[0] * (size_t)h.n_metrics) == 1;
      if (ok && h.n_samples > res->cap_samples) {
        ms_eval_sample *s = realloc(res->samples, sizeof *s * (size_t)h.n_samples);
        if (!s) return fprintf(stderr, "mobshift plan: out of memory\n"), -1;
        res->samples = s, res->cap_samples = (long)h.n_samples;
      }
      if (ok && h.n_samples > 0)
        ok = read_full(w->res_fd, res->samples, sizeof res->samples[0] * (size_t)h.n_samples) ==
             1;
      if (ok) {
        res->n_samples = (long)h.n_samples;
        int idx = w->busy;
        w->busy = ++w->n_recv < w->n_group ? w->group[w->n_recv] : -1;
        if (!store_shared(p, w, idx)) return -1;
        if (!plan_pool_store(p, idx, &h, res)) return -1;
        if (w->busy < 0) return 1;
        continue; /* the group's next result */
      }
    }
    break; /* end of file, or a message cut short: the worker died */
  }
  int idx = w->busy;
  double wall = now_mono() - w->started;
  char how[256], reason[800];
  reap(p, k, 1, how, sizeof how);
  if (idx < 0) return 0; /* died idle */
  if (w->crash[0])
    snprintf(reason, sizeof reason, "%s; %s", w->crash, how);
  else
    snprintf(reason, sizeof reason, "%s", how);
  /* the group's cases not received fail with it */
  for (int i = w->n_recv; i < w->n_group; i++)
    if (!fail_case(p, w->group[i], reason, wall)) return -1;
  w->busy = -1, w->n_group = 0;
  return 0;
}

/* The pool's loop until every case is finished or a signal or an error stops it.
 * Returns 0, 1 (an error) or 128 + N. */
static int pool_run(pool *p) {
  int nw = p->n;
  for (int k = 0; k < nw; k++) {
    if (!spawn(p, k)) return 1;
    if (dispatch(p, k) < 0) return 1;
  }
  for (;;) {
    if (ms_cli_signal()) return 128 + ms_cli_signal();
    struct pollfd fds[PLAN_MAX_WORKERS];
    int map[PLAN_MAX_WORKERS], nf = 0;
    double t = now_mono(), wait = 0.5;
    for (int k = 0; k < nw; k++) {
      worker *w = &p->w[k];
      if (w->pid <= 0 || w->busy < 0) continue;
      if (p->limit > 0) {
        double left = w->started + p->limit * w->n_group - t; /* a group: the sum */
        if (left <= 0) { /* past its limit: killed, the case (its group's rest) fails */
          char reason[160];
          reap(p, k, 1, NULL, 0);
          snprintf(reason, sizeof reason, "passed its wall-clock limit of %g s (killed)",
                   p->limit);
          for (int i = w->n_recv; i < w->n_group; i++)
            if (!fail_case(p, w->group[i], reason, t - w->started)) return 1;
          w->busy = -1, w->n_group = 0;
          continue;
        }
        if (left < wait) wait = left;
      }
      fds[nf].fd = w->res_fd, fds[nf].events = POLLIN, fds[nf].revents = 0;
      map[nf++] = k;
    }
    /* idle slots: a fresh worker where one died, the next case for each idle one */
    int busy = 0;
    for (int k = 0; k < nw; k++) {
      worker *w = &p->w[k];
      if (w->pid > 0 && w->busy >= 0) {
        busy++;
        continue;
      }
      if (p->gnext >= p->n_groups) continue;
      if (w->pid <= 0 && !spawn(p, k)) return 1;
      int d = dispatch(p, k);
      if (d < 0) return 1;
      if (d > 0) busy++;
    }
    if (busy == 0 && p->gnext >= p->n_groups) return 0;
    if (nf == 0) continue;
    int r = poll(fds, (nfds_t)nf, (int)ceil(wait * 1000));
    if (r < 0 && errno != EINTR)
      return fprintf(stderr, "mobshift plan: poll: %s\n", strerror(errno)), 1;
    for (int i = 0; r > 0 && i < nf; i++)
      if (fds[i].revents & (POLLIN | POLLHUP | POLLERR))
        if (receive(p, map[i]) < 0) return 1;
  }
}

static void pool_stop(pool *p) {
  for (int k = 0; k < p->n; k++)
    if (p->w[k].pid > 0) {
      int32_t quit = -1;
      if (p->w[k].busy >= 0) {
        reap(p, k, 1, NULL, 0); /* its case stays running: the next run puts it back */
      } else {
        write_full(p->w[k].cmd_fd, &quit, sizeof quit);
        reap(p, k, 0, NULL, 0);
      }
    }
}

/* ---------------------------------------------------------------- load -- */

static ms_eval_plan *load_plan(const char *path) {
  ms_eval_plan *plan = NULL;
  ms_diags diags;
  ms_error err;
  ms_diags_init(&diags, 0);
  if (ms_eval_plan_load(path, &plan, &diags, &err) != MS_OK) ms_cli_print_diags(&diags, &err);
  ms_diags_free(&diags);
  return plan;
}

/* Plan case indices sorted by id, to find a stored id's case quickly. */
typedef struct id_index {
  const ms_eval_plan *plan;
  int *order;
  int n;
  signed char *status; /* per plan case: the stored ms_eval_case_status */
} id_index;

static const ms_eval_plan *sort_plan;
static int by_id(const void *a, const void *b) {
  return strcmp(ms_eval_plan_case(sort_plan, *(const int *)a)->id,
                ms_eval_plan_case(sort_plan, *(const int *)b)->id);
}

static int take_status(const ms_eval_case_row *row, void *user) {
  id_index *x = user;
  int lo = 0, hi = x->n - 1;
  while (lo <= hi) {
    int mid = (lo + hi) / 2, c = strcmp(row->id, ms_eval_plan_case(x->plan, x->order[mid])->id);
    if (!c) {
      x->status[x->order[mid]] = (signed char)row->status;
      return 0;
    }
    if (c < 0)
      hi = mid - 1;
    else
      lo = mid + 1;
  }
  return 0; /* a case of an earlier version of the plan: left alone */
}

static int print_metric(const ms_eval_metric *m, void *user) {
  (void)user;
  printf("%s,%s,%.17g\n", m->name, m->unit, m->value);
  return 0;
}

static int metric_by_name(const void *a, const void *b) {
  return strcmp(((const ms_eval_metric *)a)->name, ((const ms_eval_metric *)b)->name);
}

/* plan run --case ID: one case in this process; its metrics in name order, as the store
 * gives them (plan status --case), so the two outputs compare byte for byte. */
static int run_one(const plan_opts *o, const ms_eval_plan *plan, ms_eval_runner *runner) {
  int idx = ms_eval_plan_find(plan, o->case_id);
  if (idx < 0) {
    fprintf(stderr, "mobshift plan: %s has no case %s (mobshift plan list %s shows them)\n",
            o->plan, o->case_id, o->plan);
    return 1;
  }
  ms_eval_store *store = NULL;
  ms_error err;
  if (o->db && (ms_eval_store_open(o->db, MS_EVAL_STORE_RUNNER, &store, &err) != MS_OK ||
                ms_eval_store_put_plan(store, plan, &err) != MS_OK ||
                ms_eval_store_mark_running(store, o->case_id, 0, &err) != MS_OK)) {
    fprintf(stderr, "mobshift plan: %s\n", err.message);
    ms_eval_store_close(store);
    return 1;
  }
  ms_eval_result *res = malloc(sizeof *res);
  if (!res) return fprintf(stderr, "mobshift plan: out of memory\n"), 1;
  ms_eval_result_init(res);
  double w0 = now_mono(), c0 = now_cpu();
  ms_status st = ms_eval_case_run(runner, ms_eval_plan_case(plan, idx), res, &err);
  ms_eval_outcome out;
  memset(&out, 0, sizeof out);
  out.status = st == MS_OK ? MS_EVAL_DONE : MS_EVAL_FAILED;
  out.wall = now_mono() - w0, out.cpu = now_cpu() - c0;
  if (st != MS_OK) snprintf(out.reason, sizeof out.reason, "%.511s", err.message);
  int rc = 0;
  if (store &&
      ms_eval_store_finish(store, o->case_id, &out, st == MS_OK ? res : NULL, &err) != MS_OK) {
    fprintf(stderr, "mobshift plan: %s\n", err.message);
    rc = 1;
  }
  if (st != MS_OK) {
    fprintf(stderr, "mobshift plan: case %s failed: %s\n", o->case_id, out.reason);
    rc = 1;
  } else {
    qsort(res->metrics, (size_t)res->n_metrics, sizeof res->metrics[0], metric_by_name);
    for (int i = 0; i < res->n_metrics; i++) print_metric(&res->metrics[i], NULL);
  }
  ms_eval_result_free(res);
  free(res);
  ms_eval_store_close(store);
  return rc;
}

/* Under mpirun: this process's rank (-1: no MPI) and the job's size. */
static int mpi_rank = -1, mpi_size = 1;

static int run_plan(const plan_opts *o) {
  ms_cli_signals_install("plan", ms_dp_plugin_running);
  ms_eval_plan *plan = load_plan(o->plan);
  if (!plan) return 1;
  ms_eval_runner *runner = NULL;
  ms_error err;
  int rc = 1;
  pool *p = NULL;
  id_index x = {plan, NULL, 0, NULL};
  if (ms_eval_runner_create(plan, &runner, &err) != MS_OK) {
    fprintf(stderr, "mobshift plan: %s\n", err.message);
    goto done;
  }
  if (o->case_id) {
    rc = run_one(o, plan, runner);
    goto done;
  }
#ifdef MS_WITH_MPI
  if (mpi_rank > 0) { /* a worker rank: no store, cases from rank 0 */
    rc = plan_mpi_worker(runner, plan);
    goto done;
  }
#endif
  p = calloc(1, sizeof *p);
  int n = ms_eval_plan_case_count(plan);
  x.n = n;
  x.order = malloc(sizeof *x.order * (size_t)(n ? n : 1));
  x.status = malloc((size_t)(n ? n : 1));
  char *in_shard = calloc((size_t)(n ? n : 1), 1);
  int *shard_idx = malloc(sizeof *shard_idx * (size_t)(n ? n : 1));
  int n_shard =
      in_shard && shard_idx ? ms_eval_shard_cases(plan, o->shard, o->n_shards, shard_idx) : -1;
  for (int i = 0; i < n_shard; i++) in_shard[shard_idx[i]] = 1;
  free(shard_idx);
  if (!p || !x.order || !x.status || n_shard < 0) {
    free(in_shard);
    fprintf(stderr, "mobshift plan: out of memory\n");
    goto done;
  }
  if (ms_eval_store_open(o->db, MS_EVAL_STORE_RUNNER, &p->store, &err) != MS_OK ||
      ms_eval_store_put_plan_shard(p->store, plan, o->shard, o->n_shards, &err) != MS_OK) {
    fprintf(stderr, "mobshift plan: %s\n", err.message);
    free(in_shard);
    goto done;
  }
  for (int i = 0; i < n; i++) x.order[i] = i, x.status[i] = MS_EVAL_PENDING;
  sort_plan = plan;
  qsort(x.order, (size_t)n, sizeof *x.order, by_id);
  p->todo = malloc(sizeof *p->todo * (size_t)(n ? n : 1));
  if (ms_eval_store_cases(p->store, take_status, &x, &err) != MS_OK || !p->todo) {
    fprintf(stderr, "mobshift plan: %s\n", p->todo ? err.message : "out of memory");
    free(in_shard);
    goto done;
  }
  long skipped = 0;
  for (int i = 0; i < n; i++) {
    if (!in_shard[i]) continue; /* another shard's */
    if (x.status[i] == MS_EVAL_PENDING || (o->retry_failed && x.status[i] == MS_EVAL_FAILED))
      p->todo[p->n_todo++] = i;
    else
      skipped++;
  }
  const ms_eval_plan_def *d = ms_eval_plan_def_of(plan);
  p->plan = plan, p->runner = runner;
  p->limit = o->wall_limit >= 0 ? o->wall_limit : d->wall_limit;
  free(in_shard);
  p->n = (int)(o->workers < p->n_todo ? o->workers : p->n_todo);
  if (mpi_rank == 0) p->n = 0; /* no forks: the ranks are the workers */
  p->total_to_run = p->n_todo;
  if (!pool_groups(p)) goto done;
  if (p->n > p->n_groups && mpi_rank != 0) p->n = p->n_groups;
  p->quiet = o->quiet, p->tty = isatty(STDERR_FILENO);
  ms_eval_result_init(&p->res);
  char shard[48] = "";
  if (o->n_shards > 1) snprintf(shard, sizeof shard, " (shard %d/%d)", o->shard, o->n_shards);
  if (!o->quiet && mpi_rank == 0)
    fprintf(stderr, "plan %s%s: %d cases, %ld finished before, %d to run on %d MPI rank%s\n",
            d->name, shard, n_shard, skipped, p->n_todo, mpi_size - 1,
            mpi_size == 2 ? "" : "s");
  else if (!o->quiet)
    fprintf(stderr, "plan %s%s: %d cases, %ld finished before, %d to run on %d worker%s\n",
            d->name, shard, n_shard, skipped, p->n_todo, p->n, p->n == 1 ? "" : "s");
  p->t0 = p->last_progress = now_mono();
#ifdef MS_WITH_MPI
  if (mpi_rank == 0)
    rc = plan_mpi_schedule(p);
  else
#endif
    rc = p->n_todo > 0 ? pool_run(p) : 0;
  pool_stop(p);
  if (p->n_todo > 0) progress(p, 1);
  if (rc > 128) {
    fprintf(stderr,
            "mobshift plan: stopped by signal %d: %ld cases finished in this run; run "
            "again to resume\n",
            rc - 128, p->done + p->failed);
  } else if (rc == 0) {
    ms_eval_store_counts c;
    if (ms_eval_store_counts_get(p->store, &c, &err) != MS_OK) {
      fprintf(stderr, "mobshift plan: %s\n", err.message);
      rc = 1;
    } else {
      double el = now_mono() - p->t0;
      if (!o->quiet)
        fprintf(stderr,
                "plan %s: %ld done, %ld failed of %ld in %s (this run: %ld cases in %.2f s)\n",
                c.plan, c.n[MS_EVAL_DONE], c.n[MS_EVAL_FAILED], c.total, o->db,
                p->done + p->failed, el);
      if (c.n[MS_EVAL_FAILED] > 0) {
        fprintf(
            stderr,
            "mobshift plan: %ld case%s failed (mobshift plan status %s --cases shows why)\n",
            c.n[MS_EVAL_FAILED], c.n[MS_EVAL_FAILED] == 1 ? "" : "s", o->db);
        rc = 1;
      }
    }
  }
done:
  if (p) {
    ms_eval_result_free(&p->res);
    ms_eval_store_close(p->store);
    free(p->todo);
    free(p->gstart);
    free(p);
  }
  free(x.order);
  free(x.status);
  ms_eval_runner_free(runner);
  ms_eval_plan_free(plan);
  return rc;
}

/* ---------------------------------------------------- list and status -- */

static const ms_cli_opt no_opts[] = {{NULL, NULL, 0, 0}};

/* The one positional argument of a sub-command without options (plan list). */
static int one_argument(const char *cmd, int argc, char **argv, const char **arg) {
  ms_cli_args a;
  ms_cli_args_init(&a, cmd, argc, argv, no_opts);
  *arg = NULL;
  for (int id; (id = ms_cli_args_next(&a)) != MS_CLI_ARG_END;) {
    if (id == MS_CLI_ARG_HELP) return plan_usage(stdout), 0;
    if (id == MS_CLI_ARG_ERROR) return 2;
    if (*arg) return ms_cli_usage_error(cmd, "one plan file only ('%s')", a.value);
    *arg = a.value;
  }
  if (!*arg) return plan_usage(stderr), 2;
  return -1;
}

static int list_plan(int argc, char **argv) {
  const char *path;
  int rc = one_argument("plan list", argc - 1, argv + 1, &path);
  if (rc >= 0) return rc;
  ms_eval_plan *plan = load_plan(path);
  if (!plan) return 1;
  char json[4096];
  for (int i = 0; i < ms_eval_plan_case_count(plan); i++) {
    const ms_eval_case *c = ms_eval_plan_case(plan, i);
    ms_eval_case_json(plan, c, json, sizeof json);
    printf("%s %s\n", c->id, json);
  }
  ms_eval_plan_free(plan);
  return 0;
}

static int print_row(const ms_eval_case_row *r, void *user) {
  (void)user;
  printf("%s %-7s runs %d wall %8.3f s  %s/%s/%s#%d%s%s\n", r->id,
         ms_eval_case_status_name(r->status), r->runs, isnan(r->wall) ? 0.0 : r->wall,
         r->design, r->scenario, r->environment, r->replicate, r->reason[0] ? "  " : "",
         r->reason);
  return 0;
}

static const ms_cli_opt status_opts[] = {
    {"--cases", NULL, 0, 0}, {"--case", NULL, 1, 1}, {NULL, NULL, 0, 0}};

static int status_cmd(int argc, char **argv) {
  const char *db = NULL, *case_id = NULL;
  int cases = 0;
  ms_cli_args a;
  ms_cli_args_init(&a, "plan status", argc - 1, argv + 1, status_opts);
  for (int id; (id = ms_cli_args_next(&a)) != MS_CLI_ARG_END;) {
    if (id == MS_CLI_ARG_HELP) return plan_usage(stdout), 0;
    if (id == MS_CLI_ARG_ERROR) return 2;
    if (id == 0) cases = 1;
    if (id == 1) case_id = a.value;
    if (id != MS_CLI_ARG_POSITIONAL) continue;
    if (db) return ms_cli_usage_error("plan status", "one store only ('%s')", a.value);
    db = a.value;
  }
  if (!db) return plan_usage(stderr), 2;
  ms_eval_store *s = NULL;
  ms_error err;
  int rc = 0;
  if (ms_eval_store_open(db, MS_EVAL_STORE_READ, &s, &err) != MS_OK) {
    fprintf(stderr, "mobshift plan: %s\n", err.message);
    return 1;
  }
  if (case_id) {
    if (ms_eval_store_metrics(s, case_id, print_metric, NULL, &err) != MS_OK) {
      fprintf(stderr, "mobshift plan: %s\n", err.message);
      rc = 1;
    }
  } else {
    ms_eval_store_counts c;
    if (ms_eval_store_counts_get(s, &c, &err) != MS_OK) {
      fprintf(stderr, "mobshift plan: %s\n", err.message);
      rc = 1;
    } else {
      printf("plan %s: %ld cases: %ld done, %ld failed, %ld running, %ld pending\n", c.plan,
             c.total, c.n[MS_EVAL_DONE], c.n[MS_EVAL_FAILED], c.n[MS_EVAL_RUNNING],
             c.n[MS_EVAL_PENDING]);
      if (c.criteria_checked > 0)
        printf("criteria met by %ld of %ld done cases\n", c.criteria_met, c.criteria_checked);
      printf("wall time %.3f s, CPU time %.3f s over the finished cases\n", c.wall, c.cpu);
      if (c.shared > 0)
        printf("%ld cases shared a prefix with another case of their group (%.0f s simulated "
               "once for several)\n", c.shared, c.shared_s);
      if (cases && ms_eval_store_cases(s, print_row, NULL, &err) != MS_OK) {
        fprintf(stderr, "mobshift plan: %s\n", err.message);
        rc = 1;
      }
    }
  }
  ms_eval_store_close(s);
  return rc;
}

static int merge_cmd(int argc, char **argv) {
  const char *out = NULL;
  const char **in = malloc(sizeof *in * (size_t)argc);
  int n = 0;
  if (!in) return fprintf(stderr, "mobshift plan: out of memory\n"), 1;
  static const ms_cli_opt merge_opts[] = {{"--output", "-o", 1, 0}, {NULL, NULL, 0, 0}};
  ms_cli_args a;
  ms_cli_args_init(&a, "plan merge", argc - 1, argv + 1, merge_opts);
  for (int id; (id = ms_cli_args_next(&a)) != MS_CLI_ARG_END;) {
    if (id == MS_CLI_ARG_HELP || id == MS_CLI_ARG_ERROR) {
      free(in);
      return id == MS_CLI_ARG_HELP ? (plan_usage(stdout), 0) : 2;
    }
    if (id == 0 && !store_path_ok("plan merge", a.opt, a.value)) return free(in), 2;
    if (id == 0)
      out = a.value;
    else
      in[n++] = a.value;
  }
  if (!out || n < 1) {
    free(in);
    fprintf(stderr, "usage: mobshift plan merge A.db B.db ... -o ALL.db\n");
    return 2;
  }
  ms_eval_merge_stats m;
  ms_error err;
  ms_status st = ms_eval_store_merge(out, in, n, &m, &err);
  free(in);
  if (st != MS_OK) return fprintf(stderr, "mobshift plan merge: %s\n", err.message), 1;
  printf("plan %s: %ld of its %ld cases in %s: %ld done, %ld failed, %ld pending\n", m.plan,
         m.n_cases, m.n_cases_plan, out, m.n[MS_EVAL_DONE], m.n[MS_EVAL_FAILED],
         m.n[MS_EVAL_PENDING]);
  if (m.duplicates)
    printf(
        "%ld cases in more than one store: %ld taken from a later store (a better "
        "status), %ld done in two with different metrics\n",
        m.duplicates, m.replaced, m.disagreeing);
  return 0;
}

int ms_cmd_plan(int argc, char **argv) {
  if (argc < 2 || !strcmp(argv[1], "--help") || !strcmp(argv[1], "-h")) {
    plan_usage(argc < 2 ? stderr : stdout);
    return argc < 2 ? 2 : 0;
  }
  if (!strcmp(argv[1], "run")) {
    plan_opts o;
    int rc = parse_run(argc, argv, &o);
    if (rc >= 0) return rc;
#ifdef MS_WITH_MPI
    if (!o.case_id && (mpi_size = plan_mpi_job_size()) > 1) {
      if ((mpi_rank = plan_mpi_init()) < 0) return 1;
      rc = run_plan(&o);
      plan_mpi_end(rc);
      return rc;
    }
#endif
    return run_plan(&o);
  }
  if (!strcmp(argv[1], "status")) return status_cmd(argc, argv);
  if (!strcmp(argv[1], "list")) return list_plan(argc, argv);
  if (!strcmp(argv[1], "merge")) return merge_cmd(argc, argv);
  fprintf(stderr, "mobshift plan: unknown sub-command '%s' (run, status, list, merge)\n",
          argv[1]);
  return 2;
}

/* ------------------------------------------------------------- export -- */

typedef struct export_ctx {
  FILE *f;
  long n;
} export_ctx;

static int export_row(const ms_eval_sample *x, void *user) {
  export_ctx *e = user;
  fprintf(e->f, "%d,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g\n", x->module, x->t,
          x->north, x->east, x->heading, x->radial_error, x->heading_error, x->utilisation,
          x->power);
  e->n++;
  return 0;
}

int ms_cmd_export(int argc, char **argv) {
  const char *db = NULL, *id = NULL, *out = "-";
  int csv = 0;
  static const ms_cli_opt export_opts[] = {{"--csv", NULL, 0, 0},
                                           {"--case", NULL, 1, 1},
                                           {"--output", "-o", 1, 2},
                                           {NULL, NULL, 0, 0}};
  ms_cli_args a;
  ms_cli_args_init(&a, "export", argc, argv, export_opts);
  for (int k; (k = ms_cli_args_next(&a)) != MS_CLI_ARG_END;) {
    if (k == MS_CLI_ARG_HELP) {
      printf(
          "usage: mobshift export RESULTS.db --case ID --csv [-o FILE]\n\n"
          "Writes the recorded time series of a case (a case whose design, scenario or\n"
          "environment is marked `record: true` in the plan) as CSV: one row per module and\n"
          "sample, decimated by the plan's record_every (docs/eval.md), units in the\n"
          "header. The file is written whole or not at all.\n\n"
          "options:\n"
          "  --case ID          the case (its id from plan list or plan status --cases)\n"
          "  --csv              CSV (the one format)\n"
          "  -o, --output FILE  the file (default '-': standard output)\n"
          "  -h, --help         this help\n\n"
          "Every option also as --opt=value.\n"
          "exit status: 0 ok; 1 a bad store, a case without a series or a write error;\n"
          "2 usage.\n");
      return 0;
    }
    if (k == MS_CLI_ARG_ERROR) return 2;
    if (k == 0) csv = 1;
    if (k == 1) id = a.value;
    if (k == 2) out = a.value;
    if (k != MS_CLI_ARG_POSITIONAL) continue;
    if (db) return ms_cli_usage_error("export", "one store only ('%s')", a.value);
    db = a.value;
  }
  if (!db || !id || !csv) {
    fprintf(stderr, "usage: mobshift export RESULTS.db --case ID --csv [-o FILE]\n");
    return 2;
  }
  ms_eval_store *s = NULL;
  ms_error err;
  if (ms_eval_store_open(db, MS_EVAL_STORE_READ, &s, &err) != MS_OK) {
    fprintf(stderr, "mobshift export: %s\n", err.message);
    return 1;
  }
  ms_cli_out f;
  memset(&f, 0, sizeof f);
  int rc = 1;
  ms_eval_case_status status;
  if (ms_eval_store_case_status(s, id, &status, &err) != MS_OK) {
    fprintf(stderr, "mobshift export: %s\n", err.message);
    goto done;
  }
  if (!ms_cli_out_open(&f, "export", out)) goto done;
  fprintf(f.f,
          "module[-],t[s],north[m],east[m],heading[rad],radial_error[m],heading_error[rad],"
          "utilisation[-],power[W]\n");
  export_ctx e = {f.f, 0};
  if (ms_eval_store_series(s, id, export_row, &e, &err) != MS_OK) {
    fprintf(stderr, "mobshift export: %s\n", err.message);
    goto done;
  }
  if (e.n == 0) {
    fprintf(stderr,
            "mobshift export: case %s has no recorded series (it is %s; mark its design, "
            "scenario or environment `record: true`)\n",
            id, ms_eval_case_status_name(status));
    goto done;
  }
  if (!ms_cli_out_commit(&f, "export")) goto done;
  rc = 0;
done:
  ms_cli_out_discard(&f);
  ms_eval_store_close(s);
  return rc;
}
