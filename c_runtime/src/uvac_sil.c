/* SIL plant and batch runner (see uvac_sil.h). */
#include "uvac_sil.h"

static void plant_rhs(const UVAC_PREFIX(plant) *p, const uvac_real *eta, const uvac_real *nu,
                      const uvac_real *tau, uvac_real *eta_dot, uvac_real *nu_dot) {
  UVAC_PREFIX(plant_dynamics)(eta, nu, tau, p->current, p->theta, eta_dot, nu_dot);
}

void UVAC_PREFIX(plant_init)(UVAC_PREFIX(plant) *p, const uvac_real *eta0) {
  int i;
  for (i = 0; i < 6; ++i) {
    p->eta[i] = eta0[i];
    p->nu[i] = 0;
  }
  for (i = 0; i < 3; ++i) p->current[i] = 0;
  for (i = 0; i < UVAC_N_THETA; ++i) p->theta[i] = UVAC_PREFIX(theta_nominal)[i];
  for (i = 0; i < UVAC_N_THETA_B; ++i) p->theta_b[i] = UVAC_PREFIX(theta_b_nominal)[i];
  for (i = 0; i < 12; ++i) p->noise[i] = 0;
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

int UVAC_PREFIX(plant_step)(UVAC_PREFIX(plant) *p, const uvac_real *n, uvac_real h) {
  uvac_real f[UVAC_N_THRUSTERS], tau[6], k_eta[4][6], k_nu[4][6], eta[6], nu[6];
  const uvac_real half = UVAC_R(0.5) * h, sixth = h / UVAC_R(6.0);
  int s, i;
  UVAC_PREFIX(command_to_thrust)(n, f);
  UVAC_PREFIX(wrench)(f, tau);
  for (s = 0; s < 4; ++s) {
    uvac_real a = s == 0 ? 0 : (s == 3 ? h : half);
    for (i = 0; i < 6; ++i) {
      eta[i] = p->eta[i] + (s ? a * k_eta[s - 1][i] : 0);
      nu[i] = p->nu[i] + (s ? a * k_nu[s - 1][i] : 0);
    }
    plant_rhs(p, eta, nu, tau, k_eta[s], k_nu[s]);
  }
  for (i = 0; i < 6; ++i) {
    p->eta[i] += sixth * (k_eta[0][i] + 2 * k_eta[1][i] + 2 * k_eta[2][i] + k_eta[3][i]);
    p->nu[i] += sixth * (k_nu[0][i] + 2 * k_nu[1][i] + 2 * k_nu[2][i] + k_nu[3][i]);
  }
  for (i = 0; i < 6; ++i) {
    if (!isfinite(p->eta[i]) || !isfinite(p->nu[i])) return -1;
  }
  return 0;
}

static uvac_real wrap(uvac_real a) {
  return a + UVAC_R(2.0) * UVAC_PI * UVAC_FLOOR((UVAC_PI - a) / (UVAC_R(2.0) * UVAC_PI));
}

long UVAC_PREFIX(sil_run)(UVAC_PREFIX(state) *st, UVAC_PREFIX(plant) *p, const uvac_real *setpoints,
                          long n_ticks, int substeps, uvac_real *log) {
  UVAC_PREFIX(measurement) m;
  UVAC_PREFIX(setpoint) sp;
  UVAC_PREFIX(output) out;
  uvac_real theta_used[UVAC_N_THETA_B], V, L, V_e;
  const uvac_real h = UVAC_PERIOD / (uvac_real)substeps;
  long k;
  int i, s;
  for (k = 0; k < n_ticks; ++k) {
    for (i = 0; i < 6; ++i) {
      m.eta[i] = p->eta[i] + (p->noise[i] != 0 ? p->noise[i] * gaussian(&p->rng) : 0);
      m.nu[i] = p->nu[i] + (p->noise[6 + i] != 0 ? p->noise[6 + i] * gaussian(&p->rng) : 0);
      sp.x_d[i] = setpoints[6 * k + i];
    }
    for (i = 0; i < UVAC_N_THETA_B; ++i) theta_used[i] = st->theta_hat[i];
    UVAC_PREFIX(step)(st, &m, &sp, &out);
    if (log) {
      uvac_real *row = log + k * UVAC_SIL_LOG_COLS;
      UVAC_PREFIX(lyapunov)(m.eta, m.nu, st->x_r, st->xr_dot, st->xr_ddot, p->theta_b, theta_used,
                            &V, &L, &V_e);
      *row++ = (uvac_real)k * UVAC_PERIOD;
      for (i = 0; i < 6; ++i) *row++ = m.eta[i];
      for (i = 0; i < 6; ++i) *row++ = m.nu[i];
      for (i = 0; i < 6; ++i) *row++ = st->x_r[i];
      for (i = 0; i < 6; ++i) *row++ = i == 5 ? wrap(m.eta[5] - st->x_r[5]) : m.eta[i] - st->x_r[i];
      for (i = 0; i < 6; ++i) *row++ = out.tau[i];
      *row++ = V;
      *row++ = L;
      *row++ = V_e;
      for (i = 0; i < UVAC_N_THETA_B; ++i) *row++ = theta_used[i];
      for (i = 0; i < UVAC_N_THRUSTERS; ++i) *row++ = out.f[i];
      for (i = 0; i < UVAC_N_THRUSTERS; ++i) *row++ = out.n[i];
      *row++ = (uvac_real)out.flags;
      *row++ = out.wrench_error;
      *row++ = out.scale;
    }
    for (s = 0; s < substeps; ++s) {
      if (UVAC_PREFIX(plant_step)(p, out.n, h) != 0) return k + 1;
    }
  }
  return n_ticks;
}
