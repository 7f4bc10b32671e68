/* firmware/uvac_firmware.c: a verbatim copy of c_runtime/firmware/uvac_firmware.c, written by uvac 0.1.0 with the generated code (do not edit here). */
/* Thruster-computer firmware for the STM32F405: the embedded loop of a generated folder (float
 * precision) on a serial MAVLink v2 link (docs/firmware.md).
 *
 * In:  the state as ArduSub sends it, ATTITUDE_QUATERNION (q = [w, x, y, z] of body FRD -> NED,
 *      body rates) and LOCAL_POSITION_NED (position and velocity in NED), a pair with the same
 *      time_boot_ms per tick; SET_POSITION_TARGET_LOCAL_NED (x, y, z [m] NED and yaw [rad]; the
 *      roll and pitch set-points are 0).
 * Out: per tick ACTUATOR_OUTPUT_STATUS (the thruster commands n, one float each, time_usec the
 *      tick's state time) and DEBUG_FLOAT_ARRAY "uvac" (the flags, tau and the link counters).
 *
 * Pacing: one step() per fresh state pair (a time_boot_ms later than the last tick's), the way an
 * autopilot's estimator drives a low-level loop. SysTick, at the spec's period, is the
 * watchdog: a corrupted state message (bad CRC) is answered at once with the safe output, and with
 * no state frame for UVAC_FW_TIMEOUT_PERIODS periods the firmware answers the missing tick with the
 * safe output (n = 0, UVAC_FW_FLAG_LINK); while no frame comes, one more tick each timeout, and in
 * between the safe output again every period with the last tick's time. Nothing blocks: the receive interrupt
 * fills a ring buffer (overflow is counted), the transmit waits on TXE at most a bounded count.
 */
#include <stdint.h>
#include <string.h>
#include <math.h>

#include "uvac_loop.h"

#define MAVLINK_EXTERNAL_RX_STATUS
#define MAVLINK_COMM_NUM_BUFFERS 1
#include "mavlink_types.h"
mavlink_status_t m_mavlink_status[MAVLINK_COMM_NUM_BUFFERS]; /* the outgoing sequence number */
#include "uvac_link/mavlink.h"
#include "uvac_pwm.h"

#if UVAC_N_THRUSTERS > 32
#error "ACTUATOR_OUTPUT_STATUS carries 32 thruster commands"
#endif
#if UVAC_PWM_N != UVAC_N_THRUSTERS
#error "uvac_pwm.h is not this folder's"
#endif
#if !defined(UVAC_FIRMWARE_FLOAT_OK)
#define UVAC_FIRMWARE_FLOAT_OK (sizeof(uvac_real) == sizeof(float))
#endif

#ifndef UVAC_CLOCK_HZ
#define UVAC_CLOCK_HZ 168000000u /* the core clock SysTick counts (QEMU's netduinoplus2: 168 MHz) */
#endif
#ifndef UVAC_FW_TIMEOUT_PERIODS
#define UVAC_FW_TIMEOUT_PERIODS 10u /* periods without a state frame before the safe output */
#endif
#define UVAC_FW_FLAG_LINK 0x10000u    /* the output is the firmware's safe output: no fresh state */
#define UVAC_FW_SYSID 1
#define UVAC_FW_COMPID 191           /* MAV_COMP_ID_ONBOARD_COMPUTER */
#define TX_SPIN_LIMIT 100000u         /* TXE polls per byte before the byte is dropped */
#define RX_SIZE 2048u                 /* bytes; a power of two */
#define PERIOD_MS ((uint32_t)((double)UVAC_PERIOD * 1e3 + 0.5)) /* time_boot_ms per tick */
#define SYSTICK_RELOAD ((uint32_t)((double)UVAC_CLOCK_HZ * (double)UVAC_PERIOD + 0.5) - 1u)

/* --- registers (RM0090) ----------------------------------------------------------------------- */
#define REG(a) (*(volatile uint32_t *)(a))
#define RCC_AHB1ENR REG(0x40023830u)
#define RCC_APB2ENR REG(0x40023844u)
#define GPIOA_MODER REG(0x40020000u)
#define GPIOA_AFRH REG(0x40020024u)
#define USART1_SR REG(0x40011000u)
#define USART1_DR REG(0x40011004u)
#define USART1_BRR REG(0x40011008u)
#define USART1_CR1 REG(0x4001100Cu)
#define NVIC_ISER1 REG(0xE000E104u)
#define SYST_CSR REG(0xE000E010u)
#define SYST_RVR REG(0xE000E014u)
#define SYST_CVR REG(0xE000E018u)
#define SR_RXNE (1u << 5)
#define SR_TXE (1u << 7)
#define SR_ORE (1u << 3)
#ifndef UVAC_BAUD
#define UVAC_BAUD 921600u
#endif
#define APB2_HZ (UVAC_CLOCK_HZ / 2u) /* APB2 = HCLK / 2 at 168 MHz */

/* the stack's high-water mark [bytes]: the start-up code painted it; the words from the bottom
 * up that still hold the paint were never used */
extern uint32_t _stack_limit, _estack;
static uint32_t stack_used(void) {
  const uint32_t *p = &_stack_limit;
  while (p < &_estack && *p == 0xA5A5A5A5u) ++p;
  return (uint32_t)((const uint8_t *)&_estack - (const uint8_t *)p);
}

/* --- what the interrupts share with main (the only globals of the firmware) --------------------- */
static volatile uint8_t rx_ring[RX_SIZE];
static volatile uint32_t rx_head, rx_tail, rx_overflow, systicks;

void SysTick_Handler(void) { ++systicks; }

void USART1_IRQHandler(void) {
  while (USART1_SR & (SR_RXNE | SR_ORE)) {
    uint8_t b = (uint8_t)USART1_DR; /* reading DR clears RXNE (and ORE after the SR read) */
    uint32_t next = (rx_head + 1u) & (RX_SIZE - 1u);
    if (next == rx_tail) {
      ++rx_overflow;
    } else {
      rx_ring[rx_head] = b;
      rx_head = next;
    }
  }
}

/* USART1 on PA9 (TX) / PA10 (RX), alternate function 7; 8N1 at UVAC_BAUD; RX interrupt on */
static void uart_init(void) {
  RCC_AHB1ENR |= 1u;      /* GPIOA */
  RCC_APB2ENR |= 1u << 4; /* USART1 */
  GPIOA_MODER = (GPIOA_MODER & ~(0xFu << 18)) | (0xAu << 18);
  GPIOA_AFRH = (GPIOA_AFRH & ~(0xFFu << 4)) | (0x77u << 4);
  USART1_BRR = (APB2_HZ + UVAC_BAUD / 2u) / UVAC_BAUD;
  USART1_CR1 = (1u << 13) | (1u << 5) | (1u << 3) | (1u << 2); /* UE, RXNEIE, TE, RE */
  NVIC_ISER1 = 1u << (37 - 32);                                 /* USART1 is IRQ 37 */
}

static void uart_write(const uint8_t *p, uint16_t n) {
  uint16_t i;
  for (i = 0; i < n; ++i) {
    uint32_t spins = 0;
    while (!(USART1_SR & SR_TXE) && ++spins < TX_SPIN_LIMIT) {
    }
    USART1_DR = p[i];
  }
}

static void send(const mavlink_message_t *msg) {
  uint8_t buf[MAVLINK_MAX_PACKET_LEN];
  uart_write(buf, mavlink_msg_to_send_buffer(buf, msg));
}

/* --- the link's counters, reported in every DEBUG_FLOAT_ARRAY ----------------------------------- */
typedef struct {
  uint32_t frames;     /* state frames that ran a tick */
  uint32_t crc;        /* frames with a bad CRC */
  uint32_t gaps;       /* state times skipped (frames lost before they reached the parser) */
  uint32_t repeated;   /* state frames with the last frame's time */
  uint32_t late;       /* state frames older than the last */
  uint32_t watchdog;   /* safe outputs for want of a state frame */
  uint32_t noise;      /* bytes between frames, and the parser's errors inside one */
  uint32_t overflow;   /* bytes lost to a full receive ring */
  uint32_t step_counts; /* SysTick counts (core clock cycles) the last step() took */
  uint32_t stack;      /* the stack's high-water mark [bytes] (every 100 ticks) */
  uint32_t keepalive;  /* safe outputs repeated once a period while no state frame comes */
} counters;

#define N_REPORT (1 + 6 + 9 + 4)

static void send_array(uint64_t t_us, uint16_t id, const float *x, int count) {
  mavlink_message_t msg;
  float data[58];
  const char name[10] = "uvac";
  int i;
  memset(data, 0, sizeof data);
  for (i = 0; i < count && i < 58; ++i) data[i] = x[i];
  mavlink_msg_debug_float_array_pack(UVAC_FW_SYSID, UVAC_FW_COMPID, &msg, t_us, name, id, data);
  send(&msg);
}

/* the loop's state after a tick: array 1 the reference (x_r, xr_dot, xr_ddot), array 2 theta_hat
 * (its first 58 entries) */
static void report_state(uint64_t t_us, const UVAC_PREFIX(state) *st) {
  float ref[3 * UVAC_N_POSE];
  int i;
  for (i = 0; i < UVAC_N_POSE; ++i) ref[i] = st->x_r[i];
  for (i = 0; i < 6; ++i) {
    ref[UVAC_N_POSE + i] = st->xr_dot[i];
    ref[UVAC_N_POSE + 6 + i] = st->xr_ddot[i];
  }
  send_array(t_us, 1, ref, UVAC_N_POSE + 12);
  send_array(t_us, 2, st->theta_hat, UVAC_N_THETA_B);
}

/* the ESC pulse [us] of thruster i's command n (uvac_pwm.h): neutral at n = 0 (and for a
 * non-finite n), beyond the deadband otherwise, clamped to the range */
static uint16_t pulse_of(int i, float n) {
  float a, side, s, v;
  if (!(n == n) || n == 0.0f || n - n != 0.0f) return (uint16_t)(uvac_pwm_neutral[i] + 0.5f);
  s = (n > 0.0f ? 1.0f : -1.0f) * (uvac_pwm_reversed[i] ? -1.0f : 1.0f);
  side = s > 0.0f ? uvac_pwm_max[i] - uvac_pwm_neutral[i] : uvac_pwm_neutral[i] - uvac_pwm_min[i];
  a = n > 0.0f ? n : -n;
  if (a > 1.0f) a = 1.0f;
  v = uvac_pwm_neutral[i] + s * (uvac_pwm_deadband[i] + a * (side - uvac_pwm_deadband[i]));
  if (v < uvac_pwm_min[i]) v = uvac_pwm_min[i];
  if (v > uvac_pwm_max[i]) v = uvac_pwm_max[i];
  return (uint16_t)(v + 0.5f);
}

/* SERVO_OUTPUT_RAW: each thruster's pulse on its channel (1..16; 0 on the unused ones) */
static void send_pulses(uint64_t t_us, const float *n) {
  mavlink_message_t msg;
  uint16_t ch[16];
  int i;
  memset(ch, 0, sizeof ch);
  for (i = 0; i < UVAC_N_THRUSTERS; ++i)
    if (uvac_pwm_channel[i] >= 1 && uvac_pwm_channel[i] <= 16) ch[uvac_pwm_channel[i] - 1] = pulse_of(i, n[i]);
  mavlink_msg_servo_output_raw_pack(UVAC_FW_SYSID, UVAC_FW_COMPID, &msg, (uint32_t)t_us, 0, ch[0], ch[1],
                                    ch[2], ch[3], ch[4], ch[5], ch[6], ch[7], ch[8], ch[9], ch[10],
                                    ch[11], ch[12], ch[13], ch[14], ch[15]);
  send(&msg);
}

static void report(uint64_t t_us, unsigned flags, const float *n, const float *tau,
                   float scale, float wrench_error, const counters *c) {
  mavlink_message_t msg;
  float actuator[32], data[N_REPORT];
  uint32_t active = 0;
  int i;
  memset(actuator, 0, sizeof actuator);
  memset(data, 0, sizeof data);
  for (i = 0; i < UVAC_N_THRUSTERS; ++i) {
    actuator[i] = n[i];
    active |= 1u << i;
  }
  mavlink_msg_actuator_output_status_pack(UVAC_FW_SYSID, UVAC_FW_COMPID, &msg, t_us, active, actuator);
  send(&msg);
  send_pulses(t_us, n);
  data[0] = (float)flags;
  for (i = 0; i < 6; ++i) data[1 + i] = tau[i];
  data[7] = (float)c->frames;
  data[8] = (float)c->crc;
  data[9] = (float)c->gaps;
  data[10] = (float)c->repeated;
  data[11] = (float)c->late;
  data[12] = (float)c->watchdog;
  data[13] = (float)c->noise;
  data[14] = (float)c->overflow;
  data[15] = (float)c->step_counts;
  data[16] = scale;
  data[17] = wrench_error;
  data[18] = (float)c->stack;
  data[19] = (float)c->keepalive;
  send_array(t_us, 0, data, N_REPORT);
}

static void safe_output(uint64_t t_us, const counters *c) {
  const float zero[UVAC_N_THRUSTERS > 6 ? UVAC_N_THRUSTERS : 6] = {0};
  report(t_us, UVAC_FW_FLAG_LINK | UVAC_FLAG_SAFE_OUTPUT, zero, zero, 1.0f, 0.0f, c);
}

/* eta and nu of a state pair: the position, then the Euler angles ZYX of q (Fossen (2.77)) or q
 * itself; nu: the NED velocity turned into the body frame, v_body = R(q)^T v_NED, and the rates */
static void measurement_of(const mavlink_attitude_quaternion_t *a, const mavlink_local_position_ned_t *p,
                           float *eta, float *nu) {
  float w = a->q1, x = a->q2, y = a->q3, z = a->q4, s;
  float r00 = 1.0f - 2.0f * (y * y + z * z), r01 = 2.0f * (x * y - z * w), r02 = 2.0f * (x * z + y * w);
  float r10 = 2.0f * (x * y + z * w), r11 = 1.0f - 2.0f * (x * x + z * z), r12 = 2.0f * (y * z - x * w);
  float r20 = 2.0f * (x * z - y * w), r21 = 2.0f * (y * z + x * w), r22 = 1.0f - 2.0f * (x * x + y * y);
  eta[0] = p->x;
  eta[1] = p->y;
  eta[2] = p->z;
#if UVAC_N_POSE == 6
  s = 2.0f * (w * y - z * x);
  eta[3] = atan2f(2.0f * (w * x + y * z), r22);
  eta[4] = asinf(s > 1.0f ? 1.0f : (s < -1.0f ? -1.0f : s));
  eta[5] = atan2f(r10, r00);
#else
  (void)s;
  eta[3] = w;
  eta[4] = x;
  eta[5] = y;
  eta[6] = z;
#endif
  nu[0] = r00 * p->vx + r10 * p->vy + r20 * p->vz;
  nu[1] = r01 * p->vx + r11 * p->vy + r21 * p->vz;
  nu[2] = r02 * p->vx + r12 * p->vy + r22 * p->vz;
  nu[3] = a->rollspeed;
  nu[4] = a->pitchspeed;
  nu[5] = a->yawspeed;
}

/* x_d of a SET_POSITION_TARGET_LOCAL_NED: position and yaw (roll = pitch = 0) */
static void setpoint_of(const mavlink_set_position_target_local_ned_t *p, float *x_d) {
  x_d[0] = p->x;
  x_d[1] = p->y;
  x_d[2] = p->z;
#if UVAC_N_POSE == 6
  x_d[3] = 0.0f;
  x_d[4] = 0.0f;
  x_d[5] = p->yaw;
#else
  x_d[3] = cosf(0.5f * p->yaw);
  x_d[4] = 0.0f;
  x_d[5] = 0.0f;
  x_d[6] = sinf(0.5f * p->yaw);
#endif
}

/* what the main loop keeps between frames */
typedef struct {
  mavlink_attitude_quaternion_t att;
  mavlink_local_position_ned_t pos;
  int have_att, have_pos;  /* a message of the pair waiting for its partner (same time_boot_ms) */
  int ticked;              /* a tick has run (last_ms, next_ms valid) */
  int skipped;             /* the last tick was answered with the safe output */
  int silent;              /* the watchdog answered the last tick: no state frame since */
  uint32_t last_ms;        /* time_boot_ms of the last tick (run, or answered with the safe output) */
  uint32_t next_ms;        /* the time the next tick's state should carry */
  int have_setpoint;
} link_state;

/* a state message's time: 1 it completes a pair for a new tick, 0 it waits for its partner, -1
 * it is a repeat or older than the last tick (counted, dropped) */
static int arrived(link_state *ls, uint32_t t_ms, counters *c) {
  if (ls->ticked && t_ms == ls->last_ms) {
    if (!ls->skipped) ++c->repeated; /* else: the partner of the pair a bad CRC cost */
    return -1;
  }
  if (ls->ticked && (int32_t)(t_ms - ls->last_ms) < 0) {
    ++c->late;
    return -1;
  }
  return ls->have_att && ls->have_pos && ls->att.time_boot_ms == ls->pos.time_boot_ms;
}

/* a tick answered with the safe output (its state frame was lost) */
static void skip_tick(link_state *ls, counters *c) {
  safe_output((uint64_t)ls->next_ms * 1000u, c);
  ls->last_ms = ls->next_ms;
  ls->next_ms += PERIOD_MS;
  ls->have_att = ls->have_pos = 0;
  ls->skipped = 1;
}

int main(void) {
  static UVAC_PREFIX(state) st;
  static mavlink_message_t rx_msg, frame;
  static mavlink_status_t rx_status, frame_status;
  static link_state ls;
  UVAC_PREFIX(config) cfg;
  UVAC_PREFIX(measurement) m;
  UVAC_PREFIX(setpoint) sp;
  UVAC_PREFIX(output) out;
  counters c;
  uint32_t last_frame_tick = 0, last_repeat_tick = 0;

  typedef char float_build_only[UVAC_FIRMWARE_FLOAT_OK ? 1 : -1]; /* the float folder only */
  (void)sizeof(float_build_only);
  memset(&c, 0, sizeof c);
  memset(&m, 0, sizeof m);
  memset(&sp, 0, sizeof sp);
  UVAC_PREFIX(default_config)(&cfg);
  cfg.start_at_setpoint = 1;
  if (UVAC_PREFIX(init)(&st, &cfg) != UVAC_INIT_OK)
    for (;;) __asm__ volatile("nop"); /* a default config always validates: never here */
  uart_init();
  {
    /* the boot report, array 3: the host sends nothing before it (bytes that reach the USART
     * before it is enabled are lost) and sees a reset as a second one */
    const float boot[3] = {(float)UVAC_N_THRUSTERS, (float)UVAC_PERIOD, (float)UVAC_CLOCK_HZ};
    send_array(0, 3, boot, 3);
  }
  SYST_RVR = SYSTICK_RELOAD;
  SYST_CVR = 0;
  SYST_CSR = 7u; /* enable, interrupt, processor clock */

  for (;;) {
    __asm__ volatile("cpsid i" ::: "memory");
    while (rx_tail != rx_head) {
      uint8_t b = rx_ring[rx_tail];
      uint8_t r;
      int pair = 0;
      uint32_t t0, t1;
      rx_tail = (rx_tail + 1u) & (RX_SIZE - 1u);
      __asm__ volatile("cpsie i" ::: "memory");
      if (rx_status.parse_state <= MAVLINK_PARSE_STATE_IDLE && b != MAVLINK_STX &&
          b != MAVLINK_STX_MAVLINK1)
        ++c.noise; /* a byte between frames */
      r = mavlink_frame_char_buffer(&rx_msg, &rx_status, b, &frame, &frame_status);
      c.noise += frame_status.packet_rx_drop_count; /* and the parser's errors inside one */
      if (r == MAVLINK_FRAMING_BAD_CRC) {
        ++c.crc;
        last_frame_tick = systicks;
        ls.silent = 0;
        if (ls.ticked && (frame.msgid == MAVLINK_MSG_ID_ATTITUDE_QUATERNION ||
                          frame.msgid == MAVLINK_MSG_ID_LOCAL_POSITION_NED))
          skip_tick(&ls, &c); /* this tick's state is lost: the safe output at once */
      } else if (r == MAVLINK_FRAMING_OK) {
        switch (frame.msgid) {
        case MAVLINK_MSG_ID_SET_POSITION_TARGET_LOCAL_NED: {
          mavlink_set_position_target_local_ned_t p;
          mavlink_msg_set_position_target_local_ned_decode(&frame, &p);
          setpoint_of(&p, sp.x_d);
          ls.have_setpoint = 1;
          break;
        }
        case MAVLINK_MSG_ID_ATTITUDE_QUATERNION:
          last_frame_tick = systicks;
          ls.silent = 0;
          mavlink_msg_attitude_quaternion_decode(&frame, &ls.att);
          ls.have_att = 1;
          pair = arrived(&ls, ls.att.time_boot_ms, &c);
          break;
        case MAVLINK_MSG_ID_LOCAL_POSITION_NED:
          last_frame_tick = systicks;
          ls.silent = 0;
          mavlink_msg_local_position_ned_decode(&frame, &ls.pos);
          ls.have_pos = 1;
          pair = arrived(&ls, ls.pos.time_boot_ms, &c);
          break;
        default:
          break;
        }
        if (pair < 0) { /* the message just decoded is not this tick's */
          if (frame.msgid == MAVLINK_MSG_ID_ATTITUDE_QUATERNION) ls.have_att = 0;
          else ls.have_pos = 0;
        }
      }
      if (pair > 0 && ls.have_setpoint) {
        uint32_t t_ms = ls.att.time_boot_ms;
        if (ls.ticked && (int32_t)(t_ms - ls.next_ms) > 0) c.gaps += (t_ms - ls.next_ms) / PERIOD_MS;
        measurement_of(&ls.att, &ls.pos, m.eta, m.nu);
        t0 = SYST_CVR;
        UVAC_PREFIX(step)(&st, &m, &sp, &out);
        t1 = SYST_CVR;
        c.step_counts = (t0 >= t1 ? t0 - t1 : t0 + SYSTICK_RELOAD + 1u - t1);
        if (c.frames % 100u == 0u) c.stack = stack_used();
        ++c.frames;
        report_state((uint64_t)t_ms * 1000u, &st);
        report((uint64_t)t_ms * 1000u, out.flags, out.n, out.tau, out.scale, out.wrench_error, &c);
        ls.ticked = 1;
        ls.skipped = 0;
        ls.last_ms = t_ms;
        ls.next_ms = t_ms + PERIOD_MS;
        ls.have_att = ls.have_pos = 0;
      }
      __asm__ volatile("cpsid i" ::: "memory");
    }
    c.overflow = rx_overflow;
    if (ls.ticked && systicks - last_frame_tick >= UVAC_FW_TIMEOUT_PERIODS) {
      /* no state frame for the timeout: the next tick answered with the safe output, and the
       * timeout starts again (the host, paced by the answers, sends the tick after it; one lost
       * too is answered a timeout later) */
      __asm__ volatile("cpsie i" ::: "memory");
      ++c.watchdog;
      skip_tick(&ls, &c);
      ls.silent = 1;
      last_frame_tick = last_repeat_tick = systicks;
      continue;
    }
    if (ls.silent && systicks != last_repeat_tick) {
      /* in between, once a period, the safe output again with the last tick's time (the ESCs'
       * keep-alive; a slow host never loses its next tick to it) */
      __asm__ volatile("cpsie i" ::: "memory");
      ++c.keepalive;
      safe_output((uint64_t)ls.last_ms * 1000u, &c);
      last_repeat_tick = systicks;
      continue;
    }
    __asm__ volatile("wfi\n\tcpsie i" ::: "memory"); /* wakes on any pending interrupt */
  }
}
