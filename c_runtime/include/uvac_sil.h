/* Software-in-the-loop plant and batch runner for host simulation and tests.
 *
 * The plant integrates the generated forward dynamics with RK4, the true parameters and an
 * optional ocean current constant in NED and an optional constant external wrench. Each thruster has its own dynamics: the thrust f_i is
 * a state that follows the target F_i(n_i) (zero inside the command deadband) with a first-order
 * lag and an optional rate limit. The controller sees the plant state of `delay` ticks ago, with
 * optional Gaussian noise. Thrusters may fail (fail_mask from tick fail_start until fail_end): they
 * give no thrust, and measurement.failed reports them to the loop. sil_run() runs whole missions inside C, so a caller pays one call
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

/* The plant struct UVAC_PREFIX(plant), UVAC_SIL_MAX_DELAY (the ticks of delay its ring holds)
 * and the sil_run() log row (UVAC_SIL_LOG_<FIELD>: the first column of each field, and
 * UVAC_SIL_LOG_COLS) come with uvac_vehicle.h: generated, with their comments, from the table in
 * codegen/facts.py (LOOP_STRUCTS["plant"], LOG_ROW) that the ctypes bindings are built from. */

/* UVAC_SIL_LOG_COLS and sizeof(UVAC_PREFIX(plant)), so foreign callers (ctypes) can check their
 * row and plant layouts */
int UVAC_PREFIX(sil_log_cols)(void);
int UVAC_PREFIX(sil_plant_size)(void);

/* Nominal parameters, zero current and external wrench, ideal thrusters, no delay or noise, at rest at eta0. */
void UVAC_PREFIX(plant_init)(UVAC_PREFIX(plant) *plant, const uvac_real *eta0);

/* One step of h seconds under the commands n[N_THRUSTERS]: the thrusters' dynamics (exact for
 * the lag with the target held; a ramp where the rate limit binds), then RK4 of the rigid body
 * with the mean thrust of the step. Returns 0, or -1 when the plant stopped: its state became
 * non-finite, or the vehicle rose above the sea surface (z < 0); plant->stopped says which
 * (UVAC_PLANT_NONFINITE, UVAC_PLANT_SURFACED). */
int UVAC_PREFIX(plant_step)(UVAC_PREFIX(plant) *plant, const uvac_real *n, uvac_real h);

/* Run n_ticks control ticks: measurement = plant state delay ticks ago (+ Gaussian noise of
 * std plant->noise), set-point k = setpoints[P k .. P k + P - 1]; the plant advances substeps steps per
 * tick. log (n_ticks x UVAC_SIL_LOG_COLS, row-major) may be NULL. Returns the number of ticks
 * run (n_ticks unless the plant stopped, plant->stopped), or -1 if plant->delay is out of range. */
long UVAC_PREFIX(sil_run)(UVAC_PREFIX(state) *state, UVAC_PREFIX(plant) *plant,
                          const uvac_real *setpoints, long n_ticks, int substeps, uvac_real *log);

#ifdef __cplusplus
}
#endif

#endif /* UVAC_SIL_H */
