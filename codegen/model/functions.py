"""The model functions the exporter generates, as CasADi Functions with named inputs/outputs.

Each entry knows its inputs (name, size, unit, default) and outputs (name, shape), so the
exporter, the manifest, the ctypes loader and `uvac eval` share one description.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import casadi as ca

from codegen.model import dynamics
from codegen.model import kinematics
from codegen.model.integrate import rk4
from codegen.model.parameters import ThetaLayout, unpack


@dataclass(frozen=True)
class Port:
    name: str
    shape: tuple[int, int]  # (rows, cols); vectors are (n, 1)
    unit: str = ""
    description: str = ""
    default: str | None = None  # "zeros", "nominal" or None (required)
    nominal: str = "theta"      # which nominal vector a "nominal" default means (theta, theta_b)


@dataclass(frozen=True)
class ModelFunction:
    """A named function: symbolic CasADi Function plus port metadata."""

    name: str
    description: str
    inputs: tuple[Port, ...]
    outputs: tuple[Port, ...]
    function: ca.Function = field(compare=False)


def model_functions(layout: ThetaLayout, prefix: str, attitude: str = "euler") -> list[ModelFunction]:
    """All model functions of a vehicle, named `<prefix>_<function>`; the plant's pose is the
    attitude's (the other functions take Euler angles)."""
    ports = {
        "eta": Port("eta", (6, 1), "m, rad", "NED position and Euler angles [x y z phi theta psi]"),
        "nu": Port("nu", (6, 1), "m/s, rad/s", "body velocity [u v w p q r]", "zeros"),
        "nu_dot": Port("nu_dot", (6, 1), "m/s^2, rad/s^2", "body acceleration", "zeros"),
        "nu_c": Port("nu_c", (6, 1), "m/s, rad/s",
                     "ocean current velocity in the body frame (constant and irrotational in NED)",
                     "zeros"),
        "tau": Port("tau", (6, 1), "N, N m", "generalised force [X Y Z K M N] on the body"),
        "theta": Port("theta", (layout.size, 1), "see theta layout", "parameter vector", "nominal"),
        "v_c": Port("v_c", (3, 1), "m/s", "ocean current in NED (constant)", "zeros"),
    }
    sym = {name: ca.SX.sym(name, *p.shape) for name, p in ports.items()}
    eta, nu, nu_dot, nu_c, tau, theta, v_c = sym.values()
    p = unpack(layout, theta)
    quaternion = attitude == "quaternion"
    plant_sym = dict(sym, eta=ca.SX.sym("eta", 7)) if quaternion else sym
    plant_ports = dict(ports, eta=Port("eta", (7, 1), "m, -", "NED position and unit quaternion "
                                       "body -> NED, scalar first")) if quaternion else ports
    eta_dot, nu_dot_plant = plant_rate(p, plant_sym["eta"], nu, tau, v_c, attitude)
    mat = lambda name, desc, unit="": Port(name, (6, 6), unit, desc)  # noqa: E731
    vec = lambda name, desc, unit="": Port(name, (6, 1), unit, desc)  # noqa: E731

    C_RB, C_A = dynamics.coriolis(p, nu, nu_c)
    table = [
        ("kinematics", "J(eta), J^-1(eta) and d/dt J^-1 along eta_dot = J nu",
         ("eta", "nu"),
         [(mat("J", "eta_dot = J nu"), kinematics.J(eta)),
          (mat("J_inv", "inverse of J"), kinematics.J_inv(eta)),
          (mat("J_inv_dot", "time derivative of J^-1 along eta_dot = J nu"),
           kinematics.J_inv_dot(eta, nu))]),
        ("mass_matrix", "M = M_RB + M_A (about CO)", ("theta",),
         [(mat("M", "total mass matrix"), p.M_RB + p.M_A),
          (mat("M_RB", "rigid-body mass matrix about CO"), p.M_RB),
          (mat("M_A", "added-mass matrix (matrix sign)"), p.M_A)]),
        ("coriolis", "C = C_RB(nu) + C_A(nu - nu_c) = m2c(M_RB, nu) + m2c(M_A, nu_r)",
         ("nu", "nu_c", "theta"),
         [(mat("C", "C_RB + C_A"), C_RB + C_A),
          (mat("C_RB", "rigid-body Coriolis-centripetal matrix"), C_RB),
          (mat("C_A", "added-mass Coriolis-centripetal matrix at nu_r"), C_A)]),
        ("damping", "D(nu_r) = D_L + diag(d_Q |nu_r|)", ("nu", "nu_c", "theta"),
         [(mat("D", "damping matrix at the relative velocity"), dynamics.damping(p, nu - nu_c))]),
        ("restoring", "g(eta): gravity and buoyancy", ("eta", "theta"),
         [(vec("g", "restoring generalised force", "N, N m"), dynamics.gvect(p, eta))]),
        ("inverse_dynamics", "tau(eta, nu, nu_dot)", ("eta", "nu", "nu_dot", "nu_c", "theta"),
         [(vec("tau", "generalised force", "N, N m"),
           dynamics.inverse_dynamics(p, eta, nu, nu_dot, nu_c))]),
        ("forward_dynamics", "nu_dot(eta, nu, tau)", ("eta", "nu", "tau", "nu_c", "theta"),
         [(vec("nu_dot", "body acceleration", "m/s^2, rad/s^2"),
           dynamics.forward_dynamics(p, eta, nu, tau, nu_c))]),
    ]
    plant = [
        ("plant_dynamics", "state derivative of the plant: eta_dot = J nu and nu_dot under tau, with "
         "a current given in NED (nu_c = [R^T v_c; 0]): what a simulator integrates"
         + ("; pose [p; q]: p_dot = R(q) v, q_dot = 1/2 T(q) omega" if quaternion else ""),
         ("eta", "nu", "tau", "v_c", "theta"),
         [(Port("eta_dot", (7, 1), "m/s, 1/s", "pose rate [p_dot; q_dot]") if quaternion
           else vec("eta_dot", "pose rate", "m/s, rad/s"), eta_dot),
          (vec("nu_dot", "body acceleration", "m/s^2, rad/s^2"), nu_dot_plant)]),
    ]
    return (functions_of(table, sym, ports, prefix)
            + functions_of(plant, plant_sym, plant_ports, prefix))


def functions_of(table, sym: dict, ports: dict, prefix: str) -> list[ModelFunction]:
    """The ModelFunctions of a table of (name, description, input names, [(Port, expression)]):
    CasADi Functions named `<prefix>_<name>` of the symbols ``sym``, the inputs' Ports from
    ``ports``."""
    out = []
    for short, description, in_names, outs in table:
        f = ca.Function(f"{prefix}_{short}", [sym[k] for k in in_names], [e for _, e in outs],
                        list(in_names), [p.name for p, _ in outs])
        out.append(ModelFunction(short, description, tuple(ports[k] for k in in_names),
                                 tuple(p for p, _ in outs), f))
    return out


def plant_rate(p, eta, nu, tau, v_c, attitude: str):
    """(pose rate, nu_dot) of the plant under tau with a current v_c given in NED (nu_c =
    [R^T v_c; 0]); the restoring force of a quaternion pose from R's bottom row (any attitude)."""
    R = kinematics.rotation(eta, attitude)
    nu_c = ca.vertcat(ca.mtimes(R.T, v_c), ca.SX.zeros(3))
    g = dynamics.gvect_down(p, R[2, :].T) if attitude == "quaternion" else None
    return (kinematics.pose_rate(eta, nu, attitude),
            dynamics.forward_dynamics(p, eta, nu, tau, nu_c, g))


def plant_rk4(plant: ModelFunction, prefix: str, attitude: str = "euler") -> ModelFunction:
    """One classical RK4 step of plant_dynamics over h, under tau plus a constant external wrench
    (its force turned into the body by each stage's R^T), a quaternion normalised after the step:
    what the SIL integrates. One generated call instead of four, and with the exporter's cse the
    stages share what depends on theta alone (the factorisation of M)."""
    ins = plant.inputs + (Port("external", (6, 1), "N, N m", "constant external wrench: force in "
                               "NED, moment in body axes", "zeros"),
                          Port("h", (1, 1), "s", "step", "zeros"))
    eta, nu, tau, v_c, theta, external, h = (ca.SX.sym(p.name, *p.shape) for p in ins)

    def rate(e, n):
        R = kinematics.rotation(e, attitude)
        tau_s = tau + ca.vertcat(ca.mtimes(R.T, external[0:3]), external[3:6])
        return plant.function(e, n, tau_s, v_c, theta)

    step = list(rk4(rate, (eta, nu), h))
    if attitude == "quaternion":   # RK4 leaves the unit sphere by O(h^5) a step
        step[0] = ca.vertcat(step[0][0:3], step[0][3:7] / ca.norm_2(step[0][3:7]))
    outs = (Port("eta_next", ins[0].shape, ins[0].unit, "pose after the step"),
            Port("nu_next", (6, 1), "m/s, rad/s", "body velocity after the step"))
    f = ca.Function(f"{prefix}_plant_rk4", [eta, nu, tau, v_c, theta, external, h], step,
                    [p.name for p in ins], [p.name for p in outs])
    return ModelFunction("plant_rk4", "one RK4 step of plant_dynamics over h with a constant "
                         "external wrench (force in NED, moment in body axes): what the SIL "
                         "integrates", ins, outs, f)
