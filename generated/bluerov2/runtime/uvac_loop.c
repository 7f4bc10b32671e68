/* runtime/uvac_loop.c: a verbatim copy of c_runtime/src/uvac_loop.c, written by uvac 0.1.0 with the generated code (do not edit here). */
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

/* ---- the box QP of the constrained allocation (docs/loop.md, "Constrained allocation") ------
 * min 1/2 f^T H f - g^T f subject to lo <= f <= hi, g = G tau_S, H positive definite (generated
 * constants UVAC_PREFIX(alloc_H), alloc_G). A primal active-set method over bounded variables:
 * every iterate is feasible and the objective never rises, so the iterate at the cap is the best
 * one found. An iteration is one solve of the free block by Cholesky (stack arrays of N_F^2). */
#define N_K UVAC_N_CONTROLLED
#define H_(i, j) UVAC_PREFIX(alloc_H)[(i) * N_F + (j)]

/* H_FF x = b over the free thrusters idx[0..nf-1], b overwritten by x; -1 for a pivot that is
 * not > 0 (H is positive definite: only rounding or a NaN gets there) */
static int solve_free(const int *idx, int nf, uvac_real *b) {
  uvac_real L[N_F * N_F];
  int i, j, k;
  for (j = 0; j < nf; ++j) {
    uvac_real d = H_(idx[j], idx[j]);
    for (k = 0; k < j; ++k) d -= L[j * N_F + k] * L[j * N_F + k];
    if (!(d > 0)) return -1;
    L[j * N_F + j] = d = UVAC_SQRT(d);
    for (i = j + 1; i < nf; ++i) {
      uvac_real s = H_(idx[i], idx[j]);
      for (k = 0; k < j; ++k) s -= L[i * N_F + k] * L[j * N_F + k];
      L[i * N_F + j] = s / d;
    }
  }
  for (i = 0; i < nf; ++i) {           /* L y = b */
    for (k = 0; k < i; ++k) b[i] -= L[i * N_F + k] * b[k];
    b[i] /= L[i * N_F + i];
  }
  for (i = nf - 1; i >= 0; --i) {      /* L^T x = y */
    for (k = i + 1; k < nf; ++k) b[i] -= L[k * N_F + i] * b[k];
    b[i] /= L[i * N_F + i];
  }
  return 0;
}

/* the minimiser over the free thrusters (active[i] == 0) with the others at their bounds x:
 * H_FF x_F = g_F - H_FA x_A; x_F into sub[0..nf-1], their indices into idx */
static int subproblem(const uvac_real *g, const uvac_real *x, const int *active, int *idx,
                      uvac_real *sub, int *nf) {
  int i, j, n = 0;
  for (i = 0; i < N_F; ++i) {
    if (active[i]) continue;
    sub[n] = g[i];
    for (j = 0; j < N_F; ++j)
      if (active[j]) sub[n] -= H_(i, j) * x[j];
    idx[n++] = i;
  }
  *nf = n;
  return solve_free(idx, n, sub);
}

static uvac_real qp_objective(const uvac_real *g, const uvac_real *x) {
  uvac_real J = 0;
  int i, j;
  for (i = 0; i < N_F; ++i) {
    uvac_real Hx = 0;
    for (j = 0; j < N_F; ++j) Hx += H_(i, j) * x[j];
    J += x[i] * (UVAC_R(0.5) * Hx - g[i]);
  }
  return J;
}

int UVAC_PREFIX(allocate_qp)(const uvac_real *tau, const uvac_real *lo, const uvac_real *hi,
                             int max_iterations, int *active, uvac_real *f, int *iterations) {
  uvac_real g[N_F], x[N_F], sub[N_F], scale_g = 0, scale_h = 0, tol;
  int idx[N_F], i, j, nf, it = 0, optimal = 0, released = -1;
  for (i = 0; i < N_F; ++i) {
    g[i] = 0;
    for (j = 0; j < N_K; ++j) g[i] += UVAC_PREFIX(alloc_G)[i * N_K + j] * tau[UVAC_PREFIX(controlled_dofs)[j]];
    if (!(lo[i] <= hi[i])) { /* an empty box (or a NaN bound): no feasible thrust */
      *iterations = 0;
      return -1;
    }
    /* the warm start's bounds; a box of one point ([0, 0]: a failed thruster) stays fixed */
    if (lo[i] == hi[i]) active[i] = 1;
    active[i] = active[i] < 0 ? -1 : active[i] > 0 ? 1 : 0;
    x[i] = active[i] < 0 ? lo[i] : hi[i];
    scale_g = UVAC_FABS(g[i]) > scale_g ? UVAC_FABS(g[i]) : scale_g;
    scale_h = H_(i, i) > scale_h ? H_(i, i) : scale_h;
  }
  /* the first iterate: the warm start's subproblem, clamped into the box (the clamped thrusters
   * join the working set at their bounds): feasible, whatever the last tick left. With every
   * thruster free (the usual tick) the subproblem's minimiser is the generated K tau_S,
   * K = H^-1 G: no factorisation */
  for (i = 0, nf = 0; i < N_F; ++i) nf += active[i] == 0;
  if (max_iterations < 1) {
    *iterations = 0;
    return -1;
  }
  if (nf == N_F) {
    for (i = 0; i < N_F; ++i) {
      sub[i] = 0;
      for (j = 0; j < N_K; ++j) sub[i] += UVAC_PREFIX(alloc_K)[i * N_K + j] * tau[UVAC_PREFIX(controlled_dofs)[j]];
      idx[i] = i;
    }
  } else if (subproblem(g, x, active, idx, sub, &nf)) {
    *iterations = 0;
    return -1;
  }
  it = 1;
  optimal = 1;
  for (j = 0; j < nf; ++j) {
    i = idx[j];
    if (sub[j] < lo[i]) x[i] = lo[i], active[i] = -1, optimal = 0;
    else if (sub[j] > hi[i]) x[i] = hi[i], active[i] = 1, optimal = 0;
    else x[i] = sub[j];
  }
  for (;;) {
    if (!optimal) {
      uvac_real alpha = 1;
      int block = -1;
      if (it >= max_iterations) break;
      if (subproblem(g, x, active, idx, sub, &nf)) {
        *iterations = it;
        return -1;
      }
      ++it;
      /* the longest step towards the subproblem's minimiser that stays in the box */
      for (j = 0; j < nf; ++j) {
        uvac_real p = sub[j] - x[idx[j]];
        i = idx[j];
        if (p < 0 && x[i] + p < lo[i] && (lo[i] - x[i]) / p < alpha) alpha = (lo[i] - x[i]) / p, block = j;
        if (p > 0 && x[i] + p > hi[i] && (hi[i] - x[i]) / p < alpha) alpha = (hi[i] - x[i]) / p, block = j;
      }
      for (j = 0; j < nf; ++j) x[idx[j]] = block < 0 ? sub[j] : x[idx[j]] + alpha * (sub[j] - x[idx[j]]);
      if (block >= 0) { /* a bound stops the step: it joins the working set */
        i = idx[block];
        active[i] = sub[block] < x[i] ? -1 : 1;
        x[i] = active[i] < 0 ? lo[i] : hi[i];
        /* the thruster just released, back at once without a step: its multiplier's sign was
         * rounding (the bound is where the optimum is, to the precision): stop, not cycle */
        if (i == released && alpha == 0) {
          optimal = 1;
          break;
        }
        continue;
      }
      optimal = 1;
    }
    {
      /* optimal over the working set: the multipliers of its bounds, the gradient's sign at a
       * bound (>= 0 at lo, <= 0 at hi); free the most negative one, or stop */
      uvac_real worst = 0, scale_x = 0;
      int release = -1;
      for (i = 0; i < N_F; ++i) scale_x = UVAC_FABS(x[i]) > scale_x ? UVAC_FABS(x[i]) : scale_x;
      tol = UVAC_QP_TOLERANCE * (scale_g + scale_h * scale_x); /* relative to g and H x */
      for (i = 0; i < N_F; ++i) {
        uvac_real grad = -g[i], lambda;
        if (!active[i] || lo[i] == hi[i]) continue;
        for (j = 0; j < N_F; ++j) grad += H_(i, j) * x[j];
        lambda = active[i] < 0 ? grad : -grad;
        if (lambda < -tol && lambda < worst) worst = lambda, release = i;
      }
      if (release < 0) break;
      active[release] = 0;
      released = release;
      optimal = 0;
    }
  }
  copy(f, x, N_F);
  *iterations = it;
  if (optimal) return 0;
  /* the cap: the best iterate, or the scaled pseudo-inverse where it is feasible and better */
  {
    uvac_real f0[N_F], fs[N_F], s;
    int feasible = 1;
    UVAC_PREFIX(allocate)(tau, f0);
    UVAC_PREFIX(saturate)(f0, fs, &s);
    for (i = 0; i < N_F; ++i) feasible &= fs[i] >= lo[i] && fs[i] <= hi[i];
    if (feasible && qp_objective(g, fs) < qp_objective(g, x)) copy(f, fs, N_F);
  }
  return 1;
}

/* the controlled DOFs the healthy thrusters (bit i of failed clear) cannot produce: DOF k is lost
 * when e_k keeps a residual above UVAC_RANK_TOLERANCE after its projection onto the healthy
 * columns of B_S (Gram-Schmidt, twice per column for float; a column kept when its residual is
 * above UVAC_RANK_TOLERANCE of its norm); a mask of DOFs, bit k for DOF k (surge 0 ... yaw 5) */
static unsigned lost_dofs(unsigned failed) {
  uvac_real q[N_K][N_K];
  unsigned lost = 0;
  int r = 0, i, j, k, pass;
  for (j = 0; j < N_F && r < N_K; ++j) {
    uvac_real v[N_K], n0 = 0, n1 = 0;
    if (failed >> j & 1u) continue;
    for (i = 0; i < N_K; ++i) {
      v[i] = UVAC_PREFIX(B_alloc)[UVAC_PREFIX(controlled_dofs)[i] * N_F + j];
      n0 += v[i] * v[i];
    }
    for (pass = 0; pass < 2; ++pass) {
      for (k = 0; k < r; ++k) {
        uvac_real d = 0;
        for (i = 0; i < N_K; ++i) d += q[k][i] * v[i];
        for (i = 0; i < N_K; ++i) v[i] -= d * q[k][i];
      }
    }
    for (i = 0; i < N_K; ++i) n1 += v[i] * v[i];
    if (!(n1 > UVAC_RANK_TOLERANCE * UVAC_RANK_TOLERANCE * n0)) continue;
    n1 = UVAC_SQRT(n1);
    for (i = 0; i < N_K; ++i) q[r][i] = v[i] / n1;
    ++r;
  }
  for (i = 0; i < N_K; ++i) {
    uvac_real e[N_K], n2 = 0;
    for (k = 0; k < N_K; ++k) e[k] = k == i;
    for (k = 0; k < r; ++k) {
      uvac_real d = q[k][i];
      for (j = 0; j < N_K; ++j) e[j] -= d * q[k][j];
    }
    for (k = 0; k < N_K; ++k) n2 += e[k] * e[k];
    if (n2 > UVAC_RANK_TOLERANCE * UVAC_RANK_TOLERANCE) lost |= 1u << UVAC_PREFIX(controlled_dofs)[i];
  }
  return lost;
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
  config->anti_windup = UVAC_DEFAULT_ANTI_WINDUP;
  config->degraded_speed = UVAC_DEFAULT_DEGRADED_SPEED;
  config->degraded_turn_rate = UVAC_DEFAULT_DEGRADED_TURN_RATE;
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
  if (c->anti_windup != UVAC_WINDUP_OFF && c->anti_windup != UVAC_WINDUP_SCALE &&
      c->anti_windup != UVAC_WINDUP_FREEZE)
    return UVAC_INIT_ANTI_WINDUP;
  if (!(isfinite(c->degraded_speed) && c->degraded_speed >= 0)) return UVAC_INIT_DEGRADED_SPEED;
  if (!(isfinite(c->degraded_turn_rate) && c->degraded_turn_rate >= 0))
    return UVAC_INIT_DEGRADED_TURN_RATE;
  state->config = *c;
  state->sin_pitch_margin = UVAC_SIN(c->pitch_margin);  /* once, not every tick */
  /* |cos(pitch)| >= sin(margin + 0.01) at or below it, above sin(margin) by >= 0.01^2 / 2 */
  state->pitch_clear = UVAC_PI / 2 - c->pitch_margin - UVAC_R(0.01);
  for (i = 0; i < 6; ++i) state->xr_dot[i] = state->xr_ddot[i] = 0;
  for (i = 0; i < N_P; ++i) state->x_g[i] = state->x_r[i] = 0;
  copy(state->theta_hat, c->theta_hat0, N_B);
  for (i = 0; i < N_F; ++i) state->f_last[i] = state->n_last[i] = 0;
  for (i = 0; i < N_F; ++i) state->active[i] = 0;
  state->failed = 0;
  state->lost_dofs = 0;
  state->started = 0;
  state->faulted = 0;
  state->ticks = 0;
  return UVAC_INIT_OK;
}

static unsigned safe_output(UVAC_PREFIX(state) *st, UVAC_PREFIX(output) *out, unsigned flags) {
  int i, hold = st->config.safe_output == UVAC_SAFE_HOLD;
  for (i = 0; i < N_F; ++i) { /* a failed thruster gets zero thrust, held or not */
    int on = hold && !(st->failed >> i & 1u);
    out->f[i] = on ? st->f_last[i] : 0;
    out->n[i] = on ? st->n_last[i] : 0;
  }
  for (i = 0; i < 6; ++i) out->tau[i] = 0;
  UVAC_PREFIX(wrench)(out->f, out->tau_achieved);
  out->V = out->L = out->sigma_norm = out->wrench_error = 0;
  out->scale = 1;
  out->iterations = 0;
  out->lost_dofs = st->lost_dofs;
  st->faulted = 1;
  out->flags = flags | UVAC_FLAG_SAFE_OUTPUT | (st->failed ? UVAC_FLAG_THRUSTER_FAILED : 0u);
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

/* ---- the set-point governor (docs/loop.md, "Flying on with a failed thruster") ---------------
 * g: the set-point one period on from `from` toward x_d: its position along the straight line by
 * at most speed * period, its attitude by at most turn * period (Euler: the angle vector, the yaw
 * difference the short way; quaternion: along the geodesic). A limit of 0, or x_d within the
 * step, gives x_d's part itself (bit for bit). */
static void toward(uvac_real *g, const uvac_real *from, const uvac_real *d, const uvac_real *x_d,
                   uvac_real step) {
  uvac_real n2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
  int i;
  if (step > 0 && n2 > step * step) {
    uvac_real k = step / UVAC_SQRT(n2);
    for (i = 0; i < 3; ++i) g[i] = from[i] + k * d[i];
  } else {
    for (i = 0; i < 3; ++i) g[i] = x_d[i];
  }
}

static void governed(const uvac_real *from, const uvac_real *x_d, const UVAC_PREFIX(config) *c,
                     uvac_real *g) {
  uvac_real d[3], turn = c->degraded_turn_rate * UVAC_PERIOD;
  int i;
  for (i = 0; i < 3; ++i) d[i] = x_d[i] - from[i];
  toward(g, from, d, x_d, c->degraded_speed * UVAC_PERIOD);
#if UVAC_QUATERNION
  {
    /* r = conj(from) x_d, the rotation still to go (the short way: r_w >= 0); its half angle
     * atan2(|r_v|, r_w) beyond turn / 2 when |r_v| cos(turn/2) > r_w sin(turn/2) */
    const uvac_real *a = from + 3, *b = x_d + 3;
    uvac_real r[4], s2, s, ch, sh;
    r[0] = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
    r[1] = a[0] * b[1] - a[1] * b[0] - a[2] * b[3] + a[3] * b[2];
    r[2] = a[0] * b[2] + a[1] * b[3] - a[2] * b[0] - a[3] * b[1];
    r[3] = a[0] * b[3] - a[1] * b[2] + a[2] * b[1] - a[3] * b[0];
    if (r[0] < 0)
      for (i = 0; i < 4; ++i) r[i] = -r[i];
    s2 = r[1] * r[1] + r[2] * r[2] + r[3] * r[3];
    s = UVAC_SQRT(s2);
    ch = UVAC_COS(turn / 2);
    sh = UVAC_SIN(turn / 2);
    if (turn > 0 && s * ch > r[0] * sh) {
      /* g = from x [cos(turn/2); sin(turn/2) r_v / |r_v|], normalised */
      uvac_real u[4], n;
      u[0] = ch;
      for (i = 1; i < 4; ++i) u[i] = sh * r[i] / s;
      g[3] = a[0] * u[0] - a[1] * u[1] - a[2] * u[2] - a[3] * u[3];
      g[4] = a[0] * u[1] + a[1] * u[0] + a[2] * u[3] - a[3] * u[2];
      g[5] = a[0] * u[2] - a[1] * u[3] + a[2] * u[0] + a[3] * u[1];
      g[6] = a[0] * u[3] + a[1] * u[2] - a[2] * u[1] + a[3] * u[0];
      n = UVAC_SQRT(g[3] * g[3] + g[4] * g[4] + g[5] * g[5] + g[6] * g[6]);
      for (i = 3; i < 7; ++i) g[i] /= n;
    } else {
      for (i = 3; i < 7; ++i) g[i] = x_d[i];
    }
  }
#else
  for (i = 0; i < 3; ++i) d[i] = x_d[3 + i] - from[3 + i];
  d[2] = UVAC_PREFIX(ssa)(d[2]);
  toward(g + 3, from + 3, d, x_d + 3, turn);
#endif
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
  uvac_real x_r[N_P], x_g[N_P], xr_dot[6], xr_ddot[6], sigma[6], sigma_q[6], e[6];
  uvac_real theta[N_B], rate[N_B], f[N_F], scale, V = 0, L = 0, s2 = 0, e2 = 0;
  uvac_real *tau = out->tau, *f_sat = out->f, *n = out->n, *achieved = out->tau_achieved;
#if UVAC_QUATERNION
  uvac_real eta[N_P], x_d[N_P]; /* the measured and set-point poses, quaternions normalised */
#else
  const uvac_real *eta, *x_d;
#endif
  uvac_real lo[N_F], hi[N_F];
  unsigned flags, failed = m->failed & (N_F < 32 ? (1u << N_F) - 1u : ~0u); /* bits >= N ignored */
  const uvac_real *chase;
  int i, saturated = 0, diagnose, restart, rc = 0, iterations = 0, active[N_F];

  st->ticks++;
  /* 0. the failure mask: its lost DOFs when it changes (a function of the mask alone, so
   * computed on faulted ticks too); a failed thruster's box is [0, 0] */
  if (failed != st->failed) {
    st->failed = failed;
    st->lost_dofs = lost_dofs(failed);
  }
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
  chase = x_d; /* what the reference chases: x_d, or the governed x_g */

  /* 2. reference model (9): (re)start bumplessly, else one step, chasing x_g: x_d, or while a
   * thruster is failed the governed set-point, one period on toward x_d (from the restart pose,
   * else from the last x_g) */
  restart = !st->started || st->faulted;
  if (restart) {
    for (i = 0; i < N_P; ++i) x_r[i] = (!st->started && c->start_at_setpoint) ? x_d[i] : eta[i];
    for (i = 0; i < 6; ++i) xr_dot[i] = 0;
  }
  if (failed) {
    governed(restart ? x_r : st->x_g, x_d, c, x_g);
    chase = x_g;
  }
  if (restart) {
    rc |= UVAC_PREFIX(reference_accel)(x_r, xr_dot, chase, xr_ddot); /* the filter's, at rest */
    flags |= UVAC_FLAG_RECOVERED;
  } else {
    rc |= UVAC_PREFIX(reference_model)(st->x_r, st->xr_dot, chase, x_r, xr_dot, xr_ddot);
  }

  /* 3. control law (19)-(21) and adaptation rate (27) in one generated function (shared
   * subexpressions once), with the estimates of this tick; e and sigma_q for the diagnostics */
  rc |= UVAC_PREFIX(control_step)(eta, m->nu, x_r, xr_dot, xr_ddot, st->theta_hat, tau, sigma,
                                  sigma_q, e, rate);

  /* 4.-5. allocation: the box QP (constrained, or around a failed thruster), warm-started
   * from the last valid tick's working set; else (22) and the direction-preserving saturation */
  if (UVAC_ALLOCATION_CONSTRAINED || failed) {
    int capped;
    for (i = 0; i < N_F; ++i) {
      int off = failed >> i & 1u;
      lo[i] = off ? 0 : UVAC_PREFIX(thrust_min)[i];
      hi[i] = off ? 0 : UVAC_PREFIX(thrust_max)[i];
      active[i] = st->active[i];
    }
    capped = UVAC_PREFIX(allocate_qp)(tau, lo, hi, UVAC_QP_MAX_ITERATIONS, active, f_sat, &iterations);
    if (capped < 0) rc = -1;
    if (capped > 0) flags |= UVAC_FLAG_ALLOCATION_CAPPED;
    for (i = 0; i < N_F; ++i) saturated |= active[i] != 0 && !(failed >> i & 1u);
    scale = 1;
  } else {
    rc |= UVAC_PREFIX(allocate)(tau, f);
    saturated = UVAC_PREFIX(saturate)(f, f_sat, &scale);
    for (i = 0; i < N_F; ++i) active[i] = 0;
  }
  UVAC_PREFIX(wrench)(f_sat, achieved);

  /* 6. adaptation after the allocation (docs/controller.md, "Adaptation and saturation"): on a
   * tick the thrusters did not deliver tau (a healthy thruster at a limit, or a failure mask
   * that loses a controlled DOF; a failure the healthy thrusters make up for is delivered) the
   * rate (27) is scaled by k (anti_windup): 0 (freeze), or the delivered fraction
   * <tau_a, tau>_S / |tau_S|^2 clamped to [0, 1] (scale), 1 (off: the paper's law). Then explicit
   * Euler over the period and the projection bounds (the clamp after the step is the projected
   * step: a rate pushing out of the box ends on its face); a NaN passes the clamp and fails the
   * finiteness check after it */
  if (c->adaptive) {
    uvac_real k = 1;
    if ((saturated || st->lost_dofs) && c->anti_windup != UVAC_WINDUP_OFF) {
      uvac_real num = 0, den = 0;
      for (i = 0; i < N_K; ++i) {
        int d = UVAC_PREFIX(controlled_dofs)[i];
        num += achieved[d] * tau[d];
        den += tau[d] * tau[d];
      }
      k = c->anti_windup == UVAC_WINDUP_FREEZE ? 0 : den > 0 ? num / den : 1;
      k = k < 0 ? 0 : k > 1 ? 1 : k;
    }
    if (k != 1) /* a delivered tick (the usual one) pays nothing */
      for (i = 0; i < N_B; ++i) rate[i] *= k;
    /* an even count first: gcc -O2 vectorises a loop only without a remainder */
    for (i = 0; i < N_B - N_B % 2; ++i) theta[i] = euler_projected(st->theta_hat[i], rate[i], i);
    for (; i < N_B; ++i) theta[i] = euler_projected(st->theta_hat[i], rate[i], i);
    if (!all_finite(theta, N_B)) rc = -1;
  } else {
    copy(theta, st->theta_hat, N_B);
  }

  /* 7. command inversion, clamped; a failed thruster's command is the zero-thrust command 0 */
  UVAC_PREFIX(thrust_to_command)(f_sat, n);
  for (i = 0; i < N_F; ++i) {
    uvac_real above = n[i] < UVAC_PREFIX(command_min)[i] ? UVAC_PREFIX(command_min)[i] : n[i];
    n[i] = above > UVAC_PREFIX(command_max)[i] ? UVAC_PREFIX(command_max)[i] : above; /* NaN stays */
    if (failed >> i & 1u) n[i] = 0;
  }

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
  copy(st->x_g, chase, N_P);
  copy(st->x_r, x_r, N_P);
  copy(st->xr_dot, xr_dot, 6);
  copy(st->xr_ddot, xr_ddot, 6);
  copy(st->theta_hat, theta, N_B);
  copy(st->f_last, f_sat, N_F);
  copy(st->n_last, n, N_F);
  for (i = 0; i < N_F; ++i) st->active[i] = active[i];
  st->started = 1;
  st->faulted = 0;

  out->V = V;
  out->L = L;
  out->sigma_norm = UVAC_SQRT(s2);
  out->wrench_error = UVAC_SQRT(e2);
  out->scale = scale;
  out->iterations = iterations;
  out->lost_dofs = st->lost_dofs;
  out->flags = flags | (saturated ? UVAC_FLAG_SATURATED : 0u) | (failed ? UVAC_FLAG_THRUSTER_FAILED : 0u);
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
