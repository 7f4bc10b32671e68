"""The PWM keys of [[thrusters]] and the [fly] table: defaults, and one clear problem per
mistake, naming the field and the rule (docs/spec.md)."""

import copy

import pytest

from codegen.spec import SpecError, load_spec, parse_spec


@pytest.fixture(scope="module")
def default_spec():
    return load_spec()


@pytest.fixture()
def data(default_spec):
    return copy.deepcopy(default_spec.data)


def problems_of(data):
    with pytest.raises(SpecError) as info:
        parse_spec(data)
    return info.value.problems


def test_defaults_are_the_bluerov2s(default_spec):
    assert [p.channel for p in default_spec.pwm] == list(range(1, 9))
    assert {(p.pwm_min, p.pwm_neutral, p.pwm_max, p.pwm_deadband, p.reversed)
            for p in default_spec.pwm} == {(1100.0, 1500.0, 1900.0, 30.0, False)}
    assert default_spec.fly.stale_periods == 5 and default_spec.fly.gcs_system_id == 255
    assert default_spec.fly.mode == "MANUAL"


def test_given_keys_are_read(data):
    data["thrusters"][2].update(pwm_min=1000, pwm_neutral=1490, pwm_max=2000, pwm_deadband=20,
                                reversed=True, channel=11)
    data["fly"] = {"stale_periods": 8, "esc_arming_hold": 2.5, "gcs_system_id": 250}
    spec = parse_spec(data)
    p = spec.pwm[2]
    assert (p.pwm_min, p.pwm_neutral, p.pwm_max, p.pwm_deadband, p.reversed, p.channel) == \
        (1000.0, 1490.0, 2000.0, 20.0, True, 11)
    assert (spec.fly.stale_periods, spec.fly.esc_arming_hold, spec.fly.gcs_system_id) == (8, 2.5, 250)


def _set(i, **kw):
    def mutate(d):
        d["thrusters"][i].update(kw)
    return mutate


def _fly(**kw):
    def mutate(d):
        d["fly"] = kw
    return mutate


BAD = [
    pytest.param(_set(0, pwm_min=1900, pwm_max=1100), "thrusters[0].pwm_max",
                 "the PWM range must increase, pwm_min < pwm_max", id="range-not-increasing"),
    pytest.param(_set(1, pwm_neutral=1950), "thrusters[1].pwm_neutral",
                 "must lie inside the PWM range", id="neutral-outside"),
    pytest.param(_set(3, channel=1), "thrusters[3].channel",
                 "two thrusters on one channel: channel 1 is also thrusters[0]'s",
                 id="two-on-one-channel"),
    pytest.param(_set(0, channel=19), "thrusters[0].channel", "must be in 1..18",
                 id="channel-beyond-18"),
    pytest.param(_set(0, channel=0), "thrusters[0].channel", "must be in 1..18", id="channel-0"),
    pytest.param(_set(0, channel=2.0), "thrusters[0].channel", "must be an integer",
                 id="channel-float"),
    pytest.param(_set(2, pwm_deadband=450), "thrusters[2].pwm_deadband",
                 "below the smaller side of the range", id="deadband-too-wide"),
    pytest.param(_set(2, pwm_min=100), "thrusters[2].pwm_min", "must be a pulse width in",
                 id="pwm-not-a-pulse"),
    pytest.param(_set(4, reversed="yes"), "thrusters[4].reversed", "must be true or false",
                 id="reversed-not-bool"),
    pytest.param(_fly(stale_periods=0), "fly.stale_periods", "must be in 1..1000",
                 id="fly-stale"),
    pytest.param(_fly(mode="MANUEL"), "fly.mode", "did you mean 'MANUAL'", id="fly-mode"),
    pytest.param(_fly(gcs_system_id=256), "fly.gcs_system_id", "must be in 1..255",
                 id="fly-sysid"),
    pytest.param(_fly(esc_arming_hold=-1.0), "fly.esc_arming_hold", "must be in [0, 60] s",
                 id="fly-hold"),
    pytest.param(_fly(rate=50), "fly.rate", "unknown key; valid: stale_periods",
                 id="fly-unknown-key"),
]


@pytest.mark.parametrize("mutate, field, fragment", BAD)
def test_one_problem_per_mistake(data, mutate, field, fragment):
    mutate(data)
    problems = problems_of(data)
    assert len(problems) == 1, problems
    assert problems[0].startswith(field + ": "), problems[0]
    assert fragment in problems[0], problems[0]


# --- the maker's thrust tables: [thrust_models.X] pwm_table (docs/thrust-tables.md) ----------

@pytest.fixture()
def table_folder(tmp_path):
    """A folder with the synthetic 12 V and 16 V sheets (tests/thrust_table_data.py)."""
    from thrust_table_data import write_sheet
    write_sheet(tmp_path / "t200_12V.csv", 12.0)
    write_sheet(tmp_path / "t200_16V.csv", 16.0)
    return tmp_path


def _with_table(data, files):
    data["thrust_models"]["T200"]["pwm_table"] = files
    return data


def test_a_pwm_table_is_read_relative_to_the_spec(data, table_folder):
    spec = parse_spec(_with_table(data, ["t200_12V.csv", "t200_16V.csv"]),
                      table_folder / "v.toml")
    (table,) = spec.pwm_tables
    assert table.model == "T200" and table.files == ("t200_12V.csv", "t200_16V.csv")
    assert table.paths == (table_folder / "t200_12V.csv", table_folder / "t200_16V.csv")
    before = spec.spec_hash()
    assert parse_spec(data, table_folder / "v.toml").spec_hash() == before
    from thrust_table_data import raw_kgf, write_sheet
    force = raw_kgf(16.0)
    force[-1] += 0.01                  # one cell of the 16 V sheet: the folder must be stale
    write_sheet(table_folder / "t200_16V.csv", 16.0, force=force)
    assert parse_spec(data, table_folder / "v.toml").spec_hash() != before


def test_a_shipped_spec_hashes_as_before(default_spec):
    """No pwm_table: the hash is the data's alone (the golden folders stay up to date)."""
    import hashlib
    import json
    text = json.dumps(default_spec.data, sort_keys=True, separators=(",", ":"))
    assert default_spec.pwm_tables == ()
    assert default_spec.spec_hash() == hashlib.sha256(text.encode()).hexdigest()


TABLE_BAD = [
    pytest.param(["t200_12V.csv", "t200_15V.csv"], "thrust_models.T200.pwm_table[1]",
                 "no such file: 't200_15V.csv' (relative to the spec's folder", id="missing-file"),
    pytest.param(["../t200_12V.csv"], "thrust_models.T200.pwm_table[0]",
                 "must be a relative path inside the spec's folder", id="outside-the-folder"),
    pytest.param(["t200_12V.txt"], "thrust_models.T200.pwm_table[0]", "must name a .csv file",
                 id="not-csv"),
    pytest.param("t200_12V.csv", "thrust_models.T200.pwm_table",
                 "must be a non-empty list of CSV file names", id="not-a-list"),
    pytest.param([], "thrust_models.T200.pwm_table", "must be a non-empty list", id="empty"),
    pytest.param(["bad.csv"], "thrust_models.T200.pwm_table",
                 "bad.csv, line 3, column 'Force (Kg f)': must be a finite number (got 'n/a')",
                 id="bad-format"),
    pytest.param(["t200_12V.csv", "t200_12V_again.csv"], "thrust_models.T200.pwm_table",
                 "a second 12 V sheet", id="two-sheets-one-voltage"),
]


@pytest.mark.parametrize("files, field, fragment", TABLE_BAD)
def test_a_bad_pwm_table_is_one_problem(data, table_folder, files, field, fragment):
    (table_folder / "bad.csv").write_text(
        "PWM (µs),Voltage (V),Force (Kg f)\n1100,12,-2.9\nn1500,12,n/a\n1900,12,3.7\n"
        .replace("n1500", "1500"), encoding="utf-8")
    (table_folder / "t200_12V_again.csv").write_text(
        (table_folder / "t200_12V.csv").read_text(encoding="utf-8"), encoding="utf-8")
    with pytest.raises(SpecError) as info:
        parse_spec(_with_table(data, files), table_folder / "v.toml")
    problems = info.value.problems
    assert len(problems) == 1, problems
    assert problems[0].startswith(field + ": ") and fragment in problems[0], problems[0]


def test_a_table_thruster_keeps_the_tables_neutral(data, table_folder):
    data["thrusters"][2]["pwm_neutral"] = 1490
    with pytest.raises(SpecError) as info:
        parse_spec(_with_table(data, ["t200_12V.csv", "t200_16V.csv"]), table_folder / "v.toml")
    assert info.value.problems == ["thrusters[2].pwm_neutral: must be 1500 us, the neutral of the "
                                   "maker's tables of model 'T200' (its pwm_table; got 1490)"]
