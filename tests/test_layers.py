"""The house rules of codegen/, read from the code itself: imports only point down the stack,
the oracle stays independent, and modules and functions stay small enough to read.

The layer order is written once, here (and in docs/design.md):

    facts, errors  <  spec  <  model  <  control  <  export  <  bindings  <  sim  <  fly  <  identify  <  verify  <  cli

A module may import its own layer and the layers below. ``codegen.oracle`` stands beside the
stack: it imports nothing of codegen but itself (never casadi); any layer from bindings up may
use it as the witness.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1] / "codegen"
LAYERS = [("facts", "errors", "__init__"), ("spec",), ("model",), ("control",), ("export",),
          ("bindings",), ("sim",), ("fly",), ("identify",), ("verify",), ("cli",)]
LEVEL = {name: k for k, names in enumerate(LAYERS) for name in names}
ORACLE = "oracle"
USES_ORACLE = LEVEL["bindings"]      # the lowest layer allowed to call the witness
MAX_MODULE_LINES, MAX_FUNCTION_LINES = 400, 80


def module_name(path: Path) -> str:
    parts = path.relative_to(ROOT.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def imports_of(path: Path) -> set[str]:
    """Every module a file imports (at the top or inside functions), relative ones resolved."""
    tree = ast.parse(path.read_text())
    package = module_name(path) if path.name == "__init__.py" else module_name(path).rpartition(".")[0]
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[: len(package.split(".")) - (node.level - 1)]
                mod = ".".join(base + ([node.module] if node.module else []))
            else:
                mod = node.module
            out.add(mod)
            out |= {f"{mod}.{a.name}" for a in node.names}   # `from codegen import oracle`
    return out


def layer_of(module: str) -> str | None:
    """The layer of a codegen module ('oracle' for the witness), None outside codegen."""
    parts = module.split(".")
    if parts[0] != "codegen":
        return None
    return parts[1] if len(parts) > 1 else "__init__"


def violations(graph: dict[str, set[str]]) -> list[str]:
    """Imports that break the layer order or the oracle's independence, one line each."""
    out = []
    for mod, imported in sorted(graph.items()):
        here = layer_of(mod)
        for target in sorted(imported):
            there = layer_of(target)
            if here == ORACLE:
                if target.split(".")[0] == "casadi" or (there is not None and there != ORACLE):
                    out.append(f"{mod} -> {target}: the oracle imports nothing of codegen "
                               "but itself, and never casadi")
                continue
            if there is None or there not in LEVEL and there != ORACLE:
                continue           # not codegen, or a name imported from a package's face
            if there == ORACLE:
                if LEVEL[here] < USES_ORACLE:
                    out.append(f"{mod} -> {target}: {here} must not use the oracle (generator "
                               "code that read the witness would make it no witness)")
            elif LEVEL[there] > LEVEL[here]:
                out.append(f"{mod} -> {target}: {here} (layer {LEVEL[here]}) imports {there} "
                           f"(layer {LEVEL[there]}) above it")
    return out


def codegen_graph() -> dict[str, set[str]]:
    return {module_name(p): imports_of(p) for p in sorted(ROOT.rglob("*.py"))}


def test_every_module_belongs_to_a_layer():
    unknown = {layer_of(m) for m in codegen_graph()} - set(LEVEL) - {ORACLE}
    assert not unknown, f"codegen/ sub-packages without a layer: {sorted(unknown)}"


def test_imports_only_point_down_and_the_oracle_stands_alone():
    problems = violations(codegen_graph())
    assert not problems, "\n".join(problems)


@pytest.mark.parametrize("edge, rule", [
    (("codegen.spec.files", "codegen.export.generate"), "above it"),
    (("codegen.control.law", "codegen.oracle"), "must not use the oracle"),
    (("codegen.oracle.law", "codegen.facts"), "imports nothing of codegen"),
    (("codegen.oracle.law", "casadi"), "never casadi"),
])
def test_the_checker_catches_a_planted_upward_import(edge, rule):
    graph = codegen_graph()
    module, target = edge
    assert not any(rule in v for v in violations(graph) if v.startswith(module + " "))
    graph[module] = graph[module] | {target}
    assert any(rule in v for v in violations(graph)), edge


def _sizes():
    modules, functions = [], []
    for path in sorted(ROOT.rglob("*.py")):
        text = path.read_text()
        modules.append((len(text.splitlines()), str(path.relative_to(ROOT.parent))))
        for node in ast.walk(ast.parse(text)):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                functions.append((node.end_lineno - node.lineno + 1,
                                  f"{path.relative_to(ROOT.parent)}:{node.name}"))
    return sorted(modules, reverse=True), sorted(functions, reverse=True)


def test_modules_and_functions_stay_small():
    modules, functions = _sizes()
    print("largest modules:", ", ".join(f"{p} {n}" for n, p in modules[:5]))
    print("largest functions:", ", ".join(f"{p} {n}" for n, p in functions[:5]))
    assert not [m for m in modules if m[0] > MAX_MODULE_LINES], modules[:5]
    assert not [f for f in functions if f[0] > MAX_FUNCTION_LINES], functions[:5]


def test_one_home_per_fact_and_the_witnesses_agree(generated_dirs):
    """Flag bits, DOF names and loop defaults are defined once (codegen/facts.py); the generated
    C header, the manifest (read by the oracle and the Eigen harness) carry them, and the oracle's
    own DOF convention is the same order."""
    import json
    import re

    from codegen import facts, oracle

    gen = generated_dirs["bluerov2_heavy"]
    manifest = json.loads((gen / "manifest.json").read_text())
    assert manifest["loop"] == json.loads(json.dumps(facts.manifest_section()))
    assert tuple(oracle.DOF_NAMES) == facts.DOF_NAMES
    header = (gen / "double" / "uvac_vehicle.h").read_text()
    defined = {m.group(1): int(m.group(2), 16)
               for m in re.finditer(r"#define UVAC_(\w+) 0x([0-9A-F]+)u", header)}
    assert {k: v[0] for k, v in facts.FLAGS.items()}.items() <= defined.items()
    # no second definition of the bits in the hand-written C or in the Eigen harness
    from codegen.facts import RUNTIME_DIR
    for path in (RUNTIME_DIR / "include" / "uvac_loop.h", RUNTIME_DIR / "eigen" / "uvac_tick.hpp"):
        assert not re.search(r"FAULT_INPUT\s*=?\s*0x01", path.read_text()), path


# --- one home per fact: the attitude axis, the closed loop, the reference model ---------------

GENERATOR = [p for p in sorted(ROOT.rglob("*.py"))
             if p.relative_to(ROOT).parts[0] not in ("oracle", "verify")]
RK4_COMBINATION = r"\+\s*2\s*\*\s*\w+(\[\d\])?\s*\+\s*2\s*\*\s*\w+"          # k1 + 2 k2 + 2 k3 + k4
YAW_WRAPPED_ERROR = r"e\[5\]\s*=\s*ssa\(|\bd\[5\], ca\)"                     # e = eta - x_r, yaw wrapped
REFERENCE_DAMPING = r"2\s*\*\s*(z|Z|zeta)\s*\*\s*(w|W|omega|batch)\b"       # (9): 2 zeta omega


def _where(pattern: str, paths=GENERATOR) -> list[str]:
    import re
    return [f"{p.relative_to(ROOT.parent) if p.is_relative_to(ROOT) else p.name}:{k}" for p in paths
            for k, line in enumerate(p.read_text().splitlines(), 1) if re.search(pattern, line)]


def test_one_rk4_one_tracking_error_one_reference_model_on_the_generator_side():
    """The generator side (codegen/ outside verify/ and oracle/, which keep their own
    integrators to check the generator's): one classical RK4 (codegen/model/integrate.py: the
    SIL's generated step, the reference on the sphere and every Python closed loop use it), the
    yaw-wrapped tracking error once for the law (control/attitude.py) and once for the logs
    (sim/results.py), the reference model (9) in control/reference.py alone."""
    assert _where(RK4_COMBINATION) == ["codegen/model/integrate.py:15"], _where(RK4_COMBINATION)
    assert [w.split(":")[0] for w in _where(YAW_WRAPPED_ERROR)] == \
        ["codegen/control/attitude.py", "codegen/sim/results.py"], _where(YAW_WRAPPED_ERROR)
    assert {w.split(":")[0] for w in _where(REFERENCE_DAMPING)} == {"codegen/control/reference.py"}


@pytest.mark.parametrize("planted, pattern", [
    ("k = h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)\n", RK4_COMBINATION),
    ("e[5] = ssa(e[5])\n", YAW_WRAPPED_ERROR),
    ("a = w * w * (x_d - x) - 2 * zeta * omega * v\n", REFERENCE_DAMPING),
])
def test_the_one_home_checks_catch_a_second_copy(tmp_path, planted, pattern):
    twin = tmp_path / "twin.py"
    twin.write_text(f"def f():\n    {planted}")
    assert _where(pattern, [twin]) == ["twin.py:2"]


def test_no_module_exists_once_per_attitude():
    """The attitude is an axis (control/attitude.py, oracle/attitude.py), not a second stack."""
    twins = [str(p.relative_to(ROOT.parent)) for p in sorted(ROOT.rglob("*quaternion*"))]
    assert not twins, twins
