"""Fault drills of issue 32 through MAVLink: `uvac sim-vehicle` and `uvac fly` as two processes
over UDP on localhost; each drill asserts on the recorded PWM traces and reasons.

The drills' vehicle-side faults are timed on the vehicle's clock (from its start); the bridge
flies from about 2-5 s of it (start, connection, the 2 s ESC hold), so the faults come at 9 s
and each test first checks that the bridge was flying clean before them.
"""

from __future__ import annotations

import signal
import time

import pytest

from codegen.fly.supervisor import BIT
from fly_rig import Flight, fly_folder, pulses, read_csv

NAMES = [f"T{i}" for i in range(1, 9)]
T = 0.01
NEUTRAL = [1500] * 8
FAULT_AT = 9.0


@pytest.fixture(scope="module")
def gen(tmp_path_factory):
    # 5 periods of lateness before an overrun trip: the drills share a busy machine and assert
    # on the other reasons
    return fly_folder(tmp_path_factory.mktemp("fly"), fly="overrun_periods = 5.0\n")


@pytest.fixture
def flight(tmp_path, gen):
    f = Flight(tmp_path, gen)
    yield f
    f.close()


def clean(row) -> bool:
    return int(row["reasons"]) == 0


def drilled_span(ticks: list[int]) -> tuple[int, int]:
    """(first, last) of the longest run of consecutive ticks: the drill's span. A busy machine
    can starve a process for a tick or two elsewhere in the run (a stale or late tick the
    drill did not cause); the checks around the span say it is clean."""
    assert ticks
    best = cur = (ticks[0], ticks[0])
    for i in ticks[1:]:
        cur = (cur[0], i) if i == cur[1] + 1 else (i, i)
        if cur[1] - cur[0] > best[1] - best[0]:
            best = cur
    return best


def flying_clean_before(rows, t_event: float) -> None:
    """At least 1 s of clean ticks with thrust just before t_event (bridge time)."""
    before = [r for r in rows if t_event - 1.0 <= float(r["t"]) < t_event - 0.05]
    assert len(before) >= 90 and all(clean(r) for r in before), \
        "the bridge was not flying clean before the fault (started late?)"
    assert any(pulses(r, NAMES) != NEUTRAL for r in before)


def test_state_dropout_is_neutral_within_two_periods_and_restarts(flight, gen):
    flight.start_vehicle("--dropout", f"{FAULT_AT},0.5", duration=30)
    flight.start_bridge(duration=9)
    assert flight.wait_bridge() == 0, flight.output("bridge")
    rows = read_csv(flight.bridge_csv)
    stale = [i for i, r in enumerate(rows) if int(r["reasons"]) & (BIT["STALE_ATTITUDE"] | BIT["STALE_POSITION"])]
    assert stale, "no stale trip"
    first, last = drilled_span(stale)
    flying_clean_before(rows, float(rows[first]["t"]))
    k = 5   # fly.stale_periods
    # every tick whose state is older than k + 2 periods is neutral, and the trip came by then
    for r in rows[first - 10:last + 1]:
        if float(r["state_age_ms"]) > (k + 2) * T * 1e3:
            assert pulses(r, NAMES) == NEUTRAL and not clean(r), r["t"]
    assert float(rows[first]["state_age_ms"]) <= (k + 2) * T * 1e3
    assert 0.4 <= (last - first + 1) * T <= 0.6 + 0.1          # the 0.5 s, give or take
    back = rows[last + 1]
    assert clean(back) and int(back["restart"]) == 1 and pulses(back, NAMES) != NEUTRAL
    assert all(clean(r) for r in rows[last + 1:last + 100])
    assert all(int(r["restart"]) == 0 for r in rows[last + 2:last + 100])   # once


def test_sigkill_leaves_the_override_to_expire_on_the_vehicle(flight):
    flight.start_vehicle(duration=40)
    flight.start_bridge(duration=60)
    flight.wait_rows(flight.bridge_csv, lambda r: float(r["t"]) > 4.0)
    flight.signal_bridge(signal.SIGKILL)
    flight.bridge.wait(10)
    time.sleep(4.5)
    rows = read_csv(flight.vehicle_log)
    servos = [[int(r[f"servo{c}"]) for c in range(1, 9)] for r in rows]
    t = [float(r["t"]) for r in rows]
    neutral_at = next(i for i in range(len(rows) - 1, 0, -1) if servos[i - 1] != NEUTRAL)
    held = servos[neutral_at - 1]
    last = float(rows[neutral_at - 1]["override_at"])   # the last override the vehicle received
    assert rows[neutral_at]["override_at"] == ""          # released: it holds none any more
    # the last override, held after the kill, until RC_OVERRIDE_TIME (3 s) after it arrived (on
    # the vehicle's own clock: a starved vehicle process shifts both times alike)
    since = [i for i in range(neutral_at) if t[i] >= last]
    assert all(servos[i] == held for i in since)
    eps = 1e-3                                           # the log's 4 decimals of both times
    assert t[neutral_at] - last > 3.0 - eps and t[neutral_at - 1] - last <= 3.0 + eps, \
        (t[neutral_at], last)
    assert t[neutral_at] - t[neutral_at - 1] < 0.2      # the vehicle's ticks went on
    assert all(s == NEUTRAL for s in servos[neutral_at:])


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
def test_a_signal_gives_neutral_then_restores_the_functions(flight, sig):
    from fly_check import read_functions
    flight.start_vehicle(duration=40)
    flight.start_bridge(duration=60)
    flight.wait_rows(flight.bridge_csv, lambda r: float(r["t"]) > 3.5)
    assert read_functions(flight.port) == [1.0] * 8              # passthrough while flying
    flight.signal_bridge(sig)
    assert flight.wait_bridge(30) == 0, flight.output("bridge")
    out = flight.output("bridge")
    assert f"stopped by: {sig.name}" in out
    assert flight.summary()["restored"] == {f"SERVO{c}_FUNCTION": 32.0 + c for c in range(1, 9)}
    assert read_functions(flight.port) == [32.0 + c for c in range(1, 9)]   # read back again
    rows = read_csv(flight.vehicle_log)
    assert all(int(rows[-1][f"servo{c}"]) == 1500 for c in range(1, 9))


def test_disarm_mid_mission_is_neutral(flight):
    flight.start_vehicle("--disarm-at", FAULT_AT, duration=30)
    flight.start_bridge(duration=9)
    assert flight.wait_bridge() == 0
    rows = read_csv(flight.bridge_csv)
    tripped = [i for i, r in enumerate(rows) if int(r["reasons"]) & BIT["DISARMED"]
               and float(r["t"]) > 2.5]
    assert tripped, "no disarm seen"
    flying_clean_before(rows, float(rows[tripped[0]]["t"]))
    assert all(pulses(r, NAMES) == NEUTRAL for r in rows[tripped[0]:])
    # seen at the vehicle's next heartbeat (1 Hz): within 1 s and a tick of the disarm
    v = read_csv(flight.vehicle_log)
    disarmed = next(float(r["t"]) for r in v if float(r["t"]) >= FAULT_AT and r["armed"] == "0")
    first_neutral = next(float(r["t"]) for r in v if float(r["t"]) >= disarmed
                         and all(int(r[f"servo{c}"]) == 1500 for c in range(1, 9)))
    assert first_neutral - disarmed <= 1.0 + 0.1


@pytest.mark.parametrize("drill, reason", [("--nan-at", "NONFINITE"), ("--repeat-at", "TIME_ORDER"),
                                           ("--swap-at", "TIME_ORDER")],
                         ids=["nan", "repeated-timestamp", "out-of-order"])
def test_a_bad_message_is_neutral_on_its_tick_only(flight, drill, reason):
    flight.start_vehicle(drill, FAULT_AT, duration=30)
    flight.start_bridge(duration=9)
    assert flight.wait_bridge() == 0
    rows = read_csv(flight.bridge_csv)
    bad = [i for i, r in enumerate(rows) if int(r["reasons"]) & BIT[reason]]
    assert bad, f"no {reason} trip"
    assert len(bad) <= 2 and bad[-1] - bad[0] <= 2               # one message: its tick or two
    flying_clean_before(rows, float(rows[bad[0]]["t"]))
    for i in bad:
        assert pulses(rows[i], NAMES) == NEUTRAL
    after = rows[bad[-1] + 1:bad[-1] + 101]                     # those ticks only: 1 s clean after
    assert len(after) == 100 and all(clean(r) for r in after), [r["reasons"] for r in after]
    assert pulses(after[0], NAMES) != NEUTRAL


def test_overrides_from_a_wrong_system_are_ignored_and_reported(tmp_path_factory, tmp_path):
    gen = fly_folder(tmp_path_factory.mktemp("fly250"), "bh_fly250",
                     "gcs_system_id = 250\noverrun_periods = 5.0\n")
    flight = Flight(tmp_path, gen)
    try:
        flight.start_vehicle(duration=30)
        flight.start_bridge(duration=4)
        assert flight.wait_bridge() == 1                         # warnings: exit status 1
        out = flight.output("bridge")
        assert "SYSID_MYGCS is 255 but the bridge sends as system 250" in out
        assert "the vehicle did not apply the overrides" in out
        rows = read_csv(flight.bridge_csv)
        assert any(pulses(r, NAMES) != NEUTRAL for r in rows)   # the bridge asked for thrust
        v = read_csv(flight.vehicle_log)
        assert int(v[-1]["overrides_rejected"]) > 100
        assert all(int(r[f"servo{c}"]) == 1500 for r in v for c in range(1, 9))
    finally:
        flight.close()
