"""The two processes of a flight through MAVLink for the tests: `uvac sim-vehicle` on a free
UDP port and `uvac fly` against it, both killed at teardown (tests/test_fly_*.py)."""

from __future__ import annotations

import csv
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

from codegen import spec as specmod
from codegen.bindings.loop import LoopLibrary
from codegen.sim.simulator import Simulator
from codegen.verify.generation import generate

HOLD = 2.0     # s: the test specs' fly.esc_arming_hold (the ESCs' own 2 s)


TABLE_FILES = ("t200_12V.csv", "t200_16V.csv")
TABLE_LIMIT = 28.0   # N: the table folder's thrust limits, within the 12 V sheet's -28.44..36.28


def fly_folder(root: Path, name: str = "bh_fly", fly: str = "", quaternion: bool = False,
               table: bool = False) -> Path:
    """The default vehicle generated with a [fly] table (hold 2 s, plus ``fly`` lines; in
    quaternion attitude if asked; with the synthetic maker's sheets at 12 V and 16 V of
    tests/thrust_table_data.py as the T200's pwm_table and thrust limits +-TABLE_LIMIT if
    ``table``), its loop and model libraries built (so two processes never build at once)."""
    text = specmod.resolve(specmod.DEFAULT_VEHICLE).read_text()
    if table:
        from thrust_table_data import write_sheet
        for file, volts in zip(TABLE_FILES, (12.0, 16.0)):
            write_sheet(root / file, volts)
        files = ", ".join(f'"{f}"' for f in TABLE_FILES)
        text = text.replace("[thrust_models.T200]\n", f"[thrust_models.T200]\npwm_table = [{files}]\n", 1)
        text = text.replace("thrust_min = -30.4", f"thrust_min = {-TABLE_LIMIT}")
        text = text.replace("thrust_max = 30.4", f"thrust_max = {TABLE_LIMIT}")
    if quaternion:
        text = text.replace("\nprojection = true", '\nattitude = "quaternion"\nprojection = true', 1)
    text = text.replace(f'name = "{specmod.DEFAULT_VEHICLE}"', f'name = "{name}"', 1)
    text += f"\n[fly]\nesc_arming_hold = {HOLD}\n{fly}"
    path = root / f"{name}.toml"
    path.write_text(text)
    gen = root / name
    generate(specmod.load_spec(path), gen)
    LoopLibrary(gen)
    Simulator(gen)
    return gen


def uvac(*args) -> list[str]:
    return [sys.executable, "-m", "codegen.cli", *map(str, args)]


class Flight:
    """A simulated vehicle and a bridge in ``tmp``; :meth:`close` kills whatever still runs."""

    def __init__(self, tmp: Path, gen: Path):
        self.tmp, self.gen = Path(tmp), Path(gen)
        self.procs: list[subprocess.Popen] = []
        self.vehicle_log, self.bridge_csv = self.tmp / "vehicle.csv", self.tmp / "bridge.csv"
        self.tlog, self.summary_file = self.tmp / "bridge.tlog", self.tmp / "summary.json"
        self.port = None

    def start_vehicle(self, *options, duration: float = 60.0, timeout: float = 60.0) -> int:
        port_file = self.tmp / "port.json"
        self.vehicle = self._spawn(uvac("sim-vehicle", self.gen, "--port", 0, "--port-file",
                                        port_file, "--log", self.vehicle_log, "--duration",
                                        duration, *options), "vehicle")
        end = time.monotonic() + timeout
        while not port_file.exists():
            if self.vehicle.poll() is not None or time.monotonic() > end:
                raise RuntimeError("sim-vehicle did not start: "
                                   + (self.tmp / "vehicle.err").read_text())
            time.sleep(0.1)
        time.sleep(0.1)
        self.port = json.loads(port_file.read_text())["port"]
        return self.port

    def start_bridge(self, *options, duration: float = 5.0):
        self.bridge = self._spawn(uvac("fly", self.gen, "--connection",
                                       f"udpout:127.0.0.1:{self.port}", "--arm", "--duration",
                                       duration, "--csv", self.bridge_csv, "--tlog", self.tlog,
                                       "--summary", self.summary_file, *options), "bridge")
        return self.bridge

    def _spawn(self, cmd, name):
        out = open(self.tmp / f"{name}.out", "w")
        err = open(self.tmp / f"{name}.err", "w")
        env = dict(os.environ, PYTHONUNBUFFERED="1")
        p = subprocess.Popen(cmd, stdout=out, stderr=err, env=env, cwd=self.tmp)
        self.procs.append(p)
        return p

    def wait_bridge(self, timeout: float = 120.0) -> int:
        return self.bridge.wait(timeout)

    def wait_rows(self, path: Path, predicate, timeout: float = 60.0) -> list[dict]:
        """Poll a CSV until a row satisfies ``predicate``; the rows so far."""
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            rows = read_csv(path) if path.exists() else []
            if any(predicate(r) for r in rows):
                return rows
            time.sleep(0.2)
        raise TimeoutError(f"no row of {path.name} met the condition in {timeout:g} s")

    def policies(self) -> dict:
        """The scheduling policy of each running process, as it flies (after the bridge's first
        logged tick): {"vehicle": ..., "bridge": ...}, os.SCHED_* values."""
        self.wait_rows(self.bridge_csv, lambda r: True)
        return {"vehicle": os.sched_getscheduler(self.vehicle.pid),
                "bridge": os.sched_getscheduler(self.bridge.pid)}

    def signal_bridge(self, sig) -> None:
        os.kill(self.bridge.pid, sig)

    def output(self, name: str) -> str:
        return (self.tmp / f"{name}.out").read_text() + (self.tmp / f"{name}.err").read_text()

    def summary(self) -> dict:
        return json.loads(self.summary_file.read_text())

    def close(self) -> None:
        for p in self.procs:
            if p.poll() is None:
                p.send_signal(signal.SIGKILL)
                p.wait(10)


def read_csv(path: Path) -> list[dict]:
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return rows[:-1] if rows and None in rows[-1].values() else rows   # a half-written last row


def pulses(row: dict, names) -> list[int]:
    return [int(row[f"pwm_{n}"]) for n in names]
