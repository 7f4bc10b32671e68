"""Tests of the oracle of the embedded control tick (codegen/oracle/tick.py).

Judged against the mathematics: the allocation is checked as the solution of a constrained
least-norm problem (residual, closed form, optimality along the null space), the saturation by
its defining properties (limits, direction, tightness), the command inversion by F(F^-1(f)) = f
and monotonicity, the loop by its fixed point (at rest on the set point with the exact
parameters the law must return the restoring force g(eta), written out here by hand) and by the
fault / restart semantics of c_runtime/README.md. The manifests are generated fresh for each shipped vehicle.
"""

from __future__ import annotations

import copy
import dataclasses
import json
import math

import numpy as np
import pytest

from codegen import spec as specmod
from codegen.export.generate import render, write_files
from codegen.facts import (FAULT_INPUT, FAULT_INTERNAL, FAULT_PITCH, FAULT_RANGE,
                           FAULT_SETPOINT, FLAG_RECOVERED, FLAG_SAFE_OUTPUT, FLAG_SATURATED)
from codegen.oracle import (OracleLoop, adaptation, allocation_matrix, command, lyapunov,
                            min_norm_allocation, reference_step, replay, saturate, ssa, thrust)
from codegen.oracle import folder_setup, theta_values

VEHICLES = specmod.shipped_vehicles()
DOFS = ("surge", "sway", "heave", "roll", "pitch", "yaw")


@pytest.fixture(scope="module")
def generated(tmp_path_factory):
    """{vehicle: (manifest dict, ControllerSetup)}: generated from the shipped specs into a
    temporary folder; the setup is the oracle's own reading of the folder's spec.toml."""
    root = tmp_path_factory.mktemp("tick_manifests")
    out = {}
    for name in VEHICLES:
        spec = specmod.load_spec(name)
        write_files(render(spec), root / spec.name)
        out[name] = (json.loads((root / spec.name / "manifest.json").read_text()),
                     folder_setup(root / spec.name))
    return out


@pytest.fixture(params=VEHICLES)
def vehicle_name(request):
    return request.param


@pytest.fixture
def setup(vehicle_name, generated):
    return copy.deepcopy(generated[vehicle_name][1])


@pytest.fixture
def manifest(vehicle_name, generated):
    return copy.deepcopy(generated[vehicle_name][0])


def _dof_idx(setup):
    return list(setup.dofs)


def _skew(a):
    return np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])


def _weighted_pinv(B_S, w):
    W_inv = np.diag(1.0 / w)
    return W_inv @ B_S.T @ np.linalg.inv(B_S @ W_inv @ B_S.T)


# ---------------------------------------------------------------------------------------------
# Allocation matrix and allocation
# ---------------------------------------------------------------------------------------------

def test_allocation_matrix_columns_are_force_and_moment(setup, manifest):
    ths = setup.thrusters
    B = allocation_matrix(ths)
    assert B.shape == (6, len(ths))
    for i, t in enumerate(ths):
        d, r = np.array(t["direction"]), np.array(t["position"])
        assert np.allclose(B[:3, i], d, rtol=0, atol=1e-15)
        assert np.allclose(B[3:, i], _skew(r) @ d, rtol=0, atol=1e-15)
        # the moment of a force along d is perpendicular to d and to r
        assert abs(B[3:, i] @ d) < 1e-15 and abs(B[3:, i] @ r) < 1e-15
    # the generated constant (which the C uses) agrees with the independent computation
    assert np.max(np.abs(B - np.array(manifest["allocation"]["B"]))) <= 1e-15
    assert np.linalg.matrix_rank(B[_dof_idx(setup), :]) == len(_dof_idx(setup))


@pytest.mark.parametrize("weights", ["spec", "skewed"])
def test_unsaturated_allocation_is_the_minimum_weighted_norm_solution(setup, manifest, weights):
    B = allocation_matrix(setup.thrusters)
    S = _dof_idx(setup)
    m = B.shape[1]
    w = (np.array(setup.weights, float) if weights == "spec"
         else np.linspace(0.5, 3.0, m))
    B_S = B[S, :]
    U, sv, Vt = np.linalg.svd(B_S)
    N = Vt[len(S):].T                               # null space of B_S (m x (m - k))
    rng = np.random.default_rng(7)
    for scale in (1e-3, 1.0, 40.0):
        for _ in range(20):
            tau = scale * rng.standard_normal(6)
            f = min_norm_allocation(B, setup.dofs, w, tau)
            res = np.linalg.norm(B_S @ f - tau[S])
            assert res <= 1e-12 * np.linalg.norm(tau)
            closed = _weighted_pinv(B_S, w) @ tau[S]
            assert np.linalg.norm(f - closed) <= 1e-12 * np.linalg.norm(closed)
            # optimality: W f is orthogonal to the null space, every perturbation costs more
            cost = f @ (w * f)
            assert np.all(np.abs(N.T @ (w * f)) <= 1e-12 * np.linalg.norm(w * f))
            for _ in range(5):
                g = f + N @ (scale * 1e-3 * rng.standard_normal(N.shape[1]))
                assert g @ (w * g) > cost
    if weights == "spec":
        # and the generated T (the C's closed-form pseudo-inverse) matches the KKT route
        T = np.array(manifest["allocation"]["T"])
        for _ in range(10):
            tau = rng.standard_normal(6)
            f = min_norm_allocation(B, setup.dofs, w, tau)
            assert np.linalg.norm(T @ tau[S] - f) <= 1e-12 * np.linalg.norm(f)


def test_uncontrolled_dof_is_ignored_by_the_six_thruster_vehicle(generated):
    m = generated["bluerov2"][1]
    assert 4 not in m.dofs and len(m.thrusters) == 6
    B = allocation_matrix(m.thrusters)
    tau = np.array([3.0, -2.0, 5.0, 0.4, 0.0, -0.7])
    f0 = min_norm_allocation(B, m.dofs, m.weights, tau)
    tau[4] = 123.0
    f1 = min_norm_allocation(B, m.dofs, m.weights, tau)
    assert np.array_equal(f0, f1)
    # in the loop: a pitched vehicle needs a pitch moment that the allocation does not deliver
    loop = OracleLoop(m)
    eta = np.array([0.0, 0.0, 1.0, 0.0, 0.3, 0.0])
    out = loop.step(eta, np.zeros(6), eta)
    S = _dof_idx(m)
    assert abs(out["tau"][4]) > 0.1
    assert out["wrench_error"] <= 1e-12 * np.linalg.norm(out["tau"])
    assert np.linalg.norm(out["tau_achieved"][S] - out["tau"][S]) <= 1e-12 * np.linalg.norm(
        out["tau"])
    assert abs(out["tau_achieved"][4] - out["tau"][4]) > 0.1


# ---------------------------------------------------------------------------------------------
# Saturation
# ---------------------------------------------------------------------------------------------

def test_saturation_properties(setup):
    ths = setup.thrusters
    lo = np.array([t["thrust_min"] for t in ths])
    hi = np.array([t["thrust_max"] for t in ths])
    rng = np.random.default_rng(3)
    for spread in (0.5, 2.0, 10.0, 1e3):
        for _ in range(50):
            f = spread * hi * rng.uniform(-1, 1, len(ths))
            fs, s = saturate(f, lo, hi)
            assert 0 < s <= 1
            tol = 1e-14 * np.max(np.abs(hi))
            assert np.all(fs >= lo - tol) and np.all(fs <= hi + tol)
            assert np.array_equal(fs, s * f)                      # one scale: direction kept
            cos = fs @ f / (np.linalg.norm(fs) * np.linalg.norm(f))
            assert cos == pytest.approx(1.0, abs=1e-15)
            inside = np.all((f >= lo) & (f <= hi))
            if inside:
                assert s == 1.0 and np.array_equal(fs, f)
            else:
                # tight: the most violating thrust lands exactly on its limit
                ratios = np.where(fs > 0, fs / hi, fs / lo)
                assert s < 1 and np.max(ratios) == pytest.approx(1.0, abs=1e-14)


def test_saturation_asymmetric_limits():
    f = np.array([4.0, -6.0, 1.0])
    fs, s = saturate(f, [-3.0, -2.0, -1.0], [2.0, 5.0, 5.0])
    assert s == pytest.approx(1.0 / 3.0, rel=1e-15)        # -6 -> -2 is the binding ratio
    assert np.allclose(fs, f / 3.0, rtol=1e-15, atol=0)
    fs, s = saturate(f, [-10.0] * 3, [3.0, 10.0, 10.0])
    assert s == 0.75 and fs[0] == 3.0


# ---------------------------------------------------------------------------------------------
# Command inversion
# ---------------------------------------------------------------------------------------------

def _models(setup):
    seen = {}
    for t in setup.thrusters:
        seen.setdefault(t["model"]["name"], (t["model"], t["thrust_min"], t["thrust_max"]))
    return list(seen.values())


def test_command_inverts_the_thrust_curve(setup):
    for model, f_lo, f_hi in _models(setup):
        f = np.concatenate([np.linspace(f_lo, f_hi, 2001), [0.0, 1e-9, -1e-9, f_lo, f_hi]])
        n = command(model, f)
        assert np.all(n >= model["n_min"]) and np.all(n <= model["n_max"])
        err = np.abs(thrust(model, n) - f)
        assert err.max() <= 1e-12, model["name"]                 # N, over the whole range
        grid = np.sort(f)
        assert np.all(np.diff(command(model, grid)) >= 0)
        # the thrust curve itself is increasing on [n_min, n_max] and n = F^-1(F(n))
        ns = np.linspace(model["n_min"], model["n_max"], 4001)
        assert np.all(np.diff(thrust(model, ns)) > 0)
        back = command(model, thrust(model, ns))
        assert np.max(np.abs(back - ns)) <= 1e-12
        if model["kind"] == "quadratic":
            assert command(model, model["K"] * 0.25) == pytest.approx(0.5, rel=1e-15)


def test_thrust_formulas():
    quad = {"kind": "quadratic", "K": 40.0, "powers": [], "coefficients": [], "n_min": -1.0,
            "n_max": 1.0}
    assert thrust(quad, -0.5) == -10.0 and thrust(quad, 0.5) == 10.0
    poly = {"kind": "polynomial", "K": None, "powers": [3, 1], "coefficients": [2.0, 1.0],
            "n_min": -1.0, "n_max": 1.0}
    assert thrust(poly, 0.5) == 2.0 * 0.125 + 0.5
    # root of 2 n^3 + n = 1 (Cardano): n = 0.5897545123014...
    assert command(poly, 1.0) == pytest.approx(0.58975451230148, abs=1e-13)
    assert command(poly, 100.0) == 1.0 and command(poly, -100.0) == -1.0


# ---------------------------------------------------------------------------------------------
# The loop
# ---------------------------------------------------------------------------------------------

def _theta(setup):
    return theta_values(setup.vehicle)


def _g_by_hand(setup, eta):
    """Restoring force g(eta) of Fossen (2011) eq. (4.6), from the physical theta."""
    th = _theta(setup)
    WB = th["W_minus_B"]
    X, Y, Z = th["xgW_minus_xbB"], th["ygW_minus_ybB"], th["zgW_minus_zbB"]
    phi, tht = eta[3], eta[4]
    c, s = math.cos, math.sin
    return np.array([WB * s(tht), -WB * c(tht) * s(phi), -WB * c(tht) * c(phi),
                     -Y * c(tht) * c(phi) + Z * c(tht) * s(phi),
                     Z * s(tht) + X * c(tht) * c(phi),
                     -X * c(tht) * s(phi) - Y * s(tht)])


def _state(loop):
    return (loop.x_r.copy(), loop.xr_dot.copy(), loop.xr_ddot.copy(), loop.theta_hat.copy(),
            loop.started)


def _same_state(a, b):
    return all(np.array_equal(x, y) for x, y in zip(a[:4], b[:4])) and a[4] == b[4]


def test_equilibrium_returns_the_restoring_force(setup):
    loop = OracleLoop(setup)
    eta = np.array([1.0, -2.0, 3.0, 0.1, -0.2, 2.5])
    theta0 = loop.theta_hat.copy()
    S = _dof_idx(setup)
    g = _g_by_hand(setup, eta)
    for k in range(4):
        out = loop.step(eta, np.zeros(6), eta)
        assert np.all(np.abs(out["tau"] - g) <= 1e-12 * max(1.0, np.abs(g).max())), k
        assert np.array_equal(loop.theta_hat, theta0)
        assert np.array_equal(loop.x_r, eta) and np.array_equal(loop.xr_dot, np.zeros(6))
        assert out["V"] == 0.0 and out["L"] == 0.0 and out["sigma_norm"] == 0.0
        assert out["flags"] == (FLAG_RECOVERED if k == 0 else 0)
        assert out["scale"] == 1.0
        assert np.linalg.norm(out["tau_achieved"][S] - g[S]) <= 1e-12 * np.linalg.norm(g)
        for model, fi, ni in zip((t["model"] for t in setup.thrusters),
                                 out["f"], out["n"]):
            assert abs(thrust(model, ni) - fi) <= 1e-12 * 40


def test_nominal_theta_b_matches_physical_restoring_entries(setup, manifest):
    th = _theta(setup)
    tb = {p["name"]: p["nominal"] for p in manifest["control"]["theta_b"]}
    for k in ("W_minus_B", "xgW_minus_xbB", "ygW_minus_ybB", "zgW_minus_zbB"):
        assert tb[k] == pytest.approx(th[k], rel=1e-15, abs=1e-15)


def _moving_inputs():
    eta = np.array([0.5, -0.3, 2.0, 0.05, -0.1, 0.4])
    nu = np.array([0.2, -0.1, 0.05, 0.02, -0.03, 0.1])
    x_d = np.array([1.5, 0.5, 2.5, 0.0, 0.0, -2.8])
    return eta, nu, x_d


def test_regular_tick_takes_one_exact_reference_step_and_an_euler_update(setup):
    c = setup
    loop = OracleLoop(setup)
    eta, nu, x_d = _moving_inputs()
    loop.step(eta, nu, x_d)
    x_r, v, th = loop.x_r.copy(), loop.xr_dot.copy(), loop.theta_hat.copy()
    eta2 = eta + 0.01 * np.arange(6)
    out = loop.step(eta2, nu, x_d)
    assert not out["flags"] & FLAG_RECOVERED
    xn, vn, an = reference_step(c.omega, c.zeta, c.period, x_r, v, x_d)
    assert np.array_equal(loop.x_r, xn) and np.array_equal(loop.xr_dot, vn)
    assert np.array_equal(loop.xr_ddot, an)
    names, gamma = c.names, c.gamma
    bounds = {"lower": c.lower, "upper": c.upper} if c.projection else {}
    rate = adaptation(eta2, nu, xn, vn, an, th, names, c.t11, c.T12, gamma, **bounds)
    assert np.any(rate != 0)
    step = th + c.period * rate
    if c.projection:                              # Euler, then the clamp to the box
        step = np.minimum(np.maximum(step, c.lower), c.upper)
    assert np.allclose(loop.theta_hat, step, rtol=1e-15, atol=0)
    ly = lyapunov(eta2, nu, xn, vn, th, th, names, c.t11, c.T12, c.K, c.r, c.q1, c.q2, gamma)
    assert out["V"] == ly["V"] and out["L"] == ly["L"] and out["V"] > 0 and out["L"] > 0


def test_reference_start_wraps_the_yaw_set_point(setup):
    loop = OracleLoop(setup)
    eta = np.array([0.0, 0.0, 1.0, 0.0, 0.0, 3.0])
    x_d = np.array([1.0, 0.0, 1.0, 0.0, 0.0, -3.0])
    out = loop.step(eta, np.zeros(6), x_d)
    assert out["flags"] & FLAG_RECOVERED
    w = setup.omega
    assert np.array_equal(loop.x_r, eta) and np.array_equal(loop.xr_dot, np.zeros(6))
    assert loop.xr_ddot[0] == pytest.approx(w[0] ** 2 * 1.0, rel=1e-15)
    assert loop.xr_ddot[5] == pytest.approx(w[5] ** 2 * (2 * math.pi - 6.0), rel=1e-14)
    assert loop.xr_ddot[5] > 0                                  # the short way round
    # start at the set point: x_r = x_d, the law then only sees the tracking of x_d
    loop2 = OracleLoop(setup, {"start_at_setpoint": True})
    loop2.step(eta, np.zeros(6), x_d)
    assert np.array_equal(loop2.x_r, x_d)
    assert np.allclose(loop2.xr_ddot, 0.0, atol=1e-15)


FAULTS = {
    "nan_eta": (FAULT_INPUT, lambda e, n, d: (np.where(np.arange(6) == 2, np.nan, e), n, d)),
    "inf_nu": (FAULT_INPUT, lambda e, n, d: (e, np.where(np.arange(6) == 4, np.inf, n), d)),
    "nan_setpoint": (FAULT_SETPOINT, lambda e, n, d: (e, n, np.where(np.arange(6) == 5,
                                                                     np.nan, d))),
    "position": (FAULT_RANGE, lambda e, n, d: (e + np.array([0, -1001.0, 0, 0, 0, 0]), n, d)),
    "linear_speed": (FAULT_RANGE, lambda e, n, d: (e, n + np.array([5.1, 0, 0, 0, 0, 0]), d)),
    "angular_speed": (FAULT_RANGE, lambda e, n, d: (e, n - np.array([0, 0, 0, 0, 0, 5.2]), d)),
    "pitch_89deg": (FAULT_PITCH, lambda e, n, d: (np.where(np.arange(6) == 4,
                                                           math.radians(89.0), e), n, d)),
}


@pytest.mark.parametrize("safe", ["zero", "hold"])
@pytest.mark.parametrize("kind", sorted(FAULTS))
def test_fault_gives_safe_output_keeps_state_and_recovers_bumplessly(setup, kind, safe):
    loop = OracleLoop(setup, {"safe_output": safe, "start_at_setpoint": True})
    B = allocation_matrix(setup.thrusters)
    eta, nu, x_d = _moving_inputs()
    for _ in range(3):
        last = loop.step(eta, nu, x_d)
    assert last["flags"] & FAULT_INPUT == 0 and np.any(last["n"] != 0)
    before = _state(loop)
    bit, corrupt = FAULTS[kind]
    for _ in range(2):                                  # a fault lasting two ticks
        out = loop.step(*corrupt(eta, nu, x_d))
        assert out["flags"] == bit | FLAG_SAFE_OUTPUT
        assert _same_state(_state(loop), before)
        for key in ("tau", "tau_achieved", "f", "n"):
            assert np.all(np.isfinite(out[key]))
        assert np.array_equal(out["tau"], np.zeros(6))
        if safe == "zero":
            assert np.array_equal(out["f"], np.zeros(len(out["f"])))
            assert np.array_equal(out["n"], np.zeros(len(out["n"])))
            assert np.array_equal(out["tau_achieved"], np.zeros(6))
        else:
            assert np.array_equal(out["f"], last["f"]) and np.array_equal(out["n"], last["n"])
            assert np.allclose(out["tau_achieved"], B @ last["f"], rtol=0, atol=1e-13)
    # valid again, somewhere else: bumpless restart at eta (even with start_at_setpoint)
    eta2 = eta + np.array([0.3, -0.2, 0.1, 0.02, 0.01, 0.5])
    out = loop.step(eta2, nu, x_d)
    assert out["flags"] & ~FLAG_SATURATED == FLAG_RECOVERED
    assert np.array_equal(loop.x_r, eta2) and np.array_equal(loop.xr_dot, np.zeros(6))
    wd = x_d.copy()
    wd[5] = eta2[5] + ssa(x_d[5] - eta2[5])
    assert np.allclose(loop.xr_ddot, setup.omega ** 2 * (wd - eta2), rtol=1e-15,
                       atol=1e-15)
    assert not np.array_equal(loop.theta_hat, before[3])    # the restart tick adapts too
    # and the following tick is a regular one
    assert not loop.step(eta2, nu, x_d)["flags"] & FLAG_RECOVERED


def test_fault_before_the_first_valid_tick(setup):
    loop = OracleLoop(setup, {"start_at_setpoint": True})
    eta, nu, x_d = _moving_inputs()
    out = loop.step(eta, nu, x_d * np.nan)
    assert out["flags"] == FAULT_SETPOINT | FLAG_SAFE_OUTPUT and not loop.started
    out = loop.step(eta, nu, x_d)
    assert out["flags"] & FLAG_RECOVERED and loop.started
    assert np.array_equal(loop.x_r, x_d)            # the first valid tick uses the start rule


def test_combined_faults_and_limits_are_configurable(setup):
    eta, nu, x_d = _moving_inputs()
    loop = OracleLoop(setup)
    bad = eta.copy()
    bad[0] = np.nan
    assert loop.step(bad, nu, x_d * np.nan)["flags"] == (FAULT_INPUT | FAULT_SETPOINT
                                                         | FLAG_SAFE_OUTPUT)
    assert loop.step(eta, nu * 100, x_d)["flags"] == FAULT_RANGE | FLAG_SAFE_OUTPUT
    pitched = eta.copy()
    pitched[4] = -math.radians(85.0)
    assert loop.step(pitched, nu, x_d)["flags"] == FAULT_PITCH | FLAG_SAFE_OUTPUT
    wide = OracleLoop(setup, {"pitch_margin": math.radians(4.0), "max_linear_speed": 1e3,
                                 "max_angular_speed": 1e3, "max_position": 1e4})
    assert wide.step(pitched, nu, x_d)["flags"] & FLAG_SAFE_OUTPUT == 0
    far = eta + np.array([5000.0, 0, 0, 0, 0, 0])
    assert wide.step(far, nu * 100, x_d)["flags"] & FLAG_SAFE_OUTPUT == 0
    with pytest.raises(ValueError):
        OracleLoop(setup, {"safe_output": "coast"})
    with pytest.raises(ValueError):
        OracleLoop(setup, {"max_position": -1.0})


def test_internal_fault_on_non_finite_estimate(setup):
    loop = OracleLoop(setup, {"safe_output": "hold"})
    eta, nu, x_d = _moving_inputs()
    last = loop.step(eta, nu, x_d)
    loop.theta_hat = loop.theta_hat.copy()
    loop.theta_hat[0] = np.inf                      # M_11 = inf: tau is no longer finite
    before = _state(loop)
    out = loop.step(eta, nu, x_d)
    assert out["flags"] == FAULT_INTERNAL | FLAG_SAFE_OUTPUT
    assert _same_state(_state(loop), before)
    assert np.array_equal(out["n"], last["n"]) and np.all(np.isfinite(out["tau_achieved"]))


def test_saturation_in_the_loop(setup):
    loop = OracleLoop(setup, {"start_at_setpoint": True})
    eta = np.zeros(6)
    eta[2] = 1.0
    x_d = np.array([100.0, -80.0, 60.0, 0.0, 0.0, 0.0])
    out = loop.step(eta, np.zeros(6), x_d)
    ths = setup.thrusters
    assert out["flags"] & FLAG_SATURATED and 0 < out["scale"] < 1
    assert np.all(out["f"] <= np.array([t["thrust_max"] for t in ths]) * (1 + 1e-15))
    assert np.all(out["f"] >= np.array([t["thrust_min"] for t in ths]) * (1 + 1e-15))
    assert np.all(out["n"] <= [t["model"]["n_max"] for t in ths])
    assert np.all(out["n"] >= [t["model"]["n_min"] for t in ths])
    S = _dof_idx(setup)
    # uniform scaling: the achieved wrench is s * tau_S and the error is (1 - s) |tau_S|
    assert np.allclose(out["tau_achieved"][S], out["scale"] * out["tau"][S], rtol=0,
                       atol=1e-12 * np.linalg.norm(out["tau"]))
    assert out["wrench_error"] == pytest.approx((1 - out["scale"]) * np.linalg.norm(
        out["tau"][S]), rel=1e-10)


def test_projection_clamps_the_estimate(setup):
    lo, hi, gamma = setup.lower, setup.upper, setup.gamma
    m = dataclasses.replace(setup, projection=True, gamma=gamma * 1e6)  # one step overshoots
    # the far set-point saturates the thrusters: the paper's law adapts on those ticks too
    # (anti_windup "off"), else the default freeze would hold the estimates
    loop = OracleLoop(m, {"start_at_setpoint": True, "anti_windup": "off"})
    eta, nu, x_d = _moving_inputs()
    for _ in range(3):
        loop.step(eta, nu, x_d)
        assert np.all(loop.theta_hat >= lo) and np.all(loop.theta_hat <= hi)
    adapted = gamma > 0
    assert np.any((loop.theta_hat[adapted] == lo[adapted])
                  | (loop.theta_hat[adapted] == hi[adapted]))
    # without projection the same gains leave the box; without adaptation nothing moves
    m = dataclasses.replace(m, projection=False)
    free = OracleLoop(m, {"start_at_setpoint": True, "anti_windup": "off"})
    for _ in range(3):
        free.step(eta, nu, x_d)
    assert np.any((free.theta_hat < lo) | (free.theta_hat > hi))
    frozen = OracleLoop(m, {"adaptive": False})
    th0 = frozen.theta_hat.copy()
    for _ in range(3):
        frozen.step(eta, nu, x_d)
    assert np.array_equal(frozen.theta_hat, th0)


def test_replay_matches_step_by_step(setup):
    rng = np.random.default_rng(11)
    N = 12
    eta, nu, x_d = _moving_inputs()
    meas = np.tile(np.concatenate([eta, nu]), (N, 1)) + 0.01 * rng.standard_normal((N, 12))
    meas[4, 2] = np.nan                                  # one faulted tick
    sps = np.tile(x_d, (N, 1))
    cfg = {"safe_output": "hold"}
    rec = replay(setup, meas, sps, cfg)
    loop = OracleLoop(setup, cfg)
    for k in range(N):
        out = loop.step(meas[k, :6], meas[k, 6:], sps[k])
        for key, val in out.items():
            assert np.array_equal(rec[key][k], val), (k, key)
        assert np.array_equal(rec["theta_hat"][k], loop.theta_hat)
        assert np.array_equal(rec["x_r"][k], loop.x_r)
    assert rec["flags"][4] == FAULT_INPUT | FLAG_SAFE_OUTPUT
    assert rec["flags"][5] & FLAG_RECOVERED and rec["flags"][0] & FLAG_RECOVERED
    assert rec["f"].shape == (N, len(setup.thrusters))
