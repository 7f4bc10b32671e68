"""Generation of a complete folder: the generator's code (codegen.export) plus the reference
vectors that the oracle computes for it (test/vectors.h, replayed by `make check`).

The generator's layers may not call the oracle (docs/design.md, "Layers"), so the composition
lives here: ``export.render`` plus the vectors, with ``export.pipeline``'s freshness policy and
golden check. Every command that generates a folder for the user goes through this module.
"""

from __future__ import annotations

import json
import multiprocessing
import sys
from pathlib import Path

from codegen.errors import UvacError
from codegen.export import pipeline
from codegen.export.casadi_backend import PRECISIONS
from codegen.export.check_program import VECTORS_FILE, render_vectors
from codegen.export.generate import render as _render, write_files
from codegen.verify.vectors import vectors_of_files

__all__ = ["render_folder", "generate", "ensure_generated", "golden_differences", "VECTORS_FILE"]


def render_folder(spec, precisions: tuple[str, ...] = PRECISIONS) -> dict[str, str]:
    """All files of generated/<vehicle>/, the reference vectors included; writes nothing."""
    files = _render(spec, precisions)
    files[VECTORS_FILE] = _vectors_text(files)
    return files


def _vectors_text(files: dict) -> str:
    """test/vectors.h of the rendered folder: the oracle's reference vectors."""
    return render_vectors(json.loads(files["manifest.json"]), vectors_of_files(files))


def generate(spec, gen_dir: Path, precisions: tuple[str, ...] = PRECISIONS):
    """Render everything, then write what changed: (files, changed paths)."""
    pipeline.check_owner(spec, gen_dir)
    files = render_folder(spec, precisions)
    return files, write_files(files, gen_dir)


def ensure_generated(spec, gen_dir: Path, precisions=None, log=print, on_code=None):
    """Generate gen_dir (with its vectors) when it is missing, stale or has no vectors.

    With ``on_code``, the code is written first and ``on_code()`` called (a caller starts the
    compilers there, as processes: no thread may run when this process forks); the reference
    vectors, which need no C, are computed meanwhile in a forked process that writes them when
    done. Returns a callable that waits for that process and raises if it failed (None when
    nothing was generated). The old vectors go first, so an interrupted run leaves the folder
    stale."""
    pending = []

    def render_files(spec, precisions):
        files = _render(spec, precisions)
        (Path(gen_dir) / VECTORS_FILE).unlink(missing_ok=True)
        write_files(files, gen_dir)
        on_code()
        pending.append(_vectors_meanwhile(files, Path(gen_dir)))
        return files   # written already: the pipeline finds nothing changed

    pipeline.ensure_generated(spec, gen_dir, precisions, log, required=(VECTORS_FILE,),
                              render_files=render_folder if on_code is None else render_files)
    return pending[0] if pending else None


def _write_vectors(files: dict, gen_dir: Path) -> None:
    write_files({VECTORS_FILE: _vectors_text(files)}, gen_dir)


def _vectors_meanwhile(files: dict, gen_dir: Path):
    """_write_vectors in a forked child (no start-up: the oracle is already imported), or right
    here where fork is not available. Returns wait(), which raises if the child failed."""
    if "fork" not in multiprocessing.get_all_start_methods():
        _write_vectors(files, gen_dir)
        return lambda: None
    for stream in (sys.stdout, sys.stderr):   # else the child flushes their copies again
        stream.flush()
    child = multiprocessing.get_context("fork").Process(target=_write_vectors,
                                                        args=(files, gen_dir), daemon=True)
    child.start()

    def wait() -> None:
        child.join()
        if child.exitcode != 0:
            raise UvacError(f"{gen_dir / VECTORS_FILE}: computing the oracle's reference vectors "
                            f"failed (exit {child.exitcode}; the traceback is above); the "
                            f"folder has no vectors and will be regenerated")
    return wait


def golden_differences(spec, gen_dir: Path, context: int = 2):
    """[(path, unified diff lines)] of every file of a regeneration (vectors included) that
    differs from gen_dir."""
    return pipeline.golden_differences(spec, gen_dir, context, files=render_folder(spec))
