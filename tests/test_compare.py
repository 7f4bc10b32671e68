"""`uvac compare`: the controller interface, the baselines' own sanity, the tuning machinery and
a short run of the command (the tuning itself and the full comparison: `make tune`,
`make compare`)."""

from __future__ import annotations

import numpy as np
import pytest

from codegen.cli.main import main
from codegen.sim.baselines import BASELINES, PID, ArduSub, FossenPID, SlidingMode
from codegen.sim.controller import LawRunner, PaperLaw
from codegen.sim.simulator import SCENARIOS, SimConfig
from codegen.sim import tuning
from codegen.spec import DEFAULT_VEHICLE

OFFSET = np.array([0.5, -0.3, 0.4, 0.1, -0.1, 0.3])
CURRENT = np.array([0.15, -0.10, 0.0])


@pytest.fixture(scope="module")
def runner(generated_dirs):
    return LawRunner(generated_dirs[DEFAULT_VEHICLE])


@pytest.mark.parametrize("realism", [{}, {"thrust_lag": 0.1, "delay": 2, "seed": 5,
                                          "noise": (0.02, 0.005, 0.02, 0.005)}])
def test_the_paper_law_on_the_interface_is_the_c_loop(runner, realism):
    """Reference model, allocation, saturation, inversion, plant, sensors: shared. With the
    paper's law plugged in, the interface flies the C loop's run (lag, delay, noise, current,
    saturation at the first corner of the square)."""
    cfg = SimConfig(duration=35.0, param_error=0.3, current=CURRENT, **realism)
    c = runner.sim.run(SCENARIOS["mission"], cfg, engine="c")
    py = runner.run(PaperLaw(runner.lib), SCENARIOS["mission"], cfg)
    assert list(py.columns) == list(c.columns) and len(py.t) == len(c.t) == 3501
    assert (c["flags"].astype(int) & 0x100).any()          # it says something: saturation happened
    for key in c.columns:
        scale = 1.0 + np.abs(c[key]).max()
        assert np.abs(py[key] - c[key]).max() <= 1e-12 * scale, key


@pytest.mark.parametrize("law", sorted(BASELINES))
def test_each_baseline_converges_on_the_nominal_plant(runner, law):
    """Station keeping from an offset, the controller's model exact, no current: every DOF
    settles on the set-point and the vehicle comes to rest."""
    r = runner.run(BASELINES[law](), SCENARIOS["station"], SimConfig(duration=60.0, initial_error=OFFSET))
    e, nu = r.stacked("e"), r.stacked("nu")
    print(f"{law}: |e| {np.linalg.norm(e[0]):.3f} -> {np.linalg.norm(e[-1]):.2e}")
    assert len(r.t) == 6001
    assert np.abs(e[-1]).max() < 2e-3 and np.abs(nu[-1]).max() < 2e-3


class ArduSubNoI(ArduSub):
    I_RATIO = np.zeros(6)


class FossenNoI(FossenPID):
    def reset(self, model, adaptive=True):
        super().reset(model, adaptive)
        self.Ki = np.zeros(6)


@pytest.mark.parametrize("law, without", [(ArduSub, ArduSubNoI), (FossenPID, FossenNoI)])
def test_the_integral_removes_a_constant_offset(runner, law, without):
    """At rest in a constant current the drag is a constant force: the integral removes the
    position offset it causes; the same law without its integral keeps it."""
    cfg = SimConfig(duration=120.0, current=CURRENT)
    with_i = runner.run(law(), SCENARIOS["station"], cfg).stacked("e")[-1]
    without_i = runner.run(without(), SCENARIOS["station"], cfg).stacked("e")[-1]
    print(f"{law.name}: final |e| with integral {np.linalg.norm(with_i):.2e}, without "
          f"{np.linalg.norm(without_i):.2e}")
    assert np.linalg.norm(without_i[:3]) > 0.01
    assert np.linalg.norm(with_i[:3]) < 0.02 * np.linalg.norm(without_i[:3])


def test_the_sliding_mode_robust_term_shrinks_a_constant_offset(runner):
    """uuv_simulator's sliding mode has no integral (its default): in a constant current its
    offset stays; a robust term larger than the disturbance (rho = 10 % of the thrusters' reach,
    ~8.6 N in surge against ~3 N of drag) holds s inside the boundary layer 1/c and the offset
    shrinks to a small fraction."""
    cfg = SimConfig(duration=60.0, current=CURRENT)
    e_rho = runner.run(SlidingMode(rho_frac=0.1), SCENARIOS["station"], cfg).stacked("e")[-1]
    e_none = runner.run(SlidingMode(rho_frac=0.0), SCENARIOS["station"], cfg).stacked("e")[-1]
    print(f"smc: final position offset with rho {np.linalg.norm(e_rho[:3]):.3f} m, without "
          f"{np.linalg.norm(e_none[:3]):.3f} m")
    assert np.linalg.norm(e_none[:3]) > 0.1
    assert np.linalg.norm(e_rho[:3]) < 0.1 * np.linalg.norm(e_none[:3])


def test_ac_pid_integrator_anti_windup():
    """AC_PID: the integrator is clamped to +-IMAX and, while the output is limited, may only
    shrink."""
    pid = PID([1.0], [10.0], [0.0], [0.5], [0.0], [0.0], 0.01)
    for _ in range(100):
        pid.update([1.0], limited=True)
    assert pid.integrator[0] == 0.0                    # limited from the start: no growth
    for _ in range(1000):
        pid.update([1.0], limited=False)
    assert pid.integrator[0] == pytest.approx(0.5)     # clamped at IMAX
    pid.update([-1.0], limited=True)
    assert pid.integrator[0] == pytest.approx(0.4)     # limited, but shrinking is allowed


def test_the_loop_crossover_matches_the_analytic_one(runner):
    """The tuning's bandwidth measure (the loop opened at the plant input, linearised about hover)
    against the continuous-time loop of Fossen's PID in surge and sway, L(s) = (K_d s + K_p +
    K_i / s) / (M s^2 + D_L s): the crossovers agree within the discretisation."""
    law = FossenPID(wn_lin=1.0, wn_rot=4.0, zeta=1.0)
    numeric = tuning.law_bandwidth(runner, law)
    M = np.array([19.86, 20.62])                        # m + MA (bluerov2_heavy)
    D = np.array([13.7, 0.0])
    w = np.logspace(-2, 2, 20001)
    for i in range(2):
        s = 1j * w
        L = (2 * M[i] * s + M[i] + M[i] / 10 / s) / (M[i] * s ** 2 + D[i] * s)
        analytic = w[np.nonzero(np.abs(L) >= 1)[0][-1]]
        print(f"DOF {i}: numeric {numeric[i]:.3f}, analytic {analytic:.3f} rad/s")
        assert numeric[i] == pytest.approx(analytic, rel=0.03)


def test_nelder_mead_finds_a_minimum():
    x, fx, evals = tuning.nelder_mead(lambda v: (v[0] - 1) ** 2 + 3 * (v[1] + 2) ** 2 + 0.5,
                                      [0.0, 0.0], max_evals=200)
    assert np.allclose(x, [1, -2], atol=1e-3) and fx == pytest.approx(0.5, abs=1e-5)


def test_the_frozen_gains_are_within_the_limits(runner):
    """The committed tuning result: every law of the default vehicle tuned, inside the bandwidth
    limits (recomputed here for the baselines), with its command recorded."""
    entry = tuning.read_tuned()["bluerov2_heavy"]
    assert set(entry["laws"]) == {"paper", "ardusub", "fossen", "smc"}
    assert entry["command"].startswith("uvac compare bluerov2_heavy --tune")
    for name, cls in BASELINES.items():
        bw = tuning.law_bandwidth(runner, cls(**entry["laws"][name]["gains"]))
        assert np.all(bw <= tuning.BANDWIDTH_LIMIT), (name, bw)
        assert np.allclose(bw, entry["laws"][name]["bandwidth"], atol=1e-3)


def test_compare_command_short_run(tmp_path):
    out = tmp_path / "cmp"
    assert main(["compare", "--duration-scale", "0.04", "--campaign", "2", "--workers", "2",
                 "--out", str(out)]) == 0
    text = (out / "compare.md").read_text()
    for label in ("paper (adaptive)", "paper (no adaptation)", "ArduSub cascade PID",
                  "Fossen nonlinear PID", "sliding mode (uuv_simulator)", "Campaign"):
        assert label in text
    assert text.count("| 30 % error + current |") == 10
    assert "## mission: the 4.8 s main mission" in text          # 120 s x 0.04, as flown
    assert "thrust lag 0.02 s (the spec's time_constant)" in text
    for name in ("compare.png", "compare_campaign.png"):
        assert (out / name).stat().st_size > 10_000


@pytest.mark.parametrize("argv", [["--campaign", "0"], ["--duration-scale", "2"],
                                  ["--tune", "--laws", "pid"]])
def test_compare_bad_arguments_exit_2(argv, tmp_path):
    assert main(["compare", "--out", str(tmp_path)] + argv) == 2


def test_a_user_vehicle_flies_the_paper_law_with_its_own_weights(tmp_path):
    """No frozen gains of its own: the paper's law is its own [control] (the folder as generated),
    not the default vehicle's tuned weights."""
    import tomllib

    from codegen import spec as specmod
    from codegen.sim.compare import contenders
    from codegen.spec import dump_toml

    data = tomllib.loads(specmod.resolve("bluerov2_heavy").read_text())
    data["vehicle"]["name"] = "my_rov"
    data["control"]["R"] = 0.37
    path = tmp_path / "my_rov.toml"
    path.write_text(dump_toml(data))
    spec = specmod.load_spec(path)
    c = contenders(spec, tmp_path / "gen", tmp_path / "out")
    assert c.paper_dir == tmp_path / "gen" and c.source == "bluerov2_heavy"
    assert c.gains["paper"]["r"] == [0.37] * 6
