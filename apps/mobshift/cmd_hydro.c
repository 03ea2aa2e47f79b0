/* mobshift hydro: inspect WAMIT hydrodynamic data as mobshift reads it. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <mobshift/hydro.h>

#include "commands.h"

#define HYDRO_CLI_MAX_PERIODS 64
#define HYDRO_CLI_PI 3.14159265358979323846

static void hydro_usage(FILE *out) {
  fprintf(out,
          "usage: mobshift hydro info FILE_OR_DIR [--scale LAMBDA] [--rho R] [--g G]\n"
          "                            [--ulen L] [--period T]... [--json]\n"
          "\n"
          "Reads a WAMIT run and prints what mobshift takes from it, in SI units.\n"
          "\n"
          "FILE_OR_DIR is a directory holding one WAMIT run, a file stem (dir/semisub\n"
          "reads dir/semisub.1 .3 .4 .9 (or .8) .hst .frc .gdf, those present) or one\n"
          "file with a WAMIT extension, read alone.\n"
          "Files: .1 added mass and damping (period -1 = omega 0, period 0 = omega inf),\n"
          ".3 exciting force (Haskind), .4 motion RAO, .9/.8 mean drift force, .hst\n"
          "hydrostatic restoring, .frc rigid-body mass matrix (alternative form 2),\n"
          ".gdf ULEN and symmetry flags. Headings 0..180 deg of a hull symmetric about\n"
          "the x-z plane (ISY = 1 in the .gdf) are mirrored to (-180, 180] deg.\n"
          "Axes: WAMIT body axes, x forward, y to port, z up; DOF 1..6 = surge, sway,\n"
          "heave, roll, pitch, yaw. Matrix units: [kg, kg m, kg m^2] for added mass and\n"
          "mass, [N s/m, N s, N m s] for damping, [N/m, N, N m] for restoring, for\n"
          "(translation, translation), (translation, rotation), (rotation, rotation).\n"
          "\n"
          "options:\n"
          "  --scale LAMBDA  Froude-scale the data to full scale = LAMBDA x model\n"
          "                  (lengths x LAMBDA, periods x sqrt(LAMBDA), masses x\n"
          "                  LAMBDA^3); default 1\n"
          "  --rho R         water density [kg/m^3] used to dimensionalise; default 1025\n"
          "  --g G           gravity [m/s^2]; default 9.81\n"
          "  --ulen L        WAMIT length scale ULEN [m]; default: from the .gdf, else 1\n"
          "  --period T      also print added mass and damping interpolated at period T:\n"
          "                  seconds or 12s, 500ms (after scaling); repeatable (up to %d)\n"
          "  --json          print one JSON object instead of text: rho, g, ulen, scale,\n"
          "                  periods_s (ascending), omega_rad_s (the same order: element i\n"
          "                  is the frequency of period i), frequencies (the pairs, as\n"
          "                  {\"period_s\": T, \"omega_rad_s\": w}), headings_deg,\n"
          "                  added_mass_zero_frequency, added_mass_infinite_frequency,\n"
          "                  restoring, mass (6x6 arrays, or null), at_periods\n"
          "  -h, --help      this help\n"
          "\n"
          "Values that would make a printed figure non-finite (an extreme --scale, --rho,\n"
          "--g, --ulen or --period) are refused with a message naming the figure, so the\n"
          "text and the JSON hold finite numbers only and the JSON always parses.\n"
          "exit status: 0 ok; 1 the data could not be read, a figure would not be finite,\n"
          "or standard output could not be written; 2 usage error.\n"
          "Every option also as --opt=value.\n"
          "example: mobshift hydro info models/hydro/semisub/semisub --scale 2.6087\n",
          HYDRO_CLI_MAX_PERIODS);
}

static int parse_pos(const char *opt, const char *s, double *v) {
  double x = NAN;
  if (!ms_cli_parse_double("hydro", opt, s, &x)) return 0;
  if (!(x > 0)) {
    fprintf(stderr, "mobshift hydro: %s needs a finite positive number, got '%s'\n", opt,
            s ? s : "");
    return 0;
  }
  *v = x;
  return 1;
}

/* The first non-finite of n values, or -1. */
static int non_finite_at(const double *v, int n) {
  for (int i = 0; i < n; i++)
    if (!isfinite(v[i])) return i;
  return -1;
}

/* Every figure print_json and print_text would print is finite; else a message naming
 * the first one that is not, and 0. Checked before anything is printed, so a refused
 * run prints nothing on stdout (never half a JSON object). */
static int check_finite(const ms_hydro *h, const double *periods, int n_periods) {
  const char *what = NULL;
  char buf[128];
  const double head[4] = {h->rho, h->g, h->ulen, h->scale};
  if (non_finite_at(head, 4) >= 0) what = "rho, g, ulen or the scale";
  for (int i = 0; !what && i < h->n_freq; i++)
    if (!isfinite(h->omega[i]) || !(h->omega[i] > 0) || !isfinite(2 * HYDRO_CLI_PI / h->omega[i]))
      snprintf(buf, sizeof buf, "frequency %d (omega %g rad/s)", i + 1, h->omega[i]), what = buf;
  for (int i = 0; !what && i < h->n_head; i++)
    if (!isfinite(h->heading[i] * 180.0 / HYDRO_CLI_PI)) what = "a heading";
  const struct {
    const char *name;
    const double *m;
    int present;
  } mats[] = {{"the mass matrix", h->mass, h->has_mass},
              {"the zero-frequency added mass", h->added_mass_zero, h->has_zero_frequency},
              {"the infinite-frequency added mass", h->added_mass_infinite,
               h->has_infinite_frequency},
              {"the restoring matrix", h->restoring, 1}};
  for (size_t k = 0; !what && k < sizeof mats / sizeof mats[0]; k++)
    if (mats[k].present && non_finite_at(mats[k].m, 36) >= 0) what = mats[k].name;
  double a[36], b[36];
  if (!what) {
    ms_hydro_added_mass_at(h, 0.0, a);
    if (non_finite_at(a, 36) >= 0) what = "the added mass at omega = 0";
  }
  for (int k = 0; !what && k < n_periods; k++) {
    double w = 2 * HYDRO_CLI_PI / periods[k];
    if (isfinite(w) && w > 0) {
      ms_hydro_added_mass_at(h, w, a);
      ms_hydro_damping_at(h, w, b);
    }
    if (!isfinite(w) || !(w > 0) || non_finite_at(a, 36) >= 0 || non_finite_at(b, 36) >= 0)
      snprintf(buf, sizeof buf, "the added mass or damping at --period %g s (omega %g rad/s)",
               periods[k], w),
          what = buf;
  }
  if (!what) return 1;
  fprintf(stderr,
          "mobshift hydro: %s would not be finite with these --scale, --rho, --g, --ulen and "
          "--period values (scale %g, rho %g kg/m^3, g %g m/s^2, ulen %g m)\n",
          what, h->scale, h->rho, h->g, h->ulen);
  return 0;
}

/* Prints -0 (as written in some WAMIT inputs) as 0. */
static double unsigned_zero(double v) { return v == 0 ? 0.0 : v; }

static void print_mat_text(const char *title, const double *m) {
  printf("%s\n", title);
  for (int i = 0; i < 6; i++) {
    printf("  ");
    for (int j = 0; j < 6; j++) printf(" %12.4e", unsigned_zero(m[6 * i + j]));
    printf("\n");
  }
}

static void print_mat_json(const char *key, const double *m, int present, int last) {
  printf("  \"%s\": ", key);
  if (!present) {
    printf("null%s\n", last ? "" : ",");
    return;
  }
  printf("[");
  for (int i = 0; i < 6; i++) {
    printf("%s[", i ? ", " : "");
    for (int j = 0; j < 6; j++) printf("%s%.10g", j ? ", " : "", unsigned_zero(m[6 * i + j]));
    printf("]");
  }
  printf("]%s\n", last ? "" : ",");
}

/* The length of the valid UTF-8 sequence at s (1-4), or 0 (RFC 3629: no overlong forms,
 * no surrogates, nothing above U+10FFFF). */
static int utf8_length(const unsigned char *s) {
  int n = s[0] < 0x80 ? 1 : (s[0] & 0xe0) == 0xc0 ? 2 : (s[0] & 0xf0) == 0xe0 ? 3
                        : (s[0] & 0xf8) == 0xf0 ? 4 : 0;
  for (int i = 1; i < n; i++)
    if ((s[i] & 0xc0) != 0x80) return 0;
  if (n == 2 && s[0] < 0xc2) return 0;
  if (n == 3 && ((s[0] == 0xe0 && s[1] < 0xa0) || (s[0] == 0xed && s[1] >= 0xa0))) return 0;
  if (n == 4 && ((s[0] == 0xf0 && s[1] < 0x90) || s[0] > 0xf4 || (s[0] == 0xf4 && s[1] >= 0x90)))
    return 0;
  return n;
}

/* A JSON string: quotes, backslashes and control characters escaped, a byte that is not
 * part of valid UTF-8 (a path is any bytes) written as U+FFFD, so the JSON parses. */
static void print_json_string(const char *str) {
  const unsigned char *s = (const unsigned char *)str;
  putchar('"');
  while (*s) {
    int n = utf8_length(s);
    if (n == 0) {
      printf("\\ufffd");
      s++;
    } else if (*s == '"' || *s == '\\') {
      printf("\\%c", *s++);
    } else if (*s < 0x20) {
      printf("\\u%04x", *s++);
    } else {
      fwrite(s, 1, (size_t)n, stdout);
      s += n;
    }
  }
  putchar('"');
}

static void print_json(const ms_hydro *h, const char *path, const double *periods,
                       int n_periods) {
  printf("{\n  \"path\": ");
  print_json_string(path);
  printf(",\n  \"rho\": %.10g,\n  \"g\": %.10g,\n  \"ulen\": %.10g,\n  \"scale\": %.10g,\n",
         h->rho, h->g, h->ulen, h->scale);
  /* ascending periods; omega_rad_s[i] is the frequency of periods_s[i], and frequencies
   * holds each pair as one object (a table for pandas.DataFrame) */
  printf("  \"periods_s\": [");
  for (int i = h->n_freq - 1; i >= 0; i--)
    printf("%s%.10g", i < h->n_freq - 1 ? ", " : "", 2 * HYDRO_CLI_PI / h->omega[i]);
  printf("],\n  \"omega_rad_s\": [");
  for (int i = h->n_freq - 1; i >= 0; i--)
    printf("%s%.10g", i < h->n_freq - 1 ? ", " : "", h->omega[i]);
  printf("],\n  \"frequencies\": [");
  for (int i = h->n_freq - 1; i >= 0; i--)
    printf("%s{\"period_s\": %.10g, \"omega_rad_s\": %.10g}", i < h->n_freq - 1 ? ", " : "",
           2 * HYDRO_CLI_PI / h->omega[i], h->omega[i]);
  printf("],\n  \"headings_deg\": [");
  for (int i = 0; i < h->n_head; i++)
    printf("%s%.10g", i ? ", " : "", h->heading[i] * 180.0 / HYDRO_CLI_PI);
  printf("],\n");
  printf("  \"has_exciting\": %s,\n  \"has_rao\": %s,\n  \"drift_source\": %d,\n",
         h->exciting.present ? "true" : "false", h->rao.present ? "true" : "false",
         h->drift_source);
  printf("  \"mirrored_xz\": %s,\n", h->mirrored ? "true" : "false");
  print_mat_json("added_mass_zero_frequency", h->added_mass_zero, h->has_zero_frequency, 0);
  print_mat_json("added_mass_infinite_frequency", h->added_mass_infinite,
                 h->has_infinite_frequency, 0);
  print_mat_json("restoring", h->restoring, h->has_restoring, 0);
  print_mat_json("mass", h->mass, h->has_mass, 0);
  printf("  \"at_periods\": [");
  for (int k = 0; k < n_periods; k++) {
    double w = 2 * HYDRO_CLI_PI / periods[k], a[36], b[36];
    ms_hydro_added_mass_at(h, w, a);
    ms_hydro_damping_at(h, w, b);
    printf("%s{\"period_s\": %.10g, \"omega_rad_s\": %.10g,\n", k ? ",\n    " : "\n    ",
           periods[k], w);
    print_mat_json("added_mass", a, 1, 0);
    print_mat_json("damping", b, 1, 1);
    printf("    }");
  }
  printf("%s]\n}\n", n_periods ? "\n  " : "");
}

static void print_text(const ms_hydro *h, const char *path, const double *periods,
                       int n_periods) {
  printf("WAMIT run %s\n", path);
  printf("  rho %g kg/m^3, g %g m/s^2, ULEN %g m, Froude scale %g\n", h->rho, h->g, h->ulen,
         h->scale);
  printf("  read:%s%s%s%s%s%s\n",
         h->n_freq || h->has_zero_frequency ? " added-mass/damping(.1)" : "",
         h->exciting.present ? " exciting(.3)" : "", h->rao.present ? " RAO(.4)" : "",
         h->drift_source == 9   ? " drift(.9)"
         : h->drift_source == 8 ? " drift(.8)"
                                : "",
         h->has_restoring ? " restoring(.hst)" : "", h->has_mass ? " mass(.frc)" : "");
  printf("  symmetry planes:%s%s%s\n", h->symmetric_xz ? " x-z" : "",
         h->symmetric_yz ? " y-z" : "", h->symmetric_xz || h->symmetric_yz ? "" : " none");
  printf(
      "  axes: WAMIT body axes (x forward, y port, z up); DOF surge sway heave roll "
      "pitch yaw\n");
  printf("periods [s] (%d finite%s%s):", h->n_freq,
         h->has_zero_frequency ? ", plus infinite period = omega 0" : "",
         h->has_infinite_frequency ? ", plus zero period = omega inf" : "");
  for (int i = h->n_freq - 1; i >= 0; i--) printf(" %.4g", 2 * HYDRO_CLI_PI / h->omega[i]);
  printf("\nheadings [deg] (%d%s):", h->n_head,
         h->mirrored ? ", mirrored about the x-z plane" : "");
  for (int i = 0; i < h->n_head; i++) printf(" %.4g", h->heading[i] * 180.0 / HYDRO_CLI_PI);
  printf("\n");
  if (h->has_mass) print_mat_text("rigid-body mass [kg, kg m, kg m^2]:", h->mass);
  if (h->has_zero_frequency)
    print_mat_text("added mass at omega = 0 [kg, kg m, kg m^2]:", h->added_mass_zero);
  if (h->has_infinite_frequency)
    print_mat_text("added mass at omega = inf [kg, kg m, kg m^2]:", h->added_mass_infinite);
  if (h->has_restoring) print_mat_text("restoring [N/m, N, N m]:", h->restoring);
  for (int k = 0; k < n_periods; k++) {
    double w = 2 * HYDRO_CLI_PI / periods[k], a[36], b[36];
    ms_hydro_added_mass_at(h, w, a);
    ms_hydro_damping_at(h, w, b);
    printf("at period %g s (omega %.6g rad/s):\n", periods[k], w);
    print_mat_text(" added mass [kg, kg m, kg m^2]:", a);
    print_mat_text(" damping [N s/m, N s, N m s]:", b);
  }
  double a0[36];
  ms_hydro_added_mass_at(h, 0.0, a0);
  printf("main figures: A11(0) %.4e kg, A22(0) %.4e kg, A66(0) %.4e kg m^2, C33 %.4e N/m",
         a0[0], a0[7], a0[35], h->restoring[14]);
  if (h->has_mass) printf(", mass %.4e kg", h->mass[0]);
  printf("\n");
}

enum { HY_JSON, HY_SCALE, HY_RHO, HY_G, HY_ULEN, HY_PERIOD };

static const ms_cli_opt hydro_opts[] = {{"--json", NULL, 0, HY_JSON},
                                        {"--scale", NULL, 1, HY_SCALE},
                                        {"--rho", NULL, 1, HY_RHO},
                                        {"--g", NULL, 1, HY_G},
                                        {"--ulen", NULL, 1, HY_ULEN},
                                        {"--period", NULL, 1, HY_PERIOD},
                                        {NULL, NULL, 0, 0}};

typedef struct hydro_args {
  const char *path;
  double scale, rho, g, ulen;
  double periods[HYDRO_CLI_MAX_PERIODS];
  int n_periods, json;
} hydro_args;

/* One option into h; 0 after a message (a usage error). */
static int hydro_option(hydro_args *h, int id, const char *opt, const char *v) {
  switch (id) {
    case HY_JSON:
      h->json = 1;
      return 1;
    case HY_SCALE:
      return parse_pos(opt, v, &h->scale);
    case HY_RHO:
      return parse_pos(opt, v, &h->rho);
    case HY_G:
      return parse_pos(opt, v, &h->g);
    case HY_ULEN:
      return parse_pos(opt, v, &h->ulen);
    default:
      if (h->n_periods == HYDRO_CLI_MAX_PERIODS) {
        fprintf(stderr, "mobshift hydro: at most %d --period options\n", HYDRO_CLI_MAX_PERIODS);
        return 0;
      }
      /* a period is a time: 10, 10s, 500ms; a bare number keeps the strict rules */
      return ms_cli_parse_duration("hydro", opt, v, 1, &h->periods[h->n_periods++]);
  }
}

/* hydro info's arguments (argv[0] is "info"); -1 to go on, else the exit status. */
static int hydro_parse(int argc, char **argv, hydro_args *h) {
  ms_cli_args a;
  ms_cli_args_init(&a, "hydro", argc, argv, hydro_opts);
  for (int id; (id = ms_cli_args_next(&a)) != MS_CLI_ARG_END;) {
    if (id == MS_CLI_ARG_HELP) return hydro_usage(stdout), 0;
    if (id == MS_CLI_ARG_ERROR) return 2;
    if (id == MS_CLI_ARG_POSITIONAL) {
      if (h->path)
        return ms_cli_usage_error("hydro", "more than one path given ('%s', '%s')", h->path,
                                  a.value);
      h->path = a.value;
    } else if (!hydro_option(h, id, a.opt, a.value)) {
      return 2;
    }
  }
  if (!h->path) {
    fprintf(stderr, "mobshift hydro info: missing FILE_OR_DIR\n");
    return hydro_usage(stderr), 2;
  }
  return -1;
}

int ms_cmd_hydro(int argc, char **argv) {
  if (argc >= 2 && (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h"))) {
    hydro_usage(stdout);
    return 0;
  }
  if (argc < 2 || strcmp(argv[1], "info")) {
    if (argc >= 2) fprintf(stderr, "mobshift hydro: unknown sub-command '%s'\n", argv[1]);
    hydro_usage(stderr);
    return 2;
  }
  hydro_args ha = {.scale = 1.0, .rho = 1025.0, .g = 9.81, .ulen = 0.0};
  int rc = hydro_parse(argc - 1, argv + 1, &ha);
  if (rc >= 0) return rc;
  const char *path = ha.path;
  double scale = ha.scale, rho = ha.rho, g = ha.g, ulen = ha.ulen;
  const double *periods = ha.periods;
  int n_periods = ha.n_periods, json = ha.json;
  ms_hydro h;
  ms_error err;
  ms_error_clear(&err);
  if (ms_hydro_load(&h, path, rho, g, ulen, &err) != MS_OK) {
    fprintf(stderr, "mobshift hydro: %s\n", err.message);
    return 1;
  }
  if (scale != 1.0 && ms_hydro_scale(&h, scale, &err) != MS_OK) {
    fprintf(stderr, "mobshift hydro: %s\n", err.message);
    ms_hydro_free(&h);
    return 1;
  }
  if (!check_finite(&h, periods, n_periods)) {
    ms_hydro_free(&h);
    return 1;
  }
  if (json)
    print_json(&h, path, periods, n_periods);
  else
    print_text(&h, path, periods, n_periods);
  ms_hydro_free(&h);
  return ms_cli_stdout_close("hydro") ? 0 : 1;
}
