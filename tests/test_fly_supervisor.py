"""The safety supervisor (codegen/fly/supervisor.py), tick by tick, without sockets: each trip
gives neutral on every thruster with its reason, and only on the ticks it concerns."""

import math

import pytest

from codegen.facts import FAULT_INPUT, FLAG_SATURATED
from codegen.fly.supervisor import BIT, Supervisor, reason_names
from codegen.spec.schema import ARDUSUB_MODES
from codegen.spec.types import FlySpec, ThrusterPwm

T = 0.01
PWMS = tuple(ThrusterPwm(channel=i + 1) for i in range(4))
N = [0.5, -0.5, 0.2, 0.0]
COMMANDED = [1715, 1285, 1604, 1500]
NEUTRAL = [1500] * 4
MANUAL = ARDUSUB_MODES["MANUAL"]


class Rig:
    """A supervisor fed like the bridge feeds it: 100 Hz ticks, state at 50 Hz, heartbeats."""

    def __init__(self, hold=0.0, stale=5):
        self.sup = Supervisor(T, FlySpec(stale_periods=stale, esc_arming_hold=hold), PWMS, MANUAL)
        self.k, self.boot_ms = 0, 1000
        self.sup.heartbeat(True, MANUAL, 0.0)

    def tick(self, state=True, loop_flags=0, late=0.0, att=None, boot_ms=None):
        now = self.k * T
        if state and self.k % 2 == 0:
            self.boot_ms += 20
            ms = self.boot_ms if boot_ms is None else boot_ms
            self.sup.state("attitude", ms, att or (1, 0, 0, 0, 0, 0, 0), now)
            self.sup.state("position", ms, (0, 0, 1, 0, 0, 0), now)
        if self.k % 100 == 0:
            self.sup.heartbeat(self.sup.armed, self.sup.custom_mode, now)
        gate = self.sup.begin(now, late)
        d = self.sup.end(gate, loop_flags, N if gate.reasons == 0 else None)
        self.k += 1
        return d


def test_clean_ticks_pass_the_commands_and_restart_once():
    rig = Rig()
    first = rig.tick()
    assert first.reasons == 0 and first.pulses == COMMANDED and first.restart
    for _ in range(200):
        d = rig.tick()
        assert d.reasons == 0 and d.pulses == COMMANDED and not d.restart
    assert rig.sup.trips == 0


def test_no_state_yet_is_neutral():
    rig = Rig()
    d = rig.tick(state=False)
    assert d.pulses == NEUTRAL and d.reasons & BIT["NO_STATE"]


def test_dropout_trips_after_k_periods_and_restarts_on_fresh_state():
    """State stops for 0.5 s: neutral from the tick the last message is older than k periods
    (within 2 ticks of the limit), commands again with a reference restart at the first tick
    of fresh state."""
    rig = Rig(stale=5)
    for _ in range(50):
        rig.tick()
    last = (rig.k - 1) - (rig.k - 1) % 2          # the tick of the last state message
    trace = [rig.tick(state=False) for _ in range(50)]
    tripped = [i + 50 for i, d in enumerate(trace) if d.reasons]
    assert tripped[0] - last <= 5 + 2, (last, tripped[0])
    assert all(d.pulses == NEUTRAL for d in trace[tripped[0] - 50:])
    assert all(d.reasons & BIT["STALE_ATTITUDE"] and d.reasons & BIT["STALE_POSITION"]
               for d in trace[tripped[0] - 50:])
    back = rig.tick()
    assert back.reasons == 0 and back.restart and back.pulses == COMMANDED
    assert not rig.tick().restart


@pytest.mark.parametrize("bad", ["nan", "repeated", "older"])
def test_a_bad_message_trips_that_tick_only(bad):
    rig = Rig()
    for _ in range(20):
        rig.tick()
    if bad == "nan":
        d = rig.tick(att=(1, 0, 0, math.nan, 0, 0, 0))
        why = BIT["NONFINITE"]
    else:
        d = rig.tick(boot_ms=rig.boot_ms if bad == "repeated" else rig.boot_ms - 40)
        why = BIT["TIME_ORDER"]
    assert d.pulses == NEUTRAL and d.reasons & why, reason_names(d.reasons)
    after = [rig.tick() for _ in range(10)]
    assert all(a.reasons == 0 and a.pulses == COMMANDED for a in after)
    assert after[0].restart                       # the loop did not step at the bad tick


def test_loop_fault_is_neutral_and_a_saturation_is_not():
    rig = Rig()
    rig.tick()
    d = rig.tick(loop_flags=FAULT_INPUT)
    assert d.pulses == NEUTRAL and d.reasons == BIT["LOOP_FAULT"]
    d = rig.tick(loop_flags=FLAG_SATURATED)
    assert d.reasons == 0 and d.pulses == COMMANDED and not d.restart


def test_disarm_and_mode_change_trip_until_they_come_back():
    rig = Rig()
    rig.tick()
    rig.sup.heartbeat(False, MANUAL, rig.k * T)
    d = rig.tick()
    assert d.pulses == NEUTRAL and d.reasons == BIT["DISARMED"]
    rig.sup.heartbeat(True, ARDUSUB_MODES["ALT_HOLD"], rig.k * T)
    d = rig.tick()
    assert d.pulses == NEUTRAL and d.reasons == BIT["MODE"]
    rig.sup.heartbeat(True, MANUAL, rig.k * T)
    d = rig.tick()
    assert d.reasons == 0 and d.restart


def test_lost_heartbeat_trips():
    rig = Rig()
    rig.tick()
    rig.sup.heartbeat_at = -5.0
    d = rig.tick()
    assert d.reasons & BIT["NO_HEARTBEAT"] and d.pulses == NEUTRAL


def test_overrun_trips_that_tick():
    rig = Rig()
    rig.tick()
    assert rig.tick(late=1.5 * T).reasons == BIT["OVERRUN"]
    assert rig.tick(late=0.5 * T).reasons == 0


def test_arming_hold_is_neutral_for_its_time_then_thrust():
    rig = Rig(hold=0.5)
    trace = [rig.tick() for _ in range(80)]
    held = [d.reasons == BIT["ARMING_HOLD"] and d.pulses == NEUTRAL for d in trace]
    assert all(held[:50]) and not any(held[50:])
    assert trace[50].restart and trace[50].pulses == COMMANDED
    assert rig.sup.trips == 0                      # the hold is not a trip


def test_reason_names():
    assert reason_names(BIT["MODE"] | BIT["NO_STATE"]) == ["NO_STATE", "MODE"]
