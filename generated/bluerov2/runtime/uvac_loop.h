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

/* The structs of the loop (UVAC_PREFIX(config), measurement, setpoint, output, state) and the
 * UVAC_INIT_* codes of init() come with uvac_vehicle.h too: they are generated, with their
 * comments, from the one table in codegen/facts.py (LOOP_STRUCTS, INIT_ERRORS) that the ctypes
 * bindings are built from, and tests/test_struct_layout.py compares every field's offset and
 * type there with the compiled C. */

/* Fill a config with the defaults (UVAC_DEFAULT_* of uvac_vehicle.h; c_runtime/README.md). */
void UVAC_PREFIX(default_config)(UVAC_PREFIX(config) *config);

/* Validate the config and reset the state. Returns UVAC_INIT_OK (0), or the negative
 * UVAC_INIT_* code of the first invalid field (see config_error()); the state is then untouched. */
int UVAC_PREFIX(init)(UVAC_PREFIX(state) *state, const UVAC_PREFIX(config) *config);

/* "field: rule" text of an init() error code. */
const char *UVAC_PREFIX(config_error)(int code);

/* One control tick. Returns out->flags: zero fault bits means the commands are the law's. */
unsigned UVAC_PREFIX(step)(UVAC_PREFIX(state) *state, const UVAC_PREFIX(measurement) *measurement,
                           const UVAC_PREFIX(setpoint) *setpoint, UVAC_PREFIX(output) *out);

/* The constrained allocation's box QP (docs/loop.md): the thrusts f in [lo, hi] that minimise
 * 1/2 |W_tau^1/2 (B_S f - tau_S)|^2 + 1/2 eps f^T W f for the controlled DOFs of tau (6), by a
 * primal active-set method warm-started from active[] (-1 at lo, 1 at hi, 0 free; updated to the
 * final working set) in at most max_iterations Cholesky solves (the loop: UVAC_QP_MAX_ITERATIONS);
 * iterations: how many it took. Returns 0 (the optimum), 1 (the cap: f is the best feasible
 * iterate, or the scaled pseudo-inverse when that is feasible and better), -1 (an empty or NaN
 * box, max_iterations < 1, or a pivot <= 0: f not written). */
int UVAC_PREFIX(allocate_qp)(const uvac_real *tau, const uvac_real *lo, const uvac_real *hi,
                             int max_iterations, int *active, uvac_real *f, int *iterations);

/* Smallest signed angle: a wrapped to (-pi, pi] (yaw errors and the yaw set-point). */
uvac_real UVAC_PREFIX(ssa)(uvac_real a);

/* sizeof of each struct, so foreign callers (ctypes) can check their layout */
int UVAC_PREFIX(loop_sizes)(int *config, int *state, int *measurement, int *setpoint, int *output);

#ifdef __cplusplus
}
#endif

#endif /* UVAC_LOOP_H */
