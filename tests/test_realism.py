"""The SIL plant that bites back: the realistic mission (thrust lag 0.1 s, one tick of delay,
noise, 30 % parameter error, a current) keeps every estimate physical with projection, where the
paper's pure law lets them leave; and the margins' bisection finds a boundary it brackets."""

from __future__ import annotations

import numpy as np
import pytest

from codegen.sim import margins
from codegen import spec as specmod
from codegen.export.pipeline import generate_variant
from codegen.sim.health import estimates_outside
from codegen.sim.mission import MISSION
from codegen.sim.simulator import SCENARIOS, SimConfig, Simulator

REALISTIC = dict(thrust_lag=0.1, delay=1, noise=(0.02, 0.005, 0.02, 0.005))


@pytest.fixture(scope="module")
def variants(tmp_path_factory):
    root = tmp_path_factory.mktemp("realism")
    path = specmod.resolve(specmod.DEFAULT_VEHICLE)
    return {p: Simulator(generate_variant(path, p, root)) for p in (True, False)}


def _mission(sim, adaptive):
    cfg = SimConfig(duration=MISSION["duration"], adaptive=adaptive,
                    param_error=MISSION["param_error"], current=np.array(MISSION["current"]),
                    **REALISTIC)
    return sim.run(SCENARIOS["mission"], cfg, engine="c")


def test_realistic_mission_keeps_every_estimate_physical(variants):
    sim = variants[True]
    assert sim.control["projection"]
    adaptive, fixed = _mission(sim, True), _mission(sim, False)
    rms_a, rms_n = adaptive.rms_error()[0], fixed.rms_error()[0]
    print(f"realistic mission: RMS |e| adaptive {rms_a:.4f}, non-adaptive {rms_n:.4f}")
    for r in (adaptive, fixed):
        assert not np.any(r["flags"].astype(int) & 0xFF)
    # every tick, every adapted estimate inside its physical box (positive masses and damping,
    # signs kept, M positive definite: the box is checked physical by uvac verify)
    lower = {p["name"]: p["lower"] for p in sim.control["theta_b"]}
    upper = {p["name"]: p["upper"] for p in sim.control["theta_b"]}
    for name in adaptive.adapted:
        v = adaptive[f"theta_hat_{name}"]
        assert v.min() >= lower[name] and v.max() <= upper[name], name
    assert estimates_outside(adaptive, sim.control) == []
    assert rms_a < rms_n
    # the contrast: the paper's pure law under the same conditions leaves the physical range
    pure = _mission(variants[False], True)
    outside = estimates_outside(pure, variants[False].control)
    print("pure law outside:", "; ".join(e.describe() for e in outside[:4]))
    assert outside


def test_bisection_brackets_the_boundary():
    calls = []

    def stable(x):
        calls.append(x)
        return x <= 0.3137

    limit, at_least = margins._bisect(stable, 0.0, 2.0, 0.005)
    assert not at_least and 0.3137 - 0.005 <= limit <= 0.3137 and stable(limit)
    # the top of the range, log2(2 / 0.005) < 9 halvings, then CHECKS values below the limit
    assert len(calls) <= 11 + margins.CHECKS
    assert margins._bisect(lambda x: x <= 6, 0, 64, 1, integer=True) == (6, False)
    assert margins._bisect(lambda x: True, 0, 64, 1, integer=True) == (64, True)


def test_a_boundary_that_is_not_monotone_is_met_at_its_first_crossing():
    """Stable up to 0.3 s, unstable, stable again from 0.5 to 0.8 s: the bisection alone would
    land near 0.8 s; the checks below it find the gap and the margin is 0.3 s."""
    limit, at_least = margins._bisect(lambda x: x <= 0.3 or 0.5 <= x <= 0.8, 0.0, 2.0, 0.005)
    assert 0.295 <= limit <= 0.3 and not at_least
    assert margins._bisect(lambda x: x <= 3 or 6 <= x <= 20, 0, 64, 1, integer=True)[0] == 3


def test_settling_metric_separates_a_limit_cycle(variants):
    """Below the lag margin the loop settles (metric below the criterion), well above it it
    oscillates (metric far above): the criterion can tell them apart."""
    sim = variants[True]
    assert margins.settling(sim, True, 0.1, 0) < margins.SETTLE / 10
    assert margins.settling(sim, True, 1.0, 0) > margins.SETTLE * 5


def test_margins_report_and_plot(tmp_path):
    results = [margins.Margin(loop, sweep, limit, at_least, 3, [(0.0, 1e-4), (limit, 5e-3),
                                                                 (2 * limit or 1.0, 0.2)])
               for loop in margins.LOOPS
               for sweep, limit, at_least in (("lag", 0.516, False), ("delay (spec lag)", 3, False),
                                              ("lag @ 1 tick", 2.0, True))]
    text = margins.report("veh", 0.01, results)
    assert "| projection | 0.516 s | 3 ticks | ≥ 2.000 s |" in text
    margins.plot(results, tmp_path / "m.png", "veh")
    assert (tmp_path / "m.png").read_bytes()[:4] == b"\x89PNG"
