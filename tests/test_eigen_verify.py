"""`uvac verify --eigen`: the report's checks hold for the default vehicle, and it can fail."""

from __future__ import annotations

import pytest

from codegen.bindings import eigen

ok, why = eigen.available()
pytestmark = pytest.mark.skipif(not ok, reason=f"Eigen harness unavailable: {why}")


def test_eigen_verification_of_the_default_vehicle(default_dir):
    from codegen.verify.eigen import report, verify_vehicle

    res = verify_vehicle(default_dir, duration=40.0, oracle_seconds=10.0)
    text = report([res])
    print(text)
    assert res.ok, text
    assert res.headroom and min(res.headroom.values()) > 8  # Q31.32 has room to spare
    assert "Q32 (Q15.16) 40 km" in text


def test_a_violated_bound_fails_the_verdict():
    from codegen.verify.eigen import VehicleResult
    res = VehicleResult("x")
    res.add("something", 2e-10, 1e-10)
    assert not res.ok


def test_eigen_verification_of_a_quaternion_folder(quaternion_dir):
    """The same report for attitude = "quaternion": the missions of the Euler folder (7-number
    poses through the harness, the oracle and fixed point), then the scripted ticks through the
    poles."""
    from codegen.verify.eigen import report, verify_vehicle

    res = verify_vehicle(quaternion_dir, duration=40.0, oracle_seconds=10.0)
    text = report([res])
    print(text)
    assert res.ok, text
    assert "Eigen<double> vs C loop, max rel tau" in text and "through the poles" in text
