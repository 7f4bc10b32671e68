"""The maker's thrust tables (codegen/fly/thrust_table.py, docs/thrust-tables.md): the published
CSV layout read strictly, the monotone fit with the deadband kept, the interpolation in the
battery voltage, and the inversion within half a PWM step's thrust at 12, 14 and 16 V and between,
on the synthetic sheets of tests/thrust_table_data.py."""

from __future__ import annotations

import copy

import numpy as np
import pytest

from codegen.errors import InputError
from codegen.fly.thrust_table import (KGF, ThrustTable, ThrustTableError, isotonic,
                                      polynomial_fit)
from thrust_table_data import (DEADBAND, FORWARD, OUT_OF_ORDER, PWM, REVERSE, raw_kgf, true_kgf,
                               write_sheet)

SMOOTH = (PWM < 1440) | (PWM > 1560)   # the nodes the fit leaves as written (the truth)
ROUNDING = 1e-5                                # N: the CSV's 6 decimals of kgf, times g


@pytest.fixture(scope="module")
def sheets(tmp_path_factory):
    """The 12 V sheet with the data sheet's column names, the 16 V one as its CSV export
    writes them (a space before each name)."""
    folder = tmp_path_factory.mktemp("sheets")
    return [write_sheet(folder / "t200_12V.csv", 12.0),
            write_sheet(folder / "t200_16V.csv", 16.0, leading_space=True)]


@pytest.fixture(scope="module")
def table(sheets):
    return ThrustTable.from_files(sheets)


# --- reading ---------------------------------------------------------------------------------

def test_the_published_layout_is_read_in_newtons(table):
    assert table.voltages.tolist() == [12.0, 16.0]
    assert (table.pwm_min, table.neutral, table.pwm_max) == (1100, 1500, 1900)
    for V in (12.0, 16.0):
        got = table.thrust_at(PWM[SMOOTH], V)
        assert np.max(np.abs(got - KGF * true_kgf(PWM[SMOOTH], V))) < ROUNDING, V
    assert abs(table.thrust_at(1900, 16.0) - KGF * FORWARD[16.0]) < ROUNDING
    assert abs(table.thrust_at(1100, 12.0) + KGF * REVERSE[12.0]) < ROUNDING


def test_one_file_with_a_voltage_column_or_a_voltage_per_file_reads_alike(tmp_path, table, sheets):
    both = tmp_path / "t200_all.csv"
    lines = sheets[0].read_text().splitlines()
    both.write_text("\n".join(lines + write_sheet(tmp_path / "x.csv", 16.0).read_text()
                              .splitlines()[1:]) + "\n")
    bare = [write_sheet(tmp_path / f"{v:g}.csv", v, voltage_column=False) for v in (16.0, 12.0)]
    p = np.arange(1100, 1901)
    for other in (ThrustTable.from_files(both), ThrustTable.from_files(bare, voltages=[16, 12])):
        assert other.voltages.tolist() == [12.0, 16.0]
        assert np.array_equal(other.thrust_at(p, 13.3), table.thrust_at(p, 13.3))


def _edit(path, line: int, old: str, new: str):
    lines = path.read_text().splitlines()
    assert old in lines[line - 1], (line, lines[line - 1])
    lines[line - 1] = lines[line - 1].replace(old, new, 1)
    path.write_text("\n".join(lines) + "\n")


def _swap_rows(path, a: int, b: int):
    lines = path.read_text().splitlines()
    lines[a - 1], lines[b - 1] = lines[b - 1], lines[a - 1]
    path.write_text("\n".join(lines) + "\n")


BAD_FILES = [
    ("missing column", lambda p: _edit(p, 1, "Force (Kg f)", "Thrust (kgf)"),
     ["needs one column 'Force (Kg f)'", "got 0 among"]),
    ("non-numeric cell", lambda p: _edit(p, 11, f"{raw_kgf(12.0)[9]:.6f}", "n/a"),
     ["line 11, column 'Force (Kg f)'", "must be a finite number (got 'n/a')"]),
    ("PWM not increasing", lambda p: _swap_rows(p, 40, 41),
     ["line 41, column 'PWM (µs)'", "must increase down the 12 V sheet",
      "got 1256 at line 40, then 1252"]),
    ("PWM not whole", lambda p: _edit(p, 7, "1120,", "1120.5,"),
     ["line 7, column 'PWM (µs)'", "must be a whole number of µs (got 1120.5)"]),
    ("no voltage", lambda p: write_sheet(p, 12.0, voltage_column=False),
     ["no column 'Voltage (V)' and no voltage given"]),
]


@pytest.mark.parametrize("mutate, fragments", [b[1:] for b in BAD_FILES],
                         ids=[b[0] for b in BAD_FILES])
def test_a_bad_file_is_one_clear_error_naming_file_line_column_and_rule(tmp_path, mutate,
                                                                        fragments):
    path = write_sheet(tmp_path / "t200_12V.csv", 12.0)
    mutate(path)
    with pytest.raises(ThrustTableError) as info:
        ThrustTable.from_files([path, write_sheet(tmp_path / "t200_16V.csv", 16.0)])
    assert len(info.value.problems) == 1, info.value.problems
    assert info.value.problems[0].startswith(str(path)), info.value.problems
    for fragment in fragments:
        assert fragment in info.value.problems[0], info.value.problems
    assert isinstance(info.value, InputError) and info.value.exit_code == 2


def test_sheets_that_disagree_are_refused(tmp_path):
    a = write_sheet(tmp_path / "a.csv", 12.0)
    short = write_sheet(tmp_path / "b.csv", 16.0, pwm=PWM[:-25], force=raw_kgf(16.0)[:-25])
    with pytest.raises(ThrustTableError, match="one PWM range"):
        ThrustTable.from_files([a, short])
    with pytest.raises(ThrustTableError, match="a second 12 V sheet"):
        ThrustTable.from_files([a, write_sheet(tmp_path / "c.csv", 12.0)])
    still = write_sheet(tmp_path / "d.csv", 16.0, force=np.minimum(raw_kgf(16.0), 0.0))
    with pytest.raises(ThrustTableError, match="no forward thrust"):
        ThrustTable.from_files([a, still])


# --- the fit ---------------------------------------------------------------------------------

@pytest.mark.parametrize("V", [12.0, 14.0, 16.0])
def test_the_deadband_stays_a_deadband(table, V):
    lo, hi = DEADBAND
    inside = np.arange(lo, hi + 0.01, 0.25)
    assert np.all(table.thrust_at(inside, V) == 0.0)
    assert table.thrust_at(hi + 1, V) > 0.0 > table.thrust_at(lo - 1, V)
    assert table.deadband(V) == DEADBAND
    # a request below the thrust of the first PWM out of the deadband: the nearer of neutral
    # (0 N) and that PWM
    for edge, sign in ((hi + 1, 1.0), (lo - 1, -1.0)):
        f_edge = float(table.thrust_at(edge, V))
        small = table.pwm_for(np.array([0.0, 0.49, 0.51, 1.0]) * f_edge, V)
        assert small.pwm.tolist() == [1500, 1500, edge, edge], (sign, small.pwm)
        assert small.thrust[:2].tolist() == [0.0, 0.0]


def test_raw_data_out_of_order_is_fitted_monotone(table):
    for sheet in table.sheets:
        assert np.any(np.diff(sheet.raw) < 0), "the synthetic sheet must be out of order"
        assert np.all(np.diff(sheet.fitted) >= 0)
        # pool adjacent violators: each pooled run of the fit is the mean of its raw values
        runs = np.split(np.arange(len(sheet.fitted)),
                        np.flatnonzero(np.diff(sheet.fitted) != 0) + 1)
        for run in runs:
            if sheet.fitted[run[0]] != 0.0:
                assert np.isclose(sheet.fitted[run[0]], np.mean(sheet.raw[run]), rtol=1e-12)
        pooled = np.isin(sheet.pwm, [1532, 1536])
        assert sheet.fitted[pooled][0] == sheet.fitted[pooled][1] > 0
    dense = np.arange(1100, 1900.001, 0.1)
    for V in (12.0, 13.1, 14.0, 16.0):
        assert np.all(np.diff(table.thrust_at(dense, V)) >= 0), V


def test_thrust_of_the_wrong_sign_is_no_thrust(tmp_path):
    """A forward value below zero next to the deadband (sensor noise) is pooled and clipped:
    the forward side gives >= 0, the reverse side <= 0, and the deadband grows to hold it."""
    force = raw_kgf(12.0)
    force[PWM == 1532], force[PWM == 1468] = -0.02, 0.02
    table = ThrustTable.from_files([write_sheet(tmp_path / "noisy.csv", 12.0, force=force)])
    p = np.arange(1100, 1901)
    F = table.thrust_at(p, 12.0)
    assert np.all(F[p > 1500] >= 0) and np.all(F[p < 1500] <= 0)
    assert table.deadband(12.0) == (1468, 1532)


def test_isotonic_is_the_least_squares_monotone_fit():
    assert isotonic([1, 3, 2, 4]).tolist() == [1, 2.5, 2.5, 4]
    assert isotonic([3, 2, 1]).tolist() == [2, 2, 2]
    assert isotonic([0, 1, 2]).tolist() == [0, 1, 2]


# --- the voltage ---------------------------------------------------------------------------

def test_the_voltage_is_interpolated_between_the_sheets_and_clamped_outside(table):
    at12, at16 = table.thrust_at(PWM, 12.0), table.thrust_at(PWM, 16.0)
    at14 = table.thrust_at(PWM, 14.0)
    assert np.allclose(at14, 0.5 * (at12 + at16), rtol=0, atol=1e-12)
    assert np.max(np.abs(at14[SMOOTH] - KGF * true_kgf(PWM[SMOOTH], 14.0))) < ROUNDING
    assert at14[-1] - at12[-1] > 5.0 and at16[-1] - at14[-1] > 5.0
    V = np.array([10.0, 11.9, 12.0, 14.0, 16.0, 16.1, 20.0])
    assert table.voltage_in_range(V).tolist() == [False, False, True, True, True, False, False]
    assert np.array_equal(table.thrust_at(PWM, 10.0), at12)
    assert np.array_equal(table.thrust_at(PWM, 20.0), at16)
    assert table.pwm_for(30.0, V).voltage_clamped.tolist() == \
        [True, True, False, False, False, True, True]


# --- the inversion and its bound -----------------------------------------------------------

VOLTAGES = [12.0, 12.7, 13.0, 14.0, 15.0, 15.3, 16.0]


@pytest.mark.parametrize("V", VOLTAGES, ids=[f"{v:g}V" for v in VOLTAGES])
def test_the_thrust_delivered_is_the_request_within_half_a_pwm_step(table, V):
    """The simulated vehicle applies the same table at its voltage: |F(p(f, V), V) - f| <= half
    the thrust change of one PWM step there (<= bound / 2), over the whole thrust range;
    beyond it, the end PWM, flagged."""
    f_lo, f_hi = table.thrust_range(V)
    f = np.r_[np.linspace(1.05 * f_lo, 1.05 * f_hi, 20_001), f_lo, f_hi, 0.0, 1e-9, -1e-9]
    cmd = table.pwm_for(f, V)
    assert np.array_equal(cmd.thrust, table.thrust_at(cmd.pwm, V))     # what the vehicle gives
    assert np.all(cmd.pwm == np.round(cmd.pwm)) and cmd.pwm.min() >= 1100 and cmd.pwm.max() <= 1900
    beyond = (f < f_lo) | (f > f_hi)
    assert np.array_equal(cmd.saturated, beyond)
    assert set(cmd.pwm[beyond].tolist()) == {1100, 1900}
    error = np.abs(cmd.thrust - f)[~beyond]
    step = table.step_bound(V)
    assert step <= table.bound
    assert error.max() <= step / 2 + 1e-12, (error.max(), step / 2)
    assert error.max() > 0.95 * step / 2      # the grid finds the bound: it is not loose


def test_the_bound_is_the_largest_pwm_step_of_any_sheet(table):
    steps = [np.max(np.diff(table.thrust_at(np.arange(1100, 1901), V))) for V in (12.0, 16.0)]
    assert table.bound == max(steps)
    assert table.step_bound(12.0) < table.step_bound(14.0) < table.step_bound(16.0) == table.bound
    assert 0.15 < table.bound < 0.25          # N, docs/thrust-tables.md: 0.219 N at 16 V


def test_pwm_for_and_thrust_at_take_arrays_of_requests_and_voltages(table):
    f = np.linspace(-20.0, 30.0, 7)[:, None]
    V = np.array([12.0, 13.5, 16.0])[None, :]
    cmd = table.pwm_for(f, V)
    assert cmd.pwm.shape == cmd.thrust.shape == (7, 3)
    for i in range(7):
        for j in range(3):
            one = table.pwm_for(float(f[i, 0]), float(V[0, j]))
            assert (int(one.pwm), float(one.thrust)) == (cmd.pwm[i, j], cmd.thrust[i, j])
    with pytest.raises(InputError, match="every thrust must be a finite number"):
        table.pwm_for([1.0, np.nan], 14.0)
    with pytest.raises(InputError, match="every voltage must be a finite number"):
        table.thrust_at(1600, np.nan)


# --- the polynomial curve of the generated C -----------------------------------------------

def test_the_polynomial_fit_is_a_valid_spec_curve_close_to_the_table(table):
    from codegen.spec import load_spec, parse_spec

    fit = polynomial_fit(table, 14.0, powers=(1, 2, 3, 4, 5, 6, 7))
    model = fit.model
    assert fit.half_range == 400.0 and (model.n_min, model.n_max) == (-1.0, 1.0)
    assert model.deadband == pytest.approx(28 / 400)
    p = np.arange(1100, 1901)
    outside = (p < DEADBAND[0]) | (p > DEADBAND[1])
    n = (p - 1500) / 400
    worst = np.max(np.abs(model.thrust(n[outside]) - table.thrust_at(p[outside], 14.0)))
    assert worst == pytest.approx(fit.residual) and fit.residual < 0.02 * table.thrust_range(14.0)[1]
    data = copy.deepcopy(load_spec().data)
    data["thrust_models"]["T200"] = fit.spec_table()
    assert parse_spec(data).thrusters[0].model.coefficients == model.coefficients


def test_a_polynomial_that_breaks_the_spec_is_refused_with_the_spec_s_rule(table):
    with pytest.raises(InputError, match="strictly increasing.*choose other powers"):
        polynomial_fit(table, 14.0, powers=(2,))
