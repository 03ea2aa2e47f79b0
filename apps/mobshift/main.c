/* mobshift — command-line entry point: dispatches to sub-commands. */
#include <signal.h>
#include <stdio.h>
#include <string.h>

#include "commands.h"
#include "data_dir.h"
#include "ms_build_info.h"

/* mobshift version / --version: the version, then the build (commit, type, compiler,
 * options: no date, so a rebuild of one commit gives the same bits) and the shipped
 * data the binary finds (data_dir.h). The first line is what help2man reads. */
static void print_version(void) {
  const char *data = ms_cli_data_dir();
  printf(
      "mobshift %s\n"
      "commit:   %s\n"
      "build:    %s, %s, %s\n"
      "data:     %s\n",
      MS_VERSION, MS_BUILD_COMMIT, MS_BUILD_TYPE, MS_BUILD_COMPILER, MS_BUILD_OPTIONS,
      data ? data : "(none found: set MOBSHIFT_DATA_DIR)");
}

static int cmd_version(int argc, char **argv) {
  if (argc == 2 && (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h"))) {
    printf(
        "usage: mobshift version\n"
        "       mobshift --version\n\n"
        "Prints the version, the commit it is built from (git describe), the build type,\n"
        "the compiler and options, and the folder of the shipped data (models/) this\n"
        "binary finds: $MOBSHIFT_DATA_DIR, else ../share/mobshift beside the binary (an\n"
        "installed tree, wherever it is moved), else the source tree it was built from.\n"
        "Input files (.yaml, .hs) not found as given are looked for there "
        "(docs/install.md).\n\n"
        "  -h, --help  this help\n\n"
        "exit status: 0 ok, 1 standard output could not be written, 2 usage error\n");
    return 0;
  }
  if (argc > 1) {
    fprintf(stderr,
            "mobshift version: unexpected argument '%s' (see mobshift version --help)\n",
            argv[1]);
    return 2;
  }
  print_version();
  return 0;
}

static const ms_cli_command commands[] = {
    {"version", "print the version", cmd_version},
    {"hydro", "inspect WAMIT hydrodynamic data (info)", ms_cmd_hydro},
    {"check", "validate configuration files against their schemas", ms_cmd_check},
    {"shift", "read, check and run a SHIFT specification", ms_cmd_shift},
    {"simulate", "simulate one MOB module in an environment", ms_cmd_simulate},
    {"run", "one module on dynamic positioning under a scenario", ms_cmd_run},
    {"plan", "run a test plan on worker processes into a results store", ms_cmd_plan},
    {"export", "write a recorded case's time series from a results store", ms_cmd_export},
    {"report", "an HTML report (tables, gnuplot plots) of a results store", ms_cmd_report},
    {"capability", "DP capability polar of a module (Level 1, static balance)", ms_cmd_capability},
    {"plot", "the standard gnuplot figures of a run directory", ms_cmd_plot},
    {"view", "one self-contained HTML file animating a run (top view, strip)", ms_cmd_view},
};
static const int n_commands = (int)(sizeof commands / sizeof commands[0]);

static void usage(FILE *out) {
  fprintf(out,
          "usage: mobshift COMMAND [ARGS...]\n"
          "       mobshift COMMAND --help\n\n"
          "Simulation and evaluation of dynamic positioning for a Mobile Offshore Base.\n\n"
          "commands:\n");
  for (int i = 0; i < n_commands; i++)
    fprintf(out, "  %-12s %s\n", commands[i].name, commands[i].summary);
  fprintf(out,
          "\nmobshift --version prints the version.\n\n"
          "options of every command: --opt value or --opt=value; times as durations (90,\n"
          "90s, 10min, 1h30min, 500ms); '-' is standard output where a file is written.\n\n"
          "exit status of every command: 0 ok; 1 a bad file, a failed run or a write error\n"
          "(the file named, standard output included); 2 a usage error; 128+N a run stopped\n"
          "by signal N (SIGHUP 129, SIGINT 130, SIGTERM 143) at a step boundary, its files\n"
          "holding complete records up to the time said on stderr. See docs/cli.md.\n");
}

/* Every command's standard output is checked once more at the end: a full disk or a
 * closed pipe is an error naming standard output and a non-zero exit, never exit 0. */
static int finish(const char *cmd, int rc) {
  if (rc == 0 && !ms_cli_stdout_close(cmd)) rc = 1; /* a failed command said its error */
  return rc;
}

int main(int argc, char **argv) {
  /* a closed pipe is a write error (EPIPE) said by the command, not a silent death */
  signal(SIGPIPE, SIG_IGN);
  if (argc < 2) {
    usage(stderr);
    return 2;
  }
  if (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h") || !strcmp(argv[1], "help")) {
    usage(stdout);
    return finish("--help", 0);
  }
  if (!strcmp(argv[1], "--version")) {
    print_version();
    return finish("--version", 0);
  }
  /* input files not in the current directory are looked for in the shipped data */
  ms_cli_find_inputs(argc - 1, argv + 1);
  for (int i = 0; i < n_commands; i++)
    if (!strcmp(argv[1], commands[i].name))
      return finish(commands[i].name, commands[i].run(argc - 1, argv + 1));
  fprintf(stderr, "mobshift: unknown command '%s' (see mobshift --help)\n", argv[1]);
  return 2;
}
