/* mobshift shift: read, check and run a SHIFT specification. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include <mobshift/mob.h>
#include <mobshift/shift.h>

#include "commands.h"
#include "shift_dump.h"

static void shift_usage(FILE *out) {
  fprintf(out,
          "usage: mobshift shift FILE.hs [options]          run the specification\n"
          "       mobshift shift FILE.hs --check [options]  parse and check only\n\n"
          "Reads a SHIFT (1998) specification: runs the C preprocessor, parses, resolves\n"
          "names and checks types (diagnostics to stderr as file:line:col: message), then\n"
          "lowers it to the hybrid kernel and runs it from t = 0: global initialisers and\n"
          "global setup, then discrete phases and RK4 steps.\n\n"
          "Exit status: 0 clean (or a normal end of the run); 1 errors in the\n"
          "specification, an unreadable file, no preprocessor, an external library that\n"
          "cannot be loaded, a write error, or a run stopped by Zeno behaviour, an invariant\n"
          "violation or a run-time error (nil link dereferenced, division by zero, ...; the\n"
          "message names the component, the transition and the time); 2 bad usage; 128+N\n"
          "stopped by signal N.\n\n"
          "options:\n"
          "  --check            parse and check only\n"
          "  -I DIR             add DIR to the preprocessor's include path\n"
          "  -D NAME[=VALUE]    define a preprocessor macro\n"
          "  --no-cpp           read the file as it is, without the preprocessor\n"
          "  --cpp PROGRAM      preprocessor to run (default: cpp)\n"
          "  --max-errors N     stop after N errors (default 50)\n"
          "  --summary          print the number of types, globals and functions to stdout\n"
          "  --lib PATH.so      shared object holding external functions (repeatable);\n"
          "                     `function f(number a; array(number) v) -> number;` calls\n"
          "                     the C symbol f as double f(double, const double *, size_t)\n"
          "                     (docs/shift.md)\n"
          "  --step H           integration step: seconds or 50ms, 1s, ... (default 0.05,\n"
          "                     as SHIFT 1998)\n"
          "  --until T          run until time T: seconds or 90s, 10min, 3h, 1h30min\n"
          "  --steps N          run N steps (default 2000 when --until is not given)\n"
          "  --seed S           seed of random() (default 1)\n"
          "  --semantics shift|located\n"
          "                     shift (default): guards tested at step ends, as the 1998\n"
          "                     run-time; located: the step is cut where the first\n"
          "                     comparison of a guard crosses zero (event location)\n"
          "  --sweep restart|continue\n"
          "                     order of the discrete phase: restart (default) is the\n"
          "                     1998 run-time's, tie for tie (newest component first,\n"
          "                     again from the newest after every collective transition,\n"
          "                     a mode's transitions last declared first; docs/kernel.md);\n"
          "                     continue sweeps in creation order and goes on with the\n"
          "                     next component (faster on large models)\n"
          "  --module FILE --env FILE\n"
          "                     make the MOB library's type Module (this module file in\n"
          "                     this environment, docs/mob.md) a native type the program\n"
          "                     can use by name: `type Module;` then links, create(Module),\n"
          "                     x(m), psi(m), ...; the module runs with the run's --step\n");
  fprintf(out,
          "  --code auto|native|bytecode\n"
          "                     how flows, guards and actions run: native translates them\n"
          "                     to C and builds them with the C compiler (0.1-0.3 s once;\n"
          "                     2-3x faster runs, the same bits as the bytecode); auto\n"
          "                     (default) does so when the compiler works, else runs the\n"
          "                     bytecode interpreter with a note on stderr\n"
          "  --cc PROGRAM       the C compiler for native code (default: $MS_SHIFT_CC, else\n"
          "                     cc)\n"
          "  --emit-c PATH      write the C that native code is built from to PATH\n"
          "  --trace PATH|-     transition trace, one JSON object per line and component\n"
          "                     transition: t, type, id, from, to, events\n"
          "  --dump PATH|-      CSV of number variables at t = 0 and after every step, one\n"
          "                     table with one header (pandas, Octave): see --dump-format\n"
          "  --dump-vars TYPE.VAR,...\n"
          "                     dump only these variables (default: every number variable\n"
          "                     of every type)\n"
          "  --dump-format auto|wide|long\n"
          "                     wide: t[s],type,id,VAR[unit],... one row per component and\n"
          "                     time (one type only); long (tidy): t[s],type,id,variable,\n"
          "                     unit,value one row per component, variable and time, any\n"
          "                     number of types; auto (default): wide for one type, else long\n"
          "  --final            at the end, print time, transition count and every live\n"
          "                     component: Type:id mode=M var=value ... (links Type:id,\n"
          "                     sets {Type:id,...}, nil)\n"
          "  --quiet            no progress lines on stderr (printed every 10 %% of a run\n"
          "                     that has taken more than a second)\n"
          "  --progress         progress lines however short the run\n"
          "  -h, --help         this text\n\n"
          "--trace, --dump and --emit-c files are written as PATH.part and renamed when\n"
          "complete: a write error (a full disk; standard output included) is an error\n"
          "naming the file, exit 1, and leaves no file; a run stopped by a run-time error\n"
          "keeps its records up to the error. --until is reached exactly (the last step is\n"
          "shortened); a run of more than 1e9 steps or past 1e10 s is refused.\n"
          "SIGINT, SIGTERM or SIGHUP stop the run at the next step boundary: stderr says\n"
          "the simulated time and steps, the trace and dump keep every complete record\n"
          "up to then, and the exit status is 128+N (SIGHUP 129, SIGINT 130, SIGTERM 143);\n"
          "a second signal exits at once, leaving no .part file.\n");
}

/* Progress on stderr from the after-step hook: every 10 % of the run, once it has
 * taken a second (short runs stay silent). The hook only reads the world. */
typedef struct progress {
  double until;  /* end time, or < 0 */
  long steps;    /* or the number of steps */
  long done;
  int last;      /* last tenth printed */
  double after;  /* wall seconds before the first line */
  int quiet;     /* no lines */
  struct timespec t0;
  ms_cli_out *outs[2]; /* the trace and the dump, checked at every step boundary */
  shift_dump *dump;    /* --dump: its rows after every step, or NULL */
} progress;

static double wall_since(const struct timespec *t0) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)(t.tv_sec - t0->tv_sec) + 1e-9 * (double)(t.tv_nsec - t0->tv_nsec);
}

/* At each step boundary: a signal or a failed write stops the run (the world fails with
 * the hook's message; the command then says why). */
static int boundary_hook(ms_world *w, void *user) {
  progress *pr = user;
  (void)w;
  for (int i = 0; i < 2; i++)
    if (pr->outs[i] && !ms_cli_out_ok(pr->outs[i], "shift")) return -1;
  return ms_cli_signal() ? -1 : 0;
}

static int progress_hook(ms_world *w, void *user) {
  progress *pr = user;
  pr->done++;
  if (pr->dump && !shift_dump_rows(pr->dump, w)) return -1;
  if (pr->quiet) return 0;
  double f = pr->until > 0 ? ms_world_time(w) / pr->until
                           : (pr->steps > 0 ? (double)pr->done / (double)pr->steps : 1.0);
  /* the last step reaches f = 1 exactly (--until shortens it): the 100 % line closes the
   * progress (a bound of < 10 here once stopped it at 90 %) */
  int tenth = f >= 1.0 ? 10 : (int)(10.0 * f);
  if (tenth > pr->last) {
    double s = wall_since(&pr->t0);
    if (s >= pr->after)
      fprintf(stderr, "shift: %3d%%  t = %.6g s  %ld transitions  %.1f s\n", 10 * tenth,
              ms_world_time(w), ms_world_transitions(w), s);
    pr->last = tenth;
  }
  return 0;
}

/* Reads a module and an environment file and builds the MOB type Module into a new,
 * not yet finalised model that the program is then lowered into. */
static int load_natives(const char *module_path, const char *env_path, double step,
                        ms_mob_module **mod, ms_mob_env **env, ms_mob_system **sys,
                        ms_model **model) {
  ms_error err;
  ms_diags diags;
  ms_diags_init(&diags, 0);
  ms_mob_module_def md = ms_mob_module_def_default();
  ms_mob_env_def ed = ms_mob_env_def_default();
  int bad = ms_mob_module_read(module_path, &md, &diags, &err) != MS_OK ||
            ms_mob_env_read(env_path, &ed, &diags, &err) != MS_OK;
  ms_diags_print(&diags, stderr);
  if (bad && diags.count == 0) fprintf(stderr, "%s\n", err.message);
  ms_diags_free(&diags);
  if (bad) return -1;
  if (ms_mob_module_create(&md, mod, &err) != MS_OK || ms_mob_env_create(&ed, env, &err) != MS_OK ||
      !(*model = ms_model_create()) ||
      ms_mob_system_create_in(*model, *mod, *env, step, sys, &err) != MS_OK) {
    fprintf(stderr, "mobshift shift: %s\n", *model ? err.message : "out of memory");
    return -1;
  }
  return 0;
}

static void print_cid(FILE *out, const ms_world *w, ms_cid c) {
  if (ms_cid_is_nil(c) || !ms_world_is_alive(w, c)) fprintf(out, "nil");
  else fprintf(out, "%s:%ld", ms_type_name(ms_world_type_of(w, c)), ms_world_serial(w, c));
}

/* --final: every live component, its mode and values, one line each. */
static void print_final(FILE *out, ms_world *w, const ms_model *m) {
  fprintf(out, "t=%.17g transitions=%ld\n", ms_world_time(w), ms_world_transitions(w));
  int nt = ms_model_type_count(m);
  for (int i = 0; i < nt; i++) {
    const ms_type *t = ms_model_type_at((ms_model *)m, i);
    size_t n = ms_world_count(w, t);
    ms_cid *all = malloc((n ? n : 1) * sizeof *all);
    if (!all) {
      fprintf(stderr, "mobshift shift: out of memory printing the final state\n");
      return;
    }
    n = ms_world_components(w, t, all, n);
    for (size_t k = 0; k < n; k++) {
      ms_cid c = all[k];
      fprintf(out, "%s:%ld mode=%s", ms_type_name(t), ms_world_serial(w, c),
              ms_type_mode_name(t, ms_world_mode(w, c)));
      for (int v = 0; v < ms_type_var_count(t); v++) {
        const char *name = ms_type_var_name(t, v);
        if (!strncmp(name, "global ", 7)) continue; /* hidden copies of globals */
        fprintf(out, " %s=", name);
        switch (ms_type_var_kind(t, v)) {
          case MS_VAR_LINK: print_cid(out, w, ms_world_get_link(w, c, v)); break;
          case MS_VAR_SET: {
            fputc('{', out);
            for (size_t j = 0; j < ms_world_set_size(w, c, v); j++) {
              if (j) fputc(',', out);
              print_cid(out, w, ms_world_set_member(w, c, v, j));
            }
            fputc('}', out);
            break;
          }
          case MS_VAR_ARRAY: {
            fputc('[', out);
            for (size_t j = 0; j < ms_world_array_size(w, c, v); j++)
              fprintf(out, "%s%.10g", j ? "," : "", ms_world_array_get(w, c, v, j));
            fputc(']', out);
            break;
          }
          case MS_VAR_SYMBOL: {
            const char *sy = ms_model_symbol_name(m, (int)ms_world_get(w, c, v));
            fprintf(out, "%s", sy ? sy : "0");
            break;
          }
          default: fprintf(out, "%.10g", ms_world_get(w, c, v)); break;
        }
      }
      fputc('\n', out);
    }
    free(all);
  }
}

enum {
  SH_CHECK,
  SH_SUMMARY,
  SH_FINAL,
  SH_QUIET,
  SH_PROGRESS,
  SH_NO_CPP,
  SH_INCLUDE,
  SH_DEFINE,
  SH_CPP,
  SH_MAX_ERRORS,
  SH_LIB,
  SH_STEP,
  SH_UNTIL,
  SH_STEPS,
  SH_SEED,
  SH_SEMANTICS,
  SH_SWEEP,
  SH_TRACE,
  SH_MODULE,
  SH_ENV,
  SH_CODE,
  SH_CC,
  SH_EMIT_C,
  SH_DUMP,
  SH_DUMP_VARS,
  SH_DUMP_FORMAT
};

static const ms_cli_opt shift_opts[] = {{"--check", NULL, 0, SH_CHECK},
                                        {"--summary", NULL, 0, SH_SUMMARY},
                                        {"--final", NULL, 0, SH_FINAL},
                                        {"--quiet", NULL, 0, SH_QUIET},
                                        {"--progress", NULL, 0, SH_PROGRESS},
                                        {"--no-cpp", NULL, 0, SH_NO_CPP},
                                        {"-I", NULL, 1, SH_INCLUDE},
                                        {"-D", NULL, 1, SH_DEFINE},
                                        {"--cpp", NULL, 1, SH_CPP},
                                        {"--max-errors", NULL, 1, SH_MAX_ERRORS},
                                        {"--lib", NULL, 1, SH_LIB},
                                        {"--step", NULL, 1, SH_STEP},
                                        {"--until", NULL, 1, SH_UNTIL},
                                        {"--steps", NULL, 1, SH_STEPS},
                                        {"--seed", NULL, 1, SH_SEED},
                                        {"--semantics", NULL, 1, SH_SEMANTICS},
                                        {"--sweep", NULL, 1, SH_SWEEP},
                                        {"--trace", NULL, 1, SH_TRACE},
                                        {"--module", NULL, 1, SH_MODULE},
                                        {"--env", NULL, 1, SH_ENV},
                                        {"--code", NULL, 1, SH_CODE},
                                        {"--cc", NULL, 1, SH_CC},
                                        {"--emit-c", NULL, 1, SH_EMIT_C},
                                        {"--dump", NULL, 1, SH_DUMP},
                                        {"--dump-vars", NULL, 1, SH_DUMP_VARS},
                                        {"--dump-format", NULL, 1, SH_DUMP_FORMAT},
                                        {NULL, NULL, 0, 0}};

/* What the command line asks for. */
typedef struct shift_args {
  const char *file;
  int check, summary, final, quiet; /* quiet < 0: --progress */
  ms_shift_options opt;
  const char **incs, **defs, **libs; /* argc + 1 entries each */
  int n_inc, n_def, n_lib;
  double step, until; /* until < 0: not given */
  long steps;         /* < 0: not given */
  unsigned long long seed;
  ms_semantics sem;
  ms_sweep sweep;
  int code;
  const char *cc, *emit_c, *module_path, *env_path, *trace, *dump, *dump_vars;
  shift_dump_format dump_format;
} shift_args;

/* v, one of the n names, into *value (the index); 0 with a message naming opt. */
static int pick_word(const char *opt, const char *v, const char *const *names, int n,
                     int *value) {
  for (int i = 0; i < n; i++)
    if (!strcmp(v, names[i])) return *value = i, 1;
  fprintf(stderr, "mobshift shift: %s is %s%s%s%s%s, got '%s'\n", opt, names[0],
          n > 2 ? ", " : " or ", names[1], n > 2 ? " or " : "", n > 2 ? names[2] : "", v);
  return 0;
}

/* Numbers: --max-errors, --steps, --seed; 0 after a message. */
static int shift_number(shift_args *s, int id, const char *opt, const char *v) {
  long n;
  long lo = id == SH_MAX_ERRORS ? 1 : 0;
  long hi = id == SH_MAX_ERRORS ? 100000 : id == SH_STEPS ? MS_CLI_MAX_STEPS : 2147483647L;
  if (!ms_cli_parse_long("shift", opt, v, lo, hi, &n)) return 0;
  if (id == SH_MAX_ERRORS)
    s->opt.max_errors = (int)n;
  else if (id == SH_STEPS)
    s->steps = n;
  else
    s->seed = (unsigned long long)n;
  return 1;
}

/* Words: --semantics, --sweep, --code, --dump-format; 0 after a message. */
static int shift_word(shift_args *s, int id, const char *opt, const char *v) {
  static const char *const sems[] = {"shift", "located"},
                           *const sweeps[] = {"restart", "continue"},
                           *const codes[] = {"auto", "native", "bytecode"},
                           *const formats[] = {"auto", "wide", "long"};
  static const int code_values[] = {MS_SHIFT_NATIVE_AUTO, MS_SHIFT_NATIVE_ON,
                                    MS_SHIFT_NATIVE_OFF};
  static const shift_dump_format format_values[] = {SHIFT_DUMP_AUTO, SHIFT_DUMP_WIDE,
                                                    SHIFT_DUMP_LONG};
  int k;
  switch (id) {
    case SH_SEMANTICS:
      if (!pick_word(opt, v, sems, 2, &k)) return 0;
      s->sem = k ? MS_SEM_LOCATED : MS_SEM_SHIFT;
      return 1;
    case SH_SWEEP:
      if (!pick_word(opt, v, sweeps, 2, &k)) return 0;
      s->sweep = k ? MS_SWEEP_CONTINUE : MS_SWEEP_RESTART;
      return 1;
    case SH_CODE:
      if (!pick_word(opt, v, codes, 3, &k)) return 0;
      s->code = code_values[k];
      return 1;
    default:
      if (!pick_word(opt, v, formats, 3, &k)) return 0;
      s->dump_format = format_values[k];
      return 1;
  }
}

/* One option into s; 0 after a message (a usage error). */
static int shift_option(shift_args *s, int id, const char *opt, const char *v) {
  switch (id) {
    case SH_CHECK:
      s->check = 1;
      return 1;
    case SH_SUMMARY:
      s->summary = 1;
      return 1;
    case SH_FINAL:
      s->final = 1;
      return 1;
    case SH_QUIET:
      s->quiet = 1;
      return 1;
    case SH_PROGRESS:
      s->quiet = -1;
      return 1;
    case SH_NO_CPP:
      s->opt.preprocess = 0;
      return 1;
    case SH_INCLUDE:
      s->incs[s->n_inc++] = v;
      return 1;
    case SH_DEFINE:
      s->defs[s->n_def++] = v;
      return 1;
    case SH_CPP:
      s->opt.cpp = v;
      return 1;
    case SH_LIB:
      s->libs[s->n_lib++] = v;
      return 1;
    case SH_TRACE:
      s->trace = v;
      return 1;
    case SH_MODULE:
      s->module_path = v;
      return 1;
    case SH_ENV:
      s->env_path = v;
      return 1;
    case SH_DUMP:
      s->dump = v;
      return 1;
    case SH_DUMP_VARS:
      s->dump_vars = v;
      return 1;
    case SH_CC:
      s->cc = v;
      return 1;
    case SH_EMIT_C:
      if (!strcmp(v, "-"))
        return fprintf(stderr,
                       "mobshift shift: --emit-c needs a file (the C compiler reads "
                       "it), not '-'\n"),
               0;
      s->emit_c = v;
      return 1;
    case SH_STEP:
      return ms_cli_parse_duration("shift", opt, v, 1, &s->step);
    case SH_UNTIL:
      return ms_cli_parse_duration("shift", opt, v, 0, &s->until);
    case SH_MAX_ERRORS:
    case SH_STEPS:
    case SH_SEED:
      return shift_number(s, id, opt, v);
    default:
      return shift_word(s, id, opt, v);
  }
}

/* The command line into s; -1 to go on, else the exit status (0 after --help). */
static int shift_parse(int argc, char **argv, shift_args *s) {
  ms_cli_args a;
  ms_cli_args_init(&a, "shift", argc, argv, shift_opts);
  for (int id; (id = ms_cli_args_next(&a)) != MS_CLI_ARG_END;) {
    if (id == MS_CLI_ARG_HELP) return shift_usage(stdout), 0;
    if (id == MS_CLI_ARG_ERROR) return 2;
    if (id == MS_CLI_ARG_POSITIONAL) {
      if (s->file)
        return ms_cli_usage_error("shift", "only one file, got '%s' and '%s'", s->file,
                                  a.value);
      s->file = a.value;
    } else if (!shift_option(s, id, a.opt, a.value)) {
      return 2;
    }
  }
  if (!s->file) return shift_usage(stderr), 2;
  return -1;
}

int ms_cmd_shift(int argc, char **argv) {
  shift_args s = {.opt = ms_shift_options_default(),
                  .step = 0.05,
                  .until = -1.0,
                  .steps = -1,
                  .seed = 1,
                  .sem = MS_SEM_SHIFT,
                  .sweep = MS_SWEEP_RESTART,
                  .code = MS_SHIFT_NATIVE_AUTO,
                  .dump_format = SHIFT_DUMP_AUTO};
  s.incs = calloc((size_t)argc + 1, sizeof *s.incs);
  s.defs = calloc((size_t)argc + 1, sizeof *s.defs);
  s.libs = calloc((size_t)argc + 1, sizeof *s.libs);
  int rc = 2;
  if (!s.incs || !s.defs || !s.libs) {
    fprintf(stderr, "mobshift shift: out of memory\n");
    rc = 1;
  } else {
    rc = shift_parse(argc, argv, &s);
  }
  if (rc >= 0) {
    free(s.incs);
    free(s.defs);
    free(s.libs);
    return rc;
  }
  rc = 2;
  const char *file = s.file;
  int check = s.check, summary = s.summary, final = s.final, quiet = s.quiet;
  ms_shift_options opt = s.opt;
  const char **incs = s.incs, **defs = s.defs, **libs = s.libs;
  int n_inc = s.n_inc, n_def = s.n_def, n_lib = s.n_lib;
  double step = s.step, until = s.until;
  long steps = s.steps;
  unsigned long long seed = s.seed;
  ms_semantics sem = s.sem;
  ms_sweep sweep = s.sweep;
  int code = s.code;
  const char *cc = s.cc, *emit_c = s.emit_c;
  const char *module_path = s.module_path, *env_path = s.env_path;
  const char *trace = s.trace, *dump = s.dump, *dump_vars = s.dump_vars;
  ms_mob_module *mob_mod = NULL;
  ms_mob_env *mob_env = NULL;
  ms_mob_system *mob_sys = NULL;
  ms_model *natives = NULL;
  shift_dump *dumper = NULL;
  if (until >= 0 && steps >= 0) {
    fprintf(stderr, "mobshift shift: give --until or --steps, not both\n");
    goto done;
  }
  /* the run's length from user numbers, checked before anything runs */
  if (until >= 0 && !(until / step <= (double)MS_CLI_MAX_STEPS)) {
    fprintf(stderr, "mobshift shift: --until %.10g s at --step %.10g s is %.3g steps, more than "
            "the %ld a run may take\n", until, step, until / step, (long)MS_CLI_MAX_STEPS);
    goto done;
  }
  if (until < 0 && !((double)(steps >= 0 ? steps : 2000) * step <= MS_CLI_MAX_TIME)) {
    fprintf(stderr, "mobshift shift: %ld steps of %.10g s end past %g s\n",
            steps >= 0 ? steps : 2000L, step, MS_CLI_MAX_TIME);
    goto done;
  }
  ms_cli_signals_install("shift", NULL);
  /* until the first step a signal stops at once: the preprocessor and the C compiler
   * (children in their own process groups) die with this process, their files in a
   * private TMPDIR removed */
  ms_cli_signals_immediate(1);
  if (!ms_cli_tmpdir_make("shift")) {
    rc = 1;
    goto done;
  }
  opt.include_dirs = incs;
  opt.n_include_dirs = n_inc;
  opt.defines = defs;
  opt.n_defines = n_def;
  ms_shift_program *p = NULL;
  ms_error err;
  ms_error_clear(&err);
  if (!module_path != !env_path) {
    fprintf(stderr, "mobshift shift: --module and --env go together\n");
    goto done;
  }
  if (module_path && load_natives(module_path, env_path, step, &mob_mod, &mob_env, &mob_sys,
                                  &natives) != 0) {
    rc = 1;
    goto done;
  }
  opt.natives = natives;
  ms_status st = ms_shift_parse_file(file, &opt, &p, &err);
  for (int i = 0; i < ms_shift_program_diag_count(p); i++)
    fprintf(stderr, "%s\n", ms_shift_program_diag(p, i)->text);
  if (st == MS_ERR_PARSE || st == MS_ERR_TYPE) {
    int n = ms_shift_program_error_count(p);
    fprintf(stderr, "%s: %d error%s\n", file, n, n == 1 ? "" : "s");
    ms_shift_program_free(p);
    rc = 1;
    goto done;
  } else if (st != MS_OK) {
    if (ms_shift_program_diag_count(p) == 0) fprintf(stderr, "mobshift shift: %s\n", err.message);
    ms_shift_program_free(p);
    rc = 1; /* an unreadable file, no preprocessor: bad input, as for every command */
    goto done;
  }
  if (summary)
    printf("types=%d globals=%d functions=%d\n", ms_shift_program_type_count(p),
           ms_shift_program_global_count(p), ms_shift_program_function_count(p));
  if (check) {
    ms_shift_program_free(p);
    rc = 0;
    goto done;
  }
  ms_shift_lower_options lo = ms_shift_lower_options_default();
  lo.libs = libs;
  lo.n_libs = n_lib;
  lo.semantics = sem;
  lo.natives = natives;
  lo.native = code;
  lo.cc = cc;
  ms_cli_out ec;
  memset(&ec, 0, sizeof ec);
  if (emit_c) { /* the library writes PATH.part, renamed here once the build is done */
    if (!strcmp(emit_c, "-") || !ms_cli_out_open(&ec, "shift", emit_c)) {
      if (!strcmp(emit_c, "-")) fprintf(stderr, "mobshift shift: --emit-c needs a file\n");
      ms_shift_program_free(p);
      goto done;
    }
    lo.emit_c = ec.in_place ? ec.path : ec.tmp;
  }
  ms_shift_model *sm = NULL;
  st = ms_shift_lower(p, &lo, &sm, &err);
  if (st != MS_OK) { /* located messages as they are, others with the command's name */
    fprintf(stderr, "%s%s\n", st == MS_ERR_IO ? "mobshift shift: " : "", err.message);
    ms_cli_out_discard(&ec);
    ms_shift_program_free(p);
    rc = 1;
    goto done;
  }
  if (ec.f) {
    struct stat es;
    if (!ec.in_place && stat(ec.tmp, &es) == 0 && es.st_size == 0) { /* no native build: nothing emitted */
      fprintf(stderr, "mobshift shift: --emit-c: no native code was built; %s not written\n",
              emit_c);
      ms_cli_out_discard(&ec);
    } else if (!ms_cli_out_commit(&ec, "shift")) {
      ms_shift_model_free(sm);
      ms_shift_program_free(p);
      rc = 1;
      goto done;
    }
  }
  if (ms_shift_model_native_error(sm)[0])
    fprintf(stderr, "mobshift shift: note: running the bytecode (%s)\n",
            ms_shift_model_native_error(sm));
  ms_world_def wd = ms_world_def_default();
  wd.step = step;
  wd.seed = seed;
  wd.semantics = sem;
  wd.choice = MS_CHOICE_FIRST;
  wd.sweep = sweep;
  ms_cli_out tf, df;
  memset(&tf, 0, sizeof tf);
  memset(&df, 0, sizeof df);
  ms_world *w = NULL;
  rc = 1;
  ms_cli_signals_immediate(0); /* from here on a signal stops at a step boundary */
  if ((trace && !ms_cli_out_open(&tf, "shift", trace)) ||
      (dump && !ms_cli_out_open(&df, "shift", dump))) {
    rc = 1;
    goto run_done;
  }
  /* the world runs its global setup at creation: traces start with the first step */
  w = ms_world_create(ms_shift_model_kernel(sm), &wd, &err);
  if (!w) {
    fprintf(stderr, "%s\n", err.message);
    goto run_done;
  }
  if (tf.f) ms_world_trace_transitions(w, tf.f);
  /* the dump starts at t = 0, after the global setup */
  if (df.f &&
      !(dumper = shift_dump_open(ms_shift_model_kernel(sm), df.f, dump_vars, s.dump_format))) {
    rc = 2;
    goto run_done;
  }
  if (dumper && !shift_dump_rows(dumper, w)) goto run_done;
  progress pr = {until,
                 steps >= 0 ? steps : 2000,
                 0,
                 0,
                 quiet < 0 ? 0.0 : 1.0,
                 quiet > 0,
                 {0, 0},
                 {tf.f ? &tf : NULL, df.f ? &df : NULL},
                 dumper};
  clock_gettime(CLOCK_MONOTONIC, &pr.t0);
  ms_hooks hk = {boundary_hook, progress_hook, NULL, NULL, &pr};
  ms_world_set_hooks(w, &hk);
  st = until >= 0 ? ms_world_run_until(w, until) : ms_world_run_steps(w, steps >= 0 ? steps : 2000);
  int write_failed = !ms_cli_out_ok(&tf, "shift") || !ms_cli_out_ok(&df, "shift");
  if (write_failed) {
    rc = 1; /* said by ms_cli_out_ok; the files are removed below */
  } else if (ms_cli_signal()) {
    rc = ms_cli_stopped("shift", ms_world_time(w), pr.done, until >= 0 ? -1 : pr.steps);
  } else if (st != MS_OK) {
    fprintf(stderr, "mobshift shift: %s\n", ms_world_error(w));
    rc = 1;
  } else {
    rc = 0;
  }
  if (final && !write_failed) print_final(stdout, w, ms_shift_model_kernel(sm));
  /* complete records are kept (a normal end, a signal, a run-time error of the model);
   * a file with a failed write is removed */
  if (!write_failed && (!ms_cli_out_commit(&tf, "shift") || !ms_cli_out_commit(&df, "shift")))
    rc = rc ? rc : 1;
run_done:
  if (w) {
    ms_world_trace_transitions(w, NULL);
  }
  ms_world_free(w);
  ms_cli_out_discard(&tf);
  ms_cli_out_discard(&df);
  shift_dump_free(dumper);
  ms_shift_model_free(sm);
  ms_shift_program_free(p);
done:
  ms_cli_signals_immediate(0);
  ms_cli_tmpdir_remove();
  ms_mob_system_free(mob_sys);
  ms_mob_env_free(mob_env);
  ms_mob_module_free(mob_mod);
  ms_model_free(natives);
  free(incs);
  free(defs);
  free(libs);
  return rc;
}
