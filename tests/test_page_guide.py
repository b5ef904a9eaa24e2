"""book/page_guide.yml names every chapter of the table of contents, and the extension reads it."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "book" / "_ext"))

import page_guide  # noqa: E402


def _chapters() -> list[str]:
    toc = yaml.safe_load((ROOT / "_toc.yml").read_text())
    return [c["file"] for part in toc["parts"] for c in part["chapters"] if c["file"].startswith("notebooks/")]


def test_every_chapter_has_its_sentence_and_nothing_else():
    guide = page_guide.load_guide()
    chapters = _chapters()
    assert sorted(guide) == sorted(chapters), (sorted(set(chapters) - set(guide)), sorted(set(guide) - set(chapters)))
    for name, sentence in guide.items():
        # a sentence, no result: the numbers are computed on the page, never typed here
        assert sentence.endswith(".") and not any(ch.isdigit() for ch in sentence.replace("₃₃", "").replace("₁₁", "")), name


def test_an_entry_without_a_sentence_is_refused(tmp_path):
    bad = tmp_path / "guide.yml"
    bad.write_text("notebooks/01_model:\nnotebooks/02_equilibrium: fine.\n")
    with pytest.raises(ValueError, match="without a sentence: \\['notebooks/01_model'\\]"):
        page_guide.load_guide(bad)
