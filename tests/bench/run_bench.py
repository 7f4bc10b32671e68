"""`make bench`: what one control tick costs, against baselines measured in the same run.

Writes out/bench/report.md and prints it. Timings are medians over repeats, with the min-max
spread; every ratio compares numbers from this run only (these machines are noisy).
"""

from __future__ import annotations

import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from codegen import spec as specmod  # noqa: E402
from codegen.export.generate import render, write_files  # noqa: E402

VEHICLE = specmod.DEFAULT_VEHICLE
BENCH = Path(__file__).resolve().parent
OUT = ROOT / "out" / "bench"


def stats(values):
    values = sorted(values)
    return statistics.median(values), values[0], values[-1]


def fmt(ns):
    med, lo, hi = ns
    unit, k = ("µs", 1e3) if med >= 1e4 else ("ns", 1.0)
    return f"{med / k:.3g} {unit} ({lo / k:.3g}–{hi / k:.3g})"


def c_bench(gen: Path, precision: str, opt: str, build: Path) -> dict:
    exe = build / f"bench_{precision}_{opt.strip('-')}"
    src = [*(gen / precision).glob("*.c"), ROOT / "c_runtime" / "src" / "uvac_loop.c", BENCH / "bench_tick.c"]
    subprocess.run(["gcc", "-std=c99", opt, "-ffp-contract=off", f"-I{gen / precision}",
                    f"-I{ROOT / 'c_runtime' / 'include'}", *map(str, src), "-o", str(exe), "-lm"], check=True)
    out = subprocess.run([str(exe), "200000", "9"], capture_output=True, text=True, check=True).stdout
    rows = {}
    for line in out.splitlines():
        words = line.split()
        if words[0] == "PAIR":   # (ns per hot tick, flops per ns) measured back to back
            rows.setdefault("PAIR", []).append((float(words[2]), float(words[3])))
            continue
        key = f"{words[0]} {words[1]}" if words[0] == "STAGE" else words[0]
        rows.setdefault(key, []).append(float(words[-1]))
    return rows


def eigen_bench(gen: Path, precision: str, opt: str, build: Path) -> tuple | None:
    """The hand-written Eigen tick (recorder compiled out), the C loop's flags, same sweep."""
    from codegen import oracle
    from codegen.bindings.clib import read_manifest
    from codegen.bindings.eigen_build import find_compiler, find_eigen
    from codegen.errors import EigenUnavailable
    from codegen.export.eigen_header import render_eigen_vehicle

    try:
        eigen_flags, cxx = find_eigen(), find_compiler()
    except EigenUnavailable:
        return None
    man = read_manifest(gen)
    inc = build / "eigen"
    inc.mkdir(exist_ok=True)
    (inc / "uvac_eigen_vehicle.hpp").write_text(render_eigen_vehicle(
        man["prefix"], man["spec_hash"], man["loop"]["flags"], oracle.folder_setup(gen)))
    exe = build / f"bench_eigen_{precision}_{opt.strip('-')}"
    subprocess.run([cxx, "-std=c++17", opt, "-ffp-contract=off", "-DNDEBUG", "-DUVAC_TICK_NO_RECORDER",
                    f"-DBENCH_SCALAR={precision}", *eigen_flags, f"-I{ROOT / 'c_runtime' / 'eigen'}",
                    f"-I{inc}", str(BENCH / "bench_eigen_tick.cpp"), "-o", str(exe)], check=True)
    # fewer ticks than the generated one: the harness forms psi_q column by column (one h per
    # base parameter), as a witness should, and is ~25x slower
    out = subprocess.run([str(exe), "20000", "5"], capture_output=True, text=True, check=True).stdout
    return stats([float(line.split()[-1]) for line in out.splitlines() if line.startswith("TICK")])


def pinocchio_rnea(build: Path) -> tuple | None:
    """Pinocchio's RNEA of one free-flying rigid body, in C++ (-O3) against the pip `pin` package."""
    try:
        import cmeel  # noqa: F401
        prefix = Path(__import__("site").getsitepackages()[0]) / "cmeel.prefix"
    except ImportError:
        prefix = Path(sys.prefix) / "lib" / f"python{sys.version_info.major}.{sys.version_info.minor}" / "site-packages" / "cmeel.prefix"
    if not (prefix / "include" / "pinocchio").is_dir():
        return None
    exe = build / "rnea"
    defs = ["-DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS", "-DBOOST_MPL_LIMIT_LIST_SIZE=30",
            "-DBOOST_MPL_LIMIT_VECTOR_SIZE=30", "-DBOOST_FUSION_INVOKE_MAX_ARITY=12", "-DNDEBUG"]
    subprocess.run(["g++", "-std=c++17", "-O3", *defs, f"-I{prefix / 'include'}", "-I/usr/include/eigen3",
                    str(BENCH / "bench_rnea.cpp"), "-o", str(exe), f"-L{prefix / 'lib'}",
                    "-lpinocchio_default", f"-Wl,-rpath,{prefix / 'lib'}"], check=True)
    out = subprocess.run([str(exe)], capture_output=True, text=True, check=True).stdout
    return stats([float(l.split()[-1]) for l in out.splitlines() if l.startswith("RNEA")])


def per_call(fn, n: int, repeats: int = 7) -> tuple:
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter_ns()
        for _ in range(n):
            fn()
        times.append((time.perf_counter_ns() - t0) / n)
    return stats(times)


def tick_ops(gen: Path) -> tuple[int, str]:
    """Arithmetic operations of one tick: the generated CasADi functions it calls (instruction
    lists) plus the allocation, saturation and inversion loops counted from their source."""
    import json
    man = json.loads((gen / "manifest.json").read_text())
    ops = {f["name"]: f["ops"] for f in man["functions"]}
    m = len(man["allocation"]["thrusters"])
    n_b = len(man["control"]["theta_b"])
    # allocate and wrench: a multiply and an add per nonzero entry of T and B (unrolled),
    # saturate ~4m, inversion per thruster: Hermite 14 + Newton steps of (F: 10, F': 10,
    # update: 3), Euler 2 n_b; off the hot path: diagnostics() and |sigma|, wrench error ~30
    steps = man["allocation"]["inverse"]["newton_steps"]
    nnz = sum(v != 0 for row in man["allocation"]["T"] for v in row) + \
        sum(v != 0 for row in man["allocation"]["B"] for v in row)
    loops = 2 * nnz + 4 * m + (14 + 23 * steps) * m + 2 * n_b
    total = ops["control_step"] + ops["reference_model"] + loops
    return total, ops["diagnostics"] + 30, (
        f"control_step {ops['control_step']} + reference_model {ops['reference_model']} "
        f"+ allocation/saturation/inversion/Euler loops ~{loops}; the diagnostics add "
        f"{ops['diagnostics']} (`diagnostics`) + ~30 (|σ|, wrench error) when computed")


def pipeline_seconds(steps: bool = False) -> float:
    """spec -> generated -> compiled (both precisions) -> verified (500 samples), in a fresh
    folder: one `uvac verify` (it generates, compiles while its oracle works, verifies), or with
    ``steps`` the three commands generate, build, verify one after another."""
    with tempfile.TemporaryDirectory() as tmp:
        verify = ["verify", VEHICLE, "--gen", tmp, "--samples", "500"]
        cmds = ([["generate", VEHICLE, "-o", tmp], ["build", VEHICLE, "--gen", tmp], verify]
                if steps else [verify])
        t0 = time.perf_counter()
        for cmd in cmds:
            subprocess.run([sys.executable, "-m", "codegen.cli", *cmd], check=True, cwd=ROOT,
                           capture_output=True)
        return time.perf_counter() - t0


def main() -> int:
    import casadi as ca

    from codegen.control.functions import control_functions
    from codegen.control.law import ControlModel
    from codegen.bindings.loop import LoopLibrary
    from codegen import oracle as oracle_tick
    from codegen.sim.simulator import SCENARIOS

    OUT.mkdir(parents=True, exist_ok=True)
    build = OUT / "build"
    build.mkdir(exist_ok=True)
    spec = specmod.load_spec(VEHICLE)
    gen = build / VEHICLE
    write_files(render(spec), gen)
    print("C tick loops ...", file=sys.stderr)
    c = {(p, o): c_bench(gen, p, o, build) for p in ("double", "float") for o in ("-O2", "-O3")}
    tick_c = stats(c["double", "-O2"]["TICK"])
    hot_c = stats(c["double", "-O2"]["HOT"])
    flops = statistics.median(c["double", "-O2"]["FLOPS"])
    ops, diag_ops, ops_text = tick_ops(gen)
    floor, floor_all = ops / flops, (ops + diag_ops) / flops
    # the ratio to the floor per repeat, each tick run against the flop rate right after it:
    # this machine's speed drifts by 2x between phases of a run, a ratio of one phase does not
    floor_ratio = stats([t * f / ops for t, f in c["double", "-O2"]["PAIR"]])
    print("Eigen tick ...", file=sys.stderr)
    eig = {(p, o): eigen_bench(gen, p, o, build) for p in ("double", "float") for o in ("-O2", "-O3")}

    print("ctypes and batch ...", file=sys.stderr)
    lp = LoopLibrary(gen, "double")
    state = lp.new_state(lp.config(start_at_setpoint=1))
    eta, nu, x_d = np.array([0, 0, 2.0, 0, 0, 0]), np.zeros(6), np.array([1.0, 0, 2.0, 0, 0, 0])
    ctypes_call = per_call(lambda: lp.step(state, eta, nu, x_d), 5000)
    T = lp.period
    ticks = 12001
    setpoints = np.array([SCENARIOS["mission"].setpoint(k * T) for k in range(ticks)])
    # the C batch into a log allocated once, and through the wrapper with a new log each run,
    # as a one-off simulation does (the two agree since the wrapper stopped copying the log)
    log = np.zeros((ticks, lp.log_cols))
    batch, wrapped = [], []
    for _ in range(5):
        for times, buf in ((batch, log), (wrapped, None)):
            st = lp.new_state(lp.config(start_at_setpoint=1))
            plant = lp.plant(setpoints[0])
            t0 = time.perf_counter_ns()
            lp.sil_run(st, plant, setpoints, 5, log=buf)
            times.append((time.perf_counter_ns() - t0) / ticks)
    batch, wrapped = stats(batch), stats(wrapped)
    sil_steps = 5 / (batch[0] * 1e-9)

    print("CasADi Function and numpy oracle ...", file=sys.stderr)
    cm = ControlModel(spec)
    fn = {f.name: f.function for f in control_functions(cm, VEHICLE)}["control_step"]
    buf, buf_eval = fn.buffer()
    args = [np.array(eta), np.array(nu), np.array(eta), np.zeros(6), np.zeros(6), cm.theta_b_nominal.copy()]
    outs = [np.zeros(fn.size1_out(i) * fn.size2_out(i)) for i in range(fn.n_out())]
    for i, a in enumerate(args):
        buf.set_arg(i, memoryview(a))
    for i, o in enumerate(outs):
        buf.set_res(i, memoryview(o))
    casadi_buffer = per_call(buf_eval, 20000)
    dm_args = [ca.DM(a) for a in args]
    casadi_dm = per_call(lambda: fn(*dm_args), 2000)
    oracle = oracle_tick.OracleLoop(oracle_tick.folder_setup(gen), {"start_at_setpoint": True})
    oracle.step(eta, nu, x_d)
    numpy_tick = per_call(lambda: oracle.step(eta, nu, x_d), 100, repeats=5)

    print("Pinocchio RNEA (C++) ...", file=sys.stderr)
    rnea = pinocchio_rnea(build)
    id_c = stats(c["double", "-O2"]["ID"])
    id_c3 = stats(c["double", "-O3"]["ID"])

    print("pipeline ...", file=sys.stderr)
    pipe = [pipeline_seconds() for _ in range(3)]
    pipe_steps = [pipeline_seconds(steps=True) for _ in range(3)]

    eig_ratio = {k: stats(c[k]["HOT"])[0] / e[0] for k, e in eig.items() if e}

    def target(ok, text):
        return f"{'met' if ok else 'MISSED'}: {text}"

    lines = [f"# Benchmark of the `{VEHICLE}` tick", "",
             f"Machine: {os.cpu_count()} cores; timings are medians (min–max) over repeats in one "
             f"run, {time.strftime('%Y-%m-%d')}. The tick is the embedded `step()`: reference model, "
             "control law, adaptation, allocation, saturation, command inversion (8 thrusters); the "
             "hot path is the tick with `diagnostics_every = 0`, the full tick adds the "
             "diagnostics (V, L, |σ|, wrench error) at every tick (the default config).", "",
             "| measurement | time per tick/call | notes |", "| --- | --- | --- |"]
    for (p, o), rows in c.items():
        lines.append(f"| C tick, hot path, {p}, {o}, loop inside C | {fmt(stats(rows['HOT']))} | gcc, -ffp-contract=off |")
        lines.append(f"| C tick with diagnostics, {p}, {o} | {fmt(stats(rows['TICK']))} | |")
    for (p, o), e in eig.items():
        ratio = f"generated / Eigen = {eig_ratio[p, o]:.2f}" if e else ""
        lines.append(f"| hand-written Eigen tick, {p}, {o}, no recorder | {fmt(e) if e else 'Eigen not available'} | "
                     f"g++ -ffp-contract=off -DNDEBUG; {ratio} |")
    lines += [
        f"| C tick through ctypes, one call per tick | {fmt(ctypes_call)} | Python loop |",
        f"| C batch `sil_run` per tick (tick + 5 RK4 plant steps + the log row) | {fmt(batch)} | {sil_steps / 1e6:.2f} M plant steps/s |",
        f"| the same through the Python wrapper, a new log each run | {fmt(wrapped)} | {5 / (wrapped[0] * 1e-9) / 1e6:.2f} M plant steps/s |",
        f"| CasADi Function `control_step`, `buffer()` call from Python | {fmt(casadi_buffer)} | the law + adaptation only |",
        f"| CasADi Function `control_step`, DM arguments | {fmt(casadi_dm)} | |",
        f"| numpy oracle tick (`OracleLoop.step`) | {fmt(numpy_tick)} | independent reference |",
        f"| inverse dynamics τ(η, ν, ν̇), generated C, -O2 | {fmt(id_c)} | with added mass, C_A, damping, restoring |",
        f"| inverse dynamics, generated C, -O3 | {fmt(id_c3)} | |",
        f"| Pinocchio RNEA, free-flying rigid body, C++ -O3 | {fmt(rnea) if rnea else 'not available'} | pip `pin`, rigid body only |",
        f"| op-count floor of the hot path | {floor:.0f} ns | {ops} ops / {flops:.2f} flops per ns (this core) |",
        f"| op-count floor with diagnostics | {floor_all:.0f} ns | {ops + diag_ops} ops |",
        f"| spec -> generated -> compiled -> verified | {statistics.median(pipe):.2f} s ({min(pipe):.2f}–{max(pipe):.2f}) | one `uvac verify` on an empty folder: generate, build both precisions, verify 500 samples |",
        f"| the same as three commands | {statistics.median(pipe_steps):.2f} s ({min(pipe_steps):.2f}–{max(pipe_steps):.2f}) | `uvac generate`, `uvac build`, `uvac verify`: three start-ups, no overlap |",
        "", f"Operations of the tick: {ops_text}.", "",
        "## Per stage", "",
        "Each stage of `step()` called alone in a loop (same sweep), double, -O2; the rest of the "
        "tick (with diagnostics) is `step()`'s own work (input checks with one cos, the Euler step "
        "and clamp of the estimates, the finiteness guard, the copies of the commit).", "",
        "| stage | time per call | share of the tick |", "| --- | --- | --- |"]
    stage_rows = {k.split()[1]: stats(v) for k, v in c["double", "-O2"].items() if k.startswith("STAGE ")}
    for name, v in stage_rows.items():
        lines.append(f"| {name} | {fmt(v)} | {v[0] / tick_c[0]:.0%} |")
    rest = tick_c[0] - sum(v[0] for v in stage_rows.values())
    lines += [f"| rest of step() | {rest:.0f} ns | {rest / tick_c[0]:.0%} |", "", "## Targets", ""]
    t = hot_c[0]
    pipe_s = statistics.median(pipe)
    lines += [
        f"- operations of the tick (hot path) ≤ 1400: {target(ops <= 1400, str(ops))}",
        f"- tick (hot path), double, -O2 ≤ 250 ns: {target(t <= 250, f'{t:.0f} ns')}; "
        f"≤ 1.5× the op-count floor: {target(floor_ratio[0] <= 1.5, f'{floor_ratio[0]:.2f}× (median over repeats, each against the flop rate measured right after it; {floor_ratio[1]:.2f}–{floor_ratio[2]:.2f}; {floor:.0f} ns floor)')}; "
        f"with diagnostics every tick {tick_c[0]:.0f} ns ({tick_c[0] / floor_all:.2f}× its floor)",
        f"- ≥ 20× faster than the CasADi Function call: {target(casadi_buffer[0] / t >= 20, f'{casadi_buffer[0] / t:.1f}× (buffer), {casadi_dm[0] / t:.0f}× (DM)')}",
        f"- ≥ 500× faster than the numpy oracle: {target(numpy_tick[0] / t >= 500, f'{numpy_tick[0] / t:.0f}×')}",
        (f"- inverse dynamics no slower than Pinocchio's RNEA: {target(id_c[0] <= rnea[0], f'{id_c[0]:.0f} ns vs {rnea[0]:.0f} ns ({rnea[0] / id_c[0]:.1f}× faster)')}"
         if rnea else "- inverse dynamics vs Pinocchio: Pinocchio not available"),
        *[f"- generated tick no slower than the Eigen tick, {p} {o}: {target(r <= 1.0, f'ratio {r:.2f}')}"
          for (p, o), r in eig_ratio.items()],
        f"- pipeline ≤ 8 s: {target(pipe_s <= 8, f'{pipe_s:.1f} s')}",
        f"- SIL ≥ 1,500,000 steps/s: {target(sil_steps >= 1.5e6, f'{sil_steps / 1e6:.2f} M plant steps/s (each with its share of the tick)')}",
    ]
    if t > 250 or t > 1.5 * floor:
        lines += ["", f"What limits the tick: the op-count floor alone is {floor:.0f} ns on this core "
                  f"({ops} scalar operations at {flops:.1f} per ns); the straight-line code of "
                  "`control_step` dominates (see the stages above), then the thrust inversion (a "
                  "Hermite guess and a Newton step per thruster: a polynomial, its slope, a division) and "
                  "step()'s own passes over the estimates."]
    text = "\n".join(lines) + "\n"
    (OUT / "report.md").write_text(text)
    print(text)
    print(f"wrote {OUT / 'report.md'}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
