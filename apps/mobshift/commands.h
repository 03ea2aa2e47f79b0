/* mobshift CLI: the table of sub-commands. Each command lives in cmd_<name>.c and
 * has the signature of ms_cli_command_fn; it returns the process exit status. */
#ifndef MOBSHIFT_APP_COMMANDS_H
#define MOBSHIFT_APP_COMMANDS_H

typedef int (*ms_cli_command_fn)(int argc, char **argv);

typedef struct ms_cli_command {
  const char *name;
  const char *summary;
  ms_cli_command_fn run;
} ms_cli_command;

/* Sub-commands (argv[0] is the sub-command's name). */
int ms_cmd_shift(int argc, char **argv); /* cmd_shift.c: read and check SHIFT */

/* mobshift hydro info: read and print WAMIT hydrodynamic data (cmd_hydro.c). */
int ms_cmd_hydro(int argc, char **argv);
/* mobshift check FILE...: validates configuration files (cmd_check.c). */
int ms_cmd_check(int argc, char **argv);
/* mobshift simulate MODULE --env ENV: one module, time series and summary (cmd_simulate.c). */
int ms_cmd_simulate(int argc, char **argv);
/* mobshift run MODULE --env ENV [--scenario S]: one module on DP (cmd_run.c); a MOB
 * file: the MOB (cmd_run_mob.c). */
int ms_cmd_run(int argc, char **argv);
/* mobshift plan run/status/list: test plans into a results store; mobshift export: a
 * recorded case's series (cmd_plan.c, docs/eval.md). */
int ms_cmd_plan(int argc, char **argv);
int ms_cmd_export(int argc, char **argv);
/* mobshift report DB -o FILE.html: one self-contained HTML report of a results store,
 * plots by gnuplot (cmd_report.c, docs/report.md). */
int ms_cmd_report(int argc, char **argv);
/* mobshift capability MODULE [--dp F] [--failure NAME] [--out DIR]: the DP capability
 * polar, Level 1 (cmd_capability.c, docs/capability.md). */
int ms_cmd_capability(int argc, char **argv);
/* mobshift plot RUN_DIR / view RUN_DIR -o F.html: a run seen (cmd_plot.c, cmd_view.c). */
int ms_cmd_plot(int argc, char **argv);
int ms_cmd_view(int argc, char **argv);

/* Shared helpers (cli_util.c). */
#include <stddef.h>
#include <stdio.h>

#include <mobshift/config.h>

/* Paths: an output path (with its ".part" suffix) must fit these buffers; a longer one
 * is refused with a message, never truncated. */
#define MS_CLI_PATH_MAX 1024
/* Output files written at once by one command (the signal handlers know them all). */
#define MS_CLI_MAX_OUTPUTS 16
/* Limits of a run derived from user numbers (overflow checks): steps and time [s]. */
#define MS_CLI_MAX_STEPS 1000000000L
#define MS_CLI_MAX_TIME 1e10

/* mkdir -p: the directory and its missing parents; 0 with a message naming cmd. */
int ms_cli_make_dir(const char *cmd, const char *dir);
/* The diagnostics of a failed read, or the error's message when there are none. */
void ms_cli_print_diags(const ms_diags *d, const ms_error *err);
/* CPU seconds of this process. */
double ms_cli_cpu_now(void);

/* An output file written under PATH.part and renamed to PATH when complete, so a failed
 * or interrupted run never leaves a half file that looks whole; "-" is standard output
 * and an existing device, FIFO or symbolic link (/dev/null, /dev/full, /dev/stderr) is
 * written in place (checked at commit, never replaced). The signal and crash handlers remove
 * every PATH.part still open. */
typedef struct ms_cli_out {
  FILE *f; /* NULL when not open */
  int is_stdout;
  int in_place; /* an existing device, FIFO or link: written directly, not renamed */
  int reported; /* a write error was already said */
  char path[MS_CLI_PATH_MAX];
  char tmp[MS_CLI_PATH_MAX + 8];
} ms_cli_out;

/* dir/name into buf; 0 with a message when it does not fit (never truncated). */
int ms_cli_path_join(const char *cmd, char *buf, size_t size, const char *dir,
                     const char *name);
/* Opens path ("-": stdout) for writing; 0 with a message (path too long, cannot write). */
int ms_cli_out_open(ms_cli_out *o, const char *cmd, const char *path);
/* Opens dir/name. */
int ms_cli_out_open_in(ms_cli_out *o, const char *cmd, const char *dir, const char *name);
/* 1 while no write to o failed; 0 with a message naming the file (said once). */
int ms_cli_out_ok(ms_cli_out *o, const char *cmd);
/* Flushes, closes and renames into place; 0 with a message naming the file on any
 * write, close or rename error (the temporary then removed). Not open: 1. */
int ms_cli_out_commit(ms_cli_out *o, const char *cmd);
/* Closes and removes the temporary (stdout: left as it is). Not open: nothing. */
void ms_cli_out_discard(ms_cli_out *o);
/* Removes dir/name for each of the n names (a previous run's outputs, so that no old
 * file is left beside a new run's); 0 with a message if one cannot be removed. */
int ms_cli_remove_stale(const char *cmd, const char *dir, const char *const *names, int n);
/* Flushes stdout; 0 with a message naming standard output on a write error. */
int ms_cli_stdout_close(const char *cmd);

/* SIGINT, SIGTERM, SIGHUP: the first sets a flag the command reads at its next step
 * boundary (ms_cli_signal); a second exits at once with 128 + N, removing the temporary
 * files. SIGSEGV, SIGFPE, SIGBUS, SIGILL: a message (naming the plug-in that running()
 * returns, if any), the temporary files removed, then death by the signal. */
void ms_cli_signals_install(const char *cmd, const char *(*running)(void));
/* The signal received (SIGINT, SIGTERM or SIGHUP), or 0. */
int ms_cli_signal(void);
/* on: there is no step boundary to wait for (shift running the preprocessor and the C
 * compiler): the first signal exits at once like a second, with a message. */
void ms_cli_signals_immediate(int on);
/* A private temporary directory, TMPDIR for this process and its children (the C
 * compiler and its helpers), removed with what it holds by ms_cli_tmpdir_remove and by
 * the signal and crash handlers; 0 with a message. */
int ms_cli_tmpdir_make(const char *cmd);
void ms_cli_tmpdir_remove(void);
/* Says on stderr how far a run got when a signal stopped it (n_steps < 0: open-ended)
 * and returns the exit status 128 + N. */
int ms_cli_stopped(const char *cmd, double t, long steps, long n_steps);

/* A helper program (gnuplot) run as `PROG SCRIPT`: standard input /dev/null, standard
 * output into out_fd (-1: into err_path), standard error into err_path (NULL:
 * /dev/null); in a process group of its own that is killed whole at wall_s seconds, on a
 * signal (ms_cli_signal), and when the helper exits (whatever it left behind); the helper
 * dies with us. Returns 0 when it exited 0; MS_CLI_HELPER_MISSING when PROG cannot be
 * run (its errno in *exec_errno, nothing said); 128+N stopped by signal N; else 1, with a
 * message naming cmd and the first lines of err_path. */
#define MS_CLI_HELPER_MISSING (-1)
int ms_cli_run_helper(const char *cmd, const char *prog, const char *script, int out_fd,
                      const char *err_path, double wall_s, int *exec_errno);

/* Options of a command, one grammar for all (docs/cli.md): `--name value` and
 * `--name=value` alike; a one-letter option also as `-jVALUE`; `--` ends the options;
 * `-` alone is an argument (standard output or input); -h and --help are known to every
 * command. Names are matched whole, never abbreviated. */
typedef struct ms_cli_opt {
  const char *name;  /* "--env", or a one-letter "-j" */
  const char *alias; /* another spelling ("-o" beside "--out"), or NULL */
  int takes_value;   /* 1: needs a value; 0: a flag */
  int id;            /* returned by ms_cli_args_next, >= 0 */
} ms_cli_opt;

/* What ms_cli_args_next returns beside an option's id. */
enum {
  MS_CLI_ARG_END = -1,        /* no argument left */
  MS_CLI_ARG_POSITIONAL = -2, /* an argument that is no option, in value */
  MS_CLI_ARG_HELP = -3,       /* -h or --help */
  MS_CLI_ARG_ERROR = -4       /* said on stderr: a usage error (exit 2) */
};

/* The state of one walk over a command's arguments. */
typedef struct ms_cli_args {
  const char *cmd; /* for messages: "run", "plan run" */
  int argc;        /* argv[0] is the command's name, not read */
  char **argv;
  const ms_cli_opt *opts; /* the table, ended by an entry whose name is NULL */
  int next;               /* the index of the next argument */
  int options_done;       /* after "--": only positional arguments */
  const char *value;      /* the option's value, or the positional argument */
  const char *opt;        /* the option's canonical name (for messages), or NULL */
} ms_cli_args;

/* Starts a walk over argv[1..argc-1] with the options in opts (NULL-name terminated). */
void ms_cli_args_init(ms_cli_args *a, const char *cmd, int argc, char **argv,
                      const ms_cli_opt *opts);
/* The next argument: an option's id (its value in a->value, NULL for a flag, its name in
 * a->opt), MS_CLI_ARG_POSITIONAL, MS_CLI_ARG_HELP, MS_CLI_ARG_END, or MS_CLI_ARG_ERROR
 * after a message (an unknown option, a missing value, a value given to a flag). */
int ms_cli_args_next(ms_cli_args *a);
/* A usage error about an option of the walk ("mobshift CMD: MESSAGE"); returns 2. */
int ms_cli_usage_error(const char *cmd, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;
/* An output folder given to opt: "-" (standard output) is refused with a message, as
 * is an empty name; 1 when dir may be used. */
int ms_cli_out_dir_ok(const char *cmd, const char *opt, const char *dir);

/* Strict numbers: a plain decimal (no hex, inf, nan, spaces or trailing characters),
 * finite, not overflowing or underflowing; 0 with a message naming cmd and opt. */
int ms_cli_parse_double(const char *cmd, const char *opt, const char *s, double *v);
/* A decimal integer in [lo, hi] (overflow is out of range). */
int ms_cli_parse_long(const char *cmd, const char *opt, const char *s, long lo, long hi,
                      long *v);
/* A duration (3h, 10min, 1h30min, 600s, 0.5) in [0, MS_CLI_MAX_TIME] s, > 0 if positive. */
int ms_cli_parse_duration(const char *cmd, const char *opt, const char *s, int positive,
                          double *v);
/* The number of steps dt in duration: refused (0 with a message) when it is not a whole
 * number (the run would pass the duration) or more than MS_CLI_MAX_STEPS. */
int ms_cli_step_count(const char *cmd, double duration, double dt, long *n);

#endif
