"""The Eigen harness's quaternion tick (c_runtime/eigen/uvac_tick_quaternion.hpp) against the
oracle's tick (codegen/oracle/tick.py, quaternion attitude), tick for tick, over the scripted
ticks of codegen/verify/scripts.py: pitch through -90 and +90 deg, set-point and measurement
quaternions given with either sign, NaN / Inf / non-unit quaternions and a range fault.

The harness is compiled once per session for the quaternion folder, double and float only
(the fixed-point half would double the compile time; `uvac verify --eigen` covers Q64)."""

from __future__ import annotations

import numpy as np
import pytest

from codegen import oracle
from codegen.bindings import eigen
from codegen.facts import (FAULT_INPUT, FAULT_PITCH, FAULT_RANGE, FAULT_SETPOINT,
                           FLAG_SAFE_OUTPUT, FLAG_SATURATED)
from codegen.oracle import Rquat as rotation
from codegen.verify.eigen import BOUNDS, N_BOUND, compare_ticks, pole_configs
from codegen.verify.scripts import scripted_ticks

_OK, _WHY = eigen.available()
if not _OK:
    pytest.skip(f"Eigen harness not buildable here: {_WHY}", allow_module_level=True)


@pytest.fixture(scope="module")
def harness(quaternion_dir):
    eigen.build(quaternion_dir, scalars=("double", "float"))
    return quaternion_dir


@pytest.fixture(scope="module")
def script(quaternion_dir):
    """The script, its configs and the oracle's run of each (computed once)."""
    setup = oracle.folder_setup(quaternion_dir)
    meas, sps = scripted_ticks()
    cfgs = pole_configs(setup)
    return meas, sps, cfgs, {k: oracle.replay(setup, meas, sps, c) for k, c in cfgs.items()}


EXPECTED_FAULTS = {100: FAULT_INPUT, 101: FAULT_INPUT, 120: FAULT_SETPOINT, 140: FAULT_INPUT,
                   160: FAULT_SETPOINT, 350: FAULT_RANGE, 400: FAULT_INPUT | FAULT_SETPOINT,
                   401: FAULT_INPUT, 450: FAULT_INPUT}


@pytest.mark.parametrize("label", ["adaptive-hold", "every-3rd"])
def test_double_equals_the_oracle_tick_for_tick(harness, script, label):
    meas, sps, cfgs, refs = script
    ref = refs[label]
    d = compare_ticks(harness, "double", cfgs[label], meas, sps, ref)
    print(f"Eigen<double> vs oracle ({label}, {d['ticks']} ticks): tau {d['tau']:.1e}, f "
          f"{d['f']:.1e}, |n| {d['n']:.1e}, V {d['V']:.1e}, L {d['L']:.1e}, x_r {d['x_r']:.1e}")
    assert d["flag_mismatches"] == []
    assert d["tau"] <= BOUNDS["double"] and d["f"] <= BOUNDS["double"] and d["n"] <= N_BOUND
    assert d["V"] <= BOUNDS["double"] and d["L"] <= BOUNDS["double"]
    assert d["x_r"] <= 1e-12
    # the script did what it says: faults where planted, none elsewhere, no pitch fault
    flags = d["flags"]
    faulted = {k: int(f) & 0xFF for k, f in enumerate(flags) if f & FLAG_SAFE_OUTPUT}
    assert faulted == EXPECTED_FAULTS
    assert not np.any(flags & FAULT_PITCH)
    # the nose (body x) points straight down and straight up, within 0.3 deg, and beyond
    nose_down = np.array([rotation(m[3:7])[2, 0] for m in meas if np.all(np.isfinite(m))])
    assert nose_down.max() > np.cos(np.radians(0.3)) and nose_down.min() < -np.cos(np.radians(0.3))
    assert abs(nose_down[0]) < 0.99 and abs(nose_down[-1]) < 0.99
    assert np.any(flags & FLAG_SATURATED) and np.ptp(ref["V"]) > 0


@pytest.mark.parametrize("label", ["adaptive-hold", "every-3rd"])
def test_float_within_the_euler_harness_bound(harness, script, label):
    meas, sps, cfgs, refs = script
    d = compare_ticks(harness, "float", cfgs[label], meas, sps, refs[label])
    print(f"Eigen<float> vs oracle ({label}, {d['ticks']} ticks): tau {d['tau']:.1e}, f "
          f"{d['f']:.1e}, |n| {d['n']:.1e}, V {d['V']:.1e}, L {d['L']:.1e}, flags differ at "
          f"{len(d['flag_mismatches'])} ticks")
    assert d["tau"] <= BOUNDS["float"] and d["f"] <= BOUNDS["float"]
    assert d["tau"] > 1e-9  # it is a float computation
    # the flags may differ only on FLAG_SATURATED, where a thrust sits at its limit
    k = np.asarray(d["flag_mismatches"], dtype=int)
    assert np.all((d["flags"][k] ^ d["ref_flags"][k]) == FLAG_SATURATED)
    assert np.all(np.minimum(d["scale"][k], d["ref_scale"][k]) >= 0.99)


def test_either_sign_of_a_quaternion_is_the_same_tick(harness):
    """q and -q are one attitude: the measured one through the law, the set-point's through the
    reference's rotation vector (taken the short way), give identical runs. (The reference starts
    at the measured pose: started at the set-point it would carry the set-point's sign along.)"""
    meas, sps = scripted_ticks(120, faults=False)
    cfg = {"start_at_setpoint": False}
    base = eigen.replay(harness, "double", meas, sps, cfg)
    for slot, cols in (("measured", meas), ("set-point", sps)):
        flipped = cols.copy()
        flipped[:, 3:7] *= -1
        m, s = (flipped, sps) if slot == "measured" else (meas, flipped)
        other = eigen.replay(harness, "double", m, s, cfg)
        for key in ("tau", "n", "V", "L"):
            scale = np.maximum(np.abs(base[key]), 1.0)
            assert np.all(np.abs(other[key] - base[key]) <= 1e-12 * scale), (slot, key)
        assert np.array_equal(other["flags"], base["flags"]), slot


def test_the_interface_has_seven_number_poses(harness):
    t = eigen.EigenTick(harness, "double", {"start_at_setpoint": True})
    assert t.pose == 7
    meas, sps = scripted_ticks(5, faults=False)
    out = t.step(meas[0, :7], meas[0, 7:], sps[0])
    assert out["flags"] & 0xFF == 0
    x_r = t.state()["x_r"]
    assert x_r.shape == (7,) and abs(np.linalg.norm(x_r[3:]) - 1.0) <= 1e-15
    with pytest.raises(ValueError):
        t.step(meas[0, :6], meas[0, 7:], sps[0])
    with pytest.raises(ValueError, match=r"\(N, 13\)"):
        t.run(meas[:, :12], sps)
