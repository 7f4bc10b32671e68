"""Hardware-in-the-loop in emulation (`uvac hil`, docs/firmware.md): the mission flown with the
controller on the emulated STM32F405 and the SIL plant on the host, frames over the serial link.

Lockstep, paced by the state frames: each tick the host sends the plant's state as the pair
ArduSub sends (ATTITUDE_QUATERNION, LOCAL_POSITION_NED: float32 on the wire, time_boot_ms = the
tick's time) and waits for the firmware's outputs tagged with that time (its commands, or its safe
output when the state was lost), then advances the plant one period under them. The same Python
closed loop (codegen/sim/simulator.fly) flies the float SIL on the same wire-quantised state, the
twin the firmware is compared with tick for tick.
"""

from __future__ import annotations

import gc
import socket
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from pymavlink.dialects.v20 import common as mav

from codegen.bindings.clib import read_manifest
from codegen.bindings.loop import LoopLibrary
from codegen.errors import InputError, TargetError
from codegen.fly.frames import measurement, quat_to_euler, state_messages
from codegen.fly.pwm import commands_to_pwm
from codegen.sim.mission import MISSION
from codegen.sim.plant import CPlant, Measurements
from codegen.sim.scenarios import SCENARIOS
from codegen.sim.simulator import Simulator, fly
from codegen.spec import load_spec
from codegen.verify.firmware import (FW_FLAG_LINK, TIMEOUT_PERIODS, Board, build_firmware,
                                     firmware_size, instructions, link_limits)
from codegen.verify.vectors import LOOP_FLOAT_BOUND

COUNTERS = ("frames", "crc", "gaps", "repeated", "late", "watchdog", "noise", "overflow",
            "step_counts")
DEBUG_FLOATS = 58        # floats of a DEBUG_FLOAT_ARRAY (MAVLink common.xml)
LATE_PERIODS = TIMEOUT_PERIODS - 2   # a host turnaround this long may meet the watchdog
ICOUNT_SHIFT = 4         # -icount shift of the HIL runs: 16 ns per instruction (instructions counted)
RMS_TOLERANCE = 1e-4     # |RMS |e| of the firmware - the SIL's| on a clean link (issue 33)


@dataclass
class WireFaults:
    """What the host does to the state frames (fractions of the ticks, drawn with ``seed``)."""

    corrupt: float = 0.0       # one payload byte of the tick's ATTITUDE_QUATERNION flipped (bad CRC)
    drop: float = 0.0          # the tick's pair never sent (the firmware's watchdog answers)
    duplicate: float = 0.0     # the pair sent twice
    late: float = 0.0          # after the pair, an older tick's pair again
    garbage: float = 0.0       # 20 bytes of noise (no MAVLink start byte) before the pair
    seed: int = 1
    injected: dict = field(default_factory=lambda: dict.fromkeys(
        ("corrupt", "drop", "duplicate", "late", "garbage_bytes"), 0))
    affected: set = field(default_factory=set)   # ticks whose state was lost


def wire(values) -> list[float]:
    """float32 on the wire, back as Python floats."""
    return [float(v) for v in np.asarray(values, dtype=np.float32)]


class _Encoder:
    def __init__(self):
        self.mav = mav.MAVLink(None, srcSystem=255, srcComponent=190)

    def state(self, t_ms: int, eta, nu) -> tuple[bytes, bytes]:
        q, rates, pos, v_ned = state_messages(eta, nu)
        att = self.mav.attitude_quaternion_encode(t_ms, *wire(q), *wire(rates)).pack(self.mav)
        lpos = self.mav.local_position_ned_encode(t_ms, *wire(pos), *wire(v_ned)).pack(self.mav)
        return att, lpos

    def setpoint(self, x_d) -> bytes:
        """SET_POSITION_TARGET_LOCAL_NED of a set-point pose (Euler angles, or [p; q])."""
        att = quat_to_euler(x_d[3:7]) if len(x_d) == 7 else np.asarray(x_d[3:6], float)
        if abs(att[0]) > 1e-12 or abs(att[1]) > 1e-12:
            raise TargetError("the serial link carries x, y, z and yaw set-points only (roll and pitch 0)")
        x, y, z, yaw = wire([x_d[0], x_d[1], x_d[2], att[2]])
        return self.mav.set_position_target_local_ned_encode(
            0, 1, 1, 1, 0b0000_1001_1111_1000, x, y, z, 0, 0, 0, 0, 0, 0, yaw, 0).pack(self.mav)


def wire_measurement(eta, nu, quaternion: bool) -> tuple[np.ndarray, np.ndarray]:
    """What the firmware makes of the pair the host sends (the float32 values), in double."""
    q, rates, pos, v_ned = (np.asarray(wire(v)) for v in state_messages(eta, nu))
    return measurement(q, rates, pos, v_ned, quaternion)


class FirmwareTick:
    """The controller tick of :func:`fly` on the emulated board: sends the state, waits for the
    outputs of its tick. Its theta_hat and reference are what the firmware reports."""

    def __init__(self, board, lp: LoopLibrary, period: float, faults: WireFaults | None = None,
                 pwms=()):
        self.board, self.lp, self.period, self.pwms = board, lp, period, tuple(pwms)
        self.pwm_mismatches = 0               # ticks whose pulses are not the thruster table's
        self.faults = faults or WireFaults()
        self.rng = np.random.default_rng(self.faults.seed)
        self.enc, self.k, self.sent_setpoint = _Encoder(), 0, None
        self.parser = board.parser
        self.pose = 7 if lp.quaternion else 6
        self.theta_hat = np.array(lp.new_state().theta_hat[:], float)   # the default config's
        self.x_r = self.xr_dot = self.xr_ddot = None
        self.counters: dict = {}
        self.pending: list = []
        self.safe_ticks: list[int] = []
        self.step_counts: list[int] = []     # SysTick counts of each step() (with -icount)
        self.stack = 0                         # the firmware's stack high-water mark [bytes]
        self.answered_at = None                # when the last tick's answer arrived (host clock)
        self.host_late: set = set()            # ticks the host itself sent LATE_PERIODS late

    def _send(self, data: bytes) -> None:
        self.board.sock.sendall(data)

    def step(self, eta_true, nu_true, x_d, failed: int = 0) -> dict | None:
        k, f = self.k, self.faults
        t_ms = int(round(k * self.period * 1000))
        if self.sent_setpoint is None or np.any(x_d != self.sent_setpoint):
            self._send(self.enc.setpoint(x_d))
            self.sent_setpoint = x_d.copy()
        if self.x_r is None:    # the firmware starts its reference at the set-point
            self.x_r, self.xr_dot, self.xr_ddot = x_d.copy(), np.zeros(6), np.zeros(6)
        att, lpos = self.enc.state(t_ms, eta_true, nu_true)
        if k > 0 and self.rng.random() < f.garbage:
            noise = bytes(int(b) for b in self.rng.integers(0, 0xFD, 20))   # no 0xFD, 0xFE
            f.injected["garbage_bytes"] += len(noise)
            self._send(noise)
        if k > 0 and self.rng.random() < f.drop:
            f.injected["drop"] += 1
            f.affected.add(k)
        elif k > 0 and self.rng.random() < f.corrupt:
            f.injected["corrupt"] += 1
            f.affected.add(k)
            bad = bytearray(att)
            bad[10] ^= 0x5A               # a payload byte (after the 10-byte header)
            self._send(bytes(bad) + lpos)
        else:
            self._send(att + lpos)
            if k > 0 and self.rng.random() < f.duplicate:
                f.injected["duplicate"] += 1
                self._send(att + lpos)
            if k > 2 and self.rng.random() < f.late:
                f.injected["late"] += 1
                older = t_ms - min(k, 20) * int(round(self.period * 1000))   # up to 20 ticks back
                self._send(b"".join(self.enc.state(older, eta_true, nu_true)))
        if self.answered_at is not None and time.monotonic() - self.answered_at > LATE_PERIODS * self.period:
            self.host_late.add(k)     # the host's own lateness: the watchdog may answer
        out = self._receive(t_ms * 1000)
        self.answered_at = time.monotonic()
        self.k += 1
        return out

    def _receive(self, t_us: int) -> dict:
        wait = (TIMEOUT_PERIODS + 20) * self.period + 2.0
        deadline, got = time.monotonic() + wait, {}
        while True:
            while self.pending:
                msg = self.pending.pop(0)
                if getattr(msg, "time_usec", None) != t_us:
                    continue
                got[(msg.get_type(), getattr(msg, "array_id", None))] = msg
                if ("DEBUG_FLOAT_ARRAY", 0) in got:
                    return self._output(got)
            left = deadline - time.monotonic()
            if left <= 0 or not self.board.alive:
                raise TargetError(f"the firmware did not answer tick {self.k} within {wait:.1f} s"
                                  + ("" if self.board.alive else " (the emulator exited)"))
            self.board.sock.settimeout(left)
            try:
                data = self.board.sock.recv(65536)
            except socket.timeout:
                continue
            if not data:
                raise TargetError("the firmware's serial link closed")
            self.pending += self.parser.parse_buffer(data) or []

    def _output(self, got: dict) -> dict:
        report = np.array(got[("DEBUG_FLOAT_ARRAY", 0)].data[:20], float)
        n = np.array(got[("ACTUATOR_OUTPUT_STATUS", None)].actuator[:self.lp.m], float)
        flags = int(report[0])
        self.counters = dict(zip(COUNTERS, (int(v) for v in report[7:16])), keepalive=int(report[19]))
        self.stack = max(self.stack, int(report[18]))
        if flags & FW_FLAG_LINK:
            self.safe_ticks.append(self.k)
        else:
            self.step_counts.append(self.counters["step_counts"])
        if ("DEBUG_FLOAT_ARRAY", 1) in got:
            ref = np.array(got[("DEBUG_FLOAT_ARRAY", 1)].data[:self.pose + 12], float)
            self.x_r, self.xr_dot, self.xr_ddot = ref[:self.pose], ref[self.pose:self.pose + 6], ref[self.pose + 6:]
            nb = min(self.theta_hat.size, DEBUG_FLOATS)   # the firmware reports the first 58
            self.theta_hat = np.r_[np.array(got[("DEBUG_FLOAT_ARRAY", 2)].data[:nb], float),
                                   self.theta_hat[nb:]]
        if self.pwms:
            raw = got[("SERVO_OUTPUT_RAW", None)]
            sent = [getattr(raw, f"servo{p.channel}_raw") for p in self.pwms]
            want = commands_to_pwm(n, self.pwms)     # the Python map of docs/fly.md
            if any(abs(a - b) > 1 for a, b in zip(sent, want)):   # rounding of a float pulse
                self.pwm_mismatches += 1
        f = self.lp.command_to_thrust(n)
        return {"tau": report[1:7], "f": f, "n": n, "flags": flags & 0xFFFF, "scale": report[16],
                "wrench_error": report[17]}


class WireSilTick:
    """The float SIL's tick on the state the firmware sees (float32 on the wire)."""

    def __init__(self, lp: LoopLibrary):
        self.lp, self.state = lp, lp.new_state(lp.config(start_at_setpoint=True))

    theta_hat = property(lambda self: np.array(self.state.theta_hat[:], float))
    x_r = property(lambda self: np.array(self.state.x_r[:], float))
    xr_dot = property(lambda self: np.array(self.state.xr_dot[:], float))
    xr_ddot = property(lambda self: np.array(self.state.xr_ddot[:], float))

    def step(self, eta, nu, x_d, failed: int = 0) -> dict:
        m_eta, m_nu = wire_measurement(eta, nu, self.lp.quaternion)
        out = self.lp.step(self.state, m_eta, m_nu, np.asarray(wire(x_d)), failed)
        return {k: out[k] for k in ("tau", "f", "n", "flags", "scale", "wrench_error")}


def fly_mission(sim: Simulator, tick, duration: float):
    """The mission scenario (its set-points, MISSION's current, the nominal plant) flown
    with ``tick``; returns the SimResult."""
    period, plant_lp = sim.control["period"], sim.loop()
    setpoints = sim.setpoints(SCENARIOS["mission"], duration)
    plant = CPlant(plant_lp, plant_lp.plant(setpoints[0], np.asarray(MISSION["current"], float),
                                            sim.theta, sim.P @ sim.theta))
    rows = fly(tick, plant, Measurements(pose=setpoints.shape[1]), setpoints, sim.substeps(0.002), period,
               sim.row(sim.P @ sim.theta))
    return sim.result(np.array(rows))


@dataclass
class HilRun:
    hil: object                 # SimResult of the firmware
    sil: object                 # SimResult of the float SIL on the wire's state
    counters: dict              # the firmware's, at the end
    injected: dict              # what the host did to the frames
    safe_ticks: list            # ticks the firmware answered with its safe output
    affected: set               # ticks whose state the host lost or corrupted
    size: dict                  # firmware_size()
    seconds: float              # wall time of the emulated flight
    worst_tau: float = 0.0      # max over the clean ticks of |tau - tau_SIL| / max(|tau_SIL|, 1)
    worst_thrust: float = 0.0   # max |F(n) - F(n_SIL)| / thrust_max over the clean ticks
    flag_mismatches: int = 0    # clean ticks whose loop flags differ
    compared: int = 0           # clean ticks compared (before the first affected tick)
    instructions: tuple | None = None   # (mean, max) per step() on the core, under -icount
    pwm_mismatches: int = 0     # ticks whose SERVO_OUTPUT_RAW is not the thruster table's map
    host_late: set = field(default_factory=set)   # ticks the host sent a watchdog's time late

    def rms(self) -> tuple[float, float]:
        return self.hil.rms_error()[0], self.sil.rms_error()[0]

    def problems(self) -> list[str]:
        """What breaks the HIL's promises (docs/firmware.md): the clean ticks within the loop
        check's float bounds with the SIL's flags; the safe output on the lost ticks and on no
        other; the firmware's counters equal to what the host injected; on a clean link the same
        RMS |e| as the SIL within RMS_TOLERANCE."""
        out, c, inj = [], self.counters, self.injected
        if self.worst_tau > LOOP_FLOAT_BOUND or self.worst_thrust > LOOP_FLOAT_BOUND:
            out.append(f"tick for tick: tau {self.worst_tau:.2e}, thrust {self.worst_thrust:.2e} "
                       f"beyond the float bound {LOOP_FLOAT_BOUND:g}")
        if self.pwm_mismatches:
            out.append(f"{self.pwm_mismatches} ticks whose pulses are not the thruster table's "
                       "map of the commands (more than 1 us off)")
        if self.flag_mismatches:
            out.append(f"{self.flag_mismatches} clean ticks with flags other than the SIL's")
        safe = set(self.safe_ticks)
        extra, missed = sorted(safe - self.affected - self.host_late)[:5], sorted(self.affected - safe)[:5]
        if extra or missed:
            out.append(f"safe outputs on other ticks than the lost ones (extra {extra}, missing {missed})")
        watchdog_late = len(safe & self.host_late - self.affected)   # the host's lateness, answered
        want = {"crc": inj["corrupt"], "watchdog": inj["drop"] + watchdog_late,
                "repeated": 2 * inj["duplicate"], "late": 2 * inj["late"],
                "noise": inj["garbage_bytes"], "overflow": 0, "gaps": 0}
        for key, value in want.items():
            if c.get(key) != value:
                out.append(f"counter {key}: the firmware counted {c.get(key)}, the host injected {value}")
        if not (self.affected or safe) and abs(self.rms()[0] - self.rms()[1]) > RMS_TOLERANCE:
            out.append(f"RMS |e| {self.rms()[0]:.6f} vs the SIL's {self.rms()[1]:.6f} "
                       f"(beyond {RMS_TOLERANCE:g})")
        return out


def compare(run: HilRun, lp: LoopLibrary) -> None:
    """Tick for tick over the ticks before the first fault (after it the two loops' states part:
    the firmware skipped a tick): the loop check's float bounds (tau relative with a 1 N floor,
    the thrust F(n) relative to the largest thrust), and the flags."""
    top = max(max(-t["thrust_min"], t["thrust_max"]) for t in lp.manifest["allocation"]["thrusters"])
    lost = run.affected | set(run.safe_ticks)     # the host's lost ticks and any the watchdog took
    ticks = min(len(run.hil.t), len(run.sil.t), min(lost, default=len(run.hil.t)))
    tau_h, tau_s = run.hil.stacked("tau")[:ticks], run.sil.stacked("tau")[:ticks]
    m, names = lp.m, run.hil.thrusters
    n_h, n_s = (np.column_stack([r.columns[f"n_{x}"] for x in names])[:ticks] for r in (run.hil, run.sil))
    scale = np.maximum(np.linalg.norm(tau_s, axis=1), 1.0)
    run.worst_tau = float(np.max(np.linalg.norm(tau_h - tau_s, axis=1) / scale, initial=0.0))
    F_h = np.array([lp.command_to_thrust(n) for n in n_h]).reshape(-1, m)
    F_s = np.array([lp.command_to_thrust(n) for n in n_s]).reshape(-1, m)
    run.worst_thrust = float(np.max(np.abs(F_h - F_s), initial=0.0) / top)
    fl_h = np.asarray(run.hil.columns["flags"][:ticks], int)
    fl_s = np.asarray(run.sil.columns["flags"][:ticks], int)
    run.flag_mismatches = int(np.sum(fl_h != fl_s))
    run.compared = ticks


def run_hil(gen_dir, build_dir, duration: float, faults: WireFaults | None = None,
            icount_shift: int | None = ICOUNT_SHIFT) -> HilRun:
    """Build the firmware, fly the mission on the emulated board and the float SIL twin on the
    host, compare them. Under -icount (``icount_shift``) the firmware's SysTick counts of step()
    are instructions (None: the emulator at full speed, no count)."""
    gen_dir = Path(gen_dir)
    limits = link_limits(read_manifest(gen_dir))
    if limits:
        raise InputError("; ".join(limits))
    elf = build_firmware(gen_dir, Path(build_dir))
    sim, lp = Simulator(gen_dir), LoopLibrary(gen_dir, "float")
    faults = faults or WireFaults()
    t0 = time.monotonic()
    collecting = gc.isenabled()
    gc.disable()    # a collection of the growing log can hold the host up for tens of ms
    with Board(elf, icount_shift) as board:
        tick = FirmwareTick(board, lp, sim.control["period"], faults,
                            load_spec(gen_dir / "spec.toml").pwm)
        try:
            hil = fly_mission(sim, tick, duration)
        finally:
            if collecting:
                gc.enable()
    seconds = time.monotonic() - t0
    sil = fly_mission(sim, WireSilTick(lp), duration)
    run = HilRun(hil, sil, tick.counters, dict(faults.injected), tick.safe_ticks,
                 set(faults.affected), dict(firmware_size(elf), stack_used=tick.stack), seconds)
    run.pwm_mismatches, run.host_late = tick.pwm_mismatches, set(tick.host_late)
    if icount_shift is not None and tick.step_counts:
        counts = np.asarray(tick.step_counts[1:], float)   # the first tick starts the reference
        run.instructions = (float(np.mean(instructions(counts, icount_shift))),
                            float(np.max(instructions(counts, icount_shift))))
    compare(run, lp)
    return run


def summary(run: HilRun, vehicle: str, duration: float) -> str:
    rms_h, rms_s = run.rms()
    lines = [f"# {vehicle}: the {duration:g} s mission on the emulated STM32F405 (QEMU netduinoplus2)",
             "",
             f"- firmware: flash {run.size['flash']} B, RAM {run.size['ram']} B "
             f"(+ {run.size['stack_reserve']} B stack reserve, {run.size['stack_used']} B of it used)",
             f"- flown in {run.seconds:.1f} s of wall time ({len(run.hil.t)} ticks)",
             "- instructions per step() on the core: " + (
                 f"mean {run.instructions[0]:.0f}, max {run.instructions[1]:.0f} (QEMU -icount)"
                 if run.instructions else "not counted (no -icount)"),
             f"- RMS |e|: firmware {rms_h:.6f}, float SIL on the same wire state {rms_s:.6f} "
             f"(difference {abs(rms_h - rms_s):.2e})",
             f"- tick for tick over {run.compared} clean ticks: worst tau {run.worst_tau:.2e} "
             f"(relative, 1 N floor), worst thrust {run.worst_thrust:.2e} (of the largest), "
             f"{run.flag_mismatches} ticks with other flags; {run.pwm_mismatches} ticks whose "
             "pulses are not the thruster table's map",
             "- the firmware's link counters: " + ", ".join(f"{k} {v}" for k, v in run.counters.items()),
             "- the host injected: " + ", ".join(f"{k} {v}" for k, v in run.injected.items()),
             f"- safe outputs of the firmware: {len(run.safe_ticks)} ticks "
             f"({len(run.affected)} ticks lost or corrupted by the host; the host itself "
             f"{LATE_PERIODS} periods late on {len(run.host_late)})"]
    return "\n".join(lines) + "\n"
