"""Independent numpy oracle of the 6-DOF vehicle model, written from the equations.

The witness against which the CasADi model and the generated C are judged (docs/design.md,
rung 1). It imports nothing from the rest of ``codegen`` and never imports casadi.

Entry points for verifiers: :func:`evaluate` with the signatures listed in :data:`FUNCTIONS`,
and :func:`read_vehicle` / :func:`controller_setup`, which read the vehicle spec file itself
(never the generator's numbers).
The named building blocks (``Smtrx``, ``Rzyx``, ``Tzyx``, ``J``, ``m2c``, ``gvect``, ...) are
re-exported for tests and notebooks.
"""

from __future__ import annotations

from typing import Mapping, Optional, Sequence

import numpy as np

from .allocation import allocation_matrix, command, min_norm_allocation, saturate, thrust
from .base import (BIAS_NAMES, BaseLayout, base_from_parameters, base_layout, base_names,
                   bias_of, pack_base, unpack_base)
from .dynamics import (coriolis, damping, damping_matrix, forward_dynamics, gvect,
                       inverse_dynamics, m2c, mass_matrix, nu_c_dot, restoring)
from .gains import optimal_gains, riccati_residual
from .attitude import ATTITUDES, EULER, QUATERNION
from .kinematics import (DOF_NAMES, J, J_inv, J_inv_dot, Rquat, Rzyx, Smtrx, T_inv, Tquat, Tzyx,
                         euler_to_quat, quat_conj, quat_mult, quat_to_euler, ssa)
from .law import (adaptation, closed_loop_rhs, control_law, diagnostics, h_term, lyapunov,
                  regressor, sliding_terms, tracking_errors)
from .parameters import (M_RB_matrix, ThetaLayout, ThetaNameError, VehicleParameters,
                         pack_theta, theta_layout, unpack_theta)
from .reference import (reference_rhs, reference_step, rotation_vector, sphere_accel, sphere_step,
                        wrap_setpoint)
from .setup import ControllerSetup, box_is_physical, controller_setup, folder_setup
from .tick import OracleLoop, replay
from .vehicle import (Vehicle, allocation_matrices, base_map, read_vehicle, regressor_rank,
                      theta_nominal, theta_values)

__all__ = [
    "FUNCTIONS", "evaluate", "OracleInputError", "DOF_NAMES",
    "Smtrx", "Rzyx", "Tzyx", "T_inv", "J", "J_inv", "J_inv_dot", "ssa",
    "quat_mult", "quat_conj", "Rquat", "Tquat", "euler_to_quat", "quat_to_euler",
    "ATTITUDES", "EULER", "QUATERNION",
    "M_RB_matrix", "mass_matrix", "m2c", "nu_c_dot", "coriolis", "damping_matrix", "damping",
    "gvect", "restoring", "inverse_dynamics", "forward_dynamics",
    "ThetaLayout", "ThetaNameError", "VehicleParameters", "theta_layout", "unpack_theta",
    "pack_theta",
    "BIAS_NAMES", "BaseLayout", "bias_of", "base_names", "base_layout", "unpack_base", "pack_base", "base_from_parameters",
    "optimal_gains", "riccati_residual", "wrap_setpoint", "reference_rhs", "reference_step",
    "rotation_vector", "sphere_step", "sphere_accel",
    "tracking_errors", "sliding_terms", "h_term", "control_law", "regressor", "adaptation",
    "lyapunov", "diagnostics", "closed_loop_rhs",
    "allocation_matrix", "min_norm_allocation", "saturate", "thrust", "command", "OracleLoop",
    "replay",
    "Vehicle", "ControllerSetup", "read_vehicle", "theta_values", "theta_nominal", "base_map",
    "regressor_rank", "allocation_matrices", "controller_setup", "folder_setup",
    "box_is_physical",
]

#: function name -> (input names, output names); the verifier codes against this table.
FUNCTIONS: dict[str, tuple[tuple[str, ...], tuple[str, ...]]] = {
    "kinematics": (("eta", "nu"), ("J", "J_inv", "J_inv_dot")),
    "mass_matrix": (("theta",), ("M", "M_RB", "M_A")),
    "coriolis": (("nu", "nu_c", "theta"), ("C", "C_RB", "C_A")),
    "damping": (("nu", "nu_c", "theta"), ("D",)),
    "restoring": (("eta", "theta"), ("g",)),
    "inverse_dynamics": (("eta", "nu", "nu_dot", "nu_c", "theta"), ("tau",)),
    "forward_dynamics": (("eta", "nu", "tau", "nu_c", "theta"), ("nu_dot",)),
}

_DEFAULT_ZERO = ("nu", "nu_c")
_KNOWN_INPUTS = frozenset(n for ins, _ in FUNCTIONS.values() for n in ins)


class OracleInputError(ValueError):
    """An :func:`evaluate` call with an unknown function, or a missing / malformed input."""


def _vector6(function: str, name: str, value) -> np.ndarray:
    arr = np.asarray(value, dtype=float)
    if arr.shape not in ((6,), (6, 1), (1, 6)):
        raise OracleInputError(f"{function}: input '{name}' has shape {arr.shape}, expected (6,)")
    return arr.reshape(6)


def _theta(function: str, value, theta_names: Optional[Sequence[str]]) -> VehicleParameters:
    if theta_names is None:
        raise OracleInputError(f"{function}: needs theta_names to interpret 'theta'")
    arr = np.asarray(value, dtype=float)
    n = len(theta_names)
    if arr.shape not in ((n,), (n, 1), (1, n)):
        raise OracleInputError(f"{function}: input 'theta' has shape {arr.shape}, expected "
                               f"({n},) to match theta_names")
    return unpack_theta(arr.reshape(n), theta_names)


def evaluate(function: str, inputs: Mapping[str, np.ndarray],
             theta_names: Optional[Sequence[str]] = None) -> dict[str, np.ndarray]:
    """Evaluate one oracle function by name, with named inputs and named outputs.

    Parameters
    ----------
    function : str
        A key of :data:`FUNCTIONS`.
    inputs : mapping str -> array_like
        The function's inputs by name: ``eta``, ``nu``, ``nu_dot``, ``tau``, ``nu_c`` (6,)
        and ``theta`` (n,). ``nu`` and ``nu_c`` default to zeros when absent. Column or row
        vectors ((6, 1), (1, 6)) are accepted. Inputs that belong to other functions of the
        table are ignored; names that no function takes are rejected (typo guard).
    theta_names : sequence of str, optional
        Names of the entries of ``theta`` (from the manifest); required when the function
        takes ``theta``.

    Returns
    -------
    dict str -> ndarray
        Output name -> float64 array, (6, 6) for matrices and (6,) for vectors.

    Raises
    ------
    OracleInputError (ValueError)
        Unknown function, unknown or missing input, wrong shape.
    ThetaNameError (ValueError)
        theta_names cannot be interpreted (unknown, missing, duplicate names).
    """
    if function not in FUNCTIONS:
        raise OracleInputError(f"unknown oracle function '{function}'; "
                               f"expected one of {sorted(FUNCTIONS)}")
    unknown = sorted(set(inputs) - _KNOWN_INPUTS)
    if unknown:
        raise OracleInputError(f"{function}: unknown input name(s) {unknown}; "
                               f"known inputs are {sorted(_KNOWN_INPUTS)}")
    names, outputs = FUNCTIONS[function]
    missing = [n for n in names if n not in inputs and n not in _DEFAULT_ZERO]
    if missing:
        raise OracleInputError(f"{function}: missing input(s) {missing}; takes {list(names)}")

    args: dict[str, object] = {}
    for n in names:
        if n == "theta":
            args[n] = _theta(function, inputs[n], theta_names)
        elif n in inputs:
            args[n] = _vector6(function, n, inputs[n])
        else:
            args[n] = np.zeros(6)

    if function == "kinematics":
        eta, nu = args["eta"], args["nu"]
        values = (J(eta), J_inv(eta), J_inv_dot(eta, nu))
    elif function == "mass_matrix":
        values = mass_matrix(args["theta"])
    elif function == "coriolis":
        values = coriolis(args["nu"], args["nu_c"], args["theta"])
    elif function == "damping":
        values = (damping(args["nu"], args["nu_c"], args["theta"]),)
    elif function == "restoring":
        values = (restoring(args["eta"], args["theta"]),)
    elif function == "inverse_dynamics":
        values = (inverse_dynamics(args["eta"], args["nu"], args["nu_dot"], args["nu_c"],
                                   args["theta"]),)
    else:  # forward_dynamics
        values = (forward_dynamics(args["eta"], args["nu"], args["tau"], args["nu_c"],
                                   args["theta"]),)
    return {name: np.array(v, dtype=np.float64) for name, v in zip(outputs, values)}
