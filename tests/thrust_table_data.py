"""A synthetic thruster data sheet in the maker's published layout (the T200's: PWM 1100-1900 µs
in 4 µs steps, force in kgf, one sheet per supply voltage), for tests/test_thrust_table.py.

The numbers are made up, shaped like a T200's: zero thrust on [1472, 1528] µs, forward and
reverse a power 1.6 of the PWM beyond it, amplitudes linear in the voltage (so the 14 V truth
is the mean of the 12 V and 16 V sheets), and four raw values next to the deadband out of
order, as the published sheets are there.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

PWM = np.arange(1100, 1901, 4)
DEADBAND = (1472, 1528)                       # µs, zero thrust (inclusive)
FORWARD = {12.0: 3.70, 16.0: 5.20}            # kgf at 1900 µs
REVERSE = {12.0: 2.90, 16.0: 4.10}            # kgf at 1100 µs (reverse thrust, negative)
# raw kgf at 12 V next to the deadband, out of order (scaled with the amplitude at others)
OUT_OF_ORDER = {1532: 0.030, 1536: 0.010, 1468: -0.025, 1464: -0.008}
HEADER = ["PWM (µs)", "RPM", "Current (A)", "Voltage (V)", "Power (W)", "Force (Kg f)",
          "Efficiency (g/W)"]


def amplitude(side: dict, voltage: float) -> float:
    """The side's end thrust [kgf], linear in the voltage through the 12 V and 16 V values."""
    return side[12.0] + (voltage - 12.0) / 4.0 * (side[16.0] - side[12.0])


def true_kgf(pwm, voltage: float) -> np.ndarray:
    """The smooth truth [kgf]: zero in the deadband, +-A (x ** 1.6) beyond it."""
    p = np.asarray(pwm, dtype=float)
    lo, hi = DEADBAND
    fwd = amplitude(FORWARD, voltage) * np.clip((p - hi) / (1900 - hi), 0, None) ** 1.6
    rev = amplitude(REVERSE, voltage) * np.clip((lo - p) / (lo - 1100), 0, None) ** 1.6
    return fwd - rev


def raw_kgf(voltage: float) -> np.ndarray:
    """The sheet's force column: the truth, with OUT_OF_ORDER next to the deadband."""
    f = true_kgf(PWM, voltage)
    for pwm, value in OUT_OF_ORDER.items():
        side = FORWARD if value > 0 else REVERSE
        f[PWM == pwm] = value * amplitude(side, voltage) / side[12.0]
    return f


def write_sheet(path: Path, voltage: float, *, leading_space: bool = False,
                voltage_column: bool = True, force=None, pwm=None) -> Path:
    """One sheet as CSV in the published layout (every column; the CSV export's leading space
    before each name when ``leading_space``)."""
    pwm = PWM if pwm is None else np.asarray(pwm)
    force = raw_kgf(voltage) if force is None else np.asarray(force)
    header = [h for h in HEADER if voltage_column or h != "Voltage (V)"]
    lines = [",".join((" " if leading_space else "") + h for h in header)]
    for p, f in zip(pwm, force):
        current = 0.6 * abs(f) ** 1.5 * 12.0 / voltage
        row = {"PWM (µs)": f"{p:g}", "RPM": f"{3400 * np.sign(f) * abs(f) ** 0.5:.0f}",
               "Current (A)": f"{current:.2f}", "Voltage (V)": f"{voltage:g}",
               "Power (W)": f"{current * voltage:.1f}", "Force (Kg f)": f"{f:.6f}",
               "Efficiency (g/W)": f"{1000 * abs(f) / max(current * voltage, 1e-9):.2f}"}
        lines.append(",".join(row[h] for h in header))
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def measure(folder: Path, voltages=(12.0, 13.0, 14.0, 15.0, 16.0), n: int = 20_001) -> list[str]:
    """The figures of docs/thrust-tables.md: the synthetic 12 V and 16 V sheets' table, per
    voltage its thrust range, deadband, one PWM step's largest thrust change and the worst
    |F(p(f, V), V) - f| over n thrusts across the range."""
    from codegen.fly.thrust_table import ThrustTable

    table = ThrustTable.from_files([write_sheet(folder / f"t200_{v:g}V.csv", v) for v in (12, 16)])
    out = [f"bound (largest thrust change of one PWM step, any sheet): {table.bound:.4f} N"]
    for V in voltages:
        lo, hi = table.thrust_range(V)
        f = np.linspace(lo, hi, n)
        miss = np.max(np.abs(table.pwm_for(f, V).thrust - f))
        out.append(f"{V:4.1f} V: thrust {lo:7.2f} .. {hi:6.2f} N, deadband {table.deadband(V)} µs, "
                   f"step {table.step_bound(V):.4f} N, worst miss {miss:.4f} N")
    return out


if __name__ == "__main__":       # python tests/thrust_table_data.py: the figures of the docs
    import tempfile

    with tempfile.TemporaryDirectory() as tmp:
        print("\n".join(measure(Path(tmp))))
