"""`uvac identify` (docs/identify.md): the regressor against the oracle's dynamics, the estimates
against the plant a SIL run flew, the spec written back, and every bad log refused."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import pytest

from codegen import oracle
from codegen.cli.main import main
from codegen.identify.estimate import Settings, identify, lagged_thrust
from codegen.identify import thrust
from codegen.identify.logs import read_log
from codegen.identify.regressor import regressor
from codegen.identify.specs import identified, perturbed
from codegen.model.parameters import theta_layout
from codegen.sim.mission import MISSION
from codegen.sim.results import SimConfig
from codegen.sim.scenarios import SIM_SCENARIOS
from codegen.sim.simulator import Simulator
from codegen.spec import load_spec

NOISE = (0.02, 0.005, 0.02, 0.005)       # the documented noise (docs/simulation.md)
LAG = 0.1
ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def rig(tmp_path_factory):
    """A plant 30 % off bluerov2, the excitation run against it (300 s, noise, lag, current) and
    its CSV."""
    d = tmp_path_factory.mktemp("identify")
    spec = load_spec("bluerov2")
    plant_path = d / "plant.toml"
    plant_path.write_text(perturbed(spec, 0.3, seed=1))
    plant = load_spec(plant_path)
    sim = Simulator(ROOT / "generated" / "bluerov2")
    cfg = SimConfig(duration=300.0, adaptive=False, current=np.array(MISSION["current"]),
                    thrust_lag=LAG, noise=NOISE, plant_theta=theta_layout(plant).nominal)
    run = sim.run(SIM_SCENARIOS["excite"], cfg)
    run.write_csv(d / "excite.csv")
    return dict(dir=d, spec=spec, plant=plant, plant_path=plant_path, run=run,
                csv=d / "excite.csv", reg=regressor(spec))


def _settings(**kw):
    return Settings(**{"thrust_lag": [LAG] * 6, **kw})


def _truth(rig):
    reg = rig["reg"]
    return reg.model.base.P[:len(reg.names)] @ theta_layout(rig["plant"]).nominal


def test_regressor_is_the_oracles_dynamics(rig):
    """Y_b(eta, nu, nu_dot) theta_b + Delta = the oracle's inverse dynamics of the plant, at random
    states with a current (the oracle reads the plant's spec on its own)."""
    reg, rng = rig["reg"], np.random.default_rng(3)
    vehicle = oracle.read_vehicle(rig["plant_path"])
    names = [p.name for p in theta_layout(rig["plant"]).parameters]
    params = oracle.unpack_theta(oracle.theta_nominal(vehicle, names), names)
    truth = _truth(rig)
    eta, nu, nu_dot = (rng.normal(0, 0.5, (20, 6)) for _ in range(3))
    nu_c = np.zeros((20, 6))
    nu_c[:, :3] = rng.normal(0, 0.2, (20, 3))
    nu_r = nu - nu_c
    nu_r_dot = nu_dot - np.array([oracle.nu_c_dot(a, c) for a, c in zip(nu, nu_c)])
    nz, delta = reg.evaluate(eta, nu_r, nu_r_dot, nu)
    ours = reg.dense(nz) @ truth + delta
    theirs = np.array([oracle.inverse_dynamics(*x, params) for x in zip(eta, nu, nu_dot, nu_c)])
    # Delta is taken at the spec's rigid body, the plant's differs: only the current's share
    share = np.abs(theirs).max()
    assert np.abs(ours - theirs).max() < 0.05 * share
    nz, delta = reg.evaluate(eta, nu, nu_dot, nu)          # no current: exact
    assert np.abs(delta).max() == 0.0
    exact = np.array([oracle.inverse_dynamics(*x, np.zeros(6), params) for x in zip(eta, nu, nu_dot)])
    assert np.abs(reg.dense(nz) @ truth - exact).max() < 1e-9 * share


def test_lagged_thrust_is_the_plants(rig):
    """The thrust from the logged commands through F(n) and the lag is the SIL plant's own
    (the log's thrust_* columns), to the log's 9 digits."""
    run, spec = rig["run"], rig["spec"]
    n = np.column_stack([run[f"n_{t.name}"] for t in spec.thrusters])
    f = lagged_thrust(run.t, run.t, thrust.from_commands(n, spec.thrusters), [LAG] * 6)
    actual = np.column_stack([run[f"thrust_{t.name}"] for t in spec.thrusters])
    assert np.abs(f - actual).max() < 1e-6 * max(1.0, np.abs(actual).max())


def test_excited_parameters_within_5_percent(rig):
    """The acceptance: every parameter reported as excited within 5 % of the plant's value (of
    its size where the value is 0), the others named and left at the prior; the current too."""
    log = read_log(rig["csv"], rig["spec"])
    res = identify(rig["reg"], log, rig["spec"], _settings())
    truth = _truth(rig)
    err = np.abs(res.estimate - truth) / np.maximum(np.abs(truth), res.size)
    bad = [(n, f"{e:.1%}") for n, e, x in zip(res.names, err, res.excited) if x and e > 0.05]
    assert not bad
    assert res.excited.sum() >= 18          # the run excites most of them
    assert np.array_equal(res.estimate[~res.excited], res.prior[~res.excited])
    assert np.abs(res.current - MISSION["current"]).max() < 0.01
    for name in ("M_11", "M_22", "M_33", "DL_1", "DL_6", "DQ_3", "W_minus_B", "zgW_minus_zbB"):
        assert res.excited[res.names.index(name)], name


def test_ignoring_the_lag_is_worse(rig):
    """The lag matters: identified as if the thrust were instantaneous, the estimates miss."""
    log = read_log(rig["csv"], rig["spec"])
    res = identify(rig["reg"], log, rig["spec"], _settings(thrust_lag=[0.0] * 6))
    truth = _truth(rig)
    err = np.abs(res.estimate - truth) / np.maximum(np.abs(truth), res.size)
    assert max(e for e, x in zip(err, res.excited) if x) > 0.05


def test_written_spec_holds_the_estimates(rig, tmp_path):
    """The new spec, read back, has theta_b = the estimates (excited) and the prior (the rest)."""
    log = read_log(rig["csv"], rig["spec"])
    res = identify(rig["reg"], log, rig["spec"], _settings())
    text, notes = identified(rig["spec"], res)
    path = tmp_path / "new.toml"
    path.write_text(text)
    new = load_spec(path)
    reg = rig["reg"]
    back = reg.model.base.P[:len(reg.names)] @ theta_layout(new).nominal
    want = np.where(res.excited, res.estimate, res.prior)
    assert np.abs(back - want).max() < 1e-9 * np.abs(want).max()
    assert any(n.startswith("damping.linear") for n in notes)


def _rewrite(src: Path, dst: Path, edit) -> Path:
    rows = list(csv.reader(open(src)))
    rows = edit(rows)
    with open(dst, "w", newline="") as fh:
        csv.writer(fh).writerows(rows)
    return dst


def test_bad_logs(rig, tmp_path, capsys):
    """Each bad log: one clear error (exit 2) and nothing written; NaN rows a warning."""
    out = tmp_path / "new.toml"
    cases = {
        "no nu": (lambda r: [[v for v, h in zip(row, r[0]) if not h.startswith(("nu_", "nu"))]
                             for row in r], "no body velocity columns"),
        "another vehicle": (lambda r: [row + ["0"] for row in [r[0] + ["n_T7"]] + r[1:]],
                            "a log of another vehicle"),
        "too short": (lambda r: r[:600], "too short"),
        "quiet": (lambda r: r[:1] + r[1:2000], "excite none"),
    }
    for label, (edit, message) in cases.items():
        log = _rewrite(rig["csv"], tmp_path / f"{label}.csv", edit)
        code = main(["identify", "bluerov2", str(log), "-o", str(out), "--thrust-lag", "0.1"])
        err = capsys.readouterr().err
        assert code == 2 and message in err, (label, err)
        assert not any(tmp_path.glob("new*")) and not any(tmp_path.glob(".new*"))
    col = None

    def nan_rows(r):
        nonlocal col
        col = r[0].index("nu_meas_2")
        for row in r[15000:15010]:
            row[col] = "nan"
        return r
    log = _rewrite(rig["csv"], tmp_path / "nan.csv", nan_rows)
    code = main(["identify", "bluerov2", str(log), "-o", str(out), "--thrust-lag", "0.1"])
    captured = capsys.readouterr()
    assert code == 0 and "10 row(s) with NaN" in captured.err
    assert out.exists() and "uvac identify" in out.read_text()


def test_cli_writes_spec_and_report(rig, tmp_path, capsys):
    out = tmp_path / "id.toml"
    assert main(["identify", "bluerov2", str(rig["csv"]), "-o", str(out), "--thrust-lag", "0.1",
                 "--name", "rov_id"]) == 0
    text = capsys.readouterr().out
    assert "Not excited (kept at the prior)" in text and "condition number" in text
    new = load_spec(out)
    assert new.name == "rov_id"
    assert "# Changed entries" in out.read_text() and out.with_suffix(".md").exists()
    assert out.with_suffix(".png").stat().st_size > 10_000


def _tlog_of(run, spec, path: Path, seed: int = 5) -> Path:
    """A tlog as the bridge records it, from a SIL run: the state pair every other tick (50 Hz)
    with the run's measured state, RC_CHANNELS_OVERRIDE every tick with the pulses of its
    commands, on a clock jittered by up to 2 ms."""
    import struct

    from pymavlink.dialects.v20 import ardupilotmega as mavlink

    from codegen.fly.pwm import channel_values, commands_to_pwm
    from codegen.identify.logs import rotations_to_body
    from codegen.oracle import euler_to_quat

    mav = mavlink.MAVLink(None, srcSystem=1, srcComponent=1)
    rng = np.random.default_rng(seed)
    eta = np.column_stack([run[f"eta_meas_{i}"] for i in range(6)])
    nu = np.column_stack([run[f"nu_meas_{i}"] for i in range(6)])
    n = np.column_stack([run[f"n_{t.name}"] for t in spec.thrusters])
    R = rotations_to_body(eta).transpose(0, 2, 1)
    with open(path, "wb") as fh:
        for k, t in enumerate(run.t):
            stamp = 1000.0 + t + rng.uniform(0, 0.002)
            if k % 2 == 0:
                ms = int(round(t * 1000))
                q = euler_to_quat(*eta[k, 3:])
                v = R[k] @ nu[k, :3]
                for msg in (mav.attitude_quaternion_encode(ms, *q, *nu[k, 3:]),
                            mav.local_position_ned_encode(ms, *eta[k, :3], *v)):
                    fh.write(struct.pack(">Q", int(stamp * 1e6)) + msg.pack(mav))
            pulses = channel_values(commands_to_pwm(n[k], spec.pwm), spec.pwm)
            msg = mav.rc_channels_override_encode(1, 1, *pulses)
            fh.write(struct.pack(">Q", int((stamp + 0.001) * 1e6)) + msg.pack(mav))
    return path


def test_tlog_identifies_alike(rig, tmp_path):
    """The same run as the bridge's tlog (50 Hz states, pulses, a jittered clock): the same
    acceptance, every excited parameter within 5 %."""
    path = _tlog_of(rig["run"], rig["spec"], tmp_path / "run.tlog")
    log = read_log(path, rig["spec"])
    assert any("resampled" in w for w in log.warnings)
    res = identify(rig["reg"], log, rig["spec"], _settings())
    truth = _truth(rig)
    err = np.abs(res.estimate - truth) / np.maximum(np.abs(truth), res.size)
    bad = [(n, f"{e:.1%}") for n, e, x in zip(res.names, err, res.excited) if x and e > 0.05]
    assert not bad
    assert res.excited.sum() >= 15


def test_a_flight_through_mavlink_identifies(rig, tmp_path):
    """The acceptance's tlog: 300 s of the excitation run flown by `uvac fly` (the original
    folder) against `uvac sim-vehicle` (the plant 30 % off, lag 0.1 s, noise, the mission's
    current), two processes over UDP; its tlog and its CSV each identify every excited
    parameter within 5 % (slow: tests/conftest.py SLOW)."""
    from fly_rig import Flight

    from codegen.verify.generation import generate

    fly = "\n[fly]\nesc_arming_hold = 2.0\nstale_periods = 10\noverrun_periods = 5.0\n"
    spec = rig["spec"]
    own = tmp_path / "own.toml"
    own.write_text(spec.source + fly)
    plant = tmp_path / "plant.toml"
    plant.write_text(perturbed(spec, 0.3, seed=1, thrust_lag=LAG) + fly)
    gens = {}
    for path in (own, plant):
        gens[path] = tmp_path / path.stem
        generate(load_spec(path), gens[path])
        Simulator(gens[path])
    flight = Flight(tmp_path, gens[plant])
    current = ",".join(f"{v:g}" for v in MISSION["current"])
    try:
        flight.start_vehicle("--current", current, "--noise", ",".join(map(str, NOISE)),
                             duration=400)
        flight.gen = gens[own]
        flight.start_bridge("--scenario", "excite", "--no-adaptive", duration=300)
        assert flight.wait_bridge(420) == 0, flight.output("bridge")
    finally:
        flight.close()
    truth = _truth(rig)
    own_spec = load_spec(own)
    for path in (flight.tlog, flight.bridge_csv):
        res = identify(rig["reg"], read_log(path, own_spec), own_spec, _settings())
        err = np.abs(res.estimate - truth) / np.maximum(np.abs(truth), res.size)
        bad = [(n, f"{e:.1%}") for n, e, x in zip(res.names, err, res.excited) if x and e > 0.05]
        print(f"\n{path.name}: {res.excited.sum()} excited, worst "
              f"{max(e for e, x in zip(err, res.excited) if x):.2%}, current {res.current}")
        assert not bad, path.name
        assert res.excited.sum() >= 15


def test_identified_controller_flies_like_the_true_one(rig, tmp_path):
    """The acceptance's mission: controllers generated from the identified spec and from the
    plant's true parameters, flown non-adaptive on the main mission against the plant (lag,
    noise, the mission's current): RMS |e| of the identified one within 1.2x of the true one's.
    This vehicle's non-adaptive mission is not very sensitive to its parameters (the original
    spec, 30 % off, is 1.03x), so it must also beat the original spec's controller."""
    from codegen.sim.scenarios import SCENARIOS
    from codegen.verify.generation import generate

    log = read_log(rig["csv"], rig["spec"])
    res = identify(rig["reg"], log, rig["spec"], _settings())
    text, _ = identified(rig["spec"], res)
    new = tmp_path / "new.toml"
    new.write_text(text)
    cfg = SimConfig(duration=MISSION["duration"], adaptive=False, thrust_lag=LAG, noise=NOISE,
                    current=np.array(MISSION["current"]),
                    plant_theta=theta_layout(rig["plant"]).nominal)
    rms = {}
    for label, path in (("identified", new), ("true", rig["plant_path"])):
        gen = tmp_path / label
        generate(load_spec(path), gen)
        rms[label] = Simulator(gen).run(SCENARIOS["mission"], cfg).rms_error()[0]
    rms["original"] = Simulator(ROOT / "generated" / "bluerov2").run(
        SCENARIOS["mission"], cfg).rms_error()[0]
    assert rms["identified"] <= 1.2 * rms["true"], rms
    assert rms["identified"] < rms["original"], rms


def test_a_spec_with_integers_writes_back(rig, tmp_path):
    """A [fly] table's counts are integers: the spec is written from its own file, not from the
    canonical data (whose numbers are floats, refused there); found by the bench's flight."""
    path = tmp_path / "fly.toml"
    path.write_text(rig["spec"].source + "\n[fly]\nstale_periods = 10\n")
    spec = load_spec(path)
    res = identify(rig["reg"], read_log(rig["csv"], spec), spec, _settings())
    text, _ = identified(spec, res)
    assert "stale_periods = 10\n" in text
    assert "stale_periods = 10" in perturbed(spec, 0.3)
