"""`uvac hil`: the mission with the controller on the emulated STM32F405 (docs/firmware.md)."""

from __future__ import annotations

from codegen.bindings.clib import read_manifest
from codegen.cli.common import (EXIT_FAIL, add_gen, add_out, command, control_spec, generated,
                                out_dir_of, say)
from codegen.errors import InputError, UsageError

FAULTS = ("corrupt", "drop", "duplicate", "late", "garbage")


def cmd_hil(args) -> int:
    from codegen.sim.plots import plot_runs
    from codegen.sim.scenarios import SCENARIOS
    from codegen.verify.firmware import firmware_missing, link_limits
    from codegen.verify.hil import WireFaults, run_hil, summary

    spec = control_spec(args.vehicle, "hil")
    if not args.duration > 0:
        raise UsageError(f"--duration: must be > 0 s (got {args.duration})")
    rates = {k: getattr(args, k) for k in FAULTS}
    for key, value in rates.items():
        if not 0 <= value <= 0.5:
            raise UsageError(f"--{key}: a fraction of the ticks in [0, 0.5] (got {value})")
    missing = firmware_missing()
    if missing:
        say(f"uvac hil: {missing}")
        return EXIT_FAIL
    out_dir = out_dir_of(args, spec, "hil")
    gen_dir = generated(args, spec)
    limits = link_limits(read_manifest(gen_dir))
    if limits:
        raise InputError("; ".join(limits))
    say(f"building the STM32F405 firmware of {spec.name} and flying {args.duration:g} s of the "
        "mission on QEMU's netduinoplus2 ...")
    run = run_hil(gen_dir, gen_dir / "build" / "firmware", args.duration,
                  WireFaults(seed=args.seed, **rates))
    out_dir.mkdir(parents=True, exist_ok=True)
    run.hil.write_csv(out_dir / "hil.csv")
    run.sil.write_csv(out_dir / "sil.csv")
    text = summary(run, spec.name, args.duration)
    problems = run.problems()
    text += "\n" + ("\n".join(f"- FAILED: {p}" for p in problems) if problems else
                    "- every promise held (docs/firmware.md)") + "\n"
    (out_dir / "summary.md").write_text(text)
    manifest = read_manifest(gen_dir)
    plot_runs({"firmware on the emulated STM32F405": run.hil, "float SIL, same wire state": run.sil},
              out_dir / "hil.png", f"{spec.name}: the mission with the controller on the emulated "
              f"STM32F405 (QEMU), {len(run.affected)} ticks lost on the wire", manifest,
              SCENARIOS["mission"].setpoint)
    print(text)
    print(f"wrote {out_dir}/hil.csv, sil.csv, hil.png, summary.md")
    if problems:
        say("FAILED: " + "; ".join(problems))
        return EXIT_FAIL
    return 0


def register(sub) -> None:
    s = command(sub, "hil", cmd_hil, help="hardware in the loop in emulation: the mission with the "
                "controller on an STM32F405 (QEMU netduinoplus2), frames on its UART")
    add_gen(s)
    add_out(s, "out/<vehicle>/hil")
    s.add_argument("--duration", type=float, default=120.0, metavar="T",
                   help="mission length [s] (default 120)")
    for key, what in zip(FAULTS, ("a byte of the tick's state flipped (bad CRC)",
                                  "the tick's state never sent", "the tick's state sent twice",
                                  "an older tick's state sent again after it",
                                  "20 bytes of noise before the tick's state")):
        s.add_argument(f"--{key}", type=float, default=0.0, metavar="FRACTION",
                       help=f"ticks with {what} (default 0)")
    s.add_argument("--seed", type=int, default=1, help="seed of the wire's faults (default 1)")

