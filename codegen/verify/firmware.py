"""The STM32F405 firmware of a generated folder (firmware/, docs/firmware.md): its build by the
folder's CMake route, its size, and the emulated board it runs on (QEMU's netduinoplus2, USART1
on a TCP socket)."""

from __future__ import annotations

import shutil
import socket
import subprocess
import time
from pathlib import Path

from codegen.errors import TargetError
from codegen.bindings.clib import read_manifest
from codegen.verify.targets import _run

BOARD = "netduinoplus2"       # QEMU's STM32F405 board
FLASH_BUDGET, RAM_BUDGET = 64 * 1024, 16 * 1024   # bytes (issue 33)
STACK_RESERVE = 8 * 1024      # bytes: _stack_size of stm32f405.ld
FW_FLAG_LINK = 0x10000        # UVAC_FW_FLAG_LINK of uvac_firmware.c: the firmware's safe output
TIMEOUT_PERIODS = 10          # UVAC_FW_TIMEOUT_PERIODS


def firmware_missing() -> str | None:
    """Why the firmware cannot be built and run here, or None."""
    for tool in ("arm-none-eabi-gcc", "qemu-system-arm", "cmake"):
        if shutil.which(tool) is None:
            return (f"{tool} not found (Debian: gcc-arm-none-eabi libnewlib-arm-none-eabi "
                    "qemu-system-arm cmake)")
    return None


def link_limits(manifest: dict) -> list[str]:
    """What keeps a folder off the firmware's link (firmware/README.md): ticks tagged in whole
    ms (time_boot_ms), SysTick's 24-bit reload at the core clock, 32 commands a frame."""
    period, m = float(manifest["control"]["period"]), len(manifest["allocation"]["thrusters"])
    out = []
    if abs(period * 1000 - round(period * 1000)) > 1e-9:
        out.append(f"[control] period {period:g} s: the serial link tags ticks in whole ms "
                   "(time_boot_ms); use a period of whole milliseconds")
    if period * CLOCK_HZ > 2 ** 24:
        out.append(f"[control] period {period:g} s: beyond SysTick's 24-bit reload at "
                   f"{CLOCK_HZ / 1e6:g} MHz ({2 ** 24 / CLOCK_HZ * 1000:.1f} ms at most)")
    if m > 32:
        out.append(f"{m} thrusters: ACTUATOR_OUTPUT_STATUS carries 32 commands")
    return out


def build_firmware(gen_dir: Path, build_dir: Path) -> Path:
    """The folder's firmware by its own route (firmware/README.md): CMake with the folder's
    toolchain file for arm-none-eabi-gcc. Returns the ELF."""
    gen_dir, build_dir = Path(gen_dir).resolve(), Path(build_dir).resolve()
    fw = gen_dir / "firmware"
    if not (fw / "CMakeLists.txt").is_file():
        raise TargetError(f"{gen_dir}: no firmware/ (a folder with a [control] table and a float "
                          "build has one; regenerate it)")
    if shutil.which("cmake") is None:
        raise TargetError("cmake not found (Debian: cmake)")
    _run(["cmake", "-S", fw, "-B", build_dir, f"-DCMAKE_TOOLCHAIN_FILE={fw / 'arm-none-eabi.cmake'}"],
         "firmware configure")
    _run(["cmake", "--build", build_dir], "firmware build")
    return build_dir / f"{read_manifest(gen_dir)['prefix']}_stm32f405.elf"


def firmware_size(elf: Path) -> dict:
    """{flash, ram, stack_reserve} in bytes: flash = text + data, ram = data + bss (the stack's
    reserve apart)."""
    out = _run(["arm-none-eabi-size", "-B", elf], "arm-none-eabi-size").stdout.splitlines()[1].split()
    text, data, bss = (int(v) for v in out[:3])
    return {"flash": text + data, "ram": data + bss, "stack_reserve": STACK_RESERVE}


CLOCK_HZ = 168e6              # UVAC_CLOCK_HZ: QEMU's netduinoplus2 core clock


def instructions(counts, shift: int):
    """Instructions of a SysTick count measured under -icount shift (2^shift ns each)."""
    return counts / (CLOCK_HZ * 2.0 ** shift * 1e-9)


class Board:
    """The firmware running on QEMU's netduinoplus2, USART1 on a TCP socket (``sock``). A context
    manager: the emulator is killed on exit."""

    def __init__(self, elf: Path, icount_shift: int | None = None):
        self.icount_shift = icount_shift   # -icount: 2^shift ns of virtual time per instruction
        with socket.socket() as probe:
            probe.bind(("127.0.0.1", 0))
            port = probe.getsockname()[1]
        self.proc = subprocess.Popen(
            ["qemu-system-arm", "-M", BOARD, "-nographic", "-monitor", "none",
             "-chardev", f"socket,id=link,host=127.0.0.1,port={port},server=on,wait=on,nodelay=on",
             "-serial", "chardev:link", "-kernel", str(elf),
             *(["-icount", f"shift={icount_shift}"] if icount_shift is not None else [])],
            stdout=subprocess.PIPE, stderr=subprocess.PIPE, stdin=subprocess.DEVNULL)
        deadline = time.monotonic() + 20
        while True:
            try:
                self.sock = socket.create_connection(("127.0.0.1", port), timeout=1)
                break
            except OSError:
                if self.proc.poll() is not None or time.monotonic() > deadline:
                    self.close()
                    raise TargetError("qemu-system-arm did not open the serial socket: "
                                      + self.proc.stderr.read().decode(errors="replace")[-1000:])
                time.sleep(0.05)
        self.sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        from pymavlink.dialects.v20 import common as mav

        self.parser = mav.MAVLink(None)
        self.boot = self._boot_report(deadline)

    def _boot_report(self, deadline: float):
        """The firmware's boot report (array 3: thrusters, period, clock): before it the USART is
        off and the bytes sent are lost."""
        while time.monotonic() < deadline:
            self.sock.settimeout(max(0.01, deadline - time.monotonic()))
            try:
                data = self.sock.recv(4096)
            except socket.timeout:
                continue
            for msg in self.parser.parse_buffer(data) or []:
                if msg.get_type() == "DEBUG_FLOAT_ARRAY" and msg.array_id == 3:
                    return list(msg.data[:3])
        self.close()
        raise TargetError("the firmware sent no boot report within 20 s")

    @property
    def alive(self) -> bool:
        return self.proc.poll() is None

    def close(self) -> None:
        if getattr(self, "sock", None) is not None:
            self.sock.close()
        if self.proc.poll() is None:
            self.proc.kill()
        self.proc.wait()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

