"""Fly the drawn runs (the compiled path, the reference path, a Dask cluster) and summarize each.

Part of :mod:`parachute.studies.ensemble` (its docstring describes the ensemble).
"""

from __future__ import annotations

import math
from typing import Callable, TYPE_CHECKING

import numpy as np

from ...systems.contract import Capability
from ...integrate.simulate import IntegrationError, SUMMARY_COLUMNS as RUN_COLUMNS, simulate, stiffness_note, summarize
from ...model.dynamics import Model
from ...analysis.equilibrium import NoEquilibriumError
from ...model.params import Parachute
from ...systems.presets import Preset, as_preset

from .distributions import DrawError, check_count
from .sampling import Draws, setup_run
from .packing import pack_draws, start_stability

if TYPE_CHECKING:
    import pandas as pd

__all__ = ["SUMMARY_COLUMNS", "run", "run_model"]


#: Per-run summary columns of :func:`run`: those of
#: :func:`parachute.integrate.simulate.summarize`, the start's stability and why a run failed.
SUMMARY_COLUMNS = RUN_COLUMNS + ("long_stable", "lat_verdict", "failed")

def _chunk_fast(args):
    """Worker entry (local or Dask): compiled summaries of one chunk."""
    from ...integrate import fast

    y0s, ps, aps, eps, duration, dt, rtol, atol = args
    return fast.solve_many(y0s, ps, aps, eps, duration, dt, rtol, atol)


def run_model(model: Model, x0, duration: float, dt: float, rtol: float, atol: float) -> dict:
    """Fly one run on the reference path (``solve_ivp`` RK45) and summarize it.

    Parameters
    ----------
    model : Model
        Parameters, aerodynamics and environment.
    x0 : array_like, shape (12,)
        Initial state.
    duration, dt : float
        Longest run and output interval [s].
    rtol, atol : float
        RK45 tolerances.

    Returns
    -------
    dict
        :func:`parachute.integrate.simulate.summarize` of the run.
    """
    return summarize(simulate(model, x0, duration, dt, rtol=rtol, atol=atol, method="RK45"))


def progress_callback(progress):
    """``progress`` as a callable or None (``False`` also means none)."""
    if progress is None or progress is False:
        return None
    if not callable(progress):
        raise ValueError(f"progress must be a callable progress(done, total) or None, got {progress!r}")
    return progress


def _check_run_args(method, duration, dt, rtol, atol, chunk, on_error) -> None:
    if method not in ("fast", "reference"):
        raise ValueError(f"method must be 'fast' or 'reference', got {method!r}")
    if on_error not in ("raise", "record"):
        raise ValueError(f"on_error must be 'raise' or 'record', got {on_error!r}")
    for name, val in (("duration", duration), ("dt", dt), ("rtol", rtol), ("atol", atol)):
        if isinstance(val, bool) or not isinstance(val, (int, float, np.floating, np.integer)):
            raise ValueError(f"{name} must be a number, got {val!r}")
        if not (math.isfinite(val) and val > 0):
            raise ValueError(f"{name} must be finite and > 0, got {val!r}")
    if dt > duration:
        raise ValueError(f"dt ({dt!r}) must not exceed duration ({duration!r})")
    if rtol < 1e-13:
        raise ValueError(f"rtol must be >= 1e-13 (RK45 cannot resolve less), got {rtol!r}")
    check_count(chunk, "chunk")


def run(
    draws: pd.DataFrame,
    preset: Preset | str,
    *,
    params: Parachute | None = None,
    duration: float = 400.0,
    dt: float = 0.05,
    rtol: float = 1e-8,
    atol: float = 1e-8,
    method: str = "fast",
    scheduler: str | None = None,
    chunk: int = 250,
    progress: Callable[[int, int], None] | None = None,
    on_error: str = "raise",
) -> pd.DataFrame:
    """Fly every drawn run and summarize it.

    Parameters
    ----------
    draws : pandas.DataFrame
        From :func:`draw`.
    preset : Preset or str
        The case (its aerodynamics, environment and starting state).
    params : Parachute, optional
        Nominal parameters the draws modify (default the preset's).
    duration, dt : float
        Longest run and output interval [s].
    rtol, atol : float
        Integration tolerances (both paths use RK45 at these tolerances).
    method : {"fast", "reference"}
        Compiled path (numba) or ``solve_ivp`` RK45 one run at a time.
    scheduler : str or dask.distributed.Client, optional
        A Dask scheduler's address (or a connected client); chunks of the fast path
        are sent there.
    chunk : int
        Runs per chunk (progress granularity and Dask task size).
    progress : callable, optional
        Called as ``progress(done, total)`` as chunks finish (the CLI draws a bar).
    on_error : {"raise", "record"}
        A draw that cannot be set up or flown raises :class:`DrawError` naming it,
        or is recorded: ``failed`` holds the reason and its summaries are NaN.

    Returns
    -------
    pandas.DataFrame
        The draws joined with :data:`SUMMARY_COLUMNS`.

    Raises
    ------
    DrawError
        For a draw that cannot be set up or flown (with ``on_error="raise"``).
    ValueError
        For bad arguments, or a model the compiled path cannot fly.
    """
    import pandas as pd

    if not isinstance(draws, pd.DataFrame) or len(draws) == 0:
        raise ValueError("draws must be a non-empty DataFrame from draw()")
    cols = run_table(Draws.from_frame(draws), preset, params=params, duration=duration, dt=dt, rtol=rtol,
                atol=atol, method=method, scheduler=scheduler, chunk=chunk, progress=progress,
                on_error=on_error)  # fmt: skip
    out = draws.copy()
    for col in SUMMARY_COLUMNS:
        out[col] = cols[col]
    return out


def run_table(draws: Draws, preset, *, params=None, duration=400.0, dt=0.05, rtol=1e-8, atol=1e-8,
         method="fast", scheduler=None, chunk=250, progress=None, on_error="raise") -> dict:  # fmt: skip
    """:func:`run` on a :class:`Draws` table: ``{column: array}`` of :data:`SUMMARY_COLUMNS`
    (``ground`` as booleans)."""
    _check_run_args(method, duration, dt, rtol, atol, chunk, on_error)
    progress = progress_callback(progress)
    preset = as_preset(preset)
    base = preset.params if params is None else params
    if method == "reference":
        rows = _run_reference(draws, preset, base, duration, dt, rtol, atol, progress, on_error)
        cols = {c: np.array([r[c] for r in rows], dtype=object if c in ("lat_verdict", "failed") else None)
                for c in SUMMARY_COLUMNS}  # fmt: skip
    else:
        cols = _run_fast(draws, preset, base, duration, dt, rtol, atol, scheduler, chunk,
                         progress, on_error)  # fmt: skip
    cols["ground"] = np.asarray(cols["ground"]) == 1.0
    return cols


def _failed_row(why: str) -> dict:
    row = dict.fromkeys(RUN_COLUMNS, math.nan)
    row.update(long_stable=False, lat_verdict="failed", failed=why)
    return row


def _run_reference(draws, preset, base, duration, dt, rtol, atol, progress, on_error) -> list:
    rows = []
    for done, (run_id, row) in enumerate(draws.rows(), start=1):
        try:
            model, scale, x0 = setup_run(preset, base, row)
            summ = run_model(model, x0, duration, dt, rtol, atol)
        except (NoEquilibriumError, IntegrationError) as exc:
            if on_error == "raise":
                raise DrawError(run_id, exc) from exc
            rows.append(_failed_row(str(exc)))
        else:
            long_ok, lat = start_stability(model.params, scale)
            rows.append({**summ, "long_stable": long_ok, "lat_verdict": lat, "failed": ""})
        if progress is not None:
            progress(done, len(draws))
    return rows


def _run_fast(draws, preset, base, duration, dt, rtol, atol, scheduler, chunk, progress,
              on_error) -> dict:  # fmt: skip
    """The compiled path: ``{column: array}`` of :data:`SUMMARY_COLUMNS` for every draw."""
    from ...integrate import fast

    pk = pack_draws(draws, preset, base, stability=True)
    if pk["no_start"].any() and on_error == "raise":
        first = int(np.flatnonzero(pk["no_start"])[0])
        raise DrawError(int(draws.ids[first]), NoEquilibriumError(pk["no_start_why"][first]))
    keep = ~pk["no_start"]
    y0s, ps, aps, eps = (pk[k][keep] for k in ("y0s", "ps", "aps", "eps"))
    n_good = int(keep.sum())
    parts = [
        (y0s[i : i + chunk], ps[i : i + chunk], aps[i : i + chunk], eps[i : i + chunk],
         duration, dt, rtol, atol)
        for i in range(0, n_good, chunk)
    ]  # fmt: skip
    res: list = [None] * len(parts)
    done = len(draws) - n_good
    if scheduler:
        import contextlib

        from dask.distributed import Client, as_completed

        own = isinstance(scheduler, str)
        with (Client(scheduler, timeout="10s") if own else contextlib.nullcontext(scheduler)) as client:
            futs = client.map(_chunk_fast, parts, pure=False)
            order = {f.key: i for i, f in enumerate(futs)}
            for fut in as_completed(futs):
                res[order[fut.key]] = fut.result()
                done += len(res[order[fut.key]])
                if progress is not None:
                    progress(done, len(draws))
    else:
        for i, part in enumerate(parts):
            res[i] = _chunk_fast(part)
            done += len(part[0])
            if progress is not None:
                progress(done, len(draws))
    summ = np.vstack(res) if res else np.empty((0, len(fast.SUMMARY_FIELDS)))
    status = summ[:, fast.SUMMARY_FIELDS.index("status")].astype(int)
    bad = np.flatnonzero(status != fast.STATUS_OK)
    good_ids = draws.ids[keep]
    if bad.size and on_error == "raise":
        i = int(bad[0])
        msg = fast_failure(int(status[i]), ps[i], preset.model)
        if preset.model.capabilities & Capability.JOINTED:  # say what flies a stiff joint
            msg += (" (the compiled path treats a stiff joint damper implicitly, ROS34PW2, but a stiff "
                    "spring explicitly, RK45: fly it alone with simulate(method='LSODA'))")  # fmt: skip
        raise DrawError(int(good_ids[i]), IntegrationError(msg, float(summ[i, 0]), y0s[i],
                                                           names=preset.model.state_names))  # fmt: skip
    cols = {c: np.full(len(draws), np.nan) for c in RUN_COLUMNS}
    for c in RUN_COLUMNS:
        vals = summ[:, fast.SUMMARY_FIELDS.index(c)].copy()
        vals[bad] = np.nan
        cols[c][keep] = vals
    long_stable = np.zeros(len(draws), dtype=bool)
    long_stable[keep] = pk["long_stable"][keep] & (status == fast.STATUS_OK)
    verdict = np.full(len(draws), "failed", dtype=object)
    ok_verdict = pk["lat_verdict"][keep].copy()
    ok_verdict[bad] = "failed"
    verdict[keep] = ok_verdict
    why = np.full(len(draws), "", dtype=object)
    why[~keep] = [f"no equilibrium: {w}" for w in pk["no_start_why"][~keep]]
    sub = why[keep]
    for i in bad:
        sub[i] = fast_failure(int(status[i]), ps[i], preset.model)
    why[keep] = sub
    cols.update(long_stable=long_stable, lat_verdict=verdict, failed=why)
    return cols


def fast_failure(status: int, p_row: np.ndarray, model: type) -> str:
    """Why a compiled run failed, in words; a run past its step budget names what made it stiff
    (:func:`~parachute.integrate.simulate.stiffness_note`: a two-body run's joint)."""
    from ...integrate import fast

    msg = f"compiled integration failed: {fast.STATUS_MESSAGES.get(status, status)}"
    if status == fast.STATUS_STEP_BUDGET:
        msg += stiffness_note(model, p_row)
    return msg

