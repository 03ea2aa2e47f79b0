/* mobshift — seeing a run: the outputs of `mobshift run` and `mobshift simulate` read
 * back (the CSV tables with units in their headers, the transition log), the motion
 * spectra estimated from a time series (Welch) beside the spectral prediction from the
 * hull's RAOs and the sea spectrum, and the gnuplot script of a run's standard figures.
 * Used by `mobshift plot` and `mobshift view` (docs/plot.md, docs/view.md); the report
 * may reuse them. The library never runs gnuplot: it writes the script and the data a
 * caller hands to it. */
#ifndef MOBSHIFT_EVAL_PLOT_H
#define MOBSHIFT_EVAL_PLOT_H

#include <mobshift/eval_report.h>
#include <mobshift/mob.h>
#include <mobshift/status.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ------------------------------------------------------------- run tables -- */

/* A numeric CSV table: a header of names with their unit ("x[m]"), then rows of
 * numbers, every row with the header's number of fields. */
typedef struct ms_run_table {
  int n_cols;
  long n_rows;
  char **names; /* [n_cols] header fields as written, unit included */
  double *data; /* [n_rows * n_cols], row-major */
} ms_run_table;

/* Reads path into t (t need not be initialised). A field that is not a number, a row
 * with another count of fields or an empty file: MS_ERR_PARSE with
 * "path:line:col: message". Free with ms_run_table_free. */
ms_status ms_run_table_read(const char *path, ms_run_table *t, ms_error *err);
/* Frees what t holds; t may be NULL. */
void ms_run_table_free(ms_run_table *t);
/* The index of the column whose name without its unit is name ("x" finds "x[m]"), or
 * -1. */
int ms_run_table_col(const ms_run_table *t, const char *name);
/* The value at (row, col). */
double ms_run_table_at(const ms_run_table *t, long row, int col);
/* The unit of column col (what the header gives between [ and ], "" when none) into
 * buf of size n. */
void ms_run_table_unit(const ms_run_table *t, int col, char *buf, size_t n);

/* One mode change of the transition log (transitions.jsonl): {"t":..., "type":...,
 * "id":..., "name":..., "from":..., "to":...}; name is "" when the line has none. */
typedef struct ms_run_event {
  double t; /* [s] */
  char type[48];
  int id;
  char name[64];
  char from[48], to[48];
} ms_run_event;

/* Reads a transition log into *ev (malloc'd, *n events; free()). A line that is not a
 * flat JSON object with a numeric t: MS_ERR_PARSE "path:line:col: message". An empty
 * file gives no event. */
ms_status ms_run_events_read(const char *path, ms_run_event **ev, int *n, ms_error *err);

/* ---------------------------------------------------------------- spectra -- */

/* Welch's estimate of the one-sided power spectral density of x (n samples dt [s]
 * apart): segments of seg samples overlapping by half, each with its mean removed and a
 * Hann window w_j = sin^2(pi j / seg), periodograms averaged. Units: x's squared per
 * rad/s, normalised so that the sum of S over the bins times the bin width 2 pi /
 * (seg dt) is the variance of x (Parseval, up to the window's leakage). Writes
 * seg / 2 + 1 bins omega_k = 2 pi k / (seg dt) [rad/s] into omega and s (each of that
 * size). seg even >= 8 and <= n, else MS_ERR_ARG. */
ms_status ms_psd_welch(const double *x, long n, double dt, int seg, double *omega, double *s,
                       ms_error *err);

/* The wave-frequency prediction for one point of a module: the spectrum of its vertical
 * displacement (NED z: heave plus roll times its y minus pitch times its x, the small
 * rotation angles of the WF motion, Fossen axes)
 *   S_z(omega) = S_zeta(omega) * integral |Z(omega, psi - theta)|^2 D(theta - theta_m) dtheta
 * with S_zeta the environment's sea spectrum, D its spreading about the mean direction
 * theta_m, Z the complex vertical RAO of the point combined from the hull's motion RAOs
 * (WAMIT .4, Froude-scaled as the module is) at the WAMIT heading psi - theta, the same
 * convention as the WF model (src/mob/platform/platform_wf.c). Zero outside the
 * seaway's frequency band and above the last RAO frequency (the run's WF motion leaves
 * those components out). [m^2 s/rad] at each of the n omega [rad/s] into s. */
typedef struct ms_wf_prediction ms_wf_prediction;
/* Compiles the prediction for a module file and an environment file's definitions
 * (loads and scales the hull data, builds the spectrum). MS_ERR_ARG when the module has
 * no hull data or the environment no waves. */
ms_status ms_wf_prediction_create(const ms_mob_module_def *md, const ms_mob_env_def *ed,
                                  ms_wf_prediction **out, ms_error *err);
void ms_wf_prediction_free(ms_wf_prediction *p);
/* S_z at the n frequencies for the body point r_p [m] (Fossen body axes) at heading psi
 * [rad]. */
void ms_wf_prediction_vertical(const ms_wf_prediction *p, double psi, const double r_p[3],
                               const double *omega, int n, double *s);

/* -------------------------------------------------------------- the figures -- */

/* The columns of a table a script reads, in the order of its data file. */
#define MS_PLOT_MAX_USED 128
typedef struct ms_plot_columns {
  int n;
  int col[MS_PLOT_MAX_USED]; /* column indices of the table; col[0] is the time */
} ms_plot_columns;

/* One module's time series (timeseries.csv of run, module_NAME.csv of a MOB run). */
typedef struct ms_plot_module {
  const char *name;          /* the module's name ("" for a single module run) */
  const char *csv;           /* the data file gnuplot reads: ms_plot_data_write's */
  const ms_run_table *table; /* the run's table */
  ms_plot_columns used;      /* set by ms_plot_script: the columns in csv */
  const char *spectra;       /* a data file of the spectra (ms_plot_spectra_write) or NULL */
  int n_spectra;             /* points in it */
  char spectra_names[4][32]; /* their names */
  int has_prediction;        /* the spectra file holds the prediction */
} ms_plot_module;

/* One joint of a MOB run (bridge_K.csv) and its bridge's tolerances. */
typedef struct ms_plot_bridge {
  const char *name; /* "bridge_1" */
  const char *csv;  /* the data file, as for a module */
  const ms_run_table *table;
  ms_plot_columns used;
  double longitudinal, lateral, vertical; /* usable within these [m] */
  double heading_deg;                     /* [deg] */
  double speed;                           /* [m/s] */
} ms_plot_bridge;

/* What the figures show. */
typedef struct ms_plot_def {
  const char *out_dir; /* where the figures go (the script names OUT/NAME.svg) */
  const char *format;  /* "svg" or "png" */
  double warmup;       /* [s] the ranges file's statistics start here */
  double watch[2];     /* watch circles [m], default 3 and 5 */
  long max_points;     /* a line draws every k-th row, at most this many (default 5000);
                          the statistics of ranges.csv read every row */
  const ms_run_event *events;
  int n_events;
} ms_plot_def;

ms_plot_def ms_plot_def_default(void);

/* The gnuplot script of every standard figure the tables allow, one file per figure
 * OUT/[MODULE_]KIND.FORMAT: pose, errors, footprint, heading, forces, thrust, azimuth,
 * power, buses, spectra (when the module has a spectra file), and one per bridge. Mode
 * changes (the events after t = 0) are dotted vertical lines on every time axis. The
 * script also writes OUT/ranges.csv (figure,column,min,max after the warm-up, by
 * gnuplot's stats: what it read). The names of the figures, in order, go to names
 * (one per line). gnuplot reads each module's and bridge's csv: a table of only the
 * columns the figures use (a fourth of a run's, so gnuplot parses a fourth of the
 * text), which the caller writes with ms_plot_data_write after this call, from the
 * columns it sets in each one's `used`. */
ms_status ms_plot_script(const ms_plot_def *def, ms_plot_module *mods, int n_mods,
                         ms_plot_bridge *bridges, int n_bridges, ms_report_text *script,
                         ms_report_text *names, ms_error *err);
/* The i-th kind of a module's figure ("pose", "errors", ...; i from 0), NULL past the
 * last: a figure's file is [MODULE_]KIND.FORMAT; a bridge's is BRIDGE_motion.FORMAT. */
const char *ms_plot_kind_name(int i);
/* The columns used of t (header and every row, comma-separated) into out. */
ms_status ms_plot_data_write(const ms_run_table *t, const ms_plot_columns *used,
                             ms_report_text *out, ms_error *err);

/* The spectra of a module's points' vertical motion (columns POINT_z) after the warm-up
 * (Welch: segments of a power of 2 samples from 64 to 1024, the largest with at least 8
 * segment lengths in the record, so some 15 half-overlapping segments) and,
 * when pred is not NULL, the prediction at the run's mean heading, as a data file for
 * gnuplot: one block per point (omega [rad/s], estimate, prediction [m^2 s/rad]),
 * blocks separated by two blank lines, to out. The points are the named points' of
 * md found in the table, those named runway_centre and bridge_fore first, at most 4;
 * their names into mod->spectra_names, their count into mod->n_spectra. */
ms_status ms_plot_spectra_write(const ms_run_table *t, const ms_mob_module_def *md,
                                const ms_wf_prediction *pred, double warmup,
                                ms_report_text *out, ms_plot_module *mod, ms_error *err);

#ifdef __cplusplus
}
#endif
#endif /* MOBSHIFT_EVAL_PLOT_H */
