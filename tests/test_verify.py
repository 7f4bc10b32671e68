"""Rung 1: generated C against the independent oracle, and proof that the check can fail."""

from __future__ import annotations

import numpy as np

from codegen import spec as specmod
from codegen.export.generate import render, write_files
from codegen.verify.functions import DOUBLE_BOUND, FLOAT_BOUND, FLOAT_BOUND_BY_FUNCTION, verify


def test_generated_c_matches_oracle(generated_dirs, vehicle):
    """What `uvac verify VEHICLE` runs by default (1000 samples, seed 0) passes for every
    shipped vehicle: the samples a user's first run sees."""
    report = verify(generated_dirs[vehicle])
    print(report.table())
    assert report.ok, report.table()
    # the near-singular attitudes reach the model functions
    assert report.near_singular >= 40
    # the float build is really float and really bounded (the functions with a looser bound of
    # their own, 1/cos(pitch) terms and the RK4 step, are held to it by report.ok)
    worst_float = max(s.max_rel for (p, fn, _), s in report.rows.items()
                      if p == "float" and fn not in FLOAT_BOUND_BY_FUNCTION)
    worst_double = max(s.max_rel for (p, _, _), s in report.rows.items() if p == "double")
    assert worst_double <= DOUBLE_BOUND < worst_float <= FLOAT_BOUND


def test_verifier_catches_a_model_bug(tmp_path, monkeypatch):
    """Flip one sign in the symbolic restoring forces: the verifier must fail on exactly the
    functions that use g(eta) (the model and, through the regressor, the controller)."""
    from codegen.model import dynamics

    original = dynamics.gvect

    def wrong_gvect(p, eta):
        g = original(p, eta)
        g[4] = -g[4]
        return g

    monkeypatch.setattr(dynamics, "gvect", wrong_gvect)
    spec = specmod.load_spec(specmod.DEFAULT_VEHICLE)
    write_files(render(spec, ("double",)), tmp_path / spec.name)
    report = verify(tmp_path / spec.name, samples=40, precisions=("double",))
    failed = {fn for _, fn, _ in report.failures}
    assert failed == {"restoring", "inverse_dynamics", "forward_dynamics", "control_law", "regressor",
                      "adaptation", "control_step", "plant_dynamics", "plant_rk4"}, report.table()


def test_samples_cover_the_edge_cases():
    from codegen.verify.samples import sample_inputs

    spec = specmod.load_spec(specmod.DEFAULT_VEHICLE)
    from codegen.model.parameters import theta_layout

    layout = theta_layout(spec)
    xs = list(sample_inputs(np.random.default_rng(0), 400, layout.nominal, layout.names))
    pitch_margin = np.array([np.pi / 2 - abs(x["eta"][4]) for x in xs])
    assert (pitch_margin <= 1e-3).sum() >= 40
    assert any(np.all(x["eta"] == 0) and np.all(x["nu"] == 0) for x in xs)
    assert max(np.abs(x["nu"]).max() for x in xs) > 20
    assert max(np.abs(x["eta"][3:]).max() for x in xs) > 10


def test_a_nan_output_fails_the_check():
    """A NaN from the C is the worst error, not one that max() passes over."""
    from codegen.verify.functions import Report

    report = Report(samples=2)
    stat = report.stat("double", "restoring", "g")
    stat.add(np.array([1.0, 2.0]), np.array([1.0, 2.0]))
    stat.add(np.array([np.nan, 2.0]), np.array([1.0, 2.0]))
    stat.add(np.array([1.0, 2.0]), np.array([1.0, 2.0]))
    assert report.failures == [("double", "restoring", "g")]
