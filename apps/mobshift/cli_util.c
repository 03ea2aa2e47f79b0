/* Small helpers shared by the sub-commands: output files written under a temporary
 * name and renamed into place, signals (interruption at a step boundary, crashes),
 * strict number parsing with overflow checks, output directories, diagnostics, CPU
 * time, and the one option grammar of every command. */
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <dirent.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>
#if defined(__linux__)
#include <sys/prctl.h>
#endif

#include "commands.h"

int ms_cli_make_dir(const char *cmd, const char *dir) {
  char path[MS_CLI_PATH_MAX];
  size_t n = strlen(dir);
  if (n == 0 || n >= sizeof path) {
    fprintf(stderr, "mobshift %s: %s directory name (%zu characters, at most %d): '%.64s%s'\n",
            cmd, n ? "too long a" : "empty", n, MS_CLI_PATH_MAX - 1, dir, n > 64 ? "..." : "");
    return 0;
  }
  memcpy(path, dir, n + 1);
  for (size_t i = 1; i <= n; i++) {
    if (path[i] != '/' && path[i] != '\0') continue;
    char c = path[i];
    path[i] = '\0';
    if (mkdir(path, 0777) != 0 && errno != EEXIST) {
      fprintf(stderr, "mobshift %s: cannot create %s: %s\n", cmd, path, strerror(errno));
      return 0;
    }
    path[i] = c;
  }
  return 1;
}

void ms_cli_print_diags(const ms_diags *d, const ms_error *err) {
  if (d->count == 0)
    fprintf(stderr, "%s\n", err->message);
  else
    ms_diags_print(d, stderr);
}

double ms_cli_cpu_now(void) { return (double)clock() / CLOCKS_PER_SEC; }

/* ------------------------------------------------------------ output files -- */

/* The temporary files being written, for the signal and crash handlers to remove
 * (async-signal-safe unlink of names fixed before the run starts). */
static const char *volatile parts[MS_CLI_MAX_OUTPUTS];

static void parts_forget(const char *tmp) {
  for (int i = 0; i < MS_CLI_MAX_OUTPUTS; i++)
    if (parts[i] == tmp) parts[i] = NULL;
}

static void parts_unlink_all(void) {
  for (int i = 0; i < MS_CLI_MAX_OUTPUTS; i++)
    if (parts[i]) unlink(parts[i]);
}

int ms_cli_path_join(const char *cmd, char *buf, size_t size, const char *dir,
                     const char *name) {
  int n = snprintf(buf, size, "%s/%s", dir, name);
  if (n < 0 || (size_t)n >= size) {
    fprintf(stderr,
            "mobshift %s: output path too long (%zu characters, at most %zu): %.64s...\n", cmd,
            strlen(dir) + 1 + strlen(name), size - 1, dir);
    return 0;
  }
  return 1;
}

int ms_cli_out_open(ms_cli_out *o, const char *cmd, const char *path) {
  memset(o, 0, sizeof *o);
  if (!strcmp(path, "-")) {
    o->f = stdout, o->is_stdout = 1;
    snprintf(o->path, sizeof o->path, "standard output");
    return 1;
  }
  size_t n = strlen(path);
  if (n == 0 || n >= sizeof o->path) {
    fprintf(stderr, "mobshift %s: %s output path (%zu characters, at most %zu): '%.64s%s'\n",
            cmd, n ? "too long an" : "an empty", n, sizeof o->path - 1, path,
            n > 64 ? "..." : "");
    return 0;
  }
  memcpy(o->path, path, n + 1);
  struct stat st;
  if (lstat(path, &st) == 0 && !S_ISREG(st.st_mode) && !S_ISDIR(st.st_mode)) {
    /* a device, a FIFO or a symbolic link (/dev/null, /dev/full, /dev/stderr): written
     * in place, never replaced by a renamed file */
    o->in_place = 1;
    o->f = fopen(path, "w");
    if (!o->f)
      fprintf(stderr, "mobshift %s: cannot write %s: %s\n", cmd, path, strerror(errno));
    return o->f != NULL;
  }
  snprintf(o->tmp, sizeof o->tmp, "%s.part", o->path);
  o->f = fopen(o->tmp, "w");
  if (!o->f) {
    fprintf(stderr, "mobshift %s: cannot write %s: %s\n", cmd, o->tmp, strerror(errno));
    return 0;
  }
  for (int i = 0; i < MS_CLI_MAX_OUTPUTS; i++)
    if (!parts[i]) {
      parts[i] = o->tmp;
      return 1;
    }
  /* more outputs than the handlers know: refuse rather than risk a left-over part */
  fclose(o->f);
  o->f = NULL;
  remove(o->tmp);
  fprintf(stderr, "mobshift %s: more than %d output files\n", cmd, MS_CLI_MAX_OUTPUTS);
  return 0;
}

int ms_cli_out_open_in(ms_cli_out *o, const char *cmd, const char *dir, const char *name) {
  char path[MS_CLI_PATH_MAX];
  memset(o, 0, sizeof *o);
  if (!ms_cli_path_join(cmd, path, sizeof path, dir, name)) return 0;
  return ms_cli_out_open(o, cmd, path);
}

int ms_cli_out_ok(ms_cli_out *o, const char *cmd) {
  if (!o->f || !ferror(o->f)) return 1;
  if (!o->reported) {
    fprintf(stderr, "mobshift %s: error writing %s: %s\n", cmd, o->path,
            strerror(errno ? errno : EIO));
    o->reported = 1;
  }
  return 0;
}

int ms_cli_out_commit(ms_cli_out *o, const char *cmd) {
  if (!o->f) return 1;
  int ok = ms_cli_out_ok(o, cmd);
  if (o->is_stdout) {
    errno = 0;
    if (ok && (fflush(stdout) != 0 || ferror(stdout))) {
      fprintf(stderr, "mobshift %s: error writing standard output: %s\n", cmd,
              strerror(errno ? errno : EIO));
      ok = 0;
    }
    o->f = NULL;
    return ok;
  }
  if (!o->in_place) parts_forget(o->tmp);
  errno = 0;
  int closed = fclose(o->f) == 0;
  o->f = NULL;
  if (ok && !closed)
    fprintf(stderr, "mobshift %s: error writing %s: %s\n", cmd, o->path,
            strerror(errno ? errno : EIO));
  if (o->in_place) return ok && closed;
  if (ok && closed && rename(o->tmp, o->path) != 0) {
    fprintf(stderr, "mobshift %s: error writing %s: %s\n", cmd, o->path, strerror(errno));
    closed = 0;
  }
  if (!ok || !closed) {
    remove(o->tmp);
    return 0;
  }
  return 1;
}

void ms_cli_out_discard(ms_cli_out *o) {
  if (!o->f) return;
  if (o->in_place) {
    fclose(o->f);
  } else if (!o->is_stdout) {
    parts_forget(o->tmp);
    fclose(o->f);
    remove(o->tmp);
  }
  o->f = NULL;
}

int ms_cli_remove_stale(const char *cmd, const char *dir, const char *const *names, int n) {
  for (int i = 0; i < n; i++) {
    char path[MS_CLI_PATH_MAX];
    if (!ms_cli_path_join(cmd, path, sizeof path, dir, names[i])) return 0;
    struct stat st;
    if (lstat(path, &st) != 0 || !S_ISREG(st.st_mode))
      continue; /* none, or not a file a run renames into place (a link, a device) */
    if (unlink(path) != 0) {
      fprintf(stderr, "mobshift %s: cannot remove the previous %s: %s\n", cmd, path,
              strerror(errno));
      return 0;
    }
  }
  return 1;
}

int ms_cli_stdout_close(const char *cmd) {
  errno = 0;
  if (fflush(stdout) == 0 && !ferror(stdout)) return 1;
  fprintf(stderr, "mobshift %s: error writing standard output: %s\n", cmd,
          strerror(errno ? errno : EIO));
  return 0;
}

/* ----------------------------------------------------------------- signals -- */

static volatile sig_atomic_t got_signal = 0;
static volatile sig_atomic_t immediate = 0; /* no step boundary to wait for */
static const char *(*crash_what)(void);     /* names the plug-in running, or NULL */
static char crash_cmd[32];

/* The private temporary directory (ms_cli_tmpdir_make) and the rm command that removes
 * it from a signal handler, built beforehand (fork and execv are async-signal-safe). */
static char tmpdir[MS_CLI_PATH_MAX];
static char rm_prog[] = "/bin/rm", rm_flags[] = "-rf";
static char *rm_argv[] = {rm_prog, rm_flags, tmpdir, NULL};

static void tmpdir_remove_now(void) {
  if (!tmpdir[0]) return;
  pid_t pid = fork();
  if (pid == 0) {
    execv(rm_prog, rm_argv);
    _exit(127);
  }
}

static void say(const char *s) {
  ssize_t w = write(STDERR_FILENO, s, strlen(s));
  (void)w;
}

static void on_signal(int sig) {
  if (got_signal || immediate) { /* at once, with no temporary file left */
    if (!got_signal) {
      say("mobshift ");
      say(crash_cmd);
      say(": stopped by a signal before the first step (t=0 s, 0 steps); nothing written\n");
    }
    parts_unlink_all();
    tmpdir_remove_now();
    _exit(128 + sig);
  }
  got_signal = sig;
}

/* A crash: say what and where, remove the temporary files, then die of the signal. */
static void on_crash(int sig) {
  const char *p = crash_what ? crash_what() : NULL;
  const char *what = sig == SIGSEGV  ? "segmentation fault"
                     : sig == SIGFPE ? "arithmetic exception"
                     : sig == SIGBUS ? "bus error"
                                     : "illegal instruction";
  char msg[768];
  int n = p ? snprintf(msg, sizeof msg, "mobshift %s: %s inside controller plug-in %s\n",
                       crash_cmd, what, p)
            : snprintf(msg, sizeof msg, "mobshift %s: %s\n", crash_cmd, what);
  if (n > 0) {
    ssize_t w = write(STDERR_FILENO, msg, (size_t)n < sizeof msg ? (size_t)n : sizeof msg - 1);
    (void)w;
  }
  parts_unlink_all();
  tmpdir_remove_now();
  signal(sig, SIG_DFL);
  raise(sig);
}

void ms_cli_signals_install(const char *cmd, const char *(*running)(void)) {
  snprintf(crash_cmd, sizeof crash_cmd, "%s", cmd);
  crash_what = running;
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sa.sa_flags = SA_RESTART; /* a write to a pipe is not cut short by the first signal */
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, NULL);
  sigaction(SIGTERM, &sa, NULL);
  sigaction(SIGHUP, &sa, NULL);
  sa.sa_handler = on_crash;
  sa.sa_flags = 0;
  sigaction(SIGSEGV, &sa, NULL);
  sigaction(SIGFPE, &sa, NULL);
  sigaction(SIGBUS, &sa, NULL);
  sigaction(SIGILL, &sa, NULL);
}

int ms_cli_signal(void) { return (int)got_signal; }

void ms_cli_signals_immediate(int on) { immediate = on != 0; }

int ms_cli_tmpdir_make(const char *cmd) {
  const char *base = getenv("TMPDIR");
  if (!base || !*base) base = "/tmp";
  char buf[MS_CLI_PATH_MAX];
  int n = snprintf(buf, sizeof buf, "%s/mobshift-%s-XXXXXX", base, cmd);
  if (n < 0 || (size_t)n >= sizeof buf || !mkdtemp(buf)) {
    fprintf(stderr, "mobshift %s: cannot make a temporary directory in %s: %s\n", cmd, base,
            n < 0 || (size_t)n >= sizeof buf ? "path too long" : strerror(errno));
    return 0;
  }
  memcpy(tmpdir, buf, sizeof buf);
  if (setenv("TMPDIR", tmpdir, 1) != 0) {
    fprintf(stderr, "mobshift %s: cannot set TMPDIR: %s\n", cmd, strerror(errno));
    rmdir(tmpdir);
    tmpdir[0] = '\0';
    return 0;
  }
  return 1;
}

/* Removes path and, for a directory, what it holds (links are removed, not followed). */
static void remove_tree(const char *path, int depth) {
  struct stat st;
  if (lstat(path, &st) != 0) return;
  if (S_ISDIR(st.st_mode) && depth < 16) {
    DIR *d = opendir(path);
    struct dirent *e;
    while (d && (e = readdir(d))) {
      if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, "..")) continue;
      char sub[MS_CLI_PATH_MAX + 256];
      if (snprintf(sub, sizeof sub, "%s/%s", path, e->d_name) < (int)sizeof sub)
        remove_tree(sub, depth + 1);
    }
    if (d) closedir(d);
    rmdir(path);
  } else {
    unlink(path);
  }
}

void ms_cli_tmpdir_remove(void) {
  if (!tmpdir[0]) return;
  char path[MS_CLI_PATH_MAX];
  memcpy(path, tmpdir, sizeof path);
  tmpdir[0] = '\0'; /* the handlers no longer remove it */
  remove_tree(path, 0);
}

int ms_cli_stopped(const char *cmd, double t, long steps, long n_steps) {
  int sig = (int)got_signal;
  const char *name = sig == SIGINT    ? "SIGINT"
                     : sig == SIGTERM ? "SIGTERM"
                     : sig == SIGHUP  ? "SIGHUP"
                                      : "signal";
  if (n_steps >= 0)
    fprintf(stderr,
            "mobshift %s: stopped by signal %d at t=%.10g s after %ld of %ld steps (%s)\n", cmd,
            sig, t, steps, n_steps, name);
  else
    fprintf(stderr, "mobshift %s: stopped by signal %d at t=%.10g s after %ld steps (%s)\n",
            cmd, sig, t, steps, name);
  return 128 + sig;
}

/* ----------------------------------------------------------------- numbers -- */

/* A plain decimal number: [+-]digits[.digits][e[+-]digits], nothing else (no hex, no
 * inf or nan, no spaces, no trailing characters). */
static int is_decimal(const char *s) {
  const char *p = s;
  if (*p == '+' || *p == '-') p++;
  int digits = 0;
  while (*p >= '0' && *p <= '9') p++, digits++;
  if (*p == '.') {
    p++;
    while (*p >= '0' && *p <= '9') p++, digits++;
  }
  if (!digits) return 0;
  if (*p == 'e' || *p == 'E') {
    p++;
    if (*p == '+' || *p == '-') p++;
    if (!(*p >= '0' && *p <= '9')) return 0;
    while (*p >= '0' && *p <= '9') p++;
  }
  return *p == '\0';
}

int ms_cli_parse_double(const char *cmd, const char *opt, const char *s, double *v) {
  if (!s || !is_decimal(s)) {
    fprintf(stderr, "mobshift %s: %s needs a decimal number, got '%s'\n", cmd, opt, s ? s : "");
    return 0;
  }
  errno = 0;
  double x = strtod(s, NULL);
  if (!isfinite(x) || errno == ERANGE) { /* overflow, or underflow below a normal double */
    fprintf(stderr, "mobshift %s: %s: '%s' is out of the range of a double\n", cmd, opt, s);
    return 0;
  }
  *v = x;
  return 1;
}

int ms_cli_parse_long(const char *cmd, const char *opt, const char *s, long lo, long hi,
                      long *v) {
  const char *p = s ? s : "";
  int ok = *p != '\0';
  if (*p == '+' || *p == '-') p++;
  if (!*p) ok = 0;
  for (; *p && ok; p++) ok = *p >= '0' && *p <= '9';
  errno = 0;
  long long x = ok ? strtoll(s, NULL, 10) : 0;
  if (!ok || errno == ERANGE || x < lo || x > hi) {
    fprintf(stderr, "mobshift %s: %s needs a whole number in [%ld, %ld], got '%s'\n", cmd, opt,
            lo, hi, s ? s : "");
    return 0;
  }
  *v = (long)x;
  return 1;
}

int ms_cli_parse_duration(const char *cmd, const char *opt, const char *s, int positive,
                          double *v) {
  double x = NAN;
  /* a bare number (seconds) follows the strict number rules and says their messages */
  if (s && is_decimal(s) && !ms_cli_parse_double(cmd, opt, s, &x)) return 0;
  int hex = s && (strchr(s, 'x') || strchr(s, 'X'));
  if (!s || hex || (!is_decimal(s) && !ms_duration_parse(s, &x)) || !isfinite(x) || x < 0 ||
      (positive && !(x > 0)) || x > MS_CLI_MAX_TIME) {
    fprintf(stderr,
            "mobshift %s: %s needs a %s duration up to %g s (3h, 10min, 1h30min, 90s, 50ms, or "
            "a number of seconds), got '%s'\n",
            cmd, opt, positive ? "positive" : "non-negative", MS_CLI_MAX_TIME, s ? s : "");
    return 0;
  }
  *v = x;
  return 1;
}

int ms_cli_step_count(const char *cmd, double duration, double dt, long *n) {
  double k = duration / dt;
  if (!(k <= (double)MS_CLI_MAX_STEPS)) {
    fprintf(stderr,
            "mobshift %s: %.10g s at a step of %.10g s is %.3g steps, more than the %ld a run "
            "may take\n",
            cmd, duration, dt, k, (long)MS_CLI_MAX_STEPS);
    return 0;
  }
  double r = nearbyint(k);
  /* a whole number of steps up to rounding in the decimal inputs (0.1 s steps of 1 h) */
  if (!(r >= 1)) {
    fprintf(stderr, "mobshift %s: the duration %.10g s is shorter than one step of %.10g s\n",
            cmd, duration, dt);
    return 0;
  }
  if (!(fabs(k - r) <= 1e-9 * r)) {
    fprintf(stderr,
            "mobshift %s: the duration %.10g s is not a whole number of steps of %.10g s "
            "(%.6g steps): give %.10g s or %.10g s\n",
            cmd, duration, dt, k, floor(k) * dt, ceil(k) * dt);
    return 0;
  }
  *n = (long)r;
  return 1;
}

/* ------------------------------------------------------------ helper programs -- */

static double monotonic_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Kills what is left of the group; reaps the leader if it still runs. */
static void kill_group(pid_t pid) {
  kill(-pid, SIGKILL);
  int ws;
  while (waitpid(pid, &ws, 0) < 0 && errno == EINTR) {
  }
}

int ms_cli_run_helper(const char *cmd, const char *prog, const char *script, int out_fd,
                      const char *err_path, double wall_s, int *exec_errno) {
  int exec_pipe[2]; /* close-on-exec: closes at a successful exec, or carries its errno */
  if (pipe(exec_pipe) != 0)
    return fprintf(stderr, "mobshift %s: pipe: %s\n", cmd, strerror(errno)), 1;
  fcntl(exec_pipe[1], F_SETFD, FD_CLOEXEC);
  fflush(NULL);
  pid_t pid = fork();
  if (pid < 0) {
    close(exec_pipe[0]), close(exec_pipe[1]);
    return fprintf(stderr, "mobshift %s: fork: %s\n", cmd, strerror(errno)), 1;
  }
  if (pid == 0) { /* between fork and exec: async-signal-safe calls only */
    setpgid(0, 0);
#if defined(__linux__)
    prctl(PR_SET_PDEATHSIG, SIGKILL);
#endif
    close(exec_pipe[0]);
    int in = open("/dev/null", O_RDONLY);
    int err = err_path ? open(err_path, O_WRONLY | O_CREAT | O_TRUNC, 0600)
                       : open("/dev/null", O_WRONLY);
    if (in >= 0) dup2(in, STDIN_FILENO);
    if (err >= 0) dup2(err, STDERR_FILENO);
    dup2(out_fd >= 0 ? out_fd : err, STDOUT_FILENO);
    char *const argv[] = {(char *)prog, (char *)script, NULL};
    execvp(prog, argv);
    int e = errno;
    ssize_t w = write(exec_pipe[1], &e, sizeof e);
    (void)w;
    _exit(127);
  }
  setpgid(pid, pid); /* also here: no window in which a kill of the group misses it */
  close(exec_pipe[1]);
  int e = 0;
  ssize_t got;
  while ((got = read(exec_pipe[0], &e, sizeof e)) < 0 && errno == EINTR) {
  }
  close(exec_pipe[0]);
  if (got == (ssize_t)sizeof e) {
    kill_group(pid);
    if (exec_errno) *exec_errno = e;
    return MS_CLI_HELPER_MISSING;
  }
  double t0 = monotonic_s();
  for (;;) {
    int ws;
    if (waitpid(pid, &ws, WNOHANG) == pid) {
      kill(-pid, SIGKILL); /* whatever it left behind */
      if (WIFEXITED(ws) && WEXITSTATUS(ws) == 0) return 0;
      FILE *f = err_path ? fopen(err_path, "r") : NULL;
      char line[512] = "";
      fprintf(stderr, "mobshift %s: %s failed (%s %d)%s\n", cmd, prog,
              WIFEXITED(ws) ? "exit status" : "signal",
              WIFEXITED(ws) ? WEXITSTATUS(ws) : WTERMSIG(ws), f ? ":" : "");
      for (int n = 0; f && n < 10 && fgets(line, sizeof line, f); n++)
        fprintf(stderr, "  %s", line);
      if (f) fclose(f);
      return 1;
    }
    if (ms_cli_signal()) {
      kill_group(pid);
      fprintf(stderr, "mobshift %s: stopped by a signal while %s ran; nothing written\n", cmd,
              prog);
      return 128 + ms_cli_signal();
    }
    if (monotonic_s() - t0 > wall_s) {
      kill_group(pid);
      fprintf(stderr, "mobshift %s: %s ran past its wall-clock limit of %g s and was killed\n",
              cmd, prog, wall_s);
      return 1;
    }
    struct timespec ts = {0, 10 * 1000 * 1000};
    nanosleep(&ts, NULL);
  }
}

/* ------------------------------------------------------------ options -- */

void ms_cli_args_init(ms_cli_args *a, const char *cmd, int argc, char **argv,
                      const ms_cli_opt *opts) {
  memset(a, 0, sizeof *a);
  a->cmd = cmd, a->argc = argc, a->argv = argv, a->opts = opts, a->next = 1;
}

int ms_cli_usage_error(const char *cmd, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  fprintf(stderr, "mobshift %s: ", cmd);
  vfprintf(stderr, fmt, ap);
  fputc('\n', stderr);
  va_end(ap);
  return 2;
}

/* The table's entry spelled name (n characters), or NULL. */
static const ms_cli_opt *opt_find(const ms_cli_opt *opts, const char *name, size_t n) {
  for (const ms_cli_opt *o = opts; o && o->name; o++) {
    if (strlen(o->name) == n && !strncmp(o->name, name, n)) return o;
    if (o->alias && strlen(o->alias) == n && !strncmp(o->alias, name, n)) return o;
  }
  return NULL;
}

/* A long option: --name, --name=value or --name value. */
static int args_long(ms_cli_args *a, const char *arg) {
  const char *eq = strchr(arg, '=');
  size_t n = eq ? (size_t)(eq - arg) : strlen(arg);
  const ms_cli_opt *o = opt_find(a->opts, arg, n);
  if (!o && n == 6 && !strncmp(arg, "--help", 6) && !eq) return MS_CLI_ARG_HELP;
  if (!o) {
    ms_cli_usage_error(a->cmd, "unknown option '%.*s' (see mobshift %s --help)", (int)n, arg,
                       a->cmd);
    return MS_CLI_ARG_ERROR;
  }
  a->opt = o->name;
  if (!o->takes_value) {
    if (eq) {
      ms_cli_usage_error(a->cmd, "%s takes no value, got '%s'", o->name, arg);
      return MS_CLI_ARG_ERROR;
    }
    return o->id;
  }
  if (eq) {
    a->value = eq + 1;
  } else if (a->next < a->argc) {
    a->value = a->argv[a->next++]; /* taken whatever it is: "-" or "-3" */
  } else {
    ms_cli_usage_error(a->cmd, "%s needs a value", o->name);
    return MS_CLI_ARG_ERROR;
  }
  return o->id;
}

/* A one-letter option: -x, -xVALUE or -x VALUE (a longer "-word" is looked up whole). */
static int args_short(ms_cli_args *a, const char *arg) {
  const ms_cli_opt *o = opt_find(a->opts, arg, strlen(arg));
  if (!o && arg[2] != '\0') {
    o = opt_find(a->opts, arg, 2);
    if (o && !o->takes_value) o = NULL; /* flags are not bundled */
    if (o) {
      a->opt = o->name, a->value = arg + 2;
      return o->id;
    }
  }
  if (!o && !strcmp(arg, "-h")) return MS_CLI_ARG_HELP;
  if (!o) {
    ms_cli_usage_error(a->cmd, "unknown option '%s' (see mobshift %s --help)", arg, a->cmd);
    return MS_CLI_ARG_ERROR;
  }
  a->opt = o->name;
  if (!o->takes_value) return o->id;
  if (a->next >= a->argc) {
    ms_cli_usage_error(a->cmd, "%s needs a value", o->name);
    return MS_CLI_ARG_ERROR;
  }
  a->value = a->argv[a->next++];
  return o->id;
}

int ms_cli_args_next(ms_cli_args *a) {
  a->value = NULL, a->opt = NULL;
  if (a->next >= a->argc) return MS_CLI_ARG_END;
  const char *arg = a->argv[a->next++];
  if (!a->options_done && !strcmp(arg, "--")) {
    a->options_done = 1;
    return ms_cli_args_next(a);
  }
  if (a->options_done || arg[0] != '-' || arg[1] == '\0') {
    a->value = arg;
    return MS_CLI_ARG_POSITIONAL;
  }
  return arg[1] == '-' ? args_long(a, arg) : args_short(a, arg);
}

int ms_cli_out_dir_ok(const char *cmd, const char *opt, const char *dir) {
  if (!dir || !*dir) {
    ms_cli_usage_error(cmd, "%s needs a folder name, got ''", opt);
    return 0;
  }
  if (!strcmp(dir, "-")) {
    ms_cli_usage_error(cmd,
                       "%s names a folder (several files are written there); '-' (standard "
                       "output) is only for a single file",
                       opt);
    return 0;
  }
  return 1;
}
