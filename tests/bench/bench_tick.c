/* Benchmark of the embedded tick in C: step() called in a loop inside C (no ctypes per call),
 * and a scalar flop-rate probe for the op-count floor. Prints one line per measurement:
 *   TICK <repeat> <ns per tick>          diagnostics every tick (the default config)
 *   HOT <repeat> <ns per tick>           the hot path: diagnostics_every = 0
 *   ID <repeat> <ns per inverse_dynamics call>
 *   FLOPS <repeat> <flops per ns>
 *   PAIR <repeat> <ns per hot tick> <flops per ns>  a hot-path run and a flop probe right after
 *                                        it: the tick / floor ratio from one phase of the machine
 *   STAGE <name> <repeat> <ns per call>   each stage of step() called alone, same sweep
 * The inputs vary from call to call (a slow sweep) so nothing is hoisted out of the loop. */
#define _POSIX_C_SOURCE 199309L
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "uvac_loop.h"

static double now_ns(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec * 1e9 + (double)ts.tv_nsec;
}

/* independent multiply-add chains (no FMA with -ffp-contract=off): 2 flops per chain per step */
static double flop_probe(long n, double *sink) {
  volatile double seed = 1.0000001;
  double a0 = seed, a1 = seed, a2 = seed, a3 = seed, a4 = seed, a5 = seed, a6 = seed, a7 = seed;
  const double m = 0.9999999, c = 1e-7;
  long i;
  double t0 = now_ns();
  for (i = 0; i < n; ++i) {
    a0 = a0 * m + c; a1 = a1 * m + c; a2 = a2 * m + c; a3 = a3 * m + c;
    a4 = a4 * m + c; a5 = a5 * m + c; a6 = a6 * m + c; a7 = a7 * m + c;
  }
  *sink += a0 + a1 + a2 + a3 + a4 + a5 + a6 + a7;
  return 16.0 * (double)n / (now_ns() - t0);
}

int main(int argc, char **argv) {
  static UVAC_PREFIX(state) st;
  UVAC_PREFIX(config) cfg;
  UVAC_PREFIX(measurement) m;
  UVAC_PREFIX(setpoint) sp;
  UVAC_PREFIX(output) out;
  long n = argc > 1 ? atol(argv[1]) : 200000, k;
  int repeats = argc > 2 ? atoi(argv[2]) : 9, r, i;
  double sink = 0;
  uvac_real tau[6];
  m.failed = 0; /* no failed thrusters */
  UVAC_PREFIX(default_config)(&cfg);
  cfg.start_at_setpoint = 1;
  if (UVAC_PREFIX(init)(&st, &cfg) != 0) return 2;
  for (i = 0; i < 6; ++i) m.eta[i] = m.nu[i] = sp.x_d[i] = 0;
  m.eta[2] = sp.x_d[2] = 2;
  for (i = 0; i < 2 * repeats; ++i) {
    int hot = i % 2; /* interleaved, so a slow phase of the machine hits both alike */
    double t0;
    cfg.diagnostics_every = hot ? 0 : 1;
    if (UVAC_PREFIX(init)(&st, &cfg) != 0) return 2;
    t0 = now_ns();
    for (k = 0; k < n; ++k) {
      uvac_real s = (uvac_real)(k % 1000) * UVAC_R(1e-4);
      m.eta[0] = s;
      m.eta[5] = UVAC_R(0.5) * s;
      m.nu[0] = UVAC_R(0.1) + s;
      sp.x_d[0] = UVAC_R(1.0);
      UVAC_PREFIX(step)(&st, &m, &sp, &out);
      sink += (double)out.n[0];
    }
    t0 = (now_ns() - t0) / (double)n;
    printf("%s %d %.3f\n", hot ? "HOT" : "TICK", i / 2, t0);
    if (hot) printf("PAIR %d %.3f %.4f\n", i / 2, t0, flop_probe(2000000L, &sink));
  }
  for (r = 0; r < repeats; ++r) {
    double t0 = now_ns();
    for (k = 0; k < n; ++k) {
      m.nu[1] = (uvac_real)(k % 1000) * UVAC_R(1e-4);
      UVAC_PREFIX(inverse_dynamics)(m.eta, m.nu, m.nu, 0, 0, tau);
      sink += (double)tau[1];
    }
    printf("ID %d %.3f\n", r, (now_ns() - t0) / (double)n);
  }
  {
    /* the stages of step() one by one, from the state the tick loop left */
    uvac_real x_r[6], xr_dot[6], xr_ddot[6], sigma[6], sigma_q[6], e[6], rate[UVAC_N_THETA_B];
    uvac_real V, L, scale;
    uvac_real f[UVAC_N_THRUSTERS], f_sat[UVAC_N_THRUSTERS], cmd[UVAC_N_THRUSTERS], achieved[6];
    static const char *const names[] = {"reference", "law", "allocation", "saturation",
                                        "inversion", "wrench", "diagnostics"};
    int stage;
    UVAC_PREFIX(reference_model)(st.x_r, st.xr_dot, sp.x_d, x_r, xr_dot, xr_ddot);
    UVAC_PREFIX(control_step)(m.eta, m.nu, x_r, xr_dot, xr_ddot, st.theta_hat, tau, sigma, sigma_q, e, rate);
    UVAC_PREFIX(allocate)(tau, f);
    UVAC_PREFIX(saturate)(f, f_sat, &scale);
    for (stage = 0; stage < 7; ++stage) {
      for (r = 0; r < repeats; ++r) {
        double t0 = now_ns();
        for (k = 0; k < n; ++k) {
          uvac_real s = (uvac_real)(k % 1000) * UVAC_R(1e-4);
          m.eta[0] = s;
          switch (stage) {
            case 0: sp.x_d[0] = s; UVAC_PREFIX(reference_model)(st.x_r, st.xr_dot, sp.x_d, x_r, xr_dot, xr_ddot); sink += (double)xr_ddot[0]; break;
            case 1: UVAC_PREFIX(control_step)(m.eta, m.nu, x_r, xr_dot, xr_ddot, st.theta_hat, tau, sigma, sigma_q, e, rate); sink += (double)tau[0]; break;
            case 2: tau[0] = s; UVAC_PREFIX(allocate)(tau, f); sink += (double)f[0]; break;
            case 3: f[0] = s; UVAC_PREFIX(saturate)(f, f_sat, &scale); sink += (double)f_sat[0]; break;
            case 4: f_sat[0] = s; UVAC_PREFIX(thrust_to_command)(f_sat, cmd); sink += (double)cmd[0]; break;
            case 5: f_sat[0] = s; UVAC_PREFIX(wrench)(f_sat, achieved); sink += (double)achieved[0]; break;
            default: e[0] = s; UVAC_PREFIX(diagnostics)(m.nu, e, sigma, sigma_q, st.theta_hat, &V, &L); sink += (double)V; break;
          }
        }
        printf("STAGE %s %d %.3f\n", names[stage], r, (now_ns() - t0) / (double)n);
      }
    }
  }
  for (r = 0; r < repeats; ++r) printf("FLOPS %d %.4f\n", r, flop_probe(20000000L, &sink));
  printf("SINK %g\n", sink);
  return 0;
}
