"""`make identify-bench`: identification measured end to end (docs/identify.md, "Measured").

1. A plant 30 % off bluerov2 (codegen/identify/specs.py perturbed, seed 1).
2. The excitation run against it: 300 s, the documented noise, thrust lag 0.1 s, the mission's
   current; `uvac identify` on its CSV.
3. The identified spec, the plant's true spec and the original generated, each flown
   non-adaptive on the main mission against the plant: RMS |e| side by side.
4. `uvac diff` of the original folder and the identified one.
5. The time of `uvac identify` on an hour of 100 Hz log (12 flights of 300 s), against the
   300 s log in the same process.
6. The excitation run flown through MAVLink (`uvac fly` against `uvac sim-vehicle` with the
   plant, two processes over UDP, 300 s in real time), identified from its tlog, and that spec's
   controller on the mission beside the others.
Writes out/bench/identify.md.
"""

from __future__ import annotations

import contextlib
import io
import re
import shutil
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tests"))

from codegen.cli.main import main  # noqa: E402
from codegen.identify.specs import perturbed  # noqa: E402
from codegen.sim.mission import MISSION  # noqa: E402
from codegen.spec import load_spec  # noqa: E402

OUT = ROOT / "out" / "identify"
REALISM = ["--thrust-lag", "0.1", "--noise", "0.02,0.005,0.02,0.005",
           "--current", ",".join(f"{v:g}" for v in MISSION["current"])]


def uvac(*argv) -> str:
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        code = main([str(a) for a in argv])
    if code not in (0, 3, 4):
        raise SystemExit(f"uvac {' '.join(map(str, argv))}: exit {code}\n{buf.getvalue()}")
    return buf.getvalue()


def rms(text: str) -> float:
    return float(re.search(r"RMS \|e\| whole run ([0-9.eE+-]+)", text).group(1))


def fly_and_identify(plant: Path) -> Path:
    """300 s of the excitation run through MAVLink: the plant (lag 0.1 s) behind `uvac
    sim-vehicle`, bluerov2's folder in `uvac fly`; `uvac identify` of the bridge's tlog."""
    from fly_rig import Flight

    from codegen.identify.specs import perturbed as plant_text
    from codegen.sim.simulator import Simulator
    from codegen.verify.generation import generate

    fly = "\n[fly]\nesc_arming_hold = 2.0\nstale_periods = 10\noverrun_periods = 5.0\n"
    spec = load_spec("bluerov2")
    d = OUT / "mavlink"
    shutil.rmtree(d, ignore_errors=True)
    d.mkdir(parents=True)
    own, vehicle = d / "bluerov2.toml", d / "plant.toml"
    own.write_text(spec.source + fly)
    vehicle.write_text(plant_text(spec, 0.3, seed=1, thrust_lag=0.1) + fly)
    gens = {p: d / p.stem for p in (own, vehicle)}
    for p, gen in gens.items():
        generate(load_spec(p), gen)
        Simulator(gen)
    flight = Flight(d, gens[vehicle])
    try:
        flight.start_vehicle("--current", REALISM[-1], "--noise", REALISM[3], duration=400)
        flight.gen = gens[own]
        flight.start_bridge("--scenario", "excite", "--no-adaptive", duration=300)
        if flight.wait_bridge(420) != 0:
            raise SystemExit(flight.output("bridge"))
    finally:
        flight.close()
    out = OUT / "bluerov2_tlog.toml"
    uvac("identify", own, flight.tlog, "-o", out, "--name", "bluerov2", "--thrust-lag", 0.1)
    return out


def main_bench() -> None:
    OUT.mkdir(parents=True, exist_ok=True)
    plant = OUT / "plant.toml"
    plant.write_text(perturbed(load_spec("bluerov2"), 0.3, seed=1))
    excite = OUT / "excite.csv"
    uvac("simulate", "bluerov2", "--scenario", "excite", "--duration", 300, "--no-adaptive",
         "--plant", plant, *REALISM, "--csv", excite, "--plot", OUT / "excite.png")
    new = OUT / "bluerov2_identified.toml"
    t0 = time.perf_counter()
    uvac("identify", "bluerov2", excite, "-o", new, "--thrust-lag", 0.1, "--name", "bluerov2")
    t_short = time.perf_counter() - t0
    for spec, gen in ((new, OUT / "gen_identified"), (plant, OUT / "gen_true")):
        shutil.rmtree(gen, ignore_errors=True)       # a folder of an earlier run's name
        uvac("generate", spec, "-o", gen)
    runs = {}
    for label, spec, gen in (("original spec", "bluerov2", ROOT / "generated" / "bluerov2"),
                             ("identified spec", new, OUT / "gen_identified"),
                             ("plant's true parameters", plant, OUT / "gen_true")):
        runs[label] = rms(uvac("simulate", spec, "--gen", gen, "--scenario", "mission",
                               "--no-adaptive", "--plant", plant, *REALISM))
    tlog_spec = fly_and_identify(plant)
    shutil.rmtree(OUT / "gen_tlog", ignore_errors=True)
    uvac("generate", tlog_spec, "-o", OUT / "gen_tlog")
    runs["identified from the MAVLink tlog"] = rms(uvac(
        "simulate", tlog_spec, "--gen", OUT / "gen_tlog", "--scenario", "mission",
        "--no-adaptive", "--plant", plant, *REALISM))
    diff = uvac("diff", ROOT / "generated" / "bluerov2", OUT / "gen_identified")
    # an hour of log: twelve flights of 300 s (other noise seeds would not change the cost)
    hour = [excite] * 12
    t0 = time.perf_counter()
    uvac("identify", "bluerov2", *hour, "-o", OUT / "hour.toml", "--thrust-lag", 0.1)
    t_hour = time.perf_counter() - t0
    table = (OUT / "bluerov2_identified.md").read_text()
    truth = runs["plant's true parameters"]
    lines = ["# Identification, measured (make identify-bench)", "",
             "Non-adaptive main mission against the plant 30 % off bluerov2 (lag 0.1 s, noise, "
             "the mission's current):", "", "| controller from | RMS |e| | / true |", "| --- | --- | --- |"]
    tlog_table = (OUT / "bluerov2_tlog.md").read_text()
    lines += [f"| {k} | {v:.4f} | {v / truth:.3f} |" for k, v in runs.items()]
    lines += ["", f"`uvac identify` on 300 s of 100 Hz log: {t_short:.2f} s; on an hour (12 x 300 s): "
              f"{t_hour:.2f} s (ratio {t_hour / t_short:.2f} for 12 x the data).", "",
              "## uvac diff generated/bluerov2 out/identify/gen_identified", "", "```",
              "\n".join(diff.strip().splitlines()[:60]), "```", "", "## The identification report", "", table,
              "## The identification report of the MAVLink tlog", "", tlog_table]
    bench = ROOT / "out" / "bench"
    bench.mkdir(parents=True, exist_ok=True)
    (bench / "identify.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines[:13]))
    print(f"wrote {bench / 'identify.md'}")


if __name__ == "__main__":
    main_bench()
