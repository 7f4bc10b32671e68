"""Spec fuzzing: random mutations of valid specs never crash the tool, they give clean errors."""

from __future__ import annotations

import copy
import math
import os
import tomllib

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from codegen import spec as specmod

BASE = {name: tomllib.loads(specmod.resolve(name).read_text()) for name in specmod.shipped_vehicles()}
CASES = int(os.environ.get("UVAC_FUZZ_CASES", "300"))

weird_values = st.one_of(
    st.none().map(lambda _: "null"), st.booleans(), st.integers(-10**12, 10**12),
    st.floats(allow_nan=True, allow_infinity=True), st.text(max_size=8),
    st.lists(st.floats(allow_nan=True, allow_infinity=True), max_size=8),
    st.lists(st.lists(st.floats(-1e3, 1e3), max_size=7), max_size=7),
    st.dictionaries(st.text(max_size=5), st.integers(), max_size=3),
    st.just(float("nan")), st.just(-1.0), st.just(0.0), st.just(1e308))


def _paths(obj, prefix=()):
    """Every (path) to a value in nested dicts/lists."""
    yield prefix
    if isinstance(obj, dict):
        for k, v in obj.items():
            yield from _paths(v, prefix + (k,))
    elif isinstance(obj, list):
        for i, v in enumerate(obj):
            yield from _paths(v, prefix + (i,))


@st.composite
def mutated_specs(draw):
    data = copy.deepcopy(BASE[draw(st.sampled_from(sorted(BASE)))])
    for _ in range(draw(st.integers(1, 4))):
        paths = [p for p in _paths(data) if p]
        path = draw(st.sampled_from(paths))
        parent = data
        for key in path[:-1]:
            parent = parent[key]
        action = draw(st.sampled_from(["set", "delete", "scale", "rename"]))
        last = path[-1]
        if action == "delete":
            del parent[last]
        elif action == "scale" and isinstance(parent[last], (int, float)) and not isinstance(parent[last], bool):
            parent[last] = parent[last] * draw(st.sampled_from([-1.0, 0.0, 1e-9, 1e9, math.nan]))
        elif action == "rename" and isinstance(parent, dict):
            parent[str(last) + draw(st.sampled_from(["_", "s", "x"]))] = parent.pop(last)
        else:
            parent[last] = draw(weird_values)
    return data


@settings(max_examples=CASES, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(mutated_specs())
def test_mutated_specs_give_clean_errors(data):
    try:
        spec = specmod.parse_spec(data)
    except specmod.SpecError as exc:
        assert exc.problems and all(isinstance(p, str) and ":" in p for p in exc.problems)
        return
    # a valid spec must also build its controller (or say clearly why not)
    if spec.control is not None:
        from codegen.control.law import ControlModel
        try:
            ControlModel(spec)
        except specmod.SpecError as exc:
            assert exc.problems


def test_cli_exit_status_on_fuzzed_file(tmp_path, capsys):
    """One mutated file through the command line: exit 2 and a message, no traceback."""
    from codegen.cli.main import main
    text = specmod.resolve(specmod.DEFAULT_VEHICLE).read_text().replace("mass = 13.5", 'mass = "heavy"', 1)
    bad = tmp_path / "fuzz.toml"
    bad.write_text(text)
    assert main(["check", str(bad)]) == 2
    assert "rigid_body.mass" in capsys.readouterr().err
