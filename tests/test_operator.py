"""The operator's safety net: thrust authority before the dive (`uvac check`, the manifest), run
health after it (`simulate`, `mission`, `campaign`), `--strict` for CI.

The authority figures are checked against the oracle (its own allocation from the spec file,
its own reference model), not against the code that computed them; the health rules against
runs made to break them."""

from __future__ import annotations

import json
import math
import re
from pathlib import Path

import numpy as np
import pytest

from codegen import spec as specmod
from codegen.cli.main import main
from codegen.control import authority as au
from codegen.facts import DOF_NAMES
from codegen.oracle.allocation import min_norm_allocation
from codegen.oracle.reference import reference_step
from codegen.oracle.vehicle import allocation_matrices, read_vehicle
from codegen.sim import health as hl
from codegen.sim.mission import comparison
from codegen.sim.results import SimResult

AUV30 = Path(__file__).parent / "vehicles" / "auv30_six.toml"
VEHICLES = specmod.shipped_vehicles() + [str(AUV30)]


# --- thrust authority against the oracle -------------------------------------------------------

@pytest.mark.parametrize("vehicle", VEHICLES)
def test_pure_wrench_is_the_largest_inside_the_limits(vehicle):
    """At the reported force the oracle's allocation of that pure wrench puts one thruster exactly
    on its limit, and 0.1 % more would push it past: the figure is the largest that fits."""
    spec = specmod.load_spec(vehicle)
    v = read_vehicle(spec.path)
    B, _, _ = allocation_matrices(v)
    lo = np.array([t["thrust_min"] for t in v.thrusters])
    hi = np.array([t["thrust_max"] for t in v.thrusters])
    pos, neg = au.pure_wrench(spec)
    for j in range(6):
        if j not in v.dofs:
            assert pos[j] is None and neg[j] is None
            continue
        for sign, a in ((1.0, pos[j]), (-1.0, neg[j])):
            tau = np.zeros(6)
            tau[j] = sign * a
            f = min_norm_allocation(B, v.dofs, v.weights, tau)
            use = np.maximum(f / hi, f / lo)            # share of its limit each thruster uses
            assert use.max() == pytest.approx(1.0, abs=1e-9), (vehicle, j, sign)
            assert np.max(np.maximum(1.001 * f / hi, 1.001 * f / lo)) > 1.0


def test_pure_wrench_of_one_way_thrusters_is_quiet():
    """Thrusters that only push (thrust_min = 0), beside allocation entries that are exactly 0:
    0/0 in the branch np.where drops must not reach the operator as a RuntimeWarning, and every
    figure is still a finite force >= 0."""
    from dataclasses import replace
    import warnings
    spec = specmod.load_spec(specmod.DEFAULT_VEHICLE)
    one_way = replace(spec, thrusters=tuple(replace(t, thrust_min=0.0) for t in spec.thrusters))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        pos, neg = au.pure_wrench(one_way)
    assert all(math.isfinite(a) and a >= 0 for a in pos + neg if a is not None)


@pytest.mark.parametrize("vehicle", VEHICLES)
def test_top_speed_balances_the_damping(vehicle):
    spec = specmod.load_spec(vehicle)
    a = au.authority(spec)
    D_L, d_Q = np.diag(spec.D_L), spec.d_Q
    for i in range(6):
        if a.positive[i] is None:
            continue
        v = a.top_positive[i]
        if math.isfinite(v):
            assert d_Q[i] * v * v + D_L[i] * v == pytest.approx(a.positive[i], rel=1e-9)


@pytest.mark.parametrize("vehicle", VEHICLES)
def test_reference_run_is_the_oracles_reference_model(vehicle):
    """The demand is computed along the reference of the generated discretisation: the same as
    the oracle's closed-form step, set point by set point (yaw across the wrap included)."""
    spec = specmod.load_spec(vehicle)
    c = spec.control
    T = c.period
    rng = np.random.default_rng(3)
    program = np.repeat(rng.uniform(-3, 3, (8, 6)), 40, axis=0)
    x, v, acc = au.reference_run(c.omega, c.zeta, T, program)
    xr, vr = program[0].copy(), np.zeros(6)
    for k, x_d in enumerate(program):
        xr, vr, ar = reference_step(np.array(c.omega), np.array(c.zeta), T, xr, vr, x_d)
        np.testing.assert_allclose(x[k], xr, atol=1e-9)
        np.testing.assert_allclose(v[k], vr, atol=1e-9)
        np.testing.assert_allclose(acc[k], ar, atol=1e-8)


def test_the_fitting_omega_fits_and_no_faster_one_does():
    spec = specmod.load_spec(AUV30)
    programs = _programs(spec)
    pos, neg = au.pure_wrench(spec)
    omega = np.array(spec.control.omega)
    for name in ("square", "depth-step"):
        k = au.fitting_scale(spec, programs[name], pos, neg)
        assert k is not None and 0.05 < k < 1.0
        ratio = lambda s: max(d.ratio for d in au.demand(spec, programs[name], pos, neg, s * omega))  # noqa: E731
        assert ratio(k) <= 1.0 + 1e-9 < ratio(1.02 * k)


def _programs(spec):
    from codegen.cli.build_cmds import _scenario_programs
    return _scenario_programs(spec)


# --- uvac check --------------------------------------------------------------------------------

def test_a_failure_that_leaves_nothing_is_not_told_to_set_zero():
    """One-way thrusters (thrust_min 0): with T1 failed no pure surge of one sign is left, so the
    governor's bound is 0 m/s. 0 switches the governor off, so the warning says that nothing is
    left, and does not tell the operator to set the speed to at most 0."""
    from dataclasses import replace
    spec = specmod.load_spec(specmod.DEFAULT_VEHICLE)
    one_way = replace(spec, thrusters=tuple(replace(t, thrust_min=0.0) for t in spec.thrusters))
    with np.errstate(divide="ignore", invalid="ignore"):
        a = au.authority(one_way)
    assert a.governor[0][0] == 0.0
    told = [w for w in a.warnings if w.startswith("one thruster failed")]
    assert told and all("nothing is left in" in w and "at most" not in w for w in told), told


def test_check_warns_where_the_auv30_reference_asks_too_much(capsys):
    assert main(["check", str(AUV30)]) == 0                    # warnings, not errors
    captured = capsys.readouterr()
    warnings = [line for line in captured.err.splitlines() if line.startswith("WARNING: ")]
    assert len(warnings) >= 3, captured.err
    text = "\n".join(warnings)
    # per DOF with the ratio, and the omega that would fit
    assert re.search(r"square: .* surge x\d\.\d\d .* sway x\d\.\d\d", text)
    assert re.search(r"depth-step: .* heave x\d\.\d\d", text)
    assert "would fit" in text
    assert "authority" in captured.out and "5 warning(s)" in captured.out
    assert main(["check", str(AUV30), "--strict"]) == 1


@pytest.mark.parametrize("vehicle", VEHICLES)
def test_check_says_how_fast_the_weakest_failure_lets_the_vehicle_go(vehicle, capsys):
    """The governor's bound: per single failure and DOF still controlled, the speed where the
    damping takes half the pure force left (d_Q v^2 + D_L v = F / 2, solved here by its roots);
    the slowest translation and rotation are reported, and `uvac check` warns where the loop's
    degraded speed is faster (AUV30: 0.22 m/s in sway with T1 failed; flown at 0.25 the main
    mission's RMS error from the failure on is 3x that at 0.22, docs/loop.md)."""
    from codegen.facts import LOOP_CONFIG_DEFAULTS
    spec = specmod.load_spec(vehicle)
    a = au.authority(spec)
    D_L, d_Q = np.diag(spec.D_L), spec.d_Q
    held = [[], []]
    for fl in a.failures:
        for i in (i for i in range(6) if fl.positive[i] is not None):
            F = 0.5 * min(fl.positive[i], fl.negative[i])
            roots = np.roots([d_Q[i], D_L[i], -F]) if d_Q[i] else [F / D_L[i]]
            held[i >= 3].append((max(r.real for r in np.atleast_1d(roots)), DOF_NAMES[i], fl.thruster))
    for kind, key in enumerate(("degraded_speed", "degraded_turn_rate")):
        v, dof, thruster = a.governor[kind]
        assert v == pytest.approx(min(held[kind])[0], rel=1e-9)
        assert (dof, thruster) in [h[1:] for h in held[kind] if h[0] == pytest.approx(v, rel=1e-9)]
        warned = any(f"config.{key}), but with {thruster} failed" in w for w in a.warnings)
        assert warned == (LOOP_CONFIG_DEFAULTS[key] > v), (vehicle, key, v)
    if vehicle == str(AUV30):
        assert a.governor[0][1:] == ("sway", "T1") and a.governor[0][0] < 0.25


@pytest.mark.parametrize("vehicle", specmod.shipped_vehicles())
def test_the_shipped_vehicles_check_clean(vehicle, capsys):
    assert main(["check", vehicle, "--strict"]) == 0
    assert "WARNING" not in capsys.readouterr().err


def test_check_without_control_says_what_works(tmp_path, capsys):
    import tomllib

    data = tomllib.loads(specmod.resolve("bluerov2_heavy").read_text())
    data.pop("control")
    path = tmp_path / "nocontrol.toml"
    path.write_text(specmod.dump_toml(data))
    assert main(["check", str(path)]) == 0
    out = capsys.readouterr().out
    assert "no [control] table" in out and "simulate" in out and "verify" in out


def test_the_manifest_carries_the_authority(default_dir):
    man = json.loads((default_dir / "manifest.json").read_text())
    a = man["authority"]
    spec = specmod.load_spec(man["vehicle"])
    pos, _ = au.pure_wrench(spec)
    assert a["positive"] == pos and a["units"][0] == "N" and a["warnings"] == []
    assert len(a["unit_step"]) == 6


# --- run health --------------------------------------------------------------------------------

CONTROL = {"theta_b": [{"name": "M_11", "nominal": 20.0, "scale": 20.0, "lower": 10.0,
                        "upper": 30.0}]}


def _run(e, flags=None, estimate=None):
    n = len(e)
    cols = {"t": np.arange(n) * 0.02, "flags": np.zeros(n) if flags is None else flags,
            "theta_hat_M_11": np.full(n, 20.0) if estimate is None else estimate}
    for i in range(6):
        cols[f"e_{i}"] = e if i == 0 else np.zeros(n)
    return SimResult(cols, ["M_11"])


def test_a_healthy_run_gives_no_warning():
    e = 0.1 * np.exp(-np.linspace(0, 5, 400)) + 0.01
    assert hl.run_health(_run(e), CONTROL).warnings == []


@pytest.mark.parametrize("broken,word", [
    ("fault", "faulted"), ("saturation", "saturated"), ("drift", "drifted"),
    ("outside", "physical range"), ("growth", "grows")])
def test_each_health_rule_fires_on_a_run_that_breaks_it(broken, word):
    n = 400
    e = np.full(n, 0.05)
    flags = np.zeros(n)
    estimate = np.full(n, 20.0)
    if broken == "fault":
        flags[100] = 0x01
    if broken == "saturation":
        flags[: int(0.3 * n)] = 0x100
    if broken == "drift":
        estimate = np.linspace(20.0, 20.0 + 1.5 * 20.0, n)      # 1.5 sizes
    if broken == "outside":
        estimate = np.linspace(20.0, 9.0, n)                     # below 10 kg
    if broken == "growth":
        e = 0.05 * np.exp(np.linspace(0, 4, n))
    h = hl.run_health(_run(e, flags, estimate), CONTROL)
    assert len(h.warnings) >= 1 and any(word in w for w in h.warnings), h.warnings
    assert "unhealthy" in h.lines()[-1]


def test_a_share_just_above_the_limit_does_not_read_as_the_limit():
    """2001 of 10,000 ticks saturated warns, and the figures say 20.01 %, not the "20 %" /
    "20.0 % (warning above 20 %)" they rounded to; exactly 20 % does not warn."""
    for ticks, warned, text in ((2001, True, "20.01%"), (2000, False, "20.0%")):
        flags = np.zeros(10_000)
        flags[:ticks] = 0x100
        h = hl.run_health(_run(np.full(10_000, 0.05), flags), CONTROL)
        assert any("saturated" in w for w in h.warnings) == warned
        assert any(f"time saturated: {text} of the run" in line for line in h.lines()), h.lines()
        assert all(f"saturated {text} of the run" in w for w in h.warnings if "saturated" in w)


def test_fixed_estimates_are_an_error_not_a_drift():
    """A non-adaptive run's estimates never move: their error is the run's input, so the health
    names it as such and does not warn of drift, however large; an adapting run does."""
    e = np.full(400, 0.05)
    wide = {"theta_b": [dict(CONTROL["theta_b"][0], upper=100.0)]}   # 50 kg is inside
    fixed = hl.run_health(_run(e, estimate=np.full(400, 50.0)), wide)   # 1.5 sizes off
    assert fixed.warnings == []
    assert any("estimates fixed (non-adaptive run); the largest error: M_11 1.5x" in line
               for line in fixed.lines())
    moving = hl.run_health(_run(e, estimate=np.linspace(50.0, 50.1, 400)), wide)
    assert any("drifted" in w for w in moving.warnings)
    assert any("largest estimate drift: M_11" in line for line in moving.lines())


def test_the_comparison_is_worded_the_right_way_round():
    assert comparison(0.1, 0.2).startswith("Adaptation reduces the RMS tracking error by a "
                                           "factor 2.00")
    assert comparison(0.25, 0.2).startswith("Adaptation increases the RMS tracking error x1.25")


def test_the_auv30_mission_is_flagged_and_strict_fails(tmp_path, capsys):
    """The case of the issue: every command used to succeed while the loop saturated half the
    time. Now the mission warns, its summary says so and words the ratio from its own numbers,
    and --strict exits 1."""
    out, gen = tmp_path / "out", tmp_path / "gen"
    gen.mkdir()     # --gen creates a missing folder only inside the working folder (docs/cli.md)
    status = main(["mission", str(AUV30), "--strict", "-o", str(out), "--gen", str(gen)])
    err = capsys.readouterr().err
    assert status == 1 and "--strict" in err
    assert re.search(r"WARNING: adaptive run: thrusters saturated \d+% of the run", err)
    summary = (out / "summary.md").read_text()
    assert "## Health" in summary and "verdict: unhealthy" in summary
    rms = {m.group(1): float(m.group(2))
           for m in re.finditer(r"^\| (adaptive|non-adaptive) \| ([0-9.e+-]+) \|", summary, re.M)}
    assert set(rms) == {"adaptive", "non-adaptive"}
    assert comparison(rms["adaptive"], rms["non-adaptive"]).split(" (")[0] in summary
    assert ("increases" in summary) == (rms["adaptive"] > rms["non-adaptive"])


@pytest.mark.parametrize("vehicle", specmod.shipped_vehicles())
def test_the_shipped_default_missions_are_healthy(vehicle, generated_dirs, tmp_path):
    from codegen.sim.mission import run_mission

    _, _, warnings = run_mission(generated_dirs[vehicle], tmp_path)
    assert warnings == []
    assert "verdict: healthy" in (tmp_path / "summary.md").read_text()
