"""The quaternion variant flown where the Euler law cannot go, and where both can: the default
vehicle, 30 % parameter error, adaptation with projection, ideal thrusters, in the simulator's
engines (each loop its generated C; the python engine the oracle's tick around the plant's
mirror). (make test-slow)
"""

from __future__ import annotations

import numpy as np
import pytest

from codegen import oracle, spec as specmod
from codegen.bindings.loop import FAULT_MASK, FAULT_PITCH
from codegen.sim.scenarios import SIM_SCENARIOS
from codegen.sim.simulator import SimConfig, Simulator

DURATION = {"pitch-loop": 75.0, "vertical-hold": 40.0, "mission": 120.0}


def _angle(a, b) -> np.ndarray:
    """Rotation angle between rows of quaternions [rad]."""
    return 2 * np.arccos(np.clip(np.abs(np.sum(a * b, axis=1)), 0.0, 1.0))


@pytest.fixture(scope="module")
def flights(generated_dirs, quaternion_dir):
    cfg = dict(adaptive=True, param_error=0.3, thrust_lag=0.0)
    sims = {"quaternion": Simulator(quaternion_dir),
            "euler": Simulator(generated_dirs[specmod.DEFAULT_VEHICLE])}
    out = {}
    for name, duration in DURATION.items():
        out[name] = {k: s.run(SIM_SCENARIOS[name], SimConfig(duration=duration, **cfg), engine="c")
                     for k, s in sims.items()}
    out["pitch-loop"]["oracle"] = sims["quaternion"].run(
        SIM_SCENARIOS["pitch-loop"], SimConfig(duration=DURATION["pitch-loop"], **cfg),
        engine="python")
    return out


def _summary(r) -> dict:
    """Of a quaternion run (its log has q and q_r); an Euler run's attitudes as quaternions."""
    if "q_0" in r.columns:
        q, q_r = r.stacked("q", 4), r.stacked("qr", 4)
    else:
        q, q_r = (np.array([oracle.euler_to_quat(*x[3:]) for x in r.stacked(k)]) for k in ("eta", "xr"))
    e_pos = np.linalg.norm(r.stacked("e")[:, :3], axis=1)
    flags = r["flags"].astype(int)
    return {"rms_position": float(np.sqrt(np.mean(e_pos ** 2))) if len(e_pos) else np.inf,
            "rms_attitude": float(np.sqrt(np.mean(_angle(q, q_r) ** 2))),
            "max_attitude": float(_angle(q, q_r).max()), "faults": int(np.sum(flags & FAULT_MASK > 0)),
            "finite": bool(np.all(np.isfinite(r.stacked("tau")))),
            "pitch_turned": float(r["nu_4"].sum() * (r.t[1] - r.t[0])),   # integral of q [rad]
            "pitch_at_end": float(oracle.quat_to_euler(q[-1])[1])}


def test_the_c_loop_flies_as_the_oracle(flights):
    """The quaternion C loop and the oracle's tick around the plant's mirror: the same law, the
    same flight through both poles: tick for tick to 1e-7 over 75 s of adaptation (the two
    sum in different orders; 2.5e-9 measured), the RMS errors to 1e-6 of themselves."""
    c, o = flights["pitch-loop"]["quaternion"], flights["pitch-loop"]["oracle"]
    assert len(c.t) == len(o.t)
    worst = max(np.abs(c[k] - o[k]).max() / max(np.abs(o[k]).max(), 1.0)
                for k in ("tau_0", "tau_4", "q_0", "q_2", "e_4", "V"))
    print(f"C loop vs oracle over the pitch loop: max difference {worst:.1e}")
    assert worst <= 1e-7
    sc, so = _summary(c), _summary(o)
    for key in ("rms_position", "rms_attitude"):
        assert abs(sc[key] - so[key]) <= 1e-6 * so[key], key


def test_pitch_loop_tracked_by_the_quaternion_loop_and_faulted_by_the_euler_loop(flights):
    q, e = (_summary(flights["pitch-loop"][k]) for k in ("quaternion", "euler"))
    assert q["finite"] and q["faults"] == 0
    assert abs(q["pitch_turned"] - 2 * np.pi) < 0.01 and q["max_attitude"] < 0.03
    assert q["rms_attitude"] < 0.02 and q["rms_position"] < 0.01
    assert np.any(flights["pitch-loop"]["euler"]["flags"].astype(int) & FAULT_PITCH) and e["finite"]


def test_vertical_hold(flights):
    """Nose straight down: the quaternion loop gets there; the Euler loop never passes -85 deg."""
    q, e = (_summary(flights["vertical-hold"][k]) for k in ("quaternion", "euler"))
    assert q["finite"] and q["faults"] == 0 and q["pitch_at_end"] < np.radians(-88)
    assert abs(q["pitch_turned"] + np.pi / 2) < 0.03 and q["max_attitude"] < 0.03
    assert e["finite"] and flights["vertical-hold"]["euler"]["eta_4"][-1] > np.radians(-85)


def test_level_mission_tracks_like_the_euler_loop(flights):
    """Level flight with yaw turns: the two laws differ only at third order in the attitude
    error (2 eps against Euler angles), so they track alike."""
    q, e = flights["mission"]["quaternion"], flights["mission"]["euler"]
    assert not np.any(e["flags"].astype(int) & FAULT_PITCH) and _summary(q)["finite"]
    rms = {k: r.rms_error()[0] for k, r in (("q", q), ("e", e))}
    assert abs(rms["q"] - rms["e"]) <= 1e-3 * rms["e"], rms
