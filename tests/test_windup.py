"""Adaptation that does not wind up (docs/controller.md, "Adaptation and saturation").

On a tick the thrusters did not deliver tau (a healthy thruster at a limit, or a failed one) the
loop scales the adaptation rate (27) by k: 0 with ``anti_windup = "freeze"`` (the default), the
delivered fraction with ``"scale"``, 1 with ``"off"`` (the paper's law on every tick).

* the C loop equals the oracle's tick, tick by tick, in each mode, on saturated ticks and with a
  failed thruster;
* a vehicle whose thrusters saturate for more than 20 s of the main mission (the default vehicle
  with its thrust limits cut to 12 N): the estimates' drift over the saturated ticks drops at
  least 5x against the paper's law;
* a bad value is refused by init() with the field and the rule.
"""

from __future__ import annotations

import numpy as np
import pytest

from codegen import spec as specmod
from codegen.bindings.loop import LoopLibrary
from codegen.facts import FLAG_SATURATED, FLAG_THRUSTER_FAILED
from codegen.oracle import OracleLoop, folder_setup
from codegen.sim.mission import MISSION
from codegen.sim.simulator import SCENARIOS, SimConfig, Simulator
from codegen.verify.generation import generate

WEAK_THRUST = 12.0     # N: the default vehicle's 30.4 N limits cut so that the mission saturates
MODES = ("off", "scale", "freeze")


def weak_spec_text() -> str:
    text = specmod.resolve(specmod.DEFAULT_VEHICLE).read_text()
    assert text.count("thrust_max = 30.4") == 8 and text.count("thrust_min = -30.4") == 8
    return (text.replace("thrust_max = 30.4", f"thrust_max = {WEAK_THRUST}")
            .replace("thrust_min = -30.4", f"thrust_min = -{WEAK_THRUST}")
            .replace(f'name = "{specmod.DEFAULT_VEHICLE}"', 'name = "bh_weak"', 1))


@pytest.fixture(scope="module")
def weak_dir(tmp_path_factory):
    root = tmp_path_factory.mktemp("weak")
    path = root / "bh_weak.toml"
    path.write_text(weak_spec_text())
    generate(specmod.load_spec(path), root / "bh_weak")
    return root / "bh_weak"


@pytest.fixture(scope="module")
def missions(weak_dir):
    """The main mission (30 % parameter error, current) of the weak vehicle in each mode."""
    sim = Simulator(weak_dir)
    lp = sim.loop()
    plain = lp.config
    out = {}
    for mode in MODES:
        lp.config = lambda mode=mode, **kw: plain(anti_windup=mode, **kw)
        cfg = SimConfig(duration=MISSION["duration"], param_error=MISSION["param_error"],
                        current=np.array(MISSION["current"]))
        out[mode] = sim.run(SCENARIOS["mission"], cfg, engine="c")
    lp.config = plain
    return sim, out


def saturated_drift(sim, result) -> tuple[float, float]:
    """(seconds saturated, the estimates' drift over the saturated ticks): the sum over those
    ticks of |theta_hat(k+1) - theta_hat(k)| / size over the adapted parameters."""
    est = result.estimates(sim.control)
    th = np.column_stack([v for _, _, v in est])
    size = np.array([p["scale"] for _, p, _ in est])
    sat = (result["flags"].astype(int) & FLAG_SATURATED) != 0
    step = np.abs(np.diff(th, axis=0)) / size
    return float(sat.sum() * sim.control["period"]), float(step[sat[:-1]].sum())


def test_the_weak_vehicle_saturates_long_enough(missions):
    sim, runs = missions
    for mode, r in runs.items():
        seconds, _ = saturated_drift(sim, r)
        print(f"{mode}: saturated {seconds:.2f} s")
        assert seconds >= 20.0


def test_drift_over_saturated_spans_drops_fivefold(missions):
    sim, runs = missions
    drift = {mode: saturated_drift(sim, r)[1] for mode, r in runs.items()}
    rms = {mode: r.rms_error()[0] for mode, r in runs.items()}
    print("drift over the saturated ticks: " + ", ".join(f"{m} {d:.3f}" for m, d in drift.items())
          + "; RMS |e|: " + ", ".join(f"{m} {v:.4f}" for m, v in rms.items()))
    assert drift["off"] > 1.0                      # the paper's law does wind up here
    assert drift["freeze"] * 5.0 <= drift["off"]   # the acceptance: at least 5x less
    assert drift["scale"] < drift["off"]
    # tracking is not traded away for it
    assert rms["freeze"] <= 1.1 * rms["off"]


def _saturating_inputs(n: int, seed: int = 5):
    """Measurements and set-points that drive the thrusters to their limits: set-points 3-4 m
    and 1 rad away, the vehicle moving."""
    rng = np.random.default_rng(seed)
    rows = []
    for k in range(n):
        eta = np.r_[rng.normal(0, 0.3, 3) + [0, 0, 2.0], rng.normal(0, 0.05, 2), rng.normal(0, 0.3)]
        nu = rng.normal(0, 0.2, 6)
        x_d = np.array([4.0, -3.0, 4.0, 0.0, 0.0, 1.0]) if (k // 40) % 2 == 0 else \
            np.array([-3.0, 3.0, 1.0, 0.0, 0.0, -1.0])
        rows.append((eta, nu, x_d))
    return rows


@pytest.mark.parametrize("mode", MODES)
def test_loop_equals_oracle_on_saturated_ticks(weak_dir, mode):
    """The C loop against the oracle's tick with each anti_windup mode, 200 ticks, thruster 2
    reported failed from tick 120 to 160: tau, thrusts, estimates and flags."""
    lp = LoopLibrary(weak_dir, "double")
    th0 = np.array([p["nominal"] for p in lp.manifest["control"]["theta_b"]]) * 1.3
    state = lp.new_state(lp.config(anti_windup=mode, start_at_setpoint=1, theta_hat0=th0))
    oracle = OracleLoop(folder_setup(weak_dir), {"anti_windup": mode, "start_at_setpoint": True,
                                                  "theta_hat0": th0})
    saturated = failed_ticks = 0
    for k, (eta, nu, x_d) in enumerate(_saturating_inputs(200)):
        failed = 1 << 2 if 120 <= k < 160 else 0
        c = lp.step(state, eta, nu, x_d, failed)
        o = oracle.step(eta, nu, x_d, failed)
        assert c["flags"] == o["flags"], k
        saturated += bool(c["flags"] & FLAG_SATURATED)
        failed_ticks += bool(c["flags"] & FLAG_THRUSTER_FAILED)
        scale = 1.0 + np.abs(o["tau"]).max()
        assert np.abs(c["tau"] - o["tau"]).max() <= 1e-8 * scale, k
        assert np.abs(c["f"] - o["f"]).max() <= 1e-7 * max(1.0, np.abs(o["f"]).max()), k
        th_c = np.array(state.theta_hat[:])
        assert np.allclose(th_c, oracle.theta_hat, rtol=1e-9, atol=1e-12), k
    assert saturated >= 100 and failed_ticks == 40


def test_freeze_leaves_the_estimates_on_saturated_ticks(weak_dir):
    """Freeze: a saturated tick leaves theta_hat exactly where it was; an unsaturated tick moves
    it by the paper's law (k = 1: the same step as with anti_windup off)."""
    lp = LoopLibrary(weak_dir, "double")
    th0 = np.array([p["nominal"] for p in lp.manifest["control"]["theta_b"]]) * 1.3
    frozen = lp.new_state(lp.config(anti_windup="freeze", start_at_setpoint=1, theta_hat0=th0))
    plain = lp.new_state(lp.config(anti_windup="off", start_at_setpoint=1, theta_hat0=th0))
    eta = np.r_[0, 0, 2.0, 0, 0, 0]
    # fast: the feedback asks beyond the 12 N limits (saturated); slow: delivered
    for nu, expect_saturated in ((np.r_[1.5, -1.5, 1.0, 0, 0, 0.8], True),
                                 (np.r_[0.02, 0, 0, 0, 0, 0.01], False)):
        lp.step(frozen, eta, np.zeros(6), eta, 0)     # started, reference at rest
        lp.step(plain, eta, np.zeros(6), eta, 0)
        for st in (frozen, plain):                    # from the same estimates
            st.theta_hat[:] = list(th0)
        out = lp.step(frozen, eta, nu, eta, 0)
        lp.step(plain, eta, nu, eta, 0)
        assert bool(out["flags"] & FLAG_SATURATED) == expect_saturated
        if expect_saturated:
            assert np.array_equal(np.array(frozen.theta_hat[:]), th0)
            assert not np.array_equal(np.array(plain.theta_hat[:]), th0)
        else:
            assert not np.array_equal(np.array(frozen.theta_hat[:]), th0)
            assert np.array_equal(np.array(frozen.theta_hat[:]), np.array(plain.theta_hat[:]))


def test_init_refuses_an_unknown_mode(weak_dir):
    lp = LoopLibrary(weak_dir, "double")
    with pytest.raises(Exception, match="anti_windup: must be UVAC_WINDUP_OFF"):
        lp.new_state(lp.config(anti_windup=3))
    with pytest.raises(ValueError, match="anti_windup must be"):
        OracleLoop(folder_setup(weak_dir), {"anti_windup": "sometimes"})
