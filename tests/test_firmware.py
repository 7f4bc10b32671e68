"""The firmware route of the generated folder's README, taken as written: a small firmware (one
main that runs 200 ticks) cross-built for the Cortex-M4F from a copy of the folder, once with the
README's `make static` line and once with CMake and the README's toolchain file, linked with
`--gc-sections`, and run on the emulated core (qemu mps2-an386, semihosting). Both give the
host build's commands; the link keeps about what `uvac report` counts for the loop."""

from __future__ import annotations

import re
import shlex
import shutil
import subprocess
from pathlib import Path

import pytest

from codegen import spec as specmod
from codegen.facts import RUNTIME_DIR
from codegen.verify import targets as tg
from test_check import FIRMWARE_MAIN, _copy

DEFAULT = specmod.DEFAULT_VEHICLE
TARGET = tg.TARGETS["cortex-m4f"]
STEMS = [f"{DEFAULT}_model", DEFAULT, f"{DEFAULT}_allocation", "uvac_loop"]
BOARD = ["-nostartfiles", "--specs=rdimon.specs", f"-T{RUNTIME_DIR / 'targets' / 'mps2.ld'}"]

pytestmark = pytest.mark.skipif(tg.toolchain_missing() is not None or shutil.which("cmake") is None,
                                reason=f"{tg.toolchain_missing() or 'cmake not installed'}")


def _readme_block(readme: str, language: str, first: str) -> str:
    """The README's fenced block of ``language`` whose text holds ``first``."""
    blocks = re.findall(rf"```{language}\n(.*?)```", readme, re.S)
    return next(b for b in blocks if first in b)


def _run(cmd, **kw) -> str:
    proc = subprocess.run(cmd, capture_output=True, text=True, **kw)
    assert proc.returncode == 0, f"{' '.join(map(str, cmd))}\n{proc.stdout}{proc.stderr}"
    return proc.stdout


def _kept(map_file: Path, stems: list[str]) -> int:
    """text + rodata the link kept (after the map's list of discarded sections) of the objects
    or archive members named ``<stem>.o`` / ``<stem>.c.obj``."""
    text = map_file.read_text()
    kept = text[text.find("Linker script and memory map"):]
    members = re.compile(r"[/(](" + "|".join(map(re.escape, stems)) + r")(\.c)?\.o(bj)?\)?$")
    return sum(int(size, 16) for _, size, obj in re.findall(
        r"^ \.(text|rodata)\S*\s+0x[0-9a-f]+\s+0x([0-9a-f]+)\s+(\S+)$", kept, re.M)
        if members.search(obj))


@pytest.fixture(scope="module")
def firmware(generated_dirs, tmp_path_factory):
    """The folder copy, main.c, the host run's commands and the README."""
    tmp = tmp_path_factory.mktemp("firmware")
    folder = _copy(generated_dirs[DEFAULT], tmp / "vendor")
    (tmp / "main.c").write_text(FIRMWARE_MAIN)
    host = tmp / "host"
    _run(["cc", "-std=c99", "-O2", "-ffp-contract=off", f"-I{folder}/float", f"-I{folder}/runtime",
          str(tmp / "main.c"), *map(str, sorted((folder / "float").glob("*.c"))),
          str(folder / "runtime" / "uvac_loop.c"), "-lm", "-o", str(host)])
    return tmp, folder, _run([str(host)]), (folder / "README.md").read_text()


def _on_the_core(elf: Path) -> str:
    rc, out = tg.run_qemu(elf, TARGET)
    assert rc == 0, out
    return out


def test_the_make_static_line_builds_a_firmware_that_flies_on_the_m4f(firmware):
    tmp, folder, host, readme = firmware
    block = _readme_block(readme, "sh", "make static")
    arch = re.search(r'ARCH="([^"]+)"', block).group(1)
    line = next(l for l in block.splitlines() if l.startswith("make static"))
    line = line.replace("$ARCH", arch)
    _run(shlex.split(line) + ["-C", str(folder)])
    elf = tmp / "fw_make.elf"
    _run(["arm-none-eabi-gcc", "-std=c99", "-O2", *arch.split(), "-ffunction-sections", "-fdata-sections",
          f"-I{folder}/float", f"-I{folder}/runtime", str(tmp / "main.c"),
          str(RUNTIME_DIR / "targets" / "startup.c"), *BOARD, "-Wl,--gc-sections",
          f"-Wl,-Map={elf.with_suffix('.map')}", str(folder / "build" / "float" / f"lib{DEFAULT}.a"),
          "-lm", "-o", str(elf)])
    assert _on_the_core(elf) == host
    _as_lean_as_the_report(firmware, elf.with_suffix(".map"))


def _as_lean_as_the_report(firmware, map_file: Path) -> None:
    """The link keeps the loop and what it calls: within 10 % of what `uvac report` counts of the
    generated code and the loop (its PIL build for the M4F, measured the same way)."""
    tmp, folder = firmware[:2]
    report = tmp / "report" / "pil.elf"
    if not report.exists():
        rows, theta0 = tg.record_inputs(folder)
        report.parent.mkdir(exist_ok=True)
        (report.parent / "pil_vectors.h").write_text(tg.vectors_header(rows, theta0, TARGET.precision))
        tg.build_target(folder, TARGET, report.parent)
    counted = tg.footprint(report.with_suffix(".map"), [s + ".o" for s in STEMS])
    counted = counted["text"] + counted["rodata"]
    kept = _kept(map_file, STEMS)
    print(f"{map_file.name}: the link keeps {kept} B of the model and loop; uvac report counts {counted} B")
    assert abs(kept - counted) <= 0.1 * counted


def test_the_cmake_lines_and_toolchain_file_build_the_same_firmware(firmware):
    tmp, folder, host, readme = firmware
    toolchain = tmp / "arm-none-eabi.cmake"
    toolchain.write_text(_readme_block(readme, "cmake", "CMAKE_SYSTEM_NAME"))
    target = re.search(r"target_link_libraries\(firmware PRIVATE\s+(\w+)\)", readme.replace("\n", " "))
    assert target and target.group(1) == f"{DEFAULT}_loop_float"
    (tmp / "CMakeLists.txt").write_text(
        "cmake_minimum_required(VERSION 3.13)\nproject(fw C)\nadd_subdirectory(vendor)\n"
        f"add_executable(fw main.c {RUNTIME_DIR / 'targets' / 'startup.c'})\n"
        f"target_link_libraries(fw PRIVATE {target.group(1)})\n"
        f"target_link_options(fw PRIVATE {' '.join(BOARD)} -Wl,-Map=fw.map)\n"
        "set_target_properties(fw PROPERTIES SUFFIX .elf)\n")
    build = tmp / "build-cmake"
    _run(["cmake", "-S", str(tmp), "-B", str(build), f"-DCMAKE_TOOLCHAIN_FILE={toolchain}"])
    _run(["cmake", "--build", str(build)])
    assert _on_the_core(build / "fw.elf") == host
    _as_lean_as_the_report(firmware, build / "fw.map")


def test_the_firmware_folder_builds_by_its_readme_as_written(generated_dirs, tmp_path):
    """firmware/README.md's build lines, run as written in a copy of the folder, give the .elf
    and .bin (the earlier `-DCMAKE_TOOLCHAIN_FILE=firmware/arm-none-eabi.cmake` was not found:
    CMake looks for a relative toolchain file in the build folder and the source folder); a
    configuration for the host stops with a message naming the target instead of failing on the
    start-up code's assembly."""
    folder = _copy(generated_dirs[DEFAULT], tmp_path / "folder")
    block = _readme_block((folder / "firmware" / "README.md").read_text(), "sh", "cmake -S firmware")
    for line in block.splitlines():
        _run(shlex.split(line.split("#")[0]), cwd=folder)
    for suffix in (".elf", ".bin"):
        assert (folder / "build-firmware" / f"{DEFAULT}_stm32f405{suffix}").stat().st_size > 10_000
    host = tmp_path / "host.cmake"
    host.write_text("set(CMAKE_SYSTEM_NAME Linux)\n")
    proc = subprocess.run(["cmake", "-S", "firmware", "-B", "build-host",
                           f"-DCMAKE_TOOLCHAIN_FILE={host}"], cwd=folder, capture_output=True,
                          text=True)
    assert proc.returncode != 0 and "the firmware is for the STM32F4" in proc.stderr, proc.stderr
