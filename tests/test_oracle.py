"""Tests of the independent oracle (codegen/oracle): identities and physics written out here.

Expected values come from the equations (elementary rotations, Kirchhoff's equations, the
parallel-axis theorem, gravity and buoyancy rotated into the body frame, finite differences),
never from the oracle itself.
"""

from __future__ import annotations

import ast
import math
import pathlib

import numpy as np
import pytest

from codegen import oracle
from codegen.oracle import (FUNCTIONS, J, J_inv, J_inv_dot, Rzyx, Smtrx, Tzyx, ThetaNameError,
                            evaluate, pack_theta, ssa, unpack_theta)

# ---------------------------------------------------------------------------------------------
# Fixture: a BlueROV2-like vehicle, written out by hand
# ---------------------------------------------------------------------------------------------

M_KG = 13.5
R_G = np.array([0.01, -0.02, 0.03])          # CG in body frame [m]
R_B = np.array([0.0, 0.0, -0.01])            # CB in body frame [m]
W_N, B_N = 132.6, 131.6
I_G = np.array([[0.26, -0.004, 0.003],       # inertia tensor about the CG [kg m^2]
                [-0.004, 0.23, -0.002],
                [0.003, -0.002, 0.37]])
D_L_DIAG = np.array([13.7, 8.0, 33.0, 0.5, 0.8, 1.2])
D_Q_DIAG = np.array([141.0, 217.0, 190.0, 1.19, 0.47, 1.5])


def _added_mass() -> np.ndarray:
    """Full symmetric positive definite M_A (diagonal of a BlueROV2 plus small couplings)."""
    M_A = np.diag([6.36, 7.12, 18.68, 0.189, 0.135, 0.222])
    M_A[0, 4] = M_A[4, 0] = 0.05
    M_A[1, 3] = M_A[3, 1] = -0.04
    M_A[0, 1] = M_A[1, 0] = 0.3
    M_A[2, 4] = M_A[4, 2] = 0.02
    M_A[3, 5] = M_A[5, 3] = 0.01
    M_A[1, 5] = M_A[5, 1] = 0.06
    return M_A


def _inertia_about_CO() -> np.ndarray:
    """Parallel-axis theorem: I_O = I_G + m (|r_g|^2 I - r_g r_g^T)."""
    return I_G + M_KG * (R_G @ R_G * np.eye(3) - np.outer(R_G, R_G))


def _theta_values(D_L: np.ndarray | None = None) -> dict[str, float]:
    """Name -> value map of the fixture (diagonal DL_i unless a full D_L is given)."""
    I_O = _inertia_about_CO()
    M_A = _added_mass()
    v: dict[str, float] = {"m": M_KG, "m_xg": M_KG * R_G[0], "m_yg": M_KG * R_G[1],
                           "m_zg": M_KG * R_G[2]}
    for name, (i, j) in {"I_xx": (0, 0), "I_xy": (0, 1), "I_xz": (0, 2), "I_yy": (1, 1),
                         "I_yz": (1, 2), "I_zz": (2, 2)}.items():
        v[name] = I_O[i, j]
    for i in range(6):
        for j in range(i, 6):
            v[f"MA_{i + 1}{j + 1}"] = M_A[i, j]
    if D_L is None:
        v.update({f"DL_{i + 1}": D_L_DIAG[i] for i in range(6)})
    else:
        v.update({f"DL_{i + 1}{j + 1}": D_L[i, j] for i in range(6) for j in range(6)})
    v.update({f"DQ_{i + 1}": D_Q_DIAG[i] for i in range(6)})
    v["W_minus_B"] = W_N - B_N
    for axis, k in zip("xyz", range(3)):
        v[f"{axis}gW_minus_{axis}bB"] = R_G[k] * W_N - R_B[k] * B_N
    return v


@pytest.fixture
def theta_values() -> dict[str, float]:
    return _theta_values()


@pytest.fixture
def theta_names(theta_values) -> list[str]:
    return list(theta_values)


@pytest.fixture
def theta(theta_values, theta_names) -> np.ndarray:
    return pack_theta(theta_values, theta_names)


@pytest.fixture
def params(theta, theta_names):
    return unpack_theta(theta, theta_names)


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(20240611)


def _random_eta(rng, max_pitch=1.3) -> np.ndarray:
    return np.concatenate([rng.uniform(-10, 10, 3), rng.uniform(-math.pi, math.pi, 1),
                           rng.uniform(-max_pitch, max_pitch, 1), rng.uniform(-math.pi, math.pi, 1)])


def _random_nu(rng) -> np.ndarray:
    return np.concatenate([rng.uniform(-1.5, 1.5, 3), rng.uniform(-1.0, 1.0, 3)])


def _current(rng) -> np.ndarray:
    return np.concatenate([rng.uniform(-0.5, 0.5, 3), np.zeros(3)])


def _call(function, theta_names, **inputs):
    return evaluate(function, inputs, theta_names)


# ---------------------------------------------------------------------------------------------
# Kinematics
# ---------------------------------------------------------------------------------------------

def _Rx(a):
    return np.array([[1, 0, 0], [0, math.cos(a), -math.sin(a)], [0, math.sin(a), math.cos(a)]])


def _Ry(a):
    return np.array([[math.cos(a), 0, math.sin(a)], [0, 1, 0], [-math.sin(a), 0, math.cos(a)]])


def _Rz(a):
    return np.array([[math.cos(a), -math.sin(a), 0], [math.sin(a), math.cos(a), 0], [0, 0, 1]])


def test_Smtrx_is_cross_product(rng):
    a, b = rng.normal(size=3), rng.normal(size=3)
    np.testing.assert_allclose(Smtrx(a) @ b, np.cross(a, b), rtol=0, atol=1e-15)
    np.testing.assert_array_equal(Smtrx(a), -Smtrx(a).T)


@pytest.mark.parametrize("seed", range(5))
def test_Rzyx_is_a_rotation_and_the_product_of_elementary_rotations(seed):
    phi, theta_, psi = np.random.default_rng(seed).uniform(-math.pi, math.pi, 3)
    R = Rzyx(phi, theta_, psi)
    np.testing.assert_allclose(R.T @ R, np.eye(3), atol=1e-14)
    assert np.linalg.det(R) == pytest.approx(1.0, abs=1e-14)
    np.testing.assert_allclose(R, _Rz(psi) @ _Ry(theta_) @ _Rx(phi), atol=1e-15)


@pytest.mark.parametrize("seed", range(5))
def test_Tzyx_maps_body_rates_to_Euler_rates(seed):
    """R^T dR/dt = S(omega) when the Euler angles move at Tzyx(phi, theta) omega."""
    rng = np.random.default_rng(seed)
    angles = np.array([rng.uniform(-3, 3), rng.uniform(-1.3, 1.3), rng.uniform(-3, 3)])
    omega = rng.normal(size=3)
    rates = Tzyx(angles[0], angles[1]) @ omega
    h = 1e-6
    R_dot = (Rzyx(*(angles + h * rates)) - Rzyx(*(angles - h * rates))) / (2 * h)
    np.testing.assert_allclose(Rzyx(*angles).T @ R_dot, Smtrx(omega), atol=1e-8)


@pytest.mark.parametrize("pitch", [0.0, 0.7, -1.2, 1.5],
                         ids=["level", "pitch_0.7", "pitch_-1.2", "near_singular_1.5"])
def test_J_times_J_inv_is_identity(rng, pitch):
    eta = _random_eta(rng)
    eta[4] = pitch
    np.testing.assert_allclose(J(eta) @ J_inv(eta), np.eye(6), atol=1e-12)
    np.testing.assert_allclose(J_inv(eta) @ J(eta), np.eye(6), atol=1e-12)


@pytest.mark.parametrize("seed", range(6))
def test_J_inv_dot_matches_central_difference(seed):
    rng = np.random.default_rng(100 + seed)
    eta, nu = _random_eta(rng), _random_nu(rng)
    h = 1e-6
    eta_dot = J(eta) @ nu
    fd = (J_inv(eta + h * eta_dot) - J_inv(eta - h * eta_dot)) / (2 * h)
    np.testing.assert_allclose(J_inv_dot(eta, nu), fd, atol=1e-7)
    # second route: d/dt J^-1 = -J^-1 (dJ/dt) J^-1
    J_dot = (J(eta + h * eta_dot) - J(eta - h * eta_dot)) / (2 * h)
    np.testing.assert_allclose(J_inv_dot(eta, nu), -J_inv(eta) @ J_dot @ J_inv(eta), atol=1e-7)


@pytest.fixture(scope="module")
def sympy_T_inv():
    """T^-1 and its time derivative by sympy, an independent derivation of what the oracle
    builds from rotations: the LU solve of T X = I (simplified), differentiated along the
    Euler rates T(phi, theta) [p q r]; lambdified."""
    import sympy as sp
    phi, theta, p, q, r = sp.symbols("phi theta p q r", real=True)
    cphi, sphi, tth, cth = sp.cos(phi), sp.sin(phi), sp.tan(theta), sp.cos(theta)
    T = sp.Matrix([[1, sphi * tth, cphi * tth], [0, cphi, -sphi], [0, sphi / cth, cphi / cth]])
    T_inv_sym = T.LUsolve(sp.eye(3)).applyfunc(lambda e: sp.trigsimp(sp.cancel(e)))
    rates = T * sp.Matrix([p, q, r])
    T_inv_dot_sym = T_inv_sym.diff(phi) * rates[0] + T_inv_sym.diff(theta) * rates[1]
    return (sp.lambdify((phi, theta), T_inv_sym.tolist(), modules="math"),
            sp.lambdify((phi, theta, p, q, r), T_inv_dot_sym.tolist(), modules="math"))


@pytest.mark.parametrize("pitch", [0.0, 0.7, -1.2, 1.5, 1.5707], ids=["level", "pitch_0.7",
                         "pitch_-1.2", "pitch_1.5", "within_1e-4_of_singular"])
def test_T_inv_and_its_derivative_match_sympy(sympy_T_inv, rng, pitch):
    """The oracle's T^-1 (columns from the elementary rotations) and d/dt J^-1 against
    sympy's symbolic inverse of T and its derivative, up to the singularity."""
    T_inv_of, T_inv_dot_of = sympy_T_inv
    for _ in range(5):
        eta, nu = _random_eta(rng), _random_nu(rng)
        eta[4] = pitch
        want = np.array(T_inv_of(eta[3], eta[4]), dtype=float)
        np.testing.assert_allclose(J_inv(eta)[3:, 3:], want, rtol=0, atol=1e-15)
        want_dot = np.array(T_inv_dot_of(eta[3], eta[4], *nu[3:]), dtype=float)
        scale = max(1.0, np.abs(want_dot).max())
        np.testing.assert_allclose(J_inv_dot(eta, nu)[3:, 3:], want_dot, rtol=0, atol=1e-13 * scale)


def test_J_inv_dot_vanishes_without_rotation(rng):
    nu = np.concatenate([rng.normal(size=3), np.zeros(3)])
    np.testing.assert_array_equal(J_inv_dot(_random_eta(rng), nu), np.zeros((6, 6)))


@pytest.mark.parametrize("angle, expected", [
    (0.0, 0.0), (math.pi, math.pi), (-math.pi, math.pi), (3 * math.pi, math.pi),
    (1.5 * math.pi, -0.5 * math.pi), (-1.5 * math.pi, 0.5 * math.pi), (0.3 + 4 * math.pi, 0.3),
], ids=["zero", "pi", "minus_pi", "3pi", "1.5pi", "-1.5pi", "0.3+4pi"])
def test_ssa_wraps_to_half_open_interval(angle, expected):
    assert ssa(angle) == pytest.approx(expected, abs=1e-12)
    assert -math.pi < ssa(angle) <= math.pi


# ---------------------------------------------------------------------------------------------
# Mass, Coriolis, damping, restoring
# ---------------------------------------------------------------------------------------------

def test_mass_matrix_symmetric_positive_definite(theta, theta_names):
    out = _call("mass_matrix", theta_names, theta=theta)
    M = out["M"]
    np.testing.assert_allclose(M, M.T, atol=1e-15)
    assert np.all(np.linalg.eigvalsh(M) > 0)
    np.testing.assert_allclose(out["M_A"], _added_mass(), atol=1e-15)
    np.testing.assert_allclose(M, out["M_RB"] + out["M_A"], atol=1e-15)


def test_M_RB_gives_rigid_body_momentum_about_CO(params, rng):
    """M_RB [v; w] = [m (v + w x r_g); I_O w + m r_g x v] (momentum about CO)."""
    v, w = rng.normal(size=3), rng.normal(size=3)
    expected = np.concatenate([M_KG * (v + np.cross(w, R_G)),
                               _inertia_about_CO() @ w + M_KG * np.cross(R_G, v)])
    np.testing.assert_allclose(params.M_RB @ np.concatenate([v, w]), expected, atol=1e-13)


@pytest.mark.parametrize("seed", range(5))
def test_coriolis_is_skew_symmetric(theta, theta_names, seed):
    nu = _random_nu(np.random.default_rng(seed))
    out = _call("coriolis", theta_names, nu=nu, theta=theta)
    for name in ("C", "C_RB", "C_A"):
        C = out[name]
        np.testing.assert_allclose(C + C.T, np.zeros((6, 6)), atol=1e-13, err_msg=name)
        assert nu @ C @ nu == pytest.approx(0.0, abs=1e-12), name
    np.testing.assert_allclose(out["C"], out["C_RB"] + out["C_A"], atol=1e-14)


def test_coriolis_matches_Kirchhoff_equations(params, theta, theta_names, rng):
    """C(nu) nu = [w x p; v x p + w x h] with [p; h] = M [v; w] (Fossen (3.45)/Kirchhoff)."""
    nu, nu_c = _random_nu(rng), _current(rng)
    nu_r = nu - nu_c
    out = _call("coriolis", theta_names, nu=nu, nu_c=nu_c, theta=theta)

    def kirchhoff(M, x):
        ph = M @ x
        p, h, v, w = ph[:3], ph[3:], x[:3], x[3:]
        return np.concatenate([np.cross(w, p), np.cross(v, p) + np.cross(w, h)])

    np.testing.assert_allclose(out["C_RB"] @ nu, kirchhoff(params.M_RB, nu), atol=1e-12)
    np.testing.assert_allclose(out["C_A"] @ nu_r, kirchhoff(_added_mass(), nu_r), atol=1e-12)


def test_damping_at_relative_velocity(theta, theta_names, rng):
    nu, nu_c = _random_nu(rng), _current(rng)
    D = _call("damping", theta_names, nu=nu, nu_c=nu_c, theta=theta)["D"]
    expected = np.diag(D_L_DIAG + D_Q_DIAG * np.abs(nu - nu_c))
    np.testing.assert_allclose(D, expected, atol=1e-13)


def test_restoring_at_zero_attitude(theta, theta_names, theta_values):
    g = _call("restoring", theta_names, eta=np.array([3.0, -2.0, 5.0, 0, 0, 1.1]),
              theta=theta)["g"]
    X, Y = theta_values["xgW_minus_xbB"], theta_values["ygW_minus_ybB"]
    np.testing.assert_allclose(g, [0, 0, -(W_N - B_N), -Y, X, 0], atol=1e-13)


@pytest.mark.parametrize("seed", range(5))
def test_restoring_is_rotated_weight_and_buoyancy(theta, theta_names, seed):
    """g = -[f_g + f_b; r_g x f_g + r_b x f_b], f_g = R^T [0 0 W], f_b = -R^T [0 0 B]."""
    eta = _random_eta(np.random.default_rng(seed))
    R = _Rz(eta[5]) @ _Ry(eta[4]) @ _Rx(eta[3])
    f_g = R.T @ np.array([0, 0, W_N])
    f_b = -R.T @ np.array([0, 0, B_N])
    expected = -np.concatenate([f_g + f_b, np.cross(R_G, f_g) + np.cross(R_B, f_b)])
    g = _call("restoring", theta_names, eta=eta, theta=theta)["g"]
    np.testing.assert_allclose(g, expected, atol=1e-12)


# ---------------------------------------------------------------------------------------------
# Inverse / forward dynamics
# ---------------------------------------------------------------------------------------------

@pytest.mark.parametrize("with_current", [False, True], ids=["no_current", "current"])
@pytest.mark.parametrize("seed", range(4))
def test_inverse_of_forward_dynamics_is_identity(theta, theta_names, with_current, seed):
    rng = np.random.default_rng(seed)
    eta, nu, tau = _random_eta(rng), _random_nu(rng), rng.normal(scale=30.0, size=6)
    nu_c = _current(rng) if with_current else np.zeros(6)
    nu_dot = _call("forward_dynamics", theta_names, eta=eta, nu=nu, tau=tau, nu_c=nu_c,
                   theta=theta)["nu_dot"]
    tau_back = _call("inverse_dynamics", theta_names, eta=eta, nu=nu, nu_dot=nu_dot, nu_c=nu_c,
                     theta=theta)["tau"]
    np.testing.assert_allclose(tau_back, tau, rtol=1e-12, atol=1e-10)


def test_inverse_dynamics_assembles_the_terms(params, theta, theta_names, rng):
    """tau = M_RB nu_dot + M_A (nu_dot - nu_c_dot) + C_RB nu + C_A nu_r + D nu_r + g."""
    eta, nu, nu_dot, nu_c = _random_eta(rng), _random_nu(rng), rng.normal(size=6), _current(rng)
    nu_r = nu - nu_c
    C = _call("coriolis", theta_names, nu=nu, nu_c=nu_c, theta=theta)
    D = _call("damping", theta_names, nu=nu, nu_c=nu_c, theta=theta)["D"]
    g = _call("restoring", theta_names, eta=eta, theta=theta)["g"]
    nu_c_dot = np.concatenate([-np.cross(nu[3:], nu_c[:3]), np.zeros(3)])
    expected = (params.M_RB @ nu_dot + _added_mass() @ (nu_dot - nu_c_dot) + C["C_RB"] @ nu
                + C["C_A"] @ nu_r + D @ nu_r + g)
    tau = _call("inverse_dynamics", theta_names, eta=eta, nu=nu, nu_dot=nu_dot, nu_c=nu_c,
                theta=theta)["tau"]
    np.testing.assert_allclose(tau, expected, rtol=1e-13, atol=1e-11)


def test_current_derivative_is_rotation_of_a_constant_NED_current(rng):
    """v_c = R^T v_c^n with v_c^n constant: d/dt v_c = -omega x v_c (finite difference)."""
    eta, nu = _random_eta(rng), _random_nu(rng)
    v_c_n = rng.normal(size=3)
    angles_dot = Tzyx(eta[3], eta[4]) @ nu[3:]
    h = 1e-6
    v_c = lambda a: Rzyx(*a).T @ v_c_n  # noqa: E731
    fd = (v_c(eta[3:] + h * angles_dot) - v_c(eta[3:] - h * angles_dot)) / (2 * h)
    nu_c = np.concatenate([v_c(eta[3:]), np.zeros(3)])
    np.testing.assert_allclose(oracle.nu_c_dot(nu, nu_c), np.concatenate([fd, np.zeros(3)]),
                               atol=1e-8)


@pytest.mark.parametrize("seed", range(4))
def test_kinetic_energy_rate_equals_power(theta_values, seed):
    """nu_c = 0, D = 0, g = 0: d/dt (1/2 nu^T M nu) = nu^T tau, by finite difference in time."""
    values = dict(theta_values)
    for k in list(values):
        if k.startswith(("DL_", "DQ_")) or k in ("W_minus_B", "xgW_minus_xbB", "ygW_minus_ybB",
                                                  "zgW_minus_zbB"):
            values[k] = 0.0
    names = list(values)
    th = pack_theta(values, names)
    rng = np.random.default_rng(seed)
    eta, nu, tau = _random_eta(rng), _random_nu(rng), rng.normal(scale=20.0, size=6)
    M = _call("mass_matrix", names, theta=th)["M"]

    def f(x):
        return _call("forward_dynamics", names, eta=eta, nu=x, tau=tau, theta=th)["nu_dot"]

    def energy(x):
        return 0.5 * x @ M @ x

    # one RK4 step forward and backward (eta does not enter without g), central difference
    def rk4(x, h):
        k1 = f(x); k2 = f(x + h / 2 * k1); k3 = f(x + h / 2 * k2); k4 = f(x + h * k3)  # noqa: E702
        return x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)

    h = 1e-5
    dE_dt = (energy(rk4(nu, h)) - energy(rk4(nu, -h))) / (2 * h)
    assert dE_dt == pytest.approx(nu @ tau, rel=1e-7, abs=1e-9)
    assert nu @ M @ f(nu) == pytest.approx(nu @ tau, rel=1e-12, abs=1e-10)


def test_moving_with_the_water_leaves_only_rigid_body_terms(params, theta, theta_names, rng):
    """nu = nu_c (no rotation), nu_dot = 0: hydrodynamic terms vanish, tau = C_RB(nu) nu + g."""
    eta = _random_eta(rng)
    nu_c = _current(rng)
    nu = nu_c.copy()
    tau = _call("inverse_dynamics", theta_names, eta=eta, nu=nu, nu_dot=np.zeros(6), nu_c=nu_c,
                theta=theta)["tau"]
    C_RB = _call("coriolis", theta_names, nu=nu, nu_c=nu_c, theta=theta)["C_RB"]
    g = _call("restoring", theta_names, eta=eta, theta=theta)["g"]
    np.testing.assert_allclose(tau, C_RB @ nu + g, atol=1e-12)
    # ... and damping / added-mass Coriolis are exactly zero there
    assert not np.any(_call("coriolis", theta_names, nu=nu, nu_c=nu_c, theta=theta)["C_A"])
    D = _call("damping", theta_names, nu=nu, nu_c=nu_c, theta=theta)["D"]
    np.testing.assert_allclose(D, np.diag(D_L_DIAG), atol=0)


# ---------------------------------------------------------------------------------------------
# theta name interpretation
# ---------------------------------------------------------------------------------------------

def _without(names, name):
    return [n for n in names if n != name]


@pytest.mark.parametrize("mutate, match", [
    (lambda n: n + ["X_u"], r"unknown theta name.*X_u"),
    (lambda n: n + ["MA_21"], r"unknown theta name.*MA_21"),
    (lambda n: n + ["DQ_7"], r"unknown theta name.*DQ_7"),
    (lambda n: _without(n, "MA_26"), r"missing theta name.*MA_26"),
    (lambda n: _without(n, "m"), r"missing theta name.*'m'"),
    (lambda n: _without(n, "zgW_minus_zbB"), r"missing theta name.*zgW_minus_zbB"),
    (lambda n: n + ["DL_12"], r"mixes diagonal"),
    (lambda n: n + ["I_xx"], r"duplicate theta name.*I_xx"),
], ids=["unknown", "lower_triangle_MA", "DQ_out_of_range", "missing_MA", "missing_m",
        "missing_restoring", "mixed_DL", "duplicate"])
def test_theta_name_errors(theta_names, mutate, match):
    names = mutate(list(theta_names))
    with pytest.raises(ThetaNameError, match=match):
        unpack_theta(np.zeros(len(names)), names)
    with pytest.raises(ValueError, match=match):
        evaluate("mass_matrix", {"theta": np.zeros(len(names))}, names)


def test_theta_order_does_not_matter(theta_values, theta_names, rng):
    order = rng.permutation(len(theta_names))
    shuffled = [theta_names[k] for k in order]
    th_a = pack_theta(theta_values, theta_names)
    th_b = pack_theta(theta_values, shuffled)
    assert not np.array_equal(th_a, th_b)
    inputs = {"eta": _random_eta(rng), "nu": _random_nu(rng), "nu_dot": rng.normal(size=6),
              "tau": rng.normal(size=6), "nu_c": _current(rng)}
    for function, (ins, outs) in FUNCTIONS.items():
        if "theta" not in ins:
            continue
        a = evaluate(function, {**inputs, "theta": th_a}, theta_names)
        b = evaluate(function, {**inputs, "theta": th_b}, shuffled)
        for name in outs:
            np.testing.assert_array_equal(a[name], b[name], err_msg=f"{function}.{name}")


def test_full_DL_names(theta_values, rng):
    D_L_full = np.diag(D_L_DIAG)
    D_L_full[0, 4] = 0.7     # row 1 col 5: surge force from pitch rate
    D_L_full[4, 0] = -0.2    # not symmetric on purpose
    D_L_full[1, 5] = 0.4
    values = _theta_values(D_L_full)
    names = list(values)
    assert "DL_15" in names and "DL_1" not in names
    th = pack_theta(values, names)
    nu, nu_c = _random_nu(rng), _current(rng)
    D = _call("damping", names, nu=nu, nu_c=nu_c, theta=th)["D"]
    np.testing.assert_allclose(D, D_L_full + np.diag(D_Q_DIAG * np.abs(nu - nu_c)), atol=1e-13)
    assert D[0, 4] == pytest.approx(0.7) and D[4, 0] == pytest.approx(-0.2)
    # with zero off-diagonals the full form reproduces the diagonal form
    diag_values = _theta_values(np.diag(D_L_DIAG))
    diag_names = list(diag_values)
    eta = _random_eta(rng)
    tau_full = _call("inverse_dynamics", diag_names, eta=eta, nu=nu, nu_dot=nu, nu_c=nu_c,
                     theta=pack_theta(diag_values, diag_names))["tau"]
    tau_diag = _call("inverse_dynamics", list(theta_values), eta=eta, nu=nu, nu_dot=nu,
                     nu_c=nu_c, theta=pack_theta(theta_values, list(theta_values)))["tau"]
    np.testing.assert_allclose(tau_full, tau_diag, rtol=1e-14, atol=1e-12)


def test_pack_theta_rejects_missing_and_extra_values(theta_values, theta_names):
    with pytest.raises(ThetaNameError, match="missing values.*'m'"):
        pack_theta({k: v for k, v in theta_values.items() if k != "m"}, theta_names)
    with pytest.raises(ThetaNameError, match="without a name slot.*extra"):
        pack_theta({**theta_values, "extra": 1.0}, theta_names)


# ---------------------------------------------------------------------------------------------
# evaluate(): interface
# ---------------------------------------------------------------------------------------------

def test_evaluate_output_names_shapes_and_dtype(theta, theta_names, rng):
    inputs = {"eta": _random_eta(rng), "nu": _random_nu(rng), "nu_dot": rng.normal(size=6),
              "tau": rng.normal(size=6), "nu_c": _current(rng), "theta": theta}
    for function, (_, outs) in FUNCTIONS.items():
        out = evaluate(function, inputs, theta_names)
        assert tuple(out) == outs
        for name, value in out.items():
            assert value.dtype == np.float64
            assert value.shape == ((6,) if name in ("g", "tau", "nu_dot") else (6, 6)), name
            assert np.all(np.isfinite(value))


def test_evaluate_defaults_nu_and_nu_c_to_zero(theta, theta_names, rng):
    eta, nu_dot = _random_eta(rng), rng.normal(size=6)
    a = evaluate("inverse_dynamics", {"eta": eta, "nu_dot": nu_dot, "theta": theta}, theta_names)
    b = evaluate("inverse_dynamics", {"eta": eta, "nu_dot": nu_dot, "theta": theta,
                                      "nu": np.zeros(6), "nu_c": np.zeros(6)}, theta_names)
    np.testing.assert_array_equal(a["tau"], b["tau"])
    k = evaluate("kinematics", {"eta": eta}, None)
    np.testing.assert_array_equal(k["J_inv_dot"], np.zeros((6, 6)))


def test_evaluate_accepts_column_vectors(theta, theta_names, rng):
    eta, nu = _random_eta(rng), _random_nu(rng)
    a = evaluate("coriolis", {"nu": nu, "theta": theta}, theta_names)
    b = evaluate("coriolis", {"nu": nu.reshape(6, 1), "theta": theta.reshape(-1, 1)},
                 theta_names)
    np.testing.assert_array_equal(a["C"], b["C"])
    np.testing.assert_array_equal(evaluate("kinematics", {"eta": eta.reshape(1, 6)})["J"], J(eta))


@pytest.mark.parametrize("function, inputs, match", [
    ("kinetics", {"eta": np.zeros(6)}, r"unknown oracle function 'kinetics'"),
    ("restoring", {"theta": "THETA"}, r"missing input.*'eta'"),
    ("forward_dynamics", {"eta": np.zeros(6), "theta": "THETA"}, r"missing input.*'tau'"),
    ("restoring", {"eta": np.zeros(5), "theta": "THETA"}, r"'eta' has shape \(5,\)"),
    ("damping", {"nu": np.zeros((6, 6)), "theta": "THETA"}, r"'nu' has shape \(6, 6\)"),
    ("mass_matrix", {"theta": np.zeros(3)}, r"'theta' has shape \(3,\)"),
    ("kinematics", {"eta": np.zeros(6), "nuc": np.zeros(6)}, r"unknown input.*'nuc'"),
], ids=["unknown_function", "missing_eta", "missing_tau", "short_eta", "matrix_nu",
        "short_theta", "typo_input"])
def test_evaluate_input_errors(theta, theta_names, function, inputs, match):
    inputs = {k: (theta if isinstance(v, str) else v) for k, v in inputs.items()}
    with pytest.raises(ValueError, match=match):
        evaluate(function, inputs, theta_names)


def test_evaluate_needs_theta_names_for_theta(theta):
    with pytest.raises(ValueError, match="theta_names"):
        evaluate("mass_matrix", {"theta": theta}, None)


# ---------------------------------------------------------------------------------------------
# Independence of the witness
# ---------------------------------------------------------------------------------------------

def test_oracle_imports_neither_casadi_nor_the_rest_of_codegen():
    folder = pathlib.Path(oracle.__file__).parent
    for path in sorted(folder.glob("*.py")):
        tree = ast.parse(path.read_text(), filename=str(path))
        for node in ast.walk(tree):
            if isinstance(node, ast.Import):
                modules = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                if node.level > 1:
                    pytest.fail(f"{path.name}: relative import beyond the oracle package")
                modules = [] if node.level == 1 else [node.module or ""]
            else:
                continue
            for mod in modules:
                root = mod.split(".")[0]
                assert root not in ("casadi", "codegen"), f"{path.name} imports {mod}"
