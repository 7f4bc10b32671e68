"""The thrust [N] a log's thrusters were asked for, before their lag: from the loop's commands n
through the spec's thrust curve F(n) and deadband, or from the ESC pulses [us] the way the
vehicle's ESCs take them (codegen/fly/pwm.py: the pulse's command through F(n), or the maker's
table at the battery voltage for a model with a ``pwm_table``)."""

from __future__ import annotations

import numpy as np

from codegen.errors import InputError


def from_commands(n: np.ndarray, thrusters) -> np.ndarray:
    """(N, m) thrusts of the commands (N, m); |n| below a model's deadband gives none."""
    out = np.empty_like(n, dtype=float)
    for j, th in enumerate(thrusters):
        x = n[:, j]
        out[:, j] = np.where(np.abs(x) < th.model.deadband, 0.0, th.model.thrust(x))
    return out


def from_pulses(pulses: np.ndarray, spec, voltage) -> np.ndarray:
    """(N, m) thrusts of the pulses (N, m; NaN where none was sent: neutral); ``voltage`` (N,)
    or a number, read only by the thrusters with the maker's tables."""
    from codegen.fly.pwm import pwm_to_command, table_thrust
    from codegen.fly.thrust_table import spec_tables

    tables = spec_tables(spec)
    volts = np.broadcast_to(np.asarray(voltage if voltage is not None else np.nan, float),
                            (len(pulses),))
    out = np.empty_like(pulses, dtype=float)
    for j, (th, pwm, table) in enumerate(zip(spec.thrusters, spec.pwm, tables)):
        col = np.where(np.isfinite(pulses[:, j]), pulses[:, j], pwm.pwm_neutral)
        if table is None:
            out[:, j] = th.model.thrust(pwm_to_command(col, pwm))
            continue
        if not np.all(np.isfinite(volts)):
            raise InputError(f"thruster {th.name} has the maker's tables: the log needs the battery "
                             "voltage (a voltage column or BATTERY_STATUS), or give --voltage")
        out[:, j] = [table_thrust(v, pwm, table, u) for v, u in zip(col, volts)]
    return out
