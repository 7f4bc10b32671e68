/* Software-in-the-loop plant and batch runner for host simulation and tests.
 *
 * The plant integrates the generated forward dynamics with RK4, the true parameters and an
 * optional ocean current constant in NED and an optional constant external wrench. Each thruster has its own dynamics: the thrust f_i is
 * a state that follows the target F_i(n_i) (zero inside the command deadband) with a first-order
 * lag and an optional rate limit. The controller sees the plant state of `delay` ticks ago, with
 * optional Gaussian noise. sil_run() runs whole missions inside C, so a caller pays one call
 * instead of one per tick. Host only (it calls exp()/log()); not part of the firmware.
 *
 * The pose is the loop's (UVAC_N_POSE): NED position and Euler angles (6), or with
 * attitude = "quaternion" the NED position and the unit quaternion body -> NED, scalar first (7),
 * integrated at any attitude and normalised after every step.
 */
#ifndef UVAC_SIL_H
#define UVAC_SIL_H

#include "uvac_loop.h"

#ifdef __cplusplus
extern "C" {
#endif

#define UVAC_SIL_MAX_DELAY 64 /* ticks of measurement delay the plant can hold */

typedef struct {
  uvac_real eta[UVAC_N_POSE], nu[6];    /* state: NED pose, body velocity */
  uvac_real f[UVAC_N_THRUSTERS];        /* state: thrust of each thruster [N] */
  uvac_real current[3];                 /* m/s, ocean current in NED (constant) */
  uvac_real external[6];                /* constant external wrench (a tether, a ballast error):
                                           force along north, east, down [N], moment about the
                                           body axes [N m] */
  uvac_real theta[UVAC_N_THETA];        /* true parameters of the plant */
  uvac_real theta_b[UVAC_N_THETA_B];    /* true base parameters (for V, L, V_e in the log) */
  uvac_real time_constant[UVAC_N_THRUSTERS]; /* s, first-order lag of the thrust (0: instantaneous) */
  uvac_real rate_limit[UVAC_N_THRUSTERS];    /* N/s, largest |df/dt| (0: none) */
  uvac_real deadband[UVAC_N_THRUSTERS];      /* |n| below this gives no thrust */
  uvac_real noise[12];                  /* std dev of the measurement noise: position [m], attitude
                                           [rad] (Euler angles, or a small body rotation for a
                                           quaternion pose), nu (6) */
  int delay;                            /* measurement delay [ticks], 0 .. UVAC_SIL_MAX_DELAY */
  long ticks;                           /* ticks run so far (the position in past[]) */
  uvac_real past[UVAC_SIL_MAX_DELAY + 1][UVAC_N_POSE + 6]; /* plant [eta, nu] at the last ticks (ring) */
  unsigned long long rng;               /* state of the noise generator (xorshift64*), not 0 */
} UVAC_PREFIX(plant);

/* log row of sil_run() (P = UVAC_N_POSE):
 *   t, eta[P], nu[6] (the plant's true state), x_r[P], e[6] (eta - x_r, yaw wrapped; quaternion:
 *   [p - p_r; 2 eps_e], q_e = q_r^* (x) q with eta_e >= 0), tau[6],
 *   V, L, V_e (true state and parameters), theta_hat[N_THETA_B] (used at the tick),
 *   f[N] (commanded thrust after saturation), n[N], flags, wrench_error, scale,
 *   eta_meas[P], nu_meas[6] (what the loop saw: delayed, noisy), f_actual[N] (delivered thrust) */
#define UVAC_SIL_LOG_COLS \
  (1 + 3 * UVAC_N_POSE + 24 + 3 + UVAC_N_THETA_B + 2 * UVAC_N_THRUSTERS + 3 + UVAC_N_THRUSTERS)

/* UVAC_SIL_LOG_COLS, so foreign callers (ctypes) can check their row layout */
int UVAC_PREFIX(sil_log_cols)(void);

/* Nominal parameters, zero current and external wrench, ideal thrusters, no delay or noise, at rest at eta0. */
void UVAC_PREFIX(plant_init)(UVAC_PREFIX(plant) *plant, const uvac_real *eta0);

/* One step of h seconds under the commands n[N_THRUSTERS]: the thrusters' dynamics (exact for
 * the lag with the target held; a ramp where the rate limit binds), then RK4 of the rigid body
 * with the mean thrust of the step. Returns 0, or -1 if the state became non-finite. */
int UVAC_PREFIX(plant_step)(UVAC_PREFIX(plant) *plant, const uvac_real *n, uvac_real h);

/* Run n_ticks control ticks: measurement = plant state delay ticks ago (+ Gaussian noise of
 * std plant->noise), set-point k = setpoints[P k .. P k + P - 1]; the plant advances substeps steps per
 * tick. log (n_ticks x UVAC_SIL_LOG_COLS, row-major) may be NULL. Returns the number of ticks
 * run (n_ticks unless the plant diverged), or -1 if plant->delay is out of range. */
long UVAC_PREFIX(sil_run)(UVAC_PREFIX(state) *state, UVAC_PREFIX(plant) *plant,
                          const uvac_real *setpoints, long n_ticks, int substeps, uvac_real *log);

#ifdef __cplusplus
}
#endif

#endif /* UVAC_SIL_H */
