"""Frames of the MAVLink state (codegen/fly/frames.py) against the oracle's own rotation."""

import numpy as np
import pytest

from codegen import oracle
from codegen.fly.frames import (euler_to_quat, measurement, quat_to_euler, rotation,
                                state_messages)

POSES = [(0, 0, 0), (0.1, -0.2, 0.3), (-0.5, 0.4, 3.0), (0.3, 1.2, -2.5)]


@pytest.mark.parametrize("angles", POSES)
def test_quaternion_and_rotation_agree_with_the_oracle(angles):
    q = euler_to_quat(*angles)
    R = oracle.ATTITUDES["euler"].rotation(np.r_[0, 0, 0, angles])
    assert np.allclose(rotation(q), R, atol=1e-12)
    assert np.allclose(quat_to_euler(q), angles, atol=1e-12)


@pytest.mark.parametrize("quaternion", [False, True])
def test_velocity_is_ned_in_the_messages_and_body_in_the_loop(quaternion):
    eta = np.array([1.0, 2.0, 3.0, 0.1, -0.2, 1.3])
    nu = np.array([0.5, -0.1, 0.05, 0.01, 0.02, -0.03])
    pose = np.r_[eta[:3], euler_to_quat(*eta[3:])] if quaternion else eta
    q, rates, pos, v_ned = state_messages(pose, nu)
    assert not np.allclose(v_ned, nu[:3])               # heading 1.3 rad: NED differs from body
    m_eta, m_nu = measurement(q, rates, pos, v_ned, quaternion)
    assert np.allclose(m_eta, pose, atol=1e-12) and np.allclose(m_nu, nu, atol=1e-12)
