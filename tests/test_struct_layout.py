"""The loop's C/Python interface from one table (codegen/facts.py LOOP_STRUCTS, LOG_ROW,
INIT_ERRORS): every field of the loop's structs and of the SIL plant has the same offset, size
and type in the compiled C (the generated uvac_vehicle.h) as in the ctypes classes of
codegen.bindings.loop, and the C structs have exactly the table's members; the sil_run() log
columns and the init() codes are the table's too.

The probe is C11 (test only): ``_Generic`` names each field's element type, ``offsetof`` and
``sizeof`` give the rest; beside it, a positional initializer of every member in the table's
order fails to compile (-Wextra -Werror) when the C struct has a member more or less, even one
hidden in padding. The planted bugs below
are what the comparison is for: fields swapped in the header (where sizeof cannot see it) or in
the ctypes builder, and changes to a struct's members.
"""

from __future__ import annotations

import ctypes
import json
import re
import shutil
import subprocess

import pytest

from codegen import facts
from codegen.bindings.loop import log_layout, struct_types
from codegen.export.loop_interface import interface_sizes

PRECISIONS = ("double", "float")
# the C spellings the probe names and their ctypes (independent of the builder's own mapping;
# on LP64 ctypes has one class for unsigned long and unsigned long long)
PROBE_TYPES = {"double": ctypes.c_double, "float": ctypes.c_float, "int": ctypes.c_int,
               "unsigned": ctypes.c_uint, "long": ctypes.c_long, "unsigned long": ctypes.c_ulong,
               "unsigned long long": ctypes.c_ulonglong}
# two adjacent fields of the same type and size (in a 6-number-pose folder) in every struct with
# more than one field: swapped, sizeof cannot tell
SWAPS = {"config": ("pitch_margin", "max_position"), "measurement": ("eta", "nu"),
         "output": ("tau", "tau_achieved"), "state": ("started", "faulted"),
         "plant": ("time_constant", "rate_limit")}
EULER_SIZES = {"N_POSE": 6, "N_THRUSTERS": 8, "N_THETA_B": 43, "N_THETA": 60}
# (struct, header text, planted text): members of another count, type, or one more
CHANGES = {
    "setpoint x_d count": ("setpoint", "x_d[UVAC_N_POSE];", "x_d[UVAC_N_POSE + 1];"),
    "plant noise count": ("plant", "noise[12];", "noise[13];"),
    "plant past shape": ("plant", "past[UVAC_SIL_MAX_DELAY + 1][", "past[UVAC_SIL_MAX_DELAY]["),
    "plant ticks type": ("plant", "long ticks;", "int ticks;"),
    "plant field added": ("plant", "uvac_real current[3];", "uvac_real current[3]; uvac_real drift;"),
    "plant field added in padding": ("plant", "int delay;", "int delay; int spare;"),
}


def _dims(count) -> int:
    return 0 if count == 1 else len(count) if isinstance(count, tuple) else 1


def probe_source() -> str:
    """The C11 probe over the table: per struct its sizeof and per field offset, size and
    element type; the log columns; the init codes and texts."""
    generic = ", ".join(f'{t}: "{t}"' for t in PROBE_TYPES)
    lines = ["#include <stddef.h>", "#include <stdio.h>", '#include "uvac_vehicle.h"',
             f'#define TYPE_NAME(x) _Generic((x), {generic}, UVAC_PREFIX(config): "config", '
             'default: "?")', "int main(void) {", "  int k;"]
    for struct, fields in facts.LOOP_STRUCTS.items():
        T = f"UVAC_PREFIX({struct})"
        lines.append(f'  printf("struct {struct} %zu\\n", sizeof({T}));')
        for name, _, count, _ in fields:
            member = f"(({T} *)0)->{name}"
            lines.append(f'  printf("field {struct} {name} %zu %zu %s\\n", offsetof({T}, {name}), '
                         f'sizeof {member}, TYPE_NAME({member}{"[0]" * _dims(count)}));')
    for name, _, _ in facts.LOG_ROW:
        lines.append(f'  printf("log {name} %d\\n", (int)UVAC_SIL_LOG_{name.upper()});')
    lines.append('  printf("log_cols %d\\n", (int)UVAC_SIL_LOG_COLS);')
    codes = ["UVAC_INIT_OK"] + [f"UVAC_INIT_{f.upper()}" for f in facts.INIT_ERRORS]
    lines += ["  {", "    static const char *const text[] = {UVAC_INIT_MESSAGES};",
              f"    const int code[] = {{{', '.join(codes)}}};",
              "    for (k = 0; k < (int)(sizeof text / sizeof text[0]); ++k)",
              '      printf("init %d %s\\n", k < (int)(sizeof code / sizeof code[0]) ? code[k] : 1, text[k]);',
              "  }", "  return 0;", "}"]
    return "\n".join(lines) + "\n"


def members_source(struct: str) -> str:
    """A positional initializer of the table's members of ``struct``, in order: with -Wextra
    -Werror it compiles only if the C struct has exactly these members (a member more leaves
    the last uninitialised or meets braces of the wrong shape, one less has too many)."""
    inits = ", ".join("{0}" if t in facts.LOOP_STRUCTS else "{" * _dims(c) + "0" + "}" * _dims(c)
                      for _, t, c, _ in facts.LOOP_STRUCTS[struct])
    return f'#include "uvac_vehicle.h"\nUVAC_PREFIX({struct}) probe_{struct} = {{{inits}}};\n'


CFLAGS = ["-std=c11", "-Wall", "-Wextra", "-Werror", "-pedantic"]


def c_layout(include: str, tmp_path) -> dict:
    """What the compiler makes of the table's structs with the headers in ``include``:
    ``members`` {struct: compiler error, "" when its members are the table's}, and from the
    probe's output (or its compiler ``error``) the sizes, fields, log columns and init codes."""
    out = {"members": {}, "structs": {}, "fields": {}, "log": {}, "init": []}
    for struct in facts.LOOP_STRUCTS:
        src = tmp_path / f"members_{struct}.c"
        src.write_text(members_source(struct))
        proc = subprocess.run(["cc", *CFLAGS, "-fsyntax-only", f"-I{include}", str(src)],
                              capture_output=True, text=True)
        out["members"][struct] = proc.stderr if proc.returncode else ""
    src, exe = tmp_path / "probe.c", tmp_path / "probe"
    src.write_text(probe_source())
    proc = subprocess.run(["cc", *CFLAGS, f"-I{include}", str(src), "-o", str(exe)],
                          capture_output=True, text=True)
    if proc.returncode != 0:
        return dict(out, error=proc.stderr)
    for line in subprocess.run([str(exe)], capture_output=True, text=True, check=True).stdout.splitlines():
        kind, *rest = line.split(" ")
        if kind == "struct":
            out["structs"][rest[0]] = int(rest[1])
        elif kind == "field":      # struct, name, offset, size, element type (may hold spaces)
            out["fields"][rest[0], rest[1]] = (int(rest[2]), int(rest[3]), " ".join(rest[4:]))
        elif kind == "log":
            out["log"][rest[0]] = int(rest[1])
        elif kind == "log_cols":
            out["log_cols"] = int(rest[0])
        else:                      # init, code, text
            out["init"].append((int(rest[0]), " ".join(rest[1:])))
    return out


def _element(t):
    while issubclass(t, ctypes.Array):
        t = t._type_
    return t


def layout_problems(c: dict, types: dict, manifest: dict, precision: str) -> list[str]:
    """Every difference between the compiled C (:func:`c_layout`), the ctypes classes and the
    table; empty when they agree field by field."""
    problems = [f"{struct}: the C struct's members are not the table's:\n{error[:2000]}"
                for struct, error in c["members"].items() if error]
    if "error" in c:
        return problems + [f"the probe does not compile against the header:\n{c['error'][:3000]}"]
    ctype_of = dict(PROBE_TYPES, config=types["config"])
    for struct, cls in types.items():
        if c["structs"][struct] != ctypes.sizeof(cls):
            problems.append(f"{struct}: C sizeof {c['structs'][struct]}, ctypes {ctypes.sizeof(cls)}")
        table = {f: (precision if t == "real" else t) for f, t, _, _ in facts.LOOP_STRUCTS[struct]}
        for name, t in cls._fields_:
            if (struct, name) not in c["fields"]:
                problems.append(f"{struct}.{name}: in ctypes, not in the C probe")
                continue
            offset, size, c_type = c["fields"][struct, name]
            field = getattr(cls, name)
            if (offset, size) != (field.offset, field.size):
                problems.append(f"{struct}.{name}: C offset {offset} size {size}, "
                                f"ctypes offset {field.offset} size {field.size}")
            if ctype_of.get(c_type) is not _element(t):
                problems.append(f"{struct}.{name}: C type {c_type}, ctypes {_element(t).__name__}")
            if c_type != table.get(name):
                problems.append(f"{struct}.{name}: C type {c_type}, the table says {table.get(name)}")
        missing = {f for s, f in c["fields"] if s == struct} - {n for n, _ in cls._fields_}
        problems += [f"{struct}.{f}: in the C probe, not in ctypes" for f in sorted(missing)]
    sizes = interface_sizes(manifest)
    layout = log_layout(sizes["N_THETA_B"], sizes["N_THRUSTERS"], sizes["N_POSE"])
    problems += [f"log column of {name}: C {c['log'][name]}, Python {sl.start}"
                 for name, sl in layout.items() if c["log"][name] != sl.start]
    if c["log_cols"] != max(sl.stop for sl in layout.values()):
        problems.append(f"UVAC_SIL_LOG_COLS {c['log_cols']}, Python {max(sl.stop for sl in layout.values())}")
    if c["init"] != [(-k, text) for k, text in enumerate(facts.init_messages())]:
        problems.append(f"init codes and texts: C {c['init']}")
    return problems


def _manifest(folder):
    return json.loads((folder / "manifest.json").read_text())


@pytest.fixture(params=PRECISIONS)
def precision(request):
    return request.param


@pytest.mark.parametrize("folder", ["bluerov2_heavy", "bluerov2", "bluerov2_heavy_wu2018", "quaternion"])
def test_c_and_ctypes_agree_field_by_field(generated_dirs, quaternion_dir, folder, precision, tmp_path):
    gen = quaternion_dir if folder == "quaternion" else generated_dirs[folder]
    manifest = _manifest(gen)
    c = c_layout(gen / precision, tmp_path)
    problems = layout_problems(c, struct_types(manifest, precision), manifest, precision)
    assert not problems, "\n".join(problems)
    assert set(c.get("structs", {})) == set(facts.LOOP_STRUCTS)
    assert len(c["fields"]) == sum(len(f) for f in facts.LOOP_STRUCTS.values())


def test_every_struct_has_a_planted_bug():
    assert set(SWAPS) | {s for s, _, _ in CHANGES.values()} == set(facts.LOOP_STRUCTS)
    for struct, (a, b) in SWAPS.items():   # adjacent, same type, same size in a 6-number pose
        fields = {f[0]: (k, f[1], facts.count_dims(f[2], EULER_SIZES))
                  for k, f in enumerate(facts.LOOP_STRUCTS[struct])}
        assert fields[b][0] == fields[a][0] + 1 and fields[a][1:] == fields[b][1:], struct


def _struct_block(text: str, struct: str) -> tuple[int, int]:
    end = text.index(f"}} UVAC_PREFIX({struct});")
    return text.rindex("typedef struct {", 0, end), end


def _planted(default_dir, precision, tmp_path, edit) -> dict:
    """c_layout() of a copy of the folder's headers whose uvac_vehicle.h went through ``edit``."""
    copy = tmp_path / "planted"
    shutil.copytree(default_dir / precision, copy)
    header = copy / "uvac_vehicle.h"
    planted = edit(header.read_text())
    assert planted != header.read_text()
    header.write_text(planted)
    return c_layout(copy, tmp_path)


def swap_in_header(text: str, struct: str, a: str, b: str) -> str:
    """The header with fields a and b of a struct (same type) in each other's place."""
    start, end = _struct_block(text, struct)
    block = text[start:end]
    decl = {name: re.search(rf"^  [\w ()]+? ({name}(?:\[[^\]]*\])*);", block, re.M) for name in (a, b)}
    (first, second) = sorted(decl.values(), key=lambda m: m.start())
    block = (block[:first.start(1)] + second.group(1) + block[first.end(1):second.start(1)]
             + first.group(1) + block[second.end(1):])
    return text[:start] + block + text[end:]


@pytest.mark.parametrize("struct", list(SWAPS))
def test_a_field_swap_in_the_header_is_caught(default_dir, precision, tmp_path, struct):
    a, b = SWAPS[struct]
    manifest = _manifest(default_dir)
    c = _planted(default_dir, precision, tmp_path, lambda t: swap_in_header(t, struct, a, b))
    types = struct_types(manifest, precision)
    assert c["structs"][struct] == ctypes.sizeof(types[struct])   # what sizeof alone misses
    problems = layout_problems(c, types, manifest, precision)
    assert any(p.startswith(f"{struct}.{a}: C offset") for p in problems), problems
    assert any(p.startswith(f"{struct}.{b}: C offset") for p in problems), problems


@pytest.mark.parametrize("change", list(CHANGES))
def test_a_changed_struct_in_the_header_is_caught(default_dir, precision, tmp_path, change):
    struct, old, new = CHANGES[change]

    def edit(text):
        start, end = _struct_block(text, struct)
        assert text[start:end].count(old) == 1
        return text[:start] + text[start:end].replace(old, new) + text[end:]
    manifest = _manifest(default_dir)
    c = _planted(default_dir, precision, tmp_path, edit)
    problems = layout_problems(c, struct_types(manifest, precision), manifest, precision)
    assert any(p.startswith(struct) for p in problems), problems


@pytest.mark.parametrize("struct", list(SWAPS) + ["setpoint"])
def test_a_planted_bug_in_the_ctypes_builder_is_caught(default_dir, precision, tmp_path, struct,
                                                       monkeypatch):
    """The table changed after the header was generated: the builder's classes no longer match."""
    manifest = _manifest(default_dir)
    c = c_layout(default_dir / precision, tmp_path)
    fields = list(facts.LOOP_STRUCTS[struct])
    if struct in SWAPS:
        k = [f[0] for f in fields].index(SWAPS[struct][0])
        fields[k], fields[k + 1] = fields[k + 1], fields[k]
    else:
        fields[0] = fields[0][:2] + ("N_POSE + 1",) + fields[0][3:]
    monkeypatch.setitem(facts.LOOP_STRUCTS, struct, tuple(fields))
    problems = layout_problems(c, struct_types(manifest, precision), manifest, precision)
    assert any(p.startswith(f"{struct}.") for p in problems), problems
