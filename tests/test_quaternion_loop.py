"""The embedded loop with attitude = "quaternion" against the oracle's quaternion tick
(codegen/oracle/tick.py, quaternion attitude), tick by tick: every input element faulted, non-unit
quaternions, attitudes through +-90 deg (no pitch fault), the diagnostics schedule."""

from __future__ import annotations

import numpy as np
import pytest

from codegen import oracle
from codegen.bindings.loop import FAULT_INPUT, FAULT_PITCH, FAULT_SETPOINT, FLAG_SAFE_OUTPUT, LoopLibrary
from codegen.oracle import euler_to_quat
from test_loop import _lockstep as lockstep   # the Euler loop's tick-by-tick comparison


@pytest.fixture(scope="module")
def loop(quaternion_dir):
    return LoopLibrary(quaternion_dir, "double"), oracle.folder_setup(quaternion_dir)


def _lockstep(loop, config, ticks):
    return [c for c, _ in lockstep(*loop, config, ticks, "quaternion loop")]


def _through_the_pole(n):
    """A vehicle pitching from -92 deg to +80 deg while the set-point points straight down."""
    x_d = np.r_[1.0, 0.5, 2.0, euler_to_quat(0.0, -np.pi / 2, 0.0)]
    return [(np.r_[0.1 * np.sin(0.05 * k), 0.0, 2.0, euler_to_quat(0.05, -1.6 + 3.0 * k / n, 0.3)],
             np.r_[0.1, 0.0, 0.05, 0.01, 0.02, -0.01], x_d.copy()) for k in range(n)]


def test_through_pitch_90_deg_without_a_pitch_fault(loop):
    out = _lockstep(loop, {"start_at_setpoint": True}, _through_the_pole(120))
    assert not any(o["flags"] & (FAULT_PITCH | FLAG_SAFE_OUTPUT) for o in out)


@pytest.mark.parametrize("value", [np.nan, np.inf, -np.inf], ids=["nan", "+inf", "-inf"])
def test_every_input_element_faults_like_the_oracle(loop, value):
    expect = {0: FAULT_INPUT, 1: FAULT_INPUT, 2: FAULT_SETPOINT}
    for slot, size in ((0, 7), (1, 6), (2, 7)):
        for i in range(size):
            ticks = [list(t) for t in _through_the_pole(10)]
            for k in (4, 5):
                bad = ticks[k][slot].copy()
                bad[i] = value
                ticks[k][slot] = bad
            out = _lockstep(loop, {"start_at_setpoint": True}, ticks)
            assert out[4]["flags"] & 0xFF == expect[slot] and out[4]["flags"] & FLAG_SAFE_OUTPUT


def test_a_non_unit_quaternion_is_an_input_fault_and_a_nearly_unit_one_is_normalised(loop):
    """||q|^2 - 1| beyond the manifest's tolerance (1e-3): a fault; within it, the loop runs on
    q / |q| (the oracle normalises on its own)."""
    ticks = [list(t) for t in _through_the_pole(12)]
    ticks[3][0] = np.r_[ticks[3][0][:3], 1.01 * ticks[3][0][3:]]      # |q|^2 = 1.0201
    ticks[5][2] = np.r_[ticks[5][2][:3], 0.99 * ticks[5][2][3:]]      # a set-point one
    ticks[7][0] = np.r_[ticks[7][0][:3], 1.0002 * ticks[7][0][3:]]    # within the tolerance
    out = _lockstep(loop, {"start_at_setpoint": True}, ticks)
    assert out[3]["flags"] & 0xFF == FAULT_INPUT and out[5]["flags"] & 0xFF == FAULT_SETPOINT
    assert not out[7]["flags"] & 0xFF


def test_diagnostics_every_third_tick(loop):
    out = _lockstep(loop, {"start_at_setpoint": True, "diagnostics_every": 3}, _through_the_pole(9))
    assert [o["V"] > 0 for o in out] == [False, False, True] * 3
