"""The API pages (``book/api.md`` and one page per layer in ``book/api/``) document every module of
the package, each by its ``__all__``."""

import importlib
import pathlib
import pkgutil
import re

import parachute

BOOK = pathlib.Path(__file__).resolve().parents[1] / "book"
API_PAGES = [BOOK / "api.md", *sorted((BOOK / "api").glob("*.md"))]


def _api_text() -> str:
    return "\n".join(p.read_text(encoding="utf-8") for p in API_PAGES)


def test_every_module_is_on_the_api_page():
    text = _api_text()
    listed = re.findall(r"^\.\. automodule:: parachute\.([\w.]+)$", text, flags=re.M)
    # every module, and a package whose __init__ has an API of its own (__all__: studies.identify,
    # whose parts are listed beside it for their docstrings)
    modules = {m.name.partition(".")[2] for m in pkgutil.walk_packages(parachute.__path__, "parachute.")
               if not m.name.rpartition(".")[2].startswith("_")
               and (not m.ispkg or "__all__" in vars(importlib.import_module(m.name)))}  # fmt: skip
    assert sorted(set(listed)) == sorted(modules), "the API pages must list every module once"
    assert len(listed) == len(set(listed))


def test_members_follow_all():
    """No hand-written member lists: autodoc takes each module's ``__all__``."""
    text = _api_text()
    members = re.findall(r"^\s+:members:(.*)$", text, flags=re.M)
    assert members and all(m.strip() == "" for m in members)
