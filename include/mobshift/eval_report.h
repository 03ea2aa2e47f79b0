/* The report of a results store (issue 11, `mobshift report`, docs/report.md): the
 * store's cases grouped by scenario, environment and environment variant, each group a
 * table of the metrics' means over the done replicates with the designs side by side and
 * the best value of each row marked; the recorded cases' series as gnuplot scripts
 * (footprint: north/east scatter; time series of the errors; for a MOB the relative
 * motion between neighbouring modules); and the whole as one HTML text with the plots'
 * SVG inline.
 *
 * The library writes texts only: running gnuplot (a child process with a wall-clock
 * limit) is the CLI's (apps/mobshift/cmd_report.c). */
#ifndef MOBSHIFT_EVAL_REPORT_H
#define MOBSHIFT_EVAL_REPORT_H

#include <stddef.h>

#include <mobshift/eval.h>

/* X(name, text): which way a metric is better. */
#define MS_REPORT_BETTER_LIST(X)                                                       \
  X(MS_REPORT_BETTER_NONE, "none")     /* a count or a time of an event: not ranked */ \
  X(MS_REPORT_BETTER_LOWER, "lower")   /* errors, motions, power, forces */            \
  X(MS_REPORT_BETTER_HIGHER, "higher") /* uptimes, usable fractions, criteria met */

typedef enum ms_report_better {
#define MS_X_(name, text) name,
  MS_REPORT_BETTER_LIST(MS_X_)
#undef MS_X_
      MS_REPORT_BETTER_COUNT
} ms_report_better;

const char *ms_report_better_name(ms_report_better b);
/* The direction of a metric, by the last part of its name (after a module's or
 * bridge's "m2." prefix): *_uptime, *_fraction, criteria_met higher; samples, time_MODE,
 * event_K_time and event_K_recovery_time (-1 means not recovered) not ranked; every
 * other (errors, maxima, power, utilisation, forces, broken, criteria_failed) lower. */
ms_report_better ms_report_better_of(const char *metric);

/* X(name, text): the kinds of plot of a recorded case. */
#define MS_REPORT_PLOT_LIST(X)                                                           \
  X(MS_REPORT_PLOT_FOOTPRINT, "footprint")   /* east/north scatter per module */         \
  X(MS_REPORT_PLOT_SERIES, "series")         /* radial and heading error against time */ \
  X(MS_REPORT_PLOT_BRIDGE, "bridge")         /* MOB: relative motion of neighbours */    \
  X(MS_REPORT_PLOT_CAPABILITY, "capability") /* the designs' DP capability polars */

typedef enum ms_report_plot_kind {
#define MS_X_(name, text) name,
  MS_REPORT_PLOT_LIST(MS_X_)
#undef MS_X_
      MS_REPORT_PLOT_COUNT
} ms_report_plot_kind;

const char *ms_report_plot_kind_name(ms_report_plot_kind k);

/* A growing text. Appends after an allocation failure do nothing and keep failed set. */
typedef struct ms_report_text {
  char *s; /* NUL-terminated, or NULL while empty */
  size_t len;
  size_t cap;
  int failed; /* out of memory */
} ms_report_text;

void ms_report_text_init(ms_report_text *t);
void ms_report_text_free(ms_report_text *t);
#if defined(__GNUC__)
__attribute__((format(printf, 2, 3)))
#endif /* MOBSHIFT_EVAL_REPORT_H */
void ms_report_text_printf(ms_report_text *t, const char *fmt, ...);
/* s with & < > " ' escaped for HTML text and attributes. */
void ms_report_text_html(ms_report_text *t, const char *s);

/* How the report is made. */
typedef struct ms_report_def {
  int max_cases;     /* recorded cases plotted, at most [-] (the rest are listed) */
  int width, height; /* size of one plot [px] */
  int capability;    /* 1: the designs' DP capability polar (Level 1, intact; one-module
                        designs whose files read), one plot after the recorded cases */
  int views;         /* 1: each plotted recorded case's animated view (eval_view.h) from
                        its series, under its footprint, in an iframe */
} ms_report_def;

ms_report_def ms_report_def_default(void);

typedef struct ms_report ms_report;

/* Reads the store at path (read-only; a runner may be writing): its plan name, designs
 * in plan order, cases, the metrics of every done case, and chooses the recorded done
 * cases to plot; with def->capability, each design's capability polar from the files
 * the store names (those that do not read are noted in the report, not an error). progress (may
 * be NULL) is called after each case's metrics with the cases read and the total.
 * MS_ERR_NOTFOUND for a missing file, MS_ERR_SCHEMA for a file that is not a store, MS_ERR_ARG
 * for a bad definition. */
ms_status ms_report_load(const char *path, const ms_report_def *def,
                         void (*progress)(long done, long total, void *user), void *user,
                         ms_report **out, ms_error *err);
void ms_report_free(ms_report *r);

/* Counts, for the CLI's messages and the tests. */
typedef struct ms_report_info {
  char plan[MS_EVAL_NAME_SIZE];
  int n_designs;
  int n_groups;  /* tables: scenario x environment x variant with cases */
  int n_metrics; /* distinct metric names over the done cases */
  long n_cases, n_done, n_failed;
  long n_recorded; /* done cases with a series */
  int n_plots;     /* plots the script makes */
  int has_mob;     /* a plotted case has more than one module */
} ms_report_info;

void ms_report_info_get(const ms_report *r, ms_report_info *info);

/* The gnuplot script of every plot (the series read from the store), each written as
 * DIR/plot_K.svg (K = 0 .. n_plots - 1) by the svg terminal, the data inline as
 * datablocks. dir must not hold a quote, a backslash or a control character
 * (MS_ERR_ARG). */
ms_status ms_report_script(ms_report *r, const char *dir, ms_report_text *out, ms_error *err);

/* An SVG file's text made fit to sit inline in HTML: what comes before <svg (the XML
 * declaration, a doctype) dropped, every id="X" renamed id="pK-X" and every reference
 * to it (href="#X", xlink:href="#X", url(#X)) renamed too, so that plots in one page do
 * not share ids. MS_ERR_PARSE when the text has no <svg element. */
ms_status ms_report_svg_inline(const char *svg, int k, ms_report_text *out, ms_error *err);

/* The whole report: a self-contained HTML5 document (style inline, no script, no
 * external resource). svgs[k] is plot K's inline SVG (ms_report_svg_inline) or NULL
 * (the plot is then said to be missing); n_svgs at most the info's n_plots. */
ms_status ms_report_html(const ms_report *r, const char *const *svgs, int n_svgs,
                         ms_report_text *out, ms_error *err);

#endif /* MOBSHIFT_EVAL_REPORT_H */
