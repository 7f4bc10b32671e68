"""The checked rewrites of CasADi's C (codegen/export/casadi_backend.py): on CasADi 3.8.2's
output each one applies exactly as often as the Functions say and leaves nothing behind; C spelt
otherwise (what a CasADi upgrade could bring) fails the generator with a CodegenError that names
the rewrite, and nothing is written."""

from __future__ import annotations

import re
from pathlib import Path

import casadi as ca
import pytest

from codegen import spec as specmod
from codegen.cli.main import main
from codegen.errors import CodegenError, UvacError
from codegen.export import casadi_backend as cb
from codegen.export.generate import control_model, exported_functions

ROOT = Path(__file__).resolve().parents[1]


def _small() -> ca.Function:
    """Every construct a rewrite applies to, once or twice: 5 input elements, and/or/not,
    if_else (two OP_IF_ELSE_ZERO, a second OP_NOT), fabs (a helper), sin and constants."""
    x, y = ca.SX.sym("x", 3), ca.SX.sym("y", 2)
    a = ca.if_else(ca.logic_and(x[0] > 0, ca.logic_not(y[0])), ca.sin(x[1]) * 0.5, ca.fabs(x[2]))
    return ca.Function("small", [x, y], [a, ca.logic_or(x[0], y[1])], ["x", "y"], ["a", "b"])


@pytest.fixture(scope="module")
def small():
    return [_small()]


@pytest.fixture(scope="module")
def default_functions():
    """The exported Functions of the default vehicle (model and controller)."""
    spec = specmod.load_spec(specmod.DEFAULT_VEHICLE)
    return [f.exported for f in exported_functions(spec, control_model(spec))]


def test_expected_applications_of_a_small_function(small):
    counts = {k: n for k, (n, _) in cb.expected_applications(small).items()}
    assert counts == {"silence_unused_parameters": 6 + 1 + 1,   # + casadi_version, casadi_fabs
                      "explicit_truth_values": 1 + 1 + 2 + 2,   # and, or, not, if_else_zero
                      "inputs_always_given": 5}


@pytest.mark.parametrize("which", ["small", "default_functions"], ids=["small", "default-vehicle"])
@pytest.mark.parametrize("precision", cb.PRECISIONS)
def test_counts_match_casadi_output_and_nothing_remains(which, precision, request):
    """The counts from the instructions equal what the raw text shows, and the rewritten text has
    no NULL test, real truth value or (float) double maths and literal left."""
    functions = request.getfixturevalue(which)
    raw = cb.casadi_c(functions, "unit", precision)[0]
    expected = {k: n for k, (n, _) in cb.expected_applications(functions).items()}
    assert len(re.findall(r"arg\[(\d+)\]\? arg\[\1\]\[\d+\] : 0", raw)) == expected["inputs_always_given"]
    assert len(re.findall(r"=\((?:!\w+|\w+(?:&&|\|\||\?)\w+)", raw)) == expected["explicit_truth_values"]
    c_text = cb.rewrite(raw, functions, precision)
    assert len(re.findall(r"^  (?:\(void\)\w+; ?)+$", c_text, re.M)) == expected["silence_unused_parameters"]
    assert not re.search(r"arg\[\d+\]\s*\?|&&\w|\w&&|\(!\w", c_text)
    if precision == "float":
        code = "\n".join(line for line in c_text.splitlines()
                         if not line.lstrip().startswith(("#", "/*", "*", "//")))
        assert not re.search(r"\b(?:sin|cos|sqrt|fabs)\(", code)
        assert re.search(r"\bsinf\(", code)
        assert not re.search(r"(?<![\w.])\d+\.\d*(?:e[+-]\d+)?(?![\w.])", code)


def _brace_on_next_line(raw: str) -> str:
    """The entry point's `{` on a line of its own: the definition silence_unused_parameters misses."""
    return re.sub(r"(int small\([^)]*\))\{\n", r"\1\n{\n", raw)


PLANTED = [  # (what, edit of CasADi's text, precision, rewrite named, message regex)
    ("space-in-null-test", lambda t: t.replace("arg[0]? arg[0][1]", "arg[0] ? arg[0][1]"), "double",
     "inputs_always_given",
     r"made 4 applications, expected 5 .*left unrewritten: `a3=arg\[0\] \? arg\[0\]\[1\] : 0;` "
     r"\(line \d+ after the rewrite\)"),
    ("null-test-gone", lambda t: t.replace("arg[1]? arg[1][1] : 0", "arg[1][1]"), "double",
     "inputs_always_given", r"made 4 applications, expected 5 \(one per OP_INPUT instruction\)"),
    ("spaces-around-and", lambda t: t.replace("(a0&&a2)", "(a0 && a2)"), "double",
     "explicit_truth_values", r"made 5 applications, expected 6 .*left unrewritten: `a0=\(a0 && a2\);`"),
    ("brace-on-next-line", _brace_on_next_line, "double",
     "silence_unused_parameters", r"made 7 applications, expected 8"),
    ("space-before-call", lambda t: t.replace("sin(a3)", "sin (a3)"), "float",
     "floatify", r"made 3 applications, expected 4 .*left unrewritten: `a3=sin \(a3\);`"),
    ("hex-literal", lambda t: t.replace("5.0000000000000000e-01", "0x1p-1"), "float",
     "floatify", r"made 3 applications, expected 4 .*left unrewritten: `a2=0x1p-1;`"),
]


@pytest.mark.parametrize("what, edit, precision, rewrite, message", PLANTED, ids=[p[0] for p in PLANTED])
def test_planted_mismatch_fails_the_generator(small, what, edit, precision, rewrite, message):
    raw = cb.casadi_c(small, "small", precision)[0]
    edited = edit(raw)
    assert edited != raw, f"{what}: the edit did not apply; CasADi's text changed"
    with pytest.raises(CodegenError, match=f"rewrite {rewrite}: {message}") as err:
        cb.rewrite(edited, small, precision)
    assert f"CasADi {ca.__version__} is in use, uvac supports {cb.SUPPORTED_CASADI}" in str(err.value)
    assert f"pin casadi=={cb.SUPPORTED_CASADI} or update codegen/export/casadi_backend.py" in str(err.value)


def test_a_rewrite_that_stops_matching_fails_the_generator(small, monkeypatch):
    """floatify's literal pattern no longer matching (as if CasADi spelt literals otherwise)."""
    monkeypatch.setattr(cb, "_DOUBLE_LITERAL", re.compile(r"(?!)"))
    with pytest.raises(CodegenError, match=r"rewrite floatify: made \d+ applications, expected \d+ "
                                           r"\(code lines with double maths or literals\); left "
                                           r"unrewritten: `a0=0\.;` \(line \d+ after the rewrite\)"):
        cb.generate_c(small, "small", "float")


def test_generate_fails_before_writing_anything(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(cb, "_OPTIONAL_READ", re.compile(r"arg\[(\d+)\]\?  arg\[\1\]\[(\d+)\] : 0"))
    out = tmp_path / "out"
    assert main(["generate", specmod.DEFAULT_VEHICLE, "-o", str(out), "--precision", "double"]) == 1
    assert "rewrite inputs_always_given: made 0 applications" in capsys.readouterr().err
    assert not out.exists()


def test_codegen_error_is_a_failed_build_not_bad_input():
    assert issubclass(CodegenError, UvacError) and issubclass(CodegenError, RuntimeError)
    assert CodegenError.exit_code == 1


def test_pyproject_pins_the_supported_casadi():
    assert f'"casadi=={cb.SUPPORTED_CASADI}"' in (ROOT / "pyproject.toml").read_text()
