"""Rung 3 along simulations: the paper's theorems, the equilibrium and the value of adaptation,
in closed loops of the generated C (plant and controller) driven from Python."""

from __future__ import annotations

import csv
import json

import numpy as np
import pytest

from codegen import spec as specmod
from codegen.cli.main import main
from codegen.sim.simulator import SCENARIOS, SimConfig, Simulator

OFFSET = np.array([0.5, -0.3, 0.4, 0.1, -0.1, 0.3])


@pytest.fixture(scope="module")
def sim(generated_dirs):
    return Simulator(generated_dirs[specmod.DEFAULT_VEHICLE])


def test_theorem1_along_a_simulation(sim):
    """Exact parameters, law evaluated continuously: finite-difference dV/dt = -L."""
    h = 0.002
    r = sim.run(SCENARIOS["station"], SimConfig(duration=30.0, control_period=0.0, plant_step=h,
                                                adaptive=False, initial_error=OFFSET))
    V, L = r["V"], r["L"]
    dV = (V[2:] - V[:-2]) / (2 * h)
    rel = np.abs(dV + L[1:-1]) / L[1:-1]
    print(f"V: {V[0]:.3g} -> {V[-1]:.3g}; max |dV/dt + L| / L = {rel.max():.2e}")
    assert V[-1] < 1e-3 * V[0]          # it says something: V decays by orders of magnitude
    assert rel.max() <= 1e-3


def test_zero_error_exact_parameters_keeps_V_zero(sim):
    # ideal thrusters: with the spec's lag the thrust needs 20 ms to reach the hover trim
    r = sim.run(SCENARIOS["station"], SimConfig(duration=10.0, adaptive=False, thrust_lag=0.0))
    assert np.abs(r["V"]).max() <= 1e-20
    # the thrust inverse's |F(n(f)) - f| <= 1e-6 N (one Newton step) is the only force error
    # left: 2.6e-11 m of heave measured
    assert np.abs(r.stacked("e")).max() <= 1e-9


@pytest.fixture(scope="module")
def pure_sim(tmp_path_factory):
    """The default vehicle with the paper's pure adaptive law (the shipped spec projects)."""
    from codegen.export.pipeline import generate_variant
    return Simulator(generate_variant(specmod.resolve(specmod.DEFAULT_VEHICLE), False,
                             tmp_path_factory.mktemp("pure")))


@pytest.mark.parametrize("law", ["pure", "projection"])
def test_theorem2_along_a_simulation(sim, pure_sim, law):
    """Parameter error, adaptation on: V_e non-increasing, estimates bounded; pointwise
    dV_e/dt = -L for the pure law and <= -L with projection."""
    h = 0.002
    sim = pure_sim if law == "pure" else sim
    assert sim.control["projection"] == (law == "projection")
    r = sim.run(SCENARIOS["station"], SimConfig(duration=30.0, control_period=0.0, plant_step=h,
                                                adaptive=True, param_error=0.3, initial_error=OFFSET))
    V_e = r["V_e"]
    increase = np.diff(V_e).max()
    print(f"V_e: {V_e[0]:.4g} -> {V_e[-1]:.4g}; largest step increase {increase:.2e}")
    assert increase <= 1e-9 * V_e[0]
    assert V_e[-1] < V_e[0]
    estimates = np.column_stack([r[f"theta_hat_{n}"] for n in r.adapted])
    assert np.all(np.isfinite(estimates))
    assert np.abs(estimates).max() <= 10 * np.abs(sim.theta_b).max()
    # pointwise along the run: dV_e/dt + L = 0 (pure law), <= 0 (projection)
    dVe = (V_e[2:] - V_e[:-2]) / (2 * h)
    L = r["L"][1:-1]
    tol = 1e-3 * L + 1e-9 * V_e[0]
    if law == "pure":
        assert np.all(np.abs(dVe + L) <= tol)
    else:
        assert np.all(dVe + L <= tol)
        lower = np.array([p["lower"] for p in sim.control["theta_b"] if p["gamma"] > 0])
        upper = np.array([p["upper"] for p in sim.control["theta_b"] if p["gamma"] > 0])
        stopped = (estimates <= lower) | (estimates >= upper)
        assert stopped.any()           # the projection did act during the run
        print(f"estimates that reached a bound: {stopped.any(axis=0).sum()}")


@pytest.mark.parametrize("vehicle", specmod.shipped_vehicles())
def test_converges_to_the_fixed_point(generated_dirs, vehicle):
    """From an offset, exact parameters, the C loop with thrusters: the controlled DOFs reach
    x_d, nu -> 0 and tau -> g(eta) there (an uncontrolled DOF settles where its restoring
    force balances)."""
    from codegen.spec import DOF_NAMES

    sim = Simulator(generated_dirs[vehicle])
    dofs = [DOF_NAMES.index(d) for d in sim.lib.manifest["allocation"]["controlled_dofs"]]
    scenario = SCENARIOS["station"]
    # 180 s: with the restoring terms adapting slowly the last millimetre of heave takes time
    r = sim.run(scenario, SimConfig(duration=180.0, adaptive=True, initial_error=OFFSET))
    eta_end = r.stacked("eta")[-1]
    err = (eta_end - scenario.setpoint(180.0))[dofs]
    assert np.linalg.norm(err) < 1e-3 * np.linalg.norm(OFFSET)
    assert np.abs(r.stacked("nu")[-1]).max() < 1e-4
    assert not (r["flags"].astype(int) & 0xFF).any()
    g = sim.lib.call("restoring", eta=eta_end)["g"]
    np.testing.assert_allclose(r.stacked("tau")[-1][dofs], g[dofs], atol=1e-3 * max(1.0, np.abs(g).max()))


def test_adaptation_pays(sim):
    """50 % error in the adapted parameters, 120 s square: adaptive RMS <= 1/5 of non-adaptive
    (the restoring terms adapt 10x slower than mass and damping, for the lag margin)."""
    rms = {}
    for adaptive in (False, True):
        r = sim.run(SCENARIOS["square"], SimConfig(duration=120.0, adaptive=adaptive, param_error=0.5))
        rms[adaptive] = r.rms_error(90.0)[0]
    print(f"RMS |e| over the last 30 s: non-adaptive {rms[False]:.4g}, adaptive {rms[True]:.4g}, "
          f"ratio {rms[True] / rms[False]:.3f}")
    assert rms[True] <= rms[False] / 5


def test_simulate_cli_writes_csv_and_plot(default_dir, tmp_path, capsys):
    csv_path, png = tmp_path / "run.csv", tmp_path / "run.png"
    assert main(["simulate", "--gen", str(default_dir), "--scenario", "depth-step", "--duration", "8",
                 "--param-error", "0.2", "--initial-error", "0.1,0,0,0,0,0.2",
                 "--csv", str(csv_path), "--plot", str(png)]) == 0
    assert "RMS" in capsys.readouterr().out
    with open(csv_path) as fh:
        rows = list(csv.reader(fh))
    header = rows[0]
    manifest = json.loads((default_dir / "manifest.json").read_text())
    adapted = [p["name"] for p in manifest["control"]["theta_b"] if p["gamma"] > 0]
    thrusters = [t["name"] for t in manifest["allocation"]["thrusters"]]
    expected = (["t"] + [f"{p}_{i}" for p in ("eta", "nu", "xr", "e", "tau") for i in range(6)]
                + ["V", "L", "V_e"] + [f"theta_hat_{n}" for n in adapted]
                + [f"f_{n}" for n in thrusters] + [f"n_{n}" for n in thrusters]
                + ["flags", "wrench_error", "saturation_scale"]
                + [f"{p}_meas_{i}" for p in ("eta", "nu") for i in range(6)]
                + [f"thrust_{n}" for n in thrusters] + ["failed", "lost_dofs"])
    assert header == expected
    assert len(rows) == 1 + 801  # 8 s at the 0.01 s period, both ends
    first = dict(zip(header, map(float, rows[1])))
    assert first["e_0"] == pytest.approx(0.1) and first["e_5"] == pytest.approx(0.2)
    assert png.stat().st_size > 10_000 and png.read_bytes()[:4] == b"\x89PNG"


@pytest.mark.parametrize("args,message", [
    (["--scenario", "loop"], "--scenario"),
    (["--initial-error", "1,2"], "--initial-error"),
    (["--duration", "-1"], "--duration"),
    (["--plant-step", "0.003"], "multiple of the plant step"),
    (["--control-period", "0.02"], "the generated code runs at 0.01 s"),
    (["--engine", "c", "--control-period", "0"], "runs in python only"),
], ids=["scenario", "initial-error", "duration", "plant-step", "period", "continuous-in-c"])
def test_simulate_cli_bad_arguments(default_dir, args, message, capsys):
    assert main(["simulate", "--gen", str(default_dir), *args]) == 2
    assert message in capsys.readouterr().err


def test_mission_main_job_writes_outputs(default_dir, tmp_path, capsys):
    """`uvac mission` (make run): CSVs, plot and table; adaptation beats no adaptation."""
    out = tmp_path / "out"
    assert main(["mission", "--gen", str(default_dir), "--out", str(out)]) == 0
    text = capsys.readouterr().out
    for name in ("mission_adaptive.csv", "mission_non-adaptive.csv", "mission.png", "summary.md"):
        assert (out / name).stat().st_size > 500, name
    rows = [line for line in (out / "summary.md").read_text().splitlines() if line.startswith("| ")]
    rms = {r.split("|")[1].strip(): float(r.split("|")[2]) for r in rows[1:] if "---" not in r}
    print(text)
    assert rms["adaptive"] < rms["non-adaptive"]


def test_scenarios_that_move_an_uncontrolled_dof_are_named():
    """The set-point entries a vehicle cannot act on: a pitch loop without pitch control, the
    square's yaw turns without yaw control; the shipped scenarios keep roll and pitch level."""
    from codegen.sim.scenarios import SIM_SCENARIOS, moved_uncontrolled

    assert moved_uncontrolled(SIM_SCENARIOS["pitch-loop"], (0, 1, 2, 5), 75.0) == [4]
    assert moved_uncontrolled(SIM_SCENARIOS["square"], (0, 1, 2, 3, 4), 120.0) == [5]
    assert moved_uncontrolled(SIM_SCENARIOS["depth-step"], (0, 1, 3, 4, 5), 30.0) == [2]
    for name in ("station", "depth-step", "square", "mission"):
        assert moved_uncontrolled(SIM_SCENARIOS[name], (0, 1, 2, 3, 5), 120.0) == []


def test_simulate_warns_of_a_scenario_the_vehicle_cannot_follow(capsys):
    assert main(["simulate", "bluerov2", "--scenario", "pitch-loop", "--duration", "6"]) == 0
    err = capsys.readouterr().err
    assert "moves the pitch set-point, which bluerov2 does not control" in err
    assert main(["simulate", "bluerov2", "--scenario", "pitch-loop", "--duration", "6",
                 "--strict"]) == 1


def test_the_plot_shades_each_run_of_faulted_ticks():
    """The spans the plot shades red: consecutive ticks with a fault bit (not FLAG_* bits such
    as saturation 0x100), each to the end of its last tick."""
    from codegen.sim.plots import _fault_spans
    from codegen.sim.results import SimResult

    flags = np.array([0, 0x01, 0x04, 0x100, 0, 0x10, 0x210, 0], float)
    spans = _fault_spans(SimResult({"t": np.arange(8) * 0.01, "flags": flags}, []))
    assert np.allclose(spans, [(0.01, 0.03), (0.05, 0.07)])
