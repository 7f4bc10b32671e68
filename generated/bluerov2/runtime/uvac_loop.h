/* runtime/uvac_loop.h: a verbatim copy of c_runtime/include/uvac_loop.h, written by uvac 0.1.0 with the generated code (do not edit here). */
/* uvac embedded control loop: one step() per control tick (see c_runtime/README.md).
 *
 * C99, no malloc, no global state, no recursion: all state is in the caller's struct.
 * Include the vehicle binding "uvac_vehicle.h" (generated/<vehicle>/<precision>/) first; every
 * type and function below is prefixed with the vehicle name, e.g. bluerov2_heavy_step().
 */
#ifndef UVAC_LOOP_H
#define UVAC_LOOP_H

#include "uvac_vehicle.h"

#ifdef __cplusplus
extern "C" {
#endif

/* out.flags bits (UVAC_FAULT_*, UVAC_FLAG_*) and config.safe_output values (UVAC_SAFE_ZERO,
 * UVAC_SAFE_HOLD) come with uvac_vehicle.h, generated from codegen/facts.py: one definition for
 * the C, the manifest and the witnesses. */

/* init() result: 0, or the negative code of the first invalid config field
 * (config_error() gives its "field: rule" text) */
enum {
  UVAC_INIT_OK = 0,
  UVAC_INIT_PITCH_MARGIN = -1,      /* finite, > 0 and < pi/2 rad */
  UVAC_INIT_MAX_POSITION = -2,      /* finite and > 0 m */
  UVAC_INIT_MAX_LINEAR_SPEED = -3,  /* finite and > 0 m/s */
  UVAC_INIT_MAX_ANGULAR_SPEED = -4, /* finite and > 0 rad/s */
  UVAC_INIT_SAFE_OUTPUT = -5,       /* UVAC_SAFE_ZERO or UVAC_SAFE_HOLD */
  UVAC_INIT_ADAPTIVE = -6,          /* 0 or 1 */
  UVAC_INIT_START_AT_SETPOINT = -7, /* 0 or 1 */
  UVAC_INIT_THETA_HAT0 = -8,        /* every entry finite */
  UVAC_INIT_DIAGNOSTICS_EVERY = -9  /* >= 0 */
};

typedef struct {
  uvac_real pitch_margin;      /* rad, fault when |pitch| is within this of 90 deg (default 10 deg) */
  uvac_real max_position;      /* m, |x|, |y|, |z| limit (default 1000) */
  uvac_real max_linear_speed;  /* m/s, |u|, |v|, |w| limit (default 5) */
  uvac_real max_angular_speed; /* rad/s, |p|, |q|, |r| limit (default 5) */
  int safe_output;             /* UVAC_SAFE_ZERO (default) or UVAC_SAFE_HOLD */
  int adaptive;                /* 1: adapt theta_hat (27) (default), 0: fixed estimates */
  int start_at_setpoint;       /* 1: reference starts at x_d, 0: at the measured pose (default) */
  int diagnostics_every;       /* V, L, |sigma|, wrench error at every k-th tick (default 1); 0: never
                                * (they read 0 and UVAC_FLAG_DIAGNOSTICS_SKIPPED is set) */
  uvac_real theta_hat0[UVAC_N_THETA_B]; /* initial estimates (default: nominal theta_b) */
} UVAC_PREFIX(config);

typedef struct {
  uvac_real eta[UVAC_N_POSE]; /* NED position [m], then Euler angles [rad] (6) or the unit
                               * quaternion body -> NED, scalar first (7, attitude = quaternion) */
  uvac_real nu[6];            /* body velocity [m/s, rad/s] */
} UVAC_PREFIX(measurement);

typedef struct {
  uvac_real x_d[UVAC_N_POSE]; /* NED set-point [m], then Euler angles [rad] or quaternion */
} UVAC_PREFIX(setpoint);

typedef struct {
  uvac_real tau[6];                   /* commanded generalised force of the law [N, N m] */
  uvac_real tau_achieved[6];          /* wrench of the saturated thrusts B f [N, N m] */
  uvac_real f[UVAC_N_THRUSTERS];      /* thrusts after saturation [N] */
  uvac_real n[UVAC_N_THRUSTERS];      /* thruster commands, within [command_min, command_max] */
  uvac_real V, L;                     /* Lyapunov function (12) and dissipation (11), estimates as truth
                                       * (diagnostics: see config.diagnostics_every) */
  uvac_real sigma_norm;               /* |sigma| of the sliding vector */
  uvac_real wrench_error;             /* |tau_S - (B f)_S| over the controlled DOFs [N, N m] */
  uvac_real scale;                    /* saturation scale s in (0, 1] */
  unsigned flags;                     /* UVAC_FAULT_* and UVAC_FLAG_* bits */
} UVAC_PREFIX(output);

typedef struct {
  UVAC_PREFIX(config) config;
  uvac_real sin_pitch_margin;               /* sin(config.pitch_margin), once at init() */
  uvac_real pitch_clear;                    /* |pitch| at or below it passes the pitch check
                                             * without a cos (pi/2 - margin - 0.01 rad) */
  uvac_real x_r[UVAC_N_POSE];               /* reference pose (as eta) */
  uvac_real xr_dot[6], xr_ddot[6];          /* its rates and accelerations (quaternion: NED
                                             * linear, then the reference's body angular) */
  uvac_real theta_hat[UVAC_N_THETA_B];      /* parameter estimates */
  uvac_real f_last[UVAC_N_THRUSTERS], n_last[UVAC_N_THRUSTERS];
  int started;                              /* the reference has been started */
  int faulted;                              /* the previous tick was a fault */
  unsigned long ticks;                      /* calls of step() */
} UVAC_PREFIX(state);

/* Fill a config with the defaults above. */
void UVAC_PREFIX(default_config)(UVAC_PREFIX(config) *config);

/* Validate the config and reset the state. Returns UVAC_INIT_OK (0), or the negative
 * UVAC_INIT_* code of the first invalid field (see config_error()); the state is then untouched. */
int UVAC_PREFIX(init)(UVAC_PREFIX(state) *state, const UVAC_PREFIX(config) *config);

/* "field: rule" text of an init() error code. */
const char *UVAC_PREFIX(config_error)(int code);

/* One control tick. Returns out->flags: zero fault bits means the commands are the law's. */
unsigned UVAC_PREFIX(step)(UVAC_PREFIX(state) *state, const UVAC_PREFIX(measurement) *measurement,
                           const UVAC_PREFIX(setpoint) *setpoint, UVAC_PREFIX(output) *out);

/* Smallest signed angle: a wrapped to (-pi, pi] (yaw errors and the yaw set-point). */
uvac_real UVAC_PREFIX(ssa)(uvac_real a);

/* sizeof of each struct, so foreign callers (ctypes) can check their layout */
int UVAC_PREFIX(loop_sizes)(int *config, int *state, int *measurement, int *setpoint, int *output);

#ifdef __cplusplus
}
#endif

#endif /* UVAC_LOOP_H */
