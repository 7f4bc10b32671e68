"""The quaternion law's Lyapunov identities (rung 3 for control/quaternion_law.py), at any
attitude: pitch exactly +-90 deg and beyond, where the Euler law is undefined.

dV/dt is forward AD (jtimes) of V along the closed-loop vector field: the plant with the true
parameters (q_dot = 1/2 T(q) omega), tau = the quaternion law, the reference moving on the
sphere with its own rates. The law's s_q_dot is written in closed form, so a slip in it breaks
the identity.
"""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest

from codegen import spec as specmod
from codegen.control.law import ControlModel
from codegen.control.quaternion_law import SIZES, STATE, QuaternionLaw
from codegen.model import dynamics
from codegen.model.parameters import unpack
from codegen.model.quaternion import Tquat


def _closed_loop(ql: QuaternionLaw, theta_hat, adapt: bool):
    cm, x, err = ql.cm, ql.sym, ql.err
    p = unpack(cm.layout, ca.DM(cm.layout.nominal))
    M = ca.DM(p.M_RB + p.M_A)
    nu = x["nu"]
    tau = ql.tau(theta_hat)
    rhs_nu = tau - ca.mtimes(dynamics.m2c(M, nu), nu) - ca.mtimes(dynamics.damping(p, nu), nu) \
        - dynamics.gvect_down(p, err.R[2, :].T)
    nu_dot = ca.solve(M, rhs_nu)
    rates = {"p": ca.mtimes(err.R, nu[0:3]), "q": 0.5 * ca.mtimes(Tquat(x["q"]), nu[3:6]),
             "nu": nu_dot, "p_r": x["pr_dot"], "q_r": 0.5 * ca.mtimes(Tquat(x["q_r"]), x["w_r"]),
             "pr_dot": x["pr_ddot"], "w_r": x["w_r_dot"],
             "pr_ddot": ca.SX.zeros(3), "w_r_dot": ca.SX.zeros(3)}   # accelerations held
    state = ca.vertcat(*(x[k] for k in STATE), theta_hat)
    n_b = theta_hat.shape[0]
    rhs = ca.vertcat(*(rates[k] for k in STATE), ql.theta_hat_dot() if adapt else ca.SX.zeros(n_b))
    return state, rhs


def _quat(phi, theta, psi):
    """Unit quaternion of the zyx Euler angles (the interface's conversion, written here)."""
    c, s = np.cos(0.5 * np.array([phi, theta, psi])), np.sin(0.5 * np.array([phi, theta, psi]))
    return np.array([c[0] * c[1] * c[2] + s[0] * s[1] * s[2], s[0] * c[1] * c[2] - c[0] * s[1] * s[2],
                     c[0] * s[1] * c[2] + s[0] * c[1] * s[2], c[0] * c[1] * s[2] - s[0] * s[1] * c[2]])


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
        values = {"p": rng.normal(0, 2, 3), "q": q, "nu": rng.normal(0, 0.5, 6),
                  "p_r": rng.normal(0, 2, 3), "q_r": q_r, "pr_dot": rng.normal(0, 0.3, 3),
                  "w_r": rng.normal(0, 0.3, 3), "pr_ddot": rng.normal(0, 0.3, 3),
                  "w_r_dot": rng.normal(0, 0.3, 3)}
        yield np.r_[tuple(values[k] for k in STATE)], th


@pytest.fixture(scope="module", params=specmod.shipped_vehicles())
def ql(request):
    return QuaternionLaw(ControlModel(specmod.load_spec(request.param)))


def test_state_layout():
    assert sum(SIZES[k] for k in STATE) == 32


def test_dV_dt_equals_minus_L_at_any_attitude(ql):
    """Exact parameters, no adaptation: dV/dt = -L_q at 1,000 states, pitch +-90 deg included."""
    cm = ql.cm
    theta_hat = ca.SX.sym("theta_hat", len(cm.base.names))
    state, rhs = _closed_loop(ql, theta_hat, adapt=False)
    V, L, _ = ql.lyapunov(theta_hat, theta_hat)
    f = ca.Function("f", [state], [ca.jtimes(V, state, rhs), L, V])
    worst = 0.0
    for x, _ in _random_states(np.random.default_rng(1), 1000, cm, 0.0):
        x = np.r_[x, cm.theta_b_nominal]
        dV, L_val, V_val = (float(v) for v in f(x))
        assert L_val > 0 and V_val > 0
        worst = max(worst, abs(dV + L_val) / L_val)
    print(f"{cm.spec.name}: max |dV/dt + L_q| / L_q = {worst:.2e}")
    assert worst <= 1e-12


def test_dVe_dt_equals_minus_L_with_adaptation(ql):
    """Wrong estimates (+-30 %, a bias estimate), the adaptive law (27) with the quaternion
    regressor: dV_e/dt = -L_q with V_e at the true parameters, at any attitude."""
    cm = ql.cm
    theta_hat = ca.SX.sym("theta_hat", len(cm.base.names))
    state, rhs = _closed_loop(ql, theta_hat, adapt=True)
    _, L, V_e = ql.lyapunov(ca.DM(cm.theta_b_nominal), theta_hat)
    f = ca.Function("f", [state], [ca.jtimes(V_e, state, rhs), L])
    worst = 0.0
    for x, th in _random_states(np.random.default_rng(2), 1000, cm, 0.3):
        dVe, L_val = (float(v) for v in f(np.r_[x, th]))
        worst = max(worst, abs(dVe + L_val) / L_val)
    print(f"{cm.spec.name}: max |dV_e/dt + L_q| / L_q = {worst:.2e}")
    assert worst <= 1e-12


def test_the_law_is_the_same_for_both_signs_of_the_error_quaternion(ql):
    """q_r and -q_r are the same attitude: tau, V and L do not change (shortest rotation)."""
    cm = ql.cm
    theta_hat = ca.SX.sym("theta_hat", len(cm.base.names))
    x = ca.vertcat(*(ql.sym[k] for k in STATE))
    V, L, _ = ql.lyapunov(theta_hat, theta_hat)
    f = ca.Function("f", [x, theta_hat], [ql.tau(theta_hat), V, L])
    i = sum(SIZES[k] for k in STATE[:STATE.index("q_r")])
    for x0, th in _random_states(np.random.default_rng(3), 50, cm, 0.2):
        flipped = x0.copy()
        flipped[i:i + 4] *= -1
        for a, b in zip(f(x0, th), f(flipped, th)):
            np.testing.assert_allclose(np.array(a), np.array(b), rtol=1e-11, atol=1e-9)


def test_law_equals_the_oracle(ql):
    """tau, V, L of the CasADi law against the oracle's numpy law (its own gains from the spec)
    at states everywhere on the sphere, wrong estimates included."""
    from codegen.oracle import controller_setup
    from codegen.oracle.quaternion import quaternion_law, quaternion_lyapunov

    cm = ql.cm
    setup = controller_setup(cm.spec.path, cm.base.names)
    theta_hat = ca.SX.sym("theta_hat", len(cm.base.names))
    x = ca.vertcat(*(ql.sym[k] for k in STATE))
    V, L, _ = ql.lyapunov(theta_hat, theta_hat)
    f = ca.Function("f", [x, theta_hat], [ql.tau(theta_hat), V, L])
    worst = 0.0
    for x0, th in _random_states(np.random.default_rng(4), 1000, cm, 0.3):
        parts, i = {}, 0
        for k in STATE:
            parts[k], i = x0[i:i + SIZES[k]], i + SIZES[k]
        o = quaternion_law(**parts, theta_b=th, names=setup.names, t11=setup.t11, T12=setup.T12,
                           r=setup.r)
        ly = quaternion_lyapunov(o, parts["nu"], th, setup.names, setup.K, setup.r, setup.q1,
                                 setup.q2)
        tau, V_val, L_val = (np.array(v).ravel() for v in f(x0, th))
        worst = max(worst, np.linalg.norm(tau - o["tau"]) / max(np.linalg.norm(o["tau"]), 1.0),
                    abs(V_val[0] - ly["V"]) / ly["V"], abs(L_val[0] - ly["L"]) / ly["L"])
    print(f"{cm.spec.name}: CasADi vs oracle, max relative difference {worst:.2e}")
    assert worst <= 1e-12


def test_euler_conversion_round_trip():
    """euler_to_quat agrees with R_zyx at every pitch, and quat_to_euler inverts it away from
    +-90 deg (at +-90 deg the rotation, not the angles, is what survives)."""
    from codegen.oracle import Rzyx
    from codegen.oracle.quaternion import Rquat, euler_to_quat, quat_to_euler

    rng = np.random.default_rng(5)
    for k in range(200):
        ang = np.r_[rng.uniform(-np.pi, np.pi), [np.pi / 2, -np.pi / 2, rng.uniform(-1.5, 1.5)][k % 3],
                    rng.uniform(-np.pi, np.pi)]
        q = euler_to_quat(*ang)
        assert abs(np.linalg.norm(q) - 1) < 1e-15 and q[0] >= 0
        np.testing.assert_allclose(Rquat(q), Rzyx(*ang), atol=1e-15)
        np.testing.assert_allclose(Rzyx(*quat_to_euler(q)), Rzyx(*ang), atol=1e-7)
        if k % 3 == 2:
            np.testing.assert_allclose(quat_to_euler(q), ang, atol=1e-12)
