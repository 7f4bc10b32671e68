"""The waypoint file of `uvac fly --waypoints` (codegen/fly/waypoints.py)."""

import numpy as np
import pytest

from codegen.errors import InputError
from codegen.fly.waypoints import load_waypoints


def test_steps_through_the_waypoints(tmp_path):
    path = tmp_path / "w.csv"
    path.write_text("t,x,y,z,yaw\n0,0,0,1,0\n10,5,0,3,1.57\n20,5,5,3,3.14\n")
    sp = load_waypoints(path).setpoint
    assert np.allclose(sp(0.0), [0, 0, 1, 0, 0, 0]) and np.allclose(sp(9.99), sp(0.0))
    assert np.allclose(sp(10.0), [5, 0, 3, 0, 0, 1.57])
    assert np.allclose(sp(1e6), [5, 5, 3, 0, 0, 3.14])
    path.write_text("t,x,y,z,yaw,pitch\n0,0,0,1,0,0.2\n")
    assert np.allclose(load_waypoints(path).setpoint(3.0), [0, 0, 1, 0, 0.2, 0])


@pytest.mark.parametrize("text, fragment", [
    ("t,x,y,z\n0,0,0,1\n", "missing: yaw"),
    ("t,x,y,z,yaw\n", "at least one row"),
    ("t,x,y,z,yaw,speed\n0,0,0,1,0,1\n", "unknown column 'speed'"),
    ("t,x,y,z,yaw\n0,0,0,1,0\n0,1,0,1,0\n", ":3: t must increase"),
    ("t,x,y,z,yaw\n0,0,zero,1,0\n", ":2: every entry must be a number"),
    ("t,x,y,z,yaw\n0,0,0,nan,0\n", ":2: every entry must be finite"),
    ("t,x,y,z,yaw\n-1,0,0,1,0\n", "t must be >= 0"),
], ids=["no-yaw", "no-rows", "unknown-column", "t-not-increasing", "not-a-number", "nan",
        "negative-t"])
def test_one_clear_error_each(tmp_path, text, fragment):
    path = tmp_path / "w.csv"
    path.write_text(text)
    with pytest.raises(InputError, match=fragment.replace("(", r"\(")):
        load_waypoints(path)
