/* mobshift — dynamic positioning of one MOB module: the DP system file (thrusters, power
 * plant, sensors, sensor handling, observer, thrust allocation, controller), the
 * scenario file (timed commands and failures), and the kernel system that wires the
 * paper's layers (its Figure 7) under one Module:
 *
 *   Controller        Control_Layer: Platf_Controller per mode -> commanded tau (X, Y, N)
 *   DeviceControl     Device_Control_Layer: sensor voting -> observer -> thrust allocation
 *   Thruster, Bus,    Physical_Device_Layer: thrusters (modes running, stopped, stuck,
 *   PosRef, Gyro,       runaway, azimuth_stuck), switchboards (online, blackout), position
 *   WindSensor          references, gyros and wind sensors (failure modes as modes)
 *   ThrustSum         the summation unit: the thrusters' forces, an input of the Module
 *   Module            Physical_Layer (mob.h)
 *   Scenario          the scenario's clock: timed commands and failures
 *
 * Each is a native component type of the kernel (hybrid.h); every state that changes in
 * time lives in the world (continuous variables, discrete variables, data blocks). One
 * control step per world step: at each discrete phase the components tick in data-flow
 * order, each guard waiting for its upstream (sensors after the Module's sample, the
 * estimate after every sensor, the controller after the estimate, the allocation after
 * the controller), so the order does not depend on the kernel's sweep. Failures,
 * repairs, blackouts and controller modes are the devices' and the controller's open
 * exported events, taken with the Scenario's commands (or a SHIFT supervisor) through
 * links: nothing is polled while nothing fails. See docs/dp.md.
 *
 * Units SI, angles in radians inside (files take degrees in keys ending in _deg), axes
 * as in Fossen (body x forward, y starboard, z down; NED; heading from north,
 * clockwise). */
#ifndef MOBSHIFT_DP_H
#define MOBSHIFT_DP_H

#include <stdint.h>

#include <mobshift/config.h>
#include <mobshift/controller.h>
#include <mobshift/hybrid.h>
#include <mobshift/mob.h>
#include <mobshift/status.h>

#ifdef __cplusplus
extern "C" {
#endif

#define MS_DP_MAX_THRUSTERS 16
#define MS_DP_MAX_BUSES 8
#define MS_DP_MAX_GENERATORS 6
#define MS_DP_MAX_POSREFS 4
#define MS_DP_MAX_GYROS 3
#define MS_DP_MAX_WIND_SENSORS 2
#define MS_DP_MAX_SECTORS 4
#define MS_DP_MAX_PARAMS 32   /* plug-in parameters */
#define MS_DP_MAX_WAYPOINTS 16
#define MS_DP_MAX_COMMANDS 128 /* scenario commands */

/* X(name, file name): the commands of a scenario. */
#define MS_SCEN_COMMAND_LIST(X)                                                         \
  X(MS_CMD_SET_POINT, "set_point")     /* station keeping at (north, east, heading) */   \
  X(MS_CMD_HEADING, "heading")         /* keep position, change heading */               \
  X(MS_CMD_MOVE, "move")               /* low-speed manoeuvre along waypoints */         \
  X(MS_CMD_TRANSIT, "transit")         /* transit at a speed and heading */              \
  X(MS_CMD_MODE, "mode")               /* switch the controller's mode */                \
  X(MS_CMD_FAIL, "fail")               /* a device fails (thruster, sensor, bus) */      \
  X(MS_CMD_REPAIR, "repair")           /* the device is back to normal */                \
  X(MS_CMD_GENERATOR_TRIP, "generator_trip") /* one generator of a bus trips */ \
  X(MS_CMD_ASSEMBLE, "assemble")       /* MOB: the modules approach and connect */       \
  X(MS_CMD_DISASSEMBLE, "disassemble") /* MOB: a module disconnects and departs */       \
  X(MS_CMD_REJOIN, "rejoin")           /* MOB: a departed module docks again */          \
  X(MS_CMD_HOLD, "hold")               /* MOB: modules in transition stop where they are */

typedef enum ms_scen_command {
#define MS_X_(name, text) name,
  MS_SCEN_COMMAND_LIST(MS_X_)
#undef MS_X_
  MS_CMD_COUNT
} ms_scen_command;

/* X(name, file name): failures a scenario names; which apply depends on the target. */
#define MS_FAILURE_LIST(X)                                                               \
  X(MS_FAIL_STOPPED, "stopped")             /* thruster stops (thrust decays to 0) */    \
  X(MS_FAIL_STUCK, "stuck")                 /* thruster holds its last thrust */         \
  X(MS_FAIL_RUNAWAY, "runaway")             /* thruster goes to full thrust */           \
  X(MS_FAIL_AZIMUTH_STUCK, "azimuth_stuck") /* azimuth frozen, thrust follows */         \
  X(MS_FAIL_FROZEN, "frozen")               /* sensor holds its last output */           \
  X(MS_FAIL_DRIFT, "drift")                 /* sensor: ramped bias (drive-off) */        \
  X(MS_FAIL_DROPOUT, "dropout")             /* sensor gives no measurement */            \
  X(MS_FAIL_NOISE_BURST, "noise_burst")     /* sensor noise times a factor */            \
  X(MS_FAIL_JUMP, "jump")                   /* sensor: step offset */                    \
  X(MS_FAIL_BLACKOUT, "blackout")           /* switchboard loses all power */

typedef enum ms_failure_kind {
#define MS_X_(name, text) name,
  MS_FAILURE_LIST(MS_X_)
#undef MS_X_
  MS_FAIL_COUNT
} ms_failure_kind;

const char *ms_scen_command_name(ms_scen_command c);
const char *ms_failure_name(ms_failure_kind k);

/* ---------------------------------------------------------------- scenario file -- */

typedef struct ms_scen_waypoint {
  double north, east; /* [m] */
  double heading_deg; /* [deg] */
} ms_scen_waypoint;

/* One timed command. Which fields matter depends on the command (docs/scenario.md). */
typedef struct ms_scen_command_def {
  double at;           /* time [s] */
  int command;         /* ms_scen_command */
  char target[32];     /* device name (fail, repair, generator_trip) */
  char module[32];     /* MOB: the module a command is for (devices, set points,
                          disassemble, rejoin); "" in a one-module run */
  int failure;         /* ms_failure_kind (fail) */
  int mode;            /* ms_controller_mode (mode) */
  double position[2];  /* north, east [m] (set_point) */
  double heading_deg;  /* [deg] (set_point, heading, transit) */
  int has_position, has_heading; /* set by the reader: the keys were given */
  double speed;        /* [m/s] (move, transit) */
  ms_scen_waypoint waypoints[MS_DP_MAX_WAYPOINTS]; /* (move) */
  int n_waypoints;
  double rate;         /* drift rate [m/s] (position reference) or [deg/s] (gyro) */
  double direction_deg; /* drift or jump direction [deg from north] */
  double magnitude;    /* jump [m] (position reference) or [deg] (gyro) */
  double factor;       /* noise burst: sigma multiplied by this [-] */
  int generator;       /* generator index (generator_trip) */
  int line, col;       /* position of the command in the file (messages) */
} ms_scen_command_def;

/* What a scenario file holds (schema ms_scenario_schema, kind `scenario`). */
typedef struct ms_scenario_def {
  char name[64];
  double ramp;         /* environmental loads ramp from 0 to 1 over this time [s] */
  double set_point[2]; /* initial set point north, east [m] */
  double heading_deg;  /* initial set heading [deg] */
  int initial_mode;    /* ms_controller_mode */
  ms_scen_command_def commands[MS_DP_MAX_COMMANDS];
  int n_commands;
  char source[512];    /* the file (messages) */
} ms_scenario_def;

extern const ms_config_schema ms_scenario_schema;
ms_scenario_def ms_scenario_def_default(void);
/* Reads and checks a scenario (commands in time order, the fields each command needs).
 * Device names are checked against a DP system by ms_dp_system_create. */
ms_status ms_scenario_read(const char *path, ms_scenario_def *def, ms_diags *diags,
                           ms_error *err);

/* -------------------------------------------------------------- DP system file -- */

/* X(name, file name): thrust allocation methods. */
#define MS_DP_ALLOC_METHOD_LIST(X)                                                     \
  X(MS_DP_ALLOC_PSEUDO_INVERSE, "pseudo_inverse") /* fixed angles, weighted pinv */     \
  X(MS_DP_ALLOC_EXTENDED, "extended")             /* Tx, Ty per azimuth, then clip */   \
  X(MS_DP_ALLOC_QP, "qp")                         /* constrained QP with slack */

/* X(name, file name): observers. */
#define MS_DP_OBSERVER_LIST(X)                                                         \
  X(MS_DP_OBSERVER_PASSIVE, "passive") /* Fossen and Strand's nonlinear passive */      \
  X(MS_DP_OBSERVER_EKF, "ekf")         /* extended Kalman filter */

/* X(name, file name): where the commanded force comes from. */
#define MS_DP_CONTROLLER_KIND_LIST(X)                                                  \
  X(MS_DP_CONTROLLER_BUILTIN, "builtin") /* the built-in laws, one per mode */          \
  X(MS_DP_CONTROLLER_PLUGIN, "plugin")   /* a shared object (include/mobshift/controller.h) */ \
  X(MS_DP_CONTROLLER_SHIFT, "shift")     /* a SHIFT type (docs/shift-controller.md) */

typedef enum ms_dp_alloc_method {
#define MS_X_(name, text) name,
  MS_DP_ALLOC_METHOD_LIST(MS_X_)
#undef MS_X_
  MS_DP_ALLOC_METHOD_COUNT
} ms_dp_alloc_method;

typedef enum ms_dp_observer_kind {
#define MS_X_(name, text) name,
  MS_DP_OBSERVER_LIST(MS_X_)
#undef MS_X_
  MS_DP_OBSERVER_COUNT
} ms_dp_observer_kind;

typedef enum ms_dp_controller_kind {
#define MS_X_(name, text) name,
  MS_DP_CONTROLLER_KIND_LIST(MS_X_)
#undef MS_X_
  MS_DP_CONTROLLER_KIND_COUNT
} ms_dp_controller_kind;

typedef struct ms_dp_sector_def {
  double from_deg, to_deg; /* forbidden azimuths: the arc from `from` clockwise to `to`
                              [deg from the bow] */
} ms_dp_sector_def;

typedef struct ms_dp_thruster_def {
  char name[32];
  int kind;             /* ms_thruster_kind: azimuth, tunnel, fixed */
  double position[3];   /* body axes x forward, y starboard, z down [m] */
  double angle_deg;     /* thrust direction of a tunnel or fixed thruster; an azimuth's
                           initial angle [deg from the bow, clockwise] */
  double t_max;         /* largest forward thrust [N] */
  double t_max_neg;     /* largest reverse thrust (a magnitude) [N] */
  double time_constant; /* first-order thrust lag [s] */
  double rate_deg;      /* azimuth rate limit [deg/s] */
  double k_azimuth;     /* azimuth servo gain [1/s] */
  ms_dp_sector_def sectors[MS_DP_MAX_SECTORS];
  int n_sectors;
  double loss;          /* thrust-loss factor (0, 1] [-] */
  double p_rated;       /* power at rated thrust [W] */
  double t_rated;       /* rated thrust [N] (0: t_max) */
  double p_idle;        /* power at zero thrust [W] */
  char bus[32];         /* the switchboard feeding it (a name from power.buses) */
  double rate_thrust;   /* thrust rate the allocation respects [N/s] */
  double weight;        /* allocation weight (relative cost of its thrust) [-] */
} ms_dp_thruster_def;

typedef struct ms_dp_bus_def {
  char name[32];
  double generators[MS_DP_MAX_GENERATORS]; /* rated power of each generator [W] */
  int n_generators;
  double base_load;                        /* hotel load [W] */
} ms_dp_bus_def;

typedef struct ms_dp_posref_def {
  char name[32];
  int kind;                /* ms_posref_kind: dgps, hydroacoustic */
  double sigma;            /* white noise each axis [m] */
  double bias_sigma;       /* Gauss-Markov bias, stationary std [m] */
  double bias_time;        /* its correlation time [s] */
  double period;           /* update period [s] */
  double dropout_rate;     /* [1/s] */
  double dropout_duration; /* mean [s] */
  char point[32];          /* antenna or transducer: a named point of the module file,
                              whose LF + WF motion the Module outputs */
  int point_line, point_col; /* set by the reader: position of the point key */
} ms_dp_posref_def;

typedef struct ms_dp_gyro_def {
  char name[32];
  double sigma_deg, bias_sigma_deg; /* white noise, Gauss-Markov bias std [deg] */
  double bias_time, period;         /* [s] */
  double dropout_rate, dropout_duration; /* [1/s], [s] */
} ms_dp_gyro_def;

typedef struct ms_dp_wind_sensor_def {
  char name[32];
  double speed_sigma;     /* [m/s] */
  double dir_sigma_deg;   /* [deg] */
  double period;          /* [s] */
  double dropout_rate, dropout_duration; /* [1/s], [s] */
  double point[3];        /* anemometer, body axes [m] */
} ms_dp_wind_sensor_def;

typedef struct ms_dp_voting_def {
  double hold_time;        /* a rejected reference stays out this long [s] */
  int reentry_samples;     /* then passes the tests on this many fresh samples [-] */
  double stale_time;       /* no fresh sample for this long: stale [s] */
  int frozen_samples;      /* equal fresh values in a row that make a freeze [-] */
  double jump_k;           /* jump threshold in units of sigma [-] */
  double jump_min;         /* and at least this [m] */
  int drift_window;        /* samples averaged by the drift and jump tests [-] */
  double drift_threshold;  /* mean deviation that marks a drift [m] */
  int noise_window;        /* samples in the variance test [-] */
  double noise_k;          /* variance threshold noise_k^2 sigma^2 [-] */
  double gyro_threshold_deg; /* a gyro this far from the voted heading is out [deg] */
} ms_dp_voting_def;

typedef struct ms_dp_observer_def {
  int kind;                /* passive, ekf */
  double wave_period[3];   /* peak period of the wave model per DOF [s] */
  double wave_zeta[3];     /* wave model damping [-] */
  double notch_zeta[3];    /* notch damping of the passive observer [-] */
  double cutoff_period[3]; /* the passive observer's cut-off 2 pi / omega_c [s] */
  double bias_time[3];     /* bias time constants T_b [s] */
  double position_sigma;   /* EKF measurement noise, north and east [m] */
  double heading_sigma_deg; /* EKF measurement noise, heading [deg] */
  double bias_force_sigma[3]; /* EKF process noise on the bias [N, N, N m] per sqrt(s) */
  double max_substep;      /* longest RK4 sub-step inside a control step [s] */
} ms_dp_observer_def;

typedef struct ms_dp_alloc_def {
  int method;              /* pseudo_inverse, extended, qp */
  double slack_weight[3];  /* cost of an unmet force, relative to thrust [-] */
  int polygon_sides;       /* sides of the inscribed polygon of an azimuth's disk */
  int max_iterations;      /* of the QP solver */
} ms_dp_alloc_def;

typedef struct ms_dp_param_def {
  char name[32];
  double value;
} ms_dp_param_def;

typedef struct ms_dp_manoeuvre_def {
  double filter_period[3]; /* reference model natural period per DOF [s] */
  double filter_zeta[3];   /* its damping [-] */
  double speed;            /* default speed limit [m/s] */
  double acceleration;     /* [m/s^2] */
  double turn_rate_deg;    /* [deg/s] */
  double turn_accel_deg;   /* [deg/s^2] */
  double radius;           /* radius of acceptance of a waypoint [m] */
  double heading_tolerance_deg; /* [deg] */
} ms_dp_manoeuvre_def;

typedef struct ms_dp_transit_def {
  double natural_period[3]; /* surge-speed, sway-velocity and heading loops [s] */
  double damping[3];        /* [-] */
} ms_dp_transit_def;

typedef struct ms_dp_controller_def {
  int kind;                  /* builtin, plugin */
  double natural_period[3];  /* station keeping: closed-loop natural period [s] */
  double damping[3];         /* relative damping [-] */
  double ki_factor;          /* Ki = Kp omega_n / ki_factor (0: no integral) [-] */
  double integral_limit[3];  /* anti-windup bound [N, N, N m] */
  int wind_feedforward;      /* subtract the wind force estimated from the wind sensor */
  ms_dp_manoeuvre_def manoeuvring;
  ms_dp_transit_def transit;
  char plugin[512];          /* the plug-in's shared object (resolved against the file) */
  ms_dp_param_def params[MS_DP_MAX_PARAMS];
  int n_params;
  char program[512];         /* kind shift: the SHIFT program (resolved against the file) */
  char type[64];             /* kind shift: the SHIFT type whose force is commanded */
} ms_dp_controller_def;

/* What a DP system file holds (schema ms_dp_schema, kind `dp_system`). */
struct ms_dp_def {
  char name[64];
  ms_dp_thruster_def thrusters[MS_DP_MAX_THRUSTERS];
  int n_thrusters;
  ms_dp_bus_def buses[MS_DP_MAX_BUSES];
  int n_buses;
  ms_dp_posref_def posrefs[MS_DP_MAX_POSREFS];
  int n_posrefs;
  ms_dp_gyro_def gyros[MS_DP_MAX_GYROS];
  int n_gyros;
  ms_dp_wind_sensor_def wind_sensors[MS_DP_MAX_WIND_SENSORS];
  int n_wind_sensors;
  ms_dp_voting_def voting;
  ms_dp_observer_def observer;
  ms_dp_alloc_def allocation;
  ms_dp_controller_def controller;
  char source[512];          /* the file (messages) */
};
typedef struct ms_dp_def ms_dp_def;

extern const ms_config_schema ms_dp_schema;
ms_dp_def ms_dp_def_default(void);
/* Reads and checks a DP system file: unique device names, buses that exist, at least
 * one position reference and one gyro. */
ms_status ms_dp_read(const char *path, ms_dp_def *def, ms_diags *diags, ms_error *err);

/* --------------------------------------------------------------- kernel system -- */

typedef struct ms_dp_system ms_dp_system;

/* Builds the kernel model of one module with its DP system under a scenario, with the
 * fixed step dt [s] (= the control step). mod, env, dp and scen must outlive the
 * system; the system is immutable once made (worlds of it may step on several threads
 * at once). Device names of the scenario are checked against the DP system here, with
 * the scenario's file:line:col. */
ms_status ms_dp_system_create(const ms_mob_module *mod, const ms_mob_env *env,
                              const ms_dp_def *dp, const ms_scenario_def *scen, double dt,
                              ms_dp_system **out, ms_error *err);

/* A controller type made outside the MOB library (controller kind `shift`: a SHIFT type,
 * made by ms_shift_dp_system_create in shift_dp.h). build is called once, with the
 * system's model holding every native type (Module, DeviceControl, Controller, ...) and
 * not finalised: it adds the controller's type, finalises the model and returns the
 * type in *type. The type must have the numbers t_control, X_cmd, Y_cmd, N_cmd (what
 * the DeviceControl reads) and a link devctl to DeviceControl (docs/shift-controller.md
 * lists the optional variables the system sets). release (may be NULL) is called once
 * by ms_dp_system_free (also after a failed create), before the model is freed. */
typedef struct ms_dp_controller_builder {
  ms_status (*build)(void *ctx, ms_model *model, const ms_dp_def *dp, const ms_type **type,
                     ms_error *err);
  void (*release)(void *ctx);
  void *ctx;
} ms_dp_controller_builder;

/* As ms_dp_system_create; with controller kind `shift` the builder (non-NULL) makes the
 * controller's type, whose force the DeviceControl allocates instead of the built-in
 * Controller's (which keeps the scenario's set points and modes). */
ms_status ms_dp_system_create_ext(const ms_mob_module *mod, const ms_mob_env *env,
                                  const ms_dp_def *dp, const ms_scenario_def *scen, double dt,
                                  const ms_dp_controller_builder *builder, ms_dp_system **out,
                                  ms_error *err);
void ms_dp_system_free(ms_dp_system *s);
const ms_model *ms_dp_system_model(const ms_dp_system *s);
const ms_mob_system *ms_dp_system_mob(const ms_dp_system *s);
/* World definition: step dt, the given seed. */
ms_world_def ms_dp_system_world_def(const ms_dp_system *s, uint64_t seed);

/* The components of one DP module in a world. */
typedef struct ms_dp_handles {
  ms_cid module, thrust_sum, devctl, controller, scenario;
  ms_cid controller_ext; /* the external (SHIFT) controller; nil without one */
  ms_cid thruster[MS_DP_MAX_THRUSTERS];
  ms_cid bus[MS_DP_MAX_BUSES];
  ms_cid posref[MS_DP_MAX_POSREFS];
  ms_cid gyro[MS_DP_MAX_GYROS];
  ms_cid wind[MS_DP_MAX_WIND_SENSORS];
} ms_dp_handles;

/* Creates the module and its devices, device control, controller and scenario clock in
 * w, links and connects them. */
ms_status ms_dp_system_add(const ms_dp_system *s, ms_world *w, ms_dp_handles *out,
                           ms_error *err);

/* A scenario compiled for one DP system: its commands are data the world's Scenario
 * component runs (its data block points to the compiled list; one transition of the
 * Scenario type takes every command of one kind of target and event), not part of the
 * model, so one model serves every scenario of a design and environment. A world
 * snapshotted at T continues under another scenario whose commands up to T are the same
 * (times and content), whose ramp, initial set point and mode are the same, and whose
 * moves' and transits' speeds give the same set-point reference model
 * (ms_dp_scenario_compatible): ms_world_restore, then ms_dp_system_set_scenario. */
typedef struct ms_dp_scenario ms_dp_scenario;

/* Compiles scen for s (targets checked against the DP system as at creation); scen must
 * outlive the result. A lone module's DP system only (not a MOB's). */
ms_status ms_dp_scenario_compile(const ms_dp_system *s, const ms_scenario_def *scen,
                                 ms_dp_scenario **out, ms_error *err);
void ms_dp_scenario_free(ms_dp_scenario *p);
/* The scenario the system was created with (owned by s). */
const ms_dp_scenario *ms_dp_system_scenario(const ms_dp_system *s);
/* The time up to which a and b run alike [s]: INFINITY when they are the same in every
 * command; -1 when they differ from the start (ramp, initial set point or mode, or the
 * set-point reference model the transits' speeds shape); else the time of the first
 * command that differs (commands before it are the same). A world at a time before it
 * may switch from a to b. */
double ms_dp_scenario_common(const ms_scenario_def *a, const ms_scenario_def *b);
/* Makes w (with the handles h of ms_dp_system_add) run p from now on: between steps,
 * typically after ms_world_restore of a snapshot taken under another scenario that
 * agrees with p up to now (ms_dp_scenario_common); the commands already taken are not
 * taken again. MS_ERR_ARG when p is of another system or has fewer commands than taken. */
ms_status ms_dp_system_set_scenario(const ms_dp_system *s, ms_world *w, const ms_dp_handles *h,
                                    const ms_dp_scenario *p, ms_error *err);

/* Everything one DP module shows at the world's current time (one call per step). */
typedef struct ms_dp_output {
  ms_mob_output mob;     /* the Module's outputs: pose, velocities, loads, points */
  double eta_ref[3];     /* the controller's reference north, east [m], heading [rad] */
  double set_point[3];   /* the set point (the reference's target) [m, m, rad] */
  double eta_hat[3];     /* observer: LF position [m, m] and heading [rad] */
  double nu_hat[3];      /* observer: body velocities [m/s, m/s, rad/s] */
  double b_hat[3];       /* observer: slowly varying environmental force [N, N, N m] */
  double pos_error[2];   /* true LF position minus reference, north, east [m] */
  double radial_error;   /* |pos_error| [m] */
  double heading_error;  /* true LF heading minus reference, wrapped [rad] */
  double tau_cmd[3];     /* controller's commanded force [N, N, N m] */
  double tau_alloc[3];   /* what the allocation achieves with the commands [N, N, N m] */
  double tau_thr[3];     /* thrusters' delivered force on the hull [N, N, N m] */
  int n_thrusters;
  double thrust[MS_DP_MAX_THRUSTERS];      /* delivered thrust [N] */
  double azimuth[MS_DP_MAX_THRUSTERS];     /* [rad] */
  double thrust_cmd[MS_DP_MAX_THRUSTERS];  /* allocator's command [N] */
  double power[MS_DP_MAX_THRUSTERS];       /* drawn [W] */
  int thruster_mode[MS_DP_MAX_THRUSTERS];  /* 0 running, 1 stopped, 2 stuck, 3 runaway, 4 azimuth_stuck */
  int n_buses;
  double bus_load[MS_DP_MAX_BUSES];        /* [W] */
  double bus_available[MS_DP_MAX_BUSES];   /* [W] */
  int bus_mode[MS_DP_MAX_BUSES];           /* 0 online, 1 blackout */
  int n_posrefs;
  double posref_meas[MS_DP_MAX_POSREFS][2]; /* last measurement north, east [m] */
  int posref_status[MS_DP_MAX_POSREFS];    /* voting: 0 accepted, else the reason */
  int posref_mode[MS_DP_MAX_POSREFS];      /* 0 ok, else the failure */
  double thrust_utilisation;  /* sum |T| / sum T_max of the available thrusters [-] */
  double power_total;         /* [W] */
  int controller_mode;        /* ms_controller_mode */
  int dead_reckoning;         /* 1: no position reference accepted */
} ms_dp_output;

ms_status ms_dp_system_output(const ms_dp_system *s, ms_world *w, const ms_dp_handles *h,
                              ms_dp_output *out);

/* While a controller plug-in's callback runs on this thread: "PATH (NAME)" of it, for a
 * crash handler to name the culprit; NULL otherwise (docs/plugins.md). */
const char *ms_dp_plugin_running(void);

/* ----------------------------------------------------------------- DP statistics -- */

#define MS_DP_MAX_EVENTS 32

/* What happened after one failure (or any event the caller marks). The event's window
 * runs from its time to the first later event with a strictly later time (events at one
 * instant share a window), or to the end of the run; samples in transit mode are left
 * out of it. */
typedef struct ms_dp_event_stats {
  double t;            /* time of the event [s] */
  char what[96];       /* its description, "fail fp1 stopped", "generator_trip B 0" */
  double peak_error;   /* largest radial error over the window [m] */
  double peak_heading; /* largest |heading error| over the window [rad] */
  double band;         /* recovery band: max(band_min, band_factor x the 95th
                          percentile before the event) [m] */
  double recovery;     /* time from t to the start of the last stretch inside the band,
                          when that stretch lasts to the end of the window and at least
                          the hold time [s] (0: never left it); -1: not recovered */
} ms_dp_event_stats;

/* Station-keeping statistics of a run. Every statistic excludes the warm-up: samples
 * with t < warmup are not counted. Samples with the controller in transit mode
 * (ms_dp_output.controller_mode == MS_CONTROL_TRANSIT) are no station keeping: they are
 * left out of the position and heading statistics (and of the events' peaks and
 * recoveries) and counted in the utilisation and power. */
typedef struct ms_dp_summary {
  double warmup;           /* excluded start-up [s] */
  long samples;            /* samples after the warm-up */
  long transit_samples;    /* of them, in transit mode (not in the error statistics) */
  double radial_rms, radial_p95, radial_max;    /* radial position error [m] */
  double heading_rms, heading_p95, heading_max; /* |heading error| [rad] */
  double utilisation_mean, utilisation_max;     /* thrust utilisation [-] */
  double power_mean, power_max;                 /* total thruster power [W] */
  double bus_load_max;     /* largest load / available of any bus online [-] */
  double drive_off;        /* largest peak error after an event marked `reference` (a
                              position-reference failure) [m]; 0 without one */
  int n_events;
  ms_dp_event_stats events[MS_DP_MAX_EVENTS];
} ms_dp_summary;

typedef struct ms_dp_metrics ms_dp_metrics;

typedef struct ms_dp_metrics_def {
  double warmup;      /* [s] */
  double band_min;    /* smallest recovery band [m] (default 2) */
  double band_factor; /* band = this x the pre-event 95th percentile (default 1.5) */
  double hold;        /* the error must stay in the band this long [s] (default 120) */
} ms_dp_metrics_def;

ms_dp_metrics_def ms_dp_metrics_def_default(void);
/* Accumulates samples; capacity grows as needed (outside the kernel's steps). */
ms_status ms_dp_metrics_create(const ms_dp_metrics_def *def, ms_dp_metrics **out,
                               ms_error *err);
void ms_dp_metrics_free(ms_dp_metrics *m);
/* Marks an event at time t (before the samples that follow it; events in time order);
 * reference = 1 when it is a position-reference failure (counted in the drive-off:
 * `mobshift run` marks a drift, jump or frozen failure of a device of the DP file's
 * position_references). */
ms_status ms_dp_metrics_event(ms_dp_metrics *m, double t, const char *what, int reference);
/* The last marked event ends at t_end (the failed device's repair): its window closes
 * there even when no later event does. MS_ERR_ARG without an event or before it. */
ms_status ms_dp_metrics_event_end(ms_dp_metrics *m, double t_end);
ms_status ms_dp_metrics_add(ms_dp_metrics *m, const ms_dp_output *o);
void ms_dp_metrics_summary(const ms_dp_metrics *m, ms_dp_summary *out);

#ifdef __cplusplus
}
#endif
#endif /* MOBSHIFT_DP_H */
