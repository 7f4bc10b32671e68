"""Noisy runs with a rotating current: projection keeps the estimates inside their bounds where
the paper's pure law drifts; commands stay finite and within limits throughout."""

from __future__ import annotations

from codegen.export.pipeline import generate_variant
from codegen.sim.longrun import long_run
from codegen.spec import DEFAULT_VEHICLE


def test_projection_prevents_the_drift_of_the_pure_law(tmp_path):
    pure = long_run(generate_variant(DEFAULT_VEHICLE, False, tmp_path), 300.0)
    proj = long_run(generate_variant(DEFAULT_VEHICLE, True, tmp_path), 300.0)
    print(f"pure: max drift {pure.max_drift:.3f}, min margin {pure.min_margin:+.3f}; "
          f"projection: max drift {proj.max_drift:.3f}, min margin {proj.min_margin:+.3f}")
    assert pure.commands_ok and proj.commands_ok
    assert proj.min_margin >= 0.0            # inside the bounds at every tick
    assert pure.min_margin < 0.0              # the pure law leaves them under noise and current
    assert pure.max_drift > 2 * proj.max_drift
    assert pure.fault_ticks == proj.fault_ticks == 0
