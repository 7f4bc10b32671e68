"""Docs that cannot rot: every ```toml block of README.md and docs/ passes `uvac check`, every
key of the spec schema is documented in docs/spec.md, the README stays a short front page with
a table of contents, and nothing points outside the repository."""

from __future__ import annotations

import re
import subprocess
import tomllib
from pathlib import Path

import pytest

from codegen.cli.main import main
from codegen.spec import dump_toml, schema_keys

ROOT = Path(__file__).resolve().parents[1]
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
BLOCK = re.compile(r"^```toml\n(.*?)^```", re.M | re.S)


def _blocks():
    for page in PAGES:
        text = page.read_text()
        for m in BLOCK.finditer(text):
            yield f"{page.relative_to(ROOT)}:{text[:m.start()].count(chr(10)) + 1}", m.group(1)


def _example() -> dict:
    """The complete example spec of docs/spec.md (the first block with a [vehicle] table)."""
    text = (ROOT / "docs" / "spec.md").read_text()
    for m in BLOCK.finditer(text):
        data = tomllib.loads(m.group(1))
        if "vehicle" in data:
            return data
    raise AssertionError("docs/spec.md has no complete example spec")


BLOCKS = list(_blocks())


def test_there_are_toml_blocks_to_check():
    assert len(BLOCKS) >= 3 and any("vehicle" in tomllib.loads(b) for _, b in BLOCKS)


@pytest.mark.parametrize("where, block", BLOCKS, ids=[w for w, _ in BLOCKS])
def test_toml_block_passes_uvac_check(where, block, tmp_path, capsys):
    """A complete spec is checked as it is; a fragment (no [vehicle] table) replaces the tables
    of the same name in docs/spec.md's complete example."""
    data = tomllib.loads(block)
    if "vehicle" not in data:
        data = dict(_example(), **data)
    path = tmp_path / "block.toml"
    path.write_text(dump_toml(data))
    code = main(["check", str(path)])
    assert code == 0, f"{where}: uvac check says\n{capsys.readouterr().err}"


def _section(text: str, heading: str) -> str:
    start = text.index(heading)
    nxt = re.search(r"^#{1,3} ", text[start + len(heading):], re.M)
    return text[start:start + len(heading) + (nxt.start() if nxt else len(text))]


def test_every_schema_key_is_documented():
    text = (ROOT / "docs" / "spec.md").read_text()
    missing = []
    for key in schema_keys():
        table, _, leaf = key.rpartition(".")
        heading = {"thrust_models.<name>": "### [thrust_models.NAME]",
                   "thrusters[]": "### [[thrusters]]"}.get(table, f"### [{table}]")
        if heading not in text or f"`{leaf}`" not in _section(text, heading):
            missing.append(key)
    assert not missing, f"keys of the schema not documented in their docs/spec.md section: {missing}"


def test_readme_is_a_short_front_page_with_contents():
    text = (ROOT / "README.md").read_text()
    assert len(text.splitlines()) <= 300
    linked = set(re.findall(r"\]\((docs/[\w-]+\.md)", text))
    pages = {f"docs/{p.name}" for p in (ROOT / "docs").glob("*.md")}
    assert pages <= linked, f"docs pages not in the README's contents: {sorted(pages - linked)}"
    assert "make run" in text and "make test" in text


def test_nothing_points_outside_the_repository():
    tracked = subprocess.run(["git", "ls-files"], cwd=ROOT, capture_output=True, text=True,
                             check=True).stdout.split()
    bad = []
    for rel in tracked:
        if not rel.endswith((".py", ".md", ".c", ".h", ".hpp", ".cpp", ".toml", ".j2")):
            continue
        text = (ROOT / rel).read_text(errors="replace")
        for pattern in ("DESIGN.md", "/work/", "../shared"):
            if pattern in text and rel != "tests/test_docs.py":
                bad.append(f"{rel}: {pattern}")
    assert not bad, bad
