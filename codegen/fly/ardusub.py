"""The rules of ArduSub that a companion-side controller meets, as the simulated vehicle keeps
them (docs/fly.md, "The simulated vehicle", with the ArduPilot source file of each rule).

Pure logic over pymavlink's messages: :meth:`ArduSubRules.handle` takes what arrived and
returns the replies, :meth:`ArduSubRules.update` applies the timeouts, :meth:`outputs` gives
the servo pulses. No sockets, no plant.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from pymavlink.dialects.v20 import ardupilotmega as mavlink

from codegen.spec.schema import ARDUSUB_MODES

SERVO_CHANNELS = 16          # SERVO_OUTPUT_RAW's outputs
RC_CHANNELS = 18             # RC_CHANNELS_OVERRIDE's channels
RC_PASSTHRU, MOTOR1 = 1, 33  # SERVOn_FUNCTION: RCPassThru, Motor1 (Motor2 = 34, ...)
IGNORE, RELEASE = 65535, 0   # an override channel's "no change" and "release" values
FS_PILOT_INPUT_DISARM = 2    # ArduSub/defines.h: 0 disabled, 1 warn only, 2 disarm


def default_parameters(motors: int = 8) -> dict[str, float]:
    """The parameters the simulated vehicle serves, with ArduSub's defaults: outputs 1..motors
    drive Motor1..MotorN (a BlueROV2 Heavy: 8)."""
    params = {"SYSID_THISMAV": 1.0, "SYSID_MYGCS": 255.0, "RC_OVERRIDE_TIME": 3.0,
              "FS_PILOT_INPUT": float(FS_PILOT_INPUT_DISARM), "FS_PILOT_TIMEOUT": 3.0}
    for ch in range(1, SERVO_CHANNELS + 1):
        params[f"SERVO{ch}_FUNCTION"] = float(MOTOR1 + ch - 1 if ch <= motors else 0)
        params[f"SERVO{ch}_TRIM"] = 1500.0
    return params


def _param_type(name: str) -> int:
    if name in ("RC_OVERRIDE_TIME", "FS_PILOT_TIMEOUT"):
        return mavlink.MAV_PARAM_TYPE_REAL32
    return mavlink.MAV_PARAM_TYPE_INT16


@dataclass
class ArduSubRules:
    """The vehicle's side of the protocol: parameters, arming, modes, RC overrides and their
    expiry, the pilot-input failsafe, the requested message intervals."""

    params: dict = field(default_factory=default_parameters)
    armed: bool = False
    mode: int = ARDUSUB_MODES["MANUAL"]
    overrides: dict = field(default_factory=dict)     # channel -> (pulse, time set)
    intervals: dict = field(default_factory=dict)     # message id -> s
    last_pilot_input: float = 0.0
    rejected: int = 0                                 # overrides from a system that is not the GCS
    events: list = field(default_factory=list)        # (time, text) of what happened

    # -- messages ---------------------------------------------------------------------------
    def handle(self, msg, now: float) -> list:
        """The replies (pymavlink messages) to one message that arrived at ``now`` [s]."""
        kind = msg.get_type()
        if kind == "RC_CHANNELS_OVERRIDE":
            self._override(msg, now)
        elif kind == "MANUAL_CONTROL":
            self.last_pilot_input = now
        elif kind == "PARAM_REQUEST_LIST":
            names = list(self.params)
            return [self._value(n, names.index(n)) for n in names]
        elif kind == "PARAM_REQUEST_READ":
            names = list(self.params)
            name = msg.param_id if msg.param_index < 0 else (
                names[msg.param_index] if msg.param_index < len(names) else None)
            return [self._value(name, names.index(name))] if name in self.params else []
        elif kind == "PARAM_SET":
            if msg.param_id not in self.params:
                return []
            self.params[msg.param_id] = float(msg.param_value)
            self.events.append((now, f"{msg.param_id} = {msg.param_value:g}"))
            return [self._value(msg.param_id, list(self.params).index(msg.param_id))]
        elif kind == "SET_MODE":
            return self._set_mode(int(msg.custom_mode), now, None)
        elif kind == "COMMAND_LONG":
            return self._command(msg, now)
        return []

    def _value(self, name, index):
        return mavlink.MAVLink_param_value_message(
            name.encode(), self.params[name], _param_type(name), len(self.params), index)

    def _ack(self, command, result):
        return mavlink.MAVLink_command_ack_message(command, result)

    def _command(self, msg, now):
        cmd = msg.command
        if cmd == mavlink.MAV_CMD_COMPONENT_ARM_DISARM:
            self.set_armed(msg.param1 == 1, now, "by command")
            return [self._ack(cmd, mavlink.MAV_RESULT_ACCEPTED)]
        if cmd == mavlink.MAV_CMD_DO_SET_MODE:
            return self._set_mode(int(msg.param2), now, cmd)
        if cmd == mavlink.MAV_CMD_SET_MESSAGE_INTERVAL:
            interval = msg.param2
            if interval < 0:
                self.intervals.pop(int(msg.param1), None)
            elif interval > 0:
                self.intervals[int(msg.param1)] = interval / 1e6
            return [self._ack(cmd, mavlink.MAV_RESULT_ACCEPTED)]
        return [self._ack(cmd, mavlink.MAV_RESULT_UNSUPPORTED)]

    def _set_mode(self, mode, now, cmd):
        ok = mode in ARDUSUB_MODES.values()
        if ok:
            self.mode = mode
            self.events.append((now, f"mode {mode}"))
        result = mavlink.MAV_RESULT_ACCEPTED if ok else mavlink.MAV_RESULT_DENIED
        return [self._ack(cmd if cmd is not None else mavlink.MAV_CMD_DO_SET_MODE, result)]

    def set_armed(self, armed: bool, now: float, why: str) -> None:
        if armed and not self.armed:
            self.last_pilot_input = now    # the failsafe counts from the arming
        if armed != self.armed:
            self.events.append((now, f"{'armed' if armed else 'disarmed'} {why}"))
        self.armed = armed

    def _override(self, msg, now):
        """Accepted only from SYSID_MYGCS; per channel: 65535 no change, 0 release."""
        if msg.get_srcSystem() != int(self.params["SYSID_MYGCS"]):
            self.rejected += 1
            return
        if msg.target_system not in (0, int(self.params["SYSID_THISMAV"])):
            return
        self.last_pilot_input = now
        for ch in range(1, RC_CHANNELS + 1):
            value = int(getattr(msg, f"chan{ch}_raw", IGNORE))
            if value == IGNORE or (ch > 8 and value == IGNORE - 1):
                continue
            if value == RELEASE:
                self.overrides.pop(ch, None)
            else:
                self.overrides[ch] = (value, now)

    # -- time -------------------------------------------------------------------------------
    def update(self, now: float) -> None:
        """Overrides older than RC_OVERRIDE_TIME expire (a negative time: never); with no
        pilot input (overrides, MANUAL_CONTROL) for FS_PILOT_TIMEOUT an armed vehicle disarms."""
        timeout = self.params["RC_OVERRIDE_TIME"]
        if timeout >= 0:
            for ch, (_, at) in list(self.overrides.items()):
                if now - at > timeout:
                    del self.overrides[ch]
                    self.events.append((now, f"override of channel {ch} expired"))
        if (self.armed and int(self.params["FS_PILOT_INPUT"]) == FS_PILOT_INPUT_DISARM
                and now - self.last_pilot_input > self.params["FS_PILOT_TIMEOUT"]):
            self.set_armed(False, now, "by the pilot-input failsafe")

    def outputs(self) -> list[int]:
        """The pulse [us] of each servo output 1..16: an RCPassThru output follows its channel's
        override (armed or not: passthrough bypasses the arming checks), its SERVOn_TRIM without
        one; a motor output sits at its trim (no pilot input asks the mixer for thrust); a
        disabled output sends no pulse (0)."""
        out = []
        for ch in range(1, SERVO_CHANNELS + 1):
            function = int(self.params[f"SERVO{ch}_FUNCTION"])
            trim = int(self.params[f"SERVO{ch}_TRIM"])
            if function == RC_PASSTHRU:
                out.append(self.overrides.get(ch, (trim, None))[0])
            elif MOTOR1 <= function < MOTOR1 + 8:
                out.append(trim)
            else:
                out.append(0)
        return out

    def heartbeat(self):
        base = (mavlink.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED | mavlink.MAV_MODE_FLAG_MANUAL_INPUT_ENABLED
                | (mavlink.MAV_MODE_FLAG_SAFETY_ARMED if self.armed else 0))
        state = mavlink.MAV_STATE_ACTIVE if self.armed else mavlink.MAV_STATE_STANDBY
        return mavlink.MAVLink_heartbeat_message(mavlink.MAV_TYPE_SUBMARINE,
                                                 mavlink.MAV_AUTOPILOT_ARDUPILOTMEGA, base,
                                                 self.mode, state, 3)
