"""Fuzzing the generated functions and step() against the oracle (hypothesis).

`make test` runs a small sample; `make fuzz` runs UVAC_FUZZ_CASES (100,000) per property.
Inputs: extreme magnitudes, denormals, signed zeros, angles far outside (-pi, pi].
Properties: wherever the oracle's result is finite and well-scaled, the C agrees with it; the
loop never emits a non-finite or out-of-limit command and raises the oracle's fault flags.
"""

from __future__ import annotations

import os

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from codegen import oracle
from codegen import oracle as tick
from codegen.oracle import folder_setup
from codegen.spec import DEFAULT_VEHICLE

CASES = int(os.environ.get("UVAC_FUZZ_CASES", "200"))
SETTINGS = settings(max_examples=CASES, deadline=None, database=None,
                    suppress_health_check=list(HealthCheck))

special = st.sampled_from([0.0, -0.0, 5e-324, -5e-324, 2.2250738585072014e-308, 1e-300, 1e300, -1e300])
moderate = st.floats(-50.0, 50.0, allow_nan=False)
angles = st.floats(-1e4, 1e4, allow_nan=False)
value = st.one_of(moderate, moderate, moderate, special, st.floats(-1e8, 1e8))
vec6 = st.lists(value, min_size=6, max_size=6).map(np.array)
pose = st.tuples(st.lists(value, min_size=3, max_size=3), st.lists(st.one_of(angles, special), min_size=3, max_size=3)) \
    .map(lambda t: np.array(t[0] + t[1]))


@pytest.fixture(scope="module")
def lib(libraries):
    return libraries(DEFAULT_VEHICLE)


def _agree(got, want, what):
    got, want = np.asarray(got, float), np.asarray(want, float)
    if not np.all(np.isfinite(want)) or np.abs(want).max(initial=0) > 1e100:
        return  # overflow in any arithmetic: nothing to compare
    scale = max(np.abs(want).max(initial=0.0), 1e-300)
    err = np.abs(got - want).max(initial=0.0)
    assert err <= 1e-9 * scale + 1e-300, f"{what}: |c - o| = {err:.3g} at scale {scale:.3g}"


@SETTINGS
@given(eta=pose, nu=vec6, nu_dot=vec6, tau=vec6)
def test_model_functions_against_oracle(lib, eta, nu, nu_dot, tau):
    names = [p["name"] for p in lib.manifest["theta"]]
    theta = lib.theta_nominal
    if abs(np.cos(eta[4])) < 1e-6 or not np.all(np.isfinite(eta)):
        return  # at the Euler singularity J is undefined
    inputs = {"eta": eta, "nu": nu, "nu_dot": nu_dot, "tau": tau, "nu_c": np.zeros(6), "theta": theta}
    for fn, (ins, outs) in oracle.FUNCTIONS.items():
        args = {k: inputs[k] for k in ins}
        with np.errstate(all="ignore"):
            want = oracle.evaluate(fn, args, names)
        got = lib.call(fn, **args)
        for o in outs:
            _agree(got[o], want[o], f"{fn}.{o}")


@pytest.fixture(scope="module")
def loop(generated_dirs):
    from codegen.bindings.loop import LoopLibrary
    return LoopLibrary(generated_dirs[DEFAULT_VEHICLE], "double")


@SETTINGS
@given(eta=pose, nu=vec6, x_d=pose, nan_at=st.one_of(st.none(), st.integers(0, 17)))
def test_step_never_emits_bad_commands(loop, eta, nu, x_d, nan_at):
    if nan_at is not None:
        (eta if nan_at < 6 else nu if nan_at < 12 else x_d)[nan_at % 6] = np.nan
    man = loop.manifest
    lo = np.array([t["model"]["n_min"] for t in man["allocation"]["thrusters"]])
    hi = np.array([t["model"]["n_max"] for t in man["allocation"]["thrusters"]])
    state = loop.new_state(loop.config(start_at_setpoint=0))
    ref = tick.OracleLoop(folder_setup(loop.gen_dir), {"start_at_setpoint": False})
    for _ in range(2):  # the start tick and a regular tick
        out = loop.step(state, eta, nu, x_d)
        with np.errstate(all="ignore"):
            want = ref.step(eta, nu, x_d)
        assert np.all(np.isfinite(out["n"])) and np.all(out["n"] >= lo) and np.all(out["n"] <= hi)
        assert np.all(np.isfinite(out["f"]))
        assert out["flags"] & 0xEF == want["flags"] & 0xEF  # input faults agree exactly
        # beyond ~1e6 rad an angle's wrap to (-pi, pi] has no correct digits in any arithmetic
        wrap_ok = np.all(np.abs(np.r_[eta[3:], x_d[3:]]) < 1e6)
        if not out["flags"] & 0xFF and wrap_ok:
            _agree(out["tau"], want["tau"], "tau")
