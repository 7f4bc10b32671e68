"""The loop's commands as ESC pulses and back (docs/fly.md, "Commands to PWM").

The loop's output n of a thruster is its normalised command in [-1, 1] (within the thrust
model's n_range): n = +1 is the pulse ``pwm_max``, n = -1 ``pwm_min``, n = 0 ``pwm_neutral``.
The ESC gives nothing within ``pwm_deadband`` of neutral, so a non-zero command starts beyond
it (the thrust curve F(n) of the spec has no deadband of its own)::

    pwm = neutral + s (deadband + |n| (side - deadband)),   s = sign(n) (-sign(n) if reversed)

with ``side`` = pwm_max - neutral for s > 0, neutral - pwm_min for s < 0, rounded to the
microsecond and clamped to [pwm_min, pwm_max]. :func:`pwm_to_command` is its inverse (what an
ESC does with a pulse: the simulated vehicle's). This module is the one seam between the loop's
output and the pulses: for a thruster whose model has the maker's tables (``pwm_table``,
docs/thrust-tables.md), :func:`thrust_to_pwm` replaces :func:`command_to_pwm`: the pulse is the
table's for the loop's thrust ``out.f[i]`` [N] at the battery voltage, not the command's.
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


def thrust_to_pwm(f: float, pwm: ThrusterPwm, table, voltage: float) -> tuple[int, bool, bool]:
    """(pulse [us], saturated, voltage_clamped) of the thrust f [N] of one thruster along its
    direction, from the maker's table (a :class:`codegen.fly.thrust_table.ThrustTable`, in the
    thruster's own sense) at the supply voltage [V]: ``table.pwm_for(f, V)``, with its flags. A
    reversed thruster pushes along -d for its own forward, so it is sent the pulse of -f (not
    the mirror of f's pulse: the sheets are not symmetric, a T200 pushes harder forward than in
    reverse). Clamped to [pwm_min, pwm_max]; a non-finite f gives neutral."""
    f = float(f)
    if not np.isfinite(f):
        return int(round(pwm.pwm_neutral)), False, False
    cmd = table.pwm_for(-f if pwm.reversed else f, voltage)
    value = int(min(max(int(cmd.pwm), pwm.pwm_min), pwm.pwm_max))
    return value, bool(cmd.saturated), bool(cmd.voltage_clamped)


def table_thrust(value: float, pwm: ThrusterPwm, table, voltage: float) -> float:
    """The thrust [N] along the thruster's direction of a pulse [us], from the maker's table at
    the supply voltage: ``table.thrust_at(pulse, V)``, negated for a reversed thruster (what the
    simulated vehicle's ESC and thruster give; the inverse of :func:`thrust_to_pwm`)."""
    v = min(max(float(value), pwm.pwm_min), pwm.pwm_max)
    f = float(table.thrust_at(v, voltage))
    return -f if pwm.reversed else f


def pwm_to_command(value, pwm: ThrusterPwm):
    """The command n an ESC makes of a pulse [us]: 0 within the deadband of neutral, +-1 at
    the ends of the range (a pulse beyond them is clamped). A number in, a float out; an array
    in (a log's pulses), an array out."""
    v = np.clip(np.asarray(value, dtype=float), pwm.pwm_min, pwm.pwm_max)
    d = v - pwm.pwm_neutral
    side = np.where(d > 0, pwm.pwm_max - pwm.pwm_neutral, pwm.pwm_neutral - pwm.pwm_min)
    n = np.sign(d) * (np.abs(d) - pwm.pwm_deadband) / (side - pwm.pwm_deadband)
    n = np.where(np.abs(d) <= pwm.pwm_deadband, 0.0, -n if pwm.reversed else n)
    return float(n) if np.ndim(value) == 0 else n


def commands_to_pwm(n, pwms) -> list[int]:
    """The pulses of every thruster (the spec's order) of the loop's output n."""
    return [command_to_pwm(x, p) for x, p in zip(n, pwms)]


def outputs_to_pwm(n, f, pwms, tables, voltage: float) -> tuple[list[int], int, int]:
    """(pulses, saturated, voltage_clamped) of the loop's output: each thruster's pulse,
    :func:`thrust_to_pwm`'s of ``f[i]`` where ``tables[i]`` is a table, :func:`command_to_pwm`
    of ``n[i]`` where it is None; how many table thrusters asked for more than the voltage
    gives, and how many read a voltage outside their sheets'. One ``pwm_for`` per table (the
    thrusters sharing a model share it): a tick's 8 thrusts in one search."""
    pulses = [command_to_pwm(x, p) if t is None else None for x, p, t in zip(n, pwms, tables)]
    saturated = clamped = 0
    for table in {id(t): t for t in tables if t is not None}.values():
        idx = [i for i, t in enumerate(tables) if t is table]
        own = np.array([-float(f[i]) if pwms[i].reversed else float(f[i]) for i in idx])
        bad = ~np.isfinite(own)
        cmd = table.pwm_for(np.where(bad, 0.0, own), voltage)
        for k, i in enumerate(idx):
            p = pwms[i]
            value = p.pwm_neutral if bad[k] else min(max(int(cmd.pwm[k]), p.pwm_min), p.pwm_max)
            pulses[i] = int(round(value))
        saturated += int(np.count_nonzero(cmd.saturated & ~bad))
        clamped += int(np.count_nonzero(cmd.voltage_clamped & ~bad))
    return pulses, saturated, clamped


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
