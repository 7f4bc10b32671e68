"""The quaternion variant flown where the Euler law cannot go, and where both can: the default
vehicle, 30 % parameter error, adaptation with projection, on a rigid-body plant with
quaternion kinematics (codegen/sim/quaternion_sim.py). Each loop is its generated C; the
CasADi law at model level must fly the same. (make test-slow)
"""

from __future__ import annotations

import numpy as np
import pytest

from codegen import spec as specmod
from codegen.bindings.loop import FAULT_PITCH
from codegen.sim.quaternion_sim import QUAT_SCENARIOS, QuaternionLoop, run_c_loop


@pytest.fixture(scope="module")
def loop():
    return QuaternionLoop(specmod.load_spec(specmod.DEFAULT_VEHICLE), theta_error=0.3)


@pytest.fixture(scope="module")
def flights(loop, generated_dirs, quaternion_dir):
    euler_dir = generated_dirs[specmod.DEFAULT_VEHICLE]
    out = {}
    for name, sc in QUAT_SCENARIOS.items():
        out[name] = {"model": loop.run(sc)["summary"], "quaternion": run_c_loop(loop, quaternion_dir, sc),
                     "euler": run_c_loop(loop, euler_dir, sc)}
        print(name, out[name])
    return out


def test_the_c_loop_flies_as_the_model(flights):
    """The quaternion C loop and the CasADi law at model level: the same law, the same flight."""
    for name, f in flights.items():
        for key in ("rms_position", "rms_attitude"):
            assert abs(f["quaternion"][key] - f["model"][key]) <= 1e-6 * f["model"][key], (name, key)


def test_pitch_loop_tracked_by_the_quaternion_loop_and_faulted_by_the_euler_loop(flights):
    q, m, e = (flights["pitch-loop"][k] for k in ("quaternion", "model", "euler"))
    assert q["finite"] and q["first_pitch_fault_s"] is None and not q["flags"] & 0xFF
    assert abs(m["pitch_turned"] - 2 * np.pi) < 0.01 and m["max_attitude"] < 0.03
    assert q["rms_attitude"] < 0.02 and q["rms_position"] < 0.01
    assert e["first_pitch_fault_s"] is not None and e["flags"] & FAULT_PITCH and e["finite"]


def test_vertical_hold(flights):
    """Nose straight down: the quaternion loop gets there; the Euler loop never passes -85 deg."""
    q, m, e = (flights["vertical-hold"][k] for k in ("quaternion", "model", "euler"))
    assert q["finite"] and not q["flags"] & 0xFF and q["pitch_at_end"] < np.radians(-88)
    assert abs(m["pitch_turned"] + np.pi / 2) < 0.03 and m["max_attitude"] < 0.03
    assert e["finite"] and e["pitch_at_end"] > np.radians(-85)


def test_level_mission_tracks_like_the_euler_loop(flights):
    """Level flight with yaw turns: the two laws differ only at third order in the attitude
    error (2 eps against Euler angles), so they track alike."""
    q, e = flights["mission"]["quaternion"], flights["mission"]["euler"]
    assert e["first_pitch_fault_s"] is None and q["finite"]
    for key in ("rms_position", "rms_attitude"):
        assert abs(q[key] - e[key]) <= 1e-3 * e[key], key
