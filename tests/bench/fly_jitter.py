"""`make fly-bench`: the bridge's tick-start jitter at 100 Hz while tests run beside it (issue
32; a benchmark, not a timed test). Flies `uvac fly` against `uvac sim-vehicle` for DURATION s
with LOAD copies of a pytest run looping beside them at normal priority, and reports the
lateness of each tick's start (start - due) from the bridge's CSV -> out/bench/fly_jitter.md.
Two flights: the CLI's defaults (both processes ask for SCHED_FIFO 10) and `--realtime 0` (both
under the default policy); the folder has the shipped [fly] thresholds."""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tests"))

from fly_rig import Flight, fly_folder, read_csv  # noqa: E402

DURATION = float(os.environ.get("UVAC_JITTER_SECONDS", "60"))
LOAD = int(os.environ.get("UVAC_JITTER_LOAD", "2"))
# the load: the test suite's pure-Python files, at the same (default) priority as everything else
LOAD_TESTS = ["tests/test_spec.py", "tests/test_fly_pwm.py", "tests/test_fly_supervisor.py"]


def measure(tmp: Path, gen: Path, options: list) -> tuple:
    """(ticks, p50, p99, p99.9, max [ms], trips after the hold) of one flight beside the load."""
    with tempfile.TemporaryDirectory(dir=tmp) as run:
        run = Path(run)
        load = [subprocess.Popen(["bash", "-c", f"while true; do {sys.executable} -m pytest -q "
                                  f"-p no:warnings -p no:cacheprovider {' '.join(LOAD_TESTS)} "
                                  ">/dev/null 2>&1; done"], cwd=ROOT, start_new_session=True)
                for _ in range(LOAD)]
        flight = Flight(run, gen)
        try:
            flight.start_vehicle(*options, duration=DURATION + 60)
            flight.start_bridge(*options, duration=DURATION)
            flight.wait_bridge(DURATION + 120)
        finally:
            flight.close()
            for p in load:
                os.killpg(p.pid, 9)
                p.wait()
        rows = read_csv(flight.bridge_csv)
        late = np.array([float(r["late_ms"]) for r in rows])
        trips = sum(int(r["reasons"]) != 0 for r in rows if float(r["t"]) > 2.5)
        return (len(late), *np.percentile(late, [50, 99, 99.9]), late.max(), trips)


def main() -> int:
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        gen = fly_folder(tmp)
        lines = []
        for label, options in (("the defaults (SCHED_FIFO 10)", []),
                               ("`--realtime 0` (normal scheduling)", ["--realtime", 0])):
            n, p50, p99, p999, mx, trips = measure(tmp, gen, options)
            lines.append(f"| {label} | {n} | {p50:.3f} | {p99:.3f} | {p999:.3f} | {mx:.3f} | {trips} |")
        text = (f"# Bridge tick-start jitter\n\n{time.strftime('%Y-%m-%d')}: `uvac fly` at 100 Hz "
                f"against `uvac sim-vehicle` over UDP for {DURATION:g} s, {LOAD} pytest runs "
                f"looping beside it at normal priority on {os.cpu_count()} cores; lateness = tick start - due.\n\n"
                "| both processes | ticks | p50 [ms] | p99 [ms] | p99.9 [ms] | max [ms] | trips after "
                "the hold |\n| --- | --- | --- | --- | --- | --- | --- |\n" + "\n".join(lines) + "\n")
    out = ROOT / "out" / "bench"
    out.mkdir(parents=True, exist_ok=True)
    (out / "fly_jitter.md").write_text(text)
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
