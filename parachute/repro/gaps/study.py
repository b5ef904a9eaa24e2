"""The sweep over every gap point, as a stored study (:mod:`parachute.io.cache`), and the gaps' table.

Part of :mod:`parachute.repro.gaps` (its docstring describes the gap engine).
"""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd

from ...io.cache import Study, load as load_record

from .definitions import CASES, SAMPLE, START_SPREAD, define_gaps, gap_points, params_at
from .baseline import measure_baseline
from .mars import measure_mars

__all__ = ["STUDY", "sweep", "study_spec", "study_compute", "frames", "load", "gaps_table"]


def sweep(cases=CASES, points: dict | None = None, ensemble_n: int | None = None) -> dict[str, pd.DataFrame]:
    """Measure every gap point of each case.

    Parameters
    ----------
    cases : sequence of str
        Which cases.
    points : dict, optional
        ``{case: DataFrame}`` of points (default :func:`gap_points`).
    ensemble_n : int, optional
        Runs of the Mars start-value ensemble (default ``SAMPLE["ensemble_n"]``).

    Returns
    -------
    dict
        ``{case: DataFrame}``: the point's gap values, ``kind`` and one column per
        measurement.
    """
    out = {}
    for case in cases:
        pts = gap_points(case) if points is None else points[case]
        rows = []
        for _, row in pts.iterrows():
            p, env = params_at(case, row)
            meas = measure_baseline(p) if case == "baseline" else measure_mars(p, env, ensemble_n)
            rows.append({**row.to_dict(), **meas})
        out[case] = pd.DataFrame(rows, index=pts.index)
    return out


def study_spec() -> dict:
    """The sweep's specification as written in code: the gaps, the sample, the start spread.

    Returns
    -------
    dict
        ``gaps`` (every :class:`Gap`), ``sample`` (:data:`SAMPLE`), ``start_spread``
        (:data:`START_SPREAD`) and ``points`` (``None``: every point of
        :func:`gap_points`; a reduced specification names ``{case: [point, ...]}``).
        :mod:`parachute.io.cache` keys the record on it.
    """
    return {"gaps": list(define_gaps()), "sample": SAMPLE, "start_spread": START_SPREAD, "points": None}


def study_compute(spec: dict) -> dict:
    """Run the sweep a specification names (:func:`study_spec`).

    Parameters
    ----------
    spec : dict
        From :func:`study_spec`, possibly with ``points`` reduced.

    Returns
    -------
    dict
        JSON-ready ``{"cases": {case: DataFrame as pandas' "split" orientation}}``.
    """
    chosen = spec.get("points")
    cases = CASES if chosen is None else tuple(c for c in CASES if c in chosen)
    pts = None if chosen is None else {c: gap_points(c).loc[list(chosen[c])] for c in cases}
    result = sweep(cases, pts)
    return {"cases": {c: json.loads(df.to_json(orient="split", double_precision=15)) for c, df in result.items()}}


def frames(data: dict) -> dict[str, pd.DataFrame]:
    """The sweep's DataFrames from a record's payload (:func:`study_compute`).

    Parameters
    ----------
    data : dict
        The payload.

    Returns
    -------
    dict
        ``{case: DataFrame}`` indexed by ``point``.
    """
    return {c: pd.DataFrame(d["data"], columns=d["columns"], index=pd.Index(d["index"], name="point"))
            for c, d in data["cases"].items()}  # fmt: skip


def _reduced(spec: dict) -> dict:
    return {**spec, "points": {"baseline": [0, 1], "mars": [0]}}


#: The sweep as a stored study (:mod:`parachute.io.cache`): its record is committed beside this file.
STUDY = Study("gap_sweep", __package__, study_spec, study_compute, Path("parachute/repro/gap_sweep.json"), "json", _reduced)


def load(recompute: bool = True) -> dict:
    """The sweep's result: the committed record when current, else cached or computed.

    Parameters
    ----------
    recompute : bool
        When no record matches, compute it (into the cache folder,
        :func:`parachute.io.cache.cache_dir`); else raise.

    Returns
    -------
    dict
        ``{"cases": {case: DataFrame}, "cost_s": seconds the sweep took (measured when it
        ran), "cached": whether it came from a record, "key": its key}``.

    Raises
    ------
    parachute.io.cache.StaleStudyError
        When no record matches and ``recompute`` is False.
    """
    rec = load_record(STUDY, compute=recompute)
    return {"cases": frames(rec.data), "cost_s": rec.cost_s, "cached": rec.source != "computed", "key": rec.key}


def gaps_table() -> pd.DataFrame:
    """Every gap with its symbol, unit, range, preset value and source (for the book).

    Returns
    -------
    pandas.DataFrame
    """
    return pd.DataFrame([{"input": g.name, "symbol": g.symbol, "unit": g.unit, "low": g.lo, "preset": g.preset,
                          "high": g.hi, "sets": g.sets, "source of the range": g.source} for g in define_gaps()])


