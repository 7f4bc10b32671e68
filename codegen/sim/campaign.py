"""Monte-Carlo campaign of the mission (docs/robustness.md, "Monte-Carlo campaign"). Runs go to
the local cores (a process pool) or, with `dask_address`, to a Dask distributed cluster: the same
work function either way.
"""

from __future__ import annotations

import csv
import json
import os
from concurrent.futures import ProcessPoolExecutor
from dataclasses import asdict, dataclass, field
from functools import partial
from pathlib import Path

import numpy as np

from codegen.bindings.clib import read_manifest
from codegen.facts import DOF_NAMES
from codegen.sim.plots import pyplot, save


@dataclass(frozen=True)
class CampaignConfig:
    runs: int = 100
    param_spread: float = 0.3            # relative, uniform
    noise: tuple = (0.02, 0.005, 0.02, 0.005)  # std: position [m], angle [rad], velocity [m/s], rate [rad/s]
    current: float = 0.2                 # m/s, maximum horizontal current (random direction)
    ballast: float = 2.0                 # N, largest ballast error: a constant extra down force
    duration: float = 120.0              # s, the `mission` scenario
    seed: int = 0
    thrust_lag: float | None = None      # s, every thruster's lag (None: the spec's)
    delay: int = 0                       # measurement delay [ticks]
    fail_rate: float = 0.0               # probability that a run loses one thruster for good


@dataclass
class Run:
    index: int
    theta: list          # true physical parameters
    current: list        # NED m/s
    seed: int
    external: list = field(default_factory=lambda: [0.0] * 6)   # N, N m: the ballast error
    failure: list | None = None   # [mask, start s, None]: a thruster lost for good (fail_rate)
    metrics: dict = field(default_factory=dict)


def sample_runs(manifest: dict, cfg: CampaignConfig) -> list[Run]:
    """The campaign's runs: true parameters (every physical parameter scaled by 1 + spread
    U(-1, 1), kept physical: masses and damping >= 0, M positive definite), a current of random
    direction, a ballast error and a noise seed each."""
    from codegen.oracle import evaluate

    names = [p["name"] for p in manifest["theta"]]
    nominal = np.array([p["nominal"] for p in manifest["theta"]])
    keep_sign = [k for k, n in enumerate(names) if n == "m" or n.startswith(("DL_", "DQ_", "MA_"))
                 and (len(n) == 4 or n[3] == n[4])]
    rng = np.random.default_rng(cfg.seed)
    runs = []
    while len(runs) < cfg.runs:
        theta = nominal * (1 + cfg.param_spread * rng.uniform(-1, 1, nominal.size))
        theta[keep_sign] = np.abs(theta[keep_sign])
        M = evaluate("mass_matrix", {"theta": theta}, names)["M"]
        if np.linalg.eigvalsh(M).min() <= 0:
            continue
        angle = rng.uniform(0, 2 * np.pi)
        speed = cfg.current * rng.uniform(0, 1)
        seed = int(rng.integers(1, 2**62))
        ballast = cfg.ballast * rng.uniform(-1, 1)
        runs.append(Run(len(runs), theta.tolist(), [speed * np.cos(angle), speed * np.sin(angle), 0.0],
                        seed, [0.0, 0.0, ballast, 0.0, 0.0, 0.0]))
    # failures from a stream of their own: a campaign without them draws what it always drew
    fail = np.random.default_rng([cfg.seed, 31])
    m = len(manifest["allocation"]["thrusters"])
    for run in runs:
        lost = fail.uniform() < cfg.fail_rate
        which, when = int(fail.integers(m)), fail.uniform(0.25, 0.75)
        if lost:
            run.failure = [1 << which, round(float(when * cfg.duration), 2), None]
    return runs


def run_metrics(r, period: float, duration: float) -> dict:
    """RMS |e| over a run of ``duration`` s and over its last 30 s, energy sum |f| dt [N s], the
    largest thrust [N] and the time saturated [s]: what every campaign reports of a run."""
    from codegen.sim.mission import RunSummary

    s = RunSummary.of("", r, period)
    return {"rms": s.rms_total, "rms_last30": r.rms_error(duration - 30.0)[0], "energy": s.energy,
            "max_thrust": s.max_thrust, "saturated_s": s.time_saturated}


_SIMULATORS: dict = {}  # per worker process: the simulator of a generated folder


def run_one(gen_dir: str, run: Run, cfg: CampaignConfig) -> Run:
    """One mission of the simulator's C engine (batch), returning the run with its metrics."""
    from codegen.sim.health import run_health
    from codegen.sim.simulator import SCENARIOS, SimConfig, Simulator

    sim = _SIMULATORS.get(gen_dir)
    if sim is None:
        sim = _SIMULATORS[gen_dir] = Simulator(Path(gen_dir))
    r = sim.run(SCENARIOS["mission"], SimConfig(
        duration=cfg.duration, current=np.array(run.current), external=np.array(run.external),
        plant_theta=np.array(run.theta), seed=run.seed, noise=cfg.noise,
        thrust_lag=cfg.thrust_lag, delay=cfg.delay,
        failure=tuple(run.failure) if run.failure else None), engine="c")
    n = np.column_stack([r[f"n_{t}"] for t in r.thrusters])
    health = run_health(r, sim.control, truth=sim.P @ np.array(run.theta))
    rms_dof = r.rms_error(cfg.duration - 30.0)[1]
    run.metrics = {
        **run_metrics(r, sim.control["period"], cfg.duration),
        "fault_ticks": int(r.faulted().sum()),
        "finite": bool(np.all(np.isfinite(n))),
        "ticks": len(r.t),
        **{f"rms_last30_{d}": float(v) for d, v in zip(DOF_NAMES, rms_dof)},
        "drift": health.drift,
        "outside": len(health.outside),
        "growth": health.growth,
        "warnings": health.warnings,
        "failure": "; ".join(health.failure_lines()) if health.failures else "",
        "lost_dofs": health.lost_dofs_names,
    }
    return run


def _run_many(gen_dir: str, cfg: CampaignConfig, runs: list[Run]) -> list[Run]:
    return [run_one(gen_dir, r, cfg) for r in runs]


def run_campaign(gen_dir: Path, cfg: CampaignConfig, dask_address: str | None = None,
                 workers: int | None = None, progress=None) -> list[Run]:
    """Run every sampled mission, locally in parallel or on a Dask cluster."""
    gen_dir = str(Path(gen_dir).resolve())
    runs = sample_runs(read_manifest(Path(gen_dir)), cfg)
    done = map_chunks(partial(_run_many, gen_dir, cfg), runs, dask_address, workers, progress)
    return sorted(done, key=lambda r: r.index)


def map_chunks(work, items: list, dask_address: str | None = None, workers: int | None = None,
               progress=None) -> list:
    """work(chunk) -> list over chunks of ``items``, on local processes or a Dask cluster (the
    back end of every campaign; ``work`` picklable); the results of all chunks, in completion
    order."""
    workers = workers or os.cpu_count() or 1
    n = max(1, workers * 4)
    chunks = [items[i::n] for i in range(n) if items[i::n]]
    if dask_address:
        from distributed import Client, as_completed

        pool = Client(dask_address)
        parts = (future.result() for future in as_completed(pool.map(work, chunks, pure=False)))
    else:
        pool = ProcessPoolExecutor(max_workers=workers)
        parts = pool.map(work, chunks)
    done: list = []
    with pool:
        for part in parts:
            done.extend(part)
            if progress:
                progress(len(done), len(items))
    return done


def write_outputs(runs: list[Run], cfg: CampaignConfig, out_dir: Path,
                  vehicle: str) -> tuple[str, int]:
    """runs.csv, summary.md (percentiles, worst cases, health) and campaign.png (distributions).
    Returns the summary and the number of unhealthy runs (see codegen.sim.health)."""
    from codegen.sim.health import DRIFT, GROWTH, SATURATED

    out_dir.mkdir(parents=True, exist_ok=True)
    keys = [k for k in runs[0].metrics if k != "warnings"]
    with open(out_dir / "runs.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["run", "seed", "current_n", "current_e", "ballast_N"] + keys + ["warnings"])
        for r in runs:
            w.writerow([r.index, r.seed, f"{r.current[0]:.4f}", f"{r.current[1]:.4f}",
                        f"{r.external[2]:.4f}"]
                       + [r.metrics[k] for k in keys] + [len(r.metrics["warnings"])])
    table = ["| metric | median | p95 | max |", "| --- | --- | --- | --- |"]
    for k in ("rms", "rms_last30", "energy", "max_thrust", "saturated_s", "fault_ticks",
              "drift", "growth"):
        v = np.array([r.metrics[k] for r in runs], float)
        table.append(f"| {k} | {np.median(v):.4g} | {np.percentile(v, 95):.4g} | {v.max():.4g} |")
    worst = sorted(runs, key=lambda r: -r.metrics["rms_last30"])[:5]
    lines = [f"# Monte-Carlo campaign of `{vehicle}`", "",
             f"{len(runs)} runs of the {cfg.duration:g} s mission in the C loop; true parameters "
             f"±{cfg.param_spread:.0%} (uniform) around nominal, controller starting from nominal "
             f"and adapting; measurement noise std (position, angle, velocity, rate) "
             f"{', '.join(f'{float(v):g}' for v in cfg.noise)} (m, rad, m/s, rad/s); "
             f"current up to {cfg.current:g} m/s in a random direction; a ballast error (constant "
             f"down force) up to ±{cfg.ballast:g} N. Settings: "
             f"{json.dumps(asdict(cfg))}.", "", *table, "",
             f"Runs with non-finite commands: {sum(not r.metrics['finite'] for r in runs)}.", "",
             *([f"Runs that lost a thruster (fail_rate {cfg.fail_rate:g}): "
                f"{sum(bool(r.failure) for r in runs)}; the failure and the DOFs lost are in "
                "runs.csv.", ""] if cfg.fail_rate else []),
             "Worst runs by RMS tracking error over the last 30 s:", "",
             "| run | rms_last30 | saturated [s] | current [m/s] |", "| --- | --- | --- | --- |"]
    lines += [f"| {r.index} | {r.metrics['rms_last30']:.4g} | {r.metrics['saturated_s']:.2f} | "
              f"{np.hypot(*r.current[:2]):.3f} |" for r in worst]
    unhealthy = [r for r in runs if r.metrics["warnings"]]
    lines += ["", "## Health", "",
              f"A run is unhealthy when a tick faulted, the thrusters were saturated more than "
              f"{SATURATED:.0%} of it, an estimate drifted more than {DRIFT:g}x its size from "
              f"the true value or left its physical range, or the last quarter's RMS error is above "
              f"{GROWTH:g}x that of the three quarters before (docs/simulation.md).", "",
              f"Unhealthy runs: {len(unhealthy)} of {len(runs)}."]
    if unhealthy:
        lines += ["", "| run | warnings |", "| --- | --- |"]
        lines += [f"| {r.index} | {'; '.join(r.metrics['warnings'])} |" for r in unhealthy[:20]]
        if len(unhealthy) > 20:
            lines.append(f"| ... | and {len(unhealthy) - 20} more runs |")
    text = "\n".join(lines) + "\n"
    (out_dir / "summary.md").write_text(text)

    plot_campaign(runs, out_dir / "campaign.png", f"{vehicle}: {len(runs)} runs of the "
                  f"{cfg.duration:g} s mission, parameters ±{cfg.param_spread:.0%}")
    return text, len(unhealthy)


def plot_campaign(runs: list[Run], path: Path, title: str) -> None:
    """The distributions over the runs: per-DOF RMS errors of the last 30 s (position in m, angles
    in degrees), the total RMS, the time saturated and the largest estimate drift, with the
    health thresholds drawn where they apply."""
    from matplotlib.ticker import MaxNLocator

    from codegen.sim.health import DRIFT

    plt = pyplot()

    def values(key):
        return np.array([r.metrics[key] for r in runs], float)

    fig, ax = plt.subplots(2, 3, figsize=(14, 7.5))
    ax = ax.ravel()
    ax[0].boxplot([values(f"rms_last30_{d}") for d in DOF_NAMES[:3]],
                  tick_labels=("north", "east", "down"))   # e's position part is in NED
    ax[0].set_ylabel("RMS error, last 30 s [m]")
    ax[0].set_title("position error (NED)")
    ax[1].boxplot([np.degrees(values(f"rms_last30_{d}")) for d in DOF_NAMES[3:]],
                  tick_labels=DOF_NAMES[3:])
    ax[1].set_ylabel("RMS error, last 30 s [deg]")
    ax[1].set_title("attitude error per DOF")
    histograms = (
        (2, "rms_last30", "RMS |e| last 30 s [m, rad mixed]", None, "total tracking error"),
        (3, "saturated_s", "time saturated [s]", None, "saturation"),
        (4, "drift", "largest |theta_hat - theta| / size", DRIFT, "estimate drift from the truth"),
        (5, "energy", "thrust integral sum |f| dt [N s]", None, "thrust effort"))
    for i, key, label, threshold, name in histograms:
        v = values(key)
        ax[i].hist(v, bins=min(30, max(5, len(v) // 3)), color="tab:blue", alpha=0.8)
        ax[i].axvline(np.median(v), color="k", lw=1, label=f"median {np.median(v):.3g}")
        ax[i].axvline(np.percentile(v, 95), color="k", lw=1, ls="--",
                      label=f"p95 {np.percentile(v, 95):.3g}")
        if threshold is not None:
            ax[i].axvline(threshold, color="tab:red", lw=1.5, label=f"warning above {threshold:g}")
        ax[i].set_xlabel(label)
        ax[i].set_ylabel("runs")
        ax[i].yaxis.set_major_locator(MaxNLocator(integer=True))   # a count of runs
        ax[i].set_title(name)
        ax[i].legend(fontsize=8)
    for a in ax:
        a.grid(alpha=0.3)
    fig.suptitle(title)
    save(fig, path)
