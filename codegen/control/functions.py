"""The controller functions the exporter generates (same Port/ModelFunction description as the
model): control_law, regressor, adaptation, lyapunov, reference_model."""

from __future__ import annotations

import casadi as ca

from codegen.model.functions import ModelFunction, Port
from codegen.control.law import ControlModel
from codegen.control.reference import reference_step


def common_ports(n_b: int) -> dict[str, Port]:
    """The ports both attitude variants share: the measured body velocity and the estimated and
    true base parameters."""
    base = ("see base parameter layout", "nominal", "theta_b")
    return {
        "nu": Port("nu", (6, 1), "m/s, rad/s", "body velocity (measured)", "zeros"),
        "theta_hat": Port("theta_hat", (n_b, 1), base[0], "estimated base parameters", *base[1:]),
        "theta_b": Port("theta_b", (n_b, 1), base[0], "true base parameters (for V, L)", *base[1:]),
    }


def control_functions(cm: ControlModel, prefix: str) -> list[ModelFunction]:
    if cm.spec.control.attitude == "quaternion":
        from codegen.control.quaternion_functions import quaternion_functions
        return quaternion_functions(cm, prefix, common_ports(len(cm.base.names)))
    n_b = len(cm.base.names)
    c = cm.spec.control
    sx = cm.sym
    ports = {
        **common_ports(n_b),
        "eta": Port("eta", (6, 1), "m, rad", "NED position and Euler angles (measured)"),
        "x_r": Port("x_r", (6, 1), "m, rad", "reference position (reference model state)"),
        "xr_dot": Port("xr_dot", (6, 1), "m/s, rad/s", "reference velocity (NED, Euler rates)", "zeros"),
        "xr_ddot": Port("xr_ddot", (6, 1), "m/s^2, rad/s^2", "reference acceleration", "zeros"),
        "x_d": Port("x_d", (6, 1), "m, rad", "set-point (yaw wrapped to the nearest equivalent)"),
        "e": Port("e", (6, 1), "m, rad", "tracking error eta - x_r, yaw wrapped (control_step)"),
        "sigma": Port("sigma", (6, 1), "", "inertial sliding vector (control_step)"),
        "sigma_q": Port("sigma_q", (6, 1), "", "body sliding vector J^-1 sigma (control_step)"),
    }
    theta_hat = ca.SX.sym("theta_hat", n_b)
    theta_b = ca.SX.sym("theta_b", n_b)
    x_d = ca.SX.sym("x_d", 6)
    diag_in = {k: ca.SX.sym(k, 6) for k in ("e", "sigma", "sigma_q")}
    sym = dict(sx, theta_hat=theta_hat, theta_b=theta_b, x_d=x_d, **diag_in)
    vec = lambda name, desc, unit="", n=6: Port(name, (n, 1), unit, desc)  # noqa: E731
    scalar = lambda name, desc: Port(name, (1, 1), "", desc)  # noqa: E731
    state = ("eta", "nu", "x_r", "xr_dot", "xr_ddot")
    V, L, V_e = cm.lyapunov(theta_b, theta_hat)
    V_hat, L_hat = cm.diagnostics(sx["nu"], diag_in["e"], diag_in["sigma"], diag_in["sigma_q"],
                                  theta_hat)
    x_n, v_n, a_n = reference_step(c.omega, c.zeta, c.period, sx["x_r"], sx["xr_dot"], x_d)
    table = [
        ("control_law", "(19)-(21): tau = psi_q theta_hat + u_q*, and the sliding vector sigma",
         state + ("theta_hat",),
         [(vec("tau", "commanded generalised force", "N, N m"), cm.tau(theta_hat)),
          (vec("sigma", "inertial sliding vector t11 e_dot + T12 e"), cm.err.sigma),
          (vec("s_q", "(21) J^-1 (t11 xr_dot - T12 e)"), cm.err.s_q)]),
        ("regressor", "(18): psi_q with psi_q theta_b = (1/t11)(M s_q_dot + C s_q + D s_q) + g",
         state, [(Port("psi", (6, n_b), "", "regressor over the base parameters"), cm.psi)]),
        ("adaptation", "(27): theta_hat_dot = -t11 Gamma psi_q^T J^-1 sigma"
         + (" with projection onto the bounds" if c.projection else ""),
         state + ("theta_hat",),
         [(vec("theta_hat_dot", "rate of the estimates", "per s", n_b),
           cm.theta_hat_dot(theta_hat, c.projection))]),
        ("lyapunov", "(12), (11), (26): V, L (dV/dt = -L for exact parameters) and V_e",
         state + ("theta_b", "theta_hat"),
         [(scalar("V", "Lyapunov function (12)"), V), (scalar("L", "its dissipation (11)"), L),
          (scalar("V_e", "V plus the parameter-error energy (26)"), V_e)]),
        ("control_step", "the tick's controller in one function (shared subexpressions computed "
         "once): tau (19), sigma, sigma_q, e (for the diagnostics) and theta_hat_dot (27) before "
         "projection (the loop clamps after the Euler step, which gives the projected step exactly)",
         state + ("theta_hat",),
         [(vec("tau", "commanded generalised force", "N, N m"), cm.tau(theta_hat)),
          (vec("sigma", "inertial sliding vector t11 e_dot + T12 e"), cm.err.sigma),
          (vec("sigma_q", "body sliding vector J^-1 sigma"), cm.err.sigma_q),
          (vec("e", "tracking error eta - x_r, yaw wrapped", "m, rad"), cm.err.e),
          (vec("theta_hat_dot", "rate of the estimates before projection", "per s", n_b),
           cm.theta_hat_dot(theta_hat, False))]),
        ("diagnostics", "V (12) and L (11) with theta_hat as truth, from control_step's e, sigma, "
         "sigma_q (e_dot = (sigma - T12 e) / t11; no trigonometry): off the tick's hot path",
         ("nu", "e", "sigma", "sigma_q", "theta_hat"),
         [(scalar("V", "Lyapunov function (12), estimates as truth"), V_hat),
          (scalar("L", "dissipation (11), estimates as truth"), L_hat)]),
        ("reference_model", f"(9) one exact step of {c.period:g} s (x_d held), yaw set-point wrapped",
         ("x_r", "xr_dot", "x_d"),
         [(vec("x_r_next", "reference position"), x_n), (vec("xr_dot_next", "reference velocity"), v_n),
          (vec("xr_ddot_next", "reference acceleration"), a_n)]),
    ]
    out = []
    for short, description, in_names, outs in table:
        f = ca.Function(f"{prefix}_{short}", [sym[k] for k in in_names], [e for _, e in outs],
                        list(in_names), [p.name for p, _ in outs])
        out.append(ModelFunction(short, description, tuple(ports[k] for k in in_names),
                                 tuple(p for p, _ in outs), f))
    return out
