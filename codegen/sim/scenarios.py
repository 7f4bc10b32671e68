"""Scenarios: set-point programs x_d(t) in NED [m, rad] for the simulator and the main job."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

__all__ = ["Scenario", "SCENARIOS"]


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


def _square(t):
    return _square_path(t, 3.0)


def _mission(t):
    return _square_path(t, 1.0)


SCENARIOS = {
    "station": Scenario("station", "hold 2 m depth at the origin, heading north", _station),
    "depth-step": Scenario("depth-step", "2 m depth, step to 5 m at t = 5 s", _depth_step),
    "square": Scenario("square", "5 m square at 3 m depth, 25 s per side with yaw turns "
                       "(0, 90, 180, -90 deg), starting at t = 5 s", _square),
    "mission": Scenario("mission", "1 m depth, then at t = 5 s down to 3 m and round the 5 m "
                        "square with yaw turns (the main job of `make run`)", _mission),
}

# how long each scenario runs by default [s] (its reference has settled by then)
DURATIONS = {"station": 30.0, "depth-step": 30.0, "square": 120.0, "mission": 120.0}
