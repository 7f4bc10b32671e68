"""The maker's thrust tables as files: the CSV layout of the data sheets (PWM against static
thrust, one sheet per supply voltage) read and checked (docs/thrust-tables.md, "The format").

This is the part of ``codegen/fly/thrust_table.py`` the spec needs to validate the key
``pwm_table`` of a ``[thrust_models.NAME]`` when it loads (docs/spec.md): it reads, it never
fits. The fit, the interpolation in the voltage and the inversion stay in the fly layer.
"""

from __future__ import annotations

import csv
import hashlib
import pathlib

import numpy as np

from codegen.errors import InputError

KGF = 9.80665                 # N per kgf: standard gravity, exact by definition
PWM_COLUMN, FORCE_COLUMN, VOLTAGE_COLUMN = "PWM (µs)", "Force (Kg f)", "Voltage (V)"
PUBLISHED_COLUMNS = (PWM_COLUMN, "RPM", "Current (A)", VOLTAGE_COLUMN, "Power (W)", FORCE_COLUMN,
                     "Efficiency (g/W)")       # the T200 data sheet, one sheet per voltage
NEUTRAL_PWM = 1500            # µs: the ESC's stop command (the sheets' reverse | forward split)



class ThrustTableError(InputError):
    """A thrust table that cannot be read: ``problems`` holds one line per problem, each naming
    the file (and line and column) and the rule."""

    def __init__(self, problems: list[str]):
        self.problems = list(problems)
        super().__init__("\n".join(self.problems))


def _column_name(cell: str) -> str:
    """A header cell as compared: spaces around it dropped, the Greek mu read as the micro sign
    (the two look alike; CSV exports of the sheet carry either, and a leading space)."""
    return cell.strip().replace("\u03bc", "\u00b5")


def _rows(path: pathlib.Path) -> list[tuple[int, list[str]]]:
    """(line, cells) of the non-empty rows; UTF-8 (BOM or not), else Windows-1252."""
    try:
        data = path.read_bytes()
    except OSError as err:
        raise ThrustTableError([f"{path}: cannot read the thrust table ({err.strerror})"]) from err
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError:
        text = data.decode("cp1252", errors="replace")
    reader = csv.reader(text.splitlines())
    rows = [(reader.line_num, cells) for cells in reader if any(c.strip() for c in cells)]
    if len(rows) < 2:
        raise ThrustTableError([f"{path}: a thrust table needs a header row and data rows "
                                f"(got {len(rows)} non-empty rows)"])
    return rows


def _numbers(path, rows, names, columns, problems) -> dict[str, np.ndarray]:
    """The named columns as floats; a cell that is no finite number is one problem."""
    out = {}
    for name in columns:
        i = names.index(name)
        values = []
        for line, cells in rows:
            cell = cells[i].strip() if i < len(cells) else ""
            try:
                x = float(cell)
            except ValueError:
                x = np.nan
            if not np.isfinite(x):
                problems.append(f"{path}, line {line}, column '{name}': must be a finite number "
                                f"(got {cell!r})")
            values.append(x)
        out[name] = np.array(values)
    return out


def read_csv(path, voltage: float | None = None) -> list[tuple[float, np.ndarray, np.ndarray, str]]:
    """The sheets of one CSV file: [(voltage [V], PWM [µs], force [kgf], source)], one per value
    of its ``Voltage (V)`` column (a file per sheet, or one file with the sheets one after the
    other), or one at ``voltage`` for a file without that column.

    Raises
    ------
    ThrustTableError
        Naming the file, the line and the column: a missing column, a cell that is no number,
        a PWM that is no whole number or does not increase down its sheet, a voltage <= 0.
    """
    path = pathlib.Path(path)
    rows = _rows(path)
    names = [_column_name(c) for c in rows[0][1]]
    problems = [f"{path}: needs one column '{need}' (the data sheet's layout: "
                f"{', '.join(repr(c) for c in PUBLISHED_COLUMNS)}; got {names.count(need)} among "
                f"{names})" for need in (PWM_COLUMN, FORCE_COLUMN) if names.count(need) != 1]
    has_voltage = names.count(VOLTAGE_COLUMN) == 1
    if not has_voltage and voltage is None:
        problems.append(f"{path}: no column '{VOLTAGE_COLUMN}' and no voltage given for the "
                        "file: add the column (the data sheet has it) or pass the file's voltage")
    if problems:
        raise ThrustTableError(problems)
    columns = (PWM_COLUMN, FORCE_COLUMN) + ((VOLTAGE_COLUMN,) if has_voltage else ())
    body = rows[1:]
    values = _numbers(path, body, names, columns, problems)
    if problems:
        raise ThrustTableError(problems)
    volts = values[VOLTAGE_COLUMN] if has_voltage else np.full(len(body), float(voltage))
    if has_voltage and voltage is not None and np.any(volts != voltage):
        problems.append(f"{path}: column '{VOLTAGE_COLUMN}' says {sorted(set(volts.tolist()))} V, "
                        f"the voltage given for the file is {voltage:g} V")
    lines = np.array([line for line, _ in body])
    sheets = []
    for v in dict.fromkeys(volts.tolist()):
        take = volts == v
        pwm, kgf, at = values[PWM_COLUMN][take], values[FORCE_COLUMN][take], lines[take]
        where = f"{path}, lines {at[0]}-{at[-1]}"
        if v <= 0:
            problems.append(f"{where}, column '{VOLTAGE_COLUMN}': must be > 0 V (got {v:g})")
        odd = np.flatnonzero(pwm != np.round(pwm))
        if odd.size:
            problems.append(f"{path}, line {at[odd[0]]}, column '{PWM_COLUMN}': must be a whole "
                            f"number of µs (got {pwm[odd[0]]:g})")
        bad = np.flatnonzero(np.diff(pwm) <= 0)
        if bad.size:
            k = bad[0]
            problems.append(f"{path}, line {at[k + 1]}, column '{PWM_COLUMN}': must increase "
                            f"down the {v:g} V sheet (got {pwm[k]:g} at line {at[k]}, then "
                            f"{pwm[k + 1]:g})")
        sheets.append((float(v), pwm, kgf, where))
    if problems:
        raise ThrustTableError(problems)
    return sheets


def _check_sheets(sheets, neutral) -> list[str]:
    """Across the files: one sheet per voltage, the same PWM range, neutral inside it."""
    problems, seen = [], {}
    for v, pwm, _, where in sheets:
        if v in seen:
            problems.append(f"{where}: a second {v:g} V sheet (the first: {seen[v]})")
        seen.setdefault(v, where)
        if not pwm[0] < neutral < pwm[-1]:
            problems.append(f"{where}: the sheet must have PWMs on both sides of neutral "
                            f"{neutral} µs (got {pwm[0]:g}-{pwm[-1]:g} µs)")
    ends = {(float(p[0]), float(p[-1])) for _, p, _, _ in sheets}
    if len(ends) > 1:
        problems.append("the sheets must span one PWM range (got " + ", ".join(
            f"{p[0]:g}-{p[-1]:g} µs at {v:g} V" for v, p, _, _ in sheets) + ")")
    return problems


def read_sheets(paths, voltages=None,
                neutral: float = NEUTRAL_PWM) -> list[tuple[float, np.ndarray, np.ndarray, str]]:
    """The sheets of every file (:func:`read_csv`; ``voltages`` one per file, None where the file
    has its ``Voltage (V)`` column), checked across the files: one sheet per voltage, one PWM
    range, neutral inside it. Raises ThrustTableError with every problem."""
    paths = [paths] if isinstance(paths, (str, pathlib.Path)) else list(paths)
    voltages = [None] * len(paths) if voltages is None else list(voltages)
    if len(voltages) != len(paths) or not paths:
        raise ThrustTableError([f"a thrust table needs at least one file and one voltage (or "
                                f"None) per file (got {len(paths)} files, {len(voltages)} "
                                "voltages)"])
    raw = [s for path, v in zip(paths, voltages) for s in read_csv(path, v)]
    problems = _check_sheets(raw, neutral)
    if problems:
        raise ThrustTableError(problems)
    return raw


def _table_text(path: pathlib.Path) -> str:
    """A table file's text as the reader decodes it (UTF-8 with or without BOM, else
    Windows-1252): what a generated folder's copy holds."""
    data = path.read_bytes()
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError:
        return data.decode("cp1252", errors="replace")


def _parse_pwm_table(p, name: str, value, base: pathlib.Path):
    """The PwmTable of ``thrust_models.NAME.pwm_table`` (None if invalid, reported): a non-empty
    list of CSV files, each a relative path inside the spec's folder (a generated folder keeps a
    copy of the spec and of its tables at the same places), read and checked at load."""
    from codegen.spec.readers import _fmt, _is_list
    from codegen.spec.types import PwmTable

    where = f"thrust_models.{name}.pwm_table"
    if not _is_list(value) or not value or not all(isinstance(v, str) and v for v in value):
        p.add(where, f"must be a non-empty list of CSV file names, relative to the spec file, "
                     f'e.g. ["t200_12V.csv", "t200_16V.csv"] (got {_fmt(value)})')
        return None
    before = len(p)
    paths = []
    for i, rel in enumerate(value):
        pure = pathlib.PurePosixPath(rel)
        if not rel.lower().endswith(".csv"):
            p.add(f"{where}[{i}]", f"must name a .csv file (got {rel!r})")
            continue
        if pure.is_absolute() or "\\" in rel or ".." in pure.parts:
            p.add(f"{where}[{i}]", f"must be a relative path inside the spec's folder, with / "
                  f"and no '..' (a generated folder copies the table beside its spec; got "
                  f"{rel!r})")
            continue
        path = base / pure
        if not path.is_file():
            p.add(f"{where}[{i}]", f"no such file: {rel!r} (relative to the spec's folder, "
                                   f"{base})")
            continue
        paths.append(path)
    if len(p) != before:
        return None
    try:
        read_sheets(paths)
    except ThrustTableError as err:
        for problem in err.problems:
            p.add(where, problem)
        return None
    digest = hashlib.sha256()
    texts = []
    for rel, path in zip(value, paths):
        text = _table_text(path)
        digest.update(f"{rel}\n{len(text)}\n{text}".encode("utf-8"))
        texts.append(text)
    return PwmTable(name, tuple(value), tuple(paths), tuple(texts), digest.hexdigest())
