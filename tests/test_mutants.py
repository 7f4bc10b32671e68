"""The mutation list stays current: every mutant of ``make mutate`` must find its text exactly
once (run_mutants.py stops on the first that does not, but only ``make mutate`` runs it: three
mutants had gone stale unnoticed), and the tests it names must exist."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tests" / "mutation"))
from mutants import MUTANTS  # noqa: E402


@pytest.mark.parametrize("mutant", MUTANTS, ids=[m.name for m in MUTANTS])
def test_each_mutant_finds_its_text_once(mutant):
    text = (ROOT / mutant.file).read_text()
    assert text.count(mutant.old) == 1, (f"{mutant.name}: {mutant.old!r} occurs "
                                         f"{text.count(mutant.old)} times in {mutant.file}")
    assert mutant.new != mutant.old
    assert (ROOT / mutant.tests[0]).exists(), mutant.tests[0]
