"""`uvac compare`: the paper's law against the laws people fly today, on the same missions
(the runs, conditions, laws and campaign mode: docs/compare.md). Every law flies the controller
interface of codegen/sim/controller.py with the gains frozen by codegen/sim/tuning.py and the
same wrong model (the simulator's sign pattern, seed 0); the paper's law is its generated C loop.
"""

from __future__ import annotations

import textwrap
from dataclasses import dataclass
from functools import cache, partial
from pathlib import Path

import numpy as np

from codegen.bindings.clib import read_manifest
from codegen.sim.baselines import BASELINES
from codegen.sim.campaign import map_chunks, run_metrics, sample_runs
from codegen.sim.controller import LawRunner, PaperLaw
from codegen.sim.mission import MISSION, RunSummary
from codegen.sim.plots import pyplot, save
from codegen.sim.results import SimConfig
from codegen.sim.scenarios import SCENARIOS, STATION_OFFSET
from codegen.sim.tuning import paper_folder, read_tuned

RUNS = {"mission": ("mission", MISSION["duration"], np.zeros(6)),
        "station": ("station", 60.0, STATION_OFFSET)}
CONDITIONS = {"nominal": (0.0, (0.0, 0.0, 0.0)),
              "30 % error": (MISSION["param_error"], (0.0, 0.0, 0.0)),
              "30 % error + current": (MISSION["param_error"], MISSION["current"])}
LAWS = ("paper", "paper, no adaptation", "ardusub", "fossen", "smc")
LABELS = {"paper": "paper (adaptive)", "paper, no adaptation": "paper (no adaptation)",
          "ardusub": "ArduSub cascade PID", "fossen": "Fossen nonlinear PID",
          "smc": "sliding mode (uuv_simulator)"}


@dataclass
class Contenders:
    """The laws of a comparison: the vehicle's runner, the paper's tuned folder and every gain."""
    gen_dir: Path
    paper_dir: Path
    gains: dict            # law -> gains (the paper's: its weights)
    source: str            # which vehicle's frozen gains ("" when untuned)

    def runner(self, law: str) -> LawRunner:
        return _runner(Path(self.paper_dir if law.startswith("paper") else self.gen_dir).resolve())

    def make(self, law: str, runner: LawRunner):
        return PaperLaw(runner.lib) if law.startswith("paper") else BASELINES[law](**self.gains[law])


@cache
def _runner(folder: Path) -> LawRunner:   # one runner per folder and process
    return LawRunner(folder)


def contenders(spec, gen_dir: Path, out_dir: Path, tuned: dict | None = None) -> Contenders:
    """The tuned laws of ``spec``: its own frozen gains, else the default vehicle's (the baselines'
    gains are normalised by the vehicle's model), else the published defaults."""
    from codegen.spec import DEFAULT_VEHICLE

    tuned = read_tuned() if tuned is None else tuned
    source = spec.name if spec.name in tuned else (DEFAULT_VEHICLE if DEFAULT_VEHICLE in tuned else "")
    laws = tuned[source]["laws"] if source else {}
    gains = {name: dict(laws[name]["gains"]) if name in laws else dict(cls.GAINS)
             for name, cls in BASELINES.items()}
    if source == spec.name and "paper" in laws:   # its own frozen weights, generated
        gains["paper"] = dict(laws["paper"]["gains"])
        paper_dir = paper_folder(spec.path, gains["paper"],
                                 Path(out_dir) / "generated" / f"{spec.name}_tuned")
    else:   # the weights of its own [control] table: the folder as generated
        c = spec.control
        gains["paper"] = {"r": [float(x) for x in c.r], "q1": float(c.q1),
                          "q2": [float(x) for x in c.q2]}
        paper_dir = Path(gen_dir)
    return Contenders(Path(gen_dir), paper_dir, gains, source)


def fly(c: Contenders, law: str, scenario, cfg: SimConfig):
    """One run of one law (the paper's in its C loop)."""
    runner = c.runner(law)
    if law.startswith("paper"):
        cfg.adaptive = law == "paper"
        return runner.sim.run(scenario, cfg, engine="c")
    return runner.run(c.make(law, runner), scenario, cfg)


def run_matrix(c: Contenders, duration_scale: float = 1.0, realism: dict | None = None,
               progress=None) -> dict:
    """{(run, condition, law): (RunSummary, SimResult)} over RUNS x CONDITIONS x LAWS."""
    out = {}
    for run, (scenario, duration, offset) in RUNS.items():
        for condition, (error, current) in CONDITIONS.items():
            for law in LAWS:
                if progress:
                    progress(run, condition, law)
                cfg = SimConfig(duration=duration * duration_scale, param_error=error,
                                current=np.array(current, float), initial_error=offset,
                                **(realism or {}))
                r = fly(c, law, SCENARIOS[scenario], cfg)
                summary = RunSummary.of(LABELS[law], r, c.runner("ardusub").period)
                out[(run, condition, law)] = (summary, r)
    return out


def table(results: dict, vehicle: str, duration_scale: float = 1.0) -> str:
    """Markdown: per run (its duration scaled), one row per (condition, law)."""
    dofs = ("x [m]", "y [m]", "z [m]", "roll", "pitch", "yaw")
    head = (["condition", "law", "RMS ‖e‖"] + [f"RMS {d}" for d in dofs]
            + ["energy [N s]", "max thrust [N]", "saturated [s]"])
    lines = [f"# `uvac compare {vehicle}`", ""]
    for run, (_, duration, offset) in RUNS.items():
        duration *= duration_scale
        what = (f"the {duration:g} s main mission" if run == "mission" else
                f"{duration:g} s of station keeping from an offset of {offset.tolist()} m, rad")
        lines += [f"## {run}: {what}", "", "| " + " | ".join(head) + " |", "|" + " --- |" * len(head)]
        for condition in CONDITIONS:
            for law in LAWS:
                key = (run, condition, law)
                if key not in results:
                    continue
                s = results[key][0]
                lines.append("| " + " | ".join(
                    [condition, s.label, f"{s.rms_total:.4f}"] + [f"{v:.4f}" for v in s.rms_dof]
                    + [f"{s.energy:.0f}", f"{s.max_thrust:.1f}", f"{s.time_saturated:.1f}"]) + " |")
        lines.append("")
    return "\n".join(lines)


def plot(results: dict, path: Path, title: str) -> None:
    """Position and attitude error norms over time: a column per run, a row per condition."""
    plt = pyplot()

    fig, axes = plt.subplots(len(CONDITIONS), len(RUNS), figsize=(13, 10), squeeze=False)
    for j, run in enumerate(RUNS):
        for i, condition in enumerate(CONDITIONS):
            ax = axes[i][j]
            for law in LAWS:
                if (run, condition, law) in results:
                    s, r = results[(run, condition, law)]
                    norm = np.linalg.norm(r.stacked("e"), axis=1)
                    # below 1e-5 (an exact start, a crossing) is left out, not drawn at a floor
                    ax.semilogy(r.t, np.where(norm > 1e-5, norm, np.nan), lw=0.9,
                                label=f"{s.label} ({s.rms_total:.3f})")
            ax.set_title(f"{run}, {condition}", fontsize=10)
            ax.set_ylabel("‖e‖ [m, rad]")
            ax.grid(alpha=0.3, which="both")
            ax.legend(fontsize=7)
        axes[-1][j].set_xlabel("t [s]")
    fig.suptitle(title + " (legend: RMS ‖e‖; values below 1e-5 left out)")
    save(fig, path)


# --- campaign: N sampled plants per law ---------------------------------------------------

def _campaign_chunk(gen_dir: str, paper_dir: str, law: str, gains: dict, cfg, runs) -> list:
    """Worker: the runs of one chunk for one law, (run index, metrics) each."""
    c = Contenders(Path(gen_dir), Path(paper_dir), gains, "")
    runner = c.runner(law)
    out = []
    for run in runs:
        sim_cfg = SimConfig(duration=cfg.duration, current=np.array(run.current), seed=run.seed,
                            noise=tuple(cfg.noise), thrust_lag=cfg.thrust_lag, delay=cfg.delay,
                            adaptive=law != "paper, no adaptation", plant_theta=run.theta)
        r = runner.run(c.make(law, runner), SCENARIOS["mission"], sim_cfg)   # model: nominal
        metrics = run_metrics(r, runner.period, cfg.duration)
        metrics["complete"] = len(r.t) == int(round(cfg.duration / runner.period)) + 1
        out.append((run.index, metrics))
    return out


def run_campaign(c: Contenders, cfg, dask_address=None, workers=None, progress=None) -> dict:
    """{law: [metrics per sampled run]}: every law on the same sampled plants, currents and
    noise seeds (codegen/sim/campaign.py's sampling), controllers starting from the nominal model."""
    runs = sample_runs(read_manifest(c.gen_dir), cfg)
    out = {}
    for law in LAWS:
        work = partial(_campaign_chunk, str(c.gen_dir), str(c.paper_dir), law, c.gains, cfg)
        step = (lambda n, total, law=law: progress(law, n, total)) if progress else None
        done = map_chunks(work, runs, dask_address, workers, step)
        out[law] = [metrics for _, metrics in sorted(done, key=lambda x: x[0])]
    return out


CAMPAIGN_METRICS = (("rms", "RMS ‖e‖"), ("rms_last30", "RMS ‖e‖, last 30 s"),
                    ("energy", "energy [N s]"), ("max_thrust", "max thrust [N]"),
                    ("saturated_s", "saturated [s]"))


def campaign_table(metrics: dict, cfg, vehicle: str) -> str:
    """Markdown: per metric and law, median / p95 / max over the sampled runs."""
    n = len(next(iter(metrics.values())))
    noise = ", ".join(f"{v:g}" for v in cfg.noise)
    lines = [f"## Campaign: {n} sampled plants per law", "",
             f"The {cfg.duration:g} s mission; true parameters ±{cfg.param_spread:.0%} (uniform) "
             f"around nominal, every controller's model nominal; current up to {cfg.current:g} m/s "
             f"in a random direction; measurement noise std {noise} (m, rad, m/s, rad/s); "
             f"seed {cfg.seed}. The same plants, currents and noise for every law.", "",
             "| law | " + " | ".join(f"{label}: median / p95 / max" for _, label in CAMPAIGN_METRICS)
             + " | incomplete runs |", "|" + " --- |" * (len(CAMPAIGN_METRICS) + 2)]
    for law, runs in metrics.items():
        cells = []
        for key, _ in CAMPAIGN_METRICS:
            v = np.array([m[key] for m in runs], float)
            cells.append(f"{np.median(v):.4g} / {np.percentile(v, 95):.4g} / {v.max():.4g}")
        lines.append(f"| {LABELS[law]} | " + " | ".join(cells)
                     + f" | {sum(not m['complete'] for m in runs)} |")
    return "\n".join(lines) + "\n"


def campaign_plot(metrics: dict, path: Path, title: str) -> None:
    """Box plots per law: RMS ‖e‖ and energy over the sampled runs."""
    plt = pyplot()

    fig, ax = plt.subplots(1, 3, figsize=(15, 4.5))
    laws = list(metrics)
    for a, (key, label) in zip(ax, (("rms", "RMS ‖e‖ [m, rad]"), ("rms_last30", "RMS ‖e‖, last 30 s"),
                                    ("energy", "energy [N s]"))):
        a.boxplot([[m[key] for m in metrics[law]] for law in laws], whis=(5, 95))
        a.set_xticks(range(1, len(laws) + 1), [textwrap.fill(LABELS[law], 14) for law in laws],
                     fontsize=7)
        a.set_ylabel(label)
        a.grid(alpha=0.3)
    ax[0].set_yscale("log")
    ax[1].set_yscale("log")
    fig.suptitle(title + " (boxes: quartiles, whiskers: 5-95 %)")
    save(fig, path)
