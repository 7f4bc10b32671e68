"""`uvac report`: footprint and cost of the loop on every target (codegen/verify/targets.py
builds and runs), for the vehicle as generated and for its quaternion-attitude variant."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from codegen.sim.results import loop_pose
from codegen.spec import load_spec
from codegen.verify.generation import generate
from codegen.verify.targets import (TARGETS, TargetError, _sources, build_target, footprint,
                                    instructions_per_tick, record_inputs, run_qemu,
                                    stage_instructions, vectors_header, worst_stack)

HEADER = ["| target | precision | flash (text+rodata) | RAM (data+bss) | stack of step() | "
          "instructions / tick, hot path (mean, max) | with diagnostics every tick (mean, max) | "
          "time / tick | budget |", "| --- | --- | --- | --- | --- | --- | --- | --- | --- |"]


def quaternion_variant(gen_dir: Path, build_root: Path) -> Path | None:
    """The folder's spec with ``[control] attitude = "quaternion"``, generated under build_root
    (None when the spec already is, or has no control table)."""
    text = (Path(gen_dir) / "spec.toml").read_text()
    if "\n[control]\n" not in text or "attitude" in text.split("\n[control]\n", 1)[1].split("\n[", 1)[0]:
        return None
    root = Path(build_root) / "quaternion"
    root.mkdir(parents=True, exist_ok=True)
    path = root / "spec.toml"
    path.write_text(text.replace("\n[control]\n", '\n[control]\nattitude = "quaternion"\n', 1))
    spec = load_spec(path)
    generate(spec, root / spec.name)
    return root / spec.name


def quaternion_rows(rows: np.ndarray) -> np.ndarray:
    """PIL inputs of the Euler loop ([eta 6, nu 6, x_d 6] per tick) for the quaternion loop:
    [p, q, nu, p_d, q_d], each attitude converted (a NaN angle gives a NaN quaternion)."""
    return np.array([np.r_[loop_pose(r[0:6], True), r[6:12], loop_pose(r[12:18], True)]
                     for r in rows])


def measure(gen_dir: Path, target, build_dir: Path, rows, theta0) -> dict:
    """Build the PIL_CYCLES image, run it under -icount, read footprint, stack and counts."""
    build_dir.mkdir(parents=True, exist_ok=True)
    (build_dir / "pil_vectors.h").write_text(vectors_header(rows, theta0, target.precision))
    elf = build_target(gen_dir, target, build_dir, cycles=True)
    rc, out = run_qemu(elf, target, icount=True)
    if rc != 0:
        raise TargetError(f"{target.name}: exit {rc}\n{out[-1000:]}")
    mean_all, worst_all, factor = instructions_per_tick(out)
    mean, worst, _ = instructions_per_tick(out, "HOTPATH")
    size = footprint(elf.with_suffix(".map"), [p.stem + ".o" for p in _sources(gen_dir, target.precision)])
    stack, path = worst_stack(build_dir)
    return {"mean": mean, "worst": worst, "mean_all": mean_all, "worst_all": worst_all,
            "stages": stage_instructions(out, factor), "flash": size["text"] + size["rodata"],
            "ram": size["data"] + size["bss"], "stack": stack, "path": path}


def _row(label: str, target, r: dict, method: str = "scale") -> str:
    checks = [f"flash {'ok' if r['flash'] <= target.flash_budget else 'MISSED'} (<= {target.flash_budget // 1024} KB)",
              f"stack {'ok' if r['stack'] <= target.stack_budget else 'MISSED'} (<= {target.stack_budget} B)"]
    budget = (target.constrained_instruction_budget if method == "constrained"
              else target.instruction_budget)
    if budget:
        over = r["worst"] / budget
        checks.append(f"instructions {'ok' if r['worst'] <= budget else f'MISSED by {over - 1:.0%}'} "
                      f"(max of the hot path <= {budget}, allocation {method})")
    return (f"| {label} | {target.precision} | {r['flash']} B ({r['flash'] / 1024:.1f} KB) | {r['ram']} B | "
            f"{r['stack']} B | {r['mean']:.0f}, {r['worst']:.0f} | {r['mean_all']:.0f}, {r['worst_all']:.0f} | "
            f"{r['mean'] / target.clock_hz * 1e6:.1f} µs on an {target.part} | {'; '.join(checks)} |")


def report(gen_dir: Path, build_root: Path) -> str:
    """Footprint and cost report (markdown) of the loop on every target, both attitudes."""
    man = json.loads((Path(gen_dir) / "manifest.json").read_text())
    rows, theta0 = record_inputs(gen_dir)
    lines = [f"# Footprint and cost of `{man['vehicle']}` on embedded targets", "",
             "Generated code + loop (`uvac_loop.c`), linked with `-O2 -ffunction-sections "
             "-fdata-sections -Wl,--gc-sections`, arm-none-eabi-gcc; newlib's maths not counted "
             "in flash/stack. Instructions: executed per `step()` on the emulated core (qemu "
             "`-icount`, SysTick calibrated against a loop of known length), over "
             f"{len(rows)} recorded ticks; time at the stated clock assumes one instruction per "
             "cycle. The quaternion rows build the same spec with `attitude = \"quaternion\"` "
             "and replay the same ticks with the attitudes converted.", "", *HEADER]
    paths, stage_tables = [], []
    variants = [("", gen_dir, rows)]
    q_dir = quaternion_variant(gen_dir, build_root)
    if q_dir is not None:
        variants.append((", quaternion", q_dir, quaternion_rows(rows)))
    for name, target in TARGETS.items():
        for suffix, folder, inputs in variants:
            r = measure(folder, target, Path(build_root) / (name + suffix.replace(", ", "-")), inputs, theta0)
            lines.append(_row(f"{name} ({target.board}){suffix}", target, r,
                              man["allocation"].get("method", "scale")))
            paths.append(f"- {name}{suffix}: deepest stack path "
                         f"{' -> '.join(p.split(':')[-1] for p in r['path'])} ({r['stack']} B)")
            if suffix:
                continue
            rest = r["mean_all"] - sum(m for _, m, _ in r["stages"])
            stage_tables += [f"| {name} | {stage} | {m:.0f} | {x:.0f} | {m / r['mean_all']:.0%} |"
                             for stage, m, x in r["stages"]]
            stage_tables.append(f"| {name} | rest of step(): input checks, Euler step and clamp, "
                                f"guards, copies | {rest:.0f} | | {rest / r['mean_all']:.0%} |")
    lines += ["", *paths, "",
              "## Instructions per stage", "",
              "Each stage of `step()` called alone on the same tick's inputs (from the state before "
              "the tick), over the same ticks; a count includes one SysTick read. The hot path is "
              "the tick with `diagnostics_every = 0` (run on a copy of the state); the diagnostics "
              "then cost the last stage on the ticks that compute them.", "",
              "| target | stage | mean | max | share of the mean tick |", "| --- | --- | --- | --- | --- |",
              *stage_tables, "",
              "What limits the instruction count: the straight-line code of `control_step` "
              f"({next(f['ops'] for f in man['functions'] if f['name'] == 'control_step')} "
              "operations: law and adaptation), each a load/op/store on the FPU, newlib's "
              "sin/cos, and the thrust inversion (a polynomial, its slope and a division per "
              "Newton step and thruster).", "",
              "CasADi operations per generated function (from the manifest):", "",
              "| function | operations |", "| --- | --- |"]
    lines += [f"| `{f['name']}` | {f['ops']} |" for f in man["functions"]]
    return "\n".join(lines) + "\n"
