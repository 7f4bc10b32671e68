"""`make check` in the generated folder: the oracle's reference vectors (test/vectors.h) replayed
by a plain C99 program (test/check.c) through the generated functions and the embedded loop,
with any C compiler, from a copy of the folder outside the repository, and under CTest; it
names a planted wrong coefficient, and its vectors come from the oracle, not the model."""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from codegen import spec as specmod
from codegen.export.generate import write_files
from codegen.facts import FLAGS
from codegen.verify.generation import render_folder
from codegen.verify.target_check import parse_check_output
from codegen.verify.vectors import coverage, reference_vectors

ROOT = Path(__file__).resolve().parents[1]
DEFAULT = specmod.DEFAULT_VEHICLE
LOOP_CHECKS = ["loop.tau", "loop.F(n)", "loop.flags"]


def _copy(src: Path, dst: Path) -> Path:
    shutil.copytree(src, dst, ignore=shutil.ignore_patterns("build", "build-*"))
    return dst


def _make_check(folder: Path, **variables):
    env = {k: v for k, v in os.environ.items() if k not in ("PRECISION", "CFLAGS", "CC")}
    cmd = ["make", "-C", str(folder), "check", *(f"{k}={v}" for k, v in variables.items())]
    proc = subprocess.run(cmd, capture_output=True, text=True, env=env)
    return proc, parse_check_output(proc.stdout)


def _checks(folder: Path) -> list[str]:
    manifest = json.loads((folder / "manifest.json").read_text())
    return [f["name"] for f in manifest["functions"]] + (LOOP_CHECKS if manifest["control"] else [])


@pytest.mark.parametrize("cc,cflags", [("gcc", None), ("clang", "-O1")])
def test_make_check_passes_on_a_copy_outside_the_repository(tmp_path, cc, cflags):
    """The committed folder, copied out of the tree: `make check` builds and passes, double and
    float, with gcc (default flags) and clang (CFLAGS override); nothing points back in."""
    if shutil.which(cc) is None:
        pytest.skip(f"{cc} not installed")
    folder = _copy(ROOT / "generated" / DEFAULT, tmp_path / "vendor" / DEFAULT)
    for path in folder.rglob("*"):
        if path.is_file():
            assert str(ROOT) not in path.read_text(errors="replace"), path
    proc, runs = _make_check(folder, CC=cc, **({"CFLAGS": cflags} if cflags else {}))
    print(proc.stdout)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert re.search(rf"^{cc} .*{re.escape(cflags or '-O2')} ", proc.stdout, re.M)  # the override took
    assert [r.precision for r in runs] == ["double", "float"]
    for r in runs:
        assert list(r.rows) == _checks(folder) and not r.failures
        assert (r.passed, r.failed) == (len(_checks(folder)), 0)
    errors = {r.precision: max(e for n, (e, *_) in r.rows.items() if not n.startswith("loop."))
              for r in runs}
    assert errors["double"] <= 1e-12 < 1e-8 < errors["float"]   # really two precisions
    # other flags in the same folder rebuild the self-test, not replay the last compiler's
    again = "-O1 -g" if cflags is None else "-O2"
    proc, runs = _make_check(folder, CC=cc, CFLAGS=again)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert len(re.findall(rf"^{cc} .*{re.escape(again)} ", proc.stdout, re.M)) == 2, proc.stdout


@pytest.mark.parametrize("name", [v for v in specmod.shipped_vehicles() if v != DEFAULT])
def test_make_check_passes_for_every_shipped_vehicle(tmp_path, name):
    folder = _copy(ROOT / "generated" / name, tmp_path / name)
    proc, runs = _make_check(folder, CFLAGS="-O0")
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert len(runs) == 2 and all(r.failed == 0 and r.passed > 0 for r in runs)


@pytest.mark.skipif(shutil.which("cmake") is None or shutil.which("ctest") is None,
                    reason="cmake/ctest not installed")
def test_make_check_runs_under_ctest(tmp_path):
    folder = _copy(ROOT / "generated" / DEFAULT, tmp_path / DEFAULT)
    build = tmp_path / "build-cmake"
    for cmd in (["cmake", "-S", str(folder), "-B", str(build)], ["cmake", "--build", str(build), "-j", "2"]):
        proc = subprocess.run(cmd, capture_output=True, text=True)
        assert proc.returncode == 0, proc.stdout + proc.stderr
    proc = subprocess.run(["ctest", "--output-on-failure"], cwd=build, capture_output=True, text=True)
    print(proc.stdout)
    assert proc.returncode == 0
    assert "100% tests passed, 0 tests failed out of 2" in proc.stdout


def _flip_first_constant(code: str, prefix: str, function: str) -> str:
    """Negate the first non-zero numeric constant in the CasADi body of one function."""
    static = re.search(rf"int {prefix}_{function}_casadi\([^)]*\)\s*\{{[^}}]*?return (casadi_f\d+)\(", code)
    start = code.index(f"static int {static.group(1)}(")
    end = code.index("\n}\n", start)
    body = code[start:end]
    m = re.search(r"(a\d+)=(-?\d[\d.]*(?:e[+-]?\d+)?F?);", body)
    while m and float(m.group(2).rstrip("F")) == 0:
        m = re.search(r"(a\d+)=(-?\d[\d.]*(?:e[+-]?\d+)?F?);", body[m.end():])
    value = m.group(2)
    flipped = value[1:] if value.startswith("-") else "-" + value
    body = body.replace(m.group(0), f"{m.group(1)}={flipped};", 1)
    return code[:start] + body + code[end:]


def test_make_check_names_a_flipped_coefficient(generated_dirs, tmp_path):
    """One constant of reference_model negated in both precisions: make check fails and names
    reference_model (and the loop, which calls it); every other function still passes."""
    folder = _copy(generated_dirs[DEFAULT], tmp_path / DEFAULT)
    for precision in ("double", "float"):
        path = folder / precision / f"{DEFAULT}_model.c"
        before = path.read_text()
        path.write_text(_flip_first_constant(before, DEFAULT, "reference_model"))
        assert path.read_text() != before
    proc, runs = _make_check(folder, CFLAGS="-O0")
    print(proc.stdout)
    assert proc.returncode != 0
    assert len(runs) == 2
    for r in runs:
        assert "reference_model" in r.failures
        assert {n for n in r.failures if not n.startswith("loop.")} == {"reference_model"}
        assert re.search(r"^reference_model\s+\S+\s+\S+\s+FAIL", r.output, re.M)
        assert r.failed == len(r.failures) > 0


def test_vectors_come_from_the_oracle_not_the_model(tmp_path, monkeypatch):
    """A wrong CasADi model (one sign of the restoring forces flipped, as in
    test_verify.py::test_verifier_catches_a_model_bug): the code is wrong, the vectors written
    with it are the oracle's and disagree, on exactly the functions that use g(eta)."""
    from codegen.model import dynamics

    original = dynamics.gvect

    def wrong_gvect(p, eta):
        g = original(p, eta)
        g[4] = -g[4]
        return g

    monkeypatch.setattr(dynamics, "gvect", wrong_gvect)
    folder = tmp_path / DEFAULT
    write_files(render_folder(specmod.load_spec(DEFAULT), ("double",)), folder)
    proc, runs = _make_check(folder, CFLAGS="-O0")
    print(proc.stdout)
    assert proc.returncode != 0 and len(runs) == 1
    failed = {n for n in runs[0].failures if not n.startswith("loop.")}
    assert failed == {"restoring", "inverse_dynamics", "forward_dynamics", "plant_dynamics",
                      "plant_rk4", "control_law", "regressor", "adaptation", "control_step"}
    assert "loop.tau" in runs[0].failures      # the loop runs the wrong law too


# flags a shipped vehicle's loop never raises: the box QP's cap (3 N iterations) is above the
# worst count any wrench needs (20 of 24 over 12,000 witness cases), so no vector reaches it;
# tests/test_allocation_qp.py drives the cap with max_iterations = 1
UNREACHED = ("FLAG_ALLOCATION_CAPPED",)


def test_vectors_are_small_and_cover_saturation_and_every_fault(generated_dirs):
    sizes = {v: (ROOT / "generated" / v / "test" / "vectors.h").stat().st_size
             for v in specmod.shipped_vehicles()}
    print("vectors.h bytes:", sizes)
    assert all(0 < s < 1_000_000 for s in sizes.values())
    folder = generated_dirs[DEFAULT]
    manifest = json.loads((folder / "manifest.json").read_text())
    vec = reference_vectors(manifest, (folder / "spec.toml").read_text())
    both, double_only = coverage(vec, manifest, False), coverage(vec, manifest, True)
    print("loop ticks per flag, both builds:", both, "double only:", double_only)
    for name in FLAGS:
        if name not in ("FAULT_INTERNAL", *UNREACHED):
            assert both[name] > 0, name
    assert double_only["FAULT_INTERNAL"] > 0     # needs inputs beyond float's range
    assert {s["safe_output"] for s in vec.segments if not s["double_only"]} == {0, 1}


def test_make_check_without_a_controller(tmp_path):
    """A spec without [control]: no loop, no runtime copy; the functions are still checked."""
    text = (ROOT / "codegen" / "spec" / "vehicles" / f"{DEFAULT}.toml").read_text()
    path = tmp_path / "model_only.toml"
    path.write_text(text[:text.index("[control]")])
    folder = tmp_path / "model_only"
    write_files(render_folder(specmod.load_spec(path), ("double",)), folder)
    assert not (folder / "runtime").exists()
    proc, runs = _make_check(folder, CFLAGS="-O0")
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert list(runs[0].rows) == _checks(folder) and not any(n.startswith("loop") for n in runs[0].rows)


# --- attitude = "quaternion": the loop with 7-number poses ------------------------------------

QUATERNION_LOOP_C = "runtime/uvac_loop.c"
# planted in the folder's runtime copy: (text of uvac_loop.c, replacement, precisions that fail)
QUATERNION_BUGS = {
    "accepts a non-unit quaternion": ("return UVAC_FABS(n2 - UVAC_R(1.0)) <= UVAC_QUATERNION_TOLERANCE;",
                                      "return n2 == n2;", ("double", "float")),
    # off unit by 4e-4 (|q|^2 - 1 = 8e-4, within the tolerance): tau moves by ~4e-5, beyond the
    # double bound (1e-9), within float's (1e-2)
    "does not normalise": ("for (i = 3; i < 7; ++i) out[i] = pose[i] / n;",
                           "for (i = 3; i < 7; ++i) out[i] = pose[i] + 0 * n;", ("double",)),
}


def _plant(path: Path, old: str, new: str) -> None:
    text = path.read_text()
    assert text.count(old) == 1, f"{old!r} not once in {path}"
    path.write_text(text.replace(old, new))


def test_make_check_replays_the_quaternion_loop(quaternion_dir, tmp_path):
    """attitude = "quaternion": `make check` replays the embedded loop with 7-number poses
    against the oracle's quaternion tick, double and float, besides every function."""
    folder = _copy(quaternion_dir, tmp_path / "bh_quat")
    proc, runs = _make_check(folder, CFLAGS="-O0")
    print(proc.stdout)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert [r.precision for r in runs] == ["double", "float"]
    ticks = {}
    for r in runs:
        assert list(r.rows) == _checks(folder) and r.failed == 0 and r.passed == len(_checks(folder))
        ticks[r.precision] = int(re.match(r"\((\d+) ticks\)", r.rows["loop.tau"][3]).group(1))
    assert ticks["double"] > ticks["float"] >= 300       # the double-only segment on top
    assert "vec_loop_in[VEC_LOOP_TICKS][20]" in (folder / "test" / "vectors.h").read_text()


def test_quaternion_vectors_cover_the_poles_non_unit_quaternions_and_every_fault(quaternion_dir):
    """The quaternion loop's vectors: every fault kind but the pitch fault (none there), NaN or
    Inf in each element class, the attitude within pitch_margin of +90 deg (crossing it) and of
    -90 deg, non-unit quaternions as faults, nearly unit ones normalised, both safe outputs,
    adaptive and fixed estimates, a diagnostics_every segment."""
    from codegen.oracle import Rquat

    manifest = json.loads((quaternion_dir / "manifest.json").read_text())
    vec = reference_vectors(manifest, (quaternion_dir / "spec.toml").read_text())
    both, double_only = coverage(vec, manifest, False), coverage(vec, manifest, True)
    print("quaternion loop ticks per flag / pose class, both builds:", both, "double only:", double_only)
    for name in FLAGS:
        if name not in ("FAULT_INTERNAL", "FAULT_PITCH", *UNREACHED):
            assert both[name] > 0, name
    assert both["FAULT_PITCH"] == double_only["FAULT_PITCH"] == 0 < double_only["FAULT_INTERNAL"]
    for name in ("pitch_up_90", "pitch_down_90", "non_unit_eta", "non_unit_x_d", "normalised_eta",
                 "normalised_x_d"):
        assert both[name] > 0, name
    rows, flags, bits = np.array(vec.loop_inputs), np.array(vec.loop_flags), manifest["loop"]["flags"]
    assert rows.shape[1] == 20
    for cols in ((0, 3), (3, 7), (7, 13), (13, 16), (16, 20)):   # p, q, nu, p_d, q_d
        assert (~np.isfinite(rows[:, cols[0]:cols[1]])).any(), cols
    finite = np.isfinite(rows).all(axis=1)
    for cols, bit in (((3, 7), bits["FAULT_INPUT"]), ((16, 20), bits["FAULT_SETPOINT"])):
        norm2 = np.sum(rows[:, cols[0]:cols[1]] ** 2, axis=1)
        off = finite & (np.abs(norm2 - 1) > manifest["loop"]["quaternion_tolerance"])
        assert off.any() and np.all(flags[off] & bit)                # a non-unit q is a fault
    # the nose crosses +90 deg: body x north of the vertical, then south, without a fault
    x_north = np.array([Rquat(r[3:7] / np.linalg.norm(r[3:7]))[0, 0] if f else np.nan
                        for r, f in zip(rows, finite)])
    near_up = finite & np.array([Rquat(r[3:7] / np.linalg.norm(r[3:7]))[2, 0] < -0.98 if f else False
                                 for r, f in zip(rows, finite)])
    assert (x_north[near_up] > 0).any() and (x_north[near_up] < 0).any()
    assert np.mean(flags[near_up] & bits["FLAG_SAFE_OUTPUT"] == 0) > 0.95
    segs = [s for s in vec.segments if not s["double_only"]]
    assert {s["safe_output"] for s in segs} == {0, 1} and {s["adaptive"] for s in segs} == {0, 1}
    assert any(s["diagnostics_every"] > 1 for s in segs)


@pytest.mark.parametrize("bug", list(QUATERNION_BUGS))
def test_make_check_catches_a_planted_quaternion_loop_bug(quaternion_dir, tmp_path, bug):
    """A bug planted in the quaternion folder's runtime copy of the loop fails its own check:
    accepting a non-unit quaternion (the flags of the fault ticks, both builds), dropping the
    normalisation (tau, double; float's bound is wider than the effect)."""
    old, new, failing = QUATERNION_BUGS[bug]
    folder = _copy(quaternion_dir, tmp_path / "bh_quat")
    _plant(folder / QUATERNION_LOOP_C, old, new)
    proc, runs = _make_check(folder, CFLAGS="-O0")
    print(proc.stdout)
    assert proc.returncode != 0 and [r.precision for r in runs] == ["double", "float"]
    for r in runs:
        failed = set(r.failures)
        assert not {n for n in failed if not n.startswith("loop.")}   # the functions still pass
        assert bool(failed) == (r.precision in failing), r.precision
        if r.precision in failing:
            assert "loop.tau" in failed
            assert ("loop.flags" in failed) == (bug == "accepts a non-unit quaternion")


FIRMWARE_MAIN = r"""
#include <stdio.h>
#include <string.h>
#include "uvac_vehicle.h"
#include "uvac_loop.h"

int main(void) {
  UVAC_PREFIX(config) cfg;
  UVAC_PREFIX(state) st;
  UVAC_PREFIX(measurement) m;
  UVAC_PREFIX(setpoint) sp;
  UVAC_PREFIX(output) out;
  int k;
  unsigned faults = 0;
  memset(&m, 0, sizeof m);
  memset(&sp, 0, sizeof sp);
  m.eta[2] = 2;          /* 2 m deep, level, heading north */
  sp.x_d[0] = 1;         /* 1 m north of it */
  sp.x_d[2] = 2;
  UVAC_PREFIX(default_config)(&cfg);
  if (UVAC_PREFIX(init)(&st, &cfg) != UVAC_INIT_OK) return 2;
  for (k = 0; k < 200; ++k) {
    UVAC_PREFIX(step)(&st, &m, &sp, &out);
    faults |= out.flags & 0xFFu;
  }
  for (k = 0; k < UVAC_N_THRUSTERS; ++k) printf("%.9g\n", (double)out.n[k]);
  return faults != 0;
}
"""


def test_a_firmware_project_links_the_loop_from_the_folder_alone(tmp_path):
    """What a firmware engineer does with the folder (generated README): the static library of
    `make static` and the CMake target <vehicle>_loop_<precision> each give the whole control
    loop; the same 200 ticks give the same commands either way, with no fault."""
    folder = _copy(ROOT / "generated" / DEFAULT, tmp_path / "vendor")
    (tmp_path / "main.c").write_text(FIRMWARE_MAIN)
    env = {k: v for k, v in os.environ.items() if k not in ("PRECISION", "CFLAGS", "CC")}
    subprocess.run(["make", "-C", str(folder), "static", "PRECISION=float"], check=True,
                   capture_output=True, env=env)
    exe = tmp_path / "fw_make"
    subprocess.run(["cc", "-std=c99", "-O2", f"-I{folder}/float", f"-I{folder}/runtime",
                    str(tmp_path / "main.c"), str(folder / "build" / "float" / f"lib{DEFAULT}.a"),
                    "-lm", "-o", str(exe)], check=True)
    by_make = subprocess.run([str(exe)], capture_output=True, text=True)
    assert by_make.returncode == 0, by_make.stdout
    assert len(by_make.stdout.split()) == 8 and any(float(v) != 0 for v in by_make.stdout.split())
    if shutil.which("cmake") is None:
        pytest.skip("cmake not installed (the make route passed)")
    (tmp_path / "CMakeLists.txt").write_text(
        "cmake_minimum_required(VERSION 3.13)\nproject(fw C)\n"
        f"add_subdirectory(vendor)\nadd_executable(fw main.c)\n"
        f"target_link_libraries(fw PRIVATE {DEFAULT}_loop_float)\n")
    build = tmp_path / "build"
    for cmd in (["cmake", "-S", str(tmp_path), "-B", str(build)], ["cmake", "--build", str(build)]):
        proc = subprocess.run(cmd, capture_output=True, text=True)
        assert proc.returncode == 0, proc.stdout + proc.stderr
    by_cmake = subprocess.run([str(build / "fw")], capture_output=True, text=True)
    assert by_cmake.returncode == 0 and by_cmake.stdout == by_make.stdout
