"""Drive CasADi's CodeGenerator and make its output fit embedded use.

Three things CasADi does not do for us (see the project's CasADi notes):
- with casadi_real=float it still calls double maths (sin, cos, fabs, sqrt) and writes double
  literals, which pulls software double maths into a Cortex-M4F build. `floatify` rewrites the
  text: f-suffixed maths and literals, so the float build uses float maths only.
- its logical operations (if_else, the projection's conditions) use reals as truth values,
  `a=(b&&c)`, which clang's -Wfloat-conversion rejects; `explicit_truth_values` writes the
  comparison with 0 that C implies, so gcc and clang both compile the code with -Werror.
- its output is column-major; the exported Functions transpose matrix outputs so the C buffers
  are row-major, as C users expect (`J[6*i + j]` is J(i, j)).
"""

from __future__ import annotations

import os
import re
import tempfile
from pathlib import Path

import casadi as ca

PRECISIONS = ("double", "float")
CASADI_INT = "int"
REAL_SIZE = {"double": 8, "float": 4}

_MATH = ("sin", "cos", "tan", "asin", "acos", "atan", "atan2", "sinh", "cosh", "tanh", "exp",
         "log", "sqrt", "fabs", "pow", "fmin", "fmax", "floor", "ceil", "fmod", "copysign",
         "hypot", "erf", "expm1", "log1p", "round")
_MATH_CALL = re.compile(r"(?<![\w.])(" + "|".join(_MATH) + r")\(")
# a decimal floating literal not part of a version number or identifier
_DOUBLE_LITERAL = re.compile(
    r"(?<![\w.])((?:\d+\.\d*|\.\d+)(?:[eE][+-]?\d+)?|\d+[eE][+-]?\d+)(?![\w.])")


_DEFINITION = re.compile(r"^(?:static |CASADI_SYMBOL_EXPORT )?\w+ \w+\(([^)]*)\) ?\{\s*$")
_PARAM_NAME = re.compile(r"(\w+)\s*$")


def silence_unused_parameters(code: str) -> str:
    """Add `(void)param;` to generated function bodies: CasADi leaves iw, w and mem unused,
    which -Wall -Wextra -Werror rejects."""
    out = []
    for line in code.splitlines(keepends=True):
        out.append(line)
        m = _DEFINITION.match(line)
        if m and m.group(1).strip() not in ("", "void"):
            names = [_PARAM_NAME.search(p).group(1) for p in m.group(1).split(",")]
            out.append("  " + " ".join(f"(void){n};" for n in names) + "\n")
    return "".join(out)


_OPERAND = r"[A-Za-z_]\w*(?:\[\d+\])?"
_LOGICAL = re.compile(rf"\(({_OPERAND})(&&|\|\|)({_OPERAND})\)")
_NOT = re.compile(rf"\(!({_OPERAND})\)")
_TERNARY = re.compile(rf"\(({_OPERAND})\?")


def explicit_truth_values(code: str) -> str:
    """`(a&&b)` -> `((a!=0)&&(b!=0))`, `(!a)` -> `(a==0)`, `(a?` -> `(a!=0?`: what C means by a
    real used as a truth value (NaN counts as true either way), spelt out."""
    out = []
    for line in code.splitlines(keepends=True):
        if not line.lstrip().startswith("#"):
            line = _LOGICAL.sub(lambda m: f"(({m.group(1)}!=0){m.group(2)}({m.group(3)}!=0))", line)
            line = _NOT.sub(lambda m: f"({m.group(1)}==0)", line)
            line = _TERNARY.sub(lambda m: f"({m.group(1)}!=0?", line)
        out.append(line)
    return "".join(out)


_OPTIONAL_READ = re.compile(r"arg\[(\d+)\]\? arg\[\1\]\[(\d+)\] : 0")


def inputs_always_given(code: str) -> str:
    """`arg[k]? arg[k][i] : 0` -> `arg[k][i]`: CasADi tests every input element for a NULL
    array; the generated wrappers never pass one (they substitute zeros or the nominal values),
    so the test is dead code: about a kilobyte of flash and a branch per element."""
    return _OPTIONAL_READ.sub(lambda m: f"arg[{m.group(1)}][{m.group(2)}]", code)


def floatify(code: str) -> str:
    """Rewrite generated C so a float build uses float maths and float literals only."""
    out = []
    for line in code.splitlines(keepends=True):
        stripped = line.lstrip()
        if stripped.startswith(("#", "/*", "*", "//")):
            out.append(line)  # preprocessor lines and comments keep their numbers
            continue
        line = _MATH_CALL.sub(lambda m: m.group(1) + "f(", line)
        line = _DOUBLE_LITERAL.sub(lambda m: m.group(1) + "F", line)
        out.append(line)
    return "".join(out)


def row_major(f: ca.Function) -> ca.Function:
    """Same Function with dense outputs whose column-major storage is the row-major matrix."""
    sx_in = f.sx_in()
    outs = f.call(sx_in)
    return ca.Function(f.name(), sx_in, [ca.densify(o.T) for o in outs],
                       f.name_in(), f.name_out())


def op_count(f: ca.Function) -> int:
    """Arithmetic operations of an SX Function (instructions minus inputs, outputs, constants)."""
    skip = {ca.OP_INPUT, ca.OP_OUTPUT, ca.OP_CONST, ca.OP_PARAMETER}
    return sum(1 for k in range(f.n_instructions()) if f.instruction_id(k) not in skip)


def uses_work_vector(c_text: str) -> bool:
    """Whether generated code indexes its real work vector w (SX code normally uses locals)."""
    return re.search(r"(?<![\w.])w\[", c_text) is not None


def work_sizes(f: ca.Function) -> dict[str, int]:
    return {"arg": int(f.sz_arg()), "res": int(f.sz_res()), "iw": int(f.sz_iw()), "w": int(f.sz_w())}


def generate_c(functions: list[ca.Function], basename: str, precision: str) -> tuple[str, str]:
    """Generate `<basename>.c/.h` for the Functions; returns (c_text, h_text), nothing written.

    CasADi writes into the current directory, so generation happens in a scratch folder and the
    texts are returned for the caller to place (atomically) where they belong.
    """
    if precision not in PRECISIONS:
        raise ValueError(f"precision: must be one of {PRECISIONS} (got {precision!r})")
    opts = {"with_header": True, "casadi_real": precision, "casadi_int": CASADI_INT,
            "static_aux": True, "verbose": False}
    cg = ca.CodeGenerator(basename + ".c", opts)
    for f in functions:
        cg.add(f)
    with tempfile.TemporaryDirectory() as tmp:
        cg.generate(tmp + os.sep)
        c_text = (Path(tmp) / (basename + ".c")).read_text()
        h_text = (Path(tmp) / (basename + ".h")).read_text()
    c_text = inputs_always_given(explicit_truth_values(silence_unused_parameters(c_text)))
    if precision == "float":
        c_text = floatify(c_text)
    return c_text, h_text
