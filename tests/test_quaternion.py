"""The law with unit-quaternion attitude (control/attitude.py, the one law of control/law.py):
its Lyapunov identities (rung 3) at any attitude, pitch exactly +-90 deg and beyond, where the
Euler law is undefined; the reference on the sphere; and the generated folder.

dV/dt is forward AD (jtimes) of V along the closed-loop vector field of tests/test_theorems.py
(the plant with the true parameters, q_dot = 1/2 T(q) omega; tau = the law; the reference moving
on the sphere with its own rates). The law's s_q_dot is written in closed form, so a slip in it
breaks the identity.
"""

from __future__ import annotations

import json

import casadi as ca
import numpy as np
import pytest

from codegen import oracle, spec as specmod
from codegen.control import reference
from codegen.control.law import STATE, ControlModel
from test_theorems import closed_loop


def quaternion_spec(name: str):
    """A shipped vehicle with [control] attitude = "quaternion"."""
    import tomllib
    data = tomllib.loads(specmod.resolve(name).read_text())
    data["control"]["attitude"] = "quaternion"
    return specmod.parse_spec(data)


def _quat(phi, theta, psi):
    """Unit quaternion of the zyx Euler angles (the interface's conversion, written here)."""
    c, s = np.cos(0.5 * np.array([phi, theta, psi])), np.sin(0.5 * np.array([phi, theta, psi]))
    return np.array([c[0] * c[1] * c[2] + s[0] * s[1] * s[2], s[0] * c[1] * c[2] - c[0] * s[1] * s[2],
                     c[0] * s[1] * c[2] + s[0] * c[1] * s[2], c[0] * c[1] * s[2] - s[0] * s[1] * c[2]])


Q_R = slice(16, 20)   # q_r in the state [eta (7); nu; x_r (7); xr_dot; xr_ddot]


def _random_states(rng, n, cm, theta_hat_spread):
    """Attitudes everywhere: a quarter at pitch exactly +-90 deg, a quarter beyond (|pitch| up to
    180 deg), the rest uniform; the reference up to ~70 deg away, either quaternion sign."""
    for k in range(n):
        pitch = [rng.choice([-1, 1]) * np.pi / 2, rng.uniform(-np.pi, np.pi),
                 rng.uniform(-1.5, 1.5), rng.uniform(-np.pi, np.pi)][k % 4]
        q = _quat(rng.uniform(-np.pi, np.pi), pitch, rng.uniform(-np.pi, np.pi))
        q_r = _quat(*(np.array([0.0, pitch, 0.0]) + rng.normal(0, 0.4, 3)))
        q_r = q_r if k % 3 else -q_r
        th = cm.theta_b_nominal * (1 + theta_hat_spread * rng.uniform(-1, 1, len(cm.base.names)))
        bias = np.array([g == "bias" for g in cm.base.groups])
        th[bias] = theta_hat_spread * cm.scale[bias] * rng.uniform(-1, 1, bias.sum())
        yield np.r_[rng.normal(0, 2, 3), q, rng.normal(0, 0.5, 6), rng.normal(0, 2, 3), q_r,
                    rng.normal(0, 0.3, 6), rng.normal(0, 0.3, 6)], th


@pytest.fixture(scope="module", params=specmod.shipped_vehicles())
def cm(request):
    return ControlModel(quaternion_spec(request.param))


def test_state_layout_and_the_base_set_of_the_euler_law(cm):
    """Poses of 7 numbers; the base parameters are the Euler law's (theta_hat means the same)."""
    assert sum(cm.sym[k].shape[0] for k in STATE) == 32
    euler = ControlModel(specmod.load_spec(cm.spec.name))
    assert cm.base.names == euler.base.names and np.array_equal(cm.base.P, euler.base.P)


def test_dV_dt_equals_minus_L_at_any_attitude(cm):
    """Exact parameters, no adaptation: dV/dt = -L_q at 1,000 states, pitch +-90 deg included."""
    theta_hat = ca.SX.sym("theta_hat", len(cm.base.names))
    state, rhs = closed_loop(cm, theta_hat, adapt=False)
    V, L, _ = cm.lyapunov(theta_hat, theta_hat)
    f = ca.Function("f", [state], [ca.jtimes(V, state, rhs), L, V])
    worst = 0.0
    for x, _ in _random_states(np.random.default_rng(1), 1000, cm, 0.0):
        dV, L_val, V_val = (float(v) for v in f(np.r_[x, cm.theta_b_nominal]))
        assert L_val > 0 and V_val > 0
        worst = max(worst, abs(dV + L_val) / L_val)
    print(f"{cm.spec.name}: max |dV/dt + L_q| / L_q = {worst:.2e}")
    assert worst <= 1e-12


def test_dVe_dt_equals_minus_L_with_adaptation(cm):
    """Wrong estimates (+-30 %, a bias estimate), the adaptive law (27) with the quaternion
    regressor: dV_e/dt = -L_q with V_e at the true parameters, at any attitude."""
    theta_hat = ca.SX.sym("theta_hat", len(cm.base.names))
    state, rhs = closed_loop(cm, theta_hat, adapt=True)
    _, L, V_e = cm.lyapunov(ca.DM(cm.theta_b_nominal), theta_hat)
    f = ca.Function("f", [state], [ca.jtimes(V_e, state, rhs), L])
    worst = 0.0
    for x, th in _random_states(np.random.default_rng(2), 1000, cm, 0.3):
        dVe, L_val = (float(v) for v in f(np.r_[x, th]))
        worst = max(worst, abs(dVe + L_val) / L_val)
    print(f"{cm.spec.name}: max |dV_e/dt + L_q| / L_q = {worst:.2e}")
    assert worst <= 1e-12


def _law(cm):
    theta_hat = ca.SX.sym("theta_hat", len(cm.base.names))
    x = ca.vertcat(*(cm.sym[k] for k in STATE))
    V, L, _ = cm.lyapunov(theta_hat, theta_hat)
    return ca.Function("f", [x, theta_hat], [cm.tau(theta_hat), V, L])


def test_the_law_is_the_same_for_both_signs_of_the_error_quaternion(cm):
    """q_r and -q_r are the same attitude: tau, V and L do not change (shortest rotation)."""
    f = _law(cm)
    for x0, th in _random_states(np.random.default_rng(3), 50, cm, 0.2):
        flipped = x0.copy()
        flipped[Q_R] *= -1
        for a, b in zip(f(x0, th), f(flipped, th)):
            np.testing.assert_allclose(np.array(a), np.array(b), rtol=1e-11, atol=1e-9)


def test_law_equals_the_oracle(cm):
    """tau, V, L of the CasADi law against the oracle's numpy law (its own gains from the spec)
    at states everywhere on the sphere, wrong estimates included."""
    setup = oracle.controller_setup(specmod.resolve(cm.spec.name), cm.base.names)
    f = _law(cm)
    worst = 0.0
    for x0, th in _random_states(np.random.default_rng(4), 1000, cm, 0.3):
        eta, nu, x_r, xr_dot, xr_ddot = np.split(x0, [7, 13, 20, 26])
        o = oracle.control_law(eta, nu, x_r, xr_dot, xr_ddot, th, setup.names, setup.t11,
                               setup.T12, setup.r, oracle.QUATERNION)
        ly = oracle.lyapunov(eta, nu, x_r, xr_dot, th, th, setup.names, setup.t11, setup.T12,
                             setup.K, setup.r, setup.q1, setup.q2, setup.gamma, oracle.QUATERNION)
        tau, V_val, L_val = (np.array(v).ravel() for v in f(x0, th))
        worst = max(worst, np.linalg.norm(tau - o["tau"]) / max(np.linalg.norm(o["tau"]), 1.0),
                    abs(V_val[0] - ly["V"]) / ly["V"], abs(L_val[0] - ly["L"]) / ly["L"])
    print(f"{cm.spec.name}: CasADi vs oracle, max relative difference {worst:.2e}")
    assert worst <= 1e-12


def test_euler_conversion_round_trip():
    """euler_to_quat agrees with R_zyx at every pitch, and quat_to_euler inverts it away from
    +-90 deg (at +-90 deg the rotation, not the angles, is what survives)."""
    rng = np.random.default_rng(5)
    for k in range(200):
        ang = np.r_[rng.uniform(-np.pi, np.pi), [np.pi / 2, -np.pi / 2, rng.uniform(-1.5, 1.5)][k % 3],
                    rng.uniform(-np.pi, np.pi)]
        q = oracle.euler_to_quat(*ang)
        assert abs(np.linalg.norm(q) - 1) < 1e-15 and q[0] >= 0
        np.testing.assert_allclose(oracle.Rquat(q), oracle.Rzyx(*ang), atol=1e-15)
        np.testing.assert_allclose(oracle.Rzyx(*oracle.quat_to_euler(q)), oracle.Rzyx(*ang), atol=1e-7)
        if k % 3 == 2:
            np.testing.assert_allclose(oracle.quat_to_euler(q), ang, atol=1e-12)


def _reference(cm):
    """The CasADi reference step on the sphere as a Function of (p_r, pr_dot, q_r, w_r, p_d, q_d)."""
    c = cm.spec.control
    s = {k: ca.SX.sym(k, n) for k, n in (("p_r", 3), ("pr_dot", 3), ("q_r", 4), ("w_r", 3),
                                          ("p_d", 3), ("q_d", 4))}
    x, v, a = reference.sphere_step(c.omega, c.zeta, c.period, ca.vertcat(s["p_r"], s["q_r"]),
                                    ca.vertcat(s["pr_dot"], s["w_r"]), ca.vertcat(s["p_d"], s["q_d"]))
    return ca.Function("ref", list(s.values()), [x[0:3], v[0:3], a[0:3], x[3:7], v[3:6], a[3:6]]), c


def _run_reference(f, q0, q_d, seconds, period):
    p, v, q, w = np.zeros(3), np.zeros(3), q0, np.zeros(3)
    path = [q0]
    for _ in range(int(round(seconds / period))):
        p, v, _, q, w, _ = (np.array(x).ravel() for x in f(p, v, q, w, np.zeros(3), q_d))
        path.append(q)
    return np.array(path), w


def _between(a, b):
    """a^* (x) b: the rotation from a to b."""
    return oracle.quat_mult(oracle.quat_conj(a), b)


@pytest.mark.parametrize("vehicle", [specmod.DEFAULT_VEHICLE])
def test_reference_on_the_sphere_matches_the_oracle_and_turns_the_short_way(vehicle):
    f, c = _reference(ControlModel(quaternion_spec(vehicle)))
    rng = np.random.default_rng(6)
    worst = 0.0
    for _ in range(200):                 # one step against the oracle, anywhere
        args = [rng.normal(0, 2, 3), rng.normal(0, 0.5, 3), oracle.euler_to_quat(*rng.uniform(-3, 3, 3)),
                rng.normal(0, 0.5, 3), rng.normal(0, 2, 3), oracle.euler_to_quat(*rng.uniform(-3, 3, 3))]
        got = [np.array(x).ravel() for x in f(*args)]
        want = oracle.sphere_step(c.omega, c.zeta, c.period, *args)
        worst = max(worst, *(np.abs(g - w).max() / max(np.abs(w).max(), 1.0) for g, w in zip(got, want)))
    assert worst <= 1e-12, worst
    # yaw 170 deg -> -170 deg: through 180 (20 deg), never back through 0 (340 deg)
    q0, q_d = oracle.euler_to_quat(0, 0, np.radians(170)), oracle.euler_to_quat(0, 0, np.radians(-170))
    path, w = _run_reference(f, q0, q_d, 30.0, c.period)
    assert max(np.linalg.norm(oracle.rotation_vector(_between(q0, q))) for q in path) <= np.radians(20.5)
    assert np.linalg.norm(oracle.rotation_vector(_between(q_d, path[-1]))) < 1e-3
    # straight down (pitch -90 deg) from level: no NaN, settles
    q_d = oracle.euler_to_quat(0, -np.pi / 2, 0)
    path, w = _run_reference(f, oracle.euler_to_quat(0, 0, 0.3), q_d, 40.0, c.period)
    assert np.all(np.isfinite(path)) and np.allclose(np.linalg.norm(path, axis=1), 1, atol=1e-15)
    assert np.linalg.norm(oracle.rotation_vector(_between(q_d, path[-1]))) < 1e-4


def test_reference_near_level_is_the_euler_filter():
    """Small set-point steps in roll, pitch and yaw: the sphere's reference follows the Euler
    variant's linear filter (9) to second order in the angles."""
    f, c = _reference(ControlModel(quaternion_spec(specmod.DEFAULT_VEHICLE)))
    step = np.array([0.02, -0.03, 0.04])
    q_d = oracle.euler_to_quat(*step)
    x, v = np.zeros(6), np.zeros(6)
    q, w = oracle.euler_to_quat(0, 0, 0), np.zeros(3)
    worst = 0.0
    for _ in range(1000):
        x, v, _ = oracle.reference_step(c.omega, c.zeta, c.period, x, v, np.r_[np.zeros(3), step])
        _, _, _, q, w, _ = (np.array(a).ravel() for a in f(np.zeros(3), np.zeros(3), q, w,
                                                            np.zeros(3), q_d))
        worst = max(worst, np.abs(oracle.quat_to_euler(q) - x[3:]).max())
    print(f"sphere vs Euler reference, 0.04 rad steps: max difference {worst:.1e} rad")
    assert worst <= 0.05 * np.abs(step).max()


def test_quaternion_spec_generates_verified_functions_and_its_loop(quaternion_dir, default_dir):
    """attitude = "quaternion": the same function list as the Euler folder, every function equal
    to the oracle's (double 1e-12, float 1e-5) at attitudes anywhere, pitch +-90 deg included;
    the folder has the embedded loop and the SIL plant with 7-number poses."""
    from codegen.bindings.loop import LoopLibrary
    from codegen.verify.functions import verify

    man = json.loads((quaternion_dir / "manifest.json").read_text())
    assert man["control"]["attitude"] == "quaternion"
    names = [f["name"] for f in man["functions"]]
    euler = json.loads((default_dir / "manifest.json").read_text())
    assert names == [f["name"] for f in euler["functions"]]       # one list for both attitudes
    assert {"control_law", "regressor", "adaptation", "control_step", "diagnostics",
            "reference_model", "reference_accel", "lyapunov", "plant_dynamics", "plant_rk4"} <= set(names)
    assert (quaternion_dir / "runtime" / "uvac_loop.c").exists()
    report = verify(quaternion_dir, samples=200)
    print(report.table())
    assert not report.failures and not report.spec_failures
    lp = LoopLibrary(quaternion_dir)
    assert lp.quaternion and len(lp.Measurement().eta) == 7 and len(lp.Plant().eta) == 7


def test_bad_attitude_names_the_field(tmp_path):
    text = specmod.resolve(specmod.DEFAULT_VEHICLE).read_text()
    path = tmp_path / "bad.toml"
    path.write_text(text.replace("\nprojection = true", '\nattitude = "quat"\nprojection = true', 1))
    with pytest.raises(specmod.SpecError, match=r"control\.attitude: must be one of 'euler', 'quaternion'"):
        specmod.load_spec(path)


def test_V_e_plus_the_integral_of_L_is_constant_along_a_run_through_90_deg():
    """RK4 of the closed loop with adaptation (30 % wrong estimates) and int L_q as one more
    state, the reference pitching at 0.3 rad/s through nose-up vertical and on over the pole:
    V_e(t) + int_0^t L_q dt stays V_e(0), and the vehicle follows the reference over the pole."""
    cm = ControlModel(quaternion_spec(specmod.DEFAULT_VEHICLE))
    theta_hat = ca.SX.sym("theta_hat", len(cm.base.names))
    state, rhs = closed_loop(cm, theta_hat, adapt=True)
    _, L, V_e = cm.lyapunov(ca.DM(cm.theta_b_nominal), theta_hat)
    f = ca.Function("f", [state], [ca.vertcat(rhs, L), V_e])
    theta0 = cm.theta_b_nominal * np.where(np.array(cm.gamma) > 0, 1.3, 1.0)
    x = np.r_[0.5, -0.3, 2.0, _quat(0.1, 1.2, 0.2), 0.05, 0, 0, 0, 0.1, 0, 0.0, 0.0, 2.0,
              _quat(0.0, 1.3, 0.0), np.zeros(3), 0.0, 0.3, 0.0, np.zeros(6), theta0, 0.0]
    rate = lambda s: np.array(f(s[:-1])[0]).ravel()  # noqa: E731
    V0 = float(f(x[:-1])[1])
    dt, worst, nose_up = 0.005, 0.0, 0.0
    for _ in range(2000):
        k1 = rate(x)
        k2 = rate(x + dt / 2 * k1)
        k3 = rate(x + dt / 2 * k2)
        k4 = rate(x + dt * k3)
        x = x + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        worst = max(worst, abs(float(f(x[:-1])[1]) + x[-1] - V0) / V0)
        nose_up = max(nose_up, -oracle.Rquat(x[3:7])[2, 0])     # -down component of body x
    nose_north = oracle.Rquat(x[3:7])[0, 0]
    print(f"max |V_e + int L_q - V_e(0)| / V_e(0) = {worst:.2e} over 10 s; nose within "
          f"{np.degrees(np.arccos(min(nose_up, 1.0))):.2f} deg of straight up, north component "
          f"at the end {nose_north:.2f}")
    assert worst < 1e-7          # RK4 at 5 ms: its error, not the law's (7e-7 at 10 ms)
    assert nose_up > np.cos(np.radians(2.0)) and nose_north < -0.3     # over the pole
