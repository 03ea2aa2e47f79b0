/* Private layout of the DP system (dp_system.c and the native types of the devices,
 * device control and control layers). Everything here is the immutable description:
 * compiled once by ms_dp_system_create, read by every world's callbacks, never written
 * after. What changes lives in the components' variables and data blocks. */
#ifndef MS_MOB_DP_INTERNAL_H
#define MS_MOB_DP_INTERNAL_H

#include <mobshift/dp.h>

#include "mob/control/controller_ext.h"
#include "mob/control/pid.h"
#include "mob/control/plugin.h"
#include "mob/control/refmodel.h"
#include "mob/devctl/allocation.h"
#include "mob/devctl/observer.h"
#include "mob/devctl/voting.h"
#include "mob/devices/power.h"
#include "mob/devices/sensor.h"
#include "mob/devices/thruster.h"

/* What a flow or guard callback needs: the system and one small constant. */
typedef struct dp_user {
  const struct ms_dp_system *s;
  int k; /* a mode, a failure kind, a transition's target ... */
} dp_user;

/* Variables of the Thruster type. */
typedef struct dp_thruster_vars {
  int thrust, azimuth;          /* continuous state [N], [rad] */
  int t_cmd, a_cmd, scale;      /* inputs: command [N], [rad]; bus scale [-] */
  int index;                    /* state: index into the system's thruster table */
  int fx, fy, mz, power;        /* algebraic outputs [N, N, N m, W] */
} dp_thruster_vars;

typedef struct dp_bus_vars {
  int tripped;        /* state: bit g set = generator g tripped */
  int index;
  int available;      /* output: power the bus offers its thrusters [W] */
  int load;           /* output: load after the power management's cut [W] */
  int scale;          /* output: thrust scale of its thrusters [-] */
} dp_bus_vars;

typedef struct dp_sum_vars {
  int thrusters;      /* set(Thruster) */
  int x, y, n, power; /* algebraic outputs [N, N, N m, W] */
} dp_sum_vars;

/* Variables of the sensors (PosRef, Gyro, WindSensor share the layout). */
typedef struct dp_sensor_vars {
  int index;                        /* state: table index */
  int unit;                         /* state: module of a MOB (seeds its streams), 0 */
  int f_rate, f_dir, f_offset, f_factor; /* state: the failure's parameters */
  int t_tick;                       /* state: time of the last sample [s] */
  int module;                       /* link to the Module */
  int scenario;                     /* link to the Scenario (its commands go first) */
  int m0, m1;                       /* outputs: measurement (north, east [m]; heading
                                       [rad]; wind speed [m/s], direction [rad]) */
  int fresh, valid, sigma;          /* outputs */
} dp_sensor_vars;

typedef struct dp_devctl_vars {
  int module, controller, thrust_sum; /* links */
  int posrefs, gyros, winds, thrusters, buses; /* sets */
  int t_est, t_alloc;                 /* state: times of the last estimate, allocation */
  int eta_hat[3], nu_hat[3], b_hat[3]; /* outputs */
  int dead_reckoning;                 /* output: 1 when no reference was accepted */
  int wind_speed, wind_dir;           /* output: fused wind measurement [m/s, rad] */
  int tau_alloc[3];                   /* output: force of the commands [N, N, N m] */
  int saturated;                      /* output: 1 when the last allocation saturated */
  int t_cmd[MS_DP_MAX_THRUSTERS], a_cmd[MS_DP_MAX_THRUSTERS]; /* outputs to thrusters */
} dp_devctl_vars;

typedef struct dp_controller_vars {
  int devctl, module;                 /* links */
  int scenario;                       /* link: the Scenario (the reference models) */
  int t_ctl;                          /* state: time of the last control step */
  int sp[3];                          /* state: set point north, east [m], heading [rad] */
  int move_cmd;                       /* state: scenario command index of a move, -1 */
  int speed, heading_cmd;             /* state: transit speed [m/s], heading [rad] */
  int sp_wait, t_sp;                  /* state: 1 while a MOB's Platform writes the set
                                         point each step; the time it last did [s] */
  int tau[3];                         /* outputs: commanded force [N, N, N m] */
  int eta_ref[3];                     /* outputs: reference pose [m, m, rad] */
} dp_controller_vars;

/* The Scenario's links: one per kind of command target (DP_LINK_*), pointing at the
 * target of the next command of that kind (set when the command before it is taken). */
enum {
  DP_LINK_THRUSTER = 0, DP_LINK_BUS, DP_LINK_POSREF, DP_LINK_GYRO, DP_LINK_WIND,
  DP_LINK_CONTROLLER, DP_LINK_MOB, /* + a MOB device's kind - 1 */
  DP_LINK_COUNT = DP_LINK_MOB + 3
};
#define DP_MAX_CHANNELS 160

typedef struct dp_scenario_vars {
  int next;       /* state: index of the next command */
  int ramp;       /* output: environmental load factor [-], connected to the Module */
  int link[DP_LINK_COUNT]; /* links by kind of target (-1: none in this model) */
  int per_command;         /* a MOB's: a channel and a link per command of its scenario */
} dp_scenario_vars;

/* A channel: one transition of the Scenario type that takes every command of one kind
 * of target and one event (a synchronisation through link `link` with the target
 * type's event `event`, -1 none; or, own >= 0, the Scenario's own exported event). */
typedef struct dp_channel {
  int var;   /* the Scenario's link variable it synchronises through (-1: none) */
  int link;  /* DP_LINK_*; -1 for an own event */
  int event; /* event of the target type, -1: none */
  int own;   /* the Scenario's own event, -1: none */
} dp_channel;

/* A scenario command with its target resolved: the component its link points to
 * (device table and index, or the controller) and the open event it synchronises with
 * ("" for none). */
typedef struct dp_command {
  const ms_scen_command_def *def;
  int device;     /* DP_DEV_* (DP_DEV_NONE: the controller) */
  int index;      /* index in that device table; a move: its scenario command index */
  int module;     /* MOB: the module whose device or controller it is (0 alone) */
  int mob_kind;   /* DP_DEV_MOB: the kind of MOB device (the hook's) */
  char event[32]; /* the event it synchronises with; DP_DEV_SCENARIO: its own event */
  int link;       /* DP_LINK_* of its target; -1: none (DP_DEV_SCENARIO) */
  int channel;    /* the Scenario's transition that takes it */
} dp_command;

/* A scenario compiled for a DP system: its commands resolved (targets, events, the
 * Scenario's channel of each) and its reference models. Immutable: a world runs one,
 * which its Scenario component's data block points to, so one model serves every
 * scenario (ms_dp_scenario in dp.h). */
struct ms_dp_scenario {
  const struct ms_dp_system *sys;
  const ms_scenario_def *scen;
  int n_cmd;                               /* the scenario's, after an implicit first
                                              mode command when it starts in another */
  dp_command cmd[MS_DP_MAX_COMMANDS + 1];
  ms_scen_command_def initial_mode;        /* that implicit command */
  ms_refmodel ref[MS_DP_MAX_COMMANDS + 1]; /* [0] set points; [1 + k] command k's move */
};
typedef struct ms_dp_scenario dp_scen_prog;

/* The Scenario component's data block: the scenario it runs and each command's target
 * in this world. */
typedef struct dp_scen_block {
  const dp_scen_prog *prog;
  ms_cid target[MS_DP_MAX_COMMANDS + 1];
} dp_scen_block;

/* The scenario a world runs, from its Scenario component sc (inside callbacks). */
static inline const dp_scen_prog *dp_prog_of(ms_eval *ev, ms_cid sc) {
  const dp_scen_block *b = ms_data_of(ev, sc);
  return b->prog;
}

enum {
  DP_DEV_NONE = 0, DP_DEV_THRUSTER, DP_DEV_BUS, DP_DEV_POSREF, DP_DEV_GYRO, DP_DEV_WIND,
  DP_DEV_MOB,     /* a device of the MOB (bridge, connector, relative sensor): the hook's */
  DP_DEV_SCENARIO /* a MOB command: the Scenario's own exported event, for a supervisor */
};

/* What a MOB (mobile_base.c) adds to the scenario of its modules' DP system: module
 * names, its devices as command targets, and the supervisor's commands as the Scenario's
 * exported events (assemble, hold, disassemble_K, rejoin_K for K = 1..n_modules). */
typedef struct dp_mob_hook {
  const void *ctx;
  int n_modules;
  int (*module_index)(const void *ctx, const char *name); /* -1: none of that name */
  /* A device of the MOB named name: its kind (> 0) and index, 0 when none. */
  int (*device)(const void *ctx, const char *name, int *index);
  /* The open event of a failure (or a repair: failure -1) of a kind; 0 if impossible. */
  int (*failure_event)(const void *ctx, int kind, int failure, char *event, size_t n);
  int n_kinds; /* its device kinds are 1 .. n_kinds (at most 3) */
  const ms_type *(*device_type)(const void *ctx, int kind);
  /* What the command writes into its MOB device besides the synchronisation. */
  void (*writes)(const void *ctx, ms_eval *ev, const dp_command *c, ms_cid target);
} dp_mob_hook;

struct ms_dp_system {
  const ms_mob_module *mod;
  const ms_mob_env *env;
  const ms_dp_def *dp;
  const ms_scenario_def *scen;
  double dt;
  ms_model *model;
  int owns_model; /* 0: a MOB's model */
  ms_mob_system *mob;

  /* devices */
  int n_thr;
  ms_thruster_def thr[MS_DP_MAX_THRUSTERS];
  ms_power_def power;
  int n_posref, n_gyro, n_wind;
  ms_posref_def posref[MS_DP_MAX_POSREFS];
  int posref_point[MS_DP_MAX_POSREFS]; /* index of the antenna among the module's points */
  ms_gyro_def gyro[MS_DP_MAX_GYROS];
  ms_wind_sensor_def wind[MS_DP_MAX_WIND_SENSORS];

  /* device control and control */
  ms_vote_def vote;
  ms_observer obs;
  ms_alloc alloc;
  ms_pid pid;
  ms_transit transit;
  ms_controller_instance *plugin;          /* NULL without a plug-in */
  double m[9], d[9];                       /* the module's M and D */

  /* scenario */
  const dp_mob_hook *hook;                 /* NULL: a lone module */
  dp_scen_prog *prog;                      /* the scenario of the system's creation */
  int n_chan;                              /* the Scenario type's channels */
  dp_channel chan[DP_MAX_CHANNELS];
  dp_user chan_user[DP_MAX_CHANNELS];

  /* types and their variables */
  ms_type *t_thr, *t_bus, *t_sum, *t_posref, *t_gyro, *t_wind, *t_devctl, *t_ctl, *t_scen;
  const ms_type *t_mod;
  dp_thruster_vars vt;
  dp_bus_vars vb;
  dp_sum_vars vs;
  dp_sensor_vars vpos, vgyro, vwind;
  dp_devctl_vars vd;
  dp_controller_vars vc;
  dp_scenario_vars vsc;
  dp_ctl_read vo;         /* what the DeviceControl reads from its controller: vc's
                             variables, or the external controller's (controller_ext.h) */
  dp_ext_controller ext;  /* the external (SHIFT) controller; ext.type NULL: none */
  dp_user thr_mode[MS_THRUSTER_MODE_COUNT];
  dp_user thr_force[3];  /* k = the force component X, Y, N */
  dp_user sensor_tick[3];
  dp_user ctl_mode[4];
  dp_user self;
};

/* A device command of the scenario is due at t: next (the Scenario's next command) is
 * due and is not a MOB command (those wait for the supervisor, sometimes long: a sensor
 * that waited for them would stop sampling). Sensors sample after the device commands of
 * their instant. */
static inline int dp_device_command_due(const dp_scen_prog *p, int next, double t) {
  return next < p->n_cmd && p->cmd[next].def->at <= t && p->cmd[next].device != DP_DEV_SCENARIO;
}

/* The DP file's allocator as the DP system compiles it (force on the hull: thrust
 * limits, rates and rated thrust times the loss; a bus the file lacks: -1). Counts as
 * the file's schema bounds them. */
void dp_alloc_def(const ms_dp_def *dp, ms_alloc_def *ad);

/* Native types, each built into s->model (before finalisation). */
ms_status dp_build_devices(struct ms_dp_system *s, ms_error *err);
ms_status dp_build_sensors(struct ms_dp_system *s, ms_error *err);
ms_status dp_build_devctl(struct ms_dp_system *s, ms_error *err);
ms_status dp_build_controller(struct ms_dp_system *s, ms_error *err);
ms_status dp_build_scenario(struct ms_dp_system *s, ms_error *err);

/* Builds the DP system's types into a caller's model (not finalised) for a MOB: the
 * Module, the devices, the device control and the controller, but not the Scenario
 * (dp_build_scenario, once the MOB's device types exist). A builtin or plug-in
 * controller only. */
ms_status dp_system_create_in(ms_model *model, const ms_mob_module *mod, const ms_mob_env *env,
                              const ms_dp_def *dp, const ms_scenario_def *scen, double dt,
                              const dp_mob_hook *hook, struct ms_dp_system **out,
                              ms_error *err);
/* Creates one module with its devices, device control and controller in w, wired to the
 * existing Scenario component scenario; unit numbers its sensors' random streams. */
ms_status dp_add_parts(const struct ms_dp_system *s, ms_world *w, ms_cid scenario, int unit,
                       ms_dp_handles *h, ms_error *err);
/* The component command k's link points to among the DP devices of h (nil for a MOB
 * device or a MOB command). */
ms_cid dp_command_target(const dp_scen_prog *p, const ms_dp_handles *h, int k);

/* Compiles scen for s (commands resolved against the DP system and, for a MOB, its
 * hook; reference models). Channels are bound once the Scenario type exists
 * (dp_prog_bind); dp_build_scenario binds s->prog. */
ms_status dp_prog_compile(const struct ms_dp_system *s, const ms_scenario_def *scen,
                          dp_scen_prog *p, ms_error *err);
ms_status dp_prog_bind(const struct ms_dp_system *s, dp_scen_prog *p, ms_error *err);
/* Makes the world's Scenario component sc run p: its targets (target[k] of command k,
 * MS_NIL for none) and the link of its next command. */
ms_status dp_prog_use(const struct ms_dp_system *s, ms_world *w, ms_cid sc,
                      const dp_scen_prog *p, const ms_cid *target, ms_error *err);

/* Initial data-block contents that need the component's index (after creation). */
ms_status dp_devctl_start(const struct ms_dp_system *s, ms_world *w, ms_cid c);
ms_status dp_controller_start(const struct ms_dp_system *s, ms_world *w, ms_cid c);
/* The voting's decision on position reference i (0 used, else its ms_vote_reason). */
int dp_devctl_ref_status(ms_world *w, ms_cid devctl, int i);

/* Adds a number variable with a unit and a default; returns its index or < 0. */
int dp_add_var(ms_type *t, const char *name, ms_var_role role, unsigned flags,
               const char *unit, double def);
/* Fails a model-building call with the model's message. */
ms_status dp_model_error(const struct ms_dp_system *s, ms_error *err, const char *what);

#endif /* MS_MOB_DP_INTERNAL_H */
