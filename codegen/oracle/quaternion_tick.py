"""Tick-by-tick oracle of ``<P>_step`` for ``attitude = "quaternion"`` (c_runtime/README.md):
the Euler tick of :class:`OracleLoop` with 7-number poses [p; q] and the quaternion law.

Differences, in order: a measured (set-point) quaternion with ||q|^2 - 1| beyond the manifest's
``quaternion_tolerance`` is an input (set-point) fault, otherwise q is normalised; there is no
pitch fault; the reference restarts with the filter's accelerations on the sphere and steps on
it; the law, its adaptation rate and V, L are the quaternion variant's.
"""

from __future__ import annotations

import numpy as np

from .quaternion import (quaternion_adaptation, quaternion_law, quaternion_lyapunov,
                         quaternion_reference_accel, quaternion_reference_step)
from .tick import OracleLoop

__all__ = ["QuaternionOracleLoop"]


class QuaternionOracleLoop(OracleLoop):
    POSE = 7

    def __init__(self, setup, config=None):
        self.tolerance = float(setup.loop["quaternion_tolerance"])
        super().__init__(setup, config)

    def valid_pose(self, pose) -> bool:
        """||q|^2 - 1| within the tolerance: a quaternion the loop normalises."""
        q = pose[3:]
        return abs(float(q @ q) - 1.0) <= self.tolerance

    def singular(self, eta) -> bool:
        return False            # no attitude is singular

    def normalise(self, pose):
        return np.r_[pose[:3], pose[3:] / np.sqrt(pose[3:] @ pose[3:])]

    def reference_accel(self, x_r, xr_dot, x_d):
        return quaternion_reference_accel(self.omega, self.zeta, x_r[:3], xr_dot[:3], x_r[3:],
                                          xr_dot[3:], x_d[:3], x_d[3:])

    def reference_step(self, x_d):
        p, v, a, q, w, wd = quaternion_reference_step(
            self.omega, self.zeta, self.period, self.x_r[:3], self.xr_dot[:3], self.x_r[3:],
            self.xr_dot[3:], x_d[:3], x_d[3:])
        return np.r_[p, q], np.r_[v, w], np.r_[a, wd]

    def law(self, eta, nu, x_r, xr_dot, xr_ddot, theta_hat) -> dict:
        return quaternion_law(eta[:3], eta[3:], nu, x_r[:3], x_r[3:], xr_dot[:3], xr_dot[3:],
                              xr_ddot[:3], xr_ddot[3:], theta_hat, self.names, self.t11,
                              self.T12, self.r)

    def rate(self, law, eta, nu, x_r, xr_dot, xr_ddot, theta_hat):
        return quaternion_adaptation(law, nu, self.names, self.t11, self.gamma)

    def lyapunov(self, law, eta, nu, x_r, xr_dot, theta_hat) -> dict:
        return quaternion_lyapunov(law, nu, theta_hat, self.names, self.K, self.r, self.q1,
                                   self.q2)
