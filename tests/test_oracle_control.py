"""Tests of the oracle control law (codegen/oracle/control.py), judged against the mathematics.

Expected values come from the equations: the quadratic identity that (13) encodes, the ODE of
the reference model (fine RK4, a 40-digit matrix exponential, the semigroup property), the
Lyapunov identity dV/dt = -L of Theorem 1 (finite differences along the closed loop, so the
derivative is never taken from the code's own algebra), linearity of h in theta.
"""

from __future__ import annotations

import inspect
import math
from typing import NamedTuple

import mpmath
import numpy as np
import pytest

from codegen.oracle import (ThetaNameError, adaptation, base_names, closed_loop_rhs,
                            control_law, gvect, h_term, lyapunov, optimal_gains, pack_base,
                            reference_rhs, reference_step, regressor, riccati_residual,
                            sliding_terms, unpack_base)

# ---------------------------------------------------------------------------------------------
# A BlueROV2-like vehicle in base parameters, written out by hand
# ---------------------------------------------------------------------------------------------

M_KG = 13.5
R_G = np.array([0.01, -0.02, 0.03])
R_B = np.array([0.0, 0.0, -0.01])
W_N, B_N = 132.6, 131.6
I_G = np.array([[0.26, -0.004, 0.003],
                [-0.004, 0.23, -0.002],
                [0.003, -0.002, 0.37]])
D_L_DIAG = np.array([13.7, 8.0, 33.0, 0.5, 0.8, 1.2])
D_Q_DIAG = np.array([141.0, 217.0, 190.0, 1.19, 0.47, 1.5])

class Weights(NamedTuple):
    r: np.ndarray      # diagonal of R (all equal)
    q1: float
    q2: np.ndarray
    t11: float
    T12: np.ndarray
    K: np.ndarray


def _weights(r1, q1, q2) -> Weights:
    r = np.full(6, r1)
    q2 = np.asarray(q2, dtype=float)
    return Weights(r, q1, q2, *optimal_gains(r, q1, q2))


Q2_DEFAULT = np.array([4.0, 4.0, 4.0, 1.0, 1.0, 2.0])
#: the brief's weights give t11 = 1, under which a missing 1/t11 factor is invisible; the second
#: set (t11 = 1.5) makes every t11 factor count.
WEIGHTS = {"r0.5_q2": _weights(0.5, 2.0, Q2_DEFAULT),
           "r0.3_q7.5": _weights(0.3, 7.5, [5.0, 3.0, 6.0, 0.5, 2.0, 1.5])}


def _skew(a):
    return np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])


def _total_mass_matrix() -> np.ndarray:
    """M_RB about CO (CG at r_g, parallel-axis theorem) plus a full symmetric M_A."""
    I_O = I_G + M_KG * (R_G @ R_G * np.eye(3) - np.outer(R_G, R_G))
    M_RB = np.block([[M_KG * np.eye(3), -M_KG * _skew(R_G)], [M_KG * _skew(R_G), I_O]])
    M_A = np.diag([6.36, 7.12, 18.68, 0.189, 0.135, 0.222])
    for (i, j), v in {(0, 4): 0.05, (1, 3): -0.04, (0, 1): 0.3, (2, 4): 0.02, (3, 5): 0.01,
                      (1, 5): 0.06}.items():
        M_A[i, j] = M_A[j, i] = v
    return M_RB + M_A


M_TOTAL = _total_mass_matrix()


def _values(M=M_TOTAL, D_L=D_L_DIAG, d_Q=D_Q_DIAG) -> dict[str, float]:
    v = {f"M_{i + 1}{j + 1}": M[i, j] for i in range(6) for j in range(i, 6)}
    v.update({f"DL_{i + 1}": D_L[i] for i in range(6)})
    v.update({f"DQ_{i + 1}": d_Q[i] for i in range(6)})
    v["W_minus_B"] = W_N - B_N
    for k, a in enumerate("xyz"):
        v[f"{a}gW_minus_{a}bB"] = R_G[k] * W_N - R_B[k] * B_N
    return v


# a shuffled name order: the code must read the names, not assume an order
NAMES = list(np.random.default_rng(7).permutation(list(_values())))
THETA = np.array([_values()[n] for n in NAMES])
N_B = len(NAMES)


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(19930602)


@pytest.fixture(params=list(WEIGHTS), ids=list(WEIGHTS))
def w(request) -> Weights:
    return WEIGHTS[request.param]


def _perturbed_theta(rng, scale=0.2) -> np.ndarray:
    """theta_hat: every entry perturbed by up to +-scale (relative), M kept PD-irrelevant."""
    return THETA * (1.0 + rng.uniform(-scale, scale, N_B)) + rng.uniform(-0.05, 0.05, N_B)


def _random_state(rng):
    """eta, nu, x_r, xr_dot, x_d away from kinks and wraps.

    |nu_i| > 0.02 (|nu| in D), |yaw error| < 2.5 (ssa), |pitch| < 1.2 (T singular at 90 deg)."""
    while True:
        eta = np.concatenate([rng.uniform(-3, 3, 3), rng.uniform(-1.2, 1.2, 2),
                              rng.uniform(-math.pi, math.pi, 1)])
        nu = np.concatenate([rng.uniform(-1.0, 1.0, 3), rng.uniform(-0.8, 0.8, 3)])
        x_r = eta + np.concatenate([rng.uniform(-1, 1, 3), rng.uniform(-0.5, 0.5, 2),
                                    rng.uniform(-2.5, 2.5, 1)])
        xr_dot = rng.uniform(-0.5, 0.5, 6)
        x_d = x_r + rng.uniform(-2, 2, 6)
        if np.all(np.abs(nu) > 0.02):
            return eta, nu, x_r, xr_dot, x_d


OMEGA = np.array([0.8, 0.8, 1.0, 1.5, 1.5, 0.9])
ZETA = np.array([1.0, 0.9, 1.2, 0.7, 1.0, 1.0])


def _fd_along(fun, state, rhs, h=1e-6):
    """Central difference of fun(state) along state_dot = rhs (4th order, Richardson)."""
    d1 = (fun([s + h * f for s, f in zip(state, rhs)])
          - fun([s - h * f for s, f in zip(state, rhs)])) / (2 * h)
    d2 = (fun([s + 2 * h * f for s, f in zip(state, rhs)])
          - fun([s - 2 * h * f for s, f in zip(state, rhs)])) / (4 * h)
    return (4 * d1 - d2) / 3


# ---------------------------------------------------------------------------------------------
# Optimal gains (13)
# ---------------------------------------------------------------------------------------------

def test_optimal_gains_solve_13(w):
    t11, T12, K = w.t11, w.T12, w.K
    assert t11 == pytest.approx(math.sqrt(w.r[0] * w.q1), rel=1e-15)
    np.testing.assert_allclose(T12, np.sqrt(w.r[0] * w.q2), rtol=1e-15)
    res = riccati_residual(t11, T12, K, w.r, w.q1, w.q2)
    assert res < 1e-14
    np.testing.assert_array_equal(K, K.T)
    assert np.linalg.eigvalsh(K).min() > 0
    # the residual function can tell a wrong K
    assert riccati_residual(t11, T12, 1.01 * K, w.r, w.q1, w.q2) > 1e-3


def test_gains_complete_the_square(rng, w):
    """What (13) buys: 1/2 s^T R^-1 s - e^T K e_dot = 1/2 (q1 |e_dot|^2 + e^T Q2 e)."""
    t11, T12, K = w.t11, w.T12, w.K
    for _ in range(20):
        e, e_dot = rng.normal(size=6), rng.normal(size=6)
        s = t11 * e_dot + T12 * e
        lhs = 0.5 * s @ (s / w.r) - e @ K @ e_dot
        rhs = 0.5 * (w.q1 * e_dot @ e_dot + e @ (w.q2 * e))
        assert lhs == pytest.approx(rhs, rel=1e-13)


def test_gains_reject_distinct_R_and_bad_weights():
    with pytest.raises(ValueError, match=r"R.*T11 = t11\*I"):
        optimal_gains([0.5, 0.5, 0.5, 0.5, 0.5, 0.6], 2.0, Q2_DEFAULT)
    with pytest.raises(ValueError):
        optimal_gains(np.full(6, 0.5), 0.0, Q2_DEFAULT)
    with pytest.raises(ValueError):
        optimal_gains(np.full(6, 0.5), 2.0, -Q2_DEFAULT)
    with pytest.raises(ValueError):
        optimal_gains(np.full(6, -0.5), 2.0, Q2_DEFAULT)


# ---------------------------------------------------------------------------------------------
# Base parameters
# ---------------------------------------------------------------------------------------------

def test_unpack_base_round_trip():
    M, D_L, d_Q, rest = unpack_base(THETA, NAMES)
    np.testing.assert_array_equal(M, M_TOTAL)  # symmetric by construction of the fixture
    np.testing.assert_array_equal(D_L, np.diag(D_L_DIAG))
    np.testing.assert_array_equal(d_Q, D_Q_DIAG)
    np.testing.assert_allclose(rest, [W_N - B_N, *(R_G * W_N - R_B * B_N)], rtol=1e-15)
    assert len(NAMES) == 37 and sorted(base_names()) == sorted(NAMES)
    np.testing.assert_array_equal(pack_base(_values(), NAMES), THETA)


def test_unpack_base_full_DL():
    D_full = np.arange(36.0).reshape(6, 6)
    v = {k: x for k, x in _values().items() if not k.startswith("DL_")}
    v.update({f"DL_{i + 1}{j + 1}": D_full[i, j] for i in range(6) for j in range(6)})
    names = list(v)
    _, D_L, _, _ = unpack_base([v[n] for n in names], names)
    np.testing.assert_array_equal(D_L, D_full)


@pytest.mark.parametrize("change, match", [
    (lambda n: n + ["M_21"], "unknown"),
    (lambda n: [x for x in n if x != "M_35"], "missing.*M_35"),
    (lambda n: n + ["DQ_1"], "duplicate"),
    (lambda n: n + ["DL_12"], "mix"),
    (lambda n: n + ["foo"], "unknown.*foo"),
], ids=["lower_triangle", "missing", "duplicate", "mixed_DL", "typo"])
def test_unpack_base_rejects_bad_names(change, match):
    names = change(list(NAMES))
    with pytest.raises(ThetaNameError, match=match):
        unpack_base(np.zeros(len(names)), names)
    assert issubclass(ThetaNameError, ValueError)


def test_unpack_base_rejects_wrong_length():
    with pytest.raises(ValueError, match="shape"):
        unpack_base(THETA[:-1], NAMES)


# ---------------------------------------------------------------------------------------------
# Reference model (9)
# ---------------------------------------------------------------------------------------------

def _rk4_reference(omega, zeta, h, x, v, x_d, n):
    """Fine RK4 of the continuous model with x_d held (set point already unwrapped)."""
    dt = h / n
    f = lambda x, v: (v, omega ** 2 * (x_d - x) - 2 * zeta * omega * v)  # noqa: E731
    for _ in range(n):
        k1 = f(x, v)
        k2 = f(x + dt / 2 * k1[0], v + dt / 2 * k1[1])
        k3 = f(x + dt / 2 * k2[0], v + dt / 2 * k2[1])
        k4 = f(x + dt * k3[0], v + dt * k3[1])
        x = x + dt / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0])
        v = v + dt / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1])
    return x, v


ZETAS = [0.0, 0.3, 1.0 - 1e-7, 1.0, 1.0 + 1e-7, 1.8, 6.0]


@pytest.mark.parametrize("zeta", ZETAS)
def test_reference_step_matches_fine_rk4(zeta, rng):
    omega = np.array([0.5, 1.0, 2.0, 3.0, 0.7, 1.3])
    x_r, xr_dot, x_d = rng.normal(size=6), rng.normal(size=6), rng.normal(size=6)
    x_d[5] = x_r[5] + 0.8   # no wrap in this test
    h = 0.7
    xn, vn, an = reference_step(omega, zeta, h, x_r, xr_dot, x_d)
    xe, ve = _rk4_reference(omega, zeta, h, x_r, xr_dot, x_d, 4000)
    np.testing.assert_allclose(xn, xe, rtol=0, atol=1e-11)
    np.testing.assert_allclose(vn, ve, rtol=0, atol=1e-11)
    np.testing.assert_allclose(an, omega ** 2 * (x_d - xn) - 2 * zeta * omega * vn, atol=1e-14)


def _mp_expm_step(omega, zeta, h, y0, v0):
    """40-digit matrix exponential of A = [[0, 1], [-w^2, -2 z w]] applied to (y0, v0)."""
    with mpmath.workdps(40):
        w, z = mpmath.mpf(omega), mpmath.mpf(zeta)
        A = mpmath.matrix([[0, 1], [-w ** 2, -2 * z * w]])
        E = mpmath.expm(A * mpmath.mpf(h))
        y = E[0, 0] * mpmath.mpf(y0) + E[0, 1] * mpmath.mpf(v0)
        v = E[1, 0] * mpmath.mpf(y0) + E[1, 1] * mpmath.mpf(v0)
        return float(y), float(v)


@pytest.mark.parametrize("zeta", ZETAS + [1.0 - 1e-4, 1.0 + 1e-3, 0.05])
@pytest.mark.parametrize("omega_h", [0.01, 0.4, 1.0, 5.0])
def test_reference_step_is_exact(zeta, omega_h):
    """Against an independent 40-digit matrix exponential: ~1e-13 relative."""
    h = 0.05
    omega = omega_h / h
    x_r = np.array([1.0, -0.5, 0.3, 0.2, -0.1, 0.4])
    xr_dot = np.array([0.3, 0.1, -0.2, 0.05, 0.0, -0.3])
    x_d = np.array([2.0, 0.5, -0.7, 0.0, 0.1, 1.0])
    xn, vn, _ = reference_step(omega, zeta, h, x_r, xr_dot, x_d)
    scale_x = np.abs(x_r - x_d) + np.abs(xr_dot) * h
    scale_v = np.abs(xr_dot) + omega * np.abs(x_r - x_d)
    for i in range(6):
        y, v = _mp_expm_step(omega, zeta, h, x_r[i] - x_d[i], xr_dot[i])
        assert abs(xn[i] - x_d[i] - y) <= 2e-14 * scale_x[i] + 1e-15
        assert abs(vn[i] - v) <= 1e-13 * scale_v[i]


@pytest.mark.parametrize("zeta", ZETAS)
def test_reference_step_composes(zeta, rng):
    omega, h = 1.1, 0.13
    x_r, xr_dot, x_d = rng.normal(size=6), rng.normal(size=6), rng.normal(size=6)
    x_d[5] = x_r[5] + 1.0
    x1, v1, _ = reference_step(omega, zeta, h, x_r, xr_dot, x_d)
    x2, v2, a2 = reference_step(omega, zeta, h, x1, v1, x_d)
    y, w, b = reference_step(omega, zeta, 2 * h, x_r, xr_dot, x_d)
    np.testing.assert_allclose(x2, y, rtol=0, atol=1e-12)
    np.testing.assert_allclose(v2, w, rtol=0, atol=1e-12)
    np.testing.assert_allclose(a2, b, rtol=0, atol=1e-12)


def test_reference_step_rests_at_setpoint(rng):
    x_d = rng.normal(size=6)
    x, v, a = reference_step(OMEGA, ZETA, 0.02, x_d, np.zeros(6), x_d)
    np.testing.assert_array_equal(x, x_d)
    np.testing.assert_array_equal(v, np.zeros(6))
    np.testing.assert_array_equal(a, np.zeros(6))
    assert np.all(reference_step(OMEGA, ZETA, 0.0, x_d + 1, np.ones(6), x_d)[0] == x_d + 1)


def test_reference_yaw_turns_the_short_way():
    x_r = np.zeros(6)
    x_r[5] = 3.1
    x_d = np.zeros(6)
    x_d[5] = -3.1
    x, v, a = reference_step(1.0, 1.0, 0.1, x_r, np.zeros(6), x_d)
    assert v[5] > 0 and x[5] > 3.1     # towards +pi, not across zero
    # it heads for 2*pi - 3.1 = 3.1832: the target, not -3.1
    x_long, *_ = reference_step(1.0, 1.0, 100.0, x_r, np.zeros(6), x_d)
    assert x_long[5] == pytest.approx(2 * math.pi - 3.1, abs=1e-12)
    _, acc = reference_rhs(1.0, 1.0, x_r, np.zeros(6), x_d)
    assert acc[5] == pytest.approx(2 * math.pi - 6.2, rel=1e-12)


# ---------------------------------------------------------------------------------------------
# Control law (19)-(21), regressor
# ---------------------------------------------------------------------------------------------

def test_s_q_dot_is_the_time_derivative_of_s_q(rng, w):
    """s_q depends on (eta, x_r, xr_dot); move them along (J nu, xr_dot, xr_ddot)."""
    t11, T12 = w.t11, w.T12
    for _ in range(10):
        eta, nu, x_r, xr_dot, _x_d = _random_state(rng)
        xr_ddot = rng.normal(size=6)
        st = sliding_terms(eta, nu, x_r, xr_dot, xr_ddot, t11, T12)
        rates = [st["J"] @ nu, xr_dot, xr_ddot]

        def s_q(state):
            return sliding_terms(state[0], nu, state[1], state[2], xr_ddot, t11, T12)["s_q"]

        fd = _fd_along(s_q, [eta, x_r, xr_dot], rates, h=1e-4)
        np.testing.assert_allclose(st["s_q_dot"], fd, rtol=0,
                                   atol=1e-9 * (1 + np.abs(fd).max()))
        # Slotine-Li form: sigma_q = t11 nu - s_q
        np.testing.assert_allclose(st["sigma_q"], t11 * nu - st["s_q"], atol=1e-12)


def test_regressor_is_linear_and_theta_free(rng, w):
    t11, T12 = w.t11, w.T12
    assert "theta" not in " ".join(inspect.signature(regressor).parameters)
    worst = 0.0
    for _ in range(20):
        eta, nu, x_r, xr_dot, _x_d = _random_state(rng)
        xr_ddot = rng.normal(size=6)
        psi = regressor(eta, nu, x_r, xr_dot, xr_ddot, NAMES, t11, T12)
        assert psi.shape == (6, N_B)
        for theta in (THETA, rng.normal(size=N_B) * np.abs(THETA) + rng.normal(size=N_B)):
            h = h_term(eta, nu, x_r, xr_dot, xr_ddot, theta, NAMES, t11, T12)
            worst = max(worst, np.abs(psi @ theta - h).max() / np.abs(h).max())
    assert worst < 1e-13


def test_last_call_memo_is_invisible(rng, w, monkeypatch):
    """The oracle's last-call memo of the sliding terms and the regressor changes no bit of the
    adaptation rate (same inputs, any call order), and a caller writing into a result it got
    does not reach the next caller."""
    import codegen.oracle.law as law
    t11, T12 = w.t11, w.T12
    gamma = np.full(N_B, 0.3)
    samples = []
    for _ in range(5):
        eta, nu, x_r, xr_dot, _x_d = _random_state(rng)
        samples.append((eta, nu, x_r, xr_dot, rng.normal(size=6)))
    memo = [adaptation(*x, THETA, NAMES, t11, T12, gamma) for x in samples for _ in range(2)]
    st = sliding_terms(*samples[-1], t11, T12)
    st["s_q"][:] = np.nan
    assert np.isfinite(sliding_terms(*samples[-1], t11, T12)["s_q"]).all()
    monkeypatch.setattr(law, "sliding_terms", law.sliding_terms.__wrapped__)
    monkeypatch.setattr(law, "_regressor", law._regressor.__wrapped__)
    plain = [adaptation(*x, THETA, NAMES, t11, T12, gamma) for x in samples for _ in range(2)]
    for a, b in zip(memo, plain):
        np.testing.assert_array_equal(a, b)


def test_tau_written_out(rng, w):
    """tau = (1/t11)[M s_q_dot + C s_q + D s_q] + g - (1/t11) J^T R^-1 sigma written out here:
    C(nu) s = [-a x s_2; -a x s_1 - b x s_2] with [a; b] = M nu (Kirchhoff / Fossen Thm 3.2),
    g for W, B, r_g, r_b, D = D_L + diag(d_Q |nu|)."""
    t11, T12 = w.t11, w.T12
    eta, nu, x_r, xr_dot, _x_d = _random_state(rng)
    xr_ddot = rng.normal(size=6)
    out = control_law(eta, nu, x_r, xr_dot, xr_ddot, THETA, NAMES, t11, T12, w.r)
    st = sliding_terms(eta, nu, x_r, xr_dot, xr_ddot, t11, T12)
    s = st["s_q"]
    a = M_TOTAL[:3] @ nu
    b = M_TOTAL[3:] @ nu
    C_s = np.concatenate([-np.cross(a, s[3:]), -np.cross(a, s[:3]) - np.cross(b, s[3:])])
    D = np.diag(D_L_DIAG + D_Q_DIAG * np.abs(nu))
    phi, th = eta[3], eta[4]
    W_B = W_N - B_N
    X, Y, Z = R_G * W_N - R_B * B_N
    g = np.array([W_B * math.sin(th), -W_B * math.cos(th) * math.sin(phi),
                  -W_B * math.cos(th) * math.cos(phi),
                  -Y * math.cos(th) * math.cos(phi) + Z * math.cos(th) * math.sin(phi),
                  Z * math.sin(th) + X * math.cos(th) * math.cos(phi),
                  -X * math.cos(th) * math.sin(phi) - Y * math.sin(th)])
    sigma = t11 * (st["J"] @ nu - xr_dot) + T12 * st["e"]
    tau = (M_TOTAL @ st["s_q_dot"] + C_s + D @ s) / t11 + g - st["J"].T @ (sigma / w.r) / t11
    np.testing.assert_allclose(out["tau"], tau, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(out["sigma"], sigma, atol=1e-13)


@pytest.mark.parametrize("shift", [(2, 0), (0, -2), (1, 3), (-1, 0)],
                         ids=["eta+4pi", "x_r-4pi", "eta+2pi_x_r+6pi", "eta-2pi"])
def test_law_sees_yaw_modulo_2pi(rng, w, shift):
    """Yaw is an angle: adding multiples of 2 pi to eta[5] or x_r[5] changes nothing, and the
    yaw error is the short one (in (-pi, pi])."""
    gamma = np.full(N_B, 0.5)
    for _ in range(5):
        eta, nu, x_r, xr_dot, _x_d = _random_state(rng)
        x_r[5] = eta[5] + rng.uniform(-3.0, 3.0)
        xr_ddot = rng.normal(size=6)
        theta_hat = _perturbed_theta(rng)
        eta2, x_r2 = eta.copy(), x_r.copy()
        eta2[5] += 2 * math.pi * shift[0]
        x_r2[5] += 2 * math.pi * shift[1]

        def outputs(eta_, x_r_):
            law = control_law(eta_, nu, x_r_, xr_dot, xr_ddot, theta_hat, NAMES, w.t11, w.T12,
                              w.r)
            lv = lyapunov(eta_, nu, x_r_, xr_dot, THETA, theta_hat, NAMES, w.t11, w.T12, w.K,
                          w.r, w.q1, w.q2, gamma)
            rate = adaptation(eta_, nu, x_r_, xr_dot, xr_ddot, theta_hat, NAMES, w.t11, w.T12,
                              gamma)
            return law, lv, rate

        law1, lv1, rate1 = outputs(eta, x_r)
        law2, lv2, rate2 = outputs(eta2, x_r2)
        assert -math.pi < law1["e"][5] <= math.pi
        assert law1["e"][5] == pytest.approx(
            math.remainder(eta[5] - x_r[5], 2 * math.pi), abs=1e-12)
        for key in ("tau", "sigma", "s_q", "s_q_dot"):
            np.testing.assert_allclose(law2[key], law1[key], rtol=1e-9, atol=1e-9)
        for key in ("V", "L", "V_e"):
            assert lv2[key] == pytest.approx(lv1[key], rel=1e-9)
        np.testing.assert_allclose(rate2, rate1, rtol=1e-9, atol=1e-9)


# ---------------------------------------------------------------------------------------------
# Theorem 1: dV/dt = -L along the exact-parameter closed loop
# ---------------------------------------------------------------------------------------------

def _closed_loop_derivatives(w, state, x_d, theta_hat, gamma, lower=None, upper=None):
    t11, T12 = w.t11, w.T12
    eta, nu, x_r, xr_dot, th = state
    return closed_loop_rhs(eta, nu, x_r, xr_dot, x_d, THETA, th, NAMES, t11, T12, w.r, OMEGA,
                           ZETA, gamma, lower, upper)


def _lyap(w, state, gamma):
    t11, T12, K = w.t11, w.T12, w.K
    eta, nu, x_r, xr_dot, th = state
    return lyapunov(eta, nu, x_r, xr_dot, THETA, th, NAMES, t11, T12, K, w.r, w.q1, w.q2, gamma)


def test_theorem_1_dV_dt_equals_minus_L(rng, w):
    worst, half_residuals = 0.0, []
    for _ in range(200):
        eta, nu, x_r, xr_dot, x_d = _random_state(rng)
        state = [eta, nu, x_r, xr_dot, THETA.copy()]
        rhs = _closed_loop_derivatives(w, state, x_d, THETA, None)
        assert not np.any(rhs[4])
        dV = _fd_along(lambda s: _lyap(w, s, None)["V"], state, rhs)
        lv = _lyap(w, state, None)
        worst = max(worst, abs(dV + lv["L"]) / lv["L"])
        L_half = lv["L"] - 0.5 * lv["damping_term"]
        half_residuals.append(abs(dV + L_half) / lv["L"])
    assert worst < 1e-6, worst
    # the check can tell: with 1/2 on the damping term the identity fails by a wide margin
    assert np.median(half_residuals) > 0.05, np.median(half_residuals)
    print(f"Theorem 1 worst relative residual {worst:.2e}; "
          f"1/2-damping median residual {np.median(half_residuals):.2f}")


def test_dV_dt_is_not_minus_L_with_wrong_parameters(rng, w):
    """Sanity: with theta_hat != theta and no adaptation, the identity breaks."""
    residuals = []
    for _ in range(20):
        eta, nu, x_r, xr_dot, x_d = _random_state(rng)
        theta_hat = _perturbed_theta(rng)
        state = [eta, nu, x_r, xr_dot, theta_hat]
        rhs = _closed_loop_derivatives(w, state, x_d, theta_hat, None)
        dV = _fd_along(lambda s: _lyap(w, s, None)["V"], state, rhs)
        L = _lyap(w, state, None)["L"]
        residuals.append(abs(dV + L) / L)
    assert np.median(residuals) > 1e-2


def test_adaptive_dVe_dt_equals_minus_L(rng, w):
    worst = 0.0
    gamma = rng.uniform(0.05, 2.0, N_B)
    for _ in range(100):
        eta, nu, x_r, xr_dot, x_d = _random_state(rng)
        theta_hat = _perturbed_theta(rng)
        state = [eta, nu, x_r, xr_dot, theta_hat]
        rhs = _closed_loop_derivatives(w, state, x_d, theta_hat, gamma)
        dVe = _fd_along(lambda s: _lyap(w, s, gamma)["V_e"], state, rhs)
        L = _lyap(w, state, gamma)["L"]
        worst = max(worst, abs(dVe + L) / L)
    assert worst < 1e-6, worst
    print(f"adaptive dV_e/dt = -L worst relative residual {worst:.2e}")


def test_partial_adaptation_dVe_dt_equals_minus_L(rng, w):
    """Frozen parameters (gamma_i = 0) are left out of V_e; if they are exact, dV_e/dt = -L."""
    worst = 0.0
    for _ in range(30):
        gamma = np.where(rng.random(N_B) < 0.5, rng.uniform(0.05, 2.0, N_B), 0.0)
        eta, nu, x_r, xr_dot, x_d = _random_state(rng)
        theta_hat = np.where(gamma > 0, _perturbed_theta(rng), THETA)
        state = [eta, nu, x_r, xr_dot, theta_hat]
        rhs = _closed_loop_derivatives(w, state, x_d, theta_hat, gamma)
        assert not np.any(rhs[4][gamma == 0])
        dVe = _fd_along(lambda s: _lyap(w, s, gamma)["V_e"], state, rhs)
        L = _lyap(w, state, gamma)["L"]
        worst = max(worst, abs(dVe + L) / L)
    assert worst < 1e-6, worst


def test_adaptive_law_sign_matters(rng, w):
    """Flipping the adaptation rate breaks dV_e/dt = -L (so the test above can fail)."""
    gamma = np.full(N_B, 0.5)
    eta, nu, x_r, xr_dot, x_d = _random_state(rng)
    theta_hat = _perturbed_theta(rng)
    state = [eta, nu, x_r, xr_dot, theta_hat]
    rhs = list(_closed_loop_derivatives(w, state, x_d, theta_hat, gamma))
    rhs[4] = -rhs[4]
    dVe = _fd_along(lambda s: _lyap(w, s, gamma)["V_e"], state, rhs)
    L = _lyap(w, state, gamma)["L"]
    assert abs(dVe + L) / L > 1e-3


def _projection_case(w, rng, consistent: bool):
    """(state, x_d, theta_hat, lower, upper, blocked) with about half of the estimates on a bound
    they want to leave. consistent: the true theta lies inside [lower, upper] (the condition
    under which projection cannot increase V_e); otherwise the bounds exclude theta."""
    t11, T12 = w.t11, w.T12
    gamma = np.full(N_B, 0.5)
    eta, nu, x_r, xr_dot, x_d = _random_state(rng)
    theta_hat = _perturbed_theta(rng)
    xr_vel, xr_acc = reference_rhs(OMEGA, ZETA, x_r, xr_dot, x_d)
    free = adaptation(eta, nu, x_r, xr_vel, xr_acc, theta_hat, NAMES, t11, T12, gamma)
    lower = np.minimum(THETA, theta_hat) - 1.0
    upper = np.maximum(THETA, theta_hat) + 1.0
    pick = rng.random(N_B) < 0.5
    side = (theta_hat >= THETA) if consistent else (theta_hat < THETA)
    up = pick & (free > 0) & side
    down = pick & (free < 0) & ~side
    upper[up] = theta_hat[up]
    lower[down] = theta_hat[down]
    rates = adaptation(eta, nu, x_r, xr_vel, xr_acc, theta_hat, NAMES, t11, T12, gamma,
                       lower, upper)
    blocked = up | down
    np.testing.assert_array_equal(rates[blocked], 0.0)
    np.testing.assert_array_equal(rates[~blocked], free[~blocked])
    state = [eta, nu, x_r, xr_dot, theta_hat]
    rhs = _closed_loop_derivatives(w, state, x_d, theta_hat, gamma, lower, upper)
    np.testing.assert_array_equal(rhs[4], rates)
    dVe = _fd_along(lambda s: _lyap(w, s, gamma)["V_e"], state, rhs)
    L = _lyap(w, state, gamma)["L"]
    return (dVe + L) / L, int(blocked.sum())


def test_projection_keeps_dVe_dt_below_minus_L(rng, w):
    results = [_projection_case(w, rng, consistent=True) for _ in range(60)]
    worst = max(r for r, _ in results)
    assert sum(n for _, n in results) > 100
    assert worst <= 1e-7, worst
    # most cases are strictly below -L (projection discards a non-positive term)
    assert np.median([r for r, _ in results]) < -1e-4
    print(f"projection: max (dV_e/dt + L)/L = {worst:.2e}")


def test_projection_with_true_theta_outside_bounds_can_raise_V_e(rng, w):
    """Negative control: the inequality needs theta inside the bounds; without it, it fails."""
    results = [_projection_case(w, rng, consistent=False) for _ in range(30)]
    assert max(r for r, _ in results) > 1e-3


# ---------------------------------------------------------------------------------------------
# Equilibrium and a short simulation
# ---------------------------------------------------------------------------------------------

def test_equilibrium(rng, w):
    t11, T12 = w.t11, w.T12
    gamma = np.full(N_B, 0.5)
    for _ in range(5):
        eta = np.concatenate([rng.normal(size=3), rng.uniform(-1, 1, 3)])
        theta_hat = _perturbed_theta(rng)
        zero = np.zeros(6)
        out = control_law(eta, zero, eta, zero, zero, theta_hat, NAMES, t11, T12, w.r)
        M, D_L, d_Q, rest = unpack_base(theta_hat, NAMES)
        np.testing.assert_allclose(out["tau"], gvect(rest[0], rest[1:], eta[3], eta[4]),
                                   rtol=0, atol=1e-14)
        rate = adaptation(eta, zero, eta, zero, zero, theta_hat, NAMES, t11, T12, gamma)
        np.testing.assert_array_equal(rate, np.zeros(N_B))
        rhs = closed_loop_rhs(eta, zero, eta, zero, eta, THETA, THETA, NAMES, t11, T12, w.r,
                              OMEGA, ZETA, gamma)
        for part in rhs:
            np.testing.assert_allclose(part, 0.0, atol=1e-13)


def test_closed_loop_simulation_converges_and_V_decreases(w):
    """RK4 of the exact-parameter closed loop: V non-increasing, eta -> x_d."""
    t11, T12 = w.t11, w.T12
    eta = np.array([1.0, -0.5, 0.4, 0.2, -0.1, 3.0])
    nu = np.array([0.3, 0.0, -0.1, 0.1, 0.05, 0.0])
    x_r, xr_dot = eta.copy(), np.zeros(6)
    x_d = np.array([0.0, 0.0, 0.0, 0.0, 0.0, -3.0])   # yaw: short way through pi

    def f(s):
        return closed_loop_rhs(s[0], s[1], s[2], s[3], x_d, THETA, THETA, NAMES, t11, T12, w.r,
                               OMEGA, ZETA)[:4]

    s = [eta, nu, x_r, xr_dot]
    dt, V_prev = 0.05, _lyap(w, s + [THETA], None)["V"]
    for _ in range(400):
        k1 = f(s)
        k2 = f([a + dt / 2 * b for a, b in zip(s, k1)])
        k3 = f([a + dt / 2 * b for a, b in zip(s, k2)])
        k4 = f([a + dt * b for a, b in zip(s, k3)])
        s = [a + dt / 6 * (b1 + 2 * b2 + 2 * b3 + b4) for a, b1, b2, b3, b4 in
             zip(s, k1, k2, k3, k4)]
        V = _lyap(w, s + [THETA], None)["V"]
        assert V <= V_prev * (1 + 1e-9) + 1e-12
        V_prev = V
    err = s[0] - x_d
    err[5] = (err[5] + math.pi) % (2 * math.pi) - math.pi
    assert np.abs(err).max() < 1e-2
    assert s[0][5] > 3.0   # went through +pi, the short way


# ---------------------------------------------------------------------------------------------
# The bias group: a constant b in the plant (force NED, moment body), estimated like theta
# ---------------------------------------------------------------------------------------------

BIAS = ["b_north", "b_east", "b_down", "b_K", "b_M", "b_N"]
NAMES_BIAS = list(np.random.default_rng(8).permutation(NAMES + BIAS))
B_TRUE = np.array([4.0, -3.0, 2.5, 0.3, -0.2, 0.5])    # N, N m


def _with_bias(theta, bias):
    values = dict(zip(NAMES, theta), **dict(zip(BIAS, bias)))
    return np.array([values[n] for n in NAMES_BIAS])


THETA_BIAS = _with_bias(THETA, B_TRUE)


def _bias_rhs(w, state, x_d, gamma, lower=None, upper=None):
    eta, nu, x_r, xr_dot, th = state
    return closed_loop_rhs(eta, nu, x_r, xr_dot, x_d, THETA_BIAS, th, NAMES_BIAS, w.t11, w.T12,
                           w.r, OMEGA, ZETA, gamma, lower, upper)


def _bias_lyap(w, state, gamma):
    eta, nu, x_r, xr_dot, th = state
    return lyapunov(eta, nu, x_r, xr_dot, THETA_BIAS, th, NAMES_BIAS, w.t11, w.T12, w.K, w.r,
                    w.q1, w.q2, gamma)


def test_bias_in_the_plant_dVe_dt_equals_minus_L(rng, w):
    """The plant feels + blkdiag(R^T, I) b; the law adapts b_hat with the rest: dV_e/dt = -L."""
    gamma = rng.uniform(0.05, 2.0, len(NAMES_BIAS))
    worst, ignored = 0.0, []
    for _ in range(100):
        eta, nu, x_r, xr_dot, x_d = _random_state(rng)
        theta_hat = _with_bias(_perturbed_theta(rng), B_TRUE + rng.uniform(-3, 3, 6))
        state = [eta, nu, x_r, xr_dot, theta_hat]
        rhs = _bias_rhs(w, state, x_d, gamma)
        dVe = _fd_along(lambda s: _bias_lyap(w, s, gamma)["V_e"], state, rhs)
        L = _bias_lyap(w, state, gamma)["L"]
        worst = max(worst, abs(dVe + L) / L)
        # the check can tell: a plant whose bias is not the one V_e measures b_hat against
        wrong = closed_loop_rhs(eta, nu, x_r, xr_dot, x_d, _with_bias(THETA, 2 * B_TRUE),
                                theta_hat, NAMES_BIAS, w.t11, w.T12, w.r, OMEGA, ZETA, gamma)
        dVe_wrong = _fd_along(lambda s: _bias_lyap(w, s, gamma)["V_e"], state, wrong)
        ignored.append(abs(dVe_wrong + L) / L)
    assert worst < 1e-6, worst
    assert np.median(ignored) > 1e-3, np.median(ignored)
    print(f"bias: dV_e/dt = -L worst relative residual {worst:.2e}")


def test_bias_in_the_plant_along_a_continuous_run(w):
    """RK4 of the closed loop with the bias in the plant and b_hat starting at 0: V_e(t) + int L
    stays V_e(0) (trapezoid over the RK4 steps), and b_hat converges towards b."""
    gamma = np.where(np.isin(NAMES_BIAS, BIAS), 4.0, 0.0)        # adapt the bias only
    eta = np.array([1.0, -0.5, 0.4, 0.1, -0.1, 0.5])
    s = [eta, np.zeros(6), eta.copy(), np.zeros(6), _with_bias(THETA, np.zeros(6))]
    x_d = np.zeros(6)

    def f(state):
        return list(_bias_rhs(w, state, x_d, gamma))

    dt, t_end = 0.01, 20.0
    V0 = _bias_lyap(w, s, gamma)["V_e"]
    L_prev, integral, worst = _bias_lyap(w, s, gamma)["L"], 0.0, 0.0
    for _ in range(int(t_end / dt)):
        k1 = f(s)
        k2 = f([a + dt / 2 * b for a, b in zip(s, k1)])
        k3 = f([a + dt / 2 * b for a, b in zip(s, k2)])
        k4 = f([a + dt * b for a, b in zip(s, k3)])
        s = [a + dt / 6 * (b1 + 2 * b2 + 2 * b3 + b4) for a, b1, b2, b3, b4 in
             zip(s, k1, k2, k3, k4)]
        lv = _bias_lyap(w, s, gamma)
        integral += 0.5 * dt * (L_prev + lv["L"])
        L_prev = lv["L"]
        worst = max(worst, abs(lv["V_e"] + integral - V0) / V0)
    b_hat = s[4][[NAMES_BIAS.index(n) for n in BIAS]]
    print(f"bias run: max |V_e + int L - V_e(0)| / V_e(0) = {worst:.2e}; b_hat {b_hat.round(3)}")
    assert worst < 1e-4, worst
    assert np.abs(b_hat - B_TRUE).max() < 0.5 * np.abs(B_TRUE).max()
