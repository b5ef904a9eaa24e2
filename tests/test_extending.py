"""Every code block of ``book/extending.md`` runs (the extension contracts, as shown)."""

import pathlib
import re

import pytest

PAGE = pathlib.Path(__file__).resolve().parents[1] / "book" / "extending.md"
BLOCKS = re.findall(r"```python\n(.*?)```", PAGE.read_text(encoding="utf-8"), flags=re.S)


def test_the_page_has_its_four_examples():
    assert len(BLOCKS) == 4  # aerodynamics, a preset, an environment, a model


@pytest.mark.parametrize("i", range(len(BLOCKS)))
def test_block_runs(i):
    exec(compile(BLOCKS[i], f"extending.md block {i}", "exec"), {"__name__": f"extending_{i}"})  # noqa: S102
