"""Generation of a complete folder: the generator's code (codegen.export) plus the reference
vectors that the oracle computes for it (test/vectors.h, replayed by `make check`).

The generator's layers may not call the oracle (docs/design.md, "Layers"), so the composition
lives here, one layer above both: :func:`render_folder` is ``export.render`` plus the vectors,
and the freshness policy and golden check of ``export.pipeline`` run on it. Every command that
generates a folder for the user (``uvac generate``, ``uvac golden``, and the commands that
regenerate a missing or stale folder) goes through this module.
"""

from __future__ import annotations

from pathlib import Path

from codegen.export import pipeline
from codegen.export.casadi_backend import PRECISIONS
from codegen.export.check_program import VECTORS_FILE, render_vectors
from codegen.export.generate import render as _render, write_files
from codegen.verify.vectors import vectors_of_files

__all__ = ["render_folder", "generate", "ensure_generated", "golden_differences", "VECTORS_FILE"]


def render_folder(spec, precisions: tuple[str, ...] = PRECISIONS) -> dict[str, str]:
    """All files of generated/<vehicle>/, the reference vectors included; writes nothing."""
    import json

    files = _render(spec, precisions)
    files[VECTORS_FILE] = render_vectors(json.loads(files["manifest.json"]), vectors_of_files(files))
    return files


def generate(spec, gen_dir: Path, precisions: tuple[str, ...] = PRECISIONS):
    """Render everything, then write what changed: (files, changed paths)."""
    files = render_folder(spec, precisions)
    return files, write_files(files, gen_dir)


def ensure_generated(spec, gen_dir: Path, precisions=None, log=print, on_code=None) -> None:
    """Generate gen_dir (with its vectors) when it is missing, stale or has no vectors.

    With ``on_code``, the code is written first and ``on_code()`` called (a caller starts the
    compilers there), then the reference vectors are computed and written: they need no C, so
    the two overlap. The old vectors go first, so an interrupted run leaves the folder stale."""
    if on_code is None:
        render_files = render_folder
    else:
        def render_files(spec, precisions):
            import json

            files = _render(spec, precisions)
            (Path(gen_dir) / VECTORS_FILE).unlink(missing_ok=True)
            write_files(files, gen_dir)
            on_code()
            files[VECTORS_FILE] = render_vectors(json.loads(files["manifest.json"]),
                                                 vectors_of_files(files))
            return files   # the pipeline writes what changed: the vectors
    pipeline.ensure_generated(spec, gen_dir, precisions, log, render_files=render_files,
                              required=(VECTORS_FILE,))


def golden_differences(spec, gen_dir: Path, context: int = 2):
    """[(path, unified diff lines)] of every file of a regeneration (vectors included) that
    differs from gen_dir."""
    return pipeline.golden_differences(spec, gen_dir, context, files=render_folder(spec))
