"""Conventions of the generator side, each defined once (the bottom layer: imports nothing).

* DOF names in SNAME order (surge, sway, heave, roll, pitch, yaw): the order of eta, nu, tau;
* the embedded loop's flag bits, safe outputs and config defaults (c_runtime/include/uvac_loop.h
  gets the flags through the generated uvac_vehicle.h, the Eigen harness and the oracle through
  the manifest's ``loop`` section, so every witness agrees on names and bits without importing
  this module);
* the smallest signed angle ``ssa``, for numpy and CasADi alike;
* where the hand-written C lives.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

DOF_NAMES = ("surge", "sway", "heave", "roll", "pitch", "yaw")

# The constant bias b of the "bias" group, entering the dynamics as psi_b(eta) b with
# psi_b = blkdiag(R(Theta)^T, I3): a force along north, east, down [N] and a moment about the
# body axes [N m] (docs/controller.md, "Adaptive bias").
BIAS_NAMES = ("b_north", "b_east", "b_down", "b_K", "b_M", "b_N")

# out.flags of the embedded loop: name -> (bit, meaning); FAULT_* bits mean "safe output"
FLAGS = {
    "FAULT_INPUT": (0x01, "eta or nu has NaN/Inf"),
    "FAULT_RANGE": (0x02, "a position or speed beyond the configured limits (a sensor glitch)"),
    "FAULT_PITCH": (0x04, "pitch within pitch_margin of +-90 deg (Euler-angle singularity)"),
    "FAULT_SETPOINT": (0x08, "x_d has NaN/Inf"),
    "FAULT_INTERNAL": (0x10, "a non-finite intermediate or a failed generated call: estimates "
                             "not updated"),
    "FLAG_SATURATED": (0x100, "thrusts were scaled down to the limits (not a fault)"),
    "FLAG_SAFE_OUTPUT": (0x200, "the output is the safe output (some fault bit is set)"),
    "FLAG_RECOVERED": (0x400, "the reference was (re)started at this tick (first tick, or after "
                              "a fault)"),
    "FLAG_DIAGNOSTICS_SKIPPED": (0x800, "V, L, sigma_norm and wrench_error were not computed at "
                                        "this tick (config.diagnostics_every); they read 0"),
}
FAULT_MASK = 0xFF
FAULT_INPUT, FAULT_RANGE, FAULT_PITCH, FAULT_SETPOINT, FAULT_INTERNAL = (
    FLAGS[k][0] for k in ("FAULT_INPUT", "FAULT_RANGE", "FAULT_PITCH", "FAULT_SETPOINT",
                          "FAULT_INTERNAL"))
FLAG_SATURATED, FLAG_SAFE_OUTPUT, FLAG_RECOVERED, FLAG_DIAGNOSTICS_SKIPPED = (
    FLAGS[k][0] for k in ("FLAG_SATURATED", "FLAG_SAFE_OUTPUT", "FLAG_RECOVERED",
                          "FLAG_DIAGNOSTICS_SKIPPED"))

# attitude = "quaternion": a measured or set-point quaternion with ||q|^2 - 1| above this is an
# input (set-point) fault; within it the loop normalises q (sensor quaternions are unit to ~1e-7)
QUATERNION_TOLERANCE = 1e-3

SAFE_OUTPUTS = {"zero": 0, "hold": 1}   # config.safe_output: UVAC_SAFE_ZERO, UVAC_SAFE_HOLD

# the loop's config fields and defaults (uvac_loop.c default_config(); c_runtime/README.md)
LOOP_CONFIG_DEFAULTS = {
    "pitch_margin": math.radians(10.0),     # rad
    "max_position": 1000.0,                 # m
    "max_linear_speed": 5.0,                # m/s
    "max_angular_speed": 5.0,               # rad/s
    "safe_output": "zero",                  # "zero" | "hold"
    "adaptive": True,
    "start_at_setpoint": False,
    "diagnostics_every": 1,                 # V, L, |sigma|, wrench error every k-th tick; 0 never
    "theta_hat0": None,                     # None: the nominal theta_b
}

REPO_ROOT = Path(__file__).resolve().parents[1]
RUNTIME_DIR = REPO_ROOT / "c_runtime"       # the hand-written loop, SIL plant, Eigen, targets


def ssa(angle, lib=np):
    """Smallest signed angle, wrapped to (-pi, pi]: x - 2 pi ceil((x - pi) / (2 pi)).

    ``lib`` is numpy (arrays, floats) or casadi (symbols): the same expression for both."""
    return angle - 2 * lib.pi * lib.ceil((angle - lib.pi) / (2 * lib.pi))


def manifest_section() -> dict:
    """The manifest's ``loop`` section: what the witnesses need to agree with the C loop."""
    return {"dof_names": list(DOF_NAMES),
            "flags": {k: v[0] for k, v in FLAGS.items()}, "fault_mask": FAULT_MASK,
            "safe_outputs": dict(SAFE_OUTPUTS), "config_defaults": dict(LOOP_CONFIG_DEFAULTS),
            "quaternion_tolerance": QUATERNION_TOLERANCE}
