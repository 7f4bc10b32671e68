"""An independent client of the simulated vehicle for the tests: reads its parameters."""

from __future__ import annotations

from pymavlink import mavutil

from codegen.fly import link


def read_functions(port: int, channels=range(1, 9)) -> list[float]:
    """SERVOn_FUNCTION of the vehicle on ``port``, read by a second ground station (id 254)."""
    conn = mavutil.mavlink_connection(f"udpout:127.0.0.1:{port}", source_system=254,
                                      source_component=190, dialect="ardupilotmega")
    try:
        link.wait_vehicle(conn)
        return [link.read_param(conn, f"SERVO{c}_FUNCTION") for c in channels]
    finally:
        conn.close()
