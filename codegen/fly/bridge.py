"""`uvac fly`: the companion-side bridge (docs/fly.md). It runs the compiled loop of a
generated folder at the spec's control period against an ArduSub vehicle: state from
ATTITUDE_QUATERNION and LOCAL_POSITION_NED, set-points from a scenario or from
SET_POSITION_TARGET_LOCAL_NED, one RC_CHANNELS_OVERRIDE per tick with a PWM per thruster on
passthrough outputs, the safety supervisor at every tick, a CSV row per tick and the tlog.

On every way out (the end, SIGINT, SIGTERM, an exception) it sends neutral, puts the outputs'
functions back (SERVOn_FUNCTION, read back), releases the overrides, then exits.
"""

from __future__ import annotations

import signal
from collections import deque
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from pymavlink.dialects.v20 import ardupilotmega as mavlink

from codegen.bindings.loop import LoopLibrary
from codegen.control.authority import lost_dofs
from codegen.facts import LOOP_CONFIG_DEFAULTS
from codegen.fly import link
from codegen.fly.ardusub import MOTOR1, RC_PASSTHRU
from codegen.fly.frames import euler_to_quat, measurement
from codegen.fly.log import TickLog
from codegen.fly.pwm import channel_values, neutral, outputs_to_pwm
from codegen.fly.supervisor import BIT, Supervisor
from codegen.spec import load_spec
from codegen.sim.results import loop_pose
from codegen.spec.schema import ARDUSUB_MODES

SERVO_ECHO_RATE = 10.0     # Hz of SERVO_OUTPUT_RAW, to check the overrides are applied
NEUTRAL_TICKS = 5          # neutral overrides sent before the functions are put back
ECHO_TICKS = 5             # a SERVO_OUTPUT_RAW matches one of the last pulses sent (it lags)


class Stop(BaseException):
    """A signal asked the bridge to stop (SIGINT, SIGTERM). A BaseException, like
    KeyboardInterrupt: a library's ``except Exception`` that the signal lands in (pymavlink has
    several in its receive path) does not swallow it; the loop also checks each tick for a
    signal that a bare ``except:`` swallowed."""


@dataclass
class FlyOptions:
    connection: str = "udpout:127.0.0.1:14550"
    duration: float = 120.0              # s of mission after the arming hold
    scenario: str = "mission"
    adaptive: bool = True
    param_error: float = 0.0             # the initial estimate's error, as `uvac simulate`
    seed: int = 0
    arm: bool = False                    # arm the vehicle at the start (the simulated one)
    csv: Path | None = None
    tlog: Path | None = None
    setpoints: str | None = None         # a second endpoint for SET_POSITION_TARGET_LOCAL_NED
    realtime: int = 0                    # SCHED_FIFO priority of this process (0: leave its
    #                                      policy; `uvac fly` asks link.REALTIME_PRIORITY)
    realtime_asked: bool = False         # given by the operator: a refusal is a warning
    waypoints: Path | None = None        # a waypoint file instead of the scenario
    failed: int = 0                      # thrusters the operator reports failed (bit i: thruster
    #                                      i): measurement.failed at every tick (docs/fly.md)
    degraded: tuple | None = None        # (config.degraded_speed, degraded_turn_rate); None:
    #                                      the loop's defaults


def setpoint_of(msg, quaternion: bool) -> np.ndarray | None:
    """The loop's set-point of a SET_POSITION_TARGET_LOCAL_NED in MAV_FRAME_LOCAL_NED (x, y, z
    [m], yaw [rad]; roll and pitch level); None when it gives no position."""
    ignore = (mavlink.POSITION_TARGET_TYPEMASK_X_IGNORE | mavlink.POSITION_TARGET_TYPEMASK_Y_IGNORE
              | mavlink.POSITION_TARGET_TYPEMASK_Z_IGNORE)
    if msg.coordinate_frame != mavlink.MAV_FRAME_LOCAL_NED or msg.type_mask & ignore:
        return None
    yaw = 0.0 if msg.type_mask & mavlink.POSITION_TARGET_TYPEMASK_YAW_IGNORE else float(msg.yaw)
    if quaternion:
        return np.r_[msg.x, msg.y, msg.z, euler_to_quat(0.0, 0.0, yaw)]
    return np.array([msg.x, msg.y, msg.z, 0.0, 0.0, yaw])


class Bridge:
    """The bridge of one generated folder; :meth:`run` flies it and always cleans up."""

    def __init__(self, gen_dir: Path, options: FlyOptions):
        from codegen.sim.scenarios import SIM_SCENARIOS

        self.gen_dir, self.opt = Path(gen_dir), options
        self.spec = load_spec(self.gen_dir / "spec.toml")
        self.fly, self.pwms = self.spec.fly, self.spec.pwm
        self.lp = LoopLibrary(self.gen_dir, "double")
        self.period = self.lp.period
        if options.waypoints is not None:
            from codegen.fly.waypoints import load_waypoints
            self.scenario = load_waypoints(options.waypoints)
        else:
            self.scenario = SIM_SCENARIOS[options.scenario]
        self.supervisor = Supervisor(self.period, self.fly, self.pwms, ARDUSUB_MODES[self.fly.mode])
        self.theta_hat0 = self._initial_estimate()
        self.state = None
        self.conn = self.listen = None
        self.answered = False                 # the vehicle's heartbeat came: stop() talks to it
        self.saved: dict[str, float] = {}     # SERVOn_FUNCTION before the bridge changed it
        self.restored: dict[str, float] = {}  # the values read back after restoring
        self.external_setpoint = None
        self.mission_start = None
        self.echo = {"checked": 0, "differs": 0}
        self.sent = neutral(self.pwms)
        self.recent: deque = deque(maxlen=ECHO_TICKS)   # the last ticks' pulses, for the echo
        self.log = TickLog(self.spec, self.lp.pose, options.csv)
        self.warnings: list[str] = []
        self.notes: list[str] = []            # what the run did that the operator should know
        self.voltage = None                   # V, the last BATTERY_STATUS's first cell entry
        from codegen.fly.thrust_table import nominal_voltage, spec_tables
        self.tables = spec_tables(self.spec)  # ThrustTable or None per thruster (pwm_table)
        self.nominal_voltage = nominal_voltage(self.tables)
        self.table_counts = {"saturated": 0, "voltage_clamped": 0}   # ticks (maker's tables)
        for t, p, table in zip(self.spec.thrusters, self.pwms, self.tables):
            if table is None:
                continue
            rng = [float(x) for x in table.thrust_range(table.voltages[0])]
            lo, hi = (-rng[1], -rng[0]) if p.reversed else rng
            if t.thrust_min < lo or t.thrust_max > hi:
                self.notes.append(
                    f"thrust tables: thruster {t.name}'s limits [{t.thrust_min:g}, "
                    f"{t.thrust_max:g}] N reach beyond its table's [{lo:.4g}, {hi:.4g}] N at "
                    f"{table.voltages[0]:g} V: requests beyond it saturate at low voltage")
        if options.failed:
            names = [t.name for i, t in enumerate(self.spec.thrusters) if options.failed >> i & 1]
            speed, turn = options.degraded or (LOOP_CONFIG_DEFAULTS["degraded_speed"],
                                               LOOP_CONFIG_DEFAULTS["degraded_turn_rate"])
            lost = lost_dofs(self.spec, options.failed)
            self.notes.append(f"failed thrusters: {', '.join(names)} reported failed: commanded "
                              "to zero thrust, the others allocated around them, the mission "
                              f"slowed by the loop's set-point governor to {speed:g} m/s and "
                              f"{turn:g} rad/s (--degraded; docs/loop.md); "
                              + (f"DOFs lost: {', '.join(lost)}: the loop cannot hold them (uvac "
                                 "check; docs/fly.md)" if lost else "no DOF lost"))
        if self.nominal_voltage is not None:
            self.notes.append(f"thrust tables: until the first BATTERY_STATUS the pulses are the "
                              f"tables' at {self.nominal_voltage:g} V, the middle of the maker's "
                              "sheets")

    def _initial_estimate(self):
        if self.opt.param_error == 0:
            return None
        from codegen.sim.simulator import SimConfig, Simulator
        sim = Simulator(self.gen_dir)
        return sim.initial_estimate(SimConfig(param_error=self.opt.param_error, seed=self.opt.seed))

    def _config(self, theta_hat):
        fields = {"adaptive": self.opt.adaptive, "start_at_setpoint": False}
        if self.opt.degraded is not None:
            fields["degraded_speed"], fields["degraded_turn_rate"] = self.opt.degraded
        if theta_hat is not None:
            fields["theta_hat0"] = theta_hat
        return self.lp.config(**fields)

    # -- start and stop ---------------------------------------------------------------------
    def start(self) -> None:
        """Connect, check SYSID_MYGCS, passthrough on the thruster outputs (read back), the
        state streams requested."""
        self.conn = link.connect(self.opt.connection, self.fly.gcs_system_id, self.opt.tlog)
        if self.opt.setpoints:
            self.listen = link.connect(self.opt.setpoints, self.fly.gcs_system_id)
        link.wait_vehicle(self.conn)
        self.answered = True
        gcs = link.read_param(self.conn, "SYSID_MYGCS")
        if int(gcs) != self.fly.gcs_system_id:
            self.warnings.append(f"SYSID_MYGCS is {gcs:g} but the bridge sends as system "
                                 f"{self.fly.gcs_system_id} (fly.gcs_system_id): ArduSub ignores "
                                 "its overrides")
        for p in self.pwms:
            name = f"SERVO{p.channel}_FUNCTION"
            self.saved[name] = link.read_param(self.conn, name)
        for name in self.saved:
            link.set_param(self.conn, name, RC_PASSTHRU)
        for msg_id, rate in ((mavlink.MAVLINK_MSG_ID_ATTITUDE_QUATERNION, self.fly.state_rate),
                             (mavlink.MAVLINK_MSG_ID_LOCAL_POSITION_NED, self.fly.state_rate),
                             (mavlink.MAVLINK_MSG_ID_SERVO_OUTPUT_RAW, SERVO_ECHO_RATE),
                             (mavlink.MAVLINK_MSG_ID_BATTERY_STATUS, 1.0)):
            link.request_interval(self.conn, msg_id, rate)
        if self.opt.arm:
            link.arm(self.conn)

    def stop(self) -> None:
        """Neutral, the functions put back and read back, the overrides released (nothing to a
        vehicle that never answered: it got nothing, and its MAVLink version is not known)."""
        if self.conn is None:
            return
        if not self.answered:
            self.log.close()
            link.close(self.conn)
            self.conn = None
            return
        for _ in range(NEUTRAL_TICKS):
            link.send_override(self.conn, channel_values(neutral(self.pwms), self.pwms))
        for k, (name, value) in enumerate(self.saved.items()):
            if value == RC_PASSTHRU:          # never leave passthrough behind
                value = float(MOTOR1 + k)
            try:
                self.restored[name] = link.set_param(self.conn, name, value)
            except link.LinkError as exc:
                self.warnings.append(f"could not restore {name}: {exc}")
        link.send_override(self.conn, [0] * 18)
        self.log.close()
        link.close(self.conn)
        self.conn = None

    # -- the loop ---------------------------------------------------------------------------
    def receive(self, now: float) -> None:
        for conn in (self.conn, self.listen):
            while conn is not None:
                msg = conn.recv_msg()
                if msg is None:
                    break
                link.log_message(conn, msg)
                self._message(msg, now)

    def _message(self, msg, now: float) -> None:
        kind, sup = msg.get_type(), self.supervisor
        if kind == "ATTITUDE_QUATERNION":
            sup.state("attitude", msg.time_boot_ms, (msg.q1, msg.q2, msg.q3, msg.q4,
                      msg.rollspeed, msg.pitchspeed, msg.yawspeed), now)
        elif kind == "LOCAL_POSITION_NED":
            sup.state("position", msg.time_boot_ms, (msg.x, msg.y, msg.z, msg.vx, msg.vy,
                      msg.vz), now)
        elif kind == "HEARTBEAT" and msg.get_srcSystem() == self.conn.target_system \
                and msg.autopilot == mavlink.MAV_AUTOPILOT_ARDUPILOTMEGA:
            sup.heartbeat(msg.base_mode & mavlink.MAV_MODE_FLAG_SAFETY_ARMED, msg.custom_mode, now)
        elif kind == "SERVO_OUTPUT_RAW":
            got = [getattr(msg, f"servo{p.channel}_raw") for p in self.pwms]
            rest = neutral(self.pwms)
            sent = [s for s in self.recent if s != rest]
            if not sent:
                return               # neutral is also what an ignored override leaves
            self.echo["checked"] += 1   # the echo lags the sends by the link: any recent one
            self.echo["differs"] += int(not any(all(abs(a - b) <= 1 for a, b in zip(got, s))
                                                for s in sent))
        elif kind == "BATTERY_STATUS" and msg.voltages[0] != 65535:
            if self.voltage is None and self.nominal_voltage is not None:
                self.notes.append(f"thrust tables: BATTERY_STATUS says {msg.voltages[0] / 1e3:g} "
                                  "V, the pulses follow it from now")
            self.voltage = msg.voltages[0] / 1000.0    # V: for a thrust table of the voltage
        elif kind == "SET_POSITION_TARGET_LOCAL_NED" and msg.target_system in (
                0, self.fly.gcs_system_id):
            sp = setpoint_of(msg, self.lp.quaternion)
            if sp is not None:
                self.external_setpoint = sp

    @property
    def table_voltage(self) -> float | None:
        """V the maker's tables are read at: the last BATTERY_STATUS's, the tables' middle
        voltage before the first (None without tables)."""
        return self.voltage if self.voltage is not None else self.nominal_voltage

    def setpoint(self, k: int) -> np.ndarray:
        if self.external_setpoint is not None:
            return self.external_setpoint
        t = 0.0 if self.mission_start is None else (k - self.mission_start) * self.period
        return loop_pose(self.scenario.setpoint(t), self.lp.quaternion)

    def tick(self, k: int, now: float, late: float) -> None:
        self.receive(now)
        sup = self.supervisor
        gate = sup.begin(now, late)
        out, eta, nu = None, None, None
        if gate.reasons == 0:
            att, pos = sup.latest("attitude"), sup.latest("position")
            eta, nu = measurement(att[:4], att[4:], pos[:3], pos[3:], self.lp.quaternion)
            if gate.restart:
                kept = None if self.state is None else np.array(self.state.theta_hat[:])
                self.state = self.lp.new_state(self._config(kept if kept is not None
                                                            else self.theta_hat0))
                if self.mission_start is None:
                    self.mission_start = k
            out = self.lp.step(self.state, eta, nu, self.setpoint(k), self.opt.failed)
        pulses = None
        if out is not None and self.nominal_voltage is not None:     # the maker's tables
            pulses, saturated, clamped = outputs_to_pwm(out["n"], out["f"], self.pwms,
                                                        self.tables, self.table_voltage)
            self.table_counts["saturated"] += bool(saturated)
            self.table_counts["voltage_clamped"] += bool(clamped)
        decision = sup.end(gate, 0 if out is None else out["flags"],
                           None if out is None else out["n"], pulses)
        self.sent = decision.pulses
        self.recent.append(list(decision.pulses))
        link.send_override(self.conn, channel_values(decision.pulses, self.pwms))
        if k % int(round(1 / self.period)) == 0:
            link.send_heartbeat(self.conn)
        x_r = None if out is None else np.array(self.state.x_r[:])
        self.log.row(k * self.period, late, sup.age(now), decision, out, self.setpoint(k), eta, nu,
                     x_r, self.table_voltage, self.opt.failed)

    def run(self) -> dict:
        """Fly for the hold and the options' duration; returns the summary (docs/fly.md)."""
        handlers, signalled = {}, []

        def stop(signum, _frame):
            signalled.append(signal.Signals(signum).name)
            raise Stop(signalled[0])
        for sig in (signal.SIGINT, signal.SIGTERM):
            handlers[sig] = signal.signal(sig, stop)
        reason = "end"
        try:
            refused = link.realtime(self.opt.realtime)
            if refused:
                (self.warnings if self.opt.realtime_asked else self.notes).append(refused)
            self.start()
            link.freeze_heap()
            ticker = link.Ticker(self.period)
            total = int(round((self.fly.esc_arming_hold + self.opt.duration) / self.period))
            while True:
                if signalled:
                    raise Stop(signalled[0])
                k, now, late = ticker.wait()
                if k >= total:
                    break
                self.tick(k, now, late)
        except Stop as exc:
            reason = str(exc)
        finally:
            for sig in handlers:         # a second Ctrl-C must not cut the restore short
                signal.signal(sig, signal.SIG_IGN)
            try:
                self.stop()
            finally:
                for sig, h in handlers.items():
                    signal.signal(sig, h)
        return self.summary(reason)

    def summary(self, reason: str) -> dict:
        echo = self.echo
        if echo["checked"] and echo["differs"] > 0.5 * echo["checked"]:
            self.warnings.append(f"the vehicle did not apply the overrides: its SERVO_OUTPUT_RAW "
                                 f"differs from the pulses sent in {echo['differs']} of "
                                 f"{echo['checked']} messages while it asked for thrust")
        return {"stopped_by": reason, "ticks": self.log.ticks, "trips": self.supervisor.trips,
                "reasons": self.log.reason_counts(), "restored": dict(self.restored),
                "warnings": list(self.warnings), "echo": dict(echo),
                "reason_names": {name: BIT[name] for name in BIT}, "rms": self.log.rms(),
                "late_p99_ms": self.log.late_percentile(99) * 1e3, "voltage": self.voltage,
                "notes": list(self.notes), "table_ticks": dict(self.table_counts)}
