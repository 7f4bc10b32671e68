"""`uvac sim-vehicle`: the SIL plant behind a MAVLink endpoint that keeps ArduSub's rules
(codegen/fly/ardusub.py), with ESCs that arm after a neutral hold and a link that can be made
noisy, late, lossy and out of order (docs/fly.md, "The simulated vehicle").

The plant is uvac_sil.c's (through the loop library): the rigid body with the true parameters,
the thrusters' dynamics of the spec, the current. It steps at the control period in real time
(plant steps of 2 ms), under the commands its ESCs make of the servo pulses. A thruster whose
model has the maker's tables (``pwm_table``, docs/thrust-tables.md) gives the table's thrust of
its pulse at the simulated battery voltage (``voltage``, reported in BATTERY_STATUS); the plant
takes commands, so that thrust reaches it as the command its curve turns into it (the curve's
range clips it).
"""

from __future__ import annotations

import csv
import math
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from pymavlink import mavutil
from pymavlink.dialects.v20 import ardupilotmega as mavlink

from codegen.bindings.loop import LoopLibrary
from codegen.fly import link
from codegen.fly.ardusub import ArduSubRules, default_parameters
from codegen.fly.frames import small_rotation, state_messages
from codegen.fly.pwm import pwm_to_command, table_thrust
from codegen.fly.thrust_table import spec_tables
from codegen.sim.results import loop_pose
from codegen.spec import load_spec

ESC_ARM_TIME = 2.0          # s of neutral pulses before a (Basic) ESC gives thrust
PLANT_STEP = 0.002          # s
INVERSE_POINTS = 100_001    # points of a curve F(n) the table's thrust is turned into n on
STATE_IDS = (mavlink.MAVLINK_MSG_ID_ATTITUDE_QUATERNION, mavlink.MAVLINK_MSG_ID_LOCAL_POSITION_NED)


@dataclass
class LinkFaults:
    """What the link and the vehicle do to the state messages (times from the vehicle's boot)."""

    noise: tuple = (0.0, 0.0, 0.0, 0.0)  # std: position [m], attitude [rad], velocity [m/s], rate [rad/s]
    latency: float = 0.0                 # s added to every state message
    drop: float = 0.0                    # probability a state message is lost
    reorder: float = 0.0                 # probability a state message is sent after the next one
    dropout: tuple | None = None         # (start, duration) [s]: no state messages
    nan_at: float | None = None          # one ATTITUDE_QUATERNION with NaN at this time [s]
    repeat_at: float | None = None       # one state pair sent twice (same time_boot_ms)
    swap_at: float | None = None         # one ATTITUDE_QUATERNION sent after the next one
    disarm_at: float | None = None       # the vehicle disarms at this time [s]
    seed: int = 0


class Esc:
    """An ESC: no thrust until it has seen a neutral pulse (within the deadband) for
    ESC_ARM_TIME; a missing pulse (0) disarms it. With the maker's ``table`` (and the thruster's
    ``model``), the command is the one whose thrust F(n) is the table's thrust of the pulse at
    ``voltage``."""

    def __init__(self, pwm, table=None, model=None, voltage: float = 16.0):
        self.pwm, self.armed, self.neutral_since = pwm, False, None
        self.table, self.voltage = table, voltage
        if table is not None:     # F(n) on a fine grid: n of a thrust by interpolation
            self._n = np.linspace(model.n_min, model.n_max, INVERSE_POINTS)
            self._F = model.thrust(self._n)

    def thrust(self, pulse: int) -> float:
        """The table's thrust [N] of a pulse at the simulated voltage (along the direction)."""
        return table_thrust(pulse, self.pwm, self.table, self.voltage)

    def command(self, pulse: int, now: float) -> float:
        if pulse <= 0:
            self.armed, self.neutral_since = False, None
            return 0.0
        if abs(pulse - self.pwm.pwm_neutral) <= self.pwm.pwm_deadband:
            self.neutral_since = now if self.neutral_since is None else self.neutral_since
            if now - self.neutral_since >= ESC_ARM_TIME:
                self.armed = True
        elif not self.armed:
            self.neutral_since = None
        if not self.armed:
            return 0.0
        if self.table is None:
            return pwm_to_command(pulse, self.pwm)
        f = self.thrust(pulse)
        return 0.0 if f == 0.0 else float(np.interp(f, self._F, self._n))


class SimVehicle:
    """The simulated vehicle of a generated folder, listening on ``connection`` (pymavlink's
    spelling, e.g. ``udpin:127.0.0.1:14550``; port 0 picks a free one: :attr:`port`)."""

    def __init__(self, gen_dir: Path, connection: str = "udpin:127.0.0.1:0",
                 faults: LinkFaults | None = None, current=(0.0, 0.0, 0.0), eta0=None,  # [p; Euler]
                 log_path: Path | None = None, voltage: float = 16.0):
        self.gen_dir = Path(gen_dir)
        self.spec = load_spec(self.gen_dir / "spec.toml")
        self.lp = lp = LoopLibrary(self.gen_dir)
        man = lp.manifest
        theta = np.array([p["nominal"] for p in man["theta"]])
        theta_b = np.array(man["control"]["P"], float) @ theta
        pose = loop_pose(np.zeros(6) if eta0 is None else eta0, lp.quaternion)
        self.plant = lp.plant(pose, current, theta, theta_b)
        models = [t["model"] for t in man["allocation"]["thrusters"]]
        self.n_range = np.array([[m["n_min"], m["n_max"]] for m in models])
        self.tables = spec_tables(self.spec)
        groups: dict = {}
        for i, t in enumerate(self.spec.thrusters):
            groups.setdefault(t.model.name, (t.model, []))[1].append(i)
        self._by_model = [(m, np.array(idx)) for m, idx in groups.values()]
        self.escs = [Esc(p, table, t.model, voltage) for p, table, t in
                     zip(self.spec.pwm, self.tables, self.spec.thrusters)]
        self.rules = ArduSubRules(default_parameters(max(p.channel for p in self.spec.pwm)))
        self.faults = faults or LinkFaults()
        self.rng = np.random.default_rng(self.faults.seed)
        self.conn = mavutil.mavlink_connection(connection, source_system=1, source_component=1,
                                               dialect="ardupilotmega")
        self.voltage = voltage
        self.queue: list = []            # (release time, order, message)
        self.held = None                 # a state message held back to be sent after the next
        self.next_due: dict = {}
        self.log_path, self._log, self._writer = log_path, None, None
        self.period = lp.period
        self.n = np.zeros(len(self.escs))

    @property
    def port(self) -> int:
        return self.conn.port.getsockname()[1]

    # -- one tick ---------------------------------------------------------------------------
    def tick(self, now: float) -> None:
        """Receive, apply the rules, drive the ESCs and the plant over one period, publish."""
        while True:
            msg = self.conn.recv_msg()
            if msg is None:
                break
            if msg.get_type() != "BAD_DATA":
                for reply in self.rules.handle(msg, now):
                    self.conn.mav.send(reply)
        f = self.faults
        if f.disarm_at is not None and now >= f.disarm_at and self.rules.armed:
            self.rules.set_armed(False, now, "(fault drill)")
            f.disarm_at = None
        self.rules.update(now)
        pulses = self.rules.outputs()
        n = [esc.command(pulses[p.channel - 1], now) for esc, p in zip(self.escs, self.spec.pwm)]
        self.n = np.clip(n, self.n_range[:, 0], self.n_range[:, 1])
        steps = int(round(self.period / PLANT_STEP))
        for _ in range(steps):
            self.lp.plant_step(self.plant, self.n, self.period / steps)
        self._publish(now, pulses)
        self._log_row(now, pulses)

    def _publish(self, now: float, pulses) -> None:
        boot_ms = int(now * 1000)
        if now >= self.next_due.get("heartbeat", 0.0):
            self.conn.mav.send(self.rules.heartbeat())
            self.next_due["heartbeat"] = now + 1.0
        for msg_id, interval in self.rules.intervals.items():
            if now < self.next_due.get(msg_id, 0.0):
                continue
            self.next_due[msg_id] = max(self.next_due.get(msg_id, now) + interval, now)
            if msg_id in STATE_IDS:
                self._state(now, boot_ms, msg_id)
            elif msg_id == mavlink.MAVLINK_MSG_ID_SERVO_OUTPUT_RAW:
                self.conn.mav.send(mavlink.MAVLink_servo_output_raw_message(
                    int(now * 1e6) & 0xFFFFFFFF, 0, *pulses[:16]))
            elif msg_id == mavlink.MAVLINK_MSG_ID_BATTERY_STATUS:
                cells = [int(self.voltage * 1000)] + [65535] * 9
                self.conn.mav.send(mavlink.MAVLink_battery_status_message(
                    0, 1, 1, 2500, cells, -1, -1, -1, -1))
        for item in sorted(self.queue):
            if item[0] <= now:
                self.conn.mav.send(item[2])
                self.queue.remove(item)

    def _state(self, now: float, boot_ms: int, msg_id: int) -> None:
        """ATTITUDE_QUATERNION or LOCAL_POSITION_NED of the plant's state, through the link's
        faults."""
        f = self.faults
        if f.dropout is not None and f.dropout[0] <= now < f.dropout[0] + f.dropout[1]:
            return
        q, rates, pos, v_ned = state_messages(np.array(self.plant.eta[:]), np.array(self.plant.nu[:]))
        std = np.asarray(f.noise, float)
        if std.any():
            pos = pos + std[0] * self.rng.standard_normal(3)
            q = small_rotation(q, std[1] * self.rng.standard_normal(3))
            v_ned = v_ned + std[2] * self.rng.standard_normal(3)
            rates = rates + std[3] * self.rng.standard_normal(3)
        copies = 1
        if msg_id == mavlink.MAVLINK_MSG_ID_ATTITUDE_QUATERNION:
            if f.nan_at is not None and now >= f.nan_at:
                q, f.nan_at = np.array([math.nan, 0, 0, 0]), None
            if f.repeat_at is not None and now >= f.repeat_at:
                copies, f.repeat_at = 2, None
            msg = mavlink.MAVLink_attitude_quaternion_message(boot_ms, *map(float, q),
                                                              *map(float, rates))
        else:
            msg = mavlink.MAVLink_local_position_ned_message(boot_ms, *map(float, pos),
                                                             *map(float, v_ned))
        for msg in [msg] * copies:
            if f.drop and self.rng.random() < f.drop:
                continue
            self._send_state(now, msg)

    def _send_state(self, now: float, msg) -> None:
        f = self.faults
        order = len(self.queue) + 1e-6 * self.rng.random()
        if self.held is not None and self.held.get_type() == msg.get_type():
            self.queue.append((now + f.latency, order, msg))
            self.queue.append((now + f.latency, order + 0.5, self.held))
            self.held = None
        elif self.held is None and (f.reorder and self.rng.random() < f.reorder or (
                f.swap_at is not None and now >= f.swap_at
                and msg.get_type() == "ATTITUDE_QUATERNION")):
            self.held = msg
            if f.swap_at is not None and now >= f.swap_at:
                f.swap_at = None
        else:
            self.queue.append((now + f.latency, order, msg))

    def _log_row(self, now: float, pulses) -> None:
        if self.log_path is None:
            return
        channels = [p.channel for p in self.spec.pwm]
        if self._writer is None:
            self._log = open(self.log_path, "w", newline="")
            self._writer = csv.writer(self._log)
            self._writer.writerow(["t", "armed", "mode", "overrides_rejected", "escs_armed",
                                   "override_at"]
                                  + [f"servo{c}" for c in channels]
                                  + [f"n_{t.name}" for t in self.spec.thrusters]
                                  + [f"f_{t.name}" for t in self.spec.thrusters]
                                  + [f"eta_{i}" for i in range(self.lp.pose)])
        escs = sum(1 << i for i, e in enumerate(self.escs) if e.armed)
        held = [at for _, at in self.rules.overrides.values()]
        override_at = f"{max(held):.4f}" if held else ""
        self._writer.writerow([f"{now:.4f}", int(self.rules.armed), self.rules.mode,
                               self.rules.rejected, escs, override_at]
                              + [pulses[c - 1] for c in channels]
                              + [f"{x:.5f}" for x in self.n]
                              + [f"{x:.5f}" for x in self._static_thrust()]
                              + [f"{x:.6f}" for x in self.plant.eta[:]])

    def _static_thrust(self) -> np.ndarray:
        """F(n) [N] of each thruster's command: one call per thrust model (the log's f_)."""
        f = np.zeros(len(self.n))
        for model, idx in self._by_model:
            f[idx] = model.thrust(self.n[idx])
        return f

    # -- real time --------------------------------------------------------------------------
    def run(self, duration: float | None = None, on_start=None) -> None:
        """Tick in real time at the control period until ``duration`` [s] (None: for ever);
        a late tick catches up (the plant's time is the wall clock's)."""
        if on_start:
            on_start(self)
        link.freeze_heap()
        t0 = time.monotonic()
        k = 0
        try:
            while duration is None or k * self.period < duration:
                due = t0 + k * self.period
                wait = due - time.monotonic()
                if wait > 0:
                    time.sleep(wait)
                self.tick(k * self.period)
                k += 1
        finally:
            self.close()

    def close(self) -> None:
        if self._log is not None:
            self._log.close()
            self._log = None
        self.conn.close()
