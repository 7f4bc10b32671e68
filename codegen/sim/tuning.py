"""One tuning procedure for every compared law (`uvac compare --tune`, `make tune`). The
procedure and its reasons: docs/compare.md, "Fair tuning"; the constants below are its settings.
The result is frozen in ``TUNED_FILE`` (committed), which `uvac compare` reads.
"""

from __future__ import annotations

import json
import shutil
import sys
from pathlib import Path

import numpy as np

from codegen import spec as specmod
from codegen.sim.controller import Law, LawRunner, PaperLaw, VehicleModel
from codegen.sim.mission import RunSummary
from codegen.sim.results import SimConfig
from codegen.sim.scenarios import SCENARIOS

TUNED_FILE = Path(__file__).with_name("tuned_gains.json")
TUNE_SEED = 1        # the sign pattern of the wrong model (the comparison uses seed 0)
TUNE_ERROR = 0.3     # the second run's model error (the first: exact)
E_SCALE, ENERGY_SCALE = 0.01, 1000.0          # m (rad), N s: about a third of the mission's
FAIL = 1e3           # a run that ends early; a candidate over a limit: FAIL (1 + excess)
# rad/s per DOF: a position loop fed by DVL / USBL-rate position fixes; a rotation crossover
# that loses ~17 degrees of phase to the 0.02 s thruster lag plus one tick of delay
BANDWIDTH_LIMIT = np.array([2.0, 2.0, 2.0, 10.0, 10.0, 10.0])
MAX_EVALS = 40       # Nelder-Mead cost evaluations per law
HOVER = np.array([0.0, 0.0, 2.0, 0.0, 0.0, 0.0])            # the station-keeping set-point
# the shipped weights but for yaw (q2 = 4, not 1: one q2 per class); outside the rotation limit
PAPER_WEIGHTS = {"r1": 0.1, "q2_lin": 1.0, "q2_rot": 4.0, "K_theta_factor": 1.0}
PAPER_START = {"r1": 0.5, "q2_lin": 1.0, "q2_rot": 4.0, "K_theta_factor": 1.0}     # inside the limits


# --- the bandwidth of a law's closed loop ---------------------------------------------------

def linearise(runner: LawRunner, law: Law, x_d=HOVER, n_sub: int = 5):
    """(A, B, K) of the loop opened at the plant input, about hover: x+ = A x + B u, y = K x,
    with x = [eta, nu, law state], u the wrench applied to the plant (about the hover wrench)
    and y the law's wrench; the controller's model exact, the reference held at x_d, one control
    period per step, central differences."""
    from codegen import oracle
    from codegen.sim.plant import PythonPlant

    law.reset(VehicleModel(runner.lib, runner.sim.theta_b), adaptive=True)
    T = runner.period
    plant = PythonPlant(runner.lib, oracle.folder_setup(runner.lib.gen_dir), runner.sim.theta, x_d)
    x0 = np.concatenate([x_d, np.zeros(6), law.state()])
    zero = np.zeros(6)

    def wrench(x):
        law.set_state(x[12:])
        return np.asarray(law.wrench(x[:6], x[6:12], x_d, zero, zero, False), float)

    u0 = wrench(x0)

    def tick(x, u):
        wrench(x)
        law.delivered(False)                       # advances the law's own state
        state = law.state()
        eta, nu = x[:6], x[6:12]
        for _ in range(n_sub):   # the rigid body over one period, the wrench held
            eta, nu = plant.body_step(eta, nu, u0 + u, T / n_sub)
        return np.concatenate([eta, nu, state])

    def jac(fun, x):
        cols = []
        for i in range(x.size):
            dx = np.zeros(x.size)
            dx[i] = 1e-6 * max(1.0, abs(x[i]))
            cols.append((fun(x + dx) - fun(x - dx)) / (2 * dx[i]))
        return np.column_stack(cols)

    return jac(lambda x: tick(x, zero), x0), jac(lambda u: tick(x0, u), np.zeros(6)), jac(wrench, x0)


def bandwidths(A, B, K, period: float, n_freq: int = 400) -> np.ndarray:
    """Per DOF, the gain crossover [rad/s] of the loop opened at plant input i: the highest
    frequency at which |L_ii(e^{j w T})| >= 1, L = -K (zI - A)^-1 B (law after plant, one tick
    of computation included); 0 where the loop gain never reaches 1."""
    omegas = np.logspace(-3, np.log10(0.95 * np.pi / period), n_freq)
    n = A.shape[0]
    loop = np.empty((n_freq, 6))
    for k, w in enumerate(omegas):
        loop[k] = np.abs(np.diag(K @ np.linalg.solve(np.exp(1j * w * period) * np.eye(n) - A, B)))
    out = np.zeros(6)
    for i in range(6):
        above = np.nonzero(loop[:, i] >= 1)[0]
        if above.size:
            out[i] = omegas[above[-1]]
    return out


def law_bandwidth(runner: LawRunner, law: Law) -> np.ndarray:
    return bandwidths(*linearise(runner, law), runner.period)


# --- the cost ----------------------------------------------------------------------------

def run_cost(result, period: float, duration: float) -> dict:
    """RMS |e|, energy and the cost term of one run (FAIL if it ended early)."""
    s = RunSummary.of("", result, period)
    complete = len(result.t) == int(round(duration / period)) + 1 and np.isfinite(s.rms_total)
    return {"rms": s.rms_total, "energy": s.energy,
            "cost": s.rms_total / E_SCALE + s.energy / ENERGY_SCALE if complete else FAIL}


def evaluate(runner: LawRunner, law: Law, paper: bool = False, duration: float = 120.0) -> dict:
    """Bandwidth check, then the two tuning runs: {"cost", "bandwidth", "runs": [...]}."""
    bw = law_bandwidth(runner, law)
    excess = float(np.max(bw / BANDWIDTH_LIMIT - 1.0))
    out = {"bandwidth": bw.round(4).tolist(), "gains": dict(law.gains)}
    if excess > 0:
        return {**out, "cost": FAIL * (1 + excess), "runs": []}
    runs = []
    for error in (0.0, TUNE_ERROR):
        cfg = SimConfig(duration=duration, param_error=error, seed=TUNE_SEED)
        r = (runner.sim.run(SCENARIOS["mission"], cfg, engine="c") if paper
             else runner.run(law, SCENARIOS["mission"], cfg))
        runs.append(run_cost(r, runner.period, duration))
    return {**out, "cost": float(np.mean([r["cost"] for r in runs])), "runs": runs}


# --- the paper's law: one generated folder per weight set ---------------------------------

def paper_spec(spec_path, weights: dict):
    """The spec with the paper's weights replaced: R = r1, q1 = 1, q2 per DOF class, K_theta
    scaled (the spec's groups, or 1.0 where it has none)."""
    if sys.version_info >= (3, 11):
        import tomllib
    else:  # pragma: no cover
        import tomli as tomllib

    data = tomllib.loads(specmod.resolve(spec_path).read_text())
    c = data["control"]
    c["R"], c["q1"] = float(weights["r1"]), 1.0
    c["q2"] = [float(weights["q2_lin"])] * 3 + [float(weights["q2_rot"])] * 3
    k = c.get("K_theta", 1.0)
    groups = c.get("adapt", ["mass", "damping", "restoring"])
    k = {g: (k.get(g, 1.0) if isinstance(k, dict) else float(k)) for g in groups}
    c["K_theta"] = {g: v * float(weights["K_theta_factor"]) for g, v in k.items()}
    return specmod.parse_spec(data)


def paper_folder(spec_path, weights: dict, out: Path) -> Path:
    """Generate (double) the spec with the paper's weights into ``out``."""
    from codegen.export.generate import render, write_files

    write_files(render(paper_spec(spec_path, weights), ("double",)), out)
    return out


# --- the search --------------------------------------------------------------------------

def nelder_mead(f, x0, step: float = 0.4, max_evals: int = MAX_EVALS, progress=None):
    """Minimise f over R^n from x0 (standard coefficients 1, 2, 0.5, 0.5); (x, f(x), evals)."""
    n = len(x0)
    simplex = [np.asarray(x0, float)] + [np.asarray(x0, float) + step * np.eye(n)[i] for i in range(n)]
    values = [f(x) for x in simplex]
    evals = n + 1
    while evals < max_evals:
        order = np.argsort(values)
        simplex, values = [simplex[i] for i in order], [values[i] for i in order]
        if progress:
            progress(evals, values[0])
        centre = np.mean(simplex[:-1], axis=0)
        xr = centre + (centre - simplex[-1])
        fr = f(xr)
        evals += 1
        if fr < values[0]:
            xe = centre + 2 * (centre - simplex[-1])
            fe = f(xe)
            evals += 1
            simplex[-1], values[-1] = (xe, fe) if fe < fr else (xr, fr)
        elif fr < values[-2]:
            simplex[-1], values[-1] = xr, fr
        else:
            xc = centre + 0.5 * (simplex[-1] - centre)
            fc = f(xc)
            evals += 1
            if fc < values[-1]:
                simplex[-1], values[-1] = xc, fc
            else:
                simplex = [simplex[0]] + [simplex[0] + 0.5 * (x - simplex[0]) for x in simplex[1:]]
                values = [values[0]] + [f(x) for x in simplex[1:]]
                evals += n
    best = int(np.argmin(values))
    return simplex[best], values[best], evals


def tune(law_name: str, spec_path, gen_dir: Path, scratch: Path, max_evals: int = MAX_EVALS,
         duration: float = 120.0, progress=None) -> dict:
    """Tune one law ("paper" or a baseline) by the procedure above; returns its frozen entry."""
    from codegen.sim.baselines import BASELINES

    paper = law_name == "paper"
    defaults = PAPER_START if paper else BASELINES[law_name].GAINS
    names = list(defaults)
    runner = None if paper else LawRunner(gen_dir)
    seen: dict = {}

    def cost(logx):
        gains = {k: float(np.exp(v)) for k, v in zip(names, logx)}
        key = tuple(round(v, 6) for v in logx)
        if key not in seen:
            if paper:
                folder = paper_folder(spec_path, gains, scratch / f"candidate_{len(seen)}")
                r = LawRunner(folder)
                seen[key] = evaluate(r, PaperLaw(r.lib), paper=True, duration=duration)
                seen[key]["gains"] = gains
                shutil.rmtree(folder, ignore_errors=True)
            else:
                seen[key] = evaluate(runner, BASELINES[law_name](**gains), duration=duration)
        return seen[key]["cost"]

    x, _, evals = nelder_mead(cost, np.log([defaults[k] for k in names]), max_evals=max_evals,
                              progress=progress)
    best = seen[tuple(round(v, 6) for v in x)]
    return {"gains": best["gains"], "cost": best["cost"], "bandwidth": best["bandwidth"],
            "runs": best["runs"], "evaluations": evals}


def read_tuned(path: Path = TUNED_FILE) -> dict:
    return json.loads(path.read_text()) if path.is_file() else {}


def write_tuned(vehicle: str, entries: dict, command: str, path: Path = TUNED_FILE) -> None:
    """Freeze ``entries`` (law -> result) for ``vehicle``, keeping its other laws' entries (read
    afresh, so that laws tuned in parallel processes do not overwrite each other)."""
    data = read_tuned(path)
    laws = {**data.get(vehicle, {}).get("laws", {}), **entries}
    data[vehicle] = {"command": command, "procedure": procedure(), "laws": laws}
    path.write_text(json.dumps(data, indent=2, sort_keys=True) + "\n")


def procedure() -> dict:
    """The settings of the procedure, frozen next to its result."""
    return {"scenario": "mission", "duration_s": 120.0, "param_error": TUNE_ERROR,
            "seed": TUNE_SEED, "cost": f"mean(rms/{E_SCALE} + energy/{ENERGY_SCALE})",
            "bandwidth_limit_rad_s": BANDWIDTH_LIMIT.tolist(), "max_evals": MAX_EVALS}
