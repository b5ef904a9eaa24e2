"""Percentile tables and dense trajectories of an ensemble's runs.

Part of :mod:`parachute.studies.ensemble` (its docstring describes the ensemble).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from ...integrate.simulate import IntegrationError, check_keywords
from ...systems.presets import as_preset

from .distributions import DrawError, PARAM_NAMES, own_fields
from .packing import pack_runs
from .flights import SUMMARY_COLUMNS, fast_failure

if TYPE_CHECKING:
    import pandas as pd

__all__ = ["percentiles", "trajectories", "omega_envelope"]


def percentiles(df: pd.DataFrame, q=(5, 50, 95)) -> pd.DataFrame:
    """Percentile table of the numeric summary columns (rows: percentiles).

    Parameters
    ----------
    df : pandas.DataFrame
        From :func:`run`.
    q : sequence of float
        Percentiles [%].

    Returns
    -------
    pandas.DataFrame
    """
    import pandas as pd

    cols = [c for c in SUMMARY_COLUMNS if c in df.columns and df[c].dtype.kind in "fi"]
    labels, table = quantiles(df[cols].to_numpy(float), q)
    return pd.DataFrame(table, index=labels, columns=cols)


def quantiles(values: np.ndarray, q) -> tuple[list, np.ndarray]:
    """Row labels (``p5``...) and the ``q`` percentiles [%] of each column of ``values``
    (shape ``(runs, columns)``), NaN left out, linear between order statistics (pandas'
    ``DataFrame.quantile`` and numpy's default): the one formula of :func:`percentiles`
    and :func:`montecarlo`."""
    import warnings

    fractions = np.asarray(q, dtype=float) / 100.0
    with warnings.catch_warnings():  # a column with no value (every run NaN) is NaN, silently
        warnings.simplefilter("ignore", RuntimeWarning)
        table = np.nanquantile(values, fractions, axis=0) if len(values) else np.full(
            (len(fractions), values.shape[1]), np.nan)  # fmt: skip
    return [f"p{round(v * 100)}" for v in fractions], np.atleast_2d(table)


def trajectories(draws, preset, runs=None, *, duration: float = 400.0, dt: float = 0.05,
                 rtol: float = 1e-8, atol: float = 1e-8) -> dict[int, pd.DataFrame]:  # fmt: skip
    """Dense trajectories (``Trajectory.to_frame`` columns) of some drawn runs (compiled).

    Parameters
    ----------
    draws : pandas.DataFrame
        From :func:`draw`.
    preset : Preset or str
        The case the draws belong to.
    runs : sequence of int, optional
        Run labels (default all).
    duration, dt : float
        Longest run and output interval [s].
    rtol, atol : float
        RK45 tolerances.

    Returns
    -------
    dict
        ``{run: DataFrame}``.

    Raises
    ------
    ValueError
        If ``runs`` names a label that ``draws`` does not have.
    TypeError
        If ``runs`` is not a sequence.
    DrawError
        If a run's integration fails (its cause an IntegrationError naming the status).
    """
    from ...integrate import fast
    from ...integrate.simulate import Trajectory

    preset = as_preset(preset)
    if runs is None:
        sel = draws
    else:
        if isinstance(runs, (str, bytes)) or not hasattr(runs, "__iter__"):
            raise TypeError(f"runs must be a sequence of run labels, got {runs!r}")
        runs = list(runs)
        missing = [r for r in runs if r not in draws.index]
        if missing:
            raise ValueError(f"runs: {missing[0]!r} is not a run label of draws "
                             f"(labels {draws.index.min()}..{draws.index.max()}, {len(draws)} runs)")  # fmt: skip
        sel = draws.loc[runs]
    y0s, ps, aps, eps, _ = pack_runs(sel, preset, preset.params, stability=False)
    out = {}
    for i, (run_id, row) in enumerate(sel.iterrows()):
        t, x, _, reason, status = fast.solve_one(y0s[i], ps[i], aps[i], eps[i], duration, dt, rtol, atol)
        if status != fast.STATUS_OK:  # a failed run is an error, never a short trajectory
            raise DrawError(int(run_id), IntegrationError(fast_failure(int(status), ps[i], preset.model),
                                                          float(t[-1]) if len(t) else 0.0, y0s[i],
                                                          names=preset.model.state_names))  # fmt: skip
        changes = {k: float(v) for k, v in row.items() if k in PARAM_NAMES + own_fields(preset.params)}
        params = preset.params.replace(**changes) if changes else preset.params  # the draw's own
        tr = Trajectory(t, x, "ground" if reason else "duration", f"run {run_id}", params)
        out[int(run_id)] = tr.to_frame()
    return out


def omega_envelope(draws, preset, n_runs: int = 100, bin_m: float = 250.0, **kwargs) -> pd.DataFrame:
    """Ω percentiles against altitude over the first ``n_runs`` runs (compiled).

    Parameters
    ----------
    draws : pandas.DataFrame
        From :func:`draw`.
    preset : Preset or str
        The case the draws belong to.
    n_runs : int
        How many runs to fly densely.
    bin_m : float
        Altitude bin [m].
    **kwargs
        Passed to :func:`trajectories`.

    Returns
    -------
    pandas.DataFrame
        Index altitude bin centre [m]; columns p5, p50, p95 [deg/s].
    """
    import pandas as pd

    check_keywords("omega_envelope", kwargs, trajectories, taken=("draws", "preset", "runs"))
    frames = trajectories(draws, preset, draws.index[:n_runs], **kwargs)
    h = np.concatenate([f["h"].to_numpy() for f in frames.values()])
    om = np.concatenate([f["omega_deg_s"].to_numpy() for f in frames.values()])
    b = np.floor(h / bin_m) * bin_m + bin_m / 2
    g = pd.DataFrame({"h": b, "omega": om}).groupby("h")["omega"]
    return pd.DataFrame({"p5": g.quantile(0.05), "p50": g.quantile(0.5), "p95": g.quantile(0.95)})


