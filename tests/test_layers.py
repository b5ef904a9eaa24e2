"""The package's layers point down: kernel → model → analyses → edges, with no circle.

Every ``import`` in every module counts, the lazy ones inside functions too.  A new
module must be placed in :data:`LAYERS` before it can land.
"""

import ast
import pathlib

import pytest

import parachute

PKG = pathlib.Path(parachute.__file__).parent

#: Each module's layer; a module may import its own layer or those below.
LAYERS = {
    "kernel": 0,
    "kernel9": 0,
    # model: parameters, presets, aerodynamics, environment, apparent inertia, dynamics
    **dict.fromkeys(["params", "aero", "environment", "inertia", "dynamics"], 1),
    # analyses: no printing, no files, no arguments, no bars; the model classes with their glide
    # and modes (rigid, twobody) and the presets that name them sit here, above equilibrium and linear
    **dict.fromkeys(
        ["equilibrium", "linear", "stability", "sweep", "simulate", "fast", "ensemble", "symbolic",
         "atlas", "sensitivity", "response", "rigidity", "identify", "rigid", "twobody", "presets"], 2,
    ),  # fmt: skip
    # edges: command line, plots, viewers, files, the paper's runs and printed values
    **dict.fromkeys(
        ["cli", "cli_common", "cli_sim", "cli_ensemble", "cli_analysis", "plots", "plots_analysis",
         "viewer", "webviewer", "io", "runs", "scorecard", "paper", "__main__", "_entry", "checks",
         "gaps", "cli_identify", "plots_identify", "cache", "studies"], 3,
    ),  # fmt: skip
}
NAMES = {0: "kernel", 1: "model", 2: "analysis", 3: "edge"}


def _modules():
    return sorted(p.stem for p in PKG.glob("*.py") if p.stem != "__init__")


def _imports(mod: str) -> set[str]:
    """Sibling modules that ``mod`` imports, anywhere in its source."""
    tree = ast.parse((PKG / f"{mod}.py").read_text(encoding="utf-8"))
    found = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            if node.level == 1:  # from . import x / from .x import y
                if node.module:
                    found.add(node.module.split(".")[0])
                else:
                    found.update(a.name for a in node.names)
            elif node.module and node.module.split(".")[0] == "parachute":
                parts = node.module.split(".")
                if len(parts) > 1:
                    found.add(parts[1])
                else:
                    found.update(a.name for a in node.names)
        elif isinstance(node, ast.Import):
            for a in node.names:
                parts = a.name.split(".")
                if parts[0] == "parachute" and len(parts) > 1:
                    found.add(parts[1])
    return {m for m in found if (PKG / f"{m}.py").exists()} - {mod}


GRAPH = {m: _imports(m) for m in _modules()}


def test_every_module_has_a_layer():
    missing = [m for m in GRAPH if m not in LAYERS]
    assert not missing, f"place these modules in LAYERS (tests/test_layers.py): {missing}"


@pytest.mark.parametrize("mod", sorted(GRAPH))
def test_no_import_points_up(mod):
    if mod not in LAYERS:
        pytest.skip("not placed yet (see test_every_module_has_a_layer)")
    up = [
        f"{mod} ({NAMES[LAYERS[mod]]}) imports {dep} ({NAMES[LAYERS[dep]]})"
        for dep in sorted(GRAPH[mod])
        if dep in LAYERS and LAYERS[dep] > LAYERS[mod]
    ]
    assert not up, "; ".join(up)


def test_no_circle():
    seen, stack, cycles = set(), [], []

    def visit(m):
        if m in stack:
            cycles.append(stack[stack.index(m):] + [m])
            return
        if m in seen:
            return
        seen.add(m)
        stack.append(m)
        for d in sorted(GRAPH.get(m, ())):
            visit(d)
        stack.pop()

    for m in sorted(GRAPH):
        visit(m)
    assert not cycles, "import circles: " + "; ".join(" -> ".join(c) for c in cycles)


def test_the_checker_sees_lazy_imports():
    """The graph includes imports inside functions (they pull code up just the same)."""
    assert "equilibrium" in GRAPH["ensemble"]  # imported inside functions and at the top
    assert "viewer" in GRAPH["cli_sim"]  # only inside cmd_simulate


#: Calls that write files.
WRITERS = {"to_csv", "to_parquet", "savefig", "write_text", "write_bytes", "to_json", "save"}


def test_only_edges_print_write_or_draw_bars():
    """Analyses and the model never print, write files, parse arguments or draw bars."""
    bad = []
    for mod, layer in LAYERS.items():
        if layer == 3 or not (PKG / f"{mod}.py").exists():
            continue
        tree = ast.parse((PKG / f"{mod}.py").read_text(encoding="utf-8"))
        for node in ast.walk(tree):
            if isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and node.func.id == "print":
                bad.append(f"{mod}: print() at line {node.lineno}")
            if isinstance(node, (ast.Import, ast.ImportFrom)):
                names = [a.name for a in node.names] + [getattr(node, "module", None) or ""]
                for n in names:
                    if n.split(".")[0] in ("argparse", "tqdm"):
                        bad.append(f"{mod}: imports {n} at line {node.lineno}")
            if isinstance(node, ast.Attribute) and node.attr == "isatty":
                bad.append(f"{mod}: isatty at line {node.lineno}")
            if isinstance(node, ast.Attribute) and node.attr in WRITERS:
                bad.append(f"{mod}: {node.attr} at line {node.lineno}")
            if (isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and node.func.id == "open"
                    and any(isinstance(a, ast.Constant) and isinstance(a.value, str) and set(a.value) & set("wax")
                            for a in node.args[1:2] + [k.value for k in node.keywords if k.arg == "mode"])):
                bad.append(f"{mod}: open() for writing at line {node.lineno}")
    assert not bad, "; ".join(bad)
