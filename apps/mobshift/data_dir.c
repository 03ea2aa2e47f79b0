/* Where the shipped data is: relative to the running binary (an installed tree can be
 * moved), else the source tree it was built from; and input files given by a name that
 * is not in the current directory found there. */
#define _XOPEN_SOURCE 700 /* realpath */
#include "data_dir.h"

#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#ifndef MS_DATA_REL /* from the bin folder to the data folder, set by CMake */
#define MS_DATA_REL "../share/mobshift"
#endif

#define DATA_PATH_MAX 1024
/* Arguments rewritten at most by one command line (more are left as typed). */
#define MAX_FOUND 32

static int is_dir(const char *path) {
  struct stat st;
  return stat(path, &st) == 0 && S_ISDIR(st.st_mode);
}

static int exists(const char *path) {
  struct stat st;
  return stat(path, &st) == 0;
}

/* dir holds models/: it is a data folder. */
static int holds_models(const char *dir) {
  char p[DATA_PATH_MAX];
  int k = snprintf(p, sizeof p, "%s/models", dir);
  return k > 0 && k < (int)sizeof p && is_dir(p);
}

/* The canonical name of the data folder beside the running binary, or 0. */
static int beside_binary(char *out) {
  char exe[DATA_PATH_MAX];
  ssize_t k = readlink("/proc/self/exe", exe, sizeof exe - 1);
  if (k <= 0 || k >= (ssize_t)sizeof exe - 1) return 0;
  exe[k] = '\0';
  char *slash = strrchr(exe, '/');
  if (!slash) return 0;
  *slash = '\0';
  char joined[DATA_PATH_MAX];
  int n = MS_DATA_REL[0] == '/' ? snprintf(joined, sizeof joined, "%s", MS_DATA_REL)
                                : snprintf(joined, sizeof joined, "%s/%s", exe, MS_DATA_REL);
  if (n <= 0 || n >= (int)sizeof joined || !holds_models(joined)) return 0;
  char real[PATH_MAX];
  if (!realpath(joined, real) || strlen(real) >= DATA_PATH_MAX) return 0;
  strcpy(out, real);
  return 1;
}

const char *ms_cli_data_dir(void) {
  static char dir[DATA_PATH_MAX];
  static int state; /* 0 not looked for, 1 found, -1 none */
  if (state) return state > 0 ? dir : NULL;
  state = -1;
  const char *env = getenv("MOBSHIFT_DATA_DIR");
  if (env && *env && strlen(env) < sizeof dir) {
    strcpy(dir, env);
    state = 1;
  } else if (beside_binary(dir)) {
    state = 1;
  }
#ifdef MS_SOURCE_DIR
  else if (holds_models(MS_SOURCE_DIR) && strlen(MS_SOURCE_DIR) < sizeof dir) {
    strcpy(dir, MS_SOURCE_DIR);
    state = 1;
  }
#endif
  return state > 0 ? dir : NULL;
}

static int is_input_name(const char *path) {
  static const char *const exts[] = {".yaml", ".yml", ".hs"};
  size_t n = strlen(path);
  for (size_t i = 0; i < sizeof exts / sizeof exts[0]; i++) {
    size_t e = strlen(exts[i]);
    if (n > e && !strcmp(path + n - e, exts[i])) return 1;
  }
  return 0;
}

/* dir/sub/path into buf when it exists (sub may be ""). */
static int try_under(const char *dir, const char *sub, const char *path, char *buf, size_t n) {
  int k = snprintf(buf, n, "%s/%s%s%s", dir, sub, *sub ? "/" : "", path);
  return k > 0 && (size_t)k < n && exists(buf);
}

const char *ms_cli_find_input(const char *path, char *buf, size_t n) {
  if (!path[0] || path[0] == '/' || !is_input_name(path) || exists(path)) return path;
  const char *data = ms_cli_data_dir();
  if (!data) return path;
  if (try_under(data, "", path, buf, n)) return buf;
  if (strchr(path, '/')) return path; /* bare names only below */
  static const char *const subs[] = {"models/mob", "models/plans", "models/shift"};
  for (size_t i = 0; i < sizeof subs / sizeof subs[0]; i++)
    if (try_under(data, subs[i], path, buf, n)) return buf;
  return path;
}

void ms_cli_find_inputs(int argc, char **argv) {
  static char found[MAX_FOUND][DATA_PATH_MAX];
  int used = 0;
  for (int i = 1; i < argc && used < MAX_FOUND; i++) {
    const char *arg = argv[i];
    const char *eq = NULL;
    if (arg[0] == '-') { /* an option: only --opt=VALUE holds a value */
      if (arg[1] != '-' || !(eq = strchr(arg, '='))) continue;
    }
    const char *value = eq ? eq + 1 : arg;
    char path[DATA_PATH_MAX];
    const char *p = ms_cli_find_input(value, path, sizeof path);
    if (p == value) continue;
    size_t head = eq ? (size_t)(eq + 1 - arg) : 0;
    int k = snprintf(found[used], sizeof found[used], "%.*s%s", (int)head, arg, p);
    if (k <= 0 || k >= (int)sizeof found[used]) continue;
    argv[i] = found[used++];
  }
}
