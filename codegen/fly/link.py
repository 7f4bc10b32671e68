"""The bridge's MAVLink chores (docs/fly.md): the connection with its tlog, the heartbeat
handshake, parameters set and read back, message intervals, RC overrides; and the monotonic
tick scheduler that does not drift."""

from __future__ import annotations

import math
import struct
import time
from dataclasses import dataclass

from pymavlink import mavutil
from pymavlink.dialects.v20 import ardupilotmega as mavlink

from codegen.errors import UvacError


class LinkError(UvacError):
    """The vehicle did not answer as ArduSub does (no heartbeat, a parameter not set)."""


def connect(connection: str, system_id: int, tlog=None):
    """A pymavlink connection from ``system_id`` (the companion's component); with ``tlog``
    what it sends is logged there (what it receives: :func:`log_message`, by the reader, for
    every kind of link alike)."""
    conn = mavutil.mavlink_connection(connection, source_system=system_id,
                                      source_component=mavlink.MAV_COMP_ID_ONBOARD_COMPUTER,
                                      dialect="ardupilotmega")
    conn.uvac_tlog = None
    if tlog is not None:
        conn.uvac_tlog = open(tlog, "wb")
        conn.mav.set_send_callback(lambda msg, *_: log_message(conn, msg))
    return conn


def log_message(conn, msg) -> None:
    """One message (sent or received) into the connection's tlog: a big-endian 64-bit time
    [us] then the MAVLink packet, the format of the ground stations and of mavlogdump."""
    f = getattr(conn, "uvac_tlog", None)
    if f is not None and not f.closed and msg.get_type() != "BAD_DATA":
        f.write(struct.pack(">Q", int(time.time() * 1e6)) + msg.get_msgbuf())


def close(conn) -> None:
    f = getattr(conn, "uvac_tlog", None)
    if f is not None:
        f.close()
    conn.close()


def send_heartbeat(conn) -> None:
    conn.mav.heartbeat_send(mavlink.MAV_TYPE_ONBOARD_CONTROLLER, mavlink.MAV_AUTOPILOT_INVALID,
                            0, 0, mavlink.MAV_STATE_ACTIVE)


def wait_vehicle(conn, timeout: float = 10.0):
    """The vehicle's first HEARTBEAT (an ArduPilot autopilot); sets the connection's target."""
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        send_heartbeat(conn)
        hb = conn.recv_match(type="HEARTBEAT", blocking=True, timeout=0.5)
        if hb is not None:
            log_message(conn, hb)
        if hb is not None and hb.autopilot == mavlink.MAV_AUTOPILOT_ARDUPILOTMEGA:
            conn.target_system, conn.target_component = hb.get_srcSystem(), hb.get_srcComponent()
            return hb
    raise LinkError(f"no ArduPilot heartbeat on the link within {timeout:g} s")


def read_param(conn, name: str, timeout: float = 2.0, tries: int = 3) -> float:
    for _ in range(tries):
        conn.mav.param_request_read_send(conn.target_system, conn.target_component,
                                         name.encode(), -1)
        end = time.monotonic() + timeout / tries
        while time.monotonic() < end:
            msg = conn.recv_match(type="PARAM_VALUE", blocking=True, timeout=0.1)
            if msg is not None:
                log_message(conn, msg)
            if msg is not None and msg.param_id == name:
                return float(msg.param_value)
    raise LinkError(f"parameter {name}: no PARAM_VALUE within {timeout:g} s")


def set_param(conn, name: str, value: float, timeout: float = 2.0, tries: int = 3) -> float:
    """PARAM_SET, then the value read back (PARAM_VALUE); LinkError when it differs."""
    got = math.nan
    for _ in range(tries):
        conn.mav.param_set_send(conn.target_system, conn.target_component, name.encode(),
                                float(value), mavlink.MAV_PARAM_TYPE_INT16)
        end = time.monotonic() + timeout / tries
        while time.monotonic() < end:
            msg = conn.recv_match(type="PARAM_VALUE", blocking=True, timeout=0.1)
            if msg is not None:
                log_message(conn, msg)
            if msg is not None and msg.param_id == name:
                got = float(msg.param_value)
                break
        if got == float(value):
            return got
    raise LinkError(f"parameter {name}: set to {value:g}, read back {got:g}")


def request_interval(conn, msg_id: int, rate_hz: float) -> None:
    conn.mav.command_long_send(conn.target_system, conn.target_component,
                               mavlink.MAV_CMD_SET_MESSAGE_INTERVAL, 0, msg_id,
                               1e6 / rate_hz, 0, 0, 0, 0, 0)


def arm(conn, armed: bool = True) -> None:
    conn.mav.command_long_send(conn.target_system, conn.target_component,
                               mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 0, 1.0 if armed else 0.0,
                               0, 0, 0, 0, 0, 0)


def send_override(conn, channels) -> None:
    """RC_CHANNELS_OVERRIDE of the 18 channel values (65535: leave, 0: release)."""
    conn.mav.rc_channels_override_send(conn.target_system, conn.target_component, *channels)


REALTIME_PRIORITY = 10   # SCHED_FIFO priority the CLI asks for `uvac fly` and `uvac sim-vehicle`


def realtime(priority: int) -> str | None:
    """This process under SCHED_FIFO at ``priority`` (what ``chrt -f`` does; 0: leave the
    policy alone). None when done, else why the system refused (no root or CAP_SYS_NICE, a
    container without it, a system without the call): the caller says so and flies on."""
    import os
    if not priority:
        return None
    try:
        os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(priority))
    except (AttributeError, OSError) as exc:
        return f"the system refused SCHED_FIFO priority {priority} ({exc}); ticking under the " \
               "default scheduling, whose wake-ups a busy machine delays by ms (docs/fly.md)"
    return None


def freeze_heap() -> None:
    """Collect once, then move every object alive to the collector's permanent generation, so a
    loop's full collections scan only what it allocates itself: with pymavlink and the spec
    loaded a full collection takes 55-70 ms here, five periods at 100 Hz, and fell at the same
    tick of every flight as two stale ticks (the other process's) or an overrun."""
    import gc
    gc.collect()
    gc.freeze()


@dataclass
class Ticker:
    """Ticks at t0 + k T of a monotonic clock (no drift: the due times do not depend on when a
    tick ran); a tick more than a period late skips to the next due time (no burst of late
    ticks). :meth:`wait` returns (k, start, late) with late = start - due [s]."""

    period: float
    clock: object = time.monotonic
    sleep: object = time.sleep
    t0: float | None = None
    k: int = -1

    def wait(self) -> tuple[int, float, float]:
        now = self.clock()
        if self.t0 is None:
            self.t0, self.k = now, 0
        else:
            self.k = max(self.k + 1, int((now - self.t0) / self.period))
        due = self.t0 + self.k * self.period
        while (left := due - self.clock()) > 0:
            self.sleep(left)
        start = self.clock()
        return self.k, start, start - due
