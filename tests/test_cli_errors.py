"""Bad arguments, every subcommand: exit status 2, one line on stderr naming the option and the
rule, no traceback, nothing written. Each case runs in an empty working folder that holds only
the fixtures below, checked before and after."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from codegen import spec as specmod
from codegen.cli.build_cmds import CONTROL_FUNCTIONS, MODEL_FUNCTIONS
from codegen.cli.main import main, parser
from codegen.spec import dump_toml

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

V = "bluerov2_heavy"

# (arguments, a fragment the one-line message must contain); the fixtures of the working folder:
# afile (a file), adir/ (a folder), dup.toml (a key given twice), nocontrol.toml (a spec without
# [control]), notable.toml (a pwm_table naming a file that is not there)
CASES = [
    (["bogus-command"], "invalid choice"),
    ([], "required"),
    (["check"], "required"),
    (["check", "no-such.toml"], "no such file"),
    (["check", "adir"], "is a folder"),
    (["check", "dup.toml"], "'mass' is given twice"),
    (["check", "bluerov2_heavvy"], "bluerov2_heavy"),
    (["check", V, "--bogus"], "unrecognized arguments"),
    (["generate", V, "-o", "afile"], "afile is a file"),
    (["generate", V, "-o", "afile/sub"], "afile is a file"),
    (["generate", V, "--precision", "quad"], "invalid choice"),
    (["build", V, "--gen", "afile"], "--gen: afile is a file"),
    (["eval", V, "restoring"], "--input"),
    (["eval", V, "restoring", "--input", "{not json"], "not valid JSON"),
    (["eval", V, "restoring", "--input", "[1, 2]"], "JSON object"),
    (["eval", V, "restoring", "--input", '{"eta": [1, "x"]}'], "'eta'"),
    (["eval", V, "restoring", "--input", '{"eta": [NaN, 0, 0, 0, 0, 0]}'], "NaN or Inf"),
    (["eval", V, "bogus_function", "--input", "{}"], "'bogus_function'"),
    (["eval", "nocontrol.toml", "control_law", "--input", "{}"], "needs a [control] table"),
    (["check", "notable.toml"], "thrust_models.T200.pwm_table[0]: no such file: 't200_12V.csv'"),
    (["fly", "notable.toml"], "thrust_models.T200.pwm_table[0]: no such file: 't200_12V.csv'"),
    (["sim-vehicle", "notable.toml"], "thrust_models.T200.pwm_table[0]: no such file"),
    (["golden", "no-such-vehicle"], "not a shipped vehicle"),
    (["golden", V, "--update", "--root", "afile"], "afile is a file"),
    (["verify", V, "--samples", "0"], "--samples: must be >= 1"),
    (["verify", V, "--samples", "-5"], "--samples: must be >= 1"),
    (["verify", V, "--samples", "ten"], "invalid int value"),
    (["verify", V, "--all"], "--all: only with --eigen"),
    (["verify", V, "--out", "adir"], "--out: only with --eigen"),
    (["verify", V, "--eigen", "--samples", "3"], "--samples: has no effect with --eigen"),
    (["verify", V, "--eigen", "--all", "--gen", "adir"], "--gen"),
    (["verify", V, "--eigen", "--out", "afile"], "afile is a file"),
    (["report", V, "--out", "afile"], "afile is a file"),
    (["compare", V, "--campaign", "0"], "--campaign: must be >= 1"),
    (["compare", V, "--out", "afile"], "afile is a file"),
    (["compare", "nocontrol.toml"], "no [control] table"),
    (["diff", V], "required"),
    (["diff", "adir", V], "without a generated manifest.json"),
    (["diff", V, V, "--samples", "1"], "--samples: must be >= 2"),
    (["diff", V, V, "--precision", "quad"], "invalid choice"),
    (["report", "nocontrol.toml"], "no [control] table"),
    (["simulate", V, "--scenario", "loop-the-loop"], "--scenario"),
    (["simulate", V, "--duration", "0"], "--duration: must be > 0"),
    (["simulate", V, "--duration", "nan"], "--duration: must be > 0"),
    (["simulate", V, "--plant-step", "-1"], "--plant-step: must be > 0"),
    (["simulate", V, "--control-period", "-0.1"], "--control-period: must be >= 0"),
    (["simulate", V, "--control-period", "0", "--engine", "c"], "python only"),
    (["simulate", V, "--param-error", "-0.2"], "--param-error: must be >= 0"),
    (["simulate", V, "--initial-error", "1,2"], "--initial-error: expected 6"),
    (["simulate", V, "--current", "0,0,inf"], "--current: expected 3 finite"),
    (["simulate", V, "--delay", "99"], "--delay: must be 0..64"),
    (["simulate", V, "--noise=-1,0,0,0"], "--noise: std devs must be >= 0"),
    (["simulate", V, "--thrust-lag", "-0.1"], "--thrust-lag: must be >= 0"),
    (["simulate", V, "--csv", "adir"], "--csv: adir is a folder"),
    (["simulate", V, "--csv", "afile/run.csv"], "afile is a file"),
    (["simulate", V, "--plot", "run.jpg"], "--plot: run.jpg must end in .png"),
    (["simulate", V, "--engine", "fortran"], "invalid choice"),
    (["simulate", "nocontrol.toml"], "no [control] table"),
    (["mission", V, "--out", "afile"], "--out: afile is a file"),
    (["mission", V, "--out", "afile/sub"], "afile is a file"),
    (["mission", V, "--gen", "afile"], "--gen: afile is a file"),
    (["mission", V, "--delay", "-1"], "--delay"),
    (["mission", "nocontrol.toml"], "no [control] table"),
    (["campaign", V, "--runs", "0"], "--runs: must be >= 1"),
    (["campaign", V, "--param-spread", "1.5"], "--param-spread"),
    (["campaign", V, "--noise", "1,2"], "--noise: expected 4"),
    (["campaign", V, "--dask", "tcp://x:1", "--workers", "2"], "--workers"),
    (["campaign", V, "--workers", "0"], "--workers: must be >= 1"),
    (["campaign", V, "--out", "afile"], "afile is a file"),
    (["margins", V, "--out", "afile"], "afile is a file"),
    (["margins", "nocontrol.toml"], "no [control] table"),
    (["longrun", V, "--hours", "0"], "--hours: must be > 0"),
    (["longrun", V, "--out", "afile/x"], "afile is a file"),
    (["sim-vehicle", V, "--drop", "2"], "--drop: must be >= 0 and <= 1"),
    (["sim-vehicle", V, "--noise", "1,2"], "--noise: expected 4"),
    (["sim-vehicle", V, "--port", "70000"], "--port: must be a UDP port"),
    (["sim-vehicle", V, "--log", "afile/x.csv"], "afile is a file"),
    (["sim-vehicle", V, "--dropout", "5"], "--dropout: expected 2"),
    (["sim-vehicle", "adir"], "not a generated folder"),
    (["fly", V, "--scenario", "loop-the-loop"], "--scenario"),
    (["fly", V, "--duration", "0"], "--duration: must be > 0"),
    (["fly", V, "--csv", "afile/x.csv"], "afile is a file"),
    (["fly", V, "--tlog", "run.log"], "must end in .tlog"),
    (["fly", V, "--realtime", "120"], "--realtime: must be a priority"),
    (["fly", "adir"], "not a generated folder"),
    (["hil", V, "--corrupt", "0.9"], "--corrupt: a fraction of the ticks in [0, 0.5]"),
    (["hil", V, "--duration", "-1"], "--duration: must be > 0"),
    (["fly", V, "--waypoints", "afile"], "afile: a waypoint file needs a header"),
    (["identify", V, "nolog.csv", "-o", "new.toml"], "nolog.csv: no such log"),
    (["identify", V, "afile"], "-o: the new spec's file is required"),
    (["identify", V, "afile", "-o", "new.txt"], "must end in .toml"),
    (["identify", V, "afile", "-o", "new.toml", "--cutoff", "0"], "--cutoff: must be > 0"),
    (["identify", V, "afile", "-o", "new.toml"], "afile: no time column t"),
]

# the promises of docs/cli.md a user saw broken: an output that cannot be written is exit 2
# before any work and nothing is written (not one file of a command with two outputs); a typo in
# --gen does not create folders outside the working folder; a subcommand's argument error points
# to that command's help. /proc: a folder root may write into by its permissions, but not create
# files in (a check by os.access alone passes it)
PROMISES = [
    (["mission", V, "-o", "/proc/x"], "--out: cannot write into /proc"),
    (["report", V, "-o", "/proc/r"], "--out: cannot write into /proc"),
    (["simulate", V, "--csv", "adir/missing/x.csv"], "--csv: the folder adir/missing does not exist"),
    (["simulate", V, "--csv", "ok.csv", "--plot", "/proc/x.png"], "--plot: cannot write into /proc"),
    (["verify", V, "--gen", "/nonexistent-uvac/gen"], "outside the working folder"),
    (["simulate", V, "--bogus"], "unrecognized arguments: --bogus (see uvac simulate --help)"),
    (["verify", V, "--samples", "x"], "(see uvac verify --help)"),
    (["campaign", V, "-o", "/proc/c"], "--out: cannot write into /proc"),
    (["margins", V, "-o", "/proc/m"], "--out: cannot write into /proc"),
    (["longrun", V, "-o", "/proc/l"], "--out: cannot write into /proc"),
    (["compare", V, "-o", "/proc/c"], "--out: cannot write into /proc"),
    (["generate", V, "-o", "/proc/g"], "--out: cannot write into /proc"),
    (["verify", V, "--eigen", "-o", "/proc/e"], "--out: cannot write into /proc"),
]


@pytest.fixture
def workdir(tmp_path, monkeypatch):
    (tmp_path / "afile").write_text("not a folder\n")
    (tmp_path / "adir").mkdir()
    (tmp_path / "dup.toml").write_text('name = "dup"\nmass = 1.0\nmass = 2.0\n')
    data = tomllib.loads(specmod.resolve(V).read_text())
    data.pop("control")
    data["vehicle"]["name"] = "nocontrol"
    (tmp_path / "nocontrol.toml").write_text(dump_toml(data))
    data = tomllib.loads(specmod.resolve(V).read_text())
    data["vehicle"]["name"] = "notable"
    data["thrust_models"]["T200"]["pwm_table"] = ["t200_12V.csv"]
    (tmp_path / "notable.toml").write_text(dump_toml(data))
    monkeypatch.chdir(tmp_path)
    return tmp_path


def _tree(root):
    return sorted(str(p.relative_to(root)) for p in root.rglob("*"))


def test_the_table_covers_every_subcommand():
    commands = set(parser()._subparsers._group_actions[0].choices)
    covered = {args[0] for args, _ in CASES if args}
    assert commands <= covered, f"no bad-argument case for {sorted(commands - covered)}"
    assert len(CASES) >= 30


@pytest.mark.parametrize("args,fragment", CASES, ids=[" ".join(a) or "(none)" for a, _ in CASES])
def test_bad_arguments_exit_2_with_one_line(workdir, capsys, args, fragment):
    before = _tree(workdir)
    try:
        status = main(args)
    except SystemExit as exc:       # argparse
        status = exc.code
    out, err = capsys.readouterr()
    assert status == 2, f"exit status {status}; stderr {err!r}"
    lines = err.strip().splitlines()
    assert len(lines) == 1, f"expected one line on stderr, got {lines}"
    assert fragment in lines[0], lines[0]
    assert "Traceback" not in err + out
    assert _tree(workdir) == before, "a rejected command left files behind"


@pytest.mark.skipif(not Path("/proc/self").is_dir(), reason="needs Linux's /proc")
@pytest.mark.parametrize("args,fragment", PROMISES, ids=[" ".join(a) for a, _ in PROMISES])
def test_outputs_are_checked_before_any_work(workdir, capsys, args, fragment):
    test_bad_arguments_exit_2_with_one_line(workdir, capsys, args, fragment)
    assert not Path("/nonexistent-uvac").exists()


def test_the_installed_entry_point_gives_one_line(workdir):
    """The real process: exit 2 and one line, no traceback (not only main() in-process)."""
    run = subprocess.run([sys.executable, "-m", "codegen.cli", "verify", V, "--samples", "0"],
                         capture_output=True, text=True, cwd=workdir)
    assert run.returncode == 2
    assert run.stderr.strip().count("\n") == 0 and "Traceback" not in run.stderr
    assert "--samples" in run.stderr


def test_an_unwritable_file_is_one_line_exit_1(workdir, capsys, monkeypatch):
    """A file-system error deep inside a command becomes one line, not a traceback."""
    import codegen.cli.build_cmds as build_cmds

    def fail(*_):
        raise PermissionError(13, "Permission denied", "generated/x.c")

    monkeypatch.setattr(build_cmds, "specmod", type("S", (), {"load_spec": staticmethod(fail)}))
    assert main(["check", V]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert err == ["uvac check: Permission denied: generated/x.c"]


def test_eval_knows_the_functions_before_building(generated_dirs):
    """The static lists eval checks against are the functions the manifest exports."""
    man = json.loads((generated_dirs[V] / "manifest.json").read_text())
    assert sorted(f["name"] for f in man["functions"]) == sorted(MODEL_FUNCTIONS + CONTROL_FUNCTIONS)


def test_version(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["--version"])
    assert exc.value.code == 0
    out = capsys.readouterr().out
    assert out.startswith("uvac ") and "casadi" in out


def test_an_internal_error_is_exit_1_naming_the_command_and_where_to_report(monkeypatch, capsys,
                                                                             default_dir):
    """A ValueError from inside a run is uvac's bug, not bad input: exit 1, one line; --debug
    gives the traceback. The same run with a bad setting read where it is given is exit 2."""
    from codegen.sim import simulator

    def broken(self, *args, **kwargs):
        raise ValueError("operands could not be broadcast together")

    gen = ["--gen", str(default_dir)]
    assert main(["simulate", V, *gen, "--plant-step", "0.003"]) == 2      # InputError: 2
    assert "must be a multiple of the plant step" in capsys.readouterr().err
    monkeypatch.setattr(simulator.Simulator, "run", broken)
    assert main(["simulate", V, *gen]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("uvac simulate: internal error: ValueError")
    assert "report it" in err and "--debug" in err
    with pytest.raises(ValueError, match="broadcast"):
        main(["--debug", "simulate", V, *gen])
