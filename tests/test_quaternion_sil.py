"""The SIL plant of a folder with attitude = "quaternion" (c_runtime/src/uvac_sil.c, pose [p; q])
and what flies on it: `simulate`, `mission`, `campaign`.

- the quaternion plant is the Euler plant in other coordinates: from the same state under the
  same commands, current and external wrench, both SIL plants (each its own generated code and
  RK4) reach the same pose and velocity;
- the C engine (C loop + quaternion SIL) and the python engine (the oracle's tick + the plant's
  mirror in Python) give the same run tick for tick, with thrust lag, rate limit, deadband,
  delay and noise; the continuous law keeps dV/dt = -L;
- through pitch +-90 deg: the quaternion loop tracks the pitch loop and the vertical hold, the
  Euler loop of the same vehicle faults; level flight gives the Euler loop's tracking.
"""

from __future__ import annotations

import numpy as np
import pytest

from codegen import spec as specmod
from codegen.bindings.loop import FAULT_MASK, FAULT_PITCH, LoopLibrary
from codegen.cli.main import main as uvac
from codegen.oracle import euler_to_quat, quat_to_euler
from codegen.sim.health import run_health
from codegen.sim.scenarios import SIM_SCENARIOS
from codegen.sim.simulator import SimConfig, Simulator


@pytest.fixture(scope="module")
def euler_dir(generated_dirs):
    return generated_dirs[specmod.DEFAULT_VEHICLE]


@pytest.fixture(scope="module")
def sims(euler_dir, quaternion_dir):
    return {"euler": Simulator(euler_dir), "quaternion": Simulator(quaternion_dir)}


def test_quaternion_plant_is_the_euler_plant_in_other_coordinates(euler_dir, quaternion_dir):
    """2 s of random commands from a tilted start, with current and an external wrench."""
    q_lp, e_lp = LoopLibrary(quaternion_dir), LoopLibrary(euler_dir)
    eta0 = np.array([1.0, -2.0, 3.0, 0.4, -1.2, 2.5])
    env = dict(current=(0.1, -0.2, 0.05), external=(3.0, 2.0, 1.0, 0.5, 0.2, 0.1))
    pq = q_lp.plant(np.r_[eta0[:3], euler_to_quat(*eta0[3:])], **env)
    pe = e_lp.plant(eta0, **env)
    rng = np.random.default_rng(1)
    for _ in range(1000):
        n = rng.uniform(-0.6, 0.6, q_lp.m)
        assert q_lp.plant_step(pq, n, 0.002) == 0 and e_lp.plant_step(pe, n, 0.002) == 0
    got, want = np.array(pq.eta[:]), np.array(pe.eta[:])
    assert abs(np.linalg.norm(got[3:]) - 1.0) < 1e-14          # normalised after every step
    assert np.abs(got[:3] - want[:3]).max() < 1e-9
    assert np.abs(quat_to_euler(got[3:]) - np.angle(np.exp(1j * want[3:]))).max() < 1e-9
    assert np.abs(np.array(pq.nu[:]) - np.array(pe.nu[:])).max() < 1e-9
    assert np.abs(want[3:] - eta0[3:]).max() > 0.1               # it did turn


def test_engines_agree(sims):
    """C loop + quaternion SIL against the oracle's quaternion tick + the Python plant, with
    every realism of the SIL (and current, adaptation from 30 % parameter error)."""
    sim = sims["quaternion"]
    cfg = SimConfig(duration=5.0, adaptive=True, param_error=0.3, current=np.array([0.15, -0.1, 0.0]),
                    thrust_lag=0.1, rate_limit=150.0, deadband=0.03, delay=2,
                    noise=(0.02, 0.005, 0.02, 0.005), seed=3,
                    external=np.array([3.0, -2.0, 4.0, 0.2, -0.1, 0.3]))
    c = sim.run(SIM_SCENARIOS["mission"], cfg, engine="c")
    p = sim.run(SIM_SCENARIOS["mission"], cfg, engine="python")
    assert list(c.columns) == list(p.columns) and "q_0" in c.columns
    for key in c.columns:
        assert np.abs(c[key] - p[key]).max() <= 1e-9 * max(np.abs(p[key]).max(), 1.0), key
    q_meas = np.column_stack([c[f"eta_meas_{i}"] for i in range(3, 6)])
    assert np.abs(q_meas - c.stacked("eta")[:, 3:]).max() > 1e-3    # the noise is there


def _fly(sim, name, duration):
    cfg = SimConfig(duration=duration, adaptive=True, param_error=0.3)
    return sim.run(SIM_SCENARIOS[name], cfg, engine="c")


def test_pitch_loop_and_vertical_hold(sims):
    """The quaternion loop: all the way round, and nose down; the Euler loop faults on both."""
    loop = _fly(sims["quaternion"], "pitch-loop", 75.0)
    flags = loop["flags"].astype(int)
    assert not np.any(flags & FAULT_MASK) and np.all(np.isfinite(loop.stacked("tau")))
    rms, per_dof = loop.rms_error()
    assert rms < 0.02 and per_dof[:3].max() < 1e-3
    turned = np.unwrap(2 * np.arctan2(loop["q_2"], loop["q_0"]))   # rotation about body y
    assert abs(turned[-1] - turned[0] - 2 * np.pi) < 0.01
    hold = _fly(sims["quaternion"], "vertical-hold", 40.0)
    assert not np.any(hold["flags"].astype(int) & FAULT_MASK)
    assert hold["eta_4"][-1] < np.radians(-88)
    for name, duration in (("pitch-loop", 75.0), ("vertical-hold", 40.0)):
        euler = _fly(sims["euler"], name, duration)
        assert np.any(euler["flags"].astype(int) & FAULT_PITCH), name
        assert np.all(np.isfinite(euler.stacked("tau"))), name
        # the operator is told why and what to do
        health = run_health(euler, sims["euler"].control)
        assert any("attitude = \"quaternion\"" in w for w in health.warnings), name
    assert not run_health(loop, sims["quaternion"].control).pitch_faults


def test_level_mission_tracks_like_the_euler_loop(sims):
    """Level flight with yaw turns: the two laws differ at third order in the attitude error."""
    runs = {k: _fly(s, "mission", 120.0) for k, s in sims.items()}
    rms = {k: r.rms_error()[0] for k, r in runs.items()}
    assert abs(rms["quaternion"] - rms["euler"]) <= 1e-3 * rms["euler"], rms
    gap = np.abs(runs["quaternion"].stacked("eta") - runs["euler"].stacked("eta"))
    assert gap[:, :3].max() < 1e-3 and gap[:, 3:].max() < 1e-3


def test_cli_flies_a_quaternion_folder(quaternion_dir, tmp_path, capsys):
    spec = str(quaternion_dir.parent / "bh_quat.toml")
    gen = ["--gen", str(quaternion_dir)]
    assert uvac(["simulate", spec, *gen, "--scenario", "vertical-hold", "--duration", "20",
                 "--plot", str(tmp_path / "hold.png")]) == 0
    assert "scenario vertical-hold" in capsys.readouterr().out and (tmp_path / "hold.png").stat().st_size
    assert uvac(["campaign", spec, *gen, "--runs", "2", "--duration", "30", "--workers", "1",
                 "-o", str(tmp_path / "campaign")]) in (0, 1)
    assert (tmp_path / "campaign" / "runs.csv").read_text().count("\n") == 3
    capsys.readouterr()
    # the continuous law flies both attitudes: V decays along it as the paper's identity says
    assert uvac(["simulate", spec, *gen, "--control-period", "0", "--engine", "python",
                 "--scenario", "station", "--duration", "5", "--initial-error", "0.3,0,0,0,0.2,0",
                 "--no-adaptive", "--csv", str(tmp_path / "continuous.csv")]) == 0
    assert "engine python" in capsys.readouterr().out


def test_continuous_law_in_quaternions_keeps_dV_dt_equal_minus_L(sims):
    """Exact parameters, the quaternion law evaluated continuously through a 60 deg pitch error:
    finite-difference dV/dt = -L along the run (the paper's identity, at any attitude)."""
    h = 0.002
    r = sims["quaternion"].run(SIM_SCENARIOS["station"], SimConfig(
        duration=10.0, control_period=0.0, plant_step=h, adaptive=False,
        initial_error=np.array([0.5, -0.3, 0.4, 0.1, 1.0, 0.3])))
    V, L = r["V"], r["L"]
    rel = np.abs((V[2:] - V[:-2]) / (2 * h) + L[1:-1]) / L[1:-1]
    print(f"V: {V[0]:.3g} -> {V[-1]:.3g}; max |dV/dt + L| / L = {rel.max():.2e}")
    assert V[-1] < 1e-2 * V[0] and rel.max() <= 1e-3
    assert np.abs(np.linalg.norm(r.stacked("q", 4), axis=1) - 1).max() < 1e-12
