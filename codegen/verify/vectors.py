"""The reference vectors of a generated folder (test/vectors.h, replayed by `make check`),
computed by the independent oracle from the folder's manifest (names) and spec.toml (numbers):
the functions at rung 1's samples, the loop over the segments of :mod:`codegen.verify.scripts`
(docs/selftest.md, "The reference vectors"). Deterministic: fixed seed and schedule, no clock,
no C.
"""

from __future__ import annotations

import json
import tempfile
from pathlib import Path

import numpy as np

from codegen import oracle
from codegen.export.check_program import (LOOP_CHECKS, SEGMENT_INTS, SEGMENT_REALS,
                                          ReferenceVectors, function_layout, loop_layout)
from codegen.verify import scripts
from codegen.verify.functions import bound, function_oracles, plant_rk4_oracle
from codegen.verify.samples import controller_samples, sample_pairs
from codegen.verify.spec_checks import INVERSE_BOUND

SAMPLES, SEED = 6, 14
# The loop's bounds (tests/test_loop.py measures them over whole missions): double = the
# oracle to 1e-9 relative; the commands as the thrusts they give, |F(n) - F(n_oracle)| [N], to
# twice the inversion's stated bound (the oracle bisects to the last bit; where a curve is flat,
# a pure cubic at n = 0 or a quadratic's sqrt, n itself is ill-conditioned) plus 1e-9 of the
# largest thrust; float against the double oracle: 1e-2 (measured max 5.2e-3 over 60 s, the
# estimates drifting by accumulated rounding), of the largest thrust for F(n).
LOOP_FLOAT_BOUND = 1e-2
LOOP_DOUBLE_BOUND = 1e-9
# the edge rows (edge_inputs): the yaw errors eta - x_r [rad] around the wrap at +-pi; an estimate
# just inside / outside a bound is 0.5 % of it away (a literal 1 % off lands beyond); states
# drawn to find both signs of every adapted estimate's rate
WRAP_ERRORS = (np.pi - 0.01, -np.pi + 0.01, np.pi + 0.01, -np.pi - 0.01, 5.0, -5.0)
EDGE_STEP, EDGE_POOL, EDGE_RATE_FLOOR = 0.005, 64, 1e-9
PARAM_ERROR = 0.3                       # theta_hat0 = (1 - 0.3) theta_b
CURRENT = np.array([0.15, -0.1, 0.0])   # NED current [m/s]


def f32(x) -> np.ndarray:
    return np.asarray(x, dtype=np.float64).astype(np.float32).astype(np.float64)


# --- the functions ----------------------------------------------------------------------------

def function_vectors(manifest: dict, spec_path: Path):
    """({function: (input rows, output rows)}, bounds {precision: {function: bound}}, the
    oracle's ControllerSetup or None)."""
    checks, setup = function_oracles(manifest, spec_path)
    layout = function_layout(manifest)
    rows = {f["name"]: ([], []) for f in layout}
    missing = sorted(set(rows) - set(checks))
    if missing:
        raise ValueError(f"no oracle for generated function(s) {missing}")

    def add(to, f, xin) -> None:
        args = {p["name"]: xin[p["name"]] for p in f["inputs"]}
        want = checks[f["name"]](args)
        to[f["name"]][0].append(np.concatenate([np.ravel(args[p["name"]]) for p in f["inputs"]]))
        to[f["name"]][1].append(np.concatenate([np.ravel(want[p["name"]]) for p in f["outputs"]]))

    for x, xc in sample_pairs(np.random.default_rng(SEED), SAMPLES, manifest, spec_path, setup):
        x, xc = ({k: f32(v) for k, v in d.items()} for d in (x, xc))
        for f in layout:
            add(rows, f, xc if controller_samples(f["name"], manifest) else x)
    edges = {}
    if setup is not None:
        controllers = [f for f in layout if controller_samples(f["name"], manifest)
                       and f["name"] not in ("plant_rk4", "plant_dynamics")]
        edges = {f["name"]: ([], []) for f in controllers}
        for xc in edge_inputs(manifest, spec_path, setup, checks["adaptation"]):
            for f in controllers:   # not rounded to float: only the double build replays them
                add(edges, f, xc)
    return rows, {p: {fn: bound(p, fn) for fn in rows} for p in ("double", "float")}, setup, edges


def edge_inputs(manifest: dict, spec_path: Path, setup, adaptation) -> list[dict]:
    """Controller inputs at the edges random samples miss, so that every constant of the
    generated code meets a row whose output it decides (a literal 1 % off fails `make check`):
    yaw errors just inside and beyond +-pi (the wrap, Euler angles), and with projection the
    estimates on, just inside and just outside each bound where the adaptation pushes outwards
    (the rate of theta_hat_k does not depend on theta_hat: a state with rate_k > 0 probes the
    upper bound, one with rate_k < 0 the lower; states are picked until every adapted estimate
    has both). Double only: on a bound the float build's rounded literal decides otherwise."""
    rng = np.random.default_rng(SEED + 1)
    pool = [xc for _, xc in sample_pairs(rng, EDGE_POOL, manifest, spec_path, setup)]
    out = []
    if setup.attitude == "euler":
        for xc, error in zip(pool, WRAP_ERRORS):
            x_r = xc["x_r"].copy()
            x_r[5] = xc["eta"][5] - error
            out.append(dict(xc, x_r=x_r))
    control = manifest["control"]
    if not control["projection"]:
        return out
    params = control["theta_b"]
    # on a bound: the generated literal and the oracle's own value may differ in the last bit;
    # the outer of the two is on both
    lower = np.minimum([p["lower"] for p in params], setup.lower)
    upper = np.maximum([p["upper"] for p in params], setup.upper)
    scale = np.array([p["scale"] for p in params])
    nominal = np.array([p["nominal"] for p in params])
    wanted = {(k, s) for k, p in enumerate(params) if p["gamma"] > 0 for s in (1, -1)}
    rates = [adaptation({**{k: xc[k] for k in ("eta", "nu", "x_r", "xr_dot", "xr_ddot")},
                         "theta_hat": nominal})["theta_hat_dot"] for xc in pool]
    # a rate at the rounding level has no sign the C and the oracle agree on: taken as 0
    rates = [np.where(np.abs(r) > EDGE_RATE_FLOOR * np.abs(r).max(), r, 0.0) for r in rates]
    while wanted:   # the state that probes the most bounds not yet probed, until all are
        j = max(range(len(pool)), key=lambda i: len(wanted & set(enumerate(np.sign(rates[i])))))
        sign, rate = np.sign(rates[j]), rates[j]
        probe = wanted & set(enumerate(sign))
        # a witness stays at its nominal value: its rate keeps the output off zero (were every
        # estimate held on its bound, the output would be 0 and its rounding the whole error);
        # an estimate already probed if there is one
        free = [k for k in range(len(rate)) if sign[k] and (k, sign[k]) not in wanted]
        witness = max(free or [k for k, _ in probe], key=lambda k: abs(rate[k]))
        probe.discard((witness, sign[witness]))
        if not probe:
            break   # no state of the pool pushes the rest outwards (a rate always of one sign)
        wanted -= probe
        sign = np.where(np.arange(len(sign)) == witness, 0.0, sign)
        bound = np.where(rate > 0, upper, lower)          # the bound it pushes towards
        outward = np.where(rate > 0, 1.0, -1.0)
        step = EDGE_STEP * np.where(bound != 0, np.abs(bound), scale)
        for offset in (0.0, -1.0, 1.0):                   # on, just inside, just outside
            theta_hat = np.where(sign != 0, bound + offset * outward * step, nominal)
            out.append(dict(pool[j], theta_hat=theta_hat))
    return out


# --- the loop ---------------------------------------------------------------------------------

def _plant(theta, names, att):
    """step(x, tau, T) of the oracle's plant (plant_rk4's oracle, a current, no external wrench),
    x = [eta; nu]; a step that leaves the finite numbers is refused (x unchanged)."""
    P = att.POSE

    def step(x, tau, T):
        out = plant_rk4_oracle({"eta": x[:P], "nu": x[P:], "tau": tau, "v_c": CURRENT,
                                "theta": theta, "external": np.zeros(6), "h": T}, names, att)
        nxt = np.r_[out["eta_next"], out["nu_next"]]
        return nxt if np.all(np.isfinite(nxt)) else x
    return step


def _corrupt(row, pose: int, faults) -> None:
    """Apply (what, index, value) corruptions: value set at one index, or a function of a slice
    (its result rounded to float, as a sensor delivers it)."""
    offsets = {"eta": 0, "nu": pose, "x_d": pose + 6}
    for what, i, value in faults:
        if callable(value):
            cols = slice(offsets[what] + i.start, offsets[what] + i.stop)
            row[cols] = f32(value(row[cols]))
        else:
            row[offsets[what] + i] = value


def _segment(setup, step_plant, ticks, config, eta0, setpoints, faults, failed=0):
    """Closed loop of the oracle's tick and plant: (inputs, outputs, flags) per tick; ``failed``
    the measurement's mask of failed thrusters at every tick."""
    loop = oracle.OracleLoop(setup, config)
    B = oracle.allocation_matrix(setup.thrusters)
    x = np.r_[np.asarray(eta0, dtype=float), np.zeros(6)]
    x_d = None
    inputs, outputs, flags = [], [], []
    for k in range(ticks):
        x_d = np.asarray(setpoints.get(k, x_d), dtype=float)
        row = np.r_[f32(x), f32(x_d)]              # what a float sensor and planner deliver
        _corrupt(row, loop.POSE, faults.get(k, ()))
        with np.errstate(all="ignore"):
            out = loop.step(row[:loop.POSE], row[loop.POSE:loop.POSE + 6], row[loop.POSE + 6:],
                            failed)
        inputs.append(row)
        outputs.append(np.r_[out["tau"], out["n"], out["scale"]])
        flags.append(out["flags"])
        x = step_plant(x, B @ out["f"], setup.period)
    return inputs, outputs, flags


def loop_vectors(manifest: dict, spec_path: Path, setup):
    """(segments, inputs, outputs, flags, bounds, notes) of the loop's vectors."""
    names = [p["name"] for p in manifest["theta"]]
    theta = oracle.theta_nominal(oracle.read_vehicle(spec_path), names)
    theta_hat0 = (1.0 - PARAM_ERROR) * setup.theta_b_nominal
    step_plant = _plant(theta, names, oracle.ATTITUDES[setup.attitude])
    segments, inputs, outputs, flags = [], [], [], []
    notes = [scripts.NOTE] if _quaternion(manifest) else []
    for name, ticks, double_only, config, eta0, setpoints, faults in scripts.SEGMENTS[setup.attitude]:
        cfg = dict(config, theta_hat0=theta_hat0)
        failed = int(cfg.pop("failed", 0))     # the measurement's, not the loop config's
        ins, outs, fl = _segment(setup, step_plant, ticks, cfg, eta0, setpoints, faults, failed)
        full = oracle.OracleLoop(setup, cfg).config
        seg = {"first": len(inputs), "ticks": ticks, "double_only": int(double_only),
               "failed": failed,
               "theta_hat0": theta_hat0,
               **{k: full[k] for k in SEGMENT_REALS},
               **{k: int(manifest["loop"]["safe_outputs"][full[k]]) if k == "safe_output"
                  else int(manifest["loop"]["anti_windups"][full[k]]) if k == "anti_windup"
                  else int(full[k]) for k in SEGMENT_INTS}}
        segments.append(seg)
        inputs += ins
        outputs += outs
        flags += fl
        counts = _counts(manifest, fl, [(ins, full["pitch_margin"])]).items()
        notes.append(f"loop segment {len(segments) - 1} ({name}{', double only' if double_only else ''}): "
                     f"{ticks} ticks, " + ", ".join(f"{n.lower()} {c}" for n, c in counts if c))
    alloc = manifest["allocation"]
    top = max(max(-t["thrust_min"], t["thrust_max"]) for t in alloc["thrusters"])
    inverse = max([c["bound_N"]["double"] for c in alloc["inverse"]["curves"].values()]
                  + [INVERSE_BOUND["double"]])
    bounds = {"double": {"loop_tau": LOOP_DOUBLE_BOUND,
                         "loop_n": 2 * inverse + LOOP_DOUBLE_BOUND * top,
                         "loop_scale": LOOP_DOUBLE_BOUND},
              "float": {f"loop_{k}": LOOP_FLOAT_BOUND for k in LOOP_CHECKS}}
    bounds["float"]["loop_n"] = LOOP_FLOAT_BOUND * top
    return segments, inputs, outputs, flags, bounds, notes


def _counts(manifest: dict, flags, runs) -> dict[str, int]:
    """Ticks with each flag bit set; with ``attitude = "quaternion"`` also the ticks of each class
    of :func:`codegen.verify.scripts.pose_coverage` over ``runs`` [(inputs, pitch_margin)]."""
    bits = manifest["loop"]["flags"]
    counts = {name: sum(1 for f in flags if f & bit) for name, bit in bits.items()}
    if _quaternion(manifest):
        for rows, margin in runs:
            for k, c in scripts.pose_coverage(rows, margin,
                                              manifest["loop"]["quaternion_tolerance"]).items():
                counts[k] = counts.get(k, 0) + c
    return counts


def _quaternion(manifest: dict) -> bool:
    return (manifest.get("control") or {}).get("attitude", "euler") == "quaternion"


def coverage(vectors: ReferenceVectors, manifest: dict, double_only: bool | None = None) -> dict[str, int]:
    """Number of loop ticks with each flag bit set (tests check every fault kind is there), over
    every segment or (double_only False / True) those both builds replay / only double does.
    With ``attitude = "quaternion"`` also the ticks of each class of
    :func:`codegen.verify.scripts.pose_coverage` (attitudes within pitch_margin of
    +-90 deg, non-unit and normalised quaternions); FAULT_PITCH is counted too (it must be 0)."""
    segs = [s for s in vectors.segments if double_only is None or bool(s["double_only"]) == double_only]
    flags = [f for s in segs for f in vectors.loop_flags[s["first"]:s["first"] + s["ticks"]]]
    return _counts(manifest, flags, [(vectors.loop_inputs[s["first"]:s["first"] + s["ticks"]],
                                      s["pitch_margin"]) for s in segs])


# --- everything -------------------------------------------------------------------------------

def reference_vectors(manifest: dict, spec_text: str) -> ReferenceVectors:
    """The reference vectors of a folder with this manifest and spec (the text of spec.toml)."""
    with tempfile.TemporaryDirectory() as tmp:
        spec_path = Path(tmp) / "spec.toml"
        spec_path.write_text(spec_text, encoding="utf-8")
        rows, bounds, setup, edges = function_vectors(manifest, spec_path)
        notes = [f"functions: {SAMPLES} samples (seed {SEED}), inputs rounded to float"]
        if edges:
            notes.append(f"controller functions: {len(next(iter(edges.values()))[0])} edge rows "
                         "(double only)")
        vec = ReferenceVectors(functions=rows, bounds=bounds, edges=edges, notes=notes)
        if loop_layout(manifest) is not None:
            segs, ins, outs, fl, loop_bounds, notes = loop_vectors(manifest, spec_path, setup)
            for p in bounds:
                bounds[p].update(loop_bounds[p])
            vec.segments, vec.loop_inputs, vec.loop_outputs, vec.loop_flags = segs, ins, outs, fl
            vec.notes += notes
    return vec


def vectors_of_files(files: dict[str, str]) -> ReferenceVectors:
    """The reference vectors of a rendered folder ({relative path: text}, before writing)."""
    return reference_vectors(json.loads(files["manifest.json"]), files["spec.toml"])
