"""environment.yml (conda / Binder) and requirements-lock.txt (CI, ``make venv``) agree.

Every package pinned in the lock is pinned in environment.yml's pip section at the same
version, and the reverse; the conda section holds only what pip cannot provide.  Every
requirement of pyproject.toml (dependencies and extras) is in the lock, since ``make
venv`` installs from the lock alone.
"""

from __future__ import annotations

import re
import tomllib
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]
#: conda-only entries of environment.yml: the interpreter, pip, Node.js (MathJax)
CONDA_ONLY = {"python", "pip", "nodejs"}
_PIN = re.compile(r"^([A-Za-z0-9][A-Za-z0-9._-]*)==([^\s;#]+)$")


def norm(name: str) -> str:
    """PEP 503 normalized project name."""
    return re.sub(r"[-_.]+", "-", name).lower()


def parse_pins(lines, where: str) -> dict[str, str]:
    pins: dict[str, str] = {}
    for raw in lines:
        line = raw.split("#", 1)[0].strip()
        if not line:
            continue
        m = _PIN.match(line)
        if not m:
            raise ValueError(f"{where}: not a pinned requirement (name==version): {raw!r}")
        name = norm(m.group(1))
        if name in pins:
            raise ValueError(f"{where}: {name} pinned twice")
        pins[name] = m.group(2)
    return pins


def lock_pins(path: Path = ROOT / "requirements-lock.txt") -> dict[str, str]:
    return parse_pins(path.read_text().splitlines(), path.name)


def env_sections(path: Path = ROOT / "environment.yml") -> tuple[list[str], list[str]]:
    """(conda entries, pip entries) of an environment file."""
    doc = yaml.safe_load(path.read_text())
    conda, pip = [], []
    for dep in doc["dependencies"]:
        if isinstance(dep, dict):
            pip.extend(dep.get("pip", []))
        else:
            conda.append(str(dep))
    return conda, pip


def disagreements(lock: dict[str, str], conda: list[str], pip: list[str]) -> list[str]:
    problems = []
    for entry in conda:
        name = norm(re.split(r"[=<>\s]", entry, maxsplit=1)[0])
        if name not in CONDA_ONLY:
            problems.append(f"conda installs {entry!r}; pin Python packages in the pip section")
    pip_pins = parse_pins([p for p in pip if p.strip() != "-e ."], "environment.yml pip")
    if "-e ." not in [p.strip() for p in pip]:
        problems.append("environment.yml does not install the package itself (-e .)")
    for name in sorted(lock.keys() - pip_pins.keys()):
        problems.append(f"{name}=={lock[name]} is in the lock but not in environment.yml")
    for name in sorted(pip_pins.keys() - lock.keys()):
        problems.append(f"{name}=={pip_pins[name]} is in environment.yml but not in the lock")
    for name in sorted(lock.keys() & pip_pins.keys()):
        if lock[name] != pip_pins[name]:
            problems.append(f"{name}: lock {lock[name]}, environment.yml {pip_pins[name]}")
    return problems


def test_environment_agrees_with_lock():
    conda, pip = env_sections()
    assert disagreements(lock_pins(), conda, pip) == []


def test_disagreements_are_caught():
    lock = {"numpy": "2.4.6", "rerun-notebook": "0.41.0"}
    assert disagreements(lock, ["python=3.11", "pip"], ["numpy==2.4.6", "rerun_notebook==0.41.0", "-e ."]) == []
    missing = disagreements(lock, ["pip"], ["numpy==2.4.6", "-e ."])
    assert missing == ["rerun-notebook==0.41.0 is in the lock but not in environment.yml"]
    extra = disagreements(lock, ["pip"], ["numpy==2.4.6", "rerun-notebook==0.41.0", "six==1.17.0", "-e ."])
    assert extra == ["six==1.17.0 is in environment.yml but not in the lock"]
    assert "numpy: lock 2.4.6, environment.yml 2.4.5" in disagreements(
        lock, ["pip"], ["numpy==2.4.5", "rerun-notebook==0.41.0", "-e ."])
    assert any("conda installs 'scipy'" in p for p in disagreements(
        lock, ["scipy"], ["numpy==2.4.6", "rerun-notebook==0.41.0", "-e ."]))
    with pytest.raises(ValueError, match="not a pinned requirement"):
        parse_pins(["numpy>=2"], "x")


def test_pyproject_requirements_are_locked():
    meta = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    reqs = list(meta["dependencies"])
    for extra in meta["optional-dependencies"].values():
        reqs.extend(extra)
    lock = lock_pins()
    names = {norm(re.split(r"[\[<>=!~;\s]", r, maxsplit=1)[0]) for r in reqs}
    assert sorted(names - lock.keys()) == []
    for needed in ("jupyterlab", "rerun-notebook", "ipykernel", "playwright"):
        assert needed in lock, f"{needed} is not in the lock"
