/* SIL plant and batch runner (see uvac_sil.h). The pose is the loop's: Euler angles, or with
 * UVAC_QUATERNION the unit quaternion [p; q], integrated by RK4 and normalised after every step. */
#include "uvac_sil.h"

#define N_F UVAC_N_THRUSTERS
#define N_P UVAC_N_POSE
#define N_X (UVAC_N_POSE + 6) /* plant state [eta; nu] */
#define RING (UVAC_SIL_MAX_DELAY + 1)

int UVAC_PREFIX(sil_log_cols)(void) { return UVAC_SIL_LOG_COLS; }

int UVAC_PREFIX(sil_plant_size)(void) { return (int)sizeof(UVAC_PREFIX(plant)); }

void UVAC_PREFIX(plant_init)(UVAC_PREFIX(plant) *p, const uvac_real *eta0) {
  int i, k;
  for (i = 0; i < N_P; ++i) p->eta[i] = eta0[i];
  for (i = 0; i < 6; ++i) p->nu[i] = 0;
  for (i = 0; i < N_F; ++i) p->f[i] = p->time_constant[i] = p->rate_limit[i] = p->deadband[i] = 0;
  for (i = 0; i < 3; ++i) p->current[i] = 0;
  for (i = 0; i < 6; ++i) p->external[i] = 0;
  for (i = 0; i < UVAC_N_THETA; ++i) p->theta[i] = UVAC_PREFIX(theta_nominal)[i];
  for (i = 0; i < UVAC_N_THETA_B; ++i) p->theta_b[i] = UVAC_PREFIX(theta_b_nominal)[i];
  for (i = 0; i < 12; ++i) p->noise[i] = 0;
  for (k = 0; k < RING; ++k)
    for (i = 0; i < N_X; ++i) p->past[k][i] = 0;
  p->delay = 0;
  p->fail_mask = 0;
  p->fail_start = 0;
  p->fail_end = -1;
  p->fail_silent = 0;
  p->failed = 0;
  p->ticks = 0;
  p->stopped = 0;
  p->rng = 0x9E3779B97F4A7C15ull;
}

/* xorshift64* uniform in (0, 1) with 24-bit resolution, then Box-Muller, in the build's own
 * precision: host simulation only, the generator state lives in the plant */
static uvac_real uniform(unsigned long long *s) {
  unsigned long long x = *s;
  x ^= x >> 12;
  x ^= x << 25;
  x ^= x >> 27;
  *s = x;
  return ((uvac_real)((x * 0x2545F4914F6CDD1Dull) >> 40) + UVAC_R(0.5)) / UVAC_R(16777216.0);
}

static uvac_real gaussian(unsigned long long *s) {
  uvac_real u1 = uniform(s), u2 = uniform(s);
  return UVAC_SQRT(UVAC_R(-2.0) * UVAC_LOG(u1)) * UVAC_COS(UVAC_R(2.0) * UVAC_PI * u2);
}

/* thrust of each thruster over a step of h: the state f moves toward the target F(n) (0 inside
 * the deadband) by the exact first-order lag, then at most rate_limit * h; fbar is its mean over
 * the step (exact for the lag and for a ramp) */
static void thrusters_step(UVAC_PREFIX(plant) *p, const uvac_real *n, uvac_real h, uvac_real *fbar) {
  uvac_real target[N_F];
  int i;
  UVAC_PREFIX(command_to_thrust)(n, target);
  for (i = 0; i < N_F; ++i) {
    uvac_real f = p->f[i], T = p->time_constant[i], r = p->rate_limit[i], f_new, mean;
    if (UVAC_FABS(n[i]) < p->deadband[i]) target[i] = 0;
    if (p->failed >> i & 1u) target[i] = 0; /* a failed thruster gives no thrust (its lag decays) */
    if (T > 0) {
      uvac_real x = h / T, decay = -UVAC_EXPM1(-x); /* 1 - e^{-h/T} */
      f_new = target[i] + (f - target[i]) * (1 - decay);
      mean = target[i] + (f - target[i]) * decay / x;
    } else {
      f_new = mean = target[i];
    }
    if (r > 0 && UVAC_FABS(f_new - f) > r * h) {
      uvac_real step = f_new > f ? r * h : -r * h;
      f_new = f + step;
      mean = f + step / 2;
    }
    p->f[i] = f_new;
    fbar[i] = mean;
  }
}

#if UVAC_QUATERNION
/* q / |q| of a measured quaternion after its noise rotation */
static void normalise_quaternion(uvac_real *q) {
  uvac_real n = UVAC_SQRT(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  int i;
  for (i = 0; i < 4; ++i) q[i] /= n;
}
#endif

int UVAC_PREFIX(plant_step)(UVAC_PREFIX(plant) *p, const uvac_real *n, uvac_real h) {
  uvac_real fbar[N_F], tau[6];
  int i;
  thrusters_step(p, n, h, fbar);
  UVAC_PREFIX(wrench)(fbar, tau);
  {
    /* the four stages in one generated call, the external wrench turned at each stage, a
     * quaternion normalised after the step */
    uvac_real eta[N_P], nu[6];
    UVAC_PREFIX(plant_rk4)(p->eta, p->nu, tau, p->current, p->theta, p->external, &h, eta, nu);
    for (i = 0; i < N_P; ++i) p->eta[i] = eta[i];
    for (i = 0; i < 6; ++i) p->nu[i] = nu[i];
  }
  for (i = 0; i < N_P; ++i) {
    if (!isfinite(p->eta[i])) p->stopped = UVAC_PLANT_NONFINITE;
  }
  for (i = 0; i < 6; ++i) {
    if (!isfinite(p->nu[i])) p->stopped = UVAC_PLANT_NONFINITE;
  }
  if (!p->stopped && p->eta[2] < 0) p->stopped = UVAC_PLANT_SURFACED; /* z of NED: above the sea */
  return p->stopped ? -1 : 0;
}

/* the measurement of this tick: the plant state `delay` ticks ago (the oldest one held before
 * that many ticks have run), plus noise drawn eta[i], nu[i] in turn where its std is non-zero;
 * with a quaternion pose the attitude noise is a small body rotation d (std noise[3..5] rad
 * per axis): q (x) [1; d/2], normalised */
static void measure(UVAC_PREFIX(plant) *p, UVAC_PREFIX(measurement) *m) {
  long back = p->ticks < p->delay ? p->ticks : p->delay;
  const uvac_real *seen = p->past[(p->ticks - back) % RING];
  uvac_real d[6];
  int i;
  /* the thrusters failed at this tick: from fail_start until fail_end (never when < 0),
   * reported to the loop at once (ESC telemetry, not the delayed navigation), unless silent */
  p->failed = p->ticks >= p->fail_start && (p->fail_end < 0 || p->ticks < p->fail_end) ? p->fail_mask : 0u;
  m->failed = p->fail_silent ? 0u : p->failed;
  for (i = 0; i < N_P; ++i) p->past[p->ticks % RING][i] = p->eta[i];
  for (i = 0; i < 6; ++i) p->past[p->ticks % RING][N_P + i] = p->nu[i];
  for (i = 0; i < 6; ++i) {
    d[i] = p->noise[i] != 0 ? p->noise[i] * gaussian(&p->rng) : 0;
    m->nu[i] = seen[N_P + i] + (p->noise[6 + i] != 0 ? p->noise[6 + i] * gaussian(&p->rng) : 0);
  }
#if UVAC_QUATERNION
  {
    const uvac_real *q = seen + 3, h0 = d[3] / 2, h1 = d[4] / 2, h2 = d[5] / 2;
    for (i = 0; i < 3; ++i) m->eta[i] = seen[i] + d[i];
    m->eta[3] = q[0] - q[1] * h0 - q[2] * h1 - q[3] * h2;
    m->eta[4] = q[1] + q[0] * h0 + q[2] * h2 - q[3] * h1;
    m->eta[5] = q[2] + q[0] * h1 + q[3] * h0 - q[1] * h2;
    m->eta[6] = q[3] + q[0] * h2 + q[1] * h1 - q[2] * h0;
    normalise_quaternion(m->eta + 3);
  }
#else
  for (i = 0; i < 6; ++i) m->eta[i] = seen[i] + d[i];
#endif
}

static void put(uvac_real *dst, const uvac_real *src, int n) {
  int i;
  for (i = 0; i < n; ++i) dst[i] = src[i];
}

/* e of the log: eta - x_r with the yaw wrapped, or [p - p_r; 2 eps_e] of q_e = q_r^* (x) q
 * signed for the shorter rotation (eta_e >= 0) */
static void tracking_error(const uvac_real *eta, const uvac_real *x_r, uvac_real *e) {
  int i;
  for (i = 0; i < 3; ++i) e[i] = eta[i] - x_r[i];
#if UVAC_QUATERNION
  {
    const uvac_real *q = eta + 3, *r = x_r + 3;
    uvac_real e0 = r[0] * q[0] + r[1] * q[1] + r[2] * q[2] + r[3] * q[3];
    uvac_real sign = e0 < 0 ? UVAC_R(-2.0) : UVAC_R(2.0);
    e[3] = sign * (r[0] * q[1] - r[1] * q[0] - (r[2] * q[3] - r[3] * q[2]));
    e[4] = sign * (r[0] * q[2] - r[2] * q[0] - (r[3] * q[1] - r[1] * q[3]));
    e[5] = sign * (r[0] * q[3] - r[3] * q[0] - (r[1] * q[2] - r[2] * q[1]));
  }
#else
  for (i = 3; i < 6; ++i) e[i] = eta[i] - x_r[i];
  e[5] = UVAC_PREFIX(ssa)(e[5]);
#endif
}

long UVAC_PREFIX(sil_run)(UVAC_PREFIX(state) *st, UVAC_PREFIX(plant) *p, const uvac_real *setpoints,
                          long n_ticks, int substeps, uvac_real *log) {
  UVAC_PREFIX(measurement) m;
  UVAC_PREFIX(setpoint) sp;
  UVAC_PREFIX(output) out;
  uvac_real theta_used[UVAC_N_THETA_B], f_actual[N_F], e[6], V, L, V_e;
  const uvac_real h = UVAC_PERIOD / (uvac_real)substeps;
  long k;
  int i, s;
  if (p->delay < 0 || p->delay > UVAC_SIL_MAX_DELAY) return -1;
  for (k = 0; k < n_ticks; ++k) {
    if (p->stopped) return k;
    measure(p, &m);
    for (i = 0; i < N_P; ++i) sp.x_d[i] = setpoints[N_P * k + i];
    for (i = 0; i < UVAC_N_THETA_B; ++i) theta_used[i] = st->theta_hat[i];
    for (i = 0; i < N_F; ++i) f_actual[i] = p->f[i];
    UVAC_PREFIX(step)(st, &m, &sp, &out);
    if (log) { /* each field at its column of the generated row layout (UVAC_SIL_LOG_*) */
      uvac_real *row = log + k * UVAC_SIL_LOG_COLS;
      UVAC_PREFIX(lyapunov)(p->eta, p->nu, st->x_r, st->xr_dot, st->xr_ddot, p->theta_b, theta_used,
                            &V, &L, &V_e);
      tracking_error(p->eta, st->x_r, e);
      row[UVAC_SIL_LOG_T] = (uvac_real)p->ticks * UVAC_PERIOD;
      put(row + UVAC_SIL_LOG_ETA, p->eta, N_P);
      put(row + UVAC_SIL_LOG_NU, p->nu, 6);
      put(row + UVAC_SIL_LOG_X_R, st->x_r, N_P);
      put(row + UVAC_SIL_LOG_E, e, 6);
      put(row + UVAC_SIL_LOG_TAU, out.tau, 6);
      row[UVAC_SIL_LOG_V] = V;
      row[UVAC_SIL_LOG_L] = L;
      row[UVAC_SIL_LOG_V_E] = V_e;
      put(row + UVAC_SIL_LOG_THETA_HAT, theta_used, UVAC_N_THETA_B);
      put(row + UVAC_SIL_LOG_F, out.f, N_F);
      put(row + UVAC_SIL_LOG_N, out.n, N_F);
      row[UVAC_SIL_LOG_FLAGS] = (uvac_real)out.flags;
      row[UVAC_SIL_LOG_WRENCH_ERROR] = out.wrench_error;
      row[UVAC_SIL_LOG_SCALE] = out.scale;
      put(row + UVAC_SIL_LOG_ETA_MEAS, m.eta, N_P);
      put(row + UVAC_SIL_LOG_NU_MEAS, m.nu, 6);
      put(row + UVAC_SIL_LOG_F_ACTUAL, f_actual, N_F);
      row[UVAC_SIL_LOG_FAILED] = (uvac_real)m.failed;
      row[UVAC_SIL_LOG_LOST_DOFS] = (uvac_real)out.lost_dofs;
    }
    p->ticks++;
    for (s = 0; s < substeps; ++s) {
      if (UVAC_PREFIX(plant_step)(p, out.n, h) != 0) return k + 1;
    }
  }
  return n_ticks;
}
