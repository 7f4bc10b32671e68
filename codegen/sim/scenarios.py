"""Scenarios: set-point programs x_d(t) in NED [m, rad] for the simulator and the main job."""

from __future__ import annotations

from dataclasses import dataclass
from functools import partial
from typing import Callable

import numpy as np


@dataclass(frozen=True)
class Scenario:
    name: str
    description: str
    setpoint: Callable[[float], np.ndarray]  # t [s] -> x_d (6) in NED [m, rad]


def _station(t):
    return np.array([0.0, 0.0, 2.0, 0.0, 0.0, 0.0])


def _depth_step(t):
    return np.array([0.0, 0.0, 2.0 if t < 5.0 else 5.0, 0.0, 0.0, 0.0])


_SQUARE = [(5.0, 0.0, 0.0), (5.0, 5.0, np.pi / 2), (0.0, 5.0, np.pi), (0.0, 0.0, -np.pi / 2)]


def _square_path(t, depth_before):
    """5 m square at 3 m depth from t = 5 s, 25 s per side, facing along each side (yaw turns;
    the last one, from pi to -pi/2, goes the short way through the wrap)."""
    if t < 5.0:
        return np.array([0.0, 0.0, depth_before, 0.0, 0.0, 0.0])
    x, y, psi = _SQUARE[int((t - 5.0) // 25.0) % 4]
    return np.array([x, y, 3.0, 0.0, 0.0, psi])


SCENARIOS = {
    "station": Scenario("station", "hold 2 m depth at the origin, heading north", _station),
    "depth-step": Scenario("depth-step", "2 m depth, step to 5 m at t = 5 s", _depth_step),
    "square": Scenario("square", "5 m square at 3 m depth, 25 s per side with yaw turns "
                       "(0, 90, 180, -90 deg), starting at t = 5 s",
                       partial(_square_path, depth_before=3.0)),
    "mission": Scenario("mission", "1 m depth, then at t = 5 s down to 3 m and round the 5 m "
                        "square with yaw turns (the main job of `make run`)",
                        partial(_square_path, depth_before=1.0)),
}


def _pitch_loop(t):
    """2 m depth; from t = 5 s the set-point pitches nose-up through a full turn in 60 s."""
    return np.array([0.0, 0.0, 2.0, 0.0, 2 * np.pi * float(np.clip((t - 5.0) / 60.0, 0.0, 1.0)), 0.0])


def _vertical_hold(t):
    """2 m depth; from t = 5 s nose straight down (pitch -90 deg), held."""
    return np.array([0.0, 0.0, 2.0, 0.0, -np.pi / 2 if t >= 5.0 else 0.0, 0.0])


# set-point programs through pitch +-90 deg: for folders with attitude = "quaternion" (the
# Euler loop meets its pitch fault on the way)
ATTITUDE_SCENARIOS = {
    "pitch-loop": Scenario("pitch-loop", "2 m depth, from t = 5 s a 360 deg nose-up pitch loop in "
                           "60 s (quaternion attitude)", _pitch_loop),
    "vertical-hold": Scenario("vertical-hold", "2 m depth, from t = 5 s nose straight down "
                              "(pitch -90 deg), held (quaternion attitude)", _vertical_hold),
}

# the excitation run of `uvac identify` (docs/identify.md, "The excitation run"): two sines per
# moved DOF, (entry, amplitude [m or rad], omega [rad/s], phase [rad]), incommensurate, at and
# above the reference model's natural frequencies, under an envelope that sweeps the speeds from
# slow (linear damping) to fast (quadratic damping) every 100 s; pitch is left at 0 (the set-point
# of a DOF the vehicle may not control)
_EXCITE = ((0, 3.5, 0.23, 0.0), (0, 1.0, 0.71, 1.0), (1, 3.5, 0.19, 0.5), (1, 1.0, 0.83, 2.0),
           (2, 1.5, 0.27, 0.3), (2, 0.6, 0.77, 1.5), (3, 0.3, 1.1, 0.0), (3, 0.15, 2.9, 1.0),
           (5, 2.0, 0.37, 0.0), (5, 0.7, 1.3, 2.5))


def _excite(t):
    """3 m depth at the origin; from t = 5 s the sines of _EXCITE, faded in over 10 s."""
    x = np.array([0.0, 0.0, 3.0, 0.0, 0.0, 0.0])
    envelope = float(np.clip((t - 5.0) / 10.0, 0.0, 1.0)) * (0.65 - 0.35 * np.cos(2 * np.pi * t / 100.0))
    for i, a, w, phase in _EXCITE:
        x[i] += envelope * a * np.sin(w * t + phase)
    return x


EXCITE = Scenario("excite", "3 m depth; from t = 5 s sines in surge, sway, heave, roll and yaw "
                  "whose amplitude sweeps slow to fast every 100 s (the excitation run of "
                  "`uvac identify`)", _excite)
SIM_SCENARIOS = {**SCENARIOS, **ATTITUDE_SCENARIOS, "excite": EXCITE}   # `uvac simulate --scenario`

# the initial pose error [m, rad] of the station-keeping runs of `uvac margins` and `uvac compare`
STATION_OFFSET = np.array([0.5, -0.3, 0.4, 0.1, -0.1, 0.3])

# how long each scenario runs by default [s] (its reference has settled by then)
DURATIONS = {"station": 30.0, "depth-step": 30.0, "square": 120.0, "mission": 120.0,
             "pitch-loop": 75.0, "vertical-hold": 40.0, "excite": 300.0}


# the set-point entries that one body DOF alone moves (entry i by DOF i): depth by heave, the
# Euler angles by roll, pitch and yaw (north and east take surge and sway together, or a turn)
_POSE_DOFS = (2, 3, 4, 5)


def moved_uncontrolled(scenario: Scenario, controlled_dofs, duration: float) -> list[int]:
    """The DOFs the vehicle does not control whose set-point entry the scenario moves (sampled
    every 0.1 s over the run): their error cannot shrink, and it still enters sigma and the
    adaptive law (docs/controller.md, "Vehicles that control fewer than six DOFs")."""
    times = np.arange(0.0, duration + 1e-9, 0.1)
    x_d = np.array([scenario.setpoint(float(t)) for t in times])
    return [dof for dof in _POSE_DOFS if dof not in controlled_dofs and np.ptp(x_d[:, dof]) > 1e-9]
