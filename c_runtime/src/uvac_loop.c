/* uvac embedded control loop: the tick of c_runtime/README.md. */
#include <string.h>
#include "uvac_loop.h"

#define N_B UVAC_N_THETA_B
#define N_F UVAC_N_THRUSTERS
#define N_P UVAC_N_POSE /* 6: [p; Euler angles], 7: [p; unit quaternion] */

/* x - x is 0 for a finite x and NaN for an infinite or NaN one, and NaN stays in the sum:
 * one subtraction and one addition per value, no branch */
static int all_finite(const uvac_real *x, int n) {
  uvac_real z0 = 0, z1 = 0;
  int i;
  for (i = 0; i + 1 < n; i += 2) {
    z0 += x[i] - x[i];
    z1 += x[i + 1] - x[i + 1];
  }
  if (i < n) z0 += x[i] - x[i];
  z0 += z1;
  return z0 == z0;
}

static void copy(uvac_real *dst, const uvac_real *src, int n) {
  memcpy(dst, src, (size_t)n * sizeof *dst);
}

uvac_real UVAC_PREFIX(ssa)(uvac_real a) {
  return a + UVAC_R(2.0) * UVAC_PI * UVAC_FLOOR((UVAC_PI - a) / (UVAC_R(2.0) * UVAC_PI));
}

#if UVAC_QUATERNION
/* ||q|^2 - 1| within the tolerance: a quaternion the loop may normalise */
static int unit_quaternion(const uvac_real *q) {
  uvac_real n2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
  return UVAC_FABS(n2 - UVAC_R(1.0)) <= UVAC_QUATERNION_TOLERANCE;
}

static void normalised(const uvac_real *pose, uvac_real *out) {
  uvac_real n = UVAC_SQRT(pose[3] * pose[3] + pose[4] * pose[4] + pose[5] * pose[5] + pose[6] * pose[6]);
  int i;
  for (i = 0; i < 3; ++i) out[i] = pose[i];
  for (i = 3; i < 7; ++i) out[i] = pose[i] / n;
}
#endif

void UVAC_PREFIX(default_config)(UVAC_PREFIX(config) *config) {
  config->pitch_margin = UVAC_DEFAULT_PITCH_MARGIN;
  config->max_position = UVAC_DEFAULT_MAX_POSITION;
  config->max_linear_speed = UVAC_DEFAULT_MAX_LINEAR_SPEED;
  config->max_angular_speed = UVAC_DEFAULT_MAX_ANGULAR_SPEED;
  config->safe_output = UVAC_SAFE_ZERO;
  config->adaptive = 1;
  config->start_at_setpoint = 0;
  config->diagnostics_every = 1;
  copy(config->theta_hat0, UVAC_PREFIX(theta_b_nominal), N_B);
}

/* entry -code: the texts generated with the UVAC_INIT_* codes (uvac_vehicle.h) */
static const char *const config_errors[] = {UVAC_INIT_MESSAGES};

const char *UVAC_PREFIX(config_error)(int code) {
  int k = -code;
  return k >= 0 && k < (int)(sizeof config_errors / sizeof config_errors[0]) ? config_errors[k]
                                                                             : "unknown error code";
}

int UVAC_PREFIX(init)(UVAC_PREFIX(state) *state, const UVAC_PREFIX(config) *c) {
  int i;
  if (!(isfinite(c->pitch_margin) && c->pitch_margin > 0 && c->pitch_margin < UVAC_PI / 2))
    return UVAC_INIT_PITCH_MARGIN;
  if (!(isfinite(c->max_position) && c->max_position > 0)) return UVAC_INIT_MAX_POSITION;
  if (!(isfinite(c->max_linear_speed) && c->max_linear_speed > 0)) return UVAC_INIT_MAX_LINEAR_SPEED;
  if (!(isfinite(c->max_angular_speed) && c->max_angular_speed > 0))
    return UVAC_INIT_MAX_ANGULAR_SPEED;
  if (c->safe_output != UVAC_SAFE_ZERO && c->safe_output != UVAC_SAFE_HOLD) return UVAC_INIT_SAFE_OUTPUT;
  if (c->adaptive != 0 && c->adaptive != 1) return UVAC_INIT_ADAPTIVE;
  if (c->start_at_setpoint != 0 && c->start_at_setpoint != 1) return UVAC_INIT_START_AT_SETPOINT;
  if (!all_finite(c->theta_hat0, N_B)) return UVAC_INIT_THETA_HAT0;
  if (c->diagnostics_every < 0) return UVAC_INIT_DIAGNOSTICS_EVERY;
  state->config = *c;
  state->sin_pitch_margin = UVAC_SIN(c->pitch_margin);  /* once, not every tick */
  /* |cos(pitch)| >= sin(margin + 0.01) at or below it, above sin(margin) by >= 0.01^2 / 2 */
  state->pitch_clear = UVAC_PI / 2 - c->pitch_margin - UVAC_R(0.01);
  for (i = 0; i < 6; ++i) state->x_r[i] = state->xr_dot[i] = state->xr_ddot[i] = 0;
  copy(state->theta_hat, c->theta_hat0, N_B);
  for (i = 0; i < N_F; ++i) state->f_last[i] = state->n_last[i] = 0;
  state->started = 0;
  state->faulted = 0;
  state->ticks = 0;
  return UVAC_INIT_OK;
}

static unsigned safe_output(UVAC_PREFIX(state) *st, UVAC_PREFIX(output) *out, unsigned flags) {
  int i, hold = st->config.safe_output == UVAC_SAFE_HOLD;
  for (i = 0; i < N_F; ++i) {
    out->f[i] = hold ? st->f_last[i] : 0;
    out->n[i] = hold ? st->n_last[i] : 0;
  }
  for (i = 0; i < 6; ++i) out->tau[i] = 0;
  UVAC_PREFIX(wrench)(out->f, out->tau_achieved);
  out->V = out->L = out->sigma_norm = out->wrench_error = 0;
  out->scale = 1;
  st->faulted = 1;
  out->flags = flags | UVAC_FLAG_SAFE_OUTPUT;
  return out->flags;
}

static unsigned check_inputs(const UVAC_PREFIX(state) *st, const UVAC_PREFIX(measurement) *m,
                             const UVAC_PREFIX(setpoint) *sp) {
  const UVAC_PREFIX(config) *c = &st->config;
  unsigned flags = 0;
  int i;
  if (!all_finite(m->eta, N_P) || !all_finite(m->nu, 6)) flags |= UVAC_FAULT_INPUT;
  if (!all_finite(sp->x_d, N_P)) flags |= UVAC_FAULT_SETPOINT;
#if UVAC_QUATERNION
  if (!(flags & UVAC_FAULT_INPUT) && !unit_quaternion(m->eta + 3)) flags |= UVAC_FAULT_INPUT;
  if (!(flags & UVAC_FAULT_SETPOINT) && !unit_quaternion(sp->x_d + 3)) flags |= UVAC_FAULT_SETPOINT;
#endif
  if (flags & UVAC_FAULT_INPUT) return flags;
  for (i = 0; i < 3; ++i) {
    if (UVAC_FABS(m->eta[i]) > c->max_position || UVAC_FABS(m->nu[i]) > c->max_linear_speed ||
        UVAC_FABS(m->nu[i + 3]) > c->max_angular_speed)
      flags |= UVAC_FAULT_RANGE;
  }
#if !UVAC_QUATERNION /* a quaternion attitude is nowhere singular */
  /* the cos only where the answer is not already known: the same decision, one libm call less */
  if (UVAC_FABS(m->eta[4]) > st->pitch_clear && UVAC_FABS(UVAC_COS(m->eta[4])) < st->sin_pitch_margin)
    flags |= UVAC_FAULT_PITCH;
#endif
  return flags;
}

/* one estimate's Euler step, clamped to its projection bounds (NaN passes the clamp) */
static uvac_real euler_projected(uvac_real theta, uvac_real rate, int i) {
  uvac_real t = theta + UVAC_PERIOD * rate;
#if UVAC_PROJECTION
  t = t < UVAC_PREFIX(theta_b_lower)[i] ? UVAC_PREFIX(theta_b_lower)[i] : t;
  t = t > UVAC_PREFIX(theta_b_upper)[i] ? UVAC_PREFIX(theta_b_upper)[i] : t;
#else
  (void)i; /* no bounds without projection */
#endif
  return t;
}

unsigned UVAC_PREFIX(step)(UVAC_PREFIX(state) *st, const UVAC_PREFIX(measurement) *m,
                           const UVAC_PREFIX(setpoint) *sp, UVAC_PREFIX(output) *out) {
  const UVAC_PREFIX(config) *c = &st->config;
  /* tau, f, n and the achieved wrench are written straight into *out: a failed guard rewrites
   * every field of it (safe_output), so only the state needs a copy held back until the guard */
  uvac_real x_r[N_P], xr_dot[6], xr_ddot[6], sigma[6], sigma_q[6], e[6];
  uvac_real theta[N_B], rate[N_B], f[N_F], scale, V = 0, L = 0, s2 = 0, e2 = 0;
  uvac_real *tau = out->tau, *f_sat = out->f, *n = out->n, *achieved = out->tau_achieved;
#if UVAC_QUATERNION
  uvac_real eta[N_P], x_d[N_P]; /* the measured and set-point poses, quaternions normalised */
#else
  const uvac_real *eta, *x_d;
#endif
  unsigned flags;
  int i, saturated, diagnose, rc = 0;

  st->ticks++;
  /* 1. input checks */
  flags = check_inputs(st, m, sp);
  if (flags) return safe_output(st, out, flags);
#if UVAC_QUATERNION
  normalised(m->eta, eta);
  normalised(sp->x_d, x_d);
#else
  eta = m->eta;
  x_d = sp->x_d;
#endif

  /* 2. reference model (9): (re)start bumplessly, else one step */
  if (!st->started || st->faulted) {
    for (i = 0; i < N_P; ++i) x_r[i] = (!st->started && c->start_at_setpoint) ? x_d[i] : eta[i];
    for (i = 0; i < 6; ++i) xr_dot[i] = 0;
    rc |= UVAC_PREFIX(reference_accel)(x_r, xr_dot, x_d, xr_ddot); /* the filter's, at rest */
    flags |= UVAC_FLAG_RECOVERED;
  } else {
    rc |= UVAC_PREFIX(reference_model)(st->x_r, st->xr_dot, x_d, x_r, xr_dot, xr_ddot);
  }

  /* 3. control law (19)-(21) and adaptation rate (27) in one generated function (shared
   * subexpressions once), with the estimates of this tick; e and sigma_q for the diagnostics */
  rc |= UVAC_PREFIX(control_step)(eta, m->nu, x_r, xr_dot, xr_ddot, st->theta_hat, tau, sigma,
                                  sigma_q, e, rate);

  /* 4. adaptation: explicit Euler over the period, then the projection bounds (the clamp after
   * the step is the projected step: a rate pushing out of the box ends on its face); a NaN
   * passes the clamp and fails the finiteness check after it */
  if (c->adaptive) {
    /* an even count first: gcc -O2 vectorises a loop only without a remainder */
    for (i = 0; i < N_B - N_B % 2; ++i) theta[i] = euler_projected(st->theta_hat[i], rate[i], i);
    for (; i < N_B; ++i) theta[i] = euler_projected(st->theta_hat[i], rate[i], i);
    if (!all_finite(theta, N_B)) rc = -1;
  } else {
    copy(theta, st->theta_hat, N_B);
  }

  /* 5. allocation (22); 6. direction-preserving saturation; 7. command inversion, clamped */
  rc |= UVAC_PREFIX(allocate)(tau, f);
  saturated = UVAC_PREFIX(saturate)(f, f_sat, &scale);
  UVAC_PREFIX(thrust_to_command)(f_sat, n);
  for (i = 0; i < N_F; ++i) {
    uvac_real above = n[i] < UVAC_PREFIX(command_min)[i] ? UVAC_PREFIX(command_min)[i] : n[i];
    n[i] = above > UVAC_PREFIX(command_max)[i] ? UVAC_PREFIX(command_max)[i] : above; /* NaN stays */
  }
  UVAC_PREFIX(wrench)(f_sat, achieved);

  /* 8. diagnostics at every diagnostics_every-th tick, off the hot path otherwise: V (12) and
   * L (11) with the estimates of this tick as truth, |sigma|, the wrench error */
  diagnose = c->diagnostics_every > 0 && st->ticks % (unsigned long)c->diagnostics_every == 0;
  if (diagnose) {
    rc |= UVAC_PREFIX(diagnostics)(m->nu, e, sigma, sigma_q, st->theta_hat, &V, &L);
    for (i = 0; i < 6; ++i) s2 += sigma[i] * sigma[i];
    for (i = 0; i < UVAC_N_CONTROLLED; ++i) {
      int k = UVAC_PREFIX(controlled_dofs)[i];
      e2 += (tau[k] - achieved[k]) * (tau[k] - achieved[k]);
    }
  } else {
    flags |= UVAC_FLAG_DIAGNOSTICS_SKIPPED;
  }

  /* 9. guard before anything leaves the tick: a failed generated call or a non-finite value */
  if (rc != 0 || !all_finite(tau, 6) || !all_finite(f_sat, N_F) || !all_finite(n, N_F))
    return safe_output(st, out, UVAC_FAULT_INTERNAL);

  /* 10. commit the state and the output */
  copy(st->x_r, x_r, N_P);
  copy(st->xr_dot, xr_dot, 6);
  copy(st->xr_ddot, xr_ddot, 6);
  copy(st->theta_hat, theta, N_B);
  copy(st->f_last, f_sat, N_F);
  copy(st->n_last, n, N_F);
  st->started = 1;
  st->faulted = 0;

  out->V = V;
  out->L = L;
  out->sigma_norm = UVAC_SQRT(s2);
  out->wrench_error = UVAC_SQRT(e2);
  out->scale = scale;
  out->flags = flags | (saturated ? UVAC_FLAG_SATURATED : 0u);
  return out->flags;
}

int UVAC_PREFIX(loop_sizes)(int *config, int *state, int *measurement, int *setpoint, int *output) {
  *config = (int)sizeof(UVAC_PREFIX(config));
  *state = (int)sizeof(UVAC_PREFIX(state));
  *measurement = (int)sizeof(UVAC_PREFIX(measurement));
  *setpoint = (int)sizeof(UVAC_PREFIX(setpoint));
  *output = (int)sizeof(UVAC_PREFIX(output));
  return 0;
}
