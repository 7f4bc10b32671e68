"""`uvac diff OLD NEW`: a regeneration is *equivalent*, a changed damping coefficient is *changed*
(naming the functions that use it and the size of the change), an added thruster is
*incompatible*; the exit status says which. `uvac golden` adds the verdict when bytes differ."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from codegen import spec as specmod
from codegen.cli.common import EXIT_CHANGED, EXIT_INCOMPATIBLE, EXIT_OK
from codegen.cli.main import main
from codegen.export.generate import render, write_files
from codegen.verify.diff import CHANGED, EQUIVALENT, INCOMPATIBLE, compare
from codegen.verify.generation import generate

DEFAULT = specmod.DEFAULT_VEHICLE
SAMPLES = 8
# the functions whose values depend on the linear surge damping X_u (theta DL_1 and theta_b
# DL_1): everything with D(nu) in it, and the adaptive law through its gain gamma
USES_X_U = {"damping", "inverse_dynamics", "forward_dynamics", "plant_dynamics", "control_law",
            "adaptation", "lyapunov", "control_step"}
THRUSTER_9 = """[[thrusters]]
name = "T9"
position = [0.0, 0.0, 0.1]
direction = [1.0, 0.0, 0.0]
model = "T200"
thrust_min = -30.4
thrust_max = 30.4

"""


def _generate(text: str, tmp_path: Path, label: str) -> Path:
    spec_file = tmp_path / f"{label}.toml"
    spec_file.write_text(text)
    spec = specmod.load_spec(spec_file)
    folder = tmp_path / label / spec.name
    write_files(render(spec), folder)
    return folder


@pytest.fixture(scope="module")
def default_text() -> str:
    return specmod.resolve(DEFAULT).read_text()


def test_regeneration_is_equivalent(generated_dirs, default_text, tmp_path):
    """The same spec regenerated, with an edited comment (another spec.toml, the same numbers):
    equivalent, every difference zero, no manifest change."""
    text = default_text.replace("[damping]", "[damping]   # comment edited", 1)
    assert text != default_text
    new = _generate(text, tmp_path, "new")
    report = compare(generated_dirs[DEFAULT], new, samples=SAMPLES, precisions=("double",))
    print(report.table())
    assert report.verdict == EQUIVALENT, report.summary()
    assert len({o.function for o in report.outputs}) >= 14 + 3   # the model, the law, allocation
    assert all(o.max_abs == 0.0 for o in report.outputs)
    assert not report.changes and not report.incompatible
    assert (new / "spec.toml").read_text() != (generated_dirs[DEFAULT] / "spec.toml").read_text()


def test_changed_damping_coefficient_is_changed(generated_dirs, default_text, tmp_path):
    """X_u (linear surge damping) 13.7 -> 15.07 N s/m (+10 %): changed, naming the functions
    that use it and how much; the regressor (independent of theta) stays the same."""
    old_line = "linear = [13.7, 0.0, 33.0, 0.0, 0.8, 0.0]"
    assert old_line in default_text, "fixture out of date"
    new = _generate(default_text.replace(old_line, "linear = [15.07, 0.0, 33.0, 0.0, 0.8, 0.0]"),
                    tmp_path, "new")
    report = compare(generated_dirs[DEFAULT], new, samples=SAMPLES, precisions=("double",))
    print(report.table())
    assert report.verdict == CHANGED
    assert set(report.changed_functions) == USES_X_U
    damping = next(o for o in report.outputs if o.function == "damping" and o.output == "D")
    assert 1e-3 < damping.max_rel < 0.1 and damping.max_abs == pytest.approx(1.37, rel=1e-9)
    assert "theta[DL_1].nominal: 13.7 -> 15.07 (+10.000%)" in report.changes
    summary = report.summary()
    assert summary.startswith("changed: damping (max relative ")
    assert all(fn in summary for fn in USES_X_U) and "regressor" not in summary


def test_added_thruster_is_incompatible_and_exit_codes(default_text, tmp_path, capsys):
    """A ninth thruster: incompatible (the loop's structs and the allocation arrays change
    size), exit 4; the CLI also gives 0 for a regeneration and 3 for a changed number."""
    assert "[allocation]" in default_text
    t9 = tmp_path / "t9.toml"
    t9.write_text(default_text.replace("[allocation]", THRUSTER_9 + "[allocation]", 1))
    old = _generate(default_text, tmp_path, "old")
    args = ["--samples", "2", "--precision", "double"]
    assert main(["diff", str(old), str(t9), *args]) == EXIT_INCOMPATIBLE
    out = capsys.readouterr().out
    assert re.search(r"^verdict: incompatible: thrusters: 8 -> 9 entries; added T9", out, re.M), out
    report = compare(old, _generate(t9.read_text(), tmp_path, "new"), samples=2)
    assert report.verdict == INCOMPATIBLE
    assert main(["diff", str(old), DEFAULT, *args]) == EXIT_OK
    assert "verdict: equivalent" in capsys.readouterr().out
    assert main(["diff", str(old), DEFAULT, "--samples", "1"]) == 2      # bad input
    bigger_mass = default_text.replace("mass = 13.5", "mass = 13.6", 1)
    assert bigger_mass != default_text
    assert main(["diff", str(old), str(_spec(tmp_path, bigger_mass)), *args]) == EXIT_CHANGED


def _spec(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "edited.toml"
    path.write_text(text)
    return path


def test_golden_prints_the_verdict_when_bytes_differ(tmp_path, capsys):
    """A committed folder whose nominal X_u was edited by hand in the C source: golden says
    STALE (the byte check) and adds uvac diff's verdict, changed, naming damping."""
    spec = specmod.load_spec(DEFAULT)
    folder = tmp_path / "generated" / spec.name
    generate(spec, folder)
    source = folder / "double" / f"{spec.name}.c"
    text = source.read_text()
    assert "  13.7, /* DL_1 */" in text, "fixture out of date: nominal X_u not found"
    source.write_text(text.replace("  13.7, /* DL_1 */", "  15.07, /* DL_1 */", 1))
    assert main(["golden", DEFAULT, "--root", str(tmp_path / "generated")]) == 1
    out = capsys.readouterr().out
    assert f"{folder}: STALE" in out
    assert re.search(rf"^{re.escape(str(folder))}: uvac diff verdict: changed: damping", out, re.M), out
