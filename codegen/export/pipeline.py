"""Pipeline policy of the export stage: when a generated folder is stale, and how the committed
golden files differ from a regeneration."""

from __future__ import annotations

import difflib
import json
import sys
from pathlib import Path

from codegen import __version__
from codegen import spec as specmod
from codegen.errors import UsageError
from codegen.export.casadi_backend import PRECISIONS
from codegen.export.generate import render, write_files


def read_manifest_or_none(gen_dir: Path):
    """The folder's manifest.json as a dict, or None when it is missing or unreadable."""
    try:
        return json.loads((Path(gen_dir) / "manifest.json").read_text())
    except (OSError, json.JSONDecodeError):
        return None


def check_owner(spec, gen_dir: Path) -> None:
    """Never write one vehicle's code over another's: a folder whose manifest names another
    vehicle is refused (a stale folder of the same vehicle is regenerated as usual)."""
    man = read_manifest_or_none(gen_dir)
    owner = man.get("vehicle") if isinstance(man, dict) else None
    if owner is not None and owner != spec.name:
        raise UsageError(f"{gen_dir}: holds the generated code of vehicle {owner!r}, not of "
                         f"{spec.name!r}; name its spec (its copy: {Path(gen_dir) / 'spec.toml'}) "
                         "or choose another folder. Nothing was written")


def ensure_generated(spec, gen_dir: Path, precisions, log, render_files, required=()) -> None:
    """Generate gen_dir with ``render_files(spec, precisions)`` (codegen.verify.generation's adds
    the oracle's reference vectors) when it is missing, was generated from another spec or tool
    version, or lacks one of the ``required`` files; ``precisions`` None: all."""
    check_owner(spec, gen_dir)
    precisions = tuple(precisions or PRECISIONS)
    man = read_manifest_or_none(gen_dir)
    try:
        fresh = (man is not None and man["spec_hash"] == spec.spec_hash()
                 and man["tool_version"] == __version__
                 and set(precisions) <= set(man["precisions"])
                 and all((Path(gen_dir) / rel).is_file() for rel in required))
    except KeyError:
        fresh = False
    if not fresh:
        log(f"generating {gen_dir} ({', '.join(precisions)})")
        write_files(render_files(spec, precisions), gen_dir)


def golden_differences(spec, gen_dir: Path, context: int = 2,
                       files: dict[str, str] | None = None) -> list[tuple[Path, list[str]]]:
    """[(path, unified diff lines)] of every file of a regeneration (``files``, default
    ``render(spec)``) that differs from gen_dir."""
    out = []
    for rel, text in sorted((files if files is not None else render(spec)).items()):
        path = Path(gen_dir) / rel
        old = path.read_text() if path.is_file() else ""
        if old != text:
            out.append((path, list(difflib.unified_diff(
                old.splitlines(True), text.splitlines(True), f"{path} (committed)",
                f"{path} (regenerated)", n=context))))
    return out


def generate_allocation_variant(spec, method: str, root: Path) -> Path:
    """The spec (name or path) generated in double with ``[allocation] method`` set (its priority
    and epsilon kept), under root as ``<name>_<method>``: the twin that `uvac mission
    --allocation both` flies beside the spec's own folder."""
    if sys.version_info >= (3, 11):
        import tomllib
    else:  # pragma: no cover
        import tomli as tomllib

    data = tomllib.loads(specmod.resolve(spec).read_text())
    data.setdefault("allocation", {})["method"] = method
    variant = specmod.parse_spec(data)
    out = Path(root) / f"{variant.name}_{method}"
    write_files(render(variant, ("double",)), out)
    return out


def generate_variant(spec, projection: bool, root: Path) -> Path:
    """The spec (name or path) generated in double with projection on or off, under root
    (``<name>_projection`` or ``<name>_pure``): the loops that margins and long runs compare."""
    if sys.version_info >= (3, 11):
        import tomllib
    else:  # pragma: no cover
        import tomli as tomllib

    data = tomllib.loads(specmod.resolve(spec).read_text())
    data["control"]["projection"] = projection
    variant = specmod.parse_spec(data)
    out = Path(root) / f"{variant.name}_{'projection' if projection else 'pure'}"
    write_files(render(variant, ("double",)), out)
    return out
