"""Every function of the package that takes ``**kwargs`` refuses an unknown keyword, by name.

As python-control's ``kwargs_test.py``: the table below must list every such function the
package has (the first test finds them by parsing the source), so a new ``**kwargs`` needs
a refusal case here before it lands.
"""

import ast
import pathlib

import numpy as np
import pytest

import parachute

PKG = pathlib.Path(parachute.__file__).parent


def _kwargs_functions() -> set[str]:
    found = set()
    for path in PKG.rglob("*.py"):
        mod = ".".join(path.relative_to(PKG).with_suffix("").parts)
        stack = [(ast.parse(path.read_text(encoding="utf-8")), "")]
        while stack:
            node, prefix = stack.pop()
            for child in ast.iter_child_nodes(node):
                if isinstance(child, ast.ClassDef):
                    stack.append((child, f"{prefix}{child.name}."))
                elif isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef)):
                    if child.args.kwarg is not None:
                        found.add(f"{mod}.{prefix}{child.name}")
    return found


def _baseline():
    from parachute.systems.presets import get_preset

    return get_preset("baseline").params


def _batch():
    from parachute.analysis.sweep import ParameterBatch

    return ParameterBatch.from_base(_baseline(), mass=np.array([100.0, 110.0]))


#: function -> a call with the unknown keyword ``bogus``.
REFUSE = {
    "model.params.Parachute.replace": lambda: _baseline().replace(bogus=1.0),
    "analysis.sweep.batch.ParameterBatch.from_base": lambda: __import__("parachute.analysis.sweep").analysis.sweep
    .ParameterBatch.from_base(_baseline(), bogus=np.ones(2)),
    "analysis.sweep.batch.ParameterBatch.replace": lambda: _batch().replace(bogus=np.ones(2)),
    "integrate.simulate.starts.run_preset": lambda: __import__("parachute.integrate.simulate").integrate.simulate
    .run_preset("baseline", duration=0.1, bogus=1),
    "integrate.simulate.starts.section4_start": lambda: __import__("parachute.integrate.simulate").integrate.simulate
    .section4_start(0.01, bogus=1.0),
    "repro.runs.mars_descent": lambda: __import__("parachute.repro.runs").repro.runs.mars_descent(bogus=1),
    "studies.ensemble.streaming.montecarlo": lambda: __import__("parachute.studies.ensemble").studies.ensemble
    .montecarlo("baseline", 2, 1, duration=0.5, bogus=1),
    "studies.descent.windows.drag_area_windows": lambda: __import__("parachute.studies.descent").studies.descent
    .drag_area_windows(None, 17.2, bogus=1),
    "studies.descent.windows.wind_shift": lambda: __import__("parachute.studies.descent").studies.descent
    .wind_shift(None, 17.2, None, bogus=1),
    "studies.ensemble.summaries.omega_envelope": lambda: __import__("parachute.studies.ensemble").studies.ensemble
    .omega_envelope(None, "baseline", bogus=1),
}  # fmt: skip

#: Functions whose ``**kwargs`` are open by design, and why.
OPEN = {
    "cli.common.results.check_outputs": "its keywords are the command's own output flags (out=, rrd=), named in its messages",
    "model.inertia._ratios": "private: the semi-axes by name, for the message of a bad ratio",
    "plots.identify._ellipse": "private: matplotlib's patch keywords, which matplotlib checks",
}


def test_the_table_lists_every_kwargs_function():
    assert _kwargs_functions() == set(REFUSE) | set(OPEN)


@pytest.mark.parametrize("name", sorted(REFUSE))
def test_an_unknown_keyword_is_refused_by_name(name):
    with pytest.raises((TypeError, ValueError), match="bogus"):
        REFUSE[name]()
