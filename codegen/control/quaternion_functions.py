"""The controller functions of a spec with ``[control] attitude = "quaternion"``: the tick's
functions of the quaternion variant (docs/design.md, "Quaternion attitude").

Pose vectors carry 7 numbers, [p (NED, m); q (unit quaternion body -> NED, scalar first)];
rates and accelerations 6, [NED linear; the reference's body angular].
"""

from __future__ import annotations

import casadi as ca

from codegen.control.law import ControlModel
from codegen.control.quaternion_law import QuaternionLaw
from codegen.control.quaternion_reference import attitude_rates, quaternion_reference_step
from codegen.model.functions import ModelFunction, Port

POSE = "m, -"


def quaternion_functions(cm: ControlModel, prefix: str, common: dict[str, Port]) -> list[ModelFunction]:
    """The functions of the variant; ``common``: the ports the Euler variant shares
    (control/functions.py common_ports: nu, theta_hat, theta_b)."""
    ql = QuaternionLaw(cm)
    c = cm.spec.control
    s = ql.sym
    n_b = len(cm.base.names)
    theta_hat = ca.SX.sym("theta_hat", n_b)
    theta_b = ca.SX.sym("theta_b", n_b)
    x_d = {"p_d": ca.SX.sym("p_d", 3), "q_d": ca.SX.sym("q_d", 4)}
    diag_in = {k: ca.SX.sym(k, 6) for k in ("e", "sigma", "sigma_q")}
    sym = {"eta": ca.vertcat(s["p"], s["q"]), "nu": s["nu"], "x_r": ca.vertcat(s["p_r"], s["q_r"]),
           "xr_dot": ca.vertcat(s["pr_dot"], s["w_r"]), "xr_ddot": ca.vertcat(s["pr_ddot"], s["w_r_dot"]),
           "x_d": ca.vertcat(x_d["p_d"], x_d["q_d"]), "theta_hat": theta_hat, "theta_b": theta_b, **diag_in}
    ports = {
        **common,
        "eta": Port("eta", (7, 1), POSE, "NED position and unit quaternion body->NED (measured)"),
        "x_r": Port("x_r", (7, 1), POSE, "reference position and attitude quaternion"),
        "xr_dot": Port("xr_dot", (6, 1), "m/s, rad/s", "reference NED velocity and body rate", "zeros"),
        "xr_ddot": Port("xr_ddot", (6, 1), "m/s^2, rad/s^2", "their derivatives", "zeros"),
        "x_d": Port("x_d", (7, 1), POSE, "set-point position and attitude quaternion"),
        "e": Port("e", (6, 1), "m, rad", "tracking error [p - p_r; 2 eps_e] (control_step)"),
        "sigma": Port("sigma", (6, 1), "", "sliding vector (control_step)"),
        "sigma_q": Port("sigma_q", (6, 1), "", "body sliding vector J_q^-1 sigma (control_step)"),
    }
    vec = lambda name, desc, unit="", n=6: Port(name, (n, 1), unit, desc)  # noqa: E731
    scalar = lambda name, desc: Port(name, (1, 1), "", desc)  # noqa: E731
    err = ql.err
    V_true, L_true, V_e = ql.lyapunov(theta_b, theta_hat)
    V, L = cm.diagnostics(s["nu"], diag_in["e"], diag_in["sigma"], diag_in["sigma_q"], theta_hat)
    p_n, v_n, a_n, q_n, w_n, wdot_n = quaternion_reference_step(
        c.omega, c.zeta, c.period, s["p_r"], s["pr_dot"], s["q_r"], s["w_r"], x_d["p_d"], x_d["q_d"])
    W, Z = c.omega[0:3], c.zeta[0:3]
    accel_p = ca.DM(W * W) * (x_d["p_d"] - s["p_r"]) - ca.DM(2 * Z * W) * s["pr_dot"]
    _, accel_w = attitude_rates(c.omega, c.zeta, s["q_r"], s["w_r"], x_d["q_d"])
    state = ("eta", "nu", "x_r", "xr_dot", "xr_ddot")
    table = [
        ("control_step", "the quaternion law: tau, sigma, sigma_q, e = [p - p_r; 2 eps_e] and "
         "theta_hat_dot (27) before projection, shared subexpressions once",
         state + ("theta_hat",),
         [(vec("tau", "commanded generalised force", "N, N m"), ql.tau(theta_hat)),
          (vec("sigma", "sliding vector t11 e_dot + T12 e"), err.sigma),
          (vec("sigma_q", "body sliding vector J_q^-1 sigma"), err.sigma_q),
          (vec("e", "tracking error [p - p_r; 2 eps_e]", "m, -"), err.e),
          (vec("theta_hat_dot", "rate of the estimates before projection", "per s", n_b),
           ql.theta_hat_dot())]),
        ("diagnostics", "V (12) and L (11) with theta_hat as truth, from control_step's e, sigma, "
         "sigma_q (e_dot = (sigma - T12 e) / t11)",
         ("nu", "e", "sigma", "sigma_q", "theta_hat"),
         [(scalar("V", "Lyapunov function, estimates as truth"), V),
          (scalar("L", "its dissipation, estimates as truth"), L)]),
        ("lyapunov", "V (12), L_q (11) at the true parameters (dV/dt = -L_q) and V_e (26): the "
         "SIL's log",
         state + ("theta_b", "theta_hat"),
         [(scalar("V", "Lyapunov function (12)"), V_true), (scalar("L", "its dissipation L_q"), L_true),
          (scalar("V_e", "V plus the parameter-error energy (26)"), V_e)]),
        ("reference_model", f"one {c.period:g} s step on the sphere (x_d held): position exact, "
         "attitude RK4, q_r normalised; turns the short way",
         ("x_r", "xr_dot", "x_d"),
         [(vec("x_r_next", "reference pose", POSE, 7), ca.vertcat(p_n, q_n)),
          (vec("xr_dot_next", "reference velocity and body rate"), ca.vertcat(v_n, w_n)),
          (vec("xr_ddot_next", "their derivatives"), ca.vertcat(a_n, wdot_n))]),
        ("reference_accel", "the reference filter's accelerations at a state (the loop's restart)",
         ("x_r", "xr_dot", "x_d"),
         [(vec("xr_ddot", "reference acceleration and angular acceleration"),
           ca.vertcat(accel_p, accel_w))]),
    ]
    out = []
    for short, description, in_names, outs in table:
        f = ca.Function(f"{prefix}_{short}", [sym[k] for k in in_names], [e for _, e in outs],
                        list(in_names), [p.name for p, _ in outs])
        out.append(ModelFunction(short, description, tuple(ports[k] for k in in_names),
                                 tuple(p for p, _ in outs), f))
    return out
