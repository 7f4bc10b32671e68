"""The spec's schema: its tables and keys (required, optional), constants and tolerances.

To add a table: register it in _TABLES, give its keys in _KEYS, write its parser (tables.py,
thrusters.py or control_table.py), call it from files.parse_spec() and add its fields to
types.VehicleSpec. Unregistered tables and keys are reported as errors.
"""

from __future__ import annotations

import re

DEFAULT_VEHICLE = "bluerov2_heavy"
SI_UNITS = {"length": "m", "mass": "kg", "time": "s", "angle": "rad", "force": "N",
            "body_frame": "x forward, y starboard, z down (SNAME)", "earth_frame": "NED"}
THRUST_KINDS = ("polynomial", "quadratic")
ATTITUDES = ("euler", "quaternion")                       # control.attitude
ALLOCATION_METHODS = ("scale", "constrained")             # allocation.method (first: default)
DEFAULT_EPSILON = 1e-3     # allocation.epsilon: effort weight relative to lambda_max(B_S^T W_tau B_S)
MAX_CONSTRAINED_THRUSTERS = 12   # allocation.method = "constrained": the box QP's largest size
ADAPT_GROUPS = ("mass", "damping", "restoring", "bias")   # groups of the base parameter set
DEFAULT_ADAPT = ("mass", "damping", "restoring")          # adapted when `adapt` is not given

# Top-level tables, name -> required
_TABLES = {"vehicle": True, "units": True, "rigid_body": True, "added_mass": True,
           "damping": True, "restoring": True, "thrust_models": True, "thrusters": True,
           "allocation": False, "control": False, "fly": False}

# Optional keys of every thrust model: the command range and the thruster's dynamics (SIL plant)
_DYNAMICS_KEYS = ("n_range", "time_constant", "rate_limit", "deadband")

# Keys of each table: (required, optional).
_KEYS = {
    "vehicle": (("name", "sources"), ("description",)),
    "units": (tuple(SI_UNITS), ()),
    "rigid_body": (("mass", "r_g", "inertia", "inertia_about"), ()),
    "added_mass": (("M_A",), ()),
    "damping": (("linear", "quadratic"), ()),
    "restoring": (("rho", "g", "volume", "r_b"), ()),
    "polynomial": (("kind", "powers", "coefficients"), (*_DYNAMICS_KEYS, "pwm_table")),
    "quadratic": (("kind", "K"), (*_DYNAMICS_KEYS, "pwm_table")),
    "thrusters": (("name", "position", "direction", "model"),
                  ("thrust_min", "thrust_max", "pwm_min", "pwm_neutral", "pwm_max", "pwm_deadband",
                   "reversed", "channel")),
    "allocation": ((), ("controlled_dofs", "weights", "method", "priority", "epsilon")),
    "fly": ((), ("stale_periods", "esc_arming_hold", "state_rate", "gcs_system_id", "mode",
                 "overrun_periods")),
    "control": (("period", "R", "q1", "q2", "omega", "zeta"),
                ("adapt", "K_theta", "projection", "bounds_percent", "bounds", "attitude")),
}

# PWM of an ESC [us] (the BlueROV2's Basic ESC: 1100-1900, stopped at 1500 and within +-30 of it
# (docs/fly.md)); RC_CHANNELS_OVERRIDE carries 18 channels; the [fly] table's defaults
PWM_DEFAULTS = {"pwm_min": 1100.0, "pwm_neutral": 1500.0, "pwm_max": 1900.0, "pwm_deadband": 30.0}
PWM_LIMITS = (500.0, 2500.0)     # us: any servo pulse; 0 and 65535 mean "release" and "ignore"
MAX_CHANNELS = 18
FLY_DEFAULTS = {"stale_periods": 5, "esc_arming_hold": 3.0, "state_rate": 50.0,
                "gcs_system_id": 255, "mode": "MANUAL", "overrun_periods": 1.0}
ARDUSUB_MODES = {"STABILIZE": 0, "ACRO": 1, "ALT_HOLD": 2, "AUTO": 3, "GUIDED": 4, "CIRCLE": 7,
                 "SURFACE": 9, "POSHOLD": 16, "MANUAL": 19, "MOTOR_DETECT": 20,
                 "SURFTRAK": 21}   # ArduSub/mode.h, Mode::Number

_C_NAME = re.compile(r"[a-z][a-z0-9_]*\Z")        # vehicle name: prefix of every C symbol
_THRUSTER_NAME = re.compile(r"[A-Za-z][A-Za-z0-9_]*\Z")  # thruster name

# Tolerances and limits of the checks
_SYM_RTOL = 1e-9       # symmetry, relative to the largest |entry|
_PSD_RTOL = 1e-9       # smallest eigenvalue >= -_PSD_RTOL * largest |eigenvalue|
_TRIANGLE_RTOL = 1e-9  # principal moments: I1 + I2 >= I3 (1 - _TRIANGLE_RTOL)
_UNIT_TOL = 1e-6       # | |d| - 1 | of a thruster direction
_RANK_RTOL = 1e-9      # singular values below _RANK_RTOL * sigma_max count as zero
_MAX_MAGNITUDE = 1e12  # |any number| in a spec
_GRID = 10001          # points on n_range where a thrust curve's derivative is checked


def schema_keys() -> list[str]:
    """Every documented key of the schema as ``table.key`` (``thrust_models.<name>.key`` for the
    thrust models, ``thrusters[].key`` for each thruster)."""
    out = []
    for table in _TABLES:
        if table == "thrust_models":
            keys = {k for kind in THRUST_KINDS for group in _KEYS[kind] for k in group}
            out += [f"thrust_models.<name>.{k}" for k in sorted(keys)]
        else:
            prefix = "thrusters[]" if table == "thrusters" else table
            out += [f"{prefix}.{k}" for group in _KEYS[table] for k in group]
    return out
