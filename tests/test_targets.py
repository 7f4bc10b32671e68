"""Rung 6: the loop cross-compiled for Cortex-M4F (float) and Cortex-M7 (double), run on qemu's
emulated cores (processor-in-the-loop) against the host build of the same precision."""

from __future__ import annotations

import json

import pytest

from codegen import spec as specmod
from codegen.verify import targets as tg

missing = tg.toolchain_missing()
pytestmark = pytest.mark.skipif(missing is not None, reason=f"ARM toolchain or qemu missing: {missing}")


@pytest.fixture(scope="module")
def inputs(generated_dirs):
    return {v: tg.record_inputs(generated_dirs[v]) for v in specmod.shipped_vehicles()}


@pytest.mark.parametrize("target", list(tg.TARGETS))
def test_pil_matches_host(generated_dirs, inputs, vehicle, target, tmp_path):
    r = tg.pil_check(generated_dirs[vehicle], tg.TARGETS[target], tmp_path, inputs[vehicle])
    print(f"{vehicle} on {target}: {r.ticks} ticks, {r.identical:.2%} of outputs bit-identical, "
          f"max scaled ULP {r.max_ulp}, flag mismatches {r.flag_mismatches}")
    assert r.ticks == tg.PIL_WINDOW[1] - tg.PIL_WINDOW[0]
    assert r.ok, r
    assert r.identical > 0.99  # nearly all bit for bit; the rest are newlib vs glibc last bits


@pytest.mark.parametrize("target", list(tg.TARGETS))
def test_pil_matches_host_in_quaternion_attitude(quaternion_dir, generated_dirs, inputs, target, tmp_path):
    """The quaternion variant's loop on the cores: the default vehicle's recorded ticks with the
    attitudes as quaternions (the pitch-fault tick is an ordinary one here)."""
    from codegen.bindings.loop import FAULT_PITCH
    from codegen.verify.target_report import quaternion_rows
    rows, theta0 = inputs[specmod.DEFAULT_VEHICLE]
    r = tg.pil_check(quaternion_dir, tg.TARGETS[target], tmp_path, (quaternion_rows(rows), theta0))
    print(f"quaternion on {target}: {r.ticks} ticks, {r.identical:.2%} bit-identical, "
          f"max scaled ULP {r.max_ulp}, flag mismatches {r.flag_mismatches}")
    assert r.ticks == tg.PIL_WINDOW[1] - tg.PIL_WINDOW[0] and r.ok
    # 98.5 % measured on the M7: the reference on the sphere calls atan2 and sqrt every tick, and
    # newlib's last bits against glibc's are carried on by its state (the ULP bound is what counts)
    assert r.identical > 0.95
    host = tg.parse_outputs(tg.run_host(tg.build_host(quaternion_dir, tg.TARGETS[target].precision,
                                                      tmp_path))[1])
    assert not any(int(line[-1], 16) & FAULT_PITCH for line in host)


def _flip(bit: int, tick: int = 250, column: int = 3):
    def perturb(lines):
        out = [list(l) for l in lines]
        value = int(out[tick][column], 16) ^ (1 << bit)
        out[tick][column] = f"{value:0{len(lines[tick][column])}x}"
        return out
    return perturb


@pytest.mark.parametrize("target,bit", [("cortex-m7", 40), ("cortex-m4f", 16)])
def test_pil_comparison_catches_a_perturbed_output(generated_dirs, inputs, target, bit, tmp_path):
    vehicle = specmod.DEFAULT_VEHICLE
    r = tg.pil_check(generated_dirs[vehicle], tg.TARGETS[target], tmp_path, inputs[vehicle],
                     perturb=_flip(bit))
    assert not r.ok and r.max_ulp["tau"] > tg.PIL_ULP_BOUND[tg.TARGETS[target].precision]


def test_pil_comparison_catches_a_wrong_flag(generated_dirs, inputs, tmp_path):
    def perturb(lines):
        out = [list(l) for l in lines]
        out[42][-1] = "9999"
        return out
    r = tg.pil_check(generated_dirs[specmod.DEFAULT_VEHICLE], tg.TARGETS["cortex-m7"], tmp_path,
                     inputs[specmod.DEFAULT_VEHICLE], perturb=perturb)
    assert r.flag_mismatches == 1 and not r.ok


def test_faulting_firmware_fails_the_run(generated_dirs, tmp_path):
    """A run that dies (here: a missing END line) raises, it does not pass silently."""
    with pytest.raises(tg.TargetError, match="did not finish"):
        tg.parse_outputs("0 00 00 0\n")


def test_report(generated_dirs, tmp_path):
    from codegen.verify.target_report import report
    text = report(generated_dirs[specmod.DEFAULT_VEHICLE], tmp_path)
    print(text)
    for name, target in tg.TARGETS.items():
        assert f"| {name} ({target.board}) | " in text
        assert f"| {name} ({target.board}), quaternion | " in text     # both attitudes
    assert "control_step" in text and "instructions / tick" in text


def test_make_check_passes_on_the_targets(generated_dirs, tmp_path):
    """`make check`'s program (test/check.c and the oracle's vectors) cross-compiled with the PIL
    start-up and run on the emulated M4F (float) and M7 (double), output over semihosting: every
    check passes; the section `uvac report` adds says so."""
    from codegen.verify.target_check import check_section

    lines, runs = check_section(generated_dirs[specmod.DEFAULT_VEHICLE], tmp_path, tg.TARGETS)
    print("\n".join(lines))
    for run in runs:
        print(run.output)
    assert [r.precision for r in runs] == [t.precision for t in tg.TARGETS.values()]
    man = json.loads((generated_dirs[specmod.DEFAULT_VEHICLE] / "manifest.json").read_text())
    checks = len(man["functions"]) + 3      # every function, then the loop's tau, n and flags
    for name, run in zip(tg.TARGETS, runs):
        assert run.ok and run.failed == 0 and run.passed == len(run.rows) == checks, run.output
        assert f"| {name} | {run.precision} | {checks} | 0 |" in "\n".join(lines)


def test_make_check_fails_on_the_target_with_a_wrong_function(generated_dirs, tmp_path):
    """One constant of reference_model negated in the float code: on the M4F the program names
    reference_model and exits non-zero through semihosting."""
    import shutil

    from codegen.verify.target_check import check_on_target
    from test_check import _flip_first_constant

    name = specmod.DEFAULT_VEHICLE
    folder = tmp_path / name
    shutil.copytree(generated_dirs[name], folder, ignore=shutil.ignore_patterns("build"))
    path = folder / "float" / f"{name}_model.c"
    path.write_text(_flip_first_constant(path.read_text(), name, "reference_model"))
    run = check_on_target(folder, tg.TARGETS["cortex-m4f"], tmp_path / "build")
    print(run.output)
    assert run.returncode != 0 and not run.ok
    assert "reference_model" in run.failures and run.failed == len(run.failures)
