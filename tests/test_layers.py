"""The package's layers point down, folder by folder (:data:`FOLDERS`), with no circle.

Every ``import`` in every module counts, the lazy ones inside functions too.  A module's
folder is its layer: core → model → analysis → systems → integrate → studies → the edges.
"""

import ast
import pathlib

import pytest

import parachute

PKG = pathlib.Path(parachute.__file__).parent

#: Each folder's layer, lowest first; a module may import its own layer or those below.  The
#: tree is the architecture: a module's folder is its layer, so a new module is placed by
#: where it is saved.
FOLDERS = {
    "core": 0,  # the kernels: plain floats, compiled as they are
    "model": 1,  # parameters, aerodynamics, environment, apparent inertia, equations of motion
    "analysis": 2,  # equilibrium, linearization, stability, sweeps, responses, the derivation
    "systems": 3,  # the model contract and registry, the 6- and 9-DoF models, the presets
    "integrate": 4,  # simulate and the compiled path
    "studies": 5,  # ensembles, identification, atlas, sensitivity, the joint map
    # edges: print, write files, parse arguments, draw bars
    **dict.fromkeys(["repro", "io", "plots", "viewer", "cli", ""], 6),
}
NAMES = {0: "core", 1: "model", 2: "analysis", 3: "systems", 4: "integrate", 5: "studies", 6: "edge"}


def _modules():
    """Every module of the package, dotted below it (``"model.aero"``, ``"cli"`` for its __init__)."""
    out = []
    for p in sorted(PKG.rglob("*.py")):
        rel = p.relative_to(PKG).with_suffix("")
        parts = list(rel.parts[:-1] if rel.name == "__init__" else rel.parts)
        if "__pycache__" not in parts and parts:
            out.append(".".join(parts))
    return out


MODULES = _modules()


def _file(mod: str) -> pathlib.Path:
    base = PKG.joinpath(*mod.split("."))
    return base.with_suffix(".py") if base.with_suffix(".py").is_file() else base / "__init__.py"


def _is_package(mod: str) -> bool:
    return _file(mod).name == "__init__.py"


def layer(mod: str) -> int:
    """The layer of a module: that of its folder (a top-level module is an edge)."""
    folder = mod.split(".")[0] if "." in mod or _is_package(mod) else ""
    return FOLDERS[folder]


def _resolve(mod: str, node: ast.ImportFrom) -> list[str]:
    """The package modules an import statement of ``mod`` names."""
    here = mod.split(".") if _is_package(mod) else mod.split(".")[:-1]
    if node.level:
        base = here[: len(here) - node.level + 1]
    elif node.module and node.module.split(".")[0] == "parachute":
        base = []
    else:
        return []
    target = base + (node.module.split(".")[1:] if not node.level and node.module else
                     node.module.split(".") if node.module else [])  # fmt: skip
    found = []
    for a in node.names:
        sub = ".".join(target + [a.name])
        if sub in MODULES:
            found.append(sub)
        elif ".".join(target) in MODULES:
            found.append(".".join(target))
    return found


def _imports(mod: str) -> set[str]:
    """Package modules that ``mod`` imports, anywhere in its source."""
    tree = ast.parse(_file(mod).read_text(encoding="utf-8"))
    found = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            found.update(_resolve(mod, node))
        elif isinstance(node, ast.Import):
            for a in node.names:
                parts = a.name.split(".")
                if parts[0] == "parachute" and ".".join(parts[1:]) in MODULES:
                    found.add(".".join(parts[1:]))
    return found - {mod}


GRAPH = {m: _imports(m) for m in MODULES}


def test_every_module_sits_in_a_layer_folder():
    """Only the entry points sit at the top; every other module is in a folder of FOLDERS."""
    top = sorted(p.stem for p in PKG.glob("*.py"))
    assert top == ["__init__", "__main__", "_entry"], f"move these into a layer folder: {top}"
    folders = sorted(p.name for p in PKG.iterdir() if (p / "__init__.py").is_file())
    assert set(folders) == set(FOLDERS) - {""}, f"give these folders a layer in FOLDERS: {folders}"


@pytest.mark.parametrize("mod", MODULES)
def test_no_import_points_up(mod):
    up = [
        f"{mod} ({NAMES[layer(mod)]}) imports {dep} ({NAMES[layer(dep)]})"
        for dep in sorted(GRAPH[mod])
        if layer(dep) > layer(mod)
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
    assert "analysis.equilibrium" in GRAPH["studies.ensemble.packing"]  # inside functions and at the top
    assert "viewer.rerun" in GRAPH["cli.sim"]  # only inside cmd_simulate


#: Calls that write files.
WRITERS = {"to_csv", "to_parquet", "savefig", "write_text", "write_bytes", "to_json", "save"}


def test_only_edges_print_write_or_draw_bars():
    """Analyses and the model never print, write files, parse arguments or draw bars."""
    bad = []
    for mod in MODULES:
        if layer(mod) == FOLDERS["cli"]:
            continue
        tree = ast.parse(_file(mod).read_text(encoding="utf-8"))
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


def _private_crossings(mod: str, source: str | None = None) -> list[str]:
    """``from X import _name`` and ``X._name`` where X is another module of the package."""
    tree = ast.parse(_file(mod).read_text(encoding="utf-8") if source is None else source)
    here = mod.split(".") if _is_package(mod) else mod.split(".")[:-1]
    aliases, bad = {}, []
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and (node.level or (node.module or "").startswith("parachute")):
            base = here[: len(here) - node.level + 1] if node.level else []
            parts = base + ((node.module or "").split(".")[0 if node.level else 1:] if node.module else [])
            for a in node.names:
                full = ".".join([*parts, a.name])
                if full in MODULES:
                    aliases[a.asname or a.name] = full
                elif a.name.startswith("_") and not a.name.startswith("__"):
                    bad.append(f"{mod}:{node.lineno} imports {a.name} from {'.'.join(parts)}")
    for node in ast.walk(tree):
        if (isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name) and node.value.id in aliases
                and node.attr.startswith("_") and not node.attr.startswith("__")):
            bad.append(f"{mod}:{node.lineno} uses {aliases[node.value.id]}.{node.attr}")
    return bad


def test_no_private_name_crosses_a_module():
    """A module's ``_name`` is its own: another module that needs it needs a public name."""
    bad = [b for mod in MODULES for b in _private_crossings(mod)]
    assert not bad, "; ".join(bad)


def test_the_private_name_check_sees_both_spellings():
    src = "from ..integrate import fast\nfrom .linear import _x\nfast._control(1)\n"
    found = _private_crossings("analysis.stability", src)  # as if analysis/stability.py held these lines
    assert any("imports _x from analysis.linear" in b for b in found)
    assert any("uses integrate.fast._control" in b for b in found)


#: Questions about which model a module holds, by any spelling the old protocol used: a
#: model's words, a parameter class probed by ``hasattr``, a state layout compared, a class test.
_MODEL_CLASSES = {"Parachute", "TwoBodyParachute", "RigidModel", "TwoBodyModel", "Model"}
_OLD_WORDS = {"beside_rigid", "stability_of", "compiled_step", "stiffness_note"}


def _model_questions(mod: str) -> list[str]:
    tree = ast.parse(_file(mod).read_text(encoding="utf-8"))
    bad = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Attribute) and node.attr in _OLD_WORDS:
            bad.append(f"{mod}:{node.lineno} .{node.attr}")
        if isinstance(node, ast.Call) and isinstance(node.func, ast.Name):
            if node.func.id == "hasattr" and node.args and any(w in ast.unparse(node.args[0]) for w in ("params", "model", "preset")):
                bad.append(f"{mod}:{node.lineno} {ast.unparse(node)}")
            if node.func.id in ("isinstance", "issubclass") and len(node.args) == 2:
                names = {n.id for n in ast.walk(node.args[1]) if isinstance(n, ast.Name)}
                if names & (_MODEL_CLASSES - {"Parachute"}):
                    bad.append(f"{mod}:{node.lineno} {ast.unparse(node)}")
        if isinstance(node, ast.Compare) and "state_names" in ast.unparse(node) and "STATE" in ast.unparse(node):
            bad.append(f"{mod}:{node.lineno} {ast.unparse(node)}")
    return bad


@pytest.mark.parametrize("mod", [m for m in MODULES if layer(m) > FOLDERS["systems"]])
def test_no_model_type_question_above_the_systems(mod):
    """Above the systems a module uses the contract and the declared capabilities only."""
    bad = _model_questions(mod)
    assert not bad, "; ".join(bad)
