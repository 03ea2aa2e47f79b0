/* The tables the CLI writes, as names, units and rows (session.h): `simulate`'s
 * timeseries.csv (apps/mobshift/cmd_simulate.c), `run`'s timeseries.csv
 * (apps/mobshift/cmd_run.c) and a MOB run's module_NAME.csv and bridge_K.csv
 * (apps/mobshift/cmd_run_mob.c). The CLI builds them in apps/, which the library cannot
 * call, so the same sequence is written here; tests/python checks the two agree to the
 * last printed digit. */
#include <string.h>

#include "session_internal.h"

static void col(sess_cols *c, const char *name, const char *unit) {
  if (c->n >= SESS_MAX_COLS) return;
  snprintf(c->name[c->n], SESS_NAME_SIZE, "%s", name);
  snprintf(c->unit[c->n], SESS_UNIT_SIZE, "%s", unit);
  c->n++;
}

/* Three columns a+suffix, b+suffix, c+suffix; the first two in u01, the third in u2. */
static void col3(sess_cols *c, const char *a, const char *b, const char *d, const char *suffix,
                 const char *u01, const char *u2) {
  char s[SESS_NAME_SIZE];
  snprintf(s, sizeof s, "%s%s", a, suffix), col(c, s, u01);
  snprintf(s, sizeof s, "%s%s", b, suffix), col(c, s, u01);
  snprintf(s, sizeof s, "%s%s", d, suffix), col(c, s, u2);
}

/* A point's columns NAME_x, NAME_y, NAME_z (and so on for the suffixes given). */
static void point_cols(sess_cols *c, const char *point, const char *const sfx[3],
                       const char *unit) {
  char s[SESS_NAME_SIZE];
  for (int i = 0; i < 3; i++) snprintf(s, sizeof s, "%s_%s", point, sfx[i]), col(c, s, unit);
}

static const char *const xyz[3] = {"x", "y", "z"};

void sess_cols_simulate(sess_cols *c, const ms_mob_module_def *md, int has_wf) {
  static const char *const vel[3] = {"vx", "vy", "vz"}, *const acc[3] = {"ax", "ay", "az"};
  c->n = 0;
  col(c, "t", "s");
  col(c, "x", "m"), col(c, "y", "m"), col(c, "psi", "rad");
  col(c, "u", "m/s"), col(c, "v", "m/s"), col(c, "r", "rad/s");
  col(c, "u_dot", "m/s^2"), col(c, "v_dot", "m/s^2"), col(c, "r_dot", "rad/s^2");
  col(c, "wind_speed", "m/s");
  col(c, "current_x", "m/s"), col(c, "current_y", "m/s");
  static const char *const loads[8] = {"_wind",    "_drift",   "_drift_mean", "_soliton",
                                       "_station", "_current", "_thr",        "_coriolis"};
  for (int i = 0; i < 8; i++) col3(c, "X", "Y", "N", loads[i], "N", "N m");
  col(c, "zeta", "m");
  if (has_wf) {
    col3(c, "surge", "sway", "heave", "_wf", "m", "m");
    col3(c, "roll", "pitch", "yaw", "_wf", "rad", "rad");
  }
  for (int q = 0; q < md->n_points; q++) {
    point_cols(c, md->points[q].name, xyz, "m");
    point_cols(c, md->points[q].name, vel, "m/s");
    point_cols(c, md->points[q].name, acc, "m/s^2");
  }
}

int sess_row_simulate(double *r, const ms_mob_output *o) {
  int k = 0;
  r[k++] = o->t;
  for (int i = 0; i < 3; i++) r[k++] = o->eta[i];
  for (int i = 0; i < 3; i++) r[k++] = o->nu[i];
  for (int i = 0; i < 3; i++) r[k++] = o->nu_dot[i];
  r[k++] = o->wind_speed;
  r[k++] = o->current_ned[0], r[k++] = o->current_ned[1];
  const double *f[8] = {o->tau_wind,    o->tau_drift,   o->tau_drift_mean, o->tau_soliton,
                        o->tau_station, o->tau_current, o->tau_thr,        o->tau_coriolis};
  for (int j = 0; j < 8; j++)
    for (int i = 0; i < 3; i++) r[k++] = f[j][i];
  r[k++] = o->zeta;
  if (o->has_wf)
    for (int i = 0; i < 6; i++) r[k++] = o->wf.xi[i];
  for (int q = 0; q < o->n_points; q++) {
    for (int i = 0; i < 3; i++) r[k++] = o->point_pos[q][i];
    for (int i = 0; i < 3; i++) r[k++] = o->point_vel[q][i];
    for (int i = 0; i < 3; i++) r[k++] = o->point_acc[q][i];
  }
  return k;
}

/* Per device of the DP file: NAME + each suffix, in that suffix's unit. */
static void device_cols(sess_cols *c, const char *prefix, const char *name,
                        const char *const *sfx, const char *const *units, int n) {
  char s[SESS_NAME_SIZE];
  for (int i = 0; i < n; i++)
    snprintf(s, sizeof s, "%s%s%s", prefix, name, sfx[i]), col(c, s, units[i]);
}

void sess_cols_dp(sess_cols *c, const ms_dp_def *dp, const ms_mob_module_def *md) {
  c->n = 0;
  col(c, "t", "s");
  col3(c, "x", "y", "psi", "", "m", "rad");
  col3(c, "u", "v", "r", "", "m/s", "rad/s");
  col3(c, "x", "y", "psi", "_ref", "m", "rad");
  col3(c, "x", "y", "psi", "_hat", "m", "rad");
  col3(c, "u", "v", "r", "_hat", "m/s", "rad/s");
  col3(c, "X", "Y", "N", "_bias_hat", "N", "N m");
  col(c, "error_north", "m"), col(c, "error_east", "m"), col(c, "error_radial", "m");
  col(c, "error_heading", "rad");
  static const char *const loads[9] = {"_cmd",     "_alloc",   "_thr",      "_wind", "_drift",
                                       "_current", "_soliton", "_coriolis", "_ext"};
  for (int i = 0; i < 9; i++) col3(c, "X", "Y", "N", loads[i], "N", "N m");
  col(c, "env_scale", "-");
  static const char *const thr[5] = {"_T", "_alpha", "_T_cmd", "_P", "_mode"};
  static const char *const thr_u[5] = {"N", "rad", "N", "W", "-"};
  for (int i = 0; i < dp->n_thrusters; i++)
    device_cols(c, "", dp->thrusters[i].name, thr, thr_u, 5);
  static const char *const bus[3] = {"_load", "_available", "_mode"};
  static const char *const bus_u[3] = {"W", "W", "-"};
  for (int b = 0; b < dp->n_buses; b++)
    device_cols(c, "bus_", dp->buses[b].name, bus, bus_u, 3);
  static const char *const ref[4] = {"_north", "_east", "_mode", "_vote"};
  static const char *const ref_u[4] = {"m", "m", "-", "-"};
  for (int i = 0; i < dp->n_posrefs; i++)
    device_cols(c, "", dp->posrefs[i].name, ref, ref_u, 4);
  col(c, "controller_mode", "-"), col(c, "dead_reckoning", "-");
  col(c, "thrust_utilisation", "-"), col(c, "power_total", "W");
  for (int q = 0; q < md->n_points; q++) point_cols(c, md->points[q].name, xyz, "m");
}

int sess_row_dp(double *r, const ms_dp_output *o) {
  int k = 0;
#define PUT3(a) r[k++] = (a)[0], r[k++] = (a)[1], r[k++] = (a)[2]
  r[k++] = o->mob.t;
  PUT3(o->mob.eta);
  PUT3(o->mob.nu);
  PUT3(o->eta_ref);
  PUT3(o->eta_hat);
  PUT3(o->nu_hat);
  PUT3(o->b_hat);
  r[k++] = o->pos_error[0], r[k++] = o->pos_error[1], r[k++] = o->radial_error;
  r[k++] = o->heading_error;
  PUT3(o->tau_cmd);
  PUT3(o->tau_alloc);
  PUT3(o->tau_thr);
  PUT3(o->mob.tau_wind);
  PUT3(o->mob.tau_drift);
  PUT3(o->mob.tau_current);
  PUT3(o->mob.tau_soliton);
  PUT3(o->mob.tau_coriolis);
  PUT3(o->mob.tau_ext);
  r[k++] = o->mob.env_scale;
  for (int i = 0; i < o->n_thrusters; i++) {
    r[k++] = o->thrust[i], r[k++] = o->azimuth[i], r[k++] = o->thrust_cmd[i];
    r[k++] = o->power[i], r[k++] = o->thruster_mode[i];
  }
  for (int b = 0; b < o->n_buses; b++)
    r[k++] = o->bus_load[b], r[k++] = o->bus_available[b], r[k++] = o->bus_mode[b];
  for (int i = 0; i < o->n_posrefs; i++) {
    r[k++] = o->posref_meas[i][0], r[k++] = o->posref_meas[i][1];
    r[k++] = o->posref_mode[i], r[k++] = o->posref_status[i];
  }
  r[k++] = o->controller_mode, r[k++] = o->dead_reckoning;
  r[k++] = o->thrust_utilisation, r[k++] = o->power_total;
  for (int q = 0; q < o->mob.n_points; q++) PUT3(o->mob.point_pos[q]);
#undef PUT3
  return k;
}

void sess_cols_mob_module(sess_cols *c, const ms_dp_def *dp, const ms_mob_module_def *md) {
  sess_cols_dp(c, dp, md);
  col(c, "platform_mode", "-"), col(c, "in_mob", "-"), col(c, "arrived", "-");
  col3(c, "rel_error_x", "rel_error_y", "rel_error_psi", "", "m", "rad");
}

int sess_row_mob_module(double *r, const ms_mb_output *o, int k) {
  int n = sess_row_dp(r, &o->module[k]);
  r[n++] = o->platform_mode[k], r[n++] = o->in_mob[k], r[n++] = o->arrived[k];
  for (int i = 0; i < 3; i++) r[n++] = o->rel_error[k][i];
  return n;
}

void sess_cols_joint(sess_cols *c) {
  static const char *const names[20] = {"t",
                                        "supervisor_mode",
                                        "bridge_mode",
                                        "usable",
                                        "within",
                                        "rel_longitudinal",
                                        "rel_lateral",
                                        "rel_vertical",
                                        "rel_heading",
                                        "rel_speed",
                                        "connector_mode",
                                        "connector_force",
                                        "connector_north",
                                        "connector_east",
                                        "extension_north",
                                        "extension_east",
                                        "relpos_x",
                                        "relpos_y",
                                        "relpos_psi",
                                        "relpos_valid"};
  static const char *const units[20] = {"s", "-", "-", "-", "-", "m", "m", "m", "rad", "m/s",
                                        "-", "N", "N", "N", "m", "m", "m", "m", "rad", "-"};
  c->n = 0;
  for (int i = 0; i < 20; i++) col(c, names[i], units[i]);
}

int sess_row_joint(double *r, const ms_mb_output *o, int j, double t) {
  const ms_mb_bridge_output *b = &o->bridge[j];
  const ms_mb_connector_output *c = &o->connector[j];
  const double v[20] = {t,
                        o->mode,
                        b->mode,
                        b->usable,
                        b->within,
                        b->rel[0],
                        b->rel[1],
                        b->rel[2],
                        b->rel_heading,
                        b->rel_speed,
                        c->mode,
                        c->force,
                        c->force_ned[0],
                        c->force_ned[1],
                        c->extension[0],
                        c->extension[1],
                        o->rel_meas[j][0],
                        o->rel_meas[j][1],
                        o->rel_meas[j][2],
                        o->rel_valid[j]};
  memcpy(r, v, sizeof v);
  return 20;
}
