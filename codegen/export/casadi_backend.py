"""Drive CasADi's CodeGenerator and make its output fit embedded use.

Four things CasADi does not do for us, and no CodeGenerator option changes (docs/design.md):
- with casadi_real=float it still calls double maths (sin, cos, fabs, sqrt) and writes double
  literals, which pulls software double maths into a Cortex-M4F build. `floatify` rewrites the
  text: f-suffixed maths and literals, so the float build uses float maths only.
- its logical operations (if_else, the projection's conditions) use reals as truth values,
  `a=(b&&c)`, which clang's -Wfloat-conversion rejects; `explicit_truth_values` writes the
  comparison with 0 that C implies, so gcc and clang both compile the code with -Werror.
- it tests every input array for NULL (`inputs_always_given`) and leaves parameters unused
  (`silence_unused_parameters`).
- its output is column-major; the exported Functions transpose matrix outputs so the C buffers
  are row-major, as C users expect (`J[6*i + j]` is J(i, j)).
The rewrites depend on CasADi's spelling, so `rewrite` checks each one: a CasADi whose C they
no longer fit fails the generator (`CodegenError`) instead of changing the C silently.
"""

from __future__ import annotations

import os
import re
import tempfile
from collections import Counter
from pathlib import Path

import casadi as ca

from codegen.errors import CodegenError

PRECISIONS = ("double", "float")
CASADI_INT = "int"
REAL_SIZE = {"double": 8, "float": 4}
SUPPORTED_CASADI = "3.8.2"   # the pin of pyproject.toml: the version whose spelling is checked

_MATH = ("sin", "cos", "tan", "asin", "acos", "atan", "atan2", "sinh", "cosh", "tanh", "exp",
         "log", "sqrt", "fabs", "pow", "fmin", "fmax", "floor", "ceil", "fmod", "copysign",
         "hypot", "erf", "expm1", "log1p", "round")
_MATH_CALL = re.compile(r"(?<![\w.])(" + "|".join(_MATH) + r")\(")
# a decimal floating literal not part of a version number or identifier
_DOUBLE_LITERAL = re.compile(
    r"(?<![\w.])((?:\d+\.\d*|\.\d+)(?:[eE][+-]?\d+)?|\d+[eE][+-]?\d+)(?![\w.])")


def _is_code(line: str) -> bool:
    """Not a preprocessor or comment line (those keep their text)."""
    return not line.lstrip().startswith(("#", "/*", "*", "//"))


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
        if _is_code(line):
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


FLT_MAX, FLT_TRUE_MIN = 3.4028234663852886e38, 1.401298464324817e-45


def float_literal(text: str) -> str:
    """A decimal literal of a float build: `text` with F, or `0.F` where float rounds the value
    to zero (a 1e-50 that double kept; C would give 0 and -Werror=overflow refuse the text);
    CodegenError where it exceeds float's range."""
    value = abs(float(text))
    if value > FLT_MAX * (1 + 2 ** -24):
        raise CodegenError(f"the constant {text} exceeds float's range ({FLT_MAX:.4g}): the spec's "
                           "numbers are out of scale for a float build")
    return "0.F" if 0 < value <= FLT_TRUE_MIN / 2 else text + "F"


def floatify(code: str) -> str:
    """Rewrite generated C so a float build uses float maths and float literals only."""
    out = []
    for line in code.splitlines(keepends=True):
        if _is_code(line):   # preprocessor lines and comments keep their numbers
            line = _MATH_CALL.sub(lambda m: m.group(1) + "f(", line)
            line = _DOUBLE_LITERAL.sub(lambda m: float_literal(m.group(1)), line)
        out.append(line)
    return "".join(out)


# What the rewrites apply to in CasADi 3.8.2's C (measured on the shipped vehicles). CasADi
# prints one instruction a line, so an application is a line that a rewrite writes.
_TRUTH_OPS = (ca.OP_AND, ca.OP_OR, ca.OP_NOT, ca.OP_IF_ELSE_ZERO)   # (a&&b) (a||b) (!a) (a?b:0)
# definitions with parameters: per Function the body casadi_f<i>, the entry point, _release,
# _default_in, _work and _work_bytes; one <basename>_casadi_version; and a helper with a body of
# several lines for each of these operations in use (casadi_fabs, casadi_fmin, ...)
_DEFINITIONS_PER_FUNCTION = 6
_HELPER_OPS = (ca.OP_FABS, ca.OP_FMIN, ca.OP_FMAX, ca.OP_LOG1P, ca.OP_EXPM1, ca.OP_HYPOT)
# what must not remain after a rewrite, spelt more loosely than the rewrite's own pattern
_LEFT_INPUT_TEST = re.compile(r"arg\[\d+\]\s*\?")
_LEFT_TRUTH_VALUE = re.compile(rf"\(\s*(?:!\s*{_OPERAND}\s*\)|{_OPERAND}\s*(?:&&|\|\||\?))")
_CALL = re.compile(r"(?<![\w.])([A-Za-z_]\w*)\s*\(")
_DEFINED = re.compile(r"^\w[\w *]*?\b(\w+)\([^)]*\)\s*\{", re.M)
_NUMBER = re.compile(r"(?<![\w.])\.?\d(?:[eEpP][+-]|[\w.])*")   # a C preprocessing number
_INTEGER = re.compile(r"(?:0[xX][\da-fA-F]+|\d+)[uUlL]*")
_C_KEYWORDS = {"if", "for", "while", "switch", "return", "sizeof"}


def _instructions(f: ca.Function):
    return (f.instruction_id(k) for k in range(f.n_instructions()))


def expected_applications(functions: list[ca.Function]) -> dict[str, tuple[int, str]]:
    """{rewrite: (applications, what they are counted from)} on CasADi 3.8.2's C for the SX
    Functions, from their instructions (floatify's are counted on the text, `_double_in`)."""
    ops = Counter(op for f in functions for op in _instructions(f))
    helpers = sum(ops[op] > 0 for op in _HELPER_OPS)
    return {"silence_unused_parameters": (_DEFINITIONS_PER_FUNCTION * len(functions) + 1 + helpers,
                                          f"{_DEFINITIONS_PER_FUNCTION} definitions a Function, "
                                          f"one casadi_version, one per helper ({helpers})"),
            "explicit_truth_values": (sum(ops[op] for op in _TRUTH_OPS),
                                      "one per OP_AND, OP_OR, OP_NOT, OP_IF_ELSE_ZERO instruction"),
            "inputs_always_given": (ops[ca.OP_INPUT], "one per OP_INPUT instruction")}


def _double_in(code: str):
    """A test of a line of `code`: it calls what is no float maths, C keyword or function of
    `code`, or has a floating literal without F (spelt independently of floatify's patterns)."""
    known = {m + "f" for m in _MATH} | _C_KEYWORDS | set(_DEFINED.findall(code))
    return lambda line: (any(c not in known for c in _CALL.findall(line))
                         or any(not _INTEGER.fullmatch(n) and n[-1] not in "fF"
                                for n in _NUMBER.findall(line)))


def _code_lines(text: str, test) -> list[tuple[int, str]]:
    """(number, line) of the code lines of `text` that pass `test`."""
    return [(n, s) for n, s in enumerate(text.splitlines(), 1) if _is_code(s) and test(s)]


def _checked(transform, code: str, expected: tuple[int, str], left) -> str:
    """`transform(code)`, if it wrote `expected` lines that `code` does not have and left no code
    line for which `left(line)` holds; else a `CodegenError` naming the rewrite and the first
    line left."""
    out = transform(code)
    made = sum((Counter(out.splitlines()) - Counter(code.splitlines())).values())
    count, basis = expected
    problems = [] if made == count else [f"made {made} applications, expected {count} ({basis})"]
    problems += [f"left unrewritten: `{s.strip()}` (line {n} after the rewrite)"
                 for n, s in _code_lines(out, left)[:1]]
    if problems:
        raise CodegenError(
            f"CasADi's C no longer matches the rewrite {transform.__name__}: {'; '.join(problems)}. "
            f"CasADi {ca.__version__} is in use, uvac supports {SUPPORTED_CASADI} only: the "
            f"generated C would not be what uvac verifies; pin casadi=={SUPPORTED_CASADI} or "
            "update codegen/export/casadi_backend.py")
    return out


def rewrite(c_text: str, functions: list[ca.Function], precision: str) -> str:
    """CasADi's C for the Functions with the rewrites applied, each one checked (`_checked`)."""
    expected = expected_applications(functions)
    for transform, left in ((silence_unused_parameters, lambda line: False),
                            (explicit_truth_values, _LEFT_TRUTH_VALUE.search),
                            (inputs_always_given, _LEFT_INPUT_TEST.search)):
        c_text = _checked(transform, c_text, expected[transform.__name__], left)
    if precision == "float":
        double = _double_in(c_text)
        lines = (len(_code_lines(c_text, double)), "code lines with double maths or literals")
        c_text = _checked(floatify, c_text, lines, double)
    return c_text


def row_major(f: ca.Function) -> ca.Function:
    """Same Function with dense outputs whose column-major storage is the row-major matrix."""
    sx_in = f.sx_in()
    outs = f.call(sx_in)
    return ca.Function(f.name(), sx_in, [ca.densify(o.T) for o in outs],
                       f.name_in(), f.name_out())


def op_count(f: ca.Function) -> int:
    """Arithmetic operations of an SX Function (instructions minus inputs, outputs, constants)."""
    skip = {ca.OP_INPUT, ca.OP_OUTPUT, ca.OP_CONST, ca.OP_PARAMETER}
    return sum(1 for op in _instructions(f) if op not in skip)


def uses_work_vector(c_text: str) -> bool:
    """Whether generated code indexes its real work vector w (SX code normally uses locals)."""
    return re.search(r"(?<![\w.])w\[", c_text) is not None


def work_sizes(f: ca.Function) -> dict[str, int]:
    return {"arg": int(f.sz_arg()), "res": int(f.sz_res()), "iw": int(f.sz_iw()), "w": int(f.sz_w())}


def casadi_c(functions: list[ca.Function], basename: str, precision: str) -> tuple[str, str]:
    """CasADi's own `<basename>.c/.h` (c_text, h_text) for the Functions, nothing rewritten.
    CasADi writes into the current directory, so generation happens in a scratch folder."""
    if precision not in PRECISIONS:
        raise ValueError(f"precision: must be one of {PRECISIONS} (got {precision!r})")
    opts = {"with_header": True, "casadi_real": precision, "casadi_int": CASADI_INT,
            "static_aux": True, "verbose": False}
    cg = ca.CodeGenerator(basename + ".c", opts)
    for f in functions:
        cg.add(f)
    with tempfile.TemporaryDirectory() as tmp:
        cg.generate(tmp + os.sep)
        return (Path(tmp) / (basename + ".c")).read_text(), (Path(tmp) / (basename + ".h")).read_text()


def generate_c(functions: list[ca.Function], basename: str, precision: str) -> tuple[str, str]:
    """Generate `<basename>.c/.h` for the Functions; returns (c_text, h_text), nothing written:
    the caller places them (atomically) where they belong.

    Raises
    ------
    CodegenError
        If CasADi's C does not fit a rewrite (a CasADi other than the supported one).
    """
    c_text, h_text = casadi_c(functions, basename, precision)
    return rewrite(c_text, functions, precision), h_text
