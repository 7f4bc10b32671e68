"""The companion computer's build (the Raspberry Pi of a BlueROV2 runs aarch64 Linux): the
folder's own `make check`, cross-compiled with aarch64-linux-gnu-gcc and run under qemu-aarch64
(user-mode emulation), and the size of the folder's static library for that target.

Nothing here is special to the folder: its Makefile takes ``CC=``, ``AR=``, ``CFLAGS=``,
``BUILD_DIR=`` and ``RUN=`` (the emulator that runs the check program). The check program is
linked statically, so qemu-aarch64 needs no sysroot.
"""

from __future__ import annotations

import json
import re
import shutil
import subprocess
from pathlib import Path

from codegen.errors import TargetError
from codegen.verify.target_check import CheckRun, parse_check_output, worst_check

CC, AR, SIZE, QEMU = ("aarch64-linux-gnu-gcc", "aarch64-linux-gnu-ar", "aarch64-linux-gnu-size",
                      "qemu-aarch64")
DEBIAN = "gcc-aarch64-linux-gnu libc6-dev-arm64-cross qemu-user"
CFLAGS = "-O2 -static"
EM_AARCH64 = 183          # e_machine of an aarch64 ELF file
PRECISIONS = ("double", "float")


def companion_missing() -> str | None:
    """Why the aarch64 build cannot run here, or None."""
    for tool in (CC, AR, SIZE, QEMU):
        if shutil.which(tool) is None:
            return f"{tool} not found (Debian: {DEBIAN})"
    return None


def make_args(build_dir: Path) -> list[str]:
    """The folder Makefile's variables for the aarch64 build into build_dir."""
    return [f"CC={CC}", f"AR={AR}", f"CFLAGS={CFLAGS}", f"BUILD_DIR={Path(build_dir).resolve()}",
            f"RUN={QEMU}"]


def _make(gen_dir: Path, build_dir: Path, *goals: str) -> subprocess.CompletedProcess:
    return subprocess.run(["make", "--no-print-directory", "-C", str(gen_dir), *goals,
                           *make_args(build_dir)], capture_output=True, text=True, timeout=600)


def check_companion(gen_dir: Path, build_dir: Path) -> list[CheckRun]:
    """`make check` of both precisions built for aarch64 and run under qemu-aarch64: one parsed
    run per precision (TargetError when the build fails or a program does not finish)."""
    proc = _make(gen_dir, build_dir, "check")
    runs = parse_check_output(proc.stdout)
    if sorted(r.precision for r in runs) != sorted(PRECISIONS) or any(r.passed < 0 for r in runs):
        raise TargetError(f"aarch64: make check did not finish (exit {proc.returncode}):\n"
                          f"{(proc.stdout + proc.stderr)[-2000:]}")
    for run in runs:
        run.returncode = proc.returncode
    return runs


def prefix_of(gen_dir: Path) -> str:
    """The symbol and file prefix of a generated folder (its manifest)."""
    return json.loads((Path(gen_dir) / "manifest.json").read_text())["prefix"]


def check_program(gen_dir: Path, build_dir: Path, precision: str) -> Path:
    """The check program `make check` built for a precision."""
    return Path(build_dir).resolve() / precision / "check" / f"{prefix_of(gen_dir)}_check"


def elf_machine(path: Path) -> int:
    """e_machine of an ELF file (183: aarch64)."""
    head = Path(path).read_bytes()[:20]
    if head[:4] != b"\x7fELF":
        raise TargetError(f"{path}: not an ELF file")
    return int.from_bytes(head[18:20], "little" if head[5] == 1 else "big")


_TOTALS = re.compile(r"^\s*(\d+)\s+(\d+)\s+(\d+)\s+\d+\s+[0-9a-f]+\s+\(TOTALS\)", re.M)


def library_size(gen_dir: Path, build_dir: Path, precision: str) -> dict:
    """text, data and bss [bytes] of the folder's static library (model, allocation, loop)
    built for aarch64 with -O2."""
    build_dir = Path(build_dir).resolve()
    proc = subprocess.run(["make", "--no-print-directory", "-C", str(gen_dir), "static",
                           f"PRECISION={precision}", f"CC={CC}", f"AR={AR}", "CFLAGS=-O2",
                           f"BUILD_DIR={build_dir / 'lib'}"], capture_output=True, text=True,
                          timeout=600)
    lib = build_dir / "lib" / precision / f"lib{prefix_of(gen_dir)}.a"
    if proc.returncode != 0 or not lib.is_file():
        raise TargetError(f"aarch64: make static PRECISION={precision} failed:\n"
                          f"{(proc.stdout + proc.stderr)[-2000:]}")
    out = subprocess.run([SIZE, "-t", str(lib)], capture_output=True, text=True, check=True).stdout
    m = _TOTALS.search(out)
    if m is None:
        raise TargetError(f"aarch64: no totals in {SIZE} -t {lib}:\n{out}")
    return {"text": int(m.group(1)), "data": int(m.group(2)), "bss": int(m.group(3))}


def companion_section(gen_dir: Path, build_root: Path) -> tuple[list[str], list[CheckRun]]:
    """The markdown section of `uvac report` on the aarch64 build; a skip line when the tools
    are missing (no runs then)."""
    lines = ["", "## The companion computer (aarch64 Linux)", ""]
    missing = companion_missing()
    if missing:
        return lines + [f"Skipped: {missing}."], []
    build_root = Path(build_root) / "aarch64"
    runs = check_companion(gen_dir, build_root / "check")
    lines += [f"The folder's `make check` built with `{CC}` (`CFLAGS=\"{CFLAGS}\"`) and run under "
              f"`{QEMU}`; the size is the folder's static library (`make static`, `-O2`, model, "
              "allocation and loop; libm not counted).", "",
              "| target | precision | text | data + bss | passed | failed | worst check (error / bound) |",
              "| --- | --- | --- | --- | --- | --- | --- |"]
    for run in sorted(runs, key=lambda r: PRECISIONS.index(r.precision)):
        size = library_size(gen_dir, build_root, run.precision)
        lines.append(f"| aarch64 (Linux, {QEMU}) | {run.precision} | {size['text']} B "
                     f"({size['text'] / 1024:.1f} KB) | {size['data'] + size['bss']} B | "
                     f"{run.passed} | {run.failed}"
                     f"{' (' + ', '.join(run.failures) + ')' if run.failures else ''} | "
                     f"{worst_check(run)} |")
    return lines, runs
