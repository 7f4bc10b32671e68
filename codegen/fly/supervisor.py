"""The bridge's safety supervisor (docs/fly.md, "The supervisor"): pure logic, no sockets, one
decision per control tick.

ArduSub's passthrough outputs bypass its arming checks, so the companion supervises itself.
Every tick the bridge tells the supervisor what arrived (state messages with their
``time_boot_ms``, heartbeats) and when the tick started; :meth:`Supervisor.begin` says whether
the loop may step (no reason) and whether its reference must restart first (the first tick after
a trip in which the loop did not step: the reference starts again at the measured pose, as the
loop's own fault recovery does); :meth:`Supervisor.end` adds the loop's fault flags and gives
the pulses: the commands' on a clean tick, neutral on every thruster otherwise. The reasons are
a bit set of their own, beside the loop's ``UVAC_FLAG_*`` (a loop fault is one reason).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from codegen.facts import FAULT_MASK
from codegen.fly.pwm import commands_to_pwm, neutral

# reason bits (one tick may carry several); the bridge's CSV has them in its `reasons` column
REASONS = {
    "NO_STATE": (0x001, "no attitude or position message accepted yet"),
    "STALE_ATTITUDE": (0x002, "no fresh ATTITUDE_QUATERNION for more than fly.stale_periods"),
    "STALE_POSITION": (0x004, "no fresh LOCAL_POSITION_NED for more than fly.stale_periods"),
    "TIME_ORDER": (0x008, "a state message with a time_boot_ms not after the last one (out of "
                          "order or repeated): rejected"),
    "NONFINITE": (0x010, "a state message with NaN or Inf: rejected"),
    "LOOP_FAULT": (0x020, "the loop's step() returned a fault flag (UVAC_FAULT_*)"),
    "DISARMED": (0x040, "the vehicle reports itself disarmed, or no heartbeat yet"),
    "MODE": (0x080, "the vehicle is not in fly.mode"),
    "OVERRUN": (0x100, "the tick started more than fly.overrun_periods after its due time"),
    "ARMING_HOLD": (0x200, "within fly.esc_arming_hold of the start: the ESCs see neutral"),
    "NO_HEARTBEAT": (0x400, "no heartbeat for more than HEARTBEAT_TIMEOUT"),
}
BIT = {name: bit for name, (bit, _) in REASONS.items()}
HEARTBEAT_TIMEOUT = 2.0    # s: ArduPilot sends its heartbeat at 1 Hz
STATE_KINDS = ("attitude", "position")


def reason_names(bits: int) -> list[str]:
    """The names of the reasons set in ``bits``, in bit order."""
    return [name for name, (bit, _) in REASONS.items() if bits & bit]


@dataclass
class Gate:
    """What :meth:`Supervisor.begin` decided for a tick: ``reasons`` (0: the loop may step),
    ``restart`` (restart the loop's reference before stepping)."""

    reasons: int
    restart: bool


@dataclass
class Decision:
    """One tick's outcome: the pulse per thruster, the reasons (0: a clean tick) and whether
    the reference was restarted at this tick."""

    pulses: list[int]
    reasons: int
    restart: bool


@dataclass
class _Stream:
    last_boot_ms: int | None = None     # time_boot_ms of the last accepted message
    last_arrival: float | None = None   # s (the bridge's monotonic clock) of its arrival
    values: tuple = ()


@dataclass
class Supervisor:
    """``period`` [s], ``fly`` the spec's FlySpec, ``pwms`` the ThrusterPwm per thruster,
    ``mode`` the expected ArduSub custom mode number."""

    period: float
    fly: object
    pwms: tuple
    mode: int
    streams: dict = field(default_factory=lambda: {k: _Stream() for k in STATE_KINDS})
    start: float | None = None
    pending: int = 0                     # reasons of rejected messages since the last tick
    armed: bool = False
    custom_mode: int | None = None
    heartbeat_at: float | None = None
    stepped: bool = False                # the loop stepped at the previous tick
    trips: int = 0                       # ticks with a reason, after the arming hold

    def state(self, kind: str, time_boot_ms: int, values, arrival: float) -> int:
        """A state message (kind "attitude" or "position"); its values are kept when accepted.
        Returns the reason it was rejected (0: accepted); a rejection trips the next tick."""
        s = self.streams[kind]
        if not all(math.isfinite(float(v)) for v in values):
            self.pending |= BIT["NONFINITE"]
            return BIT["NONFINITE"]
        if s.last_boot_ms is not None and int(time_boot_ms) <= s.last_boot_ms:
            self.pending |= BIT["TIME_ORDER"]
            return BIT["TIME_ORDER"]
        s.last_boot_ms, s.last_arrival, s.values = int(time_boot_ms), float(arrival), tuple(values)
        return 0

    def heartbeat(self, armed: bool, custom_mode: int, arrival: float) -> None:
        self.armed, self.custom_mode, self.heartbeat_at = bool(armed), int(custom_mode), arrival

    def begin(self, now: float, late: float = 0.0) -> Gate:
        """The reasons known before the loop steps, at a tick that started at ``now`` [s],
        ``late`` [s] after its due time."""
        if self.start is None:
            self.start = now
        bits, self.pending = self.pending, 0
        limit = self.fly.stale_periods * self.period
        for kind, stale in (("attitude", "STALE_ATTITUDE"), ("position", "STALE_POSITION")):
            s = self.streams[kind]
            if s.last_arrival is None:
                bits |= BIT["NO_STATE"]
            elif now - s.last_arrival > limit:
                bits |= BIT[stale]
        if self.heartbeat_at is None or not self.armed:
            bits |= BIT["DISARMED"]
        elif now - self.heartbeat_at > HEARTBEAT_TIMEOUT:
            bits |= BIT["NO_HEARTBEAT"]
        if self.heartbeat_at is not None and self.custom_mode != self.mode:
            bits |= BIT["MODE"]
        if late > self.fly.overrun_periods * self.period:
            bits |= BIT["OVERRUN"]
        if now - self.start < self.fly.esc_arming_hold:
            bits |= BIT["ARMING_HOLD"]
        restart = bits == 0 and not self.stepped
        self.stepped = bits == 0
        return Gate(bits, restart)

    def end(self, gate: Gate, loop_flags: int = 0, n=None, pulses=None) -> Decision:
        """The tick's pulses: the commands ``n`` (the loop's output) on a clean tick, or the
        ``pulses`` the bridge made of the loop's output when given (the maker's tables,
        codegen/fly/pwm.py); neutral on every thruster when a reason is set (the loop's fault
        flags are one)."""
        bits = gate.reasons
        if gate.reasons == 0 and int(loop_flags) & FAULT_MASK:
            bits |= BIT["LOOP_FAULT"]
        if bits and not bits & BIT["ARMING_HOLD"]:
            self.trips += 1
        if bits:
            return Decision(neutral(self.pwms), bits, False)
        if pulses is not None:
            return Decision([int(v) for v in pulses], 0, gate.restart)
        if n is None:
            raise ValueError("Supervisor.end: a clean tick needs the loop's commands n")
        return Decision(commands_to_pwm(n, self.pwms), 0, gate.restart)

    def age(self, now: float) -> float:
        """s since the older of the two streams' last accepted message (inf before both)."""
        times = [s.last_arrival for s in self.streams.values()]
        return math.inf if None in times else now - min(times)

    def latest(self, kind: str) -> tuple:
        """The values of the last accepted message of a kind (empty before the first)."""
        return self.streams[kind].values
