"""The quaternion law flown at model level (codegen/sim/quaternion_sim.py) where the Euler law
cannot go, and where both can: the default vehicle, 30 % parameter error, adaptation with
projection. The Euler law is its generated C loop on the same plant. (make test-slow)
"""

from __future__ import annotations

import numpy as np
import pytest

from codegen import spec as specmod
from codegen.bindings.loop import FAULT_PITCH
from codegen.sim.quaternion_sim import QUAT_SCENARIOS, QuaternionLoop, run_euler_loop


@pytest.fixture(scope="module")
def loop():
    return QuaternionLoop(specmod.load_spec(specmod.DEFAULT_VEHICLE), theta_error=0.3)


@pytest.fixture(scope="module")
def gen_dir(generated_dirs):
    return generated_dirs[specmod.DEFAULT_VEHICLE]


def test_pitch_loop_tracked_by_the_quaternion_law_and_faulted_by_the_euler_law(loop, gen_dir):
    sc = QUAT_SCENARIOS["pitch-loop"]
    q = loop.run(sc)["summary"]
    e = run_euler_loop(loop, gen_dir, sc)
    print("quaternion:", q, "\nEuler:", e)
    assert q["finite"] and abs(q["pitch_turned"] - 2 * np.pi) < 0.01
    assert q["rms_attitude"] < 0.02 and q["max_attitude"] < 0.03 and q["rms_position"] < 0.01
    assert e["first_pitch_fault_s"] is not None and e["flags"] & FAULT_PITCH and e["finite"]


def test_vertical_hold(loop, gen_dir):
    """Nose straight down: the quaternion law gets there; the Euler law never passes -85 deg."""
    sc = QUAT_SCENARIOS["vertical-hold"]
    q = loop.run(sc)["summary"]
    e = run_euler_loop(loop, gen_dir, sc)
    print("quaternion:", q, "\nEuler:", e)
    assert q["finite"] and abs(q["pitch_turned"] + np.pi / 2) < 0.03
    assert q["max_attitude"] < 0.03 and q["pitch_min_max"][0] < np.radians(-88)
    assert e["finite"] and e["pitch_at_end"] > np.radians(-85)


def test_level_mission_tracks_like_the_euler_law(loop, gen_dir):
    """Level flight with yaw turns: the two laws differ only at third order in the attitude
    error (2 eps against Euler angles), so they track alike."""
    sc = QUAT_SCENARIOS["mission"]
    q = loop.run(sc)["summary"]
    e = run_euler_loop(loop, gen_dir, sc)
    print("quaternion:", q, "\nEuler:", e)
    assert e["first_pitch_fault_s"] is None and q["finite"]
    for key in ("rms_position", "rms_attitude"):
        assert abs(q[key] - e[key]) <= 1e-3 * e[key], key
