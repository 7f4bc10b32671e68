"""The loop's commands as ESC pulses and back (docs/fly.md, "Commands to PWM").

The loop's output n of a thruster is its normalised command in [-1, 1] (within the thrust
model's n_range): n = +1 is the pulse ``pwm_max``, n = -1 ``pwm_min``, n = 0 ``pwm_neutral``.
The ESC gives nothing within ``pwm_deadband`` of neutral, so a non-zero command starts beyond
it (the thrust curve F(n) of the spec has no deadband of its own)::

    pwm = neutral + s (deadband + |n| (side - deadband)),   s = sign(n) (-sign(n) if reversed)

with ``side`` = pwm_max - neutral for s > 0, neutral - pwm_min for s < 0, rounded to the
microsecond and clamped to [pwm_min, pwm_max]. :func:`pwm_to_command` is its inverse (what an
ESC does with a pulse: the simulated vehicle's). This module is the one seam between the loop's
output and the pulses: a table model of the maker's data replaces :func:`command_to_pwm`.
"""

from __future__ import annotations

import numpy as np

from codegen.spec.types import ThrusterPwm


def command_to_pwm(n: float, pwm: ThrusterPwm) -> int:
    """The pulse [us] of the command n of one thruster (clamped to [pwm_min, pwm_max]; a
    non-finite n gives neutral)."""
    n = float(n)
    if not np.isfinite(n) or n == 0.0:
        return int(round(pwm.pwm_neutral))
    s = np.sign(n) * (-1.0 if pwm.reversed else 1.0)
    side = pwm.pwm_max - pwm.pwm_neutral if s > 0 else pwm.pwm_neutral - pwm.pwm_min
    a = min(abs(n), 1.0)
    value = pwm.pwm_neutral + s * (pwm.pwm_deadband + a * (side - pwm.pwm_deadband))
    return int(round(min(max(value, pwm.pwm_min), pwm.pwm_max)))


def pwm_to_command(value: float, pwm: ThrusterPwm) -> float:
    """The command n an ESC makes of a pulse [us]: 0 within the deadband of neutral, +-1 at
    the ends of the range (a pulse beyond them is clamped)."""
    v = min(max(float(value), pwm.pwm_min), pwm.pwm_max)
    d = v - pwm.pwm_neutral
    if abs(d) <= pwm.pwm_deadband:
        return 0.0
    side = pwm.pwm_max - pwm.pwm_neutral if d > 0 else pwm.pwm_neutral - pwm.pwm_min
    n = np.sign(d) * (abs(d) - pwm.pwm_deadband) / (side - pwm.pwm_deadband)
    return float(-n if pwm.reversed else n)


def commands_to_pwm(n, pwms) -> list[int]:
    """The pulses of every thruster (the spec's order) of the loop's output n."""
    return [command_to_pwm(x, p) for x, p in zip(n, pwms)]


def neutral(pwms) -> list[int]:
    """Every thruster's neutral pulse: the bridge's safe output."""
    return [int(round(p.pwm_neutral)) for p in pwms]


def channel_values(pulses, pwms, channels: int = 18) -> list[int]:
    """The 18 channel values of RC_CHANNELS_OVERRIDE: each thruster's pulse on its channel,
    65535 ("ignore this channel", MAVLink's UINT16_MAX) on the others."""
    out = [65535] * channels
    for value, p in zip(pulses, pwms):
        out[p.channel - 1] = int(value)
    return out
