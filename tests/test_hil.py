"""Hardware in the loop in emulation (issue 33): the folder's STM32F405 firmware (firmware/, built
by its own CMake route) on QEMU's netduinoplus2 flies the mission against the SIL plant on the
host, frames over its UART. Judged against the float SIL on the same wire-quantised state (the
loop check's float bounds, tick for tick), and against what the host did to the wire (the
firmware's counters, the ticks it answered with its safe output)."""

from __future__ import annotations

import math
import subprocess
import sys
import time

import numpy as np
import pytest

from codegen import spec as specmod
from codegen.verify import firmware as fw
from codegen.verify.hil import RMS_TOLERANCE, WireFaults, _Encoder, run_hil
from codegen.verify.vectors import LOOP_FLOAT_BOUND

MISSING = fw.firmware_missing()
pytestmark = pytest.mark.skipif(MISSING is not None, reason=f"STM32F405 firmware: {MISSING}")
SECONDS = 20.0


@pytest.fixture(scope="module")
def folder(generated_dirs):
    return generated_dirs[specmod.DEFAULT_VEHICLE]


@pytest.fixture(scope="module")
def build(tmp_path_factory):
    return tmp_path_factory.mktemp("firmware")


@pytest.fixture(scope="module")
def clean(folder, build):
    return run_hil(folder, build, SECONDS)


def test_on_a_clean_link_the_firmware_flies_as_the_float_sil(clean):
    ticks = int(round(SECONDS / 0.01)) + 1
    assert len(clean.hil.t) == len(clean.sil.t) == clean.compared == ticks
    assert clean.worst_tau <= LOOP_FLOAT_BOUND and clean.worst_thrust <= LOOP_FLOAT_BOUND
    assert clean.flag_mismatches == 0
    rms_h, rms_s = clean.rms()
    assert abs(rms_h - rms_s) <= RMS_TOLERANCE and rms_h > 0.005     # it flew: errors, not zeros
    assert clean.counters["crc"] == 0 and clean.counters["frames"] == ticks
    assert clean.pwm_mismatches == 0     # SERVO_OUTPUT_RAW: the thruster table's map (pwm.py)
    assert clean.safe_ticks == [] and clean.problems() == []


def test_the_firmware_fits_and_its_tick_is_counted(clean):
    size = clean.size
    print(size, clean.instructions)
    assert size["flash"] <= fw.FLASH_BUDGET and size["ram"] + size["stack_reserve"] <= fw.RAM_BUDGET
    assert 500 < size["stack_used"] < size["stack_reserve"]     # painted, measured, within
    mean, worst = clean.instructions
    assert 1000 < mean <= worst < 50_000       # thousands of instructions: the PIL's order


def test_corrupted_and_dropped_frames_give_the_safe_output_on_those_ticks_only(folder, build, clean):
    run = run_hil(folder, build, SECONDS, WireFaults(corrupt=0.01, drop=0.01, seed=3))
    print(run.counters, run.injected)
    assert run.injected["corrupt"] > 5 and run.injected["drop"] > 5
    assert run.counters["crc"] == run.injected["corrupt"]
    late = set(run.safe_ticks) & run.host_late - run.affected   # the host's own lateness (load)
    assert run.counters["watchdog"] == run.injected["drop"] + len(late) and len(late) <= 2
    assert run.affected <= set(run.safe_ticks) <= run.affected | run.host_late
    assert run.problems() == []
    assert run.rms()[0] <= 1.2 * clean.rms()[0]


def test_repeated_late_and_noisy_frames_are_counted_and_change_nothing(folder, build, clean):
    run = run_hil(folder, build, 5.0, WireFaults(duplicate=0.03, late=0.03, garbage=0.03, seed=5))
    inj, c = run.injected, run.counters
    assert inj["duplicate"] > 3 and inj["late"] > 3 and inj["garbage_bytes"] > 60
    assert (c["repeated"], c["late"], c["noise"]) == (2 * inj["duplicate"], 2 * inj["late"],
                                                      inj["garbage_bytes"])
    assert run.safe_ticks == [] and run.problems() == []
    n = len(run.hil.t)
    assert np.array_equal(run.hil.stacked("tau")[:n], clean.hil.stacked("tau")[:n])


def _outputs(sock, parser, seconds: float) -> list:
    """The array-0 reports (the last frame of each tick) that arrive within ``seconds``."""
    out, end = [], time.monotonic() + seconds
    while time.monotonic() < end:
        sock.settimeout(max(0.01, end - time.monotonic()))
        try:
            data = sock.recv(65536)
        except OSError:
            continue
        out += [m for m in parser.parse_buffer(data) or []
                if m.get_type() == "DEBUG_FLOAT_ARRAY" and m.array_id == 0]
    return out


def test_a_silent_host_and_a_burst_of_garbage_get_the_safe_output_then_it_recovers(folder, build):
    elf = fw.build_firmware(folder, build)
    enc = _Encoder()
    eta, nu = np.array([0, 0, 1.0, 0, 0, 0]), np.zeros(6)
    with fw.Board(elf) as board:
        parser = board.parser
        assert board.boot == [8.0, pytest.approx(0.01), 168e6]    # thrusters, period, clock
        board.sock.sendall(enc.setpoint(np.array([0, 0, 1.0, 0, 0, 0])))
        for k in range(20):
            board.sock.sendall(b"".join(enc.state(10 * k, eta, nu)))
        got = _outputs(board.sock, parser, 1.2)    # then the host says nothing for about 1.2 s
        assert [m.time_usec for m in got[:20]] == [10_000 * k for k in range(20)]
        assert not any(int(m.data[0]) & fw.FW_FLAG_LINK for m in got[:20])
        silent = got[20:]   # a tick answered each timeout (10 periods), repeats in between
        assert all(int(m.data[0]) & fw.FW_FLAG_LINK for m in silent)
        assert 60 <= len(silent) <= 115                      # one a period after 10 periods
        tags = sorted({m.time_usec for m in silent})
        assert tags == [200_000 + 10_000 * k for k in range(len(tags))] and 6 <= len(tags) <= 12
        assert [m.time_usec for m in silent] == sorted(m.time_usec for m in silent)
        assert silent[-1].data[12] == len(tags) and silent[-1].data[19] == len(silent) - len(tags)
        rng = np.random.default_rng(7)
        board.sock.sendall(bytes(rng.integers(0, 256, 3000, dtype=np.uint8)))   # with start bytes
        t_ms = (max(tags) + 10_000) // 1000 + 500             # later than the firmware's last tick
        for k in range(30):
            board.sock.sendall(b"".join(enc.state(t_ms + 10 * k, eta, nu)))
        after = _outputs(board.sock, parser, 1.0)
        assert board.alive
        normal = [m for m in after if not int(m.data[0]) & fw.FW_FLAG_LINK]
        assert len(normal) >= 25 and normal[-1].time_usec == (t_ms + 290) * 1000
        assert normal[-1].data[13] > 0                       # the burst's bytes were counted


def test_uvac_hil_writes_its_csv_plot_and_summary(folder, tmp_path):
    proc = subprocess.run([sys.executable, "-m", "codegen.cli", "hil",
                           specmod.DEFAULT_VEHICLE, "--gen", str(folder), "--duration", "2",
                           "-o", str(tmp_path)], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr[-2000:]
    for name in ("hil.csv", "sil.csv", "hil.png", "summary.md"):
        assert (tmp_path / name).stat().st_size > 100
    assert "every promise held" in (tmp_path / "summary.md").read_text()


def test_the_whole_120_s_mission_on_the_emulated_stm32f405(folder, build):
    """The acceptance run (slow): 120 s clean, and with 1 % corrupted and 1 % dropped."""
    clean = run_hil(folder, build, 120.0)
    print(clean.problems(), clean.rms(), clean.worst_tau, clean.worst_thrust, clean.seconds)
    assert clean.problems() == [] and clean.compared == 12001
    faulty = run_hil(folder, build, 120.0, WireFaults(corrupt=0.01, drop=0.01, seed=11))
    print(faulty.counters, faulty.injected, faulty.rms())
    assert faulty.problems() == [] and faulty.rms()[0] <= 1.2 * clean.rms()[0]
    assert math.isfinite(faulty.rms()[0])


def test_a_quaternion_folder_flies_on_the_firmware_too(quaternion_dir, tmp_path):
    """The firmware hands q to a quaternion loop (7-number poses) and the yaw set-point as q."""
    run = run_hil(quaternion_dir, tmp_path, 3.0)
    assert run.problems() == [] and run.compared == 301
    assert run.worst_tau <= LOOP_FLOAT_BOUND and run.rms()[0] > 0.001


@pytest.mark.parametrize("period, thrusters, words", [
    (0.01, 8, []), (0.0125, 8, ["whole ms"]), (0.2, 8, ["24-bit reload"]),
    (0.02, 33, ["32 commands"])])
def test_the_link_limits_name_the_field_and_the_rule(period, thrusters, words):
    limits = fw.link_limits({"control": {"period": period}, "allocation": {"thrusters": [{}] * thrusters}})
    assert len(limits) == len(words) and all(w in l for w, l in zip(words, limits))


def test_drops_in_a_row_are_each_answered_a_timeout_later(folder, build):
    """A lost tick right after a lost tick: the watchdog answers one tick per timeout."""
    run = run_hil(folder, build, 2.0, WireFaults(drop=0.2, seed=2))
    ticks = sorted(run.affected)
    assert any(b == a + 1 for a, b in zip(ticks, ticks[1:]))      # some in a row
    assert run.counters["watchdog"] == run.injected["drop"] and run.problems() == []
