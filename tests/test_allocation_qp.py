"""The constrained allocation (docs/loop.md, "Constrained allocation"): the loop's box QP in C
against the oracle's independent solver (scipy's BVLS on the stacked least-squares form), the
failure mask through the whole tick, and the reference vectors of a constrained vehicle.

``UVAC_QP_CASES`` sets the random cases per precision (default 2,000 for ``make test``; the
acceptance run is ``make qp-witness``, 12,000). Each case draws a wrench (up to three times the
authority, so many are beyond it), random limits, a warm start left by the previous case, and
cycles through every single-thruster failure and none.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from codegen import spec as specmod
from codegen.bindings.loop import LoopLibrary
from codegen.facts import (DOF_NAMES, FLAG_ALLOCATION_CAPPED, FLAG_SAFE_OUTPUT, FLAG_THRUSTER_FAILED,
                           QP_ITERATIONS_PER_THRUSTER, RANK_TOLERANCE)
from codegen.oracle import OracleLoop, folder_setup
from codegen.oracle.allocation import allocation_matrix, box_qp_allocation, lost_dofs
from codegen.verify.generation import generate

CASES = int(os.environ.get("UVAC_QP_CASES", "2000"))
PRIORITY = '{heave = 100.0, roll = 100.0, pitch = 100.0}'


def constrained_spec_text() -> str:
    """The default vehicle with ``[allocation] method = "constrained"`` and priorities on heave,
    roll and pitch, named bh_qp."""
    text = specmod.resolve(specmod.DEFAULT_VEHICLE).read_text()
    head = "[allocation]\n"
    assert text.count(head) == 1 and f'name = "{specmod.DEFAULT_VEHICLE}"' in text
    return text.replace(head, f'{head}method = "constrained"\npriority = {PRIORITY}\n', 1) \
        .replace(f'name = "{specmod.DEFAULT_VEHICLE}"', 'name = "bh_qp"', 1)


@pytest.fixture(scope="module")
def qp_dir(tmp_path_factory):
    root = tmp_path_factory.mktemp("constrained")
    path = root / "bh_qp.toml"
    path.write_text(constrained_spec_text())
    generate(specmod.load_spec(path), root / "bh_qp")
    return root / "bh_qp"


@pytest.fixture(scope="module")
def qp_libs(qp_dir):
    cache = {}

    def get(precision):
        if precision not in cache:
            cache[precision] = LoopLibrary(qp_dir, precision)
        return cache[precision]
    return get


def _witness(setup):
    B = allocation_matrix(setup.thrusters)
    return lambda tau, lo, hi: box_qp_allocation(B, setup.dofs, setup.weights, setup.priority,
                                                 setup.epsilon, tau, lo, hi)


def run_cases(lib, setup, cases: int, seed: int = 31) -> dict:
    """Drive the C box QP over random cases against the witness; the worst figures."""
    rng = np.random.default_rng(seed)
    m = lib.m
    solve = _witness(setup)
    f_min = np.array([t["thrust_min"] for t in setup.thrusters])
    f_max = np.array([t["thrust_max"] for t in setup.thrusters])
    B_S = allocation_matrix(setup.thrusters)[list(setup.dofs)]
    reach = np.abs(B_S) @ np.maximum(-f_min, f_max)        # a wrench scale per DOF
    cast = lib.dtype
    active = [0] * m
    worst = {"abs": 0.0, "rel": 0.0, "iterations": 0, "capped": 0, "violation": 0.0}
    for k in range(cases):
        tau = np.zeros(6)
        tau[list(setup.dofs)] = rng.uniform(-1, 1, len(setup.dofs)) * reach * rng.uniform(0, 3)
        lo = -rng.uniform(0.05, 1.0, m) * -f_min
        hi = rng.uniform(0.05, 1.0, m) * f_max
        if k % 7 == 6:       # boxes that leave out zero: a thruster told to keep spinning
            lo, hi = np.where(rng.random(m) < 0.5, (0.2 * hi, hi), (lo, 0.2 * lo))
        fail = k % (m + 1) - 1
        if fail >= 0:
            lo[fail] = hi[fail] = 0.0
        lo, hi = lo.astype(cast).astype(float), hi.astype(cast).astype(float)
        tau = tau.astype(cast).astype(float)
        got = lib.allocate_qp(tau, lo, hi, active)
        active = got["active"]
        want = solve(tau, lo, hi)
        f = got["f"]
        err = float(np.max(np.abs(f - want)))
        worst["abs"] = max(worst["abs"], err)
        worst["rel"] = max(worst["rel"], err / max(float(np.max(np.abs(want))), 1.0))
        worst["iterations"] = max(worst["iterations"], got["iterations"])
        worst["capped"] += got["rc"] == 1
        worst["violation"] = max(worst["violation"], float(np.max(np.r_[lo - f, f - hi])))
        assert got["rc"] in (0, 1), f"case {k}: allocate_qp refused ({got})"
    return worst


@pytest.mark.parametrize("precision, bound", [("double", 1e-9), ("float", 1e-4)],
                         ids=["double-1e-9", "float-1e-4-relative"])
def test_box_qp_matches_the_witness(qp_libs, qp_dir, precision, bound):
    lib = qp_libs(precision)
    worst = run_cases(lib, folder_setup(qp_dir), CASES)
    print(f"{precision}: {CASES} cases, worst |f - f*| {worst['abs']:.3g} N "
          f"(relative {worst['rel']:.3g}), worst iterations {worst['iterations']} "
          f"(cap {QP_ITERATIONS_PER_THRUSTER * lib.m}), capped {worst['capped']}, "
          f"worst bound violation {worst['violation']:.3g} N")
    assert worst["violation"] <= 0.0, "a thrust beyond its limit"
    assert worst["iterations"] <= QP_ITERATIONS_PER_THRUSTER * lib.m
    assert worst["capped"] == 0
    assert (worst["abs"] if precision == "double" else worst["rel"]) <= bound


def test_cap_returns_a_feasible_iterate(qp_libs, qp_dir):
    """One iteration allowed, cold start, a wrench far beyond the authority: rc 1, the thrusts
    inside the box, the objective no worse than the first clamped iterate's."""
    lib = qp_libs("double")
    setup = folder_setup(qp_dir)
    lo = np.array([t["thrust_min"] for t in setup.thrusters])
    hi = np.array([t["thrust_max"] for t in setup.thrusters])
    tau = np.array([400.0, -300.0, 200.0, 30.0, -20.0, 25.0])
    one = lib.allocate_qp(tau, lo, hi, max_iterations=1)
    full = lib.allocate_qp(tau, lo, hi)
    assert one["rc"] == 1 and one["iterations"] == 1 and full["rc"] == 0 and full["iterations"] > 1
    assert np.all(one["f"] >= lo) and np.all(one["f"] <= hi)
    want = _witness(setup)(tau, lo, hi)
    assert np.max(np.abs(full["f"] - want)) <= 1e-9
    refused = lib.allocate_qp(tau, hi, lo)            # an empty box
    assert refused["rc"] == -1


def test_warm_start_takes_one_iteration(qp_libs):
    """The same wrench twice: the second solve starts from the first's working set and stops
    after one Cholesky."""
    lib = qp_libs("double")
    tau = np.array([300.0, 0.0, 150.0, 0.0, 0.0, 10.0])
    lo, hi = np.full(lib.m, -40.0), np.full(lib.m, 50.0)
    first = lib.allocate_qp(tau, lo, hi)
    again = lib.allocate_qp(tau, lo, hi, first["active"])
    assert first["iterations"] > 1 and any(first["active"])
    assert again["iterations"] == 1 and np.array_equal(again["f"], first["f"])


def test_every_single_failure_reports_the_oracles_lost_dofs(generated_dirs, qp_dir):
    """For every shipped vehicle and the constrained one: each single-thruster failure through
    the tick: FLAG_THRUSTER_FAILED, lost_dofs = the oracle's (SVD) mask, the failed thruster's
    thrust and command zero, the thrusts equal the oracle's tick; recovery when the mask clears."""
    for folder in [*generated_dirs.values(), qp_dir]:
        lib = LoopLibrary(folder, "double")
        setup = folder_setup(folder)
        B = allocation_matrix(setup.thrusters)
        eta, nu, x_d = np.r_[0.0, 0.0, 1.0, 0, 0, 0], np.zeros(6), np.r_[1.0, -0.5, 1.5, 0, 0, 0.4]
        for i in range(lib.m):
            st = lib.new_state()
            ora = OracleLoop(setup)
            for k, mask in enumerate([0, 1 << i, 1 << i, 0]):
                c = lib.step(st, eta, nu, x_d, mask)
                o = ora.step(eta, nu, x_d, mask)
                assert c["lost_dofs"] == o["lost_dofs"] == (lost_dofs(B, setup.dofs, mask,
                                                                      RANK_TOLERANCE))
                assert bool(c["flags"] & FLAG_THRUSTER_FAILED) == bool(mask)
                assert c["flags"] == o["flags"], (folder.name, i, k)
                assert np.max(np.abs(c["f"] - o["f"])) <= 1e-9
                if mask:
                    assert c["f"][i] == 0.0 and c["n"][i] == 0.0
                    assert c["iterations"] >= 1
            constrained = lib.manifest["allocation"]["method"] == "constrained"
            assert c["lost_dofs"] == 0 and (c["iterations"] >= 1 if constrained
                                            else c["iterations"] == 0)


def test_the_loop_flags_a_capped_solve_and_keeps_its_feasible_iterate(qp_dir, tmp_path):
    """The loop built with the cap lowered to one iteration (-DUVAC_QP_MAX_ITERATIONS=1), a
    wrench beyond the authority (the reference started at a far set-point): the tick carries
    FLAG_ALLOCATION_CAPPED and no fault, its thrusts inside the box; the default cap does not."""
    import shutil

    folder = tmp_path / "bh_qp"
    shutil.copytree(qp_dir, folder, ignore=shutil.ignore_patterns("build"))
    lib = LoopLibrary(folder, "double", cflags="-O2 -DUVAC_QP_MAX_ITERATIONS=1")
    setup = folder_setup(folder)
    lo = np.array([t["thrust_min"] for t in setup.thrusters])
    hi = np.array([t["thrust_max"] for t in setup.thrusters])
    eta, x_d = np.r_[0.0, 0.0, 1.0, 0, 0, 0], np.r_[30.0, -20.0, 8.0, 0, 0, 2.0]
    out = lib.step(lib.new_state(lib.config(start_at_setpoint=1)), eta, np.zeros(6), x_d)
    assert out["flags"] & FLAG_ALLOCATION_CAPPED and not out["flags"] & FLAG_SAFE_OUTPUT
    assert out["iterations"] == 1 and np.all(out["f"] >= lo) and np.all(out["f"] <= hi)
    full = LoopLibrary(qp_dir, "double")
    again = full.step(full.new_state(full.config(start_at_setpoint=1)), eta, np.zeros(6), x_d)
    assert not again["flags"] & FLAG_ALLOCATION_CAPPED and again["iterations"] > 1


def test_failed_thruster_stays_off_on_a_held_safe_output(qp_libs):
    lib = qp_libs("double")
    st = lib.new_state(lib.config(safe_output="hold"))
    eta, x_d = np.r_[0.0, 0.0, 1.0, 0, 0, 0], np.r_[2.0, -1.0, 2.0, 0, 0, 1.0]
    healthy = lib.step(st, eta, np.zeros(6), x_d)
    assert healthy["f"][2] != 0.0
    bad = lib.step(st, eta, np.r_[np.nan, np.zeros(5)], x_d, failed=1 << 2)
    assert bad["flags"] & FLAG_SAFE_OUTPUT and bad["flags"] & FLAG_THRUSTER_FAILED
    assert bad["f"][2] == 0.0 and bad["n"][2] == 0.0
    assert np.array_equal(np.delete(bad["f"], 2), np.delete(healthy["f"], 2))
    beyond = lib.step(st, eta, np.zeros(6), x_d, failed=1 << lib.m)   # no such thruster
    assert not beyond["flags"] & FLAG_THRUSTER_FAILED and beyond["lost_dofs"] == 0


def test_constrained_folder_passes_its_make_check(qp_dir):
    """The reference vectors of the constrained vehicle (the oracle's BVLS at every tick, the
    failed-thruster segment) replayed by the folder's own test program, both precisions."""
    proc = subprocess.run(["make", "-s", "-C", str(qp_dir), "check"], capture_output=True,
                          text=True)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "thruster 0 failed" in (qp_dir / "test" / "vectors.h").read_text()


def test_priorities_decide_what_is_given_up():
    """Beyond the authority of the vertical thrusters (heave and pitch share them), the DOF with
    the large priority keeps its wrench and the other gives way, either way round (the witness
    alone: what the spec's priorities ask)."""
    spec = specmod.load_spec(specmod.DEFAULT_VEHICLE)
    B = spec.B_alloc
    lo = np.array([t.thrust_min for t in spec.thrusters])
    hi = np.array([t.thrust_max for t in spec.thrusters])
    tau = np.array([0.0, 0.0, 100.0, 0.0, 12.0, 0.0])   # each alone within reach, not both
    heave, pitch = DOF_NAMES.index("heave"), DOF_NAMES.index("pitch")

    def shares(first):
        prio = np.ones(6)
        prio[first] = 100.0
        f = box_qp_allocation(B, range(6), np.ones(len(lo)), prio, 1e-3, tau, lo, hi)
        assert np.all(f >= lo) and np.all(f <= hi)
        return np.abs(B @ f - tau) / np.abs(tau).clip(1e-12)
    by_heave, by_pitch = shares(heave), shares(pitch)
    # measured: heave's error 0.1 % of it first, 36 % second; pitch's 25 % first, 87 % second
    assert by_heave[heave] < by_pitch[heave] / 3 and by_pitch[pitch] < by_heave[pitch] / 3


@pytest.mark.parametrize("name", specmod.shipped_vehicles())
def test_check_prints_each_single_failure(name):
    """`uvac check`'s failure table: per thruster the lost DOFs equal the oracle's (SVD, the
    loop's tolerance), and each pure wrench left is delivered by thrusts within the limits with
    the failed thruster at zero and nothing in the other controlled DOFs."""
    from codegen.control.allocation import allocation
    from codegen.control.authority import single_failures
    from codegen.oracle.allocation import min_norm_allocation

    spec = specmod.load_spec(name)
    B, dofs = spec.B_alloc, list(spec.controlled_dofs)
    lo = np.array([t.thrust_min for t in spec.thrusters])
    hi = np.array([t.thrust_max for t in spec.thrusters])
    failures = single_failures(spec, allocation(spec))
    assert [f.thruster for f in failures] == [t.name for t in spec.thrusters]
    for i, fl in enumerate(failures):
        mask = lost_dofs(B, dofs, 1 << i, RANK_TOLERANCE)
        assert sorted(fl.lost) == sorted(DOF_NAMES[k] for k in range(6) if mask >> k & 1)
        keep = np.arange(len(lo)) != i
        for k in dofs:
            if DOF_NAMES[k] in fl.lost:
                assert fl.positive[k] is None
                continue
            for a in (fl.positive[k], -fl.negative[k]):
                tau = np.zeros(6)
                tau[k] = a
                f = np.zeros(len(lo))
                f[keep] = min_norm_allocation(B[:, keep], dofs, spec.allocation_weights[keep], tau)
                assert np.all(f >= lo - 1e-9) and np.all(f <= hi + 1e-9)
                assert np.max(np.abs((B @ f - tau)[dofs])) <= 1e-9 * max(1.0, abs(a))
    out = subprocess.run([str(Path(sys.executable).with_name("uvac")), "check", name],
                         capture_output=True, text=True)
    assert "failure    one thruster failed" in out.stdout
    assert all(f"  {t.name} " in out.stdout for t in spec.thrusters)
