"""The bridge's parts (codegen/fly/bridge.py, link.py): the ticker that does not drift, the
set-points of SET_POSITION_TARGET_LOCAL_NED, and the clean-up when the loop raises."""

from __future__ import annotations

import csv
import os
import signal
import time

import numpy as np
import pytest
from pymavlink.dialects.v20 import ardupilotmega as mavlink

from codegen.facts import DOF_NAMES
from codegen.fly.bridge import Bridge, FlyOptions, setpoint_of
from codegen.fly import link
from codegen.fly.link import Ticker
from fly_check import read_functions
from fly_rig import Flight, fly_folder


class FakeClock:
    def __init__(self):
        self.t = 100.0

    def __call__(self):
        return self.t

    def sleep(self, dt):
        self.t += dt


def test_ticker_does_not_drift_and_skips_rather_than_bursts():
    clock = FakeClock()
    ticker = Ticker(0.01, clock=clock, sleep=clock.sleep)
    starts = []
    for k in range(1000):
        j, start, late = ticker.wait()
        starts.append((j, start - 100.0, late))
        clock.t += 0.004 if k != 500 else 0.025          # tick 500 overruns by 2.5 periods
    ks = [j for j, _, _ in starts]
    assert ks[:501] == list(range(501)) and ks[501] == 502   # 501 skipped, no burst
    assert all(abs(s - late - j * 0.01) < 1e-9 for j, s, late in starts)   # due on the grid
    assert max(late for _, _, late in starts) < 0.01


def _target(x, y, z, yaw, mask=0, frame=mavlink.MAV_FRAME_LOCAL_NED):
    return mavlink.MAVLink_set_position_target_local_ned_message(
        0, 255, 0, frame, mask, x, y, z, 0, 0, 0, 0, 0, 0, yaw, 0)


def test_set_position_target_local_ned_gives_the_setpoint():
    assert np.allclose(setpoint_of(_target(1, 2, 3, 0.5), False), [1, 2, 3, 0, 0, 0.5])
    q = setpoint_of(_target(1, 2, 3, np.pi / 2), True)
    assert np.allclose(q, [1, 2, 3, np.cos(np.pi / 4), 0, 0, np.sin(np.pi / 4)])
    ignore_yaw = mavlink.POSITION_TARGET_TYPEMASK_YAW_IGNORE
    assert setpoint_of(_target(1, 2, 3, 0.5, ignore_yaw), False)[5] == 0.0
    assert setpoint_of(_target(1, 2, 3, 0, mavlink.POSITION_TARGET_TYPEMASK_X_IGNORE), False) is None
    assert setpoint_of(_target(1, 2, 3, 0, frame=mavlink.MAV_FRAME_BODY_NED), False) is None


@pytest.fixture(scope="module")
def gen(tmp_path_factory):
    return fly_folder(tmp_path_factory.mktemp("fly_bridge"), fly="overrun_periods = 5.0\n")


def test_a_received_target_replaces_the_scenario(gen, tmp_path):
    bridge = Bridge(gen, FlyOptions(csv=None))
    before = bridge.setpoint(0)
    bridge._message(_target(4.0, -1.0, 2.5, 1.0), 0.0)
    assert not np.allclose(before, bridge.setpoint(0))
    assert np.allclose(bridge.setpoint(1234), [4.0, -1.0, 2.5, 0, 0, 1.0])


def test_an_exception_in_the_loop_still_restores_the_functions(gen, tmp_path):
    flight = Flight(tmp_path, gen)
    try:
        port = flight.start_vehicle(duration=40)
        bridge = Bridge(gen, FlyOptions(connection=f"udpout:127.0.0.1:{port}", duration=30,
                                        arm=True, csv=tmp_path / "b.csv"))
        calls = {"n": 0}
        step = bridge.lp.step

        def failing_step(*a, **kw):
            calls["n"] += 1
            if calls["n"] == 100:
                raise RuntimeError("planted failure in step()")
            return step(*a, **kw)
        bridge.lp.step = failing_step
        with pytest.raises(RuntimeError, match="planted failure"):
            bridge.run()
        assert calls["n"] == 100
        assert bridge.restored == {f"SERVO{c}_FUNCTION": 32.0 + c for c in range(1, 9)}
        assert read_functions(port) == [32.0 + c for c in range(1, 9)]
    finally:
        flight.close()


def test_a_link_without_a_vehicle_says_so(gen, monkeypatch, capsys):
    """A connection string nobody answers: one line naming the missing heartbeat, exit 1 (the
    stop after it sends nothing: the first version sent the neutral overrides in MAVLink 1 and
    reported pymavlink's TypeError as an internal error instead)."""
    from codegen.cli.main import main
    wait = link.wait_vehicle
    monkeypatch.setattr(link, "wait_vehicle", lambda conn: wait(conn, timeout=0.5))
    assert main(["fly", str(gen), "--connection", "udpout:127.0.0.1:9", "--duration", "1"]) == 1
    err = capsys.readouterr().err
    assert "no ArduPilot heartbeat on the link" in err and "internal error" not in err, err


def test_a_failed_mask_that_loses_a_dof_is_refused(gen, monkeypatch, capsys):
    """`uvac fly --failed T5,T6` of the heavy ROV loses DOFs (the oracle's rank test says which),
    which the loop cannot fly: exit 2 naming them before any link is opened; with
    --allow-lost-dofs it goes on to the link (here nobody answers: exit 1). A single thruster
    loses none and is not refused."""
    from codegen.cli.main import main
    from codegen.facts import RANK_TOLERANCE
    from codegen.oracle.allocation import lost_dofs
    spec = Bridge(gen, FlyOptions(csv=None)).spec
    mask = lost_dofs(spec.B_alloc, list(spec.controlled_dofs), 0b110000, RANK_TOLERANCE)
    names = ", ".join(DOF_NAMES[k] for k in range(6) if mask >> k & 1)
    wait = link.wait_vehicle
    monkeypatch.setattr(link, "wait_vehicle", lambda conn: wait(conn, timeout=0.5))
    fly = ["fly", str(gen), "--connection", "udpout:127.0.0.1:9", "--duration", "1"]
    assert main(fly + ["--failed", "T5,T6"]) == 2
    err = capsys.readouterr().err
    assert f"--failed: T5,T6 lose {names}, which the loop cannot fly" in err and "uvac fly: bh_fly" not in err, err
    assert main(fly + ["--failed", "T5,T6", "--allow-lost-dofs"]) == 1
    assert main(fly + ["--failed", "T5"]) == 1
    assert "no ArduPilot heartbeat" in capsys.readouterr().err


def test_a_second_sigint_during_the_restore_is_ignored(gen, tmp_path, monkeypatch):
    """Ctrl-C, then an impatient second Ctrl-C while the functions are being put back: the
    restore runs to its end (with the signals still armed it stops half-way: seen failing)."""
    flight = Flight(tmp_path, gen)
    try:
        port = flight.start_vehicle(duration=40)
        bridge = Bridge(gen, FlyOptions(connection=f"udpout:127.0.0.1:{port}", duration=30,
                                        arm=True))
        tick, set_param, counts = bridge.tick, link.set_param, {"ticks": 0, "sets": 0}

        def interrupted_tick(*a):
            counts["ticks"] += 1
            if counts["ticks"] == 50:
                os.kill(os.getpid(), signal.SIGINT)
            return tick(*a)

        def impatient_set_param(*a, **kw):
            counts["sets"] += 1
            if counts["sets"] == 8 + 3:          # the third restore (after the 8 of the start)
                os.kill(os.getpid(), signal.SIGINT)
            return set_param(*a, **kw)
        bridge.tick = interrupted_tick
        monkeypatch.setattr(link, "set_param", impatient_set_param)
        summary = bridge.run()
        assert summary["stopped_by"] == "SIGINT"
        assert bridge.restored == {f"SERVO{c}_FUNCTION": 32.0 + c for c in range(1, 9)}
        assert read_functions(port) == [32.0 + c for c in range(1, 9)]
    finally:
        flight.close()


@pytest.mark.parametrize("swallow", ["except-exception", "bare-except"])
def test_a_signal_inside_a_librarys_except_still_stops(gen, tmp_path, swallow):
    """SIGTERM landing inside a library call that catches broadly (pymavlink's receive path has
    ``except Exception``): the bridge still stops, restores and says why (seen: a bridge that
    flew on for 30 s after SIGTERM in a test-slow run)."""
    flight = Flight(tmp_path, gen)
    try:
        port = flight.start_vehicle(duration=40)
        bridge = Bridge(gen, FlyOptions(connection=f"udpout:127.0.0.1:{port}", duration=30,
                                        arm=True))
        tick, counts = bridge.tick, {"ticks": 0}
        # a bare except: catches what except BaseException: does
        caught = Exception if swallow == "except-exception" else BaseException

        def tick_in_a_library(*a):
            counts["ticks"] += 1
            if counts["ticks"] == 50:
                try:
                    os.kill(os.getpid(), signal.SIGTERM)
                    time.sleep(0.001)
                except caught:             # the library's broad or bare catch
                    pass
            return tick(*a)
        bridge.tick = tick_in_a_library
        start = time.monotonic()
        summary = bridge.run()
        assert summary["stopped_by"] == "SIGTERM"
        assert counts["ticks"] <= 51                  # stopped at the next tick at the latest
        assert time.monotonic() - start < 20
        assert bridge.restored == {f"SERVO{c}_FUNCTION": 32.0 + c for c in range(1, 9)}
    finally:
        flight.close()


def test_real_time_is_asked_by_the_cli_and_a_refusal_is_said(monkeypatch):
    """`uvac fly` and `uvac sim-vehicle` ask for SCHED_FIFO 10 unless told otherwise; where the
    system refuses, link.realtime says why (the bridge files it as a note, or as a warning when
    the operator asked); 0 never asks."""
    import os
    from codegen.cli.fly_cmds import _priority
    from codegen.cli.main import parser as build_parser
    from codegen.fly import link

    parser = build_parser()
    for cmd in ("fly", "sim-vehicle"):
        assert _priority(parser.parse_args([cmd, "bluerov2_heavy"])) == link.REALTIME_PRIORITY == 10
        assert _priority(parser.parse_args([cmd, "bluerov2_heavy", "--realtime", "0"])) == 0
    asked = []

    def refuse(pid, policy, param):
        asked.append((pid, policy, param.sched_priority))
        raise PermissionError(1, "Operation not permitted")
    monkeypatch.setattr(os, "sched_setscheduler", refuse)
    said = link.realtime(10)
    assert asked == [(0, os.SCHED_FIFO, 10)]
    assert "refused SCHED_FIFO priority 10" in said and "Operation not permitted" in said
    assert link.realtime(0) is None and len(asked) == 1


def test_thrusters_the_operator_reports_failed_reach_the_loop(gen, monkeypatch, tmp_path):
    """`uvac fly --failed T3`: the mask of the names (or indices) goes into measurement.failed at
    every tick; the loop commands that thruster to zero thrust (neutral PWM), flags the failure
    and slows its reference (the governor); the bridge says so at the start. Without the option
    the mask is 0."""
    from codegen.cli.common import thruster_mask
    from codegen.errors import UsageError
    from codegen.facts import FLAG_THRUSTER_FAILED
    from codegen.fly.supervisor import Decision, Gate

    names = [f"T{i}" for i in range(1, 9)]
    assert thruster_mask("T3", names, "--failed") == 1 << 2
    assert thruster_mask("T3, 4", names, "--failed") == (1 << 2) | (1 << 4)
    with pytest.raises(UsageError, match="--failed: 'T9' is not a thruster"):
        thruster_mask("T9", names, "--failed")

    from codegen.facts import RANK_TOLERANCE
    from codegen.oracle.allocation import lost_dofs
    spec = Bridge(gen, FlyOptions(csv=None)).spec
    for mask in (1 << 2, (1 << 4) | (1 << 5)):          # T3: none lost; T5 and T6: some
        expected = lost_dofs(spec.B_alloc, list(spec.controlled_dofs), mask, RANK_TOLERANCE)
        names = ", ".join(DOF_NAMES[k] for k in range(6) if expected >> k & 1)
        note = [n for n in Bridge(gen, FlyOptions(csv=None, failed=mask)).notes if "failed" in n]
        assert (f"DOFs lost: {names}:" if expected else "no DOF lost") in note[0], note
    assert expected, "T5 and T6 together lose a DOF of the heavy ROV"

    outputs = {}
    for failed, degraded in ((0, None), (1 << 2, None), (1 << 2, (0.1, 0.2))):
        bridge = Bridge(gen, FlyOptions(csv=tmp_path / f"{failed}.csv", failed=failed,
                                        degraded=degraded))
        assert any("T3 reported failed" in note for note in bridge.notes) == bool(failed)
        sup = bridge.supervisor
        att = (1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)          # level, heading north, at rest
        monkeypatch.setattr(bridge, "receive", lambda now: None)
        monkeypatch.setattr(sup, "begin", lambda now, late, b=bridge: Gate(0, b.state is None))
        monkeypatch.setattr(sup, "latest", lambda kind: att if kind == "attitude" else (0.0,) * 6)
        monkeypatch.setattr(sup, "end", lambda gate, flags, n, pulses: Decision([1500] * 8, 0, False))
        monkeypatch.setattr(link, "send_override", lambda conn, values: None)
        monkeypatch.setattr(link, "send_heartbeat", lambda conn: None)
        seen = []
        step = bridge.lp.step
        monkeypatch.setattr(bridge.lp, "step", lambda *a: seen.append(a[-1]) or step(*a))
        bridge.external_setpoint = np.array([3.0, 0.0, 1.0, 0.0, 0.0, 0.0])
        for k in range(20):
            bridge.tick(k, float(k) * bridge.period, 0.0)
        assert seen == [failed] * 20
        bridge.log.close()
        rows = list(csv.DictReader(open(tmp_path / f"{failed}.csv")))
        assert [(int(r["failed"]), int(r["lost_dofs"])) for r in rows] == [(failed, 0)] * 20
        outputs[failed, degraded] = (bridge.lp.step(bridge.state, np.zeros(6), np.zeros(6),
                                          bridge.external_setpoint, failed),
                           np.array(bridge.state.x_g[:]))
    healthy, g_healthy = outputs[0, None]
    out, g = outputs[1 << 2, None]
    assert out["n"][2] == 0.0 and out["f"][2] == 0.0 and out["flags"] & FLAG_THRUSTER_FAILED
    assert not healthy["flags"] & FLAG_THRUSTER_FAILED
    assert g_healthy[0] == 3.0                               # the set-point itself
    assert 0 < g[0] <= 21 * 0.25 * bridge.period * (1 + 1e-12)  # governed: 0.25 m/s from x = 0
    slow = outputs[1 << 2, (0.1, 0.2)][1]                     # --degraded 0.1,0.2
    assert 19 * 0.1 * bridge.period <= slow[0] <= 21 * 0.1 * bridge.period * (1 + 1e-12)
