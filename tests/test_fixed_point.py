"""The fixed-point Eigen scalar (c_runtime/eigen/fixed_point.hpp) passes its self-checking C++ test.

test_fixed_point.cpp measures every operation against long-double references and exact integer
residuals and prints one line per figure, ``figure <format> <name> <value> <limit> ok|FAIL``.
This module compiles it with warnings as errors, runs it and checks the figures it reports.
"""

from __future__ import annotations

import shlex
import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
EIGEN_DIR = ROOT / "c_runtime" / "eigen"
SOURCE = EIGEN_DIR / "test_fixed_point.cpp"
CXXFLAGS = ["-std=c++17", "-O1", "-Wall", "-Wextra", "-Werror"]   # -O1: compile time (results alike)
FORMATS = ("Q64", "Q32", "Q8_24", "Q7_8")


def find_eigen() -> Path | None:
    """Eigen's include folder: from `pkg-config --cflags eigen3`, else /usr/include/eigen3."""
    candidates: list[Path] = []
    if shutil.which("pkg-config"):
        try:
            out = subprocess.run(["pkg-config", "--cflags", "eigen3"], capture_output=True,
                                 text=True, timeout=30, check=False)
            if out.returncode == 0:
                candidates += [Path(f[2:]) for f in shlex.split(out.stdout) if f.startswith("-I")]
        except (OSError, subprocess.TimeoutExpired):
            pass
    candidates.append(Path("/usr/include/eigen3"))
    for c in candidates:
        if (c / "Eigen" / "Core").is_file():
            return c
    return None


def parse_figures(stdout: str) -> dict[tuple[str, str], tuple[float, float, bool]]:
    """{(format, name): (value, limit, ok)} from the program's `figure` lines."""
    figures = {}
    for line in stdout.splitlines():
        parts = line.split()
        if len(parts) == 6 and parts[0] == "figure":
            _, fmt, name, value, limit, status = parts
            figures[(fmt, name)] = (float(value), float(limit), status == "ok")
    return figures


@pytest.fixture(scope="module")
def run_output(tmp_path_factory) -> str:
    if shutil.which("g++") is None:
        pytest.skip("g++ is not installed: cannot build the fixed-point test program")
    eigen = find_eigen()
    if eigen is None:
        pytest.skip("Eigen headers not found (pkg-config eigen3, /usr/include/eigen3/Eigen/Core); "
                    "install libeigen3-dev")
    exe = tmp_path_factory.mktemp("fixed_point") / "test_fixed_point"
    cmd = ["g++", *CXXFLAGS, f"-I{eigen}", f"-I{EIGEN_DIR}", str(SOURCE), "-o", str(exe)]
    build = subprocess.run(cmd, capture_output=True, text=True, timeout=900, check=False)
    assert build.returncode == 0, f"compile failed: {shlex.join(cmd)}\n{build.stderr[-8000:]}"
    run = subprocess.run([str(exe)], capture_output=True, text=True, timeout=300, check=False)
    print(run.stdout)  # the measured figures, visible with `pytest -s` or on failure
    assert run.returncode == 0, f"test_fixed_point failed (exit {run.returncode}):\n" + "\n".join(
        line for line in run.stdout.splitlines() if "FAIL" in line) + run.stderr
    return run.stdout


def test_program_passes(run_output):
    last = run_output.strip().splitlines()[-1]
    assert last.startswith("summary") and last.endswith("failures=0"), last
    assert "FAIL" not in run_output


def test_all_figures_reported_and_within_limits(run_output):
    figures = parse_figures(run_output)
    for fmt in FORMATS:
        for name in ("mul_exact_residual_lsb", "div_exact_residual_lsb", "sqrt_err_lsb",
                     "sin_err_lsb_abs_le_100", "cos_err_lsb_full_range", "floor_ceil_abs_mismatches"):
            assert (fmt, name) in figures, f"figure {fmt} {name} missing"
    for fmt in ("Q64", "Q32"):
        for name in ("eigen_matvec_6x6_err_lsb", "ldlt_solve_err_lsb_per_cond",
                     "llt_solve_err_lsb_per_cond", "eigen_norm_err_over_bound"):
            assert (fmt, name) in figures, f"figure {fmt} {name} missing"
    bad = {k: v for k, v in figures.items() if not v[2] or v[0] > v[1]}
    assert not bad, f"figures over their limits: {bad}"
    print("\n".join(f"{fmt:6s} {name:38s} {v:.4g} (limit {lim:.4g})"
                    for (fmt, name), (v, lim, _) in sorted(figures.items())))


def test_headline_accuracy(run_output):
    """The accuracy the header documents: correctly rounded * / sqrt, trig within 1 LSB."""
    figures = parse_figures(run_output)
    for fmt in FORMATS:
        assert figures[(fmt, "add_err_lsb")][0] == 0
        assert figures[(fmt, "mul_exact_residual_lsb")][0] <= 0.5
        assert figures[(fmt, "div_exact_residual_lsb")][0] <= 0.5
        assert figures[(fmt, "sqrt_not_correctly_rounded")][0] == 0
        for name in ("sin_err_lsb_abs_le_100", "cos_err_lsb_abs_le_100",
                     "sin_err_lsb_full_range", "cos_err_lsb_full_range"):
            assert figures[(fmt, name)][0] <= 1.0, (fmt, name)
