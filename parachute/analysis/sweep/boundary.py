"""Batched stability: max Re λ(A_long), the minimum C_Nα and every set's verdict.

Part of :mod:`parachute.analysis.sweep` (its docstring describes the batched analysis).
"""

from __future__ import annotations

import math
from typing import Callable, Iterable, Mapping
from dataclasses import dataclass

import numpy as np

from ...model.params import Parachute
from ..equilibrium import bracketed_roots

from .batch import FIELDS, ParameterBatch
from .matrices import EquilibriumBatch, equilibria, lateral_pair, lateral_rules, long_matrices

__all__ = ["StabilityBatch", "max_real_long_many", "min_cn_alpha_many", "analyze_many"]


_DEG = math.pi / 180.0

#: Growth rate [1/s] given to trial C_Nα values without a glide, so that the bracketing
#: search of :func:`min_cn_alpha_many` treats them as unstable (it needs only the sign).
_NO_GLIDE = 1e3


def max_real_long_many(batch: ParameterBatch, eq: EquilibriumBatch | None = None) -> np.ndarray:
    """max Re λ(A_long) of every set [1/s]; a set without a glide gets +1e3.

    Parameters
    ----------
    batch : ParameterBatch
        The parameter sets.
    eq : EquilibriumBatch, optional
        Their equilibria (computed when omitted).

    Returns
    -------
    numpy.ndarray
        As :func:`parachute.analysis.stability.max_real_long`, with the no-glide value that
        :func:`parachute.analysis.stability.min_cn_alpha` uses.
    """
    eq = equilibria(batch) if eq is None else eq
    out = np.full(batch.n, _NO_GLIDE)
    ok = eq.glide
    if ok.any():
        a = long_matrices(batch, eq)[ok]
        out[ok] = np.linalg.eigvals(a).real.max(axis=1)
    return out


def _max_real_at(batch: ParameterBatch, cn_alpha: np.ndarray) -> np.ndarray:
    cols = batch.columns
    cols["cn_alpha"] = np.asarray(cn_alpha, dtype=float)  # finite trial values: still valid
    return max_real_long_many(ParameterBatch.trusted(cols))


def min_cn_alpha_many(
    batch: ParameterBatch,
    lo: float = 1e-4,
    hi: float = 1.0,
    n_scan: int = 48,
    xtol: float = 1e-10,
    chunk: int = 2000,
    progress: Callable[[int, int], None] | None = None,
) -> np.ndarray:
    """Minimum C_Nα [1/deg] for longitudinal stability of every set (Figs. 6-7).

    Parameters
    ----------
    batch : ParameterBatch
        Every field but ``cn_alpha`` is held.
    lo, hi : float
        Search range [1/deg].
    n_scan : int
        Geometric scan points used to bracket the root.
    xtol : float
        Absolute tolerance on C_Nα [1/deg].
    chunk : int
        Sets solved together (bounds memory: ``chunk * n_scan`` equilibria at once).
    progress : callable, optional
        ``progress(done, total)`` after each chunk.

    Returns
    -------
    numpy.ndarray
        NaN where max Re λ does not change sign from + to − in [lo, hi] (where
        :func:`parachute.analysis.stability.min_cn_alpha` raises ``BoundaryNotFoundError``).

    Notes
    -----
    A geometric scan of ``n_scan`` points brackets the first crossing from + to −, and
    ``scipy.optimize.elementwise.find_root`` (Chandrupatla's method) refines every
    bracket at once, to ``xtol`` plus 4 eps relative.  At each trial C_Nα the
    equilibrium is recomputed (Eqs. 14-17), as Section III.B requires; trial values
    without a gliding equilibrium count as unstable.  :func:`parachute.analysis.stability.min_cn_alpha`
    is this function for one set.
    """
    if not (0 < lo < hi):
        raise ValueError(f"the C_N_alpha search range must satisfy 0 < lo < hi, got lo={lo!r}, hi={hi!r}")
    if n_scan < 2:
        raise ValueError(f"n_scan must be >= 2, got {n_scan!r}")
    grid = np.geomspace(lo, hi, n_scan)
    out = np.full(batch.n, np.nan)
    for start in range(0, batch.n, chunk):
        stop = min(batch.n, start + chunk)
        sub = batch.take(np.arange(start, stop))
        out[start:stop] = _boundary_chunk(sub, grid, xtol)
        if progress is not None:
            progress(stop, batch.n)
    return out


def _max_real_of(cn_alpha, *columns):
    """max Re λ(A_long) at trial ``cn_alpha`` of the sets whose :data:`FIELDS` are ``columns``.

    An elementwise function for ``find_root``: it may pass any shape, and subsets.
    """
    cols = {f: np.ravel(c) for f, c in zip(FIELDS, columns)}
    cols["cn_alpha"] = np.ravel(cn_alpha)  # finite trial values in a valid bracket: still valid
    return max_real_long_many(ParameterBatch.trusted(cols)).reshape(np.shape(cn_alpha))


def _boundary_chunk(sub: ParameterBatch, grid: np.ndarray, xtol: float) -> np.ndarray:
    n, ns = sub.n, grid.size
    vals = _max_real_at(sub.repeat(ns), np.tile(grid, n)).reshape(n, ns)
    cross = (vals[:, :-1] > 0) & (vals[:, 1:] < 0)
    found = cross.any(axis=1)
    out = np.full(n, np.nan)
    if not found.any():
        return out
    rows = np.nonzero(found)[0]
    i = np.argmax(cross[rows], axis=1)  # the first + -> - bracket
    part = sub.take(rows)
    out[rows] = bracketed_roots(_max_real_of, grid[i], grid[i + 1], tuple(part.columns[f] for f in FIELDS), xtol)
    return out


@dataclass(frozen=True)
class StabilityBatch:
    """Stability of N parameter sets at their own C_Nα (the per-draw analysis).

    Attributes
    ----------
    equilibrium : EquilibriumBatch
        Glides (``glide`` False where none).
    long_growth : numpy.ndarray
        max Re λ(A_long) [1/s] (NaN without a glide).
    long_stable : numpy.ndarray of bool
        max Re λ(A_long) < 0 (False without a glide).
    lat_rule : numpy.ndarray of str
        Section III.C's rule: ``"unstable"``, ``"neutral"`` or ``"stable"``.
    lat_verdict : numpy.ndarray of str
        :func:`parachute.analysis.stability.lateral_verdict` (``"divergent"`` where the rule
        says stable but c₂ < 0), or ``"no-glide"``.
    lat_c2 : numpy.ndarray
        c₂ [1/s²], product of the live lateral eigenvalues.
    lat_growth : numpy.ndarray
        Larger real part of the live lateral pair [1/s].
    lat_freq : numpy.ndarray
        abs(Im λ) of the live lateral pair [rad/s] (0 for a real pair).
    """

    equilibrium: EquilibriumBatch
    long_growth: np.ndarray
    long_stable: np.ndarray
    lat_rule: np.ndarray
    lat_verdict: np.ndarray
    lat_c2: np.ndarray
    lat_growth: np.ndarray
    lat_freq: np.ndarray

    def to_frame(self):
        """One row per set: equilibrium (degrees at the edge), verdicts and rates.

        Returns
        -------
        pandas.DataFrame
            Columns ``glide, u, w, V, alpha_deg, theta_deg, long_growth, long_stable,
            lat_rule, lat_verdict, lat_c2, lat_growth, lat_freq``.
        """
        import pandas as pd

        e = self.equilibrium
        return pd.DataFrame(
            {
                "glide": e.glide, "u": e.u, "w": e.w, "V": e.V,
                "alpha_deg": e.alpha / _DEG, "theta_deg": e.theta / _DEG,
                "long_growth": self.long_growth, "long_stable": self.long_stable,
                "lat_rule": self.lat_rule, "lat_verdict": self.lat_verdict,
                "lat_c2": self.lat_c2, "lat_growth": self.lat_growth, "lat_freq": self.lat_freq,
            }
        )  # fmt: skip


def _as_batch(params) -> ParameterBatch:
    if isinstance(params, ParameterBatch):
        return params
    if isinstance(params, Parachute):
        return ParameterBatch.from_params(params)
    if isinstance(params, Mapping):
        return ParameterBatch(params)
    if isinstance(params, Iterable):
        return ParameterBatch.from_params(list(params))
    raise ValueError(f"params must be a ParameterBatch, a Parachute or a sequence of them, got {type(params).__name__}")


def analyze_many(params) -> StabilityBatch:
    """Equilibrium, longitudinal stability and lateral verdict of many parameter sets.

    Parameters
    ----------
    params : ParameterBatch, Parachute, sequence of Parachute, or mapping
        The sets; a mapping of field name to arrays is passed to
        :class:`ParameterBatch`.

    Returns
    -------
    StabilityBatch
        Agrees set by set with :func:`parachute.analysis.stability.max_real_long`,
        :func:`~parachute.analysis.stability.lateral_verdict` and
        :func:`~parachute.analysis.stability.lateral_margin`.

    Raises
    ------
    ValueError
        For invalid parameters (the message names the field).
    """
    batch = _as_batch(params)
    eq = equilibria(batch)
    glide = eq.glide
    long_growth = np.full(batch.n, np.nan)
    if glide.any():
        long_growth[glide] = np.linalg.eigvals(long_matrices(batch, eq)[glide]).real.max(axis=1)
    with np.errstate(invalid="ignore"):
        long_stable = glide & (long_growth < 0)
    rule = lateral_rules(batch)
    with np.errstate(invalid="ignore", divide="ignore"):
        _, c2, growth, freq = lateral_pair(batch, eq)
        verdict = np.where((rule == "stable") & (c2 < 0), "divergent", rule).astype(object)
    verdict[~glide] = "no-glide"
    return StabilityBatch(
        equilibrium=eq, long_growth=long_growth, long_stable=long_stable, lat_rule=rule,
        lat_verdict=verdict, lat_c2=c2, lat_growth=growth, lat_freq=freq,
    )  # fmt: skip
