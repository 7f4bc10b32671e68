"""Real clients (issue 32, scope 4): MAVProxy, a ground station from PyPI, lists the simulated
vehicle's parameters, arms and disarms it; pymavlink's mavlogdump reads the bridge's tlog."""

from __future__ import annotations

import shutil
import subprocess
import sys
import time
from pathlib import Path

import pytest

from fly_rig import Flight, fly_folder, read_csv

BIN = Path(sys.executable).parent


def tool(name: str) -> Path:
    path = BIN / name
    if not path.exists() and shutil.which(name) is None:
        pytest.skip(f"{name} is not installed (the test extra of pyproject.toml installs it)")
    return path if path.exists() else Path(shutil.which(name))


@pytest.fixture(scope="module")
def gen(tmp_path_factory):
    return fly_folder(tmp_path_factory.mktemp("fly_clients"))


@pytest.fixture
def flight(tmp_path, gen):
    f = Flight(tmp_path, gen)
    yield f
    f.close()


def _wait_for(path: Path, text: str, timeout: float = 30.0) -> None:
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if text in path.read_text():
            return
        time.sleep(0.1)
    raise TimeoutError(f"{text!r} not in MAVProxy's output:\n{path.read_text()}")


def test_mavproxy_lists_parameters_arms_and_disarms(flight, tmp_path):
    mavproxy = tool("mavproxy.py")
    port = flight.start_vehicle(duration=60)
    out = tmp_path / "mavproxy.out"
    with open(out, "w") as sink:
        proc = subprocess.Popen([str(mavproxy), f"--master=udpout:127.0.0.1:{port}", "--no-state",
                                 "--nowait", "--default-modules=param,arm,mode"],
                                stdin=subprocess.PIPE, stdout=sink, stderr=subprocess.STDOUT,
                                text=True, cwd=tmp_path)
    flight.procs.append(proc)

    def say(line, expect):
        proc.stdin.write(line + "\n")
        proc.stdin.flush()
        _wait_for(out, expect)

    _wait_for(out, "online system 1")
    say("param fetch", "Received 37 parameters")
    say("param show SYSID_MYGCS", "SYSID_MYGCS      255.0")
    say("param show RC_OVERRIDE_TIME", "RC_OVERRIDE_TIME 3.0")
    say("arm throttle", "ARMED")
    say("disarm", "DISARMED")
    proc.stdin.write("exit\n")
    proc.stdin.close()
    try:
        proc.wait(30)
    except subprocess.TimeoutExpired:
        proc.kill()
    rows = read_csv(flight.vehicle_log)
    armed = [r["armed"] for r in rows]
    assert "1" in armed, "MAVProxy's arm did not reach the vehicle"
    assert "0" in armed[armed.index("1"):], "MAVProxy's disarm did not reach the vehicle"


def test_mavlogdump_reads_the_bridges_tlog(flight):
    dump = tool("mavlogdump.py")
    flight.start_vehicle(duration=40)
    flight.start_bridge(duration=1)
    assert flight.wait_bridge() == 0, flight.output("bridge")
    ticks = len(read_csv(flight.bridge_csv))
    res = subprocess.run([sys.executable, str(dump), "--types",
                          "RC_CHANNELS_OVERRIDE,ATTITUDE_QUATERNION,PARAM_VALUE,HEARTBEAT",
                          str(flight.tlog)], capture_output=True, text=True, timeout=120)
    assert res.returncode == 0, res.stderr
    lines = res.stdout.splitlines()
    overrides = [ln for ln in lines if "RC_CHANNELS_OVERRIDE" in ln]
    assert len(overrides) >= ticks                          # one per tick, plus the stop's
    assert sum("ATTITUDE_QUATERNION" in ln for ln in lines) >= 0.8 * 50 * ticks * 0.01
    assert any("SERVO1_FUNCTION" in ln and "param_value : 1.0" in ln for ln in lines)
    assert any("SERVO1_FUNCTION" in ln and "param_value : 33.0" in ln for ln in lines)
    assert any("type : 12" in ln and "autopilot : 3" in ln for ln in lines)  # an ArduPilot sub
    assert flight.summary()["voltage"] == 16.0               # BATTERY_STATUS, at 1 Hz
