"""Conventions of the generator side, each defined once (the bottom layer: imports nothing).

* DOF names in SNAME order (surge, sway, heave, roll, pitch, yaw): the order of eta, nu, tau;
* the embedded loop's flag bits, safe outputs and config defaults (c_runtime/include/uvac_loop.h
  gets the flags through the generated uvac_vehicle.h, the Eigen harness and the oracle through
  the manifest's ``loop`` section, so every witness agrees on names and bits without importing
  this module);
* the C/Python interface of the loop (``LOOP_STRUCTS``, ``LOG_ROW``, ``INIT_ERRORS``;
  docs/design.md, "The C/Python interface table");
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
    "FLAG_ALLOCATION_CAPPED": (0x1000, "the constrained allocation hit its iteration cap: the "
                                       "thrusts are its best feasible iterate (not a fault)"),
    "FLAG_THRUSTER_FAILED": (0x2000, "measurement.failed reports a failed thruster: allocated "
                                     "around it (out.lost_dofs: the DOFs lost)"),
}
FAULT_MASK = 0xFF
FAULT_INPUT, FAULT_RANGE, FAULT_PITCH, FAULT_SETPOINT, FAULT_INTERNAL = (
    FLAGS[k][0] for k in ("FAULT_INPUT", "FAULT_RANGE", "FAULT_PITCH", "FAULT_SETPOINT",
                          "FAULT_INTERNAL"))
FLAG_SATURATED, FLAG_SAFE_OUTPUT, FLAG_RECOVERED, FLAG_DIAGNOSTICS_SKIPPED = (
    FLAGS[k][0] for k in ("FLAG_SATURATED", "FLAG_SAFE_OUTPUT", "FLAG_RECOVERED",
                          "FLAG_DIAGNOSTICS_SKIPPED"))
FLAG_ALLOCATION_CAPPED, FLAG_THRUSTER_FAILED = (
    FLAGS[k][0] for k in ("FLAG_ALLOCATION_CAPPED", "FLAG_THRUSTER_FAILED"))

# the constrained allocation (box QP, docs/loop.md): the iteration cap per tick is
# QP_ITERATIONS_PER_THRUSTER * N_THRUSTERS (an iteration: one Cholesky of the free block); a DOF
# k is lost under a failure mask when e_k keeps a residual above RANK_TOLERANCE after the
# projection onto the healthy columns of B_S (Gram-Schmidt, a column kept when its residual is
# above RANK_TOLERANCE of its norm)
QP_ITERATIONS_PER_THRUSTER = 3
RANK_TOLERANCE = 1e-4

# attitude = "quaternion": a measured or set-point quaternion with ||q|^2 - 1| above this is an
# input (set-point) fault; within it the loop normalises q (sensor quaternions are unit to ~1e-7)
QUATERNION_TOLERANCE = 1e-3

SAFE_OUTPUTS = {"zero": 0, "hold": 1}   # config.safe_output: UVAC_SAFE_ZERO, UVAC_SAFE_HOLD
# config.anti_windup (docs/controller.md, "Adaptation and saturation"): on a tick where the
# allocation did not deliver tau (a healthy thruster at a limit, or a failure that loses a
# controlled DOF) the adaptation rate is
# scaled by k: "off" k = 1 (the paper's law, every tick), "scale" k = the delivered fraction
# clamp(<tau_a, tau>_S / |tau_S|^2, 0, 1), "freeze" k = 0. UVAC_WINDUP_OFF, _SCALE, _FREEZE
ANTI_WINDUPS = {"off": 0, "scale": 1, "freeze": 2}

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
    "anti_windup": "freeze",                # "off" | "scale" | "freeze" (ANTI_WINDUPS)
    # the set-point governor while a thruster is reported failed (docs/loop.md, "Flying on with a
    # failed thruster"): the set-point the reference model chases moves toward x_d at most this
    # fast; 0: no limit. 0.25 m/s and 0.2 rad/s keep the heavy ROV's square within its
    # three-thruster authority (docs/simulation.md, "A failed thruster")
    "degraded_speed": 0.25,                 # m/s, along the straight line to x_d's position
    "degraded_turn_rate": 0.2,              # rad/s, of the attitude set-point
    "theta_hat0": None,                     # None: the nominal theta_b
}

# the template's table of the modes, with the default's code (UVAC_DEFAULT_ANTI_WINDUP)
ANTI_WINDUP_CODES = dict(ANTI_WINDUPS, default=ANTI_WINDUPS[LOOP_CONFIG_DEFAULTS["anti_windup"]])

# -- the loop's C/Python interface -----------------------------------------------------------
# A field is (name, C type, count, comment). C type: "real" (uvac_real, the build's precision),
# "int", "unsigned", "long", "unsigned long", "unsigned long long", or the name of a struct
# above it (nested). Count: 1 (a scalar), a number, a size ("N_POSE", "N_THETA_B",
# "N_THRUSTERS", "N_THETA", "SIL_MAX_DELAY"; UVAC_<size> in C) or "<size> + k", or a tuple of
# these for a 2-D array. The comments are the C header's (units, frames).
SIL_MAX_DELAY = 64   # ticks of measurement delay the SIL plant can hold (its ring of past states)
# why the SIL plant stopped (plant.stopped; 0: it runs): name -> (code, reason). The plant has
# water all round it: it stops, and sil_run with it, when the CO rises above the sea surface
# z = 0 (NED), instead of flying on into the air
PLANT_STOPS = {"NONFINITE": (1, "the plant's state left the finite numbers"),
               "SURFACED": (2, "the vehicle rose above the sea surface (z < 0 m, NED): the "
                               "thrusters cannot hold it down")}
PLANT_STOP_NAMES = {code: name for name, (code, _) in PLANT_STOPS.items()}

LOOP_STRUCTS = {
    "config": (
        ("pitch_margin", "real", 1, "rad, fault when |pitch| is within this of 90 deg "
                                    "(default 10 deg)"),
        ("max_position", "real", 1, "m, |x|, |y|, |z| limit (default 1000)"),
        ("max_linear_speed", "real", 1, "m/s, |u|, |v|, |w| limit (default 5)"),
        ("max_angular_speed", "real", 1, "rad/s, |p|, |q|, |r| limit (default 5)"),
        ("safe_output", "int", 1, "UVAC_SAFE_ZERO (default) or UVAC_SAFE_HOLD"),
        ("adaptive", "int", 1, "1: adapt theta_hat (27) (default), 0: fixed estimates"),
        ("start_at_setpoint", "int", 1, "1: reference starts at x_d, 0: at the measured pose "
                                        "(default)"),
        ("diagnostics_every", "int", 1, "V, L, |sigma|, wrench error at every k-th tick (default "
                                        "1); 0: never (they read 0 and "
                                        "UVAC_FLAG_DIAGNOSTICS_SKIPPED is set)"),
        ("anti_windup", "int", 1, "adaptation on a tick the thrusters did not deliver tau: "
                                  "UVAC_WINDUP_FREEZE (default: no update), UVAC_WINDUP_SCALE "
                                  "(rate times the delivered fraction), UVAC_WINDUP_OFF (the "
                                  "paper's law)"),
        ("degraded_speed", "real", 1, "m/s, while a thruster is reported failed: the fastest "
                                      "the governed set-point x_g moves toward x_d's position "
                                      "(default 0.25; 0: no limit)"),
        ("degraded_turn_rate", "real", 1, "rad/s, likewise for its attitude (default 0.2; 0: no "
                                          "limit)"),
        ("theta_hat0", "real", "N_THETA_B", "initial estimates (default: nominal theta_b)")),
    "measurement": (
        ("eta", "real", "N_POSE", "NED position [m], then Euler angles [rad] (6) or the unit "
                                  "quaternion body -> NED, scalar first (7, attitude = "
                                  "quaternion)"),
        ("nu", "real", 6, "body velocity [m/s, rad/s]"),
        ("failed", "unsigned", 1, "thrusters reported failed (bit i: thruster i in the spec's "
                                  "order; 0: none): allocated around, commanded to zero thrust")),
    "setpoint": (
        ("x_d", "real", "N_POSE", "NED set-point [m], then Euler angles [rad] or quaternion"),),
    "output": (
        ("tau", "real", 6, "commanded generalised force of the law [N, N m]"),
        ("tau_achieved", "real", 6, "wrench of the saturated thrusts B f [N, N m]"),
        ("f", "real", "N_THRUSTERS", "thrusts after saturation [N]"),
        ("n", "real", "N_THRUSTERS", "thruster commands, within [command_min, command_max]"),
        ("V", "real", 1, "Lyapunov function (12), estimates as truth (see "
                         "config.diagnostics_every)"),
        ("L", "real", 1, "dissipation (11), estimates as truth (see config.diagnostics_every)"),
        ("sigma_norm", "real", 1, "|sigma| of the sliding vector"),
        ("wrench_error", "real", 1, "|tau_S - (B f)_S| over the controlled DOFs [N, N m]"),
        ("scale", "real", 1, "saturation scale s in (0, 1] (1 when the box QP allocated)"),
        ("flags", "unsigned", 1, "UVAC_FAULT_* and UVAC_FLAG_* bits"),
        ("iterations", "int", 1, "iterations of the box QP at this tick (0: the scaled "
                                 "pseudo-inverse allocated)"),
        ("lost_dofs", "unsigned", 1, "controlled DOFs the healthy thrusters cannot produce "
                                     "(bit k: DOF k, surge 0 ... yaw 5)")),
    "state": (
        ("config", "config", 1, "the config init() accepted"),
        ("sin_pitch_margin", "real", 1, "sin(config.pitch_margin), once at init()"),
        ("pitch_clear", "real", 1, "|pitch| at or below it passes the pitch check without a cos "
                                   "(pi/2 - margin - 0.01 rad)"),
        ("x_g", "real", "N_POSE", "the set-point the reference model chases: x_d, or while a "
                                  "thruster is failed the governed one on its way to x_d"),
        ("x_r", "real", "N_POSE", "reference pose (as eta)"),
        ("xr_dot", "real", 6, "its rates (quaternion: NED linear, then the reference's body "
                              "angular)"),
        ("xr_ddot", "real", 6, "its accelerations (as xr_dot)"),
        ("theta_hat", "real", "N_THETA_B", "parameter estimates"),
        ("f_last", "real", "N_THRUSTERS", "thrusts of the last valid tick [N] (UVAC_SAFE_HOLD)"),
        ("n_last", "real", "N_THRUSTERS", "commands of the last valid tick (UVAC_SAFE_HOLD)"),
        ("active", "int", "N_THRUSTERS", "the box QP's working set of the last valid tick (warm "
                                         "start): -1 at thrust_min, 1 at thrust_max, 0 free"),
        ("failed", "unsigned", 1, "the failure mask lost_dofs was computed for"),
        ("lost_dofs", "unsigned", 1, "the lost DOFs of that mask"),
        ("started", "int", 1, "the reference has been started"),
        ("faulted", "int", 1, "the previous tick was a fault"),
        ("ticks", "unsigned long", 1, "calls of step()")),
    # the SIL plant of uvac_sil.h (host simulation and tests, not firmware)
    "plant": (
        ("eta", "real", "N_POSE", "state: NED pose (as the measurement's eta)"),
        ("nu", "real", 6, "state: body velocity [m/s, rad/s]"),
        ("f", "real", "N_THRUSTERS", "state: thrust of each thruster [N]"),
        ("current", "real", 3, "m/s, ocean current in NED (constant)"),
        ("external", "real", 6, "constant external wrench (a tether, a ballast error): force along "
                                "north, east, down [N], moment about the body axes [N m]"),
        ("theta", "real", "N_THETA", "true parameters of the plant"),
        ("theta_b", "real", "N_THETA_B", "true base parameters (for V, L, V_e in the log)"),
        ("time_constant", "real", "N_THRUSTERS", "s, first-order lag of the thrust "
                                                 "(0: instantaneous)"),
        ("rate_limit", "real", "N_THRUSTERS", "N/s, largest |df/dt| (0: none)"),
        ("deadband", "real", "N_THRUSTERS", "|n| below this gives no thrust"),
        ("noise", "real", 12, "std dev of the measurement noise: position [m], attitude [rad] "
                              "(Euler angles, or a small body rotation for a quaternion pose), "
                              "nu (6)"),
        ("delay", "int", 1, "measurement delay [ticks], 0 .. UVAC_SIL_MAX_DELAY"),
        ("fail_mask", "unsigned", 1, "thrusters that fail (bit i: thruster i; 0: none): no thrust "
                                     "from fail_start, reported in measurement.failed"),
        ("fail_start", "long", 1, "tick at which they fail"),
        ("fail_end", "long", 1, "tick at which they recover (< 0: never)"),
        ("fail_silent", "int", 1, "1: the failure is not reported (measurement.failed stays 0: a "
                                  "fouled propeller the ESC does not see); 0: reported (default)"),
        ("failed", "unsigned", 1, "state: the thrusters failed at the current tick"),
        ("ticks", "long", 1, "ticks run so far (the position in past[])"),
        ("stopped", "int", 1, "0: the plant runs; else why it stopped (UVAC_PLANT_NONFINITE, "
                              "UVAC_PLANT_SURFACED): sil_run runs no tick after"),
        ("past", "real", ("SIL_MAX_DELAY + 1", "N_POSE + 6"), "plant [eta, nu] at the last "
                                                              "ticks (ring)"),
        ("rng", "unsigned long long", 1, "state of the noise generator (xorshift64*), not 0")),
}

# a row of the sil_run() log, (name, count, comment) in column order
LOG_ROW = (
    ("t", 1, "s, time of the tick"),
    ("eta", "N_POSE", "the plant's true pose"),
    ("nu", 6, "the plant's true body velocity"),
    ("x_r", "N_POSE", "reference pose"),
    ("e", 6, "eta - x_r, yaw wrapped; quaternion: [p - p_r; 2 eps_e], q_e = q_r^* (x) q with "
             "eta_e >= 0"),
    ("tau", 6, "commanded generalised force [N, N m]"),
    ("V", 1, "Lyapunov function (12), true state and parameters"),
    ("L", 1, "dissipation (11), true state and parameters"),
    ("V_e", 1, "V plus the parameter-error energy (26)"),
    ("theta_hat", "N_THETA_B", "estimates used at the tick"),
    ("f", "N_THRUSTERS", "commanded thrust after saturation [N]"),
    ("n", "N_THRUSTERS", "thruster commands"),
    ("flags", 1, "out.flags"),
    ("wrench_error", 1, "out.wrench_error [N, N m]"),
    ("scale", 1, "out.scale"),
    ("eta_meas", "N_POSE", "the pose the loop saw (delayed, noisy)"),
    ("nu_meas", 6, "the body velocity the loop saw (delayed, noisy)"),
    ("f_actual", "N_THRUSTERS", "delivered thrust [N]"),
    ("failed", 1, "measurement.failed: the thrusters reported failed at the tick"),
    ("lost_dofs", 1, "out.lost_dofs: the controlled DOFs lost (bit k: DOF k)"),
)

# init(): the config field of each UVAC_INIT_<FIELD> code -1, -2, ... (checked in this order)
# and the rule it broke; config_error() gives "<field>: <rule>" (0: UVAC_INIT_OK, "ok")
INIT_ERRORS = {
    "pitch_margin": "must be finite, > 0 and < pi/2 rad",
    "max_position": "must be finite and > 0 m",
    "max_linear_speed": "must be finite and > 0 m/s",
    "max_angular_speed": "must be finite and > 0 rad/s",
    "safe_output": "must be UVAC_SAFE_ZERO or UVAC_SAFE_HOLD",
    "adaptive": "must be 0 or 1",
    "start_at_setpoint": "must be 0 or 1",
    "theta_hat0": "must be finite",
    "diagnostics_every": "must be >= 0",
    "anti_windup": "must be UVAC_WINDUP_OFF, UVAC_WINDUP_SCALE or UVAC_WINDUP_FREEZE",
    "degraded_speed": "must be finite and >= 0 m/s",
    "degraded_turn_rate": "must be finite and >= 0 rad/s",
}


def count_dims(count, sizes: dict[str, int]) -> tuple[int, ...]:
    """The array dimensions of a table count, () for a scalar; ``sizes`` {size name: value} of
    the vehicle (SIL_MAX_DELAY is known here)."""
    if count == 1:
        return ()
    sizes = dict(sizes, SIL_MAX_DELAY=SIL_MAX_DELAY)

    def dim(d) -> int:
        if isinstance(d, int):
            return d
        name, _, k = d.partition("+")
        return sizes[name.strip()] + (int(k) if k else 0)
    return tuple(dim(d) for d in (count if isinstance(count, tuple) else (count,)))


def init_messages() -> list[str]:
    """config_error() of codes 0, -1, -2, ...: "ok", then "<field>: <rule>"."""
    return ["ok"] + [f"{field}: {rule}" for field, rule in INIT_ERRORS.items()]


RUNTIME_DIR = Path(__file__).resolve().parents[1] / "c_runtime"  # loop, SIL plant, Eigen, targets


def ssa(angle, lib=np):
    """Smallest signed angle, wrapped to (-pi, pi]: x - 2 pi ceil((x - pi) / (2 pi)).

    ``lib`` is numpy (arrays, floats) or casadi (symbols): the same expression for both."""
    return angle - 2 * lib.pi * lib.ceil((angle - lib.pi) / (2 * lib.pi))


def manifest_section() -> dict:
    """The manifest's ``loop`` section: what the witnesses need to agree with the C loop."""
    return {"dof_names": list(DOF_NAMES),
            "flags": {k: v[0] for k, v in FLAGS.items()}, "fault_mask": FAULT_MASK,
            "safe_outputs": dict(SAFE_OUTPUTS), "anti_windups": dict(ANTI_WINDUPS),
            "config_defaults": dict(LOOP_CONFIG_DEFAULTS),
            "quaternion_tolerance": QUATERNION_TOLERANCE,
            "qp_iterations_per_thruster": QP_ITERATIONS_PER_THRUSTER,
            "rank_tolerance": RANK_TOLERANCE}
