"""Monte Carlo in batches: exact counters and a reservoir sample, memory bounded whatever ``n``.

Part of :mod:`parachute.studies.ensemble` (its docstring describes the ensemble).
"""

from __future__ import annotations

from typing import Callable, TYPE_CHECKING
from dataclasses import dataclass

import numpy as np

from ...model.params import Parachute
from ...systems.presets import Preset, as_preset
from ...integrate.simulate import SUMMARY_COLUMNS as RUN_COLUMNS, check_keywords

from .distributions import Distribution, check_count
from .sampling import draw_table
from .flights import progress_callback, run, run_table
from .summaries import quantiles

if TYPE_CHECKING:
    import pandas as pd

__all__ = ["RESERVOIR", "MonteCarloSummary", "montecarlo"]


#: (exact up to it); the fractions and counts are exact at any ``n``.
RESERVOIR = 1_000_000


@dataclass(frozen=True)
class MonteCarloSummary:
    """Streamed summary of a Monte Carlo ensemble (:func:`montecarlo`).

    Attributes
    ----------
    n : int
        Runs flown.
    seed : int
        The seed.
    ground_fraction : float
        Share of the runs that flew which reached the ground.
    long_stable_fraction : float
        Share of them whose start is longitudinally stable.
    lateral : dict
        Count of each lateral verdict among them.
    failed : int
        Draws recorded as failed (``on_error="record"``), left out of the rest.
    table : dict
        The percentiles of the numeric summaries as ``{column: {"p5": value, ...}}``
        (:attr:`percentiles` is the same as a frame).
    sample_size : int
        How many runs the percentiles are taken over (every run that flew, up to
        :data:`RESERVOIR`; a uniform sample of them beyond).
    first_failure : tuple of (int, str), optional
        The run label and reason of the first draw that failed, or None.
    """

    n: int
    seed: int
    ground_fraction: float
    long_stable_fraction: float
    lateral: dict
    failed: int
    table: dict
    sample_size: int
    first_failure: tuple | None = None

    @property
    def percentiles(self) -> pd.DataFrame:
        """:func:`percentiles` of the numeric summaries (rows p5, p50, p95), as a frame."""
        import pandas as pd

        return pd.DataFrame(self.table)


class _Reservoir:
    """A uniform sample of at most ``size`` rows of a stream (Algorithm R, a batch at a time)."""

    def __init__(self, size: int, width: int, rng: np.random.Generator):
        self.sample = np.empty((size, width))
        self.rng = rng  # the reservoir's own stream
        self.seen = 0

    def add(self, vals: np.ndarray) -> None:
        """Offer the rows ``vals``; the last write to a slot wins."""
        k = np.arange(self.seen, self.seen + len(vals))
        self.seen += len(vals)
        fill = k < len(self.sample)
        self.sample[k[fill]] = vals[fill]
        if (~fill).any():
            j = self.rng.integers(0, k[~fill] + 1)
            hit = j < len(self.sample)
            slots, rows = j[hit], vals[~fill][hit]
            last = len(slots) - 1 - np.unique(slots[::-1], return_index=True)[1]
            self.sample[slots[last]] = rows[last]

    def rows(self) -> np.ndarray:
        """The sample so far."""
        return self.sample[: min(self.seen, len(self.sample))]


def montecarlo(
    preset: Preset | str,
    n: int,
    seed: int,
    vary: dict[str, Distribution] | None = None,
    *,
    params: Parachute | None = None,
    defaults: bool = True,
    batch: int = 20_000,
    on_batch: Callable[[pd.DataFrame], None] | None = None,
    progress: Callable[[int, int], None] | None = None,
    **run_kwargs,
) -> MonteCarloSummary:
    """Draw and fly ``n`` runs in batches, keeping memory bounded whatever ``n``.

    Each batch is drawn from its own child of ``numpy.random.SeedSequence(seed)``
    (so the same ``seed``, ``n`` and ``batch`` give the same bits), flown by
    :func:`run`, summarized into exact counters and a uniform reservoir sample of at
    most :data:`RESERVOIR` runs for the percentiles, handed to ``on_batch`` (the CLI
    writes it to a Parquet file) and dropped.

    Parameters
    ----------
    preset : Preset or str
        The case.
    n : int
        Number of runs (> 0).
    seed : int
        Non-negative seed.
    vary : dict, optional
        Distributions (see :func:`draw`).
    params : Parachute, optional
        Nominal parameters (default the preset's).
    defaults : bool
        Start from :func:`default_vary`.
    batch : int
        Runs per batch (memory is about 2 kB per run of a batch).
    on_batch : callable, optional
        Called with each batch's :func:`run` frame (index: the global run number).
    progress : callable, optional
        ``progress(done, n)`` as runs finish.
    **run_kwargs
        Passed to :func:`run` (``duration``, ``dt``, ``method``, ``scheduler``,
        ``chunk``, ``on_error``...).

    Returns
    -------
    MonteCarloSummary

    Raises
    ------
    ValueError
        For bad arguments; :class:`VaryError` and :class:`DrawError` as :func:`draw`
        and :func:`run` raise them.

    Examples
    --------
    >>> s = montecarlo("mars-ringsail", 6, seed=1, duration=2.0, dt=0.5, batch=4)
    >>> s.n, s.sample_size, s.ground_fraction
    (6, 6, 0.0)
    """
    check_keywords("montecarlo", run_kwargs, run, taken=("draws", "preset", "params", "progress"))
    check_count(n, "n")
    check_count(seed, "seed", 0)
    check_count(batch, "batch")
    progress = progress_callback(progress)
    preset = as_preset(preset)
    n_batches = -(-int(n) // int(batch))
    children = np.random.SeedSequence(int(seed)).spawn(n_batches + 1)
    numeric = [c for c in RUN_COLUMNS if c != "ground"]
    reservoir = _Reservoir(min(int(n), RESERVOIR), len(numeric), np.random.default_rng(children[-1]))
    ground = stable = failed = seen = 0  # the counters cover the draws that flew
    lateral: dict = {}
    first_failure = None
    for b in range(n_batches):
        size = min(int(batch), int(n) - b * int(batch))
        d = draw_table(preset, size, np.random.default_rng(children[b]), vary, params=params, defaults=defaults)
        d.ids = np.arange(seen, seen + size)

        def part_progress(done, total, _seen=seen):
            if progress is not None:
                progress(_seen + done, int(n))

        out = run_table(d, preset, params=params, progress=part_progress, **run_kwargs)
        flew = out["failed"] == ""
        failed += size - int(flew.sum())
        if first_failure is None and not flew.all():
            i = int(np.flatnonzero(~flew)[0])
            first_failure = (int(d.ids[i]), str(out["failed"][i]))
        ground += int(out["ground"][flew].sum())
        stable += int(np.asarray(out["long_stable"], bool)[flew].sum())
        names, counts = np.unique(out["lat_verdict"][flew].astype(str), return_counts=True)
        for k, v in sorted(zip(names, counts), key=lambda kv: -kv[1]):  # most frequent first
            lateral[str(k)] = lateral.get(str(k), 0) + int(v)
        reservoir.add(np.column_stack([np.asarray(out[c], float)[flew] for c in numeric]))
        seen += size
        if on_batch is not None:
            on_batch(d.frame(out))
    rows = reservoir.rows()
    labels, table = quantiles(rows, (5, 50, 95))
    flown = max(reservoir.seen, 1)
    return MonteCarloSummary(
        n=int(n), seed=int(seed), ground_fraction=ground / flown, long_stable_fraction=stable / flown,
        lateral=lateral, failed=failed, sample_size=len(rows), first_failure=first_failure,
        table={c: {r: float(table[i, j]) for i, r in enumerate(labels)} for j, c in enumerate(numeric)},
    )  # fmt: skip
