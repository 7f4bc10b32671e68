"""The main mission flown through MAVLink (issue 32's first acceptance item): `uvac fly` and
`uvac sim-vehicle` as two processes over UDP on localhost, state at 50 Hz, against the SIL
mission with the same state delay: RMS ||e|| within 1.5x, and no supervisor trip on the clean
link. `make test` flies 30 s of it; the full 120 s is slow (tests/conftest.py SLOW; `make
fly-mission` prints its figures).

The folder has the shipped [fly] thresholds (5 periods of state age, 1 of lateness). The two
processes share a 2-core machine with the rest of the suite and run as the CLI starts them,
under SCHED_FIFO: under the default policy the same thresholds tripped on 53 of 12,000 ticks
of a run beside another session's tests (45 overruns, 9 stale ticks: the processes starved of
CPU, not the link)."""

from __future__ import annotations

import math
import os

import numpy as np
import pytest

from codegen.sim.mission import MISSION
from codegen.sim.simulator import SCENARIOS, SimConfig, Simulator
from fly_rig import Flight, fly_folder, read_csv

T = 0.01


@pytest.fixture(scope="module")
def gen(tmp_path_factory):
    return fly_folder(tmp_path_factory.mktemp("fly_mission"))


def fly_mission(tmp_path, gen, duration: float) -> dict:
    flight = Flight(tmp_path, gen)
    current = ",".join(f"{v:g}" for v in MISSION["current"])
    try:
        flight.start_vehicle("--current", current, duration=duration + 60)
        flight.start_bridge("--param-error", MISSION["param_error"], duration=duration)
        policies = flight.policies()
        assert flight.wait_bridge(duration + 120) == 0, flight.output("bridge")
    finally:
        flight.close()
    summary = flight.summary()
    rows = [r for r in read_csv(flight.bridge_csv) if int(r["reasons"]) == 0]
    age = float(np.mean([float(r["state_age_ms"]) for r in rows])) / 1e3
    delay = math.ceil(age / T)
    sim = Simulator(gen)
    sil = sim.run(SCENARIOS["mission"], SimConfig(duration=duration, adaptive=True,
                                                  param_error=MISSION["param_error"],
                                                  current=np.array(MISSION["current"]),
                                                  delay=delay))
    return {"mavlink_rms": summary["rms"], "sil_rms": sil.rms_error()[0], "delay_ticks": delay,
            "mean_state_age_ms": age * 1e3, "trips": summary["trips"],
            "late_p99_ms": summary["late_p99_ms"], "reasons": summary["reasons"],
            "clean_ticks": len(rows), "policies": policies,
            "refused": {name: "refused SCHED_FIFO" in flight.output(name)
                        for name in ("vehicle", "bridge")}}


@pytest.mark.parametrize("duration", [30.0, 120.0], ids=["30s", "120s"])
def test_mission_through_mavlink_tracks_like_the_sil(tmp_path, gen, duration):
    fig = fly_mission(tmp_path, gen, duration)
    print(f"\nmission {duration:g} s through MAVLink: {fig}")
    for name, policy in fig["policies"].items():     # as the CLI starts them: real time, or a note
        assert policy == os.SCHED_FIFO or fig["refused"][name], (name, policy)
    assert fig["trips"] == 0, fig["reasons"]
    assert fig["clean_ticks"] >= 0.99 * duration / T
    assert fig["mavlink_rms"] <= 1.5 * fig["sil_rms"], fig


def test_a_quaternion_folder_flies_through_mavlink(tmp_path_factory, tmp_path):
    """The bridge hands a quaternion folder the quaternion of ATTITUDE_QUATERNION (the Euler
    folders above get ZYX angles): 10 s of the mission, unit quaternions in the log, no trip,
    RMS ||e|| below 0.05 (the Euler folder's 30 s: 0.034)."""
    gen = fly_folder(tmp_path_factory.mktemp("fly_quat"), "bh_fly_q", quaternion=True)
    flight = Flight(tmp_path, gen)
    try:
        flight.start_vehicle(duration=60)
        flight.start_bridge(duration=10)
        assert flight.wait_bridge(120) == 0, flight.output("bridge")
    finally:
        flight.close()
    rows = read_csv(flight.bridge_csv)
    assert "eta_6" in rows[0] and "x_r_6" in rows[0]             # poses of 7: [p; q]
    clean = [r for r in rows if int(r["reasons"]) == 0]
    q = np.array([[float(r[f"eta_{i}"]) for i in range(3, 7)] for r in clean])
    assert np.allclose(np.linalg.norm(q, axis=1), 1.0, atol=1e-6)
    summary = flight.summary()
    assert summary["trips"] == 0, summary["reasons"]
    assert summary["rms"] < 0.05, summary["rms"]
