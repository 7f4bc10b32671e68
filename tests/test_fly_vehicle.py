"""The simulated vehicle's ArduSub rules (codegen/fly/ardusub.py) and ESCs, message by message,
without sockets."""

import pytest
from pymavlink.dialects.v20 import ardupilotmega as mavlink

from codegen.fly.ardusub import ArduSubRules
from codegen.fly.sim_vehicle import ESC_ARM_TIME, Esc
from codegen.spec.types import ThrusterPwm


class _Sink:
    def write(self, buf):
        pass


def message(factory, *args, src=255):
    """A pymavlink message as it arrives: packed by system ``src``, decoded."""
    mav = mavlink.MAVLink(_Sink(), srcSystem=src, srcComponent=190)
    return mav.decode(bytearray(factory(*args).pack(mav)))


def override(values, src=255, target=1):
    chans = list(values) + [65535] * (18 - len(values))
    return message(mavlink.MAVLink_rc_channels_override_message, target, 1, *chans, src=src)


def command(cmd, *params, src=255):
    p = list(params) + [0.0] * (7 - len(params))
    return message(mavlink.MAVLink_command_long_message, 1, 1, cmd, 0, *p, src=src)


def param_set(name, value):
    return message(mavlink.MAVLink_param_set_message, 1, 1, name.encode(), value,
                   mavlink.MAV_PARAM_TYPE_INT16)


@pytest.fixture
def rules():
    r = ArduSubRules()
    for ch in (1, 2):
        r.handle(param_set(f"SERVO{ch}_FUNCTION", 1), 0.0)     # passthrough on outputs 1, 2
    return r


def test_overrides_only_on_passthrough_channels(rules):
    rules.handle(override([1600, 1400, 1700]), 0.0)
    assert rules.outputs()[:3] == [1600, 1400, 1500]           # output 3 is still Motor3


def test_overrides_from_another_system_are_ignored(rules):
    rules.handle(override([1600, 1400], src=250), 0.0)
    assert rules.outputs()[:2] == [1500, 1500] and rules.rejected == 1
    rules.handle(param_set("SYSID_MYGCS", 250), 0.0)
    rules.handle(override([1600, 1400], src=250), 0.1)
    assert rules.outputs()[:2] == [1600, 1400]


def test_override_expires_after_rc_override_time(rules):
    rules.handle(override([1600, 1400]), 0.0)
    rules.update(2.9)
    assert rules.outputs()[:2] == [1600, 1400]
    rules.update(3.01)
    assert rules.outputs()[:2] == [1500, 1500]


def test_ignore_and_release_values(rules):
    rules.handle(override([1600, 1400]), 0.0)
    rules.handle(override([65535, 0]), 0.1)
    assert rules.outputs()[:2] == [1600, 1500]


def test_pilot_input_failsafe_disarms(rules):
    rules.handle(command(mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 1), 0.0)
    assert rules.armed
    for k in range(30):                                       # overrides keep it armed
        rules.handle(override([1500, 1500]), 0.1 * k)
        rules.update(0.1 * k)
    assert rules.armed
    rules.update(2.9 + 3.01)
    assert not rules.armed


def test_arm_disarm_mode_and_heartbeat(rules):
    rules.handle(command(mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 1), 0.0)
    hb = rules.heartbeat()
    assert hb.type == mavlink.MAV_TYPE_SUBMARINE and hb.autopilot == mavlink.MAV_AUTOPILOT_ARDUPILOTMEGA
    assert hb.base_mode & mavlink.MAV_MODE_FLAG_SAFETY_ARMED and hb.custom_mode == 19
    rules.handle(command(mavlink.MAV_CMD_DO_SET_MODE, 1, 2), 0.1)
    assert rules.heartbeat().custom_mode == 2
    ack = rules.handle(command(mavlink.MAV_CMD_DO_SET_MODE, 1, 99), 0.2)[0]
    assert ack.result == mavlink.MAV_RESULT_DENIED and rules.mode == 2
    rules.handle(command(mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 0), 0.3)
    assert not rules.heartbeat().base_mode & mavlink.MAV_MODE_FLAG_SAFETY_ARMED


def test_parameter_protocol(rules):
    values = rules.handle(message(mavlink.MAVLink_param_request_list_message, 1, 1), 0.0)
    names = [v.param_id for v in values]
    assert {"SYSID_MYGCS", "RC_OVERRIDE_TIME", "FS_PILOT_TIMEOUT", "SERVO8_FUNCTION"} <= set(names)
    assert all(v.param_count == len(values) for v in values)
    read = rules.handle(message(mavlink.MAVLink_param_request_read_message, 1, 1,
                                b"SERVO1_FUNCTION", -1), 0.0)
    assert read[0].param_value == 1.0
    assert rules.handle(param_set("NO_SUCH_PARAM", 1), 0.0) == []


def test_message_interval(rules):
    ack = rules.handle(command(mavlink.MAV_CMD_SET_MESSAGE_INTERVAL, 31, 20000), 0.0)[0]
    assert ack.result == mavlink.MAV_RESULT_ACCEPTED and rules.intervals == {31: 0.02}
    rules.handle(command(mavlink.MAV_CMD_SET_MESSAGE_INTERVAL, 31, -1), 0.0)
    assert rules.intervals == {}


def test_esc_needs_a_neutral_hold_before_thrust():
    esc = Esc(ThrusterPwm())
    assert esc.command(1700, 0.0) == 0.0                      # not armed: nothing
    t = 0.0
    while t < ESC_ARM_TIME - 0.05:
        assert esc.command(1500, t) == 0.0
        t += 0.01
    assert esc.command(1700, t) == 0.0 and not esc.armed     # the hold was broken before 2 s
    for k in range(int(ESC_ARM_TIME / 0.01) + 2):
        esc.command(1510, t + 0.01 * k)                       # within the deadband
    assert esc.armed and esc.command(1700, t + 3) > 0.4
    assert esc.command(0, t + 3.1) == 0.0 and not esc.armed  # no pulse: disarmed
