"""`uvac diff OLD NEW`: a regeneration is *equivalent*, a changed damping coefficient is *changed*
(naming the functions that use it and the size of the change), an added thruster is
*incompatible*; the exit status says which. `uvac golden` adds the verdict when bytes differ."""

from __future__ import annotations

import re
import shutil
from pathlib import Path

import pytest

from codegen import spec as specmod
from codegen.cli.common import EXIT_CHANGED, EXIT_INCOMPATIBLE, EXIT_OK
from codegen.cli.main import main
from codegen.export.generate import render, write_files
from codegen.verify.diff import CHANGED, EQUIVALENT, compare
from codegen.verify.generation import generate

DEFAULT = specmod.DEFAULT_VEHICLE
SAMPLES = 8
# the functions whose values depend on the linear surge damping X_u (theta DL_1 and theta_b
# DL_1): everything with D(nu) in it, and the adaptive law through its gain gamma
USES_X_U = {"damping", "inverse_dynamics", "forward_dynamics", "plant_dynamics", "plant_rk4",
            "control_law", "adaptation", "lyapunov", "control_step", "diagnostics"}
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


def test_changed_damping_coefficient_is_changed(generated_dirs, default_text, tmp_path, capsys):
    """X_u (linear surge damping) 13.7 -> 15.07 N s/m (+10 %): changed, naming the functions
    that use it and how much; the regressor (independent of theta) stays the same; exit 3."""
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
    args = [str(generated_dirs[DEFAULT]), str(new), "--samples", "2", "--precision", "double"]
    assert main(["diff", *args]) == EXIT_CHANGED
    assert "verdict: changed: damping" in capsys.readouterr().out


def test_added_thruster_is_incompatible_and_exit_codes(generated_dirs, default_text, tmp_path, capsys):
    """A ninth thruster (NEW given as a spec, generated on the fly): incompatible, because the
    loop's structs and the allocation's arrays change size; exit 4. A folder against itself:
    equivalent, exit 0; bad arguments: exit 2."""
    assert "[allocation]" in default_text
    t9 = tmp_path / "t9.toml"
    t9.write_text(default_text.replace("[allocation]", THRUSTER_9 + "[allocation]", 1))
    old = str(generated_dirs[DEFAULT])
    args = ["--samples", "2", "--precision", "double"]
    assert main(["diff", old, str(t9), *args]) == EXIT_INCOMPATIBLE
    out = capsys.readouterr().out
    assert re.search(r"^verdict: incompatible: thrusters: 8 -> 9 entries; added T9$", out, re.M), out
    assert main(["diff", old, old, *args]) == EXIT_OK
    assert "verdict: equivalent" in capsys.readouterr().out
    assert main(["diff", old, old, "--samples", "1"]) == 2
    assert main(["diff", old, str(tmp_path), *args]) == 2      # a folder that is not generated
    assert "without a generated manifest.json" in capsys.readouterr().err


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


def test_diff_leaves_the_folders_it_compares_as_they_were(generated_dirs, default_text, tmp_path):
    """A CI checkout compared with `uvac diff OLD NEW` stays clean: the libraries are built in
    copies, no build/ appears in OLD or NEW."""
    old = tmp_path / "old"
    new = _generate(default_text, tmp_path, "new")
    shutil.copytree(generated_dirs[DEFAULT], old, ignore=shutil.ignore_patterns("build"))
    before = sorted(p.relative_to(tmp_path) for p in tmp_path.rglob("*"))
    assert main(["diff", str(old), str(new), "--samples", "2", "--precision", "double"]) == EXIT_OK
    assert sorted(p.relative_to(tmp_path) for p in tmp_path.rglob("*")) == before
