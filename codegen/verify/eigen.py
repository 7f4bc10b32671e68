"""`uvac verify --eigen` / `make verify-eigen`: the missions through the C loop, the oracle and
the Eigen harness in double, float and fixed point; a markdown report; a verdict
(docs/verification.md, "The Eigen harness", also for a quaternion folder's scripted ticks
through pitch +-90 deg, :func:`codegen.verify.scripts.scripted_ticks`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from codegen import oracle
from codegen.bindings import eigen
from codegen.bindings.loop import LoopLibrary
from codegen.facts import FLAG_SATURATED
from codegen.sim.mission import MISSION
from codegen.sim.simulator import SCENARIOS, SimConfig, Simulator
from codegen.verify.scripts import scripted_ticks

# An open-loop replay integrates the estimates from the C loop's measurements: the bias (an
# integral action) sums each implementation's own rounding of x_r without the closed loop to pull
# it back, so the float replay is compared over its first FLOAT_REPLAY seconds tick by tick and
# over the whole run as a closed loop (RMS), and the double bound allows 120 s of that sum.
BOUNDS = {"double": 1e-9, "float": 1e-2, "oracle": 1e-9}
FLOAT_REPLAY = 10.0   # s
QUATERNION_BOUNDS = {"double": BOUNDS["double"], "float": BOUNDS["float"], "q64": 1e-3}
N_BOUND = 1e-7   # commands |n| in double, as the C loop's
Q64_FRAC = 32
Q64_MAX = 2.0 ** 31
# fixed-point closed loop vs double closed loop: |RMS_q64 - RMS_double| <= this + 1 % of RMS
Q64_TRACKING_ABS = 1e-4  # m and rad: a tenth of a millimetre, far below any sensor's noise


@dataclass
class VehicleResult:
    vehicle: str
    rows: list = field(default_factory=list)  # (check, value, bound, ok)
    headroom: dict = field(default_factory=dict)

    def add(self, check: str, value: float, bound: float | None, ok: bool | None = None):
        ok = (value <= bound) if ok is None and bound is not None else ok
        self.rows.append((check, value, bound, True if ok is None else ok))

    @property
    def ok(self) -> bool:
        return all(r[3] for r in self.rows)


def _rel(a, b, floor=1.0) -> float:
    """The largest relative difference over the ticks, |a - b| / max(|b|, floor) (rows of a
    tick's vector, or one number a tick)."""
    a, b = np.atleast_2d(a.T).T, np.atleast_2d(b.T).T
    return float((np.linalg.norm(a - b, axis=1) / np.maximum(np.linalg.norm(b, axis=1), floor)).max())


def mission(sim, duration, loop=None):
    """A mission of the C loop with the main job's parameter error and current
    (:data:`codegen.sim.mission.MISSION`): (result, its measurements, set-points, loop config),
    the poses the loop's (quaternion folders: [p; q], from the log's q columns)."""
    cfg = SimConfig(duration=duration, adaptive=True, param_error=MISSION["param_error"],
                    current=np.array(MISSION["current"]))
    if loop is not None:
        sim._loop = loop
    try:
        r = sim.run(SCENARIOS["mission"], cfg, engine="c")
    finally:
        sim._loop = None
    pose = [r.stacked("eta_meas", 3), r.stacked("q_meas", 4)] if sim.quaternion else \
        [r.stacked("eta_meas")]
    meas = np.column_stack(pose + [r.stacked("nu_meas")])
    sps = sim.setpoints(SCENARIOS["mission"], duration)[:len(r.t)]
    config = {"adaptive": True, "start_at_setpoint": True, "theta_hat0": sim.initial_estimate(cfg)}
    return r, meas, sps, config


def _closed_loop(sim, scalar, config, sps):
    """The Eigen controller in `scalar` flying the C SIL plant (double), tick by tick."""
    lp = sim.loop()
    tick = eigen.EigenTick(sim.lib.gen_dir, scalar, config)
    tick.reset_overflows()
    plant = lp.plant(sps[0], MISSION["current"], sim.theta, sim.theta_b)
    T = lp.period
    errors = []
    for k in range(len(sps)):
        eta, nu = np.array(plant.eta[:]), np.array(plant.nu[:])
        out = tick.step(eta, nu, sps[k])
        errors.append(sim.tracking_error(eta, tick.state()["x_r"]))
        for _ in range(5):
            lp.plant_step(plant, out["n"], T / 5)
    e = np.array(errors)
    return float(np.sqrt(np.mean(np.sum(e * e, axis=1)))), tick.overflows()


def verify_vehicle(gen_dir: Path, duration: float = 120.0, oracle_seconds: float = 30.0) -> VehicleResult:
    sim = Simulator(gen_dir)
    res = VehicleResult(sim.lib.manifest["vehicle"] + (" (quaternion attitude)" if sim.quaternion else ""))
    r, meas, sps, config = mission(sim, duration)
    f_c = np.column_stack([r[f"f_{name}"] for name in r.thrusters])
    n_c = np.column_stack([r[f"n_{name}"] for name in r.thrusters])
    d = eigen.replay(gen_dir, "double", meas, sps, config)
    res.add("Eigen<double> vs C loop, max rel tau", _rel(d["tau"], r.stacked("tau")), BOUNDS["double"])
    res.add("Eigen<double> vs C loop, max rel f", _rel(d["f"], f_c), BOUNDS["double"])
    res.add("Eigen<double> vs C loop, max |n|", float(np.abs(d["n"] - n_c).max()), N_BOUND)
    res.add("Eigen<double> vs C loop, flag mismatches", float((d["flags"] != r["flags"].astype(int)).sum()), 0)

    k = int(round(oracle_seconds / sim.control["period"])) + 1
    o = oracle.replay(oracle.folder_setup(gen_dir), meas[:k], sps[:k], config)
    res.add(f"oracle vs C loop ({oracle_seconds:g} s), max rel tau", _rel(o["tau"], r.stacked("tau")[:k]), BOUNDS["oracle"])

    rf, meas_f, sps_f, _ = mission(sim, 60.0, LoopLibrary(gen_dir, "float"))
    kf = int(round(FLOAT_REPLAY / sim.control["period"])) + 1
    fl = eigen.replay(gen_dir, "float", meas_f[:kf], sps_f[:kf], config)
    res.add(f"Eigen<float> vs float C loop ({FLOAT_REPLAY:g} s replay), max rel tau",
            _rel(fl["tau"], rf.stacked("tau")[:kf]), BOUNDS["float"])
    rms_c = rf.rms_error()[0]
    rms_e, _ = _closed_loop(sim, "float", config, sps_f)
    res.add(f"Eigen<float> closed loop (60 s): |RMS - RMS of the float C loop| (C: {rms_c:.4g})",
            abs(rms_e - rms_c), Q64_TRACKING_ABS + 0.01 * rms_c)

    if eigen.has_fixed_point():
        # the arithmetic, with the paper's law on every tick: under the default anti-windup a
        # tick at the edge of saturation that rounding decides the other way freezes the
        # estimates in one scalar and not the other (41 such ticks in 120 s measured), a step in
        # theta_hat, not an error of the format; the freeze itself is checked above
        off = {**config, "anti_windup": "off"}
        q, d = eigen.replay(gen_dir, "q64", meas, sps, off), eigen.replay(gen_dir, "double", meas, sps, off)
        rel = _rel(q["tau"], d["tau"])
        lsb = float(np.abs(q["tau"] - d["tau"]).max() * 2 ** Q64_FRAC)
        res.add("Eigen<Q64> vs Eigen<double> (anti-windup off), max rel tau", rel, 1e-3)
        res.add("Eigen<Q64> vs Eigen<double>, max |tau| error in LSB (2^-32)", lsb, None)
        res.add("Eigen<Q64> overflows (replay)", float(q["overflows"][-1]), 0)
        res.add("Eigen<Q64> constants that saturate", float(len(q["saturated_constants"])), 0)
        res.headroom = {s: math.log2(Q64_MAX / max(abs(lo), abs(hi), 2.0 ** -Q64_FRAC))
                        for s, (lo, hi) in q["ranges"].items() if np.isfinite(lo) and np.isfinite(hi)}
        sps_60 = sps[:int(round(min(duration, 60.0) / sim.control["period"])) + 1]
        rms_d, _ = _closed_loop(sim, "double", config, sps_60)
        rms_q, ovf = _closed_loop(sim, "q64", config, sps_60)
        res.add("Q64 closed loop: RMS |e| (double closed loop: %.5g)" % rms_d, rms_q, None)
        res.add("Q64 closed loop: |RMS_q64 - RMS_double|", abs(rms_q - rms_d), Q64_TRACKING_ABS + 0.01 * rms_d)
        res.add("Q64 closed loop overflows", float(ovf), 0)
        # a deliberately too-narrow format: Q15.16 holds |x| < 32768, the mission is moved 40 km
        # north (within the loop's position limit, raised for this check)
        far_m, far_s = meas[:50].copy(), sps[:50].copy()
        far_m[:, 0] += 40000.0
        far_s[:, 0] += 40000.0
        q32 = eigen.replay(gen_dir, "q32", far_m, far_s, dict(config, max_position=1e5))
        detected = int(q32["overflows"][-1])
        res.add("Q32 (Q15.16) 40 km from the origin: overflows counted (must be > 0)", float(detected),
                None, ok=detected > 0)
    if sim.quaternion:
        _through_the_poles(Path(gen_dir), res)
    return res


def report(results: list[VehicleResult]) -> str:
    lines = ["# Eigen verification", "",
             "Missions: the `mission` scenario (120 s) with 30 % parameter error and a current, in "
             "the C loop; its measurements and set-points replayed through the Eigen harness "
             "(independent C++ re-implementation, `c_runtime/eigen/`) and the numpy oracle. "
             "Relative errors are ‖Δ‖/max(‖ref‖, 1 N) per tick. Q64 = Q31.32 in int64 "
             "(LSB 2^-32 ≈ 2.3e-10, range ±2^31); Q32 = Q15.16. A quaternion-attitude folder "
             "flies the same missions, then scripted ticks through pitch ±90° with faulted "
             "inputs, the Eigen tick against the oracle's (Q64 on the fault-free script: fixed "
             "point has no NaN).", ""]
    for res in results:
        lines += [f"## {res.vehicle}", "", "| check | value | bound | |", "| --- | --- | --- | --- |"]
        for check, value, bound, ok in res.rows:
            b = "—" if bound is None else f"{bound:.3g}"
            lines.append(f"| {check} | {value:.3g} | {b} | {'ok' if ok else 'FAIL'} |")
        if res.headroom:
            ordered = sorted(res.headroom.items(), key=lambda kv: kv[1])
            lines += ["", "Q64 headroom per signal (bits between the largest |value| seen over the "
                      "mission and 2^31), tightest first:", "",
                      "| signal | headroom [bits] | signal | headroom [bits] |", "| --- | --- | --- | --- |"]
            half = (len(ordered) + 1) // 2
            for (a, ha), b in zip(ordered[:half], ordered[half:] + [("", None)]):
                lines.append(f"| {a} | {ha:.1f} | {b[0]} | {'' if b[1] is None else f'{b[1]:.1f}'} |")
        lines.append("")
    heads = [min(r.headroom.values()) for r in results if r.headroom]
    if heads:
        lines += [f"Choosing the Q-format: the largest signal fixes the integer bits, the resolution "
                  f"the fraction bits. Q31.32 keeps at least {min(heads):.1f} bits of headroom over these "
                  "missions (tightest signals listed per vehicle), with a resolution of 2.3e-10, below "
                  "float's relative precision at the magnitudes of the tick. Q15.16 cannot hold the "
                  "adaptation gains (up to ~2.4e5) and loses the small reference increments: the check "
                  "above shows that overflows are counted, not wrapped. For a new vehicle: run "
                  "`uvac verify --eigen SPEC`, read the tightest headroom, and keep a few bits of "
                  "margin on it."]
    return "\n".join(lines) + "\n"


def pole_configs(setup) -> dict[str, dict]:
    """Loop configs of the scripted ticks: adaptive from a 30 % wrong estimate holding its
    output; fixed estimates starting at the measured pose, the diagnostics every third tick."""
    th0 = 1.3 * np.asarray(setup.theta_b_nominal, dtype=float)
    return {"adaptive-hold": {"adaptive": True, "start_at_setpoint": True, "theta_hat0": th0,
                              "safe_output": "hold"},
            "every-3rd": {"adaptive": False, "start_at_setpoint": False, "theta_hat0": th0,
                          "diagnostics_every": 3}}


def compare_ticks(gen_dir: Path, scalar: str, config: dict, meas, sps, reference: dict) -> dict:
    """Eigen<scalar> vs ``reference`` (the oracle's :func:`codegen.oracle.replay`) over scripted
    ticks: the largest relative differences of tau, f, V, L (floor 1), |n|, x_r, and the ticks
    whose flags differ."""
    e, ref = eigen.replay(gen_dir, scalar, meas, sps, config), reference
    return {"ticks": len(meas), "tau": _rel(e["tau"], ref["tau"]), "f": _rel(e["f"], ref["f"]),
            "n": float(np.abs(e["n"] - ref["n"]).max()), "V": _rel(e["V"], ref["V"]),
            "L": _rel(e["L"], ref["L"]),
            "x_r": float(np.abs(e["x_r"] - ref["x_r"]).max()),
            "flag_mismatches": np.flatnonzero(e["flags"] != ref["flags"]).tolist(),
            "flags": e["flags"], "ref_flags": ref["flags"], "scale": e["scale"],
            "ref_scale": ref["scale"], "overflows": int(e["overflows"][-1])}


def _through_the_poles(gen_dir: Path, res: VehicleResult) -> None:
    """A quaternion folder: the scripted ticks through Eigen<double> and Eigen<float> against
    the oracle's tick; Eigen<Q64> (when fixed_point.hpp is there) over the fault-free script,
    since fixed point has no NaN to fault on."""
    setup = oracle.folder_setup(gen_dir)
    runs = [("double", True), ("float", True)] + ([("q64", False)] if eigen.has_fixed_point() else [])
    for label, config in pole_configs(setup).items():
        for faults in sorted({f for _, f in runs}, reverse=True):
            meas, sps = scripted_ticks(faults=faults)
            ref = oracle.replay(setup, meas, sps, config)
            for scalar in [s for s, f in runs if f == faults]:
                d = compare_ticks(gen_dir, scalar, config, meas, sps, ref)
                name = {"q64": "Q64"}.get(scalar, scalar)
                where = f"Eigen<{name}> vs oracle through the poles, {label} ({d['ticks']} ticks)"
                res.add(f"{where}, max rel tau", d["tau"], QUATERNION_BOUNDS[scalar])
                res.add(f"{where}, max rel f", d["f"], QUATERNION_BOUNDS[scalar])
                k = np.asarray(d["flag_mismatches"], dtype=int)
                # float may differ on FLAG_SATURATED alone (a thrust at its limit)
                other = int(np.count_nonzero((d["flags"][k] ^ d["ref_flags"][k]) != FLAG_SATURATED))
                res.add(f"{where}, flag mismatches"
                        + ("" if scalar == "double" else " other than saturation"),
                        float(len(k) if scalar == "double" else other), 0)
                if scalar == "double":
                    res.add(f"{where}, max command error", d["n"], N_BOUND)
                    res.add(f"{where}, max rel V, L", max(d["V"], d["L"]), QUATERNION_BOUNDS[scalar])
                if scalar == "q64":
                    res.add(f"{where}, overflows", float(d["overflows"]), 0)
