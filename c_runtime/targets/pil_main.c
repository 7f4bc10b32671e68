/* Processor-in-the-loop main: replays recorded tick inputs through the embedded loop and prints
 * every output as its exact bit pattern, one line per tick:
 *     <tick> <tau[0..5]> <n[0..N-1]> <flags>
 * Built for the host and for the emulated Cortex-M from the same source; the lines are compared.
 * With PIL_CYCLES (target only, run under qemu -icount) it also prints the SysTick count of each
 * step() call. pil_vectors.h (written by the test driver) holds the inputs as bit patterns.
 */
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "uvac_loop.h"
#include "pil_vectors.h"

#if defined(PIL_CYCLES)
#define SYST_CSR (*(volatile uint32_t *)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018u)
#endif

static uvac_real from_bits(pil_bits b) {
  uvac_real x;
  memcpy(&x, &b, sizeof x);
  return x;
}

static pil_bits to_bits(uvac_real x) {
  pil_bits b;
  memcpy(&b, &x, sizeof b);
  return b;
}

/* hex bit pattern; two 32-bit halves because newlib's printf may lack the 64-bit formats */
static void print_bits(uvac_real x) {
  uint64_t b = (uint64_t)to_bits(x);
  if (sizeof(pil_bits) == 8)
    printf(" %08lx%08lx", (unsigned long)(b >> 32), (unsigned long)(b & 0xFFFFFFFFu));
  else
    printf(" %08lx", (unsigned long)b);
}

#if defined(PIL_CYCLES)
/* per-stage cost: the stages of step() called one by one on this tick's inputs, from the state
 * before the tick; each count includes one SysTick read (a few instructions) */
static void print_stage_cycles(long k, const UVAC_PREFIX(state) *before,
                               const UVAC_PREFIX(measurement) *m, const UVAC_PREFIX(setpoint) *sp) {
  uvac_real x_r[6], xr_dot[6], xr_ddot[6], tau[6], sigma[6], sigma_q[6], e[6];
  uvac_real rate[UVAC_N_THETA_B], V, L, scale;
  uvac_real f[UVAC_N_THRUSTERS], f_sat[UVAC_N_THRUSTERS], n[UVAC_N_THRUSTERS], achieved[6];
  uint32_t c[8];
  c[0] = SYST_CVR;
  UVAC_PREFIX(reference_model)(before->x_r, before->xr_dot, sp->x_d, x_r, xr_dot, xr_ddot);
  c[1] = SYST_CVR;
  UVAC_PREFIX(control_step)(m->eta, m->nu, x_r, xr_dot, xr_ddot, before->theta_hat, tau, sigma,
                            sigma_q, e, rate);
  c[2] = SYST_CVR;
  UVAC_PREFIX(allocate)(tau, f);
  c[3] = SYST_CVR;
  UVAC_PREFIX(saturate)(f, f_sat, &scale);
  c[4] = SYST_CVR;
  UVAC_PREFIX(thrust_to_command)(f_sat, n);
  c[5] = SYST_CVR;
  UVAC_PREFIX(wrench)(f_sat, achieved);
  c[6] = SYST_CVR;
  UVAC_PREFIX(diagnostics)(m->nu, e, sigma, sigma_q, before->theta_hat, &V, &L);
  c[7] = SYST_CVR;
  printf("STAGES %ld %lu %lu %lu %lu %lu %lu %lu\n", k, (unsigned long)((c[0] - c[1]) & 0xFFFFFFu),
         (unsigned long)((c[1] - c[2]) & 0xFFFFFFu), (unsigned long)((c[2] - c[3]) & 0xFFFFFFu),
         (unsigned long)((c[3] - c[4]) & 0xFFFFFFu), (unsigned long)((c[4] - c[5]) & 0xFFFFFFu),
         (unsigned long)((c[5] - c[6]) & 0xFFFFFFu), (unsigned long)((c[6] - c[7]) & 0xFFFFFFu));
}
#endif

int main(void) {
  static UVAC_PREFIX(state) st;
  UVAC_PREFIX(config) cfg;
  UVAC_PREFIX(measurement) m;
  UVAC_PREFIX(setpoint) sp;
  UVAC_PREFIX(output) out;
  long k;
  int i, rc;
  m.failed = 0; /* no failed thrusters */
  UVAC_PREFIX(default_config)(&cfg);
  cfg.start_at_setpoint = 1;
  for (i = 0; i < UVAC_N_THETA_B; ++i) cfg.theta_hat0[i] = from_bits(pil_theta_hat0[i]);
  rc = UVAC_PREFIX(init)(&st, &cfg);
  if (rc != 0) {
    printf("INIT %d %s\n", rc, UVAC_PREFIX(config_error)(rc));
    return 2;
  }
#if defined(PIL_CYCLES)
  SYST_RVR = 0xFFFFFFu;
  SYST_CVR = 0;
  SYST_CSR = 5u; /* enable, processor clock, no interrupt */
  {
    /* calibration: a loop of exactly 2 * 10000 + 1 instructions between the two reads */
    uint32_t c0 = SYST_CVR, c1;
    __asm__ volatile("movw r0, #10000\n1:\n\tsubs r0, r0, #1\n\tbne 1b" ::: "r0", "cc");
    c1 = SYST_CVR;
    printf("CALIB 20001 %lu\n", (unsigned long)((c0 - c1) & 0xFFFFFFu));
  }
#endif
  for (k = 0; k < PIL_TICKS; ++k) {
#if defined(PIL_CYCLES)
    uint32_t t0, t1;
#endif
    for (i = 0; i < UVAC_N_POSE; ++i) { /* a row: eta, nu, x_d (poses of 6 or 7 numbers) */
      m.eta[i] = from_bits(pil_inputs[k][i]);
      sp.x_d[i] = from_bits(pil_inputs[k][UVAC_N_POSE + 6 + i]);
    }
    for (i = 0; i < 6; ++i) m.nu[i] = from_bits(pil_inputs[k][UVAC_N_POSE + i]);
#if defined(PIL_CYCLES)
    {
      /* the hot path: this tick on a copy of the state with the diagnostics off */
      UVAC_PREFIX(state) before = st, hot = st;
      UVAC_PREFIX(output) scratch;
      print_stage_cycles(k, &before, &m, &sp);
      hot.config.diagnostics_every = 0;
      t0 = SYST_CVR;
      UVAC_PREFIX(step)(&hot, &m, &sp, &scratch);
      t1 = SYST_CVR;
      printf("HOTPATH %ld %lu\n", k, (unsigned long)((t0 - t1) & 0xFFFFFFu));
    }
    t0 = SYST_CVR;
#endif
    UVAC_PREFIX(step)(&st, &m, &sp, &out);
#if defined(PIL_CYCLES)
    t1 = SYST_CVR;
    printf("CYCLES %ld %lu\n", k, (unsigned long)((t0 - t1) & 0xFFFFFFu));
#endif
    printf("%ld", k);
    for (i = 0; i < 6; ++i) print_bits(out.tau[i]);
    for (i = 0; i < UVAC_N_THRUSTERS; ++i) print_bits(out.n[i]);
    printf(" %x\n", out.flags);
  }
  printf("END %ld\n", k);
  return 0;
}
