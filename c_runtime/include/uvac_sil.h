/* Software-in-the-loop plant and batch runner for host simulation and tests.
 *
 * The plant integrates the generated forward dynamics with RK4 under the thrusts of the
 * commands (f = F(n), tau = B f, held over the step), with the true parameters and an optional
 * ocean current constant in NED. sil_run() runs whole missions inside C, so a caller pays one
 * call instead of one per tick.
 */
#ifndef UVAC_SIL_H
#define UVAC_SIL_H

#include "uvac_loop.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
  uvac_real eta[6], nu[6];              /* state: NED pose, body velocity */
  uvac_real current[3];                 /* m/s, ocean current in NED (constant) */
  uvac_real theta[UVAC_N_THETA];        /* true parameters of the plant */
  uvac_real theta_b[UVAC_N_THETA_B];    /* true base parameters (for V, L, V_e in the log) */
  uvac_real noise[12];                  /* std dev of the measurement noise on eta (6), nu (6) */
  unsigned long long rng;               /* state of the noise generator (xorshift64*), not 0 */
} UVAC_PREFIX(plant);

/* log row of sil_run(): t, eta[6], nu[6], x_r[6], e[6] (eta - x_r, yaw wrapped), tau[6], V, L, V_e
 * (true parameters), theta_hat[N_THETA_B] (used at the tick), f[N], n[N], flags, wrench_error, scale */
#define UVAC_SIL_LOG_COLS (1 + 30 + 3 + UVAC_N_THETA_B + 2 * UVAC_N_THRUSTERS + 3)

/* Nominal parameters, zero current, at rest at eta0. */
void UVAC_PREFIX(plant_init)(UVAC_PREFIX(plant) *plant, const uvac_real *eta0);

/* One RK4 step of h seconds under the commands n[N_THRUSTERS]. Returns 0, or -1 if the state
 * became non-finite. */
int UVAC_PREFIX(plant_step)(UVAC_PREFIX(plant) *plant, const uvac_real *n, uvac_real h);

/* Run n_ticks control ticks: measurement = plant state (+ Gaussian noise of std plant->noise),
 * set-point k = setpoints[6k..6k+5];
 * the plant advances substeps RK4 steps per tick. log (n_ticks x UVAC_SIL_LOG_COLS, row-major)
 * may be NULL. Returns the number of ticks run (n_ticks unless the plant diverged). */
long UVAC_PREFIX(sil_run)(UVAC_PREFIX(state) *state, UVAC_PREFIX(plant) *plant,
                          const uvac_real *setpoints, long n_ticks, int substeps, uvac_real *log);

#ifdef __cplusplus
}
#endif

#endif /* UVAC_SIL_H */
