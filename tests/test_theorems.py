"""Rung 3: the paper's claims as exact identities of the symbolic controller.

dV/dt is computed exactly (forward AD) along the closed-loop vector field: plant = forward
dynamics with the true parameters, tau = the control law, reference moving with xr_dot, xr_ddot.
"""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest

from codegen import spec as specmod
from codegen.control.law import ControlModel, psi_b
from codegen.model import dynamics, kinematics
from codegen.model.functions import plant_rate
from codegen.model.parameters import unpack


def closed_loop(cm: ControlModel, theta_hat_sym, projection=False, adapt=True, bias=None):
    """(state, its rate) of the closed loop, either attitude: the plant with the true parameters,
    tau = the law, the reference moving with its own rates (its accelerations held along the
    instant: V does not depend on them). bias: a constant the plant feels as + psi_b(eta) b
    (force NED, moment body), or none."""
    sx = cm.sym
    p = unpack(cm.layout, ca.DM(cm.layout.nominal))
    tau = cm.tau(theta_hat_sym)
    if bias is not None:
        tau = tau + ca.mtimes(psi_b(cm.err), ca.DM(bias))
    eta_dot, nu_dot = plant_rate(p, sx["eta"], sx["nu"], tau, ca.SX.zeros(3), cm.attitude.name)
    x_r_dot = sx["xr_dot"] if cm.attitude.pose == 6 else \
        ca.vertcat(sx["xr_dot"][0:3], 0.5 * ca.mtimes(kinematics.Tquat(sx["x_r"][3:7]), sx["xr_dot"][3:6]))
    state = ca.vertcat(sx["eta"], sx["nu"], sx["x_r"], sx["xr_dot"], sx["xr_ddot"], theta_hat_sym)
    rhs = ca.vertcat(eta_dot, nu_dot, x_r_dot, sx["xr_ddot"], ca.SX.zeros(6),
                     cm.theta_hat_dot(theta_hat_sym, projection) if adapt else ca.SX.zeros(theta_hat_sym.shape[0]))
    return state, rhs




def _random_states(rng, n, cm, theta_hat_spread=0.0):
    for _ in range(n):
        eta = np.r_[rng.normal(0, 2, 3), rng.uniform(-1.2, 1.2, 2), rng.uniform(-np.pi, np.pi)]
        x_r = eta + np.r_[rng.normal(0, 0.5, 3), rng.normal(0, 0.2, 3)]
        th = cm.theta_b_nominal * (1 + theta_hat_spread * rng.uniform(-1, 1, len(cm.base.names)))
        bias = np.array([g == "bias" for g in cm.base.groups])
        th[bias] = theta_hat_spread * cm.scale[bias] * rng.uniform(-1, 1, bias.sum())
        yield np.r_[eta, rng.normal(0, 0.5, 6), x_r, rng.normal(0, 0.3, 6), rng.normal(0, 0.3, 6), th]


@pytest.fixture(scope="module", params=specmod.shipped_vehicles())
def cm(request):
    return ControlModel(specmod.load_spec(request.param))


def test_theorem1_dV_dt_equals_minus_L_pointwise(cm):
    theta_hat = ca.SX.sym("theta_hat", len(cm.base.names))
    state, rhs = closed_loop(cm, theta_hat, adapt=False)
    V, L, _ = cm.lyapunov(theta_hat, theta_hat)  # exact parameters: theta_hat = theta_true
    f = ca.Function("f", [state], [ca.jtimes(V, state, rhs), L, V])
    worst = 0.0
    for x in _random_states(np.random.default_rng(0), 1000, cm):
        dV, L_val, V_val = (float(v) for v in f(x))
        assert L_val > 0 and V_val > 0
        worst = max(worst, abs(dV + L_val) / L_val)
    print(f"max |dV/dt + L| / L = {worst:.2e}")
    assert worst <= 1e-9


def test_theorem1_fails_with_half_damping_term(cm):
    """The check can tell: with 1/2 sigma_q^T D sigma_q the identity breaks."""
    theta_hat = ca.SX.sym("theta_hat", len(cm.base.names))
    state, rhs = closed_loop(cm, theta_hat, adapt=False)
    V, L, _ = cm.lyapunov(theta_hat, theta_hat)
    M, D_L, d_Q = cm.unpack_base(theta_hat)
    D = D_L + ca.diag(d_Q * ca.fabs(cm.sym["nu"]))
    L_half = L - 0.5 * ca.dot(cm.err.sigma_q, ca.mtimes(D, cm.err.sigma_q))
    f = ca.Function("f", [state], [ca.jtimes(V, state, rhs), L_half])
    residuals = [abs(float(a) + float(b)) / float(b) for a, b in
                 (f(x) for x in _random_states(np.random.default_rng(1), 50, cm))]
    assert np.median(residuals) > 0.05


@pytest.mark.parametrize("projection", [False, True], ids=["pure-law", "projection"])
def test_theorem2_dVe_dt(cm, projection):
    """theta_hat != theta: dV_e/dt = -L for the pure law, <= -L with projection."""
    theta_hat = ca.SX.sym("theta_hat", len(cm.base.names))
    state, rhs = closed_loop(cm, theta_hat, projection)
    V, L, V_e = cm.lyapunov(ca.DM(cm.theta_b_nominal), theta_hat)
    f = ca.Function("f", [state], [ca.jtimes(V_e, state, rhs), L])
    worst = -np.inf
    for x in _random_states(np.random.default_rng(2), 300, cm, theta_hat_spread=0.8):
        dVe, L_val = (float(v) for v in f(x))
        worst = max(worst, (dVe + L_val) / L_val)
        if projection:
            assert dVe + L_val <= 1e-9 * L_val
        else:
            assert abs(dVe + L_val) <= 1e-9 * L_val
    print(f"max (dV_e/dt + L) / L = {worst:.2e}")


def _bias_vehicle():
    """The shipped default adapts the bias (its spec says why)."""
    cm = ControlModel(specmod.load_spec(specmod.DEFAULT_VEHICLE))
    assert cm.base.groups[-6:] == ("bias",) * 6
    return cm


@pytest.mark.parametrize("projection", [False, True], ids=["pure-law", "projection"])
def test_theorem2_with_a_bias_in_the_plant(projection):
    """A constant bias b in the plant (force NED, moment body), estimated by the bias group:
    dV_e/dt = -L exactly (<= -L with projection), theta_tilde including b_hat - b."""
    cm = _bias_vehicle()
    rng = np.random.default_rng(5)
    bias = 0.4 * cm.scale[-6:] * rng.uniform(-1, 1, 6)
    truth = np.r_[cm.theta_b_nominal[:-6], bias]
    theta_hat = ca.SX.sym("theta_hat", len(cm.base.names))
    state, rhs = closed_loop(cm, theta_hat, projection, bias=bias)
    V, L, V_e = cm.lyapunov(ca.DM(truth), theta_hat)
    f = ca.Function("f", [state], [ca.jtimes(V_e, state, rhs), L])
    worst = -np.inf
    for x in _random_states(rng, 1000, cm, theta_hat_spread=0.8):
        dVe, L_val = (float(v) for v in f(x))
        worst = max(worst, abs(dVe + L_val) / L_val)
        assert (dVe + L_val <= 1e-12 * L_val) if projection else (abs(dVe + L_val) <= 1e-12 * L_val)
    print(f"max |dV_e/dt + L| / L = {worst:.2e}")


def test_theorem2_fails_when_the_law_ignores_the_bias():
    """The check can tell: with the bias in the plant but b_hat's columns dropped from the law,
    the identity breaks."""
    cm = _bias_vehicle()
    rng = np.random.default_rng(6)
    bias = 0.4 * cm.scale[-6:] * rng.uniform(-1, 1, 6)
    truth = np.r_[cm.theta_b_nominal[:-6], bias]
    theta_hat = ca.SX.sym("theta_hat", len(cm.base.names))
    state, rhs = closed_loop(cm, theta_hat, bias=2 * bias)   # the plant's bias is not truth's
    V, L, V_e = cm.lyapunov(ca.DM(truth), theta_hat)
    f = ca.Function("f", [state], [ca.jtimes(V_e, state, rhs), L])
    residuals = [abs(float(a) + float(b)) / float(b) for a, b in
                 (f(x) for x in _random_states(rng, 50, cm, theta_hat_spread=0.8))]
    assert np.median(residuals) > 1e-3


def test_regressor_is_linear_in_theta(cm):
    """d psi / d theta = 0 and psi_full theta = psi_b (P theta)."""
    assert ca.jacobian(ca.vec(cm.psi_full), cm.theta_sym).nnz() == 0
    sx = cm.sym
    states = [sx[k] for k in ("eta", "nu", "x_r", "xr_dot", "xr_ddot")]
    f = ca.Function("f", states, [cm.psi_full, cm.psi])
    rng = np.random.default_rng(3)
    for _ in range(20):
        psi_full, psi_b = (np.array(v) for v in f(*[rng.normal(0, 1, 6) for _ in states]))
        theta = cm.layout.nominal * rng.uniform(0.5, 1.5, cm.layout.size)
        np.testing.assert_allclose(psi_full @ theta, psi_b @ (cm.base.P @ theta), rtol=1e-10, atol=1e-10)


def test_base_set_rank(cm):
    assert cm.base.rank == 21 + (6 if cm.spec.D_L_diagonal else 36) + 6 + 4
    assert all(f"M_{i}{j}" in cm.base.names for i in range(1, 7) for j in range(i, 7))


def test_equilibrium(cm):
    """eta = x_r = x_d, nu = 0, settled reference, exact theta: tau = g(eta), theta_hat_dot = 0."""
    sx = cm.sym
    theta_hat = ca.SX.sym("theta_hat", len(cm.base.names))
    p = unpack(cm.layout, ca.DM(cm.layout.nominal))
    f = ca.Function("f", [sx["eta"], sx["nu"], sx["x_r"], sx["xr_dot"], sx["xr_ddot"], theta_hat],
                    [cm.tau(theta_hat), dynamics.gvect(p, sx["eta"]), cm.theta_hat_dot(theta_hat, False)])
    rng = np.random.default_rng(4)
    for _ in range(20):
        eta = np.r_[rng.normal(0, 2, 3), rng.uniform(-1, 1, 3)]
        tau, g, rate = (np.array(v).ravel() for v in f(eta, np.zeros(6), eta, np.zeros(6), np.zeros(6),
                                                       cm.theta_b_nominal))
        np.testing.assert_allclose(tau, g, atol=1e-12)
        np.testing.assert_array_equal(rate, 0)


def test_known_groups_and_per_parameter_bounds():
    """adapt = mass and damping only (restoring known, exact): the known part does not move and
    dV_e/dt = -L still; per-parameter bounds override the percentage and projection keeps
    dV_e/dt <= -L."""
    import tomllib

    data = tomllib.loads(specmod.resolve(specmod.DEFAULT_VEHICLE).read_text())
    data["control"].update(adapt=["mass", "damping"], projection=True,
                           bounds={"M_11": [15.0, 25.0], "DQ_1": [100.0, 160.0]})
    cm = ControlModel(specmod.parse_spec(data))
    k = cm.base.names.index("M_11")
    assert (cm.lower[k], cm.upper[k]) == (15.0, 25.0)
    restoring = [i for i, g in enumerate(cm.base.groups) if g == "restoring"]
    assert len(restoring) == 4 and np.all(cm.gamma[restoring] == 0)
    theta_hat = ca.SX.sym("theta_hat", len(cm.base.names))
    for projection in (False, True):
        state, rhs = closed_loop(cm, theta_hat, projection)
        _, L, V_e = cm.lyapunov(ca.DM(cm.theta_b_nominal), theta_hat)
        f = ca.Function("f", [state], [ca.jtimes(V_e, state, rhs), L, rhs[-len(cm.base.names):]])
        rng = np.random.default_rng(5)
        for x in _random_states(rng, 200, cm, theta_hat_spread=0.8):
            x[-len(cm.base.names):][restoring] = cm.theta_b_nominal[restoring]  # known part exact
            dVe, L_val, rate = f(x)
            dVe, L_val = float(dVe), float(L_val)
            assert np.all(np.array(rate).ravel()[restoring] == 0)
            if projection:
                assert dVe + L_val <= 1e-9 * L_val
            else:
                assert abs(dVe + L_val) <= 1e-9 * L_val


def closed_loop_undelivered(cm: ControlModel, theta_hat_sym, delta_sym, k: float):
    """The closed loop of :func:`closed_loop` where the plant receives tau + delta (delta: the
    wrench the thrusters did not deliver) and the adaptation runs at k times the rate (27): the
    windup factor of the loop (k = 0: freeze)."""
    sx = cm.sym
    p = unpack(cm.layout, ca.DM(cm.layout.nominal))
    tau = cm.tau(theta_hat_sym) + delta_sym
    eta_dot, nu_dot = plant_rate(p, sx["eta"], sx["nu"], tau, ca.SX.zeros(3), cm.attitude.name)
    x_r_dot = sx["xr_dot"] if cm.attitude.pose == 6 else \
        ca.vertcat(sx["xr_dot"][0:3], 0.5 * ca.mtimes(kinematics.Tquat(sx["x_r"][3:7]), sx["xr_dot"][3:6]))
    state = ca.vertcat(sx["eta"], sx["nu"], sx["x_r"], sx["xr_dot"], sx["xr_ddot"], theta_hat_sym)
    rhs = ca.vertcat(eta_dot, nu_dot, x_r_dot, sx["xr_ddot"], ca.SX.zeros(6),
                     k * cm.theta_hat_dot(theta_hat_sym, False))
    return state, rhs


@pytest.mark.parametrize("k", [1.0, 0.37, 0.0], ids=["k=1", "k=0.37", "freeze"])
def test_undelivered_wrench_identity(cm, k):
    """docs/controller.md, "Adaptation and saturation": with the achieved wrench tau + Delta and
    the rate (27) times k,

        dV_e/dt = -L + t11 sigma_q^T Delta + (1 - k) t11 sigma_q^T psi_q (theta_hat - theta)

    exactly; Delta = 0 and k = 1 (a delivered tick) is the paper's dV_e/dt = -L. The identity
    is checked at random states, wrenches and estimates (psi_q theta_tilde = tau(theta_hat) -
    tau(theta), the law being linear in theta)."""
    theta_hat = ca.SX.sym("theta_hat", len(cm.base.names))
    delta = ca.SX.sym("delta", 6)
    state, rhs = closed_loop_undelivered(cm, theta_hat, delta, k)
    truth = ca.DM(cm.theta_b_nominal)
    _, L, V_e = cm.lyapunov(truth, theta_hat)
    t11 = cm.gains.t11
    sq = cm.err.sigma_q
    predicted = -L + t11 * ca.dot(sq, delta) + (1 - k) * t11 * ca.dot(sq, cm.tau(theta_hat) - cm.tau(truth))
    f = ca.Function("f", [state, delta], [ca.jtimes(V_e, state, rhs), predicted, L])
    rng = np.random.default_rng(31)
    worst = 0.0
    for x in _random_states(rng, 200, cm, theta_hat_spread=0.8):
        d = rng.normal(0, 20, 6)
        dVe, pred, L_val = (float(v) for v in f(x, d))
        worst = max(worst, abs(dVe - pred) / (abs(pred) + L_val))
    print(f"k = {k}: max |dV_e/dt - predicted| / (|predicted| + L) = {worst:.2e}")
    assert worst <= 1e-9


def test_undelivered_wrench_identity_can_fail(cm):
    """The check can tell: the same identity without the (1 - k) term fails at k = 0."""
    theta_hat = ca.SX.sym("theta_hat", len(cm.base.names))
    delta = ca.SX.sym("delta", 6)
    state, rhs = closed_loop_undelivered(cm, theta_hat, delta, 0.0)
    _, L, V_e = cm.lyapunov(ca.DM(cm.theta_b_nominal), theta_hat)
    wrong = -L + cm.gains.t11 * ca.dot(cm.err.sigma_q, delta)
    f = ca.Function("f", [state, delta], [ca.jtimes(V_e, state, rhs), wrong, L])
    rng = np.random.default_rng(32)
    res = [abs(float(a) - float(b)) / (abs(float(b)) + float(c))
           for a, b, c in (f(x, rng.normal(0, 20, 6)) for x in _random_states(rng, 50, cm, 0.8))]
    assert np.median(res) > 1e-3
