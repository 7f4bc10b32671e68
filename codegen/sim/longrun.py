"""Long noisy runs (`make longrun`; docs/robustness.md, "Long noisy runs"): the paper's pure
adaptive law against projection. The plant has the nominal parameters and the controller starts
from them: every change of the estimates is drift (noise, current, saturation), not learning.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np


NOISE = (0.02, 0.005, 0.02, 0.005)  # std: position [m], angle [rad], velocity [m/s], rate [rad/s]
CURRENT = 0.15                      # m/s, rotating once every CURRENT_PERIOD
CURRENT_PERIOD = 600.0              # s
CHUNK = 10.0                        # s between current updates and log summaries


@dataclass
class LongRunResult:
    projection: bool
    seconds: float
    min_margin: float        # min over time and parameters of the distance to the nearest bound, in units of (upper - lower)
    max_drift: float         # max over time of max_i |theta_hat_i - theta_i| / scale_i
    final_drift: float
    rms_last600: float       # RMS |e| over the last 10 minutes
    saturated_s: float
    fault_ticks: int
    commands_ok: bool        # every command finite and within its limits at every tick


def long_run(gen_dir: Path, seconds: float = 3600.0, seed: int = 1, progress=None) -> LongRunResult:
    from codegen.bindings.loop import LoopLibrary
    from codegen.sim.simulator import SCENARIOS

    lp = LoopLibrary(gen_dir, "double")
    man = lp.manifest
    control = man["control"]
    adapted = np.array([p["gamma"] > 0 for p in control["theta_b"]])
    lower, upper, truth, scale = (np.array([p[k] for p in control["theta_b"]])[adapted]
                                  for k in ("lower", "upper", "nominal", "scale"))
    n_lo, n_hi = (np.array([t["model"][k] for t in man["allocation"]["thrusters"]])
                  for k in ("n_min", "n_max"))
    T = lp.period
    state = lp.new_state(lp.config(start_at_setpoint=1))
    plant = lp.plant(SCENARIOS["square"].setpoint(0.0), noise=np.repeat(NOISE, 3), seed=seed)
    per_chunk = int(round(CHUNK / T))
    chunks = int(round(seconds / CHUNK))
    min_margin, max_drift, drift, sat, faults, ok = np.inf, 0.0, 0.0, 0, 0, True
    sq_err, n_err = 0.0, 0
    for c in range(chunks):
        t0 = c * CHUNK
        angle = 2 * np.pi * t0 / CURRENT_PERIOD
        plant.current[:] = [CURRENT * np.cos(angle), CURRENT * np.sin(angle), 0.0]
        sps = np.array([SCENARIOS["square"].setpoint(t0 + k * T) for k in range(per_chunk)])
        cols = lp.columns(lp.sil_run(state, plant, sps, 5))
        theta = cols["theta_hat"][:, adapted]
        margin = np.minimum(theta - lower, upper - theta) / (upper - lower)
        min_margin = min(min_margin, float(margin.min()))
        drift_t = np.abs(theta - truth) / scale
        drift = float(drift_t[-1].max())
        max_drift = max(max_drift, float(drift_t.max()))
        n = cols["n"]
        ok &= bool(np.all(np.isfinite(n)) and np.all(n >= n_lo) and np.all(n <= n_hi))
        flags = cols["flags"].astype(int)
        sat += int((flags & 0x100 > 0).sum())
        faults += int((flags & 0xFF > 0).sum())
        if t0 >= seconds - 600.0:
            e = cols["e"]
            sq_err += float(np.sum(e * e))
            n_err += len(e)
        if progress:
            progress(t0 + CHUNK, seconds)
    return LongRunResult(bool(control["projection"]), seconds, min_margin, max_drift, drift,
                         float(np.sqrt(sq_err / max(n_err, 1))), sat * T, faults, ok)


def report(vehicle: str, results: list[LongRunResult]) -> str:
    lines = [f"# Long noisy runs of `{vehicle}`", "",
             f"{results[0].seconds / 3600:g} h of the square path in the C loop, measurement noise std "
             f"{NOISE} (position m, angle rad, velocity m/s, rate rad/s), a {CURRENT} m/s current "
             f"rotating every {CURRENT_PERIOD:g} s, thruster limits; plant at nominal parameters, "
             "controller starting from them (all estimate motion is drift).", "",
             "| law | min margin to the bounds | max drift | final drift | RMS ‖e‖ last 10 min | saturated [s] | faults | commands finite and within limits |",
             "| --- | --- | --- | --- | --- | --- | --- | --- |"]
    for r in results:
        lines.append(f"| {'projection' if r.projection else 'pure (paper)'} | {r.min_margin:+.3f} | "
                     f"{r.max_drift:.3f} | {r.final_drift:.3f} | {r.rms_last600:.4f} | {r.saturated_s:.1f} | "
                     f"{r.fault_ticks} | {'yes' if r.commands_ok else 'NO'} |")
    lines += ["", "Margin: distance of the closest estimate to its nearest bound, in units of the bound "
              "interval (negative: outside). Drift: max over parameters of |θ̂ − θ| / scale (scale = "
              "|nominal|, or a tenth of the group's largest entry)."]
    return "\n".join(lines) + "\n"
