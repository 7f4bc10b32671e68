"""A thruster that fails in flight (issue 31 item 5): the loop's recovery when the mask clears,
no flag storm, the SIL plant's failure span, run health's failure spans and lost DOFs, the
``--fail`` option and the campaign's random failures. (The C and Python engines agree on a
failure run tick for tick: tests/test_loop.py::test_engines_agree[failure].)"""

from __future__ import annotations

import numpy as np
import pytest

from codegen import spec as specmod
from codegen.bindings.loop import LoopLibrary
from codegen.cli.common import failure_option
from codegen.errors import UsageError
from codegen.facts import FAULT_MASK, FLAG_THRUSTER_FAILED
from codegen.oracle import OracleLoop, folder_setup
from codegen.sim.campaign import CampaignConfig, Run, run_one, sample_runs
from codegen.sim.health import run_health
from codegen.sim.simulator import SCENARIOS, SimConfig, Simulator

NAMES = [f"T{i}" for i in range(1, 9)]


@pytest.fixture(scope="module")
def lp(generated_dirs):
    return LoopLibrary(generated_dirs[specmod.DEFAULT_VEHICLE], "double")


def test_recovery_when_the_mask_clears(lp, default_dir):
    """Thruster 4 (T5) reported failed over ticks 50..149 of a station hold: the flag exactly
    there (no storm: one rise, one fall), zero command for it, the box QP around it; from the
    first clear tick on the scale path again (no QP iterations, no flag, lost DOFs 0), the same
    state as the oracle's throughout."""
    th0 = np.array([p["nominal"] for p in lp.manifest["control"]["theta_b"]])
    state = lp.new_state(lp.config(start_at_setpoint=1, theta_hat0=th0))
    oracle = OracleLoop(folder_setup(default_dir), {"start_at_setpoint": True, "theta_hat0": th0})
    x_d = np.array([0.5, -0.3, 2.0, 0.0, 0.0, 0.4])
    flags, iterations = [], []
    for k in range(250):
        eta = np.array([0.02 * np.sin(k / 20), 0.0, 2.0 + 0.01 * np.cos(k / 30), 0.0, 0.0, 0.05])
        nu = np.array([0.05, 0.0, 0.01, 0.0, 0.0, 0.02])
        failed = 1 << 4 if 50 <= k < 150 else 0
        out = lp.step(state, eta, nu, x_d, failed)
        ref = oracle.step(eta, nu, x_d, failed)
        assert out["flags"] == ref["flags"] and out["lost_dofs"] == ref["lost_dofs"] == 0, k
        assert np.abs(out["f"] - ref["f"]).max() <= 1e-8 * max(1.0, np.abs(ref["f"]).max()), k
        flags.append(out["flags"])
        iterations.append(out["iterations"])
        if failed:
            assert out["n"][4] == 0.0 and out["f"][4] == 0.0
    flags = np.array(flags)
    on = (flags & FLAG_THRUSTER_FAILED) != 0
    assert np.array_equal(on, (np.arange(250) >= 50) & (np.arange(250) < 150))
    assert np.count_nonzero(np.diff(on)) == 2                 # one rise, one fall
    assert not np.any(flags & FAULT_MASK)                     # no fault on the way
    assert all(i >= 1 for i in iterations[50:150]) and all(i == 0 for i in iterations[150:])
    assert state.failed == 0 and state.lost_dofs == 0


def test_a_lost_dof_freezes_the_adaptation(lp):
    """T5 and T6 together leave two vertical thrusters for heave, roll and pitch: a DOF is lost,
    the tick is undelivered, and with the default anti_windup the estimates hold; the paper's
    law (off) moves them."""
    th0 = np.array([p["nominal"] for p in lp.manifest["control"]["theta_b"]]) * 1.2
    eta, nu = np.array([0, 0, 2.0, 0, 0, 0]), np.array([0.1, 0.05, 0.05, 0.02, 0.02, 0.05])
    moved = {}
    for mode in ("freeze", "off"):
        state = lp.new_state(lp.config(anti_windup=mode, start_at_setpoint=1, theta_hat0=th0))
        for _ in range(5):
            out = lp.step(state, eta, nu, eta + 0.1, 0b110000)
        assert out["lost_dofs"] != 0 and out["flags"] & FLAG_THRUSTER_FAILED
        moved[mode] = float(np.abs(np.array(state.theta_hat[:]) - th0).max())
    assert moved["freeze"] == 0.0 and moved["off"] > 0.0


@pytest.mark.parametrize("engine", ["c", "python"])
def test_a_silent_failure_loses_the_thrust(default_dir, engine):
    """--fail-silent: the plant loses T3's thrust and the loop is not told: it keeps commanding
    T3, which gives nothing (the plant's half of a failure, seen alone)."""
    sim = Simulator(default_dir)
    cfg = SimConfig(duration=6.0, param_error=0.3, failure=(1 << 2, 2.0, None, True))
    r = sim.run(SCENARIOS["mission"], cfg, engine=engine)
    late = r.t > 2.5
    assert not np.any(r["failed"]) and not np.any(r["flags"].astype(int) & FLAG_THRUSTER_FAILED)
    assert np.abs(r["f_T3"][late]).max() > 0.5            # asked for
    assert np.abs(r["thrust_T3"][late]).max() < 1e-3      # not given
    assert np.abs(r["thrust_T2"][late]).max() > 0.1


def test_health_names_the_span_and_the_lost_dofs(default_dir):
    sim = Simulator(default_dir)
    cfg = SimConfig(duration=12.0, param_error=0.3, failure=(0b110000, 4.0, 8.0))
    r = sim.run(SCENARIOS["mission"], cfg, engine="c")
    h = run_health(r, sim.control)
    assert len(h.failures) == 1
    start, end, names, lost = h.failures[0]
    assert (start, end, names) == (4.0, 8.0, ["T5", "T6"]) and lost
    assert h.lost_dofs_names and any("T5, T6 failed from t = 4.00 s" in w for w in h.warnings)
    assert any("failed thrusters: T5, T6 failed from 4.00 s to 8.00 s (recovered)" in line
               for line in h.lines())
    single = run_health(sim.run(SCENARIOS["mission"], SimConfig(duration=6.0, failure=(1 << 4, 2.0, None)),
                                engine="c"), sim.control)
    assert single.failure_lines() == ["T5 failed from 2.00 s to the end, no DOF lost (the healthy "
                                      "thrusters make up for it)"]
    assert not any("lost control" in w for w in single.warnings)


@pytest.mark.parametrize("text, expected", [
    ("T3@40", (1 << 2, 40.0, None, False)), ("T3@40-80", (1 << 2, 40.0, 80.0, False)),
    ("2@40", (1 << 2, 40.0, None, False)), ("T3,T5@0.5", (0b10100, 0.5, None, False)),
], ids=["name", "span", "index", "two"])
def test_fail_option(text, expected):
    assert failure_option(text, NAMES) == expected


@pytest.mark.parametrize("text, message", [
    ("T9@40", "'T9' is not a thruster"), ("8@40", "'8' is not a thruster"),
    ("T3", "expected THRUSTERS@START"), ("T3@soon", "must be seconds"),
    ("T3@40-30", "the end must come after the start"), ("T3@-1", "must be seconds|>= 0"),
], ids=["name", "index", "no-time", "not-a-number", "end-before-start", "negative"])
def test_fail_option_errors(text, message):
    with pytest.raises(UsageError, match="--fail: .*(" + message + ")"):
        failure_option(text, NAMES)


def test_a_failure_after_the_run_is_refused(capsys):
    """`--fail T3@200` on a 5 s run never happens: exit 2 naming the duration (it was accepted
    silently), also for the mission's fixed 120 s (the first version read a --duration the
    mission does not have: every `uvac mission` crashed), and a failure inside the run is
    taken."""
    from codegen.cli.main import main
    assert failure_option("T3@4.9", NAMES, duration=5.0)[1] == 4.9
    with pytest.raises(UsageError, match=r"--fail: the failure must start within the run's 5 s"):
        failure_option("T3@5", NAMES, duration=5.0)
    assert main(["simulate", "--fail", "T3@200", "--duration", "5"]) == 2
    assert "within the run's 5 s" in capsys.readouterr().err
    assert main(["mission", "--fail", "T3@130"]) == 2      # the main mission's 120 s
    assert "within the run's 120 s" in capsys.readouterr().err


def test_campaign_draws_failures(default_dir):
    import json
    manifest = json.loads((default_dir / "manifest.json").read_text())
    base = sample_runs(manifest, CampaignConfig(runs=6, seed=3))
    failing = sample_runs(manifest, CampaignConfig(runs=6, seed=3, fail_rate=1.0))
    assert all(r.failure is None for r in base)
    for a, b in zip(base, failing):            # the other draws unchanged
        assert a.theta == b.theta and a.seed == b.seed and a.current == b.current
        mask, start, end = b.failure
        assert bin(mask).count("1") == 1 and 30.0 <= start <= 90.0 and end is None
    run = run_one(str(default_dir), Run(0, failing[0].theta, [0.0, 0.0, 0.0], 1,
                                        failure=[1 << 4, 2.0, None]),
                  CampaignConfig(duration=5.0, noise=(0.0, 0.0, 0.0, 0.0)))
    assert run.metrics["failure"].startswith("T5 failed from 2.00 s") and run.metrics["fault_ticks"] == 0


def test_mission_side_by_side_with_a_failure(default_dir, tmp_path):
    """`uvac mission --allocation both --fail T5@40`: four runs, the RMS from the failure on and
    the wrench-error integral in the table, the comparison sentence, the failure in the health
    sections and in the description."""
    from codegen.export.pipeline import generate_allocation_variant
    from codegen.sim.mission import run_mission

    twin = generate_allocation_variant(specmod.DEFAULT_VEHICLE, "constrained", tmp_path / "variants")
    table, results, _ = run_mission(default_dir, tmp_path / "out", realism={
        "failure": (1 << 4, 40.0, None, False)}, allocations={"scale": default_dir, "constrained": twin})
    assert list(results) == ["adaptive, scale", "adaptive, constrained", "non-adaptive, scale",
                             "non-adaptive, constrained"]
    assert "RMS ‖e‖ from 40 s" in table and "∫‖τ − Bf‖ dt" in table
    assert "T5 failed from t = 40 s (for good)" in table
    assert table.count("- failed thrusters: T5 failed from 40.00 s to the end") == 4
    assert "Adaptive: the constrained allocation's ∫‖τ − Bf‖ dt is" in table
    for label in results:
        assert (tmp_path / "out" / f"mission_{label.replace(', ', '_')}.csv").exists()


def _governed_ticks(folder, lp, x_d, start, failed, ticks=400):
    """The C loop and the oracle side by side from a pose at rest at ``start``, the set-point
    ``x_d`` far away, ``failed`` reported from tick 0 on and clear over the last 50 ticks; the C
    state's x_g after each tick."""
    oracle = OracleLoop(folder_setup(folder), {"start_at_setpoint": False})
    state = lp.new_state(lp.config(start_at_setpoint=0))
    governed = []
    for k in range(ticks):
        mask = failed if k < ticks - 50 else 0      # the last 50 ticks healthy
        out = lp.step(state, start, np.zeros(6), x_d, mask)
        ref = oracle.step(start, np.zeros(6), x_d, mask)
        g = np.array(state.x_g[:])
        assert np.abs(g - oracle.x_g).max() <= 1e-12, k
        assert np.abs(out["f"] - ref["f"]).max() <= 1e-8 * max(1.0, np.abs(ref["f"]).max()), k
        governed.append(g)
    return governed


def _angle(a, b) -> float:
    """Rotation angle between unit quaternions (scalar first) a and b [rad]."""
    return 2 * np.arccos(min(1.0, abs(float(np.dot(a, b)))))


def test_the_governed_set_point_moves_at_the_degraded_speed(lp, default_dir, quaternion_dir):
    """While a thruster is reported failed, the set-point the reference chases (state.x_g) moves
    toward a far x_d by at most degraded_speed * period along the line and degraded_turn_rate *
    period in attitude per tick, starting at the restart pose; once the mask clears it is x_d
    itself, bit for bit. C and oracle agree on x_g at every tick; Euler and quaternion alike."""
    period = lp.manifest["control"]["period"]
    step, turn = 0.25 * period, 0.2 * period            # the config's defaults
    start = np.array([0.0, 0.0, 2.0, 0.0, 0.0, 0.3])
    x_d = np.array([4.0, -3.0, 2.5, 0.0, 0.0, 0.3 + 4.0])   # yaw: 4 rad on, the short way -2.28
    ticks = _governed_ticks(default_dir, lp, x_d, start, 1 << 0)
    moves = np.diff(np.array(ticks), axis=0)
    linear = np.linalg.norm(moves[:, :3], axis=1)
    assert np.all(linear[:300] <= step * (1 + 1e-9)) and linear[:300].max() >= step * (1 - 1e-9)
    yaw = np.abs(moves[:, 5])
    assert np.all(yaw[:300] <= turn * (1 + 1e-9)) and yaw[:300].max() >= turn * (1 - 1e-9)
    assert np.all(moves[:300, 5] <= 0)                    # the short way round
    first = ticks[0]
    assert np.linalg.norm(first[:3] - start[:3]) == pytest.approx(step, rel=1e-9)
    assert ticks[-1].tolist() == x_d.tolist()          # healthy again: x_d itself

    qlp = LoopLibrary(quaternion_dir, "double")
    q_start = np.r_[start[:3], np.cos(0.15), 0.0, 0.0, np.sin(0.15)]
    q_d = np.r_[x_d[:3], np.cos(0.9), np.sin(0.9) * np.array([0.6, 0.0, 0.8])]
    qticks = _governed_ticks(quaternion_dir, qlp, q_d, q_start, 1 << 1)
    qs = [g[3:] for g in qticks]
    angles = np.array([_angle(a, b) for a, b in zip(qs[:-1], qs[1:])])
    assert np.all(angles[:300] <= turn * (1 + 1e-6)) and angles[:300].max() >= turn * (1 - 1e-6)
    assert all(abs(np.linalg.norm(q) - 1) <= 1e-12 for q in qs)
    assert _angle(qs[299], q_d[3:]) < _angle(qs[0], q_d[3:])  # on its way (the short way)
    assert qticks[-1].tolist() == q_d.tolist()


def _mission_rms(sim, failure, degraded=None) -> float:
    """RMS |e| from 40 s on of the main mission, as the mission summary computes it."""
    from codegen.sim.mission import MISSION, RunSummary

    cfg = SimConfig(duration=MISSION["duration"], adaptive=True, param_error=MISSION["param_error"],
                    current=np.array(MISSION["current"]), failure=failure, degraded=degraded)
    r = sim.run(SCENARIOS["mission"], cfg, engine="c")
    return RunSummary.of("adaptive", r, sim.control["period"], after=40.0).rms_after


@pytest.fixture(scope="module")
def healthy_rms(generated_dirs):
    return _mission_rms(Simulator(generated_dirs[specmod.DEFAULT_VEHICLE]), None)


def test_a_failed_horizontal_thruster_flies_on_with_the_governor(default_dir, healthy_rms):
    """Issue 31's <= 2x: the main mission (30 % parameter error, the current), T1 (the worst
    single failure) failed at 40 s for good; RMS |e| from 40 s on at most twice the healthy
    run's with the loop's set-point governor, and far beyond it without (degraded 0, 0: the
    square asks more than three horizontal thrusters give, and the vehicle falls behind)."""
    sim = Simulator(default_dir)
    governed = _mission_rms(sim, (1 << 0, 40.0, None))
    ungoverned = _mission_rms(sim, (1 << 0, 40.0, None), degraded=(0.0, 0.0))
    assert governed <= 2.0 * healthy_rms, (governed, healthy_rms)
    assert ungoverned > 5.0 * healthy_rms, (ungoverned, healthy_rms)


@pytest.mark.parametrize("thruster", range(1, 8))
def test_every_single_failure_flies_on(default_dir, healthy_rms, thruster):
    """The same for each of the other seven thrusters."""
    rms = _mission_rms(Simulator(default_dir), (1 << thruster, 40.0, None))
    assert rms <= 2.0 * healthy_rms, (NAMES[thruster], rms, healthy_rms)


def test_the_saturation_panel_shows_what_the_qp_did_not_deliver(default_dir):
    """The plots' saturation panel: with the scaling it is 1 - s (B f = s tau, so |tau - B f| =
    (1 - s)|tau|), and around a failed thruster, where the QP allocates and the scale reads 1,
    it still shows the wrench missed (the first version drew 1 - scale: flat at 0 there)."""
    import json
    from codegen.sim.plots import undelivered
    sim = Simulator(default_dir)
    manifest = json.loads((default_dir / "manifest.json").read_text())
    from codegen.sim.mission import MISSION
    current = np.array(MISSION["current"])
    healthy = sim.run(SCENARIOS["mission"], SimConfig(duration=36.0, param_error=0.3,
                                                      current=current), engine="c")
    share, scale = undelivered(healthy, manifest), np.asarray(healthy["saturation_scale"])
    assert share.max() > 0.05                             # the turn at 30 s saturates
    assert np.max(np.abs(share - (1.0 - scale))) < 1e-9
    failed = sim.run(SCENARIOS["mission"], SimConfig(duration=70.0, param_error=0.3, current=current,
                                                     failure=(1, 40.0, None), degraded=(0.0, 0.0)),
                     engine="c")
    late = failed.t > 40.0
    assert np.all(np.asarray(failed["saturation_scale"])[late] == 1.0)
    assert undelivered(failed, manifest)[late].max() > 0.3
