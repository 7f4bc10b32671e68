"""Spec variety: test vehicles (tests/vehicles/, not shipped) that take the paths the shipped
specs leave unused -- r_g != 0 with a full inertia tensor about CG and about CO, a full 6x6 added
mass, full linear damping, non-uniform allocation weights, projection with tight bounds -- run
through generate -> verify -> the C loop against the oracle tick by tick."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from codegen import spec as specmod
from codegen.export.generate import render, write_files
from codegen.oracle import folder_setup
from codegen.sim.simulator import Simulator
from codegen.verify.functions import verify
from test_loop import _mission_log, _rel, _replay

VARIETY = sorted(p.stem for p in (Path(__file__).parent / "vehicles").glob("variety_*.toml"))


@pytest.fixture(scope="module")
def variety_dirs(tmp_path_factory):
    root = tmp_path_factory.mktemp("variety")
    dirs = {}
    for name in VARIETY:
        spec = specmod.load_spec(Path(__file__).parent / "vehicles" / f"{name}.toml")
        write_files(render(spec), root / spec.name)
        dirs[name] = root / spec.name
    return dirs


def test_the_test_vehicles_take_the_unused_paths():
    specs = {n: specmod.load_spec(Path(__file__).parent / "vehicles" / f"{n}.toml") for n in VARIETY}
    assert {s.inertia_about for s in specs.values()} == {"CG", "CO"}
    for s in specs.values():
        assert np.any(s.r_g != 0) and not s.M_A_diagonal and not s.D_L_diagonal
        assert np.any(s.M_A != np.diag(np.diag(s.M_A))) and np.any(s.D_L != s.D_L.T)
        assert np.ptp(s.allocation_weights) > 0
        assert np.any(s.inertia_co != np.diag(np.diag(s.inertia_co)))
    assert any(s.control.projection and s.control.bounds for s in specs.values())


@pytest.mark.parametrize("name", VARIETY)
def test_generated_code_verifies(variety_dirs, name):
    report = verify(variety_dirs[name], samples=80, seed=5)
    print(report.table())
    assert report.ok, report.table()
    assert len(report.spec) > 40


@pytest.mark.parametrize("name", VARIETY)
def test_c_loop_equals_oracle_tick_by_tick(variety_dirs, name):
    sim = Simulator(variety_dirs[name])
    r = _mission_log(sim, 12.0)
    o = _replay(sim, r)
    f_c = np.column_stack([r[f"f_{n}"] for n in r.thrusters])
    tau_rel, f_rel = _rel(r.stacked("tau"), o["tau"], 1.0), _rel(f_c, o["f"], 1.0)
    print(f"{name}: max rel tau {tau_rel.max():.2e}, f {f_rel.max():.2e}")
    assert np.array_equal(r["flags"].astype(int), o["flags"])
    assert tau_rel.max() <= 1e-9 and f_rel.max() <= 1e-9
    setup = folder_setup(variety_dirs[name])
    if setup.projection:
        # the clamp was exercised and held: estimates inside the bounds, some on a bound
        th = o["theta_hat"]
        assert np.all(th >= setup.lower) and np.all(th <= setup.upper)
        assert np.any((th == setup.lower) | (th == setup.upper))


def test_weighted_allocation_is_not_the_unweighted_one(variety_dirs):
    """With these weights the minimum-norm thrusts differ from the unweighted pseudo-inverse: a
    generator that ignored the weights would be visible (the spec-level check catches it)."""
    setup = folder_setup(variety_dirs["variety_cg"])
    B = np.array([np.r_[t["direction"], np.cross(t["position"], t["direction"])]
                  for t in setup.thrusters]).T
    weighted = np.diag(1 / setup.weights) @ B.T @ np.linalg.inv(B @ np.diag(1 / setup.weights) @ B.T)
    plain = np.linalg.pinv(B)
    assert np.abs(weighted - plain).max() > 0.05
