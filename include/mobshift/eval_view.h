/* mobshift — the animated view of a run: one self-contained HTML page (its script,
 * style and data inline; no server, no network) with a top view of the module(s) to
 * scale, thrust vectors, bridges and connectors, environment arrows and trails; play,
 * speed and a time slider; a time-series strip with a cursor; the mode changes as a
 * list that jumps to their time (docs/view.md). The page is the template
 * share/view/view.html.in, compiled into the library at build time; only the data
 * differ from one view to the next. */
#ifndef MOBSHIFT_EVAL_VIEW_H
#define MOBSHIFT_EVAL_VIEW_H

#include <mobshift/dp.h>
#include <mobshift/eval_plot.h>
#include <mobshift/mob.h>

#ifdef __cplusplus
extern "C" {
#endif

/* One module's time series (columns t, x, y, psi; per thruster NAME_T and NAME_alpha;
 * error_radial; the points' NAME_x, NAME_y). */
typedef struct ms_view_module {
  const char *name;
  const ms_run_table *table;
} ms_view_module;

/* One joint of a MOB between modules `ahead` and `ahead + 1` (bridge_K.csv: bridge_mode,
 * usable, connector_force). */
typedef struct ms_view_bridge {
  const char *name;
  const ms_run_table *table;
  int ahead;            /* index of the module ahead; the module astern is ahead + 1 */
  double breaking_load; /* the connector's [N] (0: not coloured by load) */
} ms_view_bridge;

typedef struct ms_view_def {
  const char *title;
  int max_frames;                     /* rows kept (every k-th), default 2000 */
  const ms_mob_module_def *module;    /* outline and points (NULL: a marker only) */
  const ms_dp_def *dp;                /* thruster positions and ratings (NULL: none) */
  const ms_mob_env_def *env;          /* the arrows (NULL: none) */
  const char *fore_point, *aft_point; /* a MOB's bridge points (NULL: bridge_fore/aft) */
  const ms_run_event *events;
  int n_events;
} ms_view_def;

ms_view_def ms_view_def_default(void);

/* What a page holds, for the caller's message. */
typedef struct ms_view_info {
  int frames;        /* time steps kept */
  long rows;         /* of the first module's table */
  double frame_dt;   /* [s] between frames */
  size_t data_bytes; /* the inline data */
} ms_view_info;

/* The page into out. Modules need t, x, y, psi; a missing column: MS_ERR_ARG naming
 * it. info may be NULL. */
ms_status ms_view_html(const ms_view_def *def, const ms_view_module *mods, int n_mods,
                       const ms_view_bridge *bridges, int n_bridges, ms_report_text *out,
                       ms_view_info *info, ms_error *err);

#ifdef __cplusplus
}
#endif
#endif /* MOBSHIFT_EVAL_VIEW_H */
