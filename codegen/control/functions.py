"""The controller functions the exporter generates (docs/controller.md, "Generated functions"),
one list for both attitudes, in the model's Port/ModelFunction description; pose ports have the
attitude's 6 or 7 numbers (control/attitude.py)."""

from __future__ import annotations

import casadi as ca

from codegen.model.functions import ModelFunction, Port, functions_of
from codegen.control.law import STATE, ControlModel


def control_functions(cm: ControlModel, prefix: str) -> list[ModelFunction]:
    n_b = len(cm.base.names)
    c, att, err = cm.spec.control, cm.attitude, cm.err
    base = ("see base parameter layout", "nominal", "theta_b")
    ports = {
        "nu": Port("nu", (6, 1), "m/s, rad/s", "body velocity (measured)", "zeros"),
        "theta_hat": Port("theta_hat", (n_b, 1), base[0], "estimated base parameters", *base[1:]),
        "theta_b": Port("theta_b", (n_b, 1), base[0], "true base parameters (for V, L)", *base[1:]),
        **att.ports,
        "e": Port("e", (6, 1), "m, rad", f"{att.error_text} (control_step)"),
        "sigma": Port("sigma", (6, 1), "", "inertial sliding vector (control_step)"),
        "sigma_q": Port("sigma_q", (6, 1), "", "body sliding vector J^-1 sigma (control_step)"),
    }
    sym = {**{k: ca.SX.sym(k, *p.shape) for k, p in ports.items()}, **cm.sym}  # cm's states
    theta_hat, theta_b = sym["theta_hat"], sym["theta_b"]
    vec = lambda name, desc, unit="", n=6: Port(name, (n, 1), unit, desc)  # noqa: E731
    scalar = lambda name, desc: Port(name, (1, 1), "", desc)  # noqa: E731
    V, L, V_e = cm.lyapunov(theta_b, theta_hat)
    V_hat, L_hat = cm.diagnostics(sym["nu"], sym["e"], sym["sigma"], sym["sigma_q"], theta_hat)
    reference = (sym["x_r"], sym["xr_dot"], sym["x_d"])
    x_n, v_n, a_n = att.reference_step(c.omega, c.zeta, c.period, *reference)
    sigma = vec("sigma", "inertial sliding vector t11 e_dot + T12 e")
    tau = (vec("tau", "commanded generalised force", "N, N m"), cm.tau(theta_hat))
    table = [
        ("control_law", "(19)-(21): tau = psi_q theta_hat + u_q*, and the sliding vector sigma",
         STATE + ("theta_hat",),
         [tau, (sigma, err.sigma), (vec("s_q", "(21) J^-1 (t11 xr_dot - T12 e)"), err.s_q)]),
        ("regressor", "(18): psi_q with psi_q theta_b = (1/t11)(M s_q_dot + C s_q + D s_q) + g",
         STATE, [(Port("psi", (6, n_b), "", "regressor over the base parameters"), cm.psi)]),
        ("adaptation", "(27): theta_hat_dot = -t11 Gamma psi_q^T J^-1 sigma"
         + (" with projection onto the bounds" if c.projection else ""),
         STATE + ("theta_hat",),
         [(vec("theta_hat_dot", "rate of the estimates", "per s", n_b),
           cm.theta_hat_dot(theta_hat, c.projection))]),
        ("lyapunov", "(12), (11), (26): V, L (dV/dt = -L for exact parameters) and V_e",
         STATE + ("theta_b", "theta_hat"),
         [(scalar("V", "Lyapunov function (12)"), V), (scalar("L", "its dissipation (11)"), L),
          (scalar("V_e", "V plus the parameter-error energy (26)"), V_e)]),
        ("control_step", "the tick's controller in one function (shared subexpressions computed "
         "once): tau (19), sigma, sigma_q, e (for the diagnostics) and theta_hat_dot (27) before "
         "projection (the loop clamps after the Euler step, which gives the projected step exactly)",
         STATE + ("theta_hat",),
         [tau, (sigma, err.sigma), (vec("sigma_q", "body sliding vector J^-1 sigma"), err.sigma_q),
          (vec("e", att.error_text, "m, rad"), err.e),
          (vec("theta_hat_dot", "rate of the estimates before projection", "per s", n_b),
           cm.theta_hat_dot(theta_hat, False))]),
        ("diagnostics", "V (12) and L (11) with theta_hat as truth, from control_step's e, sigma, "
         "sigma_q (e_dot = (sigma - T12 e) / t11; no trigonometry): off the tick's hot path",
         ("nu", "e", "sigma", "sigma_q", "theta_hat"),
         [(scalar("V", "Lyapunov function (12), estimates as truth"), V_hat),
          (scalar("L", "dissipation (11), estimates as truth"), L_hat)]),
        ("reference_model", att.reference_text.format(period=c.period),
         ("x_r", "xr_dot", "x_d"),
         [(vec("x_r_next", "reference position", "", 6) if att.pose == 6
           else vec("x_r_next", "reference pose", ports["x_r"].unit, 7), x_n),
          (vec("xr_dot_next", "reference velocity"), v_n),
          (vec("xr_ddot_next", "reference acceleration"), a_n)]),
        ("reference_accel", "the reference filter's acceleration at a state (the loop's restart)",
         ("x_r", "xr_dot", "x_d"),
         [(vec("xr_ddot", "reference acceleration"),
           att.reference_accel(c.omega, c.zeta, *reference))]),
    ]
    return functions_of(table, sym, ports, prefix)
