"""The `uvac` command line: exit codes, bad input, and `eval` against the oracle."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from codegen import oracle
from codegen import spec as specmod
from codegen.cli.main import main

ROOT = Path(__file__).resolve().parents[1]
DEFAULT = specmod.DEFAULT_VEHICLE


def _default_toml() -> str:
    return specmod.resolve(DEFAULT).read_text()


@pytest.mark.parametrize("command", ["check", "generate", "build", "verify", "eval", "simulate", "mission", "report", "campaign", "golden", "margins", "longrun", "diff", "compare"])
def test_every_command_has_help(command, capsys):
    with pytest.raises(SystemExit) as exc:
        main([command, "--help"])
    assert exc.value.code == 0
    assert "usage: uvac " + command in capsys.readouterr().out


def test_check_prints_summary(capsys):
    assert main(["check", DEFAULT]) == 0
    out = capsys.readouterr().out
    assert DEFAULT in out and "spec OK" in out and "theta      47 parameters" in out


BAD_EDITS = [
    pytest.param("mass = 13.5", "mass = -1.0", "rigid_body.mass", id="negative-mass"),
    pytest.param("mass = 13.5", "mas = 13.5", "mas", id="misspelt-key"),
    pytest.param("volume = 0.0134", "volume = nan", "restoring.volume", id="nan"),
    pytest.param("[rigid_body]", "[rigid_body]\nsurplus = 1", "surplus", id="unknown-key"),
    pytest.param('name = "bluerov2_heavy"', 'name = "Blue ROV"', "vehicle.name", id="bad-name"),
]


@pytest.mark.parametrize("old,new,field", BAD_EDITS)
@pytest.mark.parametrize("command", ["check", "generate"])
def test_bad_spec_exits_2_and_writes_nothing(tmp_path, old, new, field, command, capsys):
    text = _default_toml()
    assert old in text, f"fixture out of date: {old!r} not in the default spec"
    bad = tmp_path / "bad.toml"
    bad.write_text(text.replace(old, new, 1))
    out_dir = tmp_path / "out"
    args = [command, str(bad)] + (["-o", str(out_dir)] if command == "generate" else [])
    assert main(args) == 2
    err = capsys.readouterr().err
    assert field in err
    assert not out_dir.exists()


def test_console_script_exit_status(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text(_default_toml().replace("mass = 13.5", "mass = 0.0", 1))
    uvac = Path(sys.executable).parent / "uvac"
    proc = subprocess.run([str(uvac), "check", str(bad)], capture_output=True, text=True)
    assert proc.returncode == 2
    assert "rigid_body.mass" in proc.stderr
    proc = subprocess.run([str(uvac), "check", "no_such_vehicle"], capture_output=True, text=True)
    assert proc.returncode == 2 and "no_such_vehicle" in proc.stderr


@pytest.mark.parametrize("function", list(oracle.FUNCTIONS))
def test_eval_matches_oracle(function, default_dir, capsys):
    rng = np.random.default_rng(7)
    values = {"eta": [1.0, -2.0, 3.0, 0.2, -0.3, 2.5], "nu": rng.normal(0, 1, 6).tolist(),
              "nu_dot": rng.normal(0, 1, 6).tolist(), "tau": rng.normal(0, 10, 6).tolist(),
              "nu_c": [0.3, -0.2, 0.1, 0, 0, 0]}
    ins, outs = oracle.FUNCTIONS[function]
    given = {k: v for k, v in values.items() if k in ins}
    assert main(["eval", DEFAULT, function, "--gen", str(default_dir), "--input", json.dumps(given)]) == 0
    got = json.loads(capsys.readouterr().out)
    manifest = json.loads((default_dir / "manifest.json").read_text())
    names = [p["name"] for p in manifest["theta"]]
    nominal = np.array([p["nominal"] for p in manifest["theta"]])
    want = oracle.evaluate(function, dict(given, theta=nominal), names)
    assert set(got) == set(outs)
    for name in outs:
        np.testing.assert_allclose(np.array(got[name]), want[name], rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("payload,message", [
    ("{not json", "not valid JSON"),
    ('{"eta": [1, 2]}', "must have 6 elements"),
    ('{"eta": [0,0,0,0,0,0], "bogus": 1}', "unknown input"),
    ('{"eta": ["a",0,0,0,0,0]}', "must be a number"),
    ("[1, 2]", "must be a JSON object"),
], ids=["syntax", "shape", "unknown", "non-number", "not-object"])
def test_eval_bad_input(payload, message, default_dir, capsys):
    assert main(["eval", DEFAULT, "restoring", "--gen", str(default_dir), "--input", payload]) == 2
    assert message in capsys.readouterr().err


def test_eval_unknown_function(default_dir, capsys):
    assert main(["eval", DEFAULT, "warp_drive", "--gen", str(default_dir), "--input", "{}"]) == 2
    assert "forward_dynamics" in capsys.readouterr().err


def test_eval_theta_changes_result(default_dir, capsys):
    manifest = json.loads((default_dir / "manifest.json").read_text())
    theta = [p["nominal"] for p in manifest["theta"]]
    k = [p["name"] for p in manifest["theta"]].index("W_minus_B")
    theta[k] = 10.0
    assert main(["eval", DEFAULT, "restoring", "--gen", str(default_dir), "--input",
                 json.dumps({"eta": [0] * 6, "theta": theta})]) == 0
    assert json.loads(capsys.readouterr().out)["g"][2] == pytest.approx(-10.0)


def test_eval_controller_matches_oracle(default_dir, capsys):
    from codegen import oracle as oc

    given = {"eta": [1.0, -2.0, 3.0, 0.1, -0.2, 2.5], "nu": [0.3, -0.1, 0.2, 0.05, -0.02, 0.1],
             "x_r": [1.2, -1.8, 2.9, 0.0, 0.0, 2.9], "xr_dot": [0.1, 0.0, -0.1, 0, 0, 0.05],
             "xr_ddot": [0.01, 0.02, 0.0, 0, 0, -0.01]}
    assert main(["eval", DEFAULT, "control_law", "--gen", str(default_dir), "--input", json.dumps(given)]) == 0
    got = json.loads(capsys.readouterr().out)
    control = json.loads((default_dir / "manifest.json").read_text())["control"]
    names = [p["name"] for p in control["theta_b"]]
    theta_b = np.array([p["nominal"] for p in control["theta_b"]])
    want = oc.control_law(*(np.array(given[k]) for k in ("eta", "nu", "x_r", "xr_dot", "xr_ddot")),
                          theta_b, names, control["t11"], np.array(control["T12"]), np.array(control["r"]))
    for name in ("tau", "sigma", "s_q"):
        np.testing.assert_allclose(got[name], want[name], rtol=1e-12, atol=1e-12)


def test_bounds_must_contain_the_nominal_value(tmp_path, capsys):
    text = _default_toml().replace("bounds_percent = 50.0",
                                   "bounds_percent = 50.0\nbounds = { M_11 = [25.0, 40.0] }", 1)
    bad = tmp_path / "bad.toml"
    bad.write_text(text)
    out_dir = tmp_path / "out"
    assert main(["generate", str(bad), "-o", str(out_dir)]) == 2
    err = capsys.readouterr().err
    assert "control.bounds.M_11" in err and "nominal value 19.86" in err
    assert not out_dir.exists()
    assert main(["check", str(bad)]) == 2


def test_verify_overlap_never_leaves_stale_vectors(tmp_path):
    """uvac verify writes the code first (the compilers start on it) and the reference vectors
    after: a run stopped in between must leave a folder that the next run regenerates, not one
    whose old vectors pass for current."""
    from codegen.verify.generation import VECTORS_FILE, ensure_generated, render_folder

    text = _default_toml()
    old_spec, new_spec = tmp_path / "old.toml", tmp_path / "new.toml"
    old_spec.write_text(text)
    new_spec.write_text(text.replace("mass = 13.5", "mass = 13.6", 1))
    gen = tmp_path / "gen"
    ensure_generated(specmod.load_spec(old_spec), gen, ("double",), log=lambda msg: None)
    old_vectors = (gen / VECTORS_FILE).read_text()

    def interrupted():
        raise KeyboardInterrupt

    new = specmod.load_spec(new_spec)
    with pytest.raises(KeyboardInterrupt):
        ensure_generated(new, gen, ("double",), log=lambda msg: None, on_code=interrupted)
    assert not (gen / VECTORS_FILE).exists(), "the old spec's vectors survived the new code"
    ensure_generated(new, gen, ("double",), log=lambda msg: None)
    vectors = (gen / VECTORS_FILE).read_text()
    assert vectors == render_folder(new, ("double",))[VECTORS_FILE] != old_vectors


def test_verify_vectors_computed_meanwhile_report_their_failure(tmp_path, monkeypatch):
    """The reference vectors are computed in a forked child while the compilers run: when it
    fails, waiting for it raises, and the folder is left without vectors (so it is regenerated)."""
    from codegen.errors import UvacError
    from codegen.verify import generation

    def broken(files):
        raise RuntimeError("planted: the oracle failed")

    monkeypatch.setattr(generation, "vectors_of_files", broken)
    gen = tmp_path / "gen"
    wait = generation.ensure_generated(specmod.load_spec(specmod.DEFAULT_VEHICLE), gen, ("double",),
                                       log=lambda msg: None, on_code=lambda: None)
    assert (gen / "manifest.json").is_file()   # the code was written for the compilers
    with pytest.raises(UvacError, match="reference vectors"):
        wait()
    assert not (gen / generation.VECTORS_FILE).exists()


@pytest.mark.parametrize("command", [["verify", "--gen"], ["build", "--gen"], ["generate", DEFAULT, "-o"]])
def test_another_vehicles_folder_is_never_written_over(tmp_path, command, capsys):
    """--gen / -o on a folder generated for another vehicle (here with the default vehicle, as a
    user who forgets the VEHICLE argument would) is refused, and the folder is left as it was."""
    folder = tmp_path / "minirov"
    folder.mkdir()
    manifest = json.dumps({"vehicle": "minirov", "spec_hash": "0", "tool_version": "0",
                           "precisions": ["double"]})
    (folder / "manifest.json").write_text(manifest)
    assert main(command + [str(folder)]) == 2
    err = capsys.readouterr().err
    assert "'minirov'" in err and f"'{DEFAULT}'" in err and "Nothing was written" in err
    assert [p.name for p in folder.iterdir()] == ["manifest.json"]
    assert (folder / "manifest.json").read_text() == manifest


def test_a_custom_specs_folder_says_how_to_regenerate_it(tmp_path, capsys):
    """The banners of a folder generated from a spec file outside the shipped ones name the
    folder's own spec.toml (the vehicle's name alone finds only shipped specs), and doing what
    they say regenerates the folder unchanged."""
    spec = tmp_path / "myrov.toml"
    spec.write_text(_default_toml().replace('name = "bluerov2_heavy"', 'name = "myrov"', 1))
    folder = tmp_path / "gen"
    assert main(["generate", str(spec), "-o", str(folder)]) == 0
    banner = (folder / "double" / "myrov.c").read_text().splitlines()[1]
    assert "regenerate with `uvac generate <this folder>/spec.toml -o <this folder>`" in banner
    assert "uvac generate myrov`" not in (folder / "README.md").read_text()
    capsys.readouterr()
    assert main(["generate", str(folder / "spec.toml"), "-o", str(folder)]) == 0
    assert "(0 changed)" in capsys.readouterr().out
    # the shipped spec by name keeps its short form
    assert "`uvac generate bluerov2_heavy`" in (ROOT / "generated" / DEFAULT / "README.md").read_text()
