"""Every public name of the package has a numpydoc-style summary (cf. python-control)."""

import importlib
import inspect
import pkgutil

import pytest

import parachute

MODULES = [m.name for m in pkgutil.iter_modules(parachute.__path__) if not m.name.startswith("_")]


@pytest.mark.parametrize("modname", MODULES)
def test_public_names_documented(modname):
    mod = importlib.import_module(f"parachute.{modname}")
    assert mod.__doc__ and mod.__doc__.strip(), f"module {modname} lacks a docstring"
    for name in getattr(mod, "__all__", []):
        obj = getattr(mod, name)
        if not (inspect.isfunction(obj) or inspect.isclass(obj)):
            continue
        doc = inspect.getdoc(obj)
        assert doc, f"{modname}.{name} lacks a docstring"
        summary = doc.splitlines()[0]
        assert summary.strip() and len(summary) <= 100, f"{modname}.{name}: summary line {summary!r}"
        if inspect.isfunction(obj):
            params = [p for p in inspect.signature(obj).parameters if p not in ("self", "args", "kwargs")]
            if len(params) >= 3 and len(doc.splitlines()) > 3:
                assert "Parameters" in doc or "Returns" in doc or "Notes" in doc, f"{modname}.{name} documents nothing"
