"""Every valid spec flies: vehicles drawn over the space the schema accepts (tests/spec_space.py)
and the explicit cases a new user met, each through the whole pipeline (generate, build double
and float with the strict flags, `uvac verify`, the folder's `make check`, a closed-loop run).

A spec that `uvac check` accepts and the pipeline cannot build is a bug of the generator or of
`check`. CI flies UVAC_SPEC_SPACE_CASES = 25 drawn specs (`make test` the even-numbered,
`make test-slow` the odd), `make fuzz` 500; a failure
names the spec file it kept (rerun it with `uvac verify FILE`)."""

from __future__ import annotations

import math
import os

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from spec_space import _curve, _thrust, accepted, auv5, drawn_specs, fly_all, ring

CASES = int(os.environ.get("UVAC_SPEC_SPACE_CASES", "25"))

# the curves the user tried: even powers, a linear and a pure cubic (F' = 0 at n = 0), and the
# kinds of the schema; each gives at least 80 N forward and 50 N reverse
CURVES = {
    "powers 3 2 1": {"kind": "polynomial", "powers": [3, 2, 1], "coefficients": [55.0, 15.0, 10.0]},
    "powers 2 1": {"kind": "polynomial", "powers": [2, 1], "coefficients": [15.0, 65.0]},
    "powers 5 3 2 1": {"kind": "polynomial", "powers": [5, 3, 2, 1],
                       "coefficients": [20.0, 35.0, 15.0, 10.0]},
    "linear": {"kind": "polynomial", "powers": [1], "coefficients": [80.0]},
    "pure cubic": {"kind": "polynomial", "powers": [3], "coefficients": [80.0]},
    "quadratic": {"kind": "quadratic", "K": 80.0},
}
# the 12-thruster vehicle's curve whose inversion missed its bound by 40x
QUINTIC = {"kind": "polynomial", "powers": [1, 3, 5], "coefficients": [10.0, 200.0, -80.0]}


def explicit_cases() -> list[dict]:
    """The five-thruster AUV (asymmetric limits, 80 N / 50 N) with each curve; 3 and 12
    thrusters with the quintic."""
    cases = [auv5(curve, "auv5_" + name.replace(" ", "_")) for name, curve in CURVES.items()]
    return cases + [ring(count, QUINTIC, f"ring{count}") for count in (3, 12)]


def test_the_explicit_cases_fly(tmp_path):
    cases = explicit_cases()
    assert {3, 12} <= {len(d["thrusters"]) for d in cases}
    refused = [d["vehicle"]["name"] for d in cases if accepted(d) is None]
    assert not refused, f"uvac check refuses {refused}"
    failures = fly_all(cases, tmp_path)
    assert not failures, "\n\n".join(failures)


@pytest.mark.parametrize("half", ["even", "odd"])
def test_drawn_specs_fly(tmp_path, half):
    """CASES drawn specs `check` accepts, every one through the pipeline (two at a time): the
    even-numbered draws in `make test`, the odd-numbered in `make test-slow` (tests/conftest.py
    SLOW; about a minute each of the 2-core machine)."""
    drawn = drawn_specs(CASES)
    assert len(drawn) == CASES
    specs = drawn[0 if half == "even" else 1::2]
    counts = [len(d["thrusters"]) for d in specs]
    # the slice reaches what an unusual spec exercises
    assert max(counts) > 8 and min(counts) <= 4, counts
    failures = fly_all(specs, tmp_path)
    assert not failures, "\n\n".join(failures)


@settings(max_examples=200, deadline=None, derandomize=True)
@given(st.data())
def test_the_inversion_meets_its_stated_bound_for_drawn_curves(data):
    """For every curve the generator accepts, the C's inversion (its numpy mirror, the same
    operations in the same order and precision) keeps |F(n(f)) - f| within the bound it states,
    over the whole thrust range including f -> 0, in double and float; or the curve is refused."""
    from codegen import spec as specmod
    from codegen.control.allocation import allocation

    curve = _curve(data.draw, "main")
    assume(curve["kind"] == "polynomial")     # a quadratic's inverse is the closed form
    lo, hi = (_thrust(curve, n) for n in curve.get("n_range", [-1.0, 1.0]))
    vehicle = auv5(curve)
    for t in vehicle["thrusters"]:   # the whole range of the curve
        t["thrust_min"], t["thrust_max"] = math.ceil(lo * 1e3) / 1e3, math.floor(hi * 1e3) / 1e3
    try:
        spec = specmod.parse_spec(vehicle)
    except specmod.SpecError:               # not a valid vehicle (not this test's subject)
        assume(False)
    try:
        table = allocation(spec).tables["main"]
    except specmod.SpecError as exc:      # refused, with the reason, by uvac check
        assert "thrust_models.main: the command inversion cannot" in str(exc)
        return
    _assert_within_bound(spec.thrusters[0].model, table)


def _assert_within_bound(model, table):
    """|F(n(f)) - f| over a grid of the test's own, denser than the generator's (which chose the
    steps on its grid): 20,001 uniform thrusts and 150 per sign from 1e-14 N to 1 N."""
    from codegen.control.allocation import command_of

    near = np.geomspace(1e-14, 1.0, 150)
    f = np.r_[np.linspace(table.f_lo, table.f_hi, 20001), 0.0, near, -near]
    f = f[(f >= table.f_lo) & (f <= table.f_hi)]
    for precision, dtype in (("double", np.float64), ("float", np.float32)):
        n = command_of(table, f, table.steps, dtype)
        error = np.abs(model.thrust(n.astype(float)) - f)
        assert error.max() <= table.bound[precision], \
            (precision, error.max(), f[error.argmax()], table.bound[precision])
    assert table.bound["double"] <= 1e-6


def test_a_cubic_whose_guess_fell_across_zero_meets_its_bound():
    """A drawn four-thruster vehicle (F = 31.6386 n^3 over [-10.44, 31.64] N): in the table
    interval holding n = 0 the Hermite guess landed on the other side of 0 than the command, and
    Newton, crossing the flat point, crawled back at rate 2/3 (3e-5 N after the 7 steps the
    generator chose; 30x the bound)."""
    from codegen import spec as specmod
    from codegen.control.allocation import allocation

    curve = {"kind": "polynomial", "powers": [3], "coefficients": [31.6386], "n_range": [-0.691, 1.0]}
    vehicle = auv5(curve)
    for t in vehicle["thrusters"]:
        t["thrust_min"], t["thrust_max"] = -10.438, 31.638
    spec = specmod.parse_spec(vehicle)
    _assert_within_bound(spec.thrusters[0].model, allocation(spec).tables["main"])


def test_a_near_dependent_column_is_judged_alike(tmp_path):
    """A drawn 7-thruster vehicle (tests/vehicles/near_dependent.toml) whose healthy columns with
    T1 failed are nearly dependent: the last one's residual is 1e-3 of its norm, the smallest
    singular value 6e-5 of the largest. The loop's rank test (Gram-Schmidt, 1e-4 of each
    column's norm) keeps it, and so must the oracle (least squares) and `uvac check`: when the
    oracle judged rank by the singular values instead, it froze the adaptation on every DOF
    "lost" while the C adapted, and the folder's `make check` failed loop.tau by 0.74."""
    from pathlib import Path

    from codegen import spec as specmod
    from codegen.control.authority import single_failures
    from codegen.facts import DOF_NAMES
    from codegen.oracle.allocation import allocation_matrix, lost_dofs
    from codegen.oracle.setup import folder_setup
    from spec_space import through_the_pipeline

    spec = specmod.load_spec(Path(__file__).parent / "vehicles" / "near_dependent.toml")
    through_the_pipeline(spec, tmp_path / "near_dependent")       # make check: the C vs the oracle
    setup = folder_setup(tmp_path / "near_dependent")
    B = allocation_matrix(setup.thrusters)
    assert np.linalg.svd(B[:, 1:], compute_uv=False)[-1] < 1e-4 * np.linalg.norm(B[:, 1:], 2)
    for i, failure in enumerate(single_failures(spec)):
        mask = lost_dofs(B, list(range(6)), 1 << i)
        assert failure.lost == [d for k, d in enumerate(DOF_NAMES)
                                if mask >> k & 1], failure.thruster
    assert lost_dofs(B, list(range(6)), 1) == 0
